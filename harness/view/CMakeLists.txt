# specaa view: a GLFW window over the trade scenes. Draws with specaa_trade's renderer (imports run
# view -> trade -> gpu, never back). Needs OpenImageIO (display encoding, screenshots), as trade's images do.
find_package(glfw3 3.3 CONFIG REQUIRED)
add_library(specaa_view STATIC window.cpp view.cpp)
target_compile_options(specaa_view PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(specaa_view PUBLIC specaa_trade glfw)
