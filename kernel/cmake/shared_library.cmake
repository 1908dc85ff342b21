# What libraypack.so exports and how it is versioned. The C API is marked
# RP_API (visibility "default"); the C++ API in raypack.hpp has no markers,
# so the units defining it keep default visibility, while the ISA units (pure
# internals, compiled with AVX flags) and the C layer are built hidden, and
# a version script drops what remains outside the two APIs.
set_target_properties(raypack PROPERTIES VISIBILITY_INLINES_HIDDEN ON)
set_property(SOURCE src/isa/scalar.cpp src/isa/avx2.cpp src/isa/avx512.cpp src/isa/profile_scalar.cpp
  src/isa/profile_avx2.cpp src/isa/profile_avx512.cpp src/c_api.cpp
  APPEND PROPERTY COMPILE_OPTIONS -fvisibility=hidden)

# The linker keeps only the C API and namespace raypack in the dynamic symbol
# table (not the standard-library template copies the units instantiate).
if(RAYPACK_LIBRARY_TYPE STREQUAL "SHARED" AND CMAKE_SYSTEM_NAME STREQUAL "Linux")
  target_link_options(raypack PRIVATE "-Wl,--version-script=${CMAKE_CURRENT_LIST_DIR}/exports.map")
  set_property(TARGET raypack APPEND PROPERTY LINK_DEPENDS "${CMAKE_CURRENT_LIST_DIR}/exports.map")
endif()

# Before 1.0 a minor version may break the ABI: SONAME libraypack.so.0.1.
set_target_properties(raypack PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})

# pkg-config run path (see install.cmake): on unless installing into /usr.
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(_raypack_pc_rpath_default OFF)
else()
  set(_raypack_pc_rpath_default ON)
endif()
option(RAYPACK_PC_RPATH "raypack.pc adds -Wl,-rpath to the shared library's directory" ${_raypack_pc_rpath_default})
