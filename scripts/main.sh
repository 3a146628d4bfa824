#!/usr/bin/env bash
# Installs missing packages, builds (Release) and runs the main job: one autonomous exploration
# trial of scenario II (an office) with FH-DRL — the frontier heuristic choosing goals, the shipped
# TD3 actor (weights/td3_actor.safetensors) driving — writing its summary, timeline, trajectory
# picture and video to out/main/. Then installs the Python package into .venv/ (see python/README.md).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DFHDRL_BUILD_BENCHMARKS=ON > /dev/null
cmake --build build -j "$(nproc)"
mkdir -p out/main
build/fhdrl_explore --map data/maps/scenario2.yaml --selector fh --controller td3 --seed 1 \
  --out out/main --video out/main/run.mp4 "$@"
echo "[fhdrl] main job done: out/main/summary.json, out/main/timeline.csv, out/main/trajectory.png, out/main/run.mp4"
bash scripts/install_python.sh examples
