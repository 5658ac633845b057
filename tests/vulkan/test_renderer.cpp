#include <cstdlib>
#include <cstring>
#include <map>
#include <random>
#include <set>

#include <gregfold/evaluate.h>
#include <gregfold/network.h>

#include "../test_util.h"
#include "capture.h"
#include "mesh_renderer.h"
#include "render_target.h"
#include "shapes.h"
#include "test_motion.frag.spv.h" // tests/glsl/motion.frag, a host material
#include "vulkan_fixture.h"

using namespace gregfold;
using test::VulkanTest;

namespace {

constexpr std::uint32_t kW = 256, kH = 256;

double patch_size(const Patch& p) {
    const Bounds b = control_bounds(p);
    return glm::length(glm::dvec3(b.max - b.min));
}

// A Gregory patch facing +z around the origin, wavy and with distinct twins.
Patch facing_patch(std::mt19937& rng, float x0 = -1.5f, float y0 = -1.5f) {
    Patch p = test::random_patch(rng, 0.0f, 0.25f);
    for (glm::vec3& q : p.points) q = glm::vec3(q.x + x0, q.y + y0, q.z);
    return p;
}

} // namespace

class Renderer : public VulkanTest {};

TEST_F(Renderer, GpuEqualsCpuAtLevels1_7_16_64) {
    std::mt19937 rng(70);
    std::vector<Patch> patches{facing_patch(rng), facing_patch(rng, 2.0f, -1.0f), facing_patch(rng, -4.0f, 0.5f)};
    patches.push_back(make_bezier_patch([&] {
        std::array<glm::vec3, 16> g;
        for (int k = 0; k < 16; ++k) g[k] = glm::vec3(float(k % 4), float(k / 4), 0.3f * float((k * 7) % 5)) - 1.5f;
        return g;
    }()));
    vulkan::Renderer* r = make_renderer();
    vulkan::PatchBuffer* pb = make_patch_buffer(patches);
    ASSERT_TRUE(r && pb);
    headless::Target* t = headless::create_target(device(), kW, kH).value();
    for (float level : {1.0f, 7.0f, 16.0f, 64.0f}) {
        const std::uint32_t per_patch = std::uint32_t((level + 1) * (level + 1));
        test::CaptureBuffer cap = test::make_capture(device(), std::uint32_t(patches.size()) * per_patch * 3);
        ASSERT_TRUE(vulkan::set_capture_buffer(*r, cap.buffer.buffer, 0, cap.buffer.size));
        vulkan::DrawSettings s;
        s.view_proj = test::view_projection({0, 0, 12}, {0, 0, 0}, 45.0f, 1.0f);
        s.width = kW;
        s.height = kH;
        s.tess_level = level;
        s.capture = true;
        ASSERT_TRUE(headless::render(device(), *t, glm::vec4(0), [&](VkCommandBuffer cmd) -> Status {
            Result<vulkan::DrawStats> st = vulkan::record_draw(*r, cmd, *pb, 0, s);
            if (!st) return st.error();
            return {};
        }));
        const std::vector<test::CapturedVertex> verts = cap.vertices();
        ASSERT_LE(cap.count(), cap.capacity) << "capture overflowed";
        std::map<std::uint32_t, std::set<std::pair<float, float>>> seen;
        double worst_pos = 0.0, worst_angle = 0.0;
        for (const test::CapturedVertex& cv : verts) {
            ASSERT_LT(cv.patch, patches.size());
            const Patch& p = patches[cv.patch];
            const SurfacePointD ref = evaluate_precise(p, cv.u, cv.v);
            worst_pos = std::max(worst_pos, glm::length(glm::dvec3(cv.position) - ref.position) / patch_size(p));
            const glm::dvec3 n(cv.normal);
            worst_angle = std::max(worst_angle, std::atan2(glm::length(glm::cross(n, ref.normal)), glm::dot(n, ref.normal)));
            seen[cv.patch].insert({cv.u, cv.v});
        }
        EXPECT_LT(worst_pos, 1e-5) << "level " << level;
        EXPECT_LT(worst_angle * 180.0 / 3.14159265358979, 0.01) << "level " << level;
        for (std::uint32_t p = 0; p < patches.size(); ++p) {
            EXPECT_EQ(seen[p].size(), per_patch) << "patch " << p << " level " << level;
            for (auto corner : {std::pair{0.0f, 0.0f}, std::pair{1.0f, 0.0f}, std::pair{0.0f, 1.0f}, std::pair{1.0f, 1.0f}}) {
                EXPECT_EQ(seen[p].count(corner), 1u) << "corner evaluated, patch " << p;
            }
        }
        std::printf("  level %2.0f: %zu vertices, max position error %.2e of patch size, max normal error %.2e deg\n",
                    level, verts.size(), worst_pos, worst_angle * 180.0 / 3.14159265358979);
        headless::destroy_buffer(device(), cap.buffer);
    }
    headless::destroy_target(device(), t);
    vulkan::destroy_patch_buffer(pb);
    vulkan::destroy_renderer(r);
}

TEST_F(Renderer, SharedEdgeGetsIdenticalVerticesWithAdaptiveLevels) {
    // Two patches sharing an edge, B reparameterised so the edge runs the
    // other way on it; seen in perspective so the two ends differ in size.
    std::mt19937 rng(71);
    Patch a = facing_patch(rng, -3.0f, -1.5f);
    Patch b = facing_patch(rng, 0.0f, -1.5f);
    for (int j = 0; j < 4; ++j) b.at(0, j) = a.at(3, j);
    b = test::reparameterize(b, {false, true, false}); // flip v: the shared edge is reversed
    PatchNetwork net{{a, b}, {}};
    net.edges = find_shared_edges(net.patches).edges;
    ASSERT_EQ(net.edges.size(), 1u);
    ASSERT_TRUE(net.edges[0].reversed);
    ASSERT_TRUE(connect_all(net));

    vulkan::Renderer* r = make_renderer();
    vulkan::PatchBuffer* pb = make_patch_buffer(net.patches);
    headless::Target* t = headless::create_target(device(), kW, kH).value();
    test::CaptureBuffer cap = test::make_capture(device(), 2 * 65 * 65 * 3);
    ASSERT_TRUE(vulkan::set_capture_buffer(*r, cap.buffer.buffer, 0, cap.buffer.size));
    vulkan::DrawSettings s;
    s.view_proj = test::view_projection({-4.0f, 3.5f, 2.5f}, {0, 0, 0}, 60.0f, 1.0f);
    s.width = kW;
    s.height = kH;
    s.tess_level = 0.0f; // adaptive
    s.pixels_per_segment = 6.0f;
    s.capture = true;
    ASSERT_TRUE(headless::render(device(), *t, glm::vec4(0), [&](VkCommandBuffer cmd) -> Status {
        Result<vulkan::DrawStats> st = vulkan::record_draw(*r, cmd, *pb, 0, s);
        return st ? Status{} : Status{st.error()};
    }));
    const SharedEdge& e = net.edges[0];
    std::vector<glm::vec3> on_a, on_b;
    std::set<float> levels_a;
    for (const test::CapturedVertex& cv : cap.vertices()) {
        const UV uv{cv.u, cv.v};
        auto on_edge = [&](Edge edge) {
            return (edge == Edge::u0 && uv.u == 0.0f) || (edge == Edge::u1 && uv.u == 1.0f) ||
                   (edge == Edge::v0 && uv.v == 0.0f) || (edge == Edge::v1 && uv.v == 1.0f);
        };
        if (cv.patch == e.a && on_edge(e.ea)) on_a.push_back(cv.position);
        if (cv.patch == e.b && on_edge(e.eb)) on_b.push_back(cv.position);
    }
    auto unique = [](std::vector<glm::vec3> v) {
        std::vector<glm::vec3> out;
        for (const glm::vec3& p : v) {
            bool dup = false;
            for (const glm::vec3& q : out) dup = dup || glm::length(p - q) < 1e-6f;
            if (!dup) out.push_back(p);
        }
        return out;
    };
    on_a = unique(on_a);
    on_b = unique(on_b);
    EXPECT_GT(on_a.size(), 3u) << "adaptive level above 2 on the shared edge";
    EXPECT_EQ(on_a.size(), on_b.size()) << "both sides tessellate the shared edge alike";
    double worst = 0.0;
    for (const glm::vec3& p : on_a) {
        double nearest = 1e9;
        for (const glm::vec3& q : on_b) nearest = std::min(nearest, double(glm::length(p - q)));
        worst = std::max(worst, nearest);
    }
    EXPECT_LT(worst, 1e-6 * patch_size(a)) << "every vertex of A's edge is one of B's";
    std::printf("  shared edge: %zu vertices each side, largest gap %.2e (patch size %.2f)\n", on_a.size(), worst,
                patch_size(a));
    headless::destroy_buffer(device(), cap.buffer);
    headless::destroy_target(device(), t);
    vulkan::destroy_patch_buffer(pb);
    vulkan::destroy_renderer(r);
}

namespace {

// Fraction of pixels that differ from the clear colour.
double coverage(const headless::Target& t) {
    std::size_t covered = 0;
    for (std::size_t i = 0; i < std::size_t(t.width) * t.height; ++i) covered += t.pixels[4 * i + 3] != 0 ? 1 : 0;
    return double(covered) / (double(t.width) * t.height);
}

} // namespace

TEST_F(Renderer, FrontFaceIsTheSideDuCrossDvPointsTo) {
    std::mt19937 rng(72);
    const Patch front = facing_patch(rng); // du x dv ~ +z, towards the camera at +z
    const Patch back = test::reparameterize(front, {false, false, true}); // swap u, v: du x dv ~ -z
    vulkan::Renderer* r = make_renderer();
    headless::Target* t = headless::create_target(device(), kW, kH).value();
    for (bool flipped : {false, true}) {
        const Patch& p = flipped ? back : front;
        ASSERT_GT(evaluate(p, 0.5f, 0.5f).normal.z * (flipped ? -1.0f : 1.0f), 0.5f);
        vulkan::PatchBuffer* pb = make_patch_buffer(std::span<const Patch>(&p, 1));
        for (bool cull : {false, true}) {
            vulkan::DrawSettings s;
            s.view_proj = test::view_projection({0, 0, 8}, {0, 0, 0}, 45.0f, 1.0f);
            s.width = kW;
            s.height = kH;
            s.cull_back_faces = cull;
            ASSERT_TRUE(headless::render(device(), *t, glm::vec4(0), [&](VkCommandBuffer cmd) -> Status {
                Result<vulkan::DrawStats> st = vulkan::record_draw(*r, cmd, *pb, 0, s);
                return st ? Status{} : Status{st.error()};
            }));
            const double cov = coverage(*t);
            if (cull && flipped) {
                EXPECT_EQ(cov, 0.0) << "a patch whose du x dv faces away is culled";
            } else {
                EXPECT_GT(cov, 0.05) << "flipped " << flipped << " cull " << cull;
            }
        }
        vulkan::destroy_patch_buffer(pb);
    }
    headless::destroy_target(device(), t);
    vulkan::destroy_renderer(r);
}

TEST_F(Renderer, HostMeshAndPatchesOccludeEachOtherInOneDepthBuffer) {
    // A flat patch at z = 0 and a host quad tilted through it: left of x = 0
    // the quad is in front, right of it the patch is.
    std::array<glm::vec3, 16> grid;
    for (int k = 0; k < 16; ++k) grid[k] = glm::vec3(-2.0f + 4.0f / 3.0f * float(k % 4), -2.0f + 4.0f / 3.0f * float(k / 4), 0.0f);
    const Patch flat = make_bezier_patch(grid);
    vulkan::Renderer* r = make_renderer();
    vulkan::PatchBuffer* pb = make_patch_buffer(std::span<const Patch>(&flat, 1));
    headless::MeshRenderer host = headless::create_mesh_renderer(device(), VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_D32_SFLOAT).value();
    const glm::vec3 n = glm::normalize(glm::vec3(1, 0, 1));
    headless::Mesh quad = headless::create_mesh(device(),
                                                {{{-2, -1, 1}, n}, {{2, -1, -1}, n}, {{2, 1, -1}, n}, {{-2, 1, 1}, n}},
                                                {0, 1, 2, 0, 2, 3})
                              .value();
    headless::Target* t = headless::create_target(device(), kW, kH).value();
    vulkan::DrawSettings s;
    s.view_proj = test::view_projection({0, 0, 6}, {0, 0, 0}, 50.0f, 1.0f);
    s.camera_position = {0, 0, 6};
    s.width = kW;
    s.height = kH;
    s.shading = vulkan::Shading::patch_id;
    ASSERT_TRUE(headless::render(device(), *t, glm::vec4(0), [&](VkCommandBuffer cmd) -> Status {
        // The host draws first, then Gregfold, then the host again: state is rebound each time.
        headless::draw_mesh(cmd, host, quad, s.view_proj, {0, 0, 1}, {0, 0, 1}, kW, kH);
        Result<vulkan::DrawStats> st = vulkan::record_draw(*r, cmd, *pb, 0, s);
        if (!st) return st.error();
        return {};
    }));
    auto pixel = [&](int x, int y) {
        const std::uint8_t* p = t->pixels + 4 * (std::size_t(y) * kW + std::size_t(x));
        return glm::ivec3(p[0], p[1], p[2]);
    };
    const glm::ivec3 left = pixel(kW / 2 - 40, kH / 2), right = pixel(kW / 2 + 40, kH / 2);
    const glm::ivec3 above = pixel(kW / 2, kH / 2 - 70); // outside the quad's band: patch only
    EXPECT_EQ(left, glm::ivec3(0, 0, 255)) << "the host quad is in front on the left";
    EXPECT_EQ(right, above) << "the patch is in front on the right";
    EXPECT_NE(right, glm::ivec3(0, 0, 255));
    headless::destroy_target(device(), t);
    headless::destroy_mesh(device(), quad);
    headless::destroy_mesh_renderer(device(), host);
    vulkan::destroy_patch_buffer(pb);
    vulkan::destroy_renderer(r);
}

TEST_F(Renderer, ManyPatchesAtLevel64AreSplitIntoSafeDraws) {
    // Lavapipe (Mesa 22.3) breaks when one draw's chunk of 204 patches makes
    // more than 65535 vertices. 300 patches at level 64 must come out the
    // same as drawn one patch per draw.
    std::vector<Patch> patches;
    for (int i = 0; i < 300; ++i) {
        std::array<glm::vec3, 16> g;
        const float x0 = float(i % 20) - 10.0f, y0 = float(i / 20) - 7.5f;
        for (int k = 0; k < 16; ++k) {
            g[k] = glm::vec3(x0 + 0.9f / 3.0f * float(k % 4), y0 + 0.9f / 3.0f * float(k / 4),
                             0.2f * std::sin(float(k + i)));
        }
        patches.push_back(make_bezier_patch(g));
    }
    vulkan::Renderer* split = make_renderer(0); // automatic: llvmpipe's rule (see AutomaticSplitOnLlvmpipe...)
    vulkan::Renderer* single = make_renderer(65 * 65); // exactly one patch per draw at level 64
    if (vulkan::split_rule(*split).driver_id == VK_DRIVER_ID_MESA_LLVMPIPE) {
        EXPECT_EQ(vulkan::patches_per_draw(*split, 64.0f), 15u);
    }
    EXPECT_EQ(vulkan::patches_per_draw(*single, 64.0f), 1u);
    vulkan::PatchBuffer* pb = make_patch_buffer(patches);
    headless::Target* t = headless::create_target(device(), kW, kH).value();
    vulkan::DrawSettings s;
    s.view_proj = test::view_projection({0, 0, 22}, {0, 0, 0}, 45.0f, 1.0f);
    s.width = kW;
    s.height = kH;
    s.tess_level = 64.0f;
    s.shading = vulkan::Shading::patch_id;
    std::vector<headless::Image> images;
    for (vulkan::Renderer* r : {split, single}) {
        vulkan::DrawStats stats;
        ASSERT_TRUE(headless::render(device(), *t, glm::vec4(0), [&](VkCommandBuffer cmd) -> Status {
            Result<vulkan::DrawStats> st = vulkan::record_draw(*r, cmd, *pb, 0, s);
            if (!st) return st.error();
            stats = st.value();
            return {};
        }));
        EXPECT_EQ(stats.patches, 300u);
        images.push_back(headless::copy_pixels(*t));
    }
    EXPECT_EQ(images[0].rgba, images[1].rgba) << "split draws render exactly like one patch per draw";
    if (std::getenv("GREGFOLD_SHOW_UNSPLIT")) {
        // Diagnostic: the same frame in one unsplit draw, to see the driver fault.
        vulkan::Renderer* unsplit = make_renderer(1u << 30);
        ASSERT_TRUE(headless::render(device(), *t, glm::vec4(0), [&](VkCommandBuffer cmd) -> Status {
            Result<vulkan::DrawStats> st = vulkan::record_draw(*unsplit, cmd, *pb, 0, s);
            return st ? Status{} : Status{st.error()};
        }));
        const headless::Image img = headless::copy_pixels(*t);
        std::size_t diff = 0;
        for (std::size_t i = 0; i < img.rgba.size(); ++i) diff += img.rgba[i] != images[0].rgba[i] ? 1 : 0;
        std::printf("  unsplit draw: %zu of %zu bytes differ from the split draws\n", diff, img.rgba.size());
        vulkan::destroy_renderer(unsplit);
    }
    headless::destroy_target(device(), t);
    vulkan::destroy_patch_buffer(pb);
    vulkan::destroy_renderer(split);
    vulkan::destroy_renderer(single);
}

// The driver a fake vkGetPhysicalDeviceProperties2 reports, for the
// automatic split rule on a driver other than the one the tests run on.
namespace {

VkDriverId g_reported_driver = VK_DRIVER_ID_NVIDIA_PROPRIETARY;

VKAPI_ATTR void VKAPI_CALL reporting_properties2(VkPhysicalDevice pd, VkPhysicalDeviceProperties2* props) {
    vkGetPhysicalDeviceProperties2(pd, props);
    for (auto* s = static_cast<VkBaseOutStructure*>(props->pNext); s; s = s->pNext) {
        if (s->sType == VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES) {
            reinterpret_cast<VkPhysicalDeviceDriverProperties*>(s)->driverID = g_reported_driver;
        }
    }
}

PFN_vkVoidFunction VKAPI_PTR reporting_get_instance_proc_addr(VkInstance instance, const char* name) {
    if (std::string(name) == "vkGetPhysicalDeviceProperties2") return reinterpret_cast<PFN_vkVoidFunction>(reporting_properties2);
    return vkGetInstanceProcAddr(instance, name);
}

// 30 small patches in a row, facing the camera.
std::vector<Patch> row_of_patches() {
    std::vector<Patch> patches;
    for (int i = 0; i < 30; ++i) {
        std::array<glm::vec3, 16> g;
        for (int k = 0; k < 16; ++k) g[k] = glm::vec3(0.3f * float(i) - 4.5f + 0.09f * float(k % 4), 0.09f * float(k / 4), 0.0f);
        patches.push_back(make_bezier_patch(g));
    }
    return patches;
}

} // namespace

TEST_F(Renderer, AutomaticSplitOnLlvmpipeIs65535VerticesPerDraw) {
    vulkan::Renderer* r = make_renderer(0);
    ASSERT_NE(r, nullptr);
    const vulkan::SplitRule rule = vulkan::split_rule(*r);
    if (rule.driver_id != VK_DRIVER_ID_MESA_LLVMPIPE) {
        vulkan::destroy_renderer(r);
        GTEST_SKIP() << "not lavapipe: " << device().name;
    }
    EXPECT_TRUE(rule.automatic);
    EXPECT_EQ(rule.max_vertices_per_draw, 65535u);
    EXPECT_EQ(vulkan::patches_per_draw(*r, 64.0f), 15u); // 65535 / 65^2
    vulkan::destroy_renderer(r);
}

TEST_F(Renderer, AutomaticSplitDoesNotSplitOnOtherDrivers) {
    vulkan::RendererCreateInfo info;
    info.context = device().context();
    info.context.get_instance_proc_addr = reporting_get_instance_proc_addr;
    info.features = device().features;
    info.color_format = VK_FORMAT_R8G8B8A8_UNORM;
    for (VkDriverId driver : {VK_DRIVER_ID_NVIDIA_PROPRIETARY, VK_DRIVER_ID_AMD_PROPRIETARY, VK_DRIVER_ID_MESA_RADV,
                              VK_DRIVER_ID_INTEL_OPEN_SOURCE_MESA}) {
        g_reported_driver = driver;
        Result<vulkan::Renderer*> r = vulkan::create_renderer(info);
        ASSERT_TRUE(r) << r.error().message;
        const vulkan::SplitRule rule = vulkan::split_rule(*r.value());
        EXPECT_EQ(rule.driver_id, driver);
        EXPECT_TRUE(rule.automatic);
        EXPECT_EQ(rule.max_vertices_per_draw, vulkan::kUnsplitDraws) << "driver " << driver;
        EXPECT_EQ(vulkan::patches_per_draw(*r.value(), 64.0f), vulkan::kUnsplitDraws);
        vulkan::destroy_renderer(r.value());
    }
}

TEST_F(Renderer, AnExplicitMaxVerticesPerDrawOverridesTheDriversRule) {
    // 30 patches at level 16 (289 vertices each, 8670 in all: safe on
    // lavapipe unsplit): kUnsplitDraws draws them at once, 2890 vertices in
    // threes (10 patches a draw), whatever the driver.
    vulkan::Renderer* unsplit = make_renderer(vulkan::kUnsplitDraws);
    vulkan::Renderer* tens = make_renderer(10 * 17 * 17);
    ASSERT_TRUE(unsplit && tens);
    EXPECT_FALSE(vulkan::split_rule(*unsplit).automatic);
    EXPECT_EQ(vulkan::split_rule(*unsplit).max_vertices_per_draw, vulkan::kUnsplitDraws);
    EXPECT_EQ(vulkan::split_rule(*tens).max_vertices_per_draw, 2890u);
    vulkan::PatchBuffer* pb = make_patch_buffer(row_of_patches());
    headless::Target* t = headless::create_target(device(), 64, 64).value();
    vulkan::DrawSettings s;
    s.view_proj = test::view_projection({0, 0, 8}, {0, 0, 0}, 45.0f, 1.0f);
    s.width = s.height = 64;
    s.tess_level = 16.0f;
    std::vector<std::uint32_t> draw_calls;
    for (vulkan::Renderer* r : {unsplit, tens}) {
        ASSERT_TRUE(headless::render(device(), *t, glm::vec4(0), [&](VkCommandBuffer cmd) -> Status {
            Result<vulkan::DrawStats> st = vulkan::record_draw(*r, cmd, *pb, 0, s);
            if (!st) return st.error();
            draw_calls.push_back(st.value().draw_calls);
            return {};
        }));
    }
    EXPECT_EQ(draw_calls, (std::vector<std::uint32_t>{1u, 3u}));
    headless::destroy_target(device(), t);
    vulkan::destroy_patch_buffer(pb);
    vulkan::destroy_renderer(unsplit);
    vulkan::destroy_renderer(tens);
}

TEST_F(Renderer, EachFrameInFlightKeepsItsOwnUpload) {
    std::mt19937 rng(73);
    const std::vector<Patch> one{facing_patch(rng)};
    const std::vector<Patch> three{facing_patch(rng, -4, -1), facing_patch(rng, -1.5f, -1), facing_patch(rng, 1, -1)};
    Result<vulkan::PatchBuffer*> pbr = vulkan::create_patch_buffer(device().context(), {8, 2});
    ASSERT_TRUE(pbr);
    vulkan::PatchBuffer* pb = pbr.value();
    ASSERT_TRUE(vulkan::upload(*pb, 0, one));
    ASSERT_TRUE(vulkan::upload(*pb, 1, three));
    const vulkan::UploadStats st = vulkan::upload_stats(*pb);
    EXPECT_EQ(st.bytes_last_upload, 3u * 240u);
    EXPECT_EQ(st.bytes_total, 4u * 240u);
    vulkan::Renderer* r = make_renderer();
    headless::Target* t = headless::create_target(device(), kW, kH).value();
    auto draw_frame = [&](std::uint64_t frame) {
        vulkan::DrawStats stats;
        vulkan::DrawSettings s;
        s.view_proj = test::view_projection({0, 0, 12}, {0, 0, 0}, 45.0f, 1.0f);
        s.width = kW;
        s.height = kH;
        EXPECT_TRUE(headless::render(device(), *t, glm::vec4(0), [&](VkCommandBuffer cmd) -> Status {
            Result<vulkan::DrawStats> res = vulkan::record_draw(*r, cmd, *pb, frame, s);
            if (!res) return res.error();
            stats = res.value();
            return {};
        }));
        return stats.patches;
    };
    EXPECT_EQ(draw_frame(0), 1u);
    EXPECT_EQ(draw_frame(1), 3u);
    ASSERT_TRUE(vulkan::upload(*pb, 2, one)); // a frame draws only what was uploaded for it (patch_buffer.h)
    EXPECT_EQ(draw_frame(2), 1u) << "frame 2 reuses frame 0's region";
    EXPECT_FALSE(vulkan::upload(*pb, 0, std::vector<Patch>(9))) << "over capacity";
    headless::destroy_target(device(), t);
    vulkan::destroy_renderer(r);
    vulkan::destroy_patch_buffer(pb);
}

TEST_F(Renderer, BadSettingsAreErrorsNotCrashes) {
    std::mt19937 rng(74);
    const std::vector<Patch> one{facing_patch(rng)};
    vulkan::Renderer* r = make_renderer();
    vulkan::PatchBuffer* pb = make_patch_buffer(one);
    headless::Target* t = headless::create_target(device(), kW, kH).value();
    auto draw_error = [&](vulkan::DrawSettings s, std::uint64_t frame) {
        std::string message;
        EXPECT_TRUE(headless::render(device(), *t, glm::vec4(0), [&](VkCommandBuffer cmd) -> Status {
            Result<vulkan::DrawStats> res = vulkan::record_draw(*r, cmd, *pb, frame, s);
            if (!res) message = res.error().message;
            return {};
        }));
        return message;
    };
    vulkan::DrawSettings ok;
    ok.width = kW;
    ok.height = kH;
    vulkan::DrawSettings s = ok;
    s.tess_level = 65.0f;
    EXPECT_NE(draw_error(s, 0).find("tess_level"), std::string::npos);
    s = ok;
    s.width = 0;
    EXPECT_NE(draw_error(s, 0).find("width"), std::string::npos);
    EXPECT_NE(draw_error(ok, 1).find("nothing uploaded"), std::string::npos);
    s = ok;
    s.capture = true;
    EXPECT_NE(draw_error(s, 0).find("capture"), std::string::npos) << "no capture buffer set";
    vulkan::RendererCreateInfo bad;
    EXPECT_FALSE(vulkan::create_renderer(bad));
    EXPECT_FALSE(vulkan::create_patch_buffer(device().context(), {0, 2}));
    EXPECT_FALSE(vulkan::create_patch_buffer(device().context(), {4, 9}));
    headless::destroy_target(device(), t);
    vulkan::destroy_patch_buffer(pb);
    vulkan::destroy_renderer(r);
}

TEST_F(Renderer, ValidationLayerIsLive) {
    // Proves the fixture would see a validation error: anisotropic filtering
    // without the samplerAnisotropy feature enabled is invalid usage.
    VkSamplerCreateInfo si{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    si.anisotropyEnable = VK_TRUE;
    si.maxAnisotropy = 4.0f;
    VkSampler sampler = VK_NULL_HANDLE;
    vkCreateSampler(device().device, &si, nullptr, &sampler);
    if (sampler) vkDestroySampler(device().device, sampler, nullptr);
    EXPECT_FALSE(device().messages.empty()) << "the validation layer reported nothing";
    device().messages.clear();
}

TEST_F(Renderer, DrawsInsideAHostRenderPassLikeWithDynamicRendering) {
    // The host's own VkRenderPass and framebuffer instead of dynamic rendering.
    std::mt19937 rng(75);
    const std::vector<Patch> patches{facing_patch(rng)};
    headless::Target* t = headless::create_target(device(), kW, kH).value();
    VkAttachmentDescription att[2] = {};
    att[0].format = t->color_format;
    att[0].samples = VK_SAMPLE_COUNT_1_BIT;
    att[0].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    att[0].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    att[0].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    att[0].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    att[0].initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    att[0].finalLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    att[1] = att[0];
    att[1].format = t->depth_format;
    att[1].storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    att[1].finalLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
    const VkAttachmentReference color_ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    const VkAttachmentReference depth_ref{1, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
    VkSubpassDescription sub{};
    sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    sub.colorAttachmentCount = 1;
    sub.pColorAttachments = &color_ref;
    sub.pDepthStencilAttachment = &depth_ref;
    VkSubpassDependency deps[2] = {};
    deps[0].srcSubpass = VK_SUBPASS_EXTERNAL;
    deps[0].dstSubpass = 0;
    deps[0].srcStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
    deps[0].srcAccessMask = VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
    deps[0].dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT;
    deps[0].dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT |
                            VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT;
    deps[1].srcSubpass = 0;
    deps[1].dstSubpass = VK_SUBPASS_EXTERNAL;
    deps[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    deps[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    deps[1].dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
    deps[1].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
    VkRenderPassCreateInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
    rp.attachmentCount = 2;
    rp.pAttachments = att;
    rp.subpassCount = 1;
    rp.pSubpasses = &sub;
    rp.dependencyCount = 2;
    rp.pDependencies = deps;
    VkRenderPass pass = VK_NULL_HANDLE;
    ASSERT_EQ(vkCreateRenderPass(device().device, &rp, nullptr, &pass), VK_SUCCESS);
    const VkImageView views[2] = {t->color_view, t->depth_view};
    VkFramebufferCreateInfo fi{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
    fi.renderPass = pass;
    fi.attachmentCount = 2;
    fi.pAttachments = views;
    fi.width = kW;
    fi.height = kH;
    fi.layers = 1;
    VkFramebuffer fb = VK_NULL_HANDLE;
    ASSERT_EQ(vkCreateFramebuffer(device().device, &fi, nullptr, &fb), VK_SUCCESS);

    vulkan::RendererCreateInfo info;
    info.context = device().context();
    info.features = device().features;
    info.render_pass = pass;
    info.subpass = 0;
    Result<vulkan::Renderer*> in_pass = vulkan::create_renderer(info);
    ASSERT_TRUE(in_pass) << in_pass.error().message;
    vulkan::Renderer* dynamic = make_renderer();
    vulkan::PatchBuffer* pb = make_patch_buffer(patches);
    vulkan::DrawSettings s;
    s.view_proj = test::view_projection({1, -2, 7}, {0, 0, 0}, 45.0f, 1.0f);
    s.width = kW;
    s.height = kH;

    ASSERT_TRUE(headless::render(device(), *t, glm::vec4(0), [&](VkCommandBuffer cmd) -> Status {
        Result<vulkan::DrawStats> st = vulkan::record_draw(*dynamic, cmd, *pb, 0, s);
        return st ? Status{} : Status{st.error()};
    }));
    const headless::Image with_dynamic = headless::copy_pixels(*t);

    Status drawn;
    ASSERT_TRUE(headless::submit_and_wait(device(), [&](VkCommandBuffer cmd) {
        VkClearValue clears[2] = {};
        clears[1].depthStencil = {1.0f, 0};
        VkRenderPassBeginInfo bi{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
        bi.renderPass = pass;
        bi.framebuffer = fb;
        bi.renderArea = {{0, 0}, {kW, kH}};
        bi.clearValueCount = 2;
        bi.pClearValues = clears;
        vkCmdBeginRenderPass(cmd, &bi, VK_SUBPASS_CONTENTS_INLINE);
        Result<vulkan::DrawStats> st = vulkan::record_draw(*in_pass.value(), cmd, *pb, 0, s);
        if (!st) drawn = st.error();
        vkCmdEndRenderPass(cmd);
        VkBufferImageCopy region{};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {kW, kH, 1};
        vkCmdCopyImageToBuffer(cmd, t->color, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, t->readback, 1, &region);
        VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
        mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
        mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
        vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0, nullptr);
    }));
    ASSERT_TRUE(drawn) << drawn.error().message;
    const headless::Image with_pass = headless::copy_pixels(*t);
    EXPECT_GT(coverage(*t), 0.05);
    EXPECT_EQ(with_pass.rgba, with_dynamic.rgba) << "same picture inside the host's render pass";

    vulkan::destroy_patch_buffer(pb);
    vulkan::destroy_renderer(dynamic);
    vulkan::destroy_renderer(in_pass.value());
    vkDestroyFramebuffer(device().device, fb, nullptr);
    vkDestroyRenderPass(device().device, pass, nullptr);
    headless::destroy_target(device(), t);
}

TEST_F(Renderer, TwoRenderersAndBuffersLiveSideBySide) {
    std::mt19937 rng(76);
    const std::vector<Patch> left{facing_patch(rng, -4.0f, -1.5f)}, right{facing_patch(rng, 1.0f, -1.5f)};
    vulkan::Renderer* r1 = make_renderer();
    vulkan::Renderer* r2 = make_renderer();
    vulkan::PatchBuffer* b1 = make_patch_buffer(left);
    vulkan::PatchBuffer* b2 = make_patch_buffer(right);
    headless::Target* t = headless::create_target(device(), kW, kH).value();
    vulkan::DrawSettings s;
    s.view_proj = test::view_projection({0, 0, 12}, {0, 0, 0}, 45.0f, 1.0f);
    s.width = kW;
    s.height = kH;
    s.shading = vulkan::Shading::patch_id;
    ASSERT_TRUE(headless::render(device(), *t, glm::vec4(0), [&](VkCommandBuffer cmd) -> Status {
        if (Result<vulkan::DrawStats> a = vulkan::record_draw(*r1, cmd, *b1, 0, s); !a) return a.error();
        vulkan::DrawSettings s2 = s;
        s2.shading = vulkan::Shading::uv;
        if (Result<vulkan::DrawStats> b = vulkan::record_draw(*r2, cmd, *b2, 0, s2); !b) return b.error();
        return {};
    }));
    auto covered = [&](int x0, int x1) {
        int n = 0;
        for (int y = 0; y < int(kH); ++y) {
            for (int x = x0; x < x1; ++x) n += t->pixels[4 * (std::size_t(y) * kW + std::size_t(x)) + 3] != 0;
        }
        return n;
    };
    EXPECT_GT(covered(0, kW / 2 - 10), 1000);
    EXPECT_GT(covered(kW / 2 + 10, kW), 1000);
    headless::destroy_target(device(), t);
    vulkan::destroy_patch_buffer(b1);
    vulkan::destroy_patch_buffer(b2);
    vulkan::destroy_renderer(r1);
    vulkan::destroy_renderer(r2);
}

// Non-finite control points (gregfold/vulkan/patch_buffer.h): skipped by
// upload(), drawn by nothing, and no NaN in a tessellation level.
#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

namespace {

// Five patches side by side, the middle three each with a non-finite control
// point: NaN on a boundary corner, +infinity in an interior twin, -infinity
// on the v = 1 boundary. The origin, where upload() collapses them, is left
// uncovered so a stray cage line there would show.
std::vector<Patch> patches_with_non_finite_points(std::mt19937& rng) {
    std::vector<Patch> p{facing_patch(rng, -4.5f, -4.0f), facing_patch(rng, -1.5f, -4.0f), facing_patch(rng, 1.5f, -4.0f),
                         facing_patch(rng, -4.5f, 1.0f), facing_patch(rng, 1.5f, 1.0f)};
    p[1].points[0].x = std::numeric_limits<float>::quiet_NaN();
    p[2].at(1, 1, 1).y = std::numeric_limits<float>::infinity();
    p[3].at(2, 3).z = -std::numeric_limits<float>::infinity();
    return p;
}

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// A captured vertex as (patch, u, v, position), sortable, to compare captures.
using VertexKey = std::tuple<std::uint32_t, float, float, float, float, float>;

} // namespace

TEST_F(Renderer, UploadSkipsNonFinitePatchesAndReportsThem) {
    std::mt19937 rng(77);
    const std::vector<Patch> patches = patches_with_non_finite_points(rng);
    Result<vulkan::PatchBuffer*> pbr = vulkan::create_patch_buffer(device().context(), {8, 2});
    ASSERT_TRUE(pbr);
    vulkan::PatchBuffer* pb = pbr.value();
    ASSERT_TRUE(vulkan::upload(*pb, 0, patches)) << "non-finite patches are skipped, not an error";
    vulkan::UploadStats st = vulkan::upload_stats(*pb);
    EXPECT_EQ(st.patches, 5u) << "skipped patches keep their ids";
    EXPECT_EQ(st.non_finite_patches, 3u);
    EXPECT_EQ(st.first_non_finite_patch, 1u);
    EXPECT_EQ(st.bytes_last_upload, 5u * 240u);
    const std::vector<Patch> clean{patches[0], patches[4]};
    ASSERT_TRUE(vulkan::upload(*pb, 1, clean));
    st = vulkan::upload_stats(*pb);
    EXPECT_EQ(st.non_finite_patches, 0u) << "the report is the latest upload's";
    EXPECT_EQ(st.first_non_finite_patch, vulkan::kNoPatch);
    std::vector<Patch> all_bad(3, patches[2]);
    ASSERT_TRUE(vulkan::upload(*pb, 0, all_bad));
    EXPECT_EQ(vulkan::upload_stats(*pb).non_finite_patches, 3u);
    EXPECT_EQ(vulkan::upload_stats(*pb).first_non_finite_patch, 0u);
    vulkan::destroy_patch_buffer(pb);
}

TEST_F(Renderer, NonFinitePatchesDrawNothingAtFixedAndAdaptiveLevelsCageIncluded) {
    // The five patches, two of them finite, drawn with the cage, wireframe
    // and ink lines on and the vertices captured, must come out exactly as
    // the two finite patches alone: same picture, same vertices (ids kept).
    std::mt19937 rng(78);
    const std::vector<Patch> patches = patches_with_non_finite_points(rng);
    const std::vector<Patch> finite_only{patches[0], patches[4]};
    const std::uint32_t id_of_finite[2] = {0, 4};
    vulkan::Renderer* r = make_renderer();
    vulkan::PatchBuffer* mixed = make_patch_buffer(patches);
    vulkan::PatchBuffer* clean = make_patch_buffer(finite_only);
    ASSERT_TRUE(r && mixed && clean);
    EXPECT_EQ(vulkan::upload_stats(*mixed).non_finite_patches, 3u);
    headless::Target* t = headless::create_target(device(), kW, kH).value();
    test::CaptureBuffer cap = test::make_capture(device(), 5 * 65 * 65 * 3);
    ASSERT_TRUE(vulkan::set_capture_buffer(*r, cap.buffer.buffer, 0, cap.buffer.size));
    for (float level : {8.0f, 0.0f}) { // fixed, adaptive
        vulkan::DrawSettings s;
        s.view_proj = test::view_projection({0, 0, 12}, {0, 0, 0}, 45.0f, 1.0f);
        s.width = kW;
        s.height = kH;
        s.tess_level = level;
        s.cage = true;
        s.outline = true;
        s.wireframe = device().features.fill_mode_non_solid;
        s.capture = true;
        std::vector<headless::Image> images;
        std::vector<std::vector<VertexKey>> captures;
        for (vulkan::PatchBuffer* pb : {mixed, clean}) {
            cap.reset();
            ASSERT_TRUE(headless::render(device(), *t, glm::vec4(0), [&](VkCommandBuffer cmd) -> Status {
                Result<vulkan::DrawStats> st = vulkan::record_draw(*r, cmd, *pb, 0, s);
                return st ? Status{} : Status{st.error()};
            }));
            images.push_back(headless::copy_pixels(*t));
            ASSERT_LE(cap.count(), cap.capacity) << "capture overflowed";
            std::vector<VertexKey> keys;
            for (const test::CapturedVertex& cv : cap.vertices()) {
                EXPECT_TRUE(finite(cv.position) && finite(cv.normal) && std::isfinite(cv.u) && std::isfinite(cv.v))
                    << "non-finite vertex of patch " << cv.patch << " at level " << level;
                const std::uint32_t id = pb == clean ? id_of_finite[std::min<std::uint32_t>(cv.patch, 1)] : cv.patch;
                keys.emplace_back(id, cv.u, cv.v, cv.position.x, cv.position.y, cv.position.z);
            }
            std::sort(keys.begin(), keys.end());
            captures.push_back(std::move(keys));
        }
        EXPECT_GT(coverage(*t), 0.05) << "the finite patches are drawn";
        EXPECT_EQ(images[0].rgba, images[1].rgba) << "level " << level << ": the non-finite patches left a mark";
        EXPECT_EQ(captures[0], captures[1]) << "level " << level << ": the same vertices, under the same ids";
        std::set<std::uint32_t> ids;
        for (const VertexKey& k : captures[0]) ids.insert(std::get<0>(k));
        EXPECT_EQ(ids, (std::set<std::uint32_t>{0, 4})) << "only patches 0 and 4 are evaluated";
        if (level > 0.0f) {
            EXPECT_EQ(captures[0].size(), 2u * 81u) << "level 8: 81 vertices a patch";
        }
        std::printf("  level %s: %zu vertices captured, all finite, from patches 0 and 4 only\n",
                    level > 0.0f ? "8" : "adaptive", captures[0].size());
    }
    headless::destroy_buffer(device(), cap.buffer);
    headless::destroy_target(device(), t);
    vulkan::destroy_patch_buffer(mixed);
    vulkan::destroy_patch_buffer(clean);
    vulkan::destroy_renderer(r);
}

TEST_F(Renderer, AnUploadOfOnlyNonFinitePatchesDrawsNothing) {
    std::mt19937 rng(79);
    std::vector<Patch> patches(3, facing_patch(rng, -1.5f, -1.5f));
    for (glm::vec3& q : patches[0].points) q = glm::vec3(std::numeric_limits<float>::quiet_NaN());
    patches[1].points[19] = glm::vec3(std::numeric_limits<float>::infinity());
    patches[2].points[3].x = -std::numeric_limits<float>::infinity();
    vulkan::Renderer* r = make_renderer();
    vulkan::PatchBuffer* pb = make_patch_buffer(patches);
    ASSERT_TRUE(r && pb);
    EXPECT_EQ(vulkan::upload_stats(*pb).non_finite_patches, 3u);
    headless::Target* t = headless::create_target(device(), kW, kH).value();
    for (float level : {1.0f, 64.0f, 0.0f}) {
        vulkan::DrawSettings s;
        s.view_proj = test::view_projection({0.5f, -1.0f, 6}, {0, 0, 0}, 50.0f, 1.0f);
        s.width = kW;
        s.height = kH;
        s.tess_level = level;
        s.cage = true;
        s.outline = true;
        s.wireframe = device().features.fill_mode_non_solid;
        ASSERT_TRUE(headless::render(device(), *t, glm::vec4(0), [&](VkCommandBuffer cmd) -> Status {
            Result<vulkan::DrawStats> st = vulkan::record_draw(*r, cmd, *pb, 0, s);
            return st ? Status{} : Status{st.error()};
        }));
        EXPECT_EQ(coverage(*t), 0.0) << "level " << level << ": nothing of a non-finite patch, cage included, is drawn";
    }
    headless::destroy_target(device(), t);
    vulkan::destroy_patch_buffer(pb);
    vulkan::destroy_renderer(r);
}

TEST_F(Renderer, AdaptiveLevelIsTheLargestWhereAnEdgeProjectsToNoFiniteLength) {
    // Finite control points whose projection is not: two points of the u = 0
    // boundary just in front of the eye and far to the side project to an
    // infinite x each, and their difference to NaN. That edge gets the largest
    // level (shaders/gregory.tesc) instead of clamp(NaN), which GLSL leaves undefined.
    std::mt19937 rng(80);
    Patch p = facing_patch(rng, -1.5f, -1.5f);
    const float near_eye = 12.0f - 2e-6f; // the eye is at z = 12; clip w is about 2e-6 there
    p.at(0, 0) = glm::vec3(1e31f, -1.0f, near_eye);
    p.at(0, 1) = glm::vec3(1e31f, 0.0f, near_eye);
    vulkan::Renderer* r = make_renderer();
    vulkan::PatchBuffer* pb = make_patch_buffer(std::span<const Patch>(&p, 1));
    ASSERT_TRUE(r && pb);
    EXPECT_EQ(vulkan::upload_stats(*pb).non_finite_patches, 0u) << "the points themselves are finite";
    headless::Target* t = headless::create_target(device(), kW, kH).value();
    test::CaptureBuffer cap = test::make_capture(device(), 65 * 65 * 3);
    ASSERT_TRUE(vulkan::set_capture_buffer(*r, cap.buffer.buffer, 0, cap.buffer.size));
    vulkan::DrawSettings s;
    s.view_proj = test::view_projection({0, 0, 12}, {0, 0, 0}, 45.0f, 1.0f);
    s.width = kW;
    s.height = kH;
    s.tess_level = 0.0f;
    s.cage = true;
    s.capture = true;
    ASSERT_TRUE(headless::render(device(), *t, glm::vec4(0), [&](VkCommandBuffer cmd) -> Status {
        Result<vulkan::DrawStats> st = vulkan::record_draw(*r, cmd, *pb, 0, s);
        return st ? Status{} : Status{st.error()};
    }));
    ASSERT_LE(cap.count(), cap.capacity) << "capture overflowed";
    std::set<float> on_u0, on_u1;
    for (const test::CapturedVertex& cv : cap.vertices()) {
        EXPECT_TRUE(finite(cv.position)) << "u " << cv.u << " v " << cv.v;
        if (cv.u == 0.0f) on_u0.insert(cv.v);
        if (cv.u == 1.0f) on_u1.insert(cv.v);
    }
    EXPECT_EQ(on_u0.size(), 65u) << "level 64 on the edge whose projected length is NaN";
    EXPECT_GE(on_u1.size(), 2u);
    EXPECT_LT(on_u1.size(), 65u) << "the other edges keep their adaptive levels";
    std::printf("  u = 0 edge: %zu vertices (level %zu); u = 1 edge: %zu\n", on_u0.size(), on_u0.size() - 1, on_u1.size());
    headless::destroy_buffer(device(), cap.buffer);
    headless::destroy_target(device(), t);
    vulkan::destroy_patch_buffer(pb);
    vulkan::destroy_renderer(r);
}

// ---- The pipeline state a host engine sets (issue 12, items 3 and 4):
// sample count, depth-stencil format, depth compare and write, and whose
// viewport a draw uses; and the wireframe's fade at dense levels.
#include <array>

namespace pipeline_state {

constexpr std::uint32_t kW = 192, kH = 192;

// A flat 4 x 4 square at depth z facing +z (du x dv = +z).
Patch flat_square(float z, float half = 2.0f) {
    std::array<glm::vec3, 16> grid;
    for (int k = 0; k < 16; ++k) {
        grid[std::size_t(k)] = glm::vec3(-half + 2.0f * half / 3.0f * float(k % 4), -half + 2.0f * half / 3.0f * float(k / 4), z);
    }
    return make_bezier_patch(grid);
}

vulkan::DrawSettings front_view() {
    vulkan::DrawSettings s;
    s.view_proj = test::view_projection({0, 0, 8}, {0, 0, 0}, 45.0f, 1.0f);
    s.camera_position = {0, 0, 8};
    s.light_direction = {0, 0, 1};
    s.width = kW;
    s.height = kH;
    s.tess_level = 4.0f;
    return s;
}

glm::ivec3 pixel(const headless::Target& t, std::uint32_t x, std::uint32_t y) {
    const std::uint8_t* p = t.pixels + 4 * (std::size_t(y) * t.width + x);
    return {p[0], p[1], p[2]};
}

// Reverse-Z: depth 1 at the near plane, 0 at the far one (z' = w - z).
glm::mat4 reversed_depth(const glm::mat4& view_proj) {
    glm::mat4 flip(1.0f);
    flip[2][2] = -1.0f;
    flip[3][2] = 1.0f;
    return flip * view_proj;
}

class PipelineState : public test::VulkanTest {
protected:
    vulkan::Renderer* renderer_for(const headless::Target& t, VkCompareOp compare = VK_COMPARE_OP_LESS_OR_EQUAL,
                                   bool depth_write = true) {
        vulkan::RendererCreateInfo info;
        info.context = device().context();
        info.features = device().features;
        info.color_format = t.color_format;
        info.depth_format = t.depth_format;
        info.stencil_format = headless::has_stencil(t.depth_format) ? t.depth_format : VK_FORMAT_UNDEFINED;
        info.samples = t.samples;
        info.depth_compare_op = compare;
        info.depth_write = depth_write;
        Result<vulkan::Renderer*> r = vulkan::create_renderer(info);
        EXPECT_TRUE(r) << r.error().message;
        return r ? r.value() : nullptr;
    }
    // Draws `patches` one record_draw each (base colours in turn) into t.
    void draw(headless::Target& t, const vulkan::Renderer& r, std::span<const Patch> patches,
              std::span<const vulkan::DrawSettings> settings) {
        vulkan::PatchBuffer* pb = make_patch_buffer(patches);
        ASSERT_TRUE(headless::render(device(), t, glm::vec4(1.0f), [&](VkCommandBuffer cmd) -> Status {
            for (const vulkan::DrawSettings& s : settings) {
                Result<vulkan::DrawStats> st = vulkan::record_draw(r, cmd, *pb, 0, s);
                if (!st) return st.error();
            }
            return {};
        }));
        vulkan::destroy_patch_buffer(pb);
    }
};

// Edge pixels of a 4x target are blends of the surface and the background;
// a 1x target has only the colours it drew.
TEST_F(PipelineState, FourSamplesResolveIntoBlendedEdgePixels) {
    Patch tilted = flat_square(0.0f);
    for (glm::vec3& q : tilted.points) q = glm::vec3(0.8f * q.x + 0.5f * q.y, 0.8f * q.y - 0.5f * q.x, q.z);
    std::map<std::uint32_t, int> blends; // samples -> pixels neither the background nor the square's colour
    for (VkSampleCountFlagBits samples : {VK_SAMPLE_COUNT_1_BIT, VK_SAMPLE_COUNT_4_BIT}) {
        headless::Target* t = headless::create_target(device(), kW, kH, samples).value();
        vulkan::Renderer* r = renderer_for(*t);
        vulkan::DrawSettings s = front_view();
        s.shading = vulkan::Shading::patch_id; // one flat colour
        draw(*t, *r, std::span<const Patch>(&tilted, 1), std::span<const vulkan::DrawSettings>(&s, 1));
        std::map<std::uint32_t, int> count;
        for (std::uint32_t y = 0; y < kH; ++y) {
            for (std::uint32_t x = 0; x < kW; ++x) {
                const glm::ivec3 c = pixel(*t, x, y);
                ++count[std::uint32_t(c.r) << 16 | std::uint32_t(c.g) << 8 | std::uint32_t(c.b)];
            }
        }
        const std::uint32_t square = [&] {
            const glm::ivec3 c = pixel(*t, kW / 2, kH / 2);
            return std::uint32_t(c.r) << 16 | std::uint32_t(c.g) << 8 | std::uint32_t(c.b);
        }();
        for (const auto& [colour, n] : count) blends[samples] += colour != square && colour != 0xffffffu ? n : 0;
        vulkan::destroy_renderer(r);
        headless::destroy_target(device(), t);
    }
    EXPECT_LT(blends[1], 10);
    EXPECT_GT(blends[4], 200) << "the square's edges, about 4 x 180 pixels, resolve to blends";
}

// A D32_SFLOAT_S8_UINT target with both aspects attached: the pipelines
// name its stencil format (without it: VUID-vkCmdDraw-pStencilAttachment-06182).
TEST_F(PipelineState, DrawsIntoADepthStencilTarget) {
    VkFormatProperties props;
    vkGetPhysicalDeviceFormatProperties(device().physical_device, VK_FORMAT_D32_SFLOAT_S8_UINT, &props);
    if (!(props.optimalTilingFeatures & VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT)) GTEST_SKIP() << "no D32S8";
    headless::Target* t = headless::create_target(device(), kW, kH, VK_SAMPLE_COUNT_1_BIT, VK_FORMAT_D32_SFLOAT_S8_UINT).value();
    vulkan::Renderer* r = renderer_for(*t);
    const Patch p = flat_square(0.0f);
    const vulkan::DrawSettings s = front_view();
    draw(*t, *r, std::span<const Patch>(&p, 1), std::span<const vulkan::DrawSettings>(&s, 1));
    EXPECT_NE(pixel(*t, kW / 2, kH / 2), glm::ivec3(255)) << "the square is drawn";
    vulkan::destroy_renderer(r);
    headless::destroy_target(device(), t);
}

// Reverse-Z (depth cleared to 0, GREATER_OR_EQUAL): the nearer of two
// squares wins and its ink lines are pushed behind it, so the picture is
// forward-Z's.
TEST_F(PipelineState, ReverseZDrawsWhatForwardZDraws) {
    const std::array<Patch, 2> squares = {flat_square(1.0f, 1.2f), flat_square(-1.0f, 2.0f)}; // near, far
    std::array<headless::Image, 2> pictures;
    for (int reverse = 0; reverse < 2; ++reverse) {
        headless::Target* t = headless::create_target(device(), kW, kH).value();
        t->clear_depth = reverse ? 0.0f : 1.0f;
        vulkan::Renderer* r = renderer_for(*t, reverse ? VK_COMPARE_OP_GREATER_OR_EQUAL : VK_COMPARE_OP_LESS_OR_EQUAL);
        std::array<vulkan::DrawSettings, 2> s = {front_view(), front_view()};
        for (vulkan::DrawSettings& d : s) {
            if (reverse) d.view_proj = reversed_depth(d.view_proj);
            d.outline = true;
        }
        s[0].base_color = {0.2f, 0.3f, 0.9f}; // the near square first, then the far one: depth decides
        s[1].base_color = {0.9f, 0.3f, 0.2f};
        std::array<vulkan::PatchBuffer*, 2> pb = {make_patch_buffer(std::span<const Patch>(&squares[0], 1)),
                                                  make_patch_buffer(std::span<const Patch>(&squares[1], 1))};
        ASSERT_TRUE(headless::render(device(), *t, glm::vec4(1.0f), [&](VkCommandBuffer cmd) -> Status {
            for (std::size_t i = 0; i < 2; ++i) {
                Result<vulkan::DrawStats> st = vulkan::record_draw(*r, cmd, *pb[i], 0, s[i]);
                if (!st) return st.error();
            }
            return {};
        }));
        for (vulkan::PatchBuffer* b : pb) vulkan::destroy_patch_buffer(b);
        pictures[std::size_t(reverse)] = headless::copy_pixels(*t);
        EXPECT_GT(pixel(*t, kW / 2, kH / 2).b, 200) << "reverse " << reverse << ": the first draw's near square stays";
        vulkan::destroy_renderer(r);
        headless::destroy_target(device(), t);
    }
    std::size_t differing = 0;
    for (std::size_t i = 0; i < pictures[0].rgba.size(); i += 4) {
        for (int c = 0; c < 3; ++c) {
            if (std::abs(int(pictures[0].rgba[i + std::size_t(c)]) - int(pictures[1].rgba[i + std::size_t(c)])) > 16) {
                ++differing;
                break;
            }
        }
    }
    EXPECT_LT(double(differing), 0.005 * kW * kH) << "reverse-Z's picture is forward-Z's";
}

// With depth writes off the cloth is tested but leaves the depth buffer as
// it was: a farther square drawn after it covers it.
TEST_F(PipelineState, DepthWriteOffLetsALaterFartherDrawCoverTheCloth) {
    headless::Target* t = headless::create_target(device(), kW, kH).value();
    vulkan::Renderer* r = renderer_for(*t, VK_COMPARE_OP_LESS_OR_EQUAL, false);
    const std::array<Patch, 1> near = {flat_square(1.0f, 1.2f)};
    headless::MeshRenderer host = headless::create_mesh_renderer(device(), t->color_format, t->depth_format).value();
    const glm::vec3 n(0, 0, 1);
    headless::Mesh far = headless::create_mesh(device(), {{{-3, -3, -1}, n}, {{3, -3, -1}, n}, {{3, 3, -1}, n}, {{-3, 3, -1}, n}},
                                               {0, 1, 2, 0, 2, 3})
                             .value();
    vulkan::PatchBuffer* pb = make_patch_buffer(near);
    const vulkan::DrawSettings s = front_view();
    ASSERT_TRUE(headless::render(device(), *t, glm::vec4(1.0f), [&](VkCommandBuffer cmd) -> Status {
        Result<vulkan::DrawStats> st = vulkan::record_draw(*r, cmd, *pb, 0, s);
        if (!st) return st.error();
        headless::draw_mesh(cmd, host, far, s.view_proj, {0, 1, 0}, {0, 0, 1}, kW, kH);
        return {};
    }));
    EXPECT_EQ(pixel(*t, kW / 2, kH / 2), glm::ivec3(0, 255, 0)) << "the far quad covers the cloth that wrote no depth";
    vulkan::destroy_patch_buffer(pb);
    headless::destroy_mesh(device(), far);
    headless::destroy_mesh_renderer(device(), host);
    vulkan::destroy_renderer(r);
    headless::destroy_target(device(), t);
}

// set_viewport = false: the draw keeps the host's viewport and scissor (the
// right half of a split screen), so nothing lands in the left half.
TEST_F(PipelineState, KeepsTheHostsViewportWhenAsked) {
    headless::Target* t = headless::create_target(device(), kW, kH).value();
    vulkan::Renderer* r = renderer_for(*t);
    const std::array<Patch, 1> p = {flat_square(0.0f, 3.0f)};
    vulkan::PatchBuffer* pb = make_patch_buffer(p);
    vulkan::DrawSettings s = front_view();
    s.set_viewport = false;
    s.width = kW / 2;
    s.view_proj = test::view_projection({0, 0, 8}, {0, 0, 0}, 45.0f, 0.5f);
    ASSERT_TRUE(headless::render(device(), *t, glm::vec4(1.0f), [&](VkCommandBuffer cmd) -> Status {
        const VkViewport right{float(kW / 2), 0.0f, float(kW / 2), float(kH), 0.0f, 1.0f};
        const VkRect2D scissor{{std::int32_t(kW / 2), 0}, {kW / 2, kH}};
        vkCmdSetViewport(cmd, 0, 1, &right);
        vkCmdSetScissor(cmd, 0, 1, &scissor);
        Result<vulkan::DrawStats> st = vulkan::record_draw(*r, cmd, *pb, 0, s);
        return st ? Status{} : Status{st.error()};
    }));
    EXPECT_EQ(pixel(*t, kW / 4, kH / 2), glm::ivec3(255)) << "the left half is untouched";
    EXPECT_NE(pixel(*t, 3 * kW / 4, kH / 2), glm::ivec3(255)) << "the right half has the cloth";
    vulkan::destroy_patch_buffer(pb);
    vulkan::destroy_renderer(r);
    headless::destroy_target(device(), t);
}

// At a level whose segments are under 1.5 pixels the wireframe is a faint
// veil (8% of its colour a line), not solid ink; at a coarse level it is solid.
TEST_F(PipelineState, DenseWireframeFadesIntoTheSurface) {
    if (!device().features.fill_mode_non_solid) GTEST_SKIP() << "device lacks fillModeNonSolid";
    headless::Target* t = headless::create_target(device(), kW, kH).value();
    vulkan::Renderer* r = renderer_for(*t);
    const Patch p = flat_square(0.0f, 1.0f); // about 80 pixels across
    std::map<int, int> dark;                  // level -> pixels whose green is under 50 (the wire's is 25, the cloth's 89)
    for (int level : {4, 64}) {
        vulkan::DrawSettings s = front_view();
        s.tess_level = float(level);
        s.wireframe = true;
        draw(*t, *r, std::span<const Patch>(&p, 1), std::span<const vulkan::DrawSettings>(&s, 1));
        for (std::uint32_t y = 0; y < kH; ++y) {
            for (std::uint32_t x = 0; x < kW; ++x) dark[level] += pixel(*t, x, y).g < 50 ? 1 : 0;
        }
    }
    EXPECT_GT(dark[4], 200) << "coarse segments: solid lines";
    EXPECT_EQ(dark[64], 0) << "segments of about 1.3 pixels: no solid ink";
    vulkan::destroy_renderer(r);
    headless::destroy_target(device(), t);
}


// ---- Depth-only passes, model matrices and split screens (issue 12).

// Two pictures differ in the fraction of pixels where a channel is off by
// more than 16: the golden metric of test_golden.cpp.
double differing_fraction(const headless::Image& a, const headless::Image& b) {
    std::size_t differing = 0;
    for (std::size_t i = 0; i + 3 < a.rgba.size() && i + 3 < b.rgba.size(); i += 4) {
        for (int c = 0; c < 4; ++c) {
            if (std::abs(int(a.rgba[i + std::size_t(c)]) - int(b.rgba[i + std::size_t(c)])) > 16) {
                ++differing;
                break;
            }
        }
    }
    return double(differing) / double(a.rgba.size() / 4);
}

// A wavy patch tilted away from the camera, so that its depth varies.
Patch tilted_wavy_patch() {
    std::mt19937 rng(12);
    Patch p = test::random_patch(rng, 0.0f, 0.3f);
    for (glm::vec3& q : p.points) {
        const glm::vec3 c = q - glm::vec3(1.5f, 1.5f, 0.0f);
        q = glm::vec3(c.x, 0.8f * c.y - 0.6f * c.z, 0.6f * c.y + 0.8f * c.z);
    }
    return p;
}

// One record_draw into a cleared D32 depth image (stored, unlike the host
// target's) and `colors` RGBA8 colour images (as many as the renderer was
// made for); returns the depth image read back, row by row.
std::vector<float> render_depth(headless::Device& d, const vulkan::Renderer& r, const vulkan::PatchBuffer& pb,
                                const vulkan::DrawSettings& s, std::uint32_t colors) {
    VkImage depth = VK_NULL_HANDLE;
    VkDeviceMemory depth_memory = VK_NULL_HANDLE;
    VkImageView depth_view = VK_NULL_HANDLE;
    std::array<VkImage, 2> color{};
    std::array<VkDeviceMemory, 2> color_memory{};
    std::array<VkImageView, 2> color_view{};
    EXPECT_TRUE(headless::create_image(d, kW, kH, VK_FORMAT_D32_SFLOAT,
                                       VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                                       VK_IMAGE_ASPECT_DEPTH_BIT, depth, depth_memory, depth_view));
    for (std::uint32_t i = 0; i < colors; ++i) {
        EXPECT_TRUE(headless::create_image(d, kW, kH, VK_FORMAT_R8G8B8A8_UNORM, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT,
                                           VK_IMAGE_ASPECT_COLOR_BIT, color[i], color_memory[i], color_view[i]));
    }
    headless::Buffer readback = headless::create_buffer(d, VkDeviceSize(kW) * kH * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT).value();
    Status drawn;
    EXPECT_TRUE(headless::submit_and_wait(d, [&](VkCommandBuffer cmd) {
        const VkPipelineStageFlags tests = VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
        headless::image_barrier(cmd, depth, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                                VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, 0, tests,
                                VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
        std::array<VkRenderingAttachmentInfo, 2> ca{};
        for (std::uint32_t i = 0; i < colors; ++i) {
            headless::image_barrier(cmd, color[i], VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                                    VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, 0,
                                    VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT);
            ca[i].sType = VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO;
            ca[i].imageView = color_view[i];
            ca[i].imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
            ca[i].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
            ca[i].storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
        }
        VkRenderingAttachmentInfo da{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        da.imageView = depth_view;
        da.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
        da.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
        da.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        da.clearValue.depthStencil = {1.0f, 0};
        VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
        ri.renderArea = {{0, 0}, {kW, kH}};
        ri.layerCount = 1;
        ri.colorAttachmentCount = colors;
        ri.pColorAttachments = ca.data();
        ri.pDepthAttachment = &da;
        vkCmdBeginRendering(cmd, &ri);
        Result<vulkan::DrawStats> st = vulkan::record_draw(r, cmd, pb, 0, s);
        if (!st) drawn = st.error();
        vkCmdEndRendering(cmd);
        headless::image_barrier(cmd, depth, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                                VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, tests, VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                                VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
        VkBufferImageCopy copy{};
        copy.imageSubresource = {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 0, 1};
        copy.imageExtent = {kW, kH, 1};
        vkCmdCopyImageToBuffer(cmd, depth, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.buffer, 1, &copy);
    }));
    EXPECT_TRUE(drawn) << drawn.error().message;
    std::vector<float> values(std::size_t(kW) * kH);
    std::memcpy(values.data(), readback.mapped, values.size() * sizeof(float));
    headless::destroy_buffer(d, readback);
    for (std::size_t i = 0; i < 3; ++i) {
        const VkImageView v = i == 0 ? depth_view : color_view[i - 1];
        const VkImage image = i == 0 ? depth : color[i - 1];
        const VkDeviceMemory m = i == 0 ? depth_memory : color_memory[i - 1];
        if (v) vkDestroyImageView(d.device, v, nullptr);
        if (image) vkDestroyImage(d.device, image, nullptr);
        if (m) vkFreeMemory(d.device, m, nullptr);
    }
    return values;
}

class DepthOnly : public PipelineState {
protected:
    // A shadow-map renderer: the host's rendering info with no colour attachment.
    vulkan::Renderer* shadow_renderer() {
        VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
        rendering.depthAttachmentFormat = VK_FORMAT_D32_SFLOAT;
        vulkan::RendererCreateInfo info;
        info.context = device().context();
        info.features = device().features;
        info.rendering = &rendering;
        Result<vulkan::Renderer*> r = vulkan::create_renderer(info);
        EXPECT_TRUE(r) << r.error().message;
        return r ? r.value() : nullptr;
    }
    static vulkan::DrawSettings view() {
        vulkan::DrawSettings s = front_view();
        s.tess_level = 16.0f;
        return s;
    }
};

// A renderer with no colour attachment draws depth only (no fragment
// shader), and its depth is the colour pass's from the same view.
TEST_F(DepthOnly, ShadowMapHoldsTheColourPassDepth) {
    const std::array<Patch, 1> p = {tilted_wavy_patch()};
    vulkan::Renderer* colour = make_renderer();
    vulkan::Renderer* shadow = shadow_renderer();
    ASSERT_TRUE(colour && shadow);
    vulkan::PatchBuffer* pb = make_patch_buffer(p);
    const std::vector<float> shaded = render_depth(device(), *colour, *pb, view(), 1);
    const std::vector<float> depth = render_depth(device(), *shadow, *pb, view(), 0);
    std::size_t covered = 0;
    double worst = 0.0;
    for (std::size_t i = 0; i < depth.size(); ++i) {
        covered += shaded[i] < 1.0f ? 1 : 0;
        worst = std::max(worst, double(std::abs(depth[i] - shaded[i])));
    }
    EXPECT_GT(covered, depth.size() / 10) << "the patch covers part of the map";
    EXPECT_LE(worst, 1e-6);
    vulkan::destroy_patch_buffer(pb);
    vulkan::destroy_renderer(shadow);
    vulkan::destroy_renderer(colour);
}

// DrawSettings' depth bias (dynamic state) pushes the shadow map's depth
// back wherever the patch is drawn.
TEST_F(DepthOnly, DepthBiasPushesTheShadowMapBack) {
    const std::array<Patch, 1> p = {tilted_wavy_patch()};
    vulkan::Renderer* shadow = shadow_renderer();
    ASSERT_TRUE(shadow);
    vulkan::PatchBuffer* pb = make_patch_buffer(p);
    vulkan::DrawSettings biased = view();
    biased.depth_bias_constant = 4.0f;
    biased.depth_bias_slope = 2.0f;
    const std::vector<float> plain = render_depth(device(), *shadow, *pb, view(), 0);
    const std::vector<float> pushed = render_depth(device(), *shadow, *pb, biased, 0);
    std::size_t covered = 0, behind = 0;
    for (std::size_t i = 0; i < plain.size(); ++i) {
        if (plain[i] >= 1.0f) continue;
        ++covered;
        behind += pushed[i] > plain[i] ? 1 : 0;
    }
    EXPECT_GT(covered, plain.size() / 10);
    EXPECT_EQ(behind, covered) << "every covered texel is farther with the bias";
    vulkan::destroy_patch_buffer(pb);
    vulkan::destroy_renderer(shadow);
}

// Outlines, wireframe and cage need a colour attachment: asking a depth-only
// renderer for them is an error, not a crash.
TEST_F(DepthOnly, InkLinesOnADepthOnlyRendererAreAnError) {
    const std::array<Patch, 1> p = {tilted_wavy_patch()};
    vulkan::Renderer* shadow = shadow_renderer();
    ASSERT_TRUE(shadow);
    vulkan::PatchBuffer* pb = make_patch_buffer(p);
    vulkan::DrawSettings s = view();
    s.outline = true;
    Status drawn;
    ASSERT_TRUE(headless::submit_and_wait(device(), [&](VkCommandBuffer cmd) {
        Result<vulkan::DrawStats> st = vulkan::record_draw(*shadow, cmd, *pb, 0, s);
        if (!st) drawn = st.error();
    }));
    ASSERT_FALSE(drawn);
    EXPECT_NE(drawn.error().message.find("depth-only"), std::string::npos) << drawn.error().message;
    vulkan::destroy_patch_buffer(pb);
    vulkan::destroy_renderer(shadow);
}

// Pipeline state and per-draw data a renderer cannot take are errors naming
// the problem: nine colour attachments, no attachment at all, a ring of 0
// frames, a singular model matrix.
TEST_F(DepthOnly, BadPipelineStateAndModelAreErrorsNamingThem) {
    std::array<VkFormat, 9> nine{};
    nine.fill(VK_FORMAT_R8G8B8A8_UNORM);
    VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    rendering.colorAttachmentCount = 9;
    rendering.pColorAttachmentFormats = nine.data();
    vulkan::RendererCreateInfo info;
    info.context = device().context();
    info.features = device().features;
    info.rendering = &rendering;
    Result<vulkan::Renderer*> r = vulkan::create_renderer(info);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("colorAttachmentCount 9"), std::string::npos) << r.error().message;
    info.rendering = nullptr; // neither colour nor depth
    r = vulkan::create_renderer(info);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("nothing to draw into"), std::string::npos) << r.error().message;
    info.color_format = VK_FORMAT_R8G8B8A8_UNORM;
    info.frames_in_flight = 0;
    r = vulkan::create_renderer(info);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("frames_in_flight"), std::string::npos) << r.error().message;

    vulkan::Renderer* shadow = shadow_renderer();
    ASSERT_TRUE(shadow);
    const std::array<Patch, 1> p = {tilted_wavy_patch()};
    vulkan::PatchBuffer* pb = make_patch_buffer(p);
    vulkan::DrawSettings s = view();
    s.model = glm::scale(glm::mat4(1.0f), glm::vec3(1.0f, 0.0f, 1.0f)); // flattened: no inverse
    Status drawn;
    ASSERT_TRUE(headless::submit_and_wait(device(), [&](VkCommandBuffer cmd) {
        Result<vulkan::DrawStats> st = vulkan::record_draw(*shadow, cmd, *pb, 0, s);
        if (!st) drawn = st.error();
    }));
    ASSERT_FALSE(drawn);
    EXPECT_NE(drawn.error().message.find("not invertible"), std::string::npos) << drawn.error().message;
    vulkan::destroy_patch_buffer(pb);
    vulkan::destroy_renderer(shadow);
}

// A garment drawn with a model matrix (rotation, non-uniform scale,
// translation) is the picture of its control points moved by that matrix:
// positions, and the light and rim through the normals' inverse transpose.
TEST_F(PipelineState, ModelMatrixDrawsWhatPreTransformedControlPointsDraw) {
    headless::Target* t = headless::create_target(device(), kW, kH).value();
    vulkan::Renderer* r = renderer_for(*t);
    const glm::mat4 model = glm::translate(glm::mat4(1.0f), glm::vec3(0.4f, -0.3f, 0.5f)) *
                            glm::rotate(glm::mat4(1.0f), 0.7f, glm::normalize(glm::vec3(1.0f, 2.0f, 0.5f))) *
                            glm::scale(glm::mat4(1.0f), glm::vec3(1.3f, 0.7f, 1.1f));
    const std::array<Patch, 1> local = {tilted_wavy_patch()};
    std::array<Patch, 1> moved = local;
    for (glm::vec3& q : moved[0].points) q = glm::vec3(model * glm::vec4(q, 1.0f));
    vulkan::DrawSettings s = front_view();
    s.tess_level = 16.0f;
    s.outline = true;
    s.light_direction = {0.9f, 0.3f, 0.35f}; // grazing: both cel tones
    std::array<headless::Image, 3> pictures; // model applied, pre-transformed, untransformed
    for (int i = 0; i < 3; ++i) {
        vulkan::DrawSettings d = s;
        if (i == 0) d.model = model;
        draw(*t, *r, i == 1 ? std::span<const Patch>(moved) : std::span<const Patch>(local),
             std::span<const vulkan::DrawSettings>(&d, 1));
        pictures[std::size_t(i)] = headless::copy_pixels(*t);
    }
    EXPECT_LE(differing_fraction(pictures[0], pictures[1]), 0.005);
    EXPECT_GT(differing_fraction(pictures[0], pictures[2]), 0.05) << "the model matrix moves the garment";
    vulkan::destroy_renderer(r);
    headless::destroy_target(device(), t);
}

// Split screen: each draw's DrawSettings::viewport confines it to its half.
TEST_F(PipelineState, TwoViewportsDrawIntoTheirOwnHalves) {
    headless::Target* t = headless::create_target(device(), kW, kH).value();
    vulkan::Renderer* r = renderer_for(*t);
    const std::array<Patch, 1> p = {flat_square(0.0f, 3.0f)};
    std::array<vulkan::DrawSettings, 2> s = {front_view(), front_view()};
    for (std::size_t i = 0; i < 2; ++i) {
        s[i].view_proj = test::view_projection({0, 0, 8}, {0, 0, 0}, 45.0f, 0.5f);
        s[i].width = kW / 2;
        s[i].viewport = {float(i * kW / 2), 0.0f, float(kW / 2), float(kH), 0.0f, 1.0f};
    }
    s[0].base_color = {0.9f, 0.2f, 0.2f}; // left: red
    s[1].base_color = {0.2f, 0.2f, 0.9f}; // right: blue
    draw(*t, *r, p, s);
    auto red = [](glm::ivec3 c) { return c.r > 200 && c.b < 80; };
    auto blue = [](glm::ivec3 c) { return c.b > 200 && c.r < 80; };
    std::array<std::size_t, 2> own{}, other{}; // per half: pixels of its own draw's colour, of the other's
    for (std::uint32_t y = 0; y < kH; ++y) {
        for (std::uint32_t x = 0; x < kW; ++x) {
            const glm::ivec3 c = pixel(*t, x, y);
            const std::size_t half = x < kW / 2 ? 0 : 1;
            own[half] += (half == 0 ? red(c) : blue(c)) ? 1 : 0;
            other[half] += (half == 0 ? blue(c) : red(c)) ? 1 : 0;
        }
    }
    EXPECT_GT(own[0], std::size_t(kW * kH / 4)) << "the left view's garment";
    EXPECT_GT(own[1], std::size_t(kW * kH / 4)) << "the right view's garment";
    EXPECT_EQ(other[0], 0u);
    EXPECT_EQ(other[1], 0u);
    vulkan::destroy_renderer(r);
    headless::destroy_target(device(), t);
}


// The host's whole VkPipelineRenderingCreateInfo: two colour attachments
// (one default blend state for both, valid without independentBlend) and
// its depth format; the depth drawn is the one-attachment renderer's.
TEST_F(DepthOnly, TwoColourAttachmentsFromTheHostsRenderingInfo) {
    const std::array<VkFormat, 2> formats = {VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_R8G8B8A8_UNORM};
    VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    rendering.colorAttachmentCount = 2;
    rendering.pColorAttachmentFormats = formats.data();
    rendering.depthAttachmentFormat = VK_FORMAT_D32_SFLOAT;
    vulkan::RendererCreateInfo info;
    info.context = device().context();
    info.features = device().features;
    info.rendering = &rendering;
    Result<vulkan::Renderer*> two = vulkan::create_renderer(info);
    ASSERT_TRUE(two) << two.error().message;
    vulkan::Renderer* one = make_renderer();
    const std::array<Patch, 1> p = {tilted_wavy_patch()};
    vulkan::PatchBuffer* pb = make_patch_buffer(p);
    const std::vector<float> with_two = render_depth(device(), *two.value(), *pb, view(), 2);
    const std::vector<float> with_one = render_depth(device(), *one, *pb, view(), 1);
    std::size_t covered = 0;
    for (float z : with_two) covered += z < 1.0f ? 1 : 0;
    EXPECT_GT(covered, with_two.size() / 10);
    EXPECT_EQ(with_two, with_one);
    vulkan::destroy_patch_buffer(pb);
    vulkan::destroy_renderer(one);
    vulkan::destroy_renderer(two.value());
}

// Draws of one frame get their own per-draw slots: one garment drawn twice
// with two model matrices appears twice, once on each side.
TEST_F(PipelineState, TwoDrawsOfOneFrameKeepTheirOwnModelMatrices) {
    headless::Target* t = headless::create_target(device(), kW, kH).value();
    vulkan::Renderer* r = renderer_for(*t);
    const std::array<Patch, 1> p = {flat_square(0.0f, 0.8f)};
    std::array<vulkan::DrawSettings, 2> s = {front_view(), front_view()};
    s[0].model = glm::translate(glm::mat4(1.0f), glm::vec3(-1.5f, 0.0f, 0.0f));
    s[1].model = glm::translate(glm::mat4(1.0f), glm::vec3(1.5f, 0.0f, 0.0f));
    draw(*t, *r, p, s);
    const auto at = [&](float x) { // the pixel of world point (x, 0, 0)
        const glm::vec4 c = s[0].view_proj * glm::vec4(x, 0.0f, 0.0f, 1.0f);
        return pixel(*t, std::uint32_t((c.x / c.w * 0.5f + 0.5f) * float(kW)), kH / 2);
    };
    EXPECT_NE(at(-1.5f), glm::ivec3(255)) << "the first draw, moved left";
    EXPECT_NE(at(1.5f), glm::ivec3(255)) << "the second draw, moved right";
    EXPECT_EQ(at(0.0f), glm::ivec3(255)) << "nothing at the untransformed place";
    vulkan::destroy_renderer(r);
    headless::destroy_target(device(), t);
}

// The per-draw ring never hands one slot to two draws of a frame: the draw
// past max_draws_per_frame is an error naming the limit and the frame, and
// the next frame starts its count over.
TEST_F(PipelineState, ADrawPastMaxDrawsPerFrameIsAnErrorNamingIt) {
    headless::Target* t = headless::create_target(device(), kW, kH).value();
    vulkan::RendererCreateInfo info;
    info.context = device().context();
    info.features = device().features;
    info.color_format = t->color_format;
    info.depth_format = t->depth_format;
    info.max_draws_per_frame = 2;
    Result<vulkan::Renderer*> made = vulkan::create_renderer(info);
    ASSERT_TRUE(made) << made.error().message;
    vulkan::Renderer* r = made.value();
    const std::array<Patch, 1> p = {flat_square(0.0f, 0.8f)};
    vulkan::PatchBuffer* pb = make_patch_buffer(p); // uploaded for frames 0 and 1
    ASSERT_TRUE(vulkan::upload(*pb, 1, p));
    const vulkan::DrawSettings s = front_view();
    std::vector<bool> drawn;
    std::string third_error;
    ASSERT_TRUE(headless::render(device(), *t, glm::vec4(1.0f), [&](VkCommandBuffer cmd) -> Status {
        for (std::uint64_t frame : {0u, 0u, 0u, 1u}) {
            Result<vulkan::DrawStats> st = vulkan::record_draw(*r, cmd, *pb, frame, s);
            drawn.push_back(bool(st));
            if (!st && third_error.empty()) third_error = st.error().message;
        }
        return {};
    }));
    EXPECT_EQ(drawn, (std::vector<bool>{true, true, false, true}));
    EXPECT_NE(third_error.find("max_draws_per_frame (2)"), std::string::npos) << third_error;
    EXPECT_NE(third_error.find("frame 0"), std::string::npos) << third_error;
    vulkan::destroy_patch_buffer(pb);
    vulkan::destroy_renderer(r);
    headless::destroy_target(device(), t);
}


// Motion vectors (gregfold/gpu/interface.glsl's previous positions), read
// through a host material that writes them as colour (tests/glsl/motion.frag).
class MotionVectors : public PipelineState {
protected:
    vulkan::Renderer* motion_renderer(const headless::Target& t) {
        vulkan::RendererCreateInfo info;
        info.context = device().context();
        info.features = device().features;
        info.color_format = t.color_format;
        info.depth_format = t.depth_format;
        info.fragment_spirv = gf_spv_test_motion_frag;
        info.fragment_spirv_bytes = sizeof(gf_spv_test_motion_frag);
        Result<vulkan::Renderer*> r = vulkan::create_renderer(info);
        EXPECT_TRUE(r) << r.error().message;
        return r ? r.value() : nullptr;
    }
    // The colour motion.frag writes for a move of `moved` (world) in the z = 0 plane.
    static glm::ivec3 expected_colour(const vulkan::DrawSettings& s, const glm::vec3& moved) {
        const glm::vec4 d = s.view_proj * glm::vec4(moved, 0.0f), o = s.view_proj * glm::vec4(0, 0, 0, 1);
        const glm::vec3 c(0.5f + moved.x, 0.5f + moved.y, 0.5f + 0.5f * d.x / o.w);
        return glm::ivec3(glm::round(c * 255.0f));
    }
};

TEST_F(MotionVectors, MoveFromThePreviousModelMatrix) {
    headless::Target* t = headless::create_target(device(), kW, kH).value();
    vulkan::Renderer* r = motion_renderer(*t);
    ASSERT_TRUE(r);
    const std::array<Patch, 1> p = {flat_square(0.0f)};
    vulkan::DrawSettings s = front_view();
    s.has_previous = true;
    s.previous_model = glm::translate(glm::mat4(1.0f), glm::vec3(0.25f, 0.0f, 0.0f)); // it was 0.25 to the right
    s.previous_view_proj = s.view_proj;
    draw(*t, *r, p, std::span<const vulkan::DrawSettings>(&s, 1));
    const glm::ivec3 got = pixel(*t, kW / 2, kH / 2), want = expected_colour(s, {-0.25f, 0.0f, 0.0f});
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 2) << "channel " << c;
    vulkan::destroy_renderer(r);
    headless::destroy_target(device(), t);
}

TEST_F(MotionVectors, MoveFromThePreviousFramesControlPoints) {
    headless::Target* t = headless::create_target(device(), kW, kH).value();
    vulkan::Renderer* r = motion_renderer(*t);
    ASSERT_TRUE(r);
    std::array<Patch, 1> before = {flat_square(0.0f)};
    for (glm::vec3& q : before[0].points) q.y -= 0.25f; // frame 0: 0.25 lower
    const std::array<Patch, 1> now = {flat_square(0.0f)};
    Result<vulkan::PatchBuffer*> pb = vulkan::create_patch_buffer(device().context(), {1, 2});
    ASSERT_TRUE(pb) << pb.error().message;
    ASSERT_TRUE(vulkan::upload(*pb.value(), 0, before));
    ASSERT_TRUE(vulkan::upload(*pb.value(), 1, now));
    const vulkan::DrawSettings s = front_view();
    ASSERT_TRUE(headless::render(device(), *t, glm::vec4(1.0f), [&](VkCommandBuffer cmd) -> Status {
        Result<vulkan::DrawStats> st = vulkan::record_draw(*r, cmd, *pb.value(), 1, s);
        return st ? Status{} : Status{st.error()};
    }));
    const glm::ivec3 got = pixel(*t, kW / 2, kH / 2), want = expected_colour(s, {0.0f, 0.25f, 0.0f});
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 2) << "channel " << c;
    vulkan::destroy_patch_buffer(pb.value());
    vulkan::destroy_renderer(r);
    headless::destroy_target(device(), t);
}

} // namespace pipeline_state

// The host's surfaces of revolution (host/shapes.h), which the shoulder
// sample draws its torso and the bridges between its shoulders with: their
// normals must point away from the axis (the body pipeline culls back
// faces and shades by them), and a tapered capsule's profile must lie on
// its two spheres and close at both poles.
TEST(HostShapes, LatheNormalsAreUnitAndPointAwayFromItsAxis) {
    const glm::vec3 base(1.0f, -2.0f, 0.5f), axis = glm::normalize(glm::vec3(1.0f, 0.2f, 0.0f));
    const headless::MeshData m = headless::make_lathe(base, axis, headless::tapered_capsule_profile(1.8f, 0.6f, 1.05f, 6), 24);
    ASSERT_FALSE(m.vertices.empty());
    for (const headless::MeshVertex& v : m.vertices) {
        EXPECT_NEAR(glm::length(v.normal), 1.0f, 1e-4f);
        const glm::vec3 rel = v.position - base;
        const glm::vec3 radial = rel - glm::dot(rel, axis) * axis;
        if (glm::length(radial) > 1e-3f) {
            EXPECT_GT(glm::dot(v.normal, radial), 0.0f);
        }
    }
}

TEST(HostShapes, TaperedCapsuleProfileLiesOnItsSpheresAndClosesAtBothEnds) {
    const float length = 1.8f, r0 = 0.6f, r1 = 1.05f;
    const std::vector<glm::vec2> p = headless::tapered_capsule_profile(length, r0, r1, 8);
    ASSERT_GE(p.size(), 4u);
    EXPECT_NEAR(p.front().y, 0.0f, 1e-5f);
    EXPECT_NEAR(p.back().y, 0.0f, 1e-5f);
    EXPECT_NEAR(p.front().x, -r0, 1e-5f);
    EXPECT_NEAR(p.back().x, length + r1, 1e-5f);
    for (const glm::vec2& q : p) {
        const float on0 = std::abs(glm::length(q) - r0), on1 = std::abs(glm::length(q - glm::vec2(length, 0.0f)) - r1);
        EXPECT_LT(std::min(on0, on1), 1e-4f) << "(" << q.x << ", " << q.y << ")";
    }
}
