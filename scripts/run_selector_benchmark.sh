#!/usr/bin/env bash
# The selectors beyond the paper against nearest-frontier: nf, explore-lite, fh, fh-path, gain,
# tour, tour-td3 and fh-td3 on scenarios I-III and the shared real maps (all but willow_full, see
# docs/results/selectors/README.md), seeds 1-3, then the full-knowledge reference tour of every
# map and seed, and a summary of per-map ratios and their medians.
#
# Environment: BUILD_DIR (default build), OUT (default out/selectors), SEEDS (3), JOBS ($(nproc)),
# SHARED (default ../shared/maps). Resumable like every fhdrl_bench run.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-$ROOT/build}
OUT=${OUT:-$ROOT/out/selectors}
SEEDS=${SEEDS:-3}
JOBS=${JOBS:-$(nproc)}
SHARED=${SHARED:-$ROOT/../shared/maps}
cd "$ROOT"
maps=data/maps/scenario1.yaml,data/maps/scenario2.yaml,data/maps/scenario3.yaml
for m in aws_small_house ipa_freiburg79 nav2_smoothers_world stage_cave stdr_hospital_section stdr_simple_rooms \
         tb3_world tb_stage_maze; do
  maps+=",$(realpath --relative-to="$ROOT" "$SHARED/$m.yaml")"
done
start=$(date +%s)
set +e
"$BUILD_DIR/fhdrl_bench" --maps "$maps" --methods nf,explore-lite,fh,fh-path,gain,tour,tour-td3,fh-td3 \
  --seeds "$SEEDS" --jobs "$JOBS" --out "$OUT" "$@"
rc=$?
"$BUILD_DIR/fhdrl_bench" --merge "$OUT" --reference --out "$OUT/with_reference" >/dev/null
set -e
cp "$OUT/with_reference/reference.csv" "$OUT/reference.csv"
python3 "$ROOT/scripts/selector_summary.py" "$OUT" > "$OUT/summary.md"
printf 'wall time: %ds on %s jobs; summary: %s/summary.md\n' $(( $(date +%s) - start )) "$JOBS" "$OUT"
exit $rc
