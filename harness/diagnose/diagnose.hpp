// specaa diagnose: runs a user's port of a specaa filter on the device over a sweep of roughness and
// derivatives, beside the shipped function, and names how it deviates (docs/porting.md).
#pragma once

#include "common/command.hpp"
#include "catalogue/wrapper.hpp"

#include <chrono>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>

namespace specaa {

// Which shipped filter the port stands for, and so its signature (docs/porting.md):
//   Isotropic    R NAME(R roughness, T3 dndx, T3 dndy)              -> specaaFilterIsotropic
//   AxisAligned  T2 NAME(T2 roughnessXY, T2 deltaU, T2 deltaV)     -> specaaFilterAxisAligned
//   Anisotropic  T2X2 NAME(T2 alpha2XY, T2 deltaU, T2 deltaV)      -> specaaFilterAnisotropic
// each optionally followed by (T sigma2, T kappa) (the anisotropic filter: sigma2 only), and a
// normal map's term on the filtered normal's length:
//   NormalMap    R NAME(R roughness, T averageNormalLength)         -> saturate(alpha2 + specaaNormalMapVarianceAlpha2(r))
// and a LEAN map's term on the slope moments (the alpha2 matrix it adds):
//   LeanMap      T2X2 NAME(T2 meanSlope, T3 secondMoments)          -> specaaNormalMapCovarianceAlpha2
enum class PortKind { Isotropic, AxisAligned, Anisotropic, NormalMap, LeanMap };
// The roughness a port takes and returns: alpha2 (GGX alpha squared), alpha, perceptual roughness
// (alpha = perceptualRoughness^2) or smoothness (Unity: 1 - perceptual roughness).
// Projected is a hypothesis's domain only (where a kernel may be added: p = alpha2 / (1 - alpha2),
// Tokuyoshi and Kaplanyan 2021), never a port's input or output.
enum class RoughnessDomain { Alpha2, Alpha, PerceptualRoughness, Smoothness, Projected };

struct DiagnoseOptions {
    RunOptions run;
    std::filesystem::path file;
    std::string entry;
    Language language = Language::Glsl;
    PortKind kind = PortKind::Isotropic;
    RoughnessDomain domainIn = RoughnessDomain::Alpha2;
    RoughnessDomain domainOut = RoughnessDomain::Alpha2;
    std::optional<double> sigma2; // what the port means; unnamed: the shipped defaults
    std::optional<double> kappa;
    bool takesParameters = false; // the signature ends in (sigma2, kappa), fed the values above
    Precision precision = Precision::Fp32;
    std::chrono::seconds timeLimit{60}; // for compiling and running the port on the device
};

// Returns 0 when the port matches the shipped filter, 1 when it deviates (the words say how);
// throws specaa::Error (one line) for a file that is missing, does not compile, lacks the entry or
// has another signature.
int runDiagnose(const DiagnoseOptions& options, const CompileRecipe& recipe, std::ostream& out);

[[nodiscard]] Command addDiagnoseCommand(CLI::App& app);

} // namespace specaa
