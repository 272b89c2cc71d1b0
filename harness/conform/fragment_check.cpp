#include "conform/fragment_check.hpp"

#include "common/error.hpp"
#include "conform/form_pass.hpp"
#include "catalogue/inputs.hpp"
#include "specaa/model_fragment.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>

namespace specaa {

namespace {

using namespace formpass; // the constants and image size shared with the quad pass

// Per pixel the shader writes its inputs, then each fragment form's result.
constexpr int kNormal = 0, kTangent = 3, kBitangent = 6, kHalfvector = 9, kFragCoord = 12;
constexpr int kResults = 14;
constexpr int kModelValues = 23; // the forms' result floats, in kForms order
const std::vector<FormCase> kForms{{{"specaaFilterAnisotropicFragment", 4},
                                    {"specaaFilterAxisAlignedFragment", 2},
                                    {"specaaFilterAnisotropicStableFragment", 4},
                                    {"specaaFilterAxisAlignedStableFragment", 2},
                                    {"specaaFilterKaplanyan2016Fragment", 2},
                                    {"specaaFilterIsotropicFragment", 1},
                                    {"specaaFilterIsotropicMaxEigenvalueFragment", 1},
                                    {"specaaFilterIsotropicSumEigenvaluesFragment", 1},
                                    {"specaaFilterKaplanyan2016DeferredFragment", 1},
                                    {"specaaFilterIsotropicNormalMappedFragment", 1},
                                    {"specaaFilterAnisotropicNormalMappedFragment", 4}}};

const char* kVertexShader = R"(#version 450
// A triangle covering the whole viewport.
void main()
{
    vec2 corner = vec2(float((gl_VertexIndex << 1) & 2), float(gl_VertexIndex & 2));
    gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
}
)";

// The surface: a height field z = A sin(kx x) sin(ky y) over pixel coordinates, seen from above,
// lit from a fixed direction: curvature varies in strength and orientation across the image.
const char* kGlslFragment = R"(#version 450
#extension GL_GOOGLE_include_directive : require
#include "specaa_fragment.glsl"
layout(std430, set = 0, binding = 0) writeonly buffer SpecaaPixels { float specaaPixels[]; };
void main()
{
    vec2 fragCoord = gl_FragCoord.xy;
    const vec2 frequency = vec2(0.29, 0.19);
    const float amplitude = 2.5;
    vec2 phase = fragCoord * frequency;
    vec2 slope = amplitude * frequency * vec2(cos(phase.x) * sin(phase.y), sin(phase.x) * cos(phase.y));
    vec3 normalWS = normalize(vec3(-slope, 1.0));
    vec3 tangentWS = normalize(vec3(1.0, 0.0, slope.x));
    vec3 bitangentWS = cross(normalWS, tangentWS);
    vec3 halfvectorTS = specaaHalfvectorTS(tangentWS, bitangentWS, normalWS, vec3(0.0, 0.0, 1.0), normalize(vec3(0.3, 0.2, 1.0)));
    mat2 anisotropic = specaaFilterAnisotropicFragment(vec2(ALPHA2X, ALPHA2Y), halfvectorTS, SIGMA2);
    vec2 axisAligned = specaaFilterAxisAlignedFragment(vec2(ALPHA2X, ALPHA2Y), halfvectorTS, SIGMA2, KAPPA);
    mat2 anisotropicStable = specaaFilterAnisotropicStableFragment(vec2(ALPHA2X, ALPHA2Y), halfvectorTS, SIGMA2);
    vec2 axisAlignedStable = specaaFilterAxisAlignedStableFragment(vec2(ALPHA2X, ALPHA2Y), halfvectorTS);
    vec2 kaplanyan = specaaFilterKaplanyan2016Fragment(vec2(ALPHA2X, ALPHA2Y), halfvectorTS);
    float isotropic = specaaFilterIsotropicFragment(ALPHA2, normalWS);
    float maxEigenvalue = specaaFilterIsotropicMaxEigenvalueFragment(ALPHA2, normalWS, SIGMA2, KAPPA);
    float sumEigenvalues = specaaFilterIsotropicSumEigenvaluesFragment(ALPHA2, normalWS, SIGMA2, KAPPA);
    float deferred = specaaFilterKaplanyan2016DeferredFragment(ALPHA2, normalWS, tangentWS, bitangentWS, normalWS, fragCoord, SIGMA2, KAPPA);
    float normalMapped = specaaFilterIsotropicNormalMappedFragment(ALPHA2, normalWS, AVERAGE_NORMAL_LENGTH);
    mat2 anisotropicNormalMapped = specaaFilterAnisotropicNormalMappedFragment(vec2(ALPHA2X, ALPHA2Y), halfvectorTS, mat2(MAP_XX, MAP_XY, MAP_XY, MAP_YY), SIGMA2);
    float values[STRIDE] = float[STRIDE](normalWS.x, normalWS.y, normalWS.z, tangentWS.x, tangentWS.y, tangentWS.z,
        bitangentWS.x, bitangentWS.y, bitangentWS.z, halfvectorTS.x, halfvectorTS.y, halfvectorTS.z, fragCoord.x, fragCoord.y,
        anisotropic[0][0], anisotropic[1][0], anisotropic[0][1], anisotropic[1][1], axisAligned.x, axisAligned.y,
        anisotropicStable[0][0], anisotropicStable[1][0], anisotropicStable[0][1], anisotropicStable[1][1],
        axisAlignedStable.x, axisAlignedStable.y,
        kaplanyan.x, kaplanyan.y, isotropic, maxEigenvalue, sumEigenvalues, deferred, normalMapped,
        anisotropicNormalMapped[0][0], anisotropicNormalMapped[1][0], anisotropicNormalMapped[0][1], anisotropicNormalMapped[1][1]);
    uint base = (uint(fragCoord.y) * SIZE + uint(fragCoord.x)) * uint(STRIDE);
    for (int i = 0; i < STRIDE; ++i) specaaPixels[base + uint(i)] = values[i];
}
)";

const char* kHlslFragment = R"(#include "specaa_fragment.hlsl"
[[vk::binding(0, 0)]] RWStructuredBuffer<float> specaaPixels;
void main(float4 position : SV_Position)
{
    float2 fragCoord = position.xy;
    const float2 frequency = float2(0.29, 0.19);
    const float amplitude = 2.5;
    float2 phase = fragCoord * frequency;
    float2 slope = amplitude * frequency * float2(cos(phase.x) * sin(phase.y), sin(phase.x) * cos(phase.y));
    float3 normalWS = normalize(float3(-slope, 1.0));
    float3 tangentWS = normalize(float3(1.0, 0.0, slope.x));
    float3 bitangentWS = cross(normalWS, tangentWS);
    float3 halfvectorTS = specaaHalfvectorTS(tangentWS, bitangentWS, normalWS, float3(0.0, 0.0, 1.0), normalize(float3(0.3, 0.2, 1.0)));
    float2x2 anisotropic = specaaFilterAnisotropicFragment(float2(ALPHA2X, ALPHA2Y), halfvectorTS, SIGMA2);
    float2 axisAligned = specaaFilterAxisAlignedFragment(float2(ALPHA2X, ALPHA2Y), halfvectorTS, SIGMA2, KAPPA);
    float2x2 anisotropicStable = specaaFilterAnisotropicStableFragment(float2(ALPHA2X, ALPHA2Y), halfvectorTS, SIGMA2);
    float2 axisAlignedStable = specaaFilterAxisAlignedStableFragment(float2(ALPHA2X, ALPHA2Y), halfvectorTS);
    float2 kaplanyan = specaaFilterKaplanyan2016Fragment(float2(ALPHA2X, ALPHA2Y), halfvectorTS);
    float isotropic = specaaFilterIsotropicFragment(ALPHA2, normalWS);
    float maxEigenvalue = specaaFilterIsotropicMaxEigenvalueFragment(ALPHA2, normalWS, SIGMA2, KAPPA);
    float sumEigenvalues = specaaFilterIsotropicSumEigenvaluesFragment(ALPHA2, normalWS, SIGMA2, KAPPA);
    float deferred = specaaFilterKaplanyan2016DeferredFragment(ALPHA2, normalWS, tangentWS, bitangentWS, normalWS, fragCoord, SIGMA2, KAPPA);
    float normalMapped = specaaFilterIsotropicNormalMappedFragment(ALPHA2, normalWS, AVERAGE_NORMAL_LENGTH);
    float2x2 anisotropicNormalMapped = specaaFilterAnisotropicNormalMappedFragment(float2(ALPHA2X, ALPHA2Y), halfvectorTS, float2x2(MAP_XX, MAP_XY, MAP_XY, MAP_YY), SIGMA2);
    float values[STRIDE] = {normalWS.x, normalWS.y, normalWS.z, tangentWS.x, tangentWS.y, tangentWS.z,
        bitangentWS.x, bitangentWS.y, bitangentWS.z, halfvectorTS.x, halfvectorTS.y, halfvectorTS.z, fragCoord.x, fragCoord.y,
        anisotropic[0][0], anisotropic[0][1], anisotropic[1][0], anisotropic[1][1], axisAligned.x, axisAligned.y,
        anisotropicStable[0][0], anisotropicStable[0][1], anisotropicStable[1][0], anisotropicStable[1][1],
        axisAlignedStable.x, axisAlignedStable.y,
        kaplanyan.x, kaplanyan.y, isotropic, maxEigenvalue, sumEigenvalues, deferred, normalMapped,
        anisotropicNormalMapped[0][0], anisotropicNormalMapped[0][1], anisotropicNormalMapped[1][0], anisotropicNormalMapped[1][1]};
    uint base = (uint(fragCoord.y) * SIZE + uint(fragCoord.x)) * uint(STRIDE);
    for (int i = 0; i < STRIDE; ++i) specaaPixels[base + uint(i)] = values[i];
}
)";

// WGSL: the same surface and calls (the Default forms where the others take the short overloads);
// the constants come as `const` declarations in front (wgslConstants), the files as the paste.
const char* kWgslFragment = R"(#include "specaa.wgsl"
#include "specaa_fragment.wgsl"
@group(0) @binding(0) var<storage, read_write> specaaPixels: array<f32>;
@fragment
fn main(@builtin(position) position: vec4f) {
    let fragCoord = position.xy;
    let frequency = vec2f(0.29, 0.19);
    let amplitude = 2.5;
    let phase = fragCoord * frequency;
    let slope = amplitude * frequency * vec2f(cos(phase.x) * sin(phase.y), sin(phase.x) * cos(phase.y));
    let normalWS = normalize(vec3f(-slope, 1.0));
    let tangentWS = normalize(vec3f(1.0, 0.0, slope.x));
    let bitangentWS = cross(normalWS, tangentWS);
    let halfvectorTS = specaaHalfvectorTS(tangentWS, bitangentWS, normalWS, vec3f(0.0, 0.0, 1.0), normalize(vec3f(0.3, 0.2, 1.0)));
    let anisotropic = specaaFilterAnisotropicFragment(vec2f(ALPHA2X, ALPHA2Y), halfvectorTS, SIGMA2);
    let axisAligned = specaaFilterAxisAlignedFragment(vec2f(ALPHA2X, ALPHA2Y), halfvectorTS, SIGMA2, KAPPA);
    let anisotropicStable = specaaFilterAnisotropicStableFragment(vec2f(ALPHA2X, ALPHA2Y), halfvectorTS, SIGMA2);
    let axisAlignedStable = specaaFilterAxisAlignedStableFragmentDefault(vec2f(ALPHA2X, ALPHA2Y), halfvectorTS);
    let kaplanyan = specaaFilterKaplanyan2016FragmentDefault(vec2f(ALPHA2X, ALPHA2Y), halfvectorTS);
    let isotropic = specaaFilterIsotropicFragmentDefault(ALPHA2, normalWS);
    let maxEigenvalue = specaaFilterIsotropicMaxEigenvalueFragment(ALPHA2, normalWS, SIGMA2, KAPPA);
    let sumEigenvalues = specaaFilterIsotropicSumEigenvaluesFragment(ALPHA2, normalWS, SIGMA2, KAPPA);
    let deferred = specaaFilterKaplanyan2016DeferredFragment(ALPHA2, normalWS, tangentWS, bitangentWS, normalWS, fragCoord, SIGMA2, KAPPA);
    let normalMapped = specaaFilterIsotropicNormalMappedFragmentDefault(ALPHA2, normalWS, AVERAGE_NORMAL_LENGTH);
    let anisotropicNormalMapped = specaaFilterAnisotropicNormalMappedFragment(vec2f(ALPHA2X, ALPHA2Y), halfvectorTS, mat2x2f(MAP_XX, MAP_XY, MAP_XY, MAP_YY), SIGMA2);
    var values = array<f32, STRIDE>(normalWS.x, normalWS.y, normalWS.z, tangentWS.x, tangentWS.y, tangentWS.z,
        bitangentWS.x, bitangentWS.y, bitangentWS.z, halfvectorTS.x, halfvectorTS.y, halfvectorTS.z, fragCoord.x, fragCoord.y,
        anisotropic[0][0], anisotropic[1][0], anisotropic[0][1], anisotropic[1][1], axisAligned.x, axisAligned.y,
        anisotropicStable[0][0], anisotropicStable[1][0], anisotropicStable[0][1], anisotropicStable[1][1],
        axisAlignedStable.x, axisAlignedStable.y,
        kaplanyan.x, kaplanyan.y, isotropic, maxEigenvalue, sumEigenvalues, deferred, normalMapped,
        anisotropicNormalMapped[0][0], anisotropicNormalMapped[1][0], anisotropicNormalMapped[0][1], anisotropicNormalMapped[1][1]);
    let base = (u32(fragCoord.y) * SIZE + u32(fragCoord.x)) * u32(STRIDE);
    for (var i = 0u; i < u32(STRIDE); i++) {
        specaaPixels[base + i] = values[i];
    }
}
)";

// withConstants for WGSL, which has no #define: the same names as `const` declarations.
std::string wgslConstants(const char* text, int stride)
{
    char constants[512];
    std::snprintf(constants, sizeof constants,
                  "const ALPHA2 = %.9g;\nconst ALPHA2X = %.9g;\nconst ALPHA2Y = %.9g;\nconst SIGMA2 = %.9g;\nconst KAPPA = %.9g;\n"
                  "const AVERAGE_NORMAL_LENGTH = %.9g;\nconst MAP_XX = %.9g;\nconst MAP_XY = %.9g;\nconst MAP_YY = %.9g;\n"
                  "const SIZE = %uu;\nconst STRIDE = %d;\n",
                  static_cast<double>(kAlpha2), static_cast<double>(kAlpha2X), static_cast<double>(kAlpha2Y), static_cast<double>(kSigma2),
                  static_cast<double>(kKappa), static_cast<double>(kAverageNormalLength), static_cast<double>(kMapXX), static_cast<double>(kMapXY),
                  static_cast<double>(kMapYY), kImageSize, stride);
    return constants + std::string(text);
}

// Evaluates every fragment form's model at one pixel from its quad's shader inputs.
template <class T> void evaluateModel(const float* pixels, std::uint32_t x, std::uint32_t y, T* out)
{
    using model::Quad;
    using model::Vec2;
    using model::Vec3;
    const std::uint32_t stride = kResults + kModelValues;
    auto load3 = [&](int offset) {
        Quad<Vec3<T>> quad;
        for (int i = 0; i < 4; ++i) {
            const std::uint32_t px = (x & ~1U) + static_cast<std::uint32_t>(i & 1);
            const std::uint32_t py = (y & ~1U) + static_cast<std::uint32_t>(i >> 1);
            const float* p = pixels + (py * kImageSize + px) * stride + offset;
            quad[i] = Vec3<T>(T(p[0]), T(p[1]), T(p[2]));
        }
        return quad;
    };
    Quad<Vec2<T>> fragCoord;
    for (int i = 0; i < 4; ++i) {
        Vec3<T> v = load3(kFragCoord)[i];
        fragCoord[i] = Vec2<T>(v.x, v.y);
    }
    const model::QuadPixel pixel{static_cast<int>(x & 1U), static_cast<int>(y & 1U)};
    const auto normal = load3(kNormal);
    const auto tangent = load3(kTangent);
    const auto bitangent = load3(kBitangent);
    const auto halfvector = load3(kHalfvector);
    const Vec2<T> alpha2XY{T(kAlpha2X), T(kAlpha2Y)};
    const T sigma2 = T(kSigma2), kappa = T(kKappa), alpha2 = T(kAlpha2);
    const T defaultSigma2 = T(model::kDefaultSigma2), defaultKappa = T(model::kDefaultKappa);
    model::Mat2<T> anisotropic = model::filterAnisotropicFragment(alpha2XY, halfvector, pixel, sigma2);
    Vec2<T> axisAligned = model::filterAxisAlignedFragment(alpha2XY, halfvector, pixel, sigma2, kappa);
    model::Mat2<T> anisotropicStable = model::filterAnisotropicStableFragment(alpha2XY, halfvector, pixel, sigma2);
    Vec2<T> axisAlignedStable = model::filterAxisAlignedStableFragment(alpha2XY, halfvector, pixel, defaultSigma2, defaultKappa);
    Vec2<T> kaplanyan = model::filterKaplanyan2016Fragment(alpha2XY, halfvector, pixel, defaultSigma2, defaultKappa);
    const model::Mat2<T> mapMatrix{Vec2<T>{T(kMapXX), T(kMapXY)}, Vec2<T>{T(kMapXY), T(kMapYY)}};
    model::Mat2<T> anisotropicNormalMapped = model::filterAnisotropicNormalMappedFragment(alpha2XY, halfvector, mapMatrix, pixel, sigma2);
    T values[kModelValues] = {anisotropic[0][0],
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
                              model::filterIsotropicFragment(alpha2, normal, pixel, defaultSigma2, defaultKappa),
                              model::filterIsotropicMaxEigenvalueFragment(alpha2, normal, pixel, sigma2, kappa),
                              model::filterIsotropicSumEigenvaluesFragment(alpha2, normal, pixel, sigma2, kappa),
                              model::filterKaplanyan2016DeferredFragment(alpha2, normal, tangent, bitangent, normal, fragCoord, pixel, sigma2, kappa),
                              model::filterIsotropicNormalMappedFragment(alpha2, normal, T(kAverageNormalLength), pixel, defaultSigma2, defaultKappa),
                              anisotropicNormalMapped[0][0],
                              anisotropicNormalMapped[1][0],
                              anisotropicNormalMapped[0][1],
                              anisotropicNormalMapped[1][1]};
    for (int i = 0; i < kModelValues; ++i) out[i] = values[i];
}

// The arguments each form takes where the shaders above call it, in kForms order: a skipped form
// becomes a macro of that many parameters.
constexpr std::array<int, 11> kCallArguments{3, 4, 3, 2, 2, 2, 4, 4, 8, 3, 4};

bool isSkipped(const std::vector<std::string>& skipped, const char* name) { return std::find(skipped.begin(), skipped.end(), name) != skipped.end(); }

// A macro per skipped form that stands for its call with zeros of the result's type. Defined
// before the header, it also rewrites a declaration of that name there (a compile error), so a
// form the header still has cannot be skipped.
std::string skipDefines(const std::vector<std::string>& skipped, Language language)
{
    std::string defines;
    for (std::size_t f = 0; f < kForms.size(); ++f) {
        if (!isSkipped(skipped, kForms[f].name)) continue;
        std::string parameters;
        for (int a = 0; a < kCallArguments[f]; ++a) parameters += (a ? ", p" : "p") + std::to_string(a);
        const bool glsl = language == Language::Glsl;
        const int width = kForms[f].width;
        const std::string zero = width == 1   ? "0.0"
                                 : width == 2 ? (glsl ? "vec2(0.0)" : "float2(0.0, 0.0)")
                                              : (glsl ? "mat2(0.0)" : "float2x2(0.0, 0.0, 0.0, 0.0)");
        defines += std::string("#define ") + kForms[f].name + "(" + parameters + ") " + zero + "\n";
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
    const int stride32 = kResults + kModelValues;
    return language == Language::Wgsl
               ? wgslConstants(kWgslFragment, stride32)
               : withConstants(language == Language::Glsl ? kGlslFragment : kHlslFragment, stride32, skipDefines(skipped, language));
}

FragmentPass runFragmentCheck(const VulkanContext& context, const CompileRecipe& recipe, Language language, const std::vector<std::string>& skipped)
{
    if (kForms.size() != kCallArguments.size()) throw Error("internal: a fragment form without its argument count");
    if (!context.info().fragmentStoresAndAtomics) {
        throw Error("device " + context.info().name + " lacks fragmentStoresAndAtomics, needed by the fragment-form pass");
    }
    const vk::raii::Device& device = context.device();
    const std::uint32_t stride = kResults + kModelValues;

    // Both stages by the recipe the compute wrappers take, so --compiler and --precise reach this pass.
    ShaderSource vertex{Language::Glsl, Stage::Vertex, kVertexShader, "fullscreen-triangle.vert", {}};
    ShaderSource fragment{
        language, Stage::Fragment, fragmentPassSource(language, skipped), std::string("fragment-forms.") + languageName(language), {}};
    FragmentPass pass;
    pass.fragmentModule = recipe.compile(fragment);
    vk::raii::ShaderModule vertexModule = context.createShaderModule(recipe.compile(vertex));
    vk::raii::ShaderModule fragmentModule = context.createShaderModule(pass.fragmentModule);

    HostBuffer pixels =
        context.createHostBuffer(std::uint64_t{kImageSize} * kImageSize * stride * sizeof(float), vk::BufferUsageFlagBits::eStorageBuffer);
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
        static_cast<const float*>(pixels.mapped), stride, kResults, kForms, language, "fragment",
        [](const float* data, std::uint32_t x, std::uint32_t y, auto* out) { evaluateModel(data, x, y, out); },
        [](const float* pixel, std::size_t) {
            return std::pair{true, allFinite(pixel, kResults)};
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
