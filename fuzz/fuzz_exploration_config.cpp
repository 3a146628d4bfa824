// libFuzzer target: the exploration config loader (fhdrl_explore --config). A config that loads
// must also pass validate(); bad input must be an fhdrl::Error naming the file.
#include <fhdrl/core/error.hpp>
#include <fhdrl/exploration/exploration_config.hpp>

#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fhdrl::fuzz::write_scratch("config.yaml", data, size);
  try {
    const fhdrl::ExplorationConfig config = fhdrl::load_exploration_config(path);
    config.validate();
  } catch (const fhdrl::Error&) {
  }
  return 0;
}
