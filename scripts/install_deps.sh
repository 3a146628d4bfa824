#!/usr/bin/env bash
# Installs the Debian packages fhdrl needs, only those that are missing. Run as root (or with sudo).
set -euo pipefail
packages=(cmake ninja-build g++ pkg-config libeigen3-dev libopencv-dev libbox2d-dev liboctomap-dev
          libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev
          clang libclang-rt-dev)  # clang and its sanitizer and libFuzzer runtimes: the fuzz targets (scripts/fuzz.sh)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "[fhdrl] installing: ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
