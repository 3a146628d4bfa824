#include <fhdrl/control/moving_obstacle_tracker.hpp>
#include <fhdrl/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace fhdrl {

void MovingObstacleTrackerConfig::validate() const {
  require(std::isfinite(segment_gap) && segment_gap > 0.0, "tracker.segment_gap", "> 0 metres", segment_gap);
  require(std::isfinite(max_blob_width) && max_blob_width > 0.0, "tracker.max_blob_width", "> 0 metres",
          max_blob_width);
  require(min_blob_beams >= 1, "tracker.min_blob_beams", ">= 1", min_blob_beams);
  require(std::isfinite(occlusion_step) && occlusion_step >= 0.0, "tracker.occlusion_step", ">= 0 metres",
          occlusion_step);
  require(std::isfinite(gate) && gate > 0.0, "tracker.gate", "> 0 metres", gate);
  require(std::isfinite(max_speed) && max_speed > 0.0, "tracker.max_speed", "> 0 m/s", max_speed);
  require(velocity_window >= 2 && velocity_window <= kMaxVelocityWindow, "tracker.velocity_window",
          "in [2, " + std::to_string(kMaxVelocityWindow) + "] scans", velocity_window);
  require(std::isfinite(min_speed) && min_speed >= 0.0, "tracker.min_speed", ">= 0 m/s", min_speed);
  require(min_age >= 2, "tracker.min_age", ">= 2 scans (a velocity needs two)", min_age);
  require(max_missed >= 0, "tracker.max_missed", ">= 0 scans", max_missed);
  require(free_space_scans >= 0 && free_space_scans <= 64, "tracker.free_space_scans", "in [0, 64]",
          free_space_scans);
  require(std::isfinite(free_margin) && free_margin >= 0.0, "tracker.free_margin", ">= 0 metres", free_margin);
  require(std::isfinite(min_radius) && min_radius > 0.0, "tracker.min_radius", "> 0 metres", min_radius);
}

namespace {

const MovingObstacleTrackerConfig& validated(const MovingObstacleTrackerConfig& c) {
  c.validate();
  return c;
}

// Appends a centre to the track's ring and refits the velocity over the window.
void record(TrackedObstacle& t, const Vec2& centre, double time, int window) {
  t.centres[static_cast<std::size_t>(t.age % kMaxVelocityWindow)] = centre;
  t.times[static_cast<std::size_t>(t.age % kMaxVelocityWindow)] = time;
  ++t.age;
  t.position = centre;
  const int n = std::min(t.age, window);
  if (n < 2) {
    t.velocity = Vec2(0.0, 0.0);
    return;
  }
  double mean_t = 0.0;
  Vec2 mean_p(0.0, 0.0);
  for (int k = t.age - n; k < t.age; ++k) {
    mean_t += t.times[static_cast<std::size_t>(k % kMaxVelocityWindow)];
    mean_p += t.centres[static_cast<std::size_t>(k % kMaxVelocityWindow)];
  }
  mean_t /= n;
  mean_p /= n;
  double stt = 0.0;
  Vec2 stp(0.0, 0.0);
  for (int k = t.age - n; k < t.age; ++k) {
    const double dt = t.times[static_cast<std::size_t>(k % kMaxVelocityWindow)] - mean_t;
    stt += dt * dt;
    stp += dt * (t.centres[static_cast<std::size_t>(k % kMaxVelocityWindow)] - mean_p);
  }
  t.velocity = stt > 1e-12 ? Vec2(stp / stt) : Vec2(0.0, 0.0);
}

}  // namespace

MovingObstacleTracker::MovingObstacleTracker(const MovingObstacleTrackerConfig& config)
    : config_(validated(config)), past_(static_cast<std::size_t>(config_.free_space_scans)) {}

void MovingObstacleTracker::reset() {
  tracks_.clear();
  blobs_.clear();
  moving_beams_.clear();
  beam_tracks_.clear();
  has_time_ = false;
  next_id_ = 0;
  past_count_ = past_next_ = 0;
}

bool MovingObstacleTracker::is_moving(const TrackedObstacle& t) const {
  return t.age >= config_.min_age && t.velocity.norm() >= config_.min_speed &&
         (t.seen_through || config_.free_space_scans == 0);
}

bool MovingObstacleTracker::seen_free(const Vec2& point) const {
  for (std::size_t k = 0; k < past_count_; ++k) {
    const PastScan& p = past_[k];
    const Vec2 d = point - p.sensor.position();
    const double distance = d.norm();
    if (p.ranges.empty() || distance > p.range_max) continue;
    const double bearing = wrap_angle(std::atan2(d.y(), d.x()) - p.sensor.yaw - p.angle_min);
    const auto n = static_cast<long>(p.ranges.size());
    long i = std::lround((bearing < 0.0 ? bearing + 2.0 * M_PI : bearing) / p.angle_increment);
    const bool full_turn = n * p.angle_increment > 2.0 * M_PI - 1.5 * p.angle_increment;
    if (i >= n) {
      if (!full_turn) continue;  // outside that scan's field of view
      i %= n;
    }
    // The beam through the point and both its neighbours must have gone beyond it (no return within
    // range_max counts, and so does a dropout's missing reading): one beam alone may be a dropout,
    // or graze the edge of what is there.
    const auto beyond = [&](long j) {
      const float r = p.ranges[static_cast<std::size_t>((j + n) % n)];
      return !LaserScan::is_hit(r) || r > distance + config_.free_margin;
    };
    const bool left = (i == 0 && !full_turn) || beyond(i - 1);  // a partial scan's edge has no neighbour
    const bool right = (i + 1 == n && !full_turn) || beyond(i + 1);
    if (beyond(i) && left && right) return true;
  }
  return false;
}

void MovingObstacleTracker::remember(const LaserScan& scan, const Pose2& sensor_pose) {
  if (past_.empty() || scan.size() == 0 || !(scan.angle_increment > 0.0)) return;
  PastScan& p = past_[past_next_];
  p.sensor = sensor_pose;
  p.angle_min = scan.angle_min;
  p.angle_increment = scan.angle_increment;
  p.range_max = scan.range_max;
  p.ranges.assign(scan.ranges.begin(), scan.ranges.end());
  past_next_ = (past_next_ + 1) % past_.size();
  past_count_ = std::min(past_count_ + 1, past_.size());
}

void MovingObstacleTracker::find_blobs(const LaserScan& scan, const Pose2& sensor) {
  const std::size_t n = scan.size();
  blobs_.clear();
  points_.resize(n);
  hit_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const float r = scan.ranges[i];
    hit_[i] = LaserScan::is_hit(r) && r >= scan.range_min;
    if (!hit_[i]) continue;
    const double a = sensor.yaw + scan.angle(i);
    points_[i] = Vec2(sensor.x + r * std::cos(a), sensor.y + r * std::sin(a));
  }
  if (n < 2) return;
  const auto prev = [n](std::size_t i) { return (i + n - 1) % n; };
  // A single missing return between two close ones is a dropout inside one object: fill it in
  // halfway, so that it neither splits the object nor ends a segment early.
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t before = prev(i), after = (i + 1) % n;
    if (hit_[i] || !hit_[before] || !hit_[after] || !LaserScan::is_hit(scan.ranges[after])) continue;
    if ((points_[after] - points_[before]).norm() > 2.0 * config_.segment_gap) continue;
    hit_[i] = 1;
    points_[i] = (points_[before] + points_[after]) / 2.0;
  }
  const auto linked = [&](std::size_t i) {  // beam i continues the segment of beam i - 1
    const std::size_t j = prev(i);
    return hit_[i] && hit_[j] && (points_[i] - points_[j]).norm() <= config_.segment_gap;
  };
  // Start the walk at a segment boundary, so that no segment is split at beam 0.
  std::size_t start = n;
  for (std::size_t i = 0; i < n && start == n; ++i)
    if (!linked(i)) start = i;
  if (start == n) return;  // one closed ring of returns around the robot: a wall, no blob

  const auto close = [&](std::size_t first, std::size_t count) {
    if (count < static_cast<std::size_t>(config_.min_blob_beams)) return;
    const std::size_t last = (first + count - 1) % n;
    const double width = (points_[last] - points_[first]).norm();
    if (width > config_.max_blob_width) return;
    // Something nearer right beside either end may hide the rest of a larger object.
    const std::size_t before = prev(first), after = (last + 1) % n;
    if (hit_[before] && scan.ranges[before] < scan.ranges[first] - config_.occlusion_step) return;
    if (hit_[after] && scan.ranges[after] < scan.ranges[last] - config_.occlusion_step) return;
    Vec2 mean(0.0, 0.0);
    for (std::size_t k = 0; k < count; ++k) mean += points_[(first + k) % n];
    mean /= static_cast<double>(count);
    // The returns lie on the near side: push the centre back along the ray by half the chord.
    const Vec2 ray = mean - Vec2(sensor.x, sensor.y);
    const double radius = std::max(config_.min_radius, width / 2.0);
    const Vec2 centre = ray.norm() > 1e-9 ? mean + ray.normalized() * (width / 2.0) : mean;
    blobs_.push_back({centre, radius, first, count});
  };
  std::size_t first = start, count = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = (start + k) % n;
    if (!hit_[i]) {
      if (count) close(first, count);
      count = 0;
    } else if (count && linked(i)) {
      ++count;
    } else {
      if (count) close(first, count);
      first = i;
      count = 1;
    }
  }
  if (count) close(first, count);
}

void MovingObstacleTracker::update(const LaserScan& scan, const Pose2& sensor_pose, double time) {
  find_blobs(scan, sensor_pose);
  const double dt = has_time_ ? time - last_time_ : 0.0;
  last_time_ = time;
  has_time_ = true;

  // Greedy nearest-pair association between predictions and blobs.
  pairs_.clear();
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    const Vec2 predicted = tracks_[t].position + tracks_[t].velocity * dt;
    for (std::size_t b = 0; b < blobs_.size(); ++b) {
      const double d = (blobs_[b].centre - predicted).norm();
      if (d <= config_.gate) pairs_.push_back({d, static_cast<int>(t), static_cast<int>(b)});
    }
  }
  std::sort(pairs_.begin(), pairs_.end(), [](const Pair& a, const Pair& b) {
    return a.distance != b.distance ? a.distance < b.distance : (a.track != b.track ? a.track < b.track : a.blob < b.blob);
  });
  blob_track_.assign(blobs_.size(), -1);
  track_taken_.assign(tracks_.size(), 0);
  for (const Pair& p : pairs_) {
    if (track_taken_[static_cast<std::size_t>(p.track)] || blob_track_[static_cast<std::size_t>(p.blob)] >= 0) continue;
    TrackedObstacle& t = tracks_[static_cast<std::size_t>(p.track)];
    const Blob& b = blobs_[static_cast<std::size_t>(p.blob)];
    const Vec2 measured = dt > 0.0 ? Vec2((b.centre - t.position) / dt) : Vec2(0.0, 0.0);
    if (measured.norm() > config_.max_speed) continue;
    track_taken_[static_cast<std::size_t>(p.track)] = 1;
    blob_track_[static_cast<std::size_t>(p.blob)] = p.track;
    record(t, b.centre, time, config_.velocity_window);
    t.radius = b.radius;
    t.missed = 0;
  }
  // Unmatched tracks coast on their prediction for a few scans; unmatched blobs start tracks.
  for (std::size_t t = 0; t < tracks_.size(); ++t)
    if (!track_taken_[t]) {
      tracks_[t].position += tracks_[t].velocity * dt;
      ++tracks_[t].missed;
    }
  for (std::size_t b = 0; b < blobs_.size(); ++b)
    if (blob_track_[b] < 0) {
      TrackedObstacle t;
      record(t, blobs_[b].centre, time, config_.velocity_window);
      t.radius = blobs_[b].radius;
      t.id = next_id_++;
      blob_track_[b] = static_cast<int>(tracks_.size());
      tracks_.push_back(t);
    }
  // Free-space evidence from the scans before this one, then this scan joins them.
  for (TrackedObstacle& t : tracks_)
    if (!t.seen_through && t.missed == 0 && t.age >= 2) t.seen_through = seen_free(t.position);
  remember(scan, sensor_pose);
  moving_beams_.assign(scan.size(), 0);
  beam_tracks_.assign(scan.size(), -1);
  for (std::size_t b = 0; b < blobs_.size(); ++b) {
    const TrackedObstacle& track = tracks_[static_cast<std::size_t>(blob_track_[b])];
    const bool moving = is_moving(track);
    for (std::size_t k = 0; k < blobs_[b].count; ++k) {
      const std::size_t beam = (blobs_[b].first + k) % scan.size();
      moving_beams_[beam] = moving;
      beam_tracks_[beam] = track.id;
    }
  }
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(),
                               [&](const TrackedObstacle& t) { return t.missed > config_.max_missed; }),
                tracks_.end());
}

}  // namespace fhdrl
