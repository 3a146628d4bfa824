// scripts/make_office_map.py, the held-out benchmark's map generator, keeps its promises: the same
// seed gives the same bytes, and every room is reachable, so that a trial there can complete.
#include <fhdrl/exploration/explorable_area.hpp>
#include <fhdrl/exploration/exploration_config.hpp>
#include <fhdrl/io/map_io.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "scratch_dir.hpp"
#include "test_paths.hpp"

namespace fhdrl {
namespace {

bool python_available() { return std::system("python3 -c pass > /dev/null 2>&1") == 0; }

std::string generate(const std::filesystem::path& out, int seed) {
  const std::string script = test::data_dir() + "/../scripts/make_office_map.py";
  const std::string command =
      "python3 " + script + " --out " + out.string() + " --seed " + std::to_string(seed) + " > /dev/null";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  return (out / ("office_" + std::to_string(seed) + ".yaml")).string();
}

std::string bytes_of(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(OfficeMaps, TheSameSeedGivesTheSameBytes) {
  if (!python_available()) GTEST_SKIP() << "python3 not available";
  const std::filesystem::path a = test::fresh_dir("office_a"), b = test::fresh_dir("office_b");
  generate(a, 3);
  generate(b, 3);
  generate(b, 4);
  EXPECT_EQ(bytes_of((a / "office_3.pgm").string()), bytes_of((b / "office_3.pgm").string()));
  EXPECT_EQ(bytes_of((a / "office_3.yaml").string()), bytes_of((b / "office_3.yaml").string()));
  EXPECT_NE(bytes_of((b / "office_3.pgm").string()), bytes_of((b / "office_4.pgm").string()));
  std::filesystem::remove_all(a);
  std::filesystem::remove_all(b);
}

// Every free cell with 0.3 m of floor around it (where the 0.31 m wide robot stands with room to
// spare) lies in the area a robot starting anywhere can reach: no room is sealed off, no door
// blocked by a wall that ends in it or by furniture.
TEST(OfficeMaps, EveryRoomIsReachable) {
  if (!python_available()) GTEST_SKIP() << "python3 not available";
  const std::filesystem::path out = test::fresh_dir("office_rooms");
  const ExplorationConfig config;
  for (int seed = 1; seed <= 6; ++seed) {
    const OccupancyGrid grid = load_map(generate(out, seed)).grid;
    const GridGeometry& g = grid.geometry;
    const int r = static_cast<int>(std::ceil(0.3 / g.resolution));
    const auto roomy = [&](int x, int y) {
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx) {
          const Cell c{x + dx, y + dy};
          if (dx * dx + dy * dy > r * r) continue;
          if (!g.contains(c) || grid.state(c) != CellState::Free) return false;
        }
      return true;
    };
    std::vector<Cell> roomy_cells;
    for (int y = 0; y < g.height; ++y)
      for (int x = 0; x < g.width; ++x)
        if (roomy(x, y)) roomy_cells.push_back({x, y});
    ASSERT_GT(roomy_cells.size(), 1000u) << seed;
    const Cell first = roomy_cells.front();
    const ExplorableArea area(grid, Pose2{g.center(first).x(), g.center(first).y(), 0.0}, config.inflation);
    std::size_t missed = 0;
    for (const Cell& c : roomy_cells) missed += area.mask()[g.index(c)] ? 0 : 1;
    EXPECT_EQ(missed, 0u) << "seed " << seed << ": " << missed << " of " << roomy_cells.size()
                          << " roomy cells unreachable from " << first.x << "," << first.y;
  }
  std::filesystem::remove_all(out);
}

}  // namespace
}  // namespace fhdrl
