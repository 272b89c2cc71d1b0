# A project that uses specaa as a consumer would, three ways (SPECAA_CONSUMER_MODE):
#   package       find_package(specaa CONFIG) against `cmake --install` output (CMAKE_PREFIX_PATH)
#   subdirectory  add_subdirectory(${SPECAA_SOURCE_DIR})
#   fetchcontent  FetchContent from ${SPECAA_SOURCE_DIR}
# Each must give specaa::model and the two shader include folders; main.cpp checks both.
cmake_minimum_required(VERSION 3.25)
project(specaa_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)

set(SPECAA_CONSUMER_MODE package CACHE STRING "package, subdirectory or fetchcontent")
if(SPECAA_CONSUMER_MODE STREQUAL "package")
  set(SPECAA_WANT_VERSION 0.1 CACHE STRING "the version asked of find_package")
  find_package(specaa ${SPECAA_WANT_VERSION} CONFIG REQUIRED)
elseif(SPECAA_CONSUMER_MODE STREQUAL "subdirectory")
  add_subdirectory(${SPECAA_SOURCE_DIR} specaa)
elseif(SPECAA_CONSUMER_MODE STREQUAL "fetchcontent")
  include(FetchContent)
  FetchContent_Declare(specaa SOURCE_DIR ${SPECAA_SOURCE_DIR})
  FetchContent_MakeAvailable(specaa)
else()
  message(FATAL_ERROR "unknown SPECAA_CONSUMER_MODE ${SPECAA_CONSUMER_MODE}")
endif()

foreach(dir_and_file "${SPECAA_GLSL_INCLUDE_DIR}/specaa.glsl" "${SPECAA_HLSL_INCLUDE_DIR}/specaa.hlsl")
  if(NOT EXISTS "${dir_and_file}")
    message(FATAL_ERROR "specaa consumer (${SPECAA_CONSUMER_MODE}): ${dir_and_file} not found")
  endif()
endforeach()

add_executable(specaa_consumer main.cpp)
target_link_libraries(specaa_consumer PRIVATE specaa::model)
target_compile_definitions(specaa_consumer PRIVATE SPECAA_GLSL_DIR="${SPECAA_GLSL_INCLUDE_DIR}")
