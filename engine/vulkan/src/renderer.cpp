#include "gregfold/vulkan/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include <glm/geometric.hpp>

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
    std::uint32_t max_vertices_per_draw = 65535;
    VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    VkDescriptorSet capture_set = VK_NULL_HANDLE;
    bool capture_bound = false;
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
                   cage_frag = VK_NULL_HANDLE;
    ~Modules() {
        for (VkShaderModule m : {vert, tesc, tese, tese_capture, tese_outline, frag, cage_vert, cage_frag}) {
            if (m) fn->vkDestroyShaderModule(device, m, allocator);
        }
    }
};

template <std::size_t N>
Status make_module(const Modules& m, const std::uint32_t (&code)[N], VkShaderModule& out) {
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    ci.codeSize = sizeof(code);
    ci.pCode = code;
    GF_VK_TRY(m.fn->vkCreateShaderModule(m.device, &ci, m.allocator, &out));
    return {};
}

struct PipelineDesc {
    VkShaderModule vert, tesc, tese, frag;
    VkPrimitiveTopology topology;
    VkPolygonMode polygon_mode;
    VkCullModeFlags cull;
    bool pull_forward; // depth bias towards the viewer (lines drawn over their own surface)
    bool blend = false; // alpha blending (the wireframe fades into the surface below)
};

bool is_reverse_z(VkCompareOp op) { return op == VK_COMPARE_OP_GREATER || op == VK_COMPARE_OP_GREATER_OR_EQUAL; }

Status make_pipeline(const detail::Functions& fn, const RendererCreateInfo& info, VkPipelineLayout layout,
                     const PipelineDesc& d, VkPipeline& out) {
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

    const VkVertexInputBindingDescription binding{0, sizeof(glm::vec3), VK_VERTEX_INPUT_RATE_VERTEX};
    const VkVertexInputAttributeDescription attribute{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0};
    VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    vi.vertexBindingDescriptionCount = 1;
    vi.pVertexBindingDescriptions = &binding;
    vi.vertexAttributeDescriptionCount = 1;
    vi.pVertexAttributeDescriptions = &attribute;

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
    rs.depthBiasEnable = d.pull_forward ? VK_TRUE : VK_FALSE;
    const float towards_viewer = is_reverse_z(info.depth_compare_op) ? 1.0f : -1.0f;
    rs.depthBiasConstantFactor = towards_viewer;
    rs.depthBiasSlopeFactor = towards_viewer;

    VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    ms.rasterizationSamples = info.samples;

    const bool depth = info.depth_format != VK_FORMAT_UNDEFINED || info.render_pass != VK_NULL_HANDLE;
    VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    ds.depthTestEnable = depth ? VK_TRUE : VK_FALSE;
    ds.depthWriteEnable = depth && info.depth_write ? VK_TRUE : VK_FALSE;
    ds.depthCompareOp = info.depth_compare_op;

    VkPipelineColorBlendAttachmentState blend{};
    blend.blendEnable = d.blend ? VK_TRUE : VK_FALSE;
    blend.srcColorBlendFactor = VK_BLEND_FACTOR_SRC_ALPHA;
    blend.dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
    blend.colorBlendOp = VK_BLEND_OP_ADD;
    blend.srcAlphaBlendFactor = VK_BLEND_FACTOR_ZERO;
    blend.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
    blend.alphaBlendOp = VK_BLEND_OP_ADD;
    blend.colorWriteMask =
        VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
    VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    cb.attachmentCount = 1;
    cb.pAttachments = &blend;

    const VkDynamicState dynamic[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
    VkPipelineDynamicStateCreateInfo dyn{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
    dyn.dynamicStateCount = 2;
    dyn.pDynamicStates = dynamic;

    VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    rendering.colorAttachmentCount = 1;
    rendering.pColorAttachmentFormats = &info.color_format;
    rendering.depthAttachmentFormat = info.depth_format;
    rendering.stencilAttachmentFormat = info.stencil_format;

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
    r.max_vertices_per_draw = std::max<std::uint32_t>(info.max_vertices_per_draw, 4);
    r.reverse_z = is_reverse_z(info.depth_compare_op);

    VkDescriptorSetLayoutBinding binding{};
    binding.binding = GF_CAPTURE_BINDING;
    binding.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    binding.descriptorCount = 1;
    binding.stageFlags = VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT;
    VkDescriptorSetLayoutCreateInfo sl{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    sl.bindingCount = 1;
    sl.pBindings = &binding;
    GF_VK_TRY(fn.vkCreateDescriptorSetLayout(ctx.device, &sl, ctx.allocator, &r.set_layout));

    const VkPushConstantRange range{kPushStages, 0, sizeof(gpu::PushConstants)};
    VkPipelineLayoutCreateInfo pl{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    pl.setLayoutCount = 1;
    pl.pSetLayouts = &r.set_layout;
    pl.pushConstantRangeCount = 1;
    pl.pPushConstantRanges = &range;
    GF_VK_TRY(fn.vkCreatePipelineLayout(ctx.device, &pl, ctx.allocator, &r.layout));

    Modules m;
    m.fn = &fn;
    m.device = ctx.device;
    m.allocator = ctx.allocator;
    GF_TRY(make_module(m, gf_spv_gregory_vert, m.vert));
    GF_TRY(make_module(m, gf_spv_gregory_tesc, m.tesc));
    GF_TRY(make_module(m, gf_spv_gregory_tese, m.tese));
    GF_TRY(make_module(m, gf_spv_gregory_frag, m.frag));
    GF_TRY(make_module(m, gf_spv_gregory_outline_tese, m.tese_outline));
    GF_TRY(make_module(m, gf_spv_cage_vert, m.cage_vert));
    GF_TRY(make_module(m, gf_spv_cage_frag, m.cage_frag));

    const VkPrimitiveTopology patches = VK_PRIMITIVE_TOPOLOGY_PATCH_LIST;
    for (int cull = 0; cull < 2; ++cull) {
        const VkCullModeFlags mode = cull ? VK_CULL_MODE_BACK_BIT : VK_CULL_MODE_NONE;
        GF_TRY(make_pipeline(fn, info, r.layout, {m.vert, m.tesc, m.tese, m.frag, patches, VK_POLYGON_MODE_FILL, mode, false},
                             r.surface[cull]));
        if (info.features.fill_mode_non_solid) {
            GF_TRY(make_pipeline(fn, info, r.layout, {m.vert, m.tesc, m.tese, m.frag, patches, VK_POLYGON_MODE_LINE, mode, true, true},
                                 r.wireframe[cull]));
        }
    }
    GF_TRY(make_pipeline(fn, info, r.layout,
                         {m.vert, m.tesc, m.tese_outline, m.frag, patches, VK_POLYGON_MODE_FILL, VK_CULL_MODE_NONE, false},
                         r.outline));
    if (info.features.vertex_pipeline_stores_and_atomics) {
        GF_TRY(make_module(m, gf_spv_gregory_capture_tese, m.tese_capture));
        GF_TRY(make_pipeline(fn, info, r.layout,
                             {m.vert, m.tesc, m.tese_capture, m.frag, patches, VK_POLYGON_MODE_FILL, VK_CULL_MODE_NONE, false},
                             r.capture));
        VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1};
        VkDescriptorPoolCreateInfo dp{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
        dp.maxSets = 1;
        dp.poolSizeCount = 1;
        dp.pPoolSizes = &size;
        GF_VK_TRY(fn.vkCreateDescriptorPool(ctx.device, &dp, ctx.allocator, &r.pool));
        VkDescriptorSetAllocateInfo da{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
        da.descriptorPool = r.pool;
        da.descriptorSetCount = 1;
        da.pSetLayouts = &r.set_layout;
        GF_VK_TRY(fn.vkAllocateDescriptorSets(ctx.device, &da, &r.capture_set));
    }
    GF_TRY(make_pipeline(fn, info, r.layout,
                         {m.cage_vert, VK_NULL_HANDLE, VK_NULL_HANDLE, m.cage_frag, VK_PRIMITIVE_TOPOLOGY_LINE_LIST,
                          VK_POLYGON_MODE_FILL, VK_CULL_MODE_NONE, true},
                         r.cage));
    return {};
}

} // namespace

Result<Renderer*> create_renderer(const RendererCreateInfo& info) {
    const Context& ctx = info.context;
    if (info.render_pass == VK_NULL_HANDLE && info.color_format == VK_FORMAT_UNDEFINED) {
        return Error{ErrorCode::invalid_argument, "create_renderer: color_format is required with dynamic rendering"};
    }
    detail::Functions fn;
    GF_TRY(detail::load_functions(ctx, "create_renderer", fn));
    auto* r = new Renderer;
    r->ctx = ctx;
    r->fn = fn;
    r->features = info.features;
    if (Status s = init(*r, info); !s) {
        destroy_renderer(r);
        return s.error();
    }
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
    delete r;
}

std::uint32_t patches_per_draw(const Renderer& r, float level) {
    const double l = std::clamp(double(std::ceil(level)), 1.0, double(r.max_level));
    return std::max<std::uint32_t>(1, std::uint32_t(double(r.max_vertices_per_draw) / ((l + 1.0) * (l + 1.0))));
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

Result<DrawStats> record_draw(const Renderer& r, VkCommandBuffer cmd, const PatchBuffer& pb, std::uint64_t frame,
                              const DrawSettings& s) {
    const detail::Functions& fn = r.fn;
    const std::uint32_t slot = std::uint32_t(frame % pb.frames_in_flight);
    if (!pb.uploaded[slot]) {
        return Error{ErrorCode::invalid_argument, "record_draw: nothing uploaded for frame " + std::to_string(frame)};
    }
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
    DrawStats stats;
    const std::uint32_t count = pb.patch_count[slot];
    stats.patches = count;
    if (count == 0) return stats;

    if (s.set_viewport) {
        const bool whole = s.viewport.width == 0.0f || s.viewport.height == 0.0f;
        const VkViewport viewport = whole ? VkViewport{0.0f, 0.0f, float(s.width), float(s.height), 0.0f, 1.0f} : s.viewport;
        const VkRect2D scissor{{std::max(0, std::int32_t(viewport.x)), std::max(0, std::int32_t(viewport.y))},
                               {std::uint32_t(viewport.width), std::uint32_t(viewport.height)}};
        fn.vkCmdSetViewport(cmd, 0, 1, &viewport);
        fn.vkCmdSetScissor(cmd, 0, 1, &scissor);
    }
    const VkDeviceSize offset = slot * pb.region_bytes;
    fn.vkCmdBindVertexBuffers(cmd, 0, 1, &pb.buffer, &offset);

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
        for (std::uint32_t first = 0; first < count; first += per_draw) {
            // gl_PrimitiveID restarts at each draw: pass the first patch's id.
            fn.vkCmdPushConstants(cmd, r.layout, kPushStages, gpu::GF_PUSH_PATCH_BASE, sizeof(std::uint32_t), &first);
            fn.vkCmdDraw(cmd, std::min(per_draw, count - first) * kPatchPoints, 1, first * kPatchPoints, 0);
            ++stats.draw_calls;
        }
    };
    const int cull = s.cull_back_faces ? 1 : 0;
    if (s.surface || s.capture) {
        if (s.capture) {
            fn.vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, r.layout, GF_CAPTURE_SET, 1, &r.capture_set, 0, nullptr);
        }
        draw_patches(s.capture ? r.capture : r.surface[cull]);
    }
    if (s.outline) {
        pc.base_color = glm::vec4(s.outline_color, s.pixels_per_segment);
        pc.misc.z = gpu::gf_pack_shading(gpu::GF_SHADE_FLAT, std::uint32_t(std::lround(s.outline_pixels * 16.0f))) |
                    (r.reverse_z ? gpu::GF_SHADE_REVERSE_Z : 0u);
        draw_patches(r.outline);
    }
    if (s.wireframe) {
        pc.base_color = glm::vec4(s.wire_color, s.pixels_per_segment);
        pc.misc.z = gpu::GF_SHADE_WIRE;
        draw_patches(r.wireframe[cull]);
    }
    if (s.cage) {
        pc.base_color = glm::vec4(s.cage_color, 0.0f);
        pc.misc.z = gpu::GF_SHADE_FLAT;
        fn.vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, r.cage);
        fn.vkCmdPushConstants(cmd, r.layout, kPushStages, 0, sizeof(pc), &pc);
        fn.vkCmdBindIndexBuffer(cmd, pb.cage_indices, 0, VK_INDEX_TYPE_UINT32);
        fn.vkCmdDrawIndexed(cmd, count * kCageIndicesPerPatch, 1, 0, 0, 0);
        ++stats.draw_calls;
    }
    return stats;
}

} // namespace gregfold::vulkan
