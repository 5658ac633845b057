// The host's own mesh drawing, as an engine would have: indexed triangles
// with positions and normals, two-tone shaded. Used by the samples (torso
// and arm), the host-integration test and the CPU-mesh benchmark baseline.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "device.h"
#include "resources.h"

namespace gregfold::headless {

struct MeshVertex {
    glm::vec3 position;
    glm::vec3 normal;
};

struct Mesh {
    Buffer vertices;
    Buffer indices;
    std::uint32_t index_count = 0;
};

struct MeshRenderer {
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkPipeline pipeline = VK_NULL_HANDLE;
};

Result<MeshRenderer> create_mesh_renderer(Device& device, VkFormat color_format, VkFormat depth_format,
                                          bool cull_back_faces = false);
void destroy_mesh_renderer(Device& device, MeshRenderer& renderer);

// Uploads into host-visible buffers (fine for tests and samples).
Result<Mesh> create_mesh(Device& device, const std::vector<MeshVertex>& vertices,
                         const std::vector<std::uint32_t>& indices);
void destroy_mesh(Device& device, Mesh& mesh);
// Rewrites the vertices of a mesh created with the same vertex count.
void update_mesh(Mesh& mesh, const std::vector<MeshVertex>& vertices);

void draw_mesh(VkCommandBuffer cmd, const MeshRenderer& renderer, const Mesh& mesh, const glm::mat4& view_proj,
               const glm::vec3& color, const glm::vec3& light, std::uint32_t width, std::uint32_t height);

} // namespace gregfold::headless
