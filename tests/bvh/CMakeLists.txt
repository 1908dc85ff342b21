# BVH tests: hits through the BVH identical to brute force (same sphere, same
# t, same normal, bit for bit) on every method and ISA, degenerate scenes.
add_executable(raypack_bvh_tests
  bvh_rays.cpp
  test_bvh_agreement.cpp
  test_bvh_degenerate.cpp)
target_link_libraries(raypack_bvh_tests PRIVATE raypack_test_support GTest::gtest_main)
target_compile_options(raypack_bvh_tests PRIVATE -Wall -Wextra)
gtest_discover_tests(raypack_bvh_tests NO_PRETTY_VALUES DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
