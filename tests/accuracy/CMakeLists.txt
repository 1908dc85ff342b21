# Accuracy tests: every method on every ISA against the __float128 reference
# (tests/reference_quad), through the harness behind `raypack accuracy`.
if(NOT TARGET raypack_accuracy)
  message(FATAL_ERROR "tests/accuracy needs the raypack_accuracy target from tools/")
endif()
find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(test_accuracy test_reference_quad.cpp test_accuracy_suite.cpp test_render_acne.cpp)
target_link_libraries(test_accuracy PRIVATE raypack_accuracy raypack_reference_quad GTest::gtest_main)
# The shared test helpers: isa_paths.hpp (ISA skip), render_image.hpp.
target_include_directories(test_accuracy PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(test_accuracy PRIVATE -Wall -Wextra -ffp-contract=off)
gtest_discover_tests(test_accuracy DISCOVERY_TIMEOUT 60)
