#include "diagnose/classes.hpp"

#include <algorithm>

namespace specaa {

const std::vector<DeviationClass>& deviationClasses()
{
    static const std::vector<DeviationClass> classes{
        {"nan-inf", "all", "NaN or Inf outputs on inputs inside the contract, where the shipped filter is finite", "nan_at_zero.glsl"},
        {"range", "isotropic, axis-aligned", "negative outputs", "negative_output.glsl"},
        {"contract", "all",
         "a clause every filter keeps is broken: the input comes back where nothing varies (or the map is flat), the output is never below the "
         "input, symmetric in the two derivatives, invariant under rotating them (not for axis-aligned bounds), monotone in the spread",
         "contract_floor.glsl"},
        {"domain", "all",
         "the kernel (or map term) is added in alpha, perceptual roughness or projected space (p = alpha2 / (1 - alpha2); for a matrix, "
         "P = A (I - A)^-1), not alpha2",
         "alpha_domain.glsl"},
        {"floor", "isotropic, axis-aligned", "a minimum roughness (fitted), raised before the kernel is added or after it", "engine_threejs.glsl"},
        {"combine", "isotropic, axis-aligned, anisotropic",
         "the kernel is combined by max(roughness, kernel), not added (for a matrix, per diagonal entry)", "engine_babylon.glsl"},
        {"kernel", "isotropic, axis-aligned, anisotropic",
         "the kernel is not quadratic in |d|: a power law of the sum or of the larger squared length (fitted exponent), linear in |d|, or linear "
         "in the largest derivative component; for axis-aligned bounds, a power law of the bound's square or linear in the bound; for a "
         "matrix, a power law of its trace or linear in |d|, its shape kept",
         "linear_component_max.glsl"},
        {"derivatives", "isotropic, axis-aligned, anisotropic",
         "the derivatives are taken wrongly: one used twice, the larger of the two, the axes swapped, the delta matrix transposed, abs() "
         "missing from axis-aligned bounds",
         "dndx_twice.glsl"},
        {"coefficient", "isotropic, axis-aligned, anisotropic",
         "the kernel's factor: 2, 1/2, 4 or 1/4 times the shipped one, fitted, 0 (no kernel) or negative (subtracted)", "double_kernel.glsl"},
        {"clamp", "all",
         "the clamp: kappa squared or not squared, misplaced (2 kappa, kappa/2, on the sum), fitted, missing; or the saturate missing; for a "
         "LEAN term, the variances not clamped at 0 or the covariance not clamped to the bound they allow",
         "missing_clamp.glsl"},
        {"term", "normal-map, lean-map",
         "Toksvig's (1 - r) / r, not the vMF fit; for a LEAN term, the raw second moments (mean not subtracted), the covariance dropped or of "
         "the other sign, the axes swapped",
         "map_toksvig.glsl"},
        {"constant", "normal-map, lean-map", "the map term's constant as a fraction of the shipped 2 (a quarter, a half, twice, fitted)",
         "engine_unity_hdrp_texture_normal.hlsl"},
        {"fp16", "all", "the shipped formula, lost to fp16 arithmetic on some inputs", "fp16_relative.glsl"},
        {"unexplained", "all",
         "no known deviation explains every output; the hypothesis that explains the most informative inputs is printed as closest, never as "
         "the deviation",
         "contract_cap.glsl"},
        {"validation", "all", "the validation layers reported messages while the port ran", "(none: no fixture makes the layers speak)"},
    };
    return classes;
}

bool isDeviationTag(const std::string& tag)
{
    const auto& classes = deviationClasses();
    return std::any_of(classes.begin(), classes.end(), [&](const DeviationClass& c) { return tag == c.tag; });
}

std::string deviationClassesTable()
{
    // A cell's own bars (|d|) are escaped, as markdown tables need.
    auto cell = [](const char* text) {
        std::string escaped;
        for (const char* c = text; *c; ++c) escaped += *c == '|' ? std::string("\\|") : std::string(1, *c);
        return escaped;
    };
    std::string table = "| tag | ports | what it says | fixture |\n| --- | --- | --- | --- |\n";
    for (const DeviationClass& c : deviationClasses()) {
        table += std::string("| `[") + c.tag + "]` | " + cell(c.kinds) + " | " + cell(c.meaning) + " | `" + c.fixture + "` |\n";
    }
    return table;
}

} // namespace specaa
