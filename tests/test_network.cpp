#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include <gregfold/network.h>

#include "test_util.h"

using namespace gregfold;

namespace {

// Deterministic noise from a point's position, so that the copies of a
// shared point move identically and the network stays watertight.
glm::vec3 positional_noise(const glm::vec3& p, float amount) {
    auto h = [](float x) { return std::sin(x * 12.9898f + 78.233f) * 43758.5453f; };
    const float a = h(p.x + 3.1f * p.y + 5.7f * p.z), b = h(2.3f * p.x - p.y + 1.3f * p.z),
                c = h(-1.7f * p.x + 4.1f * p.y - p.z);
    return amount * glm::vec3(a - std::floor(a) - 0.5f, b - std::floor(b) - 0.5f, c - std::floor(c) - 0.5f);
}

// Makes a network from patches: edges found from the shared curves, then
// every point jittered (shared points alike) and every twin on its own, so
// the network starts far from G1.
PatchNetwork jittered_network(std::vector<Patch> patches, std::mt19937& rng, float amount) {
    for (Patch& p : patches) {
        for (glm::vec3& q : p.points) q += positional_noise(q, amount);
        for (int k : {5, 6, 9, 10, 16, 17, 18, 19}) p.points[k] += test::random_vec(rng, -amount, amount);
    }
    PatchNetwork net;
    net.patches = std::move(patches);
    net.edges = find_shared_edges(net.patches).edges;
    return net;
}

// A 3x3 sheet over a height field, each patch in a random parameterisation.
std::vector<Patch> wavy_sheet(std::mt19937& rng) {
    std::vector<Patch> patches;
    for (int py = 0; py < 3; ++py) {
        for (int px = 0; px < 3; ++px) {
            std::array<glm::vec3, 16> grid;
            for (int j = 0; j < 4; ++j) {
                for (int i = 0; i < 4; ++i) {
                    const float x = float(3 * px + i), y = float(3 * py + j);
                    grid[i + 4 * j] = glm::vec3(x, y, 1.5f * std::sin(0.4f * x) * std::cos(0.3f * y));
                }
            }
            patches.push_back(test::reparameterize(make_bezier_patch(grid), test::random_symmetry(rng)));
        }
    }
    return patches;
}

// A sleeve-like cylinder: `around` patches round the circumference (closed),
// `along` rows along its axis. Cubic arcs approximate the circle.
std::vector<Patch> cylinder(int around, int along, float radius, float length) {
    std::vector<glm::vec3> ring; // 3 * around control points around the circle
    const float h = 4.0f / 3.0f * std::tan(std::numbers::pi_v<float> / (2.0f * float(around)));
    for (int s = 0; s < around; ++s) {
        const float t0 = 2.0f * std::numbers::pi_v<float> * float(s) / float(around);
        const float t1 = 2.0f * std::numbers::pi_v<float> * float(s + 1) / float(around);
        const glm::vec3 p0(std::cos(t0), std::sin(t0), 0), p3(std::cos(t1), std::sin(t1), 0);
        ring.push_back(radius * p0);
        ring.push_back(radius * (p0 + h * glm::vec3(-p0.y, p0.x, 0)));
        ring.push_back(radius * (p3 - h * glm::vec3(-p3.y, p3.x, 0)));
    }
    std::vector<Patch> patches;
    for (int r = 0; r < along; ++r) {
        for (int s = 0; s < around; ++s) {
            std::array<glm::vec3, 16> grid;
            for (int j = 0; j < 4; ++j) {
                for (int i = 0; i < 4; ++i) {
                    const glm::vec3 q = ring[(3 * s + i) % ring.size()];
                    grid[i + 4 * j] = q + glm::vec3(0, 0, length * float(3 * r + j) / float(3 * along));
                }
            }
            patches.push_back(make_bezier_patch(grid));
        }
    }
    return patches;
}

// The six faces of the cube [-3, 3]^3, outward, integer control points (so
// shared points are bitwise equal). Every corner has valence 3.
std::vector<Patch> cube() {
    std::vector<Patch> patches;
    for (int d = 0; d < 3; ++d) {
        for (float s : {-1.0f, 1.0f}) {
            glm::vec3 n(0), e1(0), e2(0);
            n[d] = s;
            e1[(d + 1) % 3] = 2.0f;
            e2[(d + 2) % 3] = 2.0f * s; // e1 x e2 along n
            const glm::vec3 origin = 3.0f * n - 1.5f * e1 - 1.5f * e2;
            std::array<glm::vec3, 16> grid;
            for (int j = 0; j < 4; ++j) {
                for (int i = 0; i < 4; ++i) grid[i + 4 * j] = origin + float(i) * e1 + float(j) * e2;
            }
            patches.push_back(make_bezier_patch(grid));
        }
    }
    return patches;
}

double max_g1(const PatchNetwork& net) {
    Result<double> r = max_g1_error_degrees(net);
    EXPECT_TRUE(r) << r.error().message;
    return r ? r.value() : 1e9;
}

// At every vertex of the network, the largest distance of an edge point from
// the plane through the vertex and the first two edge points found there.
bool boundaries_bitwise_shared(const PatchNetwork& net) {
    for (const SharedEdge& e : net.edges) {
        EdgeIndices ia = edge_indices(e.ea), ib = edge_indices(e.eb);
        for (int t = 0; t < 4; ++t) {
            const int tb = e.reversed ? 3 - t : t;
            if (net.patches[e.a].points[ia.boundary[t]] != net.patches[e.b].points[ib.boundary[tb]]) return false;
        }
    }
    return true;
}

} // namespace

TEST(Network, FindSharedEdgesOfASheet) {
    std::mt19937 rng(50);
    const std::vector<Patch> sheet = wavy_sheet(rng);
    const SharedEdgeSearch found = find_shared_edges(sheet);
    EXPECT_EQ(found.edges.size(), 12u); // 3 x 2 interior edges each way
    EXPECT_EQ(found.non_manifold, 0u);
    PatchNetwork net{sheet, found.edges};
    EXPECT_TRUE(validate(net));
}

TEST(Network, FindSharedEdgesOfAClosedCylinderAndACube) {
    EXPECT_EQ(find_shared_edges(cylinder(4, 2, 1.0f, 3.0f)).edges.size(), 12u); // 8 around + 4 between rows
    EXPECT_EQ(find_shared_edges(cube()).edges.size(), 12u);
}

TEST(Network, ConnectAllMakesAWavySheetG1) {
    std::mt19937 rng(51);
    PatchNetwork net = jittered_network(wavy_sheet(rng), rng, 0.4f);
    ASSERT_EQ(net.edges.size(), 12u);
    const double before = max_g1(net);
    Result<ConnectReport> r = connect_all(net);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(r.value().shared_vertices, 4 * 4 - 4); // the sheet's 16 vertices less its 4 corners
    EXPECT_GT(r.value().max_vertex_move, 0.0);
    EXPECT_EQ(r.value().least_squares_edges, 0) << "vertices were made coplanar first";
    const double after = max_g1(net);
    EXPECT_LT(after, 0.01);
    EXPECT_GT(before, 1.0);
    EXPECT_TRUE(boundaries_bitwise_shared(net));
    std::printf("  wavy 3x3 sheet: max G1 error %.3f -> %.6f deg\n", before, after);
}

TEST(Network, ConnectAllMakesASleeveCylinderG1) {
    std::mt19937 rng(52);
    PatchNetwork net = jittered_network(cylinder(4, 2, 1.0f, 3.0f), rng, 0.15f);
    Result<ConnectReport> r = connect_all(net);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(r.value().shared_vertices, 12); // 3 rings of 4
    EXPECT_LT(max_g1(net), 0.01);
    EXPECT_TRUE(boundaries_bitwise_shared(net));
    EXPECT_TRUE(validate(net));
}

TEST(Network, ConnectAllMakesACubeG1AtValenceThreeCorners) {
    std::mt19937 rng(53);
    PatchNetwork net = jittered_network(cube(), rng, 0.2f);
    const double before = max_g1(net);
    Result<ConnectReport> r = connect_all(net);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(r.value().shared_vertices, 8);
    EXPECT_EQ(r.value().degenerate_vertices, 0);
    const double after = max_g1(net);
    EXPECT_LT(after, 0.01);
    EXPECT_GT(before, 45.0);
    EXPECT_TRUE(boundaries_bitwise_shared(net));
    std::printf("  cube of 6 patches: max G1 error %.3f -> %.6f deg\n", before, after);
}

TEST(Network, EdgePointsAroundAVertexEndUpCoplanar) {
    PatchNetwork net{cube(), {}};
    net.edges = find_shared_edges(net.patches).edges;
    ASSERT_TRUE(connect_all(net));
    // The corner (3,3,3) and the 3 distinct edge points next to it, on all faces that touch it.
    const glm::vec3 v(3.0f);
    std::vector<glm::vec3> pts;
    for (const Patch& p : net.patches) {
        const int corners[4] = {0, 3, 15, 12};
        const int edge_pts[4][2] = {{1, 4}, {2, 7}, {14, 11}, {13, 8}};
        for (int c = 0; c < 4; ++c) {
            if (p.points[corners[c]] != v) continue;
            pts.push_back(p.points[edge_pts[c][0]]);
            pts.push_back(p.points[edge_pts[c][1]]);
        }
    }
    ASSERT_EQ(pts.size(), 6u);
    const glm::vec3 n = glm::normalize(glm::vec3(1.0f));
    for (const glm::vec3& q : pts) EXPECT_NEAR(glm::dot(q - v, n), 0.0f, 1e-5f);
}

TEST(Network, ValidateNamesTheBadEdge) {
    std::mt19937 rng(54);
    PatchNetwork net{wavy_sheet(rng), {}};
    net.edges = find_shared_edges(net.patches).edges;
    ASSERT_TRUE(validate(net));

    PatchNetwork out_of_range = net;
    out_of_range.edges[3].b = 99;
    Status s = validate(out_of_range);
    ASSERT_FALSE(s);
    EXPECT_EQ(s.error().code, ErrorCode::invalid_argument);
    EXPECT_NE(s.error().message.find("edges[3]"), std::string::npos) << s.error().message;

    PatchNetwork twice = net;
    twice.edges.push_back(twice.edges[0]);
    s = validate(twice);
    ASSERT_FALSE(s);
    EXPECT_NE(s.error().message.find("non-manifold"), std::string::npos) << s.error().message;

    PatchNetwork self = net;
    self.edges[0].b = self.edges[0].a;
    self.edges[0].eb = self.edges[0].ea;
    EXPECT_FALSE(validate(self));

    PatchNetwork flipped = net;
    flipped.edges[5].reversed = !flipped.edges[5].reversed;
    s = validate(flipped);
    ASSERT_FALSE(s);
    EXPECT_EQ(s.error().code, ErrorCode::not_watertight);

    PatchNetwork nan = net;
    nan.patches[4].points[0].x = std::numeric_limits<float>::quiet_NaN();
    s = validate(nan);
    ASSERT_FALSE(s);
    EXPECT_EQ(s.error().code, ErrorCode::non_finite);
    EXPECT_NE(s.error().message.find("patches[4]"), std::string::npos);
    EXPECT_FALSE(connect_all(nan));
}

TEST(Network, NonManifoldCurvesAreReportedNotPaired) {
    std::vector<Patch> patches = cylinder(4, 1, 1.0f, 3.0f);
    patches.push_back(patches[0]); // a duplicate: its four edges now appear three or more times... or twice
    const SharedEdgeSearch found = find_shared_edges(patches);
    // Patch 0's u0 and u1 curves are shared with patches 3 and 1 and now with the copy as well.
    EXPECT_EQ(found.non_manifold, 2u);
    PatchNetwork net{patches, found.edges};
    EXPECT_TRUE(validate(net));
}

TEST(Network, EmptyNetworkIsFine) {
    PatchNetwork net;
    EXPECT_TRUE(validate(net));
    ASSERT_TRUE(connect_all(net));
    EXPECT_EQ(max_g1_error_degrees(net).value(), 0.0);
}
