#!/usr/bin/env bash
# The test command: installs what is missing, builds everything in build/,
# and runs the whole GoogleTest suite with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)"
