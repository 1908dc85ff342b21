# Command-line programs and the scene/image code they share with tests and benchmarks.
find_package(nlohmann_json 3 REQUIRED)
find_package(PNG REQUIRED)

# Scenes (built-in generators, JSON files) and image files: used by the
# command, the tests and the benchmarks, so all three see the same scenes.
add_library(raypack_tooling STATIC
  scenes/builtin_scenes.cpp
  scenes/scene_file.cpp
  image/image_file.cpp)
target_include_directories(raypack_tooling PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(raypack_tooling PUBLIC raypack::raypack PRIVATE nlohmann_json::nlohmann_json PNG::PNG)
target_compile_options(raypack_tooling PRIVATE -Wall -Wextra)

if(RAYPACK_BUILD_TOOLS)
  add_executable(raypack_cli cli/main.cpp cli/render.cpp cli/info.cpp)
  set_target_properties(raypack_cli PROPERTIES OUTPUT_NAME raypack)
  target_link_libraries(raypack_cli PRIVATE raypack_tooling)
  target_compile_options(raypack_cli PRIVATE -Wall -Wextra)
endif()
