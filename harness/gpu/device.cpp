#include "gpu/device.hpp"

#include "common/error.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstring>
#include <iostream>

#if defined(__SANITIZE_ADDRESS__)
#include <dlfcn.h>
#include <link.h>
#endif

namespace specaa {

namespace {

#if defined(__SANITIZE_ADDRESS__)
// Sanitizer builds only. The Vulkan loader unloads the driver and layers in vkDestroyInstance; the
// memory their globals still point to (lavapipe's LLVM state after a graphics pipeline) then looks
// leaked to LeakSanitizer, from a stack whose frames name no module, function or file, so no
// suppression entry can match it. Pinning every library loaded so far keeps them mapped to exit:
// their globals stay roots, the false report goes, and leak detection stays whole.
void pinLoadedLibraries()
{
    dl_iterate_phdr(
        [](dl_phdr_info* library, std::size_t, void*) {
            if (library->dlpi_name && *library->dlpi_name) (void)dlopen(library->dlpi_name, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
            return 0;
        },
        nullptr);
}
#endif

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

std::string lowercase(std::string text)
{
    std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return text;
}

} // namespace

std::string formatApiVersion(std::uint32_t version)
{
    return std::to_string(VK_API_VERSION_MAJOR(version)) + "." + std::to_string(VK_API_VERSION_MINOR(version)) + "." +
           std::to_string(VK_API_VERSION_PATCH(version));
}

VKAPI_ATTR VkBool32 VKAPI_CALL VulkanContext::onDebugMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT,
                                                             const VkDebugUtilsMessengerCallbackDataEXT* data, void* user)
{
    auto* self = static_cast<VulkanContext*>(user);
    std::string text = std::string(severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT ? "error: " : "warning: ") +
                       (data && data->pMessage ? data->pMessage : "(no message)");
    {
        std::lock_guard lock(self->messagesMutex_);
        self->messages_.push_back(text);
    }
    std::cerr << "specaa: validation " << text << '\n';
    return VK_FALSE;
}

std::vector<std::string> VulkanContext::validationMessages() const
{
    std::lock_guard lock(messagesMutex_);
    return messages_;
}

VulkanContext::VulkanContext(const Options& options) : validation_(options.validation)
{
    std::vector<const char*> layers;
    std::vector<const char*> extensions;
    if (validation_) {
        auto available = context_.enumerateInstanceLayerProperties();
        bool found = std::any_of(available.begin(), available.end(),
                                 [](const vk::LayerProperties& p) { return std::strcmp(p.layerName, kValidationLayer) == 0; });
        if (!found) {
            throw Error(std::string("--validation: ") + kValidationLayer + " is not installed (Debian: apt-get install vulkan-validationlayers)");
        }
        layers.push_back(kValidationLayer);
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    }

    if (!options.instanceExtensions.empty()) {
        auto available = context_.enumerateInstanceExtensionProperties();
        for (const std::string& name : options.instanceExtensions) {
            if (std::none_of(available.begin(), available.end(), [&](const vk::ExtensionProperties& e) { return name == e.extensionName.data(); })) {
                throw Error("no Vulkan surface support: the Vulkan instance lacks " + quoteBounded(name, 60));
            }
            extensions.push_back(name.c_str());
        }
    }

    vk::ApplicationInfo appInfo("specaa", 1, "specaa", 1, VK_API_VERSION_1_2);
    vk::InstanceCreateInfo instanceInfo({}, &appInfo, layers, extensions);
    vk::DebugUtilsMessengerCreateInfoEXT messengerInfo(
        {}, vk::DebugUtilsMessageSeverityFlagBitsEXT::eWarning | vk::DebugUtilsMessageSeverityFlagBitsEXT::eError,
        vk::DebugUtilsMessageTypeFlagBitsEXT::eGeneral | vk::DebugUtilsMessageTypeFlagBitsEXT::eValidation |
            vk::DebugUtilsMessageTypeFlagBitsEXT::ePerformance,
        &VulkanContext::onDebugMessage, this);
    if (validation_) instanceInfo.pNext = &messengerInfo; // also covers instance creation itself
    try {
        instance_ = vk::raii::Instance(context_, instanceInfo);
    } catch (const vk::SystemError& e) {
        throw Error(std::string("no Vulkan device: cannot create a Vulkan instance (") + e.what() +
                    "); install a driver, e.g. Mesa lavapipe (apt-get install mesa-vulkan-drivers)");
    }
    if (validation_) messenger_ = vk::raii::DebugUtilsMessengerEXT(instance_, messengerInfo);

    vk::raii::PhysicalDevices devices(instance_);
#if defined(__SANITIZE_ADDRESS__)
    // The loader has loaded every driver now: pin them before any error below can end the run
    // (a bad --device index exits here, and the drivers' globals would look leaked).
    pinLoadedLibraries();
#endif
    if (devices.empty()) {
        throw Error("no Vulkan device found; install a driver, e.g. Mesa lavapipe (apt-get install mesa-vulkan-drivers)");
    }
    std::optional<std::size_t> chosen;
    if (options.device.empty()) {
        chosen = 0;
    } else if (std::all_of(options.device.begin(), options.device.end(), [](unsigned char c) { return std::isdigit(c); })) {
        std::size_t index = 0;
        const char* end = options.device.data() + options.device.size();
        if (std::from_chars(options.device.data(), end, index).ec != std::errc{} || index >= devices.size()) {
            throw Error("--device " + quoteBounded(options.device) + ": no such device index; " + std::to_string(devices.size()) +
                        " Vulkan device(s) present (0 to " + std::to_string(devices.size() - 1) + ")");
        }
        chosen = index;
    } else {
        for (std::size_t i = 0; i < devices.size(); ++i) {
            std::string name = devices[i].getProperties().deviceName;
            if (lowercase(name).find(lowercase(options.device)) != std::string::npos) {
                chosen = i;
                break;
            }
        }
        if (!chosen) throw Error("--device " + quoteBounded(options.device) + ": no Vulkan device has that in its name");
    }
    physicalDevice_ = std::move(devices[*chosen]);

    const vk::PhysicalDeviceProperties properties = physicalDevice_.getProperties();
    info_.name = properties.deviceName.data();
    info_.apiVersion = properties.apiVersion;
    info_.driverVersion = properties.driverVersion;
    info_.vendorId = properties.vendorID;
    info_.deviceId = properties.deviceID;
    info_.deviceType = vk::to_string(properties.deviceType);
    if (properties.apiVersion < VK_API_VERSION_1_2) {
        throw Error("device " + info_.name + " supports Vulkan " + formatApiVersion(properties.apiVersion) + "; specaa needs 1.2");
    }
    auto chain = physicalDevice_.getProperties2<vk::PhysicalDeviceProperties2, vk::PhysicalDeviceVulkan12Properties>();
    const auto& v12 = chain.get<vk::PhysicalDeviceVulkan12Properties>();
    info_.driverName = v12.driverName.data();
    info_.driverInfo = v12.driverInfo.data();
    info_.floatControlsKnown = true;
    info_.denormPreserve16 = v12.shaderDenormPreserveFloat16;
    info_.denormPreserve32 = v12.shaderDenormPreserveFloat32;
    info_.denormFlushToZero16 = v12.shaderDenormFlushToZeroFloat16;
    info_.denormFlushToZero32 = v12.shaderDenormFlushToZeroFloat32;
    info_.signedZeroInfNanPreserve16 = v12.shaderSignedZeroInfNanPreserveFloat16;
    info_.signedZeroInfNanPreserve32 = v12.shaderSignedZeroInfNanPreserveFloat32;

    auto features =
        physicalDevice_.getFeatures2<vk::PhysicalDeviceFeatures2, vk::PhysicalDeviceVulkan11Features, vk::PhysicalDeviceVulkan12Features>();
    const auto& core = features.get<vk::PhysicalDeviceFeatures2>().features;
    info_.fragmentStoresAndAtomics = core.fragmentStoresAndAtomics;
    info_.samplerAnisotropy = core.samplerAnisotropy;
    info_.maxSamplerAnisotropy = core.samplerAnisotropy ? properties.limits.maxSamplerAnisotropy : 1.0F;
    info_.shaderFloat16 = features.get<vk::PhysicalDeviceVulkan12Features>().shaderFloat16;
    info_.storageBuffer16BitAccess = features.get<vk::PhysicalDeviceVulkan11Features>().storageBuffer16BitAccess;

    auto families = physicalDevice_.getQueueFamilyProperties();
    auto family = std::find_if(families.begin(), families.end(), [](const vk::QueueFamilyProperties& f) {
        return (f.queueFlags & vk::QueueFlagBits::eCompute) && (f.queueFlags & vk::QueueFlagBits::eGraphics);
    });
    if (family == families.end()) throw Error("device " + info_.name + " has no queue family with graphics and compute");
    queueFamily_ = static_cast<std::uint32_t>(family - families.begin());
    info_.timestampValidBits = family->timestampValidBits;
    info_.timestampPeriodNs = properties.limits.timestampPeriod;

    // Enable only what the wrappers use and the device has; a wrapper needing a missing feature is
    // refused before it runs (see the callers).
    vk::PhysicalDeviceFeatures enabled;
    enabled.fragmentStoresAndAtomics = info_.fragmentStoresAndAtomics;
    enabled.samplerAnisotropy = info_.samplerAnisotropy;
    vk::PhysicalDeviceVulkan11Features enabled11;
    enabled11.storageBuffer16BitAccess = info_.storageBuffer16BitAccess;
    // naga declares UniformAndStorageBuffer16BitAccess in every module under `enable f16;` (wgpu's
    // shader-f16 requires the feature), so the WGSL f16 wrappers need it enabled.
    enabled11.uniformAndStorageBuffer16BitAccess = features.get<vk::PhysicalDeviceVulkan11Features>().uniformAndStorageBuffer16BitAccess;
    vk::PhysicalDeviceVulkan12Features enabled12;
    enabled12.shaderFloat16 = info_.shaderFloat16;
    enabled12.pNext = &enabled11;
    std::vector<const char*> deviceExtensions;
    if (options.swapchain) {
        auto available = physicalDevice_.enumerateDeviceExtensionProperties();
        if (std::none_of(available.begin(), available.end(),
                         [](const vk::ExtensionProperties& e) { return std::strcmp(e.extensionName, VK_KHR_SWAPCHAIN_EXTENSION_NAME) == 0; })) {
            throw Error("no Vulkan surface support: device " + info_.name + " lacks " VK_KHR_SWAPCHAIN_EXTENSION_NAME);
        }
        deviceExtensions.push_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);
    }
    vk::PhysicalDevicePipelineExecutablePropertiesFeaturesKHR enabledExecutable;
    if (options.pipelineStatistics) {
        auto available = physicalDevice_.enumerateDeviceExtensionProperties();
        bool found = std::any_of(available.begin(), available.end(), [](const vk::ExtensionProperties& e) {
            return std::strcmp(e.extensionName, VK_KHR_PIPELINE_EXECUTABLE_PROPERTIES_EXTENSION_NAME) == 0;
        });
        if (found) {
            auto executable = physicalDevice_.getFeatures2<vk::PhysicalDeviceFeatures2, vk::PhysicalDevicePipelineExecutablePropertiesFeaturesKHR>();
            if (executable.get<vk::PhysicalDevicePipelineExecutablePropertiesFeaturesKHR>().pipelineExecutableInfo) {
                deviceExtensions.push_back(VK_KHR_PIPELINE_EXECUTABLE_PROPERTIES_EXTENSION_NAME);
                enabledExecutable.pipelineExecutableInfo = VK_TRUE;
                enabled11.pNext = &enabledExecutable;
                info_.pipelineExecutableInfo = true;
            }
        }
    }
    float priority = 1.0F;
    vk::DeviceQueueCreateInfo queueInfo({}, queueFamily_, 1, &priority);
    vk::DeviceCreateInfo deviceInfo({}, queueInfo, {}, deviceExtensions, &enabled);
    deviceInfo.pNext = &enabled12;
    device_ = vk::raii::Device(physicalDevice_, deviceInfo);
    queue_ = device_.getQueue(queueFamily_, 0);
#if defined(__SANITIZE_ADDRESS__)
    pinLoadedLibraries(); // and whatever the device brought in
#endif
}

std::uint32_t VulkanContext::findMemoryType(std::uint32_t typeBits, vk::MemoryPropertyFlags flags) const
{
    auto memory = physicalDevice_.getMemoryProperties();
    for (std::uint32_t i = 0; i < memory.memoryTypeCount; ++i) {
        if ((typeBits & (1U << i)) && (memory.memoryTypes[i].propertyFlags & flags) == flags) return i;
    }
    throw Error("device " + info_.name + " has no host-visible coherent memory type");
}

HostBuffer VulkanContext::createHostBuffer(vk::DeviceSize size, vk::BufferUsageFlags usage) const
{
    HostBuffer result;
    result.size = std::max<vk::DeviceSize>(size, 16);
    result.buffer = vk::raii::Buffer(device_, vk::BufferCreateInfo({}, result.size, usage, vk::SharingMode::eExclusive));
    auto requirements = result.buffer.getMemoryRequirements();
    auto type = findMemoryType(requirements.memoryTypeBits, vk::MemoryPropertyFlagBits::eHostVisible | vk::MemoryPropertyFlagBits::eHostCoherent);
    result.memory = vk::raii::DeviceMemory(device_, vk::MemoryAllocateInfo(requirements.size, type));
    result.buffer.bindMemory(*result.memory, 0);
    result.mapped = result.memory.mapMemory(0, result.size);
    return result;
}

vk::raii::ShaderModule VulkanContext::createShaderModule(const std::vector<std::uint32_t>& spirv) const
{
    return vk::raii::ShaderModule(device_, vk::ShaderModuleCreateInfo({}, spirv));
}

ComputePipeline VulkanContext::createComputePipeline(const std::vector<std::uint32_t>& spirv, std::uint32_t storageBufferCount) const
{
    ComputePipeline result;
    result.storageBufferCount = storageBufferCount;
    result.module = createShaderModule(spirv);
    std::vector<vk::DescriptorSetLayoutBinding> bindings;
    for (std::uint32_t i = 0; i < storageBufferCount; ++i) {
        bindings.emplace_back(i, vk::DescriptorType::eStorageBuffer, 1, vk::ShaderStageFlagBits::eCompute);
    }
    result.setLayout = vk::raii::DescriptorSetLayout(device_, vk::DescriptorSetLayoutCreateInfo({}, bindings));
    vk::DescriptorSetLayout setLayout = *result.setLayout;
    result.layout = vk::raii::PipelineLayout(device_, vk::PipelineLayoutCreateInfo({}, setLayout));
    vk::PipelineShaderStageCreateInfo stage({}, vk::ShaderStageFlagBits::eCompute, *result.module, "main");
    result.pipeline = vk::raii::Pipeline(device_, nullptr, vk::ComputePipelineCreateInfo({}, stage, *result.layout));
    return result;
}

VulkanContext::Submission::Submission(const VulkanContext& context) : context_(context)
{
    pool_ = vk::raii::CommandPool(context_.device_, vk::CommandPoolCreateInfo({}, context_.queueFamily_));
    vk::raii::CommandBuffers buffers(context_.device_, vk::CommandBufferAllocateInfo(*pool_, vk::CommandBufferLevel::ePrimary, 1));
    commandBuffer_ = std::move(buffers[0]);
    fence_ = vk::raii::Fence(context_.device_, vk::FenceCreateInfo());
    commandBuffer_.begin(vk::CommandBufferBeginInfo(vk::CommandBufferUsageFlagBits::eOneTimeSubmit));
}

void VulkanContext::Submission::dispatch(const ComputePipeline& pipeline, const std::vector<const HostBuffer*>& buffers, std::uint32_t groupCountX)
{
    if (buffers.size() != pipeline.storageBufferCount) throw Error("internal: buffer count does not match the pipeline");
    if (!*descriptorPool_) {
        vk::DescriptorPoolSize size(vk::DescriptorType::eStorageBuffer, 64);
        descriptorPool_ =
            vk::raii::DescriptorPool(context_.device_, vk::DescriptorPoolCreateInfo(vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet, 16, size));
    }
    vk::DescriptorSetLayout layout = *pipeline.setLayout;
    vk::raii::DescriptorSets allocated(context_.device_, vk::DescriptorSetAllocateInfo(*descriptorPool_, layout));
    sets_.push_back(std::move(allocated[0]));
    std::vector<vk::DescriptorBufferInfo> infos;
    infos.reserve(buffers.size());
    for (const HostBuffer* buffer : buffers) infos.emplace_back(*buffer->buffer, 0, VK_WHOLE_SIZE);
    std::vector<vk::WriteDescriptorSet> writes;
    for (std::uint32_t i = 0; i < infos.size(); ++i) {
        writes.emplace_back(*sets_.back(), i, 0, vk::DescriptorType::eStorageBuffer, nullptr, infos[i]);
    }
    context_.device_.updateDescriptorSets(writes, {});
    commandBuffer_.bindPipeline(vk::PipelineBindPoint::eCompute, *pipeline.pipeline);
    commandBuffer_.bindDescriptorSets(vk::PipelineBindPoint::eCompute, *pipeline.layout, 0, *sets_.back(), {});
    commandBuffer_.dispatch(groupCountX, 1, 1);
}

void VulkanContext::Submission::submit()
{
    // Make shader writes visible to the host before the fence signals.
    vk::MemoryBarrier barrier(vk::AccessFlagBits::eShaderWrite, vk::AccessFlagBits::eHostRead);
    commandBuffer_.pipelineBarrier(vk::PipelineStageFlagBits::eAllCommands, vk::PipelineStageFlagBits::eHost, {}, barrier, {}, {});
    commandBuffer_.end();
    vk::CommandBuffer commandBuffer = *commandBuffer_;
    context_.queue_.submit(vk::SubmitInfo({}, {}, commandBuffer), *fence_);
    submitted_ = true;
}

void VulkanContext::Submission::wait()
{
    if (!submitted_) return;
    constexpr std::uint64_t kTimeoutNs = 120'000'000'000ULL; // a hung device is an error, not a hang
    if (context_.device_.waitForFences(*fence_, VK_TRUE, kTimeoutNs) != vk::Result::eSuccess) {
        throw Error("device " + context_.info_.name + " did not finish a submission within 120 s");
    }
    submitted_ = false;
}

} // namespace specaa
