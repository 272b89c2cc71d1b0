find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# Mesa and the validation layers cache under ~/.cache by default; keep tests inside the build tree.
set(SPECAA_TEST_ENVIRONMENT
  "MESA_SHADER_CACHE_DIR=${PROJECT_BINARY_DIR}/cache/mesa"
  "XDG_CACHE_HOME=${PROJECT_BINARY_DIR}/cache")
if(SPECAA_SANITIZE)
  # Leak detection stays on, with no suppressions: see pinLoadedLibraries in harness/vulkan_context.cpp
  # for the one false report (an unloaded driver's globals) and how it is avoided.
  list(APPEND SPECAA_TEST_ENVIRONMENT
    "ASAN_OPTIONS=detect_leaks=1:halt_on_error=1"
    "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endif()
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/cache/mesa) # Mesa prints a warning when it is missing

add_executable(specaa_model_tests model_test.cpp interval_test.cpp ggx_matrix_test.cpp)
target_link_libraries(specaa_model_tests PRIVATE specaa_model GTest::gtest_main)
target_compile_options(specaa_model_tests PRIVATE -Wall -Wextra -Wpedantic)
gtest_discover_tests(specaa_model_tests PROPERTIES ENVIRONMENT "${SPECAA_TEST_ENVIRONMENT}")

# These need a Vulkan device (lavapipe in CI) and the validation layers; a missing one fails them.
add_executable(specaa_harness_tests headers_test.cpp cli_test.cpp bad_input_test.cpp conform_test.cpp)
target_link_libraries(specaa_harness_tests PRIVATE specaa_harness GTest::gtest_main)
target_compile_options(specaa_harness_tests PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(specaa_harness_tests PRIVATE
  SPECAA_BINARY="$<TARGET_FILE:specaa>"
  SPECAA_TEST_TMP="${PROJECT_BINARY_DIR}/test-tmp")
add_dependencies(specaa_harness_tests specaa)
gtest_discover_tests(specaa_harness_tests PROPERTIES ENVIRONMENT "${SPECAA_TEST_ENVIRONMENT}" DISCOVERY_TIMEOUT 60)

# specaa trade, small (tests/trade_test.cpp): runs the binary and reads its images back.
if(SPECAA_TRADE_OPENIMAGEIO)
add_executable(specaa_trade_tests trade_test.cpp)
target_link_libraries(specaa_trade_tests PRIVATE specaa_trade GTest::gtest_main)
target_compile_options(specaa_trade_tests PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(specaa_trade_tests PRIVATE
  SPECAA_BINARY="$<TARGET_FILE:specaa>"
  SPECAA_TEST_TMP="${PROJECT_BINARY_DIR}/test-tmp")
add_dependencies(specaa_trade_tests specaa)
gtest_discover_tests(specaa_trade_tests PROPERTIES ENVIRONMENT "${SPECAA_TEST_ENVIRONMENT}" DISCOVERY_TIMEOUT 60)

# specaa view (tests/view_test.cpp): under an Xvfb the tests start themselves; Xvfb and xdotool
# missing is a failure. Built where the viewer is (with OpenImageIO).
add_executable(specaa_view_tests view_test.cpp)
target_link_libraries(specaa_view_tests PRIVATE specaa_trade GTest::gtest_main)
target_compile_options(specaa_view_tests PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(specaa_view_tests PRIVATE
  SPECAA_BINARY="$<TARGET_FILE:specaa>"
  SPECAA_TEST_TMP="${PROJECT_BINARY_DIR}/test-tmp")
add_dependencies(specaa_view_tests specaa)
gtest_discover_tests(specaa_view_tests PROPERTIES ENVIRONMENT "${SPECAA_TEST_ENVIRONMENT}" DISCOVERY_TIMEOUT 60 TIMEOUT 120)
endif()
