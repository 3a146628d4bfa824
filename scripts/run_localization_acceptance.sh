#!/usr/bin/env bash
# Issue 15 section 4's acceptance: scenarios I-III, seeds 1..SEEDS, lidar noise 0.02 m, dropout 5 %,
# a 5 cm / 2 degree localization error (docs/results/localization/acceptance.yaml), one fhdrl_bench
# run per selector, then a table of exploration, completion, static collisions and map agreement
# from every trial's summary.json.
#
# Environment: BUILD_DIR (default build), OUT (default out/localization), SEEDS (3), JOBS (nproc),
# METHODS (nf,fh), CONFIG (the acceptance yaml).
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-$ROOT/build}
OUT=${OUT:-$ROOT/out/localization}
SEEDS=${SEEDS:-3}
JOBS=${JOBS:-$(nproc)}
METHODS=${METHODS:-nf,fh}
CONFIG=${CONFIG:-docs/results/localization/acceptance.yaml}
cd "$ROOT"
maps=data/maps/scenario1.yaml,data/maps/scenario2.yaml,data/maps/scenario3.yaml
set +e
"$BUILD_DIR/fhdrl_bench" --maps "$maps" --methods "$METHODS" --seeds "$SEEDS" --jobs "$JOBS" \
  --config "$CONFIG" --no-figures --out "$OUT"
rc=$?
set -e
python3 "$ROOT/scripts/localization_table.py" "$OUT"
exit $rc
