// Runs the built fhdrl_frontiers binary and checks its JSON against the formulas evaluated here.
#include <fhdrl/core/occupancy_grid.hpp>
#include <fhdrl/io/map_io.hpp>

#include "apps/app_runner.hpp"
#include "test_paths.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

namespace fhdrl {
namespace {

namespace fs = std::filesystem;

using RunResult = test::AppRun;

RunResult run_app(const std::string& args, bool merge_stderr = true) {
  return test::run_app("fhdrl_frontiers", args, merge_stderr);
}

long double reference_D(long double d, long double a = 1.6L, long double b = 4.9L) {
  if (d == 0.0L) return 0.0L;
  const long double e = std::exp(d / b);
  const long double x = e * (1.0L - 1.0L / std::sinh(d / a));
  return std::tanh(e / (1.0L + std::exp(-x)));
}

// A free cell whose whole (2k+1)^2 neighbourhood is free, so it lies beyond the 0.21 m inscribed radius.
std::optional<Cell> open_cell(const OccupancyGrid& grid, int k) {
  const GridGeometry& g = grid.geometry;
  for (int y = k; y < g.height - k; y += 3)
    for (int x = k; x < g.width - k; x += 3) {
      bool ok = true;
      for (int dy = -k; dy <= k && ok; ++dy)
        for (int dx = -k; dx <= k && ok; ++dx) ok = grid.is_free({x + dx, y + dy});
      if (ok) return Cell{x, y};
    }
  return std::nullopt;
}

std::string pose_arg(double x, double y, double yaw) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%.6f,%.6f,%.3f", x, y, yaw);
  return buf;
}

void check_json(const std::string& text, const Vec2& robot, double alpha, double beta, double gamma) {
  const nlohmann::json j = nlohmann::json::parse(text);
  ASSERT_TRUE(j.contains("frontiers") && j.contains("chosen"));
  const auto& frontiers = j["frontiers"];
  for (std::size_t i = 0; i < frontiers.size(); ++i) {
    const auto& f = frontiers[i];
    EXPECT_EQ(f["id"].get<std::size_t>(), i);
    // The default min size, or the default min passage for a frontier that spans a passage.
    EXPECT_GE(f["length_m"].get<double>(), 0.5 - 1e-9);
    const Vec2 c(f["centroid"][0].get<double>(), f["centroid"][1].get<double>());
    const double D = static_cast<double>(reference_D((c - robot).norm(), alpha, beta));
    ASSERT_FALSE(f["D"].is_null());
    ASSERT_FALSE(f["O"].is_null());
    EXPECT_NEAR(f["D"].get<double>(), D, 1e-6) << "frontier " << i;
    const double O = f["O"].get<double>();
    EXPECT_GE(O, 0.0);
    EXPECT_LE(O, 1.0);
    EXPECT_NEAR(f["h"].get<double>(), gamma * D + (1.0 - gamma) * O, 1e-6) << "frontier " << i;
  }
  if (!j["chosen"].is_null()) {
    EXPECT_LT(j["chosen"].get<std::size_t>(), frontiers.size());
  }
}

TEST(FrontiersApp, JsonMatchesFormulasOnEverySharedMap) {
  const std::string maps = test::shared_maps();
  if (maps.empty() || !fs::is_directory(maps)) GTEST_SKIP() << "FHDRL_SHARED_MAPS not available";
  int checked = 0;
  std::size_t total_frontiers = 0;
  for (const auto& entry : fs::directory_iterator(maps)) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    const LoadedMap map = load_map(entry.path().string());
    const auto cell = open_cell(map.grid, static_cast<int>(std::ceil(0.35 / map.grid.geometry.resolution)));
    ASSERT_TRUE(cell.has_value());
    const Vec2 p = map.grid.geometry.center(*cell);
    const RunResult r = run_app("--json --map " + entry.path().string() + " --pose " + pose_arg(p.x(), p.y(), 0.0),
                                false);
    ASSERT_EQ(r.status, 0) << r.output;
    check_json(r.output, p, 1.6, 4.9, 0.4);
    total_frontiers += nlohmann::json::parse(r.output)["frontiers"].size();
    ++checked;
  }
  EXPECT_GT(checked, 0);
  // Most shared maps are fully explored, but willow_full's laser streaks leave many frontiers, so
  // the formula checks above did run on real data.
  EXPECT_GT(total_frontiers, 0u);
}

// A small map with unknown space, written with a PGM writer of our own: 0.1 m cells, a 6 x 4 m
// free room with an unknown half.
fs::path write_test_map(const fs::path& dir) {
  const int w = 60, h = 40;
  std::string pixels(static_cast<std::size_t>(w * h), static_cast<char>(254));
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      char& px = pixels[static_cast<std::size_t>(r * w + c)];
      if (r == 0 || r == h - 1 || c == 0 || c == w - 1) px = 0;
      else if (c > 35) px = static_cast<char>(205);
    }
  std::ofstream(dir / "room.pgm", std::ios::binary) << "P5\n" << w << " " << h << "\n255\n" << pixels;
  std::ofstream(dir / "room.yaml") << "image: room.pgm\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                                      "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  return dir / "room.yaml";
}

class FrontiersAppFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("fhdrl_frontiers_app_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    yaml_ = write_test_map(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_, yaml_;
};

TEST_F(FrontiersAppFiles, FindsTheFrontierWritesPngAndHonoursHeuristicFlags) {
  const fs::path png = dir_ / "f.png";
  const RunResult r = run_app("--json --map " + yaml_.string() + " --pose 1.5,2.0,0 --alpha 1.0 --beta 3.0 --gamma 0.3 --png " +
                                  png.string(),
                              false);
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  // One frontier: the free column x = 35 (cells 1..38 in y) next to the unknown half.
  ASSERT_EQ(j["frontiers"].size(), 1u);
  EXPECT_EQ(j["frontiers"][0]["cells"].get<int>(), 38);
  EXPECT_NEAR(j["frontiers"][0]["centroid"][0].get<double>(), 3.55, 1e-9);
  EXPECT_NEAR(j["frontiers"][0]["centroid"][1].get<double>(), 2.0, 1e-9);
  EXPECT_EQ(j["chosen"].get<int>(), 0);
  check_json(r.output, Vec2(1.5, 2.0), 1.0, 3.0, 0.3);
  EXPECT_TRUE(fs::exists(png));
  EXPECT_GT(fs::file_size(png), 100u);
  // Table output marks the chosen one.
  const RunResult t = run_app("--map " + yaml_.string() + " --pose 1.5,2.0,0");
  ASSERT_EQ(t.status, 0) << t.output;
  EXPECT_NE(t.output.find(" *    0 "), std::string::npos) << t.output;
}

// The --help example writes out/frontiers.png: a folder that does not exist yet is made (it was
// "cannot create a temporary file beside it"), and only once the figure is ready.
TEST_F(FrontiersAppFiles, PngIntoAFolderThatDoesNotExistYet) {
  const fs::path png = dir_ / "out" / "sub" / "frontiers.png";
  const RunResult r = run_app("--map " + yaml_.string() + " --pose 1.5,2.0,0 --png " + png.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_GT(fs::file_size(png), 100u);
  const fs::path never = dir_ / "never" / "f.png";
  const RunResult bad = run_app("--map " + yaml_.string() + " --pose 0.0,0.0,0 --png " + never.string());
  EXPECT_EQ(bad.status, 1) << bad.output;  // the pose is in the wall: no folder is made
  EXPECT_FALSE(fs::exists(dir_ / "never"));
}

TEST_F(FrontiersAppFiles, TourReportsGainAndOrderAndDrawsTheTour) {
  const fs::path png = dir_ / "tour.png";
  const RunResult r = run_app("--json --selector tour --map " + yaml_.string() + " --pose 1.5,2.0,0 --png " +
                                  png.string(),
                              false);
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  ASSERT_EQ(j["frontiers"].size(), 1u);
  const auto& f = j["frontiers"][0];
  // The unknown half is 23 x 38 cells of 0.01 m²: the viewpoint sees part of it, within 3.5 m.
  ASSERT_FALSE(f["gain_m2"].is_null());
  EXPECT_GT(f["gain_m2"].get<double>(), 1.0);
  EXPECT_LE(f["gain_m2"].get<double>(), 23 * 38 * 0.01 + 1e-9);
  EXPECT_EQ(f["tour_rank"].get<int>(), 0);
  EXPECT_EQ(j["tour"], nlohmann::json::array({0}));
  EXPECT_EQ(j["chosen"].get<int>(), 0);
  EXPECT_GT(fs::file_size(png), 100u);
}

TEST_F(FrontiersAppFiles, SelectorsWithoutDAndOReportNull) {
  const RunResult r = run_app("--json --selector nf --map " + yaml_.string() + " --pose 1.5,2.0,0", false);
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  ASSERT_EQ(j["frontiers"].size(), 1u);
  EXPECT_TRUE(j["frontiers"][0]["D"].is_null());
  EXPECT_TRUE(j["frontiers"][0]["O"].is_null());
  EXPECT_FALSE(j["frontiers"][0]["h"].is_null());
}

TEST_F(FrontiersAppFiles, ClearErrors) {
  RunResult r = run_app("--map " + (dir_ / "missing.yaml").string() + " --pose 1,1,0");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("missing.yaml"), std::string::npos) << r.output;

  std::ofstream(dir_ / "bad.yaml") << "image: room.pgm\nresolution: [oops\n";
  r = run_app("--map " + (dir_ / "bad.yaml").string() + " --pose 1,1,0");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("bad.yaml"), std::string::npos) << r.output;

  r = run_app("--map " + yaml_.string() + " --pose 40,2,0");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("outside the map"), std::string::npos) << r.output;

  r = run_app("--map " + yaml_.string() + " --pose 0.05,2,0");  // the wall column
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("obstacle"), std::string::npos) << r.output;

  r = run_app("--map " + yaml_.string() + " --pose 0.2,2,0");  // one cell off the wall: inscribed
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("inscribed"), std::string::npos) << r.output;

  r = run_app("--map " + yaml_.string() + " --pose 1,2");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("--pose"), std::string::npos) << r.output;

  r = run_app("--map " + yaml_.string() + " --pose 1.5,2,0 --selector bogus");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("gdae"), std::string::npos) << r.output;

  r = run_app("--map " + yaml_.string() + " --pose 1.5,2,0 --gamma 2");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("gamma"), std::string::npos) << r.output;
}

TEST(FrontiersApp, HelpTeaches) {
  const RunResult r = run_app("--help");
  EXPECT_EQ(r.status, 0);
  for (const char* word : {"D ", "O ", "h ", "Example", "--pose", "--selector"})
    EXPECT_NE(r.output.find(word), std::string::npos) << word;
}

}  // namespace
}  // namespace fhdrl
