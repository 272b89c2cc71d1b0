#include "conform/fragment_check.hpp"

#include "common/error.hpp"
#include "conform/form_pass.hpp"
#include "conform/pass_shaders.hpp"
#include "catalogue/inputs.hpp"
#include "specaa/model_fragment.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>

namespace specaa {

namespace {

using namespace formpass; // the constants and image size shared with the quad pass

// Per pixel the shader (conform/shaders/fragment_forms.*) stores its inputs, then each fragment
// form's result, in this order; callArguments: how many the shader passes the form.
using enum ValueShape;
constexpr PassValue kValues[] = {
    {"normalWS", Vec3, nullptr},
    {"tangentWS", Vec3, nullptr},
    {"bitangentWS", Vec3, nullptr},
    {"halfvectorTS", Vec3, nullptr},
    {"fragCoord", Vec2, nullptr},
    {"anisotropic", Mat2, "specaaFilterAnisotropicFragment", false, 3},
    {"axisAligned", Vec2, "specaaFilterAxisAlignedFragment", false, 4},
    {"anisotropicStable", Mat2, "specaaFilterAnisotropicStableFragment", false, 3},
    {"axisAlignedStable", Vec2, "specaaFilterAxisAlignedStableFragment", false, 2},
    {"kaplanyan", Vec2, "specaaFilterKaplanyan2016Fragment", false, 2},
    {"isotropic", Scalar, "specaaFilterIsotropicFragment", false, 2},
    {"maxEigenvalue", Scalar, "specaaFilterIsotropicMaxEigenvalueFragment", false, 4},
    {"sumEigenvalues", Scalar, "specaaFilterIsotropicSumEigenvaluesFragment", false, 4},
    {"deferred", Scalar, "specaaFilterKaplanyan2016DeferredFragment", false, 8},
    {"normalMapped", Scalar, "specaaFilterIsotropicNormalMappedFragment", false, 3},
    {"anisotropicNormalMapped", Mat2, "specaaFilterAnisotropicNormalMappedFragment", false, 4},
};
const std::vector<FormCase> kForms = casesOf(kValues);
constexpr int kStride = strideOf(kValues);
constexpr int kInputs = inputCountOf(kValues);
constexpr int kModelValues = resultCountOf(kValues); // the gate's arrays are sized at compile time

// withConstants for WGSL, which has no #define: the same names as `const` declarations.
std::string wgslConstants(const std::string& text, int stride)
{
    char constants[512];
    std::snprintf(constants, sizeof constants,
                  "const ALPHA2 = %.9g;\nconst ALPHA2X = %.9g;\nconst ALPHA2Y = %.9g;\nconst SIGMA2 = %.9g;\nconst KAPPA = %.9g;\n"
                  "const AVERAGE_NORMAL_LENGTH = %.9g;\nconst MAP_XX = %.9g;\nconst MAP_XY = %.9g;\nconst MAP_YY = %.9g;\n"
                  "const SIZE = %uu;\nconst STRIDE = %d;\n",
                  static_cast<double>(kAlpha2), static_cast<double>(kAlpha2X), static_cast<double>(kAlpha2Y), static_cast<double>(kSigma2),
                  static_cast<double>(kKappa), static_cast<double>(kAverageNormalLength), static_cast<double>(kMapXX), static_cast<double>(kMapXY),
                  static_cast<double>(kMapYY), kImageSize, stride);
    return constants + text;
}

// Evaluates every fragment form's model at one pixel from its quad's shader inputs.
template <class T> void evaluateModel(const float* pixels, std::uint32_t x, std::uint32_t y, T* out)
{
    using model::Quad;
    using model::Vec2;
    using model::Vec3;
    auto quadPixel = [&](int i) {
        const std::uint32_t px = (x & ~1U) + static_cast<std::uint32_t>(i & 1);
        const std::uint32_t py = (y & ~1U) + static_cast<std::uint32_t>(i >> 1);
        return pixels + (std::size_t{py} * kImageSize + px) * kStride;
    };
    auto load3 = [&](const char* variable) {
        const int offset = offsetOf(kValues, variable);
        Quad<Vec3<T>> quad;
        for (int i = 0; i < 4; ++i) {
            const float* p = quadPixel(i) + offset;
            quad[i] = Vec3<T>(T(p[0]), T(p[1]), T(p[2]));
        }
        return quad;
    };
    Quad<Vec2<T>> fragCoord;
    for (int i = 0; i < 4; ++i) {
        const float* p = quadPixel(i) + offsetOf(kValues, "fragCoord");
        fragCoord[i] = Vec2<T>(T(p[0]), T(p[1]));
    }
    const model::QuadPixel pixel{static_cast<int>(x & 1U), static_cast<int>(y & 1U)};
    const auto normal = load3("normalWS");
    const auto tangent = load3("tangentWS");
    const auto bitangent = load3("bitangentWS");
    const auto halfvector = load3("halfvectorTS");
    const Vec2<T> alpha2XY{T(kAlpha2X), T(kAlpha2Y)};
    const T sigma2 = T(kSigma2), kappa = T(kKappa), alpha2 = T(kAlpha2);
    const T defaultSigma2 = T(model::kDefaultSigma2), defaultKappa = T(model::kDefaultKappa);
    const model::Mat2<T> mapMatrix{Vec2<T>{T(kMapXX), T(kMapXY)}, Vec2<T>{T(kMapXY), T(kMapYY)}};
    ModelValues<T> values(kValues, out);
    values.putMat2("anisotropic", model::filterAnisotropicFragment(alpha2XY, halfvector, pixel, sigma2));
    values.putVec2("axisAligned", model::filterAxisAlignedFragment(alpha2XY, halfvector, pixel, sigma2, kappa));
    values.putMat2("anisotropicStable", model::filterAnisotropicStableFragment(alpha2XY, halfvector, pixel, sigma2));
    values.putVec2("axisAlignedStable", model::filterAxisAlignedStableFragment(alpha2XY, halfvector, pixel, defaultSigma2, defaultKappa));
    values.putVec2("kaplanyan", model::filterKaplanyan2016Fragment(alpha2XY, halfvector, pixel, defaultSigma2, defaultKappa));
    values.put("isotropic", model::filterIsotropicFragment(alpha2, normal, pixel, defaultSigma2, defaultKappa));
    values.put("maxEigenvalue", model::filterIsotropicMaxEigenvalueFragment(alpha2, normal, pixel, sigma2, kappa));
    values.put("sumEigenvalues", model::filterIsotropicSumEigenvaluesFragment(alpha2, normal, pixel, sigma2, kappa));
    values.put("deferred", model::filterKaplanyan2016DeferredFragment(alpha2, normal, tangent, bitangent, normal, fragCoord, pixel, sigma2, kappa));
    values.put("normalMapped",
               model::filterIsotropicNormalMappedFragment(alpha2, normal, T(kAverageNormalLength), pixel, defaultSigma2, defaultKappa));
    values.putMat2("anisotropicNormalMapped", model::filterAnisotropicNormalMappedFragment(alpha2XY, halfvector, mapMatrix, pixel, sigma2));
    if (!values.complete()) throw Error("internal: the fragment model leaves a stored result unwritten");
}

bool isSkipped(const std::vector<std::string>& skipped, const char* name) { return std::find(skipped.begin(), skipped.end(), name) != skipped.end(); }

// A macro per skipped form that stands for its call with zeros of the result's type. Defined
// before the header, it also rewrites a declaration of that name there (a compile error), so a
// form the header still has cannot be skipped.
std::string skipDefines(const std::vector<std::string>& skipped, Language language)
{
    std::string defines;
    for (const PassValue& value : kValues) {
        if (!value.function || !isSkipped(skipped, value.function)) continue;
        std::string parameters;
        for (int a = 0; a < value.callArguments; ++a) parameters += (a ? ", p" : "p") + std::to_string(a);
        const bool glsl = language == Language::Glsl;
        const std::string zero = value.shape == Scalar ? "0.0"
                                 : value.shape == Vec2 ? (glsl ? "vec2(0.0)" : "float2(0.0, 0.0)")
                                                       : (glsl ? "mat2(0.0)" : "float2x2(0.0, 0.0, 0.0, 0.0)");
        defines += std::string("#define ") + value.function + "(" + parameters + ") " + zero + "\n";
    }
    return defines;
}

} // namespace

bool isFragmentForm(const std::string& name)
{
    return std::any_of(kForms.begin(), kForms.end(), [&](const FormCase& form) { return name == form.name; });
}

std::size_t fragmentCaseCount(const std::vector<std::string>& skipped)
{
    return static_cast<std::size_t>(
        std::count_if(kForms.begin(), kForms.end(), [&](const FormCase& form) { return !isSkipped(skipped, form.name); }));
}

std::string fragmentPassSource(Language language, const std::vector<std::string>& skipped)
{
    using namespace passshaders;
    if (language == Language::Wgsl) return wgslConstants(withPassValues(kFragmentFormsWgsl, kValues, language), kStride);
    const char* text = language == Language::Glsl ? kFragmentFormsGlsl : kFragmentFormsHlsl;
    return withConstants(withPassValues(text, kValues, language), kStride, skipDefines(skipped, language));
}

FragmentPass runFragmentCheck(const VulkanContext& context, const CompileRecipe& recipe, Language language, const std::vector<std::string>& skipped)
{
    if (!context.info().fragmentStoresAndAtomics) {
        throw Error("device " + context.info().name + " lacks fragmentStoresAndAtomics, needed by the fragment-form pass");
    }
    const vk::raii::Device& device = context.device();
    // Both stages by the recipe the compute wrappers take, so --compiler and --precise reach this pass.
    ShaderSource vertex{Language::Glsl, Stage::Vertex, passshaders::kFullscreenTriangleVert, "harness/conform/shaders/fullscreen_triangle.vert", {}};
    ShaderSource fragment{language,
                          Stage::Fragment,
                          fragmentPassSource(language, skipped),
                          std::string("harness/conform/shaders/fragment_forms.") + (language == Language::Glsl ? "frag" : languageName(language)),
                          {}};
    FragmentPass pass;
    pass.fragmentModule = recipe.compile(fragment);
    vk::raii::ShaderModule vertexModule = context.createShaderModule(recipe.compile(vertex));
    vk::raii::ShaderModule fragmentModule = context.createShaderModule(pass.fragmentModule);

    HostBuffer pixels = context.createHostBuffer(std::uint64_t{kImageSize} * kImageSize * static_cast<std::uint64_t>(kStride) * sizeof(float),
                                                 vk::BufferUsageFlagBits::eStorageBuffer);
    std::memset(pixels.mapped, 0xff, pixels.size); // NaN: a pixel the draw missed cannot pass

    vk::DescriptorSetLayoutBinding binding(0, vk::DescriptorType::eStorageBuffer, 1, vk::ShaderStageFlagBits::eFragment);
    vk::raii::DescriptorSetLayout setLayout(device, vk::DescriptorSetLayoutCreateInfo({}, binding));
    vk::DescriptorSetLayout setLayoutHandle = *setLayout;
    vk::raii::PipelineLayout pipelineLayout(device, vk::PipelineLayoutCreateInfo({}, setLayoutHandle));

    vk::SubpassDescription subpass({}, vk::PipelineBindPoint::eGraphics);
    vk::SubpassDependency dependency(0, VK_SUBPASS_EXTERNAL, vk::PipelineStageFlagBits::eFragmentShader, vk::PipelineStageFlagBits::eHost,
                                     vk::AccessFlagBits::eShaderWrite, vk::AccessFlagBits::eHostRead);
    vk::raii::RenderPass renderPass(device, vk::RenderPassCreateInfo({}, {}, subpass, dependency));
    vk::FramebufferCreateInfo framebufferInfo({}, *renderPass, {}, kImageSize, kImageSize, 1);
    vk::raii::Framebuffer framebuffer(device, framebufferInfo);

    std::array<vk::PipelineShaderStageCreateInfo, 2> stages{
        vk::PipelineShaderStageCreateInfo({}, vk::ShaderStageFlagBits::eVertex, *vertexModule, "main"),
        vk::PipelineShaderStageCreateInfo({}, vk::ShaderStageFlagBits::eFragment, *fragmentModule, "main")};
    vk::PipelineVertexInputStateCreateInfo vertexInput;
    vk::PipelineInputAssemblyStateCreateInfo inputAssembly({}, vk::PrimitiveTopology::eTriangleList);
    vk::Viewport viewport(0.0F, 0.0F, static_cast<float>(kImageSize), static_cast<float>(kImageSize), 0.0F, 1.0F);
    vk::Rect2D scissor({0, 0}, {kImageSize, kImageSize});
    vk::PipelineViewportStateCreateInfo viewportState({}, viewport, scissor);
    vk::PipelineRasterizationStateCreateInfo rasterization({}, false, false, vk::PolygonMode::eFill, vk::CullModeFlagBits::eNone,
                                                           vk::FrontFace::eCounterClockwise, false, 0.0F, 0.0F, 0.0F, 1.0F);
    vk::PipelineMultisampleStateCreateInfo multisample({}, vk::SampleCountFlagBits::e1);
    vk::PipelineColorBlendStateCreateInfo colorBlend;
    vk::GraphicsPipelineCreateInfo pipelineInfo({}, stages, &vertexInput, &inputAssembly, nullptr, &viewportState, &rasterization, &multisample,
                                                nullptr, &colorBlend, nullptr, *pipelineLayout, *renderPass, 0);
    vk::raii::Pipeline pipeline(device, nullptr, pipelineInfo);

    vk::DescriptorPoolSize poolSize(vk::DescriptorType::eStorageBuffer, 1);
    vk::raii::DescriptorPool descriptorPool(device, vk::DescriptorPoolCreateInfo(vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet, 1, poolSize));
    vk::raii::DescriptorSets sets(device, vk::DescriptorSetAllocateInfo(*descriptorPool, setLayoutHandle));
    vk::DescriptorBufferInfo bufferInfo(*pixels.buffer, 0, VK_WHOLE_SIZE);
    device.updateDescriptorSets(vk::WriteDescriptorSet(*sets[0], 0, 0, vk::DescriptorType::eStorageBuffer, nullptr, bufferInfo), {});

    VulkanContext::Submission submission(context);
    const vk::raii::CommandBuffer& commands = submission.commands();
    commands.beginRenderPass(vk::RenderPassBeginInfo(*renderPass, *framebuffer, scissor), vk::SubpassContents::eInline);
    commands.bindPipeline(vk::PipelineBindPoint::eGraphics, *pipeline);
    commands.bindDescriptorSets(vk::PipelineBindPoint::eGraphics, *pipelineLayout, 0, *sets[0], {});
    commands.draw(3, 1, 0, 0);
    commands.endRenderPass();
    submission.submit();
    submission.wait();

    // A smooth surface, unit normals, a fixed light: every pixel is in contract, and one the draw
    // missed (still NaN) fails as a non-finite result.
    pass.cases = gatePixels<kModelValues>(
        static_cast<const float*>(pixels.mapped), kStride, kInputs, kForms, language, "fragment",
        [](const float* data, std::uint32_t x, std::uint32_t y, auto* out) { evaluateModel(data, x, y, out); },
        [](const float* pixel, std::size_t) {
            return std::pair{true, allFinite(pixel, kInputs)};
        });
    // A skipped form wrote zeros: its case is no result.
    std::vector<CaseResult> checked;
    for (std::size_t f = 0; f < kForms.size(); ++f) {
        if (!isSkipped(skipped, kForms[f].name)) checked.push_back(std::move(pass.cases[f]));
    }
    pass.cases = std::move(checked);
    return pass;
}

} // namespace specaa
