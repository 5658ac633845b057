// The sleeve: the seed's fold past its limits (docs/fold.md#seed-limits), on a tube of
// patches around a rounded arm, driven by the arm's raise.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include <gregfold/measure.h>
#include <gregfold/sleeve.h>

#include "geometry_util.h"
#include "test_util.h"

using namespace gregfold;

namespace {

const glm::vec3 kJoint{0.0f, 0.0f, 0.0f};

// The shoulder sample's sleeve (SleeveDesc's defaults).
SleeveDesc sample_desc() { return SleeveDesc{}; }

ArmPose raised(double degrees) {
    ArmPose p;
    p.joint = kJoint;
    p.rotation_axis = {0.0f, 0.0f, 1.0f};
    p.angle = float(degrees * std::numbers::pi / 180.0);
    return p;
}

double drive_of(double degrees) { return degrees / 180.0; }

double total_area(const PatchNetwork& net) {
    double a = 0.0;
    for (const Patch& p : net.patches) a += patch_area(p);
    return a;
}

// Raise angles over the motion: up to 180 and back, 37 frames.
std::vector<double> motion() {
    std::vector<double> angles;
    for (int f = 0; f <= 36; ++f) angles.push_back(90.0 * (1.0 - std::cos(2.0 * std::numbers::pi * f / 36.0)));
    return angles;
}

} // namespace

TEST(Sleeve, IsATubeOfAtLeastFourByTwoPatches) {
    Sleeve s = make_sleeve(sample_desc()).value();
    EXPECT_EQ(s.network.patches.size(), 24u);
    EXPECT_EQ(s.network.edges.size(), 8u * 3u + 8u * 2u);
    EXPECT_TRUE(validate(s.network));
    EXPECT_LT(max_g1_error_degrees(s.network).value(), 0.01);
}

TEST(Sleeve, EveryEdgeIsG1AtEveryFrame) {
    Sleeve s = make_sleeve(sample_desc()).value();
    double worst = 0.0;
    for (double deg : motion()) {
        ASSERT_TRUE(update_sleeve(s, raised(deg), drive_of(deg)));
        worst = std::max(worst, max_g1_error_degrees(s.network).value());
    }
    EXPECT_LT(worst, 0.01);
    std::printf("  37 frames, 40 edges: max G1 error %.2e deg\n", worst);
}

TEST(Sleeve, AreaStaysWithinHalfAPercentOfRest) {
    Sleeve s = make_sleeve(sample_desc()).value();
    const double rest = total_area(s.network);
    double worst = 0.0;
    for (double deg : motion()) {
        ASSERT_TRUE(update_sleeve(s, raised(deg), drive_of(deg)));
        worst = std::max(worst, std::abs(total_area(s.network) - rest) / rest);
    }
    EXPECT_LT(worst, 0.005);
    std::printf("  max |area drift| over the motion %.3f%%\n", 100.0 * worst);
}

TEST(Sleeve, FoldWithoutTheAreaStepWouldGrowTheCloth) {
    // What step 3 corrects: the fold alone adds cloth.
    SleeveDesc d = sample_desc();
    Sleeve s = make_sleeve(d).value();
    const double rest = total_area(s.network);
    const SleeveUpdate u = update_sleeve(s, raised(180), 1.0).value();
    EXPECT_GT(u.slide, 0.05) << "the rings slid in to give the cloth back";
    EXPECT_GT(u.area_iterations, 1);
    EXPECT_LT(std::abs(total_area(s.network) - rest) / rest, 0.005);
}

TEST(Sleeve, FollowsTheArm) {
    Sleeve s = make_sleeve(sample_desc()).value();
    const SleeveUpdate u = update_sleeve(s, raised(90), 0.0).value(); // no fold: skinning (and the area step)
    // The cuff ring has weight 1: rotated with the arm, now pointing along +x,
    // less the slide that gave back the area the skinning's bend took.
    const int last = s.rings - 1;
    glm::vec3 centre(0.0f);
    for (int c = 0; c < s.columns; c += 3) centre += s.lattice[std::size_t(last * s.columns + c)];
    centre /= float(s.around());
    EXPECT_NEAR(centre.x, 4.5f - float(u.slide), 1e-3f);
    EXPECT_LT(std::abs(u.slide), 0.05);
    EXPECT_NEAR(centre.y, 0.0f, 1e-3f);
}

TEST(Sleeve, FoldIsDeepestOnTheLateralSideAndFadesAround) {
    Sleeve s = make_sleeve(sample_desc()).value();
    ASSERT_TRUE(update_sleeve(s, raised(120), 1.0));
    // How far each seam vertex's S0 crossing point left the skinned rest: compare with fold 0.
    Sleeve flat = make_sleeve(sample_desc()).value();
    ASSERT_TRUE(update_sleeve(flat, raised(120), 0.0));
    const int seam = 3 * s.desc.fold_row;
    std::vector<float> moved;
    for (int v = 0; v < s.desc.around; ++v) {
        const std::size_t i = std::size_t((seam - 1) * s.columns + 3 * v);
        moved.push_back(glm::length(s.lattice[i] - flat.lattice[i]));
    }
    EXPECT_GT(moved[0], moved[1]);
    EXPECT_GT(moved[1], moved[2]);
    EXPECT_LT(moved[4], 0.02f * moved[0]) << "the medial side barely folds";
    EXPECT_NEAR(moved[1], moved[7], 1e-4f) << "symmetric about the lateral side";
}

TEST(Sleeve, CrossSectionTucksUnderOnTheLateralSide) {
    Sleeve s = make_sleeve(sample_desc()).value();
    ASSERT_TRUE(update_sleeve(s, raised(180), 1.0));
    // The cross-section through the lateral seam vertex: the u=0 edges of
    // column 0 in rows 0 and 1, in the plane of the arm axis (x) and the
    // outward normal (y) there.
    const glm::vec3 arm = glm::vec3(0, 1, 0); // raised 180 degrees: down the arm is +y
    const Patch& p0 = s.network.patches[0];
    const Patch& p1 = s.network.patches[std::size_t(s.desc.around)];
    float peak = -1e9f, trough = 1e9f;
    const float seam_x = glm::dot(p0.at(0, 3), arm);
    for (int i = 0; i <= 200; ++i) {
        const float t = float(i) / 200.0f;
        peak = std::max(peak, glm::dot(evaluate(p0, 0.0f, t).position, arm));
        trough = std::min(trough, glm::dot(evaluate(p1, 0.0f, t).position, arm));
    }
    const float row = s.desc.length / float(s.desc.along);
    EXPECT_GT(peak, seam_x);
    EXPECT_LT(trough, seam_x);
    EXPECT_GT(peak - trough, 0.05f * row) << "backtrack over 5% of a row";
    std::printf("  lateral cross-section at 180 deg: backtrack %.3f (%.1f%% of a row)\n", peak - trough,
                100.0f * (peak - trough) / row);
}

TEST(Sleeve, IntersectionCheckFindsCrossingSheets) {
    // The check itself: two patches through each other are found, two
    // stacked ones are not.
    std::array<glm::vec3, 16> a, b, c;
    for (int k = 0; k < 16; ++k) {
        const float x = float(k % 4), y = float(k / 4);
        a[k] = {x, y, 0.0f};
        b[k] = {1.3f, y, x - 1.37f}; // vertical sheet through a (off a's grid lines)
        c[k] = {x, y, 0.3f};        // parallel above a
    }
    PatchNetwork crossing{{make_bezier_patch(a), make_bezier_patch(b)}, {}};
    PatchNetwork stacked{{make_bezier_patch(a), make_bezier_patch(c)}, {}};
    EXPECT_GT(test::count_crossings(test::tessellate(crossing, 8), 1e-5f), 0u);
    EXPECT_EQ(test::count_crossings(test::tessellate(stacked, 8), 1e-5f), 0u);
}

TEST(Sleeve, TuckedClothNeverPokesThroughTheClothAbove) {
    Sleeve s = make_sleeve(sample_desc()).value();
    std::size_t worst = 0, triangles = 0;
    for (double deg : motion()) { // every frame of the motion
        ASSERT_TRUE(update_sleeve(s, raised(deg), drive_of(deg)));
        const test::TriangleSoup soup = test::tessellate(s.network, 16);
        triangles = soup.triangles.size();
        std::vector<std::uint64_t> pairs;
        const std::size_t crossings = test::count_crossings(soup, 1e-4f, &pairs);
        EXPECT_EQ(crossings, 0u) << "at " << deg << " degrees";
        std::map<std::pair<int, int>, int> by_patch;
        for (std::uint64_t pr : pairs) ++by_patch[{int((pr >> 32) / 512), int((pr & 0xffffffffu) / 512)}];
        for (auto [k, c] : by_patch) std::printf("    %.0f deg: patches %d x %d: %d pairs\n", deg, k.first, k.second, c);
        worst = std::max(worst, crossings);
    }
    std::printf("  %zu triangles a frame at level 16, crossing pairs at worst: %zu\n", triangles, worst);
}

TEST(Sleeve, BadDescriptionsAndInputsAreErrors) {
    SleeveDesc d = sample_desc();
    d.around = 3;
    EXPECT_NE(make_sleeve(d).error().message.find("around"), std::string::npos);
    d = sample_desc();
    d.fold_row = 3;
    EXPECT_NE(make_sleeve(d).error().message.find("fold_row"), std::string::npos);
    d = sample_desc();
    d.axis = {0.0f, -2.0f, 0.0f};
    EXPECT_FALSE(make_sleeve(d));
    d = sample_desc();
    d.skin_blend_length = 10.0f;
    EXPECT_NE(make_sleeve(d).error().message.find("skin_blend_length"), std::string::npos);
    Sleeve s = make_sleeve(sample_desc()).value();
    EXPECT_EQ(update_sleeve(s, raised(90), std::nan("")).error().code, ErrorCode::non_finite);
    ArmPose p = raised(90);
    p.rotation_axis = glm::vec3(0.0f);
    EXPECT_FALSE(update_sleeve(s, p, 0.5));
}

TEST(Sleeve, WithoutTheSeamCorrectionNothingTucksUnder) {
    // The tuck is the correction's doing: without b0 = -a0 the row below
    // does not go back under the lifted row.
    SleeveDesc d = sample_desc();
    d.seam_correction = false;
    Sleeve s = make_sleeve(d).value();
    ASSERT_TRUE(update_sleeve(s, raised(180), 1.0));
    EXPECT_LT(max_g1_error_degrees(s.network).value(), 0.01) << "still G1: connect_all planarises every vertex";
    const glm::vec3 arm(0, 1, 0);
    const Patch& p1 = s.network.patches[std::size_t(s.desc.around)];
    const float seam_x = glm::dot(p1.at(0, 0), arm);
    float trough = 1e9f;
    for (int i = 0; i <= 200; ++i) trough = std::min(trough, glm::dot(evaluate(p1, 0.0f, float(i) / 200.0f).position, arm));
    EXPECT_GE(trough, seam_x - 1e-4f);
}

TEST(Sleeve, RowLengthsPlaceTheSeamRingWhereTheFirstRowsEnd) {
    // A shorter first row moves the seam, and so the fold, towards the shoulder.
    SleeveDesc d = sample_desc();
    d.row_lengths = {0.9f, 1.9f, 1.4f};
    Sleeve s = make_sleeve(d).value();
    const auto ring_along = [&](int ring) {
        return glm::dot(s.rest[std::size_t(ring) * std::size_t(s.columns)] - d.top_center, d.axis);
    };
    EXPECT_NEAR(ring_along(3 * d.fold_row), 0.9f, 1e-5f);
    EXPECT_NEAR(ring_along(2), 0.6f, 1e-5f) << "A, a third of the first row from the seam";
    EXPECT_NEAR(ring_along(4), 0.9f + 1.9f / 3.0f, 1e-5f) << "B, a third of the second row from the seam";
    EXPECT_NEAR(ring_along(s.rings - 1), d.length, 1e-5f);
    EXPECT_LT(max_g1_error_degrees(s.network).value(), 0.01);
}

TEST(Sleeve, EvenRowLengthsAreTheDefaultsSleeve) {
    SleeveDesc d = sample_desc();
    d.row_lengths.assign(std::size_t(d.along), d.length / float(d.along));
    const Sleeve even = make_sleeve(d).value(), plain = make_sleeve(sample_desc()).value();
    for (std::size_t i = 0; i < plain.rest.size(); ++i) EXPECT_NEAR(glm::length(even.rest[i] - plain.rest[i]), 0.0f, 1e-5f) << i;
}

TEST(Sleeve, RowLengthsOfTheWrongCountOrSumAreErrors) {
    SleeveDesc d = sample_desc();
    d.row_lengths = {1.0f, 3.2f};
    EXPECT_NE(make_sleeve(d).error().message.find("row_lengths has 2 entries"), std::string::npos);
    d.row_lengths = {1.0f, 1.0f, 1.0f};
    EXPECT_NE(make_sleeve(d).error().message.find("row_lengths sum"), std::string::npos);
    d.row_lengths = {-1.0f, 3.0f, 2.2f};
    EXPECT_NE(make_sleeve(d).error().message.find("row_lengths[0]"), std::string::npos);
}
