#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <gregfold/evaluate.h>

// Not installed: evaluate_grid with each kernel by name.
#include "../engine/core/src/grid_kernel.h"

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

// ---------------------------------------------------------------------------
// The grid kernels (engine/core/src/grid_layout.h) against the double-precision
// evaluation, each kernel this CPU can run. The unit of error: for a position
// coordinate, the float spacing at max(|coordinate|, the patch's extent from
// P0); for a normal component, 2^-24 times 1 + extent (|du| + |dv|) /
// |du x dv|, the normal's sensitivity to rounding in du and dv at the
// patch's scale (docs/figures.md#evaluation-rate).

namespace {

constexpr detail::GridIsa kKernels[] = {detail::GridIsa::scalar, detail::GridIsa::avx2, detail::GridIsa::avx512};

// Wavy, far off, tiny, huge, crumpled and Bezier cages.
Patch mixed_patch(std::mt19937& rng, int kind) {
    Patch p = test::random_patch(rng, 0.0f, 0.4f);
    const glm::vec3 offset(1.0e4f, -3.0e3f, 500.0f);
    switch (kind % 6) {
    case 1:
        for (glm::vec3& q : p.points) q += offset;
        break;
    case 2:
        for (glm::vec3& q : p.points) q *= 1e-4f;
        break;
    case 3:
        for (glm::vec3& q : p.points) q *= 1e4f;
        break;
    case 4:
        for (glm::vec3& q : p.points) q = test::random_vec(rng, -1.0f, 1.0f);
        break;
    case 5:
        for (int t = 0; t < 4; ++t) p.points[16 + t] = p.points[std::array{5, 6, 9, 10}[t]];
        break;
    default:
        break;
    }
    return p;
}

struct GridError {
    double position = 0.0, normal = 0.0;
    int normals_checked = 0;
};

GridError grid_error(detail::GridIsa isa, int nu, int nv, std::span<const Patch> patches) {
    const GridBasis basis = make_grid_basis(nu, nv).value();
    const std::size_t samples = std::size_t(nu) * nv;
    std::vector<glm::vec3> pos(patches.size() * samples), nrm(pos.size());
    EXPECT_TRUE(detail::evaluate_grid_with(isa, basis, patches, pos, nrm));
    GridError e;
    for (std::size_t p = 0; p < patches.size(); ++p) {
        const double extent = test::extent_from_p0(patches[p]);
        for (std::size_t s = 0; s < samples; ++s) {
            const SurfacePointD r = evaluate_precise(patches[p], double(s % nu) / (nu - 1), double(s / nu) / (nv - 1));
            const glm::vec3 fp = pos[p * samples + s], fn = nrm[p * samples + s];
            const double cross = glm::length(glm::cross(r.du, r.dv));
            const double lengths = glm::length(r.du) * glm::length(r.dv);
            // Near-degenerate tangent planes are the fallback's (tests below).
            const bool check_normal = cross > 1e-4 * lengths;
            const double cond = 1.0 + extent * (glm::length(r.du) + glm::length(r.dv)) / cross;
            for (int c = 0; c < 3; ++c) {
                e.position = std::max(e.position, std::fabs(fp[c] - r.position[c]) /
                                                      test::float_spacing(std::max(std::fabs(r.position[c]), extent)));
                if (check_normal) e.normal = std::max(e.normal, std::fabs(fn[c] - r.normal[c]) / (std::ldexp(1.0, -24) * cond));
            }
            e.normals_checked += check_normal ? 1 : 0;
        }
    }
    return e;
}

// Random grid sizes, and the sizes that meet the kernels' edges: blocks of
// 16 and 8 samples, chunks of 24 blocks and 64 rows, the largest grids.
std::vector<std::pair<int, int>> grid_sizes() {
    std::vector<std::pair<int, int>> sizes = {{2, 2}, {2, 3}, {3, 2}, {4, 4}, {8, 8}, {9, 7}, {15, 15}, {16, 16},
                                              {17, 17}, {33, 33}, {65, 9}, {5, 130}, {1025, 2}, {2, 1025}};
    std::mt19937 rng(40);
    std::uniform_int_distribution<int> d(2, 48);
    for (int i = 0; i < 40; ++i) sizes.emplace_back(d(rng), d(rng));
    return sizes;
}

} // namespace

TEST(Evaluate, GridKernelsMatchTheDoubleReferenceWithinUlps) {
    // Bounds with headroom over what the kernels measure here (printed:
    // 3.45 and 2.55 ulps at most, scalar 2.40 for normals). The 180-FMA
    // kernel they replaced measured 3.95 and 2.47 on this same set, so
    // positions gained a little and normals stayed within 0.1 ulp.
    constexpr double kPositionUlps = 6.0, kNormalUlps = 6.0;
    const auto sizes = grid_sizes();
    for (detail::GridIsa isa : kKernels) {
        if (!detail::grid_isa_supported(isa)) {
            std::printf("  %s kernel: not supported here, skipped\n", detail::grid_isa_name(isa));
            continue;
        }
        std::mt19937 rng(41);
        GridError worst;
        for (auto [nu, nv] : sizes) {
            std::vector<Patch> patches;
            for (int k = 0; k < (nu * nv > 4000 ? 3 : 12); ++k) patches.push_back(mixed_patch(rng, k));
            const GridError e = grid_error(isa, nu, nv, patches);
            EXPECT_LE(e.position, kPositionUlps) << detail::grid_isa_name(isa) << " " << nu << "x" << nv;
            EXPECT_LE(e.normal, kNormalUlps) << detail::grid_isa_name(isa) << " " << nu << "x" << nv;
            worst.position = std::max(worst.position, e.position);
            worst.normal = std::max(worst.normal, e.normal);
            worst.normals_checked += e.normals_checked;
        }
        std::printf("  %s kernel: worst position %.2f ulps, normal %.2f ulps (%d normals)\n",
                    detail::grid_isa_name(isa), worst.position, worst.normal, worst.normals_checked);
        EXPECT_GT(worst.normals_checked, 100000);
    }
}

TEST(Evaluate, GridVectorKernelsAgreeBitForBit) {
    // Same operations in the same order (grid_simd.h), 16 or 8 lanes.
    if (!detail::grid_isa_supported(detail::GridIsa::avx2) || !detail::grid_isa_supported(detail::GridIsa::avx512)) {
        GTEST_SKIP() << "needs AVX2 and AVX-512";
    }
    std::mt19937 rng(42);
    for (auto [nu, nv] : grid_sizes()) {
        const GridBasis basis = make_grid_basis(nu, nv).value();
        std::vector<Patch> patches;
        for (int k = 0; k < 6; ++k) patches.push_back(mixed_patch(rng, k));
        const std::size_t n = patches.size() * nu * nv;
        std::vector<glm::vec3> p2(n), n2(n), p5(n), n5(n);
        ASSERT_TRUE(detail::evaluate_grid_with(detail::GridIsa::avx2, basis, patches, p2, n2));
        ASSERT_TRUE(detail::evaluate_grid_with(detail::GridIsa::avx512, basis, patches, p5, n5));
        EXPECT_EQ(0, std::memcmp(p2.data(), p5.data(), n * sizeof(glm::vec3))) << nu << "x" << nv;
        EXPECT_EQ(0, std::memcmp(n2.data(), n5.data(), n * sizeof(glm::vec3))) << nu << "x" << nv;
    }
}

TEST(Evaluate, GridPicksAKernelAndEvaluatesWithIt) {
    const char* name = detail::grid_isa_name(detail::GridIsa::best);
    std::printf("  evaluate_grid uses the %s kernel here\n", name);
    EXPECT_TRUE(std::string(name) == "scalar" || std::string(name) == "avx2" || std::string(name) == "avx512");
    std::mt19937 rng(43);
    std::vector<Patch> patches;
    for (int k = 0; k < 5; ++k) patches.push_back(mixed_patch(rng, k));
    const GridBasis basis = make_grid_basis(17, 17).value();
    std::vector<glm::vec3> a(patches.size() * 289), an(a.size()), b(a.size()), bn(a.size());
    ASSERT_TRUE(evaluate_grid(basis, patches, a, an));
    ASSERT_TRUE(detail::evaluate_grid_with(detail::GridIsa::best, basis, patches, b, bn));
    EXPECT_EQ(a, b);
    EXPECT_EQ(an, bn);
}

TEST(Evaluate, GridNonFinitePatchesAreRejectedAndNothingIsWritten) {
    // As before the separable kernels: every kernel checks first, names the
    // patch, and leaves the outputs as they were.
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    std::mt19937 rng(44);
    const GridBasis basis = make_grid_basis(9, 6).value();
    for (detail::GridIsa isa : kKernels) {
        if (!detail::grid_isa_supported(isa)) continue;
        for (float bad : {nan, inf, -inf}) {
            std::vector<Patch> patches{test::random_patch(rng), test::random_patch(rng), test::random_patch(rng)};
            patches[2].points[17].y = bad;
            const glm::vec3 sentinel(7.0f, -7.0f, 7.0f);
            std::vector<glm::vec3> pos(patches.size() * 54, sentinel), nrm(pos.size(), sentinel);
            const Status s = detail::evaluate_grid_with(isa, basis, patches, pos, nrm);
            ASSERT_FALSE(s);
            EXPECT_EQ(s.error().code, ErrorCode::non_finite);
            EXPECT_NE(s.error().message.find("patches[2]"), std::string::npos);
            for (std::size_t i = 0; i < pos.size(); ++i) {
                ASSERT_EQ(pos[i], sentinel);
                ASSERT_EQ(nrm[i], sentinel);
            }
        }
    }
}

TEST(Evaluate, GridDegenerateNormalsComeFromEvaluateAsBefore) {
    // A collapsed edge (v=0 to a point) and a collapsed corner (P00 = P10):
    // where du x dv vanishes each kernel gives evaluate()'s normal, the limit
    // from inside (finite, unit); everywhere the normal is finite. A patch of
    // equal points gets zero normals.
    std::mt19937 rng(45);
    Patch edge = test::random_patch(rng);
    for (int i = 0; i < 4; ++i) edge.at(i, 0) = glm::vec3(1.5f, 0.0f, 0.0f);
    Patch corner = test::random_patch(rng);
    corner.at(1, 0) = corner.at(0, 0);
    Patch flat;
    for (glm::vec3& q : flat.points) q = glm::vec3(1.0f, 2.0f, 3.0f);
    const std::vector<Patch> patches{edge, corner, flat};
    for (auto [nu, nv] : {std::pair{5, 5}, std::pair{17, 17}, std::pair{2, 9}, std::pair{33, 3}}) {
        const GridBasis basis = make_grid_basis(nu, nv).value();
        const std::size_t samples = std::size_t(nu) * nv;
        for (detail::GridIsa isa : kKernels) {
            if (!detail::grid_isa_supported(isa)) continue;
            std::vector<glm::vec3> pos(patches.size() * samples), nrm(pos.size());
            ASSERT_TRUE(detail::evaluate_grid_with(isa, basis, patches, pos, nrm));
            for (std::size_t p = 0; p < 2; ++p) {
                for (std::size_t s = 0; s < samples; ++s) {
                    const float u = float(s % nu) / float(nu - 1), v = float(s / nu) / float(nv - 1);
                    const glm::vec3 n = nrm[p * samples + s];
                    ASSERT_NEAR(glm::length(n), 1.0f, 1e-5f) << detail::grid_isa_name(isa) << " patch " << p;
                    const bool at_collapse = p == 0 ? v == 0.0f : (u == 0.0f && v == 0.0f);
                    if (at_collapse) {
                        EXPECT_EQ(n, evaluate(patches[p], u, v).normal) << detail::grid_isa_name(isa);
                    }
                }
            }
            for (std::size_t s = 0; s < samples; ++s) EXPECT_EQ(nrm[2 * samples + s], glm::vec3(0.0f));
        }
    }
}

TEST(Evaluate, GridBasisCopiesEvaluateAlikeAndForgedOnesAreRejected) {
    // The table sits at a 64-byte line of the basis as made; a copy keeps
    // that offset, wherever its own storage lands, and evaluates the same.
    std::mt19937 rng(46);
    const std::vector<Patch> patches{test::random_patch(rng), test::random_patch(rng)};
    const GridBasis basis = make_grid_basis(17, 11).value();
    std::vector<glm::vec3> a(patches.size() * 187), an(a.size()), b(a.size()), bn(a.size());
    ASSERT_TRUE(evaluate_grid(basis, patches, a, an));
    for (int trial = 0; trial < 8; ++trial) {
        std::vector<char> shift(std::size_t(16 * trial + 8)); // moves the next allocation around
        const GridBasis copy = basis;
        ASSERT_TRUE(evaluate_grid(copy, patches, b, bn));
        EXPECT_EQ(a, b);
        EXPECT_EQ(an, bn);
    }
    GridBasis forged = basis;
    forged.weights[0] = 99.0f;
    EXPECT_EQ(evaluate_grid(forged, patches, b, bn).error().code, ErrorCode::invalid_argument);
    forged = basis;
    forged.nu = 3000;
    EXPECT_EQ(evaluate_grid(forged, patches, b, bn).error().code, ErrorCode::invalid_argument);
}
