# The hardening suite: hostile numbers, degenerate scenes and determinism
# through the public API, judged against the independent __float128 reference
# (tests/reference_quad);
# plus the replay of the fuzz targets' corpus and findings (tests/fuzz/),
# compiled here with the suite's compiler and run by ctest.
add_executable(raypack_hardening_tests
  hardening_support.cpp
  test_hostile_rays.cpp
  test_hostile_scenes.cpp
  test_hostile_render.cpp
  test_degenerate_scenes.cpp
  test_determinism.cpp
  test_regressions.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../fuzz/scene_file_target.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../fuzz/c_api_target.cpp)
target_include_directories(raypack_hardening_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_CURRENT_SOURCE_DIR}/.. ${CMAKE_CURRENT_SOURCE_DIR}/../fuzz)
target_compile_definitions(raypack_hardening_tests PRIVATE
  RAYPACK_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../fuzz")
target_link_libraries(raypack_hardening_tests PRIVATE raypack::raypack raypack_tooling raypack_reference_quad
                      GTest::gtest GTest::gtest_main)
target_compile_options(raypack_hardening_tests PRIVATE -Wall -Wextra)
# Tests and reference see NaN and infinity as values: never fast-math here.
target_compile_options(raypack_hardening_tests PRIVATE -fno-fast-math)
gtest_discover_tests(raypack_hardening_tests
  PROPERTIES LABELS hardening
  DISCOVERY_TIMEOUT 60)
