// The exploration controller factory's TD3 controller, and the shipped policy driving a corridor
// through it (split from the navigation-env tests when NavEnv moved to fhdrl::learning).
#include <fhdrl/control/td3_controller.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/exploration/controller_factory.hpp>
#include <fhdrl/nn/mlp_io.hpp>
#include <fhdrl/planning/inflation.hpp>
#include <fhdrl/sim/simulation.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "test_paths.hpp"

namespace fhdrl {
namespace {

TEST(ControllerFactory, BuildsTheTd3ControllerFromAWeightsFile) {
  Mlp tiny({28, 8, 2}, {Activation::relu(), Activation::tanh()});
  const std::string path = ::testing::TempDir() + "/factory_td3.safetensors";
  save_mlp(tiny, path, PolicyObservation().metadata());
  const ExplorationConfig config;
  EXPECT_EQ(make_controller("td3", config, path)->name(), "td3_policy");
  EXPECT_THROW(make_controller("td3", config, ::testing::TempDir() + "/none.safetensors"), FileError);
  EXPECT_THROW(make_controller("dwa", config), ParameterError);
  const auto names = controller_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "td3"), names.end());
  EXPECT_EQ(default_weights_path("/a/data"), "/a/weights/td3_actor.safetensors");
}

// The shipped policy on a straight 1.3 m wide corridor: reaches a goal 3 m ahead without touching
// a wall and without circling (the known failure of trained TD3 navigators).
TEST(Td3Policy, DrivesAlongACorridorWithoutCollision) {
  std::string weights;
  if (const char* w = std::getenv("FHDRL_TD3_WEIGHTS")) weights = w;
  else weights = default_weights_path(test::data_dir());
  if (weights.empty() || !std::filesystem::exists(weights)) GTEST_SKIP() << "no shipped TD3 weights at " << weights;

  GridGeometry g;
  g.width = 110;  // 5.5 m
  g.height = 26;  // 1.3 m, walls included
  OccupancyGrid grid(g, OccupancyGrid::kFree);
  for (int x = 0; x < g.width; ++x) grid.at({x, 0}) = grid.at({x, g.height - 1}) = OccupancyGrid::kOccupied;
  for (int y = 0; y < g.height; ++y) grid.at({0, y}) = grid.at({g.width - 1, y}) = OccupancyGrid::kOccupied;
  const ExplorationConfig config;
  const Costmap costmap = inflate(grid, config.inflation);
  SimConfig sim_config;
  const Pose2 start{0.6, 0.65, 0.0};
  Simulation sim(grid, sim_config, start, 1);
  auto controller = make_controller("td3", config, weights);
  const Vec2 goal(3.6, 0.65);
  controller->set_path({start.position(), goal});

  const double dt = 0.05;
  const int substeps = static_cast<int>(std::lround(dt * sim_config.physics_hz));
  double turned = 0.0;
  bool reached = false;
  for (int tick = 0; tick < 600 && !reached; ++tick) {  // at most 30 s of sim time
    const ControlInput in{sim.pose(), sim.velocity(), &costmap, &sim.last_scan(), dt, sim.time()};
    const ControlOutput out = controller->compute(in);
    if (out.status == ControlOutput::Status::GoalReached) {
      reached = true;
      break;
    }
    const double yaw_before = sim.pose().yaw;
    for (int k = 0; k < substeps; ++k) sim.step(out.command);
    turned += std::abs(wrap_angle(sim.pose().yaw - yaw_before));
  }
  EXPECT_TRUE(reached) << "stopped at " << sim.pose().x << ", " << sim.pose().y << " after " << sim.time() << " s";
  // 3 m at 0.26 m/s takes 11.5 s: a bound of 30 s of sim time leaves room for weaving, not circling.
  EXPECT_LT(sim.time(), 30.0);
  EXPECT_EQ(sim.collisions(), 0);
  EXPECT_LT(turned, 2.0 * M_PI) << "the policy circles";
  EXPECT_NEAR(sim.pose().y, 0.65, 0.4);
}

}  // namespace
}  // namespace fhdrl

namespace fhdrl {
namespace {

TEST(ControllerFactory, KindsRoundTripThroughTheirNames) {
  for (const std::string& name : controller_names()) EXPECT_EQ(to_string(parse_controller_kind(name)), name);
  try {
    parse_controller_kind("dwa", "--controller");
    FAIL() << "an unknown controller must be refused";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("--controller"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("classical, td3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fhdrl
