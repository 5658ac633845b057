// host_engine: Gregfold in a frame an engine team writes itself.
//
//   host_engine [--frames N] [--size WxH] [--out DIR] [--validate]
//
// The engine (engine.h, pipelines.cpp: no Gregfold there) owns the instance,
// device, queue, two frames in flight with a fence each, its colour target,
// a D32_SFLOAT_S8_UINT depth-stencil target under reverse-Z (its meshes write
// stencil 1), a shadow map, and its own meshes (a floor and a box) with its
// own pipeline. Gregfold borrows its handles and records into its command
// buffers four garments, each placed by its own model matrix: two procedural
// sleeves animated by the garment runtime (gregfold/sleeve.h, garment.h),
// sharing one patch buffer as two ranges uploaded every frame; and two
// garments imported from glTF, a banner (cloth.gltf, written by
// make_cloth.py, with TEXCOORD_0) and the shoulder sample's sleeve
// (samples/shoulder/sleeve.gltf), sharing a persistent buffer uploaded once
// and drawn on every frame. The sleeves are cel-shaded by Gregfold; the
// imported garments by the engine's own fragment shader (garment.frag: its
// fabric texture by the garment's UVs, its light and shadow map). Every
// garment is drawn into the shadow map by a depth-only renderer, and into
// both halves of a split screen, the renderer keeping the engine's viewport.
//
// Headless: the last frame's colour target is read back and written to
// DIR/host_engine.png. --validate turns on the validation layer with
// synchronization validation; any message makes the exit status 1.
//
// Gregfold-specific lines: 49 lines call into gregfold:: or fill a field of
// its structs, all in the section "Gregfold" below (53 with the three that
// read patch counts and the one that picks a renderer; 73 with its 6
// includes, 2 namespace aliases, the 10 members holding its objects and the
// engine's 2-function error policy).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include <gregfold/garment.h>
#include <gregfold/garment_builder.h>
#include <gregfold/gltf.h>
#include <gregfold/sleeve.h>
#include <gregfold/vulkan/patch_buffer.h>
#include <gregfold/vulkan/renderer.h>

#include "engine.h"
#include "garment.frag.spv.h"
#include "image_io.h" // the repository's host/: only for writing the PNG

namespace {

constexpr int kFramesInFlight = 2;
constexpr VkFormat kColorFormat = VK_FORMAT_R8G8B8A8_UNORM;
constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT_S8_UINT;
constexpr VkFormat kShadowFormat = VK_FORMAT_D32_SFLOAT;
constexpr std::uint32_t kShadowSize = 1024;

struct Options {
    int frames = 8;
    VkExtent2D size{960, 400};
    std::filesystem::path out = "host_engine_out";
    bool validate = false;
};

bool parse_options(int argc, char** argv, Options& o) {
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const bool has_value = i + 1 < argc;
        if (a == "--validate") o.validate = true;
        else if (a == "--frames" && has_value) o.frames = std::atoi(argv[++i]);
        else if (a == "--out" && has_value) o.out = argv[++i];
        else if (a == "--size" && has_value) {
            unsigned w = 0, h = 0;
            if (std::sscanf(argv[++i], "%ux%u", &w, &h) != 2) return false;
            o.size = {w, h};
        } else return false;
    }
    return o.frames >= 1 && o.frames <= 10000 && o.size.width >= 16 && o.size.height >= 16 && o.size.width <= 8192 &&
           o.size.height <= 8192;
}

// One camera of the split screen: its half of the target and its view-projection.
struct View {
    VkViewport viewport;
    VkRect2D scissor;
    glm::mat4 view_proj;
    glm::vec3 eye;
};

struct Scene {
    std::array<View, 2> views;
    glm::mat4 light_view_proj;
    glm::vec3 light_direction; // towards the light
};

Scene make_scene(VkExtent2D size) {
    Scene s;
    const std::uint32_t half = size.width / 2;
    const glm::mat4 proj = engine::reverse_z_perspective(glm::radians(50.0f), float(half) / float(size.height), 0.1f);
    const std::array<glm::vec3, 2> eyes{glm::vec3(-3.5f, 4.2f, 8.0f), glm::vec3(8.6f, 3.4f, 5.2f)};
    for (std::uint32_t v = 0; v < 2; ++v) {
        s.views[v].viewport = {float(v * half), 0.0f, float(half), float(size.height), 0.0f, 1.0f};
        s.views[v].scissor = {{std::int32_t(v * half), 0}, {half, size.height}};
        s.views[v].eye = eyes[v];
        s.views[v].view_proj = proj * glm::lookAt(eyes[v], glm::vec3(0.0f, 2.0f, 0.0f), glm::vec3(0.0f, 1.0f, 0.0f));
    }
    s.light_direction = glm::normalize(glm::vec3(0.45f, 1.0f, 0.35f));
    glm::mat4 light_proj = glm::orthoRH_ZO(-9.0f, 9.0f, -9.0f, 9.0f, 0.1f, 40.0f);
    light_proj[1][1] *= -1.0f; // Vulkan's y points down
    s.light_view_proj = light_proj * glm::lookAt(s.light_direction * 20.0f, glm::vec3(0.0f), glm::vec3(0.0f, 1.0f, 0.0f));
    return s;
}

// The engine's per-frame-slot resources, guarded by the slot's fence.
struct FrameSlot {
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    engine::Image color, depth, shadow;
    engine::Buffer uniforms, readback;
    VkDescriptorSet scene_set = VK_NULL_HANDLE;
};

struct EngineScene {
    engine::MeshPipelines pipelines;
    engine::Mesh floor, box;
    glm::mat4 box_model{1.0f};
    engine::Image fabric;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    std::array<FrameSlot, kFramesInFlight> slots;
};

// Filled in place, so that a failure half-way leaves what destroy_engine_scene frees.
void create_engine_scene(const engine::Gpu& gpu, VkExtent2D size, EngineScene& e) {
    e.pipelines = engine::create_mesh_pipelines(gpu, kColorFormat, kDepthFormat, kShadowFormat);
    e.floor = engine::create_floor(gpu, 40.0f, glm::vec3(0.55f, 0.6f, 0.52f));
    e.box = engine::create_box(gpu, glm::vec3(0.8f), glm::vec3(0.75f, 0.55f, 0.35f));
    e.box_model = glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.8f, 0.0f));
    e.fabric = engine::create_fabric_texture(gpu, 64);
    e.pool = engine::create_descriptor_pool(gpu, kFramesInFlight);
    for (FrameSlot& s : e.slots) {
        VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO, nullptr, gpu.pool,
                                       VK_COMMAND_BUFFER_LEVEL_PRIMARY, 1};
        engine::check(vkAllocateCommandBuffers(gpu.device, &ai, &s.cmd), "vkAllocateCommandBuffers");
        VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO, nullptr, VK_FENCE_CREATE_SIGNALED_BIT};
        engine::check(vkCreateFence(gpu.device, &fi, nullptr, &s.fence), "vkCreateFence");
        s.color = engine::create_image(gpu, kColorFormat, size,
                                       VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                                       VK_IMAGE_ASPECT_COLOR_BIT);
        s.depth = engine::create_image(gpu, kDepthFormat, size, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                                       VK_IMAGE_ASPECT_DEPTH_BIT | VK_IMAGE_ASPECT_STENCIL_BIT);
        s.shadow = engine::create_image(gpu, kShadowFormat, {kShadowSize, kShadowSize},
                                        VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
                                        VK_IMAGE_ASPECT_DEPTH_BIT);
        s.uniforms = engine::create_buffer(gpu, sizeof(engine::SceneUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
        s.readback = engine::create_buffer(gpu, VkDeviceSize(size.width) * size.height * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
        s.scene_set = engine::write_scene_set(gpu, e.pool, e.pipelines, s.uniforms, s.shadow.view, e.fabric.view);
    }
}

void destroy_engine_scene(const engine::Gpu& gpu, EngineScene& e) {
    for (FrameSlot& s : e.slots) {
        vkDestroyFence(gpu.device, s.fence, nullptr);
        engine::destroy_image(gpu, s.color);
        engine::destroy_image(gpu, s.depth);
        engine::destroy_image(gpu, s.shadow);
        engine::destroy_buffer(gpu, s.uniforms);
        engine::destroy_buffer(gpu, s.readback);
    }
    vkDestroyDescriptorPool(gpu.device, e.pool, nullptr);
    engine::destroy_image(gpu, e.fabric);
    engine::destroy_mesh(gpu, e.floor);
    engine::destroy_mesh(gpu, e.box);
    engine::destroy_mesh_pipelines(gpu, e.pipelines);
}

// The engine's error policy for Gregfold's results: a failure ends the run
// with Gregfold's message (what it names: the file, the patch, the field).
struct Failed {
    std::string message;
};
template <class T>
T take(gregfold::Result<T> r) {
    if (!r) throw Failed{r.error().message};
    return std::move(r).value();
}
void must(const gregfold::Status& s) {
    if (!s) throw Failed{s.error().message};
}

// ---- Gregfold -------------------------------------------------------------
namespace gf = gregfold;
namespace gfv = gregfold::vulkan;

struct Garments {
    gf::Sleeve sleeve;
    std::array<gf::Garment, 2> sleeves;    // procedural, animated: ranges 0 and 1 of `animated`
    gf::GarmentBuild banner, imported;     // from glTF, static: ranges 0 and 1 of `still`
    std::array<glm::mat4, 4> models;       // sleeve 0, sleeve 1, banner, imported
    std::array<gfv::PatchRange, 4> ranges; // each in its buffer, in the same order
    gfv::PatchBuffer* animated = nullptr;
    gfv::PatchBuffer* still = nullptr;
    gfv::Renderer* shaded = nullptr;   // Gregfold's cel shading: the sleeves
    gfv::Renderer* textured = nullptr; // the engine's garment.frag: the imported garments
    gfv::Renderer* shadow = nullptr;   // depth only
};

void load_garments(Garments& g) {
    // The shoulder sample's fold (samples/shoulder/scene.h sleeve_desc, docs/fold.md#the-samples-fold): the seam
    // near the armhole, the upper band lifted well over the one below, reading from early in the raise.
    g.sleeve = take(gf::make_sleeve({.row_lengths = {0.9f, 1.9f, 1.4f}, .lift_ratio = 0.22f, .max_fold = 5.2f, .skin_top_weight = 1.0f,
                                     .drive_curve = gf::DriveCurve::ease_out, .drive_from = glm::radians(30.0f)}));
    g.sleeves.fill(take(gf::garment_from_sleeve(g.sleeve, gf::BodyConstraintDesc{})));
    g.banner = take(gf::build_garment(take(gf::load_gltf(GREGFOLD_HOST_ENGINE_CLOTH)).mesh));
    g.imported = take(gf::build_garment(take(gf::load_gltf(GREGFOLD_SAMPLE_SLEEVE)).mesh));
}

void create_gpu_side(Garments& g, const engine::Gpu& gpu, VkDescriptorSetLayout scene_layout) {
    const gfv::Context context{gpu.instance, gpu.physical, gpu.device, vkGetInstanceProcAddr, vkGetDeviceProcAddr};
    const auto sleeve_patches = std::uint32_t(g.sleeves[0].network.patches.size());
    const auto banner_patches = std::uint32_t(g.banner.network.patches.size());
    // Three regions: the draws of frame N read N's and, for motion, N - 1's, with two frames in flight.
    g.animated = take(gfv::create_patch_buffer(context, {2 * sleeve_patches, kFramesInFlight + 1}));
    const auto still_patches = banner_patches + std::uint32_t(g.imported.network.patches.size());
    g.still = take(gfv::create_patch_buffer(context, {still_patches, 1, true})); // persistent: uploaded once
    must(gfv::upload(*g.still, 0, 0, g.banner.network.patches));
    must(gfv::upload(*g.still, 0, banner_patches, g.imported.network.patches));
    must(gfv::upload_uvs(*g.still, 0, g.banner.uvs)); // its TEXCOORD_0; the imported sleeve has none
    g.ranges = {{{0, sleeve_patches}, {sleeve_patches, sleeve_patches}, {0, banner_patches}, {banner_patches}}};
    gfv::RendererCreateInfo info{context};
    info.color_format = kColorFormat;
    info.depth_format = info.stencil_format = kDepthFormat;
    info.depth_compare_op = VK_COMPARE_OP_GREATER_OR_EQUAL; // reverse-Z
    g.shaded = take(gfv::create_renderer(info));
    info.fragment_spirv = gf_spv_garment_frag;
    info.fragment_spirv_bytes = sizeof(gf_spv_garment_frag);
    info.material_set_layouts = &scene_layout; // set 1
    info.material_set_layout_count = 1;
    g.textured = take(gfv::create_renderer(info));
    gfv::RendererCreateInfo depth_only{context};
    depth_only.depth_format = kShadowFormat;
    g.shadow = take(gfv::create_renderer(depth_only));
}

// The sleeves' arm raises this frame, and their cages uploaded into the animated buffer.
void animate_garments(Garments& g, int frame) {
    for (std::uint32_t i = 0; i < 2; ++i) {
        // Raised past 90 degrees by the last frame, where the fold has most of its drive.
        const float raise = glm::radians(125.0f + 15.0f * float(i)) * (0.7f - 0.3f * std::cos(0.5f * float(frame)));
        const auto joints = gf::sleeve_joint_matrices({glm::vec3(0.0f), glm::vec3(0.0f, 0.0f, 1.0f), raise});
        take(gf::update_garment(g.sleeves[i], joints));
        must(gfv::upload(*g.animated, std::uint64_t(frame), g.ranges[i].first, g.sleeves[i].network.patches));
    }
}

// Every garment with the engine's current viewport: into the shadow map
// through the depth-only renderer (scene_set null), or into the view, the
// sleeves cel-shaded and the imported garments in the engine's material.
void draw_garments(const Garments& g, VkCommandBuffer cmd, int frame, const glm::mat4& view_proj, glm::vec3 eye,
                   VkExtent2D size, const Scene& scene, const VkDescriptorSet* scene_set) {
    const bool shadow = scene_set == nullptr;
    const std::array<glm::vec3, 2> colors{glm::vec3(0.85f, 0.35f, 0.4f), glm::vec3(0.3f, 0.45f, 0.85f)};
    for (std::uint32_t i = 0; i < 4; ++i) {
        gfv::DrawSettings d;
        d.view_proj = view_proj;
        d.model = g.models[i];
        d.patches = g.ranges[i];
        d.width = size.width;
        d.height = size.height;
        d.set_viewport = false; // the engine's half of the split screen
        d.camera_position = eye;
        d.light_direction = scene.light_direction;
        d.base_color = colors[i % 2];
        d.outline = !shadow;
        d.depth_bias_constant = shadow ? 1.5f : 0.0f;
        d.depth_bias_slope = shadow ? 2.0f : 0.0f;
        d.material_sets = scene_set;
        d.material_set_count = i >= 2 && !shadow ? 1 : 0;
        const gfv::Renderer& renderer = shadow ? *g.shadow : i < 2 ? *g.shaded : *g.textured;
        take(gfv::record_draw(renderer, cmd, i < 2 ? *g.animated : *g.still, std::uint64_t(frame), d));
    }
}

void destroy_garments(Garments& g) {
    gfv::destroy_renderer(g.shaded);
    gfv::destroy_renderer(g.textured);
    gfv::destroy_renderer(g.shadow);
    gfv::destroy_patch_buffer(g.animated);
    gfv::destroy_patch_buffer(g.still);
}
// ---- end of Gregfold -------------------------------------------------------

VkRenderingAttachmentInfo attachment(VkImageView view, VkImageLayout layout, VkClearValue clear) {
    VkRenderingAttachmentInfo a{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    a.imageView = view;
    a.imageLayout = layout;
    a.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    a.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    a.clearValue = clear;
    return a;
}

// The light's view of the floor, the box and every garment into the slot's
// shadow map, left for the fragment shaders to sample.
void record_shadow_pass(const EngineScene& e, const FrameSlot& slot, const Garments& g, const Scene& scene, int frame) {
    VkCommandBuffer cmd = slot.cmd;
    const VkPipelineStageFlags2 tests = VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT;
    engine::transition(cmd, {slot.shadow.image, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                             VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, tests, 0,
                             VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT});
    VkClearValue far{};
    far.depthStencil = {1.0f, 0};
    const VkRenderingAttachmentInfo depth = attachment(slot.shadow.view, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, far);
    VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
    ri.renderArea = {{0, 0}, {kShadowSize, kShadowSize}};
    ri.layerCount = 1;
    ri.pDepthAttachment = &depth;
    vkCmdBeginRendering(cmd, &ri);
    const VkViewport viewport{0.0f, 0.0f, float(kShadowSize), float(kShadowSize), 0.0f, 1.0f};
    vkCmdSetViewport(cmd, 0, 1, &viewport);
    vkCmdSetScissor(cmd, 0, 1, &ri.renderArea);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, e.pipelines.shadow);
    engine::draw_mesh(cmd, e.pipelines, e.box, scene.light_view_proj, e.box_model);
    draw_garments(g, cmd, frame, scene.light_view_proj, scene.light_direction * 20.0f, {kShadowSize, kShadowSize},
                  scene, nullptr);
    vkCmdEndRendering(cmd);
    engine::transition(cmd, {slot.shadow.image, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                             VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, tests, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                             VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT});
}

// Both halves of the split screen: the engine sets each view's viewport and
// draws its meshes, then the garments draw into that viewport.
void record_views(const EngineScene& e, const FrameSlot& slot, const Garments& g, const Scene& scene, int frame,
                  VkExtent2D size) {
    VkCommandBuffer cmd = slot.cmd;
    const VkPipelineStageFlags2 tests = VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT;
    engine::transition(cmd, {slot.color.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                             VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                             VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_2_COPY_BIT,
                             VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, 0, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT});
    engine::transition(cmd, {slot.depth.image, VK_IMAGE_ASPECT_DEPTH_BIT | VK_IMAGE_ASPECT_STENCIL_BIT,
                             VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL, tests, tests, 0,
                             VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT});
    VkClearValue sky{}, far{};
    sky.color = {{0.62f, 0.74f, 0.86f, 1.0f}};
    far.depthStencil = {0.0f, 0}; // reverse-Z: far is 0
    const VkRenderingAttachmentInfo color = attachment(slot.color.view, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, sky);
    const VkRenderingAttachmentInfo depth = attachment(slot.depth.view, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL, far);
    VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
    ri.renderArea = {{0, 0}, size};
    ri.layerCount = 1;
    ri.colorAttachmentCount = 1;
    ri.pColorAttachments = &color;
    ri.pDepthAttachment = &depth;
    ri.pStencilAttachment = &depth;
    vkCmdBeginRendering(cmd, &ri);
    for (const View& v : scene.views) {
        vkCmdSetViewport(cmd, 0, 1, &v.viewport);
        vkCmdSetScissor(cmd, 0, 1, &v.scissor);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, e.pipelines.lit);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, e.pipelines.layout, 0, 1, &slot.scene_set, 0, nullptr);
        engine::draw_mesh(cmd, e.pipelines, e.floor, v.view_proj, glm::mat4(1.0f));
        engine::draw_mesh(cmd, e.pipelines, e.box, v.view_proj, e.box_model);
        draw_garments(g, cmd, frame, v.view_proj, v.eye, v.scissor.extent, scene, &slot.scene_set);
    }
    // A gutter between the views, so that one view's floor does not butt into the other's sky.
    const std::uint32_t gutter = std::max(2u, size.width / 320);
    VkClearAttachment bar{VK_IMAGE_ASPECT_COLOR_BIT, 0, {}};
    bar.clearValue.color = {{0.12f, 0.12f, 0.14f, 1.0f}};
    const VkClearRect rect{{{std::int32_t(size.width / 2 - gutter / 2), 0}, {gutter, size.height}}, 0, 1};
    vkCmdClearAttachments(cmd, 1, &bar, 1, &rect);
    vkCmdEndRendering(cmd);
}

void record_readback(const FrameSlot& slot, VkExtent2D size) {
    engine::transition(slot.cmd, {slot.color.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                                  VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                                  VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                                  VK_ACCESS_2_TRANSFER_READ_BIT});
    const VkBufferImageCopy region{0, 0, 0, {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1}, {0, 0, 0}, {size.width, size.height, 1}};
    vkCmdCopyImageToBuffer(slot.cmd, slot.color.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, slot.readback.buffer, 1, &region);
    VkBufferMemoryBarrier2 b{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER_2};
    b.srcStageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
    b.srcAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT;
    b.dstStageMask = VK_PIPELINE_STAGE_2_HOST_BIT;
    b.dstAccessMask = VK_ACCESS_2_HOST_READ_BIT;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.buffer = slot.readback.buffer;
    b.size = VK_WHOLE_SIZE;
    VkDependencyInfo di{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    di.bufferMemoryBarrierCount = 1;
    di.pBufferMemoryBarriers = &b;
    vkCmdPipelineBarrier2(slot.cmd, &di);
}

// One frame in its slot: wait for the slot's last use, animate, record, submit.
void run_frame(const engine::Gpu& gpu, EngineScene& e, Garments& g, const Scene& scene, int frame, bool last,
               VkExtent2D size) {
    FrameSlot& slot = e.slots[std::size_t(frame % kFramesInFlight)];
    engine::check(vkWaitForFences(gpu.device, 1, &slot.fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
    engine::check(vkResetFences(gpu.device, 1, &slot.fence), "vkResetFences");
    animate_garments(g, frame);
    const engine::SceneUniforms u{scene.light_view_proj, glm::vec4(scene.light_direction, 0.0f)};
    std::memcpy(slot.uniforms.mapped, &u, sizeof(u));
    engine::check(vkResetCommandBuffer(slot.cmd, 0), "vkResetCommandBuffer");
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    engine::check(vkBeginCommandBuffer(slot.cmd, &bi), "vkBeginCommandBuffer");
    record_shadow_pass(e, slot, g, scene, frame);
    record_views(e, slot, g, scene, frame, size);
    if (last) record_readback(slot, size);
    engine::check(vkEndCommandBuffer(slot.cmd), "vkEndCommandBuffer");
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.commandBufferCount = 1;
    si.pCommandBuffers = &slot.cmd;
    engine::check(vkQueueSubmit(gpu.queue, 1, &si, slot.fence), "vkQueueSubmit");
}

void write_picture(const engine::Gpu& gpu, const FrameSlot& slot, VkExtent2D size, const std::filesystem::path& path) {
    engine::check(vkWaitForFences(gpu.device, 1, &slot.fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
    gregfold::headless::Image image{size.width, size.height, {}};
    const auto* px = static_cast<const std::uint8_t*>(slot.readback.mapped);
    image.rgba.assign(px, px + std::size_t(size.width) * size.height * 4);
    must(gregfold::headless::write_png(path, image));
}

// The garments' places in the world, and the frames.
void run_scene(const Options& o, const engine::Gpu& gpu, EngineScene& e, Garments& g) {
    create_engine_scene(gpu, o.size, e);
    load_garments(g);
    const glm::mat4 one(1.0f);
    const glm::mat4 half = glm::scale(one, glm::vec3(0.5f));
    const auto yaw = [&](float degrees) { return glm::rotate(one, glm::radians(degrees), glm::vec3(0, 1, 0)); };
    // Each sleeve's arm plane, and the banner, face the bisector of the two
    // views (yaw 18 degrees), so that both views see the raise and the
    // fold's lip from the side rather than down the tube; the sleeves hang
    // above the banner, and the banner 0.35 above the box, clear of it.
    g.models = {glm::translate(one, glm::vec3(-2.6f, 3.7f, -0.8f)) * yaw(18.0f) * half,
                glm::translate(one, glm::vec3(2.6f, 3.0f, -0.8f)) * yaw(198.0f) * half,
                glm::translate(one, glm::vec3(0.0f, 1.95f, 0.0f)) * yaw(18.0f) * glm::scale(one, glm::vec3(0.85f)),
                glm::translate(one, glm::vec3(0.6f, 0.6f, 2.3f)) * glm::scale(one, glm::vec3(0.55f)) *
                    glm::rotate(one, glm::radians(90.0f), glm::vec3(0, 0, 1)) * glm::translate(one, glm::vec3(-6.4f, 3.85f, 1.5f))};
    create_gpu_side(g, gpu, e.pipelines.set_layout);
    const Scene scene = make_scene(o.size);
    for (int f = 0; f < o.frames; ++f) run_frame(gpu, e, g, scene, f, f + 1 == o.frames, o.size);
    write_picture(gpu, e.slots[std::size_t((o.frames - 1) % kFramesInFlight)], o.size, o.out / "host_engine.png");
}

// Everything made is destroyed on the way out, after a failure too.
void run(const Options& o, const engine::Gpu& gpu) {
    EngineScene e;
    Garments g;
    try {
        run_scene(o, gpu, e, g);
    } catch (...) {
        vkDeviceWaitIdle(gpu.device);
        destroy_garments(g);
        destroy_engine_scene(gpu, e);
        throw;
    }
    engine::check(vkDeviceWaitIdle(gpu.device), "vkDeviceWaitIdle");
    destroy_garments(g);
    destroy_engine_scene(gpu, e);
}

} // namespace

int main(int argc, char** argv) {
    Options o;
    if (!parse_options(argc, argv, o)) {
        std::fprintf(stderr, "usage: host_engine [--frames N] [--size WxH] [--out DIR] [--validate]\n");
        return 2;
    }
    engine::Gpu gpu;
    int status = 0;
    try {
        engine::create_gpu(gpu, o.validate);
        run(o, gpu);
        std::printf("host_engine: %d frames, wrote %s\n", o.frames, (o.out / "host_engine.png").c_str());
    } catch (const engine::VulkanError& e) {
        std::fprintf(stderr, "host_engine: %s\n", e.what());
        status = 1;
    } catch (const Failed& f) {
        std::fprintf(stderr, "host_engine: %s\n", f.message.c_str());
        status = 1;
    }
    engine::destroy_gpu(gpu);
    const int messages = gpu.validation_messages;
    if (o.validate) std::printf("host_engine: %d validation messages\n", messages);
    return messages > 0 ? 1 : status;
}
