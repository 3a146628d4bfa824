#pragma once
/// Progress of a benchmark run: the counts the runner reports and the bar fhdrl_bench draws.
#include <chrono>
#include <cstdio>
#include <string>

namespace fhdrl {

/// Counts for a progress display; `eta_s` is negative until a trial has finished.
struct BenchmarkProgress {
  int total = 0;    ///< jobs in this run (shard), including those already done before
  int done = 0;     ///< finished now or before (failed ones included)
  int skipped = 0;  ///< already in trials.csv when the run started
  int running = 0;
  int failed = 0;
  double elapsed_s = 0.0;
  double eta_s = -1.0;
};

/// Seconds as H:MM:SS (rounded); "--:--" for a negative (unknown) time.
std::string format_clock(double seconds);

/// One line of the bar: "[####    ] 4/8 done  1 running  0 failed  elapsed 0:00:12  ETA 0:00:12 ".
std::string progress_line(const BenchmarkProgress& progress);

/// A bar redrawn in place ("\r") on `stream`, at most every 250 ms until the last job; draws
/// nothing when disabled (not a terminal).
class ProgressBar {
 public:
  ProgressBar(std::FILE* stream, bool enabled) : stream_(stream), enabled_(enabled) {}
  void update(const BenchmarkProgress& progress);
  /// Ends the bar's line when one was drawn.
  void finish();

 private:
  std::FILE* stream_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace fhdrl
