# A C++ project that finds the installed raypack package.
cmake_minimum_required(VERSION 3.20)
project(raypack_cxx_consumer LANGUAGES CXX)
find_package(raypack 0.1 REQUIRED)
add_executable(app ../consumer.cpp)
target_compile_options(app PRIVATE -Wall -Wextra -Werror)
target_link_libraries(app raypack::raypack)
