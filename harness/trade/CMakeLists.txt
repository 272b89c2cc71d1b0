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
  bench.cpp)
target_compile_options(specaa_trade PRIVATE -Wall -Wextra -Wpedantic)
# glTF assets (trade/model.cpp): Debian's tinygltf, which also decodes their PNG and JPEG images.
find_package(TinyGLTF REQUIRED)
target_link_libraries(specaa_trade PUBLIC specaa_gpu specaa_prefilter_core nlohmann_json::nlohmann_json PRIVATE TinyGLTF::TinyGLTF glm::glm)
if(SPECAA_TRADE_OPENIMAGEIO)
  find_package(PkgConfig REQUIRED)
  # OpenImageIO 2.4's CMake target lists /usr/include/opencv4, absent here: use pkg-config instead.
  pkg_check_modules(OpenImageIO REQUIRED IMPORTED_TARGET OpenImageIO)
  target_link_libraries(specaa_trade PUBLIC PkgConfig::OpenImageIO specaa_prefilter)
  target_compile_definitions(specaa_trade PRIVATE SPECAA_TRADE_OPENIMAGEIO=1)
else()
  target_compile_definitions(specaa_trade PRIVATE SPECAA_TRADE_OPENIMAGEIO=0)
endif()
