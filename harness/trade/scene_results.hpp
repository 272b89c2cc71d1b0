// specaa trade: what the study measures per scene (figures per variant and region, the reference's,
// timings, the advice), shared by the study loop (trade.cpp) and its report (report.cpp).
#pragma once

#include "trade/advice.hpp"
#include "trade/metrics.hpp"
#include "trade/renderer.hpp"
#include "trade/scene.hpp"
#include "trade/spirv_count.hpp"
#include "trade/variants.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace specaa::trade {

// TAA (--taa): which variants go through it, its jitter and the frames it runs before the measured
// path (at the unmoved camera) so that its history has settled: 16 frames leave (1 - 0.1)^16 = 19%
// of the first frame at the default blend, two full jitter periods.
inline const std::vector<std::string> kTaaVariantIds{"none", "isotropic-jcgt", "anisotropic", "ss2x2"};
inline constexpr std::uint32_t kTaaJitterPeriod = 8;
inline constexpr std::uint32_t kTaaWarmupFrames = 16;

// Accuracy figures of one variant over one set of pixels (the whole image, or one material's),
// taken over every frame of the camera path, not frame 0 alone.
struct Figures {
    double rmseToneMapped = 0, rmseLinear = 0; // root of the mean over frames of each frame's mean square error
    double flicker = 0;                        // mean over pixels of the temporal standard deviation, tone-mapped
    double bias = 0;                           // sum over frames of the mean linear radiance, over the reference's
};

struct Timing {
    std::uint32_t width = 0, height = 0;
    double medianNs = 0;
    double ratio = 0; // against "none" in the same run
};

struct VariantResult {
    const Variant* variant = nullptr;
    std::vector<Figures> regions; // [0] every pixel, then one per material of a multi-material scene
    std::optional<Figures> taa;   // with --taa, for the variants of kTaaVariantIds: every pixel, through the TAA resolve
    int nonFinitePixels = 0;      // NaN or Inf pixels over all frames, set black before the metrics
    InstructionCounts spirv;
    std::vector<Timing> timings;
    std::vector<PipelineStatistic> statistics;
    std::size_t passes = 1; // a mesh scene's k x k supersampling draws k^2 passes, each one shading
};

// The reference over one set of pixels.
struct ReferenceFigures {
    double noiseToneMapped = 0, noiseLinear = 0; // one half's noise: RMSE(half A, half B) / sqrt 2, over all frames
    double flicker = 0;                          // with its own sampling noise removed per pixel (TemporalStatistics::addNoise)
    double flickerWithNoise = 0;                 // as measured
    double meanLinear = 0;                       // mean over frames and pixels
    double meanLinearFirstFrame = 0;             // over frame 0 alone, the frame the images show
};

// A variant's standing against the three margins of one region's advice.
struct Standing {
    std::string variant;
    double cost = 0;
    MarginShortfalls shortfalls;
    int spirv = 0; // the filter's SPIR-V arithmetic: the advice's tie-break
};

struct Advice {
    std::string variant, reason;
    std::vector<Standing> withinMargins; // every variant within all three, cheapest first
    std::optional<Standing> bestShipped; // the shipped filter least outside (or the cheapest inside)
    std::vector<Standing> calibration;   // --calibrate's variants against the same margins
    std::vector<Standing> measured;      // the measured-only diagnoses against the same margins
};

// A set of pixels the figures and the advice are given for.
struct Region {
    std::string name;         // "all", or the material's name
    PixelMask mask;           // empty: every pixel
    std::size_t material = 0; // index of these pixels' material in the scene; for "all", the first
};

struct SceneResult {
    Scene scene;
    std::vector<Region> regions;
    std::vector<ReferenceFigures> reference; // per region
    std::vector<VariantResult> variants;
    std::vector<Advice> advice;                 // per region
    double mapSeconds = 0, accuracySeconds = 0; // the maps' prefilter and upload; the accuracy passes (reference, variants, TAA)
};

inline const VariantResult& baseline(const SceneResult& result) { return result.variants.front(); }

inline int filterArithmetic(const SceneResult& result, const VariantResult& v)
{
    return (v.spirv.arithmetic + v.spirv.derivatives) - (baseline(result).spirv.arithmetic + baseline(result).spirv.derivatives);
}

// Cost for the advice: the time ratio at the largest timed size; SPIR-V arithmetic when untimed.
inline double costOf(const SceneResult& result, const VariantResult& v)
{
    if (!v.timings.empty()) return v.timings.back().ratio;
    return (1.0 + filterArithmetic(result, v) / 1000.0) * double(v.passes);
}

inline double noiseFreeRmse(const Figures& figures, const ReferenceFigures& reference)
{
    return trade::noiseFreeRmse(figures.rmseToneMapped, reference.noiseToneMapped);
}

} // namespace specaa::trade
