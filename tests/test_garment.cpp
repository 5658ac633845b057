// The garment runtime (docs/fold.md#garment-runtime): the shoulder sample's
// sleeve worn on an arm capsule and a shoulder sphere, driven only by joint
// matrices, over the whole motion; and a garment built from a mesh.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <gregfold/garment.h>
#include <gregfold/measure.h>

#include "../engine/core/src/garment_area.h"
#include "../engine/core/src/garment_surface.h"
#include "../engine/core/src/skinning_detail.h"
#include "geometry_util.h"
#include "test_pool.h"

using namespace gregfold;

namespace {

constexpr float kArmRadius = 0.72f; // the shoulder sample's arm (samples/shoulder/scene.h)

// The sample's arm and shoulder about the sleeve's joint (the origin): the
// upper arm a capsule on the arm joint, the shoulder ball a sphere on the torso.
BodyConstraintDesc arm_and_shoulder() {
    BodyConstraintDesc b;
    b.capsules.push_back({1, {0.0f, 0.0f, 0.0f}, {0.0f, -4.4f, 0.0f}, kArmRadius});
    b.capsules.push_back({0, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f}, 0.8f});
    return b;
}

Garment sleeve_garment(const BodyConstraintDesc& body = arm_and_shoulder()) {
    Result<Garment> g = garment_from_sleeve(make_sleeve(SleeveDesc{}).value(), body);
    EXPECT_TRUE(g) << g.error().message;
    return std::move(g.value());
}

ArmPose raised(double degrees) {
    ArmPose p;
    p.angle = float(degrees * std::numbers::pi / 180.0);
    return p;
}

// Raise angles over the motion: up to 180 and back, 37 frames.
std::vector<double> motion() {
    std::vector<double> angles;
    for (int f = 0; f <= 36; ++f) angles.push_back(90.0 * (1.0 - std::cos(2.0 * std::numbers::pi * f / 36.0)));
    return angles;
}

double total_area(const PatchNetwork& net) {
    double a = 0.0;
    for (const Patch& p : net.patches) a += patch_area(p);
    return a;
}

// The worst penetration over the motion, on every patch's 17 x 17 grid
// (level 16); nearest: the smallest distance of a sample to the proxy.
double worst_penetration_over_the_motion(Garment& g, double* worst_at = nullptr, double* nearest = nullptr) {
    double worst = 0.0;
    for (double deg : motion()) {
        const std::array<glm::mat4, 2> joints = sleeve_joint_matrices(raised(deg));
        EXPECT_TRUE(update_garment(g, joints));
        const Penetration pen = measure_penetration(g.network.patches, g.posed_body, 17).value();
        if (pen.worst_percent > worst && worst_at) *worst_at = deg;
        if (nearest) *nearest = std::min(*nearest, pen.min_clearance);
        worst = std::max(worst, pen.worst_percent);
    }
    return worst;
}

// A tube like the sleeve as a triangle mesh (quads written as two
// triangles), skinned to a torso and an arm joint, its fold ring painted.
TriangleMesh tube_mesh(int around, int rings) {
    TriangleMesh m;
    for (int r = 0; r < rings; ++r) {
        const float along = 4.2f * float(r) / float(rings - 1);
        const float x = std::clamp(along / 2.8f, 0.0f, 1.0f);
        const float w = 0.75f + 0.25f * x * x * (3.0f - 2.0f * x);
        for (int k = 0; k < around; ++k) {
            const float a = 2.0f * std::numbers::pi_v<float> * float(k) / float(around);
            m.positions.push_back({1.05f * std::cos(a), -0.3f - along, 1.05f * std::sin(a)});
            m.joints.push_back({0, 1, 0, 0});
            m.weights.push_back({1.0f - w, w, 0.0f, 0.0f});
            m.fold.push_back(r == rings / 3 ? std::max(0.05f, std::pow(0.5f * (1.0f + std::cos(a)), 2.0f)) : 0.0f);
        }
    }
    for (int r = 0; r + 1 < rings; ++r) {
        for (int k = 0; k < around; ++k) {
            const auto at = [&](int rr, int kk) { return std::uint32_t(rr * around + (kk % around)); };
            m.indices.insert(m.indices.end(), {at(r, k), at(r, k + 1), at(r + 1, k + 1), at(r, k), at(r + 1, k + 1), at(r + 1, k)});
        }
    }
    return m;
}

} // namespace

TEST(Garment, SleeveGarmentHasTheSleevesSeamSkinAndDriver) {
    const Garment g = sleeve_garment();
    ASSERT_EQ(g.seams.size(), 1u);
    EXPECT_EQ(g.seams[0].fold.vertices.size(), 8u) << "the ring seam";
    float heaviest = 0.0f, lightest = 1.0f;
    for (const NetworkFold::Vertex& v : g.seams[0].fold.vertices) {
        heaviest = std::max(heaviest, v.weight);
        lightest = std::min(lightest, v.weight);
    }
    EXPECT_EQ(heaviest, 1.0f) << "the sleeve's fold weights: all on the lateral side";
    EXPECT_LT(lightest, 1e-6f) << "none on the medial side";
    EXPECT_EQ(g.joint_count, 2u) << "torso and arm";
    EXPECT_EQ(g.network.patches.size(), 24u);
    EXPECT_EQ(g.constraint.clusters.size(), 8u) << "one V, A, B cluster a seam vertex";
    EXPECT_EQ(g.area.held_patches.size(), 24u) << "every row is within three steps of the seam";
}

TEST(Garment, AtRestItIsTheRestNetwork) {
    Garment g = sleeve_garment();
    Result<GarmentFrame> f = update_garment(g, sleeve_joint_matrices(raised(0)));
    ASSERT_TRUE(f) << f.error().message;
    EXPECT_EQ(f.value().drives[0], 0.0);
    EXPECT_EQ(f.value().surface_iterations, 0);
    float worst = 0.0f;
    for (std::size_t p = 0; p < g.rest.patches.size(); ++p) {
        for (int k = 0; k < kPatchPoints; ++k) {
            worst = std::max(worst, glm::length(g.network.patches[p].points[std::size_t(k)] - g.rest.patches[p].points[std::size_t(k)]));
        }
    }
    EXPECT_LT(worst, 1e-5f);
}

TEST(Garment, TessellatedClothStaysOutsideTheBodyOverTheMotion) {
    Garment g = sleeve_garment();
    double at = 0.0, nearest = 1e9;
    const double worst = worst_penetration_over_the_motion(g, &at, &nearest);
    EXPECT_LE(worst, 0.5) << "% of the arm's radius, at " << at << " degrees";
    std::printf("  worst penetration over the motion (level 16): %.4f%% of the arm's radius; nearest sample %.4f outside "
                "(clearance %.3f)\n",
                worst, nearest, double(g.body.clearance));
}

TEST(Garment, ControlPointsAloneWouldLeaveTheSurfaceInTheArm) {
    // The constraint on the control points only (no surface iterations): the
    // surface between them sags into the arm where the cloth wraps it, as
    // Body.ControlPointsOutsideDoNotKeepTheSurfaceOutside predicts (with no
    // surface iterations the held patches raise no margins either).
    BodyConstraintDesc points_only = arm_and_shoulder();
    points_only.surface_iterations = 0;
    Garment g = sleeve_garment(points_only);
    const double worst = worst_penetration_over_the_motion(g);
    EXPECT_GT(worst, 0.5);
    // And with no body at all, the sleeve's lagging cloth lies deep in the arm.
    Garment bare = sleeve_garment(BodyConstraintDesc{});
    double deepest = 0.0;
    std::vector<PosedCapsule> arm(2);
    for (double deg : motion()) {
        ASSERT_TRUE(update_garment(bare, sleeve_joint_matrices(raised(deg))));
        const std::array<glm::mat4, 2> joints = sleeve_joint_matrices(raised(deg));
        ASSERT_TRUE(pose_capsules(arm_and_shoulder().capsules, joints, arm));
        deepest = std::max(deepest, measure_penetration(bare.network.patches, arm, 17).value().worst_percent);
    }
    EXPECT_GT(deepest, 20.0);
    std::printf("  worst penetration: control points only %.2f%%, no body %.1f%% of the arm's radius\n", worst, deepest);
}

TEST(Garment, EveryEdgeIsG1AtEveryFrame) {
    Garment g = sleeve_garment();
    double worst = 0.0;
    for (double deg : motion()) {
        ASSERT_TRUE(update_garment(g, sleeve_joint_matrices(raised(deg))));
        worst = std::max(worst, max_g1_error_degrees(g.network).value());
        EXPECT_TRUE(validate(g.network)) << "watertight at " << deg << " degrees";
    }
    EXPECT_LT(worst, 0.01);
    std::printf("  max G1 error over the motion (%zu edges): %.2e degrees\n", g.network.edges.size(), worst);
}

TEST(Garment, AreaStaysWithinHalfAPercentOfRest) {
    Garment g = sleeve_garment();
    const double rest = total_area(g.rest);
    double worst = 0.0;
    for (double deg : motion()) {
        Result<GarmentFrame> f = update_garment(g, sleeve_joint_matrices(raised(deg)));
        ASSERT_TRUE(f);
        const double drift = 100.0 * (total_area(g.network) - rest) / rest;
        // The report's 64-node rule (the area step's) against patch_area's
        // finer one: on the lip's tight turn the coarse rule reads up to 0.26
        // points low, and the area step holds what it reads
        // (docs/fold.md#area-hold).
        EXPECT_NEAR(f.value().area_drift_percent, drift, 0.3) << "the reported drift, at " << deg << " degrees";
        worst = std::max(worst, std::abs(drift));
    }
    EXPECT_LT(worst, 0.5);
    std::printf("  max area drift over the motion: %.3f%% of rest\n", worst);
}

TEST(Garment, TuckedClothNeverPokesThroughTheClothAbove) {
    Garment g = sleeve_garment();
    std::size_t worst = 0;
    for (double deg : motion()) {
        ASSERT_TRUE(update_garment(g, sleeve_joint_matrices(raised(deg))));
        const std::size_t crossings = test::count_crossings(test::tessellate(g.network, 16), 1e-4f);
        EXPECT_EQ(crossings, 0u) << "at " << deg << " degrees";
        worst = std::max(worst, crossings);
    }
    std::printf("  crossing triangle pairs at worst (level 16): %zu\n", worst);
}

TEST(Garment, FoldStillTucksUnderOnTheBody) {
    // The lateral cross-section at 180 degrees, as Sleeve.CrossSectionTucksUnderOnTheLateralSide,
    // reached by raising the arm (at a half turn the skin's way round is the way it came).
    Garment g = sleeve_garment();
    for (double deg : motion()) {
        ASSERT_TRUE(update_garment(g, sleeve_joint_matrices(raised(deg))));
        if (deg == 180.0) break;
    }
    const glm::vec3 down_the_arm(0.0f, 1.0f, 0.0f);
    const Patch& lifted = g.network.patches[0];
    const Patch& tucked = g.network.patches[8];
    float peak = -1e9f, trough = 1e9f;
    for (int i = 0; i <= 200; ++i) {
        const float t = float(i) / 200.0f;
        peak = std::max(peak, glm::dot(evaluate(lifted, 0.0f, t).position, down_the_arm));
        trough = std::min(trough, glm::dot(evaluate(tucked, 0.0f, t).position, down_the_arm));
    }
    const float row = 4.2f / 3.0f;
    EXPECT_GT(peak - trough, 0.05f * row) << "backtrack over 5% of a row";
    std::printf("  lateral cross-section at 180 deg on the body: backtrack %.3f (%.1f%% of a row)\n", peak - trough,
                100.0f * (peak - trough) / row);
}

TEST(Garment, DriveReadFromJointMatricesIsTheCurveOfTheRaise) {
    Garment g = sleeve_garment();
    JointAngleDriver eased = g.seams[0].driver;
    eased.curve = DriveCurve::smoothstep;
    eased.angle_from = float(std::numbers::pi / 6.0);
    eased.angle_to = float(5.0 * std::numbers::pi / 6.0);
    // The whole body turned (the torso's reference turns with it): only the
    // arm's raise relative to the torso counts.
    const glm::mat4 turn = glm::rotate(glm::mat4(1.0f), 0.7f, glm::normalize(glm::vec3(0.3f, 1.0f, 0.2f)));
    for (double deg = 0.0; deg <= 180.0; deg += 7.5) {
        const std::array<glm::mat4, 2> still = sleeve_joint_matrices(raised(deg));
        const std::array<glm::mat4, 2> turned{turn * still[0], turn * still[1]};
        const double x = std::clamp((deg - 30.0) / 120.0, 0.0, 1.0);
        EXPECT_NEAR(drive_from_pose(g.seams[0].driver, turned).value(), deg / 180.0, 1e-5) << deg;
        EXPECT_NEAR(drive_from_pose(eased, turned).value(), x * x * (3.0 - 2.0 * x), 1e-5) << deg;
        Result<GarmentFrame> f = update_garment(g, still);
        ASSERT_TRUE(f);
        EXPECT_NEAR(f.value().drives[0], deg / 180.0, 1e-5);
        EXPECT_NEAR(f.value().fold_amounts[0], double(g.seams[0].fold.max_fold) * deg / 180.0, 2e-5) << "max_fold * drive";
    }
}

TEST(Garment, DriveOverrideReplacesTheDriver) {
    Garment g = sleeve_garment();
    const double drive = 0.3;
    GarmentUpdateOptions o;
    o.drive_override = std::span(&drive, 1);
    Result<GarmentFrame> f = update_garment(g, sleeve_joint_matrices(raised(150)), o);
    ASSERT_TRUE(f);
    EXPECT_EQ(f.value().drives[0], 0.3);
}

TEST(Garment, ReportsItsFiguresEachFrame) {
    Garment g = sleeve_garment();
    Result<GarmentFrame> f = update_garment(g, sleeve_joint_matrices(raised(160)));
    ASSERT_TRUE(f);
    const GarmentFrame& r = f.value();
    EXPECT_GT(r.max_g1_error_degrees, 0.0);
    EXPECT_LE(r.max_g1_error_degrees, max_g1_error_degrees(g.network).value() + 1e-9) << "fewer points an edge";
    EXPECT_LT(std::abs(r.held_area_drift_percent), 0.01);
    EXPECT_GE(r.min_surface_clearance, 0.5 * double(g.body.clearance));
    EXPECT_GT(r.slide, 0.0) << "the fold takes cloth: the rest slides towards the seam";
    EXPECT_LT(r.min_point_clearance, r.min_surface_clearance) << "twins fall inside where the cloth wraps the arm";
    std::printf("  at 160 deg: G1 %.1e deg, area %.3f%%, held %.4f%%, clearance points %.3f surface %.4f, %d area trials, "
                "%d surface re-runs\n",
                r.max_g1_error_degrees, r.area_drift_percent, r.held_area_drift_percent, r.min_point_clearance,
                r.min_surface_clearance, r.area_evaluations, r.surface_iterations);
}

namespace {

// A 40 x 16 sleeve on the arm and shoulder: enough patches that the
// per-patch steps are cut into several chunks (512 patches a chunk).
Garment long_sleeve_garment(SkinMethod method = SkinMethod::dual_quaternion) {
    SleeveDesc d;
    d.length *= 16.0f / float(d.along);
    d.around = 40;
    d.along = 16;
    BodyConstraintDesc body;
    body.capsules.push_back({1, {0.0f, 0.0f, 0.0f}, {0.0f, -4.4f * 4.0f, 0.0f}, kArmRadius});
    body.capsules.push_back({0, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f}, 0.8f});
    return garment_from_sleeve(make_sleeve(d).value(), body, method).value();
}

bool same_bits(const GarmentFrame& a, const GarmentFrame& b) {
    const double x[] = {a.max_g1_error_degrees, a.area_drift_percent, a.held_area_drift_percent, a.min_point_clearance,
                        a.min_surface_clearance, a.slide};
    const double y[] = {b.max_g1_error_degrees, b.area_drift_percent, b.held_area_drift_percent, b.min_point_clearance,
                        b.min_surface_clearance, b.slide};
    return std::memcmp(x, y, sizeof(x)) == 0 && a.area_evaluations == b.area_evaluations &&
           a.surface_iterations == b.surface_iterations;
}

// Summed over the motion, for the callers' own expectations.
struct MotionCounts {
    int area_evaluations = 0; // of the first garment
    int region_trials = 0;    // of the first garment
    int other_region_trials = 0; // of the second
};

// Runs both garments through the motion side by side: at every frame their
// figures and control points must agree to the bit.
void expect_same_frames_over_the_motion(Garment& one, Garment& two, MotionCounts& counts) {
    for (double deg : motion()) {
        const std::array<glm::mat4, 2> joints = sleeve_joint_matrices(raised(deg));
        Result<GarmentFrame> a = update_garment(one, joints), b = update_garment(two, joints);
        ASSERT_TRUE(a && b);
        EXPECT_TRUE(same_bits(a.value(), b.value())) << "at " << deg << " deg";
        ASSERT_EQ(std::memcmp(one.network.patches.data(), two.network.patches.data(),
                              one.network.patches.size() * sizeof(Patch)),
                  0)
            << "control points at " << deg << " deg";
        counts.area_evaluations += a.value().area_evaluations;
        counts.region_trials += a.value().region_trials;
        counts.other_region_trials += b.value().region_trials;
    }
}

} // namespace

TEST(Garment, OnAJobSystemEveryFrameIsBitwiseTheOneThreadFrame) {
    for (SkinMethod method : {SkinMethod::dual_quaternion, SkinMethod::linear_blend}) {
        Garment one = long_sleeve_garment(method), two = long_sleeve_garment(method);
        ASSERT_GT(two.rest.patches.size(), 512u) << "more than one chunk";
        ASSERT_GT(two.region.edges.size(), 192u) << "more than one chunk of the region trials' edges";
        ASSERT_GT(two.area.held_patches.size(), 64u) << "more than one chunk of the held patches sampled first";
        test::TestPool pool(1);
        two.plan.parallel_for = pool.parallel_for();
        MotionCounts counts;
        ASSERT_NO_FATAL_FAILURE(expect_same_frames_over_the_motion(one, two, counts));
        EXPECT_GT(pool.runs.load(), 0) << "the job system was used";
        EXPECT_GT(counts.area_evaluations, int(motion().size())) << "the area step ran trials past the first";
    }
}

// A patch lying on a cylinder about the y axis: its 4 x 4 grid at radius
// `radius` over `span` radians from `start`, `length` along -y from y0, each
// point moved by up to `noise` (twins equal: the bicubic patch of the grid).
Patch cylinder_patch(std::mt19937& rng, glm::vec3 origin, float radius, float start, float span, float y0, float length, float noise) {
    std::uniform_real_distribution<float> jitter(-noise, noise);
    Patch p;
    for (int j = 0; j < 4; ++j) {
        for (int i = 0; i < 4; ++i) {
            const float a = start + span * float(i) / 3.0f;
            p.at(i, j) = origin + glm::vec3(radius * std::cos(a) + jitter(rng), y0 - length * float(j) / 3.0f + jitter(rng),
                                            radius * std::sin(a) + jitter(rng));
        }
    }
    for (int j = 1; j <= 2; ++j) {
        for (int i = 1; i <= 2; ++i) p.at(i, j, 1) = p.at(i, j, 0);
    }
    return p;
}

// A 100 x 6 sleeve: patches narrow enough (3.6 degrees round the arm) that
// the hull bound is within 0.001 of the nearest sample, in two chunks.
Garment fine_sleeve_garment(BodyConstraintDesc body = arm_and_shoulder()) {
    SleeveDesc d;
    d.length *= 6.0f / float(d.along);
    d.around = 100;
    d.along = 6;
    body.capsules[0].b.y *= 2.0f;
    return garment_from_sleeve(make_sleeve(d).value(), body).value();
}

// The surface figure by brute force: every sample of every pair (patch,
// capsule) the check looks at (the sphere about the patch's centre holding
// its control points within the clearance of the capsule), none skipped.
double nearest_sample_of_every_looked_at_patch(const Garment& g) {
    const int n = g.body.surface_samples;
    const GridBasis basis = make_grid_basis(n, n).value();
    std::vector<glm::vec3> positions(std::size_t(n * n)), normals(positions.size());
    double nearest = std::numeric_limits<double>::infinity();
    for (const Patch& patch : g.network.patches) {
        glm::vec3 centre(0.0f);
        for (const glm::vec3& q : patch.points) centre += q;
        centre /= float(kPatchPoints);
        float reach = 0.0f;
        for (const glm::vec3& q : patch.points) reach = std::max(reach, signed_distance(PosedCapsule{centre, centre, 0.0f}, q));
        EXPECT_TRUE(evaluate_grid(basis, std::span(&patch, 1), positions, normals));
        for (const PosedCapsule& c : g.posed_body) {
            if (double(signed_distance(c, centre) - reach) > double(g.body.clearance)) continue;
            for (const glm::vec3& s : positions) nearest = std::min(nearest, double(signed_distance(c, s)));
        }
    }
    return nearest;
}

TEST(Garment, SurfaceBoundIsNeverAboveASampleAndOnNarrowPatchesWithinASagOfTheNearest) {
    // docs/fold.md#surface-bound: patches on, inside and outside an arm
    // capsule and a shoulder sphere, near the origin and 100 units from it
    // (where the slack covers float rounding), narrow and wide, smooth and
    // rough. The bound must be at most every sample's distance on the
    // check's 8 x 8 grid and on a 33 x 33 one; on narrow smooth patches near
    // the origin, along the arm's side, it must be within 0.002 of the
    // nearest (so a bound wrongly raised by that much fails here).
    std::mt19937 rng(13);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    const GridBasis coarse = make_grid_basis(8, 8).value(), fine = make_grid_basis(33, 33).value();
    std::vector<glm::vec3> positions(33 * 33), normals(positions.size());
    int bounded = 0, tight = 0;
    for (float offset : {0.0f, 100.0f}) {
        const glm::vec3 o(offset, -0.5f * offset, 0.25f * offset);
        const std::array<PosedCapsule, 2> body = {PosedCapsule{o, o + glm::vec3(0.0f, -4.4f, 0.0f), kArmRadius},
                                                  PosedCapsule{o, o, 0.8f}};
        for (int n = 0; n < 400; ++n) {
            const bool narrow = n % 2 == 0, smooth = n % 4 < 2;
            const float span = narrow ? 0.0628f : 0.2f + 0.6f * unit(rng);
            const float radius = kArmRadius + (-0.05f + 0.15f * unit(rng));
            const float y0 = 0.3f - 4.0f * unit(rng), length = 0.1f + 1.4f * unit(rng);
            const bool along_the_side = y0 <= 0.0f && y0 - length >= -4.4f; // not round an end of the arm
            const Patch patch = cylinder_patch(rng, o, radius, 6.2832f * unit(rng), span, y0, length, smooth ? 0.0f : 0.01f);
            double bounds[2];
            ASSERT_EQ(detail::surface_bounds(&patch, 1, body, 0.02f, bounds), 1u);
            for (std::size_t k = 0; k < body.size(); ++k) {
                if (!std::isfinite(bounds[k])) continue;
                ++bounded;
                double nearest = std::numeric_limits<double>::infinity();
                for (const GridBasis* basis : {&coarse, &fine}) {
                    const std::size_t count = std::size_t(basis->nu * basis->nv);
                    ASSERT_TRUE(evaluate_grid(*basis, std::span(&patch, 1), std::span(positions).first(count),
                                              std::span(normals).first(count)));
                    for (std::size_t i = 0; i < count; ++i) {
                        const double d = double(signed_distance(body[k], positions[i]));
                        ASSERT_LE(bounds[k], d) << "patch " << n << " capsule " << k << " offset " << offset;
                        nearest = std::min(nearest, d);
                    }
                }
                if (narrow && smooth && along_the_side && offset == 0.0f && k == 0) {
                    ++tight;
                    EXPECT_LT(nearest - bounds[k], 0.002) << "patch " << n;
                }
            }
        }
    }
    EXPECT_GT(bounded, 400);
    EXPECT_GT(tight, 50);
}

TEST(Garment, SurfaceFigureIsTheNearestOfEverySampleAlthoughMostPatchesAreNotSampled) {
    // The check samples only pairs whose hull bound can matter
    // (docs/fold.md#surface-bound); over the motion, with frames where
    // samples fall below the clearance and margins are raised, its figure is
    // the brute-force minimum to the bit, on one chunk and on several.
    // With the held patches sampled first and without (re-runs then).
    for (bool long_sleeve : {false, true}) {
        for (bool held_first : {true, false}) {
            Garment g = long_sleeve ? fine_sleeve_garment() : sleeve_garment();
            g.body.sample_held_first = held_first;
            int raised_frames = 0;
            for (double deg : motion()) {
                Result<GarmentFrame> f = update_garment(g, sleeve_joint_matrices(raised(deg)));
                ASSERT_TRUE(f);
                raised_frames += f.value().surface_iterations > 0 ? 1 : 0;
                EXPECT_EQ(f.value().min_surface_clearance, nearest_sample_of_every_looked_at_patch(g))
                    << (long_sleeve ? "100 x 6" : "8 x 3") << (held_first ? ", held first" : "") << " at " << deg << " deg";
            }
            if (!long_sleeve && !held_first) {
                EXPECT_GT(raised_frames, 0) << "some frames re-ran steps 3-5 for samples nearer than the clearance";
            }
        }
    }
}

TEST(Garment, PointClearanceIsTheNearestOfEveryControlPointAlthoughMostPatchesAreSkipped) {
    // The figure skips patches whose bound from the surface check is above
    // the nearest control point found so far: over the motion it must be
    // the smallest signed distance of every control point, to the bit, on
    // one chunk and on several.
    for (bool long_sleeve : {false, true}) {
        Garment g = long_sleeve ? fine_sleeve_garment() : sleeve_garment();
        for (double deg : motion()) {
            Result<GarmentFrame> f = update_garment(g, sleeve_joint_matrices(raised(deg)));
            ASSERT_TRUE(f);
            double nearest = std::numeric_limits<double>::infinity();
            for (const Patch& p : g.network.patches) {
                for (const glm::vec3& q : p.points) nearest = std::min(nearest, double(signed_distance(g.posed_body, q).distance));
            }
            EXPECT_EQ(f.value().min_point_clearance, nearest) << (long_sleeve ? "100 x 6" : "8 x 3") << " at " << deg << " deg";
        }
    }
}

TEST(Garment, SurfaceFigureFindsSamplesInsideTheClearanceAsTheArmGrowsThroughTheCloth) {
    // No re-runs: the check only measures, so samples nearer than the
    // clearance (and inside the arm) stay; as the arm grows past the
    // cloth the bound must never skip the patch holding the nearest one,
    // on the sleeve's wide patches and on narrow ones, whose bounds are
    // within 0.001 of their nearest samples.
    int inside = 0, outside = 0;
    for (bool fine : {false, true}) {
        for (float radius : {0.70f, 0.74f, 0.78f, 0.82f, 0.86f, 0.90f, 0.95f}) {
            BodyConstraintDesc body = arm_and_shoulder();
            body.capsules[0].radius = radius;
            body.surface_iterations = 0;
            Garment g = fine ? fine_sleeve_garment(body) : sleeve_garment(body);
            for (double deg : {0.0, 60.0, 120.0, 180.0}) {
                Result<GarmentFrame> f = update_garment(g, sleeve_joint_matrices(raised(deg)));
                ASSERT_TRUE(f);
                EXPECT_EQ(f.value().min_surface_clearance, nearest_sample_of_every_looked_at_patch(g))
                    << (fine ? "100 x 6" : "8 x 3") << ", radius " << radius << " at " << deg;
                (f.value().min_surface_clearance < double(body.clearance) ? inside : outside) += 1;
            }
        }
    }
    EXPECT_GT(inside, 0) << "some frames have samples nearer than the clearance";
    EXPECT_GT(outside, 0) << "and some have none";
}

TEST(Garment, RegionTrialsGiveTheFramesOfWholeTrials) {
    // The area step's trials run on the held patches' region (TrialRegion),
    // the last again on everything. With the region emptied every trial is
    // a whole one: the frames must not change by a bit.
    Garment region = long_sleeve_garment(), whole = long_sleeve_garment();
    ASSERT_LT(region.region.patches.size(), region.rest.patches.size() / 2) << "the region is a small part of the garment";
    whole.region = TrialRegion{};
    MotionCounts counts;
    ASSERT_NO_FATAL_FAILURE(expect_same_frames_over_the_motion(region, whole, counts));
    EXPECT_EQ(counts.other_region_trials, 0) << "the emptied region ran every trial whole";
    EXPECT_EQ(counts.region_trials, counts.area_evaluations)
        << "every trial ran on the region (none fell back to a whole one)";
}

TEST(Garment, RegionTrialsOnABuiltGarmentGiveItsFramesOfWholeTrials) {
    // The same on a garment from a triangle mesh (its seam and groups found
    // from the build, not the sleeve's lattice), linear-blend skinned.
    GarmentFromBuildDesc d;
    d.body = arm_and_shoulder();
    d.skin_method = SkinMethod::linear_blend;
    const GarmentBuild built = build_garment(tube_mesh(12, 13)).value();
    Garment region = garment_from_build(built, d).value(), whole = garment_from_build(built, d).value();
    ASSERT_LT(region.region.patches.size(), region.rest.patches.size());
    whole.region = TrialRegion{};
    MotionCounts counts;
    ASSERT_NO_FATAL_FAILURE(expect_same_frames_over_the_motion(region, whole, counts));
    EXPECT_GT(counts.region_trials, 0);
}

TEST(Garment, G1FigureIsTheLargestEdgesErrorExactly) {
    // The figure skips the atan2 of samples surely below the running
    // maximum: it must still be the maximum of g1_error_degrees, to the bit.
    Garment g = long_sleeve_garment();
    for (double deg : {40.0, 120.0, 175.0}) {
        Result<GarmentFrame> f = update_garment(g, sleeve_joint_matrices(raised(deg)));
        ASSERT_TRUE(f);
        double worst = 0.0;
        for (const SharedEdge& e : g.network.edges) {
            worst = std::max(worst, g1_error_degrees(g.network.patches[e.a], e.ea, g.network.patches[e.b], e.eb, e.reversed, 3).value());
        }
        EXPECT_GT(worst, 0.0);
        EXPECT_EQ(f.value().max_g1_error_degrees, worst) << "at " << deg << " deg";
    }
}

TEST(Garment, FiguresTurnedOffAreNaNAndTheFrameIsTheSame) {
    Garment all = sleeve_garment(), bare = sleeve_garment();
    GarmentUpdateOptions off;
    off.g1_samples = 0;
    off.measure_area = false;
    off.measure_point_clearance = false;
    const std::array<glm::mat4, 2> joints = sleeve_joint_matrices(raised(150));
    Result<GarmentFrame> a = update_garment(all, joints), b = update_garment(bare, joints, off);
    ASSERT_TRUE(a && b);
    EXPECT_TRUE(std::isnan(b.value().area_drift_percent));
    EXPECT_TRUE(std::isnan(b.value().min_point_clearance));
    EXPECT_EQ(b.value().max_g1_error_degrees, 0.0);
    EXPECT_FALSE(std::isnan(a.value().area_drift_percent));
    EXPECT_EQ(a.value().min_surface_clearance, b.value().min_surface_clearance) << "the surface check is not a figure";
    EXPECT_EQ(a.value().slide, b.value().slide);
    EXPECT_EQ(std::memcmp(all.network.patches.data(), bare.network.patches.data(), all.network.patches.size() * sizeof(Patch)), 0);
}

TEST(Garment, JointIndexPastTheMatricesIsAnErrorNamingIt) {
    Garment g = sleeve_garment();
    const std::vector<glm::mat4> one(1, glm::mat4(1.0f));
    Result<GarmentFrame> f = update_garment(g, one);
    ASSERT_FALSE(f);
    EXPECT_NE(f.error().message.find("capsule 0 names joint 1"), std::string::npos) << f.error().message;
    EXPECT_NE(f.error().message.find("1 joint matrices"), std::string::npos) << f.error().message;
}

TEST(Garment, NonFiniteJointMatrixIsAnErrorNamingIt) {
    Garment g = sleeve_garment();
    std::array<glm::mat4, 2> joints = sleeve_joint_matrices(raised(40));
    joints[1][3][1] = std::nanf("");
    const PatchNetwork before = g.network;
    Result<GarmentFrame> f = update_garment(g, joints);
    ASSERT_FALSE(f);
    EXPECT_EQ(f.error().code, ErrorCode::non_finite);
    EXPECT_NE(f.error().message.find("joint_matrices[1]"), std::string::npos) << f.error().message;
    EXPECT_EQ(std::memcmp(before.patches.data(), g.network.patches.data(), before.patches.size() * sizeof(Patch)), 0)
        << "the network is as it was";
}

TEST(Garment, ScaledJointMatrixIsAnErrorForDualQuaternionSkinning) {
    Garment g = sleeve_garment();
    std::array<glm::mat4, 2> joints = sleeve_joint_matrices(raised(40));
    joints[1] = glm::scale(joints[1], glm::vec3(1.5f));
    Result<GarmentFrame> f = update_garment(g, joints);
    ASSERT_FALSE(f);
    EXPECT_NE(f.error().message.find("joint_matrices[1] has a scaled column"), std::string::npos) << f.error().message;
}

TEST(Garment, BadCapsuleIsAnErrorNamingIt) {
    BodyConstraintDesc body = arm_and_shoulder();
    body.capsules[1].radius = -0.8f;
    Result<Garment> g = garment_from_sleeve(make_sleeve(SleeveDesc{}).value(), body);
    ASSERT_FALSE(g);
    EXPECT_NE(g.error().message.find("capsule 1"), std::string::npos) << g.error().message;
    body = arm_and_shoulder();
    body.capsules[0].b.y = std::numeric_limits<float>::infinity();
    g = garment_from_sleeve(make_sleeve(SleeveDesc{}).value(), body);
    ASSERT_FALSE(g);
    EXPECT_NE(g.error().message.find("capsule 0: an end point is not finite"), std::string::npos) << g.error().message;
    body = arm_and_shoulder();
    body.clearance = 0.0f;
    g = garment_from_sleeve(make_sleeve(SleeveDesc{}).value(), body);
    ASSERT_FALSE(g);
    EXPECT_NE(g.error().message.find("clearance"), std::string::npos) << g.error().message;
}

TEST(Garment, DriveOverrideOfTheWrongSizeIsAnError) {
    Garment g = sleeve_garment();
    const std::array<double, 2> drives{0.1, 0.2};
    GarmentUpdateOptions o;
    o.drive_override = drives;
    Result<GarmentFrame> f = update_garment(g, sleeve_joint_matrices(raised(10)), o);
    ASSERT_FALSE(f);
    EXPECT_NE(f.error().message.find("2 drive overrides for 1 seams"), std::string::npos) << f.error().message;
}

TEST(Garment, BuiltGarmentFollowsItsSkinFoldsAndStaysOutOfTheBody) {
    Result<GarmentBuild> built = build_garment(tube_mesh(8, 10));
    ASSERT_TRUE(built) << built.error().message;
    GarmentFromBuildDesc d;
    d.body = arm_and_shoulder();
    d.skin_method = SkinMethod::dual_quaternion;
    Result<Garment> made = garment_from_build(built.value(), d);
    ASSERT_TRUE(made) << made.error().message;
    Garment& g = made.value();
    ASSERT_EQ(g.seams.size(), 1u);
    EXPECT_EQ(g.seams[0].fold.vertices.size(), 8u);
    double worst_g1 = 0.0, worst_pen = 0.0, worst_held = 0.0;
    for (double deg : motion()) {
        Result<GarmentFrame> f = update_garment(g, sleeve_joint_matrices(raised(deg)));
        ASSERT_TRUE(f) << f.error().message;
        EXPECT_NEAR(f.value().drives[0], deg / 180.0, 1e-5);
        EXPECT_TRUE(validate(g.network));
        worst_g1 = std::max(worst_g1, max_g1_error_degrees(g.network).value());
        worst_pen = std::max(worst_pen, measure_penetration(g.network.patches, g.posed_body, 17).value().worst_percent);
        worst_held = std::max(worst_held, std::abs(f.value().held_area_drift_percent));
    }
    EXPECT_LT(worst_g1, 0.01);
    EXPECT_LE(worst_pen, 0.5);
    EXPECT_LT(worst_held, 0.5);
    // At 180 degrees the arm's end of the tube has turned up with the arm.
    ASSERT_TRUE(update_garment(g, sleeve_joint_matrices(raised(180))));
    float top = -1e9f;
    for (const Patch& p : g.network.patches) top = std::max(top, p.at(0, 0).y);
    EXPECT_GT(top, 3.0f) << "the cuff rose above the shoulder";
    std::printf("  built tube (%zu patches): G1 %.1e deg, penetration %.3f%%, held area drift %.4f%%\n", g.network.patches.size(),
                worst_g1, worst_pen, worst_held);
}

TEST(Garment, BuildWithoutASkinIsAnError) {
    TriangleMesh mesh = tube_mesh(8, 4);
    mesh.joints.clear();
    mesh.weights.clear();
    Result<Garment> g = garment_from_build(build_garment(mesh).value(), GarmentFromBuildDesc{});
    ASSERT_FALSE(g);
    EXPECT_NE(g.error().message.find("no skin"), std::string::npos) << g.error().message;
}

TEST(DualQuaternionSkinning, ARingBetweenTwoJointsKeepsItsSize) {
    // The sleeve's shoulder-end ring (3/4 on the arm) at a 180-degree raise:
    // linear blending halves it across, blended rigid motions keep it.
    const Sleeve s = make_sleeve(SleeveDesc{}).value();
    const std::array<glm::mat4, 2> joints = sleeve_joint_matrices(raised(180));
    std::array<DualQuaternion, 2> motions;
    ASSERT_TRUE(to_dual_quaternions(joints, motions));
    const PointSkin skin{glm::uvec4(0, 1, 0, 0), glm::vec4(0.25f, 0.75f, 0.0f, 0.0f)};
    const glm::vec3 centre = s.desc.top_center, lateral = centre + s.desc.radius * s.desc.lateral;
    const glm::vec3 medial = centre - s.desc.radius * s.desc.lateral;
    const float rigid = glm::length(transform_point(blend(skin, motions), lateral) - transform_point(blend(skin, motions), medial));
    const auto linear = [&](const glm::vec3& p) {
        return glm::vec3(0.25f * (joints[0] * glm::vec4(p, 1)) + 0.75f * (joints[1] * glm::vec4(p, 1)));
    };
    EXPECT_NEAR(rigid, 2.0f * s.desc.radius, 1e-4f);
    EXPECT_NEAR(glm::length(linear(lateral) - linear(medial)), s.desc.radius, 1e-4f) << "linear blend: half";
}

TEST(DualQuaternionSkinning, APointKeepsTurningPastAHalfTurnWithThePreviousSign) {
    // Between the torso and the arm, a point 3/4 on the arm turns the same way
    // at 179.9 and 180.1 degrees when each frame's signs follow the last's.
    const PointSkin skin{glm::uvec4(0, 1, 0, 0), glm::vec4(0.25f, 0.75f, 0.0f, 0.0f)};
    std::array<DualQuaternion, 2> motions;
    glm::vec3 previous(0.0f);
    for (double deg = 170.0; deg <= 190.0; deg += 0.1) {
        ASSERT_TRUE(to_dual_quaternions(sleeve_joint_matrices(raised(deg)), motions, QuaternionSign::near_previous));
        const glm::vec3 p = transform_point(blend(skin, motions), {0.0f, -1.0f, 0.0f});
        if (deg > 170.0) {
            EXPECT_LT(glm::length(p - previous), 0.01f) << deg;
        }
        previous = p;
    }
}

TEST(Garment, OneSurfaceReRunBringsEveryFrameHalfTheClearanceOut) {
    // The margins ask for three times a sample's deficit (its patch's points
    // move out about three times as far as the sample does): over the
    // motion, a frame with samples nearer than the clearance re-runs steps
    // 3-5 once and then has every sample at least half the clearance out.
    // The held patches are not sampled first here: that spares these
    // frames their re-runs (HeldPatchesSampledFirstSpareTheFramesTheirReRuns).
    for (bool long_sleeve : {false, true}) {
        Garment g = long_sleeve ? fine_sleeve_garment() : sleeve_garment();
        g.body.sample_held_first = false;
        int re_run = 0;
        for (double deg : motion()) {
            Result<GarmentFrame> f = update_garment(g, sleeve_joint_matrices(raised(deg)));
            ASSERT_TRUE(f);
            EXPECT_LE(f.value().surface_iterations, 1) << (long_sleeve ? "100 x 6" : "8 x 3") << " at " << deg << " deg";
            EXPECT_GE(f.value().min_surface_clearance, 0.5 * double(g.body.clearance)) << deg << " deg";
            re_run += f.value().surface_iterations;
        }
        EXPECT_GT(re_run, 0) << "some frames re-ran";
    }
}

TEST(Garment, SlideDirectionsAreTheUnitSkinnedRestDirectionsBitwise) {
    // The vectorised slide directions (dual quaternions, a class each) are
    // transform_direction's, divided by glm::length's: skinned_direction's
    // bits, lane for lane, on a garment with several chunks of groups.
    Garment g = long_sleeve_garment();
    ASSERT_TRUE(update_garment(g, sleeve_joint_matrices(raised(130.0))));
    ASSERT_GT(g.slide_direction.size(), 64u);
    std::size_t differing = 0;
    for (std::size_t i = 0; i < g.slide_direction.size(); ++i) {
        const glm::vec3 d = transform_direction(g.class_motion[g.slide_class[i]], g.area.slide_rest[i]);
        const float l = glm::length(d);
        const glm::vec3 want = l > 0.0f ? d / l : g.area.slide_rest[i];
        differing += std::memcmp(&want, &g.slide_direction[i], sizeof(glm::vec3)) != 0 ? 1 : 0;
    }
    EXPECT_EQ(differing, 0u) << "of " << g.slide_direction.size();
}

TEST(DualQuaternionSkinning, SkinningByClassMovesEveryPointAsTransformPointBitwise) {
    // The vectorised run over points (blocks of 64 across patches, a block of
    // one class with its values held) gives transform_point's bits for each
    // point's class, on a range that starts and ends off a block, and leaves
    // the patches outside the range alone.
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-2.0f, 2.0f);
    const std::vector<DualQuaternion> joints = {
        DualQuaternion{glm::normalize(glm::quat(0.9f, 0.1f, -0.3f, 0.2f)), glm::quat(0.0f, 0.2f, -0.1f, 0.4f)},
        DualQuaternion{glm::normalize(glm::quat(0.5f, -0.6f, 0.2f, 0.1f)), glm::quat(0.1f, -0.3f, 0.2f, 0.0f)}};
    std::vector<PointSkin> classes;
    for (float w : {0.0f, 0.25f, 0.5f, 0.8f, 1.0f}) classes.push_back(PointSkin{{0, 1, 0, 0}, {1.0f - w, w, 0.0f, 0.0f}});
    std::vector<DualQuaternion> motion(classes.size());
    std::vector<glm::vec3> translation(classes.size());
    detail::blend_skins(classes, joints, motion.data(), translation.data());
    constexpr std::size_t kPatches = 9;
    std::vector<Patch> rest(kPatches), out(kPatches);
    std::vector<std::uint32_t> point_class(kPatches * kPatchPoints);
    for (std::size_t i = 0; i < point_class.size(); ++i) {
        rest[i / kPatchPoints].points[i % kPatchPoints] = glm::vec3(u(rng), u(rng), u(rng));
        point_class[i] = i < 100 ? 3u : std::uint32_t(rng() % classes.size()); // a block of one class, then mixed ones
    }
    const glm::vec3 untouched(123.0f);
    for (Patch& p : out) std::fill(std::begin(p.points), std::end(p.points), untouched);
    detail::skin_patches_by_class(rest.data(), point_class.data(), motion.data(), translation.data(), out.data(), 1, kPatches - 1);
    std::size_t differing = 0;
    for (std::size_t i = 0; i < point_class.size(); ++i) {
        const std::size_t p = i / kPatchPoints;
        const glm::vec3 want = p == 0 || p == kPatches - 1 ? untouched : transform_point(motion[point_class[i]], rest[p].points[i % kPatchPoints]);
        differing += std::memcmp(&want, &out[p].points[i % kPatchPoints], sizeof(glm::vec3)) != 0 ? 1 : 0;
    }
    EXPECT_EQ(differing, 0u) << "of " << point_class.size() << " points";
}

TEST(Garment, G1FigureOnAPaddedBlockOfEdgesIsTheLargestEdgeErrorToTheBit) {
    // The G1 figure takes 8 edges at a time, the last block padded with its
    // last edge, from the chunk's floor so far (G1FigureIsTheLargestEdgesErrorExactly
    // has 3 points an edge on the 40 x 16 sleeve, whose edges fill their
    // blocks): on the 100 x 6 sleeve, whose do not, with 3 and 7 points an edge.
    Garment g = fine_sleeve_garment();
    ASSERT_NE(g.network.edges.size() % 8, 0u);
    for (int samples : {3, 7}) {
        GarmentUpdateOptions o;
        o.g1_samples = samples;
        for (double deg : {0.0, 60.0, 120.0, 180.0}) {
            Result<GarmentFrame> f = update_garment(g, sleeve_joint_matrices(raised(deg)), o);
            ASSERT_TRUE(f);
            double worst = 0.0;
            for (const SharedEdge& e : g.network.edges) {
                worst = std::max(worst, g1_error_degrees(g.network.patches[e.a], e.ea, g.network.patches[e.b], e.eb, e.reversed, samples).value());
            }
            EXPECT_GT(worst, 0.0);
            EXPECT_EQ(f.value().max_g1_error_degrees, worst) << samples << " points, " << deg << " deg";
        }
    }
}

TEST(Garment, AreasSixteenPatchesAtATimeAreEachPatchsAreaBitwise) {
    // The area step's and the area figure's kernel takes 16 patches as
    // lanes (the last block padded): each lane's sums in packed_patch_area's
    // order, so each area is its, to the bit, in any order of the list.
    Garment g = long_sleeve_garment();
    ASSERT_TRUE(update_garment(g, sleeve_joint_matrices(raised(150.0))));
    std::vector<std::uint32_t> list;
    for (std::uint32_t p = 0; p < 37; ++p) list.push_back((p * 97u) % std::uint32_t(g.network.patches.size()));
    std::vector<double> areas(list.size(), -1.0);
    const detail::PackedAreaRule& rule = detail::packed_area_rule();
    detail::packed_patch_areas(g.network.patches.data(), list.data(), list.size(), rule, areas.data());
    std::size_t differing = 0;
    for (std::size_t i = 0; i < list.size(); ++i) {
        const double want = detail::packed_patch_area(g.network.patches[list[i]], rule);
        differing += std::memcmp(&want, &areas[i], sizeof(double)) != 0 ? 1 : 0;
    }
    EXPECT_EQ(differing, 0u) << "of " << list.size();
}

namespace {

// A tube like tube_mesh's, closed at its far end by a round cap (rings of
// quads, a fan at the pole), rigid on joint 0 and without a fold, worn on
// an arm capsule that runs on past the cap: the capsule goes through it.
Garment capped_tube_through_a_capsule(int surface_iterations) {
    TriangleMesh m;
    constexpr int kAround = 12, kTube = 6, kCap = 3, kRings = kTube + kCap;
    for (int r = 0; r < kRings; ++r) {
        const float phi = 0.5f * std::numbers::pi_v<float> * float(std::max(0, r - kTube + 1)) / float(kCap + 1);
        const float y = r < kTube ? -0.3f - 4.2f * float(r) / float(kTube - 1) : -4.5f - 1.05f * std::sin(phi);
        for (int k = 0; k < kAround; ++k) {
            const float a = 2.0f * std::numbers::pi_v<float> * float(k) / float(kAround);
            m.positions.push_back({1.05f * std::cos(phi) * std::cos(a), y, 1.05f * std::cos(phi) * std::sin(a)});
        }
    }
    m.positions.push_back({0.0f, -5.55f, 0.0f}); // the cap's pole
    const auto at = [&](int r, int k) { return std::uint32_t(r * kAround + (k % kAround)); };
    for (int r = 0; r + 1 < kRings; ++r) {
        for (int k = 0; k < kAround; ++k) {
            m.indices.insert(m.indices.end(), {at(r, k), at(r, k + 1), at(r + 1, k + 1), at(r, k), at(r + 1, k + 1), at(r + 1, k)});
        }
    }
    const std::uint32_t middle = std::uint32_t(m.positions.size() - 1);
    for (int k = 0; k < kAround; ++k) m.indices.insert(m.indices.end(), {at(kRings - 1, k + 1), at(kRings - 1, k), middle});
    m.joints.assign(m.positions.size(), {0, 0, 0, 0});
    m.weights.assign(m.positions.size(), {1.0f, 0.0f, 0.0f, 0.0f});
    GarmentFromBuildDesc d;
    d.body.capsules.push_back({0, {0.4f, 0.0f, 0.0f}, {0.4f, -7.0f, 0.0f}, 0.5f}); // off the pole, clear of the wall
    d.body.surface_iterations = surface_iterations;
    Result<GarmentBuild> built = build_garment(m);
    EXPECT_TRUE(built) << built.error().message;
    Result<Garment> g = garment_from_build(built.value(), d);
    EXPECT_TRUE(g) << g.error().message;
    return std::move(g.value());
}

} // namespace

TEST(Garment, CapsuleThroughAClosedCapStopsRaisingMarginsWhenTheDeficitStopsShrinking) {
    // The cap cannot be pushed off a capsule that goes through it: each
    // re-run raised its margins by 2.5 times the deficit again (to 3.9 after
    // 6 re-runs, 7.0 after 27, the cap ballooning out on a tube of radius
    // 1.05). A re-run that does not shrink the deficit must end the frame
    // with that raise undone: the frame of a garment allowed one re-run,
    // its figure the surface's own, below zero.
    const std::array<glm::mat4, 1> joints = {glm::mat4(1.0f)};
    Garment once = capped_tube_through_a_capsule(1);
    Result<GarmentFrame> first = update_garment(once, joints);
    ASSERT_TRUE(first) << first.error().message;
    EXPECT_EQ(first.value().surface_iterations, 1);
    EXPECT_LT(first.value().min_surface_clearance, 0.0) << "the capsule is through the cap";
    for (int iterations : {6, 32}) {
        Garment g = capped_tube_through_a_capsule(iterations);
        Result<GarmentFrame> f = update_garment(g, joints);
        ASSERT_TRUE(f) << f.error().message;
        const float largest = *std::max_element(g.margins.begin(), g.margins.end());
        std::printf("  capped tube, %d re-runs allowed: %d run, nearest sample %.4f, largest margin %.4f\n", iterations,
                    f.value().surface_iterations, f.value().min_surface_clearance, double(largest));
        EXPECT_EQ(f.value().surface_iterations, 1) << iterations << " allowed";
        EXPECT_LT(double(largest), 1.05) << "the margins stay below the tube's radius";
        EXPECT_EQ(std::memcmp(g.margins.data(), once.margins.data(), g.margins.size() * sizeof(float)), 0);
        EXPECT_EQ(std::memcmp(g.network.patches.data(), once.network.patches.data(), g.network.patches.size() * sizeof(Patch)), 0);
        EXPECT_EQ(f.value().min_surface_clearance, first.value().min_surface_clearance);
        const Penetration pen = measure_penetration(g.network.patches, g.posed_body, g.body.surface_samples).value();
        EXPECT_NEAR(pen.min_clearance, f.value().min_surface_clearance, 1e-6) << "the figure is the surface's";
    }
}

namespace {

// Each twin of a patch edge connect_all never joins (not in net.edges: the
// sleeve's cuff and shoulder end) with the grid points beside it: the
// boundary point beside it on its edge, the point beside it on the edge
// crossing at the nearer end, and that end's corner (inner[k], boundary[k],
// inner[0] or inner[3], boundary[0] or boundary[3]; docs/gregory-patch.md#twins-and-edges).
struct OpenTwin {
    std::uint32_t patch;
    int twin, boundary, crossing, corner;
};

std::vector<OpenTwin> open_twins(const PatchNetwork& net) {
    std::vector<std::uint8_t> joined(net.patches.size() * 4, 0);
    for (const SharedEdge& e : net.edges) {
        joined[std::size_t(e.a) * 4 + std::size_t(e.ea)] = 1;
        joined[std::size_t(e.b) * 4 + std::size_t(e.eb)] = 1;
    }
    std::vector<OpenTwin> out;
    for (std::uint32_t p = 0; p < net.patches.size(); ++p) {
        for (Edge edge : {Edge::u0, Edge::u1, Edge::v0, Edge::v1}) {
            if (joined[std::size_t(p) * 4 + std::size_t(edge)]) continue;
            const EdgeIndices i = edge_indices(edge);
            out.push_back({p, i.inner[1], i.boundary[1], i.inner[0], i.boundary[0]});
            out.push_back({p, i.inner[2], i.boundary[2], i.inner[3], i.boundary[3]});
        }
    }
    return out;
}

} // namespace

TEST(Garment, AreaSlideCarriesTheTwinsOfOpenEdges) {
    // The slide moves the open ends' boundary points towards the seam;
    // connect_all never writes an open edge's twins, so unless the slide
    // moves them too they stay behind and the strip along the edge turns
    // back (fold_sleeve_quads.gltf's wrist: 0.055 behind, 402 of 4,225
    // samples a patch flipped, 199 crossing pairs). Each twin must move as
    // the grid beside it: by its boundary point's move plus the crossing
    // edge's point's, less their corner's (the cuff, all slid, carries its
    // twins; the shoulder end, where the slide starts, keeps them with the
    // points beside them). Without a body nothing else moves those points.
    Garment g = sleeve_garment(BodyConstraintDesc{});
    Result<GarmentFrame> f = update_garment(g, sleeve_joint_matrices(raised(150)));
    ASSERT_TRUE(f) << f.error().message;
    const std::vector<OpenTwin> twins = open_twins(g.network);
    ASSERT_FALSE(twins.empty());
    float carried = 0.0f, worst = 0.0f;
    for (const OpenTwin& t : twins) {
        const Patch &now = g.network.patches[t.patch], &folded = g.folded.patches[t.patch];
        auto move = [&](int k) { return glm::vec3(now.points[std::size_t(k)]) - glm::vec3(folded.points[std::size_t(k)]); };
        carried = std::max(carried, glm::length(move(t.twin)));
        worst = std::max(worst, glm::length(move(t.twin) - (move(t.boundary) + move(t.crossing) - move(t.corner))));
    }
    std::printf("  %zu open-edge twins, slide %.4f: twins moved up to %.4f, off the grid's parallelogram by %.2e\n", twins.size(),
                f.value().slide, double(carried), double(worst));
    ASSERT_GT(f.value().slide, 1e-2) << "the cloth slid";
    EXPECT_GT(carried, 0.5f * float(f.value().slide)) << "the cuff's twins slid with it";
    EXPECT_LT(worst, 1e-3f * float(f.value().slide));
}

TEST(Garment, RegionTrialsCarryTheOpenTwinsAsWholeTrialsDo) {
    // On the sample's sleeve every patch is held, so the region trials
    // slide the open ends' twins themselves: the frames must be those of
    // whole trials, to the bit.
    Garment region = sleeve_garment(), whole = sleeve_garment();
    ASSERT_FALSE(region.area.twin_point.empty()) << "the open ends' twins slide";
    whole.region = TrialRegion{};
    MotionCounts counts;
    ASSERT_NO_FATAL_FAILURE(expect_same_frames_over_the_motion(region, whole, counts));
    EXPECT_GT(counts.region_trials, 0);
}

TEST(Garment, FoldCarriesTheTwinsOfOpenEdgesItMoves) {
    // A fold reaching the sleeve's open shoulder end moves its boundary
    // points (the band, docs/fold.md#fold-reach): each open edge's twin
    // must take the same step (fold_sleeve_quads.gltf's shoulder ring
    // flipped without it).
    const Sleeve s = make_sleeve(SleeveDesc{}).value();
    NetworkFoldDesc d;
    for (std::uint32_t i = 0; i < s.network.edges.size(); ++i) {
        const SharedEdge& e = s.network.edges[i];
        if (e.ea == Edge::v1 && int(e.a) / s.desc.around == s.desc.fold_row - 1) d.seam.push_back(i);
    }
    d.lift_side = -s.desc.axis;
    d.reach = 0.5f * s.desc.length;
    const NetworkFold fold = make_network_fold(s.network, d).value();
    PatchNetwork net = s.network;
    ASSERT_TRUE(apply_fold(net, fold, 1.0));
    int moved = 0;
    float worst = 0.0f;
    for (const OpenTwin& t : open_twins(net)) {
        const glm::vec3 step = net.patches[t.patch].points[std::size_t(t.boundary)] - s.network.patches[t.patch].points[std::size_t(t.boundary)];
        const glm::vec3 twin_step = net.patches[t.patch].points[std::size_t(t.twin)] - s.network.patches[t.patch].points[std::size_t(t.twin)];
        if (glm::length(step) > 1e-4f) ++moved;
        worst = std::max(worst, glm::length(twin_step - step));
    }
    std::printf("  fold reaching the open ends: %d open-edge boundary points moved, twins off their step by %.2e\n", moved, double(worst));
    ASSERT_GT(moved, 0) << "the band reaches an open end";
    EXPECT_LT(worst, 1e-5f);
}

namespace {

// A tube closed by a cap: 12 triangles around a pole
// closing a 12 x 13 tube, built through its vertices.
TriangleMesh capped_tube_mesh() {
    TriangleMesh m = tube_mesh(12, 13);
    const std::uint32_t last = std::uint32_t(m.positions.size() - 12), pole = std::uint32_t(m.positions.size());
    m.positions.push_back({0.0f, m.positions[last].y - 0.5f, 0.0f});
    m.joints.push_back(m.joints[last]);
    m.weights.push_back(m.weights[last]);
    m.fold.push_back(0.0f);
    for (std::uint32_t k = 0; k < 12; ++k) m.indices.insert(m.indices.end(), {last + (k + 1) % 12, last + k, pole});
    return m;
}

} // namespace

TEST(Garment, ClosedCapsPoleDoesNotSlide) {
    // At a closed cap's centre every neighbour is one step nearer the seam:
    // the unit vectors towards them cancel and their mean is rounding,
    // which slid fold_sleeve.gltf's wrist centre the wrong way (16 crossing
    // pairs). The pole stays where the fold left it while the cloth
    // around it slides.
    const TriangleMesh m = capped_tube_mesh();
    const std::uint32_t pole = std::uint32_t(m.positions.size() - 1);
    GarmentFromBuildDesc d;
    d.skin_method = SkinMethod::dual_quaternion;
    Garment g = garment_from_build(build_garment(m).value(), d).value();
    Result<GarmentFrame> f = update_garment(g, sleeve_joint_matrices(raised(150)));
    ASSERT_TRUE(f) << f.error().message;
    ASSERT_GT(std::abs(f.value().slide), 1e-4) << "the cloth slides";
    const glm::vec3 at_pole = m.positions[pole];
    float pole_moved = -1.0f, rim_moved = 0.0f;
    for (std::size_t p = 0; p < g.rest.patches.size(); ++p) {
        for (int c : {0, 3, 12, 15}) {
            const glm::vec3 r = g.rest.patches[p].points[std::size_t(c)];
            const float moved = glm::length(g.network.patches[p].points[std::size_t(c)] - g.folded.patches[p].points[std::size_t(c)]);
            if (r == at_pole) pole_moved = std::max(pole_moved, moved);
            else if (glm::length(r - at_pole) < 1.2f) rim_moved = std::max(rim_moved, moved);
        }
    }
    std::printf("  capped tube, slide %.4f: the pole moved %.2e, the cap's rim up to %.4f\n", f.value().slide, double(pole_moved),
                double(rim_moved));
    ASSERT_GE(pole_moved, 0.0f) << "the pole is a patch corner";
    EXPECT_GT(rim_moved, 1e-4f) << "the cloth around it slid";
    EXPECT_EQ(pole_moved, 0.0f);
}

TEST(Garment, ClosedCapSlidesRadiallyAboutItsPole) {
    // The steps' level sets are ragged on a cap, and directions towards the
    // seam from them slid two points 1.3e-3 apart on fold_sleeve.gltf's
    // limit cap 70 degrees apart (a corner folded to 7 degrees, 20 crossing
    // pairs under a slide 0.3% longer). Within 3 steps of the pole every
    // point slides straight away from it: the cap is scaled about its pole.
    const TriangleMesh m = capped_tube_mesh();
    const glm::vec3 pole = m.positions.back();
    GarmentFromBuildDesc d;
    d.skin_method = SkinMethod::dual_quaternion;
    const Garment g = garment_from_build(build_garment(m).value(), d).value();
    ASSERT_EQ(g.area.slide_weight.size(), g.area.slide_groups.size());
    int faded = 0;
    double worst = 1.0;
    for (std::size_t i = 0; i < g.area.slide_groups.size(); ++i) {
        if (!(g.area.slide_weight[i] < 1.0f)) continue; // the fade: within 3 steps of the pole
        const PointRef& r = g.groups.refs[g.groups.start[g.area.slide_groups[i]]];
        const glm::vec3 radial = glm::normalize(glm::vec3(g.rest.patches[r.patch].points[r.point]) - pole);
        worst = std::min(worst, double(glm::dot(radial, glm::vec3(g.area.slide_rest[i]))));
        ++faded;
    }
    std::printf("  capped tube: %d points within 3 steps of the pole, the least cosine to the radial direction %.7f\n", faded, worst);
    ASSERT_GE(faded, 12) << "the ring one step from the pole and more";
    EXPECT_GT(worst, 1.0 - 1e-6);
}

TEST(Garment, CopiesOfASharedPointAreSkinnedAlikeWhereTheSkinsDifferInTheLastBit) {
    // A builder blends weights per patch, so copies of one point can carry
    // weights a few ulps apart (fold_sleeve_taper.gltf: 0.895716131 and
    // 0.89571619): skinned apart by 1e-7, they made connect_g1 refuse a
    // short edge. Every copy is skinned by its group's first copy's skin.
    const TriangleMesh m = capped_tube_mesh();
    GarmentBuild build = build_garment(m).value();
    Garment plain = garment_from_build(build, {}).value();
    int nudged = 0;
    for (std::size_t group = 0; group < plain.groups.size(); ++group) {
        if (plain.groups.start[group + 1] - plain.groups.start[group] < 2) continue;
        const PointRef& r = plain.groups.refs[plain.groups.start[group] + 1];
        PointSkin& s = build.skin[std::size_t(r.patch) * kPatchPoints + r.point];
        if (!(s.weights[0] > 0.0f && s.weights[0] < 1.0f)) continue;
        s.weights[0] = std::nextafter(float(s.weights[0]), 0.0f);
        ++nudged;
    }
    ASSERT_GT(nudged, 0) << "copies with blended weights";
    Garment g = garment_from_build(build, {}).value();
    ASSERT_TRUE(update_garment(g, sleeve_joint_matrices(raised(150))));
    int apart = 0;
    for (std::size_t group = 0; group < g.groups.size(); ++group) {
        const PointRef& first = g.groups.refs[g.groups.start[group]];
        for (std::uint32_t k = g.groups.start[group] + 1; k < g.groups.start[group + 1]; ++k) {
            const PointRef& r = g.groups.refs[k];
            apart += std::memcmp(&g.folded.patches[r.patch].points[r.point], &g.folded.patches[first.patch].points[first.point],
                                 sizeof(PackedVec3)) != 0;
        }
    }
    std::printf("  %d copies' skins nudged by an ulp: %d copies skinned and folded apart\n", nudged, apart);
    EXPECT_EQ(apart, 0);
}

TEST(DualQuaternionSkinning, SkinningByBlockClassesGivesTheBitsOfReadingEachPointsClass) {
    // With block_classes (per 64 points from point 0: their one class, or
    // mixed) a block of one class reads no point's class: on a range that
    // starts and ends off a block and off a patch, every point gets the bits
    // of the per-point path and of transform_point.
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-2.0f, 2.0f);
    const std::vector<DualQuaternion> joints = {
        DualQuaternion{glm::normalize(glm::quat(0.9f, 0.1f, -0.3f, 0.2f)), glm::quat(0.0f, 0.2f, -0.1f, 0.4f)},
        DualQuaternion{glm::normalize(glm::quat(0.5f, -0.6f, 0.2f, 0.1f)), glm::quat(0.1f, -0.3f, 0.2f, 0.0f)}};
    std::vector<PointSkin> classes;
    for (float w : {0.0f, 0.3f, 0.6f, 1.0f}) classes.push_back(PointSkin{{0, 1, 0, 0}, {1.0f - w, w, 0.0f, 0.0f}});
    std::vector<DualQuaternion> motion(classes.size());
    std::vector<glm::vec3> translation(classes.size());
    detail::blend_skins(classes, joints, motion.data(), translation.data());
    constexpr std::size_t kPatches = 17; // 340 points: blocks 0-1 of class 2, 2 mixed, 3-4 of class 1, a short last block
    std::vector<Patch> rest(kPatches), by_point(kPatches), by_block(kPatches);
    std::vector<std::uint32_t> point_class(kPatches * kPatchPoints);
    for (std::size_t i = 0; i < point_class.size(); ++i) {
        rest[i / kPatchPoints].points[i % kPatchPoints] = glm::vec3(u(rng), u(rng), u(rng));
        point_class[i] = i < 128 ? 2u : i < 192 ? std::uint32_t(rng() % classes.size()) : i < 320 ? 1u : 3u;
    }
    point_class[150] = 0u, point_class[151] = 3u; // block 2 surely mixed
    const std::vector<std::uint32_t> blocks = detail::block_classes(point_class);
    ASSERT_EQ(blocks.size(), 6u);
    EXPECT_EQ(blocks[0], 2u);
    EXPECT_EQ(blocks[2], 0xffffffffu);
    EXPECT_EQ(blocks[4], 1u);
    EXPECT_EQ(blocks[5], 3u);
    detail::skin_patches_by_class(rest.data(), point_class.data(), motion.data(), translation.data(), by_point.data(), 1, kPatches - 1);
    detail::skin_patches_by_class(rest.data(), point_class.data(), motion.data(), translation.data(), by_block.data(), 1, kPatches - 1,
                                  blocks.data());
    std::size_t differing = 0;
    for (std::size_t i = kPatchPoints; i < (kPatches - 1) * kPatchPoints; ++i) {
        const std::size_t p = i / kPatchPoints, k = i % kPatchPoints;
        const glm::vec3 want = transform_point(motion[point_class[i]], rest[p].points[k]);
        differing += std::memcmp(&want, &by_block[p].points[k], sizeof(glm::vec3)) != 0 ? 1 : 0;
        differing += std::memcmp(&by_point[p].points[k], &by_block[p].points[k], sizeof(glm::vec3)) != 0 ? 1 : 0;
    }
    EXPECT_EQ(differing, 0u);
}

TEST(Garment, EachGroupsPointIsReadFromItsLowestSlotInItsFirstPatch) {
    // group_position is read from group_slot: the lowest grid slot holding
    // the group in the patch of its first copy, the copy that walking each
    // patch's slot_group downwards read.
    Garment g = long_sleeve_garment();
    ASSERT_FALSE(g.patch_groups.empty());
    ASSERT_EQ(g.group_slot.size(), g.groups.size());
    std::size_t wrong = 0;
    for (std::uint32_t m = 0; m < g.groups.size(); ++m) {
        const std::size_t p = g.groups.refs[g.groups.start[m]].patch;
        std::size_t lowest = 16;
        for (std::size_t s = 16; s-- > 0;) lowest = g.groups.slot_group[p * 16 + s] == m ? s : lowest;
        wrong += lowest == g.group_slot[m] ? 0 : 1;
    }
    EXPECT_EQ(wrong, 0u) << "of " << g.groups.size() << " groups";
}

TEST(Garment, RegionCopyPairsAreEveryCopyInTheRegionWithItsGroupsFirst) {
    // A region trial checks its copies through copy_pairs: one pair for
    // each copy in the region after its group's first, the two bitwise the
    // same at rest, as the copies of a group are.
    const Garment g = long_sleeve_garment();
    const TrialRegion& r = g.region;
    ASSERT_FALSE(r.groups.empty());
    ASSERT_EQ(r.copy_pairs.size(), r.refs.size() - r.groups.size());
    std::size_t k = 0, wrong = 0;
    auto point = [&](const PointRef& ref) { return ref.patch * kPatchPoints + ref.point; };
    for (std::size_t i = 0; i < r.groups.size(); ++i) {
        for (std::uint32_t c = r.ref_start[i] + 1; c < r.ref_start[i + 1]; ++c, ++k) {
            const std::array<std::uint32_t, 2> want = {point(r.refs[r.ref_start[i]]), point(r.refs[c])};
            wrong += r.copy_pairs[k] == want ? 0 : 1;
            const glm::vec3& a = g.rest.patches[want[0] / kPatchPoints].points[want[0] % kPatchPoints];
            const glm::vec3& b = g.rest.patches[want[1] / kPatchPoints].points[want[1] % kPatchPoints];
            wrong += std::memcmp(&a, &b, sizeof(glm::vec3)) == 0 ? 0 : 1;
        }
    }
    EXPECT_EQ(wrong, 0u) << "of " << r.copy_pairs.size() << " pairs";
}

TEST(Garment, RegionTrialsWhoseCopiesDifferRunOnTheWholeGarment) {
    // A pair of points that are not copies (a corner and the point beside
    // it) never agree: every trial must then run whole, and the frames be
    // those of whole trials.
    Garment region = long_sleeve_garment(), whole = long_sleeve_garment();
    ASSERT_FALSE(region.region.copy_pairs.empty());
    region.region.copy_pairs.back()[1] = region.region.copy_pairs.back()[0] + 1;
    whole.region = TrialRegion{};
    MotionCounts counts;
    ASSERT_NO_FATAL_FAILURE(expect_same_frames_over_the_motion(region, whole, counts));
    EXPECT_GT(counts.area_evaluations, int(motion().size())) << "the area step ran trials past the first";
    EXPECT_EQ(counts.region_trials, 0) << "no trial ran on the region alone";
}

TEST(Garment, MarginsAFrameDoesNotClearAreAllZero) {
    // A frame clears the margins only where the last one's checks may have
    // raised some (margins_raised): over the motion, frames that raise none
    // and frames that do, every frame must be that of a garment that clears
    // them every frame, and margins left unraised must all be 0.
    Garment g = long_sleeve_garment(), cleared = long_sleeve_garment();
    int raising = 0, quiet = 0;
    for (double deg : motion()) {
        const std::array<glm::mat4, 2> joints = sleeve_joint_matrices(raised(deg));
        cleared.margins_raised = true;
        Result<GarmentFrame> a = update_garment(g, joints), b = update_garment(cleared, joints);
        ASSERT_TRUE(a && b);
        EXPECT_TRUE(same_bits(a.value(), b.value())) << "at " << deg << " deg";
        EXPECT_EQ(std::memcmp(g.network.patches.data(), cleared.network.patches.data(), g.network.patches.size() * sizeof(Patch)), 0)
            << "control points at " << deg << " deg";
        (g.margins_raised ? raising : quiet) += 1;
        if (!g.margins_raised) {
            EXPECT_TRUE(std::all_of(g.margins.begin(), g.margins.end(), [](float m) { return m == 0.0f; })) << "at " << deg << " deg";
        }
    }
    EXPECT_GT(raising, 0) << "some frames raise margins";
    EXPECT_GT(quiet, 0) << "and some raise none";
}

// The motion on two long sleeves, the second measuring every held patch's
// area at every trial (its region's scratch emptied): every frame must be
// the same, bit for bit. Returns count(frame, first garment) summed over
// the motion.
template <class Count>
int frames_measuring_every_held_patch_agree(bool held_first, Count count) {
    Garment some = long_sleeve_garment(), all = long_sleeve_garment();
    all.region.held_points.clear();
    some.body.sample_held_first = all.body.sample_held_first = held_first;
    int counted = 0;
    for (double deg : motion()) {
        const std::array<glm::mat4, 2> joints = sleeve_joint_matrices(raised(deg));
        Result<GarmentFrame> a = update_garment(some, joints), b = update_garment(all, joints);
        if (!a || !b) {
            ADD_FAILURE() << "a frame failed at " << deg << " deg";
            continue;
        }
        EXPECT_TRUE(same_bits(a.value(), b.value())) << "at " << deg << " deg";
        EXPECT_EQ(std::memcmp(some.network.patches.data(), all.network.patches.data(), some.network.patches.size() * sizeof(Patch)), 0)
            << "control points at " << deg << " deg";
        counted += count(a.value(), some);
    }
    return counted;
}

TEST(Garment, ReRunsFirstTrialMeasuresOnlyTheHeldPatchesItChangedAndKeepsTheFrames) {
    // A surface re-run's first trial is at the slide the last solve ended
    // on: only the held patches whose points its raised margins changed are
    // measured again. Without the held patches sampled first some frames
    // must re-run.
    const int re_runs =
        frames_measuring_every_held_patch_agree(false, [](const GarmentFrame& f, const Garment&) { return f.surface_iterations; });
    EXPECT_GT(re_runs, 0) << "the surface check re-ran";
}

TEST(Garment, FirstTrialAgainWithTheHeldPatchesMarginsMeasuresOnlyThePatchesTheyMovedAndKeepsTheFrames) {
    // Where the held patches sampled first raise margins, the first trial
    // runs again at the same slide: only the held patches the margins moved
    // are measured again. Some frames must raise.
    const int raising =
        frames_measuring_every_held_patch_agree(true, [](const GarmentFrame&, const Garment& g) { return g.margins_raised ? 1 : 0; });
    EXPECT_GT(raising, 0) << "the held patches raised margins";
}

TEST(Garment, UploadHoldsEveryFramesControlPointsOnABodyThroughItsReRuns) {
    // GarmentUpdateOptions::upload is written by the surface check's bound
    // pass, which runs again after each re-run: after every frame it must
    // be bitwise the network, every patch of it (it starts as NaNs).
    for (bool held_first : {true, false}) {
        Garment g = sleeve_garment();
        g.body.sample_held_first = held_first; // without: some frames re-run
        std::vector<Patch> upload(g.network.patches.size());
        GarmentUpdateOptions o;
        o.upload = upload;
        int re_runs = 0;
        for (double deg : motion()) {
            Patch nan;
            nan.points.fill(glm::vec3(std::numeric_limits<float>::quiet_NaN()));
            std::fill(upload.begin(), upload.end(), nan);
            Result<GarmentFrame> f = update_garment(g, sleeve_joint_matrices(raised(deg)), o);
            ASSERT_TRUE(f) << f.error().message;
            re_runs += f.value().surface_iterations;
            EXPECT_EQ(std::memcmp(upload.data(), g.network.patches.data(), upload.size() * sizeof(Patch)), 0) << deg << " deg";
        }
        if (!held_first) {
            EXPECT_GT(re_runs, 0) << "the re-runs' checks were exercised";
        }
    }
}

TEST(Garment, UploadHoldsTheFramesControlPointsWithoutABody) {
    // No surface check: the frame copies its network there at the end.
    Garment g = sleeve_garment(BodyConstraintDesc{});
    std::vector<Patch> upload(g.network.patches.size());
    GarmentUpdateOptions o;
    o.upload = upload;
    for (double deg : {0.0, 90.0, 180.0}) {
        ASSERT_TRUE(update_garment(g, sleeve_joint_matrices(raised(deg)), o));
        EXPECT_EQ(std::memcmp(upload.data(), g.network.patches.data(), upload.size() * sizeof(Patch)), 0) << deg << " deg";
    }
}

TEST(Garment, UploadOfTheWrongSizeIsRefusedAndMovesNothing) {
    Garment g = sleeve_garment();
    ASSERT_TRUE(update_garment(g, sleeve_joint_matrices(raised(30.0))));
    const std::vector<Patch> before = g.network.patches;
    std::vector<Patch> upload(g.network.patches.size() - 1);
    GarmentUpdateOptions o;
    o.upload = upload;
    Result<GarmentFrame> f = update_garment(g, sleeve_joint_matrices(raised(120.0)), o);
    ASSERT_FALSE(f);
    EXPECT_EQ(f.error().code, ErrorCode::invalid_argument);
    EXPECT_NE(f.error().message.find("upload of " + std::to_string(upload.size()) + " patches for a network of " +
                                     std::to_string(before.size())),
              std::string::npos)
        << f.error().message;
    EXPECT_EQ(std::memcmp(before.data(), g.network.patches.data(), before.size() * sizeof(Patch)), 0);
}

TEST(Garment, HeldPatchesSampledFirstSpareTheFramesTheirReRuns) {
    // The margins a re-run raises lie on the held patches' region at the
    // shoulder: raised from the area step's first trial, before the step,
    // they leave no frame of the motion to re-run, and every frame's surface
    // is still at least half the clearance out (docs/fold.md#held-patches-sampled-first).
    for (bool long_sleeve : {false, true}) {
        int re_runs[2] = {0, 0};
        for (bool held_first : {true, false}) {
            Garment g = long_sleeve ? fine_sleeve_garment() : sleeve_garment();
            g.body.sample_held_first = held_first;
            for (double deg : motion()) {
                Result<GarmentFrame> f = update_garment(g, sleeve_joint_matrices(raised(deg)));
                ASSERT_TRUE(f);
                EXPECT_GE(f.value().min_surface_clearance, 0.5 * double(g.body.clearance)) << deg << " deg";
                re_runs[held_first ? 0 : 1] += f.value().surface_iterations;
            }
        }
        const char* name = long_sleeve ? "100 x 6" : "8 x 3";
        EXPECT_EQ(re_runs[0], 0) << name;
        EXPECT_GT(re_runs[1], 0) << name << ": without, some frames re-run";
        std::printf("  %s: re-runs over the motion %d held first, %d without\n", name, re_runs[0], re_runs[1]);
    }
}
