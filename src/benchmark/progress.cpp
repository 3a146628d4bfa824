#include <fhdrl/benchmark/progress.hpp>

namespace fhdrl {

std::string format_clock(double seconds) {
  if (seconds < 0) return "--:--";
  char buf[32];
  const long t = static_cast<long>(seconds + 0.5);
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  return buf;
}

std::string progress_line(const BenchmarkProgress& p) {
  const int width = 30;
  const int filled = p.total > 0 ? p.done * width / p.total : width;
  char buf[256];
  std::snprintf(buf, sizeof buf, "[%-30s] %d/%d done  %d running  %d failed  elapsed %s  ETA %s ",
                std::string(static_cast<std::size_t>(filled), '#').c_str(), p.done, p.total, p.running, p.failed,
                format_clock(p.elapsed_s).c_str(), format_clock(p.eta_s).c_str());
  return buf;
}

void ProgressBar::update(const BenchmarkProgress& progress) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (progress.done < progress.total && now - last_ < std::chrono::milliseconds(250)) return;
  last_ = now;
  std::fprintf(stream_, "\r%s", progress_line(progress).c_str());
  std::fflush(stream_);
  drawn_ = true;
}

void ProgressBar::finish() {
  if (enabled_ && drawn_) std::fprintf(stream_, "\n");
}

}  // namespace fhdrl
