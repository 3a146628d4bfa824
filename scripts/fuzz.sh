#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ with clang (ASan + UBSan) in build-fuzz/, replays every
# committed corpus input (regressions: every input that ever crashed stays there), then fuzzes each
# target for SECONDS (default 30; with the clang build of the modules they link, about 5-6 min on
# 2 idle cores, inside CI's budget). New inputs go to build-fuzz/corpus/, findings to
# build-fuzz/findings/; a finding fails the script. Usage: bash scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
if ! command -v clang++ >/dev/null; then
  echo "[fuzz] clang++ not found: bash scripts/install_deps.sh installs it" >&2
  exit 1
fi
jobs=$(nproc)
CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=None \
  -DCMAKE_CXX_FLAGS="-O1 -gline-tables-only" -DFHDRL_BUILD_FUZZERS=ON -DFHDRL_BUILD_TESTS=OFF \
  -DFHDRL_BUILD_APPS=OFF -DFHDRL_BUILD_BENCHMARKS=OFF -DFHDRL_LEARNER_SIMD=OFF >/dev/null
cmake --build build-fuzz -j "$jobs" --target fhdrl_fuzzers
export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
mkdir -p build-fuzz/findings
for name in map_loader safetensors exploration_config training_config; do
  fuzzer=build-fuzz/fuzz/fhdrl_fuzz_$name
  corpus=fuzz/corpus/$name
  echo "[fuzz] $name: replaying $(find "$corpus" -type f | wc -l) committed inputs"
  find "$corpus" -type f -print0 | xargs -0 "$fuzzer" -rss_limit_mb=2048 -timeout=10 2>build-fuzz/findings/$name.replay.log \
    || { tail -40 build-fuzz/findings/$name.replay.log; echo "[fuzz] $name: a committed input fails" >&2; exit 1; }
  echo "[fuzz] $name: fuzzing for $seconds s"
  mkdir -p build-fuzz/corpus/$name
  if ! "$fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=12288 -print_final_stats=1 \
      -artifact_prefix=build-fuzz/findings/$name- build-fuzz/corpus/$name "$corpus" 2>build-fuzz/findings/$name.log; then
    tail -60 build-fuzz/findings/$name.log
    echo "[fuzz] $name: finding in build-fuzz/findings/ (fix it, add the input to $corpus/ and a gtest)" >&2
    exit 1
  fi
  grep -E "stat::number_of_executed_units|stat::new_units_added" build-fuzz/findings/$name.log | tr '\n' ' '
  echo
done
echo "[fuzz] no findings"
