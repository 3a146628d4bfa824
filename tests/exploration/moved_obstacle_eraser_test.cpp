#include <fhdrl/core/error.hpp>
#include <fhdrl/exploration/moved_obstacle_eraser.hpp>
#include <fhdrl/mapping/mapper.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <vector>

namespace fhdrl {
namespace {

constexpr double kPi = 3.14159265358979323846;
const GridGeometry kGeometry{120, 120, 0.05, {0.0, 0.0}};  // 6 x 6 m
const Pose2 kSensor{1.0, 3.0, 0.0};

struct Disc {
  Vec2 centre;
  double radius;
};

// 360 beams all round from kSensor: each returns the nearest of the discs, and of the wall x = wall_x
// when one is given; beams in the `blind` bearing interval (radians) return NaN (not usable).
LaserScan scan_of(const std::vector<Disc>& discs, std::optional<double> wall_x = std::nullopt,
                  std::optional<std::pair<double, double>> blind = std::nullopt) {
  LaserScan scan;
  scan.angle_min = -kPi;
  scan.angle_increment = 2.0 * kPi / 360.0;
  scan.range_max = 3.5;
  scan.ranges.assign(360, LaserScan::kNoHit);
  for (std::size_t i = 0; i < 360; ++i) {
    const double a = scan.angle(i);
    if (blind && a > blind->first && a < blind->second) {
      scan.ranges[i] = std::numeric_limits<float>::quiet_NaN();
      continue;
    }
    const Vec2 d(std::cos(a), std::sin(a));
    double best = scan.range_max + 1.0;
    for (const Disc& disc : discs) {
      const Vec2 oc = kSensor.position() - disc.centre;
      const double b = oc.dot(d), c = oc.squaredNorm() - disc.radius * disc.radius, q = b * b - c;
      if (q >= 0.0 && -b - std::sqrt(q) > 0.0) best = std::min(best, -b - std::sqrt(q));
    }
    if (wall_x && d.x() > 1e-9) best = std::min(best, (*wall_x - kSensor.x) / d.x());
    if (best <= scan.range_max) scan.ranges[i] = static_cast<float>(best);
  }
  return scan;
}

struct Rig {
  MapperConfig mapping;
  std::unique_ptr<Mapper> mapper = make_mapper("logodds", kGeometry, mapping);
  MovedObstacleEraser eraser{kGeometry, mapping, MovedObstacleEraserConfig{}};

  void see(const LaserScan& scan, double t) {
    eraser.observe(scan, kSensor, t, *mapper);
    mapper->integrate(scan, kSensor);
  }
  int occupied_near(const Vec2& p, double r) const {
    int n = 0;
    for (std::size_t i = 0; i < kGeometry.size(); ++i)
      if (mapper->grid().data[i] == OccupancyGrid::kOccupied && (kGeometry.center(kGeometry.cell(i)) - p).norm() < r) ++n;
    return n;
  }
};

// Keeps only the beams that hit a disc: after the first scan nothing but the disc is seen, so no
// later beam clears the cells it marked on its way.
LaserScan only_hits(LaserScan s) {
  for (float& r : s.ranges)
    if (!std::isfinite(r)) r = std::numeric_limits<float>::quiet_NaN();
  return s;
}

// Bearing of `p` from kSensor, radians.
double bearing_of(const Vec2& p) { return std::atan2(p.y() - kSensor.y, p.x() - kSensor.x); }

// A 0.3 m disc walks at 0.2 m/s across the lidar's view at 2 m. After the first scan only the
// beams that hit the disc, and those toward where it was first seen, give a reading: nothing
// clears the cells it marked on its way, but the place it started from is seen empty.
TEST(MovedObstacleEraser, TakesBackTheMarksOfATrackThatMoves) {
  Rig rig;
  const Vec2 first(3.0, 2.4), halfway(3.0, 2.68);
  const double b = bearing_of(first), spread = 0.1;  // the disc spans +-0.072 rad there
  double t = 0.0;
  for (int k = 0; k <= 20; ++k, t += 0.2) {
    const LaserScan s = scan_of({{first + Vec2(0.0, 0.04 * k), 0.15}});
    LaserScan seen = only_hits(s);
    for (std::size_t i = 0; i < s.size(); ++i)
      if (std::abs(s.angle(i) - b) < spread) seen.ranges[i] = s.ranges[i];
    rig.see(k == 0 ? s : seen, t);
  }
  t -= 0.2;
  ASSERT_EQ(rig.occupied_near(first, 0.1), 0) << "the beams through its first place cleared it";
  ASSERT_GT(rig.occupied_near(halfway, 0.12), 0) << "its marks halfway are still on the map (nothing cleared them)";
  EXPECT_GT(rig.eraser.moving_marks(rig.mapper->grid()), 0);
  const auto back = rig.eraser.take_back(t, rig.mapper->grid());
  ASSERT_FALSE(back.empty());
  for (const auto& [c, state] : back)
    EXPECT_EQ(state, CellState::Free) << "the first scan saw every cell on its way free, and that is what it was before";
  rig.mapper->reset_cells(back);
  EXPECT_EQ(rig.occupied_near(halfway, 0.12), 0);
  EXPECT_GT(rig.occupied_near(first + Vec2(0.0, 0.8), 0.2), 0) << "where it is now (hit this scan) stays";
  EXPECT_TRUE(rig.eraser.take_back(t, rig.mapper->grid()).empty()) << "each cell is returned once";
  EXPECT_TRUE(rig.eraser.saw_motion());
}

// A blob the tracker sees moving (its centre slides 0.03 m a scan along x = 3) whose first place
// keeps returning: clutter whose visible part wanders with the viewpoint, not a thing that moved.
// The same scans with that place seen empty are motion.
bool saw_motion_in_sliding_blob(bool first_place_returns, bool& tracker_saw_it_moving) {
  Rig rig;
  const std::vector<Disc> start = {{{3.0, 2.0}, 0.03}, {{3.0, 2.06}, 0.03}};
  const double lo = bearing_of({3.0, 1.95}), hi = bearing_of({3.0, 2.11});  // the first place's beams
  tracker_saw_it_moving = false;
  double t = 0.0;
  for (int k = 0; k <= 20; ++k, t += 0.2) {
    std::vector<Disc> discs = {{{3.0, 2.0 + 0.03 * k}, 0.03}, {{3.0, 2.06 + 0.03 * k}, 0.03}};
    // Once the blob is more than segment_gap (0.15 m) from its first place, that place is a
    // separate piece (or empty); until then the beams there that miss the blob read nothing.
    const bool apart = 1.97 + 0.03 * k - 2.09 > 0.16;
    if (apart && first_place_returns) discs.insert(discs.end(), start.begin(), start.end());
    LaserScan s = scan_of(discs);
    for (std::size_t i = 0; i < s.size(); ++i)
      if (k > 0 && !apart && s.angle(i) > lo && s.angle(i) < hi && !std::isfinite(s.ranges[i]))
        s.ranges[i] = std::numeric_limits<float>::quiet_NaN();
    rig.see(s, t);
    for (const TrackedObstacle& track : rig.eraser.tracker().tracks())
      if (rig.eraser.tracker().is_moving(track) && track.position.y() > 2.3 && track.age > 10)
        tracker_saw_it_moving = true;
  }
  return rig.eraser.saw_motion();
}

TEST(MovedObstacleEraser, ABlobWhoseFirstPlaceStillReturnsHasNotMoved) {
  bool tracked_moving = false;
  EXPECT_FALSE(saw_motion_in_sliding_blob(true, tracked_moving));
  ASSERT_TRUE(tracked_moving) << "the tracker's own test passes: only the first place tells";
  EXPECT_TRUE(saw_motion_in_sliding_blob(false, tracked_moving));
  ASSERT_TRUE(tracked_moving);
}

TEST(MovedObstacleEraser, KeepsAStandingBlobAndWalls) {
  Rig rig;
  double t = 0.0;
  for (int k = 0; k <= 40; ++k, t += 0.2) rig.see(scan_of({{{3.0, 2.4}, 0.15}}, 5.0), t);
  EXPECT_GT(rig.occupied_near({3.0, 2.4}, 0.25), 0);
  EXPECT_TRUE(rig.eraser.take_back(t + 10.0, rig.mapper->grid()).empty()) << "nothing moved: a table leg stays";
  EXPECT_EQ(rig.eraser.moving_marks(rig.mapper->grid()), 0);
  EXPECT_FALSE(rig.eraser.saw_motion());
  EXPECT_TRUE(rig.eraser.take_back_unchecked(rig.mapper->grid()).empty()) << "no motion seen: no final check";
}

TEST(MovedObstacleEraser, AHitInFirmlyFreeSpaceIsTakenBackToFree) {
  Rig rig;
  double t = 0.0;
  // Something is seen moving first (the rule holds only in a world with moving things).
  for (int k = 0; k <= 20; ++k, t += 0.2) rig.see(scan_of({{Vec2(3.0, 1.0 + 0.04 * k), 0.15}}), t);
  ASSERT_TRUE(rig.eraser.saw_motion());
  // Six scans see free space up to the wall at x = 5 (every cell on the way saturates after five).
  for (int k = 0; k < 6; ++k, t += 0.2) rig.see(scan_of({}, 5.0), t);
  // Something wide (2 m: no blob, a wall-like return) stands at x = 3 for one scan, then is gone
  // from a view that no longer covers it.
  const LaserScan with_panel = scan_of({}, 3.0);
  // Three hits turn a cell at the lower clamp occupied (-2.0 + 3 x 0.85 > 0).
  for (int k = 0; k < 3; ++k, t += 0.2) rig.see(with_panel, t);
  const Cell panel = kGeometry.cell_of({3.0 + 1e-3, 3.0});
  ASSERT_EQ(rig.mapper->grid().at(panel), OccupancyGrid::kOccupied);
  EXPECT_TRUE(rig.eraser.take_back(t, rig.mapper->grid()).empty()) << "hit 0.2 s ago: not yet";
  const auto back = rig.eraser.take_back(t + 1.0, rig.mapper->grid());
  ASSERT_FALSE(back.empty());
  bool found = false;
  for (const auto& [c, state] : back) {
    EXPECT_EQ(state, CellState::Free);
    found = found || c == panel;
  }
  EXPECT_TRUE(found);
  rig.mapper->reset_cells(back);
  EXPECT_EQ(rig.mapper->grid().at(panel), OccupancyGrid::kFree);
  // Seen again now, at one miss of evidence: the mark is a wall's and stays.
  rig.see(with_panel, t + 1.2);
  ASSERT_EQ(rig.mapper->grid().at(panel), OccupancyGrid::kOccupied);
  EXPECT_TRUE(rig.eraser.take_back(t + 5.0, rig.mapper->grid()).empty());
  EXPECT_EQ(rig.mapper->grid().at(panel), OccupancyGrid::kOccupied);
}

TEST(MovedObstacleEraser, FinalCheckSetsBackSmallPiecesOnce) {
  Rig rig;
  double t = 0.0;
  // Motion first (so the final check runs at all), then a standing disc and a wall.
  for (int k = 0; k <= 40; ++k, t += 0.2) rig.see(scan_of({{Vec2(3.0, 2.0 + 0.04 * k), 0.15}}), t);
  for (int k = 0; k < 10; ++k, t += 0.2) rig.see(scan_of({{{2.0, 4.0}, 0.1}}, 5.0), t);
  rig.mapper->reset_cells(rig.eraser.take_back(t + 5.0, rig.mapper->grid()));
  ASSERT_GT(rig.occupied_near({2.0, 4.0}, 0.2), 0);
  const auto back = rig.eraser.take_back_unchecked(rig.mapper->grid());
  ASSERT_FALSE(back.empty());
  for (const auto& [c, state] : back)
    EXPECT_LT((kGeometry.center(c) - Vec2(2.0, 4.0)).norm(), 0.2) << "only the small piece, never the wall at x = 5";
  rig.mapper->reset_cells(back);
  EXPECT_EQ(rig.occupied_near({2.0, 4.0}, 0.2), 0);
  // The robot looks again: the disc is there, and this time it stays.
  for (int k = 0; k < 3; ++k, t += 0.2) rig.see(scan_of({{{2.0, 4.0}, 0.1}}, 5.0), t);
  EXPECT_GT(rig.occupied_near({2.0, 4.0}, 0.2), 0);
  EXPECT_TRUE(rig.eraser.take_back_unchecked(rig.mapper->grid()).empty()) << "checked once";
}

TEST(MovedObstacleEraser, DisabledDoesNothingAndConfigIsValidated) {
  MovedObstacleEraserConfig off;
  off.enabled = false;
  auto mapper = make_mapper("logodds", kGeometry, {});
  MovedObstacleEraser eraser(kGeometry, {}, off);
  for (int k = 0; k <= 20; ++k) {
    const LaserScan s = scan_of({{Vec2(3.0, 2.0 + 0.04 * k), 0.15}});
    eraser.observe(s, kSensor, 0.2 * k, *mapper);
    mapper->integrate(s, kSensor);
  }
  EXPECT_TRUE(eraser.take_back(100.0, mapper->grid()).empty());
  EXPECT_EQ(eraser.moving_marks(mapper->grid()), 0);
  MovedObstacleEraserConfig bad;
  bad.forget_after_s = -1.0;
  EXPECT_THROW(bad.validate(), ParameterError);
  bad.forget_after_s = std::nan("");
  EXPECT_THROW(bad.validate(), ParameterError);
}

}  // namespace
}  // namespace fhdrl
