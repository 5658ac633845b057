// gregfold/vulkan/renderer.h: Gregory patches drawn by hardware tessellation
// into the host's frame.
//
// The renderer holds pipelines for the host's target formats (dynamic
// rendering, or a host VkRenderPass and subpass). record_draw() records into
// a command buffer the host has begun and is rendering with; it never
// begins, ends, submits or waits.
//
// State left behind: record_draw() binds its own graphics pipelines, vertex
// and index buffers, descriptor set 0 and push constants; it sets the
// viewport and scissor (dynamic state) only when the settings ask
// (DrawSettings::set_viewport, on by default), otherwise it draws with the
// host's. Afterwards the host rebinds whatever it draws next with; nothing
// else is changed.
//
// Winding: the front face is the side du x dv points to (the tessellation
// domain origin is set to lower-left and triangles wind counter-clockwise in
// (u, v)), given a view-projection into Vulkan clip space (y down).
#pragma once

#include <cstdint>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "gregfold/result.h"
#include "gregfold/vulkan/context.h"
#include "gregfold/vulkan/patch_buffer.h"

namespace gregfold::vulkan {

struct RendererCreateInfo {
    Context context;
    Features features;
    VkFormat color_format = VK_FORMAT_UNDEFINED;
    VkFormat depth_format = VK_FORMAT_UNDEFINED; // VK_FORMAT_UNDEFINED: no depth test
    // The rendering's stencil attachment format (dynamic rendering only;
    // VK_FORMAT_UNDEFINED: none attached). A host that attaches both aspects
    // of a D32_SFLOAT_S8_UINT image gives that format here and as
    // depth_format. The pipelines never test or write stencil.
    VkFormat stencil_format = VK_FORMAT_UNDEFINED;
    // The host's depth convention: VK_COMPARE_OP_GREATER_OR_EQUAL (or
    // GREATER) for reverse-Z, where near is 1. The ink lines and wireframe
    // are pushed towards the viewer the matching way.
    VkCompareOp depth_compare_op = VK_COMPARE_OP_LESS_OR_EQUAL;
    bool depth_write = true; // false: test only (e.g. after a depth pre-pass)
    // The target's samples: every pipeline is made for this count (MSAA).
    VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
    // VK_NULL_HANDLE: dynamic rendering with the formats above. Otherwise the
    // pipelines are made for this render pass and subpass.
    VkRenderPass render_pass = VK_NULL_HANDLE;
    std::uint32_t subpass = 0;
    VkPipelineCache pipeline_cache = VK_NULL_HANDLE;
    // Highest tessellation level used, clamped to the device's limit.
    std::uint32_t max_tess_level = 64;
    // Tessellated vertices per draw call at most. Mesa's lavapipe (22.3)
    // renders garbage when one draw's chunk of up to 204 patches produces more
    // than 65535 vertices, so draws are split to patches x (L+1)^2 <= this.
    std::uint32_t max_vertices_per_draw = 65535;
};

struct Renderer; // opaque

Result<Renderer*> create_renderer(const RendererCreateInfo& info);
void destroy_renderer(Renderer* renderer); // null is ignored; the GPU must be done with it

enum class Shading : std::uint32_t { cel = 0, normals = 1, uv = 2, patch_id = 3 };

struct DrawSettings {
    glm::mat4 view_proj{1.0f};                 // world -> Vulkan clip space
    glm::vec3 camera_position{0.0f, 0.0f, 5.0f}; // world, for the rim light
    glm::vec3 light_direction{0.3f, 0.8f, 0.5f}; // towards the light, world (normalised here)
    glm::vec3 base_color{0.85f, 0.35f, 0.40f};
    std::uint32_t width = 0, height = 0; // target size in pixels: the adaptive levels' and ink lines' pixels
    // Viewport and scissor: with set_viewport record_draw sets them to
    // `viewport` (or, when its size is 0, to the whole width x height);
    // without, it keeps the ones the host set (e.g. one half of a split
    // screen, whose size should then be width x height).
    bool set_viewport = true;
    VkViewport viewport{0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 1.0f};

    // Tessellation: a fixed level in [1, max_tess_level], or 0 for adaptive
    // levels of about `pixels_per_segment` pixels per segment on each edge.
    float tess_level = 16.0f;
    float pixels_per_segment = 8.0f;

    Shading shading = Shading::cel;
    bool surface = true;         // the shaded surface
    bool wireframe = false;      // its tessellated triangles as lines (needs fill_mode_non_solid)
    bool cage = false;           // the control cage as lines
    bool cull_back_faces = false; // cloth is two-sided; culling shows the winding convention
    bool outline = false;         // ink lines on silhouettes (a fold's lip included), anime style
    float outline_pixels = 1.5f;  // line width, in [0, 15]
    glm::vec3 outline_color{0.16f, 0.09f, 0.12f};
    glm::vec3 wire_color{0.1f, 0.1f, 0.15f};
    glm::vec3 cage_color{0.2f, 0.9f, 0.3f};

    // Append every evaluated vertex to the buffer set by set_capture_buffer()
    // (needs vertex_pipeline_stores_and_atomics).
    bool capture = false;
};

struct DrawStats {
    std::uint32_t draw_calls = 0;
    std::uint32_t patches = 0;
};

// Records the patches uploaded for `frame` (see upload()). The command
// buffer must be inside the target's rendering (vkCmdBeginRendering or the
// render pass and subpass given at creation).
// It only reads the renderer: several threads may record with one renderer
// at once, into different command buffers.
Result<DrawStats> record_draw(const Renderer& renderer, VkCommandBuffer cmd, const PatchBuffer& patches,
                              std::uint64_t frame, const DrawSettings& settings);

// Where capturing draws append their vertices: a storage buffer of a 16-byte
// header (uint count, capacity, two pad words) and then one
// gregfold::gpu::CapturedVertex (gregfold/gpu/layout.h, 48 bytes) per vertex.
// The host zeroes count, sets capacity, and reads it back after the draw.
// Call only while no submitted work uses the renderer.
Status set_capture_buffer(Renderer& renderer, VkBuffer buffer, VkDeviceSize offset, VkDeviceSize size);

// Patches per draw call at tessellation level `level` under the split rule above.
std::uint32_t patches_per_draw(const Renderer& renderer, float level);

} // namespace gregfold::vulkan
