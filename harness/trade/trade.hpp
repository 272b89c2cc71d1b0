// specaa trade: measures the trade a user makes between speed and accuracy. Renders each scene with
// every variant (harness/trade/variants.cpp) as a fragment pass, against a supersampled reference;
// reports RMSE, flicker and bias against that reference, and SPIR-V and timestamp cost.
#pragma once

#include "common/command.hpp"

#include "gpu/recipe.hpp"

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

namespace CLI {
class App;
}

namespace specaa::trade {

struct TradeOptions {
    std::string device;
    bool validation = false;
    std::vector<std::string> scenes;           // built-in names or scene files; empty: every built-in (unless models are given)
    std::vector<std::filesystem::path> models; // glTF 2.0 assets (.gltf, .glb), each a scene of its own (trade/model.hpp)
    std::string camera, light;                 // the models' view (ModelView)
    double modelRoughness = 0;                 // > 0: every model material's roughness factor (ModelView)
    std::vector<std::string> variants;         // ids to run (none is always run); empty: all
    std::uint32_t size = 128;                  // accuracy images are size x size pixels
    std::uint32_t referenceSamples = 4096;     // per pixel, a square of an even number of strata
    std::uint32_t frames = 16;                 // sub-pixel camera steps for flicker
    std::uint32_t timingFrames = 20;           // timed frames per variant and size (median)
    std::vector<std::string> timingSizes;      // "WxH"; empty: the accuracy size
    bool timing = true;
    bool taa = false;        // also resolve none, isotropic, anisotropic and 2x2 SS through TAA
    double taaBlend = 0.1;   // TAA: the current frame's weight
    float maxAnisotropy = 1; // normal maps: 1 trilinear, up to 16 anisotropic (slow on lavapipe)
    double margin = 0.10;    // advice: within (1 + margin) of the best RMSE and flicker
    bool calibrate = false;  // also the isotropic kernel on a grid of sigma2 and kappa
    std::filesystem::path outputDirectory = "trade-out";
    bool images = true;
    bool frameImages = false;         // every frame's linear EXR of the reference and each variant
    std::filesystem::path jsonPath;   // also written to outputDirectory/trade.json
    bool plot = false;                // run harness/trade/plot_trade.py on the JSON
    bool progress = true;             // on a terminal only
    std::filesystem::path shaderRoot; // holds glsl/ and harness/trade/; empty: this source tree
};

// Adds the trade command's options to `command` (used by main.cpp).
void addTradeOptions(CLI::App& command, TradeOptions& options);
// specaa trade (common/command.hpp), with the options above.
[[nodiscard]] Command addTradeCommand(CLI::App& app);

// Runs the study; prints a table per scene to `out`. Returns 0, or 1 when a validation message was
// recorded. Throws specaa::Error (one line) for bad options or scene files.
[[nodiscard]] int runTrade(const TradeOptions& options, const CompileRecipe& recipe, std::ostream& out);

} // namespace specaa::trade
