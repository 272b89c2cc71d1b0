// The TAA resolve (harness/trade/taa.hpp) on constructed frames.
#include "trade/taa.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace {

using specaa::trade::Image;
using specaa::trade::taaJitter;
using specaa::trade::TaaResolve;

Image filled(int width, int height, float value) { return {width, height, std::vector<float>(std::size_t(width) * height * 3, value)}; }

TEST(Taa, JitterCoversThePixelOncePerPeriod)
{
    std::set<std::pair<float, float>> seen;
    for (std::uint32_t k = 0; k < 8; ++k) {
        const auto j = taaJitter(k, 8);
        EXPECT_GE(j[0], -0.5F);
        EXPECT_LT(j[0], 0.5F);
        EXPECT_GE(j[1], -0.5F);
        EXPECT_LT(j[1], 0.5F);
        seen.insert({j[0], j[1]});
        EXPECT_EQ(taaJitter(k + 8, 8), j); // the period repeats
    }
    EXPECT_EQ(seen.size(), 8U);
}

TEST(Taa, AStillImageConvergesToTheCurrentFrameGeometrically)
{
    // History 0, then frames of 1 with no motion: the clamp lifts the history to the 3x3 box of the
    // current frame (all 1), so after one resolve every pixel is 1 exactly, whatever the blend.
    TaaResolve taa(0.1);
    taa.resolve(filled(4, 4, 0.0F), {0, 0});
    const Image& out = taa.resolve(filled(4, 4, 1.0F), {0, 0});
    for (float v : out.rgb) EXPECT_FLOAT_EQ(v, 1.0F);
}

TEST(Taa, HistoryInsideTheNeighbourhoodIsBlendedNotClamped)
{
    // Current frame alternates 0 and 1 by column, so every 3x3 box spans [0, 1] and the history (0.5
    // everywhere) is inside it: the result is 0.5 + 0.1 (current - 0.5).
    TaaResolve taa(0.1);
    taa.resolve(filled(4, 2, 0.5F), {0, 0});
    Image stripes = filled(4, 2, 0.0F);
    for (int y = 0; y < 2; ++y) {
        for (int x = 1; x < 4; x += 2) {
            for (int c = 0; c < 3; ++c) stripes.rgb[3 * (y * 4 + x) + c] = 1.0F;
        }
    }
    const Image& out = taa.resolve(stripes, {0, 0});
    for (std::size_t i = 0; i < out.rgb.size(); ++i) EXPECT_NEAR(out.rgb[i], 0.5 + 0.1 * (stripes.rgb[i] - 0.5), 1e-6) << i;
}

TEST(Taa, HistoryFollowsTheMotion)
{
    // A history ramp v(x) = x and a current frame equal to the ramp moved one pixel: with the motion
    // given, the reprojected history equals the current frame (up to the clamped edge), so the result
    // is the current frame; without it, the history lags by a pixel.
    TaaResolve moved(0.5), still(0.5);
    Image ramp = filled(8, 1, 0.0F), shifted = filled(8, 1, 0.0F);
    for (int x = 0; x < 8; ++x) {
        for (int c = 0; c < 3; ++c) {
            ramp.rgb[3 * x + c] = float(x);
            shifted.rgb[3 * x + c] = float(x + 1);
        }
    }
    moved.resolve(ramp, {0, 0});
    still.resolve(ramp, {0, 0});
    const Image& withMotion = moved.resolve(shifted, {1, 0});
    const Image& withoutMotion = still.resolve(shifted, {0, 0});
    // Pixel 0's box (its left neighbour clamped to itself) starts above the lagging history, which the
    // clamp lifts to it; the last pixel's reprojected history is clamped at the image edge.
    for (int x = 1; x < 7; ++x) {
        EXPECT_FLOAT_EQ(withMotion.rgb[3 * x], float(x + 1)) << x;
        EXPECT_LT(withoutMotion.rgb[3 * x], float(x + 1)) << x;
    }
}

} // namespace
