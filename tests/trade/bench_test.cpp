// specaa bench, small: the compute pass against the fragment pass and the timing path on whatever
// device runs the tests (on lavapipe the times are ratios only, so only orderings that must hold
// on any device are asserted). Validation on: any message fails the run with exit 1.
#include "common/process.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <set>

namespace {

using nlohmann::json;
using specaa::test::readFile;
using specaa::test::runSpecaa;
using specaa::test::scratchDirectory;

constexpr int kUsageOrSetupError = 2;

const json& variantOf(const json& scene, const std::string& id)
{
    for (const json& v : scene["variants"]) {
        if (v["id"] == id) return v;
    }
    ADD_FAILURE() << "no variant " << id;
    static const json kNone;
    return kNone;
}

struct SmallBench {
    json report;
    std::string out;
};

// The small run.
const SmallBench& smallBench()
{
    static SmallBench bench = [] {
        const auto dir = scratchDirectory("bench-small-" + std::to_string(getpid()));
        auto result = runSpecaa("bench --validation --scene sparkle --scene brushed --size 128x128 --lights 1 --lights 4 --frames 5 --check-size 32 "
                                "--fp32-lanes 64 --clock-mhz 1000 --json " +
                                (dir / "bench.json").string());
        EXPECT_EQ(result.exitCode, 0) << result.err << result.out;
        return SmallBench{json::parse(readFile(dir / "bench.json"), nullptr, false), result.out};
    }();
    return bench;
}

// One test, one run: the run costs seconds of shader compilation on two cores.
TEST(Bench, SmallRunOnTheTestDevice)
{
    const json& report = smallBench().report;
    ASSERT_TRUE(report.is_object());
    const json& scene = report["scenes"][0];
    ASSERT_EQ(scene["name"], "sparkle");

    // The compute pass shades what the fragment pass shades. The bounds of harness/trade/bench.cpp
    // (kComputeRelativeTolerance, ...Fp16): the same expressions of the same inputs, rounding
    // apart; a wrong quad layout moves filtered pixels by 10% or more. Sparkle's plane fills the
    // view; brushed has a horizon with background above it, so some quads straddle the background
    // (their lanes have IDs of their own) and are left out of the comparison, not all.
    ASSERT_EQ(report["scenes"].size(), 2U);
    for (const json& checked : report["scenes"]) {
        for (const json& v : checked["variants"]) {
            const bool half = !v["fp32Twin"].get<std::string>().empty();
            EXPECT_LE(double(v["check"]["maxRelative"]), half ? 1e-2 : 1e-3) << checked["name"] << " " << v["id"];
            EXPECT_GT(int(v["check"]["comparedPixels"]), 32 * 32 / 8) << checked["name"] << " " << v["id"];
        }
    }
    const json& brushedNone = variantOf(report["scenes"][1], "none")["check"];
    EXPECT_LT(int(brushedNone["comparedPixels"]), int(brushedNone["pixels"])) << "brushed's horizon crosses no quad";

    // Every shipped filter is timed in both passes, and the bound's columns are printed when asked for.
    std::set<std::string> ids;
    for (const json& v : scene["variants"]) {
        ids.insert(v["id"]);
        ASSERT_EQ(v["timing"].size(), 1U) << v["id"];
        EXPECT_GT(double(v["timing"][0]["fragmentNs"]), 0.0) << v["id"];
        EXPECT_GT(double(v["timing"][0]["computeNs"]), 0.0) << v["id"];
    }
    // lavapipe has shaderFloat16, so the fp16 twins run there too.
    for (const char* id : {"none", "ss2x2", "isotropic-jcgt", "anisotropic", "anisotropic-stable", "axis-aligned-stable", "map-and-geometric",
                           "lean-anisotropic", "kaplanyan2016-deferred", "isotropic-jcgt-fp16", "anisotropic-fp16"}) {
        EXPECT_EQ(ids.count(id), 1U) << id;
    }
    EXPECT_NE(smallBench().out.find("compute / bound"), std::string::npos) << smallBench().out;

    // 2x2 supersampling shades four points per pixel where `none` shades one: on any device, CPU
    // included, it takes longer.
    const json& none = variantOf(scene, "none")["timing"][0];
    const json& ss = variantOf(scene, "ss2x2")["timing"][0];
    EXPECT_GT(double(ss["fragmentNs"]), double(none["fragmentNs"]));
    EXPECT_GT(double(ss["computeNs"]), double(none["computeNs"]));

    // Light counts are timed per pass (their ordering is left to the benchmark: on a shared CPU the
    // light loop's share of the pass is too small to order reliably). Each count has five shadings:
    // none, isotropic once per pixel, anisotropic once per light, and the two once-per-pixel
    // anisotropic forms for the dominant light.
    const json& lights = scene["lights"];
    ASSERT_EQ(lights.size(), 2U); // 1 and 4 lights
    EXPECT_EQ(lights[0]["lights"], 1);
    EXPECT_EQ(lights[1]["lights"], 4);
    for (const json& count : lights) {
        ASSERT_EQ(count["rows"].size(), 5U);
        for (const json& row : count["rows"]) {
            EXPECT_GT(double(row["fragmentNs"]), 0.0);
            EXPECT_GT(double(row["computeNs"]), 0.0);
            // Checked as the variant rows are: the compute pass shades the fragment pass's pixels
            // (the same bound, 1e-3 relative, harness/trade/bench.cpp).
            EXPECT_LE(row["checkMaxRelative"].get<double>(), 1e-3) << row;
        }
        EXPECT_EQ(count["rows"][2]["perLight"], true);
        EXPECT_EQ(double(count["rows"][2]["relativeRmseAgainstPerLight"]), 0.0); // the reference itself
    }
    // One light is the dominant light: filtering once per pixel for it is filtering per light, the
    // same shader arithmetic on the same direction (1e-6: a normalize of the same vector twice).
    EXPECT_LE(double(lights[0]["rows"][3]["relativeRmseAgainstPerLight"]), 1e-6);
    // With four lights on a 30-degree cone the dominant light's matrix is not each light's: the
    // once-per-pixel forms differ from the per-light filter, yet far less than no filtering does.
    const json& four = lights[1]["rows"];
    EXPECT_GT(double(four[3]["relativeRmseAgainstPerLight"]), 0.0);
    EXPECT_LT(double(four[3]["relativeRmseAgainstPerLight"]), double(four[0]["relativeRmseAgainstPerLight"]));
    EXPECT_LT(double(four[4]["relativeRmseAgainstPerLight"]), double(four[0]["relativeRmseAgainstPerLight"]));
}

TEST(Bench, BadOptionsAreOneLineAndExitTwo)
{
    for (const char* arguments : {"bench --size 10x10", "bench --size 3840", "bench --fp32-lanes 100", "bench --clock-mhz 1000", "bench --lights 0",
                                  "bench --lights 300", "bench --check-size 33", "bench --scene nowhere", "bench --frames 0"}) {
        auto result = runSpecaa(arguments);
        EXPECT_EQ(result.exitCode, kUsageOrSetupError) << arguments << ": " << result.err;
        EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << arguments << ": " << result.err;
    }
}

} // namespace
