// specaa conform end to end on the default device (lavapipe in CI), validation layers on: it
// passes on the shipped headers and fails on headers with the bugs found in the wild.
#include "common/process.hpp"
#include "conform/fragment_check.hpp"
#include "catalogue/functions.hpp"
#include "conform/quad_check.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <map>

namespace {

using specaa::test::copyOfHeaders;
using specaa::test::readFile;
using specaa::test::runSpecaa;
using specaa::test::scratchDirectory;
using specaa::test::sharedBody;

// False (and a test failure) when `from` is not in the file: a stale mutant must not run the real headers.
bool replaceInFile(const std::filesystem::path& path, const std::string& from, const std::string& to)
{
    std::string text = readFile(path);
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from << " not in " << path;
    if (at == std::string::npos) return false;
    text.replace(at, from.size(), to);
    std::ofstream(path) << text;
    return true;
}

// The default run's cases (every function, language, precision and form, the extreme inputs, the
// fragment and quad passes) with an eighth of its random inputs per function: the default count's
// run is the README's main job, which CI runs whole in the fresh root (bootstrap.sh conform); here
// the suite's time is the budget, and the gate on 2^17 random inputs of each function still has to
// pass with no failure.
TEST(Conform, EveryCasePassesOnBothLanguagesWithValidation)
{
    const auto dir = scratchDirectory("conform-default");
    const auto result = runSpecaa("conform --validation --count 131072 --json " + (dir / "report.json").string());
    ASSERT_EQ(result.exitCode, 0) << result.out << result.err;
    EXPECT_NE(result.out.find("PASS: "), std::string::npos);
    const auto report = nlohmann::json::parse(readFile(dir / "report.json"));
    EXPECT_TRUE(report["passed"].get<bool>());
    EXPECT_TRUE(report["validationEnabled"].get<bool>());
    EXPECT_TRUE(report["validationMessages"].empty());
    EXPECT_FALSE(report["device"]["name"].get<std::string>().empty());
    std::map<std::string, int> casesPerVariant; // "glsl fp32", "hlsl fp16/preserve", ...
    int fragment = 0, quad = 0;
    bool sawOverflowCase = false;
    for (const auto& c : report["cases"]) {
        EXPECT_EQ(c["failures"].get<int>(), 0) << c["function"];
        if (c["kind"] == "fragment") {
            ++fragment;
            EXPECT_EQ(c["gatedInputs"].get<int>(), 64 * 64) << c["function"]; // every pixel drawn and gated
            continue;
        }
        if (c["kind"] == "quad") {
            ++quad;
            EXPECT_EQ(c["inputs"].get<int>(), 64 * 64) << c["function"]; // every lane of the dispatch
            // The NaN background lies in the bottom half only; every other lane is gated and in
            // contract (the tile pixel holds for the background too).
            const int gated = c["gatedInputs"].get<int>();
            EXPECT_EQ(gated, c["inContractInputs"].get<int>()) << c["function"];
            if (c["function"] == "specaaQuadTilePixel") {
                EXPECT_EQ(gated, 64 * 64);
            } else {
                EXPECT_GT(gated, 64 * 32) << c["function"];
                EXPECT_LT(gated, 64 * 64) << c["function"];
            }
            continue;
        }
        EXPECT_FALSE(c["unsupported"].get<bool>()) << "lavapipe supports SignedZeroInfNanPreserve";
        const bool preserve = c["signedZeroInfNanPreserve"].get<bool>();
        // --count (2^17) random inputs plus the extreme cases per function and language in fp32, a
        // quarter of it in fp16; the SignedZeroInfNanPreserve and relaxed-precision runs take 1/16.
        const bool reduced = preserve || c["precision"] == "relaxed";
        const std::uint64_t random = reduced ? (1ULL << 13) : (c["precision"] == "fp16" ? (1ULL << 15) : (1ULL << 17));
        EXPECT_EQ(c["inputs"].get<std::uint64_t>(), random + c["extremeInputs"].get<std::uint64_t>());
        EXPECT_GT(c["extremeInputs"].get<int>(), 10);
        EXPECT_EQ(c["extremeCases"].size(), c["extremeInputs"].get<std::size_t>());
        EXPECT_GT(c["inContractInputs"].get<std::uint64_t>(), random / 2) << c["function"];
        for (const auto& extreme : c["extremeCases"]) {
            EXPECT_TRUE(extreme["passed"].get<bool>()) << extreme["name"];
            if (extreme["name"].get<std::string>().find("=1e+19") != std::string::npos) sawOverflowCase = true;
        }
        ++casesPerVariant[c["language"].get<std::string>() + " " + c["precision"].get<std::string>() + (preserve ? "/preserve" : "")];
    }
    EXPECT_TRUE(sawOverflowCase);
    ASSERT_EQ(casesPerVariant.size(), 12U); // 2 languages x 3 precisions x with and without preserve
    for (const auto& [variant, count] : casesPerVariant) EXPECT_EQ(count, casesPerVariant.begin()->second) << variant;
    EXPECT_GE(casesPerVariant.begin()->second, 28);
    EXPECT_EQ(fragment, 2 * static_cast<int>(specaa::fragmentCaseCount())); // every form, in both languages
    EXPECT_EQ(quad, 2 * static_cast<int>(specaa::quadCaseCount()));         // every compute form and helper, both languages
}

TEST(Conform, WritesJunitWithOneTestcasePerCase)
{
    const auto dir = scratchDirectory("conform-junit");
    const auto result = runSpecaa("conform --count 256 --no-fragment --function specaaFilterIsotropic --junit " + (dir / "report.xml").string());
    ASSERT_EQ(result.exitCode, 0) << result.out << result.err;
    const std::string xml = readFile(dir / "report.xml");
    EXPECT_NE(xml.find("<testsuites name=\"specaa conform\" tests=\"13\" failures=\"0\""), std::string::npos) << xml;
    EXPECT_NE(xml.find("<testsuite name=\"specaa.hlsl.fp16/preserve\""), std::string::npos) << xml;
    EXPECT_NE(xml.find("name=\"specaaFilterIsotropic\""), std::string::npos);
}

TEST(Conform, CatchesTheColumnMajorTransposeInTheAnisotropicFilter)
{
    // D D^T instead of D^T D: the off-diagonal mixes the x and y derivatives the wrong way.
    const auto root = copyOfHeaders("mutant-transpose");
    // The body is shared, so both languages must fail, in every precision.
    ASSERT_TRUE(replaceInFile(sharedBody(root), "twoSigma2 * (deltaU.x * deltaU.y + deltaV.x * deltaV.y)",
                              "twoSigma2 * (deltaU.x * deltaV.x + deltaU.y * deltaV.y)"));
    const auto result = runSpecaa("conform --no-fragment --count 4096 --function specaaFilterAnisotropic --shader-root " + root.string());
    EXPECT_EQ(result.exitCode, 1) << result.out << result.err;
    for (const char* variant : {"glsl fp32", "glsl fp16", "hlsl fp32", "hlsl fp16"}) {
        EXPECT_NE(result.out.find(std::string("FAIL specaaFilterAnisotropic ") + variant), std::string::npos) << variant << "\n" << result.out;
    }
    EXPECT_NE(result.out.find("inputs failed"), std::string::npos);
}

TEST(Conform, CatchesAFactorTwoInTheIsotropicKernel)
{
    // The factor 2 some ports add to the average-eigenvalue kernel (coefficient 0.5 instead of 0.25).
    const auto root = copyOfHeaders("mutant-factor-two");
    ASSERT_TRUE(replaceInFile(sharedBody(root), "SPECAA_T variance = sigma2 * (", "SPECAA_T variance = SPECAA_T_TWO * sigma2 * ("));
    const auto result = runSpecaa("conform --no-fragment --count 4096 --function specaaFilterIsotropic --shader-root " + root.string());
    EXPECT_EQ(result.exitCode, 1) << result.out << result.err;
    EXPECT_NE(result.out.find("FAIL specaaFilterIsotropic glsl fp32"), std::string::npos) << result.out;
    EXPECT_NE(result.out.find("FAIL specaaFilterIsotropic hlsl fp32"), std::string::npos) << result.out;
}

TEST(Conform, CatchesAnUnnormalisedMatrixGgx)
{
    // D without its 1 / sqrt(det A): the shape is right, the integral is not (an NDF found
    // "normalised" by eye in the wild).
    const auto root = copyOfHeaders("mutant-ggx-normalisation");
    ASSERT_TRUE(replaceInFile(sharedBody(root), "(SPECAA_RSQRT(determinant) * lobe)", "lobe"));
    const auto result = runSpecaa("conform --no-fragment --count 4096 --function specaaGgxMatrixD --shader-root " + root.string());
    EXPECT_EQ(result.exitCode, 1) << result.out << result.err;
    EXPECT_NE(result.out.find("FAIL specaaGgxMatrixD glsl fp32"), std::string::npos) << result.out;
    EXPECT_NE(result.out.find("FAIL specaaGgxMatrixD hlsl fp32"), std::string::npos) << result.out;
}

TEST(Conform, CatchesAnEigenSplitThatTurnsTheWrongWay)
{
    // The rotation's sign flipped: the eigenvalues land on the wrong axes for any rotated matrix,
    // which a diagonal-only test would never see.
    const auto root = copyOfHeaders("mutant-eigen-sign");
    ASSERT_TRUE(replaceInFile(sharedBody(root), "orientation >= SPECAA_T_ZERO ? tanSize : tanNegative",
                              "orientation >= SPECAA_T_ZERO ? tanNegative : tanSize"));
    const auto result = runSpecaa("conform --no-fragment --count 4096 --function specaaEigenSplitAlpha2 --shader-root " + root.string());
    EXPECT_EQ(result.exitCode, 1) << result.out << result.err;
    EXPECT_NE(result.out.find("FAIL specaaEigenSplitAlpha2 hlsl fp32"), std::string::npos) << result.out;
    EXPECT_NE(result.out.find("FAIL specaaEigenSplitAlpha2 glsl fp32"), std::string::npos) << result.out;
}

TEST(Conform, CatchesAStableFilterThatDropsTheKernelDeterminant)
{
    // det P expanded without det K: right for parallel derivatives (rank-one K), wrong otherwise.
    const auto root = copyOfHeaders("mutant-stable-determinant");
    ASSERT_TRUE(replaceInFile(sharedBody(root), "oneMinusAlpha2X * (kernelXX + kernelDeterminant * oneMinusAlpha2Y)", "oneMinusAlpha2X * kernelXX"));
    const auto result = runSpecaa("conform --no-fragment --count 4096 --function specaaFilterAnisotropicStable --shader-root " + root.string());
    EXPECT_EQ(result.exitCode, 1) << result.out << result.err;
    EXPECT_NE(result.out.find("FAIL specaaFilterAnisotropicStable glsl fp32"), std::string::npos) << result.out;
}

TEST(Conform, CatchesAWrongDerivativeInAFragmentForm)
{
    // Godot once shipped dndv = dFdx(n): only the fragment pass can see such a typo.
    const auto root = copyOfHeaders("mutant-derivative");
    ASSERT_TRUE(replaceInFile(sharedBody(root, "specaa_fragment_body.h"),
                              "return specaaFilterIsotropic(alpha2, SPECAA_DDX(normalWS), SPECAA_DDY(normalWS), sigma2, kappa);",
                              "return specaaFilterIsotropic(alpha2, SPECAA_DDX(normalWS), SPECAA_DDX(normalWS), sigma2, kappa);"));
    const auto result = runSpecaa("conform --count 0 --shader-root " + root.string());
    EXPECT_EQ(result.exitCode, 1) << result.out << result.err;
    EXPECT_NE(result.out.find("FAIL specaaFilterIsotropicFragment glsl fragment"), std::string::npos) << result.out;
    EXPECT_NE(result.out.find("FAIL specaaFilterIsotropicFragment hlsl fragment"), std::string::npos) << result.out;
}

// The compute forms' mutants: each breaks one rule of specaa_compute_body.h, and the quad pass
// must fail that form in both languages. The shared body carries each rule once.
void expectQuadFailure(const std::string& name, const std::string& from, const std::string& to, const std::string& failingCase)
{
    const auto root = copyOfHeaders(name);
    ASSERT_TRUE(replaceInFile(sharedBody(root, "specaa_compute_body.h"), from, to));
    const auto result = runSpecaa("conform --count 0 --precision fp32 --no-preserve --shader-root " + root.string());
    EXPECT_EQ(result.exitCode, 1) << result.out << result.err;
    EXPECT_NE(result.out.find("FAIL " + failingCase + " glsl quad"), std::string::npos) << result.out;
    EXPECT_NE(result.out.find("FAIL " + failingCase + " hlsl quad"), std::string::npos) << result.out;
}

TEST(Conform, CatchesAQuadDifferenceOfTheWrongSign)
{
    // left minus right on the right lane: squared in the filters, so only the signed difference shows it.
    expectQuadFailure("mutant-quad-sign", "SPECAA_T towardRight = (SPECAA_QUAD_LANE & 1u) != 0u ? SPECAA_T(-1.0) : SPECAA_T(1.0);",
                      "SPECAA_T towardRight = SPECAA_T(1.0);", "specaaQuadDeltaX");
}

TEST(Conform, CatchesAQuadDifferenceAcrossTwoSurfaces)
{
    // The surface test dropped: differences across triangle edges, and the NaN background leaks in.
    expectQuadFailure("mutant-quad-surface",
                      "    SPECAA_T3 fallback = otherRowSame ? otherRowDelta : SPECAA_T3(0.0, 0.0, 0.0);\n    return rowSame ? rowDelta : fallback;",
                      "    return rowDelta;", "specaaFilterIsotropicCompute");
}

TEST(Conform, CatchesAQuadWithoutTheOtherRowFallback)
{
    // Zero where the lane's own pair straddles two surfaces but the other row does not: the L-shaped corners.
    expectQuadFailure("mutant-quad-fallback", "SPECAA_T3 fallback = otherRowSame ? otherRowDelta : SPECAA_T3(0.0, 0.0, 0.0);",
                      "SPECAA_T3 fallback = SPECAA_T3(0.0, 0.0, 0.0);", "specaaFilterIsotropicCompute");
}

// --compiler and --precise reach every pass, the fragment pass included: the report records, per
// pass and language, which compiler wrote the modules and how many carry NoContraction, read back
// from the SPIR-V each pass ran. Without --precise none does, so the count is the flag's doing.
std::map<std::string, nlohmann::json> compiledModulesOf(const std::string& options, const std::string& name)
{
    const auto dir = scratchDirectory(name);
    const auto result = runSpecaa("conform " + options + " --precision fp32 --no-preserve --count 0 --json " + (dir / "report.json").string());
    EXPECT_EQ(result.exitCode, 0) << result.out << result.err;
    if (result.exitCode != 0) return {};
    const auto report = nlohmann::json::parse(readFile(dir / "report.json"));
    std::map<std::string, nlohmann::json> byPass; // "fragment hlsl" -> its record
    for (const auto& record : report["compiledModules"]) {
        const std::string key = record["pass"].get<std::string>() + " " + record["language"].get<std::string>();
        EXPECT_EQ(byPass.count(key), 0U) << key << ": modules from two compilers";
        byPass[key] = record;
    }
    return byPass;
}

// The functions whose modules carry the header's own precise: those calling specaaDifferenceOfProducts.
int errorFreeProductFunctions()
{
    int count = 0;
    for (const specaa::FunctionSpec& spec : specaa::functionRegistry()) {
        count += spec.name.rfind("specaaGgxMatrix", 0) == 0;
    }
    return count;
}

TEST(Conform, CompilerAndPreciseReachTheComputeAndFragmentPasses)
{
    auto precise = compiledModulesOf("--compiler slang --precise", "conform-recipe-precise");
    auto plain = compiledModulesOf("--compiler slang", "conform-recipe-plain");
    for (const std::string pass : {"compute", "fragment", "quad"}) {
        for (const std::string language : {"glsl", "hlsl"}) {
            const std::string key = pass + " " + language;
            ASSERT_EQ(precise.count(key), 1U) << key << " missing";
            ASSERT_EQ(plain.count(key), 1U) << key << " missing";
            // GLSL always goes through glslang; --compiler picks the HLSL compiler.
            const std::string compiler = language == "hlsl" ? "slang" : "glslang";
            EXPECT_EQ(precise[key]["generator"], compiler) << key;
            EXPECT_EQ(plain[key]["generator"], compiler) << key;
            EXPECT_GT(precise[key]["withNoContraction"].get<int>(), 0) << key << ": --precise did not reach it";
            // Without --precise only the header's own precise remains: the error-free products of
            // the matrix GGX functions (one module each), which glslang keeps and Slang drops.
            const int headerPrecise = (pass == "compute" && language == "glsl") ? errorFreeProductFunctions() : 0;
            EXPECT_EQ(plain[key]["withNoContraction"].get<int>(), headerPrecise) << key << ": NoContraction without --precise";
        }
    }
    // The fragment pass compiles one module per language, and it has arithmetic to decorate.
    EXPECT_EQ(precise["fragment hlsl"]["withNoContraction"], 1);
    EXPECT_EQ(precise["fragment glsl"]["withNoContraction"], 1);
}

} // namespace
