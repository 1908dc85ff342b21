# The README's code examples, compiled and run so they cannot rot: every
# fenced ```cpp and ```c block of README.md becomes a program of its own
# (readme_example_<n>), built with every warning an error against the
# library target, and a ctest test that runs it and wants exit status 0.
# CMake runs again when README.md changes, so the programs follow the text.
set(_readme ${PROJECT_SOURCE_DIR}/README.md)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_readme})
include(${CMAKE_CURRENT_SOURCE_DIR}/readme_examples.cmake)
raypack_readme_examples(${_readme} ${CMAKE_CURRENT_BINARY_DIR}/examples _examples)
if(NOT _examples)
  message(FATAL_ERROR "README.md has no ```cpp or ```c example; tests/readme expects at least one")
endif()
foreach(_source IN LISTS _examples)
  get_filename_component(_name ${_source} NAME_WE)
  add_executable(${_name} ${_source})
  target_link_libraries(${_name} PRIVATE raypack::raypack)
  if(_source MATCHES "\\.c$")
    set_target_properties(${_name} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
    target_compile_options(${_name} PRIVATE -Wall -Wextra -Werror)
    target_link_libraries(${_name} PRIVATE m)
  else()
    target_compile_options(${_name} PRIVATE -Wall -Wextra -Werror)
  endif()
  add_test(NAME readme.${_name} COMMAND ${_name})
  set_tests_properties(readme.${_name} PROPERTIES LABELS readme TIMEOUT 60)
endforeach()
