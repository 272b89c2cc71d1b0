// specaa trade: draws one full-screen fragment pass, or dispatches its compute twin, offscreen,
// reads it back, and times passes with timestamp queries. Knows nothing of scenes or variants: it
// takes compiled SPIR-V.
#pragma once

#include "gpu/device.hpp"
#include "gpu/recipe.hpp"

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace specaa::trade {

// Push constants of harness/trade/shaders/trade.frag.
struct FrameConstants {
    float pixelOffset[2] = {0, 0}; // sub-pixel camera motion, pixels
    float resolution[2] = {0, 0};  // filled in by the renderer
    std::uint32_t halfIndex = 0;   // reference: which half of the strata
};

// One vertex of a mesh scene (harness/trade/shaders/trade_model.vert): world space.
struct MeshVertex {
    float position[3];
    float normal[3];
    float tangent[4]; // xyz unit, w = +-1: bitangent = w cross(normal, tangent)
    float uv[2];
    std::uint32_t material;
};

// One pass of a mesh pipeline's accumulation: the camera moved by `offset` pixels, weighted.
struct MeshSample {
    float offset[2] = {0, 0};
    float weight = 1;
};

// One texture of RGBA32F texels, its mip levels from the finest (level k is max(1, width >> k) x
// max(1, height >> k)), row 0 at the top.
struct TextureLevels {
    std::uint32_t width = 0, height = 0;
    std::vector<std::vector<float>> levels;
};

// Textures a pass may sample: set 0, binding 0, an array of this many combined image samplers.
inline constexpr std::uint32_t kMaxTextures = 30; // ten map slots of three: within lavapipe's 32 samplers per stage

struct PipelineStatistic {
    std::string name;
    double value = 0;
};

class Renderer {
public:
    // Accuracy passes write RGBA32F (read back); timed passes write RGBA16F, what an engine's
    // lighting target would be. Validation messages are the context's business.
    // Its full-screen vertex shader is compiled by `recipe`, as every pass is.
    // maxAnisotropy: the normal maps' sampler, 1 (trilinear) up to the device's limit (anisotropic).
    Renderer(const VulkanContext& context, const CompileRecipe& recipe, float maxAnisotropy = 1);
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;
    ~Renderer();

    struct Pipeline;
    enum class Target { Readback, Timing };

    // A graphics pipeline for fragment SPIR-V (entry main, push constants FrameConstants).
    // With the device's VK_KHR_pipeline_executable_properties enabled, the fragment executable's
    // statistics are captured into fragmentStatistics().
    // Replaces the textures at set 0, binding 0 (at most kMaxTextures; the rest of the array holds
    // a 1 x 1 texture of (0, 0, 1, 0)). Sampled with repeat, linear filtering between texels and
    // levels, and anisotropic filtering up to maxAnisotropy (textureFilter() says which). Draws
    // after the call see them.
    void setTextures(const std::vector<TextureLevels>& textures);
    [[nodiscard]] std::string textureFilter() const;

    [[nodiscard]] const Pipeline& createPipeline(const std::vector<std::uint32_t>& fragmentSpirv, Target target);
    // Replaces the mesh that mesh pipelines draw: a triangle list (indices into `vertices`).
    void setMesh(const std::vector<MeshVertex>& vertices, const std::vector<std::uint32_t>& indices);
    // A graphics pipeline that rasterises the mesh with `vertexSpirv` (inputs: MeshVertex's fields at
    // locations 0 to 4; push constants FrameConstants in both stages) and depth testing.
    // samplesPerHalf empty: one pass, the target cleared to (0, 0, 0, -1) (alpha: the background's
    // "material" -1). Otherwise render() draws every sample of samplesPerHalf[frame.halfIndex] as a
    // pass of its own (the camera moved by the sample's offset; the background 0), and returns their
    // weighted mean, alpha the half's weight sum; time() times one pass (a sample's cost).
    [[nodiscard]] const Pipeline& createMeshPipeline(const std::vector<std::uint32_t>& vertexSpirv, const std::vector<std::uint32_t>& fragmentSpirv,
                                                     Target target, std::vector<std::vector<MeshSample>> samplesPerHalf = {});
    // A compute pipeline for harness/trade/shaders/trade.comp SPIR-V (entry main, local size 64,
    // 8x8 pixels per workgroup, push constants FrameConstants, the textures at set 0 and the target
    // as a storage image at set 1, binding 0: rgba32f for Readback, rgba16f for Timing). render()
    // and time() take it as they take a fragment pipeline. Throws when the device has no subgroup
    // quad operations in compute shaders.
    [[nodiscard]] const Pipeline& createComputePipeline(const std::vector<std::uint32_t>& computeSpirv, Target target);
    [[nodiscard]] static bool isCompute(const Pipeline& pipeline);
    // The fragment (compute) executable's statistics, where the device reports them.
    [[nodiscard]] static const std::vector<PipelineStatistic>& fragmentStatistics(const Pipeline& pipeline);

    // Renders width x height (each in [2, 8192]) and returns RGBA32F pixels, row 0 at the top.
    [[nodiscard]] std::vector<float> render(const Pipeline& pipeline, std::uint32_t width, std::uint32_t height, FrameConstants frame);

    // Times `rounds` frames of each pipeline at width x height, interleaved round by round after one
    // untimed warm-up round; returns nanoseconds per frame, [pipeline][round]. Throws when the
    // queue has no timestamps.
    [[nodiscard]] std::vector<std::vector<double>> time(const std::vector<const Pipeline*>& pipelines, std::uint32_t width, std::uint32_t height,
                                                        std::uint32_t rounds);

private:
    struct Target2D;
    Target2D& targetOf(const Pipeline& pipeline, std::uint32_t width, std::uint32_t height);
    // Records the pipeline's pass: a draw in its render pass, or a dispatch after a barrier that
    // orders it after the target's earlier writes and reads (it overwrites every pixel).
    void recordPass(const vk::raii::CommandBuffer& commands, const Pipeline& pipeline, Target2D& target, FrameConstants frame);

    struct Texture;
    struct Mesh;
    [[nodiscard]] const vk::raii::RenderPass& meshRenderPass(Target target);

    const VulkanContext& context_;
    float maxAnisotropy_ = 1;
    vk::raii::ShaderModule vertexModule_ = nullptr;
    vk::raii::DescriptorSetLayout textureSetLayout_ = nullptr;
    vk::raii::DescriptorPool texturePool_ = nullptr;
    vk::raii::DescriptorSet textureSet_ = nullptr;
    vk::raii::Sampler sampler_ = nullptr;
    std::vector<std::unique_ptr<Texture>> textures_;
    vk::raii::PipelineLayout layout_ = nullptr;
    vk::raii::DescriptorSetLayout storageSetLayout_ = nullptr;
    vk::raii::DescriptorPool storagePool_ = nullptr;
    vk::raii::PipelineLayout computeLayout_ = nullptr;
    std::map<Target, vk::raii::RenderPass> renderPasses_;
    std::vector<std::unique_ptr<Pipeline>> pipelines_;
    std::vector<std::unique_ptr<Target2D>> targets_;
    std::unique_ptr<Mesh> mesh_;
    std::map<Target, vk::raii::RenderPass> meshRenderPasses_;
};

} // namespace specaa::trade
