// The localization error model: bounded, slowly drifting, seeded on its own stream, off by default.
#include "sim/sim_test_util.hpp"

#include <fhdrl/core/error.hpp>
#include <fhdrl/sim/simulation.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace fhdrl {
namespace {

SimConfig with_error(double xy, double yaw, double tau = 5.0) {
  SimConfig cfg;
  cfg.localization.error_xy_m = xy;
  cfg.localization.error_yaw_rad = yaw;
  cfg.localization.correlation_time_s = tau;
  return cfg;
}

Twist wander(int k) { return {0.2, k % 800 < 400 ? 0.4 : -0.4}; }

TEST(Localization, OffByDefaultTheEstimateIsTheTruth) {
  const OccupancyGrid grid = test::room(100, 100);
  SimConfig cfg;
  EXPECT_FALSE(cfg.localization.enabled());
  Simulation sim(grid, cfg, {2.5, 2.5, 0.3}, 7);
  for (int k = 0; k < 500; ++k) {
    sim.step(wander(k));
    ASSERT_EQ(sim.estimated_pose().x, sim.pose().x);
    ASSERT_EQ(sim.estimated_pose().y, sim.pose().y);
    ASSERT_EQ(sim.estimated_pose().yaw, sim.pose().yaw);
    ASSERT_EQ(sim.estimated_sensor_pose().x, sim.sensor_pose().x);
  }
}

TEST(Localization, ErrorStaysWithinItsBoundsAndDriftsSlowly) {
  const OccupancyGrid grid = test::room(100, 100);
  const double xy = 0.05, yaw = 2.0 * M_PI / 180.0;
  Simulation sim(grid, with_error(xy, yaw), {2.5, 2.5, 0.0}, 3);
  double max_xy = 0.0, max_yaw = 0.0, sum_xy = 0.0, max_jump = 0.0;
  Vec2 last = sim.estimated_pose().position() - sim.pose().position();
  const int steps = 30000;  // 300 s, 60 correlation times
  for (int k = 0; k < steps; ++k) {
    sim.step(wander(k));
    const Vec2 e = sim.estimated_pose().position() - sim.pose().position();
    const double ey = std::abs(wrap_angle(sim.estimated_pose().yaw - sim.pose().yaw));
    ASSERT_LE(e.norm(), xy + 1e-9) << k;
    ASSERT_LE(ey, yaw + 1e-9) << k;
    max_xy = std::max(max_xy, e.norm());
    max_yaw = std::max(max_yaw, ey);
    sum_xy += e.norm();
    max_jump = std::max(max_jump, (e - last).norm());
    last = e;
  }
  // It uses its range: the bound is reached (clamped) and the mean is a couple of centimetres.
  EXPECT_GT(max_xy, 0.9 * xy);
  EXPECT_GT(max_yaw, 0.9 * yaw);
  EXPECT_GT(sum_xy / steps, 0.01);
  EXPECT_LT(sum_xy / steps, 0.045);
  // Slow drift: per 10 ms step the error moves by 1.6 mm stddev per axis (tau 5 s); 1 cm is > 6 sigma.
  EXPECT_LT(max_jump, 0.01);
}

std::vector<double> trace(const SimConfig& cfg, std::uint64_t seed, bool estimate) {
  const OccupancyGrid grid = test::room(100, 100);
  Simulation sim(grid, cfg, {2.5, 2.5, 0.0}, seed);
  std::vector<double> out;
  for (int k = 0; k < 2000; ++k) {
    sim.step(wander(k));
    const Pose2 p = estimate ? sim.estimated_pose() : sim.pose();
    out.insert(out.end(), {p.x, p.y, p.yaw});
    if (sim.scan_ready())
      for (float r : sim.last_scan().ranges) out.push_back(std::isnan(r) ? -1.0 : r);  // NaN != NaN
  }
  return out;
}

TEST(Localization, SeededOnItsOwnStream) {
  SimConfig lidar_noise;  // the lidar draws noise too: its stream must not shift
  lidar_noise.lidar.noise_stddev = 0.02;
  lidar_noise.lidar.dropout = 0.05;
  SimConfig on = lidar_noise;
  on.localization = with_error(0.05, 0.035).localization;
  EXPECT_EQ(trace(on, 4, true), trace(on, 4, true)) << "same seed, same estimate";
  EXPECT_NE(trace(on, 4, true), trace(on, 5, true)) << "another seed, another estimate";
  EXPECT_EQ(trace(on, 4, false), trace(lidar_noise, 4, false))
      << "the truth and the scans do not depend on whether the error is on";
}

TEST(Localization, ValidatesItsFields) {
  EXPECT_THROW(with_error(-0.01, 0.0).validate(), ParameterError);
  EXPECT_THROW(with_error(0.05, std::nan("")).validate(), ParameterError);
  EXPECT_THROW(with_error(0.05, 0.03, 0.0).validate(), ParameterError);
  EXPECT_NO_THROW(with_error(0.05, 0.03).validate());
}

}  // namespace
}  // namespace fhdrl
