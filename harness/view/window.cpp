#include "view/window.hpp"

#include "common/error.hpp"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <cstring>

namespace specaa::view {

namespace {

// GLFW reports failures through a callback; the last one is quoted in the error line.
std::string lastGlfwError;
void onGlfwError(int, const char* description) { lastGlfwError = description ? description : "unknown"; }

} // namespace

WindowSystem::WindowSystem()
{
    glfwSetErrorCallback(onGlfwError);
    if (glfwInit() != GLFW_TRUE) {
        throw Error("no window system: GLFW cannot start (" + boundedLine(lastGlfwError, 120) +
                    "); run on an X11 display, or under Xvfb: xvfb-run -a specaa view");
    }
    if (glfwVulkanSupported() != GLFW_TRUE) {
        glfwTerminate();
        throw Error("no Vulkan surface support: GLFW finds no Vulkan loader with window-surface extensions");
    }
}

WindowSystem::~WindowSystem() { glfwTerminate(); }

std::vector<std::string> WindowSystem::requiredInstanceExtensions()
{
    std::uint32_t count = 0;
    const char** names = glfwGetRequiredInstanceExtensions(&count);
    if (!names) throw Error("no Vulkan surface support: GLFW names no surface extension for this window system");
    return {names, names + count};
}

Window::Window(const VulkanContext& context, int width, int height, const std::string& title) : context_(context)
{
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API); // Vulkan, no OpenGL context
    window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
    if (!window_) throw Error("no window system: GLFW cannot open a window (" + boundedLine(lastGlfwError, 120) + ")");
    try {
        createSurface();
        const vk::raii::Device& device = context_.device();
        pool_ = vk::raii::CommandPool(device, vk::CommandPoolCreateInfo(vk::CommandPoolCreateFlagBits::eResetCommandBuffer, context_.queueFamily()));
        vk::raii::CommandBuffers buffers(device, vk::CommandBufferAllocateInfo(*pool_, vk::CommandBufferLevel::ePrimary, 1));
        commands_ = std::move(buffers[0]);
        frameDone_ = vk::raii::Fence(device, vk::FenceCreateInfo(vk::FenceCreateFlagBits::eSignaled));
        imageAcquired_ = vk::raii::Semaphore(device, vk::SemaphoreCreateInfo());
    } catch (...) {
        surface_ = nullptr;
        glfwDestroyWindow(window_);
        throw;
    }
}

Window::~Window()
{
    // Nothing may be in flight when the swapchain, its semaphores and the staging buffer go.
    context_.device().waitIdle();
    swapchain_ = nullptr;
    surface_ = nullptr;
    glfwDestroyWindow(window_);
}

bool Window::closeRequested() const { return glfwWindowShouldClose(window_) == GLFW_TRUE; }

void Window::setTitle(const std::string& title) { glfwSetWindowTitle(window_, title.c_str()); }

void Window::createSurface()
{
    VkSurfaceKHR surface = VK_NULL_HANDLE;
    if (glfwCreateWindowSurface(static_cast<VkInstance>(*context_.instance()), window_, nullptr, &surface) != VK_SUCCESS) {
        throw Error("no Vulkan surface support: cannot create a Vulkan surface for the window (" + boundedLine(lastGlfwError, 120) + ")");
    }
    surface_ = vk::raii::SurfaceKHR(context_.instance(), surface);
    if (!context_.physicalDevice().getSurfaceSupportKHR(context_.queueFamily(), *surface_)) {
        throw Error("no Vulkan surface support: device " + context_.info().name + " cannot present to this window from its queue");
    }
}

void Window::createSwapchain(vk::Extent2D framebuffer)
{
    const vk::raii::PhysicalDevice& physical = context_.physicalDevice();
    const vk::SurfaceCapabilitiesKHR capabilities = physical.getSurfaceCapabilitiesKHR(*surface_);
    if (!(capabilities.supportedUsageFlags & vk::ImageUsageFlagBits::eTransferDst)) {
        throw Error("no Vulkan surface support: the window's swapchain images cannot be copied to (no transfer-destination use)");
    }
    // 8-bit UNORM: the frames arrive already encoded (gamma 2.2, as the study's PNGs), byte for byte.
    format_ = vk::Format::eUndefined;
    vk::ColorSpaceKHR colourSpace{};
    for (const vk::SurfaceFormatKHR& f : physical.getSurfaceFormatsKHR(*surface_)) {
        if (f.format == vk::Format::eB8G8R8A8Unorm || f.format == vk::Format::eR8G8B8A8Unorm) {
            format_ = f.format;
            colourSpace = f.colorSpace;
            break;
        }
    }
    if (format_ == vk::Format::eUndefined) throw Error("no Vulkan surface support: the window offers no 8-bit UNORM RGBA or BGRA format");
    extent_ = capabilities.currentExtent.width != 0xFFFFFFFFU ? capabilities.currentExtent : framebuffer;
    extent_.width = std::clamp(extent_.width, capabilities.minImageExtent.width, capabilities.maxImageExtent.width);
    extent_.height = std::clamp(extent_.height, capabilities.minImageExtent.height, capabilities.maxImageExtent.height);
    std::uint32_t imageCount = capabilities.minImageCount + 1;
    if (capabilities.maxImageCount > 0) imageCount = std::min(imageCount, capabilities.maxImageCount);
    const vk::CompositeAlphaFlagBitsKHR alpha = (capabilities.supportedCompositeAlpha & vk::CompositeAlphaFlagBitsKHR::eOpaque)
                                                    ? vk::CompositeAlphaFlagBitsKHR::eOpaque
                                                    : vk::CompositeAlphaFlagBitsKHR::eInherit;
    vk::SwapchainCreateInfoKHR info({}, *surface_, imageCount, format_, colourSpace, extent_, 1, vk::ImageUsageFlagBits::eTransferDst,
                                    vk::SharingMode::eExclusive, {}, capabilities.currentTransform, alpha, vk::PresentModeKHR::eFifo, VK_TRUE,
                                    *swapchain_);
    vk::raii::SwapchainKHR replacement(context_.device(), info);
    swapchain_ = std::move(replacement);
    images_ = swapchain_.getImages();
    copyDone_.clear();
    for (std::size_t i = 0; i < images_.size(); ++i) copyDone_.emplace_back(context_.device(), vk::SemaphoreCreateInfo());
    stale_ = false;
}

vk::Extent2D Window::prepare()
{
    int width = 0, height = 0;
    glfwGetFramebufferSize(window_, &width, &height);
    if (width < 2 || height < 2) return {0, 0}; // minimised (the renderer draws at least 2 x 2)
    const vk::Extent2D framebuffer(static_cast<std::uint32_t>(width), static_cast<std::uint32_t>(height));
    if (stale_ || surfaceLost_ || framebuffer != extent_) {
        context_.device().waitIdle(); // the old swapchain's images may still be read by a present
        if (surfaceLost_) {
            swapchain_ = nullptr;
            surface_ = nullptr;
            createSurface();
            surfaceLost_ = false;
        }
        createSwapchain(framebuffer);
    }
    return extent_.width < 2 || extent_.height < 2 ? vk::Extent2D(0, 0) : extent_;
}

bool Window::present(const std::vector<unsigned char>& rgb, vk::Extent2D extent)
{
    if (stale_ || extent != extent_ || rgb.size() != std::size_t(extent.width) * extent.height * 3) return false;
    const vk::raii::Device& device = context_.device();
    // One frame in flight: the staging buffer and the command buffer are reused.
    if (device.waitForFences(*frameDone_, VK_TRUE, UINT64_MAX) != vk::Result::eSuccess) throw Error("internal: fence wait failed");
    std::uint32_t imageIndex = 0;
    try {
        auto [result, index] = swapchain_.acquireNextImage(UINT64_MAX, *imageAcquired_);
        if (result == vk::Result::eSuboptimalKHR) stale_ = true; // still presentable; recreate afterwards
        imageIndex = index;
    } catch (const vk::OutOfDateKHRError&) {
        stale_ = true;
        return false;
    } catch (const vk::SurfaceLostKHRError&) {
        surfaceLost_ = true;
        return false;
    }
    device.resetFences(*frameDone_);

    const vk::DeviceSize bytes = vk::DeviceSize(extent.width) * extent.height * 4;
    if (staging_.size < bytes) staging_ = context_.createHostBuffer(bytes, vk::BufferUsageFlagBits::eTransferSrc);
    auto* out = static_cast<unsigned char*>(staging_.mapped);
    const bool bgra = format_ == vk::Format::eB8G8R8A8Unorm;
    for (std::size_t i = 0, pixels = std::size_t(extent.width) * extent.height; i < pixels; ++i) {
        out[4 * i + 0] = rgb[3 * i + (bgra ? 2 : 0)];
        out[4 * i + 1] = rgb[3 * i + 1];
        out[4 * i + 2] = rgb[3 * i + (bgra ? 0 : 2)];
        out[4 * i + 3] = 255;
    }

    const vk::Image image = images_[imageIndex];
    const vk::ImageSubresourceRange whole(vk::ImageAspectFlagBits::eColor, 0, 1, 0, 1);
    commands_.reset();
    commands_.begin(vk::CommandBufferBeginInfo(vk::CommandBufferUsageFlagBits::eOneTimeSubmit));
    vk::ImageMemoryBarrier toCopy({}, vk::AccessFlagBits::eTransferWrite, vk::ImageLayout::eUndefined, vk::ImageLayout::eTransferDstOptimal,
                                  VK_QUEUE_FAMILY_IGNORED, VK_QUEUE_FAMILY_IGNORED, image, whole);
    commands_.pipelineBarrier(vk::PipelineStageFlagBits::eTransfer, vk::PipelineStageFlagBits::eTransfer, {}, {}, {}, toCopy);
    vk::BufferImageCopy region(0, 0, 0, vk::ImageSubresourceLayers(vk::ImageAspectFlagBits::eColor, 0, 0, 1), {0, 0, 0},
                               vk::Extent3D(extent.width, extent.height, 1));
    commands_.copyBufferToImage(*staging_.buffer, image, vk::ImageLayout::eTransferDstOptimal, region);
    vk::ImageMemoryBarrier toPresent(vk::AccessFlagBits::eTransferWrite, {}, vk::ImageLayout::eTransferDstOptimal, vk::ImageLayout::ePresentSrcKHR,
                                     VK_QUEUE_FAMILY_IGNORED, VK_QUEUE_FAMILY_IGNORED, image, whole);
    commands_.pipelineBarrier(vk::PipelineStageFlagBits::eTransfer, vk::PipelineStageFlagBits::eBottomOfPipe, {}, {}, {}, toPresent);
    commands_.end();

    const vk::PipelineStageFlags waitStage = vk::PipelineStageFlagBits::eTransfer;
    const vk::CommandBuffer commandBuffer = *commands_;
    const vk::Semaphore acquired = *imageAcquired_, copied = *copyDone_[imageIndex];
    context_.queue().submit(vk::SubmitInfo(acquired, waitStage, commandBuffer, copied), *frameDone_);
    const vk::SwapchainKHR swapchain = *swapchain_;
    try {
        if (context_.queue().presentKHR(vk::PresentInfoKHR(copied, swapchain, imageIndex)) == vk::Result::eSuboptimalKHR) stale_ = true;
    } catch (const vk::OutOfDateKHRError&) {
        stale_ = true;
    } catch (const vk::SurfaceLostKHRError&) {
        surfaceLost_ = true;
    }
    return true;
}

} // namespace specaa::view
