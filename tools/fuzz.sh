#!/usr/bin/env bash
# Fuzzing: builds the libFuzzer targets (tests/fuzz/, clang++ with ASan and
# UBSan) in build-fuzz/ and runs each for a bounded time from its seed corpus;
# any crash, leak, sanitizer report or broken invariant fails the script.
#
#   tools/fuzz.sh                 every target, FUZZ_SECONDS (default 60) each
#   tools/fuzz.sh c_api           one target
#   FUZZ_SECONDS=600 FUZZ_JOBS=2 tools/fuzz.sh
#   FUZZ_BUILD_DIR=DIR            build directory (default build-fuzz/)
#   FUZZ_SEED=N                   libFuzzer's random seed (default: a new one each run;
#                                 .ci/run fixes it, so a CI run is reproducible)
#   FUZZ_RUNS=N                   stop after N inputs as well (say, a prefix of a run
#                                 verified clean with the same seed)
#
# New inputs that reach new code go to build-fuzz/corpus/<target>/ (the seed
# corpus in tests/fuzz/corpus/ is only read). A crashing input is written to
# build-fuzz/findings/<target>/; copy it to tests/fuzz/regressions/<target>/
# and ctest replays it for ever (tests/hardening/test_regressions.cpp).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build=${FUZZ_BUILD_DIR:-$root/build-fuzz}
seconds=${FUZZ_SECONDS:-60}
jobs=${FUZZ_JOBS:-1}
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(scene_file c_api)
for t in "${targets[@]}"; do
  if [ ! -d "$root/tests/fuzz/corpus/$t" ]; then
    echo "usage: tools/fuzz.sh [scene_file|c_api ...]  (unknown target '$t')" >&2
    exit 2
  fi
done

# The ISA units at -O1: faster to build, and the fuzzer looks for wrong
# answers and bad memory, not speed.
cmake -S "$root/tests/fuzz" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DRAYPACK_ISA_OPT=-O1 >/dev/null
cmake --build "$build" -j2

export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_leaks=1:allocator_may_return_null=1"
export UBSAN_OPTIONS="halt_on_error=1:abort_on_error=1:print_stacktrace=1"
# The targets test every path the CPU has; RAYPACK_ISA would pin auto to one.
unset RAYPACK_ISA

status=0
for t in "${targets[@]}"; do
  seeds="$root/tests/fuzz/corpus/$t"
  work="$build/corpus/$t"
  findings="$build/findings/$t"
  mkdir -p "$work" "$findings"
  extra=()
  [ -d "$root/tests/fuzz/regressions/$t" ] && extra+=("$root/tests/fuzz/regressions/$t")
  parallel=()
  [ "$jobs" -gt 1 ] && parallel=(-jobs="$jobs" -workers="$jobs")
  seed=()
  [ -n "${FUZZ_SEED:-}" ] && seed=(-seed="$FUZZ_SEED")
  [ -n "${FUZZ_RUNS:-}" ] && seed+=(-runs="$FUZZ_RUNS")
  dict=()
  [ -f "$root/tests/fuzz/$t.dict" ] && dict=(-dict="$root/tests/fuzz/$t.dict")
  echo "fuzz: $t for ${seconds}s"
  # -rss_limit_mb: a target that needs more than 2 GB for a small input is a finding.
  if ! "$build/fuzz_$t" "$work" "$seeds" "${extra[@]}" "${dict[@]}" \
      "${seed[@]}" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2048 -max_len=8192 \
      "${parallel[@]}" -print_final_stats=1 \
      -artifact_prefix="$findings/" 2>"$build/$t.log"; then
    echo "fuzz: $t FAILED; input(s) in $findings/, log in $build/$t.log" >&2
    grep -E "ERROR|invariant|SUMMARY" "$build/$t.log" | head -20 >&2 || true
    status=1
    continue
  fi
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$build/$t.log" | sed "s/^/fuzz: $t /" || true
done
[ $status -eq 0 ] && echo "fuzz: clean"
exit $status
