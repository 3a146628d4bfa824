#pragma once
// Where a suite finds the project's data and the shared maps (tests/test_environment.cpp sets both
// variables from the paths compiled into the suite; the environment overrides them).
#include <cstdlib>
#include <string>

namespace fhdrl::test {

/// The project's data folder (maps, configs, weights): FHDRL_DATA_DIR, else "data".
inline std::string data_dir() {
  const char* d = std::getenv("FHDRL_DATA_DIR");
  return d ? d : "data";
}

/// The shared ROS maps folder: FHDRL_SHARED_MAPS, else empty (tests that need it skip).
inline std::string shared_maps() {
  const char* d = std::getenv("FHDRL_SHARED_MAPS");
  return d ? d : "";
}

}  // namespace fhdrl::test
