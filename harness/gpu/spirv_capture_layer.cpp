// A Vulkan layer that records the SPIR-V of every vkCreateShaderModule while armed, then passes the
// call on. specaa's WGSL compiler (wgsl_compiler.cpp) enables it for the wgpu instance it creates,
// so that the SPIR-V naga writes for wgpu's Vulkan backend (the module a WebGPU engine on Vulkan
// actually runs) can be run, gated and counted by the same Vulkan passes as glslang's and Slang's.
// It also reports every physical device as Vulkan 1.2 (at most) to the instance it is enabled on:
// wgpu picks naga's SPIR-V version from the device's, and the harness runs its modules on a Vulkan
// 1.2 device (SPIR-V 1.5 at most). The layer is a loader-interface version 2 layer; its manifest is
// written next to it by CMake.
#include <vulkan/vk_layer.h>
#include <vulkan/vulkan.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <unordered_map>
#include <vector>

namespace {

struct InstanceEntry {
    PFN_vkGetInstanceProcAddr nextGetInstanceProcAddr = nullptr;
    PFN_vkGetPhysicalDeviceProperties nextGetPhysicalDeviceProperties = nullptr;
    PFN_vkGetPhysicalDeviceProperties2 nextGetPhysicalDeviceProperties2 = nullptr;
};
constexpr std::uint32_t kReportedApiVersion = VK_API_VERSION_1_2;
struct DeviceEntry {
    PFN_vkGetDeviceProcAddr nextGetDeviceProcAddr = nullptr;
    PFN_vkCreateShaderModule nextCreateShaderModule = nullptr;
};

// Dispatchable handles share their loader dispatch table pointer with their parent: the key.
void* dispatchKey(const void* handle) { return *static_cast<void* const*>(handle); }

std::mutex gMutex;
std::unordered_map<void*, InstanceEntry> gInstances;
std::unordered_map<void*, DeviceEntry> gDevices;
bool gArmed = false;
std::vector<std::vector<std::uint32_t>> gCaptured;

VKAPI_ATTR VkResult VKAPI_CALL captureCreateInstance(const VkInstanceCreateInfo* createInfo, const VkAllocationCallbacks* allocator,
                                                     VkInstance* instance)
{
    auto* link = static_cast<VkLayerInstanceCreateInfo*>(const_cast<void*>(createInfo->pNext));
    while (link && !(link->sType == VK_STRUCTURE_TYPE_LOADER_INSTANCE_CREATE_INFO && link->function == VK_LAYER_LINK_INFO)) {
        link = static_cast<VkLayerInstanceCreateInfo*>(const_cast<void*>(link->pNext));
    }
    if (!link) return VK_ERROR_INITIALIZATION_FAILED;
    PFN_vkGetInstanceProcAddr next = link->u.pLayerInfo->pfnNextGetInstanceProcAddr;
    link->u.pLayerInfo = link->u.pLayerInfo->pNext;
    auto create = reinterpret_cast<PFN_vkCreateInstance>(next(VK_NULL_HANDLE, "vkCreateInstance"));
    const VkResult result = create(createInfo, allocator, instance);
    if (result == VK_SUCCESS) {
        std::lock_guard lock(gMutex);
        InstanceEntry entry;
        entry.nextGetInstanceProcAddr = next;
        entry.nextGetPhysicalDeviceProperties = reinterpret_cast<PFN_vkGetPhysicalDeviceProperties>(next(*instance, "vkGetPhysicalDeviceProperties"));
        entry.nextGetPhysicalDeviceProperties2 =
            reinterpret_cast<PFN_vkGetPhysicalDeviceProperties2>(next(*instance, "vkGetPhysicalDeviceProperties2"));
        if (!entry.nextGetPhysicalDeviceProperties2) {
            entry.nextGetPhysicalDeviceProperties2 =
                reinterpret_cast<PFN_vkGetPhysicalDeviceProperties2>(next(*instance, "vkGetPhysicalDeviceProperties2KHR"));
        }
        gInstances[dispatchKey(*instance)] = entry;
    }
    return result;
}

VKAPI_ATTR VkResult VKAPI_CALL captureCreateDevice(VkPhysicalDevice physicalDevice, const VkDeviceCreateInfo* createInfo,
                                                   const VkAllocationCallbacks* allocator, VkDevice* device)
{
    auto* link = static_cast<VkLayerDeviceCreateInfo*>(const_cast<void*>(createInfo->pNext));
    while (link && !(link->sType == VK_STRUCTURE_TYPE_LOADER_DEVICE_CREATE_INFO && link->function == VK_LAYER_LINK_INFO)) {
        link = static_cast<VkLayerDeviceCreateInfo*>(const_cast<void*>(link->pNext));
    }
    if (!link) return VK_ERROR_INITIALIZATION_FAILED;
    PFN_vkGetInstanceProcAddr nextInstance = link->u.pLayerInfo->pfnNextGetInstanceProcAddr;
    PFN_vkGetDeviceProcAddr nextDevice = link->u.pLayerInfo->pfnNextGetDeviceProcAddr;
    link->u.pLayerInfo = link->u.pLayerInfo->pNext;
    auto create = reinterpret_cast<PFN_vkCreateDevice>(nextInstance(VK_NULL_HANDLE, "vkCreateDevice"));
    const VkResult result = create(physicalDevice, createInfo, allocator, device);
    if (result == VK_SUCCESS) {
        DeviceEntry entry;
        entry.nextGetDeviceProcAddr = nextDevice;
        entry.nextCreateShaderModule = reinterpret_cast<PFN_vkCreateShaderModule>(nextDevice(*device, "vkCreateShaderModule"));
        std::lock_guard lock(gMutex);
        gDevices[dispatchKey(*device)] = entry;
    }
    return result;
}

VKAPI_ATTR VkResult VKAPI_CALL captureCreateShaderModule(VkDevice device, const VkShaderModuleCreateInfo* createInfo,
                                                         const VkAllocationCallbacks* allocator, VkShaderModule* module)
{
    PFN_vkCreateShaderModule next = nullptr;
    {
        std::lock_guard lock(gMutex);
        next = gDevices[dispatchKey(device)].nextCreateShaderModule;
        if (gArmed && createInfo->pCode && createInfo->codeSize >= 4) {
            gCaptured.emplace_back(createInfo->pCode, createInfo->pCode + createInfo->codeSize / 4);
        }
    }
    return next(device, createInfo, allocator, module);
}

VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL captureGetDeviceProcAddr(VkDevice device, const char* name);

// The next layer's entry for a physical device of an instance this layer is on.
InstanceEntry nextOf(VkPhysicalDevice physicalDevice)
{
    std::lock_guard lock(gMutex);
    auto found = gInstances.find(dispatchKey(physicalDevice));
    return found == gInstances.end() ? InstanceEntry{} : found->second;
}

VKAPI_ATTR void VKAPI_CALL captureGetPhysicalDeviceProperties(VkPhysicalDevice physicalDevice, VkPhysicalDeviceProperties* properties)
{
    nextOf(physicalDevice).nextGetPhysicalDeviceProperties(physicalDevice, properties);
    properties->apiVersion = std::min(properties->apiVersion, kReportedApiVersion);
}

VKAPI_ATTR void VKAPI_CALL captureGetPhysicalDeviceProperties2(VkPhysicalDevice physicalDevice, VkPhysicalDeviceProperties2* properties)
{
    nextOf(physicalDevice).nextGetPhysicalDeviceProperties2(physicalDevice, properties);
    properties->properties.apiVersion = std::min(properties->properties.apiVersion, kReportedApiVersion);
}

VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL captureGetInstanceProcAddr(VkInstance instance, const char* name)
{
    if (std::strcmp(name, "vkGetInstanceProcAddr") == 0) return reinterpret_cast<PFN_vkVoidFunction>(&captureGetInstanceProcAddr);
    if (std::strcmp(name, "vkCreateInstance") == 0) return reinterpret_cast<PFN_vkVoidFunction>(&captureCreateInstance);
    if (std::strcmp(name, "vkCreateDevice") == 0) return reinterpret_cast<PFN_vkVoidFunction>(&captureCreateDevice);
    if (std::strcmp(name, "vkGetDeviceProcAddr") == 0) return reinterpret_cast<PFN_vkVoidFunction>(&captureGetDeviceProcAddr);
    if (std::strcmp(name, "vkCreateShaderModule") == 0) return reinterpret_cast<PFN_vkVoidFunction>(&captureCreateShaderModule);
    if (std::strcmp(name, "vkGetPhysicalDeviceProperties") == 0) return reinterpret_cast<PFN_vkVoidFunction>(&captureGetPhysicalDeviceProperties);
    if (std::strcmp(name, "vkGetPhysicalDeviceProperties2") == 0 || std::strcmp(name, "vkGetPhysicalDeviceProperties2KHR") == 0) {
        return reinterpret_cast<PFN_vkVoidFunction>(&captureGetPhysicalDeviceProperties2);
    }
    if (!instance) return nullptr;
    PFN_vkGetInstanceProcAddr next = nullptr;
    {
        std::lock_guard lock(gMutex);
        auto found = gInstances.find(dispatchKey(instance));
        if (found != gInstances.end()) next = found->second.nextGetInstanceProcAddr;
    }
    return next ? next(instance, name) : nullptr;
}

VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL captureGetDeviceProcAddr(VkDevice device, const char* name)
{
    if (std::strcmp(name, "vkGetDeviceProcAddr") == 0) return reinterpret_cast<PFN_vkVoidFunction>(&captureGetDeviceProcAddr);
    if (std::strcmp(name, "vkCreateShaderModule") == 0) return reinterpret_cast<PFN_vkVoidFunction>(&captureCreateShaderModule);
    PFN_vkGetDeviceProcAddr next = nullptr;
    {
        std::lock_guard lock(gMutex);
        auto found = gDevices.find(dispatchKey(device));
        if (found != gDevices.end()) next = found->second.nextGetDeviceProcAddr;
    }
    return next ? next(device, name) : nullptr;
}

} // namespace

extern "C" {

VKAPI_ATTR VkResult VKAPI_CALL vkNegotiateLoaderLayerInterfaceVersion(VkNegotiateLayerInterface* version)
{
    if (!version || version->sType != LAYER_NEGOTIATE_INTERFACE_STRUCT) return VK_ERROR_INITIALIZATION_FAILED;
    if (version->loaderLayerInterfaceVersion < 2) return VK_ERROR_INITIALIZATION_FAILED;
    version->loaderLayerInterfaceVersion = 2;
    version->pfnGetInstanceProcAddr = &captureGetInstanceProcAddr;
    version->pfnGetDeviceProcAddr = &captureGetDeviceProcAddr;
    version->pfnGetPhysicalDeviceProcAddr = nullptr;
    return VK_SUCCESS;
}

// The harness's side (dlsym on the loaded layer): arm, read and clear the record.
__attribute__((visibility("default"))) void specaaCaptureArm(int armed)
{
    std::lock_guard lock(gMutex);
    gArmed = armed != 0;
    gCaptured.clear();
}

__attribute__((visibility("default"))) std::size_t specaaCaptureCount()
{
    std::lock_guard lock(gMutex);
    return gCaptured.size();
}

// Copies module `index` into `words` (up to `capacity`) and returns its size in words.
__attribute__((visibility("default"))) std::size_t specaaCaptureModule(std::size_t index, std::uint32_t* words, std::size_t capacity)
{
    std::lock_guard lock(gMutex);
    if (index >= gCaptured.size()) return 0;
    const std::vector<std::uint32_t>& module = gCaptured[index];
    if (words) std::memcpy(words, module.data(), std::min(capacity, module.size()) * sizeof(std::uint32_t));
    return module.size();
}

} // extern "C"
