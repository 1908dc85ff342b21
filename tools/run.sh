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
# The benchmark suite, short version (about 2 minutes on 2 cores; the full one
# is `build/bench/raypack_bench --raypack_suite=full`), then its table and charts.
build/bench/raypack_bench --benchmark_out=build/bench-short.json --benchmark_out_format=json
python3 tools/bench_table.py build/bench-short.json
/usr/bin/python3 tools/charts/bench_charts.py build/bench-short.json build/charts
