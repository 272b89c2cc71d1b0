# `cmake --install`: the shader headers, the C++ model, a CMake config package and a pkg-config
# file. Layout under the prefix:
#   include/specaa/*.hpp          the double-precision model (target specaa::model)
#   share/specaa/glsl, .../hlsl   the shader headers (SPECAA_GLSL_INCLUDE_DIR, SPECAA_HLSL_INCLUDE_DIR)
#   share/specaa/include/specaa/shader   the body both include, at the same place relative to them
#                                 as in the source tree
#   lib/cmake/specaa/             specaaConfig.cmake, specaaConfigVersion.cmake, specaaTargets.cmake
#   share/pkgconfig/specaa.pc     Cflags for the model; variables glsldir and hlsldir
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(SPECAA_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/specaa)
set(SPECAA_INSTALL_SHADERDIR ${CMAKE_INSTALL_DATADIR}/specaa)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/specaa DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} PATTERN shader EXCLUDE)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/glsl ${PROJECT_SOURCE_DIR}/hlsl DESTINATION ${SPECAA_INSTALL_SHADERDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/specaa/shader DESTINATION ${SPECAA_INSTALL_SHADERDIR}/include/specaa)
install(TARGETS specaa_model EXPORT specaaTargets)
install(EXPORT specaaTargets NAMESPACE specaa:: DESTINATION ${SPECAA_INSTALL_CMAKEDIR})

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/specaaConfig.cmake.in
  ${PROJECT_BINARY_DIR}/specaaConfig.cmake
  INSTALL_DESTINATION ${SPECAA_INSTALL_CMAKEDIR}
  PATH_VARS SPECAA_INSTALL_SHADERDIR)
# 0.x: a minor version may break the API, so only the same minor version is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/specaaConfigVersion.cmake COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/specaaConfig.cmake ${PROJECT_BINARY_DIR}/specaaConfigVersion.cmake
  DESTINATION ${SPECAA_INSTALL_CMAKEDIR})

configure_file(${CMAKE_CURRENT_LIST_DIR}/specaa.pc.in ${PROJECT_BINARY_DIR}/specaa.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/specaa.pc DESTINATION ${CMAKE_INSTALL_DATADIR}/pkgconfig)
