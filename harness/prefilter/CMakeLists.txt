# specaa prefilter: normal map -> average-normal mips, LEAN moments, baked roughness.
# specaa_prefilter_core (mips.cpp): the chain and the bake, arithmetic only, built in every
# configuration (the trade's procedural maps need it without OpenImageIO). specaa_prefilter: the
# maps from image files (images.cpp; the files themselves through OpenImageIO in the module
# specaa_prefilter_images, image_files.cpp) and the command; built only with OpenImageIO.
add_library(specaa_prefilter_core STATIC mips.cpp)
target_compile_options(specaa_prefilter_core PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(specaa_prefilter_core PUBLIC specaa_gpu specaa_model)

if(SPECAA_TRADE_OPENIMAGEIO)
  # The image files through OpenImageIO, a module loaded on first use (common/module.hpp): its ~260
  # libraries stay out of every run that reads no image. Self-contained (common/files.cpp compiled
  # in, hidden symbols), so it needs nothing exported by the executable.
  add_library(specaa_prefilter_images MODULE image_files.cpp ${PROJECT_SOURCE_DIR}/harness/common/files.cpp)
  target_compile_options(specaa_prefilter_images PRIVATE -Wall -Wextra -Wpedantic)
  target_include_directories(specaa_prefilter_images PRIVATE ${PROJECT_SOURCE_DIR}/harness ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(specaa_prefilter_images PRIVATE PkgConfig::OpenImageIO glm::glm)
  set_target_properties(specaa_prefilter_images PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
                        LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  add_library(specaa_prefilter STATIC images.cpp command.cpp)
  target_compile_options(specaa_prefilter PRIVATE -Wall -Wextra -Wpedantic)
  target_compile_definitions(specaa_prefilter PRIVATE SPECAA_PREFILTER_IMAGES_MODULE="$<TARGET_FILE:specaa_prefilter_images>")
  target_link_libraries(specaa_prefilter PUBLIC specaa_prefilter_core CLI11::CLI11)
  add_dependencies(specaa_prefilter specaa_prefilter_images)
endif()
