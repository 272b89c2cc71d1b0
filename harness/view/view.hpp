// specaa view: a live window over the trade scenes, shaders and variants (harness/trade/), drawn
// by trade's renderer: one variant with the camera moving slowly, the reference beside it or the
// difference as a heat map, keys to switch variant, scene and parameters. A user's glTF asset
// (--model) is one more scene, rasterised as specaa trade rasterises it.
#pragma once

#include "common/command.hpp"

#include "gpu/recipe.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace specaa::view {

struct ViewOptions {
    std::string device;
    bool validation = false;
    std::string scene = "sparkle";             // built-in name or scene file
    std::string variant = "none";              // the variant shown first
    std::string size = "640x360";              // the window's first size, WIDTHxHEIGHT
    std::uint32_t referenceSamples = 64;       // per pixel, K*K for an even K
    std::uint32_t frames = 0;                  // render this many frames, then exit (0: until closed)
    std::filesystem::path screenshot;          // written at exit: the last frame shown
    std::string show = "variant";              // first view mode: variant, split or heat
    bool paused = false;                       // start with the camera still
    std::filesystem::path tradeJson;           // a `specaa trade --json` report: RMSE and cost per variant
    std::filesystem::path shaderRoot;          // holds glsl/ and harness/trade/; empty: this source tree
    std::vector<std::filesystem::path> models; // glTF 2.0 assets, shown first (specaa trade --model)
    std::string camera, light;                 // the models' view (specaa trade --camera, --light)
};

// The key list, as printed by --help and the K key.
[[nodiscard]] const char* keyList();

void addViewOptions(CLI::App& command, ViewOptions& options);
// specaa view (common/command.hpp), with the options above.
[[nodiscard]] Command addViewCommand(CLI::App& app);

// Opens the window and runs until it is closed, Escape, Ctrl+C or --frames. Returns 0, or 1 when
// a validation message was recorded. Throws specaa::Error (one line) for bad options, no window
// system or no Vulkan surface support.
[[nodiscard]] int runView(const ViewOptions& options, const CompileRecipe& recipe);

} // namespace specaa::view
