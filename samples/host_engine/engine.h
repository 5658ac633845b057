// The engine side of the host_engine sample: what an engine team already has
// before it adds Gregfold. Its own instance, validation messenger, device,
// queue, images and buffers, and a tiny pipeline for its own meshes (a floor
// and a box), written against the Vulkan loader directly. Nothing here knows
// about Gregfold; main.cpp is where the two meet.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <vulkan/vulkan.h>

namespace engine {

// Vulkan failures in the engine's own code: thrown, caught once in main.
struct VulkanError : std::runtime_error {
    using std::runtime_error::runtime_error;
};
void check(VkResult result, const char* what);

struct Gpu {
    VkInstance instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    int validation_messages = 0; // counted by the messenger, each printed
    VkPhysicalDevice physical = VK_NULL_HANDLE;
    VkPhysicalDeviceMemoryProperties memory{};
    VkDevice device = VK_NULL_HANDLE;
    std::uint32_t queue_family = 0;
    VkQueue queue = VK_NULL_HANDLE;
    VkCommandPool pool = VK_NULL_HANDLE;
};

// Vulkan 1.3 (dynamic rendering, synchronization2) with tessellation; the
// validation layer with synchronization validation and a counting messenger
// when `validate`. Filled in place: the messenger counts into
// gpu.validation_messages, which destroy_gpu leaves (the messages of
// destruction included).
void create_gpu(Gpu& gpu, bool validate);
void destroy_gpu(Gpu& gpu);

struct Image {
    VkImage image = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkImageView view = VK_NULL_HANDLE;
    VkFormat format = VK_FORMAT_UNDEFINED;
};
Image create_image(const Gpu& gpu, VkFormat format, VkExtent2D size, VkImageUsageFlags usage, VkImageAspectFlags aspect,
                   std::uint32_t mip_levels = 1);
void destroy_image(const Gpu& gpu, Image& image);

struct Buffer {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    void* mapped = nullptr; // host-visible and coherent, mapped for its lifetime
    VkDeviceSize size = 0;
};
Buffer create_buffer(const Gpu& gpu, VkDeviceSize size, VkBufferUsageFlags usage);
void destroy_buffer(const Gpu& gpu, Buffer& buffer);

// One image layout transition, all of `aspect` and every mip level, as a
// synchronization2 barrier.
struct Transition {
    VkImage image;
    VkImageAspectFlags aspect;
    VkImageLayout from, to;
    VkPipelineStageFlags2 src_stage, dst_stage;
    VkAccessFlags2 src_access, dst_access;
};
void transition(VkCommandBuffer cmd, const Transition& t);

// The engine's meshes: position, normal, colour per vertex.
struct Vertex {
    glm::vec3 position, normal, color;
};
struct Mesh {
    Buffer vertices, indices;
    std::uint32_t index_count = 0;
};
Mesh create_floor(const Gpu& gpu, float half_size, glm::vec3 color);
Mesh create_box(const Gpu& gpu, glm::vec3 half_extent, glm::vec3 color);
void destroy_mesh(const Gpu& gpu, Mesh& mesh);

// Per frame: the camera and the light the engine's shaders read (set 0 of
// its mesh pipeline, binding 0), beside the shadow map (binding 1).
struct SceneUniforms {
    glm::mat4 light_view_proj;
    glm::vec4 light_direction; // xyz towards the light
};

// The engine's mesh pipelines: lit and shadowed into its colour + D32S8
// target under reverse-Z (stencil written 1 where a mesh is), and depth
// only into its shadow map (forward Z, depth bias).
struct MeshPipelines {
    VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkPipeline lit = VK_NULL_HANDLE;
    VkPipeline shadow = VK_NULL_HANDLE;
    VkSampler shadow_sampler = VK_NULL_HANDLE;
    VkSampler fabric_sampler = VK_NULL_HANDLE;
};
MeshPipelines create_mesh_pipelines(const Gpu& gpu, VkFormat color_format, VkFormat depth_format, VkFormat shadow_format);
void destroy_mesh_pipelines(const Gpu& gpu, MeshPipelines& p);
// Push constants: view_proj (the camera's or the light's), then the model matrix.
void draw_mesh(VkCommandBuffer cmd, const MeshPipelines& p, const Mesh& mesh, const glm::mat4& view_proj,
               const glm::mat4& model);

// The scene set (MeshPipelines::set_layout): binding 0 the SceneUniforms
// buffer, 1 the shadow map (a comparison sampler), 2 the fabric texture. The
// engine's garment material reads the same set.
VkDescriptorPool create_descriptor_pool(const Gpu& gpu, std::uint32_t sets);
VkDescriptorSet write_scene_set(const Gpu& gpu, VkDescriptorPool pool, const MeshPipelines& p, const Buffer& uniforms,
                                VkImageView shadow_map, VkImageView fabric);

// A woven check, RGBA8, with its full mip chain (each level the box-filtered
// level above, so that a check smaller than a pixel fades to its mean
// instead of aliasing), sampled trilinearly with p.fabric_sampler; uploaded
// through a staging buffer and left shader-readable. `size` a power of two.
Image create_fabric_texture(const Gpu& gpu, std::uint32_t size);

// A shader module from SPIR-V words.
VkShaderModule create_shader(const Gpu& gpu, const std::uint32_t* code, std::size_t bytes);

// Reverse-Z, infinite far plane, Vulkan clip space (y down): depth 1 at
// `near`, falling to 0 at infinity.
glm::mat4 reverse_z_perspective(float fovy_radians, float aspect, float near);

} // namespace engine
