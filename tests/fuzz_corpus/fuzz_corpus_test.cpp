// Replays every committed input of fuzz/corpus/<target>/ through that libFuzzer target's own entry
// point (fuzz/fuzz_<target>.cpp, compiled here without libFuzzer), so the regular test suites (and
// the sanitizer build) run each input that ever crashed, with or without clang. An input that
// crashes, trips a sanitizer or lets a non-fhdrl exception escape ends this test executable.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int fuzz_map_loader(const std::uint8_t* data, std::size_t size);
extern "C" int fuzz_safetensors(const std::uint8_t* data, std::size_t size);
extern "C" int fuzz_exploration_config(const std::uint8_t* data, std::size_t size);
extern "C" int fuzz_training_config(const std::uint8_t* data, std::size_t size);

namespace {

namespace fs = std::filesystem;

std::vector<fs::path> corpus(const std::string& target) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(fs::path(FHDRL_FUZZ_CORPUS_DIR) / target))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

void replay(const std::string& target, int (*entry)(const std::uint8_t*, std::size_t)) {
  const auto files = corpus(target);
  ASSERT_FALSE(files.empty()) << "no corpus for " << target;
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    std::ifstream in(file, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(entry(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), 0);
  }
}

TEST(FuzzCorpus, MapLoader) { replay("map_loader", fuzz_map_loader); }
TEST(FuzzCorpus, Safetensors) { replay("safetensors", fuzz_safetensors); }
TEST(FuzzCorpus, ExplorationConfig) { replay("exploration_config", fuzz_exploration_config); }
TEST(FuzzCorpus, TrainingConfig) { replay("training_config", fuzz_training_config); }

}  // namespace
