#include <fhdrl/viz/frontier_figure.hpp>

#include <fhdrl/viz/map_image.hpp>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace fhdrl {

cv::Mat draw_frontier_figure(const OccupancyGrid& grid, const std::vector<Frontier>& frontiers, const Pose2& robot,
                             std::optional<std::size_t> chosen, int scale) {
  const GridGeometry& g = grid.geometry;
  if (scale <= 0) scale = readable_scale(g);
  cv::Mat img = render_grid(grid, scale);
  const cv::Scalar red(0, 0, 255), green(0, 170, 0), yellow(0, 220, 255), blue(255, 80, 0), magenta(200, 0, 200),
      cyan(200, 200, 0);
  const int mark = std::max(2, scale);  // marker size in pixels, growing with the zoom
  for (const Frontier& f : frontiers)
    for (const Cell& c : f.cells) {
      const cv::Point p = to_pixel(g, g.center(c), scale);
      const int half = scale / 2;
      cv::rectangle(img, cv::Point(p.x - half, p.y - half), cv::Point(p.x - half + scale - 1, p.y - half + scale - 1), red,
                    cv::FILLED);
    }
  for (const Frontier& f : frontiers) {
    const cv::Point c = to_pixel(g, f.centroid, scale);
    const int radius_px = std::max(1, static_cast<int>(std::lround(f.radius_m / g.resolution * scale)));
    cv::circle(img, c, radius_px, blue, 1, cv::LINE_AA);
    cv::circle(img, to_pixel(g, f.farthest, scale), mark, yellow, cv::FILLED, cv::LINE_AA);
    cv::circle(img, c, mark, green, cv::FILLED, cv::LINE_AA);
  }
  const cv::Point rp = to_pixel(g, robot.position(), scale);
  const double robot_radius_px = std::max(3.0, 0.15 / g.resolution * scale);  // Turtlebot3-sized disc
  cv::circle(img, rp, static_cast<int>(robot_radius_px), magenta, cv::FILLED, cv::LINE_AA);
  // Image y grows downwards, the map's y upwards: the heading's y component flips.
  const cv::Point tip(rp.x + static_cast<int>(std::lround(2.0 * robot_radius_px * std::cos(robot.yaw))),
                      rp.y - static_cast<int>(std::lround(2.0 * robot_radius_px * std::sin(robot.yaw))));
  cv::line(img, rp, tip, magenta, std::max(1, scale / 2), cv::LINE_AA);
  if (chosen && *chosen < frontiers.size()) {
    const Frontier& f = frontiers[*chosen];
    const cv::Point p = to_pixel(g, f.goal ? *f.goal : f.centroid, scale);
    const int arm = 3 * mark;
    cv::line(img, {p.x - arm, p.y - arm}, {p.x + arm, p.y + arm}, cyan, std::max(1, scale / 2), cv::LINE_AA);
    cv::line(img, {p.x - arm, p.y + arm}, {p.x + arm, p.y - arm}, cyan, std::max(1, scale / 2), cv::LINE_AA);
    cv::putText(img, "goal " + std::to_string(*chosen), {p.x + arm + 2, p.y - arm}, cv::FONT_HERSHEY_SIMPLEX,
                0.4 + 0.05 * scale, cyan, 1, cv::LINE_AA);
  }
  return img;
}

cv::Mat draw_frontier_figure(const OccupancyGrid& grid, const std::vector<Frontier>& frontiers, const Pose2& robot,
                             std::optional<std::size_t> chosen, const std::vector<Vec2>& tour, int scale) {
  const GridGeometry& g = grid.geometry;
  if (scale <= 0) scale = readable_scale(g);
  cv::Mat img = draw_frontier_figure(grid, frontiers, robot, chosen, scale);
  const cv::Scalar orange(0, 140, 255);
  cv::Point from = to_pixel(g, robot.position(), scale);
  for (std::size_t k = 0; k < tour.size(); ++k) {
    const cv::Point to = to_pixel(g, tour[k], scale);
    cv::line(img, from, to, orange, std::max(1, scale / 2), cv::LINE_AA);
    cv::putText(img, std::to_string(k + 1), {to.x + 3, to.y + 12}, cv::FONT_HERSHEY_SIMPLEX, 0.4 + 0.05 * scale, orange, 1,
                cv::LINE_AA);
    from = to;
  }
  return img;
}

}  // namespace fhdrl
