#include <fhdrl/core/error.hpp>
#include <fhdrl/io/safetensors.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace fhdrl {
namespace {

class SafetensorsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("fhdrl_safetensors_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }

  // Header length (little-endian, defaults to the header's size), header, data.
  std::string raw(const std::string& name, const std::string& header, const std::string& data,
                  std::int64_t header_length = -1) const {
    const std::string path = file(name);
    std::uint64_t n = header_length < 0 ? header.size() : static_cast<std::uint64_t>(header_length);
    std::ofstream out(path, std::ios::binary);
    for (int i = 0; i < 8; ++i, n >>= 8) out.put(static_cast<char>(n & 0xFF));
    out << header << data;
    return path;
  }

  template <typename T>
  static std::string bytes(std::initializer_list<T> values) {
    std::string out;
    for (T v : values) out.append(reinterpret_cast<const char*>(&v), sizeof v);
    return out;
  }

  // Expects a FormatError that names the file and contains needle.
  static void expect_format_error(const std::string& path, const std::string& needle) {
    try {
      read_safetensors(path);
      FAIL() << "no FormatError for " << path;
    } catch (const FormatError& e) {
      EXPECT_EQ(e.path(), path);
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  }

  std::filesystem::path dir_;
};

TEST_F(SafetensorsTest, RoundTrip) {
  SafeTensors st;
  st.tensors["b"] = Tensor{{2, 3}, {1, 2, 3, 4, 5, -6.5f}};
  st.tensors["a"] = Tensor{{1}, {42.0f}};
  st.tensors["empty"] = Tensor{{0, 4}, {}};
  st.metadata["format"] = "pt";
  st.metadata["note"] = "with \"quotes\" and , commas";
  write_safetensors(file("rt.safetensors"), st);
  EXPECT_FALSE(std::filesystem::exists(file("rt.safetensors.tmp")));
  const SafeTensors back = read_safetensors(file("rt.safetensors"));
  ASSERT_EQ(back.tensors.size(), 3u);
  EXPECT_EQ(back.tensors.at("b").shape, (std::vector<std::int64_t>{2, 3}));
  EXPECT_EQ(back.tensors.at("b").values, st.tensors.at("b").values);
  EXPECT_EQ(back.tensors.at("a").values, std::vector<float>{42.0f});
  EXPECT_TRUE(back.tensors.at("empty").values.empty());
  EXPECT_EQ(back.metadata, st.metadata);
}

TEST_F(SafetensorsTest, WrittenLayoutFollowsTheFormat) {
  SafeTensors st;
  st.tensors["x"] = Tensor{{2}, {1.5f, -2.0f}};
  write_safetensors(file("layout.safetensors"), st);
  std::ifstream in(file("layout.safetensors"), std::ios::binary);
  const std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::uint64_t n = 0;
  for (int i = 7; i >= 0; --i) n = (n << 8) | static_cast<unsigned char>(content[static_cast<std::size_t>(i)]);
  EXPECT_EQ(n % 8, 0u);                     // data buffer aligned to 8 bytes
  EXPECT_EQ(content.size(), 8 + n + 8);     // header + two floats
  const std::string header = content.substr(8, n);
  EXPECT_NE(header.find(R"("dtype":"F32")"), std::string::npos);
  EXPECT_NE(header.find(R"("data_offsets":[0,8])"), std::string::npos);
  float tail[2];
  std::memcpy(tail, content.data() + 8 + n, 8);
  EXPECT_EQ(tail[0], 1.5f);
  EXPECT_EQ(tail[1], -2.0f);
}

TEST_F(SafetensorsTest, ConvertsF64F16AndBf16ToFloat) {
  // F16 0x3C00 = 1, 0xC000 = -2, 0x3555 ~ 0.33325, 0x0001 = 2^-24 (subnormal).
  // BF16 0x3F80 = 1, 0xC0A0 = -5.
  const std::string header =
      R"({"d":{"dtype":"F64","shape":[2],"data_offsets":[0,16]},)"
      R"("h":{"dtype":"F16","shape":[2,2],"data_offsets":[16,24]},)"
      R"("b":{"dtype":"BF16","shape":[2],"data_offsets":[24,28]}})";
  const std::string data = bytes<double>({0.1, -3.25}) +
                           bytes<std::uint16_t>({0x3C00, 0xC000, 0x3555, 0x0001}) + bytes<std::uint16_t>({0x3F80, 0xC0A0});
  const SafeTensors st = read_safetensors(raw("mixed.safetensors", header, data));
  EXPECT_EQ(st.tensors.at("d").values, (std::vector<float>{0.1f, -3.25f}));
  const auto& h = st.tensors.at("h").values;
  EXPECT_EQ(h[0], 1.0f);
  EXPECT_EQ(h[1], -2.0f);
  EXPECT_NEAR(h[2], 1.0 / 3.0, 1e-3);
  EXPECT_EQ(h[3], std::ldexp(1.0f, -24));
  EXPECT_EQ(st.tensors.at("b").values, (std::vector<float>{1.0f, -5.0f}));
}

TEST_F(SafetensorsTest, RefusesMalformedFiles) {
  const std::string ok_entry = R"("t":{"dtype":"F32","shape":[2],"data_offsets":[0,8]})";
  const std::string two = bytes<float>({1.0f, 2.0f});
  // Control: the well-formed version of these files loads.
  EXPECT_EQ(read_safetensors(raw("ok.safetensors", "{" + ok_entry + "}", two)).tensors.at("t").values[1], 2.0f);

  const std::string short_file = file("short.safetensors");
  { std::ofstream(short_file, std::ios::binary) << "abc"; }
  expect_format_error(short_file, "too short");
  expect_format_error(raw("long_header.safetensors", "{" + ok_entry + "}", two, 1000), "header length 1000");
  expect_format_error(raw("json.safetensors", R"({"t":{"dtype":)", std::string(8, '\0')), "bad JSON");
  expect_format_error(raw("dtype.safetensors", R"({"t":{"dtype":"Q7","shape":[2],"data_offsets":[0,8]}})", two),
                      "unknown or unsupported dtype 'Q7'");
  expect_format_error(raw("range.safetensors", R"({"t":{"dtype":"F32","shape":[4],"data_offsets":[0,16]}})", two),
                      "tensor 't'");
  expect_format_error(raw("size.safetensors", R"({"t":{"dtype":"F32","shape":[3],"data_offsets":[0,8]}})", two),
                      "needs 12");
  expect_format_error(raw("overlap.safetensors",
                          R"({"t":{"dtype":"F32","shape":[2],"data_offsets":[0,8]},)"
                          R"("u":{"dtype":"F32","shape":[1],"data_offsets":[4,8]}})",
                          two),
                      "overlaps");
  expect_format_error(raw("nan.safetensors", "{" + ok_entry + "}", bytes<float>({1.0f, std::nanf("")})),
                      "tensor 't': non-finite");
  expect_format_error(raw("inf.safetensors", R"({"t":{"dtype":"F64","shape":[1],"data_offsets":[0,8]}})",
                          bytes<double>({1e300})),
                      "tensor 't': non-finite");
  expect_format_error(raw("meta.safetensors", R"({"__metadata__":{"k":3}})", ""), "__metadata__");
  expect_format_error(raw("negshape.safetensors", R"({"t":{"dtype":"F32","shape":[-2],"data_offsets":[0,8]}})", two),
                      "shape");
  EXPECT_THROW(read_safetensors(file("absent.safetensors")), FileError);
}

TEST_F(SafetensorsTest, WriteRefusesInconsistentTensors) {
  SafeTensors st;
  st.tensors["bad"] = Tensor{{2, 2}, {1, 2, 3}};
  EXPECT_THROW(write_safetensors(file("w.safetensors"), st), ParameterError);
  st.tensors["bad"] = Tensor{{1}, {std::nanf("")}};
  EXPECT_THROW(write_safetensors(file("w.safetensors"), st), ParameterError);
  EXPECT_FALSE(std::filesystem::exists(file("w.safetensors")));
  SafeTensors ok;
  ok.tensors["x"] = Tensor{{1}, {1.0f}};
  EXPECT_THROW(write_safetensors((dir_ / "no_such_dir" / "x.safetensors").string(), ok), FileError);
}

}  // namespace
}  // namespace fhdrl
