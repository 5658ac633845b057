#include "gregfold/vulkan/renderer.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "gregfold/gpu/layout.h"

#include "patch_buffer_impl.h"
#include "vk_functions.h"
#include "vk_util.h"

// SPIR-V embedded at build time (engine/vulkan/CMakeLists.txt, glslangValidator --vn).
#include "cage.frag.spv.h"
#include "cage.vert.spv.h"
#include "gregory.frag.spv.h"
#include "gregory.tesc.spv.h"
#include "gregory.tese.spv.h"
#include "gregory_capture.tese.spv.h"
#include "gregory_outline.tese.spv.h"
#include "gregory.vert.spv.h"

namespace gregfold::vulkan {

struct Renderer {
    Context ctx;
    detail::Functions fn; // loaded from ctx at creation
    Features features;
    std::uint32_t max_level = 64;
    SplitRule split; // chosen at creation (RendererCreateInfo::max_vertices_per_draw)
    bool debug_labels = false; // Features::debug_utils: record_draw labels its commands
    VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    // Set 0: binding GF_CAPTURE_BINDING the capture buffer (once
    // set_capture_buffer() wrote it), GF_DRAW_BINDING the per-draw ring.
    VkDescriptorSet capture_set = VK_NULL_HANDLE;
    bool capture_bound = false;
    std::uint32_t color_count = 1; // the pipelines' colour attachments; 0: depth-only
    // The host's material set layouts (sets 1.. of `layout`); not owned.
    std::array<VkDescriptorSetLayout, kMaxMaterialSets> material_sets{};
    std::uint32_t material_set_count = 0;
    // The per-draw ring (RendererCreateInfo::frames_in_flight and
    // max_draws_per_frame): host-visible, coherent, mapped for its lifetime.
    VkBuffer ring = VK_NULL_HANDLE;
    VkDeviceMemory ring_memory = VK_NULL_HANDLE;
    std::byte* ring_mapped = nullptr;
    VkDeviceSize ring_stride = GF_DRAW_SIZE;
    std::uint32_t ring_frames = 2, ring_per_frame = 1024;
    // Per region: the low 32 bits of the frame number it holds (high word)
    // and the draws claimed in it (low word). Mutable and atomic: record_draw
    // takes the renderer const and claims slots lock-free from any thread.
    mutable std::array<std::atomic<std::uint64_t>, kMaxFramesInFlight> ring_claims{};
    // [cull back faces]
    VkPipeline surface[2] = {VK_NULL_HANDLE, VK_NULL_HANDLE};
    VkPipeline wireframe[2] = {VK_NULL_HANDLE, VK_NULL_HANDLE};
    VkPipeline capture = VK_NULL_HANDLE;
    VkPipeline outline = VK_NULL_HANDLE;
    VkPipeline cage = VK_NULL_HANDLE;
    bool reverse_z = false; // near is the larger depth: lines are pulled forward by raising it
};

namespace {

// The public shading modes are the GPU layout's.
static_assert(std::uint32_t(Shading::cel) == gpu::GF_SHADE_CEL && std::uint32_t(Shading::normals) == gpu::GF_SHADE_NORMALS &&
              std::uint32_t(Shading::uv) == gpu::GF_SHADE_UV && std::uint32_t(Shading::patch_id) == gpu::GF_SHADE_PATCH_ID);

constexpr VkShaderStageFlags kPushStages = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT |
                                           VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;

struct Modules {
    const detail::Functions* fn = nullptr;
    VkDevice device = VK_NULL_HANDLE;
    const VkAllocationCallbacks* allocator = nullptr;
    VkShaderModule vert = VK_NULL_HANDLE, tesc = VK_NULL_HANDLE, tese = VK_NULL_HANDLE, tese_capture = VK_NULL_HANDLE,
                   tese_outline = VK_NULL_HANDLE, frag = VK_NULL_HANDLE, cage_vert = VK_NULL_HANDLE,
                   cage_frag = VK_NULL_HANDLE, host_frag = VK_NULL_HANDLE;
    ~Modules() {
        for (VkShaderModule m : {vert, tesc, tese, tese_capture, tese_outline, frag, cage_vert, cage_frag, host_frag}) {
            if (m) fn->vkDestroyShaderModule(device, m, allocator);
        }
    }
};

Status make_module(const Modules& m, const std::uint32_t* code, std::size_t bytes, VkShaderModule& out) {
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    ci.codeSize = bytes;
    ci.pCode = code;
    GF_VK_TRY(m.fn->vkCreateShaderModule(m.device, &ci, m.allocator, &out));
    return {};
}

template <std::size_t N>
Status make_module(const Modules& m, const std::uint32_t (&code)[N], VkShaderModule& out) {
    return make_module(m, code, sizeof(code), out);
}

struct PipelineDesc {
    VkShaderModule vert, tesc, tese, frag; // frag null: depth only
    VkPrimitiveTopology topology;
    VkPolygonMode polygon_mode;
    VkCullModeFlags cull;
    bool blend = false; // alpha blending of attachment 0 (the wireframe fades into the surface below)
};

// The attachments every pipeline is made for: RendererCreateInfo's formats,
// or its `rendering`; and a blend state per colour attachment.
struct Targets {
    std::array<VkFormat, kMaxColorAttachments> color{};
    std::uint32_t color_count = 0;
    VkFormat depth = VK_FORMAT_UNDEFINED, stencil = VK_FORMAT_UNDEFINED;
    std::uint32_t view_mask = 0;
    std::array<VkPipelineColorBlendAttachmentState, kMaxColorAttachments> blend{};
};

constexpr VkColorComponentFlags kRgba =
    VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;

Result<Targets> targets_of(const RendererCreateInfo& info) {
    Targets t;
    if (const VkPipelineRenderingCreateInfo* ri = info.rendering) {
        if (ri->colorAttachmentCount > kMaxColorAttachments) {
            return Error{ErrorCode::invalid_argument, "create_renderer: rendering->colorAttachmentCount " +
                                                          std::to_string(ri->colorAttachmentCount) + " is above 8"};
        }
        if (ri->colorAttachmentCount > 0 && !ri->pColorAttachmentFormats) {
            return Error{ErrorCode::invalid_argument, "create_renderer: rendering->pColorAttachmentFormats is null"};
        }
        t.color_count = ri->colorAttachmentCount;
        for (std::uint32_t i = 0; i < t.color_count; ++i) t.color[i] = ri->pColorAttachmentFormats[i];
        t.depth = ri->depthAttachmentFormat;
        t.stencil = ri->stencilAttachmentFormat;
        t.view_mask = ri->viewMask;
    } else {
        t.color_count = info.color_format != VK_FORMAT_UNDEFINED || info.render_pass != VK_NULL_HANDLE ? 1 : 0;
        t.color[0] = info.color_format;
        t.depth = info.depth_format;
        t.stencil = info.stencil_format;
        t.view_mask = info.view_mask;
    }
    if (info.render_pass == VK_NULL_HANDLE && t.color_count == 0 && t.depth == VK_FORMAT_UNDEFINED) {
        return Error{ErrorCode::invalid_argument, "create_renderer: no colour attachment and no depth format "
                                                  "(color_format, depth_format or rendering): nothing to draw into"};
    }
    for (std::uint32_t i = 0; i < t.color_count; ++i) {
        if (info.color_blend) {
            t.blend[i] = info.color_blend[i];
        } else {
            // One state for all (without the independentBlend feature they
            // must be identical): no blending, every channel written.
            t.blend[i].colorWriteMask = kRgba;
        }
    }
    return t;
}

// Mesa's llvmpipe renders garbage past this many vertices in one draw (renderer.h).
constexpr std::uint32_t kLlvmpipeMaxVerticesPerDraw = 65535;

// RendererCreateInfo::max_vertices_per_draw's rule: an explicit value, or
// from the driver's id (core in Vulkan 1.2; a device below reports none).
SplitRule choose_split(const detail::Functions& fn, VkPhysicalDevice physical_device, std::uint32_t api_version,
                       std::uint32_t requested) {
    SplitRule rule;
    if (api_version >= VK_API_VERSION_1_2) {
        VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
        VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
        props.pNext = &driver;
        fn.vkGetPhysicalDeviceProperties2(physical_device, &props);
        rule.driver_id = driver.driverID;
    }
    rule.automatic = requested == 0;
    if (!rule.automatic) {
        rule.max_vertices_per_draw = std::max<std::uint32_t>(requested, 4); // one level-1 patch
    } else {
        rule.max_vertices_per_draw =
            rule.driver_id == VK_DRIVER_ID_MESA_LLVMPIPE ? kLlvmpipeMaxVerticesPerDraw : kUnsplitDraws;
    }
    return rule;
}

// Debug names of the renderer's objects, for RenderDoc and validation messages.
void name_objects(const Renderer& r) {
    const detail::Functions& fn = r.fn;
    detail::set_object_name(fn, VK_OBJECT_TYPE_DESCRIPTOR_SET_LAYOUT, r.set_layout, "renderer set 0 layout");
    detail::set_object_name(fn, VK_OBJECT_TYPE_PIPELINE_LAYOUT, r.layout, "renderer pipeline layout");
    detail::set_object_name(fn, VK_OBJECT_TYPE_DESCRIPTOR_POOL, r.pool, "renderer set 0 pool");
    detail::set_object_name(fn, VK_OBJECT_TYPE_DESCRIPTOR_SET, r.capture_set, "renderer set 0");
    detail::set_object_name(fn, VK_OBJECT_TYPE_BUFFER, r.ring, "renderer per-draw ring");
    detail::set_object_name(fn, VK_OBJECT_TYPE_DEVICE_MEMORY, r.ring_memory, "renderer per-draw ring memory");
    const struct {
        VkPipeline pipeline;
        const char* name;
    } pipelines[] = {{r.surface[0], "surface pipeline"}, {r.surface[1], "surface pipeline (back faces culled)"},
                     {r.wireframe[0], "wireframe pipeline"}, {r.wireframe[1], "wireframe pipeline (back faces culled)"},
                     {r.capture, "capture pipeline"}, {r.outline, "outline pipeline"}, {r.cage, "cage pipeline"}};
    for (const auto& p : pipelines) detail::set_object_name(fn, VK_OBJECT_TYPE_PIPELINE, p.pipeline, p.name);
}

bool is_reverse_z(VkCompareOp op) { return op == VK_COMPARE_OP_GREATER || op == VK_COMPARE_OP_GREATER_OR_EQUAL; }

// The patch streams (patch_buffer_impl.h): positions, the previous frame's
// positions, UVs; at locations 0, 1, 2.
constexpr VkVertexInputBindingDescription kStreamBindings[kPatchStreamCount] = {
    {kBindingPositions, sizeof(glm::vec3), VK_VERTEX_INPUT_RATE_VERTEX},
    {kBindingPreviousPositions, sizeof(glm::vec3), VK_VERTEX_INPUT_RATE_VERTEX},
    {kBindingUvs, 2 * sizeof(float), VK_VERTEX_INPUT_RATE_VERTEX}};
constexpr VkVertexInputAttributeDescription kStreamAttributes[kPatchStreamCount] = {
    {0, kBindingPositions, VK_FORMAT_R32G32B32_SFLOAT, 0},
    {1, kBindingPreviousPositions, VK_FORMAT_R32G32B32_SFLOAT, 0},
    {2, kBindingUvs, VK_FORMAT_R32G32_SFLOAT, 0}};

// The targets' blend states, or with `alpha` the wireframe's alpha blending
// on every attachment (identical states need no independentBlend feature).
std::array<VkPipelineColorBlendAttachmentState, kMaxColorAttachments> blend_states(const Targets& targets, bool alpha) {
    std::array<VkPipelineColorBlendAttachmentState, kMaxColorAttachments> blend = targets.blend;
    for (std::uint32_t i = 0; alpha && i < targets.color_count; ++i) {
        blend[i].blendEnable = VK_TRUE;
        blend[i].srcColorBlendFactor = VK_BLEND_FACTOR_SRC_ALPHA;
        blend[i].dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
        blend[i].colorBlendOp = VK_BLEND_OP_ADD;
        blend[i].srcAlphaBlendFactor = VK_BLEND_FACTOR_ZERO;
        blend[i].dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
        blend[i].alphaBlendOp = VK_BLEND_OP_ADD;
        blend[i].colorWriteMask = kRgba;
    }
    return blend;
}

Status make_pipeline(const detail::Functions& fn, const RendererCreateInfo& info, const Targets& targets,
                     VkPipelineLayout layout, const PipelineDesc& d, VkPipeline& out) {
    VkPipelineShaderStageCreateInfo stages[4];
    std::uint32_t stage_count = 0;
    auto add = [&](VkShaderStageFlagBits stage, VkShaderModule m) {
        if (!m) return;
        stages[stage_count] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
        stages[stage_count].stage = stage;
        stages[stage_count].module = m;
        stages[stage_count].pName = "main";
        ++stage_count;
    };
    add(VK_SHADER_STAGE_VERTEX_BIT, d.vert);
    add(VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT, d.tesc);
    add(VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT, d.tese);
    add(VK_SHADER_STAGE_FRAGMENT_BIT, d.frag);

    // The cage reads positions only.
    const std::uint32_t streams = d.tesc ? kPatchStreamCount : 1;
    VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    vi.vertexBindingDescriptionCount = streams;
    vi.pVertexBindingDescriptions = kStreamBindings;
    vi.vertexAttributeDescriptionCount = streams;
    vi.pVertexAttributeDescriptions = kStreamAttributes;

    VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    ia.topology = d.topology;

    // Lower-left origin: (u, v) = gl_TessCoord.xy winds as in the TES's ccw.
    VkPipelineTessellationDomainOriginStateCreateInfo origin{
        VK_STRUCTURE_TYPE_PIPELINE_TESSELLATION_DOMAIN_ORIGIN_STATE_CREATE_INFO};
    origin.domainOrigin = VK_TESSELLATION_DOMAIN_ORIGIN_LOWER_LEFT;
    VkPipelineTessellationStateCreateInfo ts{VK_STRUCTURE_TYPE_PIPELINE_TESSELLATION_STATE_CREATE_INFO};
    ts.pNext = &origin;
    ts.patchControlPoints = kPatchPoints;

    VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    vp.viewportCount = 1;
    vp.scissorCount = 1;

    VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    rs.polygonMode = d.polygon_mode;
    rs.cullMode = d.cull;
    rs.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
    rs.lineWidth = 1.0f;
    // Dynamic state (depth bias enable is core in Vulkan 1.3): the host's
    // factors for the surface (shadow maps), towards the viewer for lines
    // drawn over their own surface, and off where there is no bias, so an
    // unbiased draw rasterises exactly as without one.
    rs.depthBiasEnable = VK_FALSE;

    VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    ms.rasterizationSamples = info.samples;

    const bool depth = targets.depth != VK_FORMAT_UNDEFINED || info.render_pass != VK_NULL_HANDLE;
    VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    ds.depthTestEnable = depth ? VK_TRUE : VK_FALSE;
    ds.depthWriteEnable = depth && info.depth_write ? VK_TRUE : VK_FALSE;
    ds.depthCompareOp = info.depth_compare_op;

    const std::array<VkPipelineColorBlendAttachmentState, kMaxColorAttachments> blend = blend_states(targets, d.blend);
    VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    cb.attachmentCount = targets.color_count;
    cb.pAttachments = blend.data();

    const VkDynamicState dynamic[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR, VK_DYNAMIC_STATE_DEPTH_BIAS,
                                      VK_DYNAMIC_STATE_DEPTH_BIAS_ENABLE};
    VkPipelineDynamicStateCreateInfo dyn{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
    dyn.dynamicStateCount = 4;
    dyn.pDynamicStates = dynamic;

    VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    rendering.viewMask = targets.view_mask;
    rendering.colorAttachmentCount = targets.color_count;
    rendering.pColorAttachmentFormats = targets.color.data();
    rendering.depthAttachmentFormat = targets.depth;
    rendering.stencilAttachmentFormat = targets.stencil;

    VkGraphicsPipelineCreateInfo pi{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
    pi.pNext = info.render_pass == VK_NULL_HANDLE ? &rendering : nullptr;
    pi.stageCount = stage_count;
    pi.pStages = stages;
    pi.pVertexInputState = &vi;
    pi.pInputAssemblyState = &ia;
    pi.pTessellationState = d.tesc ? &ts : nullptr;
    pi.pViewportState = &vp;
    pi.pRasterizationState = &rs;
    pi.pMultisampleState = &ms;
    pi.pDepthStencilState = &ds;
    pi.pColorBlendState = &cb;
    pi.pDynamicState = &dyn;
    pi.layout = layout;
    pi.renderPass = info.render_pass;
    pi.subpass = info.subpass;
    GF_VK_TRY(fn.vkCreateGraphicsPipelines(info.context.device, info.pipeline_cache, 1, &pi, info.context.allocator, &out));
    return {};
}

// The per-draw ring: frames_in_flight regions of max_draws_per_frame slots,
// each slot a gpu::DrawData at a multiple of the device's uniform offset
// alignment (dynamic offsets must be).
Status create_ring(Renderer& r, const RendererCreateInfo& info, const VkPhysicalDeviceProperties& props) {
    if (info.frames_in_flight < 1 || info.frames_in_flight > kMaxFramesInFlight) {
        return Error{ErrorCode::invalid_argument, "create_renderer: frames_in_flight " +
                                                      std::to_string(info.frames_in_flight) + " outside 1..8"};
    }
    if (info.max_draws_per_frame == 0) {
        return Error{ErrorCode::invalid_argument, "create_renderer: max_draws_per_frame must be at least 1"};
    }
    const Context& ctx = r.ctx;
    const detail::Functions& fn = r.fn;
    const VkDeviceSize align = std::max<VkDeviceSize>(props.limits.minUniformBufferOffsetAlignment, 1);
    r.ring_stride = (VkDeviceSize(GF_DRAW_SIZE) + align - 1) / align * align;
    r.ring_frames = info.frames_in_flight;
    r.ring_per_frame = info.max_draws_per_frame;
    VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    bi.size = r.ring_stride * r.ring_frames * r.ring_per_frame;
    bi.usage = VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT;
    bi.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    GF_VK_TRY(fn.vkCreateBuffer(ctx.device, &bi, ctx.allocator, &r.ring));
    VkMemoryRequirements req;
    fn.vkGetBufferMemoryRequirements(ctx.device, r.ring, &req);
    const int type = detail::find_memory_type(fn, ctx.physical_device, req.memoryTypeBits,
                                              VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
    if (type < 0) return Error{ErrorCode::unsupported, "create_renderer: no host-visible coherent memory for the per-draw data"};
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    ai.allocationSize = req.size;
    ai.memoryTypeIndex = std::uint32_t(type);
    GF_VK_TRY(fn.vkAllocateMemory(ctx.device, &ai, ctx.allocator, &r.ring_memory));
    GF_VK_TRY(fn.vkBindBufferMemory(ctx.device, r.ring, r.ring_memory, 0));
    void* mapped = nullptr;
    GF_VK_TRY(fn.vkMapMemory(ctx.device, r.ring_memory, 0, VK_WHOLE_SIZE, 0, &mapped));
    r.ring_mapped = static_cast<std::byte*>(mapped);
    return {};
}

// Set 0's layout, the pipeline layout and the one set 0 (binding 0 the
// capture buffer, written later; binding 1 the ring, written here).
Status make_set0(Renderer& r, const VkPhysicalDeviceProperties&) {
    const Context& ctx = r.ctx;
    const detail::Functions& fn = r.fn;
    VkDescriptorSetLayoutBinding bindings[2] = {};
    bindings[0].binding = GF_CAPTURE_BINDING;
    bindings[0].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    bindings[0].descriptorCount = 1;
    bindings[0].stageFlags = VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT;
    bindings[1].binding = GF_DRAW_BINDING;
    bindings[1].descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC;
    bindings[1].descriptorCount = 1;
    bindings[1].stageFlags = kPushStages;
    VkDescriptorSetLayoutCreateInfo sl{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    sl.bindingCount = 2;
    sl.pBindings = bindings;
    GF_VK_TRY(fn.vkCreateDescriptorSetLayout(ctx.device, &sl, ctx.allocator, &r.set_layout));

    std::array<VkDescriptorSetLayout, 1 + kMaxMaterialSets> sets{r.set_layout};
    for (std::uint32_t i = 0; i < r.material_set_count; ++i) sets[1 + i] = r.material_sets[i];
    const VkPushConstantRange range{kPushStages, 0, sizeof(gpu::PushConstants)};
    VkPipelineLayoutCreateInfo pl{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    pl.setLayoutCount = 1 + r.material_set_count;
    pl.pSetLayouts = sets.data();
    pl.pushConstantRangeCount = 1;
    pl.pPushConstantRanges = &range;
    GF_VK_TRY(fn.vkCreatePipelineLayout(ctx.device, &pl, ctx.allocator, &r.layout));

    const VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1}, {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC, 1}};
    VkDescriptorPoolCreateInfo dp{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    dp.maxSets = 1;
    dp.poolSizeCount = 2;
    dp.pPoolSizes = sizes;
    GF_VK_TRY(fn.vkCreateDescriptorPool(ctx.device, &dp, ctx.allocator, &r.pool));
    VkDescriptorSetAllocateInfo da{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    da.descriptorPool = r.pool;
    da.descriptorSetCount = 1;
    da.pSetLayouts = &r.set_layout;
    GF_VK_TRY(fn.vkAllocateDescriptorSets(ctx.device, &da, &r.capture_set));
    const VkDescriptorBufferInfo ring{r.ring, 0, GF_DRAW_SIZE};
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.dstSet = r.capture_set;
    w.dstBinding = GF_DRAW_BINDING;
    w.descriptorCount = 1;
    w.descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC;
    w.pBufferInfo = &ring;
    fn.vkUpdateDescriptorSets(ctx.device, 1, &w, 0, nullptr);
    return {};
}

// Every pipeline the targets allow: a depth-only renderer (no colour
// attachment) has surface and capture pipelines without a fragment shader,
// and no ink lines, wireframe or cage.
Status make_pipelines(Renderer& r, const RendererCreateInfo& info) {
    Result<Targets> targets_result = targets_of(info);
    if (!targets_result) return targets_result.error();
    const Targets& t = targets_result.value();
    r.color_count = t.color_count;
    const detail::Functions& fn = r.fn;
    Modules m;
    m.fn = &fn;
    m.device = r.ctx.device;
    m.allocator = r.ctx.allocator;
    GF_TRY(make_module(m, gf_spv_gregory_vert, m.vert));
    GF_TRY(make_module(m, gf_spv_gregory_tesc, m.tesc));
    GF_TRY(make_module(m, gf_spv_gregory_tese, m.tese));
    GF_TRY(make_module(m, gf_spv_gregory_frag, m.frag));
    GF_TRY(make_module(m, gf_spv_gregory_outline_tese, m.tese_outline));
    GF_TRY(make_module(m, gf_spv_cage_vert, m.cage_vert));
    GF_TRY(make_module(m, gf_spv_cage_frag, m.cage_frag));
    const bool shaded = t.color_count > 0;
    if (info.fragment_spirv) GF_TRY(make_module(m, info.fragment_spirv, info.fragment_spirv_bytes, m.host_frag));
    // The host's material when it gave one; else cel shading, or none for depth only.
    const VkShaderModule surface_frag = m.host_frag ? m.host_frag : shaded ? m.frag : VK_NULL_HANDLE;

    const VkPrimitiveTopology patches = VK_PRIMITIVE_TOPOLOGY_PATCH_LIST;
    for (int cull = 0; cull < 2; ++cull) {
        const VkCullModeFlags mode = cull ? VK_CULL_MODE_BACK_BIT : VK_CULL_MODE_NONE;
        GF_TRY(make_pipeline(fn, info, t, r.layout, {m.vert, m.tesc, m.tese, surface_frag, patches, VK_POLYGON_MODE_FILL, mode},
                             r.surface[cull]));
        if (shaded && info.features.fill_mode_non_solid) {
            GF_TRY(make_pipeline(fn, info, t, r.layout,
                                 {m.vert, m.tesc, m.tese, m.frag, patches, VK_POLYGON_MODE_LINE, mode, true}, r.wireframe[cull]));
        }
    }
    if (info.features.vertex_pipeline_stores_and_atomics) {
        GF_TRY(make_module(m, gf_spv_gregory_capture_tese, m.tese_capture));
        GF_TRY(make_pipeline(fn, info, t, r.layout,
                             {m.vert, m.tesc, m.tese_capture, surface_frag, patches, VK_POLYGON_MODE_FILL, VK_CULL_MODE_NONE},
                             r.capture));
    }
    if (!shaded) return {};
    GF_TRY(make_pipeline(fn, info, t, r.layout,
                         {m.vert, m.tesc, m.tese_outline, m.frag, patches, VK_POLYGON_MODE_FILL, VK_CULL_MODE_NONE}, r.outline));
    GF_TRY(make_pipeline(fn, info, t, r.layout,
                         {m.cage_vert, VK_NULL_HANDLE, VK_NULL_HANDLE, m.cage_frag, VK_PRIMITIVE_TOPOLOGY_LINE_LIST,
                          VK_POLYGON_MODE_FILL, VK_CULL_MODE_NONE},
                         r.cage));
    return {};
}

Status init(Renderer& r, const RendererCreateInfo& info) {
    const Context& ctx = info.context;
    const detail::Functions& fn = r.fn;
    VkPhysicalDeviceProperties props;
    fn.vkGetPhysicalDeviceProperties(ctx.physical_device, &props);
    VkPhysicalDeviceFeatures supported;
    fn.vkGetPhysicalDeviceFeatures(ctx.physical_device, &supported);
    if (!supported.tessellationShader) {
        return Error{ErrorCode::unsupported, std::string("create_renderer: ") + props.deviceName +
                                                 " has no tessellation shaders"};
    }
    if (props.limits.maxTessellationPatchSize < kPatchPoints) {
        return Error{ErrorCode::unsupported, "create_renderer: the device's maxTessellationPatchSize is below 20"};
    }
    if (props.limits.maxPushConstantsSize < sizeof(gpu::PushConstants)) {
        return Error{ErrorCode::unsupported, "create_renderer: maxPushConstantsSize below 128"};
    }
    r.max_level = std::clamp<std::uint32_t>(info.max_tess_level, 1, props.limits.maxTessellationGenerationLevel);
    r.split = choose_split(fn, ctx.physical_device, props.apiVersion, info.max_vertices_per_draw);
    r.reverse_z = is_reverse_z(info.depth_compare_op);
    GF_TRY(create_ring(r, info, props));

    GF_TRY(make_set0(r, props));
    GF_TRY(make_pipelines(r, info));
    return {};
}

} // namespace

Result<Renderer*> create_renderer(const RendererCreateInfo& info) {
    const Context& ctx = info.context;
    if (info.material_set_layout_count > kMaxMaterialSets ||
        (info.material_set_layout_count > 0 && !info.material_set_layouts)) {
        return Error{ErrorCode::invalid_argument, "create_renderer: material_set_layout_count " +
                                                      std::to_string(info.material_set_layout_count) +
                                                      " needs as many material_set_layouts, at most 3"};
    }
    if ((info.fragment_spirv == nullptr) != (info.fragment_spirv_bytes == 0) || info.fragment_spirv_bytes % 4 != 0) {
        return Error{ErrorCode::invalid_argument, "create_renderer: fragment_spirv needs fragment_spirv_bytes, "
                                                  "a non-zero multiple of 4"};
    }
    detail::Functions fn;
    GF_TRY(detail::load_functions(ctx, "create_renderer", fn));
    auto* r = new Renderer;
    r->ctx = ctx;
    r->fn = fn;
    r->features = info.features;
    r->material_set_count = info.material_set_layout_count;
    for (std::uint32_t i = 0; i < r->material_set_count; ++i) r->material_sets[i] = info.material_set_layouts[i];
    if (info.features.debug_utils && !detail::has_debug_utils(fn)) {
        delete r;
        return Error{ErrorCode::unsupported, "create_renderer: features.debug_utils is set but get_instance_proc_addr "
                                             "gave no VK_EXT_debug_utils entry points (enable the extension on the instance)"};
    }
    r->debug_labels = info.features.debug_utils;
    if (Status s = init(*r, info); !s) {
        destroy_renderer(r);
        return s.error();
    }
    name_objects(*r);
    return r;
}

void destroy_renderer(Renderer* r) {
    if (!r) return;
    const VkDevice d = r->ctx.device;
    const VkAllocationCallbacks* a = r->ctx.allocator;
    const detail::Functions& fn = r->fn;
    for (VkPipeline p : {r->surface[0], r->surface[1], r->wireframe[0], r->wireframe[1], r->capture, r->outline, r->cage}) {
        if (p) fn.vkDestroyPipeline(d, p, a);
    }
    if (r->pool) fn.vkDestroyDescriptorPool(d, r->pool, a);
    if (r->layout) fn.vkDestroyPipelineLayout(d, r->layout, a);
    if (r->set_layout) fn.vkDestroyDescriptorSetLayout(d, r->set_layout, a);
    if (r->ring) fn.vkDestroyBuffer(d, r->ring, a);
    if (r->ring_memory) fn.vkFreeMemory(d, r->ring_memory, a); // unmaps it
    delete r;
}

SplitRule split_rule(const Renderer& r) { return r.split; }

VkPipelineLayout pipeline_layout(const Renderer& r) { return r.layout; }

std::uint32_t patches_per_draw(const Renderer& r, float level) {
    if (r.split.max_vertices_per_draw == kUnsplitDraws) return kUnsplitDraws;
    const double l = std::clamp(double(std::ceil(level)), 1.0, double(r.max_level));
    return std::max<std::uint32_t>(1, std::uint32_t(double(r.split.max_vertices_per_draw) / ((l + 1.0) * (l + 1.0))));
}

Status set_capture_buffer(Renderer& r, VkBuffer buffer, VkDeviceSize offset, VkDeviceSize size) {
    if (!r.capture) {
        return Error{ErrorCode::unsupported, "set_capture_buffer: the renderer was created without "
                                             "vertex_pipeline_stores_and_atomics"};
    }
    if (size < GF_CAPTURE_HEADER_BYTES) {
        return Error{ErrorCode::invalid_argument, "set_capture_buffer: the buffer needs at least its 16-byte header"};
    }
    VkDescriptorBufferInfo bi{buffer, offset, size};
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.dstSet = r.capture_set;
    w.dstBinding = GF_CAPTURE_BINDING;
    w.descriptorCount = 1;
    w.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    w.pBufferInfo = &bi;
    r.fn.vkUpdateDescriptorSets(r.ctx.device, 1, &w, 0, nullptr);
    r.capture_bound = true;
    return {};
}

namespace {

// The settings' errors (record_draw's contract), before anything is recorded.
Status check_settings(const Renderer& r, const DrawSettings& s) {
    if (s.width == 0 || s.height == 0) return Error{ErrorCode::invalid_argument, "record_draw: width and height must be set"};
    if (!(s.tess_level == 0.0f || (s.tess_level >= 1.0f && s.tess_level <= float(r.max_level)))) {
        return Error{ErrorCode::invalid_argument, "record_draw: tess_level " + std::to_string(s.tess_level) +
                                                      " outside [1, " + std::to_string(r.max_level) + "] (0: adaptive)"};
    }
    if (s.tess_level == 0.0f && !(s.pixels_per_segment > 0.0f)) {
        return Error{ErrorCode::invalid_argument, "record_draw: pixels_per_segment must be positive"};
    }
    if (s.outline && !(s.outline_pixels >= 0.0f && s.outline_pixels <= 15.0f)) {
        return Error{ErrorCode::invalid_argument, "record_draw: outline_pixels must be in [0, 15]"};
    }
    if (s.wireframe && !r.wireframe[0]) {
        return Error{ErrorCode::unsupported, "record_draw: wireframe needs fill_mode_non_solid"};
    }
    if (s.capture && (!r.capture || !r.capture_bound)) {
        return Error{ErrorCode::unsupported, "record_draw: capture needs vertex_pipeline_stores_and_atomics and a "
                                             "set_capture_buffer() call"};
    }
    if (r.color_count == 0 && (s.outline || s.wireframe || s.cage)) {
        return Error{ErrorCode::invalid_argument, "record_draw: a depth-only renderer draws the surface only "
                                                  "(no outline, wireframe or cage)"};
    }
    const float det = glm::determinant(glm::mat3(s.model));
    if (!(std::abs(det) > 0.0f) || !std::isfinite(det)) {
        return Error{ErrorCode::invalid_argument, "record_draw: the model matrix is not invertible (determinant " +
                                                      std::to_string(det) + ")"};
    }
    if (s.material_set_count > r.material_set_count || (s.material_set_count > 0 && !s.material_sets)) {
        return Error{ErrorCode::invalid_argument, "record_draw: material_set_count " + std::to_string(s.material_set_count) +
                                                      " needs as many material_sets, at most the renderer's " +
                                                      std::to_string(r.material_set_count) + " layouts"};
    }
    return {};
}

// Claims this draw's slot in the region of `frame` (lock-free: one atomic
// word per region holds the frame it serves and the draws claimed so far;
// a new frame number starts the count over) and writes its DrawData there.
// Returns the slot's dynamic offset, or an error past max_draws_per_frame
// (a slot reused in one frame would overwrite data a recorded draw still reads).
Result<std::uint32_t> write_draw_data(const Renderer& r, std::uint64_t frame, const DrawSettings& s) {
    const std::uint32_t region = std::uint32_t(frame % r.ring_frames);
    std::atomic<std::uint64_t>& claims = r.ring_claims[region];
    const std::uint64_t tag = (frame & 0xFFFFFFFFull) << 32;
    std::uint64_t seen = claims.load(std::memory_order_relaxed), next = 0;
    do {
        next = (seen & ~0xFFFFFFFFull) == tag ? tag | ((seen + 1) & 0xFFFFFFFFull) : tag | 1u;
    } while (!claims.compare_exchange_weak(seen, next, std::memory_order_relaxed));
    const std::uint32_t claimed = std::uint32_t(next & 0xFFFFFFFFull); // this draw's number in the frame, from 1
    if (claimed > r.ring_per_frame) {
        return Error{ErrorCode::invalid_argument, "record_draw: more than max_draws_per_frame (" +
                                                      std::to_string(r.ring_per_frame) + ") draws recorded for frame " +
                                                      std::to_string(frame) + "; raise it in RendererCreateInfo"};
    }
    const std::uint32_t draw = claimed - 1u;
    const VkDeviceSize offset = (VkDeviceSize(region) * r.ring_per_frame + draw) * r.ring_stride;

    gpu::DrawData d;
    d.model = s.model;
    d.normal_matrix = glm::mat4(glm::transpose(glm::inverse(glm::mat3(s.model))));
    d.previous_model = s.has_previous ? s.previous_model : s.model;
    d.previous_view_proj = s.has_previous ? s.previous_view_proj : s.view_proj;
    std::memcpy(r.ring_mapped + offset, &d, sizeof d);
    return std::uint32_t(offset);
}

} // namespace

Result<DrawStats> record_draw(const Renderer& r, VkCommandBuffer cmd, const PatchBuffer& pb, std::uint64_t frame,
                              const DrawSettings& s) {
    const detail::Functions& fn = r.fn;
    // Which patches, of which region: uploaded for this frame (patch_buffer.h).
    const Result<PatchRange> range = resolve_draw_range(pb, frame, s.patches, "record_draw");
    if (!range) return range.error();
    GF_TRY(check_settings(r, s));
    DrawStats stats;
    const std::uint32_t count = range.value().count;
    stats.patches = count;
    if (count == 0) return stats;
    // Claimed before any command is recorded, so an error leaves the command buffer as it was.
    const Result<std::uint32_t> draw_offset = write_draw_data(r, frame, s);
    if (!draw_offset) return draw_offset.error();

    if (r.debug_labels) {
        // One label around all of this draw's commands, for RenderDoc and the like.
        VkDebugUtilsLabelEXT label{VK_STRUCTURE_TYPE_DEBUG_UTILS_LABEL_EXT};
        label.pLabelName = "gregfold";
        fn.vkCmdBeginDebugUtilsLabelEXT(cmd, &label);
    }
    if (s.set_viewport) {
        const bool whole = s.viewport.width == 0.0f || s.viewport.height == 0.0f;
        const VkViewport viewport = whole ? VkViewport{0.0f, 0.0f, float(s.width), float(s.height), 0.0f, 1.0f} : s.viewport;
        const VkRect2D scissor{{std::max(0, std::int32_t(viewport.x)), std::max(0, std::int32_t(viewport.y))},
                               {std::uint32_t(viewport.width), std::uint32_t(viewport.height)}};
        fn.vkCmdSetViewport(cmd, 0, 1, &viewport);
        fn.vkCmdSetScissor(cmd, 0, 1, &scissor);
    }
    // Positions, previous positions and UVs, each from the range's first
    // patch: vertex and cage index numbers in the draws count from it.
    const PatchStreams streams = patch_streams(pb, frame, range.value());
    fn.vkCmdBindVertexBuffers(cmd, 0, kPatchStreamCount, streams.buffers.data(), streams.offsets.data());

    gpu::PushConstants pc{};
    pc.view_proj = s.view_proj;
    pc.camera = glm::vec4(s.camera_position, s.tess_level);
    pc.base_color = glm::vec4(s.base_color, s.pixels_per_segment);
    const float light_len = glm::length(s.light_direction);
    pc.light = glm::vec4(light_len > 0.0f ? s.light_direction / light_len : glm::vec3(0, 1, 0), float(r.max_level));
    const bool inked = s.outline && s.shading == Shading::cel;
    pc.misc = glm::uvec4(s.width, s.height, std::uint32_t(s.shading) | (inked ? gpu::GF_SHADE_INKED : 0u), 0u);

    const std::uint32_t per_draw = patches_per_draw(r, s.tess_level == 0.0f ? float(r.max_level) : s.tess_level);
    auto draw_patches = [&](VkPipeline pipeline) {
        fn.vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
        fn.vkCmdPushConstants(cmd, r.layout, kPushStages, 0, sizeof(pc), &pc);
        for (std::uint32_t first = 0, n = 0; first < count; first += n) {
            n = std::min(per_draw, count - first); // per_draw may be kUnsplitDraws: no first + per_draw
            // gl_PrimitiveID restarts at each draw: pass the first patch's id.
            fn.vkCmdPushConstants(cmd, r.layout, kPushStages, gpu::GF_PUSH_PATCH_BASE, sizeof(std::uint32_t), &first);
            fn.vkCmdDraw(cmd, n * kPatchPoints, 1, first * kPatchPoints, 0);
            ++stats.draw_calls;
        }
    };
    const int cull = s.cull_back_faces ? 1 : 0;
    fn.vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, r.layout, GF_DRAW_SET, 1, &r.capture_set, 1,
                               &draw_offset.value());
    if (s.material_set_count > 0) {
        fn.vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, r.layout, 1, s.material_set_count, s.material_sets, 0,
                                   nullptr);
    }
    // Lines drawn over their own surface are pulled towards the viewer.
    const float towards_viewer = r.reverse_z ? 1.0f : -1.0f;
    auto set_depth_bias = [&](float constant, float clamp, float slope) {
        const bool on = constant != 0.0f || slope != 0.0f;
        fn.vkCmdSetDepthBiasEnable(cmd, on ? VK_TRUE : VK_FALSE);
        fn.vkCmdSetDepthBias(cmd, constant, clamp, slope);
    };
    if (s.surface || s.capture) {
        set_depth_bias(s.depth_bias_constant, s.depth_bias_clamp, s.depth_bias_slope);
        draw_patches(s.capture ? r.capture : r.surface[cull]);
    }
    if (s.outline) set_depth_bias(0.0f, 0.0f, 0.0f);
    if (s.outline) {
        pc.base_color = glm::vec4(s.outline_color, s.pixels_per_segment);
        pc.misc.z = gpu::gf_pack_shading(gpu::GF_SHADE_FLAT, std::uint32_t(std::lround(s.outline_pixels * 16.0f))) |
                    (r.reverse_z ? gpu::GF_SHADE_REVERSE_Z : 0u);
        draw_patches(r.outline);
    }
    if (s.wireframe) {
        pc.base_color = glm::vec4(s.wire_color, s.pixels_per_segment);
        pc.misc.z = gpu::GF_SHADE_WIRE;
        set_depth_bias(towards_viewer, 0.0f, towards_viewer);
        draw_patches(r.wireframe[cull]);
    }
    if (s.cage) {
        pc.base_color = glm::vec4(s.cage_color, 0.0f);
        pc.misc.z = gpu::GF_SHADE_FLAT;
        set_depth_bias(towards_viewer, 0.0f, towards_viewer);
        fn.vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, r.cage);
        fn.vkCmdPushConstants(cmd, r.layout, kPushStages, 0, sizeof(pc), &pc);
        fn.vkCmdBindIndexBuffer(cmd, pb.draw.buffer, cage_index_offset(pb), VK_INDEX_TYPE_UINT32);
        fn.vkCmdDrawIndexed(cmd, count * kCageIndicesPerPatch, 1, 0, 0, 0);
        ++stats.draw_calls;
    }
    if (r.debug_labels) fn.vkCmdEndDebugUtilsLabelEXT(cmd);
    return stats;
}

} // namespace gregfold::vulkan
