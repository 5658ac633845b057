// The fold on a body (docs/fold.md#the-fold-on-a-body, issue 10): the
// shoulder sample's garment (its sleeve, the top ring following the shoulder
// fully, on the parts of its body proxy within the sleeve's reach) over the
// whole motion, measured on the tessellated surface; and the two fold
// measures of gregfold/fold_measure.h on shapes whose answer is known.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include <glm/glm.hpp>

#include <gregfold/fold_measure.h>
#include <gregfold/garment.h>
#include <gregfold/measure.h>

#include "geometry_util.h"

using namespace gregfold;

namespace {

constexpr float kArmRadius = 0.72f;
constexpr int kLevel = 16; // tessellation level of every surface figure: 17 x 17 samples a patch

// samples/shoulder/scene.h's sleeve_desc(), about the shoulder joint at the origin.
SleeveDesc sample_sleeve() {
    SleeveDesc d;
    d.skin_top_weight = 1.0f;
    d.row_lengths = {0.9f, 1.9f, 1.4f};
    d.lift_ratio = 0.22f;
    d.max_fold = 5.2f;
    d.drive_curve = DriveCurve::ease_out;
    d.drive_from = glm::radians(30.0f);
    return d;
}

// samples/shoulder/scene.h's body_proxy(), the joint at the origin: the raised
// arm (shoulder ball, upper arm, forearm, hand) and the torso's parts
// nearest the sleeve (the shoulders' bar and the chest).
BodyConstraintDesc sample_body() {
    const glm::vec3 down{0.0f, -1.0f, 0.0f}, torso{-3.3f, 0.0f, 0.0f};
    BodyConstraintDesc b;
    b.capsules.push_back({0, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f}, 0.8f});
    b.capsules.push_back({1, {0.0f, 0.0f, 0.0f}, 4.4f * down, kArmRadius});
    b.capsules.push_back({1, 4.4f * down, 8.0f * down, 0.55f});
    b.capsules.push_back({1, 8.3f * down, 9.1f * down, 0.5f});
    b.capsules.push_back({0, torso + glm::vec3(-1.5f, -0.3f, 0.0f), torso + glm::vec3(1.5f, -0.3f, 0.0f), 0.6f});
    b.capsules.push_back({0, torso + glm::vec3(0.0f, -2.85f, 0.0f), torso + glm::vec3(0.0f, -1.45f, 0.0f), 1.6f});
    b.clearance = 0.02f;
    return b;
}

Garment sample_garment() {
    Result<Garment> g = garment_from_sleeve(make_sleeve(sample_sleeve()).value(), sample_body());
    EXPECT_TRUE(g) << g.error().message;
    return std::move(g.value());
}

std::array<glm::mat4, 2> joints_at(double degrees) {
    ArmPose p;
    p.angle = float(degrees * std::numbers::pi / 180.0);
    return sleeve_joint_matrices(p);
}

// The whole motion, 0 to 180 degrees and back, 73 frames.
std::vector<double> motion() {
    std::vector<double> angles;
    for (int f = 0; f <= 72; ++f) angles.push_back(90.0 * (1.0 - std::cos(2.0 * std::numbers::pi * f / 72.0)));
    return angles;
}

// Raised along the motion's way up to `degrees` (at a half turn the skin's
// way round is the way it came).
void raise_to(Garment& g, double degrees) {
    for (int f = 0; f <= 36; ++f) {
        const double deg = degrees * 0.5 * (1.0 - std::cos(std::numbers::pi * f / 36.0));
        ASSERT_TRUE(update_garment(g, joints_at(deg)));
    }
}

double total_area(const PatchNetwork& net) {
    double a = 0.0;
    for (const Patch& p : net.patches) a += patch_area(p);
    return a;
}

// The seam vertex on the lateral side (weight 1) and its angle around the arm.
double angle_around(const Garment& g, std::size_t vertex) {
    const NetworkFold::Vertex& v = g.seams[0].fold.vertices[vertex];
    const glm::vec3 p = g.rest.patches[v.v.patch].points[v.v.point];
    return std::abs(std::atan2(double(p.z), double(p.x))); // lateral +x, the arm along -y at rest
}

std::size_t lateral_vertex(const Garment& g) {
    std::size_t best = 0;
    for (std::size_t i = 0; i < g.seams[0].fold.vertices.size(); ++i) {
        if (angle_around(g, i) < angle_around(g, best)) best = i;
    }
    return best;
}

std::size_t medial_vertex(const Garment& g) {
    std::size_t best = 0;
    for (std::size_t i = 0; i < g.seams[0].fold.vertices.size(); ++i) {
        if (angle_around(g, i) > angle_around(g, best)) best = i;
    }
    return best;
}

// The lateral overhang with the arm raised to `degrees` along the motion's way up.
double lateral_overhang_at(double degrees) {
    Garment g = sample_garment();
    raise_to(g, degrees);
    FoldMeasure m = make_fold_measure(g, kLevel + 1).value();
    return measure_fold(m, g).value().overhang[lateral_vertex(g)];
}

// How far the lifted row reaches past its seam vertex along the arm, in
// column `column`'s u = 0 line (the seam vertex 360 / around * column
// degrees round from the lateral side): where the lip's edge lies.
double lip_reach(const Garment& g, int column, double degrees) {
    const SleeveDesc d = sample_sleeve();
    const Patch& lifted = g.network.patches[std::size_t((d.fold_row - 1) * d.around + column)];
    const double a = degrees * std::numbers::pi / 180.0;
    const glm::vec3 down(float(std::sin(a)), float(-std::cos(a)), 0.0f); // the arm's axis, shoulder to elbow
    const glm::vec3 seam_vertex = evaluate(lifted, 0.0f, 1.0f).position;
    float reach = 0.0f;
    for (int i = 0; i <= 400; ++i) reach = std::max(reach, glm::dot(evaluate(lifted, 0.0f, float(i) / 400.0f).position - seam_vertex, down));
    return double(reach);
}

} // namespace

TEST(FoldOnBody, TessellatedClothNeverEntersTheBodyOverTheMotion) {
    Garment g = sample_garment();
    double worst = 0.0, worst_at = 0.0, nearest = 1e9;
    for (double deg : motion()) {
        ASSERT_TRUE(update_garment(g, joints_at(deg)));
        const Penetration pen = measure_penetration(g.network.patches, g.posed_body, kLevel + 1).value();
        if (pen.worst_percent > worst) worst_at = deg;
        worst = std::max(worst, pen.worst_percent);
        nearest = std::min(nearest, pen.min_clearance);
    }
    EXPECT_LE(worst, 0.5) << "% of the arm's radius, at " << worst_at << " degrees";
    std::printf("  worst penetration over the motion (level %d): %.4f%% of the arm's radius; nearest sample %.4f outside\n",
                kLevel, worst, nearest);
}

TEST(FoldOnBody, EveryEdgeIsG1OverTheMotion) {
    Garment g = sample_garment();
    double worst = 0.0;
    for (double deg : motion()) {
        ASSERT_TRUE(update_garment(g, joints_at(deg)));
        worst = std::max(worst, max_g1_error_degrees(g.network).value());
    }
    EXPECT_LT(worst, 0.01);
    std::printf("  max G1 error over the motion (%zu edges, 101 points each): %.2e degrees\n", g.network.edges.size(), worst);
}

TEST(FoldOnBody, AreaStaysWithinHalfAPercentOfRestOverTheMotion) {
    Garment g = sample_garment();
    const double rest = total_area(g.rest);
    double worst = 0.0;
    for (double deg : motion()) {
        ASSERT_TRUE(update_garment(g, joints_at(deg)));
        worst = std::max(worst, std::abs(100.0 * (total_area(g.network) - rest) / rest));
    }
    EXPECT_LT(worst, 0.5);
    std::printf("  max area drift over the motion: %.3f%% of rest\n", worst);
}

TEST(FoldOnBody, NoClothCrossesClothOverTheMotion) {
    Garment g = sample_garment();
    std::size_t worst = 0;
    for (double deg : motion()) {
        ASSERT_TRUE(update_garment(g, joints_at(deg)));
        const std::size_t crossings = test::count_crossings(test::tessellate(g.network, kLevel), 1e-4f);
        EXPECT_EQ(crossings, 0u) << "at " << deg << " degrees";
        worst = std::max(worst, crossings);
    }
    std::printf("  crossing triangle pairs at worst (level %d): %zu\n", kLevel, worst);
}

TEST(FoldOnBody, LipOverhangsAThirdOfTheRadiusOnTheLateralSideAtFullRaise) {
    Garment g = sample_garment();
    raise_to(g, 180.0);
    FoldMeasure m = make_fold_measure(g, kLevel + 1).value();
    const FoldFigures f = measure_fold(m, g).value();
    const double lateral = f.overhang[lateral_vertex(g)];
    const double radius = double(sample_sleeve().radius);
    EXPECT_GE(lateral, radius / 3.0);
    EXPECT_EQ(f.max_overhang, lateral) << "the deepest fold is the lateral one";
    std::printf("  overhang at 180 deg, lateral: %.3f (%.0f%% of the sleeve's radius %.2f)\n", lateral, 100.0 * lateral / radius,
                radius);
}

TEST(FoldOnBody, LipOverhangsAQuarterOfTheRadiusAtHalfRaise) {
    Garment g = sample_garment();
    raise_to(g, 90.0);
    FoldMeasure m = make_fold_measure(g, kLevel + 1).value();
    const double lateral = measure_fold(m, g).value().overhang[lateral_vertex(g)];
    const double radius = double(sample_sleeve().radius);
    EXPECT_GE(lateral, radius / 4.0);
    std::printf("  overhang at 90 deg, lateral: %.3f (%.0f%% of the radius)\n", lateral, 100.0 * lateral / radius);
}

TEST(FoldOnBody, OverhangGrowsSteadilyFromSixtyDegrees) {
    double previous = 0.0;
    std::printf("  lateral overhang:");
    for (double deg : {60.0, 75.0, 90.0, 120.0, 135.0, 180.0}) {
        const double o = lateral_overhang_at(deg);
        EXPECT_GT(o, previous + 0.02) << "larger at " << deg << " degrees than before";
        std::printf(" %.0f deg %.3f,", deg, o);
        previous = o;
    }
    std::printf("\n");
}

TEST(FoldOnBody, LipEdgeReachesFurthestOnTheOuterSideAndRisesWhereTheFoldFades) {
    // Along the seam the lip's edge is a curve, not a ring: furthest down the
    // arm on the lateral side, back at the seam on the medial side.
    Garment g = sample_garment();
    raise_to(g, 180.0);
    const int around = sample_sleeve().around;
    std::vector<double> reach;
    for (int c = 0; c <= around / 2; ++c) reach.push_back(lip_reach(g, c, 180.0));
    for (std::size_t c = 1; c < reach.size(); ++c) {
        EXPECT_LE(reach[c], reach[c - 1] + 1e-3) << "no further away from the lateral side, column " << c;
    }
    EXPECT_GE(reach[0] - reach[std::size_t(around / 4)], double(sample_sleeve().radius) / 4.0) << "lateral against 90 degrees round";
    EXPECT_LT(reach.back(), 0.02) << "medial: no lip";
    std::printf("  lip edge past the seam at 180 deg, lateral to medial:");
    for (double r : reach) std::printf(" %.3f", r);
    std::printf("\n");
}

TEST(FoldOnBody, LipLiesInTheUpperArmsTopTwoFifths) {
    // The fold at the shoulder, not mid-arm: the lip's edge on the lateral
    // side, from the shoulder joint along the upper arm (4.4 long).
    Garment g = sample_garment();
    raise_to(g, 180.0);
    const Patch& lifted = g.network.patches[std::size_t((sample_sleeve().fold_row - 1) * sample_sleeve().around)];
    float furthest = 0.0f;
    for (int i = 0; i <= 400; ++i) furthest = std::max(furthest, evaluate(lifted, 0.0f, float(i) / 400.0f).position.y);
    EXPECT_LE(furthest, 0.4f * 4.4f);
    std::printf("  lateral lip edge at 180 deg: %.3f from the shoulder joint (%.0f%% of the upper arm)\n", double(furthest),
                100.0 * double(furthest) / 4.4);
}

TEST(FoldOnBody, GarmentDrivesTheFoldAlongTheSleevesCurve) {
    // Halfway from drive_from (30 degrees) to 180: ease_out gives 3/4.
    Garment g = sample_garment();
    EXPECT_EQ(g.seams[0].driver.curve, DriveCurve::ease_out);
    const GarmentFrame f = update_garment(g, joints_at(105.0)).value();
    EXPECT_NEAR(f.drives[0], 0.75, 1e-5);
}

TEST(FoldDriver, EaseOutIsFrontLoadedAndEndsAtTheSameValues) {
    JointAngleDriver d;
    d.curve = DriveCurve::ease_out;
    d.angle_from = 0.5f;
    d.angle_to = 2.5f;
    EXPECT_EQ(drive_of_angle(d, 0.2), 0.0);
    EXPECT_NEAR(drive_of_angle(d, 1.0), 0.4375, 1e-6); // x = 1/4: 1 - (3/4)^2
    EXPECT_NEAR(drive_of_angle(d, 1.5), 0.75, 1e-6);
    EXPECT_EQ(drive_of_angle(d, 2.5), 1.0);
    EXPECT_TRUE(validate_driver(d));
}

TEST(FoldOnBody, OverlapFadesAroundTheArmToNothingOnTheMedialSide) {
    Garment g = sample_garment();
    raise_to(g, 180.0);
    FoldMeasure m = make_fold_measure(g, kLevel + 1).value();
    const FoldFigures f = measure_fold(m, g).value();
    std::vector<std::pair<double, double>> by_angle; // (angle from lateral, overhang)
    for (std::size_t i = 0; i < f.overhang.size(); ++i) by_angle.push_back({angle_around(g, i), f.overhang[i]});
    std::sort(by_angle.begin(), by_angle.end());
    for (std::size_t i = 1; i < by_angle.size(); ++i) {
        EXPECT_LE(by_angle[i].second, by_angle[i - 1].second + 1e-3) << "no deeper away from the lateral side, at "
                                                                      << by_angle[i].first * 180.0 / std::numbers::pi << " deg";
    }
    const double lateral = f.overhang[lateral_vertex(g)], medial = f.overhang[medial_vertex(g)];
    EXPECT_LT(medial, 0.1 * lateral);
    std::printf("  overhang at 180 deg around the arm:");
    for (const auto& [a, o] : by_angle) std::printf(" %.0f deg %.3f,", a * 180.0 / std::numbers::pi, o);
    std::printf(" medial/lateral %.3f\n", medial / lateral);
}

TEST(FoldOnBody, TuckedLayerLiesBetweenTheLipAndTheArm) {
    // The lateral cross-section at 180 degrees (the u = 0 lines of column 0's
    // rows 0 and 1, the lateral side, the arm along +y): wherever the lip
    // overhangs, a line out from the arm meets the cloth three times, the
    // lifted layer outermost, the tucked layers under it, all outside the arm.
    Garment g = sample_garment();
    raise_to(g, 180.0);
    std::vector<glm::vec2> section; // (along the arm, distance from its axis)
    for (int row = 0; row < 2; ++row) {
        const Patch& p = g.network.patches[std::size_t(row * sample_sleeve().around)];
        for (int i = row; i <= 400; ++i) {
            const glm::vec3 q = evaluate(p, 0.0f, float(i) / 400.0f).position;
            section.push_back({q.y, std::hypot(q.x, q.z)});
        }
    }
    float peak = -1e9f, trough = 1e9f;
    for (std::size_t i = 0; i < 401; ++i) peak = std::max(peak, section[i].x);
    for (std::size_t i = 401; i < section.size(); ++i) trough = std::min(trough, section[i].x);
    ASSERT_LT(trough, peak);
    float thinnest = 1e9f, lowest = 1e9f;
    for (int k = 1; k < 20; ++k) {
        const float along = trough + (peak - trough) * float(k) / 20.0f;
        std::vector<float> radii; // where the section crosses `along`, in order along the cloth
        for (std::size_t i = 0; i + 1 < section.size(); ++i) {
            const glm::vec2 a = section[i], b = section[i + 1];
            if ((a.x - along) * (b.x - along) > 0.0f || a.x == b.x) continue;
            radii.push_back(a.y + (b.y - a.y) * (along - a.x) / (b.x - a.x));
        }
        ASSERT_EQ(radii.size(), 3u) << "three layers at " << along;
        EXPECT_GT(radii[0], radii[1]) << "the lip over the tuck, at " << along;
        EXPECT_GT(radii[1], radii[2]) << "the tuck turns back under itself, at " << along;
        EXPECT_GT(radii[2], kArmRadius) << "all of it outside the arm, at " << along;
        thinnest = std::min({thinnest, radii[0] - radii[1], radii[1] - radii[2]});
        lowest = std::min(lowest, radii[2] - kArmRadius);
    }
    std::printf("  lateral section at 180 deg: overlap %.3f along the arm, layers at least %.3f apart, the lowest %.3f above "
                "the arm\n",
                peak - trough, thinnest, lowest);
}

TEST(FoldOnBody, LayeredShareIsZeroAtRestAndPositiveAtFullRaise) {
    Garment g = sample_garment();
    FoldMeasure m = make_fold_measure(g, kLevel + 1).value();
    ASSERT_TRUE(update_garment(g, joints_at(0.0)));
    const double at_rest = measure_fold(m, g).value().layers.share;
    raise_to(g, 90.0);
    const double at_90 = measure_fold(m, g).value().layers.share;
    raise_to(g, 180.0);
    const double at_180 = measure_fold(m, g).value().layers.share;
    EXPECT_EQ(at_rest, 0.0);
    EXPECT_GT(at_180, 0.01) << "a band of the cloth around the lip";
    std::printf("  layered share: %.4f at 0 deg, %.4f at 90, %.4f at 180 (D = %.3f)\n", at_rest, at_90, at_180,
                double(m.layers.reach));
}

TEST(FoldMeasure, OverhangIsTheBacktrackOfTheCrossSection) {
    // The measure's figure on the lateral line, against the section's
    // backtrack along the arm computed from the boundary curves directly.
    Garment g = sample_garment();
    raise_to(g, 180.0);
    FoldMeasure m = make_fold_measure(g, kLevel + 1).value();
    const FoldFigures f = measure_fold(m, g).value();
    const Patch& lifted = g.network.patches[0];
    const Patch& tucked = g.network.patches[std::size_t(sample_sleeve().around)];
    float peak = -1e9f, trough = 1e9f;
    for (int i = 0; i <= 1000; ++i) {
        peak = std::max(peak, evaluate(lifted, 0.0f, float(i) / 1000.0f).position.y);
        trough = std::min(trough, evaluate(tucked, 0.0f, float(i) / 1000.0f).position.y);
    }
    // Apart from sampling at 17 points and d's tilt off the arm's axis.
    EXPECT_NEAR(f.overhang[lateral_vertex(g)], double(peak - trough), 0.03 * double(peak - trough));
}

TEST(FoldMeasure, OverhangIsZeroWithoutAFold) {
    Garment g = sample_garment();
    ASSERT_TRUE(update_garment(g, joints_at(0.0)));
    FoldMeasure m = make_fold_measure(g, kLevel + 1).value();
    const FoldFigures f = measure_fold(m, g).value();
    EXPECT_LT(f.max_overhang, 1e-5);
}

TEST(FoldMeasure, StackedSheetsAreLayeredAndASingleSheetIsNot) {
    std::array<glm::vec3, 16> low, high, far;
    for (int k = 0; k < 16; ++k) {
        const float x = float(k % 4) / 3.0f, y = float(k / 4) / 3.0f;
        low[std::size_t(k)] = {x, y, 0.0f};
        high[std::size_t(k)] = {x, y, 0.1f}; // within D = 0.5 (half the unit edges)
        far[std::size_t(k)] = {x, y, 0.8f};  // beyond it
    }
    const PatchNetwork stacked{{make_bezier_patch(low), make_bezier_patch(high)}, {}};
    const PatchNetwork apart{{make_bezier_patch(low), make_bezier_patch(far)}, {}};
    LayerSampler s = make_layer_sampler(stacked, 9).value();
    EXPECT_FLOAT_EQ(s.reach, 0.5f);
    EXPECT_DOUBLE_EQ(measure_layered_share(s, stacked.patches).value().share, 1.0);
    EXPECT_DOUBLE_EQ(measure_layered_share(s, apart.patches).value().share, 0.0);
}

TEST(FoldMeasure, SamplerForAnotherPatchCountIsAnError) {
    Garment g = sample_garment();
    LayerSampler s = make_layer_sampler(g.rest, 9).value();
    const Result<LayeredShare> r = measure_layered_share(s, std::span(g.network.patches).first(3));
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("24 patches"), std::string::npos) << r.error().message;
    EXPECT_FALSE(make_layer_sampler(g.rest, 1)) << "n below 2";
}

TEST(FoldOnBody, LipIsNeverInsideTheTuckedRowAroundTheArm) {
    // Going down the arm across the seam, the outline may step in (the lip
    // overhanging the tuck), never out: on every line across the seam, 8 a
    // patch around the arm, at every frame of the raise, the tucked row's
    // half next to the seam lies no further from the arm's axis than the
    // lifted row's half next to it. Where the fold weight is small (the
    // under side, 129-154 degrees round the arm: the lower outline of the
    // three-quarter close-up) the two are nearly level, and on the medial
    // line (weight 0) level (docs/fold.md#the-samples-fold).
    const SleeveDesc d = sample_sleeve();
    Garment g = sample_garment();
    const std::vector<double> angles = motion();
    double least = 1e9, least_at = 0.0, least_round = 0.0, under = 1e9;
    for (std::size_t f = 0; f <= angles.size() / 2; ++f) {
        ASSERT_TRUE(update_garment(g, joints_at(angles[f])));
        const double a = angles[f] * std::numbers::pi / 180.0;
        const glm::vec3 down(float(std::sin(a)), float(-std::cos(a)), 0.0f); // the arm's axis, through the joint
        const auto from_axis = [&](const glm::vec3& p) { return double(glm::length(p - glm::dot(p, down) * down)); };
        for (int c = 0; c < d.around; ++c) {
            const Patch& lifted = g.network.patches[std::size_t((d.fold_row - 1) * d.around + c)];
            const Patch& tucked = g.network.patches[std::size_t(d.fold_row * d.around + c)];
            for (int k = 0; k < 8; ++k) {
                const float u = float(k) / 8.0f;
                double lip = 0.0, tuck = 0.0;
                for (int i = 0; i <= 32; ++i) {
                    const float t = 0.5f * float(i) / 32.0f;
                    lip = std::max(lip, from_axis(evaluate(lifted, u, 1.0f - t).position));
                    tuck = std::max(tuck, from_axis(evaluate(tucked, u, t).position));
                }
                const double round = 360.0 * (double(c) + double(u)) / double(d.around);
                EXPECT_LE(tuck, lip + 1e-3) << "the tucked row outside the lip at " << angles[f] << " degrees, " << round
                                            << " degrees round the arm";
                if (lip - tuck < least) {
                    least = lip - tuck;
                    least_at = angles[f];
                    least_round = round;
                }
                if (round >= 129.0 && round <= 154.0 && angles[f] >= 120.0) under = std::min(under, lip - tuck);
            }
        }
    }
    std::printf("  lip minus tucked row, distance from the arm's axis near the seam: at least %.4f (at %.0f degrees, %.1f round "
                "the arm); on the under side (129-154 round) from 120 degrees of raise at least %.4f\n",
                least, least_at, least_round, under);
}
