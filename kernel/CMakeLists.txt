# The raypack library: every ISA path in one library, chosen at run time.

# xsimd 8.1's exported target links a library `xtl` that Debian does not ship;
# an empty interface target satisfies it (see shared FACTS).
if(NOT TARGET xtl)
  add_library(xtl INTERFACE IMPORTED)
endif()
find_package(xsimd 8 REQUIRED)
find_package(Threads REQUIRED)

# Shared by default: a C program, a pkg-config build or a language binding
# links it without knowing raypack is C++ (kernel/cmake/shared_library.cmake).
option(RAYPACK_SHARED "Build libraypack as a shared library (OFF: static)" ON)
if(RAYPACK_SHARED)
  set(RAYPACK_LIBRARY_TYPE SHARED)
else()
  set(RAYPACK_LIBRARY_TYPE STATIC)
endif()

add_library(raypack ${RAYPACK_LIBRARY_TYPE}
  src/c_api.cpp
  src/memory.cpp
  src/workers.cpp
  src/scene.cpp
  src/bvh/build.cpp
  src/bvh/huge.cpp
  src/shadow/grid.cpp
  src/render.cpp
  src/auto_accel.cpp
  src/shared_origin.cpp
  src/stream.cpp
  src/stream/chunks.cpp
  src/dispatch.cpp
  src/raypack.cpp
  src/isa/scalar.cpp
  src/isa/avx2.cpp
  src/isa/avx512.cpp
  src/profile.cpp)
add_library(raypack::raypack ALIAS raypack)
# The profile's cut kernels (render_through, `raypack profile`) are three more
# ISA units, each about as big as its kernel. A build that never profiles
# (the fuzz targets) may leave them out; render_through then says so.
option(RAYPACK_PROFILE_KERNELS "Build the profile's cut kernels (render_through)" ON)
if(RAYPACK_PROFILE_KERNELS)
  target_sources(raypack PRIVATE src/isa/profile_scalar.cpp src/isa/profile_avx2.cpp src/isa/profile_avx512.cpp)
else()
  target_compile_definitions(raypack PRIVATE RAYPACK_NO_PROFILE_KERNELS)
endif()
include(GNUInstallDirs)
target_include_directories(raypack
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# raypack.hpp needs C++17: the installed target says so. In a build tree it is
# not an interface requirement, so a C-only project can add_subdirectory(raypack)
# (CMake cannot check C++ features in a directory without C++ enabled).
target_compile_features(raypack PRIVATE cxx_std_17 INTERFACE $<INSTALL_INTERFACE:cxx_std_17>)
target_compile_options(raypack PRIVATE -Wall -Wextra)
# xsimd is a private, header-only dependency: public headers expose no xsimd type.
target_include_directories(raypack SYSTEM PRIVATE ${xsimd_INCLUDE_DIRS})
target_link_libraries(raypack PRIVATE Threads::Threads)
target_compile_definitions(raypack PRIVATE RAYPACK_VERSION="${PROJECT_VERSION}")

# Every unit: no FMA contraction, so all paths compute the same float
# operations in the same order and give bit-identical results (tested).
# Never fast-math (no -Ofast either): the kernels rely on NaN and infinity comparisons.
target_compile_options(raypack PRIVATE -ffp-contract=off -fno-fast-math)

# Each ISA unit gets its own flags and its own namespace (RAYPACK_ISA), so
# the linker can never merge an AVX copy of a helper into the scalar path.
# They are optimised even in Debug builds.
# RAYPACK_ISA_OPT: the sanitizer build lowers it to -O1, which compiles the
# heavily templated ISA units several times faster under ASan.
set(RAYPACK_ISA_OPT "-O3" CACHE STRING "Optimisation flag of the ISA units")
set(_isa_common ${RAYPACK_ISA_OPT} -fno-trapping-math)
# inline-unit-growth (g++), SIMD units: a unit instantiates every kernel for
# four methods, and past g++'s default growth limit for a unit (40%) it
# stops inlining the small lane helpers into the tile and traversal loops,
# which then pay a call and spill their registers at every helper. Inlining
# moves no rounding (-ffp-contract=off below), so results keep their bits.
# Not the scalar unit: there the same limit keeps the brute-force stream
# loop lean (lifted, it runs half as many instructions again).
set(_isa_simd_inline $<$<CXX_COMPILER_ID:GNU>:--param=inline-unit-growth=1000>)
# The profile's cut kernels (src/isa/profile_*.cpp) take their ISA's flags.
set_source_files_properties(src/isa/scalar.cpp src/isa/profile_scalar.cpp PROPERTIES
  COMPILE_OPTIONS "${_isa_common}" COMPILE_DEFINITIONS "RAYPACK_ISA=isa_scalar")
set_source_files_properties(src/isa/avx2.cpp src/isa/profile_avx2.cpp PROPERTIES
  COMPILE_OPTIONS "${_isa_common};${_isa_simd_inline};-mavx2;-mfma"
  COMPILE_DEFINITIONS "RAYPACK_ISA=isa_avx2")
set_source_files_properties(src/isa/avx512.cpp src/isa/profile_avx512.cpp PROPERTIES
  # -Wno-maybe-uninitialized: g++ 12 warns inside its own _mm512_undefined_ps
  # (avx512fintrin.h), not in raypack code.
  COMPILE_OPTIONS "${_isa_common};${_isa_simd_inline};-mavx2;-mfma;-mavx512f;-mavx512cd;-mavx512dq;-mavx512bw;-mavx512vl;$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>;-Wno-uninitialized"
  COMPILE_DEFINITIONS "RAYPACK_ISA=isa_avx512")

# Exported symbols and SONAME, then install rules and the CMake / pkg-config
# packages. add_subdirectory(raypack) from another project installs nothing
# unless RAYPACK_INSTALL is set.
include(cmake/shared_library.cmake)
if(DEFINED RAYPACK_TOP_LEVEL)
  set(_raypack_install_default ${RAYPACK_TOP_LEVEL})
else()
  set(_raypack_install_default ON)
endif()
option(RAYPACK_INSTALL "Generate raypack's install rules" ${_raypack_install_default})
if(RAYPACK_INSTALL)
  include(cmake/install.cmake)
endif()
