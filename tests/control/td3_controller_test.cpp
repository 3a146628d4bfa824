#include <fhdrl/control/controller.hpp>
#include <fhdrl/control/policy_observation.hpp>
#include <fhdrl/control/td3_controller.hpp>
#include <fhdrl/core/ascii_grid.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/nn/mlp_io.hpp>
#include <fhdrl/planning/path_utils.hpp>

#include "control/control_test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

namespace fhdrl {
namespace {

LaserScan empty_scan() {
  LaserScan s;
  s.angle_min = 0.0;
  s.angle_increment = 2.0 * M_PI / 360.0;
  s.ranges.assign(360, LaserScan::kNoHit);
  return s;
}

TEST(PolicyObservation, MinPoolsBeamsIntoSectorsCentredOnTheHeading) {
  PolicyObservation builder;  // 24 sectors of 15 deg, sector 0 covers [-7.5, 7.5) deg
  LaserScan scan = empty_scan();
  scan.ranges[7] = 3.0f;     // 7 deg -> sector 0
  scan.ranges[8] = 2.0f;     // 8 deg -> sector 1
  scan.ranges[10] = 1.75f;   // sector 1, the smaller of the two
  scan.ranges[352] = 0.7f;   // -8 deg -> sector 23 (right of the heading)
  scan.ranges[100] = 10.0f;  // beyond range_max: clipped to 1
  float out[24];
  builder.pool_scan(scan, out);
  EXPECT_FLOAT_EQ(out[0], 3.0f / 3.5f);
  EXPECT_FLOAT_EQ(out[1], 1.75f / 3.5f);
  EXPECT_FLOAT_EQ(out[23], 0.2f);
  EXPECT_FLOAT_EQ(out[7], 1.0f);  // 100 deg -> sector 7
  for (int k : {2, 3, 6, 8, 12, 22}) EXPECT_FLOAT_EQ(out[k], 1.0f) << k;
}

TEST(PolicyObservation, PoolsAScanWithFewerBeamsByAngle) {
  PolicyObservationConfig c;
  c.sectors = 4;  // 90 deg sectors centred on 0, 90, 180, 270 deg
  PolicyObservation builder(c);
  LaserScan scan;
  scan.angle_min = -M_PI;  // beams at -180, -90, 0, 90 deg
  scan.angle_increment = M_PI / 2.0;
  scan.ranges = {0.35f, 1.75f, LaserScan::kNoHit, 3.5f};
  float out[4];
  builder.pool_scan(scan, out);
  EXPECT_FLOAT_EQ(out[0], 1.0f);   // 0 deg: no return
  EXPECT_FLOAT_EQ(out[1], 1.0f);   // 90 deg: 3.5 / 3.5
  EXPECT_FLOAT_EQ(out[2], 0.1f);   // 180 deg
  EXPECT_FLOAT_EQ(out[3], 0.5f);   // 270 deg = -90 deg
}

TEST(PolicyObservation, GoalAndPreviousCommandEncoding) {
  PolicyObservation builder;
  const LaserScan scan = empty_scan();
  float obs[28];
  // Facing +y at (1, 1): a goal at (0, 1) lies 1 m to the robot's left (REP-103: +pi/2).
  builder.build(scan, Pose2{1.0, 1.0, M_PI / 2}, Vec2(0.0, 1.0), Twist{0.13, -0.91}, obs);
  EXPECT_FLOAT_EQ(obs[24], 0.2f);  // 1 m / 5 m
  EXPECT_NEAR(obs[25], 0.5f, 1e-6);
  EXPECT_FLOAT_EQ(obs[26], 0.5f);   // 0.13 / 0.26
  EXPECT_FLOAT_EQ(obs[27], -0.5f);  // -0.91 / 1.82
  // A goal to the right is negative; beyond 5 m the distance saturates at 1.
  builder.build(scan, Pose2{0.0, 0.0, 0.0}, Vec2(6.0, -6.0), Twist{}, obs);
  EXPECT_FLOAT_EQ(obs[24], 1.0f);
  EXPECT_NEAR(obs[25], -0.25f, 1e-6);
}

TEST(PolicyObservation, ClosingRateIsTheApproachPerBuildInClosingScales) {
  PolicyObservationConfig c;
  c.closing_rate = true;  // closing_scale 0.1 m: 0.05 m nearer reads 0.5
  PolicyObservation builder(c);
  ASSERT_EQ(builder.obs_dim(), 52);
  LaserScan scan = empty_scan();
  scan.ranges[0] = 2.0f;     // sector 0
  scan.ranges[90] = 1.0f;    // sector 6
  scan.ranges[180] = 1.0f;   // sector 12
  float obs[52];
  builder.build(scan, Pose2{}, Vec2(1.0, 0.0), Twist{}, obs);
  for (int k = 0; k < 24; ++k) EXPECT_FLOAT_EQ(obs[28 + k], 0.0f) << "first build: no history, sector " << k;
  scan.ranges[0] = 1.95f;   // 5 cm nearer
  scan.ranges[90] = 0.5f;   // 50 cm nearer: clipped to 1
  scan.ranges[180] = 1.02f; // 2 cm further: -0.2
  builder.build(scan, Pose2{}, Vec2(1.0, 0.0), Twist{}, obs);
  EXPECT_NEAR(obs[28 + 0], 0.5f, 1e-5);
  EXPECT_FLOAT_EQ(obs[28 + 6], 1.0f);
  EXPECT_NEAR(obs[28 + 12], -0.2f, 1e-5);
  EXPECT_FLOAT_EQ(obs[28 + 3], 0.0f);  // no return before or after
  // The goal and command slots keep their places.
  EXPECT_FLOAT_EQ(obs[24], 0.2f);
  builder.build(scan, Pose2{}, Vec2(1.0, 0.0), Twist{}, obs);
  EXPECT_FLOAT_EQ(obs[28 + 0], 0.0f);  // the same scan again: nothing moved
  scan.ranges[0] = 1.0f;
  builder.reset_history();
  builder.build(scan, Pose2{}, Vec2(1.0, 0.0), Twist{}, obs);
  EXPECT_FLOAT_EQ(obs[28 + 0], 0.0f);  // after a reset the jump is not a closing rate
}

TEST(PolicyObservation, CommandToActionInvertsActionToCommand) {
  PolicyObservationConfig reversing;
  reversing.max_reverse_v = 0.13;
  for (const PolicyObservationConfig& c : {PolicyObservationConfig{}, reversing}) {
    const PolicyObservation builder(c);
    for (const float a0 : {-1.0f, -0.5f, 0.0f, 0.3f, 1.0f})
      for (const float a1 : {-1.0f, 0.25f, 1.0f}) {
        const float action[2] = {a0, a1};
        float back[2];
        builder.command_to_action(builder.action_to_command(action), back);
        EXPECT_NEAR(back[0], a0, 1e-6) << a0 << " " << c.max_reverse_v;
        EXPECT_NEAR(back[1], a1, 1e-6);
      }
    // Beyond the limits it clamps: 1 m/s forward is a0 = 1; reversing where the policy cannot is a0 = -1 (stop).
    float a[2];
    builder.command_to_action(Twist{1.0, -9.0}, a);
    EXPECT_FLOAT_EQ(a[0], 1.0f);
    EXPECT_FLOAT_EQ(a[1], -1.0f);
  }
  float a[2];
  PolicyObservation().command_to_action(Twist{-0.2, 0.0}, a);
  EXPECT_FLOAT_EQ(a[0], -1.0f);  // (a0 + 1) / 2 * 0.26 = 0: the forward-only policy's stop
}

TEST(PolicyObservation, ReverseActionScaling) {
  PolicyObservationConfig c;
  c.max_reverse_v = 0.1;
  PolicyObservation builder(c);
  const float full[2] = {1.0f, 0.0f}, stop[2] = {0.0f, 0.0f}, back[2] = {-1.0f, 0.5f}, half_back[2] = {-0.5f, 0.0f};
  EXPECT_DOUBLE_EQ(builder.action_to_command(full).v, 0.26);
  EXPECT_DOUBLE_EQ(builder.action_to_command(stop).v, 0.0);  // a0 = 0 stops (forward-only: half speed)
  EXPECT_DOUBLE_EQ(builder.action_to_command(back).v, -0.1);
  EXPECT_NEAR(builder.action_to_command(back).omega, 0.91, 1e-7);
  EXPECT_NEAR(builder.action_to_command(half_back).v, -0.05, 1e-7);
  // The previous command may now be negative: -0.1 / 0.26.
  float obs[28];
  builder.build(empty_scan(), Pose2{}, Vec2(1.0, 0.0), Twist{-0.1, 0.0}, obs);
  EXPECT_NEAR(obs[26], -0.1f / 0.26f, 1e-6);
  const auto meta = builder.metadata();
  EXPECT_EQ(meta.at(kActionMaxReverseVKey), "0.1");
  EXPECT_DOUBLE_EQ(observation_config_from_metadata(meta, "r.safetensors").max_reverse_v, 0.1);
  // A forward-only controller refuses a reversing actor (the action scaling differs).
  EXPECT_THROW(PolicyObservation().check_metadata(meta, "r.safetensors"), FormatError);
  c.max_reverse_v = -0.1;
  EXPECT_THROW(PolicyObservation{c}, ParameterError);
}

TEST(PolicyObservation, TurningOnTheSpotIsNoClosingRate) {
  PolicyObservationConfig c;
  c.closing_rate = true;
  PolicyObservation builder(c);
  // A world seen from the same point: walls at 1 m on the left half of the turn, 2 m on the right,
  // with some structure. After a 40 deg turn to the left the same world appears 40 beams clockwise.
  auto world_scan = [](int turn_deg) {
    LaserScan s = empty_scan();
    for (int i = 0; i < 360; ++i) {
      const int world_deg = (i + turn_deg) % 360;
      s.ranges[static_cast<std::size_t>(i)] = world_deg < 180 ? 1.0f + 0.002f * world_deg : 2.0f;
    }
    return s;
  };
  float obs[52];
  builder.build(world_scan(0), Pose2{0.0, 0.0, 0.0}, Vec2(1.0, 0.0), Twist{}, obs);
  builder.build(world_scan(40), Pose2{0.0, 0.0, 40.0 * M_PI / 180.0}, Vec2(1.0, 0.0), Twist{}, obs);
  for (int k = 0; k < 24; ++k) EXPECT_NEAR(obs[28 + k], 0.0f, 1e-5) << "sector " << k;
  // Without the yaw the same pair of scans would read as walls jumping by up to a metre.
  SectorClosing raw(24, 3.5);
  float m[24];
  raw.update(world_scan(0), 0.0, m);
  raw.update(world_scan(40), 0.0, m);
  float largest = 0.0f;
  for (const float v : m) largest = std::max(largest, std::abs(v));
  EXPECT_GT(largest, 0.5f);
}

TEST(PolicyObservation, ConfigIsReadBackFromTheMetadata) {
  PolicyObservationConfig c;
  c.sectors = 36;
  c.range_max = 3.0;
  c.closing_rate = true;
  c.closing_scale = 0.08;
  const auto meta = PolicyObservation(c).metadata();
  const PolicyObservationConfig back = observation_config_from_metadata(meta, "w.safetensors");
  EXPECT_EQ(back.sectors, 36);
  EXPECT_DOUBLE_EQ(back.range_max, 3.0);
  EXPECT_DOUBLE_EQ(back.goal_distance_max, 5.0);
  EXPECT_TRUE(back.closing_rate);
  EXPECT_DOUBLE_EQ(back.closing_scale, 0.08);
  EXPECT_NO_THROW(PolicyObservation(back).check_metadata(meta, "w.safetensors"));

  // A file from before the closing rate existed reads as without it.
  auto old = PolicyObservation().metadata();
  old.erase(kObsClosingRateKey);
  EXPECT_FALSE(observation_config_from_metadata(old, "old.safetensors").closing_rate);
  EXPECT_NO_THROW(PolicyObservation().check_metadata(old, "old.safetensors"));

  auto bad = meta;
  bad[kObsSectorsKey] = "twelve";
  try {
    observation_config_from_metadata(bad, "w.safetensors");
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("fhdrl.obs.sectors"), std::string::npos) << e.what();
    EXPECT_EQ(e.path(), "w.safetensors");
  }
  bad = meta;
  bad[kObsClosingRateKey] = "yes";
  EXPECT_THROW(observation_config_from_metadata(bad, "w.safetensors"), FormatError);
  // A beam count that cannot fill the 36 sectors (0 was accepted) or is no whole number.
  for (const char* beams : {"0", "35", "360.5", "-360", "1e9"}) {
    bad = meta;
    bad[kObsBeamsKey] = beams;
    try {
      observation_config_from_metadata(bad, "w.safetensors");
      ADD_FAILURE() << "beams " << beams << " accepted";
    } catch (const FormatError& e) {
      EXPECT_NE(std::string(e.what()).find("fhdrl.obs.beams"), std::string::npos) << e.what();
    }
  }
  bad = meta;
  bad[kObsBeamsKey] = "36";
  EXPECT_NO_THROW(observation_config_from_metadata(bad, "w.safetensors"));
  bad = meta;
  bad.erase(kObsClosingScaleKey);
  EXPECT_THROW(observation_config_from_metadata(bad, "w.safetensors"), FormatError);
  bad = meta;
  bad[kObsRangeMaxKey] = "-1";
  EXPECT_THROW(observation_config_from_metadata(bad, "w.safetensors"), FormatError);
}

TEST(PolicyObservation, ActionScalingAndClipping) {
  PolicyObservation builder;
  const float a[2] = {-1.0f, 0.5f};
  Twist t = builder.action_to_command(a);
  EXPECT_DOUBLE_EQ(t.v, 0.0);
  EXPECT_NEAR(t.omega, 0.91, 1e-7);
  const float b[2] = {3.0f, -2.0f};
  t = builder.action_to_command(b);
  EXPECT_DOUBLE_EQ(t.v, 0.26);
  EXPECT_DOUBLE_EQ(t.omega, -1.82);
}

TEST(PolicyObservation, MetadataCheckNamesTheMismatchedKey) {
  PolicyObservation builder;
  auto meta = builder.metadata();
  EXPECT_NO_THROW(builder.check_metadata(meta, "a.safetensors"));
  meta[kObsSectorsKey] = "40";
  try {
    builder.check_metadata(meta, "a.safetensors");
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("fhdrl.obs.sectors"), std::string::npos) << e.what();
    EXPECT_EQ(e.path(), "a.safetensors");
  }
  meta = builder.metadata();
  meta.erase(kActionMaxOmegaKey);
  EXPECT_THROW(builder.check_metadata(meta, "a.safetensors"), FormatError);
}

// One tanh layer: a0 = tanh(5) (nearly full speed), a1 = tanh(3 * goal angle / pi).
Mlp steering_actor(int obs_dim = 28) {
  Mlp net({obs_dim, 2}, {Activation::tanh()});
  net.layer(0).bias(0) = 5.0f;
  if (obs_dim >= 26) net.layer(0).weight(1, 25) = 3.0f;
  return net;
}

std::string save_actor(const Mlp& net, const std::string& name, std::map<std::string, std::string> meta) {
  const std::string path = ::testing::TempDir() + "/" + name;
  save_mlp(net, path, std::move(meta));
  return path;
}

TEST(Td3Controller, LoadsAMatchingActorAndRefusesMismatches) {
  const auto meta = PolicyObservation().metadata();
  const std::string good = save_actor(steering_actor(), "td3_good.safetensors", meta);
  EXPECT_EQ(Td3Controller::from_file(good)->name(), "td3_policy");

  auto other = meta;
  other[kObsSectorsKey] = "40";
  const std::string bad_meta = save_actor(steering_actor(), "td3_bad_meta.safetensors", other);
  EXPECT_THROW(Td3Controller::from_file(bad_meta), FormatError);

  const std::string bare = save_actor(steering_actor(), "td3_bare.safetensors", {});
  EXPECT_THROW(Td3Controller::from_file(bare), FormatError);

  const std::string wrong_size = save_actor(steering_actor(30), "td3_wrong_size.safetensors", meta);
  try {
    Td3Controller::from_file(wrong_size);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_EQ(e.path(), wrong_size);
  }
  EXPECT_THROW(Td3Controller::from_file(::testing::TempDir() + "/missing.safetensors"), FileError);
}

TEST(Td3Controller, AdoptsTheObservationLayoutOfItsFile) {
  PolicyObservationConfig c;
  c.closing_rate = true;
  const std::string path =
      save_actor(steering_actor(52), "td3_closing.safetensors", PolicyObservation(c).metadata());
  // The default config says 28 inputs; the file's metadata says 52, and the file wins.
  const auto ctrl = Td3Controller::from_file(path);
  EXPECT_TRUE(ctrl->config().observation.closing_rate);
  ctrl->set_path({Vec2(0, 0), Vec2(0, 5)});
  LaserScan scan = empty_scan();
  ControlInput in;
  in.scan = &scan;
  in.pose = Pose2{0.0, 0.0, M_PI / 2};
  EXPECT_GT(ctrl->compute(in).command.v, 0.2);
}

struct ControllerFixture : ::testing::Test {
  Td3Controller make(const Td3ControllerConfig& c = {}) {
    return Td3Controller(steering_actor(), PolicyObservation(c.observation).metadata(), c, "steering");
  }
  LaserScan scan = empty_scan();
};

TEST_F(ControllerFixture, ActsOncePerScanPeriodAndHoldsTheCommand) {
  Td3ControllerConfig c;
  c.rotate_to_heading_angle = 0.0;  // the policy itself at every bearing
  Td3Controller ctrl = make(c);
  ctrl.set_path({Vec2(0, 0), Vec2(0, 5)});  // straight along +y
  ControlInput in;
  in.scan = &scan;
  in.pose = Pose2{0.0, 0.0, 0.0};  // the goal is to the left
  in.time = 0.0;
  const ControlOutput first = ctrl.compute(in);
  EXPECT_EQ(first.status, ControlOutput::Status::Running);
  EXPECT_GT(first.command.omega, 0.5);
  EXPECT_NEAR(first.command.v, 0.5 * (std::tanh(5.0) + 1.0) * 0.26, 1e-6);
  in.pose.yaw = M_PI;  // now the goal is to the right, but the scan period has not passed
  in.time = 0.05;
  EXPECT_DOUBLE_EQ(ctrl.compute(in).command.omega, first.command.omega);
  in.time = 0.15;
  EXPECT_DOUBLE_EQ(ctrl.compute(in).command.omega, first.command.omega);
  EXPECT_EQ(ctrl.actions(), 1);
  in.time = 0.2;
  EXPECT_LT(ctrl.compute(in).command.omega, -0.5);
  EXPECT_EQ(ctrl.actions(), 2);
}

// A 0.3 m obstacle 1.2 m ahead closes in head-on at 0.25 m/s while the policy drives at it:
// with the shield on, the command sent differs from the policy's once the track is trusted; with
// it off, the policy's command goes out unchanged.
TEST_F(ControllerFixture, DynamicShieldReplacesACommandHeadedForAMovingObstacle) {
  for (const bool shielded : {true, false}) {
    Td3ControllerConfig c;
    c.rotate_to_heading_angle = 0.0;
    c.dynamic_shield.enabled = shielded;
    Td3Controller ctrl = make(c);
    ctrl.set_path({Vec2(0, 0), Vec2(5, 0)});  // straight ahead along +x
    ControlInput in;
    in.scan = &scan;
    bool replaced = false;
    for (int k = 0; k < 10; ++k) {
      in.time = 0.2 * k;
      const double centre = 1.2 - 0.25 * in.time;  // obstacle centre on the x axis, robot at the origin
      // A beam at angle a meets the circle (radius 0.15, centre c on the x axis) at c cos a - sqrt(0.15^2 - (c sin a)^2).
      scan = empty_scan();
      for (int b = -8; b <= 8; ++b) {
        const double a = b * M_PI / 180.0, lateral = centre * std::sin(a);
        if (std::abs(lateral) < 0.15)
          scan.ranges[static_cast<std::size_t>((b + 360) % 360)] =
              static_cast<float>(centre * std::cos(a) - std::sqrt(0.15 * 0.15 - lateral * lateral));
      }
      const ControlOutput out = ctrl.compute(in);
      replaced = replaced || std::abs(out.command.v - ctrl.policy_command().v) > 1e-9 ||
                 std::abs(out.command.omega - ctrl.policy_command().omega) > 1e-9;
    }
    EXPECT_EQ(replaced, shielded);
    EXPECT_EQ(ctrl.shield_interventions() > 0, shielded);
  }
}

TEST_F(ControllerFixture, RotatesInPlaceTowardsAGoalFarOffHeading) {
  Td3Controller ctrl = make();  // rotate_to_heading_angle 0.9 rad
  ctrl.set_path({Vec2(0, 0), Vec2(0, 5)});
  ControlInput in;
  in.scan = &scan;
  in.pose = Pose2{0.0, 0.0, 0.0};  // bearing +pi/2
  ControlOutput out = ctrl.compute(in);
  EXPECT_DOUBLE_EQ(out.command.v, 0.0);
  EXPECT_DOUBLE_EQ(out.command.omega, 1.5);  // 2 * pi/2 clamped to rotate_to_heading_omega
  EXPECT_EQ(ctrl.rotations(), 1);
  EXPECT_EQ(ctrl.actions(), 0);
  in.pose.yaw = M_PI / 2 - 0.5;  // bearing 0.5 rad: the policy drives
  in.time = 0.2;
  out = ctrl.compute(in);
  EXPECT_GT(out.command.v, 0.2);
  EXPECT_EQ(ctrl.actions(), 1);
}

TEST_F(ControllerFixture, CarrotAndFrontierGoalModes) {
  Td3Controller carrot = make();
  carrot.set_path({Vec2(0, 0), Vec2(5, 0)});
  ControlInput in;
  in.scan = &scan;
  in.pose = Pose2{1.0, 0.5, 0.0};
  carrot.compute(in);
  EXPECT_NEAR(carrot.last_goal().x(), 2.2, 1e-9);  // projection (1, 0) + 1.2 m
  EXPECT_NEAR(carrot.last_goal().y(), 0.0, 1e-9);

  Td3ControllerConfig c;
  c.goal_mode = parse_goal_mode("frontier", "goal_mode");
  Td3Controller frontier = make(c);
  frontier.set_path({Vec2(0, 0), Vec2(5, 0)});
  frontier.compute(in);
  EXPECT_EQ(frontier.last_goal(), Vec2(5, 0));
  EXPECT_THROW(parse_goal_mode("nearest", "goal_mode"), ParameterError);
}

TEST_F(ControllerFixture, GoalReachedWithinToleranceAndBlockedWithoutPathOrScan) {
  Td3Controller ctrl = make();
  ControlInput in;
  in.scan = &scan;
  EXPECT_EQ(ctrl.compute(in).status, ControlOutput::Status::Blocked);  // no path yet
  ctrl.set_path({Vec2(0, 0), Vec2(1, 0)});
  in.pose = Pose2{0.8, 0.0, 0.0};  // 0.2 m from the end, tolerance 0.25
  const ControlOutput out = ctrl.compute(in);
  EXPECT_EQ(out.status, ControlOutput::Status::GoalReached);
  EXPECT_DOUBLE_EQ(out.command.v, 0.0);
  in.pose.x = 0.7;  // 0.3 m: still driving
  EXPECT_EQ(ctrl.compute(in).status, ControlOutput::Status::Running);
  in.scan = nullptr;
  EXPECT_EQ(ctrl.compute(in).status, ControlOutput::Status::Blocked);
}

// Issue 15, stdr_hospital_section fh-td3 seed 1 (t = 2768 s): 0.233 m from a wall's end (the 0.22 m
// disc clear) the controller turned in place and swung the box's corner into it. Here the robot stands
// 0.225 m below a wall, parallel to it, its goal behind it: a turn on the spot passes the corner
// within 1.8 cm of the wall, inside the simulator's 2 cm contact skin.
TEST_F(ControllerFixture, NeverSwingsTheBoxCornersIntoAWall) {
  std::string rows;
  rows += std::string(80, '#') + "\n";
  for (int y = 0; y < 20; ++y) rows += std::string(80, '.') + "\n";
  const OccupancyGrid grid = grid_from_ascii(rows, 0.05);  // wall cells y 1.0..1.05
  const Costmap cm = test::inflate_for_test(grid, 0.22);
  Td3Controller ctrl = make();
  const double y = 1.0 - 0.225;
  ctrl.set_path({Vec2(2.0, y), Vec2(0.5, y)});
  Pose2 pose{2.0, y, 0.0};
  ASSERT_GE(test::box_distance_to_lethal(cm, pose), 0.02);
  double min_box = 1e9;
  for (double t = 0.0; t < 4.0; t += 0.05) {
    ControlInput in;
    in.scan = &scan;
    in.costmap = &cm;
    in.pose = pose;
    in.time = t;
    in.dt = 0.05;
    const Twist cmd = ctrl.compute(in).command;
    for (int k = 0; k < 5; ++k) {
      pose.x += cmd.v * std::cos(pose.yaw) * 0.01;
      pose.y += cmd.v * std::sin(pose.yaw) * 0.01;
      pose.yaw = wrap_angle(pose.yaw + cmd.omega * 0.01);
      min_box = std::min(min_box, test::box_distance_to_lethal(cm, pose));
    }
  }
  EXPECT_GE(min_box, 0.02);
}

// 11 x 5 cells of 5 cm, free but for a lethal wall column whose face is at x = 0.5.
Costmap wall_at_half_a_metre() {
  const OccupancyGrid grid = grid_from_ascii(
      "..........#\n"
      "..........#\n"
      "..........#\n"
      "..........#\n"
      "..........#\n",
      0.05);
  Costmap cm(grid.geometry, 0);
  for (int y = 0; y < grid.height(); ++y)
    for (int x = 0; x < grid.width(); ++x)
      if (grid.is_occupied({x, y})) cm.at({x, y}) = Costmap::kLethal;
  return cm;
}

TEST_F(ControllerFixture, SafetyFilterStopsADriveIntoALethalCell) {
  // A wall 0.35 m ahead of the robot centre; the actor drives straight at full speed.
  const Costmap cm = wall_at_half_a_metre();
  Td3Controller ctrl = make();
  ctrl.set_path({Vec2(0.175, 0.125), Vec2(3.0, 0.125)});  // goal straight ahead: omega ~ 0
  ControlInput in;
  in.scan = &scan;
  in.costmap = &cm;
  in.pose = Pose2{0.175, 0.125, 0.0};  // 0.325 m from the wall's face at x = 0.5
  const ControlOutput out = ctrl.compute(in);
  EXPECT_EQ(out.status, ControlOutput::Status::Blocked);
  EXPECT_DOUBLE_EQ(out.command.v, 0.0);
  EXPECT_GT(ctrl.policy_command().v, 0.2);
  EXPECT_EQ(ctrl.interventions(), 1);
  // Without the filter the policy's command goes through.
  Td3ControllerConfig c;
  c.safety_filter = false;
  Td3Controller raw = make(c);
  raw.set_path({Vec2(0.175, 0.125), Vec2(3.0, 0.125)});
  EXPECT_GT(raw.compute(in).command.v, 0.2);
}

// A tracker that always drives the same command and counts the paths it was given.
struct FixedTracker : Controller {
  Twist command{0.1, 0.3};
  int* paths;
  explicit FixedTracker(int* p) : paths(p) {}
  std::string name() const override { return "fixed"; }
  void set_path(const Path&) override { ++*paths; }
  ControlOutput compute(const ControlInput&) override { return {command, ControlOutput::Status::Running}; }
  void reset() override {}
};

TEST_F(ControllerFixture, TheFallbackTrackerDrivesWhereTheFilterKeepsRefusingThePolicy) {
  // The actor drives straight at a wall 0.325 m ahead: the filter refuses it at every step, and the
  // turn it sends instead (omega ~ 0) goes nowhere.
  const Costmap cm = wall_at_half_a_metre();
  Td3ControllerConfig c;
  c.handover_after_s = 1.0;
  c.handover_distance = 0.1;
  Td3Controller ctrl = make(c);
  int paths = 0;
  ctrl.set_path({Vec2(0.175, 0.125), Vec2(3.0, 0.125)});
  ctrl.set_fallback(std::make_unique<FixedTracker>(&paths));
  EXPECT_EQ(paths, 1) << "the fallback gets the path it joins on";
  ControlInput in;
  in.scan = &scan;
  in.costmap = &cm;
  in.pose = Pose2{0.175, 0.125, 0.0};
  // 20 control steps of 0.05 s: refused for 0.95 s, no handover yet.
  for (int k = 0; k < 20; ++k) {
    in.time = 0.05 * k;
    const ControlOutput out = ctrl.compute(in);
    EXPECT_EQ(out.status, ControlOutput::Status::Blocked) << k;
    EXPECT_DOUBLE_EQ(out.command.v, 0.0) << k;
  }
  EXPECT_EQ(ctrl.handovers(), 0);
  in.time = 1.0;  // one second of refusals: the tracker drives
  ControlOutput out = ctrl.compute(in);
  EXPECT_EQ(out.status, ControlOutput::Status::Running);
  EXPECT_DOUBLE_EQ(out.command.v, 0.1);
  EXPECT_DOUBLE_EQ(out.command.omega, 0.3);
  EXPECT_EQ(ctrl.handovers(), 1);
  EXPECT_TRUE(ctrl.handing_over());
  ctrl.set_path({Vec2(0.175, 0.125), Vec2(3.0, 0.125)});
  EXPECT_EQ(paths, 2) << "a replan reaches the fallback too";
  in.time = 1.05;
  in.pose.x += 0.05;  // driven 5 cm of the 10 (towards the wall): still the tracker
  EXPECT_DOUBLE_EQ(ctrl.compute(in).command.v, 0.1);
  in.time = 1.1;
  in.pose.x += 0.06;  // 11 cm: the policy drives again, and is refused again
  out = ctrl.compute(in);
  EXPECT_FALSE(ctrl.handing_over());
  EXPECT_EQ(out.status, ControlOutput::Status::Blocked);
  EXPECT_EQ(ctrl.handovers(), 1);

  // Without a fallback, or with the handover off, the policy stays refused.
  Td3Controller alone = make(c);
  alone.set_path({Vec2(0.175, 0.125), Vec2(3.0, 0.125)});
  c.handover_after_s = 0.0;
  Td3Controller off = make(c);
  off.set_path({Vec2(0.175, 0.125), Vec2(3.0, 0.125)});
  off.set_fallback(std::make_unique<FixedTracker>(&paths));
  in.pose = Pose2{0.175, 0.125, 0.0};
  for (int k = 0; k < 40; ++k) {
    in.time = 0.05 * k;
    EXPECT_EQ(alone.compute(in).status, ControlOutput::Status::Blocked) << k;
    EXPECT_EQ(off.compute(in).status, ControlOutput::Status::Blocked) << k;
  }
  EXPECT_EQ(alone.handovers() + off.handovers(), 0);
}

// The policy stands (v ~ 1e-5 m/s) on open ground: no refusal, but nothing that drives gets out,
// as the trained policy does at the mouth of a 0.5 m corridor. After handover_after_s the tracker
// drives. Turning on the spot to face the goal is not standing.
TEST_F(ControllerFixture, TheFallbackTrackerDrivesWhereThePolicyStands) {
  Mlp standing = steering_actor();
  standing.layer(0).bias(0) = -5.0f;  // a0 = tanh(-5): v = 0.5 * (1 + a0) * 0.26 ~ 1e-5 m/s
  Td3ControllerConfig c;
  c.handover_after_s = 1.0;
  c.handover_distance = 0.5;
  auto make_standing = [&] { return Td3Controller(standing, PolicyObservation(c.observation).metadata(), c, "standing"); };
  Td3Controller ctrl = make_standing();
  int paths = 0;
  ctrl.set_path({Vec2(0.0, 0.0), Vec2(3.0, 0.0)});
  ctrl.set_fallback(std::make_unique<FixedTracker>(&paths));
  ControlInput in;
  in.scan = &scan;
  in.pose = Pose2{0.0, 0.0, 0.0};  // facing the goal: no turn to heading
  for (int k = 0; k < 20; ++k) {
    in.time = 0.05 * k;
    const ControlOutput out = ctrl.compute(in);
    EXPECT_EQ(out.status, ControlOutput::Status::Running) << k;
    EXPECT_LT(out.command.v, 0.001) << k;
  }
  EXPECT_EQ(ctrl.handovers(), 0);
  EXPECT_EQ(ctrl.interventions(), 0) << "nothing was refused";
  in.time = 1.0;
  EXPECT_DOUBLE_EQ(ctrl.compute(in).command.v, 0.1) << "one second standing: the tracker drives";
  EXPECT_EQ(ctrl.handovers(), 1);

  // Facing away from the goal the controller turns to face it, for as long as it takes.
  Td3Controller turning = make_standing();
  turning.set_path({Vec2(0.0, 0.0), Vec2(3.0, 0.0)});
  turning.set_fallback(std::make_unique<FixedTracker>(&paths));
  in.pose = Pose2{0.0, 0.0, M_PI};
  for (int k = 0; k < 60; ++k) {
    in.time = 0.05 * k;
    EXPECT_GT(std::abs(turning.compute(in).command.omega), 0.5) << k;
  }
  EXPECT_EQ(turning.handovers(), 0);
  EXPECT_GT(turning.rotations(), 10);
}

TEST_F(ControllerFixture, VisibleCarrotDoesNotCutACorner) {
  // An L-shaped path around a block whose lower-left corner is at (0.5, 0.5) m.
  GridGeometry g;
  g.width = g.height = 40;
  OccupancyGrid grid(g, OccupancyGrid::kFree);
  for (int y = 10; y < 40; ++y)
    for (int x = 10; x < 25; ++x) grid.at({x, y}) = OccupancyGrid::kOccupied;
  const Costmap cm = test::inflate_for_test(grid);
  const Path path = {Vec2(0.25, 0.25), Vec2(1.5, 0.25), Vec2(1.5, 1.75)};
  Td3Controller ctrl = make();
  ctrl.set_path(path);
  const Vec2 robot(0.6, 0.25);
  // 1.2 m ahead lies 0.3 m up the second leg; the straight line there grazes the block's inscribed
  // band, and pulling back in 0.1 m steps first clears it at the corner itself (0.9 m).
  const Vec2 goal = ctrl.choose_goal(robot, &cm);
  EXPECT_NEAR(goal.x(), 1.5, 1e-6);
  EXPECT_NEAR(goal.y(), 0.25, 1e-6);
  EXPECT_TRUE(segment_clear(cm, robot, goal));
  const Vec2 blind = ctrl.choose_goal(robot, nullptr);
  EXPECT_NEAR(blind.y(), 0.55, 1e-6);
  EXPECT_FALSE(segment_clear(cm, robot, blind));
}

TEST(Td3ControllerConfig, ValidateNamesTheField) {
  Td3ControllerConfig c;
  c.lookahead = -1.0;
  try {
    c.validate();
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "td3_controller.lookahead");
  }
}

}  // namespace
}  // namespace fhdrl
