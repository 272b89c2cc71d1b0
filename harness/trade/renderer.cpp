#include "trade/renderer.hpp"

#include "gpu/compiler.hpp"
#include "common/error.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>

namespace specaa::trade {

namespace {

constexpr std::uint32_t kMaxSize = 8192;

const char* kVertexShader = R"(#version 450
// A triangle covering the whole viewport.
void main()
{
    vec2 corner = vec2(float((gl_VertexIndex << 1) & 2), float(gl_VertexIndex & 2));
    gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
}
)";

vk::Format formatOf(Renderer::Target target)
{
    return target == Renderer::Target::Readback ? vk::Format::eR32G32B32A32Sfloat : vk::Format::eR16G16B16A16Sfloat;
}

std::uint32_t deviceLocalType(const VulkanContext& context, std::uint32_t typeBits)
{
    auto memory = context.physicalDevice().getMemoryProperties();
    for (std::uint32_t i = 0; i < memory.memoryTypeCount; ++i) {
        if ((typeBits & (1U << i)) && (memory.memoryTypes[i].propertyFlags & vk::MemoryPropertyFlagBits::eDeviceLocal)) return i;
    }
    for (std::uint32_t i = 0; i < memory.memoryTypeCount; ++i) {
        if (typeBits & (1U << i)) return i;
    }
    throw Error("device " + context.info().name + " has no memory type for a render target");
}

// The statistics of the pipeline's executable for `stage`, where the device reports them.
std::vector<PipelineStatistic> executableStatistics(const VulkanContext& context, const vk::raii::Pipeline& pipeline, vk::ShaderStageFlagBits stage)
{
    std::vector<PipelineStatistic> statistics;
    if (!context.info().pipelineExecutableInfo) return statistics;
    const vk::raii::Device& device = context.device();
    auto executables = device.getPipelineExecutablePropertiesKHR(vk::PipelineInfoKHR(*pipeline));
    for (std::uint32_t i = 0; i < executables.size(); ++i) {
        if (!(executables[i].stages & stage)) continue;
        for (const auto& statistic : device.getPipelineExecutableStatisticsKHR(vk::PipelineExecutableInfoKHR(*pipeline, i))) {
            PipelineStatistic entry;
            entry.name = statistic.name.data();
            switch (statistic.format) {
            case vk::PipelineExecutableStatisticFormatKHR::eBool32:
                entry.value = statistic.value.b32;
                break;
            case vk::PipelineExecutableStatisticFormatKHR::eInt64:
                entry.value = static_cast<double>(statistic.value.i64);
                break;
            case vk::PipelineExecutableStatisticFormatKHR::eUint64:
                entry.value = static_cast<double>(statistic.value.u64);
                break;
            case vk::PipelineExecutableStatisticFormatKHR::eFloat64:
                entry.value = statistic.value.f64;
                break;
            }
            statistics.push_back(entry);
        }
    }
    return statistics;
}

} // namespace

struct Renderer::Pipeline {
    vk::raii::ShaderModule module = nullptr;
    vk::raii::ShaderModule vertexModule = nullptr; // mesh pipelines' own vertex shader
    vk::raii::Pipeline pipeline = nullptr;
    Target target = Target::Readback;
    bool compute = false;
    bool mesh = false;
    std::vector<std::vector<MeshSample>> samples; // mesh pipelines: accumulated passes per half (empty: one pass)
    std::vector<PipelineStatistic> statistics;
};

struct Renderer::Texture {
    vk::raii::Image image = nullptr;
    vk::raii::DeviceMemory memory = nullptr;
    vk::raii::ImageView view = nullptr;
};

struct Renderer::Mesh {
    HostBuffer vertices, indices;
    std::uint32_t indexCount = 0;
};

constexpr vk::Format kDepthFormat = vk::Format::eD32Sfloat;

struct Renderer::Target2D {
    Target kind = Target::Readback;
    bool storage = false; // a compute pass's storage image (descriptorSet), else a colour attachment (framebuffer)
    bool mesh = false;    // with a depth attachment, for mesh pipelines' render passes
    vk::raii::Image depthImage = nullptr;
    vk::raii::DeviceMemory depthMemory = nullptr;
    vk::raii::ImageView depthView = nullptr;
    std::uint32_t width = 0, height = 0;
    vk::raii::Image image = nullptr;
    vk::raii::DeviceMemory memory = nullptr;
    vk::raii::ImageView view = nullptr;
    vk::raii::Framebuffer framebuffer = nullptr;
    vk::raii::DescriptorSet descriptorSet = nullptr;
};

Renderer::Renderer(const VulkanContext& context, const CompileRecipe& recipe, float maxAnisotropy) : context_(context), maxAnisotropy_(maxAnisotropy)
{
    const vk::raii::Device& device = context_.device();
    vertexModule_ = context_.createShaderModule(recipe.compile({Language::Glsl, Stage::Vertex, kVertexShader, "trade-fullscreen.vert", {}}));
    // Both graphics stages: a mesh pipeline's vertex shader moves the camera by the frame's offset.
    vk::PushConstantRange pushConstants(vk::ShaderStageFlagBits::eVertex | vk::ShaderStageFlagBits::eFragment, 0, sizeof(FrameConstants));
    const auto& limits = context_.physicalDevice().getProperties().limits;
    if (limits.maxPerStageDescriptorSamplers < kMaxTextures || limits.maxPerStageDescriptorSampledImages < kMaxTextures) {
        throw Error("device " + context_.info().name + " allows fewer than " + std::to_string(kMaxTextures) + " sampled images per stage (" +
                    std::to_string(limits.maxPerStageDescriptorSamplers) + ")");
    }
    vk::DescriptorSetLayoutBinding textures(0, vk::DescriptorType::eCombinedImageSampler, kMaxTextures,
                                            vk::ShaderStageFlagBits::eFragment | vk::ShaderStageFlagBits::eCompute);
    textureSetLayout_ = vk::raii::DescriptorSetLayout(device, vk::DescriptorSetLayoutCreateInfo({}, textures));
    vk::DescriptorPoolSize poolSize(vk::DescriptorType::eCombinedImageSampler, kMaxTextures);
    texturePool_ = vk::raii::DescriptorPool(device, vk::DescriptorPoolCreateInfo(vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet, 1, poolSize));
    vk::DescriptorSetLayout setLayout = *textureSetLayout_;
    textureSet_ = std::move(vk::raii::DescriptorSets(device, vk::DescriptorSetAllocateInfo(*texturePool_, setLayout)).front());
    if (maxAnisotropy_ < 1 || (maxAnisotropy_ > 1 && (!context_.info().samplerAnisotropy || maxAnisotropy_ > context_.info().maxSamplerAnisotropy))) {
        char text[160];
        std::snprintf(text, sizeof text, "--max-anisotropy: device %.60s allows 1 to %g", context_.info().name.c_str(),
                      double(context_.info().maxSamplerAnisotropy));
        throw Error(text);
    }
    const bool anisotropic = maxAnisotropy_ > 1;
    sampler_ = vk::raii::Sampler(device, vk::SamplerCreateInfo({}, vk::Filter::eLinear, vk::Filter::eLinear, vk::SamplerMipmapMode::eLinear,
                                                               vk::SamplerAddressMode::eRepeat, vk::SamplerAddressMode::eRepeat,
                                                               vk::SamplerAddressMode::eRepeat, 0.0F, anisotropic, maxAnisotropy_, false,
                                                               vk::CompareOp::eNever, 0.0F, VK_LOD_CLAMP_NONE));
    layout_ = vk::raii::PipelineLayout(device, vk::PipelineLayoutCreateInfo({}, setLayout, pushConstants));
    // The compute pass: the same textures, and its target as a storage image (one set per target:
    // at most one per kind is alive).
    vk::DescriptorSetLayoutBinding storageImage(0, vk::DescriptorType::eStorageImage, 1, vk::ShaderStageFlagBits::eCompute);
    storageSetLayout_ = vk::raii::DescriptorSetLayout(device, vk::DescriptorSetLayoutCreateInfo({}, storageImage));
    vk::DescriptorPoolSize storagePoolSize(vk::DescriptorType::eStorageImage, 2);
    storagePool_ =
        vk::raii::DescriptorPool(device, vk::DescriptorPoolCreateInfo(vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet, 2, storagePoolSize));
    std::array<vk::DescriptorSetLayout, 2> computeSets{setLayout, *storageSetLayout_};
    vk::PushConstantRange computePushConstants(vk::ShaderStageFlagBits::eCompute, 0, sizeof(FrameConstants));
    computeLayout_ = vk::raii::PipelineLayout(device, vk::PipelineLayoutCreateInfo({}, computeSets, computePushConstants));
    setTextures({});
    for (Target target : {Target::Readback, Target::Timing}) {
        // Contents are discarded on load (the triangle covers every pixel) and left ready for a copy.
        vk::AttachmentDescription attachment({}, formatOf(target), vk::SampleCountFlagBits::e1, vk::AttachmentLoadOp::eDontCare,
                                             vk::AttachmentStoreOp::eStore, vk::AttachmentLoadOp::eDontCare, vk::AttachmentStoreOp::eDontCare,
                                             vk::ImageLayout::eUndefined, vk::ImageLayout::eTransferSrcOptimal);
        vk::AttachmentReference colour(0, vk::ImageLayout::eColorAttachmentOptimal);
        vk::SubpassDescription subpass({}, vk::PipelineBindPoint::eGraphics, {}, colour);
        // Orders consecutive passes on one target (write after write, and after the copy's read),
        // and the copy after the pass.
        std::array<vk::SubpassDependency, 2> dependencies{
            vk::SubpassDependency(VK_SUBPASS_EXTERNAL, 0, vk::PipelineStageFlagBits::eColorAttachmentOutput | vk::PipelineStageFlagBits::eTransfer,
                                  vk::PipelineStageFlagBits::eColorAttachmentOutput, vk::AccessFlagBits::eColorAttachmentWrite,
                                  vk::AccessFlagBits::eColorAttachmentWrite),
            vk::SubpassDependency(0, VK_SUBPASS_EXTERNAL, vk::PipelineStageFlagBits::eColorAttachmentOutput, vk::PipelineStageFlagBits::eTransfer,
                                  vk::AccessFlagBits::eColorAttachmentWrite, vk::AccessFlagBits::eTransferRead)};
        renderPasses_.emplace(target, vk::raii::RenderPass(device, vk::RenderPassCreateInfo({}, attachment, subpass, dependencies)));
    }
}

Renderer::~Renderer() = default;

std::string Renderer::textureFilter() const
{
    if (maxAnisotropy_ <= 1) return "trilinear";
    char text[64];
    std::snprintf(text, sizeof text, "trilinear, anisotropic up to %gx", double(maxAnisotropy_));
    return text;
}

void Renderer::setTextures(const std::vector<TextureLevels>& requested)
{
    if (requested.size() > kMaxTextures) throw Error("internal: more than kMaxTextures textures");
    std::vector<TextureLevels> all = requested;
    const TextureLevels flat{1, 1, {{0.0F, 0.0F, 1.0F, 0.0F}}};
    while (all.size() < kMaxTextures) all.push_back(flat);
    const vk::raii::Device& device = context_.device();
    context_.queue().waitIdle(); // no draw in flight still reads the old ones
    textures_.clear();
    constexpr vk::Format kFormat = vk::Format::eR32G32B32A32Sfloat;
    std::size_t floats = 0;
    for (const TextureLevels& t : all) {
        if (t.width == 0 || t.height == 0 || t.width > 16384 || t.height > 16384 || t.levels.empty()) throw Error("internal: bad texture size");
        for (std::size_t k = 0; k < t.levels.size(); ++k) {
            const std::size_t expected = std::size_t{std::max(1U, t.width >> k)} * std::max(1U, t.height >> k) * 4;
            if (t.levels[k].size() != expected) throw Error("internal: texture level of the wrong size");
            floats += expected;
        }
    }
    HostBuffer staging = context_.createHostBuffer(floats * sizeof(float), vk::BufferUsageFlagBits::eTransferSrc);
    VulkanContext::Submission submission(context_);
    const vk::raii::CommandBuffer& commands = submission.commands();
    std::size_t offset = 0;
    std::vector<vk::DescriptorImageInfo> infos;
    for (const TextureLevels& t : all) {
        auto texture = std::make_unique<Texture>();
        const auto levels = static_cast<std::uint32_t>(t.levels.size());
        texture->image = vk::raii::Image(device, vk::ImageCreateInfo({}, vk::ImageType::e2D, kFormat, vk::Extent3D(t.width, t.height, 1), levels, 1,
                                                                     vk::SampleCountFlagBits::e1, vk::ImageTiling::eOptimal,
                                                                     vk::ImageUsageFlagBits::eSampled | vk::ImageUsageFlagBits::eTransferDst));
        auto requirements = texture->image.getMemoryRequirements();
        texture->memory =
            vk::raii::DeviceMemory(device, vk::MemoryAllocateInfo(requirements.size, deviceLocalType(context_, requirements.memoryTypeBits)));
        texture->image.bindMemory(*texture->memory, 0);
        const vk::ImageSubresourceRange range(vk::ImageAspectFlagBits::eColor, 0, levels, 0, 1);
        vk::ImageMemoryBarrier toTransfer({}, vk::AccessFlagBits::eTransferWrite, vk::ImageLayout::eUndefined, vk::ImageLayout::eTransferDstOptimal,
                                          VK_QUEUE_FAMILY_IGNORED, VK_QUEUE_FAMILY_IGNORED, *texture->image, range);
        commands.pipelineBarrier(vk::PipelineStageFlagBits::eTopOfPipe, vk::PipelineStageFlagBits::eTransfer, {}, {}, {}, toTransfer);
        for (std::uint32_t k = 0; k < levels; ++k) {
            std::memcpy(static_cast<char*>(staging.mapped) + offset * sizeof(float), t.levels[k].data(), t.levels[k].size() * sizeof(float));
            vk::BufferImageCopy region(offset * sizeof(float), 0, 0, vk::ImageSubresourceLayers(vk::ImageAspectFlagBits::eColor, k, 0, 1), {0, 0, 0},
                                       vk::Extent3D(std::max(1U, t.width >> k), std::max(1U, t.height >> k), 1));
            commands.copyBufferToImage(*staging.buffer, *texture->image, vk::ImageLayout::eTransferDstOptimal, region);
            offset += t.levels[k].size();
        }
        vk::ImageMemoryBarrier toShader(vk::AccessFlagBits::eTransferWrite, vk::AccessFlagBits::eShaderRead, vk::ImageLayout::eTransferDstOptimal,
                                        vk::ImageLayout::eShaderReadOnlyOptimal, VK_QUEUE_FAMILY_IGNORED, VK_QUEUE_FAMILY_IGNORED, *texture->image,
                                        range);
        commands.pipelineBarrier(vk::PipelineStageFlagBits::eTransfer,
                                 vk::PipelineStageFlagBits::eFragmentShader | vk::PipelineStageFlagBits::eComputeShader, {}, {}, {}, toShader);
        texture->view = vk::raii::ImageView(device, vk::ImageViewCreateInfo({}, *texture->image, vk::ImageViewType::e2D, kFormat, {}, range));
        infos.emplace_back(*sampler_, *texture->view, vk::ImageLayout::eShaderReadOnlyOptimal);
        textures_.push_back(std::move(texture));
    }
    submission.submit();
    submission.wait();
    vk::WriteDescriptorSet write(*textureSet_, 0, 0, vk::DescriptorType::eCombinedImageSampler, infos);
    device.updateDescriptorSets(write, {});
}

namespace {

// The fixed-function state every graphics pipeline shares; a mesh pipeline adds vertex input and
// depth testing (the nearest surface wins).
vk::raii::Pipeline graphicsPipeline(const VulkanContext& context, const std::array<vk::PipelineShaderStageCreateInfo, 2>& stages,
                                    const vk::PipelineVertexInputStateCreateInfo& vertexInput, bool depth, const vk::raii::PipelineLayout& layout,
                                    const vk::raii::RenderPass& renderPass)
{
    vk::PipelineInputAssemblyStateCreateInfo inputAssembly({}, vk::PrimitiveTopology::eTriangleList);
    vk::PipelineViewportStateCreateInfo viewportState({}, 1, nullptr, 1, nullptr); // dynamic: one pipeline, any size
    // No culling: glTF's single-sided faces are closed meshes' outsides, and the study draws both
    // sides of double-sided ones (the fragment shader turns a back face's frame over).
    vk::PipelineRasterizationStateCreateInfo rasterization({}, false, false, vk::PolygonMode::eFill, vk::CullModeFlagBits::eNone,
                                                           vk::FrontFace::eCounterClockwise, false, 0.0F, 0.0F, 0.0F, 1.0F);
    vk::PipelineMultisampleStateCreateInfo multisample({}, vk::SampleCountFlagBits::e1);
    vk::PipelineDepthStencilStateCreateInfo depthStencil({}, true, true, vk::CompareOp::eLess);
    vk::PipelineColorBlendAttachmentState blend;
    blend.colorWriteMask =
        vk::ColorComponentFlagBits::eR | vk::ColorComponentFlagBits::eG | vk::ColorComponentFlagBits::eB | vk::ColorComponentFlagBits::eA;
    vk::PipelineColorBlendStateCreateInfo colorBlend({}, false, vk::LogicOp::eCopy, blend);
    std::array<vk::DynamicState, 2> dynamicStates{vk::DynamicState::eViewport, vk::DynamicState::eScissor};
    vk::PipelineDynamicStateCreateInfo dynamic({}, dynamicStates);
    vk::PipelineCreateFlags flags;
    if (context.info().pipelineExecutableInfo) flags |= vk::PipelineCreateFlagBits::eCaptureStatisticsKHR;
    vk::GraphicsPipelineCreateInfo info(flags, stages, &vertexInput, &inputAssembly, nullptr, &viewportState, &rasterization, &multisample,
                                        depth ? &depthStencil : nullptr, &colorBlend, &dynamic, *layout, *renderPass, 0);
    return vk::raii::Pipeline(context.device(), nullptr, info);
}

} // namespace

const Renderer::Pipeline& Renderer::createPipeline(const std::vector<std::uint32_t>& fragmentSpirv, Target target)
{
    auto result = std::make_unique<Pipeline>();
    result->target = target;
    result->module = context_.createShaderModule(fragmentSpirv);
    std::array<vk::PipelineShaderStageCreateInfo, 2> stages{
        vk::PipelineShaderStageCreateInfo({}, vk::ShaderStageFlagBits::eVertex, *vertexModule_, "main"),
        vk::PipelineShaderStageCreateInfo({}, vk::ShaderStageFlagBits::eFragment, *result->module, "main")};
    result->pipeline = graphicsPipeline(context_, stages, vk::PipelineVertexInputStateCreateInfo(), false, layout_, renderPasses_.at(target));
    result->statistics = executableStatistics(context_, result->pipeline, vk::ShaderStageFlagBits::eFragment);
    pipelines_.push_back(std::move(result));
    return *pipelines_.back();
}

const vk::raii::RenderPass& Renderer::meshRenderPass(Target target)
{
    if (auto found = meshRenderPasses_.find(target); found != meshRenderPasses_.end()) return found->second;
    // Colour and depth are cleared; colour is left ready for a copy.
    std::array<vk::AttachmentDescription, 2> attachments{
        vk::AttachmentDescription({}, formatOf(target), vk::SampleCountFlagBits::e1, vk::AttachmentLoadOp::eClear, vk::AttachmentStoreOp::eStore,
                                  vk::AttachmentLoadOp::eDontCare, vk::AttachmentStoreOp::eDontCare, vk::ImageLayout::eUndefined,
                                  vk::ImageLayout::eTransferSrcOptimal),
        vk::AttachmentDescription({}, kDepthFormat, vk::SampleCountFlagBits::e1, vk::AttachmentLoadOp::eClear, vk::AttachmentStoreOp::eDontCare,
                                  vk::AttachmentLoadOp::eDontCare, vk::AttachmentStoreOp::eDontCare, vk::ImageLayout::eUndefined,
                                  vk::ImageLayout::eDepthStencilAttachmentOptimal)};
    vk::AttachmentReference colour(0, vk::ImageLayout::eColorAttachmentOptimal);
    vk::AttachmentReference depth(1, vk::ImageLayout::eDepthStencilAttachmentOptimal);
    vk::SubpassDescription subpass({}, vk::PipelineBindPoint::eGraphics, {}, colour, {}, &depth);
    const auto fragmentTests = vk::PipelineStageFlagBits::eEarlyFragmentTests | vk::PipelineStageFlagBits::eLateFragmentTests;
    std::array<vk::SubpassDependency, 2> dependencies{
        vk::SubpassDependency(VK_SUBPASS_EXTERNAL, 0,
                              vk::PipelineStageFlagBits::eColorAttachmentOutput | vk::PipelineStageFlagBits::eTransfer | fragmentTests,
                              vk::PipelineStageFlagBits::eColorAttachmentOutput | fragmentTests,
                              vk::AccessFlagBits::eColorAttachmentWrite | vk::AccessFlagBits::eDepthStencilAttachmentWrite,
                              vk::AccessFlagBits::eColorAttachmentRead | vk::AccessFlagBits::eColorAttachmentWrite |
                                  vk::AccessFlagBits::eDepthStencilAttachmentRead | vk::AccessFlagBits::eDepthStencilAttachmentWrite),
        vk::SubpassDependency(0, VK_SUBPASS_EXTERNAL, vk::PipelineStageFlagBits::eColorAttachmentOutput,
                              vk::PipelineStageFlagBits::eTransfer | vk::PipelineStageFlagBits::eColorAttachmentOutput,
                              vk::AccessFlagBits::eColorAttachmentWrite,
                              vk::AccessFlagBits::eTransferRead | vk::AccessFlagBits::eColorAttachmentRead)};
    return meshRenderPasses_
        .emplace(target, vk::raii::RenderPass(context_.device(), vk::RenderPassCreateInfo({}, attachments, subpass, dependencies)))
        .first->second;
}

void Renderer::setMesh(const std::vector<MeshVertex>& vertices, const std::vector<std::uint32_t>& indices)
{
    if (vertices.empty() || indices.empty() || indices.size() % 3 != 0) throw Error("internal: a mesh needs whole triangles");
    context_.queue().waitIdle(); // no draw in flight still reads the old one
    auto mesh = std::make_unique<Mesh>();
    mesh->vertices = context_.createHostBuffer(vertices.size() * sizeof(MeshVertex), vk::BufferUsageFlagBits::eVertexBuffer);
    std::memcpy(mesh->vertices.mapped, vertices.data(), vertices.size() * sizeof(MeshVertex));
    mesh->indices = context_.createHostBuffer(indices.size() * sizeof(std::uint32_t), vk::BufferUsageFlagBits::eIndexBuffer);
    std::memcpy(mesh->indices.mapped, indices.data(), indices.size() * sizeof(std::uint32_t));
    mesh->indexCount = static_cast<std::uint32_t>(indices.size());
    mesh_ = std::move(mesh);
}

const Renderer::Pipeline& Renderer::createMeshPipeline(const std::vector<std::uint32_t>& vertexSpirv, const std::vector<std::uint32_t>& fragmentSpirv,
                                                       Target target, std::vector<std::vector<MeshSample>> samplesPerHalf)
{
    auto result = std::make_unique<Pipeline>();
    result->target = target;
    result->mesh = true;
    result->samples = std::move(samplesPerHalf);
    result->vertexModule = context_.createShaderModule(vertexSpirv);
    result->module = context_.createShaderModule(fragmentSpirv);
    std::array<vk::PipelineShaderStageCreateInfo, 2> stages{
        vk::PipelineShaderStageCreateInfo({}, vk::ShaderStageFlagBits::eVertex, *result->vertexModule, "main"),
        vk::PipelineShaderStageCreateInfo({}, vk::ShaderStageFlagBits::eFragment, *result->module, "main")};
    vk::VertexInputBindingDescription binding(0, sizeof(MeshVertex), vk::VertexInputRate::eVertex);
    std::array<vk::VertexInputAttributeDescription, 5> attributes{
        vk::VertexInputAttributeDescription(0, 0, vk::Format::eR32G32B32Sfloat, offsetof(MeshVertex, position)),
        vk::VertexInputAttributeDescription(1, 0, vk::Format::eR32G32B32Sfloat, offsetof(MeshVertex, normal)),
        vk::VertexInputAttributeDescription(2, 0, vk::Format::eR32G32B32A32Sfloat, offsetof(MeshVertex, tangent)),
        vk::VertexInputAttributeDescription(3, 0, vk::Format::eR32G32Sfloat, offsetof(MeshVertex, uv)),
        vk::VertexInputAttributeDescription(4, 0, vk::Format::eR32Uint, offsetof(MeshVertex, material))};
    vk::PipelineVertexInputStateCreateInfo vertexInput({}, binding, attributes);
    result->pipeline = graphicsPipeline(context_, stages, vertexInput, true, layout_, meshRenderPass(target));
    result->statistics = executableStatistics(context_, result->pipeline, vk::ShaderStageFlagBits::eFragment);
    pipelines_.push_back(std::move(result));
    return *pipelines_.back();
}

const std::vector<PipelineStatistic>& Renderer::fragmentStatistics(const Pipeline& pipeline) { return pipeline.statistics; }

bool Renderer::isCompute(const Pipeline& pipeline) { return pipeline.compute; }

const Renderer::Pipeline& Renderer::createComputePipeline(const std::vector<std::uint32_t>& computeSpirv, Target target)
{
    auto properties = context_.physicalDevice().getProperties2<vk::PhysicalDeviceProperties2, vk::PhysicalDeviceSubgroupProperties>();
    const auto& subgroup = properties.get<vk::PhysicalDeviceSubgroupProperties>();
    if (!(subgroup.supportedStages & vk::ShaderStageFlagBits::eCompute) || !(subgroup.supportedOperations & vk::SubgroupFeatureFlagBits::eQuad) ||
        subgroup.subgroupSize < 4) {
        throw Error("device " + context_.info().name + " has no subgroup quad operations in compute shaders: the compute pass needs them");
    }
    // specaaQuadTilePixel's lane index assumes the 64 lanes are whole subgroups.
    if (64 % subgroup.subgroupSize != 0) {
        throw Error("device " + context_.info().name + " has subgroups of " + std::to_string(subgroup.subgroupSize) +
                    " lanes: the compute pass's 64-lane workgroups need a size that divides 64");
    }
    auto result = std::make_unique<Pipeline>();
    result->target = target;
    result->compute = true;
    result->module = context_.createShaderModule(computeSpirv);
    vk::PipelineCreateFlags flags;
    if (context_.info().pipelineExecutableInfo) flags |= vk::PipelineCreateFlagBits::eCaptureStatisticsKHR;
    vk::ComputePipelineCreateInfo info(flags, vk::PipelineShaderStageCreateInfo({}, vk::ShaderStageFlagBits::eCompute, *result->module, "main"),
                                       *computeLayout_);
    result->pipeline = vk::raii::Pipeline(context_.device(), nullptr, info);
    result->statistics = executableStatistics(context_, result->pipeline, vk::ShaderStageFlagBits::eCompute);
    pipelines_.push_back(std::move(result));
    return *pipelines_.back();
}

// One target per kind and pass (colour attachment or storage image): a new size replaces the old
// one (8K RGBA32F would be 530 MB).
Renderer::Target2D& Renderer::targetOf(const Pipeline& pipeline, std::uint32_t width, std::uint32_t height)
{
    if (width < 2 || height < 2 || width > kMaxSize || height > kMaxSize) throw Error("internal: render size out of range");
    const Target kind = pipeline.target;
    const bool storage = pipeline.compute, mesh = pipeline.mesh;
    for (auto& target : targets_) {
        if (target->storage == storage && target->mesh == mesh && target->kind == kind && target->width == width && target->height == height)
            return *target;
    }
    targets_.erase(
        std::remove_if(targets_.begin(), targets_.end(), [&](const auto& t) { return t->storage == storage && t->mesh == mesh && t->kind == kind; }),
        targets_.end());
    const vk::raii::Device& device = context_.device();
    auto target = std::make_unique<Target2D>();
    target->kind = kind;
    target->storage = storage;
    target->mesh = mesh;
    target->width = width;
    target->height = height;
    const vk::ImageUsageFlags usage =
        (storage ? vk::ImageUsageFlagBits::eStorage : vk::ImageUsageFlagBits::eColorAttachment) | vk::ImageUsageFlagBits::eTransferSrc;
    vk::ImageCreateInfo imageInfo({}, vk::ImageType::e2D, formatOf(kind), vk::Extent3D(width, height, 1), 1, 1, vk::SampleCountFlagBits::e1,
                                  vk::ImageTiling::eOptimal, usage);
    target->image = vk::raii::Image(device, imageInfo);
    auto requirements = target->image.getMemoryRequirements();
    target->memory =
        vk::raii::DeviceMemory(device, vk::MemoryAllocateInfo(requirements.size, deviceLocalType(context_, requirements.memoryTypeBits)));
    target->image.bindMemory(*target->memory, 0);
    target->view = vk::raii::ImageView(device, vk::ImageViewCreateInfo({}, *target->image, vk::ImageViewType::e2D, formatOf(kind), {},
                                                                       vk::ImageSubresourceRange(vk::ImageAspectFlagBits::eColor, 0, 1, 0, 1)));
    if (storage) {
        vk::DescriptorSetLayout setLayout = *storageSetLayout_;
        target->descriptorSet = std::move(vk::raii::DescriptorSets(device, vk::DescriptorSetAllocateInfo(*storagePool_, setLayout)).front());
        vk::DescriptorImageInfo imageDescriptor({}, *target->view, vk::ImageLayout::eGeneral);
        device.updateDescriptorSets(vk::WriteDescriptorSet(*target->descriptorSet, 0, 0, vk::DescriptorType::eStorageImage, imageDescriptor), {});
    } else if (mesh) {
        vk::ImageCreateInfo depthInfo({}, vk::ImageType::e2D, kDepthFormat, vk::Extent3D(width, height, 1), 1, 1, vk::SampleCountFlagBits::e1,
                                      vk::ImageTiling::eOptimal, vk::ImageUsageFlagBits::eDepthStencilAttachment);
        target->depthImage = vk::raii::Image(device, depthInfo);
        auto depthRequirements = target->depthImage.getMemoryRequirements();
        target->depthMemory = vk::raii::DeviceMemory(
            device, vk::MemoryAllocateInfo(depthRequirements.size, deviceLocalType(context_, depthRequirements.memoryTypeBits)));
        target->depthImage.bindMemory(*target->depthMemory, 0);
        target->depthView =
            vk::raii::ImageView(device, vk::ImageViewCreateInfo({}, *target->depthImage, vk::ImageViewType::e2D, kDepthFormat, {},
                                                                vk::ImageSubresourceRange(vk::ImageAspectFlagBits::eDepth, 0, 1, 0, 1)));
        std::array<vk::ImageView, 2> views{*target->view, *target->depthView};
        target->framebuffer = vk::raii::Framebuffer(device, vk::FramebufferCreateInfo({}, *meshRenderPass(kind), views, width, height, 1));
    } else {
        vk::ImageView view = *target->view;
        target->framebuffer = vk::raii::Framebuffer(device, vk::FramebufferCreateInfo({}, *renderPasses_.at(kind), view, width, height, 1));
    }
    targets_.push_back(std::move(target));
    return *targets_.back();
}

void Renderer::recordPass(const vk::raii::CommandBuffer& commands, const Pipeline& pipeline, Target2D& target, FrameConstants frame)
{
    frame.resolution[0] = static_cast<float>(target.width);
    frame.resolution[1] = static_cast<float>(target.height);
    if (pipeline.compute) {
        // Every pixel is overwritten: the old contents are discarded (undefined to general), after
        // the earlier dispatch's writes and copy's reads; then it is left ready for a copy.
        vk::ImageMemoryBarrier toWrite(vk::AccessFlagBits::eShaderWrite | vk::AccessFlagBits::eTransferRead, vk::AccessFlagBits::eShaderWrite,
                                       vk::ImageLayout::eUndefined, vk::ImageLayout::eGeneral, VK_QUEUE_FAMILY_IGNORED, VK_QUEUE_FAMILY_IGNORED,
                                       *target.image, vk::ImageSubresourceRange(vk::ImageAspectFlagBits::eColor, 0, 1, 0, 1));
        commands.pipelineBarrier(vk::PipelineStageFlagBits::eComputeShader | vk::PipelineStageFlagBits::eTransfer,
                                 vk::PipelineStageFlagBits::eComputeShader, {}, {}, {}, toWrite);
        commands.bindPipeline(vk::PipelineBindPoint::eCompute, *pipeline.pipeline);
        std::array<vk::DescriptorSet, 2> sets{*textureSet_, *target.descriptorSet};
        commands.bindDescriptorSets(vk::PipelineBindPoint::eCompute, *computeLayout_, 0, sets, {});
        commands.pushConstants<FrameConstants>(*computeLayout_, vk::ShaderStageFlagBits::eCompute, 0, frame);
        commands.dispatch((target.width + 7) / 8, (target.height + 7) / 8, 1);
        vk::ImageMemoryBarrier toCopy(vk::AccessFlagBits::eShaderWrite, vk::AccessFlagBits::eTransferRead, vk::ImageLayout::eGeneral,
                                      vk::ImageLayout::eTransferSrcOptimal, VK_QUEUE_FAMILY_IGNORED, VK_QUEUE_FAMILY_IGNORED, *target.image,
                                      vk::ImageSubresourceRange(vk::ImageAspectFlagBits::eColor, 0, 1, 0, 1));
        commands.pipelineBarrier(vk::PipelineStageFlagBits::eComputeShader, vk::PipelineStageFlagBits::eTransfer, {}, {}, {}, toCopy);
        return;
    }
    vk::Rect2D area({0, 0}, {target.width, target.height});
    const auto stages = vk::ShaderStageFlagBits::eVertex | vk::ShaderStageFlagBits::eFragment;
    if (pipeline.mesh) {
        // One draw of the mesh, the camera moved by the frame's offset: the renderer's callers
        // accumulate samples (render()) or time their passes (time()).
        if (!mesh_) throw Error("internal: a mesh pipeline drawn before setMesh");
        const float background = pipeline.samples.empty() ? -1.0F : 0.0F;
        std::array<vk::ClearValue, 2> clears{vk::ClearColorValue(std::array<float, 4>{0.0F, 0.0F, 0.0F, background}),
                                             vk::ClearDepthStencilValue(1.0F, 0)};
        commands.beginRenderPass(vk::RenderPassBeginInfo(*meshRenderPass(target.kind), *target.framebuffer, area, clears),
                                 vk::SubpassContents::eInline);
        commands.bindPipeline(vk::PipelineBindPoint::eGraphics, *pipeline.pipeline);
        commands.setViewport(0, vk::Viewport(0.0F, 0.0F, static_cast<float>(target.width), static_cast<float>(target.height), 0.0F, 1.0F));
        commands.setScissor(0, area);
        commands.bindDescriptorSets(vk::PipelineBindPoint::eGraphics, *layout_, 0, *textureSet_, {});
        commands.bindVertexBuffers(0, *mesh_->vertices.buffer, vk::DeviceSize{0});
        commands.bindIndexBuffer(*mesh_->indices.buffer, 0, vk::IndexType::eUint32);
        commands.pushConstants<FrameConstants>(*layout_, stages, 0, frame);
        commands.drawIndexed(mesh_->indexCount, 1, 0, 0, 0);
        commands.endRenderPass();
        return;
    }
    commands.beginRenderPass(vk::RenderPassBeginInfo(*renderPasses_.at(target.kind), *target.framebuffer, area), vk::SubpassContents::eInline);
    commands.bindPipeline(vk::PipelineBindPoint::eGraphics, *pipeline.pipeline);
    commands.setViewport(0, vk::Viewport(0.0F, 0.0F, static_cast<float>(target.width), static_cast<float>(target.height), 0.0F, 1.0F));
    commands.setScissor(0, area);
    commands.bindDescriptorSets(vk::PipelineBindPoint::eGraphics, *layout_, 0, *textureSet_, {});
    commands.pushConstants<FrameConstants>(*layout_, stages, 0, frame);
    commands.draw(3, 1, 0, 0);
    commands.endRenderPass();
}

std::vector<float> Renderer::render(const Pipeline& pipeline, std::uint32_t width, std::uint32_t height, FrameConstants frame)
{
    if (pipeline.target != Target::Readback) throw Error("internal: render() needs a readback pipeline");
    Target2D& target = targetOf(pipeline, width, height);
    const std::size_t floats = std::size_t{width} * height * 4;
    const vk::BufferImageCopy whole(0, 0, 0, vk::ImageSubresourceLayers(vk::ImageAspectFlagBits::eColor, 0, 0, 1), {0, 0, 0},
                                    vk::Extent3D(width, height, 1));
    const vk::MemoryBarrier toHost(vk::AccessFlagBits::eTransferWrite, vk::AccessFlagBits::eHostRead);
    if (!pipeline.mesh || pipeline.samples.empty()) {
        HostBuffer readback = context_.createHostBuffer(floats * sizeof(float), vk::BufferUsageFlagBits::eTransferDst);
        VulkanContext::Submission submission(context_);
        const vk::raii::CommandBuffer& commands = submission.commands();
        recordPass(commands, pipeline, target, frame);
        commands.copyImageToBuffer(*target.image, vk::ImageLayout::eTransferSrcOptimal, *readback.buffer, whole);
        commands.pipelineBarrier(vk::PipelineStageFlagBits::eTransfer, vk::PipelineStageFlagBits::eHost, {}, toHost, {}, {});
        submission.submit();
        submission.wait();
        std::vector<float> pixels(floats);
        std::memcpy(pixels.data(), readback.mapped, floats * sizeof(float));
        return pixels;
    }
    // An accumulating mesh pipeline: each sample is its own pass (its own nearest surface), copied
    // out in batches of at most 64 MiB and summed here in double, weighted; alpha is the weight sum.
    if (frame.halfIndex >= pipeline.samples.size()) throw Error("internal: no such half");
    const std::vector<MeshSample>& samples = pipeline.samples[frame.halfIndex];
    const std::size_t batch = std::max<std::size_t>(1, (std::size_t{64} << 20) / (floats * sizeof(float)));
    std::vector<double> sum(floats, 0.0);
    double weightSum = 0;
    for (std::size_t first = 0; first < samples.size(); first += batch) {
        const std::size_t count = std::min(batch, samples.size() - first);
        HostBuffer readback = context_.createHostBuffer(count * floats * sizeof(float), vk::BufferUsageFlagBits::eTransferDst);
        VulkanContext::Submission submission(context_);
        const vk::raii::CommandBuffer& commands = submission.commands();
        for (std::size_t i = 0; i < count; ++i) {
            FrameConstants moved = frame;
            moved.pixelOffset[0] += samples[first + i].offset[0];
            moved.pixelOffset[1] += samples[first + i].offset[1];
            recordPass(commands, pipeline, target, moved);
            vk::BufferImageCopy region = whole;
            region.bufferOffset = i * floats * sizeof(float);
            commands.copyImageToBuffer(*target.image, vk::ImageLayout::eTransferSrcOptimal, *readback.buffer, region);
        }
        commands.pipelineBarrier(vk::PipelineStageFlagBits::eTransfer, vk::PipelineStageFlagBits::eHost, {}, toHost, {}, {});
        submission.submit();
        submission.wait();
        const float* mapped = static_cast<const float*>(readback.mapped);
        for (std::size_t i = 0; i < count; ++i) {
            const double weight = samples[first + i].weight;
            weightSum += weight;
            const float* pass = mapped + i * floats;
            for (std::size_t k = 0; k < floats; ++k) sum[k] += weight * pass[k];
        }
    }
    std::vector<float> pixels(floats);
    for (std::size_t k = 0; k < floats; ++k) pixels[k] = (k % 4 == 3) ? float(weightSum) : float(sum[k] / weightSum);
    return pixels;
}

std::vector<std::vector<double>> Renderer::time(const std::vector<const Pipeline*>& pipelines, std::uint32_t width, std::uint32_t height,
                                                std::uint32_t rounds)
{
    if (context_.info().timestampValidBits == 0) throw Error("device " + context_.info().name + " has no timestamps on its graphics queue");
    const auto count = static_cast<std::uint32_t>(pipelines.size());
    vk::raii::QueryPool queries(context_.device(), vk::QueryPoolCreateInfo({}, vk::QueryType::eTimestamp, 2 * count));
    std::vector<std::vector<double>> nanoseconds(count);
    const std::uint64_t mask = context_.info().timestampValidBits >= 64 ? ~0ULL : (1ULL << context_.info().timestampValidBits) - 1;
    for (std::uint32_t round = 0; round <= rounds; ++round) { // round 0 warms up caches and clocks
        VulkanContext::Submission submission(context_);
        const vk::raii::CommandBuffer& commands = submission.commands();
        commands.resetQueryPool(*queries, 0, 2 * count);
        for (std::uint32_t i = 0; i < count; ++i) {
            if (pipelines[i]->target != Target::Timing) throw Error("internal: time() needs timing pipelines");
            Target2D& target = targetOf(*pipelines[i], width, height);
            // Each pass starts after the previous one ends (a fragment pass and a compute pass have no
            // stage in common to order them otherwise), so that no two timed passes overlap.
            commands.pipelineBarrier(
                vk::PipelineStageFlagBits::eAllCommands, vk::PipelineStageFlagBits::eAllCommands, {},
                vk::MemoryBarrier(vk::AccessFlagBits::eMemoryWrite, vk::AccessFlagBits::eMemoryRead | vk::AccessFlagBits::eMemoryWrite), {}, {});
            commands.writeTimestamp(vk::PipelineStageFlagBits::eTopOfPipe, *queries, 2 * i);
            recordPass(commands, *pipelines[i], target, FrameConstants{});
            commands.writeTimestamp(vk::PipelineStageFlagBits::eBottomOfPipe, *queries, 2 * i + 1);
        }
        submission.submit();
        submission.wait();
        auto [result, ticks] = queries.getResults<std::uint64_t>(0, 2 * count, 2 * count * sizeof(std::uint64_t), sizeof(std::uint64_t),
                                                                 vk::QueryResultFlagBits::e64 | vk::QueryResultFlagBits::eWait);
        if (result != vk::Result::eSuccess) throw Error("device " + context_.info().name + " returned no timestamps");
        if (round == 0) continue;
        for (std::uint32_t i = 0; i < count; ++i) {
            const std::uint64_t elapsed = (ticks[2 * i + 1] - ticks[2 * i]) & mask;
            nanoseconds[i].push_back(static_cast<double>(elapsed) * context_.info().timestampPeriodNs);
        }
    }
    return nanoseconds;
}

} // namespace specaa::trade
