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

// Whether a scene runs a variant: the normal-map ones only where a material has a map, the
// analytic-only diagnoses only on an analytic scene without maps.
[[nodiscard]] bool variantRunsOn(const Variant& variant, const Scene& scene);

// Fragment SPIR-V of one variant (mode 0 or, for supersampling, 1) of one scene, by `recipe`
// (whose tree holds harness/trade/shaders too). extraDefines follow the scene's and the mode's
// (the benchmark's lights and fp16, bench.hpp).
[[nodiscard]] std::vector<std::uint32_t> compileVariantShader(const CompileRecipe& recipe, const std::string& shaderText, const Scene& scene,
                                                              const Variant& variant, const std::string& extraDefines = {});
// The same variant as compute SPIR-V (trade.comp's text) writing the target's format.
[[nodiscard]] std::vector<std::uint32_t> compileVariantComputeShader(const CompileRecipe& recipe, const std::string& computeText, const Scene& scene,
                                                                     const Variant& variant, Renderer::Target target,
                                                                     const std::string& extraDefines = {});
// Fragment SPIR-V of the reference (mode 2) with strata x strata samples per pixel (strata even).
[[nodiscard]] std::vector<std::uint32_t> compileReferenceShader(const CompileRecipe& recipe, const std::string& shaderText, const Scene& scene,
                                                                std::uint32_t strata);

// A mesh scene's vertex shader (harness/trade/shaders/trade_model.vert) with the scene's constants.
[[nodiscard]] std::vector<std::uint32_t> compileModelVertexShader(const CompileRecipe& recipe, const std::filesystem::path& sourceRoot,
                                                                  const Scene& scene);
// A mesh scene's accumulated passes (Renderer::createMeshPipeline): none for a one-pass variant;
// for k x k supersampling the Gaussian's k equal-weight strata midpoints per axis (what the
// full-screen pass's TRADE_SS_OFFSETS are); for the reference, strata x strata jittered strata in
// probability, split into two checkerboard halves, every weight 2 / strata^2 (each half sums to 1).
[[nodiscard]] std::vector<std::vector<MeshSample>> meshSupersampleSamples(const Variant& variant, double sigma2);
[[nodiscard]] std::vector<std::vector<MeshSample>> meshReferenceSamples(std::uint32_t strata, double sigma2);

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
[[nodiscard]] ReferencePixels renderReference(Renderer& renderer, const Renderer::Pipeline& reference, std::uint32_t width, std::uint32_t height,
                                              FrameConstants frame);

} // namespace specaa::trade
