#pragma once
// Shared helpers of the sim tests.
#include <fhdrl/core/occupancy_grid.hpp>

#include <cstdint>
#include <cstring>
#include <optional>
#include <string>

#include "test_paths.hpp"

namespace fhdrl::test {

// A closed rectangular room: free cells inside a one-cell border of '#', res 0.05 m, origin 0.
inline OccupancyGrid room(int width_cells, int height_cells, double resolution = 0.05) {
  OccupancyGrid g(GridGeometry{width_cells, height_cells, resolution, {0.0, 0.0}}, OccupancyGrid::kFree);
  for (int y = 0; y < height_cells; ++y)
    for (int x = 0; x < width_cells; ++x)
      if (x == 0 || y == 0 || x == width_cells - 1 || y == height_cells - 1) g.at({x, y}) = OccupancyGrid::kOccupied;
  return g;
}

// FNV-1a over raw bytes: equal hashes mean bit-identical values.
struct Hasher {
  std::uint64_t h = 1469598103934665603ULL;
  template <typename T>
  void add(const T& v) {
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, &v, sizeof(T));
    for (unsigned char b : bytes) h = (h ^ b) * 1099511628211ULL;
  }
};

// Path of a shared map's YAML, or nullopt when the shared maps folder is absent.
inline std::optional<std::string> shared_map(const std::string& name) {
  const std::string dir = shared_maps();
  if (dir.empty()) return std::nullopt;
  const std::string path = dir + "/" + name + ".yaml";
  if (FILE* f = std::fopen(path.c_str(), "r")) {
    std::fclose(f);
    return path;
  }
  return std::nullopt;
}

}  // namespace fhdrl::test
