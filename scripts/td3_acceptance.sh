#!/usr/bin/env bash
# Reruns every figure the TD3 weights card (weights/README.md) quotes for an actor:
#   - fhdrl_train --eval, 200 episodes with 6 dynamic obstacles (the acceptance stream, seed 1),
#     the same on a second stream (seed 7) and without dynamic obstacles;
#   - fhdrl_explore --controller td3 and the classical controller, scenarios I-III, seeds 1-3;
#   - scenarios I-II among 6 moving obstacles, seeds 1-10: TD3, TD3 with its dynamic shield off, and
#     the classical controller (collisions per 100 simulated seconds, exploration);
# and writes them to OUT (default out/td3_acceptance/) as JSON files plus a markdown table.
#
#   WEIGHTS=weights/td3_actor.safetensors BUILD_DIR=build OUT=out/td3_acceptance bash scripts/td3_acceptance.sh
#
# Needs a Release build (scripts/main.sh or scripts/test.sh makes one). About 4 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
WEIGHTS=${WEIGHTS:-weights/td3_actor.safetensors}
OUT=${OUT:-out/td3_acceptance}
EXPLORE_CONFIG=${EXPLORE_CONFIG:-}
for app in fhdrl_train fhdrl_explore; do
  [ -x "$BUILD_DIR/$app" ] || { echo "td3_acceptance: $BUILD_DIR/$app missing; build first" >&2; exit 2; }
done
[ -f "$WEIGHTS" ] || { echo "td3_acceptance: no weights file $WEIGHTS" >&2; exit 2; }
mkdir -p "$OUT"

echo "[td3] evaluating $WEIGHTS"
"$BUILD_DIR/fhdrl_train" --eval "$WEIGHTS" --episodes 200 --dynamic-obstacles 6 > "$OUT/eval.json"
"$BUILD_DIR/fhdrl_train" --eval "$WEIGHTS" --episodes 200 --dynamic-obstacles 6 --seed 7 > "$OUT/eval_seed7.json"
"$BUILD_DIR/fhdrl_train" --eval "$WEIGHTS" --episodes 200 --dynamic-obstacles 0 > "$OUT/eval_static.json"
cat "$OUT/eval.json"

config_args=()
[ -n "$EXPLORE_CONFIG" ] && config_args=(--config "$EXPLORE_CONFIG")
for controller in td3 classical; do
  for map in 1 2 3; do
    for seed in 1 2 3; do
      dir="$OUT/explore/${controller}_s${map}_seed${seed}"
      weights_args=()
      [ "$controller" = td3 ] && weights_args=(--weights "$WEIGHTS")
      echo "[td3] explore $controller scenario$map seed $seed"
      "$BUILD_DIR/fhdrl_explore" --map "data/maps/scenario$map.yaml" --controller "$controller" \
        "${weights_args[@]}" "${config_args[@]}" --seed "$seed" --out "$dir" > /dev/null
    done
  done
done

# Among moving obstacles (the exploration config's defaults otherwise; the shield-off run adds one key).
printf 'td3_controller:\n  dynamic_shield:\n    enabled: false\n' > "$OUT/no_shield.yaml"
[ -n "$EXPLORE_CONFIG" ] && { echo "td3_acceptance: EXPLORE_CONFIG is not combined with the shield-off runs" >&2; }
for run in td3 td3_noshield classical; do
  for map in 1 2; do
    for seed in $(seq 1 10); do
      dir="$OUT/explore_dynamic/${run}_s${map}_seed${seed}"
      args=(--controller "${run%_noshield}")
      [ "$run" != classical ] && args+=(--weights "$WEIGHTS")
      [ "$run" = td3_noshield ] && args+=(--config "$OUT/no_shield.yaml")
      echo "[td3] explore among 6 moving obstacles: $run scenario$map seed $seed"
      "$BUILD_DIR/fhdrl_explore" --map "data/maps/scenario$map.yaml" "${args[@]}" --dynamic-obstacles 6 \
        --seed "$seed" --out "$dir" > /dev/null
    done
  done
done

python3 - "$OUT" <<'EOF'
import json, sys, pathlib
out = pathlib.Path(sys.argv[1])
rows = ["| controller | map | seed | completed | explored % | collisions | time s | distance m |",
        "|---|---|---|---|---|---|---|---|"]
for controller in ("td3", "classical"):
    for m in (1, 2, 3):
        for s in (1, 2, 3):
            j = json.loads((out / "explore" / f"{controller}_s{m}_seed{s}" / "summary.json").read_text())
            rows.append(f"| {controller} | scenario{m} | {s} | {str(j['completed']).lower()} | "
                        f"{j['exploration_rate']:.2f} | {j['collisions']} | {j['time_s']:.1f} | {j['distance_m']:.2f} |")
dyn = ["| controller | map | collisions (with moving obstacles) | simulated s | collisions / 100 s | mean explored % | runs >= 97 % |",
       "|---|---|---|---|---|---|---|"]
for run in ("td3", "td3_noshield", "classical"):
    for m in (1, 2):
        runs = [json.loads((out / "explore_dynamic" / f"{run}_s{m}_seed{s}" / "summary.json").read_text())
                for s in range(1, 11)]
        c = sum(j["collisions"] for j in runs)
        d = sum(1 for j in runs for e in j.get("collision_events", []) if e.get("with") == "dynamic")
        t = sum(j["time_s"] for j in runs)
        rates = [j["exploration_rate"] for j in runs]
        dyn.append(f"| {run} | scenario{m} | {c} ({d}) | {t:.0f} | {100 * c / t:.2f} | "
                   f"{sum(rates) / len(rates):.1f} | {sum(r >= 97 for r in rates)}/10 |")
lines = ["## fhdrl_train --eval", ""]
for name in ("eval", "eval_seed7", "eval_static"):
    lines += [f"{name}: `{(out / (name + '.json')).read_text().strip()}`", ""]
lines += ["## fhdrl_explore, scenarios I-III, seeds 1-3", ""] + rows
lines += ["", "## fhdrl_explore among 6 moving obstacles (--dynamic-obstacles 6), scenarios I-II, seeds 1-10", ""] + dyn
(out / "table.md").write_text("\n".join(lines) + "\n")
print("\n".join(lines))
EOF
echo "[td3] done: $OUT/table.md"
