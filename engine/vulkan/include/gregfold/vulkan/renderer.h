// gregfold/vulkan/renderer.h: Gregory patches drawn by hardware tessellation
// into the host's frame.
//
// The renderer holds pipelines for the host's target formats (dynamic
// rendering, or a host VkRenderPass and subpass). record_draw() records into
// a command buffer the host has begun and is rendering with; it never
// begins, ends, submits or waits.
//
// State left behind: record_draw() binds its own graphics pipelines, vertex
// and index buffers, descriptor set 0 and push constants, and sets the depth bias
// (dynamic state); it sets the viewport and scissor (dynamic state) only when the settings ask
// (DrawSettings::set_viewport, on by default), otherwise it draws with the
// host's. Afterwards the host rebinds whatever it draws next with; nothing
// else is changed.
//
// Winding: the front face is the side du x dv points to (the tessellation
// domain origin is set to lower-left and triangles wind counter-clockwise in
// (u, v)), given a view-projection into Vulkan clip space (y down).
#pragma once

#include "gregfold/vulkan_export.h"
#include "gregfold/packed_types.h"

#include <cstddef>
#include <cstdint>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "gregfold/result.h"
#include "gregfold/vulkan/context.h"
#include "gregfold/vulkan/patch_buffer.h"

namespace gregfold::vulkan {

inline constexpr std::uint32_t kMaxColorAttachments = 8;
// Descriptor sets of the host's material: sets 1..3 (every device binds at
// least 4 sets; set 0 is the library's).
inline constexpr std::uint32_t kMaxMaterialSets = 3;

struct RendererCreateInfo {
    Context context;
    Features features;
    // The single colour attachment's format. VK_FORMAT_UNDEFINED with a
    // depth_format (and no `rendering`): a depth-only renderer (shadow maps),
    // whose surface pipelines have no fragment shader.
    VkFormat color_format = VK_FORMAT_UNDEFINED;
    VkFormat depth_format = VK_FORMAT_UNDEFINED; // VK_FORMAT_UNDEFINED: no depth test
    // The whole attachment set of the host's dynamic rendering, as imgui's
    // Vulkan backend takes it: 0..8 colour formats, depth and stencil
    // formats and the view mask (multiview). When set it replaces
    // color_format, depth_format, stencil_format and view_mask; it is read
    // during create_renderer only (its pNext is ignored). With render_pass,
    // only its colorAttachmentCount is read (the subpass's colour count).
    // The library's fragment shader writes location 0; a colour
    // attachment count of 0 is depth-only as above.
    const VkPipelineRenderingCreateInfo* rendering = nullptr;
    std::uint32_t view_mask = 0; // dynamic rendering's viewMask (needs the multiview feature, and multiviewTessellationShader)
    // One blend state per colour attachment (as many as there are), read
    // during create_renderer only. Null: no blending, every channel of every
    // attachment written. The library's shading writes location 0 only, so
    // further attachments get undefined values unless the host's states mask
    // them (writeMask 0; differing states need the independentBlend feature)
    // or its own fragment shader writes them. The wireframe alpha-blends
    // every attachment.
    const VkPipelineColorBlendAttachmentState* color_blend = nullptr;
    // The host's own material (shaders/README.md#a-hosts-own-material): a
    // fragment shader's SPIR-V, which the surface pipelines (and capture's)
    // use instead of the library's cel shading, reading the tessellation
    // evaluation stage's outputs of gregfold/gpu/interface.glsl; null: the
    // library's shading. Read during create_renderer only.
    const std::uint32_t* fragment_spirv = nullptr;
    std::size_t fragment_spirv_bytes = 0;
    // Its descriptor set layouts, sets 1.. of the renderer's pipeline layout
    // (at most kMaxMaterialSets); the host keeps them, the renderer reads
    // them during create_renderer only.
    const VkDescriptorSetLayout* material_set_layouts = nullptr;
    std::uint32_t material_set_layout_count = 0;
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
    // Tessellated vertices per draw call at most: draws are split to
    // patches x (L+1)^2 <= this. 0 (the default) chooses from the driver
    // (VkPhysicalDeviceDriverProperties::driverID): 65535 on Mesa's llvmpipe
    // (lavapipe), which renders garbage when one draw's chunk of up to 204
    // patches produces more than 65535 vertices (Mesa 22.3), and no split on
    // every other driver. Any other value forces it on every driver;
    // kUnsplitDraws forces one draw for all patches. split_rule() says what
    // was chosen.
    std::uint32_t max_vertices_per_draw = 0;
    // The per-draw data ring (model matrices; gregfold/gpu/layout.h's
    // DrawData): frames_in_flight regions (1..8, at least the host's frames
    // in flight) of max_draws_per_frame 256-byte slots. record_draw for
    // frame f writes the region f % frames_in_flight, starting over when the
    // frame number changes; a draw past max_draws_per_frame in one frame is
    // an error (record_draw records nothing for it).
    std::uint32_t frames_in_flight = 2;
    std::uint32_t max_draws_per_frame = 1024;
};

// RendererCreateInfo::max_vertices_per_draw: never split a draw.
inline constexpr std::uint32_t kUnsplitDraws = 0xFFFFFFFFu;

struct Renderer; // opaque

[[nodiscard]] GREGFOLD_VULKAN_API Result<Renderer*> create_renderer(const RendererCreateInfo& info);
GREGFOLD_VULKAN_API void destroy_renderer(Renderer* renderer); // null is ignored; the GPU must be done with it

// The library's shading (without a host material): uv shows gf_uv (the
// garment's UVs, or each patch's (u, v) where none were uploaded).
enum class Shading : std::uint32_t { cel = 0, normals = 1, uv = 2, patch_id = 3 };

struct DrawSettings {
    PackedMat4 view_proj{1.0f};                 // world -> Vulkan clip space
    // Local -> world: the patches' control points are in the garment's own
    // frame; world positions and normals (the light and rim, the ink lines'
    // directions) are the model matrix applied, normals by its inverse
    // transpose. Must be invertible.
    PackedMat4 model{1.0f};
    // The previous frame's model and view-projection, for motion vectors
    // (the tessellation evaluation stage's previous positions, see
    // gregfold/gpu/interface.glsl). With has_previous false they are this
    // frame's: no motion.
    bool has_previous = false;
    PackedMat4 previous_model{1.0f};
    PackedMat4 previous_view_proj{1.0f};
    PackedVec3 camera_position{0.0f, 0.0f, 5.0f}; // world, for the rim light
    PackedVec3 light_direction{0.3f, 0.8f, 0.5f}; // towards the light, world (normalised here)
    PackedVec3 base_color{0.85f, 0.35f, 0.40f};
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

    // Which of the buffer's patches this draw draws (patch_buffer.h): by
    // default every one uploaded for the frame; one garment of several
    // sharing the buffer is its range.
    PatchRange patches{};

    Shading shading = Shading::cel;
    bool surface = true;         // the shaded surface
    bool wireframe = false;      // its tessellated triangles as lines (needs fill_mode_non_solid)
    bool cage = false;           // the control cage as lines
    bool cull_back_faces = false; // cloth is two-sided; culling shows the winding convention
    // The surface's depth bias (dynamic state, set by every draw): e.g. a
    // shadow pass's slope-scaled bias against acne. The clamp needs the
    // device's depthBiasClamp feature when non-zero.
    float depth_bias_constant = 0.0f;
    float depth_bias_slope = 0.0f;
    float depth_bias_clamp = 0.0f;
    bool outline = false;         // ink lines on silhouettes (a fold's lip included), anime style
    float outline_pixels = 1.5f;  // line width, in [0, 15]
    PackedVec3 outline_color{0.16f, 0.09f, 0.12f};
    PackedVec3 wire_color{0.1f, 0.1f, 0.15f};
    PackedVec3 cage_color{0.2f, 0.9f, 0.3f};

    // The host's material sets, bound at sets 1.. of pipeline_layout() before
    // the surface is drawn (null: the host bound them itself with that
    // layout, or its material has none).
    const VkDescriptorSet* material_sets = nullptr;
    std::uint32_t material_set_count = 0;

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
// It does not change the renderer's state: several threads may record with
// one renderer at once, into different command buffers. Its one write is the
// draw's DrawData (model matrices) into a slot of the renderer's per-draw
// ring (RendererCreateInfo::frames_in_flight, max_draws_per_frame), claimed
// with one atomic compare-exchange per draw, so concurrent draws get
// different slots; the slot is bound as set 0's dynamic uniform buffer.
// The host's per-frame fence guards the slots as it guards the patch
// buffer's region: frame f's are rewritten by frame f + frames_in_flight.
[[nodiscard]] GREGFOLD_VULKAN_API Result<DrawStats> record_draw(const Renderer& renderer, VkCommandBuffer cmd, const PatchBuffer& patches,
                              std::uint64_t frame, const DrawSettings& settings);

// The layout every pipeline of the renderer uses: set 0 the library's, sets
// 1.. the host's material_set_layouts, the 128 bytes of push constants
// (gregfold/gpu/layout.h). A host binding its material sets itself binds
// them with this layout. Owned by the renderer.
GREGFOLD_VULKAN_API VkPipelineLayout pipeline_layout(const Renderer& renderer);

// Where capturing draws append their vertices: a storage buffer of a 16-byte
// header (uint count, capacity, two pad words) and then one
// gregfold::gpu::CapturedVertex (gregfold/gpu/layout.h, 48 bytes) per vertex.
// The host zeroes count, sets capacity, and reads it back after the draw.
// Call only while no submitted work uses the renderer.
[[nodiscard]] GREGFOLD_VULKAN_API Status set_capture_buffer(Renderer& renderer, VkBuffer buffer, VkDeviceSize offset, VkDeviceSize size);

// How the renderer splits its draws (RendererCreateInfo::max_vertices_per_draw).
struct SplitRule {
    std::uint32_t max_vertices_per_draw = 0; // kUnsplitDraws: one draw for all patches
    bool automatic = false;                  // chosen from the driver (the create info gave 0)
    VkDriverId driver_id = VkDriverId(0);     // the device's driver (0 where it reports none)
};
[[nodiscard]] GREGFOLD_VULKAN_API SplitRule split_rule(const Renderer& renderer);

// Patches per draw call at tessellation level `level` under the split rule
// (at least 1; kUnsplitDraws when draws are not split).
GREGFOLD_VULKAN_API std::uint32_t patches_per_draw(const Renderer& renderer, float level);

} // namespace gregfold::vulkan
