#include "conform/quad_check.hpp"

#include "common/error.hpp"
#include "conform/form_pass.hpp"
#include "catalogue/inputs.hpp"
#include "specaa/model_compute.hpp"

#include <array>
#include <cstring>

namespace specaa {

namespace {

using namespace formpass; // the constants and image size shared with the fragment pass

// kImageSize^2 pixels: 8 x 8 tiles of 8 x 8 pixels, one workgroup of 64 lanes each.
constexpr std::uint32_t kTiles = (kImageSize / 8) * (kImageSize / 8);

// Per pixel the shader writes its inputs, then each case's result.
constexpr int kNormal = 0, kTangent = 3, kBitangent = 6, kHalfvector = 9, kSurfaceId = 12, kTileIndex = 13;
constexpr int kInputs = 14;
constexpr int kModelValues = 31; // the cases' result floats, in kCases order
constexpr int kStride = kInputs + kModelValues;
const std::vector<FormCase> kCases{{{"specaaFilterAnisotropicCompute", 4},
                                    {"specaaFilterAxisAlignedCompute", 2},
                                    {"specaaFilterAnisotropicStableCompute", 4},
                                    {"specaaFilterAxisAlignedStableCompute", 2},
                                    {"specaaFilterKaplanyan2016Compute", 2},
                                    {"specaaFilterIsotropicCompute", 1},
                                    {"specaaFilterIsotropicMaxEigenvalueCompute", 1},
                                    {"specaaFilterIsotropicSumEigenvaluesCompute", 1},
                                    {"specaaFilterKaplanyan2016DeferredCompute", 1},
                                    {"specaaFilterIsotropicNormalMappedCompute", 1},
                                    {"specaaFilterAnisotropicNormalMappedCompute", 4},
                                    {"specaaQuadDeltaX", 3},
                                    {"specaaQuadDeltaY", 3},
                                    {"specaaQuadTilePixel", 2}}};

constexpr std::uint32_t kBackground = 65535; // no surface: NaN attributes, which must reach no neighbour

// The fragment pass's height field, cut into surfaces: in the top half slanted bands (triangle
// edges at two angles, meeting in every shape a quad can straddle), in the bottom half a hash of
// the pixel over three surfaces and the background (every mix of IDs in a quad, diagonals
// included). Each surface tilts the normal its own way, so a difference across two surfaces is
// far from one within a surface. The IDs stay below 2^16 so that they travel exactly as floats.
const char* kGlslCompute = R"(#version 450
#extension GL_GOOGLE_include_directive : require
#include "specaa_compute.glsl"
layout(local_size_x = 64) in;
layout(std430, set = 0, binding = 0) writeonly buffer SpecaaPixels { float specaaPixels[]; };
void main()
{
    uint tileIndex = gl_SubgroupID * gl_SubgroupSize + gl_SubgroupInvocationID;
    uvec2 pixel = uvec2(gl_WorkGroupID.x % TILES_X, gl_WorkGroupID.x / TILES_X) * 8u + specaaQuadTilePixel(tileIndex);
    vec2 centre = vec2(pixel) + 0.5;
    uint surfaceId;
    if (pixel.y < SIZE / 2u) {
        surfaceId = uint(floor((centre.x * 0.61 + centre.y * 0.37) / 6.0)) + 16u * uint(floor((centre.y * 0.83 - centre.x * 0.29 + 64.0) / 7.0));
    } else {
        uint hash = (pixel.x * 73856093u) ^ (pixel.y * 19349663u);
        surfaceId = (hash >> 13u) % 9u == 0u ? BACKGROUND : 1000u + (hash >> 7u) % 3u;
    }
    const vec2 frequency = vec2(0.29, 0.19);
    const float amplitude = 2.5;
    vec2 phase = centre * frequency;
    vec2 tilt = 0.15 * vec2(float(surfaceId % 3u) - 1.0, float((surfaceId / 3u) % 3u) - 1.0);
    vec2 slope = amplitude * frequency * vec2(cos(phase.x) * sin(phase.y), sin(phase.x) * cos(phase.y)) + tilt;
    vec3 normalWS = surfaceId == BACKGROUND ? vec3(uintBitsToFloat(0x7fc00000u)) : normalize(vec3(-slope, 1.0));
    vec3 tangentWS = normalize(vec3(1.0, 0.0, slope.x));
    vec3 bitangentWS = cross(normalWS, tangentWS);
    vec3 halfvectorTS = specaaHalfvectorTS(tangentWS, bitangentWS, normalWS, vec3(0.0, 0.0, 1.0), normalize(vec3(0.3, 0.2, 1.0)));
    mat2 anisotropic = specaaFilterAnisotropicCompute(vec2(ALPHA2X, ALPHA2Y), halfvectorTS, surfaceId, SIGMA2);
    vec2 axisAligned = specaaFilterAxisAlignedCompute(vec2(ALPHA2X, ALPHA2Y), halfvectorTS, surfaceId, SIGMA2, KAPPA);
    mat2 anisotropicStable = specaaFilterAnisotropicStableCompute(vec2(ALPHA2X, ALPHA2Y), halfvectorTS, surfaceId, SIGMA2);
    vec2 axisAlignedStable = specaaFilterAxisAlignedStableCompute(vec2(ALPHA2X, ALPHA2Y), halfvectorTS, surfaceId);
    vec2 kaplanyan = specaaFilterKaplanyan2016Compute(vec2(ALPHA2X, ALPHA2Y), halfvectorTS, surfaceId);
    float isotropic = specaaFilterIsotropicCompute(ALPHA2, normalWS, surfaceId);
    float maxEigenvalue = specaaFilterIsotropicMaxEigenvalueCompute(ALPHA2, normalWS, surfaceId, SIGMA2, KAPPA);
    float sumEigenvalues = specaaFilterIsotropicSumEigenvaluesCompute(ALPHA2, normalWS, surfaceId, SIGMA2, KAPPA);
    float deferred = specaaFilterKaplanyan2016DeferredCompute(ALPHA2, normalWS, tangentWS, bitangentWS, normalWS, surfaceId, SIGMA2, KAPPA);
    float normalMapped = specaaFilterIsotropicNormalMappedCompute(ALPHA2, normalWS, AVERAGE_NORMAL_LENGTH, surfaceId);
    mat2 anisotropicNormalMapped = specaaFilterAnisotropicNormalMappedCompute(vec2(ALPHA2X, ALPHA2Y), halfvectorTS, mat2(MAP_XX, MAP_XY, MAP_XY, MAP_YY), surfaceId, SIGMA2);
    vec3 deltaX = specaaQuadDeltaX(normalWS, surfaceId);
    vec3 deltaY = specaaQuadDeltaY(normalWS, surfaceId);
    float values[STRIDE] = float[STRIDE](normalWS.x, normalWS.y, normalWS.z, tangentWS.x, tangentWS.y, tangentWS.z,
        bitangentWS.x, bitangentWS.y, bitangentWS.z, halfvectorTS.x, halfvectorTS.y, halfvectorTS.z, float(surfaceId), float(tileIndex),
        anisotropic[0][0], anisotropic[1][0], anisotropic[0][1], anisotropic[1][1], axisAligned.x, axisAligned.y,
        anisotropicStable[0][0], anisotropicStable[1][0], anisotropicStable[0][1], anisotropicStable[1][1],
        axisAlignedStable.x, axisAlignedStable.y,
        kaplanyan.x, kaplanyan.y, isotropic, maxEigenvalue, sumEigenvalues, deferred, normalMapped,
        anisotropicNormalMapped[0][0], anisotropicNormalMapped[1][0], anisotropicNormalMapped[0][1], anisotropicNormalMapped[1][1],
        deltaX.x, deltaX.y, deltaX.z, deltaY.x, deltaY.y, deltaY.z, float(pixel.x), float(pixel.y));
    uint base = (pixel.y * SIZE + pixel.x) * uint(STRIDE);
    for (int i = 0; i < STRIDE; ++i) specaaPixels[base + uint(i)] = values[i];
}
)";

const char* kHlslCompute = R"(#include "specaa_compute.hlsl"
[[vk::binding(0, 0)]] RWStructuredBuffer<float> specaaPixels;
[numthreads(64, 1, 1)] void main(uint3 group : SV_GroupID, uint tileIndex : SV_GroupIndex)
{
    uint2 pixel = uint2(group.x % TILES_X, group.x / TILES_X) * 8u + specaaQuadTilePixel(tileIndex);
    float2 centre = float2(pixel) + 0.5;
    uint surfaceId;
    if (pixel.y < SIZE / 2u) {
        surfaceId = uint(floor((centre.x * 0.61 + centre.y * 0.37) / 6.0)) + 16u * uint(floor((centre.y * 0.83 - centre.x * 0.29 + 64.0) / 7.0));
    } else {
        uint hash = (pixel.x * 73856093u) ^ (pixel.y * 19349663u);
        surfaceId = (hash >> 13u) % 9u == 0u ? BACKGROUND : 1000u + (hash >> 7u) % 3u;
    }
    const float2 frequency = float2(0.29, 0.19);
    const float amplitude = 2.5;
    float2 phase = centre * frequency;
    float2 tilt = 0.15 * float2(float(surfaceId % 3u) - 1.0, float((surfaceId / 3u) % 3u) - 1.0);
    float2 slope = amplitude * frequency * float2(cos(phase.x) * sin(phase.y), sin(phase.x) * cos(phase.y)) + tilt;
    float3 normalWS = surfaceId == BACKGROUND ? asfloat(uint3(0x7fc00000u, 0x7fc00000u, 0x7fc00000u)) : normalize(float3(-slope, 1.0));
    float3 tangentWS = normalize(float3(1.0, 0.0, slope.x));
    float3 bitangentWS = cross(normalWS, tangentWS);
    float3 halfvectorTS = specaaHalfvectorTS(tangentWS, bitangentWS, normalWS, float3(0.0, 0.0, 1.0), normalize(float3(0.3, 0.2, 1.0)));
    float2x2 anisotropic = specaaFilterAnisotropicCompute(float2(ALPHA2X, ALPHA2Y), halfvectorTS, surfaceId, SIGMA2);
    float2 axisAligned = specaaFilterAxisAlignedCompute(float2(ALPHA2X, ALPHA2Y), halfvectorTS, surfaceId, SIGMA2, KAPPA);
    float2x2 anisotropicStable = specaaFilterAnisotropicStableCompute(float2(ALPHA2X, ALPHA2Y), halfvectorTS, surfaceId, SIGMA2);
    float2 axisAlignedStable = specaaFilterAxisAlignedStableCompute(float2(ALPHA2X, ALPHA2Y), halfvectorTS, surfaceId);
    float2 kaplanyan = specaaFilterKaplanyan2016Compute(float2(ALPHA2X, ALPHA2Y), halfvectorTS, surfaceId);
    float isotropic = specaaFilterIsotropicCompute(ALPHA2, normalWS, surfaceId);
    float maxEigenvalue = specaaFilterIsotropicMaxEigenvalueCompute(ALPHA2, normalWS, surfaceId, SIGMA2, KAPPA);
    float sumEigenvalues = specaaFilterIsotropicSumEigenvaluesCompute(ALPHA2, normalWS, surfaceId, SIGMA2, KAPPA);
    float deferred = specaaFilterKaplanyan2016DeferredCompute(ALPHA2, normalWS, tangentWS, bitangentWS, normalWS, surfaceId, SIGMA2, KAPPA);
    float normalMapped = specaaFilterIsotropicNormalMappedCompute(ALPHA2, normalWS, AVERAGE_NORMAL_LENGTH, surfaceId);
    float2x2 anisotropicNormalMapped = specaaFilterAnisotropicNormalMappedCompute(float2(ALPHA2X, ALPHA2Y), halfvectorTS, float2x2(MAP_XX, MAP_XY, MAP_XY, MAP_YY), surfaceId, SIGMA2);
    float3 deltaX = specaaQuadDeltaX(normalWS, surfaceId);
    float3 deltaY = specaaQuadDeltaY(normalWS, surfaceId);
    float values[STRIDE] = {normalWS.x, normalWS.y, normalWS.z, tangentWS.x, tangentWS.y, tangentWS.z,
        bitangentWS.x, bitangentWS.y, bitangentWS.z, halfvectorTS.x, halfvectorTS.y, halfvectorTS.z, float(surfaceId), float(tileIndex),
        anisotropic[0][0], anisotropic[0][1], anisotropic[1][0], anisotropic[1][1], axisAligned.x, axisAligned.y,
        anisotropicStable[0][0], anisotropicStable[0][1], anisotropicStable[1][0], anisotropicStable[1][1],
        axisAlignedStable.x, axisAlignedStable.y,
        kaplanyan.x, kaplanyan.y, isotropic, maxEigenvalue, sumEigenvalues, deferred, normalMapped,
        anisotropicNormalMapped[0][0], anisotropicNormalMapped[0][1], anisotropicNormalMapped[1][0], anisotropicNormalMapped[1][1],
        deltaX.x, deltaX.y, deltaX.z, deltaY.x, deltaY.y, deltaY.z, float(pixel.x), float(pixel.y)};
    uint base = (pixel.y * SIZE + pixel.x) * uint(STRIDE);
    for (int i = 0; i < STRIDE; ++i) specaaPixels[base + uint(i)] = values[i];
}
)";

// The pass's own defines beside the shared ones: tiles per row and the background's ID.
std::string quadDefines()
{
    return "#define TILES_X " + std::to_string(kImageSize / 8) + "u\n#define BACKGROUND " + std::to_string(kBackground) + "u\n";
}

const float* pixelAt(const float* pixels, std::uint32_t x, std::uint32_t y) { return pixels + (y * kImageSize + x) * kStride; }

// Every case's model at one pixel from its quad's shader inputs and surface IDs.
template <class T> void evaluateModel(const float* pixels, std::uint32_t x, std::uint32_t y, T* out)
{
    using model::Quad;
    using model::Vec2;
    using model::Vec3;
    auto quadPixel = [&](int i) {
        return pixelAt(pixels, (x & ~1U) + static_cast<std::uint32_t>(i & 1), (y & ~1U) + static_cast<std::uint32_t>(i >> 1));
    };
    auto load3 = [&](int offset) {
        Quad<Vec3<T>> quad;
        for (int i = 0; i < 4; ++i) {
            const float* p = quadPixel(i) + offset;
            quad[i] = Vec3<T>(T(p[0]), T(p[1]), T(p[2]));
        }
        return quad;
    };
    model::QuadSurfaces surfaces;
    for (int i = 0; i < 4; ++i) surfaces[i] = static_cast<std::uint32_t>(quadPixel(i)[kSurfaceId]);
    const model::QuadPixel pixel{static_cast<int>(x & 1U), static_cast<int>(y & 1U)};
    const auto normal = load3(kNormal);
    const auto tangent = load3(kTangent);
    const auto bitangent = load3(kBitangent);
    const auto halfvector = load3(kHalfvector);
    const Vec2<T> alpha2XY{T(kAlpha2X), T(kAlpha2Y)};
    const T sigma2 = T(kSigma2), kappa = T(kKappa), alpha2 = T(kAlpha2);
    const T defaultSigma2 = T(model::kDefaultSigma2), defaultKappa = T(model::kDefaultKappa);
    const model::Mat2<T> anisotropic = model::filterAnisotropicCompute(alpha2XY, halfvector, surfaces, pixel, sigma2);
    const Vec2<T> axisAligned = model::filterAxisAlignedCompute(alpha2XY, halfvector, surfaces, pixel, sigma2, kappa);
    const model::Mat2<T> anisotropicStable = model::filterAnisotropicStableCompute(alpha2XY, halfvector, surfaces, pixel, sigma2);
    const Vec2<T> axisAlignedStable = model::filterAxisAlignedStableCompute(alpha2XY, halfvector, surfaces, pixel, defaultSigma2, defaultKappa);
    const Vec2<T> kaplanyan = model::filterKaplanyan2016Compute(alpha2XY, halfvector, surfaces, pixel, defaultSigma2, defaultKappa);
    const model::Mat2<T> mapMatrix{Vec2<T>{T(kMapXX), T(kMapXY)}, Vec2<T>{T(kMapXY), T(kMapYY)}};
    const model::Mat2<T> anisotropicNormalMapped =
        model::filterAnisotropicNormalMappedCompute(alpha2XY, halfvector, mapMatrix, surfaces, pixel, sigma2);
    const Vec3<T> deltaX = model::quadDeltaX(normal, surfaces, pixel);
    const Vec3<T> deltaY = model::quadDeltaY(normal, surfaces, pixel);
    // The tile pixel: where lane `index` of workgroup (tile) `tile` belongs, from the index the shader used.
    const std::uint32_t tileIndex = static_cast<std::uint32_t>(pixelAt(pixels, x, y)[kTileIndex]);
    const model::TilePixel inTile = model::quadTilePixel(tileIndex);
    const T pixelX = T(static_cast<double>((x & ~7U) + inTile.x)), pixelY = T(static_cast<double>((y & ~7U) + inTile.y));
    const T values[kModelValues] = {
        anisotropic[0][0],
        anisotropic[1][0],
        anisotropic[0][1],
        anisotropic[1][1],
        axisAligned.x,
        axisAligned.y,
        anisotropicStable[0][0],
        anisotropicStable[1][0],
        anisotropicStable[0][1],
        anisotropicStable[1][1],
        axisAlignedStable.x,
        axisAlignedStable.y,
        kaplanyan.x,
        kaplanyan.y,
        model::filterIsotropicCompute(alpha2, normal, surfaces, pixel, defaultSigma2, defaultKappa),
        model::filterIsotropicMaxEigenvalueCompute(alpha2, normal, surfaces, pixel, sigma2, kappa),
        model::filterIsotropicSumEigenvaluesCompute(alpha2, normal, surfaces, pixel, sigma2, kappa),
        model::filterKaplanyan2016DeferredCompute(alpha2, normal, tangent, bitangent, normal, surfaces, pixel, sigma2, kappa),
        model::filterIsotropicNormalMappedCompute(alpha2, normal, T(kAverageNormalLength), surfaces, pixel, defaultSigma2, defaultKappa),
        anisotropicNormalMapped[0][0],
        anisotropicNormalMapped[1][0],
        anisotropicNormalMapped[0][1],
        anisotropicNormalMapped[1][1],
        deltaX.x,
        deltaX.y,
        deltaX.z,
        deltaY.x,
        deltaY.y,
        deltaY.z,
        pixelX,
        pixelY};
    for (int i = 0; i < kModelValues; ++i) out[i] = values[i];
}

// How each in-surface pixel's x and y differences were taken: own pair, the other pair, or none.
// The surfaces are built so that every way occurs; a pattern that lost one would test less.
void requireEveryDifferenceSource(const float* pixels)
{
    std::array<int, 3> sourcesX{}, sourcesY{};
    for (std::uint32_t y = 0; y < kImageSize; ++y) {
        for (std::uint32_t x = 0; x < kImageSize; ++x) {
            auto id = [&](std::uint32_t px, std::uint32_t py) { return pixelAt(pixels, px, py)[kSurfaceId]; };
            const float self = id(x, y);
            if (!(self == self) || self == static_cast<float>(kBackground)) continue; // NaN: not written
            const bool horizontal = id(x ^ 1U, y) == self, vertical = id(x, y ^ 1U) == self, diagonal = id(x ^ 1U, y ^ 1U) == self;
            ++sourcesX[horizontal ? 0 : (vertical && diagonal ? 1 : 2)];
            ++sourcesY[vertical ? 0 : (horizontal && diagonal ? 1 : 2)];
        }
    }
    for (int source = 0; source < 3; ++source) {
        if (sourcesX[source] == 0 || sourcesY[source] == 0) {
            throw Error("the compute-form pass's surfaces miss a way of differencing (" + std::to_string(source) + "): the test pattern is broken");
        }
    }
}

bool subgroupQuadInCompute(const VulkanContext& context)
{
    auto properties = context.physicalDevice().getProperties2<vk::PhysicalDeviceProperties2, vk::PhysicalDeviceSubgroupProperties>();
    const auto& subgroup = properties.get<vk::PhysicalDeviceSubgroupProperties>();
    return (subgroup.supportedStages & vk::ShaderStageFlagBits::eCompute) && (subgroup.supportedOperations & vk::SubgroupFeatureFlagBits::eQuad) &&
           subgroup.subgroupSize >= 4;
}

} // namespace

std::size_t quadCaseCount() { return kCases.size(); }

QuadPass runQuadCheck(const VulkanContext& context, const CompileRecipe& recipe, Language language)
{
    if (!subgroupQuadInCompute(context)) {
        throw Error("device " + context.info().name +
                    " lacks subgroup quad operations in compute, needed by the compute-form pass (--no-fragment skips it)");
    }
    ShaderSource source{language,
                        Stage::Compute,
                        withConstants(language == Language::Glsl ? kGlslCompute : kHlslCompute, kStride, quadDefines()),
                        std::string("compute-forms.") + languageName(language),
                        {}};
    QuadPass pass;
    pass.computeModule = recipe.compile(source);
    ComputePipeline pipeline = context.createComputePipeline(pass.computeModule, 1);

    HostBuffer pixels =
        context.createHostBuffer(std::uint64_t{kImageSize} * kImageSize * kStride * sizeof(float), vk::BufferUsageFlagBits::eStorageBuffer);
    std::memset(pixels.mapped, 0xff, pixels.size); // NaN: a pixel no lane wrote cannot pass
    VulkanContext::Submission submission(context);
    submission.dispatch(pipeline, {&pixels}, kTiles);
    submission.submit();
    submission.wait();

    const auto* data = static_cast<const float*>(pixels.mapped);
    requireEveryDifferenceSource(data);
    pass.cases = gatePixels<kModelValues>(
        data, kStride, kInputs, kCases, language, "quad",
        [](const float* pixels, std::uint32_t x, std::uint32_t y, auto* out) { evaluateModel(pixels, x, y, out); },
        [](const float* pixel, std::size_t c) {
            // The background's own results are NaN by construction: not in contract, not gated. A
            // pixel no lane wrote has a NaN surface ID, so it is neither background nor gated out:
            // it fails as a non-finite in-contract result. The tile pixel holds for every lane,
            // the background's included.
            const bool background = pixel[kSurfaceId] == static_cast<float>(kBackground);
            const bool tileCase = std::string(kCases[c].name) == "specaaQuadTilePixel";
            const bool inContract = tileCase || !background;
            return std::pair{inContract, inContract && (tileCase ? allFinite(pixel + kTileIndex, 1) : allFinite(pixel, kInputs))};
        });
    return pass;
}

} // namespace specaa
