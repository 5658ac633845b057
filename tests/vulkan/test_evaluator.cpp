// The compute path (gregfold/vulkan/evaluator.h): its vertices against the
// tessellation path's captured ones and the CPU core's, its winding, its
// picture against the tessellation path's, and its errors. Validation with
// synchronization validation is on; a message fails the test (vulkan_fixture.h).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <random>
#include <tuple>

#include <glm/geometric.hpp>

#include <gregfold/evaluate.h>
#include <gregfold/gpu/layout.h>
#include <gregfold/sleeve.h>
#include <gregfold/vulkan/evaluator.h>

#include "../test_util.h"
#include "capture.h"
#include "image_io.h"
#include "render_target.h"
#include "resources.h"
#include "vulkan_fixture.h"

// Compiled by tests/CMakeLists.txt: the test's vertex shader and the library's gregory.frag.
#include "test_evaluated_mesh.vert.spv.h"
#include "test_gregory.frag.spv.h"

using namespace gregfold;

namespace {

constexpr std::uint32_t kW = 320, kH = 240;
constexpr double kPi = 3.14159265358979;

double patch_size(const Patch& p) {
    const Bounds b = control_bounds(p);
    return glm::length(glm::dvec3(b.max - b.min));
}

double angle_deg(const glm::vec3& a, const glm::vec3& b) {
    const glm::dvec3 x(a), y(b);
    return std::atan2(glm::length(glm::cross(x, y)), glm::dot(x, y)) * 180.0 / kPi;
}

// Wavy Gregory patches facing +z (du along x, dv along y: du x dv is +z),
// with distinct twins, and a Bezier one: those of the renderer's GPU-equals-CPU test.
std::vector<Patch> test_patches() {
    std::mt19937 rng(70);
    std::vector<Patch> patches;
    for (const glm::vec2 at : {glm::vec2(-1.5f, -1.5f), glm::vec2(2.0f, -1.0f), glm::vec2(-4.0f, 0.5f)}) {
        Patch p = test::random_patch(rng, 0.0f, 0.25f);
        for (glm::vec3& q : p.points) q += glm::vec3(at, 0.0f);
        patches.push_back(p);
    }
    std::array<glm::vec3, 16> g;
    for (int k = 0; k < 16; ++k) g[k] = glm::vec3(float(k % 4), float(k / 4), 0.3f * float((k * 7) % 5)) - 1.5f;
    patches.push_back(make_bezier_patch(g));
    return patches;
}

// The host's buffers the evaluator writes, host-visible so the test reads them.
struct Output {
    headless::Buffer positions, normals, uvs, indices;
    std::uint64_t vertices = 0, index_count = 0;
};

Output make_output(headless::Device& d, std::uint64_t patches, std::uint32_t level) {
    const vulkan::EvaluateOutputBytes bytes = vulkan::evaluate_output_bytes(patches, level);
    const VkBufferUsageFlags vertex = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT;
    Output o;
    o.positions = headless::create_buffer(d, bytes.position_bytes, vertex).value();
    o.normals = headless::create_buffer(d, bytes.normal_bytes, vertex).value();
    o.uvs = headless::create_buffer(d, bytes.uv_bytes, vertex).value();
    o.indices = headless::create_buffer(d, bytes.index_bytes,
                                        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDEX_BUFFER_BIT)
                    .value();
    o.vertices = bytes.vertices;
    o.index_count = bytes.indices;
    return o;
}

void destroy_output(headless::Device& d, Output& o) {
    for (headless::Buffer* b : {&o.positions, &o.normals, &o.uvs, &o.indices}) headless::destroy_buffer(d, *b);
}

vulkan::EvaluateStream stream(const headless::Buffer& b) { return {b.buffer, 0, b.size, 0}; }

// Every stream of `o`; read back on the CPU (host_read) or drawn next.
vulkan::EvaluateTarget target_of(const Output& o, bool host_read) {
    vulkan::EvaluateTarget t;
    t.positions = stream(o.positions);
    t.normals = stream(o.normals);
    t.uvs = stream(o.uvs);
    t.indices = stream(o.indices);
    if (host_read) {
        t.dst_stages = VK_PIPELINE_STAGE_HOST_BIT;
        t.dst_access = VK_ACCESS_HOST_READ_BIT;
    }
    return t;
}

template <class T>
std::vector<T> read(const headless::Buffer& b, std::size_t count, VkDeviceSize offset = 0) {
    std::vector<T> out(count);
    std::memcpy(out.data(), static_cast<const char*>(b.mapped) + offset, count * sizeof(T));
    return out;
}

// Writes a picture for review; a failure to write is a test failure.
void write_for_review(const std::string& name, const headless::Image& image) {
    const std::filesystem::path path = std::filesystem::path(GREGFOLD_TEST_OUTPUT_DIR) / (name + ".png");
    std::filesystem::create_directories(path.parent_path());
    EXPECT_TRUE(headless::write_png(path, image));
}

// test_golden.cpp's metric: the fraction of pixels with a channel off by more than 16.
double differing_fraction(const headless::Image& a, const headless::Image& b) {
    if (a.width != b.width || a.height != b.height) return 1.0;
    std::size_t differing = 0;
    for (std::size_t i = 0; i < std::size_t(a.width) * a.height; ++i) {
        int worst = 0;
        for (int c = 0; c < 4; ++c) worst = std::max(worst, std::abs(int(a.rgba[4 * i + c]) - int(b.rgba[4 * i + c])));
        differing += worst > 16 ? 1 : 0;
    }
    return double(differing) / (double(a.width) * a.height);
}
constexpr double kGoldenFraction = 0.005;

// An indexed-mesh pipeline as an engine would make for the evaluated mesh:
// positions, normals and UVs in three vertex buffers, the test's vertex
// shader, gregory.frag, and the renderer's surface state (no culling,
// depth LESS_OR_EQUAL and written, dynamic viewport and scissor).
struct MeshPipeline {
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkPipeline pipeline = VK_NULL_HANDLE;
};

VkShaderModule make_module(VkDevice device, const std::uint32_t* code, std::size_t bytes) {
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    ci.codeSize = bytes;
    ci.pCode = code;
    VkShaderModule m = VK_NULL_HANDLE;
    EXPECT_EQ(vkCreateShaderModule(device, &ci, nullptr, &m), VK_SUCCESS);
    return m;
}

MeshPipeline make_mesh_pipeline(VkDevice device) {
    MeshPipeline mp;
    const VkPushConstantRange range{VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                                    sizeof(gpu::PushConstants)};
    VkPipelineLayoutCreateInfo pl{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    pl.pushConstantRangeCount = 1;
    pl.pPushConstantRanges = &range;
    EXPECT_EQ(vkCreatePipelineLayout(device, &pl, nullptr, &mp.layout), VK_SUCCESS);
    VkPipelineShaderStageCreateInfo stages[2] = {{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO},
                                                 {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO}};
    stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
    stages[0].module = make_module(device, gf_spv_test_evaluated_mesh_vert, sizeof(gf_spv_test_evaluated_mesh_vert));
    stages[0].pName = "main";
    stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
    stages[1].module = make_module(device, gf_spv_test_gregory_frag, sizeof(gf_spv_test_gregory_frag));
    stages[1].pName = "main";
    const VkVertexInputBindingDescription bindings[3] = {
        {0, 12, VK_VERTEX_INPUT_RATE_VERTEX}, {1, 12, VK_VERTEX_INPUT_RATE_VERTEX}, {2, 8, VK_VERTEX_INPUT_RATE_VERTEX}};
    const VkVertexInputAttributeDescription attributes[3] = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0},
                                                             {1, 1, VK_FORMAT_R32G32B32_SFLOAT, 0},
                                                             {2, 2, VK_FORMAT_R32G32_SFLOAT, 0}};
    VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    vi.vertexBindingDescriptionCount = 3;
    vi.pVertexBindingDescriptions = bindings;
    vi.vertexAttributeDescriptionCount = 3;
    vi.pVertexAttributeDescriptions = attributes;
    VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    vp.viewportCount = 1;
    vp.scissorCount = 1;
    VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    rs.polygonMode = VK_POLYGON_MODE_FILL;
    rs.cullMode = VK_CULL_MODE_NONE;
    rs.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
    rs.lineWidth = 1.0f;
    VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
    VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    ds.depthTestEnable = VK_TRUE;
    ds.depthWriteEnable = VK_TRUE;
    ds.depthCompareOp = VK_COMPARE_OP_LESS_OR_EQUAL;
    VkPipelineColorBlendAttachmentState blend{};
    blend.colorWriteMask = 0xF;
    VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    cb.attachmentCount = 1;
    cb.pAttachments = &blend;
    const VkDynamicState dynamic[2] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
    VkPipelineDynamicStateCreateInfo dyn{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
    dyn.dynamicStateCount = 2;
    dyn.pDynamicStates = dynamic;
    const VkFormat color = VK_FORMAT_R8G8B8A8_UNORM;
    VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    rendering.colorAttachmentCount = 1;
    rendering.pColorAttachmentFormats = &color;
    rendering.depthAttachmentFormat = VK_FORMAT_D32_SFLOAT;
    VkGraphicsPipelineCreateInfo pi{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
    pi.pNext = &rendering;
    pi.stageCount = 2;
    pi.pStages = stages;
    pi.pVertexInputState = &vi;
    pi.pInputAssemblyState = &ia;
    pi.pViewportState = &vp;
    pi.pRasterizationState = &rs;
    pi.pMultisampleState = &ms;
    pi.pDepthStencilState = &ds;
    pi.pColorBlendState = &cb;
    pi.pDynamicState = &dyn;
    pi.layout = mp.layout;
    EXPECT_EQ(vkCreateGraphicsPipelines(device, VK_NULL_HANDLE, 1, &pi, nullptr, &mp.pipeline), VK_SUCCESS);
    for (const VkPipelineShaderStageCreateInfo& s : stages) vkDestroyShaderModule(device, s.module, nullptr);
    return mp;
}

void destroy_mesh_pipeline(VkDevice device, MeshPipeline& mp) {
    vkDestroyPipeline(device, mp.pipeline, nullptr);
    vkDestroyPipelineLayout(device, mp.layout, nullptr);
}

// Draws the evaluated mesh of `o` (inside rendering).
void record_mesh_draw(VkCommandBuffer cmd, const MeshPipeline& mp, const Output& o, const gpu::PushConstants& pc) {
    const VkViewport viewport{0.0f, 0.0f, float(kW), float(kH), 0.0f, 1.0f};
    const VkRect2D scissor{{0, 0}, {kW, kH}};
    vkCmdSetViewport(cmd, 0, 1, &viewport);
    vkCmdSetScissor(cmd, 0, 1, &scissor);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, mp.pipeline);
    vkCmdPushConstants(cmd, mp.layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(pc), &pc);
    const VkBuffer buffers[3] = {o.positions.buffer, o.normals.buffer, o.uvs.buffer};
    const VkDeviceSize offsets[3] = {0, 0, 0};
    vkCmdBindVertexBuffers(cmd, 0, 3, buffers, offsets);
    vkCmdBindIndexBuffer(cmd, o.indices.buffer, 0, VK_INDEX_TYPE_UINT32);
    vkCmdDrawIndexed(cmd, std::uint32_t(o.index_count), 1, 0, 0, 0);
}

// The push constants record_draw() gives gregory.frag for cel shading at a fixed level.
gpu::PushConstants cel_push(const vulkan::DrawSettings& s, std::uint32_t max_level) {
    gpu::PushConstants pc{};
    pc.view_proj = s.view_proj;
    pc.camera = glm::vec4(s.camera_position, s.tess_level);
    pc.base_color = glm::vec4(s.base_color, s.pixels_per_segment);
    pc.light = glm::vec4(glm::normalize(s.light_direction), float(max_level));
    pc.misc = glm::uvec4(s.width, s.height, gpu::GF_SHADE_CEL, 0u);
    return pc;
}

// The shoulder sample's sleeve with its fold half raised (the arm at 90
// degrees), as in the golden sleeve_fold_90, and the camera looking at it.
struct SleeveScene {
    std::vector<Patch> patches;
    vulkan::DrawSettings settings;
};

SleeveScene sleeve_scene(std::uint32_t level) {
    SleeveDesc desc;
    desc.skin_top_weight = 1.0f;
    desc.row_lengths = {0.9f, 1.9f, 1.4f};
    desc.lift_ratio = 0.22f;
    desc.max_fold = 5.2f;
    Sleeve sleeve = make_sleeve(desc).value();
    ArmPose pose;
    pose.angle = float(kPi / 2.0);
    EXPECT_TRUE(update_sleeve(sleeve, pose, 0.64)); // the sample's ease-out drive at 90 degrees
    glm::vec3 centre(0.0f);
    for (const Patch& p : sleeve.network.patches) {
        for (const glm::vec3& q : p.points) centre += q;
    }
    centre /= float(sleeve.network.patches.size() * kPatchPoints);
    const float az = glm::radians(-35.0f), el = glm::radians(12.0f);
    const glm::vec3 eye = centre + 14.0f * glm::vec3(std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el));
    SleeveScene scene;
    scene.patches = sleeve.network.patches;
    vulkan::DrawSettings& s = scene.settings;
    s.view_proj = test::view_projection(eye, centre, 28.0f, float(kW) / float(kH));
    s.camera_position = eye;
    s.light_direction = {0.9f, 0.3f, 0.35f};
    s.width = kW;
    s.height = kH;
    s.tess_level = float(level);
    return scene;
}

} // namespace

class Evaluator : public test::VulkanTest {
protected:
    vulkan::Evaluator* make_evaluator(std::uint32_t max_level = 64, std::uint32_t evaluates_per_frame = 4) {
        vulkan::EvaluatorCreateInfo info;
        info.context = device().context();
        info.max_level = max_level;
        info.evaluates_per_frame = evaluates_per_frame;
        Result<vulkan::Evaluator*> e = vulkan::create_evaluator(info);
        EXPECT_TRUE(e) << e.error().message;
        return e ? e.value() : nullptr;
    }

    // Records the evaluation alone, submits it and waits.
    Result<vulkan::EvaluateStats> run_evaluate(vulkan::Evaluator& e, const vulkan::PatchBuffer& pb, std::uint32_t level,
                                           const vulkan::EvaluateTarget& target, vulkan::PatchRange range = {},
                                           std::uint64_t frame = 0) {
        Result<vulkan::EvaluateStats> stats = Error{ErrorCode::invalid_argument, "not recorded"};
        const Status submitted = headless::submit_and_wait(device(), [&](VkCommandBuffer cmd) {
            stats = vulkan::record_evaluate(e, cmd, pb, frame, range, level, target);
        });
        EXPECT_TRUE(submitted) << submitted.error().message;
        return stats;
    }

    // The vertices the tessellation path evaluates at `level`, captured.
    std::vector<test::CapturedVertex> tessellated(const vulkan::PatchBuffer& pb, std::size_t patches, std::uint32_t level) {
        vulkan::Renderer* r = make_renderer();
        headless::Target* t = headless::create_target(device(), 64, 64).value();
        test::CaptureBuffer cap = test::make_capture(device(), std::uint32_t(patches) * (level + 1) * (level + 1) * 3);
        EXPECT_TRUE(vulkan::set_capture_buffer(*r, cap.buffer.buffer, 0, cap.buffer.size));
        vulkan::DrawSettings s;
        s.view_proj = test::view_projection({0, 0, 12}, {0, 0, 0}, 45.0f, 1.0f);
        s.width = 64;
        s.height = 64;
        s.tess_level = float(level);
        s.capture = true;
        EXPECT_TRUE(headless::render(device(), *t, glm::vec4(0), [&](VkCommandBuffer cmd) -> Status {
            Result<vulkan::DrawStats> st = vulkan::record_draw(*r, cmd, pb, 0, s);
            return st ? Status{} : Status{st.error()};
        }));
        EXPECT_LE(cap.count(), cap.capacity) << "capture overflowed";
        std::vector<test::CapturedVertex> out = cap.vertices();
        headless::destroy_buffer(device(), cap.buffer);
        headless::destroy_target(device(), t);
        vulkan::destroy_renderer(r);
        return out;
    }

    // A picture of the evaluated mesh drawn by the test's mesh pipeline.
    headless::Image draw_evaluated(const Output& o, const vulkan::DrawSettings& s, std::uint32_t max_level) {
        MeshPipeline mp = make_mesh_pipeline(device().device);
        headless::Target* t = headless::create_target(device(), kW, kH).value();
        const gpu::PushConstants pc = cel_push(s, max_level);
        EXPECT_TRUE(headless::render(device(), *t, glm::vec4(0.93f, 0.93f, 0.96f, 1.0f), [&](VkCommandBuffer cmd) -> Status {
            record_mesh_draw(cmd, mp, o, pc);
            return {};
        }));
        headless::Image img = headless::copy_pixels(*t);
        headless::destroy_target(device(), t);
        destroy_mesh_pipeline(device().device, mp);
        return img;
    }
};

TEST_F(Evaluator, VerticesEqualTheTessellationPathsAtLevels1_7_16) {
    const std::vector<Patch> patches = test_patches();
    vulkan::PatchBuffer* pb = make_patch_buffer(patches);
    vulkan::Evaluator* e = make_evaluator();
    ASSERT_TRUE(pb && e);
    for (std::uint32_t level : {1u, 7u, 16u}) {
        const std::uint32_t g = level + 1;
        Output o = make_output(device(), patches.size(), level);
        ASSERT_TRUE(run_evaluate(*e, *pb, level, target_of(o, true)));
        const std::vector<glm::vec3> pos = read<glm::vec3>(o.positions, o.vertices);
        const std::vector<glm::vec3> nrm = read<glm::vec3>(o.normals, o.vertices);
        // Matched by (patch, u, v). Lavapipe's tessellator places its (u, v)
        // in fixed point, off (i/L, j/L) by up to about 2^-16 where L is not
        // a power of two, and the surface moves |du| x that: the position is
        // compared after that first-order shift (the raw distance printed),
        // so what is measured is the evaluation, and the offset is bounded.
        std::map<std::tuple<std::uint32_t, long, long>, int> captured;
        double worst_pos = 0.0, worst_raw = 0.0, worst_angle = 0.0, worst_uv = 0.0;
        for (const test::CapturedVertex& cv : tessellated(*pb, patches.size(), level)) {
            ASSERT_LT(cv.patch, patches.size());
            const long i = std::lround(cv.u * float(level)), j = std::lround(cv.v * float(level));
            const glm::dvec2 offset(double(cv.u) - double(i) / level, double(cv.v) - double(j) / level);
            worst_uv = std::max({worst_uv, std::fabs(offset.x), std::fabs(offset.y)});
            const std::size_t k = std::size_t(cv.patch) * g * g + std::size_t(j) * g + std::size_t(i);
            const Patch& p = patches[cv.patch];
            const SurfacePoint at = evaluate(p, float(i) / float(level), float(j) / float(level));
            const glm::dvec3 shifted = glm::dvec3(pos[k]) + glm::dvec3(at.du) * offset.x + glm::dvec3(at.dv) * offset.y;
            worst_pos = std::max(worst_pos, glm::length(shifted - glm::dvec3(cv.position)) / patch_size(p));
            worst_raw = std::max(worst_raw, glm::length(glm::dvec3(pos[k]) - glm::dvec3(cv.position)) / patch_size(p));
            worst_angle = std::max(worst_angle, angle_deg(nrm[k], cv.normal));
            ++captured[{cv.patch, i, j}];
        }
        EXPECT_EQ(captured.size(), o.vertices) << "level " << level << ": every evaluated vertex is one the TES evaluated";
        EXPECT_LT(worst_uv, 3e-5) << "level " << level << ": the TES's (u, v) is (i/L, j/L) up to fixed-point rounding";
        EXPECT_LT(worst_pos, 1e-5) << "level " << level;
        EXPECT_LT(worst_angle, 0.01) << "level " << level;
        std::printf("  level %2u: %llu vertices; TES (u, v) off i/L by %.1e; distance to the TES's vertex %.2e of patch"
                    " size (%.2e before the shift), normals %.2e deg\n",
                    level, static_cast<unsigned long long>(o.vertices), worst_uv, worst_pos, worst_raw, worst_angle);
        destroy_output(device(), o);
    }
    vulkan::destroy_evaluator(e);
    vulkan::destroy_patch_buffer(pb);
}

TEST_F(Evaluator, VerticesEqualTheCpuCoresEvaluateAtLevels1_7_16) {
    const std::vector<Patch> patches = test_patches();
    vulkan::PatchBuffer* pb = make_patch_buffer(patches);
    vulkan::Evaluator* e = make_evaluator();
    ASSERT_TRUE(pb && e);
    for (std::uint32_t level : {1u, 7u, 16u}) {
        const std::uint32_t g = level + 1;
        Output o = make_output(device(), patches.size(), level);
        ASSERT_TRUE(run_evaluate(*e, *pb, level, target_of(o, true)));
        const std::vector<glm::vec3> pos = read<glm::vec3>(o.positions, o.vertices);
        const std::vector<glm::vec3> nrm = read<glm::vec3>(o.normals, o.vertices);
        const std::vector<glm::vec2> uvs = read<glm::vec2>(o.uvs, o.vertices);
        double worst_pos = 0.0, worst_angle = 0.0, worst_uv = 0.0;
        for (std::size_t p = 0; p < patches.size(); ++p) {
            for (std::uint32_t j = 0; j < g; ++j) {
                for (std::uint32_t i = 0; i < g; ++i) {
                    const std::size_t k = p * g * g + j * g + i;
                    const glm::vec2 uv(float(i) / float(level), float(j) / float(level));
                    const SurfacePoint cpu = evaluate(patches[p], uv.x, uv.y);
                    worst_pos = std::max(worst_pos, glm::length(glm::dvec3(pos[k]) - glm::dvec3(cpu.position)) / patch_size(patches[p]));
                    worst_angle = std::max(worst_angle, angle_deg(nrm[k], cpu.normal));
                    worst_uv = std::max(worst_uv, double(glm::length(uvs[k] - uv)));
                }
            }
        }
        EXPECT_LT(worst_pos, 1e-5) << "level " << level;
        EXPECT_LT(worst_angle, 0.01) << "level " << level;
        EXPECT_LT(worst_uv, 1e-6) << "level " << level << ": the UVs are the patch's (u, v)";
        std::printf("  level %2u: max distance to evaluate() %.2e of patch size, normals %.2e deg\n", level, worst_pos,
                    worst_angle);
        destroy_output(device(), o);
    }
    vulkan::destroy_evaluator(e);
    vulkan::destroy_patch_buffer(pb);
}

TEST_F(Evaluator, IndicesWindFrontFacesAsDuCrossDv) {
    const std::vector<Patch> patches = test_patches();
    vulkan::PatchBuffer* pb = make_patch_buffer(std::span<const Patch>(patches.data(), 3)); // the three facing +z
    vulkan::Evaluator* e = make_evaluator();
    ASSERT_TRUE(pb && e);
    const std::uint32_t level = 7;
    Output o = make_output(device(), 3, level);
    ASSERT_TRUE(run_evaluate(*e, *pb, level, target_of(o, true)));
    const std::vector<glm::vec3> pos = read<glm::vec3>(o.positions, o.vertices);
    const std::vector<std::uint32_t> idx = read<std::uint32_t>(o.indices, o.index_count);
    ASSERT_EQ(idx.size(), 3u * 6u * level * level);
    std::size_t front = 0;
    for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
        ASSERT_LT(std::max({idx[t], idx[t + 1], idx[t + 2]}), o.vertices);
        const glm::vec3 a = pos[idx[t]], b = pos[idx[t + 1]], c = pos[idx[t + 2]];
        const SurfacePoint at = evaluate(patches[idx[t] / ((level + 1) * (level + 1))], 0.5f, 0.5f);
        front += glm::dot(glm::cross(b - a, c - a), glm::cross(at.du, at.dv)) > 0.0f ? 1 : 0;
    }
    EXPECT_EQ(front, idx.size() / 3) << "every triangle turns counter-clockwise seen from du x dv";
    destroy_output(device(), o);
    vulkan::destroy_evaluator(e);
    vulkan::destroy_patch_buffer(pb);
}

TEST_F(Evaluator, ARangeWithInterleavedStreamsAndAFirstVertexLandsWhereTheTargetSays) {
    // An engine's own vertex format (position at 0, normal at 12 of 24
    // bytes), after 5 vertices already in its buffer, for patches 1 and 2.
    const std::vector<Patch> patches = test_patches();
    vulkan::PatchBuffer* pb = make_patch_buffer(patches);
    vulkan::Evaluator* e = make_evaluator();
    ASSERT_TRUE(pb && e);
    const std::uint32_t level = 4, g2 = 25, skip = 5;
    Output all = make_output(device(), patches.size(), level);
    ASSERT_TRUE(run_evaluate(*e, *pb, level, target_of(all, true)));
    headless::Buffer vertices =
        headless::create_buffer(device(), (skip + 2 * g2) * 24, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT).value();
    headless::Buffer indices =
        headless::create_buffer(device(), 2 * 6 * level * level * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT).value();
    vulkan::EvaluateTarget t;
    t.positions = {vertices.buffer, skip * 24, 2 * g2 * 24, 24};
    t.normals = {vertices.buffer, skip * 24 + 12, 2 * g2 * 24 - 12, 24};
    t.indices = stream(indices);
    t.first_vertex = skip;
    t.dst_stages = VK_PIPELINE_STAGE_HOST_BIT;
    t.dst_access = VK_ACCESS_HOST_READ_BIT;
    Result<vulkan::EvaluateStats> st = run_evaluate(*e, *pb, level, t, {1, 2});
    ASSERT_TRUE(st) << st.error().message;
    EXPECT_EQ(st.value().patches, 2u);
    const std::vector<glm::vec3> whole_pos = read<glm::vec3>(all.positions, all.vertices);
    const std::vector<glm::vec3> whole_nrm = read<glm::vec3>(all.normals, all.vertices);
    const std::vector<std::uint32_t> whole_idx = read<std::uint32_t>(all.indices, all.index_count);
    const std::vector<float> interleaved = read<float>(vertices, (skip + 2 * g2) * 6);
    for (std::uint32_t v = 0; v < 2 * g2; ++v) {
        const float* at = &interleaved[(skip + v) * 6];
        ASSERT_EQ(glm::vec3(at[0], at[1], at[2]), whole_pos[g2 + v]) << "vertex " << v;
        ASSERT_EQ(glm::vec3(at[3], at[4], at[5]), whole_nrm[g2 + v]) << "vertex " << v;
    }
    const std::vector<std::uint32_t> idx = read<std::uint32_t>(indices, 2 * 6 * level * level);
    for (std::size_t k = 0; k < idx.size(); ++k) {
        ASSERT_EQ(idx[k], whole_idx[6 * level * level + k] - g2 + skip) << "index " << k;
    }
    headless::destroy_buffer(device(), vertices);
    headless::destroy_buffer(device(), indices);
    destroy_output(device(), all);
    vulkan::destroy_evaluator(e);
    vulkan::destroy_patch_buffer(pb);
}

TEST_F(Evaluator, UvsAreTheGarmentsBilinearInTheCornersOrThePatchsOwnWithoutThem) {
    const std::vector<Patch> patches = test_patches();
    vulkan::PatchBuffer* pb = make_patch_buffer(patches);
    vulkan::Evaluator* e = make_evaluator();
    ASSERT_TRUE(pb && e);
    // UVs for the first three patches; the last is never given any.
    std::vector<PatchUv> uvs(patches.size() - 1);
    for (std::size_t p = 0; p < uvs.size(); ++p) {
        const float x = 0.25f * float(p);
        uvs[p].corners = {glm::vec2(x, 0.0f), glm::vec2(x + 0.2f, 0.1f), glm::vec2(x - 0.05f, 0.5f), glm::vec2(x + 0.25f, 0.7f)};
    }
    ASSERT_TRUE(vulkan::upload_uvs(*pb, 0, uvs));
    const std::uint32_t level = 5, g = level + 1;
    Output o = make_output(device(), patches.size(), level);
    ASSERT_TRUE(run_evaluate(*e, *pb, level, target_of(o, true)));
    const std::vector<glm::vec2> got = read<glm::vec2>(o.uvs, o.vertices);
    double worst_garment = 0.0, worst_own = 0.0;
    for (std::size_t p = 0; p < patches.size(); ++p) {
        for (std::uint32_t k = 0; k < g * g; ++k) {
            const float u = float(k % g) / float(level), v = float(k / g) / float(level);
            if (p < uvs.size()) {
                worst_garment = std::max(worst_garment, double(glm::length(got[p * g * g + k] - uv_at(uvs[p], u, v))));
            } else {
                worst_own = std::max(worst_own, double(glm::length(got[p * g * g + k] - glm::vec2(u, v))));
            }
        }
    }
    EXPECT_LT(worst_garment, 1e-6) << "uv_at of the corners";
    EXPECT_LT(worst_own, 1e-6) << "the patch's (u, v) where it has no UVs";
    destroy_output(device(), o);
    vulkan::destroy_evaluator(e);
    vulkan::destroy_patch_buffer(pb);
}

TEST_F(Evaluator, MoreThan65535PatchesTakeSeveralDispatches) {
    // One workgroup row per patch: past maxComputeWorkGroupCount[1] (65535
    // on lavapipe) the call splits, and the last patch still lands in place.
    std::vector<Patch> patches(65537, test_patches()[0]);
    patches.back() = test_patches()[3];
    vulkan::PatchBuffer* pb = make_patch_buffer(patches);
    vulkan::Evaluator* e = make_evaluator();
    ASSERT_TRUE(pb && e);
    Output o = make_output(device(), patches.size(), 1);
    Result<vulkan::EvaluateStats> st = run_evaluate(*e, *pb, 1, target_of(o, true));
    ASSERT_TRUE(st) << st.error().message;
    EXPECT_GE(st.value().dispatches, 2u);
    const std::vector<glm::vec3> pos = read<glm::vec3>(o.positions, 4, (o.vertices - 4) * 12);
    for (int k = 0; k < 4; ++k) {
        EXPECT_EQ(pos[std::size_t(k)], evaluate(patches.back(), float(k % 2), float(k / 2)).position) << "corner " << k;
    }
    destroy_output(device(), o);
    vulkan::destroy_evaluator(e);
    vulkan::destroy_patch_buffer(pb);
}

TEST_F(Evaluator, ReadsADeviceLocalPatchBufferAfterItsRecordedUpload) {
    const std::vector<Patch> patches = test_patches();
    vulkan::PatchBufferCreateInfo info;
    info.max_patches = std::uint32_t(patches.size());
    info.memory = vulkan::PatchMemory::device_local;
    Result<vulkan::PatchBuffer*> pb = vulkan::create_patch_buffer(device().context(), info);
    ASSERT_TRUE(pb) << pb.error().message;
    ASSERT_TRUE(vulkan::upload(*pb.value(), 0, patches));
    vulkan::Evaluator* e = make_evaluator();
    ASSERT_TRUE(e);
    const std::uint32_t level = 3, g = level + 1;
    Output o = make_output(device(), patches.size(), level);
    Status uploaded;
    Result<vulkan::EvaluateStats> st = Error{ErrorCode::invalid_argument, "not recorded"};
    ASSERT_TRUE(headless::submit_and_wait(device(), [&](VkCommandBuffer cmd) {
        uploaded = vulkan::record_upload(*pb.value(), cmd, 0);
        st = vulkan::record_evaluate(*e, cmd, *pb.value(), 0, {}, level, target_of(o, true));
    }));
    ASSERT_TRUE(uploaded) << uploaded.error().message;
    ASSERT_TRUE(st) << st.error().message;
    const std::vector<glm::vec3> pos = read<glm::vec3>(o.positions, o.vertices);
    for (std::size_t p = 0; p < patches.size(); ++p) {
        for (std::uint32_t k = 0; k < g * g; ++k) {
            const glm::vec3 want = evaluate(patches[p], float(k % g) / float(level), float(k / g) / float(level)).position;
            ASSERT_LT(glm::length(pos[p * g * g + k] - want), 1e-5 * patch_size(patches[p])) << "patch " << p << " vertex " << k;
        }
    }
    destroy_output(device(), o);
    vulkan::destroy_evaluator(e);
    vulkan::destroy_patch_buffer(pb.value());
}

TEST_F(Evaluator, DrawnMeshLooksLikeTheTessellationPathWithinTheGoldenTolerance) {
    const std::uint32_t level = 16;
    const SleeveScene scene = sleeve_scene(level);
    vulkan::PatchBuffer* pb = make_patch_buffer(scene.patches);
    vulkan::Evaluator* e = make_evaluator();
    vulkan::Renderer* r = make_renderer();
    ASSERT_TRUE(pb && e && r);
    headless::Target* t = headless::create_target(device(), kW, kH).value();
    ASSERT_TRUE(headless::render(device(), *t, glm::vec4(0.93f, 0.93f, 0.96f, 1.0f), [&](VkCommandBuffer cmd) -> Status {
        Result<vulkan::DrawStats> st = vulkan::record_draw(*r, cmd, *pb, 0, scene.settings);
        return st ? Status{} : Status{st.error()};
    }));
    const headless::Image tessellated_image = headless::copy_pixels(*t);
    headless::destroy_target(device(), t);

    Output o = make_output(device(), scene.patches.size(), level);
    ASSERT_TRUE(run_evaluate(*e, *pb, level, target_of(o, false))); // barrier to the vertex input of the next submission
    const headless::Image computed = draw_evaluated(o, scene.settings, 64);
    write_for_review("compute_mesh.tessellated", tessellated_image);
    write_for_review("compute_mesh.computed", computed);
    const double fraction = differing_fraction(computed, tessellated_image);
    std::printf("  compute path vs tessellation path: %.3f%% of pixels differ (limit %.1f%%)\n", 100.0 * fraction,
                100.0 * kGoldenFraction);
    EXPECT_LE(fraction, kGoldenFraction);

    const std::filesystem::path golden = std::filesystem::path(GREGFOLD_GOLDEN_DIR) / "compute_mesh.png";
    if (std::getenv("GREGFOLD_UPDATE_GOLDENS")) {
        ASSERT_TRUE(headless::write_png(golden, computed));
        std::printf("  wrote golden %s\n", golden.string().c_str());
    } else {
        Result<headless::Image> expected = headless::read_png(golden);
        ASSERT_TRUE(expected) << expected.error().message;
        const double against_golden = differing_fraction(computed, expected.value());
        std::printf("  compute path vs golden: %.3f%% of pixels differ\n", 100.0 * against_golden);
        EXPECT_LE(against_golden, kGoldenFraction) << "images in " << GREGFOLD_TEST_OUTPUT_DIR;
    }
    destroy_output(device(), o);
    vulkan::destroy_renderer(r);
    vulkan::destroy_evaluator(e);
    vulkan::destroy_patch_buffer(pb);
}

TEST_F(Evaluator, EvaluatingThenDrawingInOneCommandBufferNeedsOnlyItsOwnBarrier) {
    // An engine's frame: the evaluation outside rendering, then the draw of
    // its mesh, in one command buffer; synchronization validation checks
    // that record_evaluate's barrier orders its writes before the vertex
    // input's reads (a missing one is a RAW hazard message, failing the test).
    const std::uint32_t level = 8;
    const SleeveScene scene = sleeve_scene(level);
    vulkan::PatchBuffer* pb = make_patch_buffer(scene.patches);
    vulkan::Evaluator* e = make_evaluator();
    ASSERT_TRUE(pb && e);
    Output o = make_output(device(), scene.patches.size(), level);
    MeshPipeline mp = make_mesh_pipeline(device().device);
    headless::Target* t = headless::create_target(device(), kW, kH).value();
    Result<vulkan::EvaluateStats> st = Error{ErrorCode::invalid_argument, "not recorded"};
    ASSERT_TRUE(headless::submit_and_wait(device(), [&](VkCommandBuffer cmd) {
        st = vulkan::record_evaluate(*e, cmd, *pb, 0, {}, level, target_of(o, false));
        headless::image_barrier(cmd, t->color, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                                VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, 0,
                                VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT);
        headless::image_barrier(cmd, t->depth, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                                VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, 0,
                                VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT,
                                VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
        headless::begin_rendering(cmd, t->color_view, t->depth_view, {kW, kH}, glm::vec4(1.0f));
        record_mesh_draw(cmd, mp, o, cel_push(scene.settings, 64));
        vkCmdEndRendering(cmd);
    }));
    ASSERT_TRUE(st) << st.error().message;
    EXPECT_EQ(st.value().patches, scene.patches.size());
    headless::destroy_target(device(), t);
    destroy_mesh_pipeline(device().device, mp);
    destroy_output(device(), o);
    vulkan::destroy_evaluator(e);
    vulkan::destroy_patch_buffer(pb);
}

// ---- Errors: named, nothing recorded, no crash.

class EvaluatorErrors : public Evaluator {
protected:
    void SetUp() override {
        Evaluator::SetUp();
        patches_ = test_patches();
        pb_ = make_patch_buffer(patches_);
        e_ = make_evaluator(16, 2);
        out_ = make_output(device(), patches_.size(), 16);
    }
    void TearDown() override {
        destroy_output(device(), out_);
        vulkan::destroy_evaluator(e_);
        vulkan::destroy_patch_buffer(pb_);
        Evaluator::TearDown();
    }
    // The error message of one record_evaluate call, or "" when it succeeded.
    std::string error_of(std::uint32_t level, const vulkan::EvaluateTarget& t, vulkan::PatchRange range = {}) {
        Result<vulkan::EvaluateStats> st = run_evaluate(*e_, *pb_, level, t, range);
        return st ? std::string() : st.error().message;
    }
    std::vector<Patch> patches_;
    vulkan::PatchBuffer* pb_ = nullptr;
    vulkan::Evaluator* e_ = nullptr;
    Output out_;
};

TEST_F(EvaluatorErrors, LevelOutsideOneToMaxLevelIsAnError) {
    EXPECT_NE(error_of(0, target_of(out_, true)).find("level 0 outside [1, 16]"), std::string::npos);
    EXPECT_NE(error_of(17, target_of(out_, true)).find("level 17 outside [1, 16]"), std::string::npos);
    EXPECT_EQ(error_of(16, target_of(out_, true)), "") << "the largest level is accepted";
}

TEST_F(EvaluatorErrors, TargetTooSmallIsAnErrorNamingTheStream) {
    vulkan::EvaluateTarget t = target_of(out_, true);
    t.normals.size -= 4;
    const std::string message = error_of(16, t);
    EXPECT_NE(message.find("target.normals holds"), std::string::npos) << message;
    EXPECT_NE(message.find("needs " + std::to_string(out_.normals.size)), std::string::npos) << message;
}

TEST_F(EvaluatorErrors, MisalignedStreamIsAnError) {
    vulkan::EvaluateTarget t = target_of(out_, true);
    t.uvs.offset = 2;
    EXPECT_NE(error_of(16, t).find("target.uvs: offset and stride must be multiples of 4"), std::string::npos);
}

TEST_F(EvaluatorErrors, RangePastTheUploadedPatchesIsAnError) {
    const std::string message = error_of(4, target_of(out_, true), {2, 3});
    EXPECT_FALSE(message.empty());
    EXPECT_NE(message.find("record_evaluate"), std::string::npos) << message;
}

TEST_F(EvaluatorErrors, MoreCallsInAFrameThanEvaluatesPerFrameIsAnError) {
    Result<vulkan::EvaluateStats> third = Error{ErrorCode::invalid_argument, ""};
    vulkan::EvaluateTarget t = target_of(out_, true);
    // The calls write the same buffers: each one's barrier orders it before the next one's writes.
    t.dst_stages |= VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT;
    t.dst_access |= VK_ACCESS_SHADER_WRITE_BIT;
    ASSERT_TRUE(headless::submit_and_wait(device(), [&](VkCommandBuffer cmd) {
        for (int call = 0; call < 3; ++call) third = vulkan::record_evaluate(*e_, cmd, *pb_, 0, {0, 1}, 2, t);
    }));
    ASSERT_FALSE(third);
    EXPECT_NE(third.error().message.find("more than evaluates_per_frame (2) calls for frame 0"), std::string::npos)
        << third.error().message;
    ASSERT_TRUE(vulkan::upload(*pb_, 2, patches_));
    Result<vulkan::EvaluateStats> next = run_evaluate(*e_, *pb_, 2, t, {0, 1}, 2);
    EXPECT_TRUE(next) << "frame 2, in the same slot, starts again: " << next.error().message;
}

TEST_F(EvaluatorErrors, CreateInfoOutOfRangeIsAnError) {
    vulkan::EvaluatorCreateInfo info;
    info.context = device().context();
    info.max_level = 0;
    Result<vulkan::Evaluator*> e = vulkan::create_evaluator(info);
    ASSERT_FALSE(e);
    EXPECT_NE(e.error().message.find("max_level 0 outside [1, 1024]"), std::string::npos) << e.error().message;
}
