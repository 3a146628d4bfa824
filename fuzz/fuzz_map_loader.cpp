// libFuzzer target: the map_server loader (YAML + PGM/PNG). An input is the YAML text, a NUL byte,
// then the image's bytes, written as both image.pgm and image.png beside the YAML (the seeds name
// one of them). Bad input must be an fhdrl::Error; anything else (a crash, a sanitizer report, any
// other exception escaping) is a finding.
#include <fhdrl/core/error.hpp>
#include <fhdrl/io/map_io.hpp>

#include "fuzz_input.hpp"

#include <cstring>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto* nul = static_cast<const std::uint8_t*>(std::memchr(data, 0, size));
  const std::size_t yaml_size = nul ? static_cast<std::size_t>(nul - data) : size;
  const std::uint8_t* image = nul ? nul + 1 : data + size;
  const std::size_t image_size = nul ? size - yaml_size - 1 : 0;
  fhdrl::fuzz::write_scratch("image.pgm", image, image_size);
  fhdrl::fuzz::write_scratch("image.png", image, image_size);
  const std::string yaml = fhdrl::fuzz::write_scratch("map.yaml", data, yaml_size);
  try {
    const fhdrl::LoadedMap map = fhdrl::load_map(yaml);
    // A loaded map is whole: as many cells as its geometry says, every value a ROS occupancy.
    if (map.grid.data.size() != static_cast<std::size_t>(map.grid.width()) * static_cast<std::size_t>(map.grid.height()))
      std::abort();
    for (const std::int8_t v : map.grid.data)
      if (v != -1 && (v < 0 || v > 100)) std::abort();
  } catch (const fhdrl::Error&) {
  }
  return 0;
}
