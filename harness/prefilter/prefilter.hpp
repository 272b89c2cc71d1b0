// specaa prefilter: a normal map in, what the shader's normal-map functions read out.
//   the mip chain of the unnormalised average normal   -> specaaNormalMapVarianceAlpha2(length)
//   LEAN moments: mean slope, raw second moments       -> specaaNormalMapCovarianceAlpha2(mean, moments)
//   a perceptual roughness per mip with the vMF term baked in, for shaders that cannot change
// The chain and the bake (mips.cpp) are arithmetic only and build without an image library; reading
// and writing images (images.cpp, the command) goes through OpenImageIO. The formulas are the model
// twins' (include/specaa/model.hpp). docs/prefilter.md has the layout of the outputs, the memory a
// map takes, and the comparison with Filament's tool.
#pragma once

#include "common/command.hpp"

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace specaa::prefilter {

// Which way the map's green channel points: OpenGL (and glTF, Blender, Unity) +y up the texture,
// DirectX (Unreal, 3ds Max) +y down it. A DirectX map's y is negated on load, so everything
// downstream is in the OpenGL convention.
enum class GreenConvention { OpenGL, DirectX };

// Unit tangent-space normals, RGB interleaved, row-major, row 0 the top row of the file.
struct NormalMap {
    int width = 0;
    int height = 0;
    std::vector<float> normalsTS;
    // Texels whose slope was limited to kMaxSlopeLength (steeper than 80 degrees, or z <= 0).
    std::size_t steepTexels = 0;
    // What errors call it ("normal map 'x.png'"); empty: "the normal map".
    std::string source;
};

// The longest slope |n.xy / n.z| a texel contributes to the LEAN moments: (65504 / 64)^(1/4), about
// 5.66 (80 degrees), the bound under which specaaNormalMapCovarianceAlpha2's products of moments
// stay finite in fp16 (the conformance contract's quartic limit). A slope this long alone is a
// variance far past alpha2's saturation at 1, so limiting it changes no shaded result.
inline constexpr double kMaxSlopeLength = 5.656854249492381; // sqrt(sqrt(65504 / 64)) to 16 digits

// The largest map accepted, in texels per side: 8192 (2^26 texels). `specaa prefilter` holds the
// level-0 normals (12 bytes a texel), one level in float (32) and the next level's sums in double
// (16 a level-0 texel): at most 60 bytes per level-0 texel by that count; measured, about 48 over
// the libraries' 130 MiB, 3.1 GiB at 8192 x 8192 (docs/prefilter.md). buildMipChain, which keeps every level, adds 11 bytes a texel.
inline constexpr int kMaxSide = 8192;

// Reads subimage 0, mip level 0 of any file OpenImageIO reads. 8- and 16-bit unsigned channels are
// unorm, decoded as 2 k / (2^n - 1) - 1; half, float and double channels are taken as stored. The
// values are read as stored: no colour conversion (a normal map is data, whatever colour space the
// file claims). Channels: 2 (x, y; z = sqrt(max(0, 1 - x^2 - y^2))), 3, or 4 (alpha ignored).
// Every texel is normalised (in double, rounded so that its float length is not below 1: a flat
// map's average then has length >= 1 and adds exactly 0). Throws specaa::Error, one line, for a
// file that is not an image, a channel count other than 2 to 4, 0 x 0, sides above kMaxSide, a
// pixel format other than those above, a non-finite or zero-length texel, or one pointing straight
// into the surface (x = y = 0, z < 0).
[[nodiscard]] NormalMap loadNormalMap(const std::filesystem::path& path, GreenConvention green);

// loadNormalMap's decoding and checks for texels already read by another library (a glTF asset's
// images, decoded by tinygltf): value(texel, channel) is the stored value, a unorm code already
// divided by its maximum where `unorm` (then decoded as 2 v - 1). `scale` multiplies x and y before
// the normalisation (glTF's normalTexture.scale). `source` names the map in errors.
[[nodiscard]] NormalMap normalMapFromValues(int width, int height, int channels, bool unorm,
                                            const std::function<double(std::size_t texel, int channel)>& value, GreenConvention green,
                                            const std::string& source, double scale = 1.0);
// "texel (x, y)" of a row-major index, as errors name texels.
[[nodiscard]] std::string texelName(std::size_t index, int width);

// b = n.xy / n.z of a unit normal, its length limited to kMaxSlopeLength (also for z <= 0, in the
// direction of n.xy); true where it was limited. Computed in float, so that b^2 in double is exact.
bool limitedSlope(const float* normalTS, float* slope);

// One level of the chain: every texel is the box average of a 2^k x 2^k block of level 0 (2^k x 1
// or 1 x 2^k once a side is 1), so GPU trilinear filtering between levels sees the averages it
// would compute from level 0. Slopes b = n.xy / n.z: the convention of the LEAN paper's textures
// (Olano and Baker 2010; B = N.xy / N.z, M = B B^T) and of specaaNormalMapCovarianceAlpha2's
// contract, the half vector's slope measured the same way. A height field h has n ~ (-dh/dx,
// -dh/dy, 1), so b = -grad h; the covariance does not depend on the sign.
struct MipLevel {
    int width = 0;
    int height = 0;
    std::vector<float> averageNormal; // xyz per texel: E[n], unnormalised (its length r < 1 measures the spread)
    std::vector<float> meanSlope;     // 2 per texel: E[bx], E[by]
    std::vector<float> secondMoments; // 3 per texel: E[bx^2], E[bx by], E[by^2] (raw, not central)
};

// Level 0 (the map itself) down to 1 x 1: floor(log2(max side)) + 1 levels. Sums run in double;
// each level is the 2 x 2 average of the one above in double, which for power-of-two blocks is the
// level-0 block average (a block of equal texels averages to that texel exactly). Power-of-two
// sides are required (throws specaa::Error otherwise): an odd side has no 2 x 2 box that matches
// what a GPU's mip chain of floor(side / 2) texels samples, and any other weighting makes the
// stored moments disagree with the filtered textures the shader reads. With the 2 x 2 box on
// power-of-two sides no block crosses an edge, so no wrap or clamp mode enters.
// forEachMipLevel hands each level to `visit` in order (k = 0, 1, ...) and keeps none of them, so a
// caller that writes each level as it comes holds one level at a time; buildMipChain keeps them all.
[[nodiscard]] std::size_t mipLevelCount(int width, int height);
void forEachMipLevel(const NormalMap& map, const std::function<void(std::size_t level, const MipLevel& mip)>& visit);
[[nodiscard]] std::vector<MipLevel> buildMipChain(const NormalMap& map);

// Perceptual roughness per texel (glTF and Filament: alpha = roughness^2), as loaded.
struct RoughnessMap {
    int width = 0;
    int height = 0;
    std::vector<float> perceptualRoughness;
};

// One channel (`channel`, 0-based; glTF's metallicRoughness texture keeps roughness in 1) of any
// file OpenImageIO reads; unorm for 8- and 16-bit, as stored for float; values outside [0, 1] or
// non-finite throw specaa::Error (one line), as do the bad inputs loadNormalMap refuses.
[[nodiscard]] RoughnessMap loadRoughnessMap(const std::filesystem::path& path, int channel = 0);

// The roughness a shader that cannot change reads: per mip level k and texel,
//   alpha2' = saturate(mean over the block of alpha2 + specaaNormalMapVarianceAlpha2(r)),
//   roughness' = sqrt(alpha') = alpha2'^(1/4),
// r = |averageNormal| of the level (model::normalMapVarianceAlpha2, the vMF term the one-scalar
// shader path reads; not the LEAN matrix, which needs the anisotropic path). The base alpha2 is
// averaged like the normals (a mixture of lobes has the mean of their slope variances), from level 0
// of `base`, which must have the normal map's size (throws specaa::Error otherwise). A flat map
// (every r >= 1) gives roughness' = the base's roughness at every level, exactly where the base is
// constant.
[[nodiscard]] std::vector<std::vector<float>> bakeRoughness(const std::vector<MipLevel>& mips, const RoughnessMap& base);
// The same with a constant base alpha in [0, 1] (roughness = sqrt(alpha)).
[[nodiscard]] std::vector<std::vector<float>> bakeRoughness(const std::vector<MipLevel>& mips, double baseAlpha);

// The bake one level at a time, beside forEachMipLevel: next() takes levels 0, 1, ... in order and
// keeps only the current level's base alpha2 (the roughness map's, 2 x 2 averaged as it goes).
class RoughnessBake {
public:
    explicit RoughnessBake(const RoughnessMap& base);
    explicit RoughnessBake(double baseAlpha); // throws specaa::Error outside [0, 1]
    [[nodiscard]] std::vector<float> next(const MipLevel& level);

private:
    int width_ = 0, height_ = 0; // the current level's base map size; 0: a constant base
    std::vector<double> alpha2_;
    double constantAlpha2_ = 0.0;
    std::size_t nextLevel_ = 0;
};

// What `specaa prefilter` writes (docs/prefilter.md): one OpenEXR file (32-bit float, linear) per
// output and level k, named <output>_mip<k>.exr.
struct Outputs {
    bool mips = true;      // average_normal_mip<k>.exr: RGB = E[n] (decoded, in [-1, 1], unnormalised)
    bool lean = true;      // lean_mean_slope_mip<k>.exr: RG = E[b]; lean_second_moments_mip<k>.exr: RGB = E[bx^2], E[bx by], E[by^2]
    bool roughness = true; // roughness_mip<k>.exr: Y = baked perceptual roughness
};

// Writes level `level`'s chosen outputs (and `roughness`, when Outputs::roughness) into `directory`,
// each file complete or not there at all; returns the files written. Throws specaa::Error on a
// failed write (OpenImageIO builds only).
std::vector<std::filesystem::path> writeLevel(const std::filesystem::path& directory, const Outputs& outputs, std::size_t level, const MipLevel& mip,
                                              const std::vector<float>* roughness);
// True for the name of a file writeLevel writes (any level): what an earlier run left in a folder.
[[nodiscard]] bool isOutputFileName(const std::string& name);

// specaa prefilter (common/command.hpp): INPUT, --output, --green, --roughness, --roughness-channel,
// --alpha, --what.
[[nodiscard]] Command addPrefilterCommand(CLI::App& app);

} // namespace specaa::prefilter
