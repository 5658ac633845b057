// The host's offscreen frame: a colour + depth target drawn with dynamic
// rendering, read back to the CPU after every frame (tests compare its
// pixels, samples write them as PNG), and a gregfold renderer made for its
// formats. With more than one sample, it draws into multisampled colour and
// depth images and resolves the colour (the average of its samples) into
// the single-sampled image read back.
#pragma once

#include <cstdint>
#include <functional>

#include <glm/vec4.hpp>
#include <vulkan/vulkan.h>

#include <gregfold/result.h>
#include <gregfold/vulkan/renderer.h>

#include "device.h"
#include "image_io.h"

namespace gregfold::headless {

struct Target {
    std::uint32_t width = 0, height = 0;
    VkFormat color_format = VK_FORMAT_R8G8B8A8_UNORM;
    VkFormat depth_format = VK_FORMAT_D32_SFLOAT;
    VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
    VkImage color = VK_NULL_HANDLE, depth = VK_NULL_HANDLE; // depth has `samples`; color one (read back)
    VkImage msaa = VK_NULL_HANDLE; // with samples > 1: the colour drawn into, resolved into `color`
    VkDeviceMemory msaa_memory = VK_NULL_HANDLE;
    VkImageView msaa_view = VK_NULL_HANDLE;
    VkDeviceMemory color_memory = VK_NULL_HANDLE, depth_memory = VK_NULL_HANDLE;
    VkImageView color_view = VK_NULL_HANDLE, depth_view = VK_NULL_HANDLE;
    VkBuffer readback = VK_NULL_HANDLE;
    VkDeviceMemory readback_memory = VK_NULL_HANDLE;
    const std::uint8_t* pixels = nullptr; // RGBA8, width * height * 4, valid after render()
    float clear_depth = 1.0f; // 0 for reverse-Z
};

// Whether a depth format also holds stencil (then both aspects are attached).
bool has_stencil(VkFormat depth_format);

Result<Target*> create_target(Device& device, std::uint32_t width, std::uint32_t height,
                              VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT,
                              VkFormat depth_format = VK_FORMAT_D32_SFLOAT);
void destroy_target(Device& device, Target* target);

// Records one frame into the device's command buffer: clears the target,
// begins dynamic rendering, calls draw(cmd), ends rendering, copies the
// colour image for read-back, submits and waits. draw returns its own errors.
Status render(Device& device, Target& target, const glm::vec4& clear_color,
              const std::function<Status(VkCommandBuffer)>& draw);

// Begins dynamic rendering into `color` (cleared to clear_color, stored) and
// `depth` (cleared to clear_depth, not stored), both already in their
// attachment layouts; render() and the window's swapchain frames both draw
// this way. With a `resolve` view, `color` is multisampled, resolved into
// `resolve` (in the colour attachment layout too) and not stored. With
// `stencil`, `depth` is a depth-stencil view attached as both (stencil
// cleared to 0).
void begin_rendering(VkCommandBuffer cmd, VkImageView color, VkImageView depth, VkExtent2D extent,
                     const glm::vec4& clear_color, VkImageView resolve = VK_NULL_HANDLE, bool stencil = false,
                     float clear_depth = 1.0f);

// The target's last frame (after render()), copied out of the read-back
// buffer; the second form reuses `into`'s storage (a frame loop allocates
// nothing once it has one image of the target's size).
Image copy_pixels(const Target& target);
void copy_pixels(const Target& target, Image& into);

// A gregfold renderer for this device and an offscreen target's formats.
Result<vulkan::Renderer*> create_renderer_for(const Device& device, const Target& target);

} // namespace gregfold::headless
