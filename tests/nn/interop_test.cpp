// Loads an actor written by Python (safetensors.numpy.save_file, scripts/make_safetensors_fixture.py)
// and matches the forward pass against outputs numpy computed in float64. No Python runs here.
#include "nn/nn_test_util.hpp"

#include <fhdrl/core/error.hpp>
#include <fhdrl/nn/mlp_io.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace fhdrl {
namespace {

// FHDRL_TEST_DATA when set; else the tests/data folder beside this source file, because the
// fixture is committed and must be found even where ctest does not pass the variable on.
std::string fixture_dir() {
  if (const char* env = std::getenv("FHDRL_TEST_DATA")) return std::string(env) + "/nn";
  return (std::filesystem::path(__FILE__).parent_path().parent_path() / "data" / "nn").string();
}

TEST(Interop, PythonWrittenActorMatchesNumpyOutputs) {
  const std::string dir = fixture_dir();
  ASSERT_TRUE(std::filesystem::exists(dir + "/actor_8_16_16_2.safetensors")) << "fixture missing in " << dir;
  LoadedMlp loaded = load_mlp_with_metadata(dir + "/actor_8_16_16_2.safetensors");
  Mlp& actor = loaded.mlp;
  EXPECT_EQ(actor.layer_sizes(), (std::vector<int>{8, 16, 16, 2}));
  EXPECT_EQ(actor.layer(2).activation, Activation::tanh());
  EXPECT_EQ(loaded.metadata.at("fhdrl.source"), "scripts/make_safetensors_fixture.py");

  std::ifstream in(dir + "/actor_8_16_16_2_outputs.json");
  ASSERT_TRUE(in) << "missing outputs fixture";
  const auto expected = nlohmann::json::parse(in);
  const auto& inputs = expected.at("inputs");
  const auto& outputs = expected.at("outputs");
  ASSERT_EQ(inputs.size(), outputs.size());
  ASSERT_GE(inputs.size(), 3u);
  bool saw_nonzero = false;
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    const std::vector<float> x = inputs[k].get<std::vector<float>>();
    ASSERT_EQ(x.size(), 8u);
    float y[2];
    actor.forward(x.data(), y);
    for (int j = 0; j < 2; ++j) {
      const double want = outputs[k][static_cast<std::size_t>(j)].get<double>();
      EXPECT_NEAR(y[j], want, 1e-5) << "sample " << k << " output " << j;
      saw_nonzero = saw_nonzero || std::abs(want) > 0.05;
    }
  }
  EXPECT_TRUE(saw_nonzero);
}

}  // namespace
}  // namespace fhdrl
