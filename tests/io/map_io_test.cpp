#include <fhdrl/core/error.hpp>
#include <fhdrl/core/rng.hpp>
#include <fhdrl/io/atomic_file.hpp>
#include <fhdrl/io/map_io.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "test_paths.hpp"

namespace fhdrl {
namespace {

namespace fs = std::filesystem;

// FHDRL_TEST_DATA when set; else found beside this source file (ctest currently passes only the
// first of the suite's environment variables, see the report).
std::string test_data_dir() {
  const char* env = std::getenv("FHDRL_TEST_DATA");
  if (env && *env) return env;
  return (fs::path(__FILE__).parent_path().parent_path() / "data").string();
}
std::string fixture(const std::string& name) { return test_data_dir() + "/maps/" + name; }

// A fresh directory per test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("fhdrl_io_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" + info->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

std::string standard_yaml(const std::string& image, const std::string& extra = "") {
  return "image: " + image +
         "\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n" + extra;
}

// Expects `fn` to throw exactly type E (not a subclass when E is FileError) with every needle in the message.
template <typename E, typename Fn>
void expect_error(Fn fn, const std::vector<std::string>& needles, bool allow_format = true) {
  try {
    fn();
    ADD_FAILURE() << "no exception";
  } catch (const E& e) {
    const std::string msg = e.what();
    for (const auto& n : needles) EXPECT_NE(msg.find(n), std::string::npos) << "'" << n << "' not in: " << msg;
    if (!allow_format) {
      EXPECT_EQ(dynamic_cast<const FormatError*>(&e), nullptr) << "expected a plain FileError: " << msg;
    }
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
  }
}

// ------------------------------------------------------------------ loading

TEST(MapIo, AsciiPgmWithCommentsClassifiesAndFlips) {
  const LoadedMap map = load_map(fixture("comments_p2.yaml"));
  ASSERT_EQ(map.grid.width(), 4);
  ASSERT_EQ(map.grid.height(), 3);
  EXPECT_DOUBLE_EQ(map.grid.geometry.resolution, 0.1);
  EXPECT_DOUBLE_EQ(map.grid.geometry.origin.x(), -1.0);
  EXPECT_DOUBLE_EQ(map.grid.geometry.origin.y(), 2.5);
  EXPECT_EQ(map.image_path, fixture("comments_p2.pgm"));
  // Pixels top row first: 0 254 205 100 / 254 254 0 205 / 10 200 210 255.
  // occ = (255 - p) / 255: 0 -> 1 occ; 254 -> 0.004 free; 205 -> 0.19608 > 0.196 unknown;
  // 100 -> 0.608 unknown; 10 -> 0.96 occ; 200 -> 0.216 unknown; 210 -> 0.176 free; 255 -> 0 free.
  const std::vector<std::vector<int>> top_first = {{100, 0, -1, -1}, {0, 0, 100, -1}, {100, -1, 0, 0}};
  for (int r = 0; r < 3; ++r)
    for (int x = 0; x < 4; ++x)
      EXPECT_EQ(map.grid.at({x, 2 - r}), top_first[r][x]) << "image row " << r << " col " << x;
}

TEST(MapIo, BinaryPgmVariantsAndNegate) {
  TempDir dir;
  // 8-bit P5 whose header holds comments, and whose first data byte is whitespace-like ('\n' = 10).
  write_bytes(dir.file("a.pgm"), std::string("P5\n# c1\n3 # c2\n1\n# c3\n255\n") + std::string("\x0a\xfe\x80", 3));
  write_bytes(dir.file("a.yaml"), standard_yaml("a.pgm"));
  LoadedMap m = load_map(dir.file("a.yaml"));
  ASSERT_EQ(m.grid.width(), 3);
  EXPECT_EQ(m.grid.at({0, 0}), 100);  // 10 -> occ 0.96
  EXPECT_EQ(m.grid.at({1, 0}), 0);
  EXPECT_EQ(m.grid.at({2, 0}), -1);  // 128 -> occ 0.498

  // negate: the same bytes read the other way round (occ = shade).
  std::string negated = standard_yaml("a.pgm");
  negated.replace(negated.find("negate: 0"), 9, "negate: true");
  write_bytes(dir.file("n.yaml"), negated);
  m = load_map(dir.file("n.yaml"));
  EXPECT_EQ(m.grid.at({0, 0}), 0);
  EXPECT_EQ(m.grid.at({1, 0}), 100);
  EXPECT_TRUE(m.metadata.negate);

  // 16-bit big-endian: 0x0100 = 256 of 65535 -> occ 0.996 occupied; 0xffff free; 0x8000 unknown.
  write_bytes(dir.file("w.pgm"), std::string("P5\n3 1\n65535\n") + std::string("\x01\x00\xff\xff\x80\x00", 6));
  write_bytes(dir.file("w.yaml"), standard_yaml("w.pgm"));
  m = load_map(dir.file("w.yaml"));
  EXPECT_EQ(m.grid.at({0, 0}), 100);
  EXPECT_EQ(m.grid.at({1, 0}), 0);
  EXPECT_EQ(m.grid.at({2, 0}), -1);

  // maxval 15: shade = p / 15; 14 -> occ 0.067 free, 4 -> occ 0.733 occupied.
  write_bytes(dir.file("s.pgm"), std::string("P5\n2 1\n15\n") + std::string("\x0e\x04", 2));
  write_bytes(dir.file("s.yaml"), standard_yaml("s.pgm"));
  m = load_map(dir.file("s.yaml"));
  EXPECT_EQ(m.grid.at({0, 0}), 0);
  EXPECT_EQ(m.grid.at({1, 0}), 100);
}

TEST(MapIo, ScaleAndRawModes) {
  TempDir dir;
  // Pixels 0, 254, 128, 100, 30, 205.
  write_bytes(dir.file("p.pgm"), std::string("P5\n6 1\n255\n") + std::string("\x00\xfe\x80\x64\x1e\xcd", 6));
  write_bytes(dir.file("scale.yaml"), standard_yaml("p.pgm", "mode: scale\n"));
  const LoadedMap scale = load_map(dir.file("scale.yaml"));
  EXPECT_EQ(scale.metadata.mode, MapMode::Scale);
  EXPECT_EQ(scale.grid.at({0, 0}), 100);
  EXPECT_EQ(scale.grid.at({1, 0}), 0);
  const auto scaled = [](int pixel) {
    const double occ = 1.0 - pixel / 255.0;
    return static_cast<int>(std::rint((occ - 0.196) / (0.65 - 0.196) * 100.0));
  };
  EXPECT_EQ(scale.grid.at({2, 0}), scaled(128));
  EXPECT_EQ(scale.grid.at({3, 0}), scaled(100));
  EXPECT_EQ(scale.grid.at({5, 0}), scaled(205));  // 0.19608: just above free_thresh, so scaled (to 0)
  EXPECT_EQ(scaled(128), 67);                      // (127/255 - 0.196) / 0.454 = 0.6653

  write_bytes(dir.file("raw.yaml"), standard_yaml("p.pgm", "mode: raw\n"));
  const LoadedMap raw = load_map(dir.file("raw.yaml"));
  EXPECT_EQ(raw.grid.at({0, 0}), 0);
  EXPECT_EQ(raw.grid.at({1, 0}), -1);  // 254 > 100
  EXPECT_EQ(raw.grid.at({2, 0}), -1);
  EXPECT_EQ(raw.grid.at({3, 0}), 100);
  EXPECT_EQ(raw.grid.at({4, 0}), 30);
}

TEST(MapIo, ImagePathRelativeToYamlFolderOrAbsolute) {
  TempDir dir;
  fs::create_directories(dir.file("sub/img"));
  write_bytes(dir.file("sub/img/a.pgm"), "P2 1 1 255 0\n");
  write_bytes(dir.file("sub/a.yaml"), standard_yaml("img/a.pgm"));
  EXPECT_EQ(load_map(dir.file("sub/a.yaml")).image_path, dir.file("sub/img/a.pgm"));
  write_bytes(dir.file("abs.yaml"), standard_yaml(dir.file("sub/img/a.pgm")));
  const LoadedMap m = load_map(dir.file("abs.yaml"));
  EXPECT_EQ(m.image_path, dir.file("sub/img/a.pgm"));
  EXPECT_EQ(m.grid.at({0, 0}), 100);
  EXPECT_EQ(map_image_path("map.yaml", "map.pgm"), "map.pgm");
}

TEST(MapIo, MetadataDefaultsAndBooleanNegate) {
  TempDir dir;
  write_bytes(dir.file("m.yaml"),
              "image: x.pgm\nresolution: 0.032\norigin: [-12.5, 3, 0.25]\noccupied_thresh: 0.7\nfree_thresh: 0.1\n");
  const MapMetadata m = load_map_metadata(dir.file("m.yaml"));
  EXPECT_EQ(m.image, "x.pgm");
  EXPECT_DOUBLE_EQ(m.resolution, 0.032);
  EXPECT_DOUBLE_EQ(m.origin.x(), -12.5);
  EXPECT_DOUBLE_EQ(m.origin.y(), 3.0);
  EXPECT_DOUBLE_EQ(m.origin_yaw, 0.25);
  EXPECT_FALSE(m.negate);
  EXPECT_EQ(m.mode, MapMode::Trinary);
  EXPECT_DOUBLE_EQ(m.occupied_thresh, 0.7);
  EXPECT_DOUBLE_EQ(m.free_thresh, 0.1);
  EXPECT_EQ(map_mode_from_string("raw"), MapMode::Raw);
  EXPECT_FALSE(map_mode_from_string("Trinary").has_value());
}

// ------------------------------------------------------------------ bad input

TEST(MapIoErrors, MissingYamlIsFileError) {
  expect_error<FileError>([] { load_map(fixture("does_not_exist.yaml")); }, {"does_not_exist.yaml"}, false);
}

TEST(MapIoErrors, MalformedYaml) {
  expect_error<FormatError>([] { load_map(fixture("malformed.yaml")); }, {"malformed.yaml", "malformed YAML"});
}

TEST(MapIoErrors, UnclosedQuoteNamesFileAndLine) {
  TempDir dir;
  // yaml-cpp alone read this as the image "a.pgm resolution: 0.05 ..." and failed on a missing field.
  const std::string yaml = dir.file("unclosed.yaml");
  write_bytes(yaml, "image: \"a.pgm\nresolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n");
  expect_error<FormatError>([&] { load_map(yaml); }, {"unclosed.yaml", "line 1", "never closed"});
}

TEST(MapIoErrors, MissingField) {
  expect_error<FormatError>([] { load_map(fixture("missing_field.yaml")); }, {"missing_field.yaml", "occupied_thresh"});
}

TEST(MapIoErrors, MissingImageIsFileErrorNamingImage) {
  expect_error<FileError>([] { load_map(fixture("missing_image.yaml")); }, {"no_such_image.pgm"}, false);
}

TEST(MapIoErrors, TruncatedPgm) {
  expect_error<FormatError>([] { load_map(fixture("truncated.yaml")); }, {"truncated.pgm", "truncated"});
}

TEST(MapIoErrors, BadMagic) {
  expect_error<FormatError>([] { load_map(fixture("bad_magic.yaml")); }, {"bad_magic.pgm"});
}

TEST(MapIoErrors, NegativeResolution) {
  expect_error<FormatError>([] { load_map(fixture("negative_resolution.yaml")); },
                            {"negative_resolution.yaml", "resolution", "-0.05"});
}

TEST(MapIoErrors, FieldChecks) {
  TempDir dir;
  const std::string base = "image: a.pgm\nresolution: 0.05\n";
  struct Case {
    std::string body;
    std::vector<std::string> needles;
  };
  const std::vector<Case> cases = {
      {base + "origin: [0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n", {"origin", "3"}},
      {base + "origin: [0, 0, 0]\noccupied_thresh: 1.5\nfree_thresh: 0.2\n", {"occupied_thresh", "1.5"}},
      {base + "origin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: -0.1\n", {"free_thresh", "-0.1"}},
      {base + "origin: [0, 0, 0]\noccupied_thresh: 0.3\nfree_thresh: 0.3\n", {"free_thresh", "0.3"}},
      {base + "origin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\nmode: fancy\n", {"mode", "fancy"}},
      {base + "origin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\nnegate: maybe\n", {"negate", "maybe"}},
      {"image: a.pgm\nresolution: fine\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n",
       {"resolution", "fine"}},
      {"resolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n", {"image"}},
      {"- just\n- a list\n", {"map"}},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string path = dir.file("case" + std::to_string(i) + ".yaml");
    write_bytes(path, cases[i].body);
    std::vector<std::string> needles = cases[i].needles;
    needles.push_back("case" + std::to_string(i) + ".yaml");
    SCOPED_TRACE(cases[i].body);
    expect_error<FormatError>([&] { load_map_metadata(path); }, needles);
  }
}

TEST(MapIoErrors, PhysicalRangesOfResolutionAndOrigin) {
  // Each of these used to load and then hang, overflow or "complete" a run at 0 %.
  TempDir dir;
  const std::string tail = "occupied_thresh: 0.65\nfree_thresh: 0.2\n";
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {"image: a.pgm\nresolution: 1e-9\norigin: [0, 0, 0]\n" + tail, {"resolution", "1e-09"}},
      {"image: a.pgm\nresolution: 1e-300\norigin: [0, 0, 0]\n" + tail, {"resolution"}},
      {"image: a.pgm\nresolution: 1e9\norigin: [0, 0, 0]\n" + tail, {"resolution", "1e+09"}},
      {"image: a.pgm\nresolution: .nan\norigin: [0, 0, 0]\n" + tail, {"resolution"}},
      {"image: a.pgm\nresolution: 0.05\norigin: [0, 0, .nan]\n" + tail, {"origin[2]"}},
      {"image: a.pgm\nresolution: 0.05\norigin: [.nan, 0, 0]\n" + tail, {"origin[0]"}},
      {"image: a.pgm\nresolution: 0.05\norigin: [0, 1e300, 0]\n" + tail, {"origin[1]"}},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string path = dir.file("range" + std::to_string(i) + ".yaml");
    write_bytes(path, cases[i].first);
    std::vector<std::string> needles = cases[i].second;
    needles.push_back("range" + std::to_string(i) + ".yaml");
    SCOPED_TRACE(cases[i].first);
    expect_error<FormatError>([&] { load_map_metadata(path); }, needles);
  }
}

TEST(MapIoErrors, ImagesThatWouldExhaustMemoryOrAreNotMapImages) {
  TempDir dir;
  // A PGM header claiming 30000 x 30000 pixels over a few bytes: refused from the header.
  write_bytes(dir.file("huge.pgm"), "P5\n30000 30000\n255\n" + std::string(16, '\0'));
  write_bytes(dir.file("huge.yaml"), standard_yaml("huge.pgm"));
  expect_error<FormatError>([&] { load_map(dir.file("huge.yaml")); }, {"huge.pgm", "30000x30000"});
  // A PNG whose IHDR claims 30000 x 30000: refused before decoding.
  std::string png("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR", 16);
  for (const std::uint32_t v : {30000u, 30000u})
    for (int k = 3; k >= 0; --k) png += static_cast<char>(v >> (8 * k) & 0xff);
  png += std::string("\x08\x00\x00\x00\x00", 5) + std::string(64, '\0');
  write_bytes(dir.file("huge.png"), png);
  write_bytes(dir.file("huge_png.yaml"), standard_yaml("huge.png"));
  expect_error<FormatError>([&] { load_map(dir.file("huge_png.yaml")); }, {"huge.png", "30000"});
  // Not a regular file: /dev/zero would be read for ever; a directory is no image.
  write_bytes(dir.file("zero.yaml"), standard_yaml("/dev/zero"));
  expect_error<FileError>([&] { load_map(dir.file("zero.yaml")); }, {"/dev/zero", "not a regular file"}, false);
  fs::create_directories(dir.file("folder.pgm"));
  write_bytes(dir.file("folder.yaml"), standard_yaml("folder.pgm"));
  expect_error<FileError>([&] { load_map(dir.file("folder.yaml")); }, {"folder.pgm", "not a regular file"}, false);
  // A P4 (bitmap) header over P5 bytes used to decode as noise.
  write_bytes(dir.file("p4.pgm"), "P4\n4 2\n" + std::string(8, '\x7f'));
  write_bytes(dir.file("p4.yaml"), standard_yaml("p4.pgm"));
  expect_error<FormatError>([&] { load_map(dir.file("p4.yaml")); }, {"p4.pgm", "P4"});
}

TEST(MapIoErrors, CorruptPgmBodies) {
  TempDir dir;
  const std::vector<std::string> bodies = {
      "P5\n2 2\n",                 // no maxval
      "P5\n2 2\n255",              // no data byte separator
      "P2\n2 1\n255\n0\n",         // ASCII raster short by one sample
      "P2\n1 1\n15\n16\n",         // sample above maxval
      "P5\n0 3\n255\n",            // empty size
      "P5\n2 1\n70000\n\x01\x02",  // maxval too large
      "P2\n1 1\n255\nx\n",         // not a number
      std::string("\x89PNG\r\n\x1a\n\x00\x00", 10),  // PNG signature, corrupt body
  };
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const std::string image = "c" + std::to_string(i) + ".pgm";
    write_bytes(dir.file(image), bodies[i]);
    write_bytes(dir.file("c.yaml"), standard_yaml(image));
    SCOPED_TRACE(i);
    expect_error<FormatError>([&] { load_map(dir.file("c.yaml")); }, {image});
  }
}

// ------------------------------------------------------------------ saving

OccupancyGrid random_trinary_grid(std::uint64_t seed) {
  GridGeometry g{37, 23, 0.0125, {-12.345, 6.789}};
  OccupancyGrid grid(g);
  Rng rng(seed);
  const std::int8_t values[3] = {-1, 0, 100};
  for (auto& v : grid.data) v = values[rng.uniform_int(3)];
  return grid;
}

TEST(MapSave, TrinaryRoundTripIsLossless) {
  TempDir dir;
  const OccupancyGrid grid = random_trinary_grid(7);
  MapSaveOptions options;
  options.origin_yaw = 0.5;
  save_map(grid, dir.file("rt.yaml"), options);
  ASSERT_TRUE(fs::exists(dir.file("rt.pgm")));
  const LoadedMap back = load_map(dir.file("rt.yaml"));
  EXPECT_EQ(back.grid.geometry, grid.geometry);  // resolution and origin bit-exact
  EXPECT_EQ(back.grid.data, grid.data);
  EXPECT_EQ(back.metadata.mode, MapMode::Trinary);
  EXPECT_DOUBLE_EQ(back.metadata.origin_yaw, 0.5);
  EXPECT_EQ(back.metadata.image, "rt.pgm");
  // No temporary files are left beside the outputs.
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir.file(""))) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 2);
}

TEST(MapSave, TrinaryPixelsAreMapSaverValues) {
  TempDir dir;
  GridGeometry g{5, 1, 0.05, {0.0, 0.0}};
  OccupancyGrid grid(g);
  grid.data = {-1, 0, 25, 64, 65};
  save_map(grid, dir.file("px.yaml"));
  const std::string bytes = read_file(dir.file("px.pgm"));
  ASSERT_GE(bytes.size(), 5u);
  const std::string pixels = bytes.substr(bytes.size() - 5);
  // Default free_thresh 0.196 -> cells <= 20 free (254); >= 65 occupied (0); the rest grey 205.
  EXPECT_EQ(static_cast<unsigned char>(pixels[0]), 205);
  EXPECT_EQ(static_cast<unsigned char>(pixels[1]), 254);
  EXPECT_EQ(static_cast<unsigned char>(pixels[2]), 205);
  EXPECT_EQ(static_cast<unsigned char>(pixels[3]), 205);
  EXPECT_EQ(static_cast<unsigned char>(pixels[4]), 0);
  const std::string yaml = read_file(dir.file("px.yaml"));
  EXPECT_NE(yaml.find("free_thresh: 0.196"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("mode: trinary"), std::string::npos) << yaml;
}

TEST(MapSave, RawRoundTripIsLossless) {
  TempDir dir;
  GridGeometry g{102, 2, 0.05, {1.0, -2.0}};
  OccupancyGrid grid(g);
  for (int x = 0; x < 102; ++x) {
    grid.at({x, 0}) = static_cast<std::int8_t>(x <= 100 ? x : -1);
    grid.at({x, 1}) = static_cast<std::int8_t>(x <= 100 ? 100 - x : -1);
  }
  MapSaveOptions options;
  options.mode = MapMode::Raw;
  save_map(grid, dir.file("raw"), options);  // no .yaml ending: written as is, image raw.pgm
  const LoadedMap back = load_map(dir.file("raw"));
  EXPECT_EQ(back.grid.data, grid.data);
  EXPECT_EQ(back.metadata.mode, MapMode::Raw);
}

TEST(MapSave, ScaleWritesPngWithTransparentUnknown) {
  TempDir dir;
  GridGeometry g{4, 1, 0.05, {0.0, 0.0}};
  OccupancyGrid grid(g);
  grid.data = {-1, 0, 100, 50};
  MapSaveOptions options;
  options.mode = MapMode::Scale;
  save_map(grid, dir.file("s.yaml"), options);
  ASSERT_TRUE(fs::exists(dir.file("s.png")));
  const LoadedMap back = load_map(dir.file("s.yaml"));
  EXPECT_EQ(back.metadata.mode, MapMode::Scale);
  EXPECT_EQ(back.grid.at({0, 0}), -1);  // alpha 0
  EXPECT_EQ(back.grid.at({1, 0}), 0);
  EXPECT_EQ(back.grid.at({2, 0}), 100);
  // 50 -> grey round(127.5) = 128 -> occ = 127/255; in between the thresholds.
  const double occ = 1.0 - 128.0 / 255.0;
  EXPECT_EQ(back.grid.at({3, 0}), static_cast<int>(std::rint((occ - 0.196) / (0.65 - 0.196) * 100.0)));

  // The same PNG in trinary mode averages alpha in: the transparent grey pixel (128, 128, 128, 0)
  // has shade 384 / 4 / 255 = 0.376, occ 0.624: unknown; opaque white stays free.
  std::string yaml = read_file(dir.file("s.yaml"));
  yaml.replace(yaml.find("mode: scale"), 11, "mode: trinary");
  write_bytes(dir.file("t.yaml"), yaml);
  const LoadedMap tri = load_map(dir.file("t.yaml"));
  EXPECT_EQ(tri.grid.at({0, 0}), -1);
  EXPECT_EQ(tri.grid.at({1, 0}), 0);
  EXPECT_EQ(tri.grid.at({2, 0}), 100);
  EXPECT_EQ(tri.grid.at({3, 0}), -1);
}

TEST(MapSave, BadOptionsAndUnwritableTargets) {
  TempDir dir;
  const OccupancyGrid grid = random_trinary_grid(1);
  MapSaveOptions bad;
  bad.free_thresh = 0.7;
  EXPECT_THROW(save_map(grid, dir.file("x.yaml"), bad), ParameterError);
  EXPECT_FALSE(fs::exists(dir.file("x.yaml")));
  EXPECT_FALSE(fs::exists(dir.file("x.pgm")));
  EXPECT_THROW(save_map(OccupancyGrid{}, dir.file("x.yaml")), ParameterError);
  expect_error<FileError>([&] { save_map(grid, dir.file("no_dir/x.yaml")); }, {"no_dir/x.pgm"}, false);
}

// ------------------------------------------------------------------ real maps

// An independent reader: P5 8-bit only (all the shared maps), header comments skipped.
struct RawPgm {
  int width = 0, height = 0, maxval = 0;
  std::vector<unsigned char> pixels;
};

RawPgm read_raw_pgm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  RawPgm out;
  std::size_t pos = 2;
  int* fields[3] = {&out.width, &out.height, &out.maxval};
  for (int* f : fields) {
    for (;;) {
      while (std::isspace(static_cast<unsigned char>(bytes[pos]))) ++pos;
      if (bytes[pos] != '#') break;
      pos = bytes.find('\n', pos);
    }
    std::size_t used = 0;
    *f = std::stoi(bytes.substr(pos, 12), &used);
    pos += used;
  }
  ++pos;
  out.pixels.assign(bytes.begin() + static_cast<std::ptrdiff_t>(pos), bytes.end());
  return out;
}

double yaml_number(const std::string& yaml, const std::string& key) {
  std::istringstream lines(yaml);
  std::string line;
  while (std::getline(lines, line))
    if (line.rfind(key + ":", 0) == 0) return std::stod(line.substr(key.size() + 1));
  ADD_FAILURE() << key << " not found";
  return 0.0;
}

TEST(MapIoSharedMaps, EveryMapMatchesAnIndependentCount) {
  const std::string env = test::shared_maps();
  if (env.empty() || !fs::is_directory(env)) GTEST_SKIP() << "FHDRL_SHARED_MAPS not set or missing";
  int maps = 0;
  for (const auto& entry : fs::directory_iterator(env)) {
    if (entry.path().extension() != ".yaml") continue;
    ++maps;
    const std::string yaml_path = entry.path().string();
    SCOPED_TRACE(yaml_path);
    const LoadedMap map = load_map(yaml_path);
    const std::string yaml = read_file(yaml_path);
    const double occ_th = yaml_number(yaml, "occupied_thresh");
    const double free_th = yaml_number(yaml, "free_thresh");
    const bool negate = yaml_number(yaml, "negate") != 0.0;
    const RawPgm pgm = read_raw_pgm(map.image_path);
    ASSERT_EQ(pgm.maxval, 255);
    ASSERT_EQ(map.grid.width(), pgm.width);
    ASSERT_EQ(map.grid.height(), pgm.height);
    ASSERT_GE(pgm.pixels.size(), static_cast<std::size_t>(pgm.width) * pgm.height);
    std::size_t expected[3] = {0, 0, 0};  // free, occupied, unknown
    std::size_t mismatches = 0;
    for (int r = 0; r < pgm.height; ++r) {
      for (int x = 0; x < pgm.width; ++x) {
        const int p = pgm.pixels[static_cast<std::size_t>(r) * pgm.width + x];
        const double occ = negate ? p / 255.0 : (255 - p) / 255.0;
        const int want = occ > occ_th ? 100 : (occ < free_th ? 0 : -1);
        ++expected[want == 0 ? 0 : (want == 100 ? 1 : 2)];
        if (map.grid.at({x, pgm.height - 1 - r}) != want) ++mismatches;
      }
    }
    std::size_t got[3] = {0, 0, 0};
    for (std::int8_t v : map.grid.data) ++got[v == 0 ? 0 : (v == 100 ? 1 : 2)];
    EXPECT_EQ(got[0], expected[0]);
    EXPECT_EQ(got[1], expected[1]);
    EXPECT_EQ(got[2], expected[2]);
    EXPECT_EQ(mismatches, 0u);
    EXPECT_GT(expected[0], 0u);
    EXPECT_GT(expected[1], 0u);
  }
  EXPECT_GT(maps, 0);
}

}  // namespace
}  // namespace fhdrl
