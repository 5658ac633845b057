#include <gtest/gtest.h>

#include <set>

#include <gregfold/measure.h>
#include <gregfold/patch.h>

#include "test_util.h"

using namespace gregfold;

TEST(Patch, CanonicalOrderMatchesSpec) {
    EXPECT_EQ(point_index(0, 0), 0);
    EXPECT_EQ(point_index(3, 0), 3);
    EXPECT_EQ(point_index(0, 3), 12);
    EXPECT_EQ(point_index(3, 3), 15);
    // Slots 5, 6, 9, 10 hold the k=0 twins P110, P210, P120, P220.
    EXPECT_EQ(point_index(1, 1, 0), 5);
    EXPECT_EQ(point_index(2, 1, 0), 6);
    EXPECT_EQ(point_index(1, 2, 0), 9);
    EXPECT_EQ(point_index(2, 2, 0), 10);
    // 16..19 = P111, P211, P121, P221.
    EXPECT_EQ(point_index(1, 1, 1), 16);
    EXPECT_EQ(point_index(2, 1, 1), 17);
    EXPECT_EQ(point_index(1, 2, 1), 18);
    EXPECT_EQ(point_index(2, 2, 1), 19);
    // Boundary points ignore k.
    EXPECT_EQ(point_index(0, 1, 1), 4);
}

TEST(Patch, IjkAccessCoversAllTwentyPointsOnce) {
    std::set<int> seen;
    for (int j = 0; j < 4; ++j) {
        for (int i = 0; i < 4; ++i) {
            seen.insert(point_index(i, j, 0));
            seen.insert(point_index(i, j, 1));
        }
    }
    EXPECT_EQ(seen.size(), 20u);
    Patch p;
    p.at(2, 1, 1) = glm::vec3(7.0f);
    EXPECT_EQ(p.points[17], glm::vec3(7.0f));
}

TEST(Patch, BezierPatchHasEqualTwins) {
    std::mt19937 rng(1);
    std::array<glm::vec3, 16> grid;
    for (auto& g : grid) g = test::random_vec(rng, -1, 1);
    const Patch p = make_bezier_patch(grid);
    EXPECT_TRUE(is_bezier(p));
    Patch q = p;
    q.at(1, 2, 1).x += 0.5f;
    EXPECT_FALSE(is_bezier(q));
}

TEST(Patch, BoundaryCurvesRunAlongTheirEdgeParameter) {
    std::mt19937 rng(2);
    const Patch p = test::random_patch(rng);
    const CubicBezier u0 = boundary_curve(p, Edge::u0), v1 = boundary_curve(p, Edge::v1);
    for (int t = 0; t < 4; ++t) {
        EXPECT_EQ(u0.points[t], p.at(0, t));
        EXPECT_EQ(v1.points[t], p.at(t, 3));
    }
    EXPECT_EQ(boundary_curve(p, Edge::u1).points[2], p.at(3, 2));
    EXPECT_EQ(boundary_curve(p, Edge::v0).points[1], p.at(1, 0));
}

TEST(Patch, EdgeIndicesPairBoundaryWithTheTwinsThatGovernIt) {
    // u edges are governed by k=1 twins, v edges by k=0 twins (docs/gregory-patch.md#twins-and-edges).
    EXPECT_EQ(edge_indices(Edge::u0).inner[1], point_index(1, 1, 1));
    EXPECT_EQ(edge_indices(Edge::u1).inner[2], point_index(2, 2, 1));
    EXPECT_EQ(edge_indices(Edge::v0).inner[2], point_index(2, 1, 0));
    EXPECT_EQ(edge_indices(Edge::v1).inner[1], point_index(1, 2, 0));
    EXPECT_EQ(edge_indices(Edge::v1).inner[0], point_index(0, 2));
}

TEST(Patch, ControlBoundsContainEveryPoint) {
    std::mt19937 rng(3);
    const Patch p = test::random_patch(rng);
    const Bounds b = control_bounds(p);
    for (const glm::vec3& q : p.points) {
        for (int c = 0; c < 3; ++c) {
            EXPECT_LE(b.min[c], q[c]);
            EXPECT_GE(b.max[c], q[c]);
        }
    }
}

TEST(Patch, CheckFiniteNamesTheBadPoint) {
    Patch p;
    EXPECT_TRUE(check_finite(p));
    p.points[13].y = std::numeric_limits<float>::infinity();
    const Status s = check_finite(p);
    ASSERT_FALSE(s);
    EXPECT_EQ(s.error().code, ErrorCode::non_finite);
    EXPECT_NE(s.error().message.find("13"), std::string::npos);
}

TEST(Patch, ReparameterizedPatchIsTheSameSurface) {
    std::mt19937 rng(4);
    const Patch p = test::random_patch(rng);
    for (int code = 0; code < 8; ++code) {
        const test::Symmetry s{(code & 1) != 0, (code & 2) != 0, (code & 4) != 0};
        const Patch q = test::reparameterize(p, s);
        for (float u : {0.0f, 0.2f, 0.7f, 1.0f}) {
            for (float v : {0.0f, 0.4f, 0.9f, 1.0f}) {
                const UV o = test::map_uv(s, u, v);
                const glm::vec3 a = evaluate(q, u, v).position, b = evaluate(p, o.u, o.v).position;
                EXPECT_LT(glm::length(a - b), 1e-5f) << "symmetry " << code << " at " << u << "," << v;
            }
        }
    }
}

TEST(Patch, SurfaceBoundariesAreTheBoundaryCurves) {
    std::mt19937 rng(5);
    const Patch p = test::random_patch(rng, 0.0f, 0.8f);
    for (Edge e : {Edge::u0, Edge::u1, Edge::v0, Edge::v1}) {
        const CubicBezier c = boundary_curve(p, e);
        for (int i = 0; i <= 20; ++i) {
            const float t = float(i) / 20.0f;
            const UV uv = edge_uv(e, t);
            const glm::dvec3 on_surface = evaluate_precise(p, uv.u, uv.v).position;
            EXPECT_LT(glm::length(on_surface - evaluate(c, double(t))), 1e-12) << to_string(e) << " t " << t;
        }
    }
}
