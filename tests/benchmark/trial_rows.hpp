#pragma once
// Hand-made trials.csv rows and a per-test temporary directory for the benchmark suites.
#include <fhdrl/benchmark/trials_csv.hpp>

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <string>

namespace fhdrl::test {

inline TrialRow row(const std::string& map, const std::string& method, std::uint64_t seed, double dist, double time,
                    double rate = 99.0, int collisions = 0) {
  TrialRow r;
  r.map = map;
  r.method = method;
  r.seed = seed;
  r.selector = method;
  r.controller = "classical";
  r.completed = true;
  r.end_reason = "no_frontiers";
  r.distance_m = dist;
  r.time_s = time;
  r.exploration_rate = rate;
  r.collisions = collisions;
  r.goals = 3;
  r.wall_s = 0.25;
  return r;
}

inline TrialRow failed_row(const std::string& map, const std::string& method, std::uint64_t seed) {
  TrialRow r = row(map, method, seed, 0.0, 0.0, 0.0);
  r.failed = true;
  r.completed = false;
  r.end_reason.clear();
  r.error = "boom, \"quoted\"\nsecond line";
  return r;
}

// A fresh directory per test, removed afterwards.
// A fresh directory per test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    path_ = std::filesystem::temp_directory_path() / ("fhdrl_bench_test_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string str() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace fhdrl::test
