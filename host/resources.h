// The host's buffers, images and barriers: the few resources its targets,
// meshes, capture buffers and the window's swapchain depth need, made the
// simple way (host-visible buffers, one-level images), which is fine for
// tests and samples.
#pragma once

#include <cstdint>

#include <vulkan/vulkan.h>

#include <gregfold/result.h>

#include "device.h"

namespace gregfold::headless {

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
                    VkImageView& view, VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT);

// One image layout transition with its stages and accesses.
void image_barrier(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, VkImageLayout from, VkImageLayout to,
                   VkPipelineStageFlags src_stage, VkAccessFlags src_access, VkPipelineStageFlags dst_stage,
                   VkAccessFlags dst_access);

} // namespace gregfold::headless
