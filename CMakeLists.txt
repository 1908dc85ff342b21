# raypack: a SIMD ray/sphere render kernel (scalar, AVX2, AVX-512 from one templated source).
cmake_minimum_required(VERSION 3.20)
project(raypack VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Tests, tools and benchmarks are built only when raypack is the top-level
# project; add_subdirectory(raypack) from another project builds the library alone.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(RAYPACK_TOP_LEVEL ON)
else()
  set(RAYPACK_TOP_LEVEL OFF)
endif()
option(RAYPACK_BUILD_TOOLS "Build the raypack command" ${RAYPACK_TOP_LEVEL})
option(RAYPACK_BUILD_TESTS "Build the GoogleTest suite" ${RAYPACK_TOP_LEVEL})
option(RAYPACK_BUILD_BENCH "Build the Google Benchmark suite" ${RAYPACK_TOP_LEVEL})
# The Python module (python/): on at top level when Debian's pybind11 is
# there. Python is found first, so pybind11 uses it, and it is Debian's
# /usr/bin/python3 unless Python_EXECUTABLE says otherwise: a version
# manager's python3 earlier on PATH does not see Debian's numpy.
set(_raypack_python_default OFF)
if(RAYPACK_TOP_LEVEL)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3 QUIET COMPONENTS Interpreter Development.Module)
  if(Python_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
    set(_raypack_python_default ${pybind11_FOUND})
  endif()
endif()
option(RAYPACK_BUILD_PYTHON "Build the raypack Python module (needs pybind11)" ${_raypack_python_default})

add_subdirectory(kernel)
if(RAYPACK_BUILD_TOOLS OR RAYPACK_BUILD_TESTS OR RAYPACK_BUILD_BENCH)
  add_subdirectory(tools)
endif()
if(RAYPACK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RAYPACK_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(RAYPACK_BUILD_PYTHON)
  add_subdirectory(python)
endif()
