#pragma once
/// Takes back the marks moving obstacles leave in the robot's map.
///
/// Log-odds mapping clears a mark only when a later beam passes through it (as Nav2's obstacle
/// layer clears by ray tracing). An obstacle that stood in a door while the robot looked at it and
/// then walked on stays in the map as a wall wherever the robot does not look again, and can seal
/// off the rest of the world. The eraser takes a mark back (sets the cell to what it was before:
/// free where it had been seen free, unknown otherwise) once nothing has hit it for forget_after_s,
/// when the mark is known to come from something that moves:
///  - a track of the lidar blob tracker (MovingObstacleTracker) that is seen moving, now or at any
///    time since it marked the cell, has moved its own width (at least 0.2 m) from where it was
///    first seen, and has left that place empty: most cells its first returns fell on are free on
///    the map again (later beams passed through them). The end of a wall seen from a moving robot
///    can pass the tracker's test for a while, but it does not travel; a cluster of small static
///    things (clutter, the speckles of a scanned map) is a blob whose centre wanders with the
///    viewpoint, but no beam ever passes through the cells its returns came from;
///  - a track that was lost before the tracker could trust its velocity (seen for fewer than
///    tracker.min_age scans, typically at the edge of the lidar's range or through a door): what it
///    marked is unconfirmed, and goes back to being unseen until the robot looks again;
///  - or, once some track has been seen moving (so the world has things that move), a hit on a
///    cell the map held free with all the evidence its clamp allows (seen free by many scans):
///    walls do not appear in free space, so something moved in. A cell taken back
///    this way is free at one miss's evidence, so a wall that really is there is kept the next time.
/// Cells a wall-like return hit (one in no blob) are kept, and so is a blob that never moves (a
/// table leg) where the cell had not been free for long. Until some track has been seen moving,
/// nothing is taken back at all: in a world where nothing moves, the map is the mapper's alone.
#include <fhdrl/control/moving_obstacle_tracker.hpp>
#include <fhdrl/core/laser_scan.hpp>
#include <fhdrl/core/occupancy_grid.hpp>
#include <fhdrl/core/types.hpp>
#include <fhdrl/mapping/mapper.hpp>

#include <cstdint>
#include <utility>
#include <vector>

namespace fhdrl {

struct MovedObstacleEraserConfig {
  bool enabled = true;          ///< off: the map keeps every mark until a beam clears it
  double forget_after_s = 1.0;  ///< seconds a moving track's mark must go without a hit before it is taken back
  /// Seconds within which a cell that turned occupied counts as possibly something moving (not
  /// yet known to be a wall) for the loop's "blocked by something moving?" test, once motion was seen.
  double recent_s = 30.0;
  MovingObstacleTrackerConfig tracker;

  /// Throws ParameterError naming the field and the bad value.
  void validate() const;
};

class MovedObstacleEraser {
 public:
  /// For a map of `geometry` (cells, metres, map frame) built with `mapping`'s beam model.
  MovedObstacleEraser(const GridGeometry& geometry, const MapperConfig& mapping, const MovedObstacleEraserConfig& config);

  /// Call with each scan (sensor pose in the map frame, time in seconds, increasing) *before* the
  /// mapper integrates it: tracks the scan's blobs and notes which cell each mark will land on,
  /// who made it, and what `mapper` held there.
  void observe(const LaserScan& scan, const Pose2& sensor_pose, double time, const Mapper& mapper);
  /// The cells to set back now (with the state to set), given the map after integration: marks of
  /// tracks known to move, not hit for forget_after_s, still occupied on `map`. Each is returned once.
  std::vector<std::pair<Cell, CellState>> take_back(double time, const OccupancyGrid& map);
  /// The last check before a run calls its map complete: every small isolated piece of occupied
  /// map (an 8-connected component no wider than 2 × tracker.max_blob_width: a fragment a passing
  /// obstacle left, lidar noise, a table leg) whose cells were not checked before, to be set back
  /// (to the state before a blob's mark, else unknown) so that the robot looks again where that opens
  /// a frontier. A cell is checked once: when it is marked again, the mark stays.
  std::vector<std::pair<Cell, CellState>> take_back_unchecked(const OccupancyGrid& map);
  /// Occupied cells of `map` whose mark a track that moves made, not yet taken back: what is on
  /// the map only because something moving passed (right now, or within forget_after_s).
  int moving_marks(const OccupancyGrid& map) const;
  /// The same cells as a list (row-major indices), for clearing them in a what-if map.
  std::vector<std::size_t> moving_mark_cells(const OccupancyGrid& map) const;
  /// moving_mark_cells() and, once something was seen moving, every occupied cell of `map` that
  /// turned occupied within recent_s of `time`: what may be in the way only for a while (two
  /// obstacles side by side merge into a segment too wide for a blob and are never tracked).
  std::vector<std::size_t> possibly_moving_cells(const OccupancyGrid& map, double time) const;
  /// Whether a track of the tracker was seen moving. Until then the eraser changes nothing: in a
  /// world where nothing moves, the map is the mapper's alone.
  bool saw_motion() const { return saw_motion_; }
  /// Cells taken back since construction.
  long long taken_back() const { return taken_back_; }
  const MovingObstacleTracker& tracker() const { return tracker_; }

 private:
  static constexpr std::int64_t kNone = -1;      // no mark, or a wall-like return hit the cell since
  static constexpr std::int64_t kAppeared = -2;  // hit where the map held the cell firmly free
  struct Mark {
    std::int64_t track = kNone;  // a tracker's track id, kNone or kAppeared
    double time = 0.0;        // s, of the track's last hit here
    CellState before = CellState::Unknown;
    bool listed = false;      // in listed_
    bool checked = false;     // set back once by take_back_unchecked()
    // No mark any more; whether the cell was checked is kept.
    void drop() { *this = Mark{kNone, 0.0, CellState::Unknown, false, checked}; }
  };
  struct TrackState {
    bool moving = false;   // seen moving at some time (moved its own width from where it was first seen, and left it empty)
    bool seen = false;
    Vec2 first{0.0, 0.0};  // where it was first seen
    std::vector<std::size_t> first_cells;  // the cells its blob's returns fell on in that scan
    bool trusted = false;  // lived min_age scans (its velocity could be trusted)
    double last_alive = 0.0;
  };
  // Whether a mark of `track` comes from something that moved or was never confirmed.
  bool transient(std::int64_t track) const {
    if (!saw_motion_) return false;
    if (track == kAppeared) return true;
    if (track < 0 || static_cast<std::size_t>(track) >= tracks_.size()) return false;
    const TrackState& s = tracks_[static_cast<std::size_t>(track)];
    return s.moving || (!s.trusted && s.last_alive < last_scan_time_);
  }

  // Whether most of `cells` that the map knows are free there (at least two): emptied by later beams.
  static bool vacated(const std::vector<std::size_t>& cells, const OccupancyGrid& map);

  GridGeometry geometry_;
  MapperConfig mapping_;
  MovedObstacleEraserConfig config_;
  MovingObstacleTracker tracker_;
  std::vector<Mark> marks_;            // per cell
  std::vector<std::size_t> listed_;    // cells a track has marked, not yet dropped
  std::vector<TrackState> tracks_;     // per track id
  double last_scan_time_ = 0.0;
  std::vector<std::int64_t> hit_cell_; // per beam, scratch
  std::vector<float> marked_at_;       // per cell: last time a hit fell on it while it was not occupied
  long long taken_back_ = 0;
  bool saw_motion_ = false;
};

}  // namespace fhdrl
