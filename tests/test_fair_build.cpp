// The vertex-interpolating build (build_garment) is fair on the shapes an
// artist checks with cel shading (docs/gltf.md#fairness): a tube stays on
// its cylinder and a UV sphere with fan poles on its sphere, in position and
// in normal; a mesh with genuine triangles is split only locally, and a
// _FOLD seam painted on it survives the split.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>

#include <gregfold/evaluate.h>
#include <gregfold/garment_builder.h>
#include <gregfold/network.h>
#include <gregfold/network_fold.h>

#include "geometry_util.h"

#include "gltf/cages.h"

using namespace gregfold;
using namespace gregfold_test;

namespace {

// How far a unit cylinder about z (axis = true) or a unit sphere about the
// origin the surface strays, over 9 x 9 samples a patch: radius error as a %
// of the radius, normal error to the exact normal in degrees (max and rms).
struct Deviation {
    double radial_percent = 0.0;
    double normal_deg = 0.0;
    double normal_rms_deg = 0.0;
};

// Patches with a corner at |z| >= skip_z are left out (0: none).
Deviation deviation(const PatchNetwork& net, bool cylinder, double skip_z = 2.0) {
    Deviation d;
    double sum = 0.0;
    std::size_t n = 0;
    for (const Patch& p : net.patches) {
        bool near_pole = false;
        for (int c : {0, 3, 12, 15}) near_pole = near_pole || std::abs(p.points[std::size_t(c)].z) >= skip_z;
        if (near_pole) continue;
        for (int j = 0; j <= 8; ++j) {
            for (int i = 0; i <= 8; ++i) {
                const SurfacePointD s = evaluate_precise(p, i / 8.0, j / 8.0);
                const glm::dvec3 radial = cylinder ? glm::dvec3(s.position.x, s.position.y, 0.0) : s.position;
                const double r = glm::length(radial);
                const double a = std::atan2(glm::length(glm::cross(radial / r, s.normal)), glm::dot(radial / r, s.normal)) * 57.29577951308232;
                d.radial_percent = std::max(d.radial_percent, 100.0 * std::abs(r - 1.0));
                d.normal_deg = std::max(d.normal_deg, a);
                sum += a * a;
                ++n;
            }
        }
    }
    d.normal_rms_deg = std::sqrt(sum / double(std::max<std::size_t>(n, 1)));
    return d;
}

using test::cusps;

// A tube of 24 x 12 quads closed at z = 0 by a fan of 24 triangles about a
// centre vertex (the wrist of a sleeve), with `_FOLD` painted on ring `ring`.
TriangleMesh fan_closed_tube(int ring) {
    TriangleMesh m = quad_tube(24, 12, 3.0f);
    const std::uint32_t centre = std::uint32_t(m.positions.size());
    m.positions.emplace_back(0.0f, 0.0f, -0.4f);
    for (std::uint32_t i = 0; i < 24; ++i) m.indices.insert(m.indices.end(), {centre, (i + 1) % 24, i});
    m.fold.assign(m.positions.size(), 0.0f);
    for (int i = 0; i < 24; ++i) m.fold[std::size_t(ring * 24 + i)] = 1.0f;
    return m;
}

// A tube of radius 0.045 about (0.2, 0.85) along z, 16 x 6 quads, closed at
// z = 0 by a flat fan of 16 triangles whose NORMAL is the cap's (-z), so the
// rim is a crease (split normals), as the wrist of tests/data/fold_sleeve.gltf.
TriangleMesh wrist_capped_tube() {
    constexpr int kAround = 16;
    const glm::vec3 at(0.2f, 0.85f, 0.0f);
    TriangleMesh m = quad_tube(kAround, 6, 0.5f);
    for (PackedVec3& p : m.positions) {
        m.normals.emplace_back(p.x, p.y, 0.0f);
        p = at + glm::vec3(0.045f * p.x, 0.045f * p.y, p.z);
    }
    const std::uint32_t rim = std::uint32_t(m.positions.size());
    for (int i = 0; i < kAround; ++i) {
        m.positions.push_back(m.positions[std::size_t(i)]);
        m.normals.emplace_back(0.0f, 0.0f, -1.0f);
    }
    const std::uint32_t centre = std::uint32_t(m.positions.size());
    m.positions.push_back(at);
    m.normals.emplace_back(0.0f, 0.0f, -1.0f);
    for (std::uint32_t i = 0; i < kAround; ++i) m.indices.insert(m.indices.end(), {centre, rim + (i + 1) % kAround, rim + i});
    return m;
}

// The patch's normal at its corner (i, j) (i, j in {0, 3}) and the normal of
// the plane of its two boundary chords there, in degrees apart.
double corner_normal_to_chords_deg(const Patch& p, int i, int j) {
    const glm::dvec3 u = glm::dvec3(p.at(3, j)) - glm::dvec3(p.at(0, j)), v = glm::dvec3(p.at(i, 3)) - glm::dvec3(p.at(i, 0));
    const glm::dvec3 chords = glm::normalize(glm::cross(u, v));
    const glm::dvec3 n = evaluate_precise(p, i / 3.0, j / 3.0).normal;
    return std::atan2(glm::length(glm::cross(chords, n)), glm::dot(chords, n)) * 57.29577951308232;
}

} // namespace

TEST(GarmentBuilderFair, OpenGridCornersOfOneFaceAreNeitherDegenerateNorFolded) {
    // A grid corner is one face's: its two boundary edges leave it along the
    // edges, in the plane of its normal, so the corner patch's normal there is
    // its two edges' (before, the open-boundary rule turned them 180 degrees
    // apart: this grid had 4 cusps, its corner normals 19 to 169 degrees off).
    constexpr int kSide = 8;
    const TriangleMesh mesh = folded_grid(kSide, 0.025f);
    Result<GarmentBuild> b = build_garment(mesh);
    ASSERT_TRUE(b) << b.error().message;
    const PatchNetwork& net = b.value().network;
    EXPECT_EQ(cusps(net), 0u);
    int corners = 0;
    for (std::uint32_t v : {0u, std::uint32_t(kSide), std::uint32_t(kSide * (kSide + 1)), std::uint32_t((kSide + 1) * (kSide + 1) - 1)}) {
        for (const Patch& p : net.patches) {
            for (const auto& [i, j] : {std::pair(0, 0), std::pair(3, 0), std::pair(0, 3), std::pair(3, 3)}) {
                if (p.at(i, j) != mesh.positions[v]) continue;
                EXPECT_LT(corner_normal_to_chords_deg(p, i, j), 1.0) << "the grid's corner vertex " << v;
                ++corners;
            }
        }
    }
    EXPECT_EQ(corners, 4) << "each grid corner is one patch's corner";
}

TEST(GarmentBuilderFair, CreaseCurvesAreBitwiseOneCurveOnBothSides) {
    // connect_all's vertex planes move each side's copy of a crease point by
    // its own rounding; the build makes the two copies one again (before, 12
    // of this tube's 32 crease edges were not bitwise shared).
    Result<GarmentBuild> b = build_garment(wrist_capped_tube());
    ASSERT_TRUE(b) << b.error().message;
    const GarmentBuild& g = b.value();
    EXPECT_EQ(g.report.crease_edges, 2u * 16u) << "the rim's 16 edges, each split in 2 by the strips from the fan";
    EXPECT_EQ(find_shared_edges(g.network.patches).edges.size(), g.network.edges.size() + g.report.crease_edges);
    EXPECT_LT(g.report.max_g1_error_degrees, 0.01);
}

TEST(GarmentBuilderFair, TubeStaysOnItsCylinderInPositionAndNormal) {
    // Before: 0.17% of the radius and 2.5 degrees (the normals of the
    // triangles, tilted by which diagonal each quad was cut along).
    Result<GarmentBuild> b = build_garment(quad_tube(24, 12, 3.0f));
    ASSERT_TRUE(b) << b.error().message;
    const Deviation d = deviation(b.value().network, true);
    std::printf("  tube 24 x 12: radius within %.5f%%, normal within %.4f deg (rms %.4f)\n", d.radial_percent, d.normal_deg,
                d.normal_rms_deg);
    EXPECT_LT(d.radial_percent, 0.01);
    EXPECT_LT(d.normal_deg, 0.05);
}

TEST(GarmentBuilderFair, SphereWithFanPolesStaysOnItsSphere) {
    // Before: 0.96% of the radius (split midpoints on the chords), normals
    // 21.9 degrees off at worst, 4.1 rms.
    Result<GarmentBuild> b = build_garment(uv_sphere(32, 16));
    ASSERT_TRUE(b) << b.error().message;
    const Deviation all = deviation(b.value().network, false);
    const Deviation away = deviation(b.value().network, false, 0.92); // beyond the first quad band of each pole
    std::printf("  sphere 32 x 16: radius within %.4f%%, normal within %.3f deg (rms %.3f); away from the poles %.3f deg\n",
                all.radial_percent, all.normal_deg, all.normal_rms_deg, away.normal_deg);
    EXPECT_LT(all.radial_percent, 0.05);
    EXPECT_LT(all.normal_deg, 7.0); // at the valence-32 poles, where the limit surface is 12.8 degrees off
    EXPECT_LT(all.normal_rms_deg, 1.0);
    EXPECT_LT(away.normal_deg, 0.2);
}

TEST(GarmentBuilderFair, TubeAndSphereHaveNoCuspsAndAreG1) {
    for (const TriangleMesh& m : {quad_tube(24, 12, 3.0f), uv_sphere(32, 16), fan_closed_tube(6)}) {
        Result<GarmentBuild> b = build_garment(m);
        ASSERT_TRUE(b) << b.error().message;
        EXPECT_EQ(cusps(b.value().network), 0u);
        EXPECT_LT(b.value().report.max_g1_error_degrees, 0.01);
        EXPECT_EQ(find_shared_edges(b.value().network.patches).edges.size(), b.value().network.edges.size()) << "not watertight";
    }
}

TEST(GarmentBuilderFair, SphereTrianglesAreSplitByStripsNotEveryQuadInFour) {
    Result<GarmentBuild> b = build_garment(uv_sphere(32, 16));
    ASSERT_TRUE(b) << b.error().message;
    const GarmentBuildReport& r = b.value().report;
    const std::size_t all_split = 4 * r.quads_paired + 3 * r.triangles_split; // every quad in 4, as before
    std::printf("  sphere 32 x 16: %zu patches (%zu of %zu quads split), every quad split: %zu\n", r.patches, r.quads_subdivided,
                r.quads_paired, all_split);
    EXPECT_EQ(r.triangles_split, 64u);
    EXPECT_LT(r.patches, all_split);
    // Straight strips from pole to pole: each quad in 2 at most, none in 4.
    EXPECT_LE(r.patches, 2 * r.quads_paired + 3 * r.triangles_split);
    EXPECT_EQ(r.boundary_edges, 0u) << "a T-junction leaves open edges on a closed sphere";
}

TEST(GarmentBuilderFair, FoldPaintedOnAMeshWithTrianglesKeepsItsSeam) {
    // The painted ring's 24 edges (split in 2 by the strips from the fan to
    // the open end, so 48) stay a seam: before, the
    // all-quad split gave its midpoints weight 0 and the seam came out empty.
    Result<GarmentBuild> b = build_garment(fan_closed_tube(6));
    ASSERT_TRUE(b) << b.error().message;
    const GarmentBuild& g = b.value();
    std::printf("  fan-closed tube: %zu patches, %zu seam edges\n", g.report.patches, g.fold.seam.size());
    EXPECT_EQ(g.report.triangles_split, 24u);
    EXPECT_GE(g.fold.seam.size(), 24u);
    EXPECT_TRUE(make_network_fold(g.network, g.fold)) << "the seam is not one chain or ring";
}

TEST(GarmentBuilderFair, QuadsReplacedByTriangleFansAreSplitLocallyWatertightAndG1) {
    // Quads of a closed sphere replaced, at random, by fans of 4 triangles
    // about a new centre (no two of which pair): every build is watertight
    // with no T-junction (no open edge on the closed sphere), G1, and
    // splits fewer quads than it has.
    std::uint32_t seed = 12345;
    auto next = [&] { return seed = seed * 1664525u + 1013904223u; };
    for (int trial = 0; trial < 20; ++trial) {
        TriangleMesh m = uv_sphere(16, 10);
        std::vector<std::uint32_t> idx(m.indices.begin(), m.indices.begin() + 3 * 16); // the south fan
        const std::size_t quads_end = m.indices.size() - 3 * 16;
        for (std::size_t t = idx.size(); t < quads_end; t += 6) {
            const std::uint32_t* a = &m.indices[t];
            const std::uint32_t* b = &m.indices[t + 3];
            // put_quad's two triangles (a b c, a c d) or (a b d, b c d) back to a b c d.
            const std::array<std::uint32_t, 4> q = a[0] == b[0] ? std::array{a[0], a[1], a[2], b[2]} : std::array{a[0], a[1], b[1], a[2]};
            if ((next() >> 16) % 100 < 8) {
                const std::uint32_t o = std::uint32_t(m.positions.size());
                m.positions.push_back(glm::normalize(m.positions[q[0]] + m.positions[q[1]] + m.positions[q[2]] + m.positions[q[3]]));
                for (int k = 0; k < 4; ++k) idx.insert(idx.end(), {q[std::size_t(k)], q[std::size_t((k + 1) % 4)], o});
            } else {
                idx.insert(idx.end(), a, a + 6);
            }
        }
        idx.insert(idx.end(), m.indices.begin() + std::ptrdiff_t(quads_end), m.indices.end()); // the north fan
        m.indices = idx;
        Result<GarmentBuild> b = build_garment(m);
        ASSERT_TRUE(b) << b.error().message;
        const GarmentBuildReport& r = b.value().report;
        EXPECT_TRUE(validate(b.value().network)) << "trial " << trial;
        EXPECT_EQ(r.boundary_edges, 0u) << "trial " << trial;
        EXPECT_LT(r.max_g1_error_degrees, 0.01) << "trial " << trial;
        EXPECT_LT(r.quads_subdivided, r.quads_paired) << "trial " << trial;
        EXPECT_EQ(cusps(b.value().network), 0u) << "trial " << trial;
    }
}
