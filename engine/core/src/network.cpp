#include "gregfold/network.h"

#include <algorithm>
#include <array>
#include <map>
#include <cmath>
#include <numeric>
#include <string>

#include <glm/geometric.hpp>

namespace gregfold {
namespace {

using dvec3 = glm::dvec3;

bool valid_edge(Edge e) { return e == Edge::u0 || e == Edge::u1 || e == Edge::v0 || e == Edge::v1; }

std::string describe(const SharedEdge& e, std::size_t index) {
    return "edges[" + std::to_string(index) + "] (patch " + std::to_string(e.a) + " " + to_string(e.ea) +
           ", patch " + std::to_string(e.b) + " " + to_string(e.eb) + ")";
}

// Corners 0..3 at (u,v) = (0,0), (1,0), (1,1), (0,1).
constexpr int kCornerPoint[4] = {point_index(0, 0), point_index(3, 0), point_index(3, 3), point_index(0, 3)};
// The corner's edge points: along u (on a v edge), along v (on a u edge).
constexpr int kCornerEdgePoint[4][2] = {{point_index(1, 0), point_index(0, 1)},
                                        {point_index(2, 0), point_index(3, 1)},
                                        {point_index(2, 3), point_index(3, 2)},
                                        {point_index(1, 3), point_index(0, 2)}};

// Corners at t = 0 and t = 1 of an edge.
void edge_corners(Edge e, int& start, int& end) {
    switch (e) {
    case Edge::u0: start = 0; end = 3; return;
    case Edge::u1: start = 1; end = 2; return;
    case Edge::v0: start = 0; end = 1; return;
    case Edge::v1: start = 3; end = 2; return;
    }
}

// The corner's du x dv direction, from its edge points.
dvec3 corner_normal(const Patch& p, int corner) {
    const dvec3 v(p.points[kCornerPoint[corner]]);
    const dvec3 eu(p.points[kCornerEdgePoint[corner][0]]);
    const dvec3 ev(p.points[kCornerEdgePoint[corner][1]]);
    // du points away from the corner at u = 0, towards it at u = 1; likewise dv.
    const dvec3 du = (corner == 0 || corner == 3) ? eu - v : v - eu;
    const dvec3 dv = (corner == 0 || corner == 1) ? ev - v : v - ev;
    return glm::cross(du, dv);
}

struct DisjointSets {
    std::vector<std::uint32_t> parent;
    explicit DisjointSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
    std::uint32_t find(std::uint32_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    }
    void unite(std::uint32_t x, std::uint32_t y) { parent[find(x)] = find(y); }
};

} // namespace

SharedEdgeSearch find_shared_edges(std::span<const Patch> patches) {
    // Key: the curve's points in a canonical direction (the lexicographically
    // smaller end first), so both runs of a shared curve meet in one bucket.
    using Key = std::array<float, 12>;
    struct Use {
        std::uint32_t patch;
        Edge edge;
        bool flipped;
    };
    std::map<Key, std::vector<Use>> buckets;
    for (std::size_t p = 0; p < patches.size(); ++p) {
        for (Edge e : {Edge::u0, Edge::u1, Edge::v0, Edge::v1}) {
            const EdgeIndices idx = edge_indices(e);
            Key fwd{}, back{};
            for (int i = 0; i < 4; ++i) {
                for (int c = 0; c < 3; ++c) {
                    fwd[i * 3 + c] = patches[p].points[idx.boundary[i]][c];
                    back[i * 3 + c] = patches[p].points[idx.boundary[3 - i]][c];
                }
            }
            if (fwd == back && patches[p].points[idx.boundary[0]] == patches[p].points[idx.boundary[1]]) {
                continue; // a collapsed edge (a pole) is a point, not a curve to share
            }
            const bool flipped = back < fwd;
            buckets[flipped ? back : fwd].push_back({std::uint32_t(p), e, flipped});
        }
    }
    SharedEdgeSearch found;
    for (const auto& [key, uses] : buckets) {
        if (uses.size() == 2) {
            found.edges.push_back({uses[0].patch, uses[0].edge, uses[1].patch, uses[1].edge,
                                   uses[0].flipped != uses[1].flipped});
        } else if (uses.size() > 2) {
            ++found.non_manifold;
        }
    }
    std::sort(found.edges.begin(), found.edges.end(), [](const SharedEdge& x, const SharedEdge& y) {
        return std::pair(x.a, int(x.ea)) < std::pair(y.a, int(y.ea));
    });
    return found;
}

Status validate(const PatchNetwork& network) {
    const std::size_t n = network.patches.size();
    for (std::size_t p = 0; p < n; ++p) {
        if (Status s = check_finite(network.patches[p]); !s) {
            return Error{ErrorCode::non_finite, "patches[" + std::to_string(p) + "]: " + s.error().message};
        }
    }
    // Which shared edge claimed each patch edge first (4 slots per patch).
    std::vector<std::int64_t> owner(n * 4, -1);
    for (std::size_t i = 0; i < network.edges.size(); ++i) {
        const SharedEdge& e = network.edges[i];
        if (e.a >= n || e.b >= n) {
            return Error{ErrorCode::invalid_argument, describe(e, i) + ": patch index out of range (" +
                                                          std::to_string(n) + " patches)"};
        }
        if (!valid_edge(e.ea) || !valid_edge(e.eb)) {
            return Error{ErrorCode::invalid_argument, "edges[" + std::to_string(i) + "]: invalid edge value"};
        }
        if (e.a == e.b && e.ea == e.eb) {
            return Error{ErrorCode::invalid_argument, describe(e, i) + ": an edge cannot be shared with itself"};
        }
        for (auto [patch, edge] : {std::pair{e.a, e.ea}, std::pair{e.b, e.eb}}) {
            std::int64_t& slot = owner[patch * 4 + std::size_t(edge)];
            if (slot >= 0) {
                return Error{ErrorCode::invalid_argument, describe(e, i) + ": edge " + to_string(edge) + " of patch " +
                                                              std::to_string(patch) + " is already shared by edges[" +
                                                              std::to_string(slot) + "] (non-manifold)"};
            }
            slot = std::int64_t(i);
        }
        const EdgeIndices ia = edge_indices(e.ea), ib = edge_indices(e.eb);
        const Patch &pa = network.patches[e.a], &pb = network.patches[e.b];
        double polygon = 0.0, gap = 0.0;
        for (int t = 0; t < 4; ++t) {
            if (t > 0) polygon += glm::length(dvec3(pa.points[ia.boundary[t]] - pa.points[ia.boundary[t - 1]]));
            const int tb = e.reversed ? 3 - t : t;
            gap = std::max(gap, glm::length(dvec3(pa.points[ia.boundary[t]] - pb.points[ib.boundary[tb]])));
        }
        if (gap > 1e-5 * polygon) {
            return Error{ErrorCode::not_watertight, describe(e, i) + (e.reversed ? " reversed" : "") +
                                                        ": boundary points differ by up to " + std::to_string(gap)};
        }
    }
    return {};
}

Result<ConnectPlan> make_connect_plan(const PatchNetwork& network) {
    if (Status s = validate(network); !s) return s.error();
    const std::size_t n = network.patches.size();

    // Vertices: corners glued by the shared edges. Each glued corner pair
    // remembers whether the patches' orientations agree, so the corner planes
    // can be given one orientation per vertex.
    struct Glue {
        std::uint32_t other;
        bool same_orientation;
    };
    DisjointSets sets(n * 4);
    std::vector<std::vector<Glue>> glued(n * 4);
    for (const SharedEdge& e : network.edges) {
        int a0 = 0, a1 = 0, b0 = 0, b1 = 0;
        edge_corners(e.ea, a0, a1);
        edge_corners(e.eb, b0, b1);
        if (e.reversed) std::swap(b0, b1);
        const bool same = consistent_orientation(e.ea, e.eb, e.reversed);
        for (auto [ca, cb] : {std::pair{a0, b0}, std::pair{a1, b1}}) {
            const std::uint32_t x = std::uint32_t(e.a * 4 + std::size_t(ca)), y = std::uint32_t(e.b * 4 + std::size_t(cb));
            sets.unite(x, y);
            glued[x].push_back({y, same});
            glued[y].push_back({x, same});
        }
    }
    std::vector<std::vector<std::uint32_t>> members(n * 4);
    for (std::uint32_t c = 0; c < n * 4; ++c) members[sets.find(c)].push_back(c);
    // +1 / -1 per corner: its orientation relative to the first corner of its
    // vertex, walked along the glued pairs (a non-orientable loop keeps the
    // first sign found).
    std::vector<int> orientation(n * 4, 0);
    std::vector<std::uint32_t> stack;
    for (std::uint32_t c = 0; c < n * 4; ++c) {
        if (orientation[c] != 0) continue;
        orientation[c] = 1;
        stack.assign(1, c);
        while (!stack.empty()) {
            const std::uint32_t x = stack.back();
            stack.pop_back();
            for (const Glue& g : glued[x]) {
                if (orientation[g.other] != 0) continue;
                orientation[g.other] = g.same_orientation ? orientation[x] : -orientation[x];
                stack.push_back(g.other);
            }
        }
    }
    ConnectPlan plan;
    plan.patch_count = n;
    plan.edge_count = network.edges.size();
    plan.vertex_start.push_back(0);
    for (const std::vector<std::uint32_t>& corners : members) {
        if (corners.size() < 2) continue;
        for (std::uint32_t c : corners) {
            plan.corners.push_back(c);
            plan.orientation.push_back(std::int8_t(orientation[c]));
        }
        plan.vertex_start.push_back(std::uint32_t(plan.corners.size()));
    }
    return plan;
}

Result<ConnectReport> connect_all(PatchNetwork& network, const ConnectPlan& plan) {
    if (plan.patch_count != network.patches.size() || plan.edge_count != network.edges.size()) {
        return Error{ErrorCode::invalid_argument, "connect_all: the plan was made for " +
                                                      std::to_string(plan.patch_count) + " patches and " +
                                                      std::to_string(plan.edge_count) + " edges, the network has " +
                                                      std::to_string(network.patches.size()) + " and " +
                                                      std::to_string(network.edges.size())};
    }
    ConnectReport report;
    for (std::size_t vtx = 0; vtx + 1 < plan.vertex_start.size(); ++vtx) {
        const std::uint32_t first = plan.vertex_start[vtx], last = plan.vertex_start[vtx + 1];
        ++report.shared_vertices;
        const std::uint32_t c0 = plan.corners[first];
        const dvec3 v(network.patches[c0 / 4].points[kCornerPoint[c0 % 4]]);
        dvec3 normal(0.0);
        for (std::uint32_t i = first; i < last; ++i) {
            const std::uint32_t c = plan.corners[i];
            const dvec3 nc = corner_normal(network.patches[c / 4], int(c % 4));
            const double len = glm::length(nc);
            if (len > 0.0) normal += double(plan.orientation[i]) / len * nc; // mirrored patches vote for one plane
        }
        const double len = glm::length(normal);
        if (!(len > 1e-9)) {
            ++report.degenerate_vertices;
            continue;
        }
        normal /= len;
        for (std::uint32_t i = first; i < last; ++i) {
            const std::uint32_t c = plan.corners[i];
            Patch& p = network.patches[c / 4];
            for (int idx : kCornerEdgePoint[c % 4]) {
                const dvec3 e(p.points[idx]);
                const double off = glm::dot(e - v, normal);
                // Already in the plane (to float rounding): leave the point bitwise
                // as it is, so copies on edges that are not joined (creases) stay equal.
                if (std::abs(off) <= 1e-6 * glm::length(e - v)) continue;
                report.max_vertex_move = std::max(report.max_vertex_move, std::abs(off));
                p.points[idx] = glm::vec3(e - off * normal);
            }
        }
    }

    for (std::size_t i = 0; i < network.edges.size(); ++i) {
        const SharedEdge& e = network.edges[i];
        // Patch a and b may be the same patch (a cylinder closed on itself).
        Patch& pa = network.patches[e.a];
        Patch& pb = network.patches[e.b];
        // The vertices are coplanar already; a residual is rounding or a
        // degenerate vertex, and moving b's shared end points would open the
        // edges they lie on.
        G1Options keep_points;
        keep_points.project_end_points = false;
        Result<G1Connection> r = connect_g1(pa, e.ea, pb, e.eb, e.reversed, keep_points);
        if (!r) return Error{r.error().code, describe(e, i) + ": " + r.error().message};
        if (r.value().least_squares) ++report.least_squares_edges;
    }
    return report;
}

Result<ConnectReport> connect_all(PatchNetwork& network) {
    Result<ConnectPlan> plan = make_connect_plan(network);
    if (!plan) return plan.error();
    return connect_all(network, plan.value());
}

Result<double> max_g1_error_degrees(const PatchNetwork& network) {
    double worst = 0.0;
    for (std::size_t i = 0; i < network.edges.size(); ++i) {
        const SharedEdge& e = network.edges[i];
        if (e.a >= network.patches.size() || e.b >= network.patches.size()) {
            return Error{ErrorCode::invalid_argument, describe(e, i) + ": patch index out of range"};
        }
        Result<double> r = g1_error_degrees(network.patches[e.a], e.ea, network.patches[e.b], e.eb, e.reversed);
        if (!r) return Error{r.error().code, describe(e, i) + ": " + r.error().message};
        worst = std::max(worst, r.value());
    }
    return worst;
}

} // namespace gregfold
