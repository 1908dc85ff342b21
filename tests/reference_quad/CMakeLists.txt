# The __float128 ray/sphere reference (libquadmath): shares no code with the
# kernel; linked by tests/accuracy and by the `raypack accuracy` harness.
if(NOT TARGET raypack_reference_quad)
  add_library(raypack_reference_quad STATIC quad_sphere.cpp)
  target_include_directories(raypack_reference_quad PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(raypack_reference_quad PRIVATE quadmath)
  target_compile_options(raypack_reference_quad PRIVATE -Wall -Wextra -ffp-contract=off)
endif()
