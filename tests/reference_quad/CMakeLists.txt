# The __float128 ray/sphere reference (libquadmath): shares no code with the
# kernel; linked by tests/accuracy and by the `raypack accuracy` harness.
if(NOT TARGET raypack_reference_quad)
  add_library(raypack_reference_quad STATIC quad_sphere.cpp)
  target_include_directories(raypack_reference_quad PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(raypack_reference_quad PRIVATE quadmath)
  target_compile_options(raypack_reference_quad PRIVATE -Wall -Wextra -ffp-contract=off)
  # quadmath.h lives in GCC's own include directory, which clang (the
  # sanitizer build's compiler) does not search. It is added after every
  # other directory, so that clang's intrinsics headers still come first.
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    execute_process(COMMAND gcc -print-file-name=include
      OUTPUT_VARIABLE _gcc_include OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(NOT EXISTS "${_gcc_include}/quadmath.h")
      message(FATAL_ERROR "the __float128 reference needs GCC's quadmath.h (not in '${_gcc_include}')")
    endif()
    target_compile_options(raypack_reference_quad PRIVATE -idirafter "${_gcc_include}")
  endif()
endif()
