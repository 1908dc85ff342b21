#!/usr/bin/env bash
# The main job: installs what is missing, builds, renders the default scene
# to raypack-default.png and prints rays per second for every path the CPU has.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
build/tools/raypack info
build/tools/raypack render --scene default -o raypack-default.png
for isa in scalar avx2 avx512; do
  if build/tools/raypack info | grep -qE "^  $isa +[0-9]+ lanes  supported"; then
    build/tools/raypack render --scene default --isa "$isa" --threads 1 --repeat 9 --no-output
  fi
done
