#!/usr/bin/env bash
# Installs missing packages, then builds and runs the whole test suite: the C++ tests twice, in a
# normal Release build (build/) and an ASan+UBSan build (build-sanitize/), and the Python package's
# pytest suite (python/tests/) against the package installed into .venv/; last, the libFuzzer targets
# (scripts/fuzz.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
jobs=$(nproc)
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DFHDRL_BUILD_BENCHMARKS=ON
cmake --build build -j "$jobs"
ctest --test-dir build --output-on-failure -j "$jobs"
bash scripts/install_python.sh test
FHDRL_BUILD_DIR="$PWD/build" .venv/bin/python -m pytest python/tests -q -p no:cacheprovider
cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFHDRL_SANITIZE=ON
cmake --build build-sanitize -j "$jobs"
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build-sanitize --output-on-failure -j "$jobs"
# libFuzzer targets (clang, ASan + UBSan): the committed corpora replayed, then each target fuzzed
# for a bounded time (scripts/fuzz.sh; a few minutes with the clang build).
bash scripts/fuzz.sh
