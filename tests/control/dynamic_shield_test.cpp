#include <fhdrl/control/dynamic_shield.hpp>
#include <fhdrl/core/error.hpp>

#include "control/synthetic_scan.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace fhdrl {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

using test::Circle;
using test::Segment;
using test::World;
using test::cast;

bool same_bits(const Twist& a, const Twist& b) {
  return std::memcmp(&a.v, &b.v, sizeof(double)) == 0 && std::memcmp(&a.omega, &b.omega, sizeof(double)) == 0;
}

// The robot drives along +x from (x0, 0) at speed v; a 0.3 m diameter cylinder comes head-on
// along the x axis from (c0, 0) at `speed`. Scans every 0.2 s for 2 s (11 scans) go to the shield.
// Returns the robot's pose at t = 2.
constexpr double kRadius = 0.15;
Pose2 head_on(DynamicShield& shield, double x0, double v, double c0, double speed) {
  Pose2 pose;
  for (int k = 0; k <= 10; ++k) {
    const double t = 0.2 * k;
    pose = Pose2{x0 + v * t, 0.0, 0.0};
    World world;
    world.circles.push_back({Vec2(c0 - speed * t, 0.0), kRadius});
    shield.observe(cast(world, pose), pose, t);
  }
  return pose;
}

// A robot standing at `robot` watches a 0.3 m cylinder that starts at `start` and moves by
// `per_scan` between its 11 scans, 0.2 s apart (t = 0 .. 2 s).
void observe_cylinder(DynamicShield& shield, const Pose2& robot, const Vec2& start, const Vec2& per_scan) {
  for (int k = 0; k <= 10; ++k) {
    World world;
    world.circles.push_back({start + per_scan * k, kRadius});
    shield.observe(cast(world, robot), robot, 0.2 * k);
  }
}

// The moving tracks of the shield's tracker.
std::vector<TrackedObstacle> moving_tracks(const DynamicShield& shield) {
  std::vector<TrackedObstacle> out;
  for (const TrackedObstacle& t : shield.tracker().tracks())
    if (shield.tracker().is_moving(t)) out.push_back(t);
  return out;
}

// First time on the grid 0, dt, 2 dt, ... at which |rel0 + rel_v t| < reach, for straight-line
// relative motion that closes in; the exact first touch t* solves |rel0 + rel_v t|^2 = reach^2.
double first_grid_contact(const Vec2& rel0, const Vec2& rel_v, double reach, double dt) {
  const double a = rel_v.squaredNorm(), b = 2.0 * rel0.dot(rel_v), c = rel0.squaredNorm() - reach * reach;
  const double disc = b * b - 4.0 * a * c;
  EXPECT_GT(disc, 0.0);
  const double t_star = (-b - std::sqrt(disc)) / (2.0 * a);
  // Keep clear of a grid point, where rounding could pick either side.
  const double steps = t_star / dt;
  EXPECT_GT(std::abs(steps - std::round(steps)), 1e-6);
  return std::floor(steps + 1.0) * dt;  // the first grid time strictly after t*
}

TEST(DynamicShield, PassesThePolicyThroughWithoutAMovingThreat) {
  DynamicShield shield(DynamicShieldConfig{}, CommandLimits{});
  const Pose2 pose{0.0, 0.0, 0.0};
  const Twist policy{0.2345678901, -0.0};
  // Before any scan.
  EXPECT_TRUE(same_bits(shield.filter(policy, pose), policy));
  EXPECT_FALSE(shield.intervened());

  // A wall 0.4 m straight ahead is static: the policy's business, even driving at it.
  World wall;
  wall.segments.push_back({Vec2(0.4, -2.0), Vec2(0.4, 2.0)});
  for (int k = 0; k < 5; ++k) shield.observe(cast(wall, pose), pose, 0.2 * k);
  EXPECT_TRUE(moving_tracks(shield).empty());
  ASSERT_LT(shield.time_to_contact(policy, pose, true), kInf);  // it would hit the wall
  EXPECT_TRUE(same_bits(shield.filter(policy, pose), policy));
  EXPECT_FALSE(shield.intervened());

  // A moving cylinder that never comes within reach: it crosses 2 m ahead at 0.2 m/s along +y, so
  // its predicted centre stays 2 m or more away, far beyond 0.21 + 0.15 + 0.05.
  DynamicShield crossing(DynamicShieldConfig{}, CommandLimits{});
  observe_cylinder(crossing, pose, Vec2(2.0, -0.2), Vec2(0.0, 0.04));
  ASSERT_EQ(moving_tracks(crossing).size(), 1u);
  const Twist still{0.0, 0.0};
  EXPECT_EQ(crossing.time_to_contact(still, pose, false), kInf);
  EXPECT_TRUE(same_bits(crossing.filter(still, pose), still));
  EXPECT_FALSE(crossing.intervened());
}

TEST(DynamicShield, DisabledShieldNeverIntervenes) {
  // The threat of HeadOnAtFullSpeedIsAvoided: an enabled shield fed the same scans intervenes.
  const Twist policy{0.26, 0.0};
  DynamicShield enabled(DynamicShieldConfig{}, CommandLimits{});
  const Pose2 pose = head_on(enabled, 0.0, 0.26, 2.8, 0.4);
  enabled.filter(policy, pose);
  ASSERT_TRUE(enabled.intervened());

  DynamicShieldConfig config;
  config.enabled = false;
  DynamicShield shield(config, CommandLimits{});
  head_on(shield, 0.0, 0.26, 2.8, 0.4);
  EXPECT_TRUE(shield.tracker().tracks().empty());  // a disabled shield does not even track
  EXPECT_TRUE(same_bits(shield.filter(policy, pose), policy));
  EXPECT_FALSE(shield.intervened());
}

TEST(DynamicShield, TimeToContactOfAStandingRobotByHand) {
  // The robot stands at the origin; the cylinder comes from (2.3, 0) at 0.5 m/s and is at (1.3, 0)
  // after 2 s. Free-space evidence: a beam now pointing at its centre, d away, ended j scans ago
  // on its front at d + 0.1 j - 0.15, beyond d + free_margin 0.15 once j >= 4, well within the 8
  // remembered scans, so the track is moving by the end.
  DynamicShield shield(DynamicShieldConfig{}, CommandLimits{});
  const Pose2 pose = head_on(shield, 0.0, 0.0, 2.3, 0.5);
  const std::vector<TrackedObstacle> moving = moving_tracks(shield);
  ASSERT_EQ(moving.size(), 1u);
  const TrackedObstacle& o = moving[0];
  EXPECT_LT((o.position - Vec2(1.3, 0.0)).norm(), 0.06);
  EXPECT_LT((o.velocity - Vec2(-0.5, 0.0)).norm(), 0.06);
  EXPECT_GE(o.radius, 0.1);
  EXPECT_LE(o.radius, kRadius + 1e-6);

  // With the true values: reach 0.21 + 0.15 + 0.05 = 0.41, t* = (1.3 - 0.41) / 0.5 = 1.78 s, first
  // grid time 1.8 s. With the track's own values:
  const double reach = 0.21 + o.radius + 0.05;
  const double expected = first_grid_contact(o.position, o.velocity, reach, 0.1);
  EXPECT_NEAR(expected, 1.8, 0.15);  // the estimate is close to the truth
  const Twist still{0.0, 0.0};
  EXPECT_NEAR(shield.time_to_contact(still, pose, false), expected, 1e-9);
  EXPECT_NEAR(shield.time_to_contact(still, pose, true), expected, 1e-9);  // nothing static nearby
  // Turning on the spot does not move the disc.
  EXPECT_NEAR(shield.time_to_contact(Twist{0.0, 1.0}, pose, false), expected, 1e-9);
  // Driving towards it at 0.26 m/s closes at 0.5 + 0.26 m/s: relative velocity v - (0.26, 0).
  const double driving = first_grid_contact(o.position, o.velocity - Vec2(0.26, 0.0), reach, 0.1);
  EXPECT_LT(driving, expected);
  EXPECT_NEAR(shield.time_to_contact(Twist{0.26, 0.0}, pose, false), driving, 1e-9);
  // Beyond the horizon: a 0.5 s horizon ends before the contact.
  DynamicShieldConfig short_config;
  short_config.horizon_s = 0.5;
  DynamicShield short_shield(short_config, CommandLimits{});
  head_on(short_shield, 0.0, 0.0, 2.3, 0.5);
  EXPECT_EQ(short_shield.time_to_contact(still, pose, false), kInf);
}

TEST(DynamicShield, StaticReturnsCountOnlyWithinStaticRange) {
  // No moving tracks: only the static part of time_to_contact. Robot at the origin, facing a
  // long wall at x = 0.6; driving at 0.26 m/s it is within robot_radius + static_margin = 0.22 of
  // the nearest return (0.6, 0) once 0.6 - 0.26 t < 0.22, t > 1.4615 s: the grid says 1.5 s.
  DynamicShield shield(DynamicShieldConfig{}, CommandLimits{});
  const Pose2 pose{0.0, 0.0, 0.0};
  World wall;
  wall.segments.push_back({Vec2(0.6, -3.0), Vec2(0.6, 3.0)});
  shield.observe(cast(wall, pose), pose, 0.0);
  const Twist forward{0.26, 0.0};
  EXPECT_NEAR(shield.time_to_contact(forward, pose, true), 1.5, 1e-9);
  EXPECT_EQ(shield.time_to_contact(forward, pose, false), kInf);
  EXPECT_EQ(shield.time_to_contact(Twist{0.0, 0.0}, pose, true), kInf);
  // A return already within reach at t = 0 counts only from the first step on: 0.2 m from a wall,
  // standing still is in contact at 0.1 s, while backing off (0.2 + 0.026 > 0.22 after one step
  // at 0.26 m/s) never is.
  DynamicShield close(DynamicShieldConfig{}, CommandLimits{});
  World near_wall;
  near_wall.segments.push_back({Vec2(0.2, -3.0), Vec2(0.2, 3.0)});
  close.observe(cast(near_wall, pose), pose, 0.0);
  EXPECT_NEAR(close.time_to_contact(Twist{0.0, 0.0}, pose, true), 0.1, 1e-9);
  EXPECT_EQ(close.time_to_contact(Twist{-0.26, 0.0}, pose, true), kInf);
  // With an 8 s horizon a wall 1.6 m away would be reached at (1.6 - 0.22) / 0.26 = 5.3 s, but
  // returns beyond static_range 1.5 m are ignored.
  DynamicShieldConfig config;
  config.horizon_s = 8.0;
  DynamicShield far_shield(config, CommandLimits{});
  World far_wall;
  far_wall.segments.push_back({Vec2(1.6, -3.0), Vec2(1.6, 3.0)});
  far_shield.observe(cast(far_wall, pose), pose, 0.0);
  EXPECT_EQ(far_shield.time_to_contact(forward, pose, true), kInf);
  config.static_range = 2.0;  // now it counts: first grid time after 5.3077 s is 5.4 s
  DynamicShield wide_shield(config, CommandLimits{});
  wide_shield.observe(cast(far_wall, pose), pose, 0.0);
  EXPECT_NEAR(wide_shield.time_to_contact(forward, pose, true), 5.4, 1e-9);
}

TEST(DynamicShield, ReturnsOfAMovingTrackAreNotStaticObstacles) {
  // A cylinder crosses the robot's path 0.6 m ahead at 0.4 m/s (centre (0.6, -0.8 + 0.4 t)) and
  // is right on it at t = 2. Its predicted centre then stays clear of the robot driving at
  // 0.26 m/s: |(0.6 - 0.26 t, 0.4 t)| is smallest at t = 0.312 / 0.4552 = 0.685 s, where it is
  // 0.50 m > 0.21 + 0.15 + 0.05. Its present returns, though, lie on the path: counted as
  // static points they would stop the robot at (0.45 - 0.22) / 0.26 = 0.88 s.
  const Pose2 pose{0.0, 0.0, 0.0};
  const Twist forward{0.26, 0.0};
  DynamicShield shield(DynamicShieldConfig{}, CommandLimits{});
  observe_cylinder(shield, pose, Vec2(0.6, -0.8), Vec2(0.0, 0.08));
  ASSERT_EQ(moving_tracks(shield).size(), 1u);
  EXPECT_EQ(shield.time_to_contact(forward, pose, false), kInf);
  EXPECT_EQ(shield.time_to_contact(forward, pose, true), kInf);
  EXPECT_TRUE(same_bits(shield.filter(forward, pose), forward));
  EXPECT_FALSE(shield.intervened());

  // The same cylinder standing there is static: its nearest return (0.45, 0) is within 0.22 of
  // the robot once 0.45 - 0.26 t < 0.22, t > 0.885 s, i.e. at 0.9 s on the grid; no moving track,
  // so filter leaves that to the policy.
  DynamicShield standing(DynamicShieldConfig{}, CommandLimits{});
  World world;
  world.circles.push_back({Vec2(0.6, 0.0), kRadius});
  for (int k = 0; k <= 10; ++k) standing.observe(cast(world, pose), pose, 0.2 * k);
  EXPECT_TRUE(moving_tracks(standing).empty());
  EXPECT_NEAR(standing.time_to_contact(forward, pose, true), 0.9, 1e-9);
  EXPECT_TRUE(same_bits(standing.filter(forward, pose), forward));
  EXPECT_FALSE(standing.intervened());
}

TEST(DynamicShield, HeadOnAtFullSpeedIsAvoided) {
  // The robot drives from the origin at max_v 0.26 m/s, the cylinder comes from (2.8, 0) at
  // 0.4 m/s. After 2 s the robot is at 0.52, the cylinder at 2.0: gap 1.48 m, closing at 0.66 m/s,
  // first contact near (1.48 - 0.41) / 0.66 = 1.6 s. Free-space evidence: j scans ago the beam
  // along the axis ended on the cylinder 0.08 j - 0.15 beyond the point where its centre is now,
  // more than free_margin 0.15 for j >= 4.
  const CommandLimits limits;
  DynamicShield shield(DynamicShieldConfig{}, limits);
  const Pose2 pose = head_on(shield, 0.0, limits.max_v, 2.8, 0.4);
  ASSERT_EQ(moving_tracks(shield).size(), 1u);
  const Twist policy{limits.max_v, 0.0};
  const double policy_time = shield.time_to_contact(policy, pose, true);
  EXPECT_NEAR(policy_time, 1.6, 0.15);

  const Twist chosen = shield.filter(policy, pose);
  EXPECT_TRUE(shield.intervened());
  EXPECT_FALSE(same_bits(chosen, policy));
  const double chosen_time = shield.time_to_contact(chosen, pose, true);
  EXPECT_GT(chosen_time, policy_time);
  // Standing still the cylinder alone closes the 1.48 m gap: (1.48 - 0.41) / 0.4 = 2.7 s, past
  // the 2 s horizon, so the best commands see no contact at all.
  EXPECT_EQ(shield.time_to_contact(Twist{0.0, 0.0}, pose, true), kInf);
  EXPECT_EQ(chosen_time, kInf);
  EXPECT_GE(chosen.v, 0.0);  // max_reverse_v 0: never backwards
  EXPECT_LE(chosen.v, limits.max_v);
  EXPECT_LE(std::abs(chosen.omega), limits.max_omega);

  // It is a grid command (v = max_v i / 4, omega = max_omega j / 4), no grid command has a later
  // first contact, and among those as late none is nearer the policy's command.
  const DynamicShieldConfig& c = shield.config();
  const double i = chosen.v / limits.max_v * c.speed_steps, j = chosen.omega / limits.max_omega * c.omega_steps;
  EXPECT_NEAR(i, std::round(i), 1e-9);
  EXPECT_NEAR(j, std::round(j), 1e-9);
  const auto change = [&](const Twist& t) {
    return std::hypot((t.v - policy.v) / limits.max_v, (t.omega - policy.omega) / limits.max_omega);
  };
  for (int iv = 0; iv <= c.speed_steps; ++iv)
    for (int iw = -c.omega_steps; iw <= c.omega_steps; ++iw) {
      const Twist g{limits.max_v * iv / c.speed_steps, limits.max_omega * iw / c.omega_steps};
      const double t = shield.time_to_contact(g, pose, true);
      EXPECT_LE(t, chosen_time) << g.v << " " << g.omega;
      if (t == chosen_time) {
        EXPECT_GE(change(g), change(chosen) - 1e-12) << g.v << " " << g.omega;
      }
    }

  // The chosen command, offered as the policy's next, is safe: passed through, and intervened()
  // drops back to false.
  EXPECT_TRUE(same_bits(shield.filter(chosen, pose), chosen));
  EXPECT_FALSE(shield.intervened());
  ASSERT_TRUE(same_bits(shield.filter(policy, pose), chosen));
  ASSERT_TRUE(shield.intervened());

  // A new episode: no tracks, so no intervention.
  shield.reset();
  EXPECT_TRUE(shield.tracker().tracks().empty());
  EXPECT_TRUE(same_bits(shield.filter(policy, pose), policy));
  EXPECT_FALSE(shield.intervened());
}

TEST(DynamicShield, MayBackAwayBeyondThePolicysLimits) {
  // The robot stands at the origin in a corridor whose walls run along y = +-0.26 m (0.05 m clear of
  // its 0.21 m disc, so any turning arc meets a wall's returns within 1.5 m at once), and a cylinder
  // comes head-on from 2.3 m at 0.5 m/s: at 1.3 m after the 2 s of scans. Standing, it arrives after
  // (1.3 - 0.41) / 0.5 = 1.8 s; backing straight at 0.26 m/s closes the 0.89 m at 0.24 m/s, contact
  // after 3.7 s, beyond the 2 s horizon. Limits without reverse (a policy that never reverses) keep
  // the grid forward unless the config's max_reverse_v adds the backing speeds.
  const CommandLimits forward_only{0.26, 0.0, 1.82};
  DynamicShieldConfig with_reverse_config;
  with_reverse_config.reverse_steps = 2;
  with_reverse_config.max_reverse_v = 0.26;
  DynamicShield forward(DynamicShieldConfig{}, forward_only);
  DynamicShield with_reverse(with_reverse_config, forward_only);
  const Pose2 pose{0.0, 0.0, 0.0};
  for (int k = 0; k <= 10; ++k) {
    World world;
    world.segments.push_back({Vec2(-3.0, 0.26), Vec2(4.0, 0.26)});
    world.segments.push_back({Vec2(-3.0, -0.26), Vec2(4.0, -0.26)});
    world.circles.push_back({Vec2(2.3 - 0.1 * k, 0.0), kRadius});
    const LaserScan scan = cast(world, pose);
    forward.observe(scan, pose, 0.2 * k);
    with_reverse.observe(scan, pose, 0.2 * k);
  }
  ASSERT_EQ(moving_tracks(with_reverse).size(), 1u);
  EXPECT_EQ(with_reverse.time_to_contact(Twist{-0.26, 0.0}, pose, true), kInf);

  const Twist policy{0.0, 0.0};
  const Twist ahead = forward.filter(policy, pose);
  EXPECT_GE(ahead.v, 0.0);
  EXPECT_LT(forward.time_to_contact(ahead, pose, true), kInf) << "no forward command keeps clear";
  const Twist backed = with_reverse.filter(policy, pose);
  ASSERT_TRUE(with_reverse.intervened());
  EXPECT_EQ(with_reverse.time_to_contact(backed, pose, true), kInf);
  EXPECT_LT(backed.v, 0.0);
  EXPECT_GE(backed.v, -0.26 - 1e-12);
}

TEST(RoomMaking, DrivesStraightAwayFromTheNearestBlobWithinTheGap) {
  // Robot at (1, 2) facing +y (yaw pi/2), disc 0.21 m, gap 0.08 m, speed 0.12 m/s.
  const Pose2 pose{1.0, 2.0, M_PI / 2.0};
  struct Blob {
    Vec2 position;
    double radius;
    int missed = 0;
  };
  const auto commands = [&](const std::vector<Blob>& blobs) {
    std::vector<TrackedObstacle> tracks(blobs.size());
    for (std::size_t i = 0; i < blobs.size(); ++i) {
      tracks[i].position = blobs[i].position;
      tracks[i].radius = blobs[i].radius;
      tracks[i].missed = blobs[i].missed;
    }
    return room_making_commands(pose, tracks, 0.21, 0.08, 0.12);
  };
  const auto track = [](Vec2 position, double radius, int missed = 0) { return Blob{position, radius, missed}; };
  // A 0.15 m blob 0.40 m ahead: 0.40 - 0.21 - 0.15 = 0.04 m of room, less than 0.08: back away.
  std::vector<Twist> c = commands({track({1.0, 2.40}, 0.15)});
  ASSERT_EQ(c.size(), 1u);
  EXPECT_DOUBLE_EQ(c[0].v, -0.12);
  EXPECT_DOUBLE_EQ(c[0].omega, 0.0);
  // Behind (0.40 m along -y): forward.
  c = commands({track({1.0, 1.60}, 0.15)});
  ASSERT_EQ(c.size(), 1u);
  EXPECT_DOUBLE_EQ(c[0].v, 0.12);
  // 0.45 m ahead leaves 0.09 m, more than the gap: nothing to do; nor for a blob not in the last scan.
  EXPECT_TRUE(commands({track({1.0, 2.45}, 0.15)}).empty());
  EXPECT_TRUE(commands({track({1.0, 2.40}, 0.15, 1)}).empty());
  EXPECT_TRUE(commands({}).empty());
  // Beside the robot (0.03 m ahead of its centre line, 0.40 m to its left): either way opens room,
  // the way away from it first (ahead > 0: backwards).
  c = commands({track({0.60, 2.03}, 0.15)});
  ASSERT_EQ(c.size(), 2u);
  EXPECT_DOUBLE_EQ(c[0].v, -0.12);
  EXPECT_DOUBLE_EQ(c[1].v, 0.12);
  // The nearest blob decides: one 0.02 m from the disc behind, another 0.06 m ahead: forward.
  c = commands({track({1.0, 2.42}, 0.15), track({1.0, 1.62}, 0.15)});
  ASSERT_EQ(c.size(), 1u);
  EXPECT_DOUBLE_EQ(c[0].v, 0.12) << "0.42 - 0.36 = 0.06 ahead, 0.38 - 0.36 = 0.02 behind";
}

// Constructing with the changed config (or limits) throws ParameterError naming `field`.
void expect_rejected(const std::function<void(DynamicShieldConfig&, CommandLimits&)>& change,
                     const std::string& field) {
  DynamicShieldConfig config;
  CommandLimits limits;
  change(config, limits);
  try {
    DynamicShield shield(config, limits);
    ADD_FAILURE() << field << " was accepted";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), field);
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(DynamicShield, ConfigValidationNamesTheField) {
  expect_rejected([](DynamicShieldConfig& c, CommandLimits&) { c.max_reverse_v = -0.1; }, "dynamic_shield.max_reverse_v");
  EXPECT_NO_THROW(DynamicShield(DynamicShieldConfig{}, CommandLimits{}));
  expect_rejected([](auto& c, auto&) { c.horizon_s = 0.0; }, "dynamic_shield.horizon_s");
  expect_rejected([](auto& c, auto&) { c.time_step = 2.5; }, "dynamic_shield.time_step");  // > horizon 2
  expect_rejected([](auto& c, auto&) { c.time_step = 0.0; }, "dynamic_shield.time_step");
  expect_rejected([](auto& c, auto&) { c.speed_steps = 0; }, "dynamic_shield.speed_steps");
  expect_rejected([](auto& c, auto&) { c.omega_steps = 0; }, "dynamic_shield.omega_steps");
  expect_rejected([](auto& c, auto&) { c.robot_radius = -0.1; }, "dynamic_shield.robot_radius");
  expect_rejected([](auto& c, auto&) { c.tracker.min_age = 1; }, "tracker.min_age");  // the nested config
  expect_rejected([](auto&, auto& l) { l.max_v = 0.0; }, "command_limits.max_v");
  expect_rejected([](auto&, auto& l) { l.max_omega = -1.0; }, "command_limits.max_omega");
  expect_rejected([](auto&, auto& l) { l.max_reverse_v = -0.1; }, "command_limits.max_reverse_v");
  // time_step == horizon_s is allowed.
  DynamicShieldConfig edge;
  edge.time_step = edge.horizon_s;
  EXPECT_NO_THROW(DynamicShield(edge, CommandLimits{}));
}

}  // namespace
}  // namespace fhdrl
