// The two-matrix specular terms on the device (lavapipe), with validation, in every language and
// precision: with both matrices the same they are the one-matrix term bit for bit, and with only D
// widened (the filter's matrix above the material's) the D-only form is never below the whole-GGX
// form with the view along the normal. One Vulkan context runs every wrapper.
#include "conform/eval.hpp"
#include "catalogue/functions.hpp"
#include "gpu/compiler.hpp"
#include "gpu/options.hpp"
#include "specaa/half.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <random>

namespace {

using nlohmann::json;
using specaa::Language;
using specaa::Precision;

struct Target {
    Language language;
    Precision precision;
};

std::string nameOf(const Target& t) { return std::string(specaa::languageName(t.language)) + " " + specaa::precisionName(t.precision); }

// Every language and precision the functions come in (WGSL: f32, and f16 where naga's adapter has
// shader-f16; no relaxed precision).
std::vector<Target> targets()
{
    std::vector<Target> out;
    for (Language language : {Language::Glsl, Language::Hlsl, Language::Wgsl}) {
        for (Precision precision : {Precision::Fp32, Precision::Fp16, Precision::Relaxed}) {
            if (language == Language::Wgsl && precision == Precision::Relaxed) continue;
            if (language == Language::Wgsl && precision == Precision::Fp16 && !specaa::wgslHasShaderF16()) continue;
            out.push_back({language, precision});
        }
    }
    return out;
}

class Device {
public:
    Device() : context_({"llvmpipe", true}), recipe_(specaa::ShaderOptions{}.resolve({Language::Glsl, Language::Hlsl, Language::Wgsl})) {}
    ~Device() { EXPECT_TRUE(context_.validationMessages().empty()) << context_.validationMessages().front(); }

    // The device's outputs for `inputs` (one JSON array of arguments per input, numbers rounded to
    // the target's format first, as eval does), in input order.
    std::vector<float> outputs(const std::string& function, const Target& target, const json& inputs)
    {
        const specaa::FunctionSpec* spec = specaa::findFunction(function);
        EXPECT_NE(spec, nullptr) << function;
        if (!spec) return {};
        std::vector<float> values;
        for (const json& input : inputs) {
            for (const json& argument : input) {
                for (const json& number : argument.is_array() ? argument : json::array({argument})) {
                    const double x = number.get<double>();
                    values.push_back(target.precision == Precision::Fp32 ? static_cast<float>(x) : specaa::Half(x).value);
                }
            }
        }
        EXPECT_EQ(values.size(), inputs.size() * static_cast<std::size_t>(spec->inputStride())) << function;
        return specaa::evaluateOnDevice(context_, *spec, target.language, target.precision, recipe_, values);
    }

private:
    specaa::VulkanContext context_;
    specaa::CompileRecipe recipe_;
};

std::uint32_t bitsOf(float value)
{
    std::uint32_t bits = 0;
    std::memcpy(&bits, &value, sizeof bits);
    return bits;
}

// A symmetric matrix [xx, xy, yy] with eigenvalues e1, e2 at angle theta.
json rotated(double e1, double e2, double theta)
{
    const double c = std::cos(theta), s = std::sin(theta);
    return json::array({c * c * e1 + s * s * e2, c * s * (e1 - e2), s * s * e1 + c * c * e2});
}

json unitVector(std::mt19937& rng, double minZ)
{
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    for (;;) {
        const double x = uniform(rng), y = uniform(rng), z = uniform(rng);
        const double length = std::sqrt(x * x + y * y + z * z);
        if (length < 1e-3 || length > 1.0 || z / length < minZ) continue;
        return json::array({x / length, y / length, z / length});
    }
}

// Matrices inside every precision's contract (eigenvalues in [2^-6, 1]), directions well above the
// horizon (z >= 1/8, above fp16's 2^-6) and |v + l| >= 1/16.
struct Case {
    json material, filtered, view, light;
};

std::vector<Case> cases(int count, unsigned seed, double minWidening)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> logUnit(-5.0, 0.0), angle(0.0, 3.14159265358979); // 0.5 x: [2^-6, 1/2]
    std::vector<Case> out;
    while (static_cast<int>(out.size()) < count) {
        const double e1 = std::exp2(logUnit(rng)) * 0.5, e2 = std::exp2(logUnit(rng)) * 0.5;
        // The filter's widening K, each eigenvalue in [minWidening, 1/2].
        const double k1 = 0.5 * std::exp2(logUnit(rng)), k2 = 0.5 * std::exp2(logUnit(rng));
        const double theta = angle(rng), phi = angle(rng);
        Case c;
        c.material = rotated(e1, e2, theta);
        // A' = A + K with K positive definite; both within [2^-6, 1].
        const json k = rotated(std::max(k1, minWidening), std::max(k2, minWidening), phi);
        c.filtered = json::array({c.material[0].get<double>() + k[0].get<double>(), c.material[1].get<double>() + k[1].get<double>(),
                                  c.material[2].get<double>() + k[2].get<double>()});
        c.view = unitVector(rng, 0.125);
        c.light = unitVector(rng, 0.125);
        const double sum[3] = {c.view[0].get<double>() + c.light[0].get<double>(), c.view[1].get<double>() + c.light[1].get<double>(),
                               c.view[2].get<double>() + c.light[2].get<double>()};
        if (std::sqrt(sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2]) < 1.0 / 16.0) continue;
        out.push_back(c);
    }
    return out;
}

TEST(FilteredSpecular, EqualsTheOneMatrixTermBitForBitWhenBothMatricesMatch)
{
    const std::vector<Case> pool = cases(256, 20261224, 0x1p-6);
    json oneMatrix = json::array(), twoMatrices = json::array(), distribution = json::array(), mixtureDistribution = json::array();
    for (const Case& c : pool) {
        oneMatrix.push_back(json::array({c.filtered, c.view, c.light}));
        twoMatrices.push_back(json::array({c.filtered, c.filtered, c.view, c.light}));
        distribution.push_back(json::array({c.filtered, c.view}));
        mixtureDistribution.push_back(json::array({c.filtered, c.filtered, c.view}));
    }
    Device device;
    for (const Target& target : targets()) {
        const auto whole = device.outputs("specaaGgxMatrixSpecular", target, oneMatrix);
        const auto filtered = device.outputs("specaaGgxMatrixSpecularFiltered", target, twoMatrices);
        const auto mixture = device.outputs("specaaGgxMatrixSpecularFilteredMixture", target, twoMatrices);
        const auto ggxD = device.outputs("specaaGgxMatrixD", target, distribution);
        const auto mixtureD = device.outputs("specaaGgxMatrixMixtureD", target, mixtureDistribution);
        ASSERT_EQ(whole.size(), pool.size()) << nameOf(target);
        ASSERT_EQ(filtered.size(), pool.size());
        ASSERT_EQ(mixture.size(), pool.size());
        ASSERT_EQ(mixtureD.size(), ggxD.size());
        for (std::size_t i = 0; i < pool.size(); ++i) {
            EXPECT_EQ(bitsOf(filtered[i]), bitsOf(whole[i])) << nameOf(target) << " input " << i;
            EXPECT_EQ(bitsOf(mixture[i]), bitsOf(whole[i])) << nameOf(target) << " input " << i;
            EXPECT_EQ(bitsOf(mixtureD[i]), bitsOf(ggxD[i])) << nameOf(target) << " input " << i;
        }
    }
}

TEST(FilteredSpecular, NeverBelowTheWholeGgxWhenOnlyDIsWidenedAtNormalIncidence)
{
    // View along the normal: both forms take D at A' (the same operations, the same bits) and G2's
    // view factor is 1 (v.xy = 0), so they differ only in the light's factor h = l.z / sqrt(l.z^2 +
    // l.xy^T X l.xy), larger for the material's smaller matrix. With every eigenvalue of A' - A at
    // least 1/4 and |l.xy|^2 >= 0.81, l.xy^T (A' - A) l.xy >= 0.2 while l.z^2 + l.xy^T A l.xy <= 1, so
    // h(A) / h(A') >= sqrt(1.2) and G2 = 2 h / (1 + h) grows by at least 4.5%: more than the two
    // forms' rounding together (22 u each for G2, 1.1% each at fp16's u = 2^-11).
    std::vector<Case> pool = cases(512, 7, 0.25);
    const json normal = json::array({0.0, 0.0, 1.0});
    json whole = json::array(), filtered = json::array();
    int kept = 0;
    for (Case& c : pool) {
        const double lx = c.light[0].get<double>(), ly = c.light[1].get<double>();
        if (lx * lx + ly * ly < 0.81) continue;
        ++kept;
        whole.push_back(json::array({c.filtered, normal, c.light}));
        filtered.push_back(json::array({c.filtered, c.material, normal, c.light}));
    }
    ASSERT_GT(kept, 20);
    Device device;
    for (const Target& target : targets()) {
        const auto wholeOut = device.outputs("specaaGgxMatrixSpecular", target, whole);
        const auto filteredOut = device.outputs("specaaGgxMatrixSpecularFiltered", target, filtered);
        ASSERT_EQ(wholeOut.size(), filteredOut.size());
        for (std::size_t i = 0; i < wholeOut.size(); ++i) {
            EXPECT_GE(filteredOut[i], wholeOut[i]) << nameOf(target) << " input " << i;
        }
    }
}

} // namespace
