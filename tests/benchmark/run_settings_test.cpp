// The run settings: the recorded text (byte layout kept for old run directories), hashes, the check.
#include <fhdrl/benchmark/run_settings.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/io/atomic_file.hpp>

#include <gtest/gtest.h>

#include <string>

#include "benchmark/trial_rows.hpp"

namespace fhdrl {
namespace {

using test::TempDir;

TEST(RunSettings, TextKeepsTheLayoutOfEarlierRuns) {
  // FNV-1a 64 reference values: the empty string is the offset basis; "a" by hand.
  EXPECT_EQ(fnv1a_hex(""), "cbf29ce484222325");
  EXPECT_EQ(fnv1a_hex("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(run_settings_text("", 3600, ""),
            "{\"config\": \"\", \"config_fnv1a\": \"\", \"time_limit_s\": 3600, \"weights\": \"\", \"weights_fnv1a\": \"\"}\n");
  TempDir dir;
  const std::string weights = dir.str() + "/w.bin";
  write_file_atomically(weights, "a");
  EXPECT_EQ(run_settings_text("", 60.5, weights), "{\"config\": \"\", \"config_fnv1a\": \"\", \"time_limit_s\": 60.5, \"weights\": \"" +
                                                       weights + "\", \"weights_fnv1a\": \"af63dc4c8601ec8c\"}\n");
  EXPECT_NE(run_settings_text("", 1, dir.str() + "/absent").find("\"weights_fnv1a\": \"\""), std::string::npos);
  EXPECT_THROW(run_settings_text(dir.str() + "/absent.yaml", 1, ""), FileError);
}

TEST(RunSettings, FirstRunRecordsThemAndAnotherIsRefused) {
  TempDir dir;
  check_run_settings(dir.str(), "");
  EXPECT_FALSE(std::filesystem::exists(dir.str() + "/settings.txt"));
  check_run_settings(dir.str(), "one\n");
  EXPECT_EQ(read_file(dir.str() + "/settings.txt"), "one\n");
  EXPECT_NO_THROW(check_run_settings(dir.str(), "one\n"));
  try {
    check_run_settings(dir.str(), "two\n");
    FAIL() << "other settings must be refused";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("settings.txt: one; now: two)"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fhdrl
