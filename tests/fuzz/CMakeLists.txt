# The libFuzzer targets, a project of their own (built by tools/fuzz.sh with
# clang++): the kernel is compiled here from its sources by kernel/CMakeLists.txt
# itself, so every ISA unit gets exactly its own -m flags and RAYPACK_ISA,
# with coverage instrumentation and ASan + UBSan in every unit.
cmake_minimum_required(VERSION 3.20)
# (Version 0.0.0: the fuzz build is not a release; rp_version() says so.)
project(raypack_fuzz VERSION 0.0.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
get_filename_component(RAYPACK_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz targets need clang++ (libFuzzer); got ${CMAKE_CXX_COMPILER_ID}")
endif()
# -fsanitize=fuzzer-no-link: coverage for libFuzzer in every unit; only the
# fuzz executables link the fuzzer's main. The sanitizers abort on the first
# report (UBSan otherwise prints and continues).
# -gline-tables-only: reports keep file and line, at a fraction of -g's build time.
set(_sanitize -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -gline-tables-only)
add_compile_options(${_sanitize} -fsanitize=fuzzer-no-link)
add_link_options(${_sanitize})

# The library as a static archive, without install rules.
set(RAYPACK_SHARED OFF CACHE BOOL "" FORCE)
set(RAYPACK_INSTALL OFF CACHE BOOL "" FORCE)
# No target profiles: the profile's three cut-kernel units would only add build time.
set(RAYPACK_PROFILE_KERNELS OFF CACHE BOOL "" FORCE)
add_subdirectory(${RAYPACK_ROOT}/kernel kernel)

find_package(nlohmann_json 3 REQUIRED)

function(raypack_fuzz_target name entry)
  add_executable(fuzz_${name} libfuzzer_main.cpp ${ARGN})
  target_compile_definitions(fuzz_${name} PRIVATE RAYPACK_FUZZ_ENTRY=${entry})
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${RAYPACK_ROOT}/tools)
  target_link_libraries(fuzz_${name} PRIVATE raypack::raypack)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endfunction()

# The JSON scene loader, compiled here from its sources (with the built-in
# and zoo scenes' build_scene).
raypack_fuzz_target(scene_file scene_file_one_input
  scene_file_target.cpp
  ${RAYPACK_ROOT}/tools/scenes/scene_file.cpp
  ${RAYPACK_ROOT}/tools/scenes/builtin_scenes.cpp
  ${RAYPACK_ROOT}/tools/scenes/zoo_scenes.cpp)
target_link_libraries(fuzz_scene_file PRIVATE nlohmann_json::nlohmann_json)

raypack_fuzz_target(c_api c_api_one_input c_api_target.cpp)
