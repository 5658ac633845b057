#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gregfold/connect.h>

#include "test_util.h"

using namespace gregfold;

namespace {

// Two random patches sharing an edge, each in a random one of the square's 8
// parameterisations and the pair in a random pose: every combination of
// u0/u1/v0/v1 on either side, in either direction.
struct Pair {
    Patch a, b;
    Edge ea = Edge::u0, eb = Edge::u0;
    bool reversed = false;
};

double angle_deg(const glm::vec3& x, const glm::vec3& y) {
    return std::acos(std::clamp(double(glm::dot(glm::normalize(x), glm::normalize(y))), -1.0, 1.0)) * 57.29577951308232;
}

glm::vec3 corner_normal(const glm::vec3& corner, const glm::vec3& across, const glm::vec3& along) {
    return glm::cross(along - corner, across - corner);
}

// Redraw a pair when, at either end of the shared edge, a corner is sharper
// than 20 degrees or flatter than 160 (nearly collapsed, no meaningful
// tangent plane), or the two patches' corner planes are more than 60 degrees
// apart (already folded over: connecting keeps the fold, reads 180).
bool unfair_pair(const Patch& a, const Patch& b) {
    for (int j : {0, 3}) {
        const int j_in = j == 0 ? 1 : 2;
        const glm::vec3 v = a.at(3, j), along = a.at(3, j_in);
        for (const glm::vec3& across : {a.at(2, j), b.at(1, j)}) {
            const double angle = angle_deg(across - v, along - v);
            if (angle < 20.0 || angle > 160.0) return true;
        }
        // A lies on the -x side, B on the +x side: their planes' normals,
        // oriented alike, are those of (along x across) and (across x along).
        const double dihedral = angle_deg(corner_normal(v, a.at(2, j), along), -corner_normal(v, b.at(1, j), along));
        if (dihedral > 60.0) return true;
    }
    return false;
}

Pair random_pair(std::mt19937& rng, float noise = 0.35f) {
    Patch a, b;
    do {
        a = test::random_patch(rng, 0.0f, noise);
        b = test::random_patch(rng, 3.0f, noise);
        for (int j = 0; j < 4; ++j) b.at(0, j) = a.at(3, j); // A.u1 == B.u0
    } while (unfair_pair(a, b));
    const glm::mat4 m = test::random_motion(rng);
    a = test::transformed(a, m);
    b = test::transformed(b, m);
    const glm::vec3 start = a.at(3, 0), end = a.at(3, 3);
    Pair pair;
    pair.a = test::reparameterize(a, test::random_symmetry(rng));
    pair.b = test::reparameterize(b, test::random_symmetry(rng));
    bool ra = false, rb = false;
    EXPECT_TRUE(test::find_edge(pair.a, start, end, pair.ea, ra));
    EXPECT_TRUE(test::find_edge(pair.b, start, end, pair.eb, rb));
    pair.reversed = ra != rb;
    return pair;
}

double g1(const Pair& p) { return g1_error_degrees(p.a, p.ea, p.b, p.eb, p.reversed).value(); }

} // namespace

TEST(Connect, ThousandRandomPairsAreG1AfterConnection) {
    std::mt19937 rng(40);
    double worst = 0.0, worst_before = 0.0;
    int combos[4][4][2] = {};
    for (int trial = 0; trial < 1000; ++trial) {
        Pair p = random_pair(rng);
        worst_before = std::max(worst_before, g1(p));
        Result<G1Connection> r = connect_g1(p.a, p.ea, p.b, p.eb, p.reversed);
        ASSERT_TRUE(r) << r.error().message;
        EXPECT_FALSE(r.value().folded);
        worst = std::max(worst, g1(p));
        ++combos[int(p.ea)][int(p.eb)][p.reversed];
    }
    EXPECT_LT(worst, 0.01) << "max G1 error after connection, degrees";
    EXPECT_GT(worst_before, 5.0) << "the random pairs were not G1 to start with";
    for (auto& ea : combos) {
        for (auto& eb : ea) EXPECT_GT(eb[0] + eb[1], 0) << "every edge pairing is exercised";
    }
    std::printf("  1000 random pairs: max G1 error %.6f deg after connection (%.2f deg before)\n", worst, worst_before);
}

TEST(Connect, SeedsPrintedFormulaIsNotG1) {
    // Spec section 3: eq. 3.8 as printed (no 1/3, k2 read as k0) misses the
    // tangent plane. Same generator and seed as the test above. Where a0, a3
    // and the c_i happen to lie in one plane (a nearly flat seam) every
    // formula stays in that plane, so a few pairs show little error; the
    // bound is on the share of pairs.
    std::mt19937 rng(40);
    G1Options printed;
    printed.formula = G1Formula::seed_printed;
    std::vector<double> errors;
    for (int trial = 0; trial < 1000; ++trial) {
        Pair p = random_pair(rng);
        ASSERT_TRUE(connect_g1(p.a, p.ea, p.b, p.eb, p.reversed, printed));
        errors.push_back(g1(p));
    }
    std::sort(errors.begin(), errors.end());
    const auto over = std::count_if(errors.begin(), errors.end(), [](double e) { return e > 1.0; });
    std::printf("  seed's printed eq. 3.8 on the same 1000 pairs: G1 error min %.3f, median %.3f, max %.3f deg; "
                "%d of 1000 over 1 deg\n",
                errors.front(), errors[errors.size() / 2], errors.back(), int(over));
    EXPECT_GE(over, 900); // 931 measured with this seed
    EXPECT_GT(errors[errors.size() / 2], 1.0);
}

TEST(Connect, ReportsCoefficientsOfEquation39) {
    // A flat pair: b0 = -a0 exactly, so k0 = -1, h0 = 0.
    std::array<glm::vec3, 16> ga, gb;
    for (int j = 0; j < 4; ++j) {
        for (int i = 0; i < 4; ++i) {
            ga[i + 4 * j] = glm::vec3(float(i), float(j), 0.0f);
            gb[i + 4 * j] = glm::vec3(3.0f + 2.0f * float(i), float(j), 0.0f); // B twice as wide
        }
    }
    Patch a = make_bezier_patch(ga), b = make_bezier_patch(gb);
    Result<G1Connection> r = connect_g1(a, Edge::u1, b, Edge::u0, false);
    ASSERT_TRUE(r);
    EXPECT_NEAR(r.value().k0, -2.0, 1e-12);
    EXPECT_NEAR(r.value().h0, 0.0, 1e-12);
    EXPECT_NEAR(r.value().k1, -2.0, 1e-12);
    EXPECT_NEAR(r.value().h1, 0.0, 1e-12);
    EXPECT_FALSE(r.value().least_squares);
    EXPECT_EQ(r.value().moved, 0.0);
}

TEST(Connect, SaysSoWhenItSolvesByLeastSquares) {
    std::mt19937 rng(41);
    Pair p = random_pair(rng, 0.5f);
    // Random cages put b0 off the plane of a0 and c0.
    Result<G1Connection> r = connect_g1(p.a, p.ea, p.b, p.eb, p.reversed);
    ASSERT_TRUE(r);
    EXPECT_TRUE(r.value().least_squares);
    EXPECT_GT(r.value().moved, 1e-4);
    EXPECT_LT(g1(p), 0.01);
    // Connected again, nothing is off the plane any more.
    Result<G1Connection> again = connect_g1(p.a, p.ea, p.b, p.eb, p.reversed);
    ASSERT_TRUE(again);
    EXPECT_FALSE(again.value().least_squares);
}

TEST(Connect, SmoothCrossingCurvesMakesB0OppositeA0) {
    std::mt19937 rng(42);
    Pair p = random_pair(rng);
    G1Options opts;
    opts.smooth_crossing_curves = true;
    Result<G1Connection> r = connect_g1(p.a, p.ea, p.b, p.eb, p.reversed, opts);
    ASSERT_TRUE(r);
    EXPECT_LT(r.value().k0, 0.0);
    EXPECT_NEAR(r.value().h0, 0.0, 1e-9);
    EXPECT_NEAR(r.value().h1, 0.0, 1e-9);
    EXPECT_LT(g1(p), 0.01);
}

TEST(Connect, OnlyTheEdgesOwnTwinsChange) {
    std::mt19937 rng(43);
    Pair p = random_pair(rng);
    Patch a = p.a, b = p.b;
    ASSERT_TRUE(connect_g1(a, p.ea, b, p.eb, p.reversed));
    const EdgeIndices ia = edge_indices(p.ea), ib = edge_indices(p.eb);
    for (int k = 0; k < kPatchPoints; ++k) {
        if (k != ia.inner[1] && k != ia.inner[2]) {
            EXPECT_EQ(a.points[k], p.a.points[k]) << k;
        }
        const bool b_may_change = k == ib.inner[0] || k == ib.inner[1] || k == ib.inner[2] || k == ib.inner[3];
        if (!b_may_change) {
            EXPECT_EQ(b.points[k], p.b.points[k]) << k;
        }
    }
}

TEST(Connect, RejectsEdgesThatDoNotShareTheirPoints) {
    std::mt19937 rng(44);
    Pair p = random_pair(rng);
    Patch b = p.b;
    b.points[edge_indices(p.eb).boundary[2]] += glm::vec3(0.5f);
    const Patch a_before = p.a, b_before = b;
    Result<G1Connection> r = connect_g1(p.a, p.ea, b, p.eb, p.reversed);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::not_watertight);
    EXPECT_EQ(p.a.points, a_before.points) << "nothing changes on error";
    EXPECT_EQ(b.points, b_before.points);
    // The wrong direction is not the same edge either.
    EXPECT_FALSE(connect_g1(p.a, p.ea, p.b, p.eb, !p.reversed));
}

TEST(Connect, NonFiniteAndDegenerateInputGiveErrors) {
    std::mt19937 rng(45);
    Pair p = random_pair(rng);
    Patch a = p.a;
    a.points[19].x = std::numeric_limits<float>::quiet_NaN();
    EXPECT_EQ(connect_g1(a, p.ea, p.b, p.eb, p.reversed).error().code, ErrorCode::non_finite);

    // A collapsed shared edge.
    Patch c, d;
    for (int k = 0; k < kPatchPoints; ++k) c.points[k] = d.points[k] = glm::vec3(1.0f);
    Result<G1Connection> r = connect_g1(c, Edge::u1, d, Edge::u0, false);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::degenerate);

    // a0 parallel to the edge: no tangent plane at V0.
    Pair q = random_pair(rng);
    const EdgeIndices ia = edge_indices(q.ea);
    q.a.points[ia.inner[0]] = q.a.points[ia.boundary[0]] + 2.0f * (q.a.points[ia.boundary[1]] - q.a.points[ia.boundary[0]]);
    EXPECT_EQ(connect_g1(q.a, q.ea, q.b, q.eb, q.reversed).error().code, ErrorCode::degenerate);
}

TEST(Connect, G1ErrorReadsAFoldBackAsNearly180) {
    // B folded back onto A: same tangent plane, opposite side.
    std::array<glm::vec3, 16> ga, gb;
    for (int j = 0; j < 4; ++j) {
        for (int i = 0; i < 4; ++i) {
            ga[i + 4 * j] = glm::vec3(float(i), float(j), 0.0f);
            gb[i + 4 * j] = glm::vec3(3.0f - float(i), float(j), 0.1f * float(i * i));
        }
    }
    Patch a = make_bezier_patch(ga), b = make_bezier_patch(gb);
    EXPECT_GT(g1_error_degrees(a, Edge::u1, b, Edge::u0, false).value(), 170.0);
    Result<G1Connection> r = connect_g1(a, Edge::u1, b, Edge::u0, false);
    ASSERT_TRUE(r);
    EXPECT_TRUE(r.value().folded);
    EXPECT_GT(g1_error_degrees(a, Edge::u1, b, Edge::u0, false).value(), 170.0);
}

TEST(Connect, OrientationConsistencyFollowsTheBoundaryLoop) {
    EXPECT_TRUE(consistent_orientation(Edge::u1, Edge::u0, false));
    EXPECT_TRUE(consistent_orientation(Edge::v1, Edge::v0, false));
    EXPECT_FALSE(consistent_orientation(Edge::u1, Edge::u1, false));
    EXPECT_TRUE(consistent_orientation(Edge::u1, Edge::u1, true));
    EXPECT_TRUE(consistent_orientation(Edge::v0, Edge::u0, false));
    EXPECT_FALSE(consistent_orientation(Edge::v0, Edge::v0, false));
    EXPECT_TRUE(consistent_orientation(Edge::v0, Edge::u1, true));
}

namespace {

// The G1 figure as defined: the angle between the two patches' normals by
// the full evaluation (evaluate_precise), at `samples` points of the edge.
double g1_by_full_evaluation(const Pair& p, int samples) {
    const double sign = consistent_orientation(p.ea, p.eb, p.reversed) ? 1.0 : -1.0;
    double worst = 0.0;
    for (int i = 0; i < samples; ++i) {
        const float t = float(i) / float(samples - 1);
        const UV pa = edge_uv(p.ea, t), pb = edge_uv(p.eb, p.reversed ? 1.0f - t : t);
        const glm::dvec3 na = evaluate_precise(p.a, pa.u, pa.v).normal;
        const glm::dvec3 nb = sign * evaluate_precise(p.b, pb.u, pb.v).normal;
        worst = std::max(worst, std::atan2(glm::length(glm::cross(na, nb)), glm::dot(na, nb)));
    }
    return worst * 57.29577951308232;
}

} // namespace

TEST(Connect, G1ErrorAgreesWithTheFullEvaluationsNormals) {
    // g1_error_degrees takes the normals from the edge's own points; on
    // unconnected random pairs (every edge kind, either direction) it reads
    // what the full evaluation reads.
    std::mt19937 rng(41);
    double worst_gap = 0.0, largest = 0.0;
    for (int trial = 0; trial < 300; ++trial) {
        const Pair p = random_pair(rng);
        const double full = g1_by_full_evaluation(p, 7);
        worst_gap = std::max(worst_gap, std::abs(g1_error_degrees(p.a, p.ea, p.b, p.eb, p.reversed, 7).value() - full));
        largest = std::max(largest, full);
    }
    EXPECT_GT(largest, 1.0) << "the pairs are not G1 before connection";
    EXPECT_LT(worst_gap, 1e-9);
    std::printf("  300 random pairs, 7 points an edge: largest G1 error %.2f deg, largest gap to the full evaluation %.1e deg\n",
                largest, worst_gap);
}

TEST(Connect, G1ErrorAtACollapsedCornerUsesTheLimitFromInside) {
    // A's first cross-boundary point moved onto the edge's first point: the
    // derivative across the edge vanishes at t = 0, where the normal is then
    // the limit from inside the patch, as evaluate_precise takes it.
    std::mt19937 rng(42);
    Pair p = random_pair(rng, 0.2f);
    const EdgeIndices ia = edge_indices(p.ea);
    p.a.points[std::size_t(ia.inner[0])] = p.a.points[std::size_t(ia.boundary[0])];
    const double full = g1_by_full_evaluation(p, 5);
    ASSERT_TRUE(std::isfinite(full));
    EXPECT_NEAR(g1_error_degrees(p.a, p.ea, p.b, p.eb, p.reversed, 5).value(), full, 1e-9);
}
