// specaa view: a GLFW window with a Vulkan swapchain that shows RGB8 frames. It draws nothing
// itself: the frames come from specaa trade's renderer (view.cpp) and are copied into the
// swapchain image, so the viewer has no second renderer.
#pragma once

#include "gpu/device.hpp"

#include <cstdint>
#include <string>
#include <vector>

struct GLFWwindow;

namespace specaa::view {

// glfwInit and glfwTerminate. Throws specaa::Error (one line) with no window system (no DISPLAY)
// or no Vulkan surface support in GLFW.
class WindowSystem {
public:
    WindowSystem();
    WindowSystem(const WindowSystem&) = delete;
    WindowSystem& operator=(const WindowSystem&) = delete;
    ~WindowSystem();
    // The instance extensions a window surface needs (VK_KHR_surface and the platform's).
    [[nodiscard]] static std::vector<std::string> requiredInstanceExtensions();
};

class Window {
public:
    // Opens a window of width x height screen pixels and a swapchain on `context`'s queue.
    // Throws specaa::Error when that queue cannot present to it or the surface has no 8-bit
    // UNORM format with transfer-destination use.
    Window(const VulkanContext& context, int width, int height, const std::string& title);
    Window(const Window&) = delete;
    Window& operator=(const Window&) = delete;
    ~Window();

    [[nodiscard]] GLFWwindow* handle() const { return window_; }
    [[nodiscard]] bool closeRequested() const;
    void setTitle(const std::string& title);

    // Brings the swapchain to the window's current framebuffer size (recreating it after a
    // resize, an out-of-date or suboptimal present, or a lost surface) and returns its extent;
    // 0 x 0 while the window is minimised (nothing can be presented then).
    [[nodiscard]] vk::Extent2D prepare();
    // Presents RGB8 pixels (row 0 at the top) of the extent prepare() returned. A frame of
    // another size (the window changed meanwhile) is dropped. Returns whether it was presented.
    bool present(const std::vector<unsigned char>& rgb, vk::Extent2D extent);

private:
    void createSurface();
    void createSwapchain(vk::Extent2D framebuffer);

    const VulkanContext& context_;
    GLFWwindow* window_ = nullptr;
    vk::raii::SurfaceKHR surface_ = nullptr;
    vk::raii::SwapchainKHR swapchain_ = nullptr;
    std::vector<vk::Image> images_;
    vk::Format format_ = vk::Format::eUndefined;
    vk::Extent2D extent_{0, 0};
    bool stale_ = true; // the swapchain must be recreated before the next frame
    bool surfaceLost_ = false;
    vk::raii::CommandPool pool_ = nullptr;
    vk::raii::CommandBuffer commands_ = nullptr;
    vk::raii::Fence frameDone_ = nullptr;
    vk::raii::Semaphore imageAcquired_ = nullptr;
    std::vector<vk::raii::Semaphore> copyDone_; // one per swapchain image: present waits on it
    HostBuffer staging_;
};

} // namespace specaa::view
