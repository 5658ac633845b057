#include "render_target.h"

#include "resources.h"

namespace gregfold::headless {
namespace {

// The target's images into their attachment layouts; their contents are
// cleared, so the previous frame's (read by its copy) are dropped.
void begin_target_frame(VkCommandBuffer cmd, const Target& t, const glm::vec4& clear) {
    image_barrier(cmd, t.color, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                  VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT,
                  VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
                  VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_COLOR_ATTACHMENT_READ_BIT);
    if (t.msaa) {
        image_barrier(cmd, t.msaa, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                      VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
                      VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
                      VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_COLOR_ATTACHMENT_READ_BIT);
    }
    const bool stencil = has_stencil(t.depth_format);
    image_barrier(cmd, t.depth, VK_IMAGE_ASPECT_DEPTH_BIT | (stencil ? VK_IMAGE_ASPECT_STENCIL_BIT : 0u),
                  VK_IMAGE_LAYOUT_UNDEFINED,
                  stencil ? VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL : VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                  VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT,
                  VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                  VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT,
                  VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
    if (t.msaa) {
        begin_rendering(cmd, t.msaa_view, t.depth_view, {t.width, t.height}, clear, t.color_view, stencil, t.clear_depth);
    } else {
        begin_rendering(cmd, t.color_view, t.depth_view, {t.width, t.height}, clear, VK_NULL_HANDLE, stencil, t.clear_depth);
    }
}

// After rendering: the frame's storage writes (captured vertices) and its
// colour image, copied into the read-back buffer, become visible to the host.
void record_readback(VkCommandBuffer cmd, const Target& t) {
    VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_ALL_GRAPHICS_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0,
                         nullptr);
    image_barrier(cmd, t.color, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                  VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
                  VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {t.width, t.height, 1};
    vkCmdCopyImageToBuffer(cmd, t.color, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, t.readback, 1, &region);
    VkBufferMemoryBarrier bb{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER};
    bb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    bb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    bb.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    bb.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    bb.buffer = t.readback;
    bb.size = VK_WHOLE_SIZE;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 0, nullptr, 1, &bb, 0,
                         nullptr);
}

} // namespace

bool has_stencil(VkFormat f) {
    return f == VK_FORMAT_D32_SFLOAT_S8_UINT || f == VK_FORMAT_D24_UNORM_S8_UINT || f == VK_FORMAT_D16_UNORM_S8_UINT;
}

Result<Target*> create_target(Device& d, std::uint32_t width, std::uint32_t height, VkSampleCountFlagBits samples,
                              VkFormat depth_format) {
    auto* t = new Target;
    t->depth_format = depth_format;
    t->width = width;
    t->height = height;
    t->samples = samples;
    auto fail = [&](Error e) -> Result<Target*> {
        destroy_target(d, t);
        return e;
    };
    if (Status s = create_image(d, width, height, t->color_format,
                                VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                                VK_IMAGE_ASPECT_COLOR_BIT, t->color, t->color_memory, t->color_view);
        !s) {
        return fail(s.error());
    }
    if (samples != VK_SAMPLE_COUNT_1_BIT) {
        if (Status s = create_image(d, width, height, t->color_format,
                                    VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSIENT_ATTACHMENT_BIT,
                                    VK_IMAGE_ASPECT_COLOR_BIT, t->msaa, t->msaa_memory, t->msaa_view, samples);
            !s) {
            return fail(s.error());
        }
    }
    if (Status s = create_image(d, width, height, t->depth_format, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                                VK_IMAGE_ASPECT_DEPTH_BIT | (has_stencil(depth_format) ? VK_IMAGE_ASPECT_STENCIL_BIT : 0u),
                                t->depth, t->depth_memory, t->depth_view, samples);
        !s) {
        return fail(s.error());
    }
    Result<Buffer> rb = create_buffer(d, VkDeviceSize(width) * height * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
    if (!rb) return fail(rb.error());
    t->readback = rb.value().buffer;
    t->readback_memory = rb.value().memory;
    t->pixels = static_cast<const std::uint8_t*>(rb.value().mapped);
    return t;
}

void destroy_target(Device& d, Target* t) {
    if (!t) return;
    vkDeviceWaitIdle(d.device);
    if (t->pixels) vkUnmapMemory(d.device, t->readback_memory);
    vkDestroyBuffer(d.device, t->readback, nullptr);
    vkFreeMemory(d.device, t->readback_memory, nullptr);
    vkDestroyImageView(d.device, t->color_view, nullptr);
    vkDestroyImageView(d.device, t->depth_view, nullptr);
    vkDestroyImageView(d.device, t->msaa_view, nullptr);
    vkDestroyImage(d.device, t->msaa, nullptr);
    vkFreeMemory(d.device, t->msaa_memory, nullptr);
    vkDestroyImage(d.device, t->color, nullptr);
    vkDestroyImage(d.device, t->depth, nullptr);
    vkFreeMemory(d.device, t->color_memory, nullptr);
    vkFreeMemory(d.device, t->depth_memory, nullptr);
    delete t;
}

void begin_rendering(VkCommandBuffer cmd, VkImageView color_view, VkImageView depth_view, VkExtent2D extent,
                     const glm::vec4& clear, VkImageView resolve, bool stencil, float clear_depth) {
    VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    color.imageView = color_view;
    color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    color.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    color.storeOp = resolve ? VK_ATTACHMENT_STORE_OP_DONT_CARE : VK_ATTACHMENT_STORE_OP_STORE;
    if (resolve) {
        color.resolveMode = VK_RESOLVE_MODE_AVERAGE_BIT;
        color.resolveImageView = resolve;
        color.resolveImageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    }
    color.clearValue.color = {{clear.r, clear.g, clear.b, clear.a}};
    VkRenderingAttachmentInfo depth{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    depth.imageView = depth_view;
    depth.imageLayout = stencil ? VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL : VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
    depth.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    depth.storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    depth.clearValue.depthStencil = {clear_depth, 0};
    VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
    ri.renderArea = {{0, 0}, extent};
    ri.layerCount = 1;
    ri.colorAttachmentCount = 1;
    ri.pColorAttachments = &color;
    ri.pDepthAttachment = &depth;
    ri.pStencilAttachment = stencil ? &depth : nullptr;
    vkCmdBeginRendering(cmd, &ri);
}

Status render(Device& d, Target& t, const glm::vec4& clear, const std::function<Status(VkCommandBuffer)>& draw) {
    Status drawn;
    Status submitted = submit_and_wait(d, [&](VkCommandBuffer cmd) {
        begin_target_frame(cmd, t, clear);
        drawn = draw(cmd);
        vkCmdEndRendering(cmd);
        record_readback(cmd, t);
    });
    if (!drawn) return drawn;
    return submitted;
}

void copy_pixels(const Target& t, Image& into) {
    into.width = t.width;
    into.height = t.height;
    into.rgba.assign(t.pixels, t.pixels + std::size_t(t.width) * t.height * 4);
}

Image copy_pixels(const Target& t) {
    Image img;
    copy_pixels(t, img);
    return img;
}

Result<vulkan::Renderer*> create_renderer_for(const Device& device, const Target& target) {
    vulkan::RendererCreateInfo info;
    info.context = device.context();
    info.features = device.features;
    info.color_format = target.color_format;
    info.depth_format = target.depth_format;
    info.samples = target.samples;
    info.stencil_format = has_stencil(target.depth_format) ? target.depth_format : VK_FORMAT_UNDEFINED;
    return vulkan::create_renderer(info);
}

} // namespace gregfold::headless
