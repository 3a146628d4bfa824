// Whole scan sequences: changed regions, agreement of the two backends, agreement with the ground
// truth, and the .bt export.
#include <fhdrl/core/ascii_grid.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/io/map_io.hpp>
#include <fhdrl/mapping/log_odds_mapper.hpp>
#include <fhdrl/mapping/mapper.hpp>
#include <fhdrl/mapping/octomap_mapper.hpp>

#include <gtest/gtest.h>

#include <climits>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "mapping/scan_fixture.hpp"

namespace fhdrl {
namespace {

const char* kRooms = R"(
  ################################################
  #..............#...............................#
  #..............#...............................#
  #..............#...........#########...........#
  #..............#...........#???????#...........#
  #..........................#???????#...........#
  #..........................#???????#...........#
  #..........................####.####...........#
  #..............#...............................#
  #..............#...............................#
  #..............#...............................#
  #####.......####################.......#########
  #..............................#...............#
  #..............................#...............#
  #..........#####...............#...............#
  #..........#???#...............................#
  #..........#???#...............................#
  #..........#####...............................#
  #..............................#...............#
  #..............................#...............#
  #..............................#...............#
  #..............................#...............#
  #..............................#...............#
  ################################################
)";

OccupancyGrid rooms() { return grid_from_ascii(kRooms, 0.05, {-0.7, 0.3}); }

struct ScanRun {
  std::vector<Pose2> poses;
  std::vector<LaserScan> scans;
};

ScanRun scans_along_path(const OccupancyGrid& truth, int count, int clearance, double range_max = 3.5) {
  ScanRun run;
  run.poses = test::path_poses(truth, count, clearance);
  for (const Pose2& p : run.poses) run.scans.push_back(test::simulate_scan(truth, p, 360, range_max));
  return run;
}

CellRect tight_box_of_changes(const OccupancyGrid& before, const OccupancyGrid& after) {
  int x0 = INT_MAX, y0 = INT_MAX, x1 = INT_MIN, y1 = INT_MIN;
  for (std::size_t i = 0; i < before.data.size(); ++i) {
    if (before.data[i] == after.data[i]) continue;
    const Cell c = before.geometry.cell(i);
    x0 = std::min(x0, c.x), y0 = std::min(y0, c.y), x1 = std::max(x1, c.x + 1), y1 = std::max(y1, c.y + 1);
  }
  return x0 <= x1 ? CellRect{x0, y0, x1, y1} : CellRect{};
}

struct Agreement {
  std::size_t known_in_either = 0;
  std::size_t same = 0;
  double fraction() const { return known_in_either ? static_cast<double>(same) / known_in_either : 1.0; }
};

Agreement compare(const OccupancyGrid& a, const OccupancyGrid& b) {
  Agreement r;
  for (std::size_t i = 0; i < a.data.size(); ++i) {
    if (a.data[i] == OccupancyGrid::kUnknown && b.data[i] == OccupancyGrid::kUnknown) continue;
    ++r.known_in_either;
    r.same += a.data[i] == b.data[i];
  }
  return r;
}

class SequenceTest : public ::testing::TestWithParam<std::string> {};

TEST_P(SequenceTest, LastChangedIsTheTightBoxOfTheCellsThatChanged) {
  const OccupancyGrid truth = rooms();
  const ScanRun run = scans_along_path(truth, 25, 2, 1.0);
  ASSERT_EQ(run.poses.size(), 25u);
  auto m = make_mapper(GetParam(), truth.geometry);
  int non_empty = 0;
  for (std::size_t k = 0; k < run.scans.size(); ++k) {
    const OccupancyGrid before = m->grid();
    m->integrate(run.scans[k], run.poses[k]);
    EXPECT_EQ(m->last_changed(), tight_box_of_changes(before, m->grid())) << "scan " << k;
    non_empty += !m->last_changed().empty();
  }
  EXPECT_GT(non_empty, 10);
  // The same scan over and over saturates every cell it sees, and then nothing changes any more.
  for (int k = 0; k < 10; ++k) m->integrate(run.scans.back(), run.poses.back());
  EXPECT_TRUE(m->last_changed().empty());
}

TEST_P(SequenceTest, MapMatchesTheGroundTruth) {
  const OccupancyGrid truth = rooms();
  const ScanRun run = scans_along_path(truth, 30, 2);
  auto m = make_mapper(GetParam(), truth.geometry);
  for (std::size_t k = 0; k < run.scans.size(); ++k) m->integrate(run.scans[k], run.poses[k]);
  std::size_t occupied = 0, occupied_right = 0, free = 0, free_right = 0, truth_free = 0, truth_free_seen = 0;
  for (std::size_t i = 0; i < truth.data.size(); ++i) {
    const CellState t = OccupancyGrid::classify(truth.data[i]);
    const CellState s = OccupancyGrid::classify(m->grid().data[i]);
    if (s == CellState::Occupied) ++occupied, occupied_right += t != CellState::Free;
    if (s == CellState::Free) ++free, free_right += t == CellState::Free;
    if (t == CellState::Free) ++truth_free, truth_free_seen += s != CellState::Unknown;
  }
  ASSERT_GT(occupied, 100u);
  EXPECT_GE(occupied_right, 0.99 * occupied) << occupied_right << " / " << occupied;
  EXPECT_GE(free_right, 0.99 * free) << free_right << " / " << free;
  // The path skips the top-right room, about a sixth of the free space.
  EXPECT_GE(truth_free_seen, 0.75 * truth_free) << truth_free_seen << " / " << truth_free;
  // The walled-in pocket (text rows 15-16, columns 12-14) can never be seen.
  EXPECT_TRUE(m->grid().is_unknown({13, 8}));
  EXPECT_TRUE(truth.is_unknown({13, 8}));
}

INSTANTIATE_TEST_SUITE_P(Backends, SequenceTest, ::testing::Values("logodds", "octomap"),
                         [](const auto& info) { return info.param; });

void expect_backends_agree(const OccupancyGrid& truth, const ScanRun& run, const MapperConfig& config = {}) {
  LogOddsMapper native(truth.geometry, config);
  OctoMapMapper octo(truth.geometry, config);
  for (std::size_t k = 0; k < run.scans.size(); ++k) {
    native.integrate(run.scans[k], run.poses[k]);
    octo.integrate(run.scans[k], run.poses[k]);
  }
  const Agreement a = compare(native.grid(), octo.grid());
  ASSERT_GT(a.known_in_either, 500u);
  EXPECT_GE(a.fraction(), 0.99) << a.same << " / " << a.known_in_either;
  // Where both saw a cell the same number of times the log-odds are bit-identical; allow the
  // few cells the two traversals split differently at cell corners.
  std::size_t equal_log_odds = 0, both_known = 0;
  for (std::size_t i = 0; i < truth.data.size(); ++i) {
    const Cell c = truth.geometry.cell(i);
    const auto ln = native.log_odds(c), lo = octo.log_odds(c);
    if (!ln || !lo) continue;
    ++both_known;
    equal_log_odds += *ln == *lo;
  }
  EXPECT_GE(equal_log_odds, 0.98 * both_known) << equal_log_odds << " / " << both_known;
}

TEST(BackendAgreement, AsciiRooms) {
  const OccupancyGrid truth = rooms();
  expect_backends_agree(truth, scans_along_path(truth, 30, 2));
}

TEST(BackendAgreement, AsciiRoomsUnderTheRangeNoiseModel) {
  // Hits marked 2 sigma beyond the range, free space ending at it: the same cells in both.
  const OccupancyGrid truth = rooms();
  MapperConfig config;
  config.range_noise_stddev = 0.02;
  expect_backends_agree(truth, scans_along_path(truth, 30, 2), config);
}

TEST(BackendAgreement, SharedMapTb3World) {
  const std::string dir = test::shared_maps_dir();
  const std::string yaml = dir + "/tb3_world.yaml";
  if (dir.empty() || !std::filesystem::exists(yaml)) GTEST_SKIP() << "no shared maps at '" << dir << "'";
  const OccupancyGrid truth = load_map(yaml).grid;
  const ScanRun run = scans_along_path(truth, 30, 3);
  ASSERT_EQ(run.poses.size(), 30u);
  expect_backends_agree(truth, run);
}

TEST(OctoMapFile, WriteBtReadsBackAsTheSameGrid) {
  const OccupancyGrid truth = rooms();
  const ScanRun run = scans_along_path(truth, 10, 2);
  OctoMapMapper m(truth.geometry);
  for (std::size_t k = 0; k < run.scans.size(); ++k) m.integrate(run.scans[k], run.poses[k]);
  const std::string path = ::testing::TempDir() + "fhdrl_mapping_roundtrip.bt";
  m.write_bt(path);
  const OccupancyGrid back = read_bt(path, truth.geometry);
  EXPECT_EQ(back.data, m.grid().data);
  EXPECT_GT(count_cells(back).occupied, 50u);
  EXPECT_GT(count_cells(back).free, 200u);

  GridGeometry other = truth.geometry;
  other.resolution = 0.1;
  EXPECT_THROW(read_bt(path, other), FormatError);
  std::remove(path.c_str());
}

TEST(OctoMapFile, BadPathsThrowTypedErrors) {
  const OccupancyGrid truth = rooms();
  OctoMapMapper m(truth.geometry);
  EXPECT_THROW(m.write_bt("/nonexistent-dir/x/map.bt"), FileError);
  EXPECT_THROW(read_bt("/nonexistent-dir/x/map.bt", truth.geometry), FileError);
  const std::string junk = ::testing::TempDir() + "fhdrl_mapping_junk.bt";
  std::ofstream(junk) << "not an octree\n";
  try {
    read_bt(junk, truth.geometry);
    FAIL() << "junk accepted";
  } catch (const FormatError& e) {
    EXPECT_EQ(e.path(), junk);
  }
  std::remove(junk.c_str());
}

}  // namespace
}  // namespace fhdrl
