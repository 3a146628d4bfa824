#!/usr/bin/env bash
# Issue 15 section 2's acceptance: scenarios I-III and three shared real maps, six moving obstacles
# (docs/results/moving_obstacles/acceptance.yaml), seeds 1..SEEDS, nearest-frontier goals driven by
# the classical controller (nf) and by the TD3 policy (nf-td3). Writes fhdrl_bench's table (with
# collisions with moving obstacles per 100 simulated s) and trials.csv into OUT; resumable.
#
# Environment: BUILD_DIR (default build), OUT (default out/moving_obstacles), SEEDS (10), JOBS
# (nproc), METHODS (nf,nf-td3), SHARED_MAPS (default ../shared/maps; the real maps are skipped when
# it is absent), TIME_LIMIT (simulated seconds per trial; default: fhdrl_bench's own, max(10800 s,
# 20 s per explorable m²), the limit a user's run gets).
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-$ROOT/build}
OUT=${OUT:-$ROOT/out/moving_obstacles}
SEEDS=${SEEDS:-10}
JOBS=${JOBS:-$(nproc)}
METHODS=${METHODS:-nf,nf-td3}
SHARED_MAPS=${SHARED_MAPS:-$ROOT/../shared/maps}
TIME_LIMIT=${TIME_LIMIT:-}
cd "$ROOT"
maps=data/maps/scenario1.yaml,data/maps/scenario2.yaml,data/maps/scenario3.yaml
if [[ -d "$SHARED_MAPS" ]]; then
  for m in tb3_world stdr_simple_rooms aws_small_house; do maps+=",$SHARED_MAPS/$m.yaml"; done
else
  echo "note: $SHARED_MAPS is absent; running the three scenarios only" >&2
fi
start=$(date +%s)
set +e
"$BUILD_DIR/fhdrl_bench" --maps "$maps" --methods "$METHODS" --seeds "$SEEDS" --jobs "$JOBS" \
  --config docs/results/moving_obstacles/acceptance.yaml ${TIME_LIMIT:+--time-limit "$TIME_LIMIT"} --no-figures --out "$OUT"
rc=$?
set -e
printf 'wall time: %ds on %s jobs\n' $(( $(date +%s) - start )) "$JOBS"
echo "table: $OUT/table.md; trials: $OUT/trials.csv"
exit $rc
