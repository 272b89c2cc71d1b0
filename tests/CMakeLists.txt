find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# Mesa and the validation layers cache under ~/.cache by default; keep tests inside the build tree.
set(SPECAA_TEST_ENVIRONMENT
  "MESA_SHADER_CACHE_DIR=${PROJECT_BINARY_DIR}/cache/mesa"
  "XDG_CACHE_HOME=${PROJECT_BINARY_DIR}/cache")
if(SPECAA_SANITIZE)
  # Leak detection stays on, with no suppressions: see pinLoadedLibraries in harness/gpu/device.cpp
  # for the one false report (an unloaded driver's globals) and how it is avoided. The two runs that
  # meet a third-party leak (OpenImageIO's on a truncated PNG, Slang's on a macro given the wrong
  # number of arguments) pass tests/lsan.supp themselves.
  list(APPEND SPECAA_TEST_ENVIRONMENT
    "ASAN_OPTIONS=detect_leaks=1:halt_on_error=1"
    "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endif()
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/cache/mesa) # Mesa prints a warning when it is missing

add_executable(specaa_model_tests model/model_test.cpp model/interval_test.cpp model/ggx_matrix_test.cpp model/ggx_matrix_accuracy_test.cpp
                                  model/normal_map_test.cpp)
target_link_libraries(specaa_model_tests PRIVATE specaa_model GTest::gtest_main)
target_compile_options(specaa_model_tests PRIVATE -Wall -Wextra -Wpedantic)
gtest_discover_tests(specaa_model_tests PROPERTIES ENVIRONMENT "${SPECAA_TEST_ENVIRONMENT}")

# The fragment forms the web paste (single/web/*/specaa_fragment.*) leaves out: SingleFiles.WebConform
# skips these in its fragment pass, and Targets.WebPasteHoldsTheDocumentedFunctions checks that
# they are exactly the fragment forms missing from the paste.
set(SPECAA_WEB_PASTE_SKIPPED_FORMS specaaFilterKaplanyan2016Fragment specaaFilterIsotropicMaxEigenvalueFragment
    specaaFilterIsotropicSumEigenvaluesFragment specaaFilterKaplanyan2016DeferredFragment)
set(SPECAA_WEB_PASTE_SKIP_OPTIONS)
foreach(form IN LISTS SPECAA_WEB_PASTE_SKIPPED_FORMS)
  list(APPEND SPECAA_WEB_PASTE_SKIP_OPTIONS --skip-fragment-form ${form})
endforeach()
string(REPLACE ";" "," SPECAA_WEB_PASTE_SKIPPED_TEXT "${SPECAA_WEB_PASTE_SKIPPED_FORMS}")

# These need a Vulkan device (lavapipe in CI) and the validation layers; a missing one fails them.
add_executable(specaa_harness_tests
  gpu/targets_test.cpp gpu/cross_compile_test.cpp gpu/slang_test.cpp
  conform/headers_test.cpp conform/conform_test.cpp conform/filtered_specular_test.cpp conform/form_pass_test.cpp
  cli/cli_test.cpp cli/bad_input_test.cpp)
target_include_directories(specaa_harness_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(specaa_harness_tests PRIVATE specaa_conform GTest::gtest_main)
target_compile_options(specaa_harness_tests PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(specaa_harness_tests PRIVATE
  SPECAA_BINARY="$<TARGET_FILE:specaa>"
  SPECAA_TEST_TMP="${PROJECT_BINARY_DIR}/test-tmp"
  SPECAA_WEB_PASTE_SKIPPED_FORMS="${SPECAA_WEB_PASTE_SKIPPED_TEXT}")
add_dependencies(specaa_harness_tests specaa)
gtest_discover_tests(specaa_harness_tests PROPERTIES ENVIRONMENT "${SPECAA_TEST_ENVIRONMENT}" DISCOVERY_TIMEOUT 60)

# specaa diagnose on the fixtures of tests/diagnose/fixtures (a Vulkan device and the validation layers).
add_executable(specaa_diagnose_tests diagnose/diagnose_test.cpp)
target_include_directories(specaa_diagnose_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(specaa_diagnose_tests PRIVATE GTest::gtest_main)
target_compile_options(specaa_diagnose_tests PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(specaa_diagnose_tests PRIVATE
  SPECAA_BINARY="$<TARGET_FILE:specaa>"
  SPECAA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SPECAA_TEST_TMP="${PROJECT_BINARY_DIR}/test-tmp")
add_dependencies(specaa_diagnose_tests specaa)
gtest_discover_tests(specaa_diagnose_tests PROPERTIES ENVIRONMENT "${SPECAA_TEST_ENVIRONMENT}" DISCOVERY_TIMEOUT 60)

# specaa cost: one process for all Cost tests, so the measurement (every function on every target)
# runs once; gtest prints which test failed.
add_executable(specaa_cost_tests cost/cost_test.cpp)
target_link_libraries(specaa_cost_tests PRIVATE specaa_cost GTest::gtest_main)
target_compile_options(specaa_cost_tests PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(specaa_cost_tests PRIVATE SPECAA_TEST_TMP="${PROJECT_BINARY_DIR}/test-tmp")
add_test(NAME Cost COMMAND specaa_cost_tests)
set_tests_properties(Cost PROPERTIES ENVIRONMENT "${SPECAA_TEST_ENVIRONMENT}")

# specaa bench, small (tests/trade/bench_test.cpp): runs the binary and reads its JSON (no images:
# built with or without OpenImageIO).
add_executable(specaa_bench_tests trade/bench_test.cpp)
target_include_directories(specaa_bench_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(specaa_bench_tests PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_options(specaa_bench_tests PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(specaa_bench_tests PRIVATE
  SPECAA_BINARY="$<TARGET_FILE:specaa>"
  SPECAA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SPECAA_TEST_TMP="${PROJECT_BINARY_DIR}/test-tmp")
add_dependencies(specaa_bench_tests specaa)
gtest_discover_tests(specaa_bench_tests PROPERTIES ENVIRONMENT "${SPECAA_TEST_ENVIRONMENT}" DISCOVERY_TIMEOUT 60)

# The trade's maps as the lean build compiles them (no OpenImageIO), in every configuration.
add_executable(specaa_lean_maps_tests trade/lean_maps_test.cpp ${PROJECT_SOURCE_DIR}/harness/trade/maps.cpp
                                      ${PROJECT_SOURCE_DIR}/harness/trade/scene.cpp)
target_include_directories(specaa_lean_maps_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/harness)
target_link_libraries(specaa_lean_maps_tests PRIVATE specaa_prefilter_core nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(specaa_lean_maps_tests PRIVATE SPECAA_TRADE_OPENIMAGEIO=0)
target_compile_options(specaa_lean_maps_tests PRIVATE -Wall -Wextra -Wpedantic)
gtest_discover_tests(specaa_lean_maps_tests PROPERTIES ENVIRONMENT "${SPECAA_TEST_ENVIRONMENT}")

# specaa trade, small (tests/trade/trade_test.cpp): runs the binary and reads its images back.
if(SPECAA_TRADE_OPENIMAGEIO)
add_executable(specaa_trade_tests trade/trade_test.cpp trade/advice_test.cpp trade/taa_test.cpp trade/spirv_count_test.cpp trade/model_test.cpp)
target_include_directories(specaa_trade_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/harness)
# OpenImageIO: the tests read written images back with it.
target_link_libraries(specaa_trade_tests PRIVATE specaa_trade PkgConfig::OpenImageIO GTest::gtest_main)
target_compile_options(specaa_trade_tests PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(specaa_trade_tests PRIVATE
  SPECAA_BINARY="$<TARGET_FILE:specaa>"
  SPECAA_TEST_TMP="${PROJECT_BINARY_DIR}/test-tmp")
add_dependencies(specaa_trade_tests specaa)
gtest_discover_tests(specaa_trade_tests PROPERTIES ENVIRONMENT "${SPECAA_TEST_ENVIRONMENT}" DISCOVERY_TIMEOUT 60)

# specaa view (tests/view/view_test.cpp): under an Xvfb the tests start themselves; Xvfb and xdotool
# missing is a failure. Built where the viewer is (with OpenImageIO).
add_executable(specaa_view_tests view/view_test.cpp)
target_include_directories(specaa_view_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(specaa_view_tests PRIVATE specaa_trade PkgConfig::OpenImageIO GTest::gtest_main)
target_compile_options(specaa_view_tests PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(specaa_view_tests PRIVATE
  SPECAA_BINARY="$<TARGET_FILE:specaa>"
  SPECAA_TEST_TMP="${PROJECT_BINARY_DIR}/test-tmp")
add_dependencies(specaa_view_tests specaa)
gtest_discover_tests(specaa_view_tests PROPERTIES ENVIRONMENT "${SPECAA_TEST_ENVIRONMENT}" DISCOVERY_TIMEOUT 60 TIMEOUT 120)

# specaa prefilter (tests/prefilter/prefilter_test.cpp): the library's round trip and the command.
add_executable(specaa_prefilter_tests prefilter/prefilter_test.cpp)
target_include_directories(specaa_prefilter_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(specaa_prefilter_tests PRIVATE specaa_prefilter PkgConfig::OpenImageIO GTest::gtest_main)
target_compile_options(specaa_prefilter_tests PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(specaa_prefilter_tests PRIVATE
  SPECAA_BINARY="$<TARGET_FILE:specaa>"
  SPECAA_TEST_TMP="${PROJECT_BINARY_DIR}/test-tmp")
add_dependencies(specaa_prefilter_tests specaa)
gtest_discover_tests(specaa_prefilter_tests PROPERTIES ENVIRONMENT "${SPECAA_TEST_ENVIRONMENT}" DISCOVERY_TIMEOUT 60)
endif()

# The install tree, the CMake package (find_package, add_subdirectory, FetchContent) and the
# pkg-config file, each used by a small consumer project (tests/install/consumer).
add_test(NAME Install.ConsumerProjects
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer_check.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} ${PROJECT_BINARY_DIR}/test-tmp/consumer)

# The committed single-file copies are what the build produces from the headers, byte for byte,
# and pass the conformance run (fewer random inputs than the default: the extreme cases, the
# fragment pass and every language and precision are the same).
add_test(NAME SingleFiles.MatchTheBuild COMMAND diff -r ${PROJECT_SOURCE_DIR}/single ${PROJECT_BINARY_DIR}/single)
# wgsl/specaa_f16.wgsl is cmake/wgsl_f16.py's output from wgsl/specaa.wgsl, byte for byte.
add_test(NAME Wgsl.F16FileMatchesTheBuild COMMAND diff ${PROJECT_SOURCE_DIR}/wgsl/specaa_f16.wgsl ${PROJECT_BINARY_DIR}/wgsl/specaa_f16.wgsl)
# docs/results-scenes.md is generated: regenerated from its measurement folder, it must be unchanged.
add_test(NAME Docs.ResultsScenesMatchTheRun
         COMMAND sh -c "python3 harness/trade/results_tables.py --document-from docs/measurements/2026-12-24-lavapipe | diff docs/results-scenes.md -"
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# So are its per-asset tables: every row results_tables.py --asset writes from the committed reports.
add_test(NAME Docs.DiagnoseClassesMatchTheTool COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/diagnose/classes_check.sh $<TARGET_FILE:specaa> ${PROJECT_SOURCE_DIR})
add_test(NAME Docs.AssetTablesMatchTheRuns COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/trade/asset_tables_check.sh ${PROJECT_SOURCE_DIR})
add_test(NAME SingleFiles.Conform
  COMMAND $<TARGET_FILE:specaa> conform --device llvmpipe --validation --count 65536 --shader-root ${PROJECT_BINARY_DIR}/single)
set_tests_properties(SingleFiles.Conform PROPERTIES ENVIRONMENT "${SPECAA_TEST_ENVIRONMENT}")
# The web-size copies (single/web/, fp32 forms only) through the same run: fp32 in both languages,
# and GLSL's relaxed precision (mediump over the same fp32 forms); fp16 they refuse with an #error.
# The fragment pass checks every fragment form the paste holds: the skipped ones must be absent.
add_test(NAME SingleFiles.WebConform
  COMMAND $<TARGET_FILE:specaa> conform --device llvmpipe --validation --count 65536 --precision fp32 --shader-root ${PROJECT_BINARY_DIR}/single/web
          ${SPECAA_WEB_PASTE_SKIP_OPTIONS})
add_test(NAME SingleFiles.WebConformRelaxed
  COMMAND $<TARGET_FILE:specaa> conform --device llvmpipe --validation --count 65536 --precision relaxed --language glsl --shader-root ${PROJECT_BINARY_DIR}/single/web
          ${SPECAA_WEB_PASTE_SKIP_OPTIONS})
set_tests_properties(SingleFiles.WebConform SingleFiles.WebConformRelaxed PROPERTIES ENVIRONMENT "${SPECAA_TEST_ENVIRONMENT}")

# Slang's SPIR-V through the same conformance run as glslang's (HLSL only; every precision, the
# preserve runs and the fragment pass, with the validation layers; fewer random inputs).
add_test(NAME SlangConform
  COMMAND $<TARGET_FILE:specaa> conform --device llvmpipe --compiler slang --language hlsl --count 16384 --validation)
set_tests_properties(SlangConform PROPERTIES ENVIRONMENT "${SPECAA_TEST_ENVIRONMENT}")

# WGSL (tests/wgsl): the hand-written files against the GLSL/HLSL body (names, arguments, contracts),
# naga's messages for bad WGSL, the adoption examples through naga; and the conformance run through
# naga (wgpu-native from the wgpu wheel) on lavapipe: fp32, f16, the preserve runs and the fragment
# pass, with the validation layers. A build without the wheel fails these (never a skip).
add_executable(specaa_wgsl_tests wgsl/wgsl_test.cpp)
target_include_directories(specaa_wgsl_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(specaa_wgsl_tests PRIVATE specaa_conform GTest::gtest_main)
target_compile_options(specaa_wgsl_tests PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(specaa_wgsl_tests PRIVATE
  SPECAA_BINARY="$<TARGET_FILE:specaa>"
  SPECAA_TEST_TMP="${PROJECT_BINARY_DIR}/test-tmp")
add_dependencies(specaa_wgsl_tests specaa)
gtest_discover_tests(specaa_wgsl_tests PROPERTIES ENVIRONMENT "${SPECAA_TEST_ENVIRONMENT}" DISCOVERY_TIMEOUT 60)
add_test(NAME WgslConform
  COMMAND $<TARGET_FILE:specaa> conform --device llvmpipe --language wgsl --count 65536 --validation)
set_tests_properties(WgslConform PROPERTIES ENVIRONMENT "${SPECAA_TEST_ENVIRONMENT}")

# The browser check (docs/web.md): headless Chromium and Firefox, as nobody when run as root, load
# the paste, the single files, the docs' WebGL examples, a three.js ShaderMaterial, the WGSL modules
# and harness/web, and compare rendered pixels with the model; a missing browser is a failure. The
# planted bugs (a NaN, a doubled kernel, a missing function, a non-uniform derivative) must fail it.
# Label web: ./bootstrap.sh test runs it after the suite, one browser at a time.
add_test(NAME Web.BrowserCheck COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/web/run_browser_check.py
                                       --output ${PROJECT_BINARY_DIR}/test-tmp/web)
add_test(NAME Web.PlantedBugsFail COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/web/planted_bugs_check.sh)
set_tests_properties(Web.BrowserCheck Web.PlantedBugsFail PROPERTIES LABELS web RESOURCE_LOCK web-browsers TIMEOUT 180)
