#include "conform/fragment_check.hpp"

#include "common/error.hpp"
#include "conform/form_pass.hpp"
#include "conform/pass_shaders.hpp"
#include "catalogue/inputs.hpp"
#include "specaa/model_fragment.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <iterator>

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
static_assert(isWellFormed(kValues));
static_assert(std::all_of(std::begin(kValues), std::end(kValues), [](const PassValue& value) { return !value.function || value.callArguments > 0; }),
              "every fragment form needs its call's argument count, for the macro that stands in for a skipped form");
const std::vector<FormCase> kForms = casesOf(kValues);
constexpr int kStride = strideOf(kValues);
constexpr int kInputs = inputCountOf(kValues);
constexpr int kResultFloats = resultCountOf(kValues); // the gate's arrays are sized at compile time
constexpr int kNormal = offsetOf(kValues, "normalWS"), kTangent = offsetOf(kValues, "tangentWS");
constexpr int kBitangent = offsetOf(kValues, "bitangentWS"), kHalfvector = offsetOf(kValues, "halfvectorTS");
constexpr int kFragCoord = offsetOf(kValues, "fragCoord");

// Evaluates every fragment form's model at one pixel from its quad's shader inputs.
template <class T> void evaluateModel(const float* pixels, std::uint32_t x, std::uint32_t y, T* out)
{
    using model::Vec2;
    const auto quad = quadOf(pixels, kStride, x, y);
    const auto fragCoord = quadVec2<T>(quad, kFragCoord);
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
        std::string zero;
        switch (value.shape) {
        case Scalar:
            zero = "0.0";
            break;
        case Vec2:
            zero = glsl ? "vec2(0.0)" : "float2(0.0, 0.0)";
            break;
        case Vec3:
            zero = glsl ? "vec3(0.0)" : "float3(0.0, 0.0, 0.0)";
            break;
        case Mat2:
            zero = glsl ? "mat2(0.0)" : "float2x2(0.0, 0.0, 0.0, 0.0)";
            break;
        }
        defines += std::string("#define ") + value.function + "(" + parameters + ") " + zero + "\n";
    }
    return defines;
}

// The fragment pass's shader compiled. A header that lacks forms, or that declares a skipped one,
// is the usual cause of a failure here (a web paste, a trimmed copy): such a failure becomes one
// line that names the forms and the options that check the others.
std::vector<std::uint32_t> compileFragmentPass(const CompileRecipe& recipe, Language language, const std::vector<std::string>& skipped)
{
    auto compile = [&](const std::vector<std::string>& skipping) {
        // A name without a folder: #include looks beside the includer's folder first.
        const std::string name = std::string("fragment_forms.") + (language == Language::Glsl ? "frag" : languageName(language));
        return recipe.compile({language, Stage::Fragment, fragmentPassSource(language, skipping), name, {}});
    };
    try {
        return compile(skipped);
    } catch (const Error& error) {
        const std::string message = error.what();
        if (language == Language::Wgsl) throw;
        // A skipped form the header declares: the macro standing in for it breaks the declaration.
        for (const std::string& name : skipped) {
            if (message.find(name) != std::string::npos && message.find("macro") != std::string::npos) {
                throw Error("--skip-fragment-form " + name + ": the headers declare " + name + "; skip only the forms they lack");
            }
        }
        // Forms the header lacks: each compile names one, glslang as 'NAME', Slang as an undefined
        // identifier whose source line it echoes (the quoted name may be cut off the end); skip it
        // and compile again, at most once per form, to name them all.
        auto namesForm = [](const std::string& failure, const char* name) {
            return failure.find(std::string("'") + name + "'") != std::string::npos ||
                   (failure.find("undefined identifier") != std::string::npos && failure.find(std::string(name) + "(") != std::string::npos);
        };
        std::vector<std::string> missing, skipping = skipped;
        std::string failure = message;
        for (std::size_t attempt = 0; attempt < kForms.size(); ++attempt) {
            const auto named = std::find_if(kForms.begin(), kForms.end(),
                                            [&](const FormCase& form) { return !isSkipped(skipping, form.name) && namesForm(failure, form.name); });
            if (named == kForms.end()) break;
            missing.push_back(named->name);
            skipping.push_back(named->name);
            try {
                (void)compile(skipping);
                failure.clear();
                break;
            } catch (const Error& next) {
                failure = next.what();
            }
        }
        if (missing.empty() || !failure.empty()) throw;
        std::string names, options;
        for (const std::string& name : missing) {
            names += (names.empty() ? "" : ", ") + name;
            options += " --skip-fragment-form " + name;
        }
        throw Error("the " + std::string(languageName(language)) + " headers lack the fragment form" + (missing.size() > 1 ? "s " : " ") + names +
                    ";" + options + " checks the others");
    }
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
    const char* text = language == Language::Glsl ? kFragmentFormsGlsl : language == Language::Hlsl ? kFragmentFormsHlsl : kFragmentFormsWgsl;
    // WGSL takes no skips (commands.cpp refuses them): it has no preprocessor to stand in for a form.
    return withConstants(withPassValues(text, kValues, language), language, kStride,
                         language == Language::Wgsl ? std::string() : skipDefines(skipped, language));
}

FragmentPass runFragmentCheck(const VulkanContext& context, const CompileRecipe& recipe, Language language, const std::vector<std::string>& skipped)
{
    if (!context.info().fragmentStoresAndAtomics) {
        throw Error("device " + context.info().name + " lacks fragmentStoresAndAtomics, needed by the fragment-form pass");
    }
    const vk::raii::Device& device = context.device();
    // Both stages by the recipe the compute wrappers take, so --compiler and --precise reach this pass.
    ShaderSource vertex{Language::Glsl, Stage::Vertex, passshaders::kFullscreenTriangleVert, "fullscreen_triangle.vert", {}};
    FragmentPass pass;
    pass.fragmentModule = compileFragmentPass(recipe, language, skipped);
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
    pass.cases = gatePixels<kResultFloats>(
        static_cast<const float*>(pixels.mapped), kValues, language, "fragment",
        [](const float* data, std::uint32_t x, std::uint32_t y, auto* out) { evaluateModel(data, x, y, out); },
        [](const float* pixel, const FormCase&) {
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
