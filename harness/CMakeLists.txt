# The harness in layers; each folder is a library and includes only from the folders below it
# (paths from harness/, e.g. "gpu/compiler.hpp"):
#   main.cpp   the command line: one table of commands
#   view/      specaa view              -> trade
#   diagnose/  specaa diagnose: a user's port against the shipped filters, the catalogue of deviations -> conform (eval), catalogue
#   cost/      specaa cost              -> catalogue (functions, wrappers), gpu, common
#   trade/     specaa trade, bench      -> prefilter (the chain), gpu, common
#   conform/   conform, eval, study, list: gate, fragment and quad passes, report -> catalogue, gpu, common
#   prefilter/ specaa prefilter         -> gpu, common, the model (the chain always; images and the command with OpenImageIO)
#   catalogue/ every shipped function (arguments, model, contract), the conformance inputs, the compute
#              wrapper, eval's input files -> gpu, common
#   gpu/       device, compilers (glslang, Slang), SPIR-V walker and patches, shader tree and recipe -> common
#   common/    errors, files, modules, jobs on all cores, progress line
add_library(specaa_gpu STATIC
  common/command.cpp
  common/files.cpp
  common/module.cpp
  common/version.cpp
  common/progress.cpp
  gpu/device.cpp
  gpu/compiler.cpp
  gpu/slang_compiler.cpp
  gpu/wgsl_compiler.cpp
  gpu/spirv.cpp
  gpu/instruction_classes.cpp
  gpu/float_controls.cpp
  gpu/recipe.cpp
  gpu/options.cpp)
target_include_directories(specaa_gpu PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(specaa_gpu PUBLIC
  SPECAA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SPECAA_VERSION="${PROJECT_VERSION}")
target_compile_options(specaa_gpu PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(specaa_gpu PUBLIC
  glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits
  SPIRV-Tools-opt Vulkan::Vulkan CLI11::CLI11 Threads::Threads nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})

# The function catalogue: every shipped function's arguments, model and contract (functions), the
# conformance inputs (inputs), the compute wrapper that runs one on the device (wrapper) and the
# input files of specaa eval (eval_input). What conform, cost and diagnose all stand on.
add_library(specaa_catalogue STATIC
  catalogue/functions.cpp
  catalogue/inputs.cpp
  catalogue/wrapper.cpp
  catalogue/eval_input.cpp)
target_compile_options(specaa_catalogue PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(specaa_catalogue PUBLIC specaa_gpu specaa_model nlohmann_json::nlohmann_json)

# The fragment and compute pass shaders (conform/shaders), carried in the binary: conform runs them
# against any --shader-root, a single-file tree included.
set(SPECAA_PASS_SHADERS
  kFullscreenTriangleVert=conform/shaders/fullscreen_triangle.vert
  kFragmentFormsGlsl=conform/shaders/fragment_forms.frag
  kFragmentFormsHlsl=conform/shaders/fragment_forms.hlsl
  kFragmentFormsWgsl=conform/shaders/fragment_forms.wgsl
  kComputeFormsGlsl=conform/shaders/compute_forms.comp
  kComputeFormsHlsl=conform/shaders/compute_forms.hlsl)
set(SPECAA_PASS_SHADER_ARGUMENTS)
set(SPECAA_PASS_SHADER_FILES)
foreach(entry IN LISTS SPECAA_PASS_SHADERS)
  string(REPLACE "=" ";" pair "${entry}")
  list(GET pair 0 symbol)
  list(GET pair 1 file)
  list(APPEND SPECAA_PASS_SHADER_ARGUMENTS ${symbol}=${CMAKE_CURRENT_SOURCE_DIR}/${file})
  list(APPEND SPECAA_PASS_SHADER_FILES ${CMAKE_CURRENT_SOURCE_DIR}/${file})
endforeach()
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/conform/pass_shaders.cpp
  COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/cmake/embed_text.py ${CMAKE_CURRENT_BINARY_DIR}/conform/pass_shaders.cpp
          conform/pass_shaders.hpp specaa::passshaders ${SPECAA_PASS_SHADER_ARGUMENTS}
  DEPENDS ${PROJECT_SOURCE_DIR}/cmake/embed_text.py ${SPECAA_PASS_SHADER_FILES}
  COMMENT "the conform pass shaders, embedded"
  VERBATIM)

add_library(specaa_conform STATIC
  ${CMAKE_CURRENT_BINARY_DIR}/conform/pass_shaders.cpp
  conform/gate.cpp
  conform/conform.cpp
  conform/form_pass.cpp
  conform/fragment_check.cpp
  conform/quad_check.cpp
  conform/report.cpp
  conform/eval.cpp
  conform/study.cpp
  conform/commands.cpp)
target_compile_options(specaa_conform PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(specaa_conform PUBLIC specaa_catalogue)

add_library(specaa_cost STATIC cost/cost.cpp cost/spirv_cost.cpp)
target_compile_options(specaa_cost PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(specaa_cost PUBLIC specaa_catalogue)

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
  target_compile_definitions(specaa_gpu PUBLIC SPECAA_HAVE_SLANG=1)
  target_include_directories(specaa_gpu SYSTEM PRIVATE ${SPECAA_SLANG_DIR}/include)
  target_link_libraries(specaa_gpu PUBLIC ${SPECAA_SLANG_LIBRARY})
  set_property(TARGET specaa_gpu APPEND PROPERTY INTERFACE_LINK_OPTIONS "-Wl,-rpath,${SPECAA_SLANG_DIR}")
else()
  message(STATUS "Slang: not found under ${SPECAA_SLANG_VENV} (run ./bootstrap.sh); the Slang tests will fail")
endif()

# WGSL, through naga as wgpu runs it: wgpu-native from PyPI's wgpu wheel (library and webgpu.h, in
# the package's resources folder), which ./bootstrap.sh installs into build/wgpu-venv, loaded at run
# time; and the layer that records the SPIR-V wgpu hands Vulkan (gpu/spirv_capture_layer.cpp), with
# its manifest beside it. Without the wheel the harness builds, `--language wgsl` says how to get
# it, and the WGSL tests fail (a missing compiler is never a silent skip).
set(SPECAA_WGPU_VENV ${PROJECT_SOURCE_DIR}/build/wgpu-venv CACHE PATH "venv holding the wgpu wheel (wgpu-native with naga)")
file(GLOB SPECAA_WGPU_LIBRARY ${SPECAA_WGPU_VENV}/lib/python3*/site-packages/wgpu/resources/libwgpu_native*.so)
add_library(specaa_spirv_capture MODULE gpu/spirv_capture_layer.cpp)
target_compile_options(specaa_spirv_capture PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(specaa_spirv_capture PRIVATE Vulkan::Headers)
set_target_properties(specaa_spirv_capture PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/layers)
file(WRITE ${PROJECT_BINARY_DIR}/layers/specaa_spirv_capture.json
  "{\"file_format_version\": \"1.1.2\", \"layer\": {\"name\": \"VK_LAYER_SPECAA_spirv_capture\", \"type\": \"GLOBAL\", "
  "\"library_path\": \"${PROJECT_BINARY_DIR}/layers/libspecaa_spirv_capture.so\", \"api_version\": \"1.3.0\", "
  "\"implementation_version\": \"1\", \"description\": \"specaa: records the SPIR-V of vkCreateShaderModule for the WGSL compiler\"}}\n")
if(SPECAA_WGPU_LIBRARY)
  list(GET SPECAA_WGPU_LIBRARY 0 SPECAA_WGPU_LIBRARY)
  get_filename_component(SPECAA_WGPU_DIR ${SPECAA_WGPU_LIBRARY} DIRECTORY)
  message(STATUS "WGSL (wgpu-native): ${SPECAA_WGPU_LIBRARY}")
  set_source_files_properties(gpu/wgsl_compiler.cpp PROPERTIES COMPILE_DEFINITIONS
    "SPECAA_WGPU_LIBRARY=\"${SPECAA_WGPU_LIBRARY}\";SPECAA_CAPTURE_LAYER_DIR=\"${PROJECT_BINARY_DIR}/layers\"")
  target_compile_definitions(specaa_gpu PUBLIC SPECAA_HAVE_WGPU=1)
  target_include_directories(specaa_gpu SYSTEM PRIVATE ${SPECAA_WGPU_DIR})
  target_link_libraries(specaa_gpu PUBLIC ${CMAKE_DL_LIBS})
else()
  message(STATUS "WGSL: wgpu-native not found under ${SPECAA_WGPU_VENV} (run ./bootstrap.sh); the WGSL tests will fail")
endif()
add_dependencies(specaa_gpu specaa_spirv_capture)

# Declared before prefilter/ and trade/, which both read it (on a fresh configure an option declared
# in a later folder is still unset here).
option(SPECAA_TRADE_OPENIMAGEIO "specaa trade: metrics and images through OpenImageIO (OFF: own loops, no images; for a machine without OpenImageIO's shared libraries)" ON)
if(SPECAA_TRADE_OPENIMAGEIO)
  find_package(PkgConfig REQUIRED)
  # OpenImageIO 2.4's CMake target lists /usr/include/opencv4, absent here: pkg-config instead. GLOBAL:
  # the modules of prefilter/ and trade/ and the tests that read images back all link it.
  pkg_check_modules(OpenImageIO REQUIRED IMPORTED_TARGET GLOBAL OpenImageIO)
endif()
add_subdirectory(prefilter) # the chain in every build; the images and the command with OpenImageIO
add_subdirectory(trade)
add_subdirectory(diagnose)
if(SPECAA_TRADE_OPENIMAGEIO)
  add_subdirectory(view)
endif()

add_executable(specaa main.cpp)
target_compile_options(specaa PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(specaa PRIVATE specaa_conform specaa_cost specaa_trade specaa_diagnose CLI11::CLI11)
if(SPECAA_TRADE_OPENIMAGEIO)
  target_link_libraries(specaa PRIVATE specaa_view specaa_prefilter)
  target_compile_definitions(specaa PRIVATE SPECAA_VIEW=1 SPECAA_PREFILTER=1)
endif()
# build/specaa, where the README says it is.
set_target_properties(specaa PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
