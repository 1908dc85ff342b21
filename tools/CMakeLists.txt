# Command-line programs and the scene/image code they share with tests and benchmarks.
find_package(nlohmann_json 3 REQUIRED)
find_package(PNG REQUIRED)

# Scenes (built-in generators, JSON files) and image files: used by the
# command, the tests and the benchmarks, so all three see the same scenes.
add_library(raypack_tooling STATIC
  scenes/builtin_scenes.cpp
  scenes/zoo_scenes.cpp
  scenes/scene_file.cpp
  image/image_file.cpp
  profile/stage_profile.cpp)
target_include_directories(raypack_tooling PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(raypack_tooling PUBLIC raypack::raypack PRIVATE nlohmann_json::nlohmann_json PNG::PNG)
target_compile_options(raypack_tooling PRIVATE -Wall -Wextra)

# The accuracy harness (suite, measurement, report) against the quad reference
# in tests/reference_quad; the tests in tests/accuracy link it too.
add_subdirectory(${PROJECT_SOURCE_DIR}/tests/reference_quad ${CMAKE_CURRENT_BINARY_DIR}/reference_quad)
add_library(raypack_accuracy STATIC accuracy/cases.cpp accuracy/measure.cpp accuracy/report.cpp)
target_include_directories(raypack_accuracy PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/accuracy)
target_link_libraries(raypack_accuracy PUBLIC raypack_tooling raypack_reference_quad
                      PRIVATE nlohmann_json::nlohmann_json)
# measure.cpp takes the kernel's rounding bound from kernel/src/float_bits.hpp
# (plain float code with internal linkage, safe in a baseline unit).
target_include_directories(raypack_accuracy PRIVATE ${PROJECT_SOURCE_DIR}/kernel/src)
# No FMA contraction: the harness replicates the kernel's float formulas bit for bit.
target_compile_options(raypack_accuracy PRIVATE -Wall -Wextra -ffp-contract=off)

if(RAYPACK_BUILD_TOOLS)
  add_executable(raypack_cli cli/main.cpp cli/render.cpp cli/info.cpp cli/profile.cpp accuracy/accuracy_command.cpp)
  set_target_properties(raypack_cli PROPERTIES OUTPUT_NAME raypack)
  target_link_libraries(raypack_cli PRIVATE raypack_tooling raypack_accuracy nlohmann_json::nlohmann_json)
  target_compile_options(raypack_cli PRIVATE -Wall -Wextra)
endif()
