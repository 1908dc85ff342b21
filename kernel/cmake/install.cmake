# Install and package rules of the raypack library: headers, the library, a
# CMake package (raypackConfig.cmake, raypack::raypack) and raypack.pc.
# Included from kernel/CMakeLists.txt after the raypack target is defined.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(_raypack_cmake_dir "${CMAKE_INSTALL_LIBDIR}/cmake/raypack")
set(_raypack_pc_dir "${CMAKE_INSTALL_LIBDIR}/pkgconfig")

install(TARGETS raypack EXPORT raypackTargets
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
# Every public header (the C API, the C++ API and any added later).
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/raypack
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h" PATTERN "*.hpp")
install(EXPORT raypackTargets NAMESPACE raypack:: DESTINATION ${_raypack_cmake_dir})

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/raypackConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/raypackConfig.cmake
  INSTALL_DESTINATION ${_raypack_cmake_dir})
# 0.x: a new minor version may change the API, so only 0.1.* satisfies 0.1.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/raypackConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/raypackConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/raypackConfigVersion.cmake
  DESTINATION ${_raypack_cmake_dir})

# pkg-config: paths relative to the .pc file's own directory (${pcfiledir}).
if(IS_ABSOLUTE "${_raypack_pc_dir}")
  file(RELATIVE_PATH RAYPACK_PC_PREFIX_FROM_PCDIR "${_raypack_pc_dir}" "${CMAKE_INSTALL_PREFIX}")
else()
  file(RELATIVE_PATH RAYPACK_PC_PREFIX_FROM_PCDIR "/prefix/${_raypack_pc_dir}" "/prefix")
endif()
string(REGEX REPLACE "/$" "" RAYPACK_PC_PREFIX_FROM_PCDIR "${RAYPACK_PC_PREFIX_FROM_PCDIR}")
foreach(_kind LIBDIR INCLUDEDIR)
  if(IS_ABSOLUTE "${CMAKE_INSTALL_${_kind}}")
    set(RAYPACK_PC_${_kind} "${CMAKE_INSTALL_${_kind}}")
  else()
    set(RAYPACK_PC_${_kind} "\${prefix}/${CMAKE_INSTALL_${_kind}}")
  endif()
endforeach()
# A static raypack needs the C++ runtime and threads on a C linker's command
# line. A shared one outside the system directories gets a run path, so a
# program built with `pkg-config --libs raypack` runs without LD_LIBRARY_PATH.
set(RAYPACK_PC_EXTRA_LIBS "")
if(RAYPACK_LIBRARY_TYPE STREQUAL "STATIC")
  set(RAYPACK_PC_EXTRA_LIBS " -lstdc++ -lm -pthread")
elseif(RAYPACK_PC_RPATH)
  set(RAYPACK_PC_EXTRA_LIBS " -Wl,-rpath,\${libdir}")
endif()
configure_file(${CMAKE_CURRENT_LIST_DIR}/raypack.pc.in ${CMAKE_CURRENT_BINARY_DIR}/raypack.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/raypack.pc DESTINATION ${_raypack_pc_dir})
