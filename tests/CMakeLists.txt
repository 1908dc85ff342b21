# The GoogleTest suite, run by ctest.
find_package(GTest REQUIRED)
include(GoogleTest)
