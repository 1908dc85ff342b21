# BVH tests: hits through the BVH identical to brute force (same sphere, same
# t, same normal, bit for bit) on every method and ISA, degenerate scenes, and
# the build (the same tree for any thread count, memory per sphere), and the
# shadow grids (answers identical to brute force).
add_executable(raypack_bvh_tests
  bvh_rays.cpp
  test_bvh_agreement.cpp
  test_bvh_build.cpp
  test_bvh_degenerate.cpp
  test_huge_spheres.cpp
  test_lane_helpers.cpp
  test_origin_offset.cpp
  test_shadow_grid.cpp
  test_stream_groups.cpp
  test_stream_threads.cpp)
target_link_libraries(raypack_bvh_tests PRIVATE raypack_test_support GTest::gtest_main)
target_compile_options(raypack_bvh_tests PRIVATE -Wall -Wextra)
# test_bvh_build.cpp reads the built tree through Scene::data() (kernel/src/scene.hpp);
# test_lane_helpers.cpp checks the scalar helpers of kernel/src/lanes.hpp;
# test_shadow_grid.cpp runs the scalar shadow-grid kernel (kernel/src/shadow/);
# test_origin_offset.cpp checks the tile casters' bound of the occlusion origins.
target_include_directories(raypack_bvh_tests PRIVATE ${PROJECT_SOURCE_DIR}/kernel/src)
gtest_discover_tests(raypack_bvh_tests NO_PRETTY_VALUES DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
