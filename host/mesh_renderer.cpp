#include "mesh_renderer.h"

#include <algorithm>
#include <cstddef>
#include <cstring>

#include <glm/vec4.hpp>

#include "mesh.frag.spv.h"
#include "mesh.vert.spv.h"
#include "vk_check.h"

namespace gregfold::headless {
namespace {

struct MeshPush {
    glm::mat4 view_proj;
    glm::vec4 color;
    glm::vec4 light;
};

Status make_shader_module(const Device& d, const std::uint32_t* code, std::size_t bytes, VkShaderModule& module) {
    VkShaderModuleCreateInfo sm{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    sm.codeSize = bytes;
    sm.pCode = code;
    HOST_VK_TRY(vkCreateShaderModule(d.device, &sm, nullptr, &module));
    return {};
}

// The pipeline's fixed-function state: positions and normals in, filled
// triangles, depth-tested, viewport and scissor set at draw time. Filled in
// place, since the create-infos point at each other.
struct FixedFunction {
    VkVertexInputBindingDescription binding{0, sizeof(MeshVertex), VK_VERTEX_INPUT_RATE_VERTEX};
    VkVertexInputAttributeDescription attributes[2] = {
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
    explicit FixedFunction(bool cull) {
        vi.vertexBindingDescriptionCount = 1;
        vi.pVertexBindingDescriptions = &binding;
        vi.vertexAttributeDescriptionCount = 2;
        vi.pVertexAttributeDescriptions = attributes;
        ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
        vp.viewportCount = 1;
        vp.scissorCount = 1;
        rs.polygonMode = VK_POLYGON_MODE_FILL;
        rs.cullMode = cull ? VK_CULL_MODE_BACK_BIT : VK_CULL_MODE_NONE;
        rs.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
        rs.lineWidth = 1.0f;
        ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
        ds.depthTestEnable = VK_TRUE;
        ds.depthWriteEnable = VK_TRUE;
        ds.depthCompareOp = VK_COMPARE_OP_LESS_OR_EQUAL;
        blend.colorWriteMask = 0xF;
        cb.attachmentCount = 1;
        cb.pAttachments = &blend;
        dyn.dynamicStateCount = 2;
        dyn.pDynamicStates = dynamic;
    }
};

Status make_pipeline(const Device& d, VkShaderModule vs, VkShaderModule fs, VkFormat color_format, VkFormat depth_format,
                     bool cull, MeshRenderer& mr) {
    const VkPushConstantRange range{VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(MeshPush)};
    VkPipelineLayoutCreateInfo pl{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    pl.pushConstantRangeCount = 1;
    pl.pPushConstantRanges = &range;
    HOST_VK_TRY(vkCreatePipelineLayout(d.device, &pl, nullptr, &mr.layout));
    VkPipelineShaderStageCreateInfo stages[2] = {{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO},
                                                 {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO}};
    stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
    stages[0].module = vs;
    stages[0].pName = "main";
    stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
    stages[1].module = fs;
    stages[1].pName = "main";
    const FixedFunction ff(cull);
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
    pi.layout = mr.layout;
    HOST_VK_TRY(vkCreateGraphicsPipelines(d.device, VK_NULL_HANDLE, 1, &pi, nullptr, &mr.pipeline));
    return {};
}

} // namespace

Result<MeshRenderer> create_mesh_renderer(Device& d, VkFormat color_format, VkFormat depth_format, bool cull) {
    MeshRenderer mr;
    VkShaderModule vs = VK_NULL_HANDLE, fs = VK_NULL_HANDLE;
    Status made = make_shader_module(d, gf_spv_mesh_vert, sizeof(gf_spv_mesh_vert), vs);
    if (made) made = make_shader_module(d, gf_spv_mesh_frag, sizeof(gf_spv_mesh_frag), fs);
    if (made) made = make_pipeline(d, vs, fs, color_format, depth_format, cull, mr);
    if (vs) vkDestroyShaderModule(d.device, vs, nullptr);
    if (fs) vkDestroyShaderModule(d.device, fs, nullptr);
    if (!made) {
        destroy_mesh_renderer(d, mr);
        return made.error();
    }
    return mr;
}

void destroy_mesh_renderer(Device& d, MeshRenderer& mr) {
    if (mr.pipeline) vkDestroyPipeline(d.device, mr.pipeline, nullptr);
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
               const glm::vec3& color, const glm::vec3& light, std::uint32_t width, std::uint32_t height) {
    const VkViewport viewport{0.0f, 0.0f, float(width), float(height), 0.0f, 1.0f};
    const VkRect2D scissor{{0, 0}, {width, height}};
    vkCmdSetViewport(cmd, 0, 1, &viewport);
    vkCmdSetScissor(cmd, 0, 1, &scissor);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, mr.pipeline);
    const MeshPush push{view_proj, glm::vec4(color, 1.0f), glm::vec4(light, 0.0f)};
    vkCmdPushConstants(cmd, mr.layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(push), &push);
    const VkDeviceSize offset = 0;
    vkCmdBindVertexBuffers(cmd, 0, 1, &m.vertices.buffer, &offset);
    vkCmdBindIndexBuffer(cmd, m.indices.buffer, 0, VK_INDEX_TYPE_UINT32);
    vkCmdDrawIndexed(cmd, m.index_count, 1, 0, 0, 0);
}

} // namespace gregfold::headless
