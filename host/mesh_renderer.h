// The host's own mesh drawing, as an engine would have: indexed triangles
// with positions and normals, two-tone shaded, with an ink outline pass (an
// inverted hull); and strokes, triangles of coloured, blended vertices built
// on the CPU (a fold's lip line, its shadow). Used by the samples (torso and
// arm), the host-integration test and the CPU-mesh benchmark baseline.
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

struct StrokeVertex {
    glm::vec3 position;
    glm::vec4 color;  // rgb, a coverage (blended over what is drawn)
    float cut = 0.0f; // interpolated; where it passes 1 the stroke ends, a hard edge inside a triangle
};

struct MeshRenderer {
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkPipeline pipeline = VK_NULL_HANDLE;
    VkPipeline ink = VK_NULL_HANDLE;    // the inverted hull: front faces culled, pushed out on screen
    VkPipeline stroke = VK_NULL_HANDLE; // StrokeVertex triangles, depth-tested, not written, blended
};

Result<MeshRenderer> create_mesh_renderer(Device& device, VkFormat color_format, VkFormat depth_format,
                                          bool cull_back_faces = false,
                                          VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT);
void destroy_mesh_renderer(Device& device, MeshRenderer& renderer);

// Uploads into host-visible buffers (fine for tests and samples).
Result<Mesh> create_mesh(Device& device, const std::vector<MeshVertex>& vertices,
                         const std::vector<std::uint32_t>& indices);
void destroy_mesh(Device& device, Mesh& mesh);
// Rewrites the vertices of a mesh created with the same vertex count.
void update_mesh(Mesh& mesh, const std::vector<MeshVertex>& vertices);

// `soft_shadow`: the shadow tone is a light, warm one (skin) instead of the
// cloth's cool, darker one.
void draw_mesh(VkCommandBuffer cmd, const MeshRenderer& renderer, const Mesh& mesh, const glm::mat4& view_proj,
               const glm::vec3& color, const glm::vec3& light, std::uint32_t width, std::uint32_t height,
               bool soft_shadow = false);

// The mesh's ink outline, `pixels` wide past its silhouette (and where it
// passes in front of other geometry): draw it after the meshes it outlines.
void draw_mesh_ink(VkCommandBuffer cmd, const MeshRenderer& renderer, const Mesh& mesh, const glm::mat4& view_proj,
                   const glm::vec3& color, float pixels, std::uint32_t width, std::uint32_t height);

// `vertex_count` StrokeVertex (a triangle list) from `vertices`, over what
// is drawn (depth-tested, not written): draw after the opaque geometry.
void draw_strokes(VkCommandBuffer cmd, const MeshRenderer& renderer, const Buffer& vertices,
                  std::uint32_t vertex_count, const glm::mat4& view_proj, std::uint32_t width, std::uint32_t height);

} // namespace gregfold::headless
