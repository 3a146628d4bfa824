#include <fhdrl/control/progress_monitor.hpp>
#include <fhdrl/core/error.hpp>

#include <gtest/gtest.h>

#include <limits>

namespace fhdrl {
namespace {

TEST(ProgressMonitor, TriggersAfterWindowWithoutMotion) {
  ProgressMonitor m;
  m.reset(100.0, Pose2{1.0, 1.0, 0.0});
  for (double t = 100.0; t < 109.9; t += 0.5) {
    m.update(t, Pose2{1.0 + 0.01 * (t - 100.0), 1.0, 0.0});  // creeps 0.1 m: under min_distance
    EXPECT_FALSE(m.no_progress()) << t;
  }
  m.update(110.0, Pose2{1.1, 1.0, 0.0});
  EXPECT_TRUE(m.no_progress());
  EXPECT_DOUBLE_EQ(m.time_without_progress(), 10.0);
  EXPECT_DOUBLE_EQ(m.last_progress_time(), 100.0);
  EXPECT_DOUBLE_EQ(m.start_time(), 100.0);
}

TEST(ProgressMonitor, MotionOrTurnResetsTheWindow) {
  ProgressMonitor m;
  m.update(0.0, Pose2{});  // first sample starts it
  m.update(9.0, Pose2{0.25, 0.0, 0.0});
  EXPECT_DOUBLE_EQ(m.last_progress_time(), 9.0);
  m.update(18.0, Pose2{0.3, 0.0, 0.0});
  EXPECT_FALSE(m.no_progress());
  m.update(19.0, Pose2{0.3, 0.0, 2.0});  // turned 2 rad > pi/2
  EXPECT_DOUBLE_EQ(m.last_progress_time(), 19.0);
  m.update(29.5, Pose2{0.3, 0.0, 2.0});
  EXPECT_TRUE(m.no_progress());
  m.reset(30.0, Pose2{0.3, 0.0, 2.0});
  EXPECT_FALSE(m.no_progress());
}

TEST(ProgressMonitor, RotationCanBeIgnoredAndConfigIsValidated) {
  ProgressMonitorConfig cfg;
  cfg.min_rotation = std::numeric_limits<double>::infinity();
  ProgressMonitor m(cfg);
  m.reset(0.0, Pose2{});
  m.update(5.0, Pose2{0.0, 0.0, 3.0});
  m.update(10.0, Pose2{0.0, 0.0, -3.0});
  EXPECT_TRUE(m.no_progress());
  cfg.window_s = 0.0;
  try {
    ProgressMonitor bad(cfg);
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "ProgressMonitorConfig.window_s");
  }
}

}  // namespace
}  // namespace fhdrl
