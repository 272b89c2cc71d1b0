#include "conform/study.hpp"

#include "common/error.hpp"
#include "conform/eval.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace specaa {

namespace {

const FunctionSpec& function(const char* name)
{
    const FunctionSpec* spec = findFunction(name);
    if (!spec) throw Error(std::string("internal: no function ") + name);
    return *spec;
}

std::string format(const char* pattern, double value)
{
    char text[64];
    std::snprintf(text, sizeof text, pattern, value);
    return text;
}

// The half vector turns by kTurn radians per pixel in x (towards the normal) and about the x axis
// in y: a fixed angular footprint, seen from normal incidence down to a grazing half vector.
void grazingTable(const VulkanContext& context, const CompileRecipe& recipe, std::ostream& out)
{
    constexpr double kTurn = 0.01;
    const double heights[] = {1.0, 0.5, 0.1, 1e-2, 1e-3, 1e-4, 1e-6, 1e-8, 0.0};
    std::vector<float> halfvectors; // per height: h0, hx, hy
    for (double z : heights) {
        const double theta = std::acos(z);
        const double vectors[3][3] = {{std::sin(theta), 0.0, z},
                                      {std::sin(theta - kTurn), 0.0, std::cos(theta - kTurn)},
                                      {std::sin(theta), -z * std::sin(kTurn), z * std::cos(kTurn)}};
        for (const auto& v : vectors) {
            for (double c : v) halfvectors.push_back(static_cast<float>(c));
        }
    }
    const auto projected = evaluateOnDevice(context, function("specaaProjectedHalfvector"), Language::Glsl, Precision::Fp32, recipe, halfvectors);
    const auto slope = evaluateOnDevice(context, function("specaaSlopeHalfvector"), Language::Glsl, Precision::Fp32, recipe, halfvectors);

    // Differences as ddx/ddy take them, then the filters: alpha = 0.01 (the slides' roughness).
    const float alpha2 = 1e-4F, sigma2 = static_cast<float>(model::kDefaultSigma2), kappa = 0.18F;
    std::vector<float> axisInputs, kaplanyanInputs, anisotropicProjected, anisotropicSlope;
    std::vector<double> projectedWidth, slopeWidth;
    for (std::size_t i = 0; i < std::size(heights); ++i) {
        const float* p = projected.data() + i * 6;
        const float* s = slope.data() + i * 6;
        const float du[2] = {p[2] - p[0], p[3] - p[1]}, dv[2] = {p[4] - p[0], p[5] - p[1]};
        const float duS[2] = {s[2] - s[0], s[3] - s[1]}, dvS[2] = {s[4] - s[0], s[5] - s[1]};
        projectedWidth.push_back(std::hypot(du[0], du[1]) + std::hypot(dv[0], dv[1]));
        slopeWidth.push_back(std::hypot(duS[0], duS[1]) + std::hypot(dvS[0], dvS[1]));
        axisInputs.insert(axisInputs.end(), {alpha2, alpha2, du[0], du[1], dv[0], dv[1], sigma2, kappa});
        kaplanyanInputs.insert(kaplanyanInputs.end(), {alpha2, alpha2, duS[0], duS[1], dvS[0], dvS[1], sigma2, kappa});
        anisotropicProjected.insert(anisotropicProjected.end(), {alpha2, alpha2, du[0], du[1], dv[0], dv[1], sigma2});
        anisotropicSlope.insert(anisotropicSlope.end(), {alpha2, alpha2, duS[0], duS[1], dvS[0], dvS[1], sigma2});
    }
    const auto axis = evaluateOnDevice(context, function("specaaFilterAxisAligned"), Language::Glsl, Precision::Fp32, recipe, axisInputs);
    const auto kaplanyan = evaluateOnDevice(context, function("specaaFilterKaplanyan2016"), Language::Glsl, Precision::Fp32, recipe, kaplanyanInputs);
    const auto matrixProjected =
        evaluateOnDevice(context, function("specaaFilterAnisotropic"), Language::Glsl, Precision::Fp32, recipe, anisotropicProjected);
    const auto matrixSlope =
        evaluateOnDevice(context, function("specaaFilterAnisotropic"), Language::Glsl, Precision::Fp32, recipe, anisotropicSlope);

    out << "### Slope against projected space at grazing half vectors\n\n"
        << "The half vector turns by " << kTurn << " rad per pixel; alpha = 0.01 (alpha2 = 1e-4), sigma2 = 1/(2 pi), kappa = 0.18; "
        << "GLSL, fp32, on " << context.info().name << ".\n\n"
        << "| hTS.z | footprint, projected | footprint, slope | axis-aligned alphaX'^2 (projected) | Kaplanyan 2016 alphaX'^2 (slope) "
           "| anisotropic A'xx (projected) | anisotropic A'xx (slope) |\n"
        << "| --- | --- | --- | --- | --- | --- | --- |\n";
    for (std::size_t i = 0; i < std::size(heights); ++i) {
        out << "| " << format("%g", heights[i]) << " | " << format("%.3g", projectedWidth[i]) << " | " << format("%.3g", slopeWidth[i]) << " | "
            << format("%.4g", axis[i * 2]) << " | " << format("%.4g", kaplanyan[i * 2]) << " | " << format("%.4g", matrixProjected[i * 4]) << " | "
            << format("%.4g", matrixSlope[i * 4]) << " |\n";
    }
    out << "\n";
}

// The isotropic filter's kernel in fp16 against fp32 as the normal's derivative shrinks, and the
// roughness fp16 can hold.
void halfPrecisionTable(const VulkanContext& context, const CompileRecipe& recipe, std::ostream& out)
{
    const FunctionSpec& isotropic = function("specaaFilterIsotropic");
    const float sigma2 = static_cast<float>(model::kDefaultSigma2);
    std::vector<float> inputs;
    std::vector<int> exponents;
    for (int e = -20; e <= 6; e += 2) {
        const float d = std::ldexp(1.0F, e);
        exponents.push_back(e);
        inputs.insert(inputs.end(), {0.0F, d, 0.0F, 0.0F, 0.0F, d, 0.0F, sigma2, 1.0F}); // kappa 1: the raw kernel
    }
    const auto full = evaluateOnDevice(context, isotropic, Language::Glsl, Precision::Fp32, recipe, inputs);
    const auto halfGlsl = evaluateOnDevice(context, isotropic, Language::Glsl, Precision::Fp16, recipe, inputs);
    const auto halfHlsl = evaluateOnDevice(context, isotropic, Language::Hlsl, Precision::Fp16, recipe, inputs);
    out << "### fp16: the isotropic kernel as the normal derivative shrinks\n\n"
        << "dndx = (d, 0, 0), dndy = (0, d, 0), alpha2 = 0, sigma2 = 1/(2 pi), kappa = 1, on " << context.info().name
        << ": the kernel is sigma2 * 2 d^2.\n\n"
        << "| d | fp32 | fp16 GLSL | fp16 HLSL | fp16 GLSL relative error |\n| --- | --- | --- | --- | --- |\n";
    for (std::size_t i = 0; i < exponents.size(); ++i) {
        const double relative = full[i] == 0.0F ? 0.0 : std::fabs(halfGlsl[i] - full[i]) / full[i];
        out << "| 2^" << exponents[i] << " | " << format("%.4g", full[i]) << " | " << format("%.4g", halfGlsl[i]) << " | "
            << format("%.4g", halfHlsl[i]) << " | " << format("%.2g", relative) << " |\n";
    }
    std::vector<float> roughness;
    std::vector<int> roughnessExponents;
    for (int e = -26; e <= -10; e += 2) {
        roughnessExponents.push_back(e);
        roughness.insert(roughness.end(), {std::ldexp(1.0F, e), 0.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F, sigma2, 0.18F});
    }
    for (float& value : roughness) value = Half::round(value);
    const auto kept = evaluateOnDevice(context, isotropic, Language::Glsl, Precision::Fp16, recipe, roughness);
    out << "\n### fp16: the smallest alpha2 that survives (zero derivatives return alpha2)\n\n"
        << "| alpha2 | fp16 result |\n| --- | --- |\n";
    for (std::size_t i = 0; i < roughnessExponents.size(); ++i) {
        out << "| 2^" << roughnessExponents[i] << " = " << format("%.3g", std::ldexp(1.0, roughnessExponents[i])) << " | " << format("%.3g", kept[i])
            << " |\n";
    }
    out << "\n";
}

} // namespace

void runStudy(const RunOptions& options, const CompileRecipe& recipe, std::ostream& out)
{
    VulkanContext context({options.device, options.validation});
    if (!context.info().shaderFloat16) throw Error("device " + context.info().name + " lacks shaderFloat16, which the fp16 table needs");
    grazingTable(context, recipe, out);
    halfPrecisionTable(context, recipe, out);
    context.device().waitIdle();
    const auto messages = context.validationMessages();
    if (!messages.empty()) throw Error(std::to_string(messages.size()) + " validation message(s) during the study");
}

} // namespace specaa
