// The mip chain, its LEAN moments and the baked roughness: arithmetic only, no image library, so
// that a build without OpenImageIO (the lean recipe for GPU machines) still builds the chains of
// the trade's procedural maps. Images are read and written in images.cpp.
#include "prefilter/prefilter.hpp"

#include "common/error.hpp"
#include "specaa/model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace specaa::prefilter {

std::string texelName(std::size_t index, int width)
{
    return "texel (" + std::to_string(index % static_cast<std::size_t>(width)) + ", " + std::to_string(index / static_cast<std::size_t>(width)) + ")";
}

namespace {

// Rounds a unit double vector to floats whose length, in double, is not below 1 (the component of
// largest magnitude moves away from 0 by one float step at a time; one or two steps suffice).
void storeUnitNormal(const double n[3], float* out)
{
    for (int i = 0; i < 3; ++i) out[i] = static_cast<float>(n[i]);
    int largest = 0;
    for (int i = 1; i < 3; ++i) {
        if (std::fabs(n[i]) > std::fabs(n[largest])) largest = i;
    }
    const float away = n[largest] < 0.0 ? -std::numeric_limits<float>::infinity() : std::numeric_limits<float>::infinity();
    for (int step = 0; step < 8; ++step) {
        const double x = out[0], y = out[1], z = out[2];
        if (x * x + y * y + z * z >= 1.0) return;
        out[largest] = std::nextafter(out[largest], away);
    }
}

} // namespace

NormalMap normalMapFromValues(int width, int height, int channels, bool unorm, const std::function<double(std::size_t, int)>& value,
                              GreenConvention green, const std::string& source, double scale)
{
    if (width < 1 || height < 1 || width > kMaxSide || height > kMaxSide) {
        throw Error(source + ": " + std::to_string(width) + " x " + std::to_string(height) + " texels (1 to " + std::to_string(kMaxSide) +
                    " a side)");
    }
    if (channels < 2 || channels > 4) throw Error(source + ": " + std::to_string(channels) + " channels (2, 3 or 4: x, y[, z[, ignored]])");
    NormalMap map;
    map.source = source;
    map.width = width;
    map.height = height;
    const std::size_t texels = static_cast<std::size_t>(width) * height;
    map.normalsTS.resize(texels * 3);
    const double ySign = green == GreenConvention::DirectX ? -1.0 : 1.0;
    for (std::size_t t = 0; t < texels; ++t) {
        double n[3] = {0.0, 0.0, 0.0};
        for (int c = 0; c < std::min(channels, 3); ++c) {
            const double v = value(t, c);
            n[c] = unorm ? 2.0 * v - 1.0 : v;
        }
        if (channels == 2) n[2] = std::sqrt(std::max(0.0, 1.0 - n[0] * n[0] - n[1] * n[1]));
        n[1] *= ySign;
        n[0] *= scale;
        n[1] *= scale;
        if (!std::isfinite(n[0]) || !std::isfinite(n[1]) || !std::isfinite(n[2])) {
            throw Error(source + ": " + texelName(t, width) + " is not finite");
        }
        const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (!(length > 0.0)) throw Error(source + ": " + texelName(t, width) + " has length 0");
        for (double& c : n) c /= length;
        if (n[0] == 0.0 && n[1] == 0.0 && n[2] < 0.0) {
            throw Error(source + ": " + texelName(t, width) + " points straight into the surface (0, 0, -1): not a tangent-space normal map");
        }
        storeUnitNormal(n, &map.normalsTS[t * 3]);
        float slope[2];
        map.steepTexels += limitedSlope(&map.normalsTS[t * 3], slope) ? 1 : 0;
    }
    return map;
}

bool limitedSlope(const float* normalTS, float* slope)
{
    const double x = normalTS[0], y = normalTS[1], z = normalTS[2];
    const double planar = std::sqrt(x * x + y * y);
    if (z > 0.0 && planar <= kMaxSlopeLength * z) {
        slope[0] = static_cast<float>(x / z);
        slope[1] = static_cast<float>(y / z);
        return false;
    }
    slope[0] = static_cast<float>(kMaxSlopeLength * x / planar);
    slope[1] = static_cast<float>(kMaxSlopeLength * y / planar);
    return true;
}

namespace {

// One level in double: 8 values per texel (normal xyz, slope xy, moments xx xy yy).
constexpr int kSums = 8;

bool isPowerOfTwo(int side) { return side > 0 && (side & (side - 1)) == 0; }

// A level-0 texel's sums: its normal, its slope (in float, so that the products below are exact in
// double and a flat map's moments are exactly b and b^2) and the slope's products.
void texelSums(const float* normalTS, double* sums)
{
    float slope[2];
    limitedSlope(normalTS, slope);
    sums[0] = normalTS[0];
    sums[1] = normalTS[1];
    sums[2] = normalTS[2];
    sums[3] = slope[0];
    sums[4] = slope[1];
    sums[5] = static_cast<double>(slope[0]) * slope[0];
    sums[6] = static_cast<double>(slope[0]) * slope[1];
    sums[7] = static_cast<double>(slope[1]) * slope[1];
}

MipLevel toFloat(int width, int height, const double* sums)
{
    MipLevel level;
    level.width = width;
    level.height = height;
    const std::size_t texels = static_cast<std::size_t>(width) * height;
    level.averageNormal.resize(texels * 3);
    level.meanSlope.resize(texels * 2);
    level.secondMoments.resize(texels * 3);
    for (std::size_t t = 0; t < texels; ++t) {
        const double* s = &sums[t * kSums];
        for (int i = 0; i < 3; ++i) level.averageNormal[t * 3 + i] = static_cast<float>(s[i]);
        for (int i = 0; i < 2; ++i) level.meanSlope[t * 2 + i] = static_cast<float>(s[3 + i]);
        for (int i = 0; i < 3; ++i) level.secondMoments[t * 3 + i] = static_cast<float>(s[5 + i]);
    }
    return level;
}

// Level 0 in float, texel by texel: what toFloat makes of level 0's sums, without holding them.
MipLevel levelZero(const NormalMap& map)
{
    MipLevel level;
    level.width = map.width;
    level.height = map.height;
    const std::size_t texels = static_cast<std::size_t>(map.width) * map.height;
    level.averageNormal.assign(map.normalsTS.begin(), map.normalsTS.end());
    level.meanSlope.resize(texels * 2);
    level.secondMoments.resize(texels * 3);
    for (std::size_t t = 0; t < texels; ++t) {
        double s[kSums];
        texelSums(&map.normalsTS[t * 3], s);
        for (int i = 0; i < 2; ++i) level.meanSlope[t * 2 + i] = static_cast<float>(s[3 + i]);
        for (int i = 0; i < 3; ++i) level.secondMoments[t * 3 + i] = static_cast<float>(s[5 + i]);
    }
    return level;
}

// The next level's averages (width x height, Stride doubles per texel, read through `sumsAt`): the
// mean of each 2 x 2 block (2 x 1 or 1 x 2 once a side is 1), summed as (a + b) + (c + d) so that
// equal values average to themselves exactly.
template <int Stride, class SumsAt> std::vector<double> halve(int width, int height, SumsAt sumsAt)
{
    const int nextWidth = std::max(1, width / 2);
    const int nextHeight = std::max(1, height / 2);
    const int stepX = width > 1 ? 1 : 0;
    const int stepY = height > 1 ? 1 : 0;
    const double weight = 1.0 / ((stepX + 1) * (stepY + 1));
    std::vector<double> next(static_cast<std::size_t>(nextWidth) * nextHeight * Stride);
    double a[Stride], b[Stride], c[Stride], d[Stride];
    for (int y = 0; y < nextHeight; ++y) {
        for (int x = 0; x < nextWidth; ++x) {
            const int x0 = x * (stepX + 1), y0 = y * (stepY + 1);
            sumsAt(x0, y0, a);
            sumsAt(x0 + stepX, y0, b);
            sumsAt(x0, y0 + stepY, c);
            sumsAt(x0 + stepX, y0 + stepY, d);
            double* out = &next[(static_cast<std::size_t>(y) * nextWidth + x) * Stride];
            for (int i = 0; i < Stride; ++i) out[i] = (stepX && stepY) ? ((a[i] + b[i]) + (c[i] + d[i])) * weight : (a[i] + d[i]) * weight;
        }
    }
    return next;
}

std::vector<double> halveSums(const std::vector<double>& sums, int width, int height)
{
    return halve<kSums>(width, height, [&](int x, int y, double* out) {
        const double* from = &sums[(static_cast<std::size_t>(y) * width + x) * kSums];
        std::copy(from, from + kSums, out);
    });
}

// Level 1's sums straight from level 0's normals: level 0's 64 bytes of sums per texel never exist.
std::vector<double> levelOneSums(const NormalMap& map)
{
    return halve<kSums>(map.width, map.height,
                        [&](int x, int y, double* out) { texelSums(&map.normalsTS[(static_cast<std::size_t>(y) * map.width + x) * 3], out); });
}

} // namespace

std::size_t mipLevelCount(int width, int height)
{
    std::size_t levels = 1;
    for (int side = std::max(width, height); side > 1; side /= 2) ++levels;
    return levels;
}

void forEachMipLevel(const NormalMap& map, const std::function<void(std::size_t level, const MipLevel& mip)>& visit)
{
    const std::string source = map.source.empty() ? "the normal map" : map.source;
    if (!isPowerOfTwo(map.width) || !isPowerOfTwo(map.height)) {
        throw Error(source + " is " + std::to_string(map.width) + " x " + std::to_string(map.height) +
                    ": the mip chain needs power-of-two sides (a 2 x 2 box of an odd side matches no GPU mip level)");
    }
    const std::size_t texels = static_cast<std::size_t>(map.width) * map.height;
    if (map.normalsTS.size() != texels * 3) {
        throw Error(source + ": " + std::to_string(map.normalsTS.size()) + " values for " + std::to_string(texels) +
                    " texels (3 per texel expected)");
    }
    visit(0, levelZero(map));
    if (map.width == 1 && map.height == 1) return;
    std::vector<double> sums = levelOneSums(map);
    int width = std::max(1, map.width / 2), height = std::max(1, map.height / 2);
    for (std::size_t k = 1;; ++k) {
        visit(k, toFloat(width, height, sums.data()));
        if (width == 1 && height == 1) return;
        sums = halveSums(sums, width, height);
        width = std::max(1, width / 2);
        height = std::max(1, height / 2);
    }
}

std::vector<MipLevel> buildMipChain(const NormalMap& map)
{
    std::vector<MipLevel> chain;
    forEachMipLevel(map, [&](std::size_t, const MipLevel& level) { chain.push_back(level); });
    return chain;
}

RoughnessBake::RoughnessBake(const RoughnessMap& base) : width_(base.width), height_(base.height), alpha2_(base.perceptualRoughness.size())
{
    for (std::size_t t = 0; t < alpha2_.size(); ++t) {
        const double squared = static_cast<double>(base.perceptualRoughness[t]) * base.perceptualRoughness[t]; // alpha, exact
        alpha2_[t] = squared * squared;
    }
}

RoughnessBake::RoughnessBake(double baseAlpha) : constantAlpha2_(baseAlpha * baseAlpha)
{
    if (!(baseAlpha >= 0.0 && baseAlpha <= 1.0)) throw Error("base alpha " + std::to_string(baseAlpha) + " is outside [0, 1]");
}

std::vector<float> RoughnessBake::next(const MipLevel& level)
{
    const bool mapped = width_ > 0;
    if (mapped) {
        if (nextLevel_ == 0 && (level.width != width_ || level.height != height_)) {
            throw Error("the roughness map is " + std::to_string(width_) + " x " + std::to_string(height_) + ", the normal map " +
                        std::to_string(level.width) + " x " + std::to_string(level.height) + ": they must be the same size");
        }
        if (nextLevel_ > 0) {
            // The base is averaged like the normals: the 2 x 2 box of the level above, in double.
            alpha2_ = halve<1>(width_, height_, [&](int x, int y, double* out) { *out = alpha2_[static_cast<std::size_t>(y) * width_ + x]; });
            width_ = std::max(1, width_ / 2);
            height_ = std::max(1, height_ / 2);
        }
    }
    ++nextLevel_;
    std::vector<float> out(static_cast<std::size_t>(level.width) * level.height);
    for (std::size_t t = 0; t < out.size(); ++t) {
        const double x = level.averageNormal[t * 3], y = level.averageNormal[t * 3 + 1], z = level.averageNormal[t * 3 + 2];
        const double length = std::sqrt(x * x + y * y + z * z);
        const double alpha2 = model::saturate((mapped ? alpha2_[t] : constantAlpha2_) + model::normalMapVarianceAlpha2(length));
        out[t] = static_cast<float>(std::sqrt(std::sqrt(alpha2)));
    }
    return out;
}

std::vector<std::vector<float>> bakeRoughness(const std::vector<MipLevel>& mips, const RoughnessMap& base)
{
    if (mips.empty()) return {};
    RoughnessBake bake(base);
    std::vector<std::vector<float>> roughness;
    for (const MipLevel& level : mips) roughness.push_back(bake.next(level));
    return roughness;
}

std::vector<std::vector<float>> bakeRoughness(const std::vector<MipLevel>& mips, double baseAlpha)
{
    RoughnessBake bake(baseAlpha);
    std::vector<std::vector<float>> roughness;
    for (const MipLevel& level : mips) roughness.push_back(bake.next(level));
    return roughness;
}

} // namespace specaa::prefilter
