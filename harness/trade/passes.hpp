// specaa trade: what `specaa trade` and `specaa view` share, so that both draw the same pixels:
// the study's shader per scene and variant, the camera motion, and the two-half reference pass.
#pragma once

#include "gpu/recipe.hpp"
#include "trade/renderer.hpp"
#include "trade/scene.hpp"
#include "trade/variants.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace specaa::trade {

// harness/trade/shaders/trade.frag (trade.comp) under `sourceRoot`. Throws specaa::Error when unreadable.
[[nodiscard]] std::string readTradeShader(const std::filesystem::path& sourceRoot);
[[nodiscard]] std::string readTradeComputeShader(const std::filesystem::path& sourceRoot);

// A built-in scene name or a scene file path (with / or .json). Throws specaa::Error (one line).
[[nodiscard]] Scene loadSceneEntry(const std::filesystem::path& sourceRoot, const std::string& entry);

// Fragment SPIR-V of one variant (mode 0 or, for supersampling, 1) of one scene, by `recipe`
// (whose tree holds harness/trade/shaders too). extraDefines follow the scene's and the mode's
// (the benchmark's lights and fp16, bench.hpp).
[[nodiscard]] std::vector<std::uint32_t> compileVariantShader(const CompileRecipe& recipe, const std::string& shaderText,
                                                              const Scene& scene, const Variant& variant,
                                                              const std::string& extraDefines = {});
// The same variant as compute SPIR-V (trade.comp's text) writing the target's format.
[[nodiscard]] std::vector<std::uint32_t> compileVariantComputeShader(const CompileRecipe& recipe, const std::string& computeText,
                                                                     const Scene& scene, const Variant& variant, Renderer::Target target,
                                                                     const std::string& extraDefines = {});
// Fragment SPIR-V of the reference (mode 2) with strata x strata samples per pixel (strata even).
[[nodiscard]] std::vector<std::uint32_t> compileReferenceShader(const CompileRecipe& recipe, const std::string& shaderText,
                                                                const Scene& scene, std::uint32_t strata);

// "WIDTHxHEIGHT", each side in [16, 8192]; throws specaa::Error naming `option` otherwise.
[[nodiscard]] std::pair<std::uint32_t, std::uint32_t> parseTimingSize(const std::string& option, const std::string& text);
// The median of timed frames (0 for none).
[[nodiscard]] double medianOf(std::vector<double> values);

// Frame `frame` of a camera path of `frames` frames: it pans one pixel right and half a pixel down
// over the path, in equal steps (frame 0 is the unmoved camera).
[[nodiscard]] FrameConstants cameraFrame(std::uint32_t frame, std::uint32_t frames);

// The reference's two halves (halfIndex 0 and 1; alpha holds each half's weight sum) and their
// weighted union (alpha 1), RGBA32F, row 0 at the top.
struct ReferencePixels {
    std::vector<float> halves[2];
    std::vector<float> full;
};
[[nodiscard]] ReferencePixels renderReference(Renderer& renderer, const Renderer::Pipeline& reference, std::uint32_t width,
                                              std::uint32_t height, FrameConstants frame);

} // namespace specaa::trade
