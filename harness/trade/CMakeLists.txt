# specaa trade: the speed/accuracy study. Depends on the GPU layer (specaa_gpu), never the other
# way round.

add_library(specaa_trade STATIC
  scene.cpp
  variants.cpp
  renderer.cpp
  metrics.cpp
  spirv_count.cpp
  passes.cpp
  maps.cpp
  model.cpp
  advice.cpp
  taa.cpp
  trade.cpp
  report.cpp
  bench.cpp)
target_compile_options(specaa_trade PRIVATE -Wall -Wextra -Wpedantic)
# glTF assets (trade/model.cpp): Debian's tinygltf, which also decodes their PNG and JPEG images.
find_package(TinyGLTF REQUIRED)
target_link_libraries(specaa_trade PUBLIC specaa_gpu specaa_prefilter_core nlohmann_json::nlohmann_json PRIVATE TinyGLTF::TinyGLTF glm::glm)
if(SPECAA_TRADE_OPENIMAGEIO)
  # The metrics and image files through OpenImageIO, a module loaded on first use
  # (metrics_images.hpp), self-contained as prefilter's.
  add_library(specaa_trade_images MODULE metrics_images.cpp ${PROJECT_SOURCE_DIR}/harness/common/files.cpp)
  target_compile_options(specaa_trade_images PRIVATE -Wall -Wextra -Wpedantic)
  target_include_directories(specaa_trade_images PRIVATE ${PROJECT_SOURCE_DIR}/harness)
  target_link_libraries(specaa_trade_images PRIVATE PkgConfig::OpenImageIO)
  set_target_properties(specaa_trade_images PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
                        LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  target_link_libraries(specaa_trade PUBLIC specaa_prefilter)
  target_compile_definitions(specaa_trade PRIVATE SPECAA_TRADE_OPENIMAGEIO=1 SPECAA_TRADE_IMAGES_MODULE="$<TARGET_FILE:specaa_trade_images>")
  add_dependencies(specaa_trade specaa_trade_images)
else()
  target_compile_definitions(specaa_trade PRIVATE SPECAA_TRADE_OPENIMAGEIO=0)
endif()
