#include "trade/variants.hpp"

#include <cstdio>

namespace specaa::trade {

const char* familyName(Family family)
{
    switch (family) {
    case Family::None:
        return "none";
    case Family::Supersampling:
        return "supersampling";
    case Family::Shipped:
        return "shipped";
    case Family::Comparison:
        return "comparison";
    case Family::Peer:
        return "peer";
    case Family::Calibration:
        return "calibration";
    }
    return "?";
}

bool advisable(const Variant& variant) { return variant.family != Family::Calibration && !variant.measuredOnly; }

const std::vector<Variant>& variantTable()
{
    // id, label, family, GLSL function, supersample, needs tangent frame, anisotropic-capable[, shading,
    // geometric kernel, map variance, normal-mapped scenes only, analytic scenes only, measured only]
    // Shadings (shading.glsl): tradeShade the whole GGX at the filtered matrix; tradeShadeFiltered D
    // alone at it, G2 the material's ("D only"); tradeShadeFilteredMixture the energy-keeping mixture
    // lobe ("mixture"); the comparisons tradeShadeNormalisedLobe and tradeShadeAlbedoRenormalised.
    constexpr bool kGeometric = true, kNoGeometric = false, kMap = true, kNoMap = false, kMapOnly = true, kAnyScene = false;
    constexpr bool kAnalyticOnly = true, kMeasuredOnly = true;
    const std::string dOnly = "tradeShadeFiltered", mixture = "tradeShadeFilteredMixture";
    static const std::vector<Variant> table{
        {"none", "no filtering", Family::None, "variantNone", 0, false, false, "tradeShade", kNoGeometric},
        {"ss2x2", "supersampling 2x2", Family::Supersampling, "", 2, false, true, "tradeShade", kNoGeometric},
        {"ss4x4", "supersampling 4x4", Family::Supersampling, "", 4, false, true, "tradeShade", kNoGeometric},
        {"isotropic-jcgt", "isotropic, sigma2 1/(2pi)", Family::Shipped, "variantIsotropicJcgt", 0, false, false},
        {"isotropic-i3d", "isotropic, sigma2 0.25", Family::Shipped, "variantIsotropicI3d", 0, false, false},
        {"isotropic-jcgt-d-only", "isotropic 1/(2pi), D only", Family::Shipped, "variantIsotropicJcgt", 0, false, false, dOnly},
        {"isotropic-jcgt-mixture", "isotropic 1/(2pi), mixture", Family::Shipped, "variantIsotropicJcgt", 0, false, false, mixture},
        {"isotropic-i3d-mixture", "isotropic 0.25, mixture", Family::Shipped, "variantIsotropicI3d", 0, false, false, mixture},
        {"max-eigenvalue", "max eigenvalue, sigma2 0.25", Family::Shipped, "variantMaxEigenvalue", 0, false, false},
        {"sum-eigenvalues", "sum of eigenvalues, sigma2 0.25", Family::Shipped, "variantSumEigenvalues", 0, false, false},
        {"sum-eigenvalues-d-only", "sum of eigenvalues, D only", Family::Shipped, "variantSumEigenvalues", 0, false, false, dOnly},
        {"sum-eigenvalues-mixture", "sum of eigenvalues, mixture", Family::Shipped, "variantSumEigenvalues", 0, false, false, mixture},
        {"kaplanyan2016-deferred", "Kaplanyan 2016 deferred, 0.25", Family::Shipped, "variantKaplanyan2016Deferred", 0, true, false},
        {"kaplanyan2016-forward", "Kaplanyan 2016 forward (slope)", Family::Shipped, "variantKaplanyan2016Forward", 0, true, true},
        {"axis-aligned", "axis-aligned (projected)", Family::Shipped, "variantAxisAligned", 0, true, true},
        {"anisotropic", "anisotropic practical", Family::Shipped, "variantAnisotropicPractical", 0, true, true},
        {"anisotropic-d-only", "anisotropic practical, D only", Family::Shipped, "variantAnisotropicPractical", 0, true, true, dOnly},
        {"anisotropic-mixture", "anisotropic practical, mixture", Family::Shipped, "variantAnisotropicPractical", 0, true, true, mixture},
        {"anisotropic-stable", "anisotropic stable (JCGT 2021)", Family::Shipped, "variantAnisotropicStable", 0, true, true},
        {"anisotropic-stable-split", "anisotropic stable, eigen split", Family::Shipped, "variantAnisotropicStable", 0, true, true,
         "tradeShadeEigenSplit"},
        {"axis-aligned-stable", "axis-aligned stable (JCGT 2021)", Family::Shipped, "variantAxisAlignedStable", 0, true, true},
        {"axis-aligned-stable-d-only", "axis-aligned stable, D only", Family::Shipped, "variantAxisAlignedStable", 0, true, true, dOnly},
        {"axis-aligned-stable-mixture", "axis-aligned stable, mixture", Family::Shipped, "variantAxisAlignedStable", 0, true, true, mixture},
        {"anisotropic-slope", "anisotropic, slope-space input", Family::Comparison, "variantAnisotropicSlope", 0, true, true},
        {"isotropic-jcgt-normalised-lobe", "isotropic, Tokuyoshi 2024 lobe", Family::Comparison, "variantIsotropicJcgt", 0, false, false,
         "tradeShadeNormalisedLobe"},
        {"anisotropic-normalised-lobe", "anisotropic, Tokuyoshi 2024 lobe", Family::Comparison, "variantAnisotropicPractical", 0, true, true,
         "tradeShadeNormalisedLobe"},
        {"isotropic-jcgt-albedo", "isotropic, albedo renormalised", Family::Comparison, "variantIsotropicJcgt", 0, false, false,
         "tradeShadeAlbedoRenormalised"},
        {"isotropic-exact-derivatives", "isotropic, exact derivatives", Family::Comparison, "variantIsotropicExactDerivatives", 0, false, false,
         "tradeShade", kGeometric, kNoMap, kAnyScene, kAnalyticOnly, kMeasuredOnly},
        {"isotropic-exact-mixture", "isotropic exact derivs, mixture", Family::Comparison, "variantIsotropicExactDerivatives", 0, false, false,
         mixture, kGeometric, kNoMap, kAnyScene, kAnalyticOnly, kMeasuredOnly},
        {"map-variance", "map variance only (vMF)", Family::Shipped, "variantMapVariance", 0, false, false, "tradeShade", kNoGeometric, kMap,
         kMapOnly},
        {"map-and-geometric", "map variance + isotropic kernel", Family::Shipped, "variantMapAndGeometric", 0, false, false, "tradeShade", kGeometric,
         kMap, kMapOnly},
        {"lean-anisotropic", "LEAN + anisotropic kernel", Family::Shipped, "variantLeanAnisotropic", 0, true, true, "tradeShade", kGeometric, kMap,
         kMapOnly},
        {"map-and-geometric-d-only", "map + isotropic, D only", Family::Shipped, "variantMapAndGeometric", 0, false, false, dOnly, kGeometric, kMap,
         kMapOnly},
        {"map-and-geometric-mixture", "map + isotropic, mixture", Family::Shipped, "variantMapAndGeometric", 0, false, false, mixture, kGeometric,
         kMap, kMapOnly},
        {"lean-anisotropic-d-only", "LEAN + anisotropic, D only", Family::Shipped, "variantLeanAnisotropic", 0, true, true, dOnly, kGeometric, kMap,
         kMapOnly},
        {"lean-anisotropic-mixture", "LEAN + anisotropic, mixture", Family::Shipped, "variantLeanAnisotropic", 0, true, true, mixture, kGeometric,
         kMap, kMapOnly},
        {"baked-roughness", "baked roughness mips", Family::Shipped, "variantBakedRoughness", 0, false, false, "tradeShade", kNoGeometric, kMap,
         kMapOnly},
        {"peer-unity-hdrp", "peer: Unity HDRP", Family::Peer, "variantPeerUnityHdrp", 0, false, false, "tradeShade", kGeometric, kMap},
        {"peer-filament", "peer: Filament", Family::Peer, "variantPeerFilament", 0, false, false, "tradeShade", kGeometric, kMap},
        {"peer-godot4", "peer: Godot 4", Family::Peer, "variantPeerGodot4", 0, false, false},
        {"peer-o3de", "peer: O3DE", Family::Peer, "variantPeerO3de", 0, false, false},
        {"peer-unreal", "peer: Unreal curvature", Family::Peer, "variantPeerUnreal", 0, false, false},
    };
    return table;
}

std::vector<Variant> calibrationVariants()
{
    struct Shading {
        const char* name;
        const char* glsl;
    };
    const Shading shadings[] = {{"whole", "tradeShade"}, {"d-only", "tradeShadeFiltered"}, {"mixture", "tradeShadeFilteredMixture"}};
    // sigma2 from half to three times the pixel filter's (the I3D 2019 0.25 is 1.57 x 1/(2 pi), the
    // sum-of-eigenvalues kernel twice that); kappa from Unity's and Filament's t^2 = 0.04 to none.
    const double scales[] = {0.5, 0.75, 1.0, 1.5, 2.0, 3.0};
    const double kappas[] = {0.02, 0.04, 0.18, 1.0};
    std::vector<Variant> out;
    for (const Shading& shading : shadings) {
        for (double scale : scales) {
            for (double kappa : kappas) {
                char id[64], label[64];
                std::snprintf(id, sizeof id, "cal-%s-s%g-k%g", shading.name, scale, kappa);
                std::snprintf(label, sizeof label, "isotropic %s, sigma2 x%g, kappa %g", shading.name, scale, kappa);
                Variant v{id, label, Family::Calibration, "variantIsotropicCalibrated", 0, false, false, shading.glsl};
                v.calibrationSigma2Scale = scale;
                v.calibrationKappa = kappa;
                out.push_back(v);
            }
        }
    }
    return out;
}

} // namespace specaa::trade
