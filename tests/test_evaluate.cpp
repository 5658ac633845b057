#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include <gregfold/evaluate.h>

#include "test_util.h"

using namespace gregfold;

namespace {

double patch_size(const Patch& p) {
    const Bounds b = control_bounds(p);
    return glm::length(glm::dvec3(b.max - b.min));
}

const float kParams[] = {0.0f, 1e-7f, 1e-3f, 0.13f, 0.5f, 0.77f, 0.999f, 1.0f};

} // namespace

TEST(Evaluate, BezierPatchEqualsTheBezierFormula) {
    std::mt19937 rng(10);
    for (int trial = 0; trial < 20; ++trial) {
        std::array<glm::vec3, 16> grid;
        for (auto& g : grid) g = test::random_vec(rng, -2, 2);
        const Patch p = make_bezier_patch(grid);
        for (float u : kParams) {
            for (float v : kParams) {
                const glm::dvec3 ref = test::bezier_reference(grid, u, v);
                EXPECT_LT(glm::length(evaluate_precise(p, u, v).position - ref), 1e-12);
                EXPECT_LT(glm::length(glm::dvec3(evaluate(p, u, v).position) - ref), 1e-5);
            }
        }
    }
}

TEST(Evaluate, CornersAreCornerPointsWithFiniteUnitNormals) {
    std::mt19937 rng(11);
    const Patch p = test::random_patch(rng);
    const int corner_index[4] = {0, 3, 12, 15};
    const float cu[4] = {0, 1, 0, 1}, cv[4] = {0, 0, 1, 1};
    for (int c = 0; c < 4; ++c) {
        const SurfacePoint s = evaluate(p, cu[c], cv[c]);
        EXPECT_LT(glm::length(s.position - p.points[corner_index[c]]), 1e-6f);
        EXPECT_NEAR(glm::length(s.normal), 1.0f, 1e-5f);
        EXPECT_TRUE(std::isfinite(s.du.x + s.du.y + s.du.z + s.dv.x + s.dv.y + s.dv.z));
    }
    // At (0,0) the partials are those of the boundary curves: 3 (P10 - P00), 3 (P01 - P00).
    const SurfacePointD s = evaluate_precise(p, 0.0, 0.0);
    EXPECT_LT(glm::length(s.du - 3.0 * (glm::dvec3(p.at(1, 0)) - glm::dvec3(p.at(0, 0)))), 1e-12);
    EXPECT_LT(glm::length(s.dv - 3.0 * (glm::dvec3(p.at(0, 1)) - glm::dvec3(p.at(0, 0)))), 1e-12);
}

TEST(Evaluate, ContinuousApproachingEveryCorner) {
    std::mt19937 rng(12);
    const Patch p = test::random_patch(rng);
    const double size = patch_size(p);
    const double cu[4] = {0, 1, 0, 1}, cv[4] = {0, 0, 1, 1};
    for (int c = 0; c < 4; ++c) {
        const SurfacePointD at = evaluate_precise(p, cu[c], cv[c]);
        double prev_jump = 1e9;
        for (double eps : {1e-2, 1e-4, 1e-6, 1e-9, 1e-12}) {
            // Approach along the diagonal and along each edge.
            for (auto [du, dv] : {std::pair{1.0, 1.0}, std::pair{1.0, 0.0}, std::pair{0.0, 1.0}, std::pair{1.0, 0.3}}) {
                const double u = cu[c] == 0 ? eps * du : 1 - eps * du;
                const double v = cv[c] == 0 ? eps * dv : 1 - eps * dv;
                const SurfacePointD near = evaluate_precise(p, u, v);
                EXPECT_LT(glm::length(near.position - at.position), 10.0 * eps * size);
                EXPECT_LT(glm::length(near.du - at.du), 1e3 * eps * size);
                EXPECT_LT(glm::length(near.dv - at.dv), 1e3 * eps * size);
                EXPECT_LT(std::acos(std::min(1.0, glm::dot(near.normal, at.normal))), 1e3 * eps + 1e-7);
            }
            const double jump = glm::length(evaluate_precise(p, cu[c] == 0 ? eps : 1 - eps, cv[c] == 0 ? eps : 1 - eps).position -
                                            at.position);
            EXPECT_LE(jump, prev_jump);
            prev_jump = jump;
        }
        // The float evaluator is finite right next to the corner too.
        const SurfacePoint f = evaluate(p, cu[c] == 0 ? 1e-30f : 1.0f - 6e-8f, cv[c] == 0 ? 1e-30f : 1.0f - 6e-8f);
        EXPECT_TRUE(std::isfinite(f.position.x + f.normal.x + f.du.x + f.dv.y));
        EXPECT_NEAR(glm::length(f.normal), 1.0f, 1e-5f);
    }
}

TEST(Evaluate, AnalyticDerivativesMatchCentralDifferences) {
    std::mt19937 rng(13);
    for (int trial = 0; trial < 10; ++trial) {
        const Patch p = test::random_patch(rng);
        for (double u : {0.05, 0.3, 0.5, 0.81, 0.95}) {
            for (double v : {0.02, 0.4, 0.66, 0.97}) {
                const double h = 1e-6;
                const SurfacePointD s = evaluate_precise(p, u, v);
                const glm::dvec3 du = (evaluate_precise(p, u + h, v).position - evaluate_precise(p, u - h, v).position) / (2 * h);
                const glm::dvec3 dv = (evaluate_precise(p, u, v + h).position - evaluate_precise(p, u, v - h).position) / (2 * h);
                EXPECT_LT(glm::length(s.du - du), 1e-7 * glm::length(s.du) + 1e-8);
                EXPECT_LT(glm::length(s.dv - dv), 1e-7 * glm::length(s.dv) + 1e-8);
                // The float evaluator agrees with the double one.
                const SurfacePoint f = evaluate(p, float(u), float(v));
                EXPECT_LT(glm::length(glm::dvec3(f.du) - s.du), 1e-5 * glm::length(s.du));
            }
        }
    }
}

TEST(Evaluate, DerivativesNearCornersMatchCentralDifferences) {
    // The rational blend's derivative matters most where u + v is small.
    std::mt19937 rng(14);
    const Patch p = test::random_patch(rng);
    for (auto [u, v] : {std::pair{1e-3, 2e-3}, std::pair{0.999, 1e-3}, std::pair{2e-3, 0.998}, std::pair{0.997, 0.999}}) {
        const double h = 1e-7;
        const SurfacePointD s = evaluate_precise(p, u, v);
        const glm::dvec3 du = (evaluate_precise(p, u + h, v).position - evaluate_precise(p, u - h, v).position) / (2 * h);
        const glm::dvec3 dv = (evaluate_precise(p, u, v + h).position - evaluate_precise(p, u, v - h).position) / (2 * h);
        EXPECT_LT(glm::length(s.du - du), 1e-6 * glm::length(s.du));
        EXPECT_LT(glm::length(s.dv - dv), 1e-6 * glm::length(s.dv));
    }
}

TEST(Evaluate, KOneTwinLeavesVEdgeCrossDerivativesUntouched) {
    std::mt19937 rng(15);
    const Patch p = test::random_patch(rng);
    for (int twin : {16, 17, 18, 19}) {
        Patch q = p;
        q.points[twin] += glm::vec3(0.7f, -0.4f, 1.1f);
        for (double u = 0.0; u <= 1.0; u += 0.05) {
            for (double v : {0.0, 1.0}) {
                EXPECT_EQ(evaluate_precise(q, u, v).position, evaluate_precise(p, u, v).position);
                EXPECT_LT(glm::length(evaluate_precise(q, u, v).dv - evaluate_precise(p, u, v).dv), 1e-13);
            }
        }
        // ...while it does change the u=0 or u=1 cross derivative.
        const double u_edge = (twin == 16 || twin == 18) ? 0.0 : 1.0;
        EXPECT_GT(glm::length(evaluate_precise(q, u_edge, 0.5).du - evaluate_precise(p, u_edge, 0.5).du), 0.1);
    }
}

TEST(Evaluate, KZeroTwinLeavesUEdgeCrossDerivativesUntouched) {
    std::mt19937 rng(16);
    const Patch p = test::random_patch(rng);
    for (int twin : {5, 6, 9, 10}) {
        Patch q = p;
        q.points[twin] += glm::vec3(-0.5f, 0.9f, 0.6f);
        for (double v = 0.0; v <= 1.0; v += 0.05) {
            for (double u : {0.0, 1.0}) {
                EXPECT_EQ(evaluate_precise(q, u, v).position, evaluate_precise(p, u, v).position);
                EXPECT_LT(glm::length(evaluate_precise(q, u, v).du - evaluate_precise(p, u, v).du), 1e-13);
            }
        }
        const double v_edge = (twin == 5 || twin == 6) ? 0.0 : 1.0;
        EXPECT_GT(glm::length(evaluate_precise(q, 0.5, v_edge).dv - evaluate_precise(p, 0.5, v_edge).dv), 0.1);
    }
}

TEST(Evaluate, BasisIsNonNegativeAndSumsToOne) {
    // The weight of point k is the surface of the patch with P_k = 1, others 0.
    for (float u : kParams) {
        for (float v : kParams) {
            double sum = 0.0;
            for (int k = 0; k < kPatchPoints; ++k) {
                Patch indicator;
                indicator.points[k] = glm::vec3(1.0f, 0.0f, 0.0f);
                const double w = evaluate_precise(indicator, u, v).position.x;
                EXPECT_GE(w, 0.0) << "k " << k << " at " << u << "," << v;
                sum += w;
            }
            EXPECT_NEAR(sum, 1.0, 1e-14);
        }
    }
}

TEST(Evaluate, EveryPointLiesInTheConvexHull) {
    // Support-function test: for each direction d, d.S <= max_k d.P_k.
    std::mt19937 rng(17);
    std::vector<glm::dvec3> dirs;
    for (int i = 0; i < 200; ++i) dirs.push_back(glm::normalize(glm::dvec3(test::random_vec(rng, -1, 1)) + 1e-9));
    for (int trial = 0; trial < 20; ++trial) {
        const Patch p = test::random_patch(rng, 0.0f, 1.5f);
        for (int i = 0; i <= 20; ++i) {
            for (int j = 0; j <= 20; ++j) {
                const glm::dvec3 s = evaluate_precise(p, i / 20.0, j / 20.0).position;
                for (const glm::dvec3& d : dirs) {
                    double support = -1e300;
                    for (const glm::vec3& q : p.points) support = std::max(support, glm::dot(d, glm::dvec3(q)));
                    EXPECT_LE(glm::dot(d, s), support + 1e-12);
                }
            }
        }
    }
}

TEST(Evaluate, GridMatchesPointwiseEvaluation) {
    std::mt19937 rng(18);
    std::vector<Patch> patches;
    for (int i = 0; i < 7; ++i) patches.push_back(test::random_patch(rng, float(i)));
    const int nu = 17, nv = 13;
    Result<GridBasis> basis = make_grid_basis(nu, nv);
    ASSERT_TRUE(basis);
    std::vector<glm::vec3> pos(patches.size() * nu * nv), nrm(pos.size());
    ASSERT_TRUE(evaluate_grid(basis.value(), patches, pos, nrm));
    for (std::size_t p = 0; p < patches.size(); ++p) {
        const double size = patch_size(patches[p]);
        for (int s = 0; s < nu * nv; ++s) {
            const SurfacePointD ref = evaluate_precise(patches[p], double(s % nu) / (nu - 1), double(s / nu) / (nv - 1));
            EXPECT_LT(glm::length(glm::dvec3(pos[p * nu * nv + s]) - ref.position), 1e-6 * size);
            EXPECT_LT(glm::length(glm::dvec3(nrm[p * nu * nv + s]) - ref.normal), 1e-5);
        }
    }
}

TEST(Evaluate, GridRejectsWrongSizesAndNonFinitePatches) {
    Result<GridBasis> basis = make_grid_basis(3, 3);
    ASSERT_TRUE(basis);
    std::vector<Patch> patches(2);
    std::vector<glm::vec3> pos(17), nrm(18);
    EXPECT_EQ(evaluate_grid(basis.value(), patches, pos, nrm).error().code, ErrorCode::invalid_argument);
    pos.resize(18);
    patches[1].points[4].z = std::numeric_limits<float>::quiet_NaN();
    const Status s = evaluate_grid(basis.value(), patches, pos, nrm);
    ASSERT_FALSE(s);
    EXPECT_EQ(s.error().code, ErrorCode::non_finite);
    EXPECT_NE(s.error().message.find("patches[1]"), std::string::npos);
    EXPECT_FALSE(make_grid_basis(1, 5));
    EXPECT_FALSE(make_grid_basis(5, 100000));
}

TEST(Evaluate, AllPointsEqualGivesFiniteOutput) {
    Patch p;
    for (glm::vec3& q : p.points) q = glm::vec3(1.0f, 2.0f, 3.0f);
    for (float u : kParams) {
        for (float v : kParams) {
            const SurfacePoint s = evaluate(p, u, v);
            EXPECT_LT(glm::length(s.position - glm::vec3(1, 2, 3)), 1e-5f);
            EXPECT_EQ(s.normal, glm::vec3(0.0f)); // no tangent plane: documented zero
            EXPECT_TRUE(std::isfinite(s.du.x + s.dv.x));
        }
    }
    Result<GridBasis> basis = make_grid_basis(5, 5);
    std::vector<Patch> patches{p};
    std::vector<glm::vec3> pos(25), nrm(25);
    ASSERT_TRUE(evaluate_grid(basis.value(), patches, pos, nrm));
    for (const glm::vec3& n : nrm) EXPECT_EQ(n, glm::vec3(0.0f));
}

TEST(Evaluate, CollapsedEdgeGivesTheLimitNormalAtItsCorners) {
    // v=0 collapsed to a point (a triangle-like patch, as at a pole).
    std::mt19937 rng(19);
    Patch p = test::random_patch(rng);
    for (int i = 0; i < 4; ++i) p.at(i, 0) = glm::vec3(1.5f, 0.0f, 0.0f);
    for (float u : {0.0f, 0.5f, 1.0f}) {
        const SurfacePoint s = evaluate(p, u, 0.0f);
        EXPECT_NEAR(glm::length(s.normal), 1.0f, 1e-5f) << u;
        // Close to the normal slightly inside.
        const SurfacePoint inside = evaluate(p, u + 0.02f * (0.5f - u), 0.02f);
        EXPECT_GT(glm::dot(s.normal, inside.normal), 0.9f);
    }
}

TEST(Evaluate, NonFiniteControlPointsDoNotCrash) {
    Patch p;
    p.points[7] = glm::vec3(std::numeric_limits<float>::infinity(), 0.0f, 0.0f);
    p.points[17] = glm::vec3(std::numeric_limits<float>::quiet_NaN());
    for (float u : kParams) {
        for (float v : kParams) (void)evaluate(p, u, v); // NaN in, NaN out; no crash, no hang
    }
    EXPECT_FALSE(check_finite(p));
}

TEST(Evaluate, ParametersOutsideTheSquareAreClamped) {
    std::mt19937 rng(20);
    const Patch p = test::random_patch(rng);
    EXPECT_EQ(evaluate(p, -3.0f, 0.5f).position, evaluate(p, 0.0f, 0.5f).position);
    EXPECT_EQ(evaluate(p, 0.5f, 7.0f).position, evaluate(p, 0.5f, 1.0f).position);
}
