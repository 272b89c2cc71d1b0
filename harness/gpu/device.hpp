// A Vulkan device for running shader wrappers: instance (optionally with validation), device
// selection, host-visible buffers, compute and graphics submissions.
#pragma once

#include <vulkan/vulkan_raii.hpp>

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace specaa {

struct DeviceInfo {
    std::string name;
    std::string driverName;
    std::string driverInfo;
    std::string deviceType;
    std::uint32_t apiVersion = 0;
    std::uint32_t driverVersion = 0;
    std::uint32_t vendorId = 0;
    std::uint32_t deviceId = 0;
    bool floatControlsKnown = false;
    bool denormPreserve16 = false, denormPreserve32 = false;
    bool denormFlushToZero16 = false, denormFlushToZero32 = false;
    bool signedZeroInfNanPreserve16 = false, signedZeroInfNanPreserve32 = false;
    bool shaderFloat16 = false;
    bool storageBuffer16BitAccess = false;
    bool fragmentStoresAndAtomics = false;
    bool samplerAnisotropy = false; // enabled when present (specaa trade's normal maps)
    float maxSamplerAnisotropy = 1;
    // Timing (specaa trade): timestamps on the chosen queue, and pipeline statistics when enabled.
    std::uint32_t timestampValidBits = 0;
    double timestampPeriodNs = 0;
    bool pipelineExecutableInfo = false; // VK_KHR_pipeline_executable_properties enabled
};

[[nodiscard]] std::string formatApiVersion(std::uint32_t version);

struct HostBuffer {
    vk::raii::Buffer buffer = nullptr;
    vk::raii::DeviceMemory memory = nullptr;
    void* mapped = nullptr;
    vk::DeviceSize size = 0;
};

struct ComputePipeline {
    vk::raii::ShaderModule module = nullptr;
    vk::raii::DescriptorSetLayout setLayout = nullptr;
    vk::raii::PipelineLayout layout = nullptr;
    vk::raii::Pipeline pipeline = nullptr;
    std::uint32_t storageBufferCount = 0;
};

class VulkanContext {
public:
    struct Options {
        std::string device;              // empty: the first device; digits: an index; else part of its name
        bool validation = false;         // VK_LAYER_KHRONOS_validation; every message is recorded
        bool pipelineStatistics = false; // enable VK_KHR_pipeline_executable_properties where present
        // A window (specaa view): instance extensions for its surface (GLFW names them) and
        // VK_KHR_swapchain; a device or instance without them is an error naming them.
        std::vector<std::string> instanceExtensions{};
        bool swapchain = false;
    };

    explicit VulkanContext(const Options& options);
    VulkanContext(const VulkanContext&) = delete;
    VulkanContext& operator=(const VulkanContext&) = delete;

    [[nodiscard]] const DeviceInfo& info() const { return info_; }
    [[nodiscard]] const vk::raii::Instance& instance() const { return instance_; }
    [[nodiscard]] const vk::raii::Device& device() const { return device_; }
    // The one graphics and compute queue (specaa view presents on it too).
    [[nodiscard]] const vk::raii::Queue& queue() const { return queue_; }
    [[nodiscard]] const vk::raii::PhysicalDevice& physicalDevice() const { return physicalDevice_; }
    [[nodiscard]] std::uint32_t queueFamily() const { return queueFamily_; }
    [[nodiscard]] std::vector<std::string> validationMessages() const;
    [[nodiscard]] bool validationEnabled() const { return validation_; }

    [[nodiscard]] HostBuffer createHostBuffer(vk::DeviceSize size, vk::BufferUsageFlags usage) const;
    // A compute pipeline whose set 0 holds `storageBufferCount` storage buffers at bindings 0..n-1.
    [[nodiscard]] ComputePipeline createComputePipeline(const std::vector<std::uint32_t>& spirv, std::uint32_t storageBufferCount) const;
    [[nodiscard]] vk::raii::ShaderModule createShaderModule(const std::vector<std::uint32_t>& spirv) const;

    // Records work into one command buffer, submits it, and waits for it on wait().
    class Submission {
    public:
        explicit Submission(const VulkanContext& context);
        [[nodiscard]] const vk::raii::CommandBuffer& commands() const { return commandBuffer_; }
        // Binds buffers[i] to binding i of set 0 and dispatches groupCountX x 1 x 1 groups.
        void dispatch(const ComputePipeline& pipeline, const std::vector<const HostBuffer*>& buffers, std::uint32_t groupCountX);
        void submit();
        void wait();

    private:
        const VulkanContext& context_;
        vk::raii::CommandPool pool_ = nullptr;
        vk::raii::CommandBuffer commandBuffer_ = nullptr;
        vk::raii::DescriptorPool descriptorPool_ = nullptr;
        std::vector<vk::raii::DescriptorSet> sets_;
        vk::raii::Fence fence_ = nullptr;
        bool submitted_ = false;
    };

private:
    friend class Submission;
    static VKAPI_ATTR VkBool32 VKAPI_CALL onDebugMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT types,
                                                         const VkDebugUtilsMessengerCallbackDataEXT* data, void* user);
    [[nodiscard]] std::uint32_t findMemoryType(std::uint32_t typeBits, vk::MemoryPropertyFlags flags) const;

    bool validation_ = false;
    mutable std::mutex messagesMutex_;
    std::vector<std::string> messages_;
    vk::raii::Context context_;
    vk::raii::Instance instance_ = nullptr;
    vk::raii::DebugUtilsMessengerEXT messenger_ = nullptr;
    vk::raii::PhysicalDevice physicalDevice_ = nullptr;
    vk::raii::Device device_ = nullptr;
    vk::raii::Queue queue_ = nullptr;
    std::uint32_t queueFamily_ = 0;
    DeviceInfo info_;
};

} // namespace specaa
