# A C-only project that finds the installed raypack package.
cmake_minimum_required(VERSION 3.20)
project(raypack_c_consumer LANGUAGES C)
find_package(raypack 0.1 REQUIRED)
add_executable(app ../consumer.c)
set_target_properties(app PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(app PRIVATE -Wall -Wextra -pedantic -Werror)
target_link_libraries(app raypack::raypack m)
