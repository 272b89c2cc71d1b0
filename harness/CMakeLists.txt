add_library(specaa_harness STATIC
  compiler.cpp
  vulkan_context.cpp
  functions.cpp
  inputs.cpp
  wrapper.cpp
  conform.cpp
  fragment_check.cpp
  float_controls.cpp
  eval.cpp
  eval_input.cpp
  progress.cpp
  report.cpp
  study.cpp)
target_include_directories(specaa_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(specaa_harness PUBLIC
  SPECAA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(specaa_harness PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(specaa_harness PUBLIC
  specaa_model
  glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits
  Vulkan::Vulkan nlohmann_json::nlohmann_json Threads::Threads)

add_subdirectory(trade)
if(SPECAA_TRADE_OPENIMAGEIO)
  add_subdirectory(view)
endif()

add_executable(specaa main.cpp)
target_compile_options(specaa PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(specaa PRIVATE specaa_harness specaa_trade CLI11::CLI11)
if(SPECAA_TRADE_OPENIMAGEIO)
  target_link_libraries(specaa PRIVATE specaa_view)
  target_compile_definitions(specaa PRIVATE SPECAA_VIEW=1)
endif()
# build/specaa, where the README says it is.
set_target_properties(specaa PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
