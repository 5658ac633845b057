#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <numbers>

#include <gregfold/garment.h>
#include <gregfold/network.h>
#include <gregfold/sleeve.h>

#include "../engine/core/src/connect_kernels.h"
#include "test_pool.h"
#include "test_util.h"

using namespace gregfold;

// The core's hook (engine/core/src/connect_kernels.h) that caps the
// instruction set of connect_all's kernels, to compare their copies.
namespace gregfold::detail {
int set_kernel_isa(int highest);
}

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


// connect_all as it was before the per-frame kernels, step by step as
// docs/g1-connection.md#vertex-planes and #edges describe it: the vertex
// planes in double, then connect_g1 on every edge in order.
ConnectReport reference_connect_all(PatchNetwork& net, const ConnectPlan& plan) {
    const int corner_point[4] = {0, 3, 15, 12};
    const int edge_point[4][2] = {{1, 4}, {2, 7}, {14, 11}, {13, 8}};
    ConnectReport report;
    for (std::size_t v = 0; v + 1 < plan.vertex_start.size(); ++v) {
        ++report.shared_vertices;
        const std::uint32_t first = plan.vertex_start[v], last = plan.vertex_start[v + 1];
        const glm::dvec3 vertex(net.patches[plan.corners[first] / 4].points[corner_point[plan.corners[first] % 4]]);
        glm::dvec3 normal(0.0);
        for (std::uint32_t i = first; i < last; ++i) {
            const Patch& p = net.patches[plan.corners[i] / 4];
            const int k = int(plan.corners[i] % 4);
            const glm::dvec3 c(p.points[corner_point[k]]), eu(p.points[edge_point[k][0]]), ev(p.points[edge_point[k][1]]);
            const glm::dvec3 du = (k == 0 || k == 3) ? eu - c : c - eu, dv = (k == 0 || k == 1) ? ev - c : c - ev;
            const glm::dvec3 n = glm::cross(du, dv);
            if (glm::length(n) > 0.0) normal += double(plan.orientation[i]) / glm::length(n) * n;
        }
        if (!(glm::length(normal) > 1e-9)) {
            ++report.degenerate_vertices;
            continue;
        }
        normal /= glm::length(normal);
        for (std::uint32_t i = first; i < last; ++i) {
            Patch& p = net.patches[plan.corners[i] / 4];
            for (int idx : edge_point[plan.corners[i] % 4]) {
                const glm::dvec3 e(p.points[idx]);
                const double off = glm::dot(e - vertex, normal);
                if (std::abs(off) <= 1e-6 * glm::length(e - vertex)) continue;
                report.max_vertex_move = std::max(report.max_vertex_move, std::abs(off));
                p.points[idx] = glm::vec3(e - off * normal);
            }
        }
    }
    G1Options keep_points;
    keep_points.project_end_points = false;
    for (const SharedEdge& e : net.edges) {
        Result<G1Connection> r = connect_g1(net.patches[e.a], e.ea, net.patches[e.b], e.eb, e.reversed, keep_points);
        EXPECT_TRUE(r) << r.error().message;
        if (r && r.value().least_squares) ++report.least_squares_edges;
    }
    return report;
}

// How many floats of two networks' points differ in any bit, and by how much at most.
struct Difference {
    std::size_t floats = 0;
    double largest = 0.0;
};
Difference difference(const PatchNetwork& x, const PatchNetwork& y) {
    Difference d;
    for (std::size_t p = 0; p < x.patches.size(); ++p) {
        for (int k = 0; k < kPatchPoints; ++k) {
            for (int c = 0; c < 3; ++c) {
                const float a = x.patches[p].points[k][c], b = y.patches[p].points[k][c];
                if (std::memcmp(&a, &b, sizeof(float)) == 0) continue;
                ++d.floats;
                d.largest = std::max(d.largest, std::abs(double(a) - double(b)));
            }
        }
    }
    return d;
}

// n patches around one vertex (valence n), like the sectors of a disc: patch
// k has corner (0,0) at the centre, its v0 edge on ray k and its u0 edge on
// ray k + 1, which is patch k + 1's v0 edge.
std::vector<Patch> fan(int n) {
    auto ray = [n](int k, float t) {
        const float a = 2.0f * std::numbers::pi_v<float> * float(k % n) / float(n);
        return glm::vec3(3.0f * t * std::cos(a), 3.0f * t * std::sin(a), 0.0f);
    };
    std::vector<Patch> patches;
    for (int k = 0; k < n; ++k) {
        std::array<glm::vec3, 16> grid;
        for (int j = 0; j < 4; ++j) {
            for (int i = 0; i < 4; ++i) {
                const float u = float(i) / 3.0f, v = float(j) / 3.0f;
                // Bilinear between the rays; on the shared edges (u = 0 or v = 0) exactly the ray's point.
                grid[i + 4 * j] = j == 0 ? ray(k, u) : (i == 0 ? ray(k + 1, v) : ray(k, u) + ray(k + 1, v));
            }
        }
        patches.push_back(make_bezier_patch(grid));
    }
    return patches;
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

TEST(Network, ConnectAllGivesTheEdgeByEdgeResult) {
    // The per-frame kernels against the reference steps, on networks with
    // valence 2, 3, 4 (their own code paths) and 5, 6, 8 (the general one).
    std::mt19937 rng(60);
    std::vector<PatchNetwork> nets = {jittered_network(wavy_sheet(rng), rng, 0.4f),
                                      jittered_network(cube(), rng, 0.2f),
                                      jittered_network(cylinder(12, 6, 1.0f, 3.0f), rng, 0.15f)};
    for (int n : {5, 6, 8}) nets.push_back(jittered_network(fan(n), rng, 0.2f));
    for (PatchNetwork& net : nets) {
        const ConnectPlan plan = make_connect_plan(net).value();
        PatchNetwork reference = net;
        const ConnectReport want = reference_connect_all(reference, plan);
        Result<ConnectReport> got = connect_all(net, plan);
        ASSERT_TRUE(got) << got.error().message;
        EXPECT_EQ(got.value().shared_vertices, want.shared_vertices);
        EXPECT_EQ(got.value().degenerate_vertices, want.degenerate_vertices);
        EXPECT_EQ(got.value().least_squares_edges, want.least_squares_edges);
        EXPECT_NEAR(got.value().max_vertex_move, want.max_vertex_move, 1e-12 * (1.0 + want.max_vertex_move));
        // Reciprocals instead of divisions move a double by an ulp, which
        // seldom shows in float: far below the points' own rounding.
        const Difference d = difference(net, reference);
        EXPECT_LT(d.largest, 1e-5) << d.floats << " floats differ";
        EXPECT_LT(max_g1(net), 0.01);
        EXPECT_TRUE(boundaries_bitwise_shared(net));
        std::printf("  %zu patches, %zu edges: %zu of %zu floats differ from edge-by-edge connection\n",
                    net.patches.size(), net.edges.size(), d.floats, net.patches.size() * 60);
    }
}

TEST(Network, ConnectAllOnAJobSystemGivesTheSameBits) {
    std::mt19937 rng(61);
    PatchNetwork net = jittered_network(cylinder(48, 40, 1.0f, 12.0f), rng, 0.01f);
    ConnectPlan plan = make_connect_plan(net).value();
    ASSERT_GT(plan.colour_start.size(), 1u);
    PatchNetwork alone = net;
    Result<ConnectReport> one = connect_all(alone, plan);
    ASSERT_TRUE(one) << one.error().message;
    for (int workers : {1, 3}) {
        test::TestPool pool(workers);
        plan.parallel_for = pool.parallel_for();
        PatchNetwork pooled = net;
        Result<ConnectReport> many = connect_all(pooled, plan);
        ASSERT_TRUE(many) << many.error().message;
        EXPECT_GT(pool.runs.load(), 0) << "the job system was not used";
        EXPECT_EQ(difference(pooled, alone).floats, 0u) << workers << " workers";
        EXPECT_EQ(many.value().least_squares_edges, one.value().least_squares_edges);
        EXPECT_EQ(many.value().degenerate_vertices, one.value().degenerate_vertices);
        EXPECT_EQ(many.value().max_vertex_move, one.value().max_vertex_move);
    }
    EXPECT_LT(max_g1(alone), 0.01);
}

TEST(Network, PlanSegmentsOfAColourShareNoPatch) {
    std::mt19937 rng(62);
    const PatchNetwork net = jittered_network(cylinder(40, 30, 1.0f, 9.0f), rng, 0.0f);
    const ConnectPlan plan = make_connect_plan(net).value();
    std::vector<int> seen(net.edges.size(), 0);
    for (std::uint32_t i : plan.edge_order) ++seen[i];
    EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), std::ptrdiff_t(net.edges.size())) << "every edge exactly once";
    ASSERT_GE(plan.colour_start.size(), 2u);
    EXPECT_LE(plan.colour_start.size() - 1, 4u) << "neighbouring edges together need few colours";
    for (std::size_t c = 0; c + 1 < plan.colour_start.size(); ++c) {
        std::map<std::uint32_t, std::uint32_t> owner; // patch -> segment
        for (std::uint32_t s = plan.colour_start[c]; s < plan.colour_start[c + 1]; ++s) {
            for (std::uint32_t i = plan.segment_start[s]; i < plan.segment_start[s + 1]; ++i) {
                const SharedEdge& e = net.edges[plan.edge_order[i]];
                for (std::uint32_t p : {e.a, e.b}) {
                    auto [it, fresh] = owner.emplace(p, s);
                    EXPECT_TRUE(fresh || it->second == s) << "colour " << c << ": patch " << p << " in two segments";
                }
            }
        }
    }
}

TEST(Network, ConnectAllChecksEveryPointOnceAndNamesThePatch) {
    std::mt19937 rng(63);
    PatchNetwork net = jittered_network(cylinder(8, 4, 1.0f, 3.0f), rng, 0.1f);
    const ConnectPlan plan = make_connect_plan(net).value();
    net.patches[5].points[17].y = std::numeric_limits<float>::infinity(); // a twin: read by no kernel, still checked
    const PatchNetwork before = net;
    Result<ConnectReport> r = connect_all(net, plan);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::non_finite);
    EXPECT_NE(r.error().message.find("patches[5]"), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find("control point 17"), std::string::npos) << r.error().message;
    EXPECT_EQ(difference(net, before).floats, 0u) << "nothing moves before the check";
}

TEST(Network, ConnectAllNamesTheEdgeItCannotJoinAndRefusesAnotherNetworksPlan) {
    std::mt19937 rng(64);
    PatchNetwork net = jittered_network(cylinder(8, 4, 1.0f, 3.0f), rng, 0.1f);
    const ConnectPlan plan = make_connect_plan(net).value();
    PatchNetwork open = net;
    const SharedEdge e = open.edges[9];
    open.patches[e.b].points[edge_indices(e.eb).boundary[1]] += glm::vec3(0.5f); // no longer shared
    Result<ConnectReport> r = connect_all(open, plan);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::not_watertight);
    EXPECT_NE(r.error().message.find("edges[9]"), std::string::npos) << r.error().message;

    PatchNetwork smaller = net;
    smaller.patches.pop_back();
    r = connect_all(smaller, plan);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::invalid_argument);
}

TEST(Network, BoundaryPointsSharedOnlyToRoundingAreCopiedAsConnectG1Does) {
    // Copies of a boundary point that agree to within the watertightness
    // tolerance but not bitwise take connect_g1's own path, which sets b's to a's.
    std::mt19937 rng(65);
    PatchNetwork net = jittered_network(cylinder(12, 6, 1.0f, 3.0f), rng, 0.1f);
    const ConnectPlan plan = make_connect_plan(net).value();
    for (std::size_t i = 0; i < net.edges.size(); i += 5) {
        const SharedEdge& e = net.edges[i];
        glm::vec3& q = net.patches[e.b].points[edge_indices(e.eb).boundary[2]];
        q.x = std::nextafter(q.x, q.x + 1.0f);
    }
    EXPECT_FALSE(boundaries_bitwise_shared(net));
    PatchNetwork reference = net;
    reference_connect_all(reference, plan);
    Result<ConnectReport> r = connect_all(net, plan);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_TRUE(boundaries_bitwise_shared(net));
    EXPECT_LT(difference(net, reference).largest, 1e-5);
    EXPECT_LT(max_g1(net), 0.01);
}

TEST(Network, EdgesWithoutTheFallBackStopAtTheFirstEdgeTheKernelsCannotTake) {
    // A copy of a boundary point one ulp off makes the edge connect_g1's
    // (it copies a's onto b's). Without the fall-back the run reports that
    // edge as refused and leaves its points; with it, the run connects it.
    std::mt19937 rng(70);
    PatchNetwork net = jittered_network(cylinder(12, 6, 1.0f, 3.0f), rng, 0.1f);
    const std::uint32_t nudged = std::uint32_t(net.edges.size() / 2);
    const SharedEdge& e = net.edges[nudged];
    glm::vec3& q = net.patches[e.b].points[edge_indices(e.eb).boundary[2]];
    q.x = std::nextafter(q.x, q.x + 1.0f);
    std::vector<std::uint32_t> order(net.edges.size());
    for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
    PatchNetwork without = net, with = net;
    const detail::EdgeRunResult stopped =
        detail::connect_edges(without.patches.data(), without.patches.size(), without.edges.data(), order.data(), order.size(), false);
    EXPECT_EQ(stopped.failed, nudged);
    const int point = edge_indices(e.eb).boundary[2];
    EXPECT_EQ(std::memcmp(&without.patches[e.b].points[point], &q, sizeof(glm::vec3)), 0) << "the refused edge's copy is not copied over";
    EXPECT_FALSE(boundaries_bitwise_shared(without));
    const detail::EdgeRunResult ran =
        detail::connect_edges(with.patches.data(), with.patches.size(), with.edges.data(), order.data(), order.size(), true);
    EXPECT_EQ(ran.failed, detail::kNoEdge);
    EXPECT_TRUE(boundaries_bitwise_shared(with)) << "connect_g1 copied a's point onto b's";
}

TEST(Network, EveryInstructionSetsKernelsGiveTheSameBits) {
    // Baseline x86-64, AVX2 and AVX-512 copies of the kernels (as far as this
    // CPU has them), on the cube's valence 3, a sleeve's 2 and 4 and a fan's 6.
    std::mt19937 rng(66);
    std::vector<PatchNetwork> nets = {jittered_network(cube(), rng, 0.2f),
                                      jittered_network(cylinder(24, 12, 1.0f, 6.0f), rng, 0.1f),
                                      jittered_network(fan(6), rng, 0.2f)};
    for (const PatchNetwork& net : nets) {
        const ConnectPlan plan = make_connect_plan(net).value();
        std::vector<PatchNetwork> results;
        for (int isa : {1, 3, 4}) {
            const int used = detail::set_kernel_isa(isa);
            PatchNetwork copy = net;
            Result<ConnectReport> r = connect_all(copy, plan);
            ASSERT_TRUE(r) << r.error().message;
            if (used == isa) results.push_back(std::move(copy));
        }
        detail::set_kernel_isa(4);
        ASSERT_FALSE(results.empty());
        for (const PatchNetwork& r : results) EXPECT_EQ(difference(r, results.front()).floats, 0u);
        std::printf("  %zu patches: %zu instruction sets compared\n", net.patches.size(), results.size());
    }
}

namespace {

// One end of an edge as the edge kernel's fit_plane sees it, in double: the
// squares of a's inner vector, b's and the boundary's (aa, bb, cc), the
// normal equations' determinant and the squared residual of b ~ k a + h c.
struct EndFit {
    double aa, bb, cc, det, rr;
};

// How many of the network's edges have an end for which `pick` holds,
// measured on the connected network (the edge pass moves none of the
// vectors involved).
template <class Pick> int edges_with_an_end(const PatchNetwork& net, Pick pick) {
    int count = 0;
    for (const SharedEdge& e : net.edges) {
        EdgeIndices ia = edge_indices(e.ea), ib = edge_indices(e.eb);
        if (e.reversed) {
            std::reverse(ib.boundary.begin(), ib.boundary.end());
            std::reverse(ib.inner.begin(), ib.inner.end());
        }
        const Patch &a = net.patches[e.a], &b = net.patches[e.b];
        bool picked = false;
        for (int end : {0, 3}) {
            const int next = end == 0 ? 1 : 2;
            const glm::dvec3 v(a.points[std::size_t(ia.boundary[std::size_t(end)])]);
            const glm::dvec3 av = glm::dvec3(a.points[std::size_t(ia.inner[std::size_t(end)])]) - v;
            const glm::dvec3 bv = glm::dvec3(b.points[std::size_t(ib.inner[std::size_t(end)])]) - v;
            const glm::dvec3 cv = glm::dvec3(a.points[std::size_t(ia.boundary[std::size_t(next)])]) - v;
            const double aa = glm::dot(av, av), ac = glm::dot(av, cv), cc = glm::dot(cv, cv), bb = glm::dot(bv, bv);
            const double det = aa * cc - ac * ac;
            const double k = (glm::dot(av, bv) * cc - ac * glm::dot(cv, bv)) / det;
            const double h = (aa * glm::dot(cv, bv) - ac * glm::dot(av, bv)) / det;
            const glm::dvec3 r = bv - (k * av + h * cv);
            picked = picked || pick(EndFit{aa, bb, cc, det, glm::dot(r, r)});
        }
        count += picked ? 1 : 0;
    }
    return count;
}

// Edges with an end whose residual the squares alone (rr against their
// largest and their sum) cannot place on either side of connect_g1's
// tolerance: the window the edge kernel used before it compared rr with
// the tolerance from float lengths, which now decides most of them
// (edges_left_to_the_exact_test below is its own, narrower window).
int edges_near_the_threshold(const PatchNetwork& net) {
    return edges_with_an_end(net, [](const EndFit& f) {
        const bool below = f.rr <= 0.9999e-10 * std::max({f.bb, f.aa, f.cc}), above = f.rr > 3.0003e-10 * (f.aa + f.bb + f.cc);
        return !below && !above;
    });
}

// A jittered sleeve moved far from the origin: float rounding leaves its
// ends' residuals near 1e-5 of the vectors, connect_g1's tolerance.
PatchNetwork sleeve_far_from_the_origin(int around, int along, unsigned seed) {
    std::mt19937 rng(seed);
    PatchNetwork net = jittered_network(cylinder(around, along, 1.0f, 6.0f), rng, 0.02f);
    for (Patch& p : net.patches) {
        for (glm::vec3& q : p.points) q += glm::vec3(80.0f, -60.0f, 40.0f);
    }
    return net;
}

// connect_all on each instruction set's kernels this CPU has (baseline,
// AVX2, AVX-512), each expected to count connect_g1's `least_squares`
// edges; the networks of the sets that ran.
std::vector<PatchNetwork> connect_on_every_isa_counting(const PatchNetwork& net, const ConnectPlan& plan, int least_squares) {
    std::vector<PatchNetwork> results;
    for (int isa : {1, 3, 4}) {
        const int used = detail::set_kernel_isa(isa);
        PatchNetwork copy = net;
        Result<ConnectReport> got = connect_all(copy, plan);
        EXPECT_TRUE(got) << (got ? std::string() : got.error().message);
        if (!got || used != isa) continue;
        EXPECT_EQ(got.value().least_squares_edges, least_squares) << "instruction set " << isa;
        results.push_back(std::move(copy));
    }
    detail::set_kernel_isa(4);
    return results;
}

} // namespace

TEST(Network, EdgesNearTheLeastSquaresThresholdAreCountedAsConnectG1CountsThem) {
    // Where the residuals are near the tolerance the kernel must count as connect_g1 does.
    const PatchNetwork net = sleeve_far_from_the_origin(24, 12, 67);
    const ConnectPlan plan = make_connect_plan(net).value();
    PatchNetwork reference = net;
    const ConnectReport want = reference_connect_all(reference, plan);
    const int near = edges_near_the_threshold(reference);
    EXPECT_GT(near, 0) << "no edge near the threshold: the test does not reach the kernel's exact test";
    EXPECT_GT(want.least_squares_edges, 0);
    EXPECT_LT(want.least_squares_edges, int(net.edges.size()));
    const std::vector<PatchNetwork> results = connect_on_every_isa_counting(net, plan, want.least_squares_edges);
    for (const PatchNetwork& r : results) EXPECT_EQ(difference(r, results.front()).floats, 0u);
    std::printf("  %zu edges, %d near the threshold, %d least squares, %zu instruction sets\n", net.edges.size(), near,
                want.least_squares_edges, results.size());
}

// connect_all without its pass over every point for a non-finite one
// (engine/core/src/connect_kernels.h), as the garment runtime's whole
// trials call it on a body.
namespace gregfold::detail {
Result<ConnectReport> connect_all_unchecked_points(PatchNetwork& network, const ConnectPlan& plan);
}

TEST(Network, ConnectAllWithoutItsFiniteCheckGivesConnectAllsBitsAndReport) {
    std::mt19937 rng(68);
    PatchNetwork net = jittered_network(cylinder(24, 12, 1.0f, 6.0f), rng, 0.05f);
    const ConnectPlan plan = make_connect_plan(net).value();
    PatchNetwork checked = net, unchecked = net;
    Result<ConnectReport> want = connect_all(checked, plan);
    Result<ConnectReport> got = detail::connect_all_unchecked_points(unchecked, plan);
    ASSERT_TRUE(want) << want.error().message;
    ASSERT_TRUE(got) << got.error().message;
    EXPECT_GT(difference(unchecked, net).floats, 0u) << "the connection moved points";
    EXPECT_EQ(difference(unchecked, checked).floats, 0u);
    EXPECT_EQ(got.value().least_squares_edges, want.value().least_squares_edges);
    EXPECT_EQ(got.value().degenerate_vertices, want.value().degenerate_vertices);
    EXPECT_EQ(got.value().max_vertex_move, want.value().max_vertex_move);
}

TEST(Network, ConnectAllWithoutItsFiniteCheckRefusesAnEdgeThatReadsANonFinitePoint) {
    std::mt19937 rng(69);
    PatchNetwork net = jittered_network(cylinder(8, 4, 1.0f, 3.0f), rng, 0.1f);
    const ConnectPlan plan = make_connect_plan(net).value();
    const SharedEdge e = net.edges[9];
    const float nan = std::numeric_limits<float>::quiet_NaN();
    net.patches[e.a].points[edge_indices(e.ea).boundary[1]] = glm::vec3(nan); // both copies: still shared bitwise
    net.patches[e.b].points[edge_indices(e.eb).boundary[e.reversed ? 2 : 1]] = glm::vec3(nan);
    Result<ConnectReport> r = detail::connect_all_unchecked_points(net, plan);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::non_finite) << r.error().message;
    EXPECT_NE(r.error().message.find("connect_g1"), std::string::npos) << r.error().message;
}

TEST(Network, GarmentFrameOnABodyRefusesANonFinitePointNoEdgeReads) {
    // A twin of an open edge (the sleeve's ends), which no kernel reads: the
    // whole trials on a body leave out connect_all's pass over every point,
    // and the frame is still refused as non-finite (by connect_g1 on an edge
    // of a patch the NaN reaches, or by the surface check ending each area step).
    BodyConstraintDesc body;
    body.capsules.push_back({1, {0.0f, 0.0f, 0.0f}, {0.0f, -4.4f, 0.0f}, 0.72f});
    body.capsules.push_back({0, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f}, 0.8f});
    Garment g = garment_from_sleeve(make_sleeve(SleeveDesc{}).value(), body).value();
    std::vector<int> shared(g.rest.patches.size() * 4, 0);
    for (const SharedEdge& e : g.network.edges) {
        shared[std::size_t(e.a) * 4 + std::size_t(e.ea)] = 1;
        shared[std::size_t(e.b) * 4 + std::size_t(e.eb)] = 1;
    }
    const auto open = std::find(shared.begin(), shared.end(), 0);
    ASSERT_NE(open, shared.end()) << "the sleeve has open ends";
    const std::size_t slot = std::size_t(open - shared.begin());
    const int twin = edge_indices(Edge(slot % 4)).inner[1];
    g.rest.patches[slot / 4].points[std::size_t(twin)].y = std::numeric_limits<float>::quiet_NaN();
    ArmPose pose;
    pose.angle = 0.7f;
    Result<GarmentFrame> f = update_garment(g, sleeve_joint_matrices(pose));
    ASSERT_FALSE(f);
    EXPECT_EQ(f.error().code, ErrorCode::non_finite) << f.error().message;
    std::printf("  %s\n", f.error().message.c_str());
}

namespace {

// Edges with an end that the edge kernel's fit_plane leaves to connect_g1's
// own test (connect_kernels.inl): its residual within 1% of the tolerance
// from float lengths, an ill-conditioned fit, or squares outside float's range.
int edges_left_to_the_exact_test(const PatchNetwork& net) {
    return edges_with_an_end(net, [](const EndFit& f) {
        const double squares = (f.aa + f.bb) + f.cc;
        const double t = 1e-5 * double((std::sqrt(float(f.bb)) + std::sqrt(float(f.aa))) + std::sqrt(float(f.cc)));
        const bool decidable = f.det > 1e-12 * f.aa * f.cc && squares > 1e-30 && squares < 1e30;
        return !decidable || (f.rr >= 0.99 * t * t && f.rr <= 1.01 * t * t);
    });
}

} // namespace

TEST(Network, EdgesTheFloatLengthsCannotDecideAreCountedByConnectG1sOwnTest) {
    // A larger sleeve, so that some ends' residuals fall within 1% of the
    // tolerance, where the kernel repeats connect_g1's test with its
    // divisions and square roots.
    const PatchNetwork net = sleeve_far_from_the_origin(64, 32, 69);
    const ConnectPlan plan = make_connect_plan(net).value();
    PatchNetwork reference = net;
    const ConnectReport want = reference_connect_all(reference, plan);
    const int left = edges_left_to_the_exact_test(reference);
    EXPECT_GT(left, 0) << "no edge left to the exact test: the test does not reach it";
    EXPECT_FALSE(connect_on_every_isa_counting(net, plan, want.least_squares_edges).empty());
    std::printf("  %zu edges, %d left to the exact test, %d least squares\n", net.edges.size(), left,
                want.least_squares_edges);
}
