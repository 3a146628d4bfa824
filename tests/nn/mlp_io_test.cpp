#include "nn/nn_test_util.hpp"

#include <fhdrl/core/error.hpp>
#include <fhdrl/io/safetensors.hpp>
#include <fhdrl/nn/mlp_io.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace fhdrl {
namespace {

using test::TempDir;

Mlp small_net(std::uint64_t seed) {
  Rng rng(seed);
  return Mlp({3, 4, 2}, {Activation::leaky_relu(0.2f), Activation::tanh()}, rng);
}

void expect_format_error(const std::string& path, const std::string& needle) {
  try {
    load_mlp(path);
    FAIL() << "no FormatError for " << path;
  } catch (const FormatError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(MlpIo, RoundTripKeepsParametersActivationsAndMetadata) {
  TempDir dir;
  const Mlp net = small_net(1);
  save_mlp(net, dir.file("a.safetensors"), {{"obs.beams", "360"}, {"obs.range_scale", "3.5"}});
  const LoadedMlp loaded = load_mlp_with_metadata(dir.file("a.safetensors"));
  EXPECT_TRUE(loaded.mlp.same_shape(net));
  for (int l = 0; l < net.layer_count(); ++l) {
    EXPECT_EQ(loaded.mlp.layer(l).weight, net.layer(l).weight);
    EXPECT_EQ(loaded.mlp.layer(l).bias, net.layer(l).bias);
  }
  EXPECT_FLOAT_EQ(loaded.mlp.layer(0).activation.slope, 0.2f);
  EXPECT_EQ(loaded.metadata.at("obs.beams"), "360");
  EXPECT_EQ(loaded.metadata.at(kLayerSizesKey), "3,4,2");
  EXPECT_EQ(loaded.metadata.at(kActivationsKey), "leaky_relu:0.200000003,tanh");
  EXPECT_THROW(save_mlp(net, dir.file("b.safetensors"), {{kLayerSizesKey, "1,1"}}), ParameterError);
}

TEST(MlpIo, WeightIsStoredRowMajorOutByIn) {
  TempDir dir;
  Mlp net({2, 3}, {Activation::identity()});
  net.layer(0).weight << 1, 2, 3, 4, 5, 6;  // rows = outputs
  save_mlp(net, dir.file("w.safetensors"));
  const SafeTensors raw = read_safetensors(dir.file("w.safetensors"));
  const Tensor& w = raw.tensors.at("layers.0.weight");
  EXPECT_EQ(w.shape, (std::vector<std::int64_t>{3, 2}));
  EXPECT_EQ(w.values, (std::vector<float>{1, 2, 3, 4, 5, 6}));
}

// A file whose every piece is right except the one the test changes.
SafeTensors good_file() {
  SafeTensors f;
  f.metadata = {{kLayerSizesKey, "2,1"}, {kActivationsKey, "tanh"}};
  f.tensors["layers.0.weight"] = Tensor{{1, 2}, {0.5f, -0.5f}};
  f.tensors["layers.0.bias"] = Tensor{{1}, {0.1f}};
  return f;
}

TEST(MlpIo, RefusesBadFilesWithTheFileName) {
  TempDir dir;
  {
    SafeTensors f = good_file();
    f.tensors["layers.0.weight"] = Tensor{{1, 3}, {1, 2, 3}};
    write_safetensors(dir.file("shape.safetensors"), f);
    expect_format_error(dir.file("shape.safetensors"), "layers.0.weight");
  }
  {
    SafeTensors f = good_file();
    f.tensors.erase("layers.0.bias");
    write_safetensors(dir.file("missing.safetensors"), f);
    expect_format_error(dir.file("missing.safetensors"), "missing tensor 'layers.0.bias'");
  }
  {
    SafeTensors f = good_file();
    f.metadata.erase(kActivationsKey);
    write_safetensors(dir.file("nometa.safetensors"), f);
    expect_format_error(dir.file("nometa.safetensors"), kActivationsKey);
  }
  {
    SafeTensors f = good_file();
    f.metadata[kLayerSizesKey] = "2,x";
    write_safetensors(dir.file("badsizes.safetensors"), f);
    expect_format_error(dir.file("badsizes.safetensors"), kLayerSizesKey);
  }
  {
    SafeTensors f = good_file();
    f.metadata[kActivationsKey] = "softsign";
    write_safetensors(dir.file("badact.safetensors"), f);
    expect_format_error(dir.file("badact.safetensors"), "softsign");
  }
  {
    SafeTensors f = good_file();
    f.tensors["layers.1.weight"] = Tensor{{1}, {1.0f}};
    write_safetensors(dir.file("extra.safetensors"), f);
    expect_format_error(dir.file("extra.safetensors"), "3 tensors");
  }
  {
    // Truncated: a valid file cut in the middle of its data.
    write_safetensors(dir.file("full.safetensors"), good_file());
    const auto size = std::filesystem::file_size(dir.file("full.safetensors"));
    std::filesystem::copy_file(dir.file("full.safetensors"), dir.file("cut.safetensors"));
    std::filesystem::resize_file(dir.file("cut.safetensors"), size - 4);
    expect_format_error(dir.file("cut.safetensors"), "layers.0");
  }
  {
    const std::string header =
        R"({"__metadata__":{"fhdrl.layer_sizes":"2,1","fhdrl.activations":"tanh"},)"
        R"("layers.0.weight":{"dtype":"F32","shape":[1,2],"data_offsets":[0,8]},)"
        R"("layers.0.bias":{"dtype":"F32","shape":[1],"data_offsets":[8,12]}})";
    test::write_raw_safetensors(dir.file("nan.safetensors"), header, test::float_bytes({0.5f, std::nanf(""), 0.1f}));
    expect_format_error(dir.file("nan.safetensors"), "layers.0.weight");
    // The same bytes without the NaN load, so the refusal above is the NaN's doing.
    test::write_raw_safetensors(dir.file("ok.safetensors"), header, test::float_bytes({0.5f, 0.25f, 0.1f}));
    EXPECT_FLOAT_EQ(load_mlp(dir.file("ok.safetensors")).layer(0).weight(0, 1), 0.25f);
  }
  {
    const std::string header =
        R"({"__metadata__":{"fhdrl.layer_sizes":"2,1","fhdrl.activations":"tanh"},)"
        R"("layers.0.weight":{"dtype":"I8","shape":[1,2],"data_offsets":[0,2]},)"
        R"("layers.0.bias":{"dtype":"F32","shape":[1],"data_offsets":[2,6]}})";
    test::write_raw_safetensors(dir.file("dtype.safetensors"), header, std::string(6, '\0'));
    expect_format_error(dir.file("dtype.safetensors"), "'I8'");
    test::write_raw_safetensors(dir.file("long.safetensors"), header, std::string(6, '\0'), 4096);
    expect_format_error(dir.file("long.safetensors"), "header length 4096");
  }
  EXPECT_THROW(load_mlp(dir.file("does_not_exist.safetensors")), FileError);
}

}  // namespace
}  // namespace fhdrl
