# The raypack Python module, built into ${build}/python/raypack/ so that
# PYTHONPATH=${build}/python imports it without installing (the tests do);
# setup.py builds the same target for pip install.
#
# Python and pybind11 are found at the top level (CMakeLists.txt), Python first.
if(NOT Python_FOUND)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
endif()
find_package(pybind11 2.6 CONFIG REQUIRED)
find_package(Threads REQUIRED)

# NO_EXTRAS: no LTO or stripping; the kernel is a separate library anyway.
pybind11_add_module(raypack_python MODULE NO_EXTRAS
  src/module.cpp
  src/arrays.cpp
  src/errors.cpp
  src/streams.cpp)
target_link_libraries(raypack_python PRIVATE raypack::raypack Threads::Threads)
# stream_chunks.hpp runs its chunks through the library's chunk driver
# (kernel/src/stream/chunks.hpp: internal, exported from the shared library,
# linked into a static one).
target_include_directories(raypack_python PRIVATE ${raypack_SOURCE_DIR}/kernel/src)
target_compile_options(raypack_python PRIVATE -Wall -Wextra)
set_target_properties(raypack_python PROPERTIES
  OUTPUT_NAME _raypack
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/raypack)
get_target_property(_raypack_type raypack TYPE)
if(_raypack_type STREQUAL "STATIC_LIBRARY")
  # A self-contained module (pip install): the library's symbols stay inside it.
  target_link_options(raypack_python PRIVATE -Wl,--exclude-libs,ALL)
endif()

# The package's Python files next to the module.
file(GLOB _raypack_py CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/raypack/*.py)
foreach(_file IN LISTS _raypack_py)
  get_filename_component(_name ${_file} NAME)
  configure_file(${_file} ${CMAKE_CURRENT_BINARY_DIR}/raypack/${_name} COPYONLY)
endforeach()

# pytest, after the module is built; RUN_SERIAL because one test times two
# Python threads against one another and needs the cores to itself.
if(RAYPACK_BUILD_TESTS)
  add_test(NAME python.pytest
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python)
  set(_env "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}" "PYTHONDONTWRITEBYTECODE=1")
  if(TARGET raypack_cli)
    # The tests compare the module's default scene with the command's.
    list(APPEND _env "RAYPACK_CLI=$<TARGET_FILE:raypack_cli>")
  endif()
  set_tests_properties(python.pytest PROPERTIES ENVIRONMENT "${_env}"
    RUN_SERIAL ON TIMEOUT 600 LABELS python)
endif()

# The C++ side of the binding's overhead benchmark (bench/python/overhead.py).
if(RAYPACK_BUILD_BENCH)
  add_executable(raypack_stream_baseline ${PROJECT_SOURCE_DIR}/bench/python/stream_baseline.cpp)
  target_link_libraries(raypack_stream_baseline PRIVATE raypack::raypack Threads::Threads)
  target_compile_options(raypack_stream_baseline PRIVATE -Wall -Wextra)
endif()
