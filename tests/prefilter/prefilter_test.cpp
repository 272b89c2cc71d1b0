// specaa prefilter: the round trip file -> normals -> mip chain on a map of known slope
// distribution, in 8-bit, 16-bit and float; a flat map adds exactly 0; the green conventions; the
// two-channel map; the command's outputs and its bad inputs (exit 2, one line).
#include "common/process.hpp"

#include "prefilter/prefilter.hpp"
#include "specaa/model.hpp"

#include <OpenImageIO/imageio.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <cstdint>
#include <fstream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace specaa::prefilter;
using specaa::test::expectOneLineError;
using specaa::test::runSpecaa;
using specaa::test::scratchDirectory;
namespace model = specaa::model;

enum class Storage { Unorm8, Unorm16, Float };

// Writes `values` (channels per texel, decoded values: normals in [-1, 1]) as 8- or 16-bit unorm
// (code = round((v + 1) / 2 (2^n - 1))) or as float; `raw` writes the values as they are.
void writeImage(const std::filesystem::path& path, int width, int height, int channels, const std::vector<double>& values, Storage storage,
                bool raw = false)
{
    auto out = OIIO::ImageOutput::create(path.string());
    ASSERT_TRUE(out) << OIIO::geterror();
    const OIIO::TypeDesc type = storage == Storage::Unorm8    ? OIIO::TypeDesc::UINT8
                                : storage == Storage::Unorm16 ? OIIO::TypeDesc::UINT16
                                                              : OIIO::TypeDesc::FLOAT;
    OIIO::ImageSpec spec(width, height, channels, type);
    ASSERT_TRUE(out->open(path.string(), spec)) << out->geterror();
    bool ok = false;
    if (storage == Storage::Float) {
        std::vector<float> data(values.begin(), values.end());
        ok = out->write_image(OIIO::TypeDesc::FLOAT, data.data());
    } else {
        const double maxCode = storage == Storage::Unorm8 ? 255.0 : 65535.0;
        std::vector<std::uint16_t> codes(values.size());
        for (std::size_t i = 0; i < values.size(); ++i)
            codes[i] = static_cast<std::uint16_t>(std::lround((raw ? values[i] : (values[i] + 1.0) / 2.0) * maxCode));
        if (storage == Storage::Unorm8) {
            std::vector<std::uint8_t> bytes(codes.begin(), codes.end());
            ok = out->write_image(OIIO::TypeDesc::UINT8, bytes.data());
        } else {
            ok = out->write_image(OIIO::TypeDesc::UINT16, codes.data());
        }
    }
    ASSERT_TRUE(ok && out->close()) << out->geterror();
}

// The sinusoid: slopes b = (a cos(2 pi (i + 1/2) / P), a cos(2 pi (j + 1/2) / P)), n = normalize(b, 1)
// (so b = n.xy / n.z). Over whole periods (any block of P/2 texels or more, P/2 a power of two: the
// samples come in +- pairs) the sample mean of cos is 0, of cos^2 1/2, of cos^4 3/8 (P > 4), and x
// and y are independent over the grid: slope variance s^2 = a^2 / 2 per axis, covariance 0.
constexpr int kSide = 256;
constexpr int kPeriod = 16;
constexpr double kAmplitude = 0.25;
constexpr double kSlopeVariance = kAmplitude * kAmplitude / 2.0; // s^2 = 1/32
constexpr int kFirstWholeLevel = 3;                              // 2^3 = P / 2 texels per block side

std::vector<double> sinusoidNormals(int channels = 3)
{
    std::vector<double> values;
    for (int j = 0; j < kSide; ++j) {
        for (int i = 0; i < kSide; ++i) {
            const double bx = kAmplitude * std::cos(2.0 * std::numbers::pi * (i + 0.5) / kPeriod);
            const double by = kAmplitude * std::cos(2.0 * std::numbers::pi * (j + 0.5) / kPeriod);
            const double length = std::sqrt(1.0 + bx * bx + by * by);
            values.push_back(bx / length);
            values.push_back(by / length);
            if (channels == 3) values.push_back(1.0 / length);
        }
    }
    return values;
}

const char* extension(Storage storage) { return storage == Storage::Float ? ".exr" : ".png"; }

// The largest error of one decoded component, q: half a code step for unorm; for float the file's
// rounding and the load's (normalise, round, at most two float steps up so the length is >= 1):
// 4 float steps of a component below 1.
double componentError(Storage storage)
{
    switch (storage) {
    case Storage::Unorm8:
        return 1.0 / 255.0;
    case Storage::Unorm16:
        return 1.0 / 65535.0;
    case Storage::Float:
        break;
    }
    return 4.0 * 0x1p-24;
}

class RoundTrip : public ::testing::TestWithParam<Storage> {};

TEST_P(RoundTrip, CoarseMipsRecoverTheKnownSlopeVariance)
{
    const Storage storage = GetParam();
    const auto dir = scratchDirectory("prefilter-round-trip-" + std::to_string(static_cast<int>(storage)));
    const auto file = dir / (std::string("sinusoid") + extension(storage));
    writeImage(file, kSide, kSide, 3, sinusoidNormals(), storage);
    const std::vector<MipLevel> chain = buildMipChain(loadNormalMap(file, GreenConvention::OpenGL));
    ASSERT_EQ(chain.size(), 9U); // 256 .. 1

    const double s2 = kSlopeVariance, s = std::sqrt(s2);
    const double q = componentError(storage);
    // LEAN. A decoded texel is n + e, |e_c| <= q, and b' = (x + ex) / (z + ez) (the load's
    // normalisation leaves the ratio alone), so |b' - b| <= q (1 + |bx|) / (z - q) <= beta with
    // |bx| <= a and z >= 1 / sqrt(1 + 2 a^2). Then |Var b' - Var b| <= 2 s beta + beta^2 (Cauchy-
    // Schwarz), the same for the covariance (Var b = s^2, Cov = 0), and alpha2 = 2 Var; storing the
    // moments as floats adds a few steps of a^2: 8 * 2^-24 a^2.
    const double zMin = 1.0 / std::sqrt(1.0 + 2.0 * kAmplitude * kAmplitude);
    const double qLoad = q + 4.0 * 0x1p-24; // and the load's rounding of the unit normal (componentError's float case)
    const double beta = qLoad * (1.0 + kAmplitude) / (zMin - qLoad);
    const double leanTolerance = 2.0 * (2.0 * s * beta + beta * beta) + 8.0 * 0x1p-24 * kAmplitude * kAmplitude;
    // vMF. Ideally r = E[(1 + u)^-1/2], u = |b|^2, and 1 - u/2 <= (1 + u)^-1/2 <= 1 - u/2 + 3u^2/8 with
    // E[u] = 2 s^2, E[u^2] = 5 s^4 give d = 1 - r in [s^2 - 15 s^4 / 8, s^2]; the term f(d) =
    // d (2 - d) / (1 - 1.5 d^2 + 0.5 d^3) lies in [2d - d^2, 2d] for d < 1/3, so in
    // [2 s^2 - 4.75 s^4, 2 s^2]: the vMF fit's own error on this map. Quantisation moves each unit
    // normal by at most delta = 1.01 sqrt(3) q (the angle to n + e, |e| <= sqrt(3) q); with m = r z
    // the ideal mean and v = E[n' - n], |r' - r| <= |v.z| + |v_perp|^2 / (2 (r + v.z)), where
    // |v.z| <= sin(theta_max) delta + delta^2 / 2 (n . (n' - n) = -|n' - n|^2 / 2, and z's part
    // across n has length sin(theta) <= sqrt(2) a / sqrt(1 + 2 a^2)) and r + v.z > 0.9: at most
    // sin(theta_max) delta + 1.1 delta^2. |df/dd| <= 2.12 for d <= 0.1 ((N'D - N D') / D^2 with
    // N = d (2 - d), D = 1 - 1.5 d^2 + 0.5 d^3 >= 0.985).
    const double delta = 1.01 * std::sqrt(3.0) * q;
    const double sinThetaMax = std::sqrt(2.0) * kAmplitude / std::sqrt(1.0 + 2.0 * kAmplitude * kAmplitude);
    // + 1e-6: the float rounding of the stored averages and of level 0 (r moves by about 1e-7).
    const double vmfQuantisation = 2.12 * (sinThetaMax * delta + 1.1 * delta * delta) + 1e-6;
    const double vmfLow = 2.0 * s2 - 4.75 * s2 * s2 - vmfQuantisation;
    const double vmfHigh = 2.0 * s2 + vmfQuantisation;

    for (std::size_t k = kFirstWholeLevel; k < chain.size(); ++k) {
        const MipLevel& level = chain[k];
        const std::size_t texels = static_cast<std::size_t>(level.width) * level.height;
        for (std::size_t t = 0; t < texels; ++t) {
            const model::Mat2<double> lean = model::normalMapCovarianceAlpha2(
                model::Vec2<double>(level.meanSlope[t * 2], level.meanSlope[t * 2 + 1]),
                model::Vec3<double>(level.secondMoments[t * 3], level.secondMoments[t * 3 + 1], level.secondMoments[t * 3 + 2]));
            ASSERT_NEAR(lean[0][0], 2.0 * s2, leanTolerance) << "level " << k << " texel " << t;
            ASSERT_NEAR(lean[1][1], 2.0 * s2, leanTolerance) << "level " << k << " texel " << t;
            ASSERT_NEAR(lean[0][1], 0.0, leanTolerance) << "level " << k << " texel " << t;
            const double x = level.averageNormal[t * 3], y = level.averageNormal[t * 3 + 1], z = level.averageNormal[t * 3 + 2];
            const double vmf = model::normalMapVarianceAlpha2(std::sqrt(x * x + y * y + z * z));
            ASSERT_GE(vmf, vmfLow) << "level " << k << " texel " << t;
            ASSERT_LE(vmf, vmfHigh) << "level " << k << " texel " << t;
        }
    }
    // The finest level carries no spread: every texel is one unit normal.
    const double x = chain[0].averageNormal[0], y = chain[0].averageNormal[1], z = chain[0].averageNormal[2];
    EXPECT_EQ(model::normalMapVarianceAlpha2(std::sqrt(x * x + y * y + z * z)), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Storages, RoundTrip, ::testing::Values(Storage::Unorm8, Storage::Unorm16, Storage::Float),
                         [](const ::testing::TestParamInfo<Storage>& info) {
                             return info.param == Storage::Unorm8 ? "Unorm8" : info.param == Storage::Unorm16 ? "Unorm16" : "Float";
                         });

// A flat map: every texel the same normal (the 8- and 16-bit codes of (0, 0, 1) decode slightly
// tilted, which is still flat). At every level the vMF term is exactly 0, the LEAN matrix an fp32
// shader computes is exactly 0, and the baked roughness is the base's.
TEST(Prefilter, FlatMapAddsExactlyZeroAtEveryLevel)
{
    const auto dir = scratchDirectory("prefilter-flat");
    const std::vector<std::vector<double>> normals{{0.0, 0.0, 1.0}, {0.3, -0.2, std::sqrt(1.0 - 0.09 - 0.04)}};
    int index = 0;
    for (const auto& normal : normals) {
        for (Storage storage : {Storage::Unorm8, Storage::Unorm16, Storage::Float}) {
            std::vector<double> values;
            for (int t = 0; t < 64 * 32; ++t) values.insert(values.end(), normal.begin(), normal.end());
            const auto file = dir / ("flat" + std::to_string(index++) + extension(storage));
            writeImage(file, 64, 32, 3, values, storage);
            const auto chain = buildMipChain(loadNormalMap(file, GreenConvention::OpenGL));
            ASSERT_EQ(chain.size(), 7U); // 64x32 .. 2x1, 1x1
            const auto baked = bakeRoughness(chain, 0.25);
            for (std::size_t k = 0; k < chain.size(); ++k) {
                const MipLevel& level = chain[k];
                for (std::size_t t = 0; t < static_cast<std::size_t>(level.width) * level.height; ++t) {
                    const double x = level.averageNormal[t * 3], y = level.averageNormal[t * 3 + 1], z = level.averageNormal[t * 3 + 2];
                    ASSERT_EQ(model::normalMapVarianceAlpha2(std::sqrt(x * x + y * y + z * z)), 0.0) << file << " level " << k;
                    const model::Mat2<float> lean = model::normalMapCovarianceAlpha2(
                        model::Vec2<float>(level.meanSlope[t * 2], level.meanSlope[t * 2 + 1]),
                        model::Vec3<float>(level.secondMoments[t * 3], level.secondMoments[t * 3 + 1], level.secondMoments[t * 3 + 2]));
                    ASSERT_EQ(lean[0][0], 0.0F) << file << " level " << k;
                    ASSERT_EQ(lean[0][1], 0.0F) << file << " level " << k;
                    ASSERT_EQ(lean[1][1], 0.0F) << file << " level " << k;
                    ASSERT_EQ(baked[k][t], 0.5F) << file << " level " << k; // sqrt(alpha) of alpha 0.25, exactly
                }
            }
        }
    }
}

TEST(Prefilter, RoughnessMapBaseIsKeptOnAFlatMapAndRaisedByASpread)
{
    const auto dir = scratchDirectory("prefilter-roughness-map");
    std::vector<double> flat, roughness;
    for (int t = 0; t < 16 * 16; ++t) {
        flat.insert(flat.end(), {0.0, 0.0, 1.0});
        roughness.push_back(0.44);
    }
    writeImage(dir / "flat.exr", 16, 16, 3, flat, Storage::Float);
    writeImage(dir / "roughness.exr", 16, 16, 1, roughness, Storage::Float);
    const RoughnessMap base = loadRoughnessMap(dir / "roughness.exr");
    const auto flatBaked = bakeRoughness(buildMipChain(loadNormalMap(dir / "flat.exr", GreenConvention::OpenGL)), base);
    for (const auto& level : flatBaked) {
        for (float value : level) ASSERT_EQ(value, 0.44F);
    }
    // The sinusoid's coarse levels: alpha2' = 0.44^4 + f, f the vMF term of the level.
    writeImage(dir / "sinusoid.exr", kSide, kSide, 3, sinusoidNormals(), Storage::Float);
    const auto chain = buildMipChain(loadNormalMap(dir / "sinusoid.exr", GreenConvention::OpenGL));
    std::vector<double> wide(kSide * kSide, 0.44);
    writeImage(dir / "roughness-wide.exr", kSide, kSide, 1, wide, Storage::Float);
    const auto baked = bakeRoughness(chain, loadRoughnessMap(dir / "roughness-wide.exr"));
    const MipLevel& last = chain.back();
    const double r = std::sqrt(last.averageNormal[0] * static_cast<double>(last.averageNormal[0]) +
                               last.averageNormal[1] * static_cast<double>(last.averageNormal[1]) +
                               last.averageNormal[2] * static_cast<double>(last.averageNormal[2]));
    const double base4 = std::pow(static_cast<double>(0.44F), 4.0);
    // One float rounding of the result (and of the double operations before it, far below).
    EXPECT_NEAR(baked.back()[0], std::pow(base4 + model::normalMapVarianceAlpha2(r), 0.25), 0x1p-24);
    EXPECT_GT(baked.back()[0], 0.44F + 0.02F); // f ~ 2 s^2 = 0.0625 raises 0.44 to about 0.54
}

TEST(Prefilter, DirectXGreenFlipsTheYSlope)
{
    const auto dir = scratchDirectory("prefilter-green");
    // The sinusoid tilted in y, so the mean slope is not 0 and its sign shows.
    std::vector<double> values = sinusoidNormals();
    for (std::size_t t = 0; t < values.size(); t += 3) {
        values[t + 1] += 0.1 * values[t + 2];
        const double length = std::sqrt(values[t] * values[t] + values[t + 1] * values[t + 1] + values[t + 2] * values[t + 2]);
        for (int c = 0; c < 3; ++c) values[t + c] /= length;
    }
    writeImage(dir / "tilted.png", kSide, kSide, 3, values, Storage::Unorm16);
    const auto openGL = buildMipChain(loadNormalMap(dir / "tilted.png", GreenConvention::OpenGL));
    const auto directX = buildMipChain(loadNormalMap(dir / "tilted.png", GreenConvention::DirectX));
    ASSERT_EQ(openGL.size(), directX.size());
    EXPECT_GT(openGL.back().meanSlope[1], 0.05F);
    for (std::size_t k = 0; k < openGL.size(); ++k) {
        const MipLevel& a = openGL[k];
        const MipLevel& b = directX[k];
        // Negation is exact and the load treats +y and -y alike, so the levels mirror exactly.
        for (std::size_t t = 0; t < static_cast<std::size_t>(a.width) * a.height; ++t) {
            ASSERT_EQ(b.averageNormal[t * 3], a.averageNormal[t * 3]);
            ASSERT_EQ(b.averageNormal[t * 3 + 1], -a.averageNormal[t * 3 + 1]);
            ASSERT_EQ(b.meanSlope[t * 2], a.meanSlope[t * 2]);
            ASSERT_EQ(b.meanSlope[t * 2 + 1], -a.meanSlope[t * 2 + 1]);
            ASSERT_EQ(b.secondMoments[t * 3], a.secondMoments[t * 3]);
            ASSERT_EQ(b.secondMoments[t * 3 + 1], -a.secondMoments[t * 3 + 1]);
            ASSERT_EQ(b.secondMoments[t * 3 + 2], a.secondMoments[t * 3 + 2]);
        }
    }
}

TEST(Prefilter, TwoChannelMapReconstructsZ)
{
    const auto dir = scratchDirectory("prefilter-two-channel");
    writeImage(dir / "xyz.exr", kSide, kSide, 3, sinusoidNormals(3), Storage::Float);
    writeImage(dir / "xy.exr", kSide, kSide, 2, sinusoidNormals(2), Storage::Float);
    const NormalMap xyz = loadNormalMap(dir / "xyz.exr", GreenConvention::OpenGL);
    const NormalMap xy = loadNormalMap(dir / "xy.exr", GreenConvention::OpenGL);
    ASSERT_EQ(xy.normalsTS.size(), xyz.normalsTS.size());
    // Each is within 4 float steps of the exact unit normal (componentError), and z = sqrt(1 - x^2 -
    // y^2) from x, y off by a step each moves by at most (|x| + |y|) 2^-24 / z < 2^-24: 9 steps apart.
    for (std::size_t i = 0; i < xy.normalsTS.size(); ++i) ASSERT_NEAR(xy.normalsTS[i], xyz.normalsTS[i], 9.0 * 0x1p-24) << i;
    // And its mips see the spread as the three-channel map's do (a z left at 0 would not).
    const auto chain = buildMipChain(xy);
    const double x = chain.back().averageNormal[0], y = chain.back().averageNormal[1], z = chain.back().averageNormal[2];
    EXPECT_GT(model::normalMapVarianceAlpha2(std::sqrt(x * x + y * y + z * z)), 2.0 * kSlopeVariance - 4.75 * kSlopeVariance * kSlopeVariance - 1e-6);
}

TEST(Prefilter, NonSquarePowerOfTwoChainEndsAtOneByOne)
{
    std::vector<float> normals;
    for (int t = 0; t < 64 * 4; ++t) normals.insert(normals.end(), {0.0F, 0.0F, 1.0F});
    const auto chain = buildMipChain(NormalMap{64, 4, normals, 0, "a 64 x 4 map"});
    const int expected[][2] = {{64, 4}, {32, 2}, {16, 1}, {8, 1}, {4, 1}, {2, 1}, {1, 1}};
    ASSERT_EQ(chain.size(), std::size(expected));
    for (std::size_t k = 0; k < chain.size(); ++k) {
        EXPECT_EQ(chain[k].width, expected[k][0]);
        EXPECT_EQ(chain[k].height, expected[k][1]);
    }
}

// ---- the command ------------------------------------------------------------------------------

std::vector<float> readExr(const std::filesystem::path& file, int& width, int& height, int& channels)
{
    auto in = OIIO::ImageInput::open(file.string());
    EXPECT_TRUE(in) << file << ": " << OIIO::geterror();
    if (!in) return {};
    width = in->spec().width;
    height = in->spec().height;
    channels = in->spec().nchannels;
    std::vector<float> data(static_cast<std::size_t>(width) * height * channels);
    EXPECT_TRUE(in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, data.data())) << in->geterror();
    return data;
}

TEST(PrefilterCommand, WritesEveryLevelOfEveryOutputAndTheyMatchTheLibrary)
{
    const auto dir = scratchDirectory("prefilter-command");
    writeImage(dir / "sinusoid.png", kSide, kSide, 3, sinusoidNormals(), Storage::Unorm8);
    const auto result = runSpecaa("prefilter " + (dir / "sinusoid.png").string() + " --output " + (dir / "out").string() + " --alpha 0.25");
    ASSERT_EQ(result.exitCode, 0) << result.err << result.out;
    EXPECT_TRUE(result.err.empty()) << result.err;
    const auto chain = buildMipChain(loadNormalMap(dir / "sinusoid.png", GreenConvention::OpenGL));
    const auto baked = bakeRoughness(chain, 0.25);
    for (std::size_t k = 0; k < chain.size(); ++k) {
        const std::string mip = "_mip" + std::to_string(k) + ".exr";
        const struct {
            std::string stem;
            int channels;
            const std::vector<float>& expected;
        } files[] = {{"average_normal", 3, chain[k].averageNormal},
                     {"lean_mean_slope", 2, chain[k].meanSlope},
                     {"lean_second_moments", 3, chain[k].secondMoments},
                     {"roughness", 1, baked[k]}};
        for (const auto& f : files) {
            int width = 0, height = 0, channels = 0;
            const std::vector<float> data = readExr(dir / "out" / (f.stem + mip), width, height, channels);
            ASSERT_EQ(width, chain[k].width) << f.stem << mip;
            ASSERT_EQ(height, chain[k].height) << f.stem << mip;
            ASSERT_EQ(channels, f.channels) << f.stem << mip;
            EXPECT_EQ(data, f.expected) << f.stem << mip; // float EXR: bit for bit
        }
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "out" / ("roughness_mip" + std::to_string(chain.size()) + ".exr")));
    // --what picks the outputs.
    const auto lean = runSpecaa("prefilter " + (dir / "sinusoid.png").string() + " --output " + (dir / "lean").string() + " --what lean");
    ASSERT_EQ(lean.exitCode, 0) << lean.err;
    EXPECT_TRUE(std::filesystem::exists(dir / "lean" / "lean_mean_slope_mip0.exr"));
    EXPECT_FALSE(std::filesystem::exists(dir / "lean" / "average_normal_mip0.exr"));
    EXPECT_FALSE(std::filesystem::exists(dir / "lean" / "roughness_mip0.exr"));
}

class PrefilterBadInput : public ::testing::Test {
protected:
    void SetUp() override
    {
        // One folder per test: ctest runs them in parallel processes.
        dir = scratchDirectory(std::string("prefilter-bad-input-") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
        std::vector<double> normals;
        for (int t = 0; t < 16 * 16; ++t) normals.insert(normals.end(), {0.0, 0.0, 1.0});
        writeImage(dir / "good.png", 16, 16, 3, normals, Storage::Unorm8);
    }
    std::string good() const { return (dir / "good.png").string(); }
    std::string out() const { return " --output " + (dir / "out").string(); }
    std::filesystem::path dir;
};

TEST_F(PrefilterBadInput, NotAnImage)
{
    std::ofstream(dir / "text.png") << "not an image\n";
    expectOneLineError(runSpecaa("prefilter " + (dir / "text.png").string() + out()), "not an image OpenImageIO can read");
    expectOneLineError(runSpecaa("prefilter " + (dir / "missing.png").string() + out()), "no such file");
    expectOneLineError(runSpecaa("prefilter " + dir.string() + out()), "a folder, not a file");
}

TEST_F(PrefilterBadInput, WrongChannelCount)
{
    writeImage(dir / "gray.png", 16, 16, 1, std::vector<double>(256, 0.5), Storage::Unorm8, true);
    expectOneLineError(runSpecaa("prefilter " + (dir / "gray.png").string() + out()), "1 channel");
    writeImage(dir / "five.exr", 16, 16, 5, std::vector<double>(256 * 5, 0.5), Storage::Float);
    expectOneLineError(runSpecaa("prefilter " + (dir / "five.exr").string() + out()), "5 channels");
}

TEST_F(PrefilterBadInput, ZeroByZero)
{
    // A PPM header may say 0 x 0 (PNG's cannot: libpng refuses it, which is the not-an-image case).
    std::ofstream(dir / "empty.ppm") << "P6\n0 0\n255\n";
    expectOneLineError(runSpecaa("prefilter " + (dir / "empty.ppm").string() + out()), "0 x 0 texels");
}

TEST_F(PrefilterBadInput, NonPowerOfTwo)
{
    writeImage(dir / "odd.png", 24, 16, 3, std::vector<double>(24 * 16 * 3, 0.5), Storage::Unorm8, true);
    expectOneLineError(runSpecaa("prefilter " + (dir / "odd.png").string() + out()), "power-of-two sides");
}

TEST_F(PrefilterBadInput, UnwritableOutput)
{
    std::ofstream(dir / "file") << "x";
    expectOneLineError(runSpecaa("prefilter " + good() + " --output " + (dir / "file").string()), "is not a folder");
    expectOneLineError(runSpecaa("prefilter " + good() + " --output " + (dir / "file" / "sub").string()), "cannot be made: ");
    expectOneLineError(runSpecaa("prefilter " + good() + " --output /proc/specaa-prefilter"), "--output");
}

TEST_F(PrefilterBadInput, BadTexels)
{
    std::vector<double> values(16 * 16 * 3, 0.0);
    for (std::size_t t = 0; t < 256; ++t) values[t * 3 + 2] = 1.0;
    values[5 * 3] = std::nan("");
    writeImage(dir / "nan.exr", 16, 16, 3, values, Storage::Float);
    expectOneLineError(runSpecaa("prefilter " + (dir / "nan.exr").string() + out()), "texel (5, 0) is not finite");
    values[5 * 3] = 0.0;
    values[17 * 3 + 2] = 0.0;
    writeImage(dir / "zero.exr", 16, 16, 3, values, Storage::Float);
    expectOneLineError(runSpecaa("prefilter " + (dir / "zero.exr").string() + out()), "texel (1, 1) has length 0");
    values[17 * 3 + 2] = -1.0;
    writeImage(dir / "down.exr", 16, 16, 3, values, Storage::Float);
    expectOneLineError(runSpecaa("prefilter " + (dir / "down.exr").string() + out()), "points straight into the surface");
}

TEST_F(PrefilterBadInput, BadOptions)
{
    expectOneLineError(runSpecaa("prefilter " + good() + out() + " --what roughness"), "needs a base");
    expectOneLineError(runSpecaa("prefilter " + good() + out() + " --alpha 2"), "outside [0, 1]");
    expectOneLineError(runSpecaa("prefilter " + good() + out() + " --alpha nan"),
                       "--alpha: not a finite number"); // refused at parsing, as every number option
    expectOneLineError(runSpecaa("prefilter " + good() + out() + " --green sideways"), "--green");
    expectOneLineError(runSpecaa("prefilter " + good() + out() + " --what everything"), "--what");
    expectOneLineError(runSpecaa("prefilter " + good()), "--output");
    expectOneLineError(runSpecaa("prefilter " + good() + out() + " --alpha 0.1 --roughness " + good()), "excludes");
    // A roughness map of another size, of values above 1, or without the channel asked for.
    writeImage(dir / "small.png", 8, 8, 1, std::vector<double>(64, 0.5), Storage::Unorm8, true);
    expectOneLineError(runSpecaa("prefilter " + good() + out() + " --roughness " + (dir / "small.png").string()), "the same size");
    writeImage(dir / "high.exr", 16, 16, 1, std::vector<double>(256, 1.5), Storage::Float);
    expectOneLineError(runSpecaa("prefilter " + good() + out() + " --roughness " + (dir / "high.exr").string()), "outside [0, 1]");
    expectOneLineError(runSpecaa("prefilter " + good() + out() + " --roughness " + (dir / "high.exr").string() + " --roughness-channel 2"),
                       "channel 2");
}

} // namespace

// Issue: a device, FIFO or link loop as an input spun or blocked with no message. Each is refused
// in one line before anything is read (the run's timeout turns a hang into a failure here).
TEST_F(PrefilterBadInput, DevicesFifosAndLinkLoopsAreRefusedBeforeAnyRead)
{
    expectOneLineError(runSpecaa("prefilter /dev/zero" + out()), "not a regular file");
    expectOneLineError(runSpecaa("prefilter " + good() + out() + " --roughness /dev/urandom"), "not a regular file");
    ASSERT_EQ(mkfifo((dir / "fifo").c_str(), 0600), 0);
    expectOneLineError(runSpecaa("prefilter " + (dir / "fifo").string() + out()), "not a regular file");
    std::filesystem::create_symlink(dir / "loop-b", dir / "loop-a");
    std::filesystem::create_symlink(dir / "loop-a", dir / "loop-b");
    expectOneLineError(runSpecaa("prefilter " + (dir / "loop-a").string() + out()), "a loop of symbolic links");
    EXPECT_FALSE(std::filesystem::exists(dir / "out")); // checked before the folder is made
}

// Issue: a full disk left a truncated EXR, and any failure an empty --output folder. A failed run
// now leaves nothing new. The full disk is a file-size limit of 512 bytes (ulimit -f 1, SIGXFSZ
// ignored so that the write fails with EFBIG instead of killing the process): the first level's
// EXR of a noisy 64 x 64 map compresses to several KiB, so the first write fails.
TEST_F(PrefilterBadInput, AFailedRunLeavesNothingBehind)
{
    std::vector<double> noisy;
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> slope(-0.5, 0.5);
    for (int t = 0; t < 64 * 64; ++t) {
        const double x = slope(rng), y = slope(rng), z = std::sqrt(1.0 - x * x - y * y);
        noisy.insert(noisy.end(), {x, y, z});
    }
    writeImage(dir / "noisy.exr", 64, 64, 3, noisy, Storage::Float);
    const auto full = runSpecaa("prefilter " + (dir / "noisy.exr").string() + out(), "", "ulimit -f 1; trap '' XFSZ; ");
    expectOneLineError(full, "cannot write");
    EXPECT_FALSE(std::filesystem::exists(dir / "out")) << "the folder it made is removed with what it wrote";
    // A roughness map of the wrong size: refused after reading, before the folder is made.
    std::vector<double> rough(8 * 8, 0.5);
    writeImage(dir / "rough.png", 8, 8, 1, rough, Storage::Unorm8);
    expectOneLineError(runSpecaa("prefilter " + good() + out() + " --roughness " + (dir / "rough.png").string()), "the same size");
    EXPECT_FALSE(std::filesystem::exists(dir / "out"));
    // Into an existing folder: what was there stays, nothing new is added, no temporary is left.
    std::filesystem::create_directories(dir / "kept");
    std::ofstream(dir / "kept" / "notes.txt") << "mine\n";
    const auto fullKept =
        runSpecaa("prefilter " + (dir / "noisy.exr").string() + " --output " + (dir / "kept").string(), "", "ulimit -f 1; trap '' XFSZ; ");
    expectOneLineError(fullKept, "cannot write");
    std::vector<std::string> left;
    for (const auto& entry : std::filesystem::directory_iterator(dir / "kept")) left.push_back(entry.path().filename().string());
    EXPECT_EQ(left, std::vector<std::string>{"notes.txt"});
}

// Issue: a rerun into a used folder kept the stale mips of the earlier, larger map. Without
// --force it is refused; with it, the earlier files this run does not write are removed and named.
TEST_F(PrefilterBadInput, AnEarlierRunIsReplacedOnlyWithForce)
{
    auto files = [&] {
        std::vector<std::string> names;
        for (const auto& entry : std::filesystem::directory_iterator(dir / "out")) names.push_back(entry.path().filename().string());
        std::sort(names.begin(), names.end());
        return names;
    };
    ASSERT_EQ(runSpecaa("prefilter " + good() + out()).exitCode, 0); // 16 x 16: levels 0 to 4, three files each
    ASSERT_EQ(files().size(), 15U);
    std::vector<double> small;
    for (int t = 0; t < 4 * 4; ++t) small.insert(small.end(), {0.0, 0.0, 1.0});
    writeImage(dir / "small.png", 4, 4, 3, small, Storage::Unorm8);
    expectOneLineError(runSpecaa("prefilter " + (dir / "small.png").string() + out()), "files of an earlier run");
    EXPECT_EQ(files().size(), 15U);
    const auto forced = runSpecaa("prefilter " + (dir / "small.png").string() + out() + " --force");
    ASSERT_EQ(forced.exitCode, 0) << forced.err;
    EXPECT_NE(forced.out.find("removed 6 files of the earlier run"), std::string::npos) << forced.out;
    EXPECT_EQ(files().size(), 9U); // 4 x 4: levels 0 to 2
    EXPECT_FALSE(std::filesystem::exists(dir / "out" / "average_normal_mip3.exr"));
}

// Issue: "5 channels (1 to 4 are read)" where 1 is refused, and the power-of-two error named no file.
TEST_F(PrefilterBadInput, MessagesNameTheFileAndWhatItsUseAccepts)
{
    std::vector<double> one(16 * 16, 0.5);
    writeImage(dir / "gray.png", 16, 16, 1, one, Storage::Unorm8);
    expectOneLineError(runSpecaa("prefilter " + (dir / "gray.png").string() + out()), "1 channel (a normal map has 2, 3 or 4");
    std::vector<double> odd;
    for (int t = 0; t < 12 * 8; ++t) odd.insert(odd.end(), {0.0, 0.0, 1.0});
    writeImage(dir / "odd.png", 12, 8, 3, odd, Storage::Unorm8);
    expectOneLineError(runSpecaa("prefilter " + (dir / "odd.png").string() + out()), "odd.png' is 12 x 8: the mip chain needs power-of-two");
    EXPECT_FALSE(std::filesystem::exists(dir / "out"));
    // A truncated PNG: one line, specaa's (libpng's own warning is not printed beside it).
    const std::string bytes = specaa::test::readFile(dir / "good.png");
    std::ofstream(dir / "cut.png", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    // Under the sanitizers: OpenImageIO's own leak on this file is suppressed (tests/lsan.supp), which
    // needs the full unwinder for this run.
    expectOneLineError(runSpecaa("prefilter " + (dir / "cut.png").string() + out(),
                                 "ASAN_OPTIONS=detect_leaks=1:halt_on_error=1:fast_unwind_on_malloc=0 LSAN_OPTIONS=suppressions=" +
                                     std::string(SPECAA_SOURCE_DIR) + "/tests/lsan.supp:print_suppressions=0"),
                       "cut.png'");
}

// Issue: the chain took 2.1 GB for a 4096^2 map (about 125 bytes per texel). Streamed, the command
// holds the level-0 normals (12 bytes a texel), one level in float (32) and the next level's sums in
// double (16 per level-0 texel), and while loading at most 16 bytes of decoded pixels beside the
// normals: 60 bytes, bounded here by 64 a texel over the process's base (measured on a 16 x 16 map
// in the same test). The earlier chain needed about 2.5 times that.
TEST(PrefilterCommand, PeakMemoryStaysWithinTheStreamingBound)
{
#if defined(__SANITIZE_ADDRESS__)
    // AddressSanitizer's shadow memory (an eighth of every mapping) and its quarantine of freed
    // blocks (256 MiB by default) are resident too: the bound is of the program, measured in the
    // plain build, which runs this test.
    GTEST_SKIP() << "resident memory under AddressSanitizer is not the program's";
#endif
    const auto dir = scratchDirectory("prefilter-memory");
    auto peakOfChildrenKiB = [] {
        rusage usage{};
        getrusage(RUSAGE_CHILDREN, &usage);
        return static_cast<double>(usage.ru_maxrss);
    };
    std::vector<double> small;
    for (int t = 0; t < 16 * 16; ++t) small.insert(small.end(), {0.0, 0.0, 1.0});
    writeImage(dir / "small.png", 16, 16, 3, small, Storage::Unorm8);
    ASSERT_EQ(runSpecaa("prefilter " + (dir / "small.png").string() + " --output " + (dir / "small").string() + " --alpha 0.25").exitCode, 0);
    const double baseKiB = peakOfChildrenKiB();
    constexpr int kLargeSide = 2048;
    std::vector<double> large;
    large.reserve(std::size_t(kLargeSide) * kLargeSide * 3);
    for (int y = 0; y < kLargeSide; ++y) {
        for (int x = 0; x < kLargeSide; ++x) {
            const double gx = 0.3 * std::cos(x * 0.098), gy = 0.3 * std::cos(y * 0.098), norm = std::sqrt(1 + gx * gx + gy * gy);
            large.insert(large.end(), {gx / norm, gy / norm, 1 / norm});
        }
    }
    writeImage(dir / "large.png", kLargeSide, kLargeSide, 3, large, Storage::Unorm8);
    const auto result = runSpecaa("prefilter " + (dir / "large.png").string() + " --output " + (dir / "large").string() + " --alpha 0.25");
    ASSERT_EQ(result.exitCode, 0) << result.err;
    const double grownBytes = (peakOfChildrenKiB() - baseKiB) * 1024.0;
    EXPECT_LE(grownBytes, 64.0 * kLargeSide * kLargeSide) << "bytes per texel: " << grownBytes / (double(kLargeSide) * kLargeSide);
}
