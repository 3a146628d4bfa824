#!/usr/bin/env bash
# Reproduces the paper-style comparison table: all six methods on scenarios I-III, 10 seeds each,
# on every core, into out/paper_benchmark. Resumable: rerun it after an interruption and it
# continues where it stopped (delete the output folder to start over).
#
# Environment overrides: BUILD_DIR (default build), OUT (default out/paper_benchmark), SEEDS (10),
# JOBS ($(nproc)), TIME_LIMIT (simulated seconds per trial, default 3600: above the paper's slowest
# mean, 2611 s for NF on scenario III). Extra arguments go to fhdrl_bench (e.g. --shard 1/2).
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-$ROOT/build}
OUT=${OUT:-$ROOT/out/paper_benchmark}
SEEDS=${SEEDS:-10}
JOBS=${JOBS:-$(nproc)}
TIME_LIMIT=${TIME_LIMIT:-3600}

if [[ ! -x "$BUILD_DIR/fhdrl_bench" ]]; then
  echo "building fhdrl_bench in $BUILD_DIR ..." >&2
  cmake -S "$ROOT" -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$BUILD_DIR" --target fhdrl_bench -j "$JOBS"
fi

# From the repository root, so that trials.csv records the maps as data/maps/... (fhdrl_bench finds
# the shipped TD3 actor for fh-td3 itself: $FHDRL_DATA_DIR, the source tree, or the install).
cd "$ROOT"
maps=data/maps/scenario1.yaml,data/maps/scenario2.yaml,data/maps/scenario3.yaml
start=$(date +%s)
set +e
"$BUILD_DIR/fhdrl_bench" --maps "$maps" --methods nf,cfe,gdae,fh,fh-td3,fh-as-coded --seeds "$SEEDS" \
  --jobs "$JOBS" --time-limit "$TIME_LIMIT" --out "$OUT" "$@"
rc=$?
set -e
elapsed=$(( $(date +%s) - start ))

echo
echo "table:   $OUT/table.md (and table.csv)"
echo "figures: $OUT/figures/ (per map: distance_by_time, rate_by_distance, rate_by_time, paths)"
echo "trials:  $OUT/trials.csv and $OUT/trials/<map>/<method>/seed_<n>/"
printf 'wall time: %dm%02ds on %s jobs (%s cores)\n' $((elapsed / 60)) $((elapsed % 60)) "$JOBS" "$(nproc)"
# Exit status as fhdrl_bench's: 0 every trial completed, 1 bad input, 2 some trial failed or did not complete, 3 internal error.
if [[ $rc -eq 2 ]]; then
  echo "some trials failed or did not complete: see the status, completed and error columns of $OUT/trials.csv (rerun failed ones with --retry-failed)" >&2
fi
exit $rc
