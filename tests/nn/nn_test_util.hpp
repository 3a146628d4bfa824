#pragma once
// Helpers shared by the nn tests: a per-test temp directory and a raw safetensors writer that
// can produce deliberately broken files.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace fhdrl::test {

/// A fresh directory under the system temp dir, removed when the object goes away.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("fhdrl_nn_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// Writes 8-byte little-endian header_length (defaults to header.size()), the header text, then data.
inline void write_raw_safetensors(const std::string& path, const std::string& header, const std::string& data,
                                  std::int64_t header_length = -1) {
  std::uint64_t n = header_length < 0 ? header.size() : static_cast<std::uint64_t>(header_length);
  std::ofstream out(path, std::ios::binary);
  for (int i = 0; i < 8; ++i) {
    out.put(static_cast<char>(n & 0xFF));
    n >>= 8;
  }
  out << header << data;
}

/// Bytes of a float array, little-endian host.
inline std::string float_bytes(std::initializer_list<float> values) {
  std::string out;
  for (float v : values) out.append(reinterpret_cast<const char*>(&v), sizeof v);
  return out;
}

}  // namespace fhdrl::test
