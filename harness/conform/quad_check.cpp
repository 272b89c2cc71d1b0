#include "conform/quad_check.hpp"

#include "common/error.hpp"
#include "conform/form_pass.hpp"
#include "conform/pass_shaders.hpp"
#include "catalogue/inputs.hpp"
#include "specaa/model_compute.hpp"

#include <array>
#include <cstring>
#include <string_view>

namespace specaa {

namespace {

using namespace formpass; // the constants and image size shared with the fragment pass

// kImageSize^2 pixels: 8 x 8 tiles of 8 x 8 pixels, one workgroup of 64 lanes each.
constexpr std::uint32_t kTiles = (kImageSize / 8) * (kImageSize / 8);

// Per pixel the shader (conform/shaders/compute_forms.*) stores its inputs, then each case's
// result, in this order.
using enum ValueShape;
constexpr PassValue kValues[] = {
    {"normalWS", Vec3, nullptr},
    {"tangentWS", Vec3, nullptr},
    {"bitangentWS", Vec3, nullptr},
    {"halfvectorTS", Vec3, nullptr},
    {"surfaceId", Scalar, nullptr, true},
    {"tileIndex", Scalar, nullptr, true},
    {"anisotropic", Mat2, "specaaFilterAnisotropicCompute"},
    {"axisAligned", Vec2, "specaaFilterAxisAlignedCompute"},
    {"anisotropicStable", Mat2, "specaaFilterAnisotropicStableCompute"},
    {"axisAlignedStable", Vec2, "specaaFilterAxisAlignedStableCompute"},
    {"kaplanyan", Vec2, "specaaFilterKaplanyan2016Compute"},
    {"isotropic", Scalar, "specaaFilterIsotropicCompute"},
    {"maxEigenvalue", Scalar, "specaaFilterIsotropicMaxEigenvalueCompute"},
    {"sumEigenvalues", Scalar, "specaaFilterIsotropicSumEigenvaluesCompute"},
    {"deferred", Scalar, "specaaFilterKaplanyan2016DeferredCompute"},
    {"normalMapped", Scalar, "specaaFilterIsotropicNormalMappedCompute"},
    {"anisotropicNormalMapped", Mat2, "specaaFilterAnisotropicNormalMappedCompute"},
    {"deltaX", Vec3, "specaaQuadDeltaX"},
    {"deltaY", Vec3, "specaaQuadDeltaY"},
    {"pixel", Vec2, "specaaQuadTilePixel", true},
};
static_assert(isWellFormed(kValues));
const std::vector<FormCase> kCases = casesOf(kValues);
constexpr int kStride = strideOf(kValues);
constexpr int kInputs = inputCountOf(kValues);
constexpr int kSurfaceId = offsetOf(kValues, "surfaceId");
constexpr int kTileIndex = offsetOf(kValues, "tileIndex");
constexpr int kResultFloats = resultCountOf(kValues); // the gate's arrays are sized at compile time
constexpr int kNormal = offsetOf(kValues, "normalWS"), kTangent = offsetOf(kValues, "tangentWS");
constexpr int kBitangent = offsetOf(kValues, "bitangentWS"), kHalfvector = offsetOf(kValues, "halfvectorTS");

constexpr std::uint32_t kBackground = 65535; // no surface: NaN attributes, which must reach no neighbour

// The pass's own defines beside the shared ones: tiles per row and the background's ID.
std::string quadDefines()
{
    return "#define TILES_X " + std::to_string(kImageSize / 8) + "u\n#define BACKGROUND " + std::to_string(kBackground) + "u\n";
}

const float* pixelAt(const float* pixels, std::uint32_t x, std::uint32_t y) { return pixels + (std::size_t{y} * kImageSize + x) * kStride; }

// Every case's model at one pixel from its quad's shader inputs and surface IDs.
template <class T> void evaluateModel(const float* pixels, std::uint32_t x, std::uint32_t y, T* out)
{
    using model::Vec2;
    const auto quad = quadOf(pixels, kStride, x, y);
    model::QuadSurfaces surfaces;
    for (int i = 0; i < 4; ++i) surfaces[i] = static_cast<std::uint32_t>(quad[i][kSurfaceId]);
    const model::QuadPixel pixel{static_cast<int>(x & 1U), static_cast<int>(y & 1U)};
    const auto normal = quadVec3<T>(quad, kNormal);
    const auto tangent = quadVec3<T>(quad, kTangent);
    const auto bitangent = quadVec3<T>(quad, kBitangent);
    const auto halfvector = quadVec3<T>(quad, kHalfvector);
    const Vec2<T> alpha2XY{T(kAlpha2X), T(kAlpha2Y)};
    const T sigma2 = T(kSigma2), kappa = T(kKappa), alpha2 = T(kAlpha2);
    const T defaultSigma2 = T(model::kDefaultSigma2), defaultKappa = T(model::kDefaultKappa);
    const model::Mat2<T> mapMatrix{Vec2<T>{T(kMapXX), T(kMapXY)}, Vec2<T>{T(kMapXY), T(kMapYY)}};
    ModelValues<T> values(kValues, out);
    values.putMat2("anisotropic", model::filterAnisotropicCompute(alpha2XY, halfvector, surfaces, pixel, sigma2));
    values.putVec2("axisAligned", model::filterAxisAlignedCompute(alpha2XY, halfvector, surfaces, pixel, sigma2, kappa));
    values.putMat2("anisotropicStable", model::filterAnisotropicStableCompute(alpha2XY, halfvector, surfaces, pixel, sigma2));
    values.putVec2("axisAlignedStable", model::filterAxisAlignedStableCompute(alpha2XY, halfvector, surfaces, pixel, defaultSigma2, defaultKappa));
    values.putVec2("kaplanyan", model::filterKaplanyan2016Compute(alpha2XY, halfvector, surfaces, pixel, defaultSigma2, defaultKappa));
    values.put("isotropic", model::filterIsotropicCompute(alpha2, normal, surfaces, pixel, defaultSigma2, defaultKappa));
    values.put("maxEigenvalue", model::filterIsotropicMaxEigenvalueCompute(alpha2, normal, surfaces, pixel, sigma2, kappa));
    values.put("sumEigenvalues", model::filterIsotropicSumEigenvaluesCompute(alpha2, normal, surfaces, pixel, sigma2, kappa));
    values.put("deferred", model::filterKaplanyan2016DeferredCompute(alpha2, normal, tangent, bitangent, normal, surfaces, pixel, sigma2, kappa));
    values.put("normalMapped",
               model::filterIsotropicNormalMappedCompute(alpha2, normal, T(kAverageNormalLength), surfaces, pixel, defaultSigma2, defaultKappa));
    values.putMat2("anisotropicNormalMapped", model::filterAnisotropicNormalMappedCompute(alpha2XY, halfvector, mapMatrix, surfaces, pixel, sigma2));
    values.putVec3("deltaX", model::quadDeltaX(normal, surfaces, pixel));
    values.putVec3("deltaY", model::quadDeltaY(normal, surfaces, pixel));
    // The tile pixel: where the lane with the stored tile index belongs within this pixel's 8x8 tile.
    const std::uint32_t tileIndex = static_cast<std::uint32_t>(pixelAt(pixels, x, y)[kTileIndex]);
    const model::TilePixel inTile = model::quadTilePixel(tileIndex);
    values.putVec2("pixel", Vec2<T>{T(static_cast<double>((x & ~7U) + inTile.x)), T(static_cast<double>((y & ~7U) + inTile.y))});
    if (!values.complete()) throw Error("internal: the compute model leaves a stored result unwritten");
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
    const char* text = language == Language::Glsl ? passshaders::kComputeFormsGlsl : passshaders::kComputeFormsHlsl;
    ShaderSource source{language,
                        Stage::Compute,
                        withConstants(withPassValues(text, kValues, language), language, kStride, quadDefines()),
                        // A name without a folder: #include looks beside the includer's folder first.
                        std::string("compute_forms.") + (language == Language::Glsl ? "comp" : "hlsl"),
                        {}};
    QuadPass pass;
    pass.computeModule = recipe.compile(source);
    ComputePipeline pipeline = context.createComputePipeline(pass.computeModule, 1);

    HostBuffer pixels = context.createHostBuffer(std::uint64_t{kImageSize} * kImageSize * static_cast<std::uint64_t>(kStride) * sizeof(float),
                                                 vk::BufferUsageFlagBits::eStorageBuffer);
    std::memset(pixels.mapped, 0xff, pixels.size); // NaN: a pixel no lane wrote cannot pass
    VulkanContext::Submission submission(context);
    submission.dispatch(pipeline, {&pixels}, kTiles);
    submission.submit();
    submission.wait();

    const auto* data = static_cast<const float*>(pixels.mapped);
    requireEveryDifferenceSource(data);
    pass.cases = gatePixels<kResultFloats>(
        data, kValues, language, "quad", [](const float* pixels, std::uint32_t x, std::uint32_t y, auto* out) { evaluateModel(pixels, x, y, out); },
        [](const float* pixel, const FormCase& formCase) {
            // The background's own results are NaN by construction: not in contract, not gated. A
            // pixel no lane wrote has a NaN surface ID, so it is neither background nor gated out:
            // it fails as a non-finite in-contract result. The tile pixel holds for every lane,
            // the background's included.
            const bool background = pixel[kSurfaceId] == static_cast<float>(kBackground);
            const bool tileCase = std::string_view(formCase.name) == "specaaQuadTilePixel";
            const bool inContract = tileCase || !background;
            return std::pair{inContract, inContract && (tileCase ? allFinite(pixel + kTileIndex, 1) : allFinite(pixel, kInputs))};
        });
    return pass;
}

} // namespace specaa
