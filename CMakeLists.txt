cmake_minimum_required(VERSION 3.25)
project(specaa VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# As a subproject (add_subdirectory, FetchContent) only the headers and the model are wanted: the
# harness needs glslang and Vulkan, which a consumer may not have.
option(SPECAA_BUILD_HARNESS "Build the specaa harness (needs glslang, Vulkan)" ${PROJECT_IS_TOP_LEVEL})
option(SPECAA_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
# AddressSanitizer + UndefinedBehaviorSanitizer (float-cast-overflow included), every finding fatal.
# vptr is off: Debian's glslang libraries are built without RTTI.
option(SPECAA_SANITIZE "Build with ASan and UBSan" OFF)
if(SPECAA_SANITIZE)
  set(SPECAA_SANITIZER_FLAGS -fsanitize=address,undefined,float-cast-overflow -fno-sanitize=vptr
      -fno-sanitize-recover=all -fno-omit-frame-pointer)
  # GCC 12 warns falsely (-Wmaybe-uninitialized) inside std::function once instrumented.
  add_compile_options(${SPECAA_SANITIZER_FLAGS} -Wno-maybe-uninitialized)
  add_link_options(${SPECAA_SANITIZER_FLAGS})
endif()

# GCC 12.2's SLP vectorizer was seen to read a float, stored from a double expression, back as the
# unrounded double (a stand-alone loop of model and interval evaluations at -O2 and -O3; right at
# -O1, with -fno-tree-slp-vectorize and under the sanitizers). The gate's model needs every
# conversion exact, so GCC before 13 builds without it; the harness's CPU work barely notices.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-fno-tree-slp-vectorize)
endif()

find_package(glm CONFIG REQUIRED)
include(GNUInstallDirs) # before the model's INSTALL_INTERFACE names CMAKE_INSTALL_INCLUDEDIR

# The reference model: header-only, usable without the harness.
add_library(specaa_model INTERFACE)
add_library(specaa::model ALIAS specaa_model)
target_include_directories(specaa_model INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(specaa_model INTERFACE glm::glm)
set_target_properties(specaa_model PROPERTIES EXPORT_NAME model)
# The shader headers' folders, for a consumer's shader build (the same names the installed
# package sets); PARENT_SCOPE reaches an add_subdirectory / FetchContent caller.
set(SPECAA_GLSL_INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/glsl)
set(SPECAA_HLSL_INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/hlsl)
if(NOT PROJECT_IS_TOP_LEVEL)
  set(SPECAA_GLSL_INCLUDE_DIR ${SPECAA_GLSL_INCLUDE_DIR} PARENT_SCOPE)
  set(SPECAA_HLSL_INCLUDE_DIR ${SPECAA_HLSL_INCLUDE_DIR} PARENT_SCOPE)
endif()

include(cmake/install.cmake)

if(SPECAA_BUILD_HARNESS)
# glslang's static libraries need these found first (Debian 12 packaging).
find_package(Threads REQUIRED)
find_package(SPIRV-Tools-opt REQUIRED)
find_package(glslang CONFIG REQUIRED)
find_package(Vulkan REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
# Python runs at build time: the single files below and the harness's embedded pass shaders.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_subdirectory(harness)

# The single-file copies (single/ in the source tree, committed for users who paste; single/web/ the
# fp32-only ones with comments cut to the contracts): the build
# writes them to build/single from the headers; a test requires the committed ones to be equal,
# and `cmake --build build --target specaa_update_single_files` refreshes them (and
# wgsl/specaa_f16.wgsl, made the same way).
set(SPECAA_SINGLE_FILES)
foreach(file glsl/specaa.glsl glsl/specaa_fragment.glsl glsl/specaa_compute.glsl hlsl/specaa.hlsl hlsl/specaa_fragment.hlsl
             hlsl/specaa_compute.hlsl)
  list(APPEND SPECAA_SINGLE_FILES ${PROJECT_BINARY_DIR}/single/${file} ${PROJECT_BINARY_DIR}/single/web/${file})
endforeach()
set(SPECAA_HEADER_SINGLE_FILES ${SPECAA_SINGLE_FILES})
# WGSL is single-file already (it has no include); its naga_oil forms for Bevy are generated here.
set(SPECAA_WGSL_IMPORT_MODULES)
foreach(file specaa.wgsl specaa_fragment.wgsl)
  list(APPEND SPECAA_WGSL_IMPORT_MODULES ${PROJECT_BINARY_DIR}/single/wgsl/naga_oil/${file})
endforeach()
add_custom_command(OUTPUT ${SPECAA_WGSL_IMPORT_MODULES}
  COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/cmake/wgsl_import_modules.py ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/single
  DEPENDS ${PROJECT_SOURCE_DIR}/cmake/wgsl_import_modules.py ${PROJECT_SOURCE_DIR}/wgsl/specaa.wgsl
          ${PROJECT_SOURCE_DIR}/wgsl/specaa_fragment.wgsl
  COMMENT "naga_oil forms of the WGSL files")
list(APPEND SPECAA_SINGLE_FILES ${SPECAA_WGSL_IMPORT_MODULES})
# wgsl/specaa_f16.wgsl is made from wgsl/specaa.wgsl (types and names renamed, two explicit
# overrides); the build writes it to build/wgsl, a test requires the committed one to be equal.
add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/wgsl/specaa_f16.wgsl
  COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/cmake/wgsl_f16.py ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/wgsl
  DEPENDS ${PROJECT_SOURCE_DIR}/cmake/wgsl_f16.py ${PROJECT_SOURCE_DIR}/wgsl/specaa.wgsl
  COMMENT "the f16 forms of the WGSL file")
list(APPEND SPECAA_SINGLE_FILES ${PROJECT_BINARY_DIR}/wgsl/specaa_f16.wgsl)
file(GLOB SPECAA_SHADER_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/glsl/* ${PROJECT_SOURCE_DIR}/hlsl/*
  ${PROJECT_SOURCE_DIR}/include/specaa/shader/*)
add_custom_command(OUTPUT ${SPECAA_HEADER_SINGLE_FILES}
  COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/cmake/single_file.py ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/single
  DEPENDS ${PROJECT_SOURCE_DIR}/cmake/single_file.py ${SPECAA_SHADER_HEADERS}
  COMMENT "single-file copies of the shader headers")
add_custom_target(specaa_single_files ALL DEPENDS ${SPECAA_SINGLE_FILES})
add_custom_target(specaa_update_single_files
  COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/cmake/single_file.py ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/single
  COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/cmake/wgsl_import_modules.py ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/single
  COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/cmake/wgsl_f16.py ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/wgsl)
endif()

if(SPECAA_BUILD_HARNESS AND SPECAA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
