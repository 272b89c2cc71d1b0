// specaa trade, small: what must hold whatever the device. Low resolution, few samples and frames,
// validation on (any message fails the run with exit 1).
#include "common/process.hpp"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>

namespace {

using nlohmann::json;
using specaa::test::lineCount;
using specaa::test::readFile;
using specaa::test::runSpecaa;
using specaa::test::scratchDirectory;

constexpr int kUsageOrSetupError = 2;
constexpr int kSize = 32;
// Small enough for CI on two cores, large enough that the sparkle scene aliases.
const std::string kSmall = "trade --validation --scene sparkle --size 32 --reference-samples 64 --frames 8 --no-timing --no-progress";

const json& variantOf(const json& scene, const std::string& id)
{
    for (const json& v : scene["variants"]) {
        if (v["id"] == id) return v;
    }
    ADD_FAILURE() << "no variant " << id;
    static const json kNone;
    return kNone;
}

// Where smallRun() writes: one folder per process, since ctest runs each test in its own process
// and in parallel.
std::filesystem::path smallRunDirectory() { return std::filesystem::path(SPECAA_TEST_TMP) / ("trade-small-" + std::to_string(getpid())); }

// One small run shared by the tests of this process (each run costs seconds on lavapipe).
const json& smallRun()
{
    static json report = [] {
        const auto dir = scratchDirectory(smallRunDirectory().filename().string());
        auto result = runSpecaa(kSmall + " --output " + (dir / "out").string() + " --json " + (dir / "a.json").string());
        EXPECT_EQ(result.exitCode, 0) << result.err << result.out;
        return json::parse(readFile(dir / "a.json"), nullptr, false);
    }();
    return report;
}

TEST(Trade, FilteringReducesFlickerInSparkle)
{
    const json& report = smallRun();
    ASSERT_TRUE(report.is_object());
    const json& sparkle = report["scenes"][0];
    ASSERT_EQ(sparkle["name"], "sparkle");
    const double unfiltered = variantOf(sparkle, "none")["flicker"];
    EXPECT_GT(unfiltered, 0.0); // the camera moves, so an aliasing image must change
    // The isotropic normal-based kernels only widen the lobe where the normal varies across the
    // quad, which is everywhere in this scene: each must flicker less than unfiltered shading.
    for (const char* id : {"isotropic-jcgt", "isotropic-i3d", "max-eigenvalue", "sum-eigenvalues", "kaplanyan2016-deferred"}) {
        const double filtered = variantOf(sparkle, id)["flicker"];
        EXPECT_LT(filtered, unfiltered) << id;
    }
}

TEST(Trade, EigenSplitShadesAsTheMatrixGgx)
{
    // anisotropic-stable-split shades the stable filter's matrix through specaaEigenSplitAlpha2 and
    // the turned frame instead of the matrix GGX; by the split's contract (A reproduced to rounding)
    // the images differ only by fp32 rounding, ~1e-6 relative per pixel, which moves a tone-mapped
    // RMSE or flicker of ~0.04 by ~1e-7. 1e-4 is a tenth of the smallest gap that separates two
    // filters' rows in the built-in tables, so a wrong angle or a swapped axis fails it.
    const json& report = smallRun();
    ASSERT_TRUE(report.is_object());
    const json& sparkle = report["scenes"][0];
    const json& matrix = variantOf(sparkle, "anisotropic-stable");
    const json& split = variantOf(sparkle, "anisotropic-stable-split");
    EXPECT_NEAR(double(split["rmseToneMapped"]), double(matrix["rmseToneMapped"]), 1e-4);
    EXPECT_NEAR(double(split["flicker"]), double(matrix["flicker"]), 1e-4);
    EXPECT_NEAR(double(split["bias"]), double(matrix["bias"]), 1e-4);
}

TEST(Trade, TwoRunsGiveIdenticalNumbers)
{
    const json& first = smallRun();
    const auto dir = scratchDirectory("trade-repeat-" + std::to_string(getpid()));
    auto result = runSpecaa(kSmall + " --no-images --json " + (dir / "b.json").string());
    ASSERT_EQ(result.exitCode, 0) << result.err;
    const json second = json::parse(readFile(dir / "b.json"), nullptr, false);
    // Untimed, so every number is a function of the scene and the device alone.
    EXPECT_EQ(first["scenes"], second["scenes"]);
}

TEST(Trade, WrittenImagesReadBack)
{
    const json& report = smallRun();
    ASSERT_TRUE(report.is_object());
    const auto dir = smallRunDirectory() / "out" / "sparkle";
    OIIO::ImageBuf reference((dir / "reference.exr").string());
    ASSERT_TRUE(reference.read()) << reference.geterror();
    EXPECT_EQ(reference.spec().width, kSize);
    EXPECT_EQ(reference.spec().height, kSize);
    EXPECT_EQ(reference.spec().nchannels, 3);
    // The EXR holds floats: its mean is the report's reference mean up to summation order.
    const auto stats = OIIO::ImageBufAlgo::computePixelStats(reference);
    const double mean = (stats.avg[0] + stats.avg[1] + stats.avg[2]) / 3.0;
    const double reported = report["scenes"][0]["reference"]["meanLinear"];
    EXPECT_NEAR(mean, reported, 1e-5 * std::abs(reported));
    for (const char* name : {"reference.png", "none.png", "isotropic-jcgt.exr", "isotropic-jcgt.png", "isotropic-jcgt-error.png"}) {
        OIIO::ImageBuf image((dir / name).string());
        ASSERT_TRUE(image.read()) << name << ": " << image.geterror();
        EXPECT_EQ(image.spec().width, kSize) << name;
        EXPECT_EQ(image.spec().height, kSize) << name;
    }
}

TEST(Trade, ReferenceAgreesWhereNothingAliases)
{
    // A flat rough plane: the normal is constant, so every normal-based kernel returns alpha2
    // unchanged (zero derivatives give the input back exactly) and must render the unfiltered
    // image bit for bit; and the shading is smooth at the pixel scale, so the Gaussian-filtered
    // reference differs from point sampling only by the blur of a slowly varying image: far below
    // the tone-mapped 0.01 that separates the variants in the built-in scenes.
    const auto dir = scratchDirectory("trade-flat-" + std::to_string(getpid()));
    std::ofstream(dir / "flat.json") << R"({"name": "flat", "camera": {"position": [0, -1, 4], "target": [0, 0, 0]},
        "light": {"direction": [0, 0.3, 1]}, "surface": {"shape": "plane"}, "material": {"alphaX": 0.5, "diffuse": 0.2}})";
    auto result = runSpecaa("trade --validation --no-progress --no-images --no-timing --size 32 --reference-samples 64 --frames 2"
                            " --scene " + (dir / "flat.json").string() + " --json " + (dir / "f.json").string());
    ASSERT_EQ(result.exitCode, 0) << result.err << result.out;
    const json report = json::parse(readFile(dir / "f.json"), nullptr, false);
    ASSERT_TRUE(report.is_object());
    const json& scene = report["scenes"][0];
    const json& unfiltered = variantOf(scene, "none");
    EXPECT_LT(double(unfiltered["rmseToneMapped"]), 1e-3);
    EXPECT_NEAR(double(unfiltered["bias"]), 1.0, 1e-3);
    for (const char* id : {"isotropic-jcgt", "isotropic-i3d", "max-eigenvalue", "sum-eigenvalues", "peer-unity-hdrp", "peer-filament",
                           "peer-o3de"}) {
        EXPECT_EQ(variantOf(scene, id)["rmseToneMapped"], unfiltered["rmseToneMapped"]) << id;
        EXPECT_EQ(variantOf(scene, id)["rmseLinear"], unfiltered["rmseLinear"]) << id;
    }
}

TEST(Trade, TimingPathRunsUnderValidation)
{
    // Timestamps, the RGBA16F timing target and a non-square size, under the validation layers.
    const auto dir = scratchDirectory("trade-timing");
    auto result = runSpecaa("trade --validation --no-progress --no-images --scene brushed --size 16 --reference-samples 4 --frames 2"
                            " --timing-frames 3 --timing-size 64x32 --timing-size 32x48 --json " +
                            (dir / "t.json").string());
    ASSERT_EQ(result.exitCode, 0) << result.err << result.out;
    const json report = json::parse(readFile(dir / "t.json"), nullptr, false);
    ASSERT_TRUE(report.is_object());
    for (const json& v : report["scenes"][0]["variants"]) {
        ASSERT_EQ(v["timing"].size(), 2U) << v["id"];
        EXPECT_EQ(v["timing"][0]["width"], 64);
        EXPECT_EQ(v["timing"][1]["height"], 48);
        for (const json& t : v["timing"]) {
            const double ns = t["medianNs"], ratio = t["ratio"];
            EXPECT_GT(ns, 0.0) << v["id"]; // a pass that shades pixels takes time
            EXPECT_TRUE(std::isfinite(ratio) && ratio > 0.0) << v["id"];
            if (v["id"] == "none") {
                EXPECT_EQ(ratio, 1.0); // the baseline is its own unit
            }
        }
    }
}

void expectSceneError(const std::string& text, const std::string& expected)
{
    const auto dir = scratchDirectory("trade-bad-scene-" + std::to_string(getpid()));
    std::ofstream(dir / "scene.json") << text;
    const auto result = runSpecaa("trade --no-progress --scene " + (dir / "scene.json").string());
    EXPECT_EQ(result.exitCode, kUsageOrSetupError) << result.err;
    EXPECT_EQ(lineCount(result.err), 1) << result.err;
    EXPECT_LT(result.err.size(), 300U) << "an error must not echo unbounded input";
    EXPECT_NE(result.err.find(expected), std::string::npos) << result.err;
}

const std::string kValidScene = R"({"camera": {"position": [0, -4, 3], "target": [0, 0, 0]}, "light": {"direction": [0, 1, 1]},
    "surface": {"shape": "plane"}, "material": {"alphaX": 0.1}})";

// kValidScene with its first `from` replaced by `to`, built by appending (GCC 12 warns falsely,
// -Wrestrict, on std::string::replace with a literal here).
std::string edited(const std::string& from, const std::string& to)
{
    const std::size_t at = kValidScene.find(from);
    std::string result(kValidScene, 0, at);
    result.append(to);
    result.append(kValidScene, at + from.size(), std::string::npos);
    return result;
}

TEST(Trade, MalformedSceneFailsWithOneLine)
{
    expectSceneError("{\"camera\": ", "not valid JSON");
    expectSceneError(R"({"light": {"direction": [0, 1, 1]}, "surface": {"shape": "plane"}, "material": {"alphaX": 0.1}})",
                     "field camera: is required");
    expectSceneError(edited("0.1", "7"), "field material.alphaX: must be a number in [0.001, 1]");
    expectSceneError(edited("\"shape\"", "\"colour\": 1, \"shape\""), "unknown field surface.colour");
    expectSceneError(edited("plane", "torus"), "field surface.shape: must be one of plane, sphere");
    // A long value is never echoed back.
    std::string longField = "{\"name\": \"";
    longField.append(5000, 'x');
    longField.append("\", ");
    expectSceneError(edited("{", longField), "field name: must be at most 40 characters");
}

TEST(Trade, BadOptionsFailWithOneLine)
{
    auto result = runSpecaa("trade --reference-samples 1000");
    EXPECT_EQ(result.exitCode, kUsageOrSetupError);
    EXPECT_NE(result.err.find("--reference-samples"), std::string::npos) << result.err;
    EXPECT_EQ(lineCount(result.err), 1) << result.err;
    result = runSpecaa("trade --scene no-such-scene");
    EXPECT_EQ(result.exitCode, kUsageOrSetupError);
    EXPECT_NE(result.err.find("not a built-in scene"), std::string::npos) << result.err;
    result = runSpecaa("trade --timing-size 99999x2");
    EXPECT_EQ(result.exitCode, kUsageOrSetupError);
    EXPECT_NE(result.err.find("--timing-size"), std::string::npos) << result.err;
}

} // namespace
