#include <fhdrl/core/error.hpp>
#include <fhdrl/viz/map_image.hpp>
#include <fhdrl/viz/trajectory_figure.hpp>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>

#include <fcntl.h>
#include <unistd.h>

namespace fhdrl {
namespace {

// Colours (BGR).
const cv::Scalar kPath(200, 90, 20);
const cv::Scalar kPlan(40, 170, 40);
const cv::Scalar kGoal(0, 140, 255);
const cv::Scalar kBlacklisted(60, 60, 200);
const cv::Scalar kCollision(0, 0, 255);
const cv::Scalar kRobot(180, 40, 160);
const cv::Scalar kFrontier(0, 0, 230);
const cv::Scalar kObstacle(30, 120, 200);
const cv::Scalar kStall(0, 200, 230);
const cv::Scalar kFrontierLeft(200, 0, 200);
const cv::Vec3b kMissed(120, 120, 250);  // explorable, not known free

// Ground truth faint (what is still unknown to the robot), the explored map dark over it.
cv::Mat base_image(const TrajectoryFigure& f, int scale) {
  const OccupancyGrid& grid = f.explored ? *f.explored : *f.ground_truth;
  const GridGeometry& g = grid.geometry;
  const std::vector<std::uint8_t>* explorable = f.explorable && f.explorable->size() == g.size() ? f.explorable : nullptr;
  cv::Mat img(g.height, g.width, CV_8UC3);
  for (int y = 0; y < g.height; ++y) {
    cv::Vec3b* row = img.ptr<cv::Vec3b>(g.height - 1 - y);
    for (int x = 0; x < g.width; ++x) {
      const Cell c{x, y};
      const CellState truth = f.ground_truth ? f.ground_truth->state(c) : CellState::Unknown;
      const CellState known = f.explored ? f.explored->state(c) : truth;
      cv::Vec3b colour;
      if (known == CellState::Free) colour = {255, 255, 255};
      else if (explorable && (*explorable)[g.index(c)]) colour = kMissed;
      else if (known == CellState::Occupied) colour = {30, 30, 30};
      else if (truth == CellState::Occupied) colour = {175, 175, 175};
      else if (truth == CellState::Free) colour = {222, 222, 222};
      else colour = {200, 200, 200};
      row[x] = colour;
    }
  }
  if (scale > 1) cv::resize(img, img, cv::Size(), scale, scale, cv::INTER_NEAREST);
  return img;
}

void draw_polyline(cv::Mat& img, const GridGeometry& g, int scale, const Path& path, const cv::Scalar& colour, int thickness) {
  if (path.size() < 2) return;
  std::vector<cv::Point> points;
  points.reserve(path.size());
  for (const Vec2& p : path) points.push_back(to_pixel(g, p, scale));
  cv::polylines(img, points, false, colour, thickness, cv::LINE_AA);
}

}  // namespace

cv::Mat render_trajectory(const TrajectoryFigure& f, int scale) {
  const OccupancyGrid* any = f.explored ? f.explored : f.ground_truth;
  if (!any) throw ParameterError("figure", "needs a ground truth or an explored map");
  const GridGeometry& g = any->geometry;
  if (scale <= 0) scale = std::max(1, std::min(8, 800 / std::max(1, g.width)));
  cv::Mat img = base_image(f, scale);
  const int thick = std::max(1, scale / 2);
  const int marker = std::max(3, static_cast<int>(0.12 / g.resolution * scale));

  if (f.frontiers)
    for (const Frontier& fr : *f.frontiers)
      for (const Cell& c : fr.cells)
        cv::rectangle(img, cv::Rect(c.x * scale, (g.height - 1 - c.y) * scale, scale, scale), kFrontier, cv::FILLED);
  if (f.plan) draw_polyline(img, g, scale, *f.plan, kPlan, thick);
  if (f.trajectory) draw_polyline(img, g, scale, *f.trajectory, kPath, std::max(1, thick));
  if (f.goals)
    for (const Vec2& p : *f.goals) cv::circle(img, to_pixel(g, p, scale), marker, kGoal, std::max(1, thick), cv::LINE_AA);
  if (f.blacklisted)
    for (const Vec2& p : *f.blacklisted) {
      const cv::Point c = to_pixel(g, p, scale);
      cv::line(img, c - cv::Point(marker, marker), c + cv::Point(marker, marker), kBlacklisted, thick, cv::LINE_AA);
      cv::line(img, c - cv::Point(marker, -marker), c + cv::Point(marker, -marker), kBlacklisted, thick, cv::LINE_AA);
    }
  for (const Vec2& p : f.collisions) {  // a filled diamond, larger than the goal rings
    const cv::Point c = to_pixel(g, p, scale);
    const int r = marker + thick;
    const cv::Point diamond[4] = {c + cv::Point(0, -r), c + cv::Point(r, 0), c + cv::Point(0, r), c + cv::Point(-r, 0)};
    cv::fillConvexPoly(img, diamond, 4, kCollision, cv::LINE_AA);
    const cv::Point* outline[1] = {diamond};
    const int n[1] = {4};
    cv::polylines(img, outline, n, 1, true, {0, 0, 0}, 1, cv::LINE_AA);
  }
  for (const Vec2& p : f.stalls) {  // a triangle, point up
    const cv::Point c = to_pixel(g, p, scale);
    const int r = marker + thick;
    const cv::Point tri[3] = {c + cv::Point(0, -r), c + cv::Point(r, r), c + cv::Point(-r, r)};
    cv::fillConvexPoly(img, tri, 3, kStall, cv::LINE_AA);
  }
  for (const Vec2& p : f.frontiers_left) {  // a hollow square
    const cv::Point c = to_pixel(g, p, scale);
    cv::rectangle(img, c - cv::Point(marker, marker), c + cv::Point(marker, marker), kFrontierLeft, thick, cv::LINE_AA);
  }
  for (const Pose2& o : f.obstacles) cv::circle(img, to_pixel(g, o.position(), scale), marker, kObstacle, cv::FILLED, cv::LINE_AA);
  if (f.robot) {
    const cv::Point c = to_pixel(g, f.robot->position(), scale);
    const int r = std::max(3, static_cast<int>(0.21 / g.resolution * scale));
    cv::circle(img, c, r, kRobot, thick, cv::LINE_AA);
    const Vec2 tip = f.robot->position() + 0.3 * Vec2(std::cos(f.robot->yaw), std::sin(f.robot->yaw));
    cv::line(img, c, to_pixel(g, tip, scale), kRobot, thick, cv::LINE_AA);
  }
  if (!f.caption.empty()) {
    const double font = std::max(0.4, img.cols / 1400.0);
    cv::putText(img, f.caption, {8, static_cast<int>(22 * font / 0.6)}, cv::FONT_HERSHEY_SIMPLEX, font, {0, 0, 0}, 1,
                cv::LINE_AA);
  }
  return img;
}

struct VideoRecorder::Impl {
  cv::VideoWriter writer;
  cv::Size size;
  std::string partial;  // the file being written; renamed to the requested path by close()
};

namespace {

// A fresh file beside `path`, named so that it is hidden and keeps the extension OpenCV picks the
// container by: DIR/.NAME.partial-PID-N-RANDOM.EXT. Created with 0666 so that the umask gives the
// finished video the mode any new file gets (mkstemps would make it 0600).
std::string partial_file_beside(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  const std::filesystem::path p(path);
  std::random_device entropy;
  for (int attempt = 0; attempt < 100; ++attempt) {
    char suffix[64];
    std::snprintf(suffix, sizeof suffix, ".partial-%ld-%u-%08x", static_cast<long>(::getpid()), counter++,
                  static_cast<unsigned>(entropy()));
    const std::string candidate =
        (p.parent_path() / ("." + p.filename().string() + suffix + p.extension().string())).string();
    const int fd = ::open(candidate.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      ::close(fd);
      return candidate;
    }
    if (errno != EEXIST) break;
  }
  throw FileError(path, std::string("cannot create a temporary video file beside it: ") + std::strerror(errno));
}

}  // namespace

VideoRecorder::VideoRecorder(std::string path, double fps) : path_(std::move(path)), fps_(fps) {
  const auto dir = std::filesystem::path(path_).parent_path();
  if (!dir.empty() && !std::filesystem::is_directory(dir)) throw FileError(path_, "its directory does not exist");
  if (std::filesystem::is_directory(path_)) throw FileError(path_, "is a directory, not a video file");
}

VideoRecorder::~VideoRecorder() {
  if (!impl_ || impl_->partial.empty()) return;
  // Not closed: the run failed. Drop the unfinished file instead of leaving it behind.
  if (impl_->writer.isOpened()) impl_->writer.release();
  ::unlink(impl_->partial.c_str());
}
VideoRecorder::VideoRecorder(VideoRecorder&&) noexcept = default;
VideoRecorder& VideoRecorder::operator=(VideoRecorder&&) noexcept = default;

void VideoRecorder::add(const cv::Mat& frame) {
  if (!impl_) {
    impl_ = std::make_unique<Impl>();
    // Codecs want even sizes.
    impl_->size = cv::Size(frame.cols & ~1, frame.rows & ~1);
    const bool mp4 = path_.size() >= 4 && path_.compare(path_.size() - 4, 4, ".mp4") == 0;
    const int fourcc = mp4 ? cv::VideoWriter::fourcc('m', 'p', '4', 'v') : cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
    impl_->partial = partial_file_beside(path_);
    if (!impl_->writer.open(impl_->partial, fourcc, fps_, impl_->size))
      throw FileError(path_, "OpenCV cannot open a video writer");
  }
  if (impl_->partial.empty()) throw FileError(path_, "the video is already closed");
  if (frame.size() == impl_->size) {
    impl_->writer.write(frame);
  } else {
    cv::Mat resized;
    cv::resize(frame, resized, impl_->size, 0, 0, cv::INTER_AREA);
    impl_->writer.write(resized);
  }
  ++frames_;
}

void VideoRecorder::close() {
  if (!impl_ || impl_->partial.empty()) return;
  if (impl_->writer.isOpened()) impl_->writer.release();
  const std::string partial = std::move(impl_->partial);
  impl_->partial.clear();
  if (std::rename(partial.c_str(), path_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(partial.c_str());
    throw FileError(path_, "cannot move the finished video into place: " + why);
  }
}

}  // namespace fhdrl
