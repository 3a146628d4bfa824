#include <fhdrl/exploration/trial.hpp>
#include <fhdrl/frontier/frontier_detector.hpp>
#include <fhdrl/frontier/incremental_frontiers.hpp>
#include <fhdrl/io/map_io.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "test_paths.hpp"

namespace fhdrl {
namespace {

using test::data_dir;
using test::shared_maps;

// The bounding box of the cells whose value differs between two grids of one geometry.
CellRect changed_cells(const OccupancyGrid& before, const OccupancyGrid& after) {
  CellRect r;
  const GridGeometry& g = after.geometry;
  for (std::size_t i = 0; i < g.size(); ++i)
    if (before.data[i] != after.data[i]) {
      const Cell c = g.cell(i);
      r = r.united({c.x, c.y, c.x + 1, c.y + 1});
    }
  return r;
}

// Over a whole trial, after every tick in which the robot's map changed (each holds at most one
// scan, and the moving-obstacle eraser's resets), the incremental frontiers fed only the changed
// rectangle equal a full detection of the map: the same frontiers, cells and geometry, in order.
void expect_equal_over_trial(const OccupancyGrid& world, ExplorationConfig config, std::uint64_t seed,
                             const std::string& name) {
  const Pose2 start = default_start_pose(world, config, seed);
  ExplorationTrial trial(world, config, start, seed);
  IncrementalFrontierDetector incremental(config.frontier);
  FrontierDetector full(config.frontier);
  OccupancyGrid previous = trial.explored();
  incremental.reset(previous);
  int compared = 0;
  trial.run([&](const ExplorationTrial& t) {
    const CellRect changed = changed_cells(previous, t.explored());
    if (changed.empty()) return;
    previous = t.explored();
    incremental.update(previous, changed);
    const std::vector<Frontier> got = incremental.frontiers();
    const std::vector<Frontier>& want = full.cluster(previous);
    ASSERT_EQ(got.size(), want.size()) << name << " at t = " << t.time();
    for (std::size_t k = 0; k < want.size(); ++k) {
      ASSERT_EQ(got[k].cells.size(), want[k].cells.size()) << name << " at t = " << t.time() << ", frontier " << k;
      for (std::size_t j = 0; j < want[k].cells.size(); ++j)
        ASSERT_EQ(got[k].cells[j], want[k].cells[j]) << name << " at t = " << t.time();
      ASSERT_EQ(got[k].centroid, want[k].centroid) << name << " at t = " << t.time();
      ASSERT_EQ(got[k].farthest, want[k].farthest) << name << " at t = " << t.time();
    }
    ++compared;
  });
  EXPECT_GT(compared, 100) << name;
  EXPECT_GT(trial.exploration_rate(), 50.0) << name << ": the trial should explore most of the map";
}

TEST(IncrementalFrontierDetector, EqualsAFullDetectionAfterEveryScanOfWholeTrials) {
  for (const char* name : {"scenario1", "scenario2"}) {
    const LoadedMap map = load_map(data_dir() + "/maps/" + name + ".yaml");
    expect_equal_over_trial(map.grid, ExplorationConfig{}, 1, name);
  }
  {
    ExplorationConfig octomap;
    octomap.mapper = "octomap";
    expect_equal_over_trial(load_map(data_dir() + "/maps/scenario1.yaml").grid, octomap, 2, "scenario1 octomap");
  }
  {
    // Moving obstacles: their marks come and go, and the eraser sets cells back to unknown or free.
    ExplorationConfig moving;
    moving.sim.obstacles.count = 6;
    moving.loop.time_limit_s = 3600.0;
    expect_equal_over_trial(load_map(data_dir() + "/maps/scenario2.yaml").grid, moving, 4, "scenario2 moving");
  }
}

TEST(IncrementalFrontierDetector, EqualsAFullDetectionAfterEveryScanOnSharedMaps) {
  const std::string dir = shared_maps();
  if (dir.empty() || !std::filesystem::exists(dir + "/tb3_world.yaml"))
    GTEST_SKIP() << "no shared maps at '" << dir << "'";
  for (const char* name : {"tb3_world", "stdr_simple_rooms"}) {
    const std::string yaml = dir + "/" + name + ".yaml";
    if (!std::filesystem::exists(yaml)) continue;
    expect_equal_over_trial(load_map(yaml).grid, ExplorationConfig{}, 1, name);
  }
}

}  // namespace
}  // namespace fhdrl
