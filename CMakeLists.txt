cmake_minimum_required(VERSION 3.25)
project(specaa VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(SPECAA_BUILD_TESTS "Build the GoogleTest suite" ON)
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

# glslang's static libraries need these found first (Debian 12 packaging).
find_package(Threads REQUIRED)
find_package(SPIRV-Tools-opt REQUIRED)
find_package(glslang CONFIG REQUIRED)
find_package(Vulkan REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)

# The reference model: header-only, usable without the harness.
add_library(specaa_model INTERFACE)
target_include_directories(specaa_model INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(specaa_model INTERFACE glm::glm)

add_subdirectory(harness)

if(SPECAA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
