add_library(specaa_harness STATIC
  compiler.cpp
  vulkan_context.cpp
  functions.cpp
  inputs.cpp
  wrapper.cpp
  gate.cpp
  conform.cpp
  fragment_check.cpp
  float_controls.cpp
  eval.cpp
  eval_input.cpp
  progress.cpp
  report.cpp
  study.cpp
  cost.cpp
  spirv_cost.cpp
  slang_compiler.cpp)
target_include_directories(specaa_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(specaa_harness PUBLIC
  SPECAA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(specaa_harness PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(specaa_harness PUBLIC
  specaa_model
  glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits
  SPIRV-Tools-opt Vulkan::Vulkan nlohmann_json::nlohmann_json Threads::Threads)

# Slang, the second HLSL compiler: the slangpy wheel's library and header, which ./bootstrap.sh
# installs into build/slang-venv. Without it the harness builds, `--compiler slang` says how to get
# it, and the Slang tests fail (a missing compiler is never a silent skip).
# One venv serves every build tree (the sanitizer build included).
set(SPECAA_SLANG_VENV ${PROJECT_SOURCE_DIR}/build/slang-venv CACHE PATH "venv holding the slangpy wheel")
file(GLOB SPECAA_SLANG_LIBRARY ${SPECAA_SLANG_VENV}/lib/python3*/site-packages/slangpy/libslang-compiler.so.*)
if(SPECAA_SLANG_LIBRARY)
  list(GET SPECAA_SLANG_LIBRARY 0 SPECAA_SLANG_LIBRARY)
  get_filename_component(SPECAA_SLANG_DIR ${SPECAA_SLANG_LIBRARY} DIRECTORY)
  message(STATUS "Slang: ${SPECAA_SLANG_LIBRARY}")
  target_compile_definitions(specaa_harness PUBLIC SPECAA_HAVE_SLANG=1)
  target_include_directories(specaa_harness SYSTEM PRIVATE ${SPECAA_SLANG_DIR}/include)
  target_link_libraries(specaa_harness PUBLIC ${SPECAA_SLANG_LIBRARY})
  set_property(TARGET specaa_harness APPEND PROPERTY INTERFACE_LINK_OPTIONS "-Wl,-rpath,${SPECAA_SLANG_DIR}")
else()
  message(STATUS "Slang: not found under ${SPECAA_SLANG_VENV} (run ./bootstrap.sh); the Slang tests will fail")
endif()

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
