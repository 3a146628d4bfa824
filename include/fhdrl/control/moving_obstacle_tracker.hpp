#pragma once
/// Moving obstacles from the lidar alone: each scan is cut into segments of neighbouring returns,
/// the small unoccluded ones (people, other robots, the simulator's cylinders) become blobs, and
/// blobs are tracked from scan to scan in the map frame by nearest-neighbour association with a
/// constant-velocity prediction. Walls and large boxes are too wide to be blobs; a small static
/// object is a blob whose velocity stays near zero.
#include <fhdrl/core/laser_scan.hpp>
#include <fhdrl/core/types.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace fhdrl {

struct MovingObstacleTrackerConfig {
  double segment_gap = 0.15;      ///< metres between neighbouring returns that still belong to one segment
  double max_blob_width = 0.5;    ///< metres: wider segments are walls or furniture, not tracked
  int min_blob_beams = 2;         ///< fewer returns are noise
  double occlusion_step = 0.1;    ///< metres: a nearer return beside a segment's end means it is partly hidden
  double gate = 0.3;              ///< metres between a track's prediction and a blob it may take
  double max_speed = 0.8;         ///< m/s: faster implied motion starts a new track instead
  /// Scans the velocity is fitted over (least squares of the centres against time). A blob of a
  /// static object jitters as the viewpoint changes; over a longer window that averages out while
  /// a moving object's displacement adds up.
  int velocity_window = 5;
  double min_speed = 0.06;        ///< m/s: slower tracks count as static
  int min_age = 3;                ///< scans a track needs before its velocity is trusted
  int max_missed = 2;             ///< scans a track survives without a blob (kept at its prediction)
  /// Free-space evidence: a track counts as moving only once one of the last free_space_scans
  /// scans saw through the point where its centre is now (that beam's return lies more than
  /// free_margin beyond it). The end of a wall seen from a moving robot is a blob whose centre
  /// wanders with the viewpoint, but no beam ever passes through it. 0 turns the test off.
  int free_space_scans = 8;
  double free_margin = 0.15;      ///< metres (0.05 let one wall corner of scenario II pass as moving)
  double min_radius = 0.1;        ///< metres, the smallest radius given to a blob

  /// Throws ParameterError naming the field and the bad value.
  void validate() const;
};

inline constexpr int kMaxVelocityWindow = 16;

struct TrackedObstacle {
  Vec2 position{0.0, 0.0};  ///< estimated centre, map frame, metres
  Vec2 velocity{0.0, 0.0};  ///< map frame, m/s
  double radius = 0.1;      ///< metres (half the blob's chord)
  int age = 0;              ///< scans it was seen in
  int missed = 0;           ///< consecutive scans without a blob
  bool seen_through = false;  ///< an earlier scan saw free space at its current centre (see free_space_scans)
  std::int64_t id = 0;      ///< unique per tracker since reset()
  /// The last min(age, velocity_window) centres and their times (a ring, newest at age - 1).
  std::array<Vec2, kMaxVelocityWindow> centres{};
  std::array<double, kMaxVelocityWindow> times{};
};

class MovingObstacleTracker {
 public:
  /// Throws ParameterError for an invalid config.
  explicit MovingObstacleTracker(const MovingObstacleTrackerConfig& config = {});

  /// Takes one scan seen from `sensor_pose` (map frame) at `time` seconds (increasing). The first
  /// scan after reset() only starts tracks.
  void update(const LaserScan& scan, const Pose2& sensor_pose, double time);
  /// Forgets every track.
  void reset();

  /// Every live track.
  const std::vector<TrackedObstacle>& tracks() const { return tracks_; }
  /// Whether a track is trusted and moving (age >= min_age, speed >= min_speed).
  bool is_moving(const TrackedObstacle& track) const;
  /// Per beam of the last scan: its return in the map frame (meaningful only where the beam had a
  /// return at or beyond range_min).
  const std::vector<Vec2>& points() const { return points_; }
  /// Per beam of the last scan: whether its return belongs to a moving track's blob.
  const std::vector<std::uint8_t>& moving_beams() const { return moving_beams_; }
  /// Per beam of the last scan: the id of the track (moving or not yet) whose blob the return
  /// belongs to, or -1 for a return on a wall, furniture or noise. A map that remembers which
  /// track left which mark can take the marks back once that track turns out to move.
  const std::vector<std::int64_t>& beam_tracks() const { return beam_tracks_; }
  const MovingObstacleTrackerConfig& config() const { return config_; }

 private:
  struct Blob {
    Vec2 centre;
    double radius;
    std::size_t first, count;  // beams first .. first + count - 1 (modulo the beam count)
  };
  void find_blobs(const LaserScan& scan, const Pose2& sensor_pose);
  bool seen_free(const Vec2& point) const;  // by one of the remembered scans
  void remember(const LaserScan& scan, const Pose2& sensor_pose);

  struct PastScan {
    Pose2 sensor;
    double angle_min = 0.0, angle_increment = 0.0, range_max = 0.0;
    std::vector<float> ranges;
  };

  MovingObstacleTrackerConfig config_;
  std::vector<TrackedObstacle> tracks_;
  std::vector<Blob> blobs_;
  std::vector<Vec2> points_;               // map-frame return of each beam (valid where hit_)
  std::vector<std::uint8_t> hit_;
  std::vector<std::uint8_t> moving_beams_;
  std::vector<std::int64_t> beam_tracks_;
  std::vector<int> blob_track_;            // per blob: the track index it went to
  std::vector<std::uint8_t> track_taken_;  // per track: matched in this update
  struct Pair {
    double distance;
    int track, blob;
  };
  std::vector<Pair> pairs_;
  std::vector<PastScan> past_;             // ring of the last free_space_scans scans
  std::size_t past_count_ = 0, past_next_ = 0;
  double last_time_ = 0.0;
  bool has_time_ = false;
  std::int64_t next_id_ = 0;
};

}  // namespace fhdrl
