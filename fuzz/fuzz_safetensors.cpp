// libFuzzer target: the safetensors reader. Bad input must be an fhdrl::Error; anything else is a
// finding, and so is a tensor that read back with a value count its shape does not give.
#include <fhdrl/core/error.hpp>
#include <fhdrl/io/safetensors.hpp>

#include "fuzz_input.hpp"

#include <cmath>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fhdrl::fuzz::write_scratch("weights.safetensors", data, size);
  try {
    const fhdrl::SafeTensors st = fhdrl::read_safetensors(path);
    for (const auto& [name, tensor] : st.tensors) {
      std::size_t count = 1;
      for (const auto d : tensor.shape) count *= static_cast<std::size_t>(d);
      if (count != tensor.values.size()) std::abort();
      for (const float v : tensor.values)
        if (!std::isfinite(v)) std::abort();
    }
  } catch (const fhdrl::Error&) {
  }
  return 0;
}
