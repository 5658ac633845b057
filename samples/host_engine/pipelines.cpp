// The engine's mesh pipelines, its scene descriptor set and its fabric
// texture (see engine.h). Nothing here calls Gregfold.
#include <array>
#include <cstring>
#include <vector>

#include "engine.h"
#include "mesh.frag.spv.h"
#include "mesh.vert.spv.h"

namespace engine {

VkShaderModule create_shader(const Gpu& gpu, const std::uint32_t* code, std::size_t bytes) {
    VkShaderModuleCreateInfo si{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    si.codeSize = bytes;
    si.pCode = code;
    VkShaderModule m = VK_NULL_HANDLE;
    check(vkCreateShaderModule(gpu.device, &si, nullptr, &m), "vkCreateShaderModule");
    return m;
}

namespace {

void create_layouts(const Gpu& gpu, MeshPipelines& p) {
    const VkShaderStageFlags fs = VK_SHADER_STAGE_FRAGMENT_BIT;
    const std::array<VkDescriptorSetLayoutBinding, 3> bindings{{
        {0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, fs, nullptr},
        {1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, fs, &p.shadow_sampler},
        {2, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, fs, &p.fabric_sampler},
    }};
    VkDescriptorSetLayoutCreateInfo li{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    li.bindingCount = std::uint32_t(bindings.size());
    li.pBindings = bindings.data();
    check(vkCreateDescriptorSetLayout(gpu.device, &li, nullptr, &p.set_layout), "vkCreateDescriptorSetLayout");
    const VkPushConstantRange push{VK_SHADER_STAGE_VERTEX_BIT, 0, 2 * sizeof(glm::mat4)};
    VkPipelineLayoutCreateInfo pi{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    pi.setLayoutCount = 1;
    pi.pSetLayouts = &p.set_layout;
    pi.pushConstantRangeCount = 1;
    pi.pPushConstantRanges = &push;
    check(vkCreatePipelineLayout(gpu.device, &pi, nullptr, &p.layout), "vkCreatePipelineLayout");
}

void create_samplers(const Gpu& gpu, MeshPipelines& p) {
    VkSamplerCreateInfo si{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    si.magFilter = si.minFilter = VK_FILTER_LINEAR;
    si.addressModeU = si.addressModeV = si.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    si.compareEnable = VK_TRUE;
    si.compareOp = VK_COMPARE_OP_LESS_OR_EQUAL; // the shadow map is forward Z
    si.maxLod = 0.0f;
    check(vkCreateSampler(gpu.device, &si, nullptr, &p.shadow_sampler), "vkCreateSampler");
    si.compareEnable = VK_FALSE;
    si.addressModeU = si.addressModeV = si.addressModeW = VK_SAMPLER_ADDRESS_MODE_REPEAT;
    si.mipmapMode = VK_SAMPLER_MIPMAP_MODE_LINEAR; // trilinear over the fabric's mip chain
    si.maxLod = VK_LOD_CLAMP_NONE;
    check(vkCreateSampler(gpu.device, &si, nullptr, &p.fabric_sampler), "vkCreateSampler");
}

// The state both mesh pipelines share; `shadow` picks the depth-only one.
struct PipelineState {
    std::array<VkVertexInputAttributeDescription, 3> attributes{{
        {0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, position)},
        {1, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, normal)},
        {2, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, color)},
    }};
    VkVertexInputBindingDescription binding{0, sizeof(Vertex), VK_VERTEX_INPUT_RATE_VERTEX};
    VkPipelineVertexInputStateCreateInfo vertex_input{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    VkPipelineInputAssemblyStateCreateInfo assembly{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    VkPipelineViewportStateCreateInfo viewport{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    VkPipelineRasterizationStateCreateInfo raster{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    VkPipelineMultisampleStateCreateInfo multisample{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    VkPipelineDepthStencilStateCreateInfo depth{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    VkPipelineColorBlendAttachmentState blend_attachment{};
    VkPipelineColorBlendStateCreateInfo blend{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    std::array<VkDynamicState, 2> dynamic_states{VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
    VkPipelineDynamicStateCreateInfo dynamic{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
    VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    VkFormat color_format = VK_FORMAT_UNDEFINED;

    PipelineState(bool shadow, VkFormat color, VkFormat depth_format) : color_format(color) {
        vertex_input.vertexBindingDescriptionCount = 1;
        vertex_input.pVertexBindingDescriptions = &binding;
        vertex_input.vertexAttributeDescriptionCount = std::uint32_t(attributes.size());
        vertex_input.pVertexAttributeDescriptions = attributes.data();
        assembly.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
        viewport.viewportCount = viewport.scissorCount = 1;
        raster.polygonMode = VK_POLYGON_MODE_FILL;
        raster.cullMode = VK_CULL_MODE_BACK_BIT;
        raster.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
        raster.lineWidth = 1.0f;
        raster.depthBiasEnable = shadow ? VK_TRUE : VK_FALSE;
        raster.depthBiasConstantFactor = 1.5f;
        raster.depthBiasSlopeFactor = 2.0f;
        multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
        depth.depthTestEnable = depth.depthWriteEnable = VK_TRUE;
        // Reverse-Z in the view (near is 1); forward Z in the shadow map.
        depth.depthCompareOp = shadow ? VK_COMPARE_OP_LESS_OR_EQUAL : VK_COMPARE_OP_GREATER_OR_EQUAL;
        // The stencil marks the engine's own meshes (1), as an engine's
        // decal or outline pass would read it.
        depth.stencilTestEnable = shadow ? VK_FALSE : VK_TRUE;
        depth.front = depth.back = {VK_STENCIL_OP_KEEP, VK_STENCIL_OP_REPLACE, VK_STENCIL_OP_KEEP,
                                    VK_COMPARE_OP_ALWAYS, 0xFF, 0xFF, 1};
        blend_attachment.colorWriteMask = 0xF;
        blend.attachmentCount = shadow ? 0 : 1;
        blend.pAttachments = &blend_attachment;
        dynamic.dynamicStateCount = std::uint32_t(dynamic_states.size());
        dynamic.pDynamicStates = dynamic_states.data();
        rendering.colorAttachmentCount = shadow ? 0 : 1;
        rendering.pColorAttachmentFormats = &color_format;
        rendering.depthAttachmentFormat = depth_format;
        rendering.stencilAttachmentFormat = shadow ? VK_FORMAT_UNDEFINED : depth_format;
    }
};

VkPipeline create_pipeline(const Gpu& gpu, const MeshPipelines& p, bool shadow, VkFormat color, VkFormat depth) {
    const PipelineState s(shadow, color, depth);
    const VkShaderModule vs = create_shader(gpu, gf_spv_mesh_vert, sizeof(gf_spv_mesh_vert));
    const VkShaderModule fs = create_shader(gpu, gf_spv_mesh_frag, sizeof(gf_spv_mesh_frag));
    const std::array<VkPipelineShaderStageCreateInfo, 2> stages{{
        {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_VERTEX_BIT, vs, "main", nullptr},
        {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_FRAGMENT_BIT, fs, "main", nullptr},
    }};
    VkGraphicsPipelineCreateInfo gi{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, &s.rendering};
    gi.stageCount = shadow ? 1 : 2;
    gi.pStages = stages.data();
    gi.pVertexInputState = &s.vertex_input;
    gi.pInputAssemblyState = &s.assembly;
    gi.pViewportState = &s.viewport;
    gi.pRasterizationState = &s.raster;
    gi.pMultisampleState = &s.multisample;
    gi.pDepthStencilState = &s.depth;
    gi.pColorBlendState = &s.blend;
    gi.pDynamicState = &s.dynamic;
    gi.layout = p.layout;
    VkPipeline pipeline = VK_NULL_HANDLE;
    const VkResult r = vkCreateGraphicsPipelines(gpu.device, VK_NULL_HANDLE, 1, &gi, nullptr, &pipeline);
    vkDestroyShaderModule(gpu.device, vs, nullptr);
    vkDestroyShaderModule(gpu.device, fs, nullptr);
    check(r, "vkCreateGraphicsPipelines (mesh)");
    return pipeline;
}

} // namespace

MeshPipelines create_mesh_pipelines(const Gpu& gpu, VkFormat color_format, VkFormat depth_format, VkFormat shadow_format) {
    MeshPipelines p;
    create_samplers(gpu, p);
    create_layouts(gpu, p);
    p.lit = create_pipeline(gpu, p, false, color_format, depth_format);
    p.shadow = create_pipeline(gpu, p, true, VK_FORMAT_UNDEFINED, shadow_format);
    return p;
}

void destroy_mesh_pipelines(const Gpu& gpu, MeshPipelines& p) {
    vkDestroyPipeline(gpu.device, p.lit, nullptr);
    vkDestroyPipeline(gpu.device, p.shadow, nullptr);
    vkDestroyPipelineLayout(gpu.device, p.layout, nullptr);
    vkDestroyDescriptorSetLayout(gpu.device, p.set_layout, nullptr);
    vkDestroySampler(gpu.device, p.shadow_sampler, nullptr);
    vkDestroySampler(gpu.device, p.fabric_sampler, nullptr);
    p = MeshPipelines{};
}

void draw_mesh(VkCommandBuffer cmd, const MeshPipelines& p, const Mesh& mesh, const glm::mat4& view_proj,
               const glm::mat4& model) {
    const std::array<glm::mat4, 2> push{view_proj, model};
    vkCmdPushConstants(cmd, p.layout, VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof(push), push.data());
    const VkDeviceSize offset = 0;
    vkCmdBindVertexBuffers(cmd, 0, 1, &mesh.vertices.buffer, &offset);
    vkCmdBindIndexBuffer(cmd, mesh.indices.buffer, 0, VK_INDEX_TYPE_UINT32);
    vkCmdDrawIndexed(cmd, mesh.index_count, 1, 0, 0, 0);
}

VkDescriptorPool create_descriptor_pool(const Gpu& gpu, std::uint32_t sets) {
    const std::array<VkDescriptorPoolSize, 2> sizes{{
        {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, sets},
        {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 2 * sets},
    }};
    VkDescriptorPoolCreateInfo pi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pi.maxSets = sets;
    pi.poolSizeCount = std::uint32_t(sizes.size());
    pi.pPoolSizes = sizes.data();
    VkDescriptorPool pool = VK_NULL_HANDLE;
    check(vkCreateDescriptorPool(gpu.device, &pi, nullptr, &pool), "vkCreateDescriptorPool");
    return pool;
}

VkDescriptorSet write_scene_set(const Gpu& gpu, VkDescriptorPool pool, const MeshPipelines& p, const Buffer& uniforms,
                                VkImageView shadow_map, VkImageView fabric) {
    VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    ai.descriptorPool = pool;
    ai.descriptorSetCount = 1;
    ai.pSetLayouts = &p.set_layout;
    VkDescriptorSet set = VK_NULL_HANDLE;
    check(vkAllocateDescriptorSets(gpu.device, &ai, &set), "vkAllocateDescriptorSets");
    const VkDescriptorBufferInfo buffer{uniforms.buffer, 0, sizeof(SceneUniforms)};
    const VkDescriptorImageInfo shadow{VK_NULL_HANDLE, shadow_map, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    const VkDescriptorImageInfo texture{VK_NULL_HANDLE, fabric, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    std::array<VkWriteDescriptorSet, 3> writes{};
    for (std::uint32_t i = 0; i < 3; ++i) {
        writes[i] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set, i, 0, 1,
                     i == 0 ? VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER : VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
                     i == 1 ? &shadow : &texture, i == 0 ? &buffer : nullptr, nullptr};
    }
    vkUpdateDescriptorSets(gpu.device, std::uint32_t(writes.size()), writes.data(), 0, nullptr);
    return set;
}

Image create_fabric_texture(const Gpu& gpu, std::uint32_t size) {
    std::uint32_t levels = 1;
    while ((size >> levels) > 0) ++levels;
    VkDeviceSize bytes = 0; // the chain, level after level: 4/3 of level 0
    for (std::uint32_t l = 0; l < levels; ++l) bytes += VkDeviceSize(size >> l) * (size >> l) * 4;
    Buffer staging = create_buffer(gpu, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
    auto* px = static_cast<std::uint8_t*>(staging.mapped);
    for (std::uint32_t y = 0; y < size; ++y) {
        for (std::uint32_t x = 0; x < size; ++x) {
            // A gingham: two crossing bands of stripes, darker where they cross.
            const int bands = int((x * 8 / size) % 2) + int((y * 8 / size) % 2);
            const std::uint8_t rgba[4] = {std::uint8_t(240 - 70 * bands), std::uint8_t(236 - 85 * bands),
                                          std::uint8_t(220 - 25 * bands), 255};
            std::memcpy(px + (std::size_t(y) * size + x) * 4, rgba, 4);
        }
    }
    std::vector<VkBufferImageCopy> regions;
    VkDeviceSize offset = 0;
    for (std::uint32_t l = 0; l < levels; ++l) {
        const std::uint32_t n = size >> l;
        regions.push_back({offset, 0, 0, {VK_IMAGE_ASPECT_COLOR_BIT, l, 0, 1}, {0, 0, 0}, {n, n, 1}});
        if (l + 1 == levels) break;
        const std::uint8_t* above = px + offset;
        std::uint8_t* below = px + offset + VkDeviceSize(n) * n * 4;
        for (std::uint32_t y = 0; y < n / 2; ++y) {
            for (std::uint32_t x = 0; x < n / 2; ++x) {
                for (std::uint32_t c = 0; c < 4; ++c) {
                    const auto at = [&](std::uint32_t dx, std::uint32_t dy) {
                        return unsigned(above[((std::size_t(2 * y + dy) * n) + 2 * x + dx) * 4 + c]);
                    };
                    below[(std::size_t(y) * (n / 2) + x) * 4 + c] = std::uint8_t((at(0, 0) + at(1, 0) + at(0, 1) + at(1, 1) + 2) / 4);
                }
            }
        }
        offset += VkDeviceSize(n) * n * 4;
    }
    Image img = create_image(gpu, VK_FORMAT_R8G8B8A8_UNORM, {size, size},
                             VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_SAMPLED_BIT, VK_IMAGE_ASPECT_COLOR_BIT, levels);
    VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO, nullptr, gpu.pool,
                                   VK_COMMAND_BUFFER_LEVEL_PRIMARY, 1};
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    check(vkAllocateCommandBuffers(gpu.device, &ai, &cmd), "vkAllocateCommandBuffers");
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    check(vkBeginCommandBuffer(cmd, &bi), "vkBeginCommandBuffer");
    transition(cmd, {img.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                     VK_PIPELINE_STAGE_2_NONE, VK_PIPELINE_STAGE_2_COPY_BIT, 0, VK_ACCESS_2_TRANSFER_WRITE_BIT});
    vkCmdCopyBufferToImage(cmd, staging.buffer, img.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, std::uint32_t(regions.size()),
                           regions.data());
    transition(cmd, {img.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                     VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT,
                     VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT});
    check(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cmd;
    check(vkQueueSubmit(gpu.queue, 1, &si, VK_NULL_HANDLE), "vkQueueSubmit");
    check(vkQueueWaitIdle(gpu.queue), "vkQueueWaitIdle");
    vkFreeCommandBuffers(gpu.device, gpu.pool, 1, &cmd);
    destroy_buffer(gpu, staging);
    return img;
}

} // namespace engine
