// What the fragment pass (fragment_check.cpp) and the quad pass (quad_check.cpp) share: the
// constants their shaders and the model both read, the shader text with those constants defined,
// and the gate over every pixel's results. Each pass keeps only what differs: its shaders, how it
// draws or dispatches, and its model of a pixel.
#pragma once

#include "common/error.hpp"
#include "conform/gate.hpp"

#include <cstdint>
#include <string>
#include <tuple>
#include <vector>

namespace specaa::formpass {

// Roughness and filter parameters, the same in the shader text (as #defines) and the model.
inline constexpr float kAlpha2 = 0.0004F;
inline constexpr float kAlpha2X = 0.0001F, kAlpha2Y = 0.0025F;
inline constexpr float kSigma2 = 0.25F;
inline constexpr float kKappa = 0.18F;
// A normal map's mip: the filtered normal's length, and a LEAN alpha2 matrix (xx, xy, yy).
inline constexpr float kAverageNormalLength = 0.97F;
inline constexpr float kMapXX = 0.01F, kMapXY = 0.002F, kMapYY = 0.004F;

// The image both passes cover: even, so every 2x2 quad is whole.
inline constexpr std::uint32_t kImageSize = 64;

// `text` with the constants above, SIZE, STRIDE and `extraDefines` (whole #define lines) defined
// after its #version line (GLSL requires that first; HLSL has none).
[[nodiscard]] std::string withConstants(const char* text, int stride, const std::string& extraDefines = "");

// One checked function: its name and how many result floats it writes.
struct FormCase {
    const char* name;
    int width;
};

// Gates every pixel of `data` (kImageSize^2 pixels of `stride` floats: `inputCount` inputs, then
// each case's `width` results in `cases` order) against the model, which `model(data, x, y, out)`
// evaluates for out of double (ideal), float (the CPU's rounding) and Interval32 (the allowed
// range), kValues floats each. `contract(pixel, caseIndex)` says whether that pixel is in the case's
// contract and whether it is gated. Returns one CaseResult per case, of `kind` in `language`.
template <int kValues, class Model, class Contract>
[[nodiscard]] std::vector<CaseResult> gatePixels(const float* data, int stride, int inputCount, const std::vector<FormCase>& cases, Language language,
                                                 const char* kind, const Model& model, const Contract& contract)
{
    std::vector<CaseResult> results(cases.size());
    for (std::size_t c = 0; c < cases.size(); ++c) {
        results[c].function = cases[c].name;
        results[c].language = language;
        results[c].kind = kind;
    }
    for (std::uint32_t y = 0; y < kImageSize; ++y) {
        for (std::uint32_t x = 0; x < kImageSize; ++x) {
            double ideal[kValues];
            float cpuFloat[kValues];
            double cpu[kValues];
            Interval32 intervals[kValues];
            AllowedRange allowed[kValues];
            model(data, x, y, ideal);
            model(data, x, y, cpuFloat);
            model(data, x, y, intervals);
            for (int i = 0; i < kValues; ++i) {
                cpu[i] = cpuFloat[i];
                allowed[i] = AllowedRange::of(intervals[i]);
            }
            const float* pixel = data + (std::size_t{y} * kImageSize + x) * stride;
            const std::string label = "pixel (" + std::to_string(x) + ", " + std::to_string(y) + ")";
            int offset = 0;
            for (std::size_t c = 0; c < cases.size(); ++c) {
                OutputCheck check;
                check.inputIndex = y * kImageSize + x;
                check.label = &label;
                check.inputs = pixel;
                check.inputCount = inputCount;
                check.outputs = pixel + inputCount + offset;
                check.ideal = ideal + offset;
                check.cpu = cpu + offset;
                check.allowed = allowed + offset;
                check.outputCount = cases[c].width;
                std::tie(check.inContract, check.gated) = contract(pixel, c);
                (void)recordOutput(results[c], check);
                offset += cases[c].width;
            }
            if (offset != kValues) throw Error("internal: the cases' widths do not add up to the model's values");
        }
    }
    return results;
}

} // namespace specaa::formpass
