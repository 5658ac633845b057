#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <gregfold/evaluate.h>
#include <gregfold/garment_builder.h>

using namespace gregfold;

namespace {

// An n x m grid of quads over a curved height field, each quad written as
// two triangles (diagonals alternating, as exporters do).
TriangleMesh curved_grid(int n, int m, bool with_normals) {
    TriangleMesh mesh;
    auto height = [](float x, float y) { return 0.3f * std::sin(0.8f * x) + 0.2f * std::cos(0.6f * y); };
    for (int j = 0; j <= m; ++j) {
        for (int i = 0; i <= n; ++i) {
            const float x = float(i), y = float(j);
            mesh.positions.push_back({x, y, height(x, y)});
            if (with_normals) {
                const float dx = 0.24f * std::cos(0.8f * x), dy = -0.12f * std::sin(0.6f * y);
                mesh.normals.push_back(glm::normalize(glm::vec3(-dx, -dy, 1.0f)));
            }
        }
    }
    for (int j = 0; j < m; ++j) {
        for (int i = 0; i < n; ++i) {
            const std::uint32_t a = std::uint32_t(j * (n + 1) + i), b = a + 1, c = a + std::uint32_t(n) + 2, d = a + std::uint32_t(n) + 1;
            if ((i + j) % 2 == 0) mesh.indices.insert(mesh.indices.end(), {a, b, c, a, c, d});
            else mesh.indices.insert(mesh.indices.end(), {a, b, d, b, c, d});
        }
    }
    return mesh;
}

bool shared_points_bitwise_equal(const PatchNetwork& net) {
    for (const SharedEdge& e : net.edges) {
        const EdgeIndices ia = edge_indices(e.ea), ib = edge_indices(e.eb);
        for (int t = 0; t < 4; ++t) {
            if (net.patches[e.a].points[ia.boundary[t]] != net.patches[e.b].points[ib.boundary[e.reversed ? 3 - t : t]]) return false;
        }
    }
    return true;
}

} // namespace

TEST(GarmentBuilder, QuadGridExportedAsTrianglesComesBackAsTheSameQuads) {
    const TriangleMesh mesh = curved_grid(6, 4, false);
    Result<GarmentBuild> b = build_garment(mesh);
    ASSERT_TRUE(b) << b.error().message;
    EXPECT_EQ(b.value().report.quads_paired, 24u);
    EXPECT_EQ(b.value().report.triangles_split, 0u);
    EXPECT_EQ(b.value().report.patches, 24u);
    EXPECT_EQ(b.value().network.edges.size(), std::size_t(5 * 4 + 6 * 3));
    EXPECT_EQ(b.value().report.boundary_edges, std::size_t(2 * 6 + 2 * 4));
    // Every patch's corners are one of the grid's quads.
    for (const Patch& p : b.value().network.patches) {
        const glm::vec3 lo = glm::min(glm::min(p.at(0, 0), p.at(3, 0)), glm::min(p.at(0, 3), p.at(3, 3)));
        const glm::vec3 hi = glm::max(glm::max(p.at(0, 0), p.at(3, 0)), glm::max(p.at(0, 3), p.at(3, 3)));
        EXPECT_EQ(hi.x - lo.x, 1.0f);
        EXPECT_EQ(hi.y - lo.y, 1.0f);
    }
}

TEST(GarmentBuilder, CurvedGarmentIsG1OverEveryInteriorEdgeAndWatertight) {
    for (bool normals : {false, true}) {
        Result<GarmentBuild> b = build_garment(curved_grid(8, 6, normals));
        ASSERT_TRUE(b) << b.error().message;
        EXPECT_LT(b.value().report.max_g1_error_degrees, 0.01) << "normals " << normals;
        EXPECT_TRUE(validate(b.value().network));
        EXPECT_TRUE(shared_points_bitwise_equal(b.value().network));
        std::printf("  8x6 curved grid (normals %s): %zu patches, max G1 error %.2e deg\n", normals ? "given" : "computed",
                    b.value().report.patches, b.value().report.max_g1_error_degrees);
    }
}

TEST(GarmentBuilder, LeftoverTriangleIsSplitLocallyWithoutTJunctions) {
    // A grid with one extra triangle fanning off its edge: it cannot pair.
    TriangleMesh mesh = curved_grid(3, 3, false);
    const std::uint32_t apex = std::uint32_t(mesh.positions.size());
    mesh.positions.push_back({1.5f, -1.0f, 0.0f});
    mesh.indices.insert(mesh.indices.end(), {0, apex, 1}); // below the grid's first edge, same winding
    Result<GarmentBuild> b = build_garment(mesh);
    ASSERT_TRUE(b) << b.error().message;
    const GarmentBuildReport& r = b.value().report;
    EXPECT_EQ(r.triangles_split, 1u);
    EXPECT_EQ(r.quads_paired, 9u);
    // The triangle's T-junction on its quad runs straight up that quad's
    // column to the grid's far open edge (turning to the open edge beside it
    // would make slivers): 3 quads split in 2, the other 6 kept.
    EXPECT_EQ(r.quads_subdivided, 3u);
    EXPECT_EQ(r.patches, 6u + 2u * 3u + 3u);
    EXPECT_TRUE(validate(b.value().network));
    EXPECT_TRUE(shared_points_bitwise_equal(b.value().network));
    EXPECT_LT(r.max_g1_error_degrees, 0.01);
    // No T-junction: no patch corner sits halfway along another patch's open edge.
    const PatchNetwork& net = b.value().network;
    std::size_t t_junctions = 0;
    for (const Patch& p : net.patches) {
        for (Edge e : {Edge::u0, Edge::u1, Edge::v0, Edge::v1}) {
            const glm::vec3 half = evaluate(p, edge_uv(e, 0.5f).u, edge_uv(e, 0.5f).v).position;
            for (const Patch& q : net.patches) {
                for (int c : {0, 3, 12, 15}) t_junctions += glm::length(glm::vec3(q.points[std::size_t(c)]) - half) < 1e-5f;
            }
        }
    }
    EXPECT_EQ(t_junctions, 0u);
}

TEST(GarmentBuilder, SplitNormalsStayACrease) {
    // Two quads meeting at a right angle, with split normals along the fold.
    TriangleMesh mesh;
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {1, 0, 0}, {1, 1, 0}, {1, 1, -1}, {1, 0, -1}};
    mesh.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {1, 0, 0}, {1, 0, 0}, {1, 0, 0}, {1, 0, 0}};
    mesh.indices = {0, 1, 2, 0, 2, 3, 4, 7, 6, 4, 6, 5};
    Result<GarmentBuild> b = build_garment(mesh);
    ASSERT_TRUE(b) << b.error().message;
    EXPECT_EQ(b.value().report.crease_edges, 1u);
    EXPECT_TRUE(b.value().network.edges.empty()) << "a crease is not joined";
    // Still watertight along the crease: both patches hold the same curve.
    const Patch &p = b.value().network.patches[0], &q = b.value().network.patches[1];
    int shared = 0;
    for (int k = 0; k < kPatchPoints; ++k) {
        for (int l = 0; l < kPatchPoints; ++l) shared += p.points[k] == q.points[l];
    }
    EXPECT_GE(shared, 4) << "the crease's four boundary points are common";
}

TEST(GarmentBuilder, BadMeshesAreErrorsNamingTheProblem) {
    TriangleMesh mesh = curved_grid(2, 2, false);
    TriangleMesh bad = mesh;
    bad.indices[4] = 999;
    EXPECT_NE(build_garment(bad).error().message.find("triangle 1 index 999"), std::string::npos);
    bad = mesh;
    bad.positions[3].y = std::nanf("");
    EXPECT_EQ(build_garment(bad).error().code, ErrorCode::non_finite);
    bad = mesh;
    bad.indices[2] = bad.indices[1];
    EXPECT_NE(build_garment(bad).error().message.find("degenerate"), std::string::npos);
    bad = mesh;
    bad.indices.pop_back();
    EXPECT_FALSE(build_garment(bad));
    EXPECT_FALSE(build_garment(TriangleMesh{}));
}

TEST(GarmentBuilder, NonManifoldEdgesAreReportedAndLeftUnjoined) {
    // Three quads (six triangles) around one edge, like pages of a book.
    TriangleMesh mesh;
    mesh.positions = {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, 1, 0}, {0, 0, 1}, {0, 1, 1}};
    mesh.indices = {0, 2, 3, 0, 3, 1, 4, 0, 1, 4, 1, 5, 6, 0, 1, 6, 1, 7};
    Result<GarmentBuild> b = build_garment(mesh);
    ASSERT_TRUE(b) << b.error().message;
    EXPECT_GE(b.value().report.non_manifold_edges, 1u);
    EXPECT_TRUE(validate(b.value().network));
}

TEST(GarmentBuilder, OpenBoundariesAreSmoothAlongTheBoundary) {
    // At each boundary vertex between two boundary edges, the two boundary
    // curves leave in opposite directions: the hem is G1 along itself.
    Result<GarmentBuild> b = build_garment(curved_grid(5, 4, false));
    ASSERT_TRUE(b);
    const PatchNetwork& net = b.value().network;
    int checked = 0;
    for (std::size_t p = 0; p < net.patches.size(); ++p) {
        for (std::size_t q = 0; q < net.patches.size(); ++q) {
            if (p == q) continue;
            for (Edge ep : {Edge::u0, Edge::u1, Edge::v0, Edge::v1}) {
                for (Edge eq : {Edge::u0, Edge::u1, Edge::v0, Edge::v1}) {
                    const CubicBezier cp = boundary_curve(net.patches[p], ep), cq = boundary_curve(net.patches[q], eq);
                    for (int ip : {0, 3}) {
                        for (int iq : {0, 3}) {
                            if (cp.points[ip] != cq.points[iq]) continue;
                            const glm::vec3 tp = cp.points[ip == 0 ? 1 : 2] - cp.points[ip];
                            const glm::vec3 tq = cq.points[iq == 0 ? 1 : 2] - cq.points[iq];
                            // Only pairs of edges lying on the boundary and continuing each other.
                            const glm::vec3 far_p = cp.points[3 - ip], far_q = cq.points[3 - iq];
                            if (far_p == far_q) continue;
                            const bool on_hem = cp.points[ip].y == 0.0f && far_p.y == 0.0f && far_q.y == 0.0f;
                            if (!on_hem) continue;
                            EXPECT_LT(glm::length(glm::normalize(tp) + glm::normalize(tq)), 1e-5f);
                            ++checked;
                        }
                    }
                }
            }
        }
    }
    EXPECT_GT(checked, 4);
}

TEST(GarmentBuilder, SkinReachesEveryControlPointAndFollowsTheJoints) {
    // Joint 0 on the left half, joint 1 on the right, blended in the middle column.
    TriangleMesh mesh = curved_grid(2, 2, false);
    for (const glm::vec3& p : mesh.positions) {
        const float w1 = p.x / 2.0f;
        mesh.joints.push_back(glm::uvec4(0, 1, 0, 0));
        mesh.weights.push_back(glm::vec4(1.0f - w1, w1, 0.0f, 0.0f));
    }
    Result<GarmentBuild> b = build_garment(mesh);
    ASSERT_TRUE(b) << b.error().message;
    const GarmentBuild& g = b.value();
    ASSERT_EQ(g.skin.size(), g.network.patches.size() * kPatchPoints);
    // Identity joints leave the cage where it is (to float rounding of the blend).
    std::vector<Patch> out(g.network.patches.size());
    const glm::mat4 identity(1.0f);
    const std::vector<glm::mat4> rest_joints{identity, identity};
    ASSERT_TRUE(skin_points(g.network.patches, g.skin, rest_joints, out));
    for (std::size_t p = 0; p < out.size(); ++p) {
        for (int k = 0; k < kPatchPoints; ++k) {
            EXPECT_LT(glm::length(out[p].points[std::size_t(k)] - g.network.patches[p].points[std::size_t(k)]), 1e-6f);
        }
    }
    // Joint 1 moved up by 1: each point moves by its joint-1 weight, x / 2 on this grid.
    const std::vector<glm::mat4> lifted{identity, glm::translate(identity, glm::vec3(0, 0, 1))};
    ASSERT_TRUE(skin_points(g.network.patches, g.skin, lifted, out));
    for (std::size_t p = 0; p < out.size(); ++p) {
        for (int k = 0; k < kPatchPoints; ++k) {
            const glm::vec3 rest = g.network.patches[p].points[std::size_t(k)];
            EXPECT_NEAR(out[p].points[std::size_t(k)].z - rest.z, rest.x / 2.0f, 0.2f) << "patch " << p << " point " << k;
        }
        // Corners exactly: a corner's skin is its vertex's.
        EXPECT_NEAR(out[p].at(0, 0).z - g.network.patches[p].at(0, 0).z, g.network.patches[p].at(0, 0).x / 2.0f, 1e-5f);
    }
    const std::vector<glm::mat4> too_few{identity};
    EXPECT_FALSE(skin_points(g.network.patches, g.skin, too_few, out));
}

TEST(GarmentBuilder, DuplicateAndTwoSidedTrianglesAreDroppedWithAWarning) {
    // A repeated triangle and the back of another (a two-sided copy) made
    // their edges non-manifold and folded patches back 180 degrees while the
    // build still succeeded; now they are dropped and named in the report.
    const TriangleMesh clean = curved_grid(4, 3, true);
    TriangleMesh mesh = clean;
    const auto tri = [&](std::size_t t, int k) { return mesh.indices[3 * t + std::size_t(k)]; };
    const std::uint32_t dup[3] = {tri(5, 0), tri(5, 1), tri(5, 2)}, back[3] = {tri(9, 0), tri(9, 2), tri(9, 1)};
    mesh.indices.insert(mesh.indices.end(), {dup[0], dup[1], dup[2], back[0], back[1], back[2]});
    // A copy of a triangle on welded duplicates of its positions is the same triangle.
    const std::uint32_t copy = std::uint32_t(mesh.positions.size());
    for (int k = 0; k < 3; ++k) {
        mesh.positions.push_back(mesh.positions[tri(2, k)]);
        mesh.normals.push_back(mesh.normals[tri(2, k)]);
    }
    mesh.indices.insert(mesh.indices.end(), {copy + 1, copy + 2, copy});
    Result<GarmentBuild> b = build_garment(mesh), c = build_garment(clean);
    ASSERT_TRUE(b) << b.error().message;
    ASSERT_TRUE(c) << c.error().message;
    const GarmentBuildReport& r = b.value().report;
    EXPECT_EQ(r.triangles, clean.indices.size() / 3 + 3);
    EXPECT_EQ(r.duplicate_triangles, 3u);
    ASSERT_EQ(r.warnings.size(), 3u);
    EXPECT_NE(r.warnings[0].find("triangle 24 (indices " + std::to_string(dup[0]) + ", " + std::to_string(dup[1]) + ", " +
                                 std::to_string(dup[2]) + ") repeats triangle 5"),
              std::string::npos)
        << r.warnings[0];
    EXPECT_NE(r.warnings[1].find("triangle 25"), std::string::npos) << r.warnings[1];
    EXPECT_NE(r.warnings[1].find("opposite side of triangle 9 (indices"), std::string::npos) << r.warnings[1];
    EXPECT_NE(r.warnings[1].find("two-sided"), std::string::npos) << r.warnings[1];
    EXPECT_NE(r.warnings[2].find("triangle 26"), std::string::npos) << r.warnings[2];
    EXPECT_NE(r.warnings[2].find("repeats triangle 2"), std::string::npos) << r.warnings[2];
    // The network is the clean mesh's, point for point, and G1.
    EXPECT_EQ(r.non_manifold_edges, 0u);
    EXPECT_EQ(r.patches, c.value().report.patches);
    EXPECT_LT(r.max_g1_error_degrees, 0.01);
    ASSERT_EQ(b.value().network.patches.size(), c.value().network.patches.size());
    for (std::size_t p = 0; p < b.value().network.patches.size(); ++p) {
        EXPECT_EQ(b.value().network.patches[p].points, c.value().network.patches[p].points) << "patch " << p;
    }
    EXPECT_TRUE(c.value().report.warnings.empty());
}
