#include <fhdrl/control/recovery.hpp>
#include <fhdrl/core/error.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

namespace fhdrl {
namespace {

struct RunResult {
  RecoveryOutput::Status status = RecoveryOutput::Status::Running;
  Pose2 pose;
  double time = 0.0;
  double max_abs_v = 0.0;
  double max_v = -1e9;
  double max_y = -1e9;  ///< highest y the pose reached (run_checked)
};

// Unicycle at 100 Hz, behaviour called at 20 Hz, until it ends or max_time passes.
template <class B>
RunResult run(B& behaviour, Pose2 pose, double max_time, const Costmap* cm = nullptr, const LaserScan* scan = nullptr,
              std::vector<std::string>* names = nullptr) {
  RunResult r;
  Twist cmd;
  for (double t = 0.0; t < max_time; t += 0.05) {
    ControlInput in;
    in.pose = pose;
    in.velocity = cmd;
    in.costmap = cm;
    in.scan = scan;
    in.dt = 0.05;
    in.time = t;
    const RecoveryOutput out = behaviour.update(in);
    r.status = out.status;
    r.time = t;
    if constexpr (std::is_same_v<B, RecoverySequence>) {
      if (names && (names->empty() || names->back() != behaviour.current_name()))
        names->push_back(behaviour.current_name());
      if (out.status == RecoveryOutput::Status::Done) break;
    } else {
      if (out.status != RecoveryOutput::Status::Running) break;
    }
    cmd = out.command;
    r.max_abs_v = std::max(r.max_abs_v, std::abs(cmd.v));
    r.max_v = std::max(r.max_v, cmd.v);
    for (int k = 0; k < 5; ++k) {
      pose.x += cmd.v * std::cos(pose.yaw) * 0.01;
      pose.y += cmd.v * std::sin(pose.yaw) * 0.01;
      pose.yaw = wrap_angle(pose.yaw + cmd.omega * 0.01);
    }
  }
  r.pose = pose;
  return r;
}

TEST(Spin, ReachesItsAngleEitherWay) {
  for (double angle : {M_PI / 2, -M_PI / 2, 7.0}) {
    SpinConfig cfg;
    cfg.angle = angle;
    Spin spin(cfg);
    const Pose2 start{1.0, 2.0, 3.0};
    const RunResult r = run(spin, start, 20.0);
    EXPECT_EQ(r.status, RecoveryOutput::Status::Done) << angle;
    EXPECT_NEAR(spin.turned(), angle, 0.05) << angle;
    EXPECT_NEAR(wrap_angle(r.pose.yaw - start.yaw - angle), 0.0, 0.05) << angle;
    EXPECT_NEAR(r.pose.x, 1.0, 1e-12);
    EXPECT_EQ(r.max_abs_v, 0.0);
  }
}

TEST(Spin, TimesOut) {
  SpinConfig cfg;
  cfg.timeout_s = 1.0;
  Spin spin(cfg);
  ControlInput in;  // the pose never changes: a robot that cannot turn
  RecoveryOutput out;
  for (in.time = 0.0; in.time < 2.0; in.time += 0.05) {
    out = spin.update(in);
    if (out.status != RecoveryOutput::Status::Running) break;
  }
  EXPECT_EQ(out.status, RecoveryOutput::Status::Failed);
  EXPECT_GT(in.time, 1.0);
}

// Free 3 m x 2 m, lethal column at x = 0.5..0.55.
Costmap wall_at_half_metre() {
  Costmap cm(GridGeometry{60, 40, 0.05, {0.0, 0.0}}, 0);
  for (int y = 0; y < 40; ++y) cm.at({10, y}) = Costmap::kLethal;
  return cm;
}

// Issue 15: the spin turned the box blind. 0.22 m from a wall and parallel to it (the 0.21 m disc
// clear), a quarter turn swings a corner (0.208 m out) to 1.2 cm of the wall, inside the simulator's
// 2 cm contact skin; the spin must fail before it, and a turn with room must still be done.
TEST(Spin, RefusesATurnThatSwingsTheBoxIntoAWall) {
  const Costmap cm = wall_at_half_metre();
  Spin spin;  // +pi/2
  const RunResult blocked = run(spin, Pose2{0.55 + 0.22, 1.0, M_PI / 2}, 20.0, &cm);
  EXPECT_EQ(blocked.status, RecoveryOutput::Status::Failed);
  EXPECT_LT(std::abs(spin.turned()), 0.05);
  spin.reset();
  const RunResult clear = run(spin, Pose2{0.55 + 0.25, 1.0, M_PI / 2}, 20.0, &cm);
  EXPECT_EQ(clear.status, RecoveryOutput::Status::Done);
}

TEST(BackUp, ReversesItsDistanceWhenClear) {
  const Costmap cm = wall_at_half_metre();
  BackUp back_up;
  const RunResult r = run(back_up, Pose2{1.5, 1.0, 0.0}, 20.0, &cm);
  EXPECT_EQ(r.status, RecoveryOutput::Status::Done);
  EXPECT_NEAR(r.pose.x, 1.5 - 0.15, 0.01);
  EXPECT_LE(r.max_v, 0.0);
  EXPECT_LE(r.max_abs_v, 0.05 + 1e-12);
}

TEST(BackUp, RefusesWhenObstacleBehind) {
  const Costmap cm = wall_at_half_metre();
  BackUp back_up;
  // The disc's back edge is 0.85 - 0.21 - 0.55 = 0.09 m from the wall's face: less than the 0.15 m to reverse.
  const RunResult r = run(back_up, Pose2{0.85, 1.0, 0.0}, 5.0, &cm);
  EXPECT_EQ(r.status, RecoveryOutput::Status::Failed);
  EXPECT_EQ(r.time, 0.0);  // refused on the first step, before moving
  EXPECT_EQ(r.pose.x, 0.85);

  // The same wall seen only by the lidar, 0.3 m straight behind.
  LaserScan scan;
  scan.angle_min = -M_PI;
  scan.angle_increment = 2.0 * M_PI / 360.0;
  scan.ranges.assign(360, LaserScan::kNoHit);
  scan.ranges[0] = 0.3f;  // beam at -pi, pointing backwards
  BackUp by_scan;
  EXPECT_EQ(run(by_scan, Pose2{1.5, 1.0, 0.0}, 5.0, nullptr, &scan).status, RecoveryOutput::Status::Failed);
}

TEST(BackUp, EscapesWhenTouchingAnObstacleInFront) {
  Costmap cm(GridGeometry{60, 40, 0.05, {0.0, 0.0}}, 0);
  for (int y = 0; y < 40; ++y) cm.at({40, y}) = Costmap::kLethal;  // x = 2.0 ahead
  BackUp back_up;
  const RunResult r = run(back_up, Pose2{1.85, 1.0, 0.0}, 20.0, &cm);  // disc overlaps the wall by 0.06 m
  EXPECT_EQ(r.status, RecoveryOutput::Status::Done);
  EXPECT_NEAR(r.pose.x, 1.7, 0.01);
}

TEST(Wait, HoldsStillForItsDuration) {
  Wait wait(WaitConfig{1.0});
  const RunResult r = run(wait, Pose2{}, 5.0);
  EXPECT_EQ(r.status, RecoveryOutput::Status::Done);
  EXPECT_NEAR(r.time, 1.0, 0.051);
  EXPECT_EQ(r.max_abs_v, 0.0);
  EXPECT_THROW(Wait(WaitConfig{-1.0}), ParameterError);
}

// A corridor 0.45 m wide between lethal columns (x 0.55..1.00), y 0..1 m, opening into free space
// above: its walls keep the box (0.281 x 0.306 m) 7 cm clear while it faces along the corridor,
// but a turn swings the box's corners (0.208 m out, plus the 2 cm contact margin) into them. A
// dead end closes the corridor at its bottom (y 0..0.05) and, when `closed`, at its top.
Costmap narrow_corridor(bool closed) {
  Costmap cm(GridGeometry{60, 60, 0.05, {0.0, 0.0}}, 0);
  for (int y = 0; y < 20; ++y) cm.at({10, y}) = cm.at({20, y}) = Costmap::kLethal;
  for (int x = 10; x <= 20; ++x) {
    cm.at({x, 0}) = Costmap::kLethal;
    if (closed) cm.at({x, 20}) = Costmap::kLethal;
  }
  return cm;
}

// Drives the escape like run() does, but checks every 10 ms pose against the costmap.
RunResult run_checked(Escape& escape, Pose2 pose, const Costmap& cm, bool* touched) {
  const CollisionChecker checker{CollisionCheckConfig{}};
  RunResult r;
  Twist cmd;
  *touched = false;
  for (double t = 0.0; t < 120.0; t += 0.05) {
    ControlInput in;
    in.pose = pose;
    in.velocity = cmd;
    in.costmap = &cm;
    in.time = t;
    const RecoveryOutput out = escape.update(in);
    r.status = out.status;
    r.time = t;
    if (out.status != RecoveryOutput::Status::Running) break;
    cmd = out.command;
    for (int k = 0; k < 5; ++k) {
      pose.x += cmd.v * std::cos(pose.yaw) * 0.01;
      pose.y += cmd.v * std::sin(pose.yaw) * 0.01;
      pose.yaw = wrap_angle(pose.yaw + cmd.omega * 0.01);
      *touched = *touched || checker.in_collision(cm, pose);
      r.max_y = std::max(r.max_y, pose.y);
    }
  }
  r.pose = pose;
  return r;
}

// The wedge of issues 12 and 15: facing up a corridor too narrow to turn in. Spin refuses either
// way. Without a path the escape drives forward into the open, to where the box may turn all the
// way round; with the path back down the corridor it also turns there and drives back down it.
TEST(Escape, DrivesOutOfACorridorTooNarrowToTurnIn) {
  const Costmap cm = narrow_corridor(false);
  const Pose2 start{0.775, 0.75, M_PI / 2};
  SpinConfig cw;
  cw.angle = -M_PI / 2;
  Spin spin_ccw, spin_cw(cw);
  EXPECT_EQ(run(spin_ccw, start, 20.0, &cm).status, RecoveryOutput::Status::Failed);
  EXPECT_EQ(run(spin_cw, start, 20.0, &cm).status, RecoveryOutput::Status::Failed);

  Escape to_room;
  bool touched = true;
  const RunResult r = run_checked(to_room, start, cm, &touched);
  EXPECT_EQ(r.status, RecoveryOutput::Status::Done);
  EXPECT_FALSE(touched);
  EXPECT_GT(r.pose.y, 1.0);  // it had to leave the corridor
  ASSERT_FALSE(to_room.moves().empty());
  for (const EscapeMove& m : to_room.moves()) EXPECT_TRUE((m.distance == 0.0) != (m.angle == 0.0));
  // Where it stopped, the box may turn all the way round (1 cm of slack for the drive's error).
  CollisionCheckConfig slack;
  slack.contact_margin = 0.01;
  EXPECT_FALSE(CollisionChecker(slack).rotation_collides(cm, r.pose, 2.0 * M_PI));

  Escape back_down;
  back_down.set_path(Path{{0.775, 0.75}, {0.775, 0.1}});
  const RunResult down = run_checked(back_down, start, cm, &touched);
  EXPECT_EQ(down.status, RecoveryOutput::Status::Done);
  EXPECT_FALSE(touched);
  EXPECT_GT(down.max_y, 1.0);                                    // turned round in the open
  EXPECT_LE(down.pose.y, 0.75 - EscapeConfig{}.progress + 0.01);  // and came back down past the start
  EXPECT_LE(std::abs(wrap_angle(down.pose.yaw + M_PI / 2)), EscapeConfig{}.align_tolerance + 0.03);
}

// In a corridor closed at the top, too narrow for a whole turn, a robot 0.4 rad off the path's
// bearing (up the corridor) turns until it faces along it and drives on up it.
TEST(Escape, TurnsToFaceThePathWhereNoWholeTurnFits) {
  const Costmap cm = narrow_corridor(true);
  const Pose2 start{0.775, 0.4, M_PI / 2 + 0.4};
  Escape escape;
  escape.set_path(Path{{0.775, 0.4}, {0.775, 0.8}});
  bool touched = true;
  const RunResult r = run_checked(escape, start, cm, &touched);
  EXPECT_EQ(r.status, RecoveryOutput::Status::Done);
  EXPECT_FALSE(touched);
  ASSERT_FALSE(escape.moves().empty());
  EXPECT_LT(escape.moves()[0].angle, 0.0);  // clockwise first, the short way
  EXPECT_LE(std::abs(wrap_angle(r.pose.yaw - M_PI / 2)), EscapeConfig{}.align_tolerance + 0.03);
  EXPECT_GE(r.pose.y, 0.4 + EscapeConfig{}.progress - 0.01);
}

TEST(Escape, DoneAtOnceWithoutAPathInTheOpenAndFailsWhenBoxedIn) {
  const Costmap open = narrow_corridor(false);
  Escape free;
  bool touched = true;
  const RunResult done = run_checked(free, Pose2{2.0, 2.0, 0.3}, open, &touched);
  EXPECT_EQ(done.status, RecoveryOutput::Status::Done);
  EXPECT_EQ(done.time, 0.0);
  EXPECT_TRUE(free.moves().empty());

  // Closed at both ends, 0.9 m long: nowhere in it may the box turn round, nor face down it.
  const Costmap closed = narrow_corridor(true);
  const Pose2 start{0.775, 0.5, M_PI / 2};
  for (const Path& path : {Path{}, Path{{0.775, 0.5}, {0.775, 0.1}}}) {
    Escape boxed;
    boxed.set_path(path);
    const RunResult failed = run_checked(boxed, start, closed, &touched);
    EXPECT_EQ(failed.status, RecoveryOutput::Status::Failed) << path.size();
    EXPECT_EQ(failed.time, 0.0);
    EXPECT_EQ(failed.pose.y, start.y);
  }
}

// Where the coarse moves find no way, the fine ones are tried. Here the coarse moves are too big
// to fit (a quarter turn swings the corners into the walls, a 0.5 m step hits the closed top), so
// only the fine round (2.5 cm, 0.1 rad) turns the robot 0.4 rad to face up the corridor.
TEST(Escape, FallsBackToFinerMovesWhereTheCoarseOnesFindNoWay) {
  const Costmap cm = narrow_corridor(true);
  const Pose2 start{0.775, 0.4, M_PI / 2 + 0.4};
  const Path path{{0.775, 0.4}, {0.775, 0.8}};
  EscapeConfig coarse;
  coarse.step = 0.5;
  coarse.turn = M_PI / 2;
  Escape escape(coarse);
  escape.set_path(path);
  bool touched = true;
  const RunResult r = run_checked(escape, start, cm, &touched);
  EXPECT_EQ(r.status, RecoveryOutput::Status::Done);
  EXPECT_FALSE(touched);
  ASSERT_FALSE(escape.moves().empty());
  for (const EscapeMove& m : escape.moves()) {
    const double units = m.angle != 0.0 ? m.angle / coarse.fine_turn : m.distance / coarse.fine_step;
    EXPECT_NEAR(units, std::round(units), 1e-9) << "a sum of fine moves";
  }
  EXPECT_LE(std::abs(wrap_angle(r.pose.yaw - M_PI / 2)), coarse.align_tolerance + 0.03);

  // Without the fine round (one expansion is no search) it fails where it stands.
  EscapeConfig no_fine = coarse;
  no_fine.fine_max_expansions = 1;
  Escape stuck(no_fine);
  stuck.set_path(path);
  EXPECT_EQ(run_checked(stuck, start, cm, &touched).status, RecoveryOutput::Status::Failed);
}

// With a path the search cannot get along within its radius (it runs right, through the corridor's
// wall, and 0.45 m of progress would take the robot 0.54 m from its start), the escape aims for a
// pose where the box may turn all the way round instead: up into the open, 0.45 m away.
TEST(Escape, AimsForATurnWhereNoProgressAlongThePathIsWithinReach) {
  const Costmap cm = narrow_corridor(false);
  const Pose2 start{0.775, 0.75, M_PI / 2};
  EscapeConfig c;
  c.progress = 0.45;
  Escape escape(c);
  escape.set_path(Path{{0.775, 0.75}, {1.5, 0.75}});
  bool touched = true;
  const RunResult r = run_checked(escape, start, cm, &touched);
  EXPECT_EQ(r.status, RecoveryOutput::Status::Done);
  EXPECT_FALSE(touched);
  EXPECT_GT(r.pose.y, 1.0);  // out of the corridor
  CollisionCheckConfig slack;
  slack.contact_margin = 0.01;
  EXPECT_FALSE(CollisionChecker(slack).rotation_collides(cm, r.pose, 2.0 * M_PI));
}

TEST(Escape, FailsWithoutACostmap) {
  Escape escape;
  ControlInput in;  // no costmap: nothing to plan on
  EXPECT_EQ(escape.update(in).status, RecoveryOutput::Status::Failed);
  EXPECT_EQ(escape.update(in).status, RecoveryOutput::Status::Failed);
}

TEST(Escape, RejectsBadConfig) {
  EscapeConfig c;
  c.turn = 0.0;
  EXPECT_THROW(Escape{c}, ParameterError);
  c = {};
  c.search_radius = 0.01;
  EXPECT_THROW(Escape{c}, ParameterError);
  c = {};
  c.max_expansions = 0;
  EXPECT_THROW(Escape{c}, ParameterError);
  c = {};
  c.progress = 0.0;
  EXPECT_THROW(Escape{c}, ParameterError);
  c = {};
  c.fine_step = 0.0;
  EXPECT_THROW(Escape{c}, ParameterError);
  c = {};
  c.fine_turn = 4.0;
  EXPECT_THROW(Escape{c}, ParameterError);
}

// A robot that drove 1 m forward into a dead end 0.45 m wide (too narrow to turn in) backs out along
// the track it came by, to its far end; without a track, or with one its back cannot follow, it
// fails at once.
TEST(Retrace, BacksOutAlongTheTrackItCameBy) {
  const Costmap cm = narrow_corridor(false);  // open at the top (y = 1 m), closed at the bottom
  Path track;
  for (int k = 0; k <= 60; ++k) track.push_back({0.775, 1.8 - 0.02 * k});  // drove down from y 1.8 to 0.6
  const Pose2 wedged{0.775, 0.6, -M_PI / 2};
  Retrace retrace;
  retrace.set_track(track);
  const RunResult r = run(retrace, wedged, 60.0, &cm);
  EXPECT_EQ(r.status, RecoveryOutput::Status::Done);
  EXPECT_NEAR(r.pose.y, 1.6, 0.05) << "1 m back along the track";
  EXPECT_NEAR(r.pose.x, 0.775, 0.03);
  EXPECT_NEAR(wrap_angle(r.pose.yaw + M_PI / 2), 0.0, 0.1) << "it reversed, it did not turn round";
  EXPECT_LT(r.max_v, 0.0) << "only backwards";

  Retrace no_track;
  EXPECT_EQ(run(no_track, wedged, 5.0, &cm).status, RecoveryOutput::Status::Failed);
  Retrace sideways;
  Path beside;
  for (int k = 0; k <= 30; ++k) beside.push_back({0.2 + 0.02 * k, 0.6});  // came in from the side: its back faces up
  sideways.set_track(beside);
  EXPECT_EQ(run(sideways, wedged, 5.0, &cm).status, RecoveryOutput::Status::Failed);
}

TEST(RetraceConfig, RejectsBadValues) {
  RetraceConfig c;
  c.distance = 0.0;
  EXPECT_THROW(Retrace{c}, ParameterError);
  c = {};
  c.max_heading_error = 4.0;
  EXPECT_THROW(Retrace{c}, ParameterError);
  c = {};
  c.speed = std::nan("");
  EXPECT_THROW(Retrace{c}, ParameterError);
}

// Ends after a fixed number of updates with a chosen status, logging when it runs.
class Scripted final : public RecoveryBehavior {
 public:
  Scripted(std::string name, int steps, RecoveryOutput::Status end, std::vector<std::string>* log)
      : name_(std::move(name)), steps_(steps), end_(end), log_(log) {}
  std::string name() const override { return name_; }
  void reset() override { count_ = 0; }
  RecoveryOutput update(const ControlInput&) override {
    log_->push_back(name_);
    RecoveryOutput out;
    if (++count_ >= steps_) out.status = end_;
    out.command.omega = 0.1;
    return out;
  }

 private:
  std::string name_;
  int steps_;
  RecoveryOutput::Status end_;
  std::vector<std::string>* log_;
  int count_ = 0;
};

TEST(RecoverySequence, RunsInOrderAndRecordsFailures) {
  std::vector<std::string> log;
  std::vector<std::unique_ptr<RecoveryBehavior>> b;
  b.push_back(std::make_unique<Scripted>("a", 2, RecoveryOutput::Status::Done, &log));
  b.push_back(std::make_unique<Scripted>("b", 1, RecoveryOutput::Status::Failed, &log));
  b.push_back(std::make_unique<Scripted>("c", 3, RecoveryOutput::Status::Done, &log));
  RecoverySequence seq(std::move(b));
  ControlInput in;
  std::vector<RecoveryOutput::Status> statuses;
  for (int i = 0; i < 10; ++i) {
    const RecoveryOutput out = seq.update(in);
    statuses.push_back(out.status);
    if (out.status == RecoveryOutput::Status::Done) break;
  }
  EXPECT_EQ(log, (std::vector<std::string>{"a", "a", "b", "c", "c", "c"}));
  // a's end hands over to b in the same step, whose failure hands over to c.
  ASSERT_EQ(statuses.size(), 4u);
  EXPECT_EQ(statuses.back(), RecoveryOutput::Status::Done);
  EXPECT_EQ(seq.outcomes(), (std::vector<RecoveryOutput::Status>{RecoveryOutput::Status::Done,
                                                                  RecoveryOutput::Status::Failed,
                                                                  RecoveryOutput::Status::Done}));
  EXPECT_EQ(seq.current_name(), "");
  seq.reset();
  EXPECT_EQ(seq.current(), 0u);
  EXPECT_TRUE(seq.outcomes().empty());
}

TEST(RecoverySequence, RunsTheLastResortOnlyWhenNothingMovedTheRobot) {
  using Status = RecoveryOutput::Status;
  for (const bool moves : {false, true}) {
    std::vector<std::string> log;
    std::vector<std::unique_ptr<RecoveryBehavior>> b;
    // Turning at 0.1 rad/s for 1.5 s moves the robot 0.15 rad; failing at once moves it not at all.
    b.push_back(std::make_unique<Scripted>("a", moves ? 30 : 1, moves ? Status::Done : Status::Failed, &log));
    RecoverySequence seq(std::move(b), std::make_unique<Scripted>("last", 2, Status::Done, &log));
    std::vector<std::string> names;
    EXPECT_EQ(run(seq, Pose2{}, 10.0, nullptr, nullptr, &names).status, Status::Done);
    const bool ran = std::find(log.begin(), log.end(), "last") != log.end();
    EXPECT_EQ(ran, !moves) << moves;
    EXPECT_EQ(seq.outcomes().size(), moves ? 1u : 2u);
    if (!moves) {
      EXPECT_EQ(names, (std::vector<std::string>{"last", ""}));
    }
  }
}

// A stall where the behaviours have already been tried: reset_to_last_resort() skips them and runs
// the last resort at once, even though they would move the robot; without a last resort it is a
// plain reset.
TEST(RecoverySequence, ResetToLastResortSkipsTheBehaviours) {
  using Status = RecoveryOutput::Status;
  std::vector<std::string> log;
  std::vector<std::unique_ptr<RecoveryBehavior>> b;
  b.push_back(std::make_unique<Scripted>("a", 30, Status::Done, &log));
  RecoverySequence seq(std::move(b), std::make_unique<Scripted>("last", 2, Status::Done, &log));
  seq.reset_to_last_resort();
  EXPECT_EQ(seq.current_name(), "last");
  EXPECT_EQ(run(seq, Pose2{}, 10.0).status, Status::Done);
  EXPECT_EQ(log, (std::vector<std::string>{"last", "last"}));
  EXPECT_EQ(seq.outcomes(), (std::vector<Status>{Status::Done}));
  // The next plain reset runs the behaviours again (and, as they moved the robot, not the last resort).
  log.clear();
  seq.reset();
  EXPECT_EQ(run(seq, Pose2{}, 10.0).status, Status::Done);
  EXPECT_EQ(log, std::vector<std::string>(30, "a"));

  std::vector<std::string> plain_log;
  std::vector<std::unique_ptr<RecoveryBehavior>> only;
  only.push_back(std::make_unique<Scripted>("a", 2, Status::Done, &plain_log));
  RecoverySequence plain(std::move(only));
  plain.reset_to_last_resort();
  EXPECT_EQ(run(plain, Pose2{}, 10.0).status, Status::Done);
  EXPECT_EQ(plain_log, (std::vector<std::string>{"a", "a"}));
}

// The first behaviour that works: a failure hands over to the next in the same step; reset_from
// skips the ones before a stage; Failed once all have failed.
TEST(Fallback, RunsTheNextWhereOneFails) {
  using Status = RecoveryOutput::Status;
  std::vector<std::string> log;
  const auto make = [&](Status first) {
    std::vector<std::unique_ptr<RecoveryBehavior>> b;
    b.push_back(std::make_unique<Scripted>("escape", 1, first, &log));
    b.push_back(std::make_unique<Scripted>("retrace", 2, Status::Done, &log));
    return Fallback(std::move(b));
  };
  Fallback fails_first = make(Status::Failed);
  EXPECT_EQ(fails_first.name(), "escape");
  EXPECT_EQ(run(fails_first, Pose2{}, 10.0).status, Status::Done);
  EXPECT_EQ(log, (std::vector<std::string>{"escape", "retrace", "retrace"}));
  EXPECT_EQ(fails_first.name(), "retrace");
  log.clear();
  Fallback works_first = make(Status::Done);
  EXPECT_EQ(run(works_first, Pose2{}, 10.0).status, Status::Done);
  EXPECT_EQ(log, (std::vector<std::string>{"escape"}));
  log.clear();
  works_first.reset_from(1);
  EXPECT_EQ(run(works_first, Pose2{}, 10.0).status, Status::Done);
  EXPECT_EQ(log, (std::vector<std::string>{"retrace", "retrace"}));
  log.clear();
  works_first.reset_from(7);  // past the last: the last
  EXPECT_EQ(works_first.name(), "retrace");
  std::vector<std::unique_ptr<RecoveryBehavior>> both_fail;
  both_fail.push_back(std::make_unique<Scripted>("a", 1, Status::Failed, &log));
  both_fail.push_back(std::make_unique<Scripted>("b", 1, Status::Failed, &log));
  Fallback none(std::move(both_fail));
  EXPECT_EQ(run(none, Pose2{}, 10.0).status, Status::Failed);
  EXPECT_THROW(Fallback(std::vector<std::unique_ptr<RecoveryBehavior>>{}), ParameterError);
}

// A robot wedged where it can neither back up nor turn (a corridor too narrow to turn in, a dead
// end behind): the default sequence's back-up and spin fail, so the escape runs and gets it out.
TEST(RecoverySequence, DefaultEscapesAWedgeWhereBackUpAndSpinFail) {
  Costmap cm = narrow_corridor(false);
  for (int x = 10; x <= 20; ++x) cm.at({x, 12}) = Costmap::kLethal;  // a dead end at y 0.60..0.65
  RecoverySequence seq = make_default_recovery(WaitConfig{0.5});
  std::vector<std::string> names;
  // The 0.21 m disc reaches 1 cm into the dead end, so backing up is refused.
  const RunResult r = run(seq, Pose2{0.775, 0.85, M_PI / 2}, 120.0, &cm, nullptr, &names);
  EXPECT_EQ(r.status, RecoveryOutput::Status::Done);
  EXPECT_EQ(names, (std::vector<std::string>{"wait", "escape", ""}));
  EXPECT_EQ(seq.outcomes(), (std::vector<RecoveryOutput::Status>{RecoveryOutput::Status::Done,
                                                                  RecoveryOutput::Status::Failed,
                                                                  RecoveryOutput::Status::Failed,
                                                                  RecoveryOutput::Status::Done}));
  EXPECT_GT(r.pose.y, 1.0);  // out of the corridor, where it may turn round
}

TEST(RecoverySequence, DefaultIsWaitBackUpSpinEscape) {
  const Costmap cm(GridGeometry{60, 40, 0.05, {0.0, 0.0}}, 0);
  RecoverySequence seq = make_default_recovery(WaitConfig{0.5});
  std::vector<std::string> names;
  const RunResult r = run(seq, Pose2{1.5, 1.0, 0.0}, 30.0, &cm, nullptr, &names);
  EXPECT_EQ(r.status, RecoveryOutput::Status::Done);
  // The back-up and the spin moved the robot: the escape, the last resort, does not run.
  EXPECT_EQ(names, (std::vector<std::string>{"wait", "back_up", "spin", ""}));
  ASSERT_EQ(seq.size(), 3u);
  EXPECT_EQ(seq.outcomes(), std::vector<RecoveryOutput::Status>(3, RecoveryOutput::Status::Done));
  EXPECT_NEAR(r.pose.x, 1.35, 0.01);
  EXPECT_NEAR(wrap_angle(r.pose.yaw - M_PI / 2), 0.0, 0.05);
}

}  // namespace
}  // namespace fhdrl
