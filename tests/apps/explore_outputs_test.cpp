// fhdrl_explore's outputs appear as a set: --out and a --video inside or beside it show up only when
// the trial has ended, so a killed or failed run leaves nothing at the requested paths.
#include <fhdrl/io/atomic_file.hpp>
#include <fhdrl/io/map_io.hpp>

#include "apps/app_runner.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "scratch_dir.hpp"
#include "test_paths.hpp"

namespace fhdrl {
namespace {

namespace fs = std::filesystem;

std::string shipped(const std::string& name) {
  return test::data_dir() + "/maps/" + name;
}

fs::path fresh_dir() { return test::fresh_dir("fhdrl_explore_out"); }

std::vector<std::string> names(const fs::path& dir) { return test::entry_names(dir); }

TEST(ExploreOutputs, AFinishedRunWritesTheSetAndNoTemporaries) {
  const fs::path dir = fresh_dir();
  const std::string out = (dir / "a" / "run").string();
  const test::AppRun run = test::run_app(
      "fhdrl_explore", "--map " + shipped("scenario1.yaml") + " --selector nf --seed 1 --out " + out +
                           " --video " + out + "/run.mp4",
      false);
  ASSERT_TRUE(run.status == 0 || run.status == 2) << run.output;  // it ran (2: not completed)
  EXPECT_EQ(names(out), (std::vector<std::string>{"map.pgm", "map.yaml", "run.mp4", "summary.json", "timeline.csv",
                                                  "trajectory.png"}));
  // The robot's own map, as map_saver writes it: it loads back on the ground truth's geometry,
  // with free, occupied and unknown cells (the walls' insides were never seen).
  const LoadedMap built = load_map(out + "/map.yaml");
  const LoadedMap truth = load_map(shipped("scenario1.yaml"));
  EXPECT_EQ(built.grid.geometry.width, truth.grid.geometry.width);
  EXPECT_EQ(built.grid.geometry.height, truth.grid.geometry.height);
  EXPECT_DOUBLE_EQ(built.grid.geometry.resolution, truth.grid.geometry.resolution);
  EXPECT_EQ(built.grid.geometry.origin, truth.grid.geometry.origin);
  int free = 0, occupied = 0, unknown = 0;
  for (std::size_t i = 0; i < built.grid.data.size(); ++i) {
    const CellState s = built.grid.state(built.grid.geometry.cell(i));
    free += s == CellState::Free;
    occupied += s == CellState::Occupied;
    unknown += s == CellState::Unknown;
  }
  EXPECT_GT(free, 0);
  EXPECT_GT(occupied, 0);
  EXPECT_GT(unknown, 0);
  EXPECT_EQ(names(dir), (std::vector<std::string>{"a"}));
  EXPECT_EQ(names(dir / "a"), (std::vector<std::string>{"run"}));
  EXPECT_NE(read_file(out + "/run.mp4").find("moov"), std::string::npos) << "a finished mp4";
  fs::remove_all(dir);
}

TEST(ExploreOutputs, AKilledRunLeavesNothingAtTheRequestedPaths) {
  const fs::path dir = fresh_dir();
  const std::string out = (dir / "run").string();
  const std::string video = (dir / "run.mp4").string();
  // Scenario III takes seconds; killed after one, the trial is still running.
  const std::string cmd = "timeout -s KILL 1 " + test::app_binary("fhdrl_explore") + " --map " +
                          shipped("scenario3.yaml") + " --selector nf --seed 1 --out " + out + " --video " + video +
                          " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) GTEST_SKIP() << "the run ended before it was killed";
  EXPECT_FALSE(fs::exists(out)) << "a half-written output folder";
  EXPECT_FALSE(fs::exists(video)) << "an unplayable video at the requested path";
  for (const std::string& left : names(dir)) EXPECT_EQ(left[0], '.') << "only hidden temporaries: " << left;
  fs::remove_all(dir);
}

TEST(ExploreOutputs, AnUnwritableOutIsBadInputBeforeTheTrial) {
  const fs::path dir = fresh_dir();
  write_file_atomically((dir / "file").string(), "x");
  const test::AppRun run =
      test::run_app("fhdrl_explore", "--map " + shipped("scenario1.yaml") + " --out " + (dir / "file" / "run").string());
  EXPECT_EQ(run.status, 1) << run.output;
  EXPECT_NE(run.output.find((dir / "file" / "run").string()), std::string::npos) << run.output;
  EXPECT_EQ(names(dir), (std::vector<std::string>{"file"}));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fhdrl
