#!/usr/bin/env bash
# Issue 15's soak: every shared real map x nf, fh, tour, fh-td3 x seeds 1..SEEDS with the shipped
# defaults (the time limit grows with the map's explorable area), then a table of how each trial
# ended (scripts/soak_table.py). A crash is a trial recorded as failed; a hang would keep this script
# from ending. Resumable: rerun it and it continues where it stopped.
#
# Environment: BUILD_DIR (default build), OUT (default out/soak), SEEDS (5), JOBS (nproc),
# METHODS (nf,fh,tour,fh-td3), SHARED_MAPS (default ../shared/maps).
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-$ROOT/build}
OUT=${OUT:-$ROOT/out/soak}
SEEDS=${SEEDS:-5}
JOBS=${JOBS:-$(nproc)}
METHODS=${METHODS:-nf,fh,tour,fh-td3}
SHARED_MAPS=${SHARED_MAPS:-$ROOT/../shared/maps}
[[ -d "$SHARED_MAPS" ]] || { echo "error: $SHARED_MAPS (the shared real maps) is absent" >&2; exit 1; }
cd "$ROOT"
maps=$(ls "$SHARED_MAPS"/*.yaml | sort | paste -sd, -)
start=$(date +%s)
set +e
"$BUILD_DIR/fhdrl_bench" --maps "$maps" --methods "$METHODS" --seeds "$SEEDS" --jobs "$JOBS" --no-figures --out "$OUT"
rc=$?
set -e
printf 'wall time: %ds on %s jobs\n' $(( $(date +%s) - start )) "$JOBS"
python3 "$ROOT/scripts/soak_table.py" "$OUT"
exit $rc
