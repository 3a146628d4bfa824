// Linked into every test executable: gives the FHDRL_* path variables their build-tree defaults
// before main() runs, unless the caller set them (so `ctest`, a bare test binary and an IDE all
// see the same paths, and anyone can point a suite at other data).
#include <cstdlib>

namespace {

struct TestEnvironmentDefaults {
  TestEnvironmentDefaults() {
    setenv("FHDRL_SHARED_MAPS", FHDRL_DEFAULT_SHARED_MAPS, 0);
    setenv("FHDRL_DATA_DIR", FHDRL_DEFAULT_DATA_DIR, 0);
    setenv("FHDRL_TEST_DATA", FHDRL_DEFAULT_TEST_DATA, 0);
    setenv("FHDRL_BIN_DIR", FHDRL_DEFAULT_BIN_DIR, 0);
  }
} const defaults;

}  // namespace
