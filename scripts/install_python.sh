#!/usr/bin/env bash
# Creates the virtual environment .venv/ (when missing) and installs the Python package from
# python/ into it with pip (scikit-build-core builds the nanobind extension against the C++
# library), with the extras named in $1 (default "test": pytest, dask[distributed], safetensors).
# Needs the C++ build dependencies (scripts/install_deps.sh) and a Python >= 3.9 with venv and headers.
set -euo pipefail
cd "$(dirname "$0")/.."
extras="${1:-test}"
python="${PYTHON:-python3}"
if ! "$python" -c "import ensurepip, sysconfig, os, sys; sys.exit(not os.path.exists(os.path.join(sysconfig.get_paths()['include'], 'Python.h')))" 2>/dev/null; then
  echo "[fhdrl] installing python3-venv and python3-dev"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends python3 python3-venv python3-dev
  python=python3
fi
[ -x .venv/bin/python ] || "$python" -m venv .venv
.venv/bin/python -m pip install -q --upgrade pip
echo "[fhdrl] building and installing the Python package (python/) into .venv"
.venv/bin/python -m pip install -q "./python[${extras}]"
.venv/bin/python -c "import fhdrl; print('[fhdrl] Python package', fhdrl.__version__, 'installed in .venv')"
