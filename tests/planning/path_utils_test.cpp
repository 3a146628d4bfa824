#include <fhdrl/core/error.hpp>
#include <fhdrl/planning/astar.hpp>
#include <fhdrl/planning/path_utils.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace fhdrl {
namespace {

// '.' free, '#' lethal, 'I' inscribed, '?' unknown, 'h' 200; first row is the top.
Costmap costmap_from_rows(const std::vector<std::string>& rows, double res = 0.1) {
  GridGeometry g{static_cast<int>(rows.front().size()), static_cast<int>(rows.size()), res, {0.0, 0.0}};
  Costmap cm(g, Costmap::kFreeSpace);
  for (int r = 0; r < g.height; ++r)
    for (int x = 0; x < g.width; ++x) {
      const char ch = rows[r][x];
      cm.at({x, g.height - 1 - r}) = ch == '#'   ? Costmap::kLethal
                                     : ch == 'I' ? Costmap::kInscribed
                                     : ch == '?' ? Costmap::kNoInformation
                                     : ch == 'h' ? 200
                                                 : 0;
    }
  return cm;
}

TEST(PathUtils, LengthOfPolyline) {
  EXPECT_EQ(path_length({}), 0.0);
  EXPECT_EQ(path_length({Vec2(1, 1)}), 0.0);
  EXPECT_NEAR(path_length({Vec2(0, 0), Vec2(3, 4), Vec2(3, 5)}), 6.0, 1e-12);
}

TEST(PathUtils, SegmentClearIsASupercover) {
  const Costmap cm = costmap_from_rows({
      "....",
      ".#..",
      "..#.",
      "....",
  });
  // Centre of (0,0) to centre of (3,3) runs through the corners between (1,1),(2,1),(1,2),(2,2):
  // (2,1) is lethal, so the diagonal is not clear even though it never enters its interior at a corner.
  EXPECT_FALSE(segment_clear(cm, Vec2(0.05, 0.05), Vec2(0.35, 0.35)));
  EXPECT_TRUE(segment_clear(cm, Vec2(0.05, 0.05), Vec2(0.35, 0.05)));
  EXPECT_FALSE(segment_clear(cm, Vec2(0.05, 0.25), Vec2(0.35, 0.25)));  // through (1,2)
  EXPECT_FALSE(segment_clear(cm, Vec2(0.05, 0.05), Vec2(0.45, 0.05)));  // leaves the grid
  EXPECT_TRUE(segment_clear(cm, Vec2(0.05, 0.25), Vec2(0.35, 0.25), 255));
  // Both corner neighbours free: (0,3)->(1,2)? (1,2) is lethal; use (2,3)->(3,2) whose corner cells are free.
  EXPECT_TRUE(segment_clear(cm, Vec2(0.25, 0.35), Vec2(0.35, 0.25)));
}

TEST(PathUtils, SimplifyCutsCornersOnlyWithLineOfSight) {
  const Path l{Vec2(0.05, 0.05), Vec2(0.15, 0.05), Vec2(0.25, 0.05), Vec2(0.25, 0.15), Vec2(0.25, 0.25)};
  const Costmap open(GridGeometry{4, 4, 0.1, {0.0, 0.0}}, 0);
  const Path s = simplify_path(l, open);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s.front(), l.front());
  EXPECT_EQ(s.back(), l.back());

  Costmap walled = open;
  walled.at({1, 1}) = Costmap::kLethal;  // inside the L's corner
  const Path k = simplify_path(l, walled);
  for (std::size_t i = 1; i < k.size(); ++i) EXPECT_TRUE(segment_clear(walled, k[i - 1], k[i]));
  EXPECT_GT(k.size(), 2u);
  EXPECT_EQ(k.back(), l.back());

  // A cost limit keeps the shortcut out of an expensive band.
  Costmap band = open;
  band.at({1, 1}) = 200;
  EXPECT_EQ(simplify_path(l, band).size(), 2u);
  EXPECT_GT(simplify_path(l, band, 100).size(), 2u);
}

TEST(PathUtils, SimplifiedAStarPathStaysCollisionFree) {
  const Costmap cm = costmap_from_rows({
      "..............",
      "..####........",
      ".....#....#...",
      ".....#....#...",
      "..........#...",
      "######....###.",
      "..............",
  });
  AStarPlanner planner;
  const PlanResult r = planner.plan(cm, Cell{0, 0}, Cell{13, 6});
  ASSERT_TRUE(r.ok());
  const Path s = simplify_path(r.path, cm);
  ASSERT_GE(s.size(), 2u);
  EXPECT_LT(s.size(), r.path.size());
  EXPECT_EQ(s.front(), r.path.front());
  EXPECT_EQ(s.back(), r.path.back());
  for (std::size_t i = 1; i < s.size(); ++i) EXPECT_TRUE(segment_clear(cm, s[i - 1], s[i])) << i;
  EXPECT_LE(path_length(s), r.length_m + 1e-12);
}

TEST(PathUtils, ResampleAtSpacingKeepsEnds) {
  const Path p{Vec2(0, 0), Vec2(0.5, 0), Vec2(0.5, 0.5)};
  const Path r = resample_path(p, 0.3);
  // Arc lengths 0, 0.3, 0.6, 0.9, then the end at 1.0.
  ASSERT_EQ(r.size(), 5u);
  EXPECT_NEAR(r[1].x(), 0.3, 1e-12);
  EXPECT_NEAR(r[2].x(), 0.5, 1e-12);
  EXPECT_NEAR(r[2].y(), 0.1, 1e-12);
  EXPECT_NEAR(r[3].y(), 0.4, 1e-12);
  EXPECT_EQ(r.back(), p.back());
  const Path exact = resample_path({Vec2(0, 0), Vec2(1, 0)}, 0.25);
  EXPECT_EQ(exact.size(), 5u);  // no near-duplicate end point
  EXPECT_THROW(resample_path(p, 0.0), ParameterError);
}

TEST(PathUtils, PathBlockedByInscribedOrLethalNotUnknown) {
  Costmap cm(GridGeometry{5, 1, 0.1, {0.0, 0.0}}, 0);
  const std::vector<Cell> cells{{0, 0}, {1, 0}, {2, 0}, {3, 0}, {4, 0}};
  EXPECT_FALSE(path_blocked(cells, cm));
  cm.at({3, 0}) = Costmap::kNoInformation;
  EXPECT_FALSE(path_blocked(cells, cm));
  cm.at({1, 0}) = Costmap::kInscribed;
  EXPECT_TRUE(path_blocked(cells, cm));
  EXPECT_FALSE(path_blocked(cells, cm, 2));  // already driven past it
  cm.at({4, 0}) = Costmap::kLethal;
  EXPECT_TRUE(path_blocked(cells, cm, 2));
  EXPECT_TRUE(path_blocked({{5, 0}}, cm));
}

TEST(PathUtils, NearestIndexRespectsSearchWindow) {
  // A path that comes back past its start: the search window keeps the match on the current leg.
  const Path p{Vec2(0, 0), Vec2(1, 0), Vec2(2, 0), Vec2(2, 1), Vec2(1, 0.1), Vec2(0, 0.1)};
  EXPECT_EQ(nearest_path_index(p, Vec2(1.0, 0.06)), 4u);
  EXPECT_EQ(nearest_path_index(p, Vec2(1.0, 0.06), 0, 3), 1u);
  EXPECT_EQ(nearest_path_index(p, Vec2(0.0, 0.0), 3), 5u);
}

TEST(PathUtils, CarrotWalksArcLengthFromProjection) {
  const Path p{Vec2(0, 0), Vec2(1, 0), Vec2(1, 1)};
  const CarrotPoint c = carrot_point(p, Vec2(0.5, 0.1), 0.8);
  EXPECT_FALSE(c.at_end);
  EXPECT_EQ(c.segment, 1u);
  EXPECT_NEAR(c.point.x(), 1.0, 1e-12);
  EXPECT_NEAR(c.point.y(), 0.3, 1e-12);
  const CarrotPoint near = carrot_point(p, Vec2(0.5, -0.2), 0.2);
  EXPECT_NEAR(near.point.x(), 0.7, 1e-12);
  EXPECT_NEAR(near.point.y(), 0.0, 1e-12);
  const CarrotPoint end = carrot_point(p, Vec2(0.5, 0.0), 5.0);
  EXPECT_TRUE(end.at_end);
  EXPECT_EQ(end.point, p.back());
  EXPECT_NEAR(remaining_length(p, Vec2(0.5, 0.1)), 1.5, 1e-12);
  const PathProjection proj = project_onto_path(p, Vec2(1.3, 0.4));
  EXPECT_EQ(proj.segment, 1u);
  EXPECT_NEAR(proj.t, 0.4, 1e-12);
  EXPECT_NEAR(proj.distance, 0.3, 1e-12);
}

}  // namespace
}  // namespace fhdrl
