// A headless Vulkan host for Gregfold's tests, benchmarks and samples: it
// creates the instance and device (whatever is present; lavapipe on CI),
// an offscreen colour + depth target, reads it back and writes PNG. It plays
// the engine, so the library's borrowed-handles API is exercised for real.
//
// Not part of the library and not for engines: an engine brings its own
// instance, device and frame.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <vulkan/vulkan.h>

#include <gregfold/result.h>
#include <gregfold/vulkan/context.h>
#include <gregfold/vulkan/renderer.h>

namespace gregfold::headless {

struct DeviceOptions {
    // VK_LAYER_KHRONOS_validation with synchronization validation; every
    // warning or error it reports is counted (see validation_messages()).
    bool validation = true;
};

struct Device {
    VkInstance instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    VkPhysicalDevice physical_device = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    std::uint32_t queue_family = 0;
    VkCommandPool command_pool = VK_NULL_HANDLE;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    vulkan::Features features;
    std::string name;      // the physical device's name
    bool is_cpu = false;   // a software rasteriser such as lavapipe
    bool validation = false;
    std::vector<std::string> messages; // validation warnings and errors, in order

    vulkan::Context context() const { return {instance, physical_device, device, queue, queue_family, nullptr}; }
};

// Sets XDG_RUNTIME_DIR when it is unset (Mesa wants one). ErrorCode::unsupported
// with a clear message when there is no Vulkan device with tessellation.
Result<Device*> create_device(const DeviceOptions& options = {});
void destroy_device(Device* device);

struct Target {
    std::uint32_t width = 0, height = 0;
    VkFormat color_format = VK_FORMAT_R8G8B8A8_UNORM;
    VkFormat depth_format = VK_FORMAT_D32_SFLOAT;
    VkImage color = VK_NULL_HANDLE, depth = VK_NULL_HANDLE;
    VkDeviceMemory color_memory = VK_NULL_HANDLE, depth_memory = VK_NULL_HANDLE;
    VkImageView color_view = VK_NULL_HANDLE, depth_view = VK_NULL_HANDLE;
    VkBuffer readback = VK_NULL_HANDLE;
    VkDeviceMemory readback_memory = VK_NULL_HANDLE;
    const std::uint8_t* pixels = nullptr; // RGBA8, width * height * 4, valid after render()
};

Result<Target*> create_target(Device& device, std::uint32_t width, std::uint32_t height);
void destroy_target(Device& device, Target* target);

// Records one frame into the device's command buffer: clears the target,
// begins dynamic rendering, calls draw(cmd), ends rendering, copies the
// colour image for read-back, submits and waits. draw returns its own errors.
Status render(Device& device, Target& target, const glm::vec4& clear_color,
              const std::function<Status(VkCommandBuffer)>& draw);

// Records work outside rendering (e.g. buffer clears), submits and waits.
Status submit_and_wait(Device& device, const std::function<void(VkCommandBuffer)>& record);

// A host-visible, host-coherent buffer, mapped.
struct Buffer {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    void* mapped = nullptr;
    VkDeviceSize size = 0;
};
Result<Buffer> create_buffer(Device& device, VkDeviceSize size, VkBufferUsageFlags usage);
void destroy_buffer(Device& device, Buffer& buffer);

// A 2D image of one mip level and layer, device-local where possible, with a view.
Status create_image(const Device& device, std::uint32_t width, std::uint32_t height, VkFormat format,
                    VkImageUsageFlags usage, VkImageAspectFlags aspect, VkImage& image, VkDeviceMemory& memory,
                    VkImageView& view);

// One image layout transition with its stages and accesses.
void image_barrier(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, VkImageLayout from, VkImageLayout to,
                   VkPipelineStageFlags src_stage, VkAccessFlags src_access, VkPipelineStageFlags dst_stage,
                   VkAccessFlags dst_access);

struct Target;
// A gregfold renderer for this device and an offscreen target's formats.
Result<vulkan::Renderer*> create_renderer_for(const Device& device, const Target& target);

// A camera at `eye` looking at `target` (y up), projected into Vulkan clip
// space (y down, depth 0..1), as gregfold::vulkan::DrawSettings::view_proj wants.
glm::mat4 view_projection(const glm::vec3& eye, const glm::vec3& target, float fov_deg, float aspect,
                          float near_plane = 0.1f, float far_plane = 100.0f);

struct Image {
    std::uint32_t width = 0, height = 0;
    std::vector<std::uint8_t> rgba;
};
Image copy_pixels(const Target& target);
Status write_png(const std::filesystem::path& path, const Image& image);
Result<Image> read_png(const std::filesystem::path& path);

} // namespace gregfold::headless
