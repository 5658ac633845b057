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
#ifdef GREGFOLD_HAVE_GLTF
#include <gregfold/garment_builder.h>
#include <gregfold/gltf.h>
#endif
#include <gregfold/sleeve.h>

#include "../test_util.h"
#include "image_io.h"
#include "render_target.h"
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
        vulkan::destroy_patch_buffer(device().context(), pb);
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
