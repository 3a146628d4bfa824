// libFuzzer target: the TD3 training config loader (fhdrl_train --config), as the app reads it.
// Bad input must be an fhdrl::Error naming the file or field.
#include <fhdrl/core/error.hpp>
#include <fhdrl/learning/td3_training_config.hpp>

#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fhdrl::fuzz::write_scratch("td3.yaml", data, size);
  try {
    fhdrl::td3_training_config(path, fhdrl::Td3TrainingOverrides{});
  } catch (const fhdrl::Error&) {
  }
  return 0;
}
