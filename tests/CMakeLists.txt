# The GoogleTest suite, run by ctest: the kernel against an independent double
# reference on every ISA path, the scene file and CLI errors, and the
# dispatch on emulated CPUs (qemu-x86_64 -cpu Nehalem / Haswell).
find_package(GTest REQUIRED)
include(GoogleTest)

# The double-precision reference (ray/sphere, camera, shading). It shares no
# code with the kernel; other test directories may link it.
add_library(raypack_test_reference STATIC
  reference/ref_intersect.cpp
  reference/ref_render.cpp)
target_include_directories(raypack_test_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Only for the plain structs of raypack.hpp (Sphere, DistantLight, Camera).
target_link_libraries(raypack_test_reference PUBLIC raypack::raypack)
target_compile_options(raypack_test_reference PRIVATE -Wall -Wextra)

# Helpers for test files: ISA parameters, owned ray/hit streams, fixtures.
add_library(raypack_test_support STATIC
  test_support.cpp
  stream_fixtures.cpp)
target_include_directories(raypack_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(raypack_test_support PUBLIC raypack_test_reference raypack_tooling GTest::gtest GTest::gmock)
target_compile_options(raypack_test_support PRIVATE -Wall -Wextra)

set(raypack_test_sources
  test_intersect.cpp
  test_occluded.cpp
  test_tangent.cpp
  test_isa_identity.cpp
  test_render.cpp
  test_lambert.cpp
  test_threads.cpp
  test_profile.cpp
  test_scene_api.cpp
  test_dispatch.cpp
  test_scene_file.cpp)
if(TARGET raypack_cli)
  list(APPEND raypack_test_sources test_cli.cpp)
endif()
add_executable(raypack_tests ${raypack_test_sources})
target_link_libraries(raypack_tests PRIVATE raypack_test_support GTest::gtest_main)
target_compile_options(raypack_tests PRIVATE -Wall -Wextra)
# test_threads.cpp checks the worker pool and its shares (kernel/src/workers.hpp).
target_include_directories(raypack_tests PRIVATE ${PROJECT_SOURCE_DIR}/kernel/src)
target_compile_definitions(raypack_tests PRIVATE RAYPACK_TEST_SCENES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenes")
if(TARGET raypack_cli)
  target_compile_definitions(raypack_tests PRIVATE RAYPACK_CLI_PATH="$<TARGET_FILE:raypack_cli>")
  add_dependencies(raypack_tests raypack_cli)
endif()
# NO_PRETTY_VALUES: the ISA parameter already names each case (".../avx2").
gtest_discover_tests(raypack_tests NO_PRETTY_VALUES DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS kernel)

# --- Emulated CPUs ------------------------------------------------------------
# Nehalem has no AVX at all (any AVX instruction is SIGILL): proves the scalar
# fallback and that dispatch never strays. Haswell has AVX2 but no AVX-512.
# Without qemu the tests stay registered and report as skipped (exit 77).
find_program(RAYPACK_QEMU qemu-x86_64)
set(_qemu sh ${CMAKE_CURRENT_SOURCE_DIR}/run_under_qemu.sh "${RAYPACK_QEMU}")
# Auto must see no RAYPACK_ISA from the caller's environment.
if(CMAKE_VERSION VERSION_GREATER_EQUAL 3.22)
  set(_no_isa_env ENVIRONMENT_MODIFICATION "RAYPACK_ISA=unset:")
else()
  set(_no_isa_env ENVIRONMENT "RAYPACK_ISA=")
endif()
function(raypack_qemu_test name cpu pass_regex)
  add_test(NAME ${name} COMMAND ${_qemu} ${cpu} ${ARGN})
  set_tests_properties(${name} PROPERTIES
    FAIL_REGULAR_EXPRESSION "Illegal instruction|ended by signal"
    SKIP_RETURN_CODE 77 TIMEOUT 90 LABELS qemu ${_no_isa_env})
  if(pass_regex)
    set_tests_properties(${name} PROPERTIES PASS_REGULAR_EXPRESSION "${pass_regex}")
  endif()
endfunction()
if(TARGET raypack_cli)
  raypack_qemu_test(qemu.nehalem.info Nehalem "auto: scalar" $<TARGET_FILE:raypack_cli> info)
  raypack_qemu_test(qemu.haswell.info Haswell "auto: avx2" $<TARGET_FILE:raypack_cli> info)
  foreach(_cpu Nehalem Haswell)
    string(TOLOWER ${_cpu} _name)
    set(_path scalar)
    if(_cpu STREQUAL Haswell)
      set(_path avx2)
    endif()
    raypack_qemu_test(qemu.${_name}.render ${_cpu} "${_path}/stable" $<TARGET_FILE:raypack_cli>
                      render --scene default --width 32 --height 24 --no-output --threads 2)
  endforeach()
endif()
# The whole gtest suite but the CLI tests (their child process would run on
# the real CPU): paths the emulated CPU lacks must skip, the rest pass. The
# exit status decides (gtest fails on any failed test). About 10 s each.
foreach(_cpu Nehalem Haswell)
  string(TOLOWER ${_cpu} _name)
  raypack_qemu_test(qemu.${_name}.gtest ${_cpu} "" $<TARGET_FILE:raypack_tests>
                    --gtest_filter=-CliTest.* --gtest_brief=1)
endforeach()

# The README's code examples, compiled and run (tests/readme/CMakeLists.txt).
add_subdirectory(readme)

# Test directories owned by later work plug in here when they exist. The list
# is a cache variable so one suite can be built alone (-DRAYPACK_TEST_DIRS=bvh).
set(RAYPACK_TEST_DIRS "accuracy;embedding;bvh;hardening;reference_quad" CACHE STRING
    "Test subdirectories to add when they have a CMakeLists.txt")
foreach(_dir IN LISTS RAYPACK_TEST_DIRS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_dir}/CMakeLists.txt)
    add_subdirectory(${_dir})
  endif()
endforeach()
