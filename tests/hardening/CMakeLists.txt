# The hardening suite: hostile numbers, degenerate scenes and determinism
# through the public API, judged against an independent __float128 reference;
# plus the replay of the fuzz targets' corpus and findings (tests/fuzz/),
# compiled here with the suite's compiler and run by ctest.
add_executable(raypack_hardening_tests
  quad_reference.cpp
  hardening_support.cpp
  hostile_rays_test.cpp
  hostile_scenes_test.cpp
  hostile_render_test.cpp
  degenerate_scenes_test.cpp
  determinism_test.cpp
  regressions_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../fuzz/scene_file_target.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../fuzz/c_api_target.cpp)
target_include_directories(raypack_hardening_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_CURRENT_SOURCE_DIR}/../fuzz)
target_compile_definitions(raypack_hardening_tests PRIVATE
  RAYPACK_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../fuzz")
target_link_libraries(raypack_hardening_tests PRIVATE raypack::raypack raypack_tooling GTest::gtest GTest::gtest_main)
target_compile_options(raypack_hardening_tests PRIVATE -Wall -Wextra)
# Tests and reference see NaN and infinity as values: never fast-math here.
target_compile_options(raypack_hardening_tests PRIVATE -fno-fast-math)
gtest_discover_tests(raypack_hardening_tests
  PROPERTIES LABELS hardening
  DISCOVERY_TIMEOUT 60)
