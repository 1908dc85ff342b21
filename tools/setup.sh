#!/usr/bin/env bash
# Installs the Debian packages raypack needs, if any are missing. Safe to re-run.
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libxsimd-dev nlohmann-json3-dev libpng-dev
  libgtest-dev libgmock-dev libbenchmark-dev libbenchmark-tools libembree-dev
  qemu-user python3-matplotlib python3-scipy
  clang libclang-rt-14-dev
  pybind11-dev python3-dev python3-numpy python3-pytest python3-venv python3-setuptools python3-wheel
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all packages present"
  exit 0
fi
echo "setup: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
