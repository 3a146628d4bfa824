// Progress text: the clock and the bar line.
#include <fhdrl/benchmark/progress.hpp>

#include <gtest/gtest.h>

namespace fhdrl {
namespace {

TEST(Progress, ClockAndBarLine) {
  EXPECT_EQ(format_clock(-1.0), "--:--");
  EXPECT_EQ(format_clock(0.4), "0:00:00");
  EXPECT_EQ(format_clock(3725.6), "1:02:06");
  BenchmarkProgress p;
  p.total = 4;
  p.done = 2;
  p.running = 1;
  p.elapsed_s = 12;
  p.eta_s = 12;
  EXPECT_EQ(progress_line(p), "[" + std::string(15, '#') + std::string(15, ' ') +
                                  "] 2/4 done  1 running  0 failed  elapsed 0:00:12  ETA 0:00:12 ");
}

}  // namespace
}  // namespace fhdrl
