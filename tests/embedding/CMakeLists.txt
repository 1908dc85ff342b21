# Embedding tests: the C API (arguments, streams, threads, equality with the
# C++ API), the header as strict C99, and the installed package used by
# programs outside the project (C, C++, pkg-config, add_subdirectory).

find_package(Threads REQUIRED)

add_executable(raypack_embedding_tests
  c_api_fixtures.cpp
  test_c_api_args.cpp
  test_c_api_stream.cpp
  test_c_api_equivalence.cpp
  test_c_api_threads.cpp
  test_c_api_options.cpp)
target_link_libraries(raypack_embedding_tests PRIVATE raypack::raypack GTest::gtest_main Threads::Threads)
target_compile_options(raypack_embedding_tests PRIVATE -Wall -Wextra)
gtest_discover_tests(raypack_embedding_tests TEST_PREFIX "embedding." DISCOVERY_TIMEOUT 60)

# raypack.h must compile as strict C99 with every warning an error; the
# program doubles as the smallest C user of the library.
add_executable(raypack_embedding_c99 install/consumer.c)
set_target_properties(raypack_embedding_c99 PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(raypack_embedding_c99 PRIVATE -Wall -Wextra -pedantic -Werror)
target_link_libraries(raypack_embedding_c99 PRIVATE raypack::raypack m)
add_test(NAME embedding.c99_consumer COMMAND raypack_embedding_c99)

# Programs outside the project (run_install_test.sh): against the installed
# package (needs the install rules, on when raypack is the top-level project),
# and through add_subdirectory. They get this build's compilers and flags.
set(_consumer_env "CC=${CMAKE_C_COMPILER}" "CXX=${CMAKE_CXX_COMPILER}" "CMAKE_GENERATOR=${CMAKE_GENERATOR}"
    "CFLAGS=${CMAKE_C_FLAGS}" "CXXFLAGS=${CMAKE_CXX_FLAGS}" "LDFLAGS=${CMAKE_EXE_LINKER_FLAGS}"
    "RAYPACK_LIBDIR=${CMAKE_INSTALL_LIBDIR}" "RAYPACK_ISA_OPT=-O1")
set(_consumer_script ${CMAKE_CURRENT_SOURCE_DIR}/install/run_install_test.sh)
if(RAYPACK_INSTALL)
  add_test(NAME embedding.install_and_consume
    COMMAND ${_consumer_script} install ${raypack_SOURCE_DIR} ${raypack_BINARY_DIR})
  set_tests_properties(embedding.install_and_consume PROPERTIES TIMEOUT 300 ENVIRONMENT "${_consumer_env}")
endif()
add_test(NAME embedding.add_subdirectory
  COMMAND ${_consumer_script} subdir ${raypack_SOURCE_DIR} ${raypack_BINARY_DIR})
# It compiles the library again. The test checks how a consumer's build wires
# raypack in, not its speed, so the ISA units are compiled at -O1 (the slowest
# step of the whole suite at -O3).
set_tests_properties(embedding.add_subdirectory PROPERTIES TIMEOUT 900 ENVIRONMENT "${_consumer_env}")

# Stream throughput next to the renderer (not a test: run by hand, JSON out).
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(raypack_embedding_bench bench/stream_bench.cpp c_api_fixtures.cpp)
  target_link_libraries(raypack_embedding_bench PRIVATE raypack::raypack benchmark::benchmark)
  target_compile_options(raypack_embedding_bench PRIVATE -Wall -Wextra)
endif()
