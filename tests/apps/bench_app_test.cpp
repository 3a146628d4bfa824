// Runs the built fhdrl_bench: SIGKILL midway and rerun must leave every trial exactly once; shards
// merged through the app give the same trials; the exit status follows apps/app_common.hpp.
#include <fhdrl/benchmark/trials_csv.hpp>
#include <fhdrl/io/atomic_file.hpp>

#include "apps/app_runner.hpp"
#include "test_paths.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

namespace fhdrl {
namespace {

namespace fs = std::filesystem;

std::string binary() { return test::app_binary("fhdrl_bench"); }

std::string scenario1() {
  return test::data_dir() + "/maps/scenario1.yaml";
}

// Starts fhdrl_bench with the arguments, stdout/stderr to `log`; returns its pid.
pid_t spawn(const std::vector<std::string>& args, const std::string& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    FILE* out = std::freopen(log.c_str(), "w", stdout);
    if (out == nullptr || ::dup2(::fileno(stdout), 2) < 0) ::_exit(126);
    std::vector<char*> argv;
    std::string bin = binary();
    argv.push_back(bin.data());
    std::vector<std::string> copy = args;
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(bin.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

int wait_exit(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::size_t complete_rows(const std::string& csv) {
  try {
    return read_trials_csv(csv).size();
  } catch (const std::exception&) {
    return 0;
  }
}

class BenchApp : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(binary())) GTEST_SKIP() << "fhdrl_bench not built at " << binary();
    if (!fs::exists(scenario1())) GTEST_SKIP() << "no " << scenario1();
    dir_ = fs::temp_directory_path() / ("fhdrl_bench_app_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  std::vector<std::string> args(const std::string& out, const std::string& extra = {}) const {
    std::vector<std::string> a{"--maps", scenario1(), "--methods", "nf,fh", "--seeds", "4", "--jobs", "1",
                               "--time-limit", "60", "--no-figures", "--out", out};
    if (!extra.empty()) {
      a.push_back("--shard");
      a.push_back(extra);
    }
    return a;
  }
  fs::path dir_;
};

// The exit-status rule: 2 when a trial failed or did not complete, else 0.
int expected_exit(const std::vector<TrialRow>& rows) {
  for (const TrialRow& r : rows)
    if (!r.completed || r.failed) return 2;
  return 0;
}

TEST_F(BenchApp, KilledMidwayThenRerunHasEveryTrialOnce) {
  const std::string out = (dir_ / "run").string(), csv = out + "/trials.csv";
  const pid_t pid = spawn(args(out), (dir_ / "first.log").string());
  ASSERT_GT(pid, 0);
  std::size_t at_kill = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    at_kill = complete_rows(csv);
    if (at_kill >= 1) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "fhdrl_bench finished before it could be killed";
  ASSERT_GE(at_kill, 1u);
  const std::size_t after_kill = complete_rows(csv);
  ASSERT_LT(after_kill, 8u) << "every trial was done before the kill; the test proves nothing";

  // 60 s is too short for most scenario I runs to complete: the run reports that with exit 2.
  const int second = wait_exit(spawn(args(out), (dir_ / "second.log").string()));
  const auto rows = read_trials_csv(csv);
  EXPECT_EQ(second, expected_exit(rows)) << read_file((dir_ / "second.log").string());
  std::map<std::tuple<std::string, std::string, std::uint64_t>, int> count;
  for (const auto& r : rows) ++count[{r.map, r.method, r.seed}];
  EXPECT_EQ(rows.size(), 8u);
  EXPECT_EQ(count.size(), 8u);
  for (const auto& [key, n] : count) EXPECT_EQ(n, 1) << std::get<1>(key) << " seed " << std::get<2>(key);
  const std::string log = read_file((dir_ / "second.log").string());
  EXPECT_NE(log.find(std::to_string(after_kill) + " already done"), std::string::npos) << log;
  EXPECT_TRUE(fs::exists(out + "/table.md"));
}

TEST_F(BenchApp, ASecondRunIntoTheSameFolderIsRefusedWhileTheFirstRuns) {
  // Two processes appending to one trials.csv used to record the same trials twice.
  const std::string out = (dir_ / "locked").string();
  const pid_t first = spawn(args(out), (dir_ / "first.log").string());
  ASSERT_GT(first, 0);
  // Wait until the first run holds the folder (its trials.csv or lock exists).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (std::chrono::steady_clock::now() < deadline && !fs::exists(out + "/.lock"))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const int second = wait_exit(spawn(args(out), (dir_ / "second.log").string()));
  const bool first_still_running = ::waitpid(first, nullptr, WNOHANG) == 0;
  wait_exit(first);
  if (!first_still_running) GTEST_SKIP() << "the first run ended before the second started";
  EXPECT_EQ(second, 1) << read_file((dir_ / "second.log").string());
  EXPECT_NE(read_file((dir_ / "second.log").string()).find("another fhdrl_bench"), std::string::npos);
  const auto rows = read_trials_csv(out + "/trials.csv");
  std::set<std::tuple<std::string, std::string, std::uint64_t>> keys;
  for (const auto& r : rows) keys.insert({r.map, r.method, r.seed});
  EXPECT_EQ(keys.size(), rows.size()) << "a trial recorded twice";
}

TEST_F(BenchApp, ShardsMergeIntoTheWholeRun) {
  const std::string a = (dir_ / "a").string(), b = (dir_ / "b").string(), m = (dir_ / "m").string();
  const int exit_a = wait_exit(spawn(args(a, "1/2"), (dir_ / "a.log").string()));
  ASSERT_EQ(exit_a, expected_exit(read_trials_csv(a + "/trials.csv"))) << read_file((dir_ / "a.log").string());
  const int exit_b = wait_exit(spawn(args(b, "2/2"), (dir_ / "b.log").string()));
  ASSERT_EQ(exit_b, expected_exit(read_trials_csv(b + "/trials.csv")));
  EXPECT_EQ(read_trials_csv(a + "/trials.csv").size(), 4u);
  EXPECT_EQ(read_trials_csv(b + "/trials.csv").size(), 4u);
  ASSERT_EQ(wait_exit(spawn({"--merge", a + "," + b, "--out", m}, (dir_ / "m.log").string())), 0)
      << read_file((dir_ / "m.log").string());
  EXPECT_EQ(read_trials_csv(m + "/trials.csv").size(), 8u);
  EXPECT_TRUE(fs::exists(m + "/table.md"));
  EXPECT_TRUE(fs::exists(m + "/figures/scenario1_rate_by_time.png"));
  EXPECT_TRUE(fs::exists(m + "/figures/scenario1_paths.png"));
  // Bad arguments are reported, not crashed on.
  EXPECT_EQ(wait_exit(spawn({"--maps", scenario1(), "--shard", "3/2", "--out", m}, (dir_ / "bad.log").string())), 1);
  EXPECT_NE(read_file((dir_ / "bad.log").string()).find("--shard"), std::string::npos);
}

TEST_F(BenchApp, HelpEndsWithTheExitCodes) {
  const test::AppRun help = test::run_app("fhdrl_bench", "--help");
  EXPECT_EQ(help.status, 0) << help.output;
  const auto at = help.output.find("Exit status: 0 done");
  ASSERT_NE(at, std::string::npos) << help.output;
  EXPECT_NE(help.output.find("2 it ran but some trial did not complete", at), std::string::npos) << help.output;
  EXPECT_NE(help.output.find("3 internal error", at), std::string::npos) << help.output;
  EXPECT_GT(at, help.output.find("--out")) << "the exit codes end the help";
}

TEST_F(BenchApp, ExitStatusIsTwoForFailedTrialsAndOneForBadInput) {
  // A missing actor makes every fh-td3 trial a failed row: the run itself goes on and says so.
  const std::string out = (dir_ / "failing").string(), log = (dir_ / "failing.log").string();
  EXPECT_EQ(wait_exit(spawn({"--maps", scenario1(), "--methods", "fh-td3", "--seeds", "1", "--jobs", "1", "--weights",
                             (dir_ / "missing.safetensors").string(), "--no-figures", "--out", out},
                            log)),
            2)
      << read_file(log);
  ASSERT_EQ(read_trials_csv(out + "/trials.csv").size(), 1u);
  EXPECT_TRUE(read_trials_csv(out + "/trials.csv")[0].failed);
  const std::string bad_log = (dir_ / "bad_method.log").string();
  EXPECT_EQ(wait_exit(spawn({"--maps", scenario1(), "--methods", "fastest", "--out", out}, bad_log)), 1);
  EXPECT_NE(read_file(bad_log).find("fhdrl_bench: error: "), std::string::npos) << read_file(bad_log);
  EXPECT_NE(read_file(bad_log).find("--methods"), std::string::npos) << read_file(bad_log);
}

TEST_F(BenchApp, ReferenceWritesTheToursAndTheRatioColumn) {
  const std::string out = (dir_ / "reference").string(), log = (dir_ / "reference.log").string();
  ASSERT_EQ(wait_exit(spawn({"--maps", scenario1(), "--methods", "nf", "--seeds", "1", "--jobs", "1", "--time-limit",
                             "300", "--no-figures", "--reference", "--out", out},
                            log)),
            0)
      << read_file(log);
  ASSERT_TRUE(fs::exists(out + "/reference.csv")) << read_file(log);
  const std::string csv = read_file(out + "/reference.csv");
  ASSERT_EQ(csv.rfind("map,seed,reference_distance_m,reference_time_s,viewpoints\nscenario1,1,", 0), 0u) << csv;
  const std::string line = csv.substr(csv.find('\n') + 1);
  const std::size_t field = line.find(',', line.find(',') + 1) + 1;  // after map and seed
  EXPECT_GT(std::stod(line.substr(field)), 0.0) << csv;
  const std::string table = read_file(out + "/table.md");
  EXPECT_NE(table.find("dist ÷ reference"), std::string::npos) << table;
  EXPECT_NE(table.find("upper bound on the optimal watchman route"), std::string::npos) << table;
}

}  // namespace
}  // namespace fhdrl
