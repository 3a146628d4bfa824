#pragma once
/// Pictures of an exploration run: the ground truth, what the robot has explored, its path and goals.
#include <fhdrl/core/occupancy_grid.hpp>
#include <fhdrl/core/types.hpp>
#include <fhdrl/frontier/frontier.hpp>

#include <opencv2/core.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace fhdrl {

/// What to draw; null pointers and empty members are skipped.
struct TrajectoryFigure {
  const OccupancyGrid* ground_truth = nullptr;  ///< drawn faint: the world as it is
  const OccupancyGrid* explored = nullptr;      ///< drawn over it: the robot's map
  /// The explorable area (row-major over the ground truth's cells, 1 where a cell counts, e.g.
  /// ExplorationTrial::explorable_mask()): its cells the explored map does not know as free are
  /// tinted red, so the share the exploration rate misses shows where it is.
  const std::vector<std::uint8_t>* explorable = nullptr;
  const Path* trajectory = nullptr;             ///< travelled path, map frame
  const std::vector<Vec2>* goals = nullptr;     ///< goals issued, map frame
  const std::vector<Vec2>* blacklisted = nullptr;
  std::vector<Vec2> collisions;                 ///< where the robot touched something, map frame
  std::vector<Vec2> stalls;                     ///< where the robot stalled (a recovery started), map frame
  std::vector<Vec2> frontiers_left;             ///< centroids of the frontiers left unexplored at the end
  const Path* plan = nullptr;                   ///< current global plan
  const std::vector<Frontier>* frontiers = nullptr;
  std::optional<Pose2> robot;                   ///< drawn as a disc with a heading tick
  std::vector<Pose2> obstacles;                 ///< dynamic obstacles
  std::string caption;
};

/// BGR picture of the figure; `scale` pixels per cell (0 picks one that makes the image about 800 px wide).
cv::Mat render_trajectory(const TrajectoryFigure& figure, int scale = 0);

/// Writes frames of equal size to a video file with OpenCV (mp4v for .mp4, MJPG otherwise). The
/// frames go to a hidden file beside the path (.NAME.partial-PID-N-RANDOM.EXT) that close() renames to
/// the path, so a killed or failed run never leaves an unplayable video at the requested path.
class VideoRecorder {
 public:
  /// Opens lazily on the first frame; throws FileError naming the path if it cannot be written.
  VideoRecorder(std::string path, double fps);
  ~VideoRecorder();
  VideoRecorder(VideoRecorder&&) noexcept;
  VideoRecorder& operator=(VideoRecorder&&) noexcept;
  /// Appends one BGR frame (resized to the first frame's size if it differs).
  void add(const cv::Mat& frame);
  /// Finishes the file and renames it to the path; throws FileError naming the path when it
  /// cannot. No frames: no file. Destroyed without close() (a failed run), the unfinished file is
  /// removed.
  void close();
  int frames() const { return frames_; }

 private:
  struct Impl;
  std::string path_;
  double fps_;
  int frames_ = 0;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fhdrl
