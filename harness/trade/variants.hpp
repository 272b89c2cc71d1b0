// specaa trade: the table of variants, the one place a variant is added.
#pragma once

#include <string>
#include <vector>

namespace specaa::trade {

enum class Family {
    None,          // unfiltered shading, the cost baseline
    Supersampling, // what a user picks instead of a filter: k x k unfiltered shadings per pixel
    Shipped,       // a filter from glsl/specaa_fragment.glsl
    Comparison,    // a shipped core function fed another input (a published figure's, or exact derivatives), or a
                   // candidate shading measured and not shipped
    Peer,          // an engine's published formula, written in harness/trade/shaders/peers.glsl
    Calibration,   // specaa trade --calibrate: the isotropic kernel at another sigma2 and kappa, measured against
                   // the other variants' margins without moving them
};

struct Variant {
    std::string id;    // file and JSON name, e.g. "isotropic-jcgt"
    std::string label; // table label
    Family family = Family::Shipped;
    std::string glslFunction;             // harness/trade/shaders/variants.glsl function (mode 0); empty for supersampling
    int supersample = 0;                  // k for k x k supersampling (mode 1)
    bool needsTangentFrame = false;       // uses the tangent frame (frame-based filters)
    bool anisotropicCapable = false;      // can widen a footprint differently per direction
    std::string glslShade = "tradeShade"; // shading.glsl function: the matrix GGX, or through the eigen split
    bool usesGeometricKernel = true;      // widens by the normal's change across the pixel quad
    bool usesMapVariance = false;         // widens by the normal map's variance under the pixel (mips)
    bool needsNormalMap = false;          // runs only on scenes with a normal-mapped material
    bool analyticOnly = false;            // runs only on scenes without a normal map (it reads the analytic surface)
    bool measuredOnly = false;            // a diagnosis no engine can run as it is: reported and set against the
                                          // margins, never advised, and never one that sets a margin
    double calibrationSigma2Scale = 0;    // Calibration: the kernel's sigma2 over the scene's
    double calibrationKappa = 0;          // Calibration: the kernel's kappa
};

[[nodiscard]] const char* familyName(Family family);

// Whether the advice may name the variant and its figures set the margins: every variant but the
// calibration's and the measured-only diagnoses.
[[nodiscard]] bool advisable(const Variant& variant);

// Every variant, in report order; "none" first.
[[nodiscard]] const std::vector<Variant>& variantTable();

// specaa trade --calibrate: the isotropic kernel (the one engines ship, one per pixel) on a grid
// of sigma2 (as a multiple of the scene's pixel filter) and kappa, under each of the three
// shadings (the whole GGX, D only, the mixture lobe).
[[nodiscard]] std::vector<Variant> calibrationVariants();

} // namespace specaa::trade
