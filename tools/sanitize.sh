#!/usr/bin/env bash
# Sanitizer build: the library, the command and the whole test suite with
# AddressSanitizer + UndefinedBehaviorSanitizer (clang++), run by ctest; any
# report fails. clang, not g++: with the sanitizers on, g++ compiles the ISA
# units several times more slowly, which put CI past its budget.
#
#   tools/sanitize.sh              build in build-sanitize/ and run the suite
#   SANITIZE_BUILD_DIR=DIR tools/sanitize.sh
#   SANITIZE_JOBS=N                build and test parallelism (default 2)
#
# The Python module is left out: an ASan-built extension cannot load into
# Debian's uninstrumented interpreter (the normal build tests it).
# The qemu tests are left out: they run emulated binaries (the sanitizer
# runtime under qemu-user is slow and its shadow-memory mappings are not what
# the emulator expects); they are covered by the normal build.
# So are embedding.install_and_consume and embedding.add_subdirectory: they
# check how another project's build wires raypack in, by building the library
# once more, and run no kernel code the rest of the suite does not.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build=${SANITIZE_BUILD_DIR:-$root/build-sanitize}
jobs=${SANITIZE_JOBS:-2}

# -fno-sanitize-recover: every UBSan check aborts at once, not only with the
# runtime option below, so no report can scroll past unnoticed.
# float-cast-overflow: a float -> int conversion out of range (or of NaN) is
# undefined; named explicitly so that the flags mean the same under g++
# (which leaves it out of "undefined"). Not float-divide-by-zero: the kernels
# rely on IEEE infinities on purpose.
flags="-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer"
# -fsanitize-link-c++-runtime -lstdc++: the C programs (the C API's
# consumers) link a C++ library built with UBSan's C++ checks, whose runtime
# (and the libstdc++ it calls) clang would otherwise link into C++ programs only.
link="-fsanitize=address,undefined,float-cast-overflow -fsanitize-link-c++-runtime -lstdc++"
# -O1 -gline-tables-only for every unit: reports keep file and line, and the
# build takes less time than at -O2 -g.
opt="-O1 -gline-tables-only -DNDEBUG"
cmake -S "$root" -B "$build" \
  -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$opt" -DCMAKE_C_FLAGS_RELWITHDEBINFO="$opt" \
  -DRAYPACK_BUILD_BENCH=OFF -DRAYPACK_BUILD_PYTHON=OFF -DRAYPACK_ISA_OPT=-O1 \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="$link" -DCMAKE_SHARED_LINKER_FLAGS="$link"
cmake --build "$build" -j"$jobs"

export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export UBSAN_OPTIONS="halt_on_error=1:abort_on_error=1:print_stacktrace=1"

# The qemu tests carry the ctest label "qemu" where the suite sets it;
# otherwise they are recognised by name.
if ctest --test-dir "$build" --print-labels 2>/dev/null | grep -qx '  qemu'; then
  exclude=(-LE qemu -E '^embedding\.(install_and_consume|add_subdirectory)$')
else
  exclude=(-E 'qemu|^embedding\.(install_and_consume|add_subdirectory)$')
fi
ctest --test-dir "$build" --output-on-failure -j"$jobs" "${exclude[@]}"

# The command line too: a scene file, the built-in scenes, and bad input
# (which must be rejected with exit code 2, not crash).
cli="$build/tools/raypack"
if [ -x "$cli" ]; then
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
  "$cli" info >/dev/null
  "$cli" render --scene default --width 160 --height 120 -o "$tmp/default.png" >/dev/null
  "$cli" render --scene random-300 --width 96 --height 64 --isa scalar -o "$tmp/random.pfm" >/dev/null
  for corpus in "$root"/tests/fuzz/corpus/scene_file/*.json; do
    [ -e "$corpus" ] || continue
    set +e
    "$cli" render "$corpus" --width 48 --height 32 --no-output >/dev/null 2>&1
    rc=$?
    set -e
    # 0 rendered, 1 failed cleanly (e.g. out of memory), 2 rejected input;
    # anything else (a signal, a sanitizer abort) is a failure.
    if [ "$rc" -gt 2 ]; then
      echo "sanitize: raypack render $corpus exited with $rc" >&2
      exit 1
    fi
  done
fi
echo "sanitize: clean"
