// Issue 15 §3: any gap the robot's footprint fits through with 5 cm to spare on each side must be
// passable, with both controllers. The waffle_pi's box is 0.306 m wide, so a 0.41 m gap has 5 cm a
// side; the family here is doors of 0.50, 0.55 and 0.60 m in a wall between two rooms, and
// corridors of 0.50 and 0.60 m with a right-angle bend.
#include <fhdrl/exploration/controller_factory.hpp>
#include <fhdrl/exploration/explorable_area.hpp>
#include <fhdrl/exploration/trial.hpp>

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "exploration/world_builder.hpp"
#include "test_paths.hpp"

namespace fhdrl {
namespace {

using test::make_world;

std::string weights_path() {
  if (const char* w = std::getenv("FHDRL_TD3_WEIGHTS")) return w;
  return default_weights_path(test::data_dir());
}

// Two 3 x 4 m rooms; the wall between them (x = 2.9..3.1) has one door of `door` metres at y = 2.
OccupancyGrid door_world(double door) {
  return make_world(6.0, 4.0, {{2.9, 0.0, 3.1, 2.0 - door / 2}, {2.9, 2.0 + door / 2, 3.1, 4.0}});
}

// A room (0..3 x 0..6) and, through an opening `width` metres wide, a corridor of that width that
// runs right and then turns up into a second room at the top right (y 3.8..6).
OccupancyGrid bend_world(double width) {
  const double top = 1.0 + width, leg = 6.0 - width;
  return make_world(7.0, 6.0,
                    {{3.0, 0.0, 3.2, 1.0}, {3.0, top, 3.2, 6.0},  // the room's right wall, opening y 1.0..top
                     {3.2, top, leg, 3.8},                        // above the corridor
                     {6.0, 0.0, 7.0, 3.8},                        // right of the vertical leg (x leg..6.0)
                     {3.2, 0.0, 7.0, 1.0}});                      // below the corridor (y 1.0..top)
}

void expect_explored(const OccupancyGrid& world, const std::string& controller, const std::string& what) {
  ExplorationConfig config;
  config.loop.time_limit_s = 1500.0;
  config.loop.time_limit_per_m2_s = 0.0;
  config.selector = "nf";
  const Pose2 start{1.0, 2.0, 0.0};
  ExplorationTrial trial(world, config, start, 1, make_controller(controller, config, controller == "td3" ? weights_path() : ""));
  const TrialResult& r = trial.run();
  EXPECT_TRUE(r.completed) << what << ", " << controller << ": " << to_string(r.end_reason) << " at " << r.exploration_rate << " %";
  EXPECT_GE(r.exploration_rate, 97.0) << what << ", " << controller;
  EXPECT_EQ(r.collisions, 0) << what << ", " << controller;
}

void expect_far_room_counts(const OccupancyGrid& world, const Vec2& far) {
  // The ground truth's explorable area must include the far room, or the test would prove nothing.
  const ExplorableArea area(world, {1.0, 2.0, 0.0}, InflationConfig{});
  ASSERT_TRUE(area.mask()[world.geometry.index(world.geometry.cell_of(far))]);
}

TEST(NarrowPassages, DoorsFromHalfAMetreArePassableWithTheClassicalController) {
  for (const double door : {0.50, 0.55, 0.60}) {
    expect_far_room_counts(door_world(door), {4.5, 2.0});
    expect_explored(door_world(door), "classical", "door " + std::to_string(door));
  }
}

TEST(NarrowPassages, DoorsFromHalfAMetreArePassableWithTheTd3Controller) {
  // The policy alone stalls at the 0.50 and 0.55 m doors (goals_exhausted at 86 %): its filter's
  // disc has 3 cm a side there and the policy steers to a few centimetres. The classical
  // controller takes over where the filter keeps refusing it (td3_controller.handover_after_s).
  for (const double door : {0.50, 0.55, 0.60}) expect_explored(door_world(door), "td3", "door " + std::to_string(door));
}

// The corridor's frontier is shorter than frontier.min_size_m (0.75 m); it is kept because it spans a
// passage (frontier.min_passage_m, 0.5 m). In the bend, the plan keeps the turn clearance
// (planner.turn_clearance_m) on the inside: before it cut the inner corner 0.23 m from it, and the
// classical controller could not turn there (goals_exhausted at 75 %).
TEST(NarrowPassages, ACorridorWithABendIsPassableWithBothControllers) {
  for (const double width : {0.50, 0.60}) {
    const OccupancyGrid world = bend_world(width);
    expect_far_room_counts(world, {6.5, 5.0});
    for (const std::string controller : {"classical", "td3"})
      expect_explored(world, controller, "bent corridor " + std::to_string(width));
  }
}

}  // namespace
}  // namespace fhdrl
