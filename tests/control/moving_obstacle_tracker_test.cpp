#include <fhdrl/control/moving_obstacle_tracker.hpp>
#include <fhdrl/core/error.hpp>

#include "control/synthetic_scan.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace fhdrl {
namespace {

using test::Circle;
using test::Segment;
using test::World;
using test::cast;

int count_moving(const MovingObstacleTracker& tracker) {
  int n = 0;
  for (const TrackedObstacle& t : tracker.tracks()) n += tracker.is_moving(t) ? 1 : 0;
  return n;
}

// The crossing scene of several tests: a static robot at the origin facing +x, a long wall along
// x = 3 (|y| <= 3; only |y| <= 3 tan(acos(3 / 3.5)) ~ 1.8 is within range), and a 0.3 m diameter
// cylinder 2 m ahead whose centre is (2, -0.2 + 0.2 t): 0.2 m/s to the left.
constexpr double kRadius = 0.15;
Vec2 crossing_centre(double t) { return {2.0, -0.2 + 0.2 * t}; }
World crossing_world(double t, bool with_cylinder = true) {
  World w;
  if (with_cylinder) w.circles.push_back({crossing_centre(t), kRadius});
  w.segments.push_back({Vec2(3.0, -3.0), Vec2(3.0, 3.0)});
  return w;
}

TEST(MovingObstacleTracker, TracksACylinderCrossingInFrontOfAWall) {
  MovingObstacleTracker tracker;
  const Pose2 robot{0.0, 0.0, 0.0};
  std::vector<int> hit_by;
  for (int k = 0; k <= 10; ++k) {  // scans every 0.2 s for 2 s
    const double t = 0.2 * k;
    tracker.update(cast(crossing_world(t), robot, &hit_by), robot, t);
    // Free-space evidence: the cylinder moves 0.2 * 0.2 = 0.04 m per scan, so a beam that now
    // points at its centre missed it in a scan j scans ago only once 0.04 j > 0.15, i.e. j >= 4.
    // Up to the 4th scan (k = 3, j <= 3: 0.12 m) every such beam still hit the cylinder; by the
    // 6th (k = 5, j = 5: 0.2 m, beyond the radius with margin) one has seen through to the wall.
    if (k <= 3) {
      EXPECT_EQ(count_moving(tracker), 0) << "scan " << k;
    } else if (k >= 5) {
      EXPECT_EQ(count_moving(tracker), 1) << "scan " << k;
    }
  }
  // The wall is far wider than max_blob_width: the cylinder is the only track, seen in all 11 scans.
  ASSERT_EQ(tracker.tracks().size(), 1u);
  const TrackedObstacle& track = tracker.tracks()[0];
  EXPECT_TRUE(tracker.is_moving(track));
  EXPECT_TRUE(track.seen_through);
  EXPECT_EQ(track.age, 11);
  EXPECT_EQ(track.missed, 0);
  // Along the motion the fit is close. Across it (the range direction) the centre's depth jumps
  // as the blob gains or loses an edge beam: at 2 m beams are 2 * pi / 180 = 0.035 m apart, and
  // the chord between the outermost returns (which sets the push-back from the returns to the
  // centre) falls short of the diameter by up to that much, so the depth errs by up to about
  // e = 0.035 / 2 ~ 0.018 m either way. Errors of +-e with the sign of (t - mean t) over the
  // 5-scan window bias the least-squares slope by e * sum|dt| / sum dt^2 = e * 1.2 / 0.4 = 3 e
  // ~ 0.053 m/s (dt = -0.4, -0.2, 0, 0.2, 0.4 s), hence 0.06 there.
  EXPECT_NEAR(track.velocity.x(), 0.0, 0.06);
  EXPECT_NEAR(track.velocity.y(), 0.2, 0.03);
  EXPECT_NEAR(track.velocity.norm(), 0.2, 0.03);
  EXPECT_LT((track.position - crossing_centre(2.0)).norm(), 0.06);  // (2.0, 0.2)
  // Half the chord between the outermost returns: at most the true radius, at least min_radius.
  EXPECT_GE(track.radius, 0.1);
  EXPECT_LE(track.radius, kRadius + 1e-6);
  // The beams of the last scan marked moving are exactly those that hit the cylinder (object 0).
  const std::vector<std::uint8_t>& marked = tracker.moving_beams();
  ASSERT_EQ(marked.size(), 360u);
  int on_cylinder = 0;
  for (std::size_t i = 0; i < 360; ++i) {
    EXPECT_EQ(marked[i] != 0, hit_by[i] == 0) << "beam " << i;
    on_cylinder += hit_by[i] == 0 ? 1 : 0;
  }
  // The cylinder spans 2 asin(0.15 / 2.01) ~ 8.6 deg: about 8 or 9 beams.
  EXPECT_GE(on_cylinder, 7);
  EXPECT_LE(on_cylinder, 10);
}

TEST(MovingObstacleTracker, HeadOnApproachNeedsFreeSpaceBeyondTheMargin) {
  // The cylinder comes straight at a static robot: centre (2.3 - 0.5 t, 0), scans every 0.2 s,
  // nothing behind it. At scan k its centre is 2.3 - 0.1 k away; the scan j scans earlier saw the
  // cylinder's front along the axis at 2.3 - 0.1 (k - j) - 0.15, which is 0.1 j - 0.15 beyond
  // that point: more than free_margin 0.15 only for j >= 4 (j = 3 is exactly at it), more than 0
  // already for j = 2. (The centre estimate errs by ~0.02 m in depth.)
  const Pose2 robot{0.0, 0.0, 0.0};
  const auto first_moving_scan = [&](const MovingObstacleTrackerConfig& config) {
    MovingObstacleTracker tracker(config);
    for (int k = 0; k <= 10; ++k) {
      World world;
      world.circles.push_back({Vec2(2.3 - 0.1 * k, 0.0), kRadius});
      tracker.update(cast(world, robot), robot, 0.2 * k);
      if (count_moving(tracker) > 0) return k;
    }
    return -1;
  };
  const int with_margin = first_moving_scan(MovingObstacleTrackerConfig{});
  EXPECT_GE(with_margin, 3);
  EXPECT_LE(with_margin, 5);
  MovingObstacleTrackerConfig no_margin;
  no_margin.free_margin = 0.0;
  EXPECT_EQ(first_moving_scan(no_margin), 2);  // j = 2 and min_age 3 both first hold at k = 2
}

TEST(MovingObstacleTracker, StandingCylinderIsTrackedButNotMoving) {
  // Static robot: every scan is the same, so the fitted velocity is zero.
  MovingObstacleTracker tracker;
  const Pose2 robot{0.0, 0.0, 0.0};
  World world = crossing_world(0.0, false);
  world.circles.push_back({Vec2(2.0, 0.0), kRadius});
  for (int k = 0; k <= 10; ++k) tracker.update(cast(world, robot), robot, 0.2 * k);
  ASSERT_EQ(tracker.tracks().size(), 1u);
  const TrackedObstacle& track = tracker.tracks()[0];
  EXPECT_EQ(track.age, 11);
  EXPECT_LT(track.velocity.norm(), 1e-9);
  EXPECT_FALSE(track.seen_through);  // every beam towards its centre ends on the cylinder
  EXPECT_FALSE(tracker.is_moving(track));
  for (std::uint8_t m : tracker.moving_beams()) EXPECT_EQ(m, 0);

  // A robot driving past a standing cylinder at 0.26 m/s sees its blob shift with the viewpoint,
  // but it never counts as moving.
  MovingObstacleTracker passing;
  World pillar;
  pillar.circles.push_back({Vec2(1.5, 0.5), kRadius});
  int tracked_scans = 0;
  for (int k = 0; k <= 60; ++k) {
    const double t = 0.2 * k;
    const Pose2 pose{-1.0 + 0.26 * t, 0.0, 0.0};
    passing.update(cast(pillar, pose), pose, t);
    tracked_scans += passing.tracks().empty() ? 0 : 1;
    EXPECT_EQ(count_moving(passing), 0) << "t = " << t;
  }
  EXPECT_GT(tracked_scans, 30);  // it was a track for most of the drive
}

// Lidar dropouts: one missing return inside the cylinder (its middle beam reads no return in
// every scan) neither splits it into two blobs nor stops it being tracked as moving.
TEST(MovingObstacleTracker, ADroppedBeamInsideABlobDoesNotSplitIt) {
  MovingObstacleTracker tracker;
  const Pose2 robot{0.0, 0.0, 0.0};
  for (int k = 0; k <= 10; ++k) {
    const double t = 0.2 * k;
    std::vector<int> hit_by;
    LaserScan scan = cast(crossing_world(t), robot, &hit_by);
    std::vector<std::size_t> on_cylinder;
    for (std::size_t i = 0; i < 360; ++i)
      if (hit_by[i] == 0) on_cylinder.push_back(i);
    ASSERT_GE(on_cylinder.size(), 5u);
    scan.ranges[on_cylinder[on_cylinder.size() / 2]] = LaserScan::kNoHit;
    tracker.update(scan, robot, t);
  }
  ASSERT_EQ(count_moving(tracker), 1);
  for (const TrackedObstacle& t : tracker.tracks())
    if (tracker.is_moving(t)) {
      EXPECT_NEAR(t.velocity.y(), 0.2, 0.03);
      EXPECT_LT((t.position - crossing_centre(2.0)).norm(), 0.06);
    }
  // Two halves of a 0.3 m cylinder are each narrower than a blob may be; had they been split, the
  // tracker would hold two tracks near the cylinder.
  int near_cylinder = 0;
  for (const TrackedObstacle& t : tracker.tracks()) near_cylinder += (t.position - crossing_centre(2.0)).norm() < 0.3;
  EXPECT_EQ(near_cylinder, 1);
}

// Free-space evidence needs the beam through a point and both its neighbours to pass it: a
// standing pillar whose centre beam dropped out in one earlier scan was not seen through.
TEST(MovingObstacleTracker, ASingleDroppedBeamIsNoFreeSpaceEvidence) {
  MovingObstacleTracker tracker;
  const Pose2 robot{0.0, 0.0, 0.0};
  World world;
  world.circles.push_back({Vec2(2.0, 0.0), kRadius});  // straight ahead: beam 0 through its centre
  for (int k = 0; k <= 10; ++k) {
    LaserScan scan = cast(world, robot);
    ASSERT_TRUE(LaserScan::is_hit(scan.ranges[0]));
    if (k == 1) scan.ranges[0] = LaserScan::kNoHit;  // a dropout exactly towards the centre
    tracker.update(scan, robot, 0.2 * k);
  }
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_FALSE(tracker.tracks()[0].seen_through);
  EXPECT_FALSE(tracker.is_moving(tracker.tracks()[0]));
}

TEST(MovingObstacleTracker, OnlySegmentsNarrowerThanMaxBlobWidthBecomeTracks) {
  const Pose2 robot{0.0, 0.0, 0.0};
  const auto tracks_of = [&](const World& world) {
    MovingObstacleTracker tracker;
    for (int k = 0; k < 3; ++k) tracker.update(cast(world, robot), robot, 0.2 * k);
    return tracker.tracks().size();
  };
  World long_wall;  // 4 m long, 1 m ahead: all of it is within range (ends at sqrt(1 + 4) = 2.24 m)
  long_wall.segments.push_back({Vec2(1.0, -2.0), Vec2(1.0, 2.0)});
  EXPECT_EQ(tracks_of(long_wall), 0u);
  World board;  // 0.8 m > max_blob_width 0.5
  board.segments.push_back({Vec2(1.5, -0.4), Vec2(1.5, 0.4)});
  EXPECT_EQ(tracks_of(board), 0u);
  World box;  // 0.4 m < 0.5: a blob (2 atan(0.2 / 1.5) ~ 15 beams)
  box.segments.push_back({Vec2(1.5, -0.2), Vec2(1.5, 0.2)});
  EXPECT_EQ(tracks_of(box), 1u);
}

TEST(MovingObstacleTracker, WallEndSeenFromADrivingRobotIsNotMoving) {
  // A 0.1 m thick, 3 m long wall whose tip (1.5, 0.6) faces the robot, running away at 45 deg;
  // the robot drives along y = 0 from x = -1 at 0.26 m/s (passing 0.6 m from the tip). The tip's
  // blob slides along the wall with the viewpoint, so it looks like a moving object, but no beam
  // ever passes through its centre.
  World world;
  const Vec2 tip(1.5, 0.6);
  world.add_wall(tip, tip + 3.0 * Vec2(std::cos(M_PI / 4), std::sin(M_PI / 4)), 0.1);
  const auto drive = [&](const MovingObstacleTrackerConfig& config) {
    MovingObstacleTracker tracker(config);
    int moving_scans = 0, tracked_scans = 0;
    for (int k = 0; k <= 60; ++k) {
      const double t = 0.2 * k;
      const Pose2 pose{-1.0 + 0.26 * t, 0.0, 0.0};
      tracker.update(cast(world, pose), pose, t);
      moving_scans += count_moving(tracker) > 0 ? 1 : 0;
      tracked_scans += tracker.tracks().empty() ? 0 : 1;
    }
    return std::make_pair(moving_scans, tracked_scans);
  };
  const auto with_evidence = drive(MovingObstacleTrackerConfig{});
  EXPECT_EQ(with_evidence.first, 0);
  EXPECT_GT(with_evidence.second, 0);  // the wall end is a blob at all, so the test means something
  // Without the free-space test the same blob passes as a moving obstacle.
  MovingObstacleTrackerConfig no_evidence;
  no_evidence.free_space_scans = 0;
  EXPECT_GT(drive(no_evidence).first, 0);
}

TEST(MovingObstacleTracker, CoastsOnItsPredictionForMaxMissedScans) {
  MovingObstacleTracker tracker;  // max_missed 2
  const Pose2 robot{0.0, 0.0, 0.0};
  for (int k = 0; k <= 10; ++k) tracker.update(cast(crossing_world(0.2 * k), robot), robot, 0.2 * k);
  ASSERT_EQ(tracker.tracks().size(), 1u);
  const TrackedObstacle before = tracker.tracks()[0];
  ASSERT_TRUE(tracker.is_moving(before));

  // Hidden for two scans: the track stays, moved by velocity * 0.2 s per scan.
  tracker.update(cast(crossing_world(2.2, false), robot), robot, 2.2);
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_EQ(tracker.tracks()[0].missed, 1);
  EXPECT_EQ(tracker.tracks()[0].age, 11);
  EXPECT_LT((tracker.tracks()[0].position - (before.position + 0.2 * before.velocity)).norm(), 1e-12);
  for (std::uint8_t m : tracker.moving_beams()) EXPECT_EQ(m, 0);
  tracker.update(cast(crossing_world(2.4, false), robot), robot, 2.4);
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_EQ(tracker.tracks()[0].missed, 2);
  EXPECT_LT((tracker.tracks()[0].position - (before.position + 0.4 * before.velocity)).norm(), 1e-12);

  // Back where the prediction put it: the same track takes it up again.
  tracker.update(cast(crossing_world(2.6), robot), robot, 2.6);
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_EQ(tracker.tracks()[0].id, before.id);
  EXPECT_EQ(tracker.tracks()[0].missed, 0);
  EXPECT_EQ(tracker.tracks()[0].age, 12);
  EXPECT_TRUE(tracker.is_moving(tracker.tracks()[0]));

  // Hidden for three scans: dropped on the third (missed 3 > max_missed 2).
  for (double t : {2.8, 3.0}) {
    tracker.update(cast(crossing_world(t, false), robot), robot, t);
    EXPECT_EQ(tracker.tracks().size(), 1u);
  }
  tracker.update(cast(crossing_world(3.2, false), robot), robot, 3.2);
  EXPECT_TRUE(tracker.tracks().empty());
}

TEST(MovingObstacleTracker, ResetForgetsTracksAndFreeSpaceEvidence) {
  MovingObstacleTracker tracker;
  const Pose2 robot{0.0, 0.0, 0.0};
  for (int k = 0; k <= 10; ++k) tracker.update(cast(crossing_world(0.2 * k), robot), robot, 0.2 * k);
  ASSERT_EQ(count_moving(tracker), 1);
  ASSERT_GT(tracker.tracks()[0].velocity.norm(), 0.1);

  tracker.reset();
  EXPECT_TRUE(tracker.tracks().empty());
  EXPECT_TRUE(tracker.moving_beams().empty());

  // A new episode whose clock starts again at 0: the first scan only starts a track.
  tracker.update(cast(crossing_world(0.0), robot), robot, 0.0);
  ASSERT_EQ(tracker.tracks().size(), 1u);
  const TrackedObstacle& first = tracker.tracks()[0];
  EXPECT_EQ(first.age, 1);
  EXPECT_EQ(first.id, 0);  // ids restart
  EXPECT_EQ(first.velocity.x(), 0.0);
  EXPECT_EQ(first.velocity.y(), 0.0);
  EXPECT_FALSE(first.seen_through);
  EXPECT_FALSE(tracker.is_moving(first));

  // The scans before the reset are forgotten too. Had they been kept, the 2nd scan (the cylinder
  // back at y = -0.2 + 0.04 = -0.16) would already have evidence from them: the last 8 of them
  // saw the cylinder at y = -0.08 .. 0.2, 0.08 m or more away, and more than the 0.15 m radius
  // in six of them. From its own scans the new track has none while they are less than 4 scans
  // apart (see TracksACylinderCrossingInFrontOfAWall), so it is not moving before its 5th scan.
  for (int k = 1; k <= 3; ++k) {
    tracker.update(cast(crossing_world(0.2 * k), robot), robot, 0.2 * k);
    ASSERT_EQ(tracker.tracks().size(), 1u);
    EXPECT_FALSE(tracker.is_moving(tracker.tracks()[0])) << "scan " << k;
  }
  for (int k = 4; k <= 10; ++k) tracker.update(cast(crossing_world(0.2 * k), robot), robot, 0.2 * k);
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_TRUE(tracker.is_moving(tracker.tracks()[0]));
  EXPECT_EQ(tracker.tracks()[0].age, 11);
  EXPECT_NEAR(tracker.tracks()[0].velocity.y(), 0.2, 0.03);
}

// Constructing with the changed config throws ParameterError whose field and message name `field`.
void expect_rejected(const std::function<void(MovingObstacleTrackerConfig&)>& change, const std::string& field) {
  MovingObstacleTrackerConfig config;
  change(config);
  try {
    MovingObstacleTracker tracker(config);
    ADD_FAILURE() << field << " was accepted";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), field);
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(MovingObstacleTracker, ConfigValidationNamesTheField) {
  EXPECT_NO_THROW(MovingObstacleTracker{});
  expect_rejected([](auto& c) { c.velocity_window = 1; }, "tracker.velocity_window");
  expect_rejected([](auto& c) { c.velocity_window = kMaxVelocityWindow + 1; }, "tracker.velocity_window");
  expect_rejected([](auto& c) { c.min_age = 1; }, "tracker.min_age");
  expect_rejected([](auto& c) { c.gate = -0.1; }, "tracker.gate");
  expect_rejected([](auto& c) { c.gate = std::nan(""); }, "tracker.gate");
  expect_rejected([](auto& c) { c.segment_gap = 0.0; }, "tracker.segment_gap");
  expect_rejected([](auto& c) { c.max_missed = -1; }, "tracker.max_missed");
  expect_rejected([](auto& c) { c.free_space_scans = 65; }, "tracker.free_space_scans");
  expect_rejected([](auto& c) { c.min_radius = 0.0; }, "tracker.min_radius");
  // The bounds themselves are accepted.
  MovingObstacleTrackerConfig edge;
  edge.velocity_window = kMaxVelocityWindow;
  edge.min_age = 2;
  edge.free_space_scans = 0;
  EXPECT_NO_THROW(MovingObstacleTracker{edge});
}

}  // namespace
}  // namespace fhdrl
