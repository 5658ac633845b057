// Image-diff tests: scenes rendered on lavapipe and compared with the PNGs in
// tests/golden/.
//
// Metric: a pixel differs when any channel differs by more than 16 (of 255);
// a scene passes when at most 0.5% of its pixels differ. On failure the
// actual image, the expected one and a diff (differing pixels red, the rest
// dimmed) are written to <build>/tests/vulkan_output/.
//
// Regenerate the goldens (after reviewing the change!):
//   GREGFOLD_UPDATE_GOLDENS=1 ctest --test-dir build -R Golden
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <random>

#include <gregfold/network.h>
#include <gregfold/patch_uv.h>
#ifdef GREGFOLD_HAVE_GLTF
#include <gregfold/garment_builder.h>
#include <gregfold/gltf.h>
#include <gregfold/limit_surface.h>

#include "../gltf/cages.h"
#endif
#include <gregfold/sleeve.h>

#include "../test_util.h"
#include "image_io.h"
#include "render_target.h"
#include "resources.h"
#include "test_checker.frag.spv.h" // tests/glsl/checker.frag, a host material
#include "vulkan_fixture.h"

using namespace gregfold;

namespace {

constexpr std::uint32_t kW = 320, kH = 240;
constexpr int kChannelThreshold = 16;
constexpr double kMaxDifferingFraction = 0.005;

// Writes a picture for review after a failure; returns a note for the
// failure message when it cannot be written (the error names the file).
std::string write_for_review(const std::filesystem::path& path, const headless::Image& image) {
    const Status written = headless::write_png(path, image);
    return written ? std::string() : "; " + written.error().message;
}

void compare_with_golden(const std::string& name, const headless::Image& actual) {
    const std::filesystem::path golden = std::filesystem::path(GREGFOLD_GOLDEN_DIR) / (name + ".png");
    const std::filesystem::path out = GREGFOLD_TEST_OUTPUT_DIR;
    if (std::getenv("GREGFOLD_UPDATE_GOLDENS")) {
        ASSERT_TRUE(headless::write_png(golden, actual));
        std::printf("  wrote golden %s\n", golden.string().c_str());
        return;
    }
    Result<headless::Image> expected = headless::read_png(golden);
    if (!expected) {
        const std::string note = write_for_review(out / (name + ".actual.png"), actual);
        FAIL() << expected.error().message << " (actual written to " << (out / (name + ".actual.png")).string()
               << "; see the header of test_golden.cpp to regenerate)" << note;
    }
    const headless::Image& e = expected.value();
    ASSERT_EQ(e.width, actual.width);
    ASSERT_EQ(e.height, actual.height);
    headless::Image diff = actual;
    std::size_t differing = 0;
    for (std::size_t i = 0; i < std::size_t(e.width) * e.height; ++i) {
        int worst = 0;
        for (int c = 0; c < 4; ++c) worst = std::max(worst, std::abs(int(actual.rgba[4 * i + c]) - int(e.rgba[4 * i + c])));
        const bool differs = worst > kChannelThreshold;
        differing += differs ? 1 : 0;
        for (int c = 0; c < 3; ++c) diff.rgba[4 * i + c] = differs ? (c == 0 ? 255 : 0) : std::uint8_t(e.rgba[4 * i + c] / 4);
        diff.rgba[4 * i + 3] = 255;
    }
    const double fraction = double(differing) / (double(e.width) * e.height);
    std::printf("  %s: %.3f%% of pixels differ (limit %.1f%%)\n", name.c_str(), 100.0 * fraction,
                100.0 * kMaxDifferingFraction);
    if (fraction > kMaxDifferingFraction) {
        const std::string notes = write_for_review(out / (name + ".actual.png"), actual) +
                                  write_for_review(out / (name + ".expected.png"), e) +
                                  write_for_review(out / (name + ".diff.png"), diff);
        ADD_FAILURE() << name << ": " << differing << " pixels differ; images in " << out.string() << notes;
    }
}

Patch wavy_patch() {
    std::mt19937 rng(80);
    Patch p = test::random_patch(rng, 0.0f, 0.35f);
    for (glm::vec3& q : p.points) q -= glm::vec3(1.5f, 1.5f, 0.0f);
    return p;
}

PatchNetwork curved_g1_pair() {
    PatchNetwork net;
    for (int side = 0; side < 2; ++side) {
        std::array<glm::vec3, 16> g;
        for (int k = 0; k < 16; ++k) {
            const float x = float(3 * side + k % 4) - 3.0f, y = float(k / 4) - 1.5f;
            g[k] = glm::vec3(x, y, 0.9f * std::cos(0.6f * x) + 0.15f * y * y - 0.8f);
        }
        Patch p = make_bezier_patch(g);
        p.at(1, 1, 0).z += side ? -0.6f : 0.7f; // a crease that connect_all removes
        p.at(2, 2, 1).z += side ? 0.5f : -0.5f;
        net.patches.push_back(p);
    }
    net.edges = find_shared_edges(net.patches).edges;
    EXPECT_TRUE(connect_all(net));
    EXPECT_LT(max_g1_error_degrees(net).value(), 0.01);
    return net;
}

} // namespace

class Golden : public test::VulkanTest {
protected:
    headless::Image render_scene(std::span<const Patch> patches, const vulkan::DrawSettings& settings) {
        vulkan::Renderer* r = make_renderer();
        vulkan::PatchBuffer* pb = make_patch_buffer(patches);
        headless::Target* t = headless::create_target(device(), kW, kH).value();
        EXPECT_TRUE(headless::render(device(), *t, glm::vec4(0.93f, 0.93f, 0.96f, 1.0f), [&](VkCommandBuffer cmd) -> Status {
            Result<vulkan::DrawStats> st = vulkan::record_draw(*r, cmd, *pb, 0, settings);
            return st ? Status{} : Status{st.error()};
        }));
        headless::Image img = headless::copy_pixels(*t);
        headless::destroy_target(device(), t);
        vulkan::destroy_patch_buffer(pb);
        vulkan::destroy_renderer(r);
        return img;
    }
    static vulkan::DrawSettings camera(const glm::vec3& eye) {
        vulkan::DrawSettings s;
        s.view_proj = test::view_projection(eye, {0, 0, 0}, 45.0f, float(kW) / float(kH));
        s.camera_position = eye;
        s.width = kW;
        s.height = kH;
        s.tess_level = 24.0f;
        s.light_direction = {0.9f, 0.3f, 0.35f}; // grazing, so both cel tones and the rim show
        return s;
    }
};

TEST_F(Golden, OnePatchCelShaded) {
    const Patch p = wavy_patch();
    compare_with_golden("one_patch", render_scene(std::span<const Patch>(&p, 1), camera({2.0f, -4.0f, 5.5f})));
}

TEST_F(Golden, BezierEquivalentPatch) {
    std::array<glm::vec3, 16> g;
    for (int k = 0; k < 16; ++k) {
        const float x = float(k % 4) - 1.5f, y = float(k / 4) - 1.5f;
        g[k] = glm::vec3(x, y, 0.35f * (x * x - y * y));
    }
    const Patch p = make_bezier_patch(g);
    vulkan::DrawSettings s = camera({3.0f, -3.5f, 4.5f});
    s.shading = vulkan::Shading::normals;
    compare_with_golden("bezier_patch", render_scene(std::span<const Patch>(&p, 1), s));
}

TEST_F(Golden, CurvedG1Pair) {
    const PatchNetwork net = curved_g1_pair();
    compare_with_golden("g1_pair", render_scene(net.patches, camera({1.0f, -6.0f, 5.0f})));
}

TEST_F(Golden, WireframeAndCage) {
    if (!device().features.fill_mode_non_solid) GTEST_SKIP() << "device lacks fillModeNonSolid";
    const PatchNetwork net = curved_g1_pair();
    vulkan::DrawSettings s = camera({1.0f, -6.0f, 5.0f});
    s.tess_level = 8.0f;
    s.wireframe = true;
    s.cage = true;
    compare_with_golden("wireframe_cage", render_scene(net.patches, s));
}

// The sleeve's fold at three drive values (the arm at 0, 90 and 180 degrees).
namespace {
// The shoulder sample's sleeve: sleeve_desc() of samples/shoulder/scene.h
// about the joint at the origin (docs/fold.md#the-samples-fold).
SleeveDesc sample_sleeve_desc() {
    SleeveDesc d;
    d.skin_top_weight = 1.0f;
    d.row_lengths = {0.9f, 1.9f, 1.4f};
    d.lift_ratio = 0.22f;
    d.max_fold = 5.2f;
    return d;
}
Sleeve sample_sleeve() { return make_sleeve(sample_sleeve_desc()).value(); }
// The sample's drive for a raise: ease-out from 30 to 180 degrees
// (docs/fold.md#fold-drivers).
double sample_drive(double raise_deg) {
    const double x = std::clamp((raise_deg - 30.0) / 150.0, 0.0, 1.0);
    return x * (2.0 - x);
}
} // namespace

TEST_F(Golden, SleeveFoldAtThreeDrives) {
    Sleeve sleeve = sample_sleeve();
    for (double raise : {0.0, 90.0, 180.0}) {
        ArmPose pose;
        pose.angle = float(raise * 3.14159265358979 / 180.0);
        ASSERT_TRUE(update_sleeve(sleeve, pose, sample_drive(raise)));
        // Framed on the sleeve: look at its control points' centre.
        glm::vec3 centre(0.0f);
        for (const Patch& p : sleeve.network.patches) {
            for (const glm::vec3& q : p.points) centre += q;
        }
        centre /= float(sleeve.network.patches.size() * kPatchPoints);
        // The shoulder sample's camera (samples/shoulder/main.cpp): three-quarter
        // from the front and the body's other side, 35 degrees from the front
        // and 12 above, a 28-degree lens, here 14 units from the sleeve.
        const float az = glm::radians(-35.0f), el = glm::radians(12.0f);
        const glm::vec3 eye = centre + 14.0f * glm::vec3(std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el));
        vulkan::DrawSettings s = camera(eye);
        s.view_proj = test::view_projection(eye, centre, 28.0f, float(kW) / float(kH));
        s.tess_level = 12.0f;
        compare_with_golden("sleeve_fold_" + std::to_string(int(raise)), render_scene(sleeve.network.patches, s));
    }
}

// Ink lines on the silhouettes, the fold's lip among them.
TEST_F(Golden, OutlinedSleeveFold) {
    Sleeve sleeve = sample_sleeve();
    ArmPose pose;
    pose.angle = 3.14159265f;
    ASSERT_TRUE(update_sleeve(sleeve, pose, 1.0));
    const glm::vec3 centre(-0.2f, 1.8f, 0.0f), eye = centre + glm::vec3(1.5f, 2.0f, 8.0f);
    vulkan::DrawSettings s = camera(eye);
    s.view_proj = test::view_projection(eye, centre, 45.0f, float(kW) / float(kH));
    s.tess_level = 12.0f;
    // Inked, the cel shading drops its rim band (it would double the line):
    // the plain picture is the inked one with lines of no width.
    s.outline = true;
    s.outline_pixels = 0.0f;
    const headless::Image plain = render_scene(sleeve.network.patches, s);
    s.outline_pixels = 2.0f;
    const headless::Image inked = render_scene(sleeve.network.patches, s);
    // The lines add dark pixels, and only dark ones, around what was drawn.
    std::size_t changed = 0, dark = 0;
    for (std::size_t i = 0; i < std::size_t(kW) * kH; ++i) {
        if (std::memcmp(&plain.rgba[4 * i], &inked.rgba[4 * i], 4) == 0) continue;
        ++changed;
        dark += inked.rgba[4 * i] < 80 && inked.rgba[4 * i + 1] < 80 && inked.rgba[4 * i + 2] < 80;
    }
    EXPECT_GT(changed, 300u);
    EXPECT_GT(double(dark), 0.9 * double(changed));
    compare_with_golden("outlined_sleeve_fold", inked);
}

#ifdef GREGFOLD_HAVE_GLTF
// A garment imported from glTF (tests/data/curved_grid.gltf), as patches.
TEST_F(Golden, ImportedGarment) {
    Result<GltfMesh> m = load_gltf(std::filesystem::path(GREGFOLD_TEST_DATA_DIR) / "curved_grid.gltf");
    ASSERT_TRUE(m) << m.error().message;
    Result<GarmentBuild> b = build_garment(m.value().mesh);
    ASSERT_TRUE(b) << b.error().message;
    vulkan::DrawSettings s = camera({2.0f, -3.0f, 5.0f});
    s.view_proj = test::view_projection({2.0f, -3.0f, 5.0f}, {2.0f, 1.5f, 0.0f}, 45.0f, float(kW) / float(kH));
    s.outline = true;
    compare_with_golden("imported_garment", render_scene(b.value().network.patches, s));
}
#endif

#ifdef GREGFOLD_HAVE_GLTF
// Fairness as cel shading shows it (docs/gltf.md#fairness): the tube of
// tests/gltf/cages.h (24 x 12 quads, diagonals mixed) and the UV sphere
// (32 x 16, fan poles, a pole on the shadow edge), by the interpolating build
// and by the limit surface.
// One clean shadow edge down the tube (no fluting), none of the sphere's
// lumps; the limit surface lies inside the cage (1.1% on the tube). Beside
// the limit sphere's pole the shadow edge keeps 1-2 pixel teeth: the
// Catmull-Clark limit's own (docs/gltf.md#the-shadow-edge-at-the-spheres-poles).
namespace {
vulkan::DrawSettings fairness_camera(const glm::vec3& eye, const glm::vec3& target, std::uint32_t w, std::uint32_t h) {
    vulkan::DrawSettings s;
    s.view_proj = test::view_projection(eye, target, 40.0f, float(w) / float(h));
    s.camera_position = eye;
    s.width = w;
    s.height = h;
    s.tess_level = 24.0f;
    s.light_direction = {0.9f, 0.3f, 0.35f};
    return s;
}
Result<GarmentBuild> fairness_build(const TriangleMesh& m, bool limit) { return limit ? build_limit_surface(m) : build_garment(m); }
// The sphere turned so that its pole axis lies across the light: the shadow
// edge runs through a fan pole, where the split triangles are.
const glm::vec3 kPoleAxis = glm::normalize(glm::vec3(-0.3f, 0.9f, 0.0f));
TriangleMesh sphere_pole_on_the_shadow_edge() {
    TriangleMesh m = gregfold_test::uv_sphere(32, 16);
    const glm::vec3 x(0.0f, 0.0f, 1.0f), y = glm::cross(kPoleAxis, x);
    for (glm::vec3& p : m.positions) p = p.x * x + p.y * y + p.z * kPoleAxis;
    return m;
}
} // namespace

TEST_F(Golden, TubeAndSphereByBothBuildsAreFair) {
    const struct {
        const char* name;
        TriangleMesh mesh;
        bool limit;
        glm::vec3 eye, target;
    } scenes[] = {
        {"tube_interpolating", gregfold_test::quad_tube(24, 12, 3.0f), false, {4.2f, -3.4f, 2.6f}, {0.0f, 0.0f, 1.5f}},
        {"tube_limit", gregfold_test::quad_tube(24, 12, 3.0f), true, {4.2f, -3.4f, 2.6f}, {0.0f, 0.0f, 1.5f}},
        {"sphere_interpolating", sphere_pole_on_the_shadow_edge(), false, 3.3f * glm::normalize(kPoleAxis + glm::vec3(0.5f, -0.2f, 0.4f)), {0.0f, 0.0f, 0.0f}},
        {"sphere_limit", sphere_pole_on_the_shadow_edge(), true, 3.3f * glm::normalize(kPoleAxis + glm::vec3(0.5f, -0.2f, 0.4f)), {0.0f, 0.0f, 0.0f}},
    };
    for (const auto& sc : scenes) {
        Result<GarmentBuild> b = fairness_build(sc.mesh, sc.limit);
        if (!b && b.error().code == ErrorCode::unsupported) GTEST_SKIP() << "built without OpenSubdiv";
        ASSERT_TRUE(b) << b.error().message;
        compare_with_golden(sc.name, render_scene(b.value().network.patches, fairness_camera(sc.eye, sc.target, kW, kH)));
    }
}
#endif

// A host's own material (tests/glsl/checker.frag, compiled at build time):
// a checker from the garment's UVs on a 2 x 2 grid of patches whose corner
// UVs tile 0..1 across the grid, 8 squares a UV unit, so each patch carries
// 4 x 4 squares that run on across the patches' edges; its two colours come
// from the host's descriptor set 1.
namespace {
struct CheckerGrid {
    std::vector<Patch> patches;
    std::vector<PatchUv> uvs;
};
CheckerGrid checker_grid() {
    CheckerGrid g;
    for (int j = 0; j < 2; ++j) {
        for (int i = 0; i < 2; ++i) {
            std::array<glm::vec3, 16> grid;
            for (int k = 0; k < 16; ++k) {
                const float x = -1.5f + 1.5f * float(i) + 0.5f * float(k % 4), y = -1.5f + 1.5f * float(j) + 0.5f * float(k / 4);
                grid[std::size_t(k)] = glm::vec3(x, y, 0.35f * std::sin(1.2f * x) * std::cos(0.9f * y));
            }
            g.patches.push_back(make_bezier_patch(grid));
            PatchUv uv;
            uv.corners = {glm::vec2(0.5f * float(i), 0.5f * float(j)), glm::vec2(0.5f * float(i + 1), 0.5f * float(j)),
                          glm::vec2(0.5f * float(i), 0.5f * float(j + 1)), glm::vec2(0.5f * float(i + 1), 0.5f * float(j + 1))};
            g.uvs.push_back(uv);
        }
    }
    return g;
}
} // namespace

TEST_F(Golden, HostMaterialCheckerFromGarmentUvs) {
    VkDevice dev = device().device;
    // The host's material: one uniform buffer at set 1, binding 0.
    headless::Buffer ubo = headless::create_buffer(device(), 48, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT).value();
    const float material[12] = {0.95f, 0.85f, 0.3f, 1.0f, 0.2f, 0.35f, 0.75f, 1.0f, 8.0f, 0.0f, 0.0f, 0.0f};
    std::memcpy(ubo.mapped, material, sizeof material);
    VkDescriptorSetLayoutBinding binding{0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr};
    VkDescriptorSetLayoutCreateInfo sl{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    sl.bindingCount = 1;
    sl.pBindings = &binding;
    VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
    ASSERT_EQ(vkCreateDescriptorSetLayout(dev, &sl, nullptr, &set_layout), VK_SUCCESS);
    const VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1};
    VkDescriptorPoolCreateInfo dp{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    dp.maxSets = 1;
    dp.poolSizeCount = 1;
    dp.pPoolSizes = &size;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    ASSERT_EQ(vkCreateDescriptorPool(dev, &dp, nullptr, &pool), VK_SUCCESS);
    VkDescriptorSetAllocateInfo da{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    da.descriptorPool = pool;
    da.descriptorSetCount = 1;
    da.pSetLayouts = &set_layout;
    VkDescriptorSet set = VK_NULL_HANDLE;
    ASSERT_EQ(vkAllocateDescriptorSets(dev, &da, &set), VK_SUCCESS);
    const VkDescriptorBufferInfo bi{ubo.buffer, 0, 48};
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.dstSet = set;
    w.descriptorCount = 1;
    w.descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
    w.pBufferInfo = &bi;
    vkUpdateDescriptorSets(dev, 1, &w, 0, nullptr);

    vulkan::RendererCreateInfo info;
    info.context = device().context();
    info.features = device().features;
    info.color_format = VK_FORMAT_R8G8B8A8_UNORM;
    info.depth_format = VK_FORMAT_D32_SFLOAT;
    info.fragment_spirv = gf_spv_test_checker_frag;
    info.fragment_spirv_bytes = sizeof(gf_spv_test_checker_frag);
    info.material_set_layouts = &set_layout;
    info.material_set_layout_count = 1;
    Result<vulkan::Renderer*> r = vulkan::create_renderer(info);
    ASSERT_TRUE(r) << r.error().message;

    const CheckerGrid grid = checker_grid();
    vulkan::DrawSettings s = camera({1.5f, -3.5f, 5.0f});
    s.material_sets = &set;
    s.material_set_count = 1;
    headless::Target* t = headless::create_target(device(), kW, kH).value();
    std::array<headless::Image, 2> pictures; // with the garment's UVs, without (each patch's own u, v)
    for (int with_uvs = 1; with_uvs >= 0; --with_uvs) {
        Result<vulkan::PatchBuffer*> pb = vulkan::create_patch_buffer(device().context(), {std::uint32_t(grid.patches.size()), 2});
        ASSERT_TRUE(pb) << pb.error().message;
        ASSERT_TRUE(vulkan::upload(*pb.value(), 0, grid.patches));
        if (with_uvs) ASSERT_TRUE(vulkan::upload_uvs(*pb.value(), 0, grid.uvs));
        EXPECT_TRUE(headless::render(device(), *t, glm::vec4(0.93f, 0.93f, 0.96f, 1.0f), [&](VkCommandBuffer cmd) -> Status {
            Result<vulkan::DrawStats> st = vulkan::record_draw(*r.value(), cmd, *pb.value(), 0, s);
            return st ? Status{} : Status{st.error()};
        }));
        pictures[std::size_t(with_uvs)] = headless::copy_pixels(*t);
        vulkan::destroy_patch_buffer(pb.value());
    }
    std::size_t changed = 0;
    for (std::size_t i = 0; i < pictures[0].rgba.size(); i += 4) changed += std::memcmp(&pictures[0].rgba[i], &pictures[1].rgba[i], 3) != 0;
    EXPECT_GT(changed, std::size_t(kW) * kH / 20) << "the garment's UVs, not each patch's (u, v), place the squares";
    compare_with_golden("host_material_checker", pictures[1]);
    headless::destroy_target(device(), t);
    vulkan::destroy_renderer(r.value());
    vkDestroyDescriptorPool(dev, pool, nullptr);
    vkDestroyDescriptorSetLayout(dev, set_layout, nullptr);
    headless::destroy_buffer(device(), ubo);
}
