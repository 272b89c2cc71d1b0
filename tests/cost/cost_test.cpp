// specaa cost: the fp16 path's conversions, per function (docs/adoption.md quotes the counts).
// The bounds are properties, not recorded numbers: what may run in fp32 on each target, and how
// many conversions that can take.
#include "gpu/compiler.hpp"
#include "cost/cost.hpp"
#include "cost/spirv_cost.hpp"
#include "gpu/spirv.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

namespace {

const std::filesystem::path kTmp = SPECAA_TEST_TMP;

// Measured once for all tests of this process (ctest runs them as one test, `Cost`).
nlohmann::json measuredCosts()
{
    std::filesystem::create_directories(kTmp);
    specaa::CostOptions options;
    options.jsonPath = (kTmp / "cost.json").string();
    std::ostringstream table;
    specaa::runCost(options, specaa::ShaderTree({}, {specaa::Language::Glsl, specaa::Language::Hlsl}), table);
    std::ifstream file(options.jsonPath);
    return nlohmann::json::parse(file);
}

const nlohmann::json& costs()
{
    static const nlohmann::json measured = measuredCosts();
    return measured;
}

// The targets of one language, compiler and precision, one per function.
std::vector<std::pair<std::string, nlohmann::json>> targetsOf(const std::string& language, const std::string& compiler, const std::string& precision)
{
    std::vector<std::pair<std::string, nlohmann::json>> found;
    for (const auto& function : costs()["functions"]) {
        for (const auto& target : function["targets"]) {
            if (target["language"] == language && target["compiler"] == compiler && target["precision"] == precision) {
                found.emplace_back(function["name"], target);
            }
        }
    }
    return found;
}

TEST(Cost, CountsOneSqrtOnHalfThroughGlslangAsOneFp32OperationAndTwoConversions)
{
    // The counter itself, on a shader whose answer is known: half(2.0) is a constant conversion,
    // sqrt on half runs in fp32 between two conversions, the product stays in half.
    specaa::ShaderSource source;
    source.language = specaa::Language::Hlsl;
    source.stage = specaa::Stage::Compute;
    source.name = "cost-counter";
    source.enable16BitTypes = true;
    source.text = "[[vk::binding(0, 0)]] RWStructuredBuffer<half> values;\n"
                  "[numthreads(1, 1, 1)] void main() { values[1] = half(2.0) * half(sqrt(values[0])); }\n";
    const auto counts = specaa::countFloatOperations(specaa::spirv::optimizeForPerformance(specaa::compileToSpirv(source)));
    EXPECT_EQ(counts.fp16, 1);
    EXPECT_EQ(counts.fp32, 1);
    EXPECT_EQ(counts.fp32ByName.count("Sqrt"), 1U);
    EXPECT_EQ(counts.conversions, 2);
    EXPECT_EQ(counts.constantConversions, 1);
}

TEST(Cost, EveryFunctionAndTargetIsMeasuredSlangIncluded)
{
    const std::size_t functions = costs()["functions"].size();
    EXPECT_GE(functions, 30U);
    // A build without Slang leaves its columns out; here that is a failure, not a skip.
    EXPECT_EQ(targetsOf("hlsl", "slang", "fp16").size(), functions);
    EXPECT_EQ(targetsOf("glsl", "glslang", "fp16").size(), functions);
    EXPECT_EQ(targetsOf("hlsl", "glslang", "relaxed").size(), functions);
    // WGSL through naga (wgpu-native): likewise a failure where the wheel is missing.
    EXPECT_EQ(targetsOf("wgsl", "naga", "fp32").size(), functions);
    EXPECT_EQ(targetsOf("wgsl", "naga", "fp16").size(), functions);
}

TEST(Cost, MediumpDecoratesTheArithmeticRelaxed)
{
    // `precision mediump float` makes glslang decorate float results RelaxedPrecision; comparisons,
    // some selects and what spirv-opt creates afresh (a negation split out of a fused product) go
    // without. So every function with arithmetic has relaxed operations, and never
    // more than it has operations: a counter that lost the decorations, or counted them twice,
    // fails here.
    for (const auto& [name, target] : targetsOf("glsl", "glslang", "relaxed")) {
        const int operations = target["fp32Operations"], relaxed = target["relaxedOperations"];
        EXPECT_LE(relaxed, operations) << name;
        if (operations > 0) {
            EXPECT_GT(relaxed, 0) << name;
        }
    }
}

// The matrix GGX functions take det A and their quadratic forms from
// specaaDifferenceOfProducts, whose error-free products run in fp32 in every precision.
bool usesErrorFreeProducts(const std::string& name) { return name.rfind("specaaGgxMatrix", 0) == 0; }

TEST(Cost, Fp32BuildsHaveNoHalfAndNoConversions)
{
    for (const char* compiler : {"glslang", "slang", "naga"}) {
        for (const char* language : {"glsl", "hlsl", "wgsl"}) {
            if ((std::string(language) == "wgsl") != (std::string(compiler) == "naga")) continue;
            if (std::string(language) == "glsl" && std::string(compiler) == "slang") continue;
            for (const auto& [name, target] : targetsOf(language, compiler, "fp32")) {
                EXPECT_EQ(target["fp16Operations"], 0) << name << " " << language << " " << compiler;
                EXPECT_EQ(target["conversions"], 0) << name << " " << language << " " << compiler;
                EXPECT_EQ(target["constantConversions"], 0) << name << " " << language << " " << compiler;
            }
        }
    }
}

TEST(Cost, GlslAndSlangRunTheHalfPathEntirelyInHalf)
{
    for (const auto& [language, compiler] : {std::pair{"glsl", "glslang"}, std::pair{"hlsl", "slang"}, std::pair{"wgsl", "naga"}}) {
        for (const auto& [name, target] : targetsOf(language, compiler, "fp16")) {
            // The matrix GGX's error-free products run in fp32 on purpose (glslang; WGSL's
            // specaaDifferenceOfProductsF16 calls the f32 form; Slang takes the direct form, in
            // half): fp32 operations and their conversions there.
            if (usesErrorFreeProducts(name) && std::string(compiler) != "slang") {
                EXPECT_GT(target["fp32Operations"].get<int>(), 0) << name;
                continue;
            }
            EXPECT_EQ(target["fp32Operations"], 0) << name << " " << language << " " << compiler << " " << target.dump();
            EXPECT_EQ(target["conversions"].get<int>() + target["constantConversions"].get<int>(), 0) << name << " " << language;
        }
    }
}

TEST(Cost, GlslangHlslHalfLeavesOnlySqrtAndRsqrtInFp32)
{
    // glslang's HLSL front end has no half overload of sqrt or rsqrt and the language no other way
    // to write them, so those may run in fp32, each with one conversion in and one out (fewer when
    // two share an operand). Everything else, constants included, must stay in half.
    const std::set<std::string> unavoidable{"Sqrt", "InverseSqrt"};
    for (const auto& [name, target] : targetsOf("hlsl", "glslang", "fp16")) {
        if (usesErrorFreeProducts(name)) continue; // the error-free products run in fp32 on purpose
        for (const auto& [operation, count] : target["fp32ByName"].items()) {
            EXPECT_TRUE(unavoidable.count(operation)) << name << " runs " << operation << " in fp32 (" << count << ")";
        }
        EXPECT_LE(target["conversions"].get<int>(), 2 * target["fp32Operations"].get<int>()) << name << " " << target.dump();
        EXPECT_EQ(target["constantConversions"], 0) << name << " " << target.dump();
    }
}

} // namespace

namespace {

// The class counts bench's class bound reads, per function and target: every target has them; an
// fp32 build's lanes hold no FP16 and no conversions (as its operation counts, above); the
// isotropic filter's GLSL fp16 build runs its float work in FP16 pair lanes only.
TEST(Cost, EveryTargetCarriesItsLaneOperationsByUnit)
{
    for (const auto& [name, target] : targetsOf("glsl", "glslang", "fp32")) {
        ASSERT_TRUE(target.contains("classes")) << name;
        EXPECT_EQ(target["classes"]["fp16"].get<double>(), 0.0) << name;
        EXPECT_EQ(target["classes"]["conversions"].get<double>(), 0.0) << name;
    }
    bool found = false;
    for (const auto& [name, target] : targetsOf("glsl", "glslang", "fp16")) {
        ASSERT_TRUE(target.contains("classes")) << name;
        if (name != "specaaFilterIsotropic") continue;
        found = true;
        EXPECT_GT(target["classes"]["fp16"].get<double>(), 0.0);
        EXPECT_EQ(target["classes"]["fp32"].get<double>(), 0.0);
    }
    EXPECT_TRUE(found);
}

} // namespace
