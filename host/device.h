// The host's Vulkan instance and device, for Gregfold's tests, benchmarks and
// samples: it creates them (whatever is present; lavapipe on CI), counts what
// the validation layer reports, and submits one command buffer at a time. It
// plays the engine, so the library's borrowed-handles API is exercised for
// real. The window mode (samples/shoulder/window.cpp) creates its device here
// too, asking for its surface and swapchain extension through DeviceOptions.
//
// Not part of the library and not for engines: an engine brings its own
// instance, device and frame.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include <gregfold/result.h>
#include <gregfold/vulkan/context.h>

namespace gregfold::headless {

struct DeviceOptions {
    // VK_LAYER_KHRONOS_validation with synchronization validation; every
    // warning or error it reports is counted (see Device::messages).
    bool validation = true;
    // Also print each validation message to stderr as it comes ("validation: ...").
    bool print_messages = false;
    const char* application_name = "gregfold-headless";
    // What a window needs beyond the headless set: the instance extensions
    // its surface wants (glfwGetRequiredInstanceExtensions) and device
    // extensions (VK_KHR_swapchain).
    std::vector<const char*> instance_extensions = {};
    std::vector<const char*> device_extensions = {};
    // Creates the surface the chosen queue family must present to, once the
    // instance exists; the Device owns it from then on. Unset: no surface.
    std::function<Status(VkInstance, VkSurfaceKHR&)> create_surface = {};
    // On a CPU device (lavapipe), keep freed memory in the process instead of
    // handing it back to the kernel (glibc's trim and mmap thresholds raised,
    // see keep_heap_for_cpu_rendering()).
    bool keep_heap_on_cpu_device = true;
};

// Lavapipe allocates and frees several MB of tessellation and raster
// buffers every draw; glibc returns them to the kernel (heap trim, munmap of
// large blocks) and the next frame faults every page in again, which
// measured as most of the sample's frame time. Raising M_TRIM_THRESHOLD and
// M_MMAP_THRESHOLD keeps those pages. An engine rendering on lavapipe may do
// the same at start-up. Process-wide; a no-op off glibc.
void keep_heap_for_cpu_rendering();

struct Device {
    VkInstance instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    VkSurfaceKHR surface = VK_NULL_HANDLE; // with DeviceOptions::create_surface
    VkPhysicalDevice physical_device = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE; // draws, and presents to `surface` when there is one
    std::uint32_t queue_family = 0;
    VkCommandPool command_pool = VK_NULL_HANDLE; // its buffers can be reset one by one
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    vulkan::Features features;
    std::string name;      // the physical device's name
    bool is_cpu = false;   // a software rasteriser such as lavapipe
    bool validation = false;
    bool print_messages = false;
    std::vector<std::string> messages; // validation warnings and errors, in order

    vulkan::Context context() const {
        vulkan::Context c;
        c.instance = instance;
        c.physical_device = physical_device;
        c.device = device;
        c.get_instance_proc_addr = vkGetInstanceProcAddr; // the host links the loader
        return c;
    }
};

// Sets XDG_RUNTIME_DIR when it is unset (Mesa wants one). ErrorCode::unsupported
// with a clear message when there is no Vulkan device with tessellation.
Result<Device*> create_device(const DeviceOptions& options = {});
void destroy_device(Device* device);

// Records work outside rendering (e.g. buffer clears), submits and waits.
Status submit_and_wait(Device& device, const std::function<void(VkCommandBuffer)>& record);

} // namespace gregfold::headless
