#!/usr/bin/env bash
# Programs outside the project built against raypack, in a temporary directory:
#   install  cmake --install into a temporary prefix, then a C and a C++ CMake
#            project (find_package) and a pkg-config build against it;
#   subdir   a project that builds raypack with add_subdirectory.
# Usage: run_install_test.sh install|subdir RAYPACK_SOURCE_DIR RAYPACK_BUILD_DIR
# RAYPACK_LIBDIR is the build's CMAKE_INSTALL_LIBDIR (default lib); RAYPACK_ISA_OPT, when
# set, is the ISA units' optimisation flag for the add_subdirectory build.
# CC, CXX, CFLAGS, CXXFLAGS, LDFLAGS and CMAKE_GENERATOR pass through (so a
# sanitizer build tests consumers built with the same flags).
set -euo pipefail
mode=$1
src=$(cd "$2" && pwd)
build=$(cd "$3" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/raypack-install-test.XXXXXX")
trap 'rm -rf "$work"' EXIT
prefix="$work/prefix"
libdir=${RAYPACK_LIBDIR:-lib}  # CMAKE_INSTALL_LIBDIR of the build
jobs=2
step() { printf '\n== [%ss] %s\n' "$SECONDS" "$*"; }
fail() { printf 'install test: FAILED: %s\n' "$*" >&2; exit 1; }

configure_and_run() {  # name, project dir, extra cmake arguments...
  local name=$1 dir=$2
  shift 2
  step "$name"
  cmake -S "$dir" -B "$work/$name" -DCMAKE_BUILD_TYPE=Release "$@" > "$work/$name.log" 2>&1 ||
    { cat "$work/$name.log"; fail "$name: configure"; }
  cmake --build "$work/$name" -j"$jobs" >> "$work/$name.log" 2>&1 || { cat "$work/$name.log"; fail "$name: build"; }
  "$work/$name/app" || fail "$name: the program failed"
}

if [ "$mode" = subdir ]; then
  # The ISA units' optimisation flag of the build under test (the sanitizer build's -O1).
  configure_and_run add-subdirectory "$here/subdir_project" -DRAYPACK_SOURCE_DIR="$src" \
    ${RAYPACK_ISA_OPT:+-DRAYPACK_ISA_OPT="$RAYPACK_ISA_OPT"}
  printf '\nadd_subdirectory test: built and ran (%ss)\n' "$SECONDS"
  exit 0
fi
[ "$mode" = install ] || fail "unknown mode '$mode' (install or subdir)"

step "install into $prefix"
cmake --install "$build" --prefix "$prefix" > "$work/install.log" || { cat "$work/install.log"; fail "cmake --install"; }
for f in include/raypack/raypack.h include/raypack/raypack.hpp $libdir/cmake/raypack/raypackConfig.cmake \
         $libdir/cmake/raypack/raypackConfigVersion.cmake $libdir/cmake/raypack/raypackTargets.cmake \
         $libdir/pkgconfig/raypack.pc; do
  [ -f "$prefix/$f" ] || fail "$f is not installed"
done
ls "$prefix/$libdir"/libraypack.* > /dev/null || fail "no libraypack in $prefix/$libdir"
# The package must not need xsimd (private, header-only) or Debian's missing xtl.
leaks=$(grep -rniE 'xsimd|xtl' "$prefix/$libdir/cmake/raypack" "$prefix/$libdir/pkgconfig/raypack.pc" | grep -vE '^[^:]*:[0-9]+: *#' || true)
[ -z "$leaks" ] || fail "the installed package refers to xsimd or xtl: $leaks"
if [ -e "$prefix/$libdir/libraypack.so" ]; then
  # grep reads all its input (no -q): with pipefail, a grep that quits at
  # the first match kills the writer with SIGPIPE and the check fails.
  readelf -d "$prefix/$libdir/libraypack.so" | grep 'SONAME.*libraypack\.so\.0\.1' > /dev/null || fail "SONAME is not libraypack.so.0.1"
  # Only the C API and namespace raypack are exported.
  stray=$(nm -D --defined-only -C "$prefix/$libdir/libraypack.so" | awk '{$1=""; $2=""; sub(/^  /, ""); print}' |
          grep -vE '^(rp_|raypack::)' || true)
  [ -z "$stray" ] || fail "libraypack.so exports symbols outside the APIs: $stray"
  # Read the symbols once: with pipefail, nm | grep -q fails whenever grep
  # exits at its first match before nm has written everything (SIGPIPE).
  exported=$(nm -D --defined-only "$prefix/$libdir/libraypack.so")
  for f in rp_scene_new rp_intersect rp_render rp_last_error rp_options_init rp_intersect_with rp_occluded_with \
           rp_render_with; do
    grep -qw "$f" <<< "$exported" || fail "libraypack.so does not export $f"
  done
fi

configure_and_run c-find-package "$here/c_project" -DCMAKE_PREFIX_PATH="$prefix"
configure_and_run cxx-find-package "$here/cxx_project" -DCMAKE_PREFIX_PATH="$prefix"

step "a version the package does not satisfy is refused"
mkdir -p "$work/wrong-version-src"
printf 'cmake_minimum_required(VERSION 3.20)\nproject(v LANGUAGES C)\nfind_package(raypack 0.2 REQUIRED)\n' \
  > "$work/wrong-version-src/CMakeLists.txt"
if cmake -S "$work/wrong-version-src" -B "$work/wrong-version" -DCMAKE_PREFIX_PATH="$prefix" > "$work/wv.log" 2>&1; then
  fail "find_package(raypack 0.2) succeeded against 0.1"
fi
grep -q "raypackConfigVersion.cmake\|not compatible\|version" "$work/wv.log" || { cat "$work/wv.log"; fail "no version message"; }

step "pkg-config"
export PKG_CONFIG_PATH="$prefix/$libdir/pkgconfig"
[ "$(pkg-config --modversion raypack)" = "0.1.0" ] || fail "pkg-config --modversion is not 0.1.0"
# shellcheck disable=SC2046  # pkg-config output is meant to be split
${CC:-cc} -std=c99 -Wall -Wextra -pedantic -Werror ${CFLAGS:-} "$here/consumer.c" -o "$work/pkgconfig-app" \
  $(pkg-config --cflags --libs raypack) -lm ${LDFLAGS:-} || fail "pkg-config build"
env -u LD_LIBRARY_PATH "$work/pkgconfig-app" || fail "pkg-config: the program failed"

printf '\ninstall test: all consumers built and ran (%ss)\n' "$SECONDS"
