#include "mesh_renderer.h"

#include <algorithm>
#include <cstddef>
#include <cstring>

#include <glm/vec4.hpp>

#include "mesh.frag.spv.h"
#include "mesh.vert.spv.h"
#include "stroke.frag.spv.h"
#include "stroke.vert.spv.h"
#include "vk_check.h"

namespace gregfold::headless {
namespace {

struct MeshPush {
    glm::mat4 view_proj;
    glm::vec4 color;
    glm::vec4 light;
    glm::vec4 misc; // viewport width, height; ink width in pixels (0: shaded)
};

Status make_shader_module(const Device& d, const std::uint32_t* code, std::size_t bytes, VkShaderModule& module) {
    VkShaderModuleCreateInfo sm{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    sm.codeSize = bytes;
    sm.pCode = code;
    HOST_VK_TRY(vkCreateShaderModule(d.device, &sm, nullptr, &module));
    return {};
}

// What differs between the three pipelines.
struct PipelineKind {
    bool stroke = false; // StrokeVertex input, blended, depth not written
    VkCullModeFlags cull = VK_CULL_MODE_NONE;
    VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
};

// The pipeline's fixed-function state: its vertices in, filled triangles,
// depth-tested, viewport and scissor set at draw time. Filled in place,
// since the create-infos point at each other.
struct FixedFunction {
    VkVertexInputBindingDescription binding{0, sizeof(MeshVertex), VK_VERTEX_INPUT_RATE_VERTEX};
    VkVertexInputAttributeDescription attributes[3] = {
        {0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(MeshVertex, position)},
        {1, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(MeshVertex, normal)}};
    VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    VkPipelineColorBlendAttachmentState blend{};
    VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    VkDynamicState dynamic[2] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
    VkPipelineDynamicStateCreateInfo dyn{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};

    FixedFunction(const FixedFunction&) = delete;
    explicit FixedFunction(const PipelineKind& k) {
        if (k.stroke) {
            binding.stride = sizeof(StrokeVertex);
            attributes[0] = {0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(StrokeVertex, position)};
            attributes[1] = {1, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(StrokeVertex, color)};
            attributes[2] = {2, 0, VK_FORMAT_R32_SFLOAT, offsetof(StrokeVertex, cut)};
        }
        vi.vertexBindingDescriptionCount = 1;
        vi.pVertexBindingDescriptions = &binding;
        vi.vertexAttributeDescriptionCount = k.stroke ? 3 : 2;
        vi.pVertexAttributeDescriptions = attributes;
        ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
        vp.viewportCount = 1;
        vp.scissorCount = 1;
        rs.polygonMode = VK_POLYGON_MODE_FILL;
        rs.cullMode = k.cull;
        rs.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
        rs.lineWidth = 1.0f;
        ms.rasterizationSamples = k.samples;
        ds.depthTestEnable = VK_TRUE;
        ds.depthWriteEnable = k.stroke ? VK_FALSE : VK_TRUE;
        ds.depthCompareOp = VK_COMPARE_OP_LESS_OR_EQUAL;
        blend.colorWriteMask = 0xF;
        if (k.stroke) {
            blend.blendEnable = VK_TRUE;
            blend.srcColorBlendFactor = VK_BLEND_FACTOR_SRC_ALPHA;
            blend.dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
            blend.colorBlendOp = VK_BLEND_OP_ADD;
            blend.srcAlphaBlendFactor = VK_BLEND_FACTOR_ZERO;
            blend.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
            blend.alphaBlendOp = VK_BLEND_OP_ADD;
        }
        cb.attachmentCount = 1;
        cb.pAttachments = &blend;
        dyn.dynamicStateCount = 2;
        dyn.pDynamicStates = dynamic;
    }
};

Status make_pipeline(const Device& d, VkShaderModule vs, VkShaderModule fs, VkFormat color_format, VkFormat depth_format,
                     const PipelineKind& kind, VkPipelineLayout layout, VkPipeline& out) {
    VkPipelineShaderStageCreateInfo stages[2] = {{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO},
                                                 {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO}};
    stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
    stages[0].module = vs;
    stages[0].pName = "main";
    stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
    stages[1].module = fs;
    stages[1].pName = "main";
    const FixedFunction ff(kind);
    VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    rendering.colorAttachmentCount = 1;
    rendering.pColorAttachmentFormats = &color_format;
    rendering.depthAttachmentFormat = depth_format;
    VkGraphicsPipelineCreateInfo pi{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
    pi.pNext = &rendering;
    pi.stageCount = 2;
    pi.pStages = stages;
    pi.pVertexInputState = &ff.vi;
    pi.pInputAssemblyState = &ff.ia;
    pi.pViewportState = &ff.vp;
    pi.pRasterizationState = &ff.rs;
    pi.pMultisampleState = &ff.ms;
    pi.pDepthStencilState = &ff.ds;
    pi.pColorBlendState = &ff.cb;
    pi.pDynamicState = &ff.dyn;
    pi.layout = layout;
    HOST_VK_TRY(vkCreateGraphicsPipelines(d.device, VK_NULL_HANDLE, 1, &pi, nullptr, &out));
    return {};
}

Status make_layout(const Device& d, VkPipelineLayout& layout) {
    const VkPushConstantRange range{VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(MeshPush)};
    VkPipelineLayoutCreateInfo pl{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    pl.pushConstantRangeCount = 1;
    pl.pPushConstantRanges = &range;
    HOST_VK_TRY(vkCreatePipelineLayout(d.device, &pl, nullptr, &layout));
    return {};
}

// The shaded pipeline, the ink hull (front faces culled: only the pushed-out
// back faces past the silhouette show) and the strokes.
Status make_pipelines(const Device& d, VkFormat color_format, VkFormat depth_format, bool cull,
                      VkSampleCountFlagBits samples, MeshRenderer& mr) {
    VkShaderModule vs = VK_NULL_HANDLE, fs = VK_NULL_HANDLE, svs = VK_NULL_HANDLE, sfs = VK_NULL_HANDLE;
    Status made = make_layout(d, mr.layout);
    if (made) made = make_shader_module(d, gf_spv_mesh_vert, sizeof(gf_spv_mesh_vert), vs);
    if (made) made = make_shader_module(d, gf_spv_mesh_frag, sizeof(gf_spv_mesh_frag), fs);
    if (made) made = make_shader_module(d, gf_spv_stroke_vert, sizeof(gf_spv_stroke_vert), svs);
    if (made) made = make_shader_module(d, gf_spv_stroke_frag, sizeof(gf_spv_stroke_frag), sfs);
    const PipelineKind shaded{false, cull ? VkCullModeFlags(VK_CULL_MODE_BACK_BIT) : VkCullModeFlags(VK_CULL_MODE_NONE), samples};
    if (made) made = make_pipeline(d, vs, fs, color_format, depth_format, shaded, mr.layout, mr.pipeline);
    if (made) made = make_pipeline(d, vs, fs, color_format, depth_format, {false, VK_CULL_MODE_FRONT_BIT, samples}, mr.layout, mr.ink);
    if (made) made = make_pipeline(d, svs, sfs, color_format, depth_format, {true, VK_CULL_MODE_NONE, samples}, mr.layout, mr.stroke);
    for (VkShaderModule m : {vs, fs, svs, sfs}) {
        if (m) vkDestroyShaderModule(d.device, m, nullptr);
    }
    return made;
}

void set_viewport(VkCommandBuffer cmd, std::uint32_t width, std::uint32_t height) {
    const VkViewport viewport{0.0f, 0.0f, float(width), float(height), 0.0f, 1.0f};
    const VkRect2D scissor{{0, 0}, {width, height}};
    vkCmdSetViewport(cmd, 0, 1, &viewport);
    vkCmdSetScissor(cmd, 0, 1, &scissor);
}

void draw_indexed(VkCommandBuffer cmd, const MeshRenderer& mr, VkPipeline pipeline, const Mesh& m, const MeshPush& push) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
    vkCmdPushConstants(cmd, mr.layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(push), &push);
    const VkDeviceSize offset = 0;
    vkCmdBindVertexBuffers(cmd, 0, 1, &m.vertices.buffer, &offset);
    vkCmdBindIndexBuffer(cmd, m.indices.buffer, 0, VK_INDEX_TYPE_UINT32);
    vkCmdDrawIndexed(cmd, m.index_count, 1, 0, 0, 0);
}

} // namespace

Result<MeshRenderer> create_mesh_renderer(Device& d, VkFormat color_format, VkFormat depth_format, bool cull,
                                          VkSampleCountFlagBits samples) {
    MeshRenderer mr;
    if (Status made = make_pipelines(d, color_format, depth_format, cull, samples, mr); !made) {
        destroy_mesh_renderer(d, mr);
        return made.error();
    }
    return mr;
}

void destroy_mesh_renderer(Device& d, MeshRenderer& mr) {
    for (VkPipeline p : {mr.pipeline, mr.ink, mr.stroke}) {
        if (p) vkDestroyPipeline(d.device, p, nullptr);
    }
    if (mr.layout) vkDestroyPipelineLayout(d.device, mr.layout, nullptr);
    mr = MeshRenderer{};
}

Result<Mesh> create_mesh(Device& d, const std::vector<MeshVertex>& vertices, const std::vector<std::uint32_t>& indices) {
    Mesh m;
    Result<Buffer> vb = create_buffer(d, std::max<VkDeviceSize>(16, vertices.size() * sizeof(MeshVertex)),
                                      VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    if (!vb) return vb.error();
    Result<Buffer> ib = create_buffer(d, std::max<VkDeviceSize>(16, indices.size() * sizeof(std::uint32_t)),
                                      VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
    if (!ib) {
        destroy_buffer(d, vb.value());
        return ib.error();
    }
    m.vertices = vb.value();
    m.indices = ib.value();
    std::memcpy(m.vertices.mapped, vertices.data(), vertices.size() * sizeof(MeshVertex));
    std::memcpy(m.indices.mapped, indices.data(), indices.size() * sizeof(std::uint32_t));
    m.index_count = std::uint32_t(indices.size());
    return m;
}

void update_mesh(Mesh& m, const std::vector<MeshVertex>& vertices) {
    std::memcpy(m.vertices.mapped, vertices.data(), std::min<std::size_t>(vertices.size() * sizeof(MeshVertex), m.vertices.size));
}

void destroy_mesh(Device& d, Mesh& m) {
    destroy_buffer(d, m.vertices);
    destroy_buffer(d, m.indices);
    m = Mesh{};
}

void draw_mesh(VkCommandBuffer cmd, const MeshRenderer& mr, const Mesh& m, const glm::mat4& view_proj,
               const glm::vec3& color, const glm::vec3& light, std::uint32_t width, std::uint32_t height,
               bool soft_shadow) {
    set_viewport(cmd, width, height);
    draw_indexed(cmd, mr, mr.pipeline, m,
                 MeshPush{view_proj, glm::vec4(color, 1.0f), glm::vec4(light, 0.0f),
                          glm::vec4(float(width), float(height), 0.0f, soft_shadow ? 1.0f : 0.0f)});
}

void draw_mesh_ink(VkCommandBuffer cmd, const MeshRenderer& mr, const Mesh& m, const glm::mat4& view_proj,
                   const glm::vec3& color, float pixels, std::uint32_t width, std::uint32_t height) {
    set_viewport(cmd, width, height);
    draw_indexed(cmd, mr, mr.ink, m,
                 MeshPush{view_proj, glm::vec4(color, 1.0f), glm::vec4(0.0f, 1.0f, 0.0f, 0.0f),
                          glm::vec4(float(width), float(height), std::max(pixels, 1e-3f), 0.0f)});
}

void draw_strokes(VkCommandBuffer cmd, const MeshRenderer& mr, const Buffer& vertices, std::uint32_t vertex_count,
                  const glm::mat4& view_proj, std::uint32_t width, std::uint32_t height) {
    if (vertex_count == 0) return;
    set_viewport(cmd, width, height);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, mr.stroke);
    const MeshPush push{view_proj, glm::vec4(0.0f), glm::vec4(0.0f), glm::vec4(float(width), float(height), 0.0f, 0.0f)};
    vkCmdPushConstants(cmd, mr.layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(push), &push);
    const VkDeviceSize offset = 0;
    vkCmdBindVertexBuffers(cmd, 0, 1, &vertices.buffer, &offset);
    vkCmdDraw(cmd, vertex_count, 1, 0, 0);
}

} // namespace gregfold::headless
