// specaa trade, small: what must hold whatever the device. Low resolution, few samples and frames,
// validation on (any message fails the run with exit 1).
#include "common/process.hpp"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>

namespace {

using nlohmann::json;
using specaa::test::expectOneLineError;
using specaa::test::lineCount;
using specaa::test::readFile;
using specaa::test::runSpecaa;
using specaa::test::scratchDirectory;

constexpr int kUsageOrSetupError = 2;
constexpr int kSize = 32;
// Small enough for CI on two cores, large enough that the sparkle scene aliases.
const std::string kSmall = "trade --validation --scene sparkle --size 32 --reference-samples 64 --frames 8 --no-timing --no-progress --taa";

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

// The shadings of a filtered matrix on the two scenes where the whole GGX dims most (grazing
// light at the horizon; bumps a few pixels across in sparkle), one run shared by the tests below.
const json& shadingRun()
{
    static json report = [] {
        const auto dir = scratchDirectory("trade-shading-" + std::to_string(getpid()));
        auto result = runSpecaa("trade --validation --scene sparkle --scene horizon --size 64 --reference-samples 256 --frames 4 --no-timing "
                                "--no-progress --no-images --variant isotropic-jcgt --variant isotropic-jcgt-d-only --variant isotropic-jcgt-mixture "
                                "--variant anisotropic --variant anisotropic-d-only --json " +
                                (dir / "a.json").string());
        EXPECT_EQ(result.exitCode, 0) << result.err << result.out;
        return json::parse(readFile(dir / "a.json"), nullptr, false);
    }();
    return report;
}

TEST(Trade, DOnlyShadingBeatsTheWholeGgxAtGrazing)
{
    const json& report = shadingRun();
    ASSERT_TRUE(report.is_object());
    for (const json& scene : report["scenes"]) {
        for (const auto& [whole, dOnly] : {std::pair{"isotropic-jcgt", "isotropic-jcgt-d-only"}, std::pair{"anisotropic", "anisotropic-d-only"}}) {
            const double wholeBias = variantOf(scene, whole)["bias"], dOnlyBias = variantOf(scene, dOnly)["bias"];
            // Pixel for pixel the two share D, Fresnel and the diffuse term, and G2 at the
            // material's matrix is never below G2 at the wider filtered one (G2 falls as its
            // matrix grows): the D-only image is nowhere darker, so neither is its mean, up to the
            // fp32 rounding of the two shadings (a few ulp of each pixel, 1e-5 is far above).
            EXPECT_GE(dOnlyBias, wholeBias * (1.0 - 1e-5)) << scene["name"] << " " << dOnly;
            // And it is nearer the reference's mean: the whole GGX's masking of the widened lobe
            // is what darkens the grazing pixels.
            EXPECT_LT(std::abs(dOnlyBias - 1.0), std::abs(wholeBias - 1.0)) << scene["name"] << " " << dOnly;
        }
    }
}

TEST(Trade, MixtureLobeKeepsTheImageMeanOfTheReference)
{
    const json& report = shadingRun();
    ASSERT_TRUE(report.is_object());
    for (const json& scene : report["scenes"]) {
        const json& reference = scene["reference"];
        // The reference mean's own noise: one half's per-pixel RMSE over sqrt 2 for the full
        // estimate, over sqrt(pixels x frames) independent pixels, relative to the mean.
        const double meanNoise = double(reference["noiseLinear"]) / std::sqrt(2.0) / std::sqrt(64.0 * 64.0 * 4.0) / double(reference["meanLinear"]);
        const double mixtureBias = variantOf(scene, "isotropic-jcgt-mixture")["bias"];
        const double wholeBias = variantOf(scene, "isotropic-jcgt")["bias"];
        // The mixture keeps the lobe normalised and the material's own tail mass, so what a whole
        // GGX at the widened matrix loses into slopes the pixels do not have (its extra tail,
        // 1 - sqrt(det A / det A') of the lobe's mass at most) stays in the image. What it cannot
        // keep is the sparse-highlight term of one lobe standing for the pixel's slope
        // distribution; the bound is the study's own bias margin (the advice's 10%, the
        // definition of keeping the highlight) plus three times the reference mean's noise.
        EXPECT_LE(std::abs(mixtureBias - 1.0), 0.1 + 3.0 * meanNoise) << scene["name"];
        EXPECT_LT(std::abs(mixtureBias - 1.0), std::abs(wholeBias - 1.0)) << scene["name"];
    }
}

TEST(Trade, TaaReducesTheFlickerOfUnfilteredShadingInSparkle)
{
    // Each TAA frame keeps 90% of a history that has seen 16 warm-up frames of jittered samples:
    // the temporal standard deviation of an aliasing pixel must fall well below that of the
    // unresolved frames (for independent jitter samples, to about sqrt(0.1 / 1.9) = 0.23 of it).
    const json& report = smallRun();
    ASSERT_TRUE(report.is_object());
    const json& sparkle = report["scenes"][0];
    const json& unfiltered = variantOf(sparkle, "none");
    ASSERT_TRUE(unfiltered.contains("taa"));
    EXPECT_LT(double(unfiltered["taa"]["flicker"]), 0.5 * double(unfiltered["flicker"]));
    for (const char* id : {"isotropic-jcgt", "anisotropic", "ss2x2"}) EXPECT_TRUE(variantOf(sparkle, id).contains("taa")) << id;
    EXPECT_FALSE(variantOf(sparkle, "max-eigenvalue").contains("taa"));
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

TEST(Trade, VertexNormalPeersGiveAZeroKernelOnABumpyPlane)
{
    // Unity HDRP, Filament and Unreal 5 differentiate the interpolated vertex normal, which on a
    // plane is constant whatever its bumps: their dFdx/dFdy are exactly 0 and so is their kernel
    // (and, without a map, HDRP's texture variance and Filament's prefilter term: r = 1). What is
    // left is their engines' alpha -> roughness -> alpha round trip, a sqrt and a square, which
    // moves alpha2 by at most 2 ulp (2.4e-7 relative) and a tone-mapped pixel by less than 1e-6:
    // 1e-5 is ten times that, while any kernel on these bumps moves the RMSE by more than 1e-2
    // (isotropic-jcgt's row). Godot 4 and O3DE differentiate the bumped normal and must move it.
    const json& report = smallRun();
    ASSERT_TRUE(report.is_object());
    const json& sparkle = report["scenes"][0];
    const double unfiltered = variantOf(sparkle, "none")["rmseToneMapped"];
    for (const char* id : {"peer-unity-hdrp", "peer-filament", "peer-unreal"}) {
        EXPECT_NEAR(double(variantOf(sparkle, id)["rmseToneMapped"]), unfiltered, 1e-5) << id;
        EXPECT_NEAR(double(variantOf(sparkle, id)["flicker"]), double(variantOf(sparkle, "none")["flicker"]), 1e-5) << id;
    }
    for (const char* id : {"peer-godot4", "peer-o3de", "isotropic-jcgt"}) {
        EXPECT_GT(std::abs(double(variantOf(sparkle, id)["rmseToneMapped"]) - unfiltered), 1e-3) << id;
    }
}

// A normal-mapped plane seen from afar and the four-material scene, small; shared by the tests below.
const json& mapRun()
{
    static json report = [] {
        const auto dir = scratchDirectory("trade-maps-" + std::to_string(getpid()));
        auto result = runSpecaa("trade --validation --scene map-hammered-far --scene materials --size 32 --reference-samples 64 --frames 4"
                                " --no-timing --no-progress --no-images --json " +
                                (dir / "m.json").string());
        EXPECT_EQ(result.exitCode, 0) << result.err << result.out;
        return json::parse(readFile(dir / "m.json"), nullptr, false);
    }();
    return report;
}

TEST(Trade, MapVarianceIsWhatAMinifiedNormalMapNeeds)
{
    // At about 15 map texels per pixel the mip chain's average normal is much flatter than the
    // normals under the pixel: unfiltered shading is too bright and too sharp (bias ~2 at 64 px and
    // 256 spp), while the geometric kernel sees only the averaged normal's change between pixels.
    // The map's variance must bring both RMSE and bias closer to the reference than either.
    const json& report = mapRun();
    ASSERT_TRUE(report.is_object());
    const json& scene = report["scenes"][0];
    ASSERT_EQ(scene["name"], "map-hammered-far");
    EXPECT_TRUE(scene["normalMapped"].get<bool>());
    for (const char* mapped : {"map-variance", "map-and-geometric", "lean-anisotropic", "baked-roughness"}) {
        for (const char* other : {"none", "isotropic-jcgt"}) {
            EXPECT_LT(double(variantOf(scene, mapped)["rmseToneMapped"]), double(variantOf(scene, other)["rmseToneMapped"]))
                << mapped << " " << other;
            EXPECT_LT(std::abs(double(variantOf(scene, mapped)["bias"]) - 1.0), std::abs(double(variantOf(scene, other)["bias"]) - 1.0))
                << mapped << " " << other;
        }
    }
    // Unreal 5's kernel reads the vertex normal: zero on a normal-mapped plane (the bound as above).
    EXPECT_NEAR(double(variantOf(scene, "peer-unreal")["rmseToneMapped"]), double(variantOf(scene, "none")["rmseToneMapped"]), 1e-5);
}

TEST(Trade, EveryMaterialOfAStripedSceneIsAdvised)
{
    const json& report = mapRun();
    ASSERT_TRUE(report.is_object());
    const json& scene = report["scenes"][1];
    ASSERT_EQ(scene["name"], "materials");
    ASSERT_EQ(scene["materials"].size(), 4U);
    long pixels = 0;
    for (const json& m : scene["materials"]) {
        EXPECT_GT(m["pixels"].get<long>(), 0) << m["name"]; // every stripe is in view
        pixels += m["pixels"].get<long>();
        EXPECT_FALSE(m["advice"]["variant"].get<std::string>().empty()) << m["name"];
    }
    EXPECT_LE(pixels, long(kSize) * kSize);
    for (const json& v : scene["variants"]) EXPECT_EQ(v["materials"].size(), 4U) << v["id"];
}

TEST(Trade, AFlatNormalMapChangesNothing)
{
    // A map of (0, 0, 1) everywhere: every mip has r = 1 and zero slopes, so the map term is exactly
    // 0 and each map variant renders its geometric twin bit for bit.
    const auto dir = scratchDirectory("trade-flat-map-" + std::to_string(getpid()));
    {
        OIIO::ImageBuf flat(OIIO::ImageSpec(16, 16, 3, OIIO::TypeDesc::FLOAT));
        const float normal[3] = {0.0F, 0.0F, 1.0F};
        ASSERT_TRUE(OIIO::ImageBufAlgo::fill(flat, normal));
        ASSERT_TRUE(flat.write((dir / "flat.exr").string()));
    }
    std::ofstream(dir / "scene.json") << R"({"name": "flat-map", "camera": {"position": [0, -4, 3], "target": [0, 0, 0]},
        "light": {"direction": [0, 0.8, 0.6]}, "surface": {"shape": "plane", "perturbation": {"kind": "bumps", "amplitude": 0.006, "frequency": 40}},
        "material": {"alphaX": 0.03, "normalMap": {"file": "flat.exr", "tilesPerUnit": 2}}})";
    auto result = runSpecaa("trade --validation --no-progress --no-images --no-timing --size 16 --reference-samples 16 --frames 2 --scene " +
                            (dir / "scene.json").string() + " --json " + (dir / "f.json").string());
    ASSERT_EQ(result.exitCode, 0) << result.err << result.out;
    const json report = json::parse(readFile(dir / "f.json"), nullptr, false);
    ASSERT_TRUE(report.is_object());
    const json& scene = report["scenes"][0];
    for (const auto& [mapped, twin] :
         {std::pair{"map-variance", "none"}, {"map-and-geometric", "isotropic-jcgt"}, {"lean-anisotropic", "anisotropic"}}) {
        EXPECT_EQ(variantOf(scene, mapped)["rmseToneMapped"], variantOf(scene, twin)["rmseToneMapped"]) << mapped;
        EXPECT_EQ(variantOf(scene, mapped)["flicker"], variantOf(scene, twin)["flicker"]) << mapped;
    }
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
    // The EXR holds floats (of frame 0, as every image): its mean is the report's frame-0 reference
    // mean up to summation order.
    const auto stats = OIIO::ImageBufAlgo::computePixelStats(reference);
    const double mean = (stats.avg[0] + stats.avg[1] + stats.avg[2]) / 3.0;
    const double reported = report["scenes"][0]["reference"]["meanLinearFirstFrame"];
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
                            " --scene " +
                            (dir / "flat.json").string() + " --json " + (dir / "f.json").string());
    ASSERT_EQ(result.exitCode, 0) << result.err << result.out;
    const json report = json::parse(readFile(dir / "f.json"), nullptr, false);
    ASSERT_TRUE(report.is_object());
    const json& scene = report["scenes"][0];
    const json& unfiltered = variantOf(scene, "none");
    EXPECT_LT(double(unfiltered["rmseToneMapped"]), 1e-3);
    EXPECT_NEAR(double(unfiltered["bias"]), 1.0, 1e-3);
    for (const char* id : {"isotropic-jcgt", "isotropic-i3d", "max-eigenvalue", "sum-eigenvalues", "peer-unity-hdrp", "peer-filament", "peer-o3de"}) {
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
    expectSceneError(edited("\"alphaX\": 0.1", "\"alphaX\": 0.1, \"normalMap\": {\"builtin\": \"velvet\"}"),
                     "field material.normalMap.builtin: must be one of");
    expectSceneError(edited("\"alphaX\": 0.1", "\"alphaX\": 0.1, \"normalMap\": {\"builtin\": \"hammered\", \"green\": \"directx\"}"),
                     "field material.normalMap.green: applies to map files");
    expectSceneError(edited("\"alphaX\": 0.1", "\"alphaX\": 0.1, \"roughnessMap\": {\"builtin\": \"clearcoat-roughness-stripes\"}"),
                     "field material.roughnessMap: needs a normalMap");
    expectSceneError(edited("\"material\": {\"alphaX\": 0.1}", "\"materials\": []"), "field materials: must be an array of 1 to 4 materials");
    expectSceneError(edited("\"alphaX\": 0.1", "\"alphaX\": 0.1, \"normalMap\": {\"file\": \"missing-map.png\"}"), "missing-map.png");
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

// Issue: a device as a map file spun, outputs were checked after the run, duplicate keys and a
// number past double's range slipped through or surfaced as nlohmann's raw exception. Each ends in
// one line before the device starts (the run's timeout turns a hang into a failure here).
TEST(Trade, HostileScenesAndOutputsEndBeforeAnyDeviceWork)
{
    const auto dir = scratchDirectory("trade-hostile");
    auto sceneFile = [&](const std::string& name, const std::string& text) {
        std::ofstream(dir / name) << text;
        return (dir / name).string();
    };
    const std::string device = sceneFile("device.json", edited("\"alphaX\": 0.1", "\"alphaX\": 0.1, \"normalMap\": {\"file\": \"/dev/zero\"}"));
    for (const char* command : {"trade --no-timing --no-images --scene ", "bench --scene "}) {
        const auto result = runSpecaa(std::string(command) + device);
        expectOneLineError(result, "not a regular file");
    }
    expectOneLineError(runSpecaa("trade --scene " + sceneFile("twice.json", edited("\"alphaX\": 0.1", "\"alphaX\": 0.1, \"alphaX\": 0.2"))),
                       "field 'alphaX' appears twice");
    expectOneLineError(runSpecaa("trade --scene " + sceneFile("huge.json", edited("0.1", "1e400"))), "a number too large for a double");
    // Outputs: the report path, the folder and the plot's Python, before "specaa trade on ..." is printed.
    const auto json = runSpecaa("trade --scene sparkle --json /proc/specaa-no-such/report.json");
    expectOneLineError(json, "--json");
    EXPECT_TRUE(json.out.empty()) << json.out;
    std::ofstream(dir / "a-file") << "x";
    const auto output = runSpecaa("trade --scene sparkle --output " + (dir / "a-file").string());
    expectOneLineError(output, "is not a folder");
    EXPECT_TRUE(output.out.empty()) << output.out;
    const auto plot = runSpecaa("trade --scene sparkle --plot --output " + (dir / "out").string(), "SPECAA_PYTHON=/bin/false");
    expectOneLineError(plot, "--plot needs matplotlib");
    EXPECT_TRUE(plot.out.empty()) << plot.out;
    // A repeated scene, and a map variant no scene can run.
    expectOneLineError(runSpecaa("trade --scene sparkle --scene sparkle"), "named twice");
    expectOneLineError(runSpecaa("trade --scene sparkle --variant lean-anisotropic"), "runs on none of the scenes");
}

// A named variant that a scene leaves out is said; and an advice that is not within the margins
// never says it is (it printed "no variant within all three margins" and then "already within").
TEST(Trade, TheRunSaysWhatItLeavesOutAndNeverCallsOutsideWithin)
{
    const auto dir = scratchDirectory("trade-says");
    const auto result = runSpecaa("trade --validation --no-progress --no-images --no-timing --size 16 --reference-samples 16 --frames 2 "
                                  "--scene sparkle --scene map-hammered-far --variant lean-anisotropic --variant ss2x2 --margin 0 --json " +
                                  (dir / "report.json").string());
    ASSERT_EQ(result.exitCode, 0) << result.err;
    EXPECT_NE(result.out.find("variant lean-anisotropic is not run on sparkle (it reads a normal map"), std::string::npos) << result.out;
    const json report = json::parse(readFile(dir / "report.json"));
    for (const json& scene : report["scenes"]) {
        const std::string reason = scene["advice"]["reason"];
        if (reason.find("No variant is within all three margins") == std::string::npos) continue;
        EXPECT_EQ(reason.find("already within the margins"), std::string::npos) << reason;
        EXPECT_EQ(reason.find("is within the margins"), std::string::npos) << reason;
        EXPECT_EQ(reason.find("cheapest within the margins"), std::string::npos) << reason;
    }
}

// Issue: every figure is over all frames but only frame 0's images were written, so no figure could
// be checked from the files. With --frame-images the run writes each frame's linear EXR of the
// reference and each variant; RMSE (tone-mapped), bias and flicker are recomputed from them here
// by their definitions (docs/trade.md#metrics). Both sides compute in double from the same float
// pixels; OpenImageIO's compare may sum in float: 16 x 16 x 3 = 768 terms at 2^-24 each bound the
// relative difference by about 5e-5, so 1e-4 is allowed.
TEST(Trade, EveryFigureCanBeRecomputedFromTheFrameImages)
{
    const auto dir = scratchDirectory("trade-frame-images");
    constexpr int kFrames = 3, kSize = 16;
    const auto result = runSpecaa("trade --validation --no-progress --no-timing --size 16 --reference-samples 16 --frames 3 --scene sparkle "
                                  "--variant isotropic-jcgt --frame-images --output " +
                                  dir.string());
    ASSERT_EQ(result.exitCode, 0) << result.err;
    const json report = json::parse(readFile(dir / "trade.json"));
    const json& scene = report["scenes"][0];
    const double exposure = scene["exposure"];
    auto load = [&](const std::string& id, int frame) {
        char name[64];
        std::snprintf(name, sizeof name, "%s-f%03d.exr", id.c_str(), frame);
        OIIO::ImageBuf image((dir / "sparkle" / "frames" / name).string());
        std::vector<float> pixels(kSize * kSize * 3);
        EXPECT_TRUE(image.get_pixels(OIIO::ROI(0, kSize, 0, kSize, 0, 1, 0, 3), OIIO::TypeDesc::FLOAT, pixels.data())) << name;
        return pixels;
    };
    auto toneMap = [&](double x) { return x * exposure / (1.0 + x * exposure); };
    std::vector<std::vector<float>> reference;
    for (int f = 0; f < kFrames; ++f) reference.push_back(load("reference", f));
    ASSERT_GE(scene["variants"].size(), 2U);
    for (const json& variant : scene["variants"]) {
        const std::string id = variant["id"];
        double squaredError = 0, variantSum = 0, referenceSum = 0;
        std::vector<double> sum(kSize * kSize, 0.0), sumOfSquares(kSize * kSize, 0.0);
        for (int f = 0; f < kFrames; ++f) {
            const std::vector<float> pixels = load(id, f);
            double frameSquared = 0, frameMean = 0, referenceMean = 0;
            for (std::size_t i = 0; i < pixels.size(); ++i) {
                const double difference = toneMap(pixels[i]) - toneMap(reference[f][i]);
                frameSquared += difference * difference;
                frameMean += pixels[i];
                referenceMean += reference[f][i];
            }
            squaredError += frameSquared / double(pixels.size());
            variantSum += frameMean / double(pixels.size());
            referenceSum += referenceMean / double(pixels.size());
            for (std::size_t p = 0; p < sum.size(); ++p) {
                const double value = (toneMap(pixels[3 * p]) + toneMap(pixels[3 * p + 1]) + toneMap(pixels[3 * p + 2])) / 3.0;
                sum[p] += value;
                sumOfSquares[p] += value * value;
            }
        }
        double flicker = 0; // mean over pixels of the sample standard deviation over frames
        for (std::size_t p = 0; p < sum.size(); ++p) {
            const double mean = sum[p] / kFrames;
            flicker += std::sqrt(std::max(0.0, (sumOfSquares[p] - kFrames * mean * mean) / (kFrames - 1)));
        }
        flicker /= double(sum.size());
        const double rmse = std::sqrt(squaredError / kFrames), bias = variantSum / referenceSum;
        EXPECT_NEAR(rmse, variant["rmseToneMapped"].get<double>(), 1e-4 * rmse) << id;
        EXPECT_NEAR(bias, variant["bias"].get<double>(), 1e-4 * bias) << id;
        EXPECT_NEAR(flicker, variant["flicker"].get<double>(), 1e-4 * flicker + 1e-12) << id;
    }
}

} // namespace
