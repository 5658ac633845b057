#include "gregfold/network.h"

#include <algorithm>
#include <array>
#include <map>
#include <cmath>
#include <numeric>
#include <string>

#include <glm/geometric.hpp>

#include "connect_kernels.h"
#include "parallel.h"

namespace gregfold {
namespace {

using dvec3 = glm::dvec3;

bool valid_edge(Edge e) { return e == Edge::u0 || e == Edge::u1 || e == Edge::v0 || e == Edge::v1; }

std::string describe(const SharedEdge& e, std::size_t index) {
    return "edges[" + std::to_string(index) + "] (patch " + std::to_string(e.a) + " " + to_string(e.ea) +
           ", patch " + std::to_string(e.b) + " " + to_string(e.eb) + ")";
}

// Corners at t = 0 and t = 1 of an edge.
void edge_corners(Edge e, int& start, int& end) {
    switch (e) {
    case Edge::u0: start = 0; end = 3; return;
    case Edge::u1: start = 1; end = 2; return;
    case Edge::v0: start = 0; end = 1; return;
    case Edge::v1: start = 3; end = 2; return;
    }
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

// Edges per segment: enough that a segment's points stay in cache while it
// runs and that a job system's dispatch is small beside it.
constexpr std::size_t kSegmentEdges = 256;

// The segments' patches, at most four a patch (one per shared edge).
struct PatchSegments {
    std::vector<std::array<std::uint32_t, 4>> of;
    std::vector<std::uint8_t> count;
    explicit PatchSegments(std::size_t patches) : of(patches), count(patches, 0) {}
    void add(std::uint32_t patch, std::uint32_t segment) {
        if (count[patch] > 0 && of[patch][count[patch] - 1u] == segment) return;
        of[patch][count[patch]++] = segment;
    }
};

// Edges in order of their lower patch index (neighbours together), cut into
// segments, and a greedy colouring of the segments: each takes the lowest
// colour that no earlier segment sharing one of its patches has. A segment
// writes its patches' twins and may copy boundary points between them, so
// segments of one colour never touch each other's points.
void order_edges(const PatchNetwork& network, ConnectPlan& plan) {
    const std::vector<SharedEdge>& edges = network.edges;
    std::vector<std::uint32_t> by_patch(edges.size());
    std::iota(by_patch.begin(), by_patch.end(), 0u);
    std::stable_sort(by_patch.begin(), by_patch.end(), [&](std::uint32_t x, std::uint32_t y) {
        return std::min(edges[x].a, edges[x].b) < std::min(edges[y].a, edges[y].b);
    });
    const std::size_t segments = (edges.size() + kSegmentEdges - 1) / kSegmentEdges;
    PatchSegments touched(network.patches.size());
    std::vector<std::uint32_t> colour(segments, 0);
    std::vector<char> taken;
    std::uint32_t colours = 0;
    for (std::uint32_t s = 0; s < segments; ++s) {
        const std::size_t lo = s * kSegmentEdges, hi = std::min(edges.size(), lo + kSegmentEdges);
        taken.assign(colours + 1, 0);
        for (std::size_t i = lo; i < hi; ++i) {
            for (std::uint32_t p : {edges[by_patch[i]].a, edges[by_patch[i]].b}) {
                for (std::uint8_t k = 0; k < touched.count[p]; ++k) {
                    if (touched.of[p][k] != s) taken[colour[touched.of[p][k]]] = 1;
                }
            }
        }
        colour[s] = std::uint32_t(std::find(taken.begin(), taken.end(), 0) - taken.begin());
        colours = std::max(colours, colour[s] + 1);
        for (std::size_t i = lo; i < hi; ++i) {
            touched.add(edges[by_patch[i]].a, s);
            touched.add(edges[by_patch[i]].b, s);
        }
    }
    // Segments colour by colour, each keeping its edges' order.
    plan.colour_start.assign(colours > 0 ? colours + 1 : 0, 0);
    plan.segment_start.assign(1, 0);
    plan.edge_order.clear();
    for (std::uint32_t c = 0; c < colours; ++c) {
        for (std::uint32_t s = 0; s < segments; ++s) {
            if (colour[s] != c) continue;
            const std::size_t lo = s * kSegmentEdges, hi = std::min(edges.size(), lo + kSegmentEdges);
            plan.edge_order.insert(plan.edge_order.end(), by_patch.begin() + std::ptrdiff_t(lo),
                                   by_patch.begin() + std::ptrdiff_t(hi));
            plan.segment_start.push_back(std::uint32_t(plan.edge_order.size()));
        }
        plan.colour_start[c + 1] = std::uint32_t(plan.segment_start.size() - 1);
    }
}

// Chunks of the per-frame steps: large enough to outweigh a job system's
// dispatch, few enough for one result slot each on the stack.
constexpr std::size_t kPatchGrain = 2048, kVertexGrain = 512, kSegmentGrain = 2, kMaxChunks = 64;

Status check_all_finite(const PatchNetwork& network, const ParallelFor& parallel) {
    const std::size_t n = network.patches.size();
    const std::size_t chunks = detail::chunk_count(n, kPatchGrain, kMaxChunks);
    std::size_t first_bad[kMaxChunks];
    auto task = [&](std::size_t c) {
        const std::size_t lo = detail::chunk_begin(n, chunks, c), hi = detail::chunk_begin(n, chunks, c + 1);
        first_bad[c] = detail::first_non_finite(network.patches.data(), lo, hi);
        if (first_bad[c] == hi) first_bad[c] = n;
    };
    detail::run_chunks(parallel, chunks, task);
    std::size_t bad = n;
    for (std::size_t c = 0; c < chunks; ++c) bad = std::min(bad, first_bad[c]);
    if (bad >= n) return {};
    return Error{ErrorCode::non_finite, "connect_all: patches[" + std::to_string(bad) +
                                            "]: " + check_finite(network.patches[bad]).error().message};
}

// docs/g1-connection.md#vertex-planes for every vertex of the plan.
void plane_all_vertices(PatchNetwork& network, const ConnectPlan& plan, ConnectReport& report) {
    const std::size_t vertices = plan.vertex_start.empty() ? 0 : plan.vertex_start.size() - 1;
    const std::size_t chunks = detail::chunk_count(vertices, kVertexGrain, kMaxChunks);
    detail::VertexChunkResult results[kMaxChunks];
    auto task = [&](std::size_t c) {
        results[c] = detail::plane_vertices(network.patches.data(), plan, detail::chunk_begin(vertices, chunks, c),
                                            detail::chunk_begin(vertices, chunks, c + 1));
    };
    detail::run_chunks(plan.parallel_for, chunks, task);
    report.shared_vertices = int(vertices);
    for (std::size_t c = 0; c < chunks; ++c) {
        report.degenerate_vertices += results[c].degenerate;
        report.max_vertex_move = std::max(report.max_vertex_move, results[c].max_move);
    }
}

double bernstein3(int i, double t) {
    const double s = 1.0 - t;
    return i == 0 ? s * s * s : i == 1 ? 3.0 * t * s * s : i == 2 ? 3.0 * t * t * s : t * t * t;
}

// One side of an edge at t: its cross-boundary derivative d (a third of it)
// and the boundary tangent e (a third), in double.
struct EdgeSide {
    dvec3 cross{0.0}, along{0.0};
};

EdgeSide edge_side(const Patch& p, const EdgeIndices& idx, double t) {
    EdgeSide s;
    for (int i = 0; i < 4; ++i) s.cross += bernstein3(i, t) * (dvec3(p.points[idx.inner[i]]) - dvec3(p.points[idx.boundary[i]]));
    const double s0 = (1 - t) * (1 - t), s1 = 2 * t * (1 - t), s2 = t * t;
    const double w[3] = {s0, s1, s2};
    for (int i = 0; i < 3; ++i) s.along += w[i] * (dvec3(p.points[idx.boundary[i + 1]]) - dvec3(p.points[idx.boundary[i]]));
    return s;
}

// Whether a kept edge (SharedEdge::keep_while_g1) is still G1 within the
// plan's bound at its kKeptEdgeSamples points, so that its builder's twins
// stay (docs/gltf.md#limit-surface). The angle between the tangent planes
// from the edge data alone, as g1_error_degrees reads it on the patches
// (the normal on an edge is its tangent crossed with the cross derivative)
// at a few percent of its cost; a fold-back (both cross derivatives on one
// side) or a degenerate side is not kept.
bool still_g1(const PatchNetwork& network, const SharedEdge& e) {
    const double bound = std::tan(ConnectPlan::kKeptEdgeDegrees * 0.017453292519943295);
    const Patch &a = network.patches[e.a], &b = network.patches[e.b];
    const EdgeIndices ia = edge_indices(e.ea), ib = edge_indices(e.eb);
    constexpr int n = ConnectPlan::kKeptEdgeSamples;
    for (int k = 0; k < n; ++k) {
        const double t = double(k) / (n - 1);
        const EdgeSide sa = edge_side(a, ia, t), sb = edge_side(b, ib, e.reversed ? 1.0 - t : t);
        const dvec3 ma = glm::cross(sa.along, sa.cross), mb = glm::cross(sa.along, sb.cross);
        const double opposite = -glm::dot(ma, mb), apart = glm::length(glm::cross(ma, mb));
        if (!(opposite > 0.0) || !(apart <= bound * opposite)) return false;
    }
    return true;
}

// The least change to the four twins of a kept edge that its frame has
// turned slightly off G1 (docs/gltf.md#limit-surface, (kept-edge-nudge)):
// the tangent planes agree where det(d_a, d_b, e) = 0, a degree-8
// polynomial in t that the vertex planes already make zero at both ends,
// so zero at 7 interior points makes it zero everywhere. The condition is
// linear in either side's twins, so Gauss-Newton steps of least norm over
// the 12 twin coordinates, damped where J J^T is nearly singular (regular
// patches: an undamped step turned normals 5.7 degrees to mend 0.03).
// connect_g1 would set the twins afresh by its formula instead, turning the
// normal beside an end cap by degrees for an error of hundredths.
void nudge_twins(Patch& a, Edge ea, Patch& b, Edge eb, bool reversed) {
    constexpr int kRows = 7;
    const EdgeIndices ia = edge_indices(ea), ib = edge_indices(eb);
    for (int step = 0; step < 3; ++step) {
        double jac[kRows][12], f[kRows];
        for (int k = 0; k < kRows; ++k) {
            const double t = (k + 1) / 8.0, tb = reversed ? 1.0 - t : t;
            const EdgeSide sa = edge_side(a, ia, t), sb = edge_side(b, ib, tb);
            f[k] = glm::dot(sa.cross, glm::cross(sb.cross, sa.along));
            const dvec3 ga = glm::cross(sb.cross, sa.along), gb = glm::cross(sa.along, sa.cross);
            for (int j = 0; j < 2; ++j) {
                for (int c = 0; c < 3; ++c) {
                    jac[k][j * 3 + c] = bernstein3(j + 1, t) * ga[c];
                    jac[k][6 + j * 3 + c] = bernstein3(j + 1, tb) * gb[c];
                }
            }
        }
        double m[kRows][kRows + 1], trace = 0.0;
        for (int r = 0; r < kRows; ++r) {
            for (int c = 0; c < kRows; ++c) {
                double sum = 0.0;
                for (int x = 0; x < 12; ++x) sum += jac[r][x] * jac[c][x];
                m[r][c] = sum;
            }
            m[r][kRows] = -f[r];
            trace += m[r][r];
        }
        if (!(trace > 0.0)) return;
        for (int r = 0; r < kRows; ++r) m[r][r] += 1e-4 * trace;
        for (int c = 0; c < kRows; ++c) { // Gaussian elimination, partial pivoting
            int pivot = c;
            for (int r = c + 1; r < kRows; ++r) if (std::abs(m[r][c]) > std::abs(m[pivot][c])) pivot = r;
            for (int x = 0; x <= kRows; ++x) std::swap(m[c][x], m[pivot][x]);
            for (int r = 0; r < kRows; ++r) {
                if (r == c) continue;
                const double q = m[r][c] / m[c][c];
                for (int x = c; x <= kRows; ++x) m[r][x] -= q * m[c][x];
            }
        }
        double delta[12] = {};
        for (int r = 0; r < kRows; ++r) {
            const double y = m[r][kRows] / m[r][r];
            for (int x = 0; x < 12; ++x) delta[x] += jac[r][x] * y;
        }
        for (int j = 0; j < 2; ++j) {
            a.points[std::size_t(ia.inner[std::size_t(j + 1)])] += glm::vec3(delta[j * 3], delta[j * 3 + 1], delta[j * 3 + 2]);
            b.points[std::size_t(ib.inner[std::size_t(j + 1)])] += glm::vec3(delta[6 + j * 3], delta[7 + j * 3], delta[8 + j * 3]);
        }
    }
}

// Whether a kept edge stays as it is: still G1, or nudged back (nudge_twins).
bool keep_edge(PatchNetwork& network, const SharedEdge& e) {
    if (still_g1(network, e)) return true;
    Patch &a = network.patches[e.a], &b = network.patches[e.b];
    const Patch a0 = a, b0 = b;
    nudge_twins(a, e.ea, b, e.eb, e.reversed);
    if (still_g1(network, e)) return true;
    a = a0; // connect_g1 then sets the twins afresh
    b = b0;
    return false;
}

// connect_edges on one segment's edges, leaving the kept edges that are
// still G1 or nudged back: the runs of edges between them are joined as they are ordered.
detail::EdgeRunResult connect_segment_keeping(PatchNetwork& network, const ConnectPlan& plan, std::uint32_t lo, std::uint32_t hi) {
    detail::EdgeRunResult out;
    std::uint32_t run = lo;
    for (std::uint32_t i = lo; i <= hi; ++i) {
        const bool skip = i < hi && plan.keep_while_g1[plan.edge_order[i]] && keep_edge(network, network.edges[plan.edge_order[i]]);
        if (i < hi && !skip) continue;
        if (i > run) {
            const detail::EdgeRunResult r = detail::connect_edges(network.patches.data(), network.patches.size(), network.edges.data(),
                                                                  plan.edge_order.data() + run, i - run);
            out.least_squares += r.least_squares;
            if (r.failed != detail::kNoEdge) {
                out.failed = r.failed;
                return out;
            }
        }
        run = i + 1;
    }
    return out;
}

// docs/g1-connection.md#edges for one colour's segments, which touch disjoint patches.
Status connect_colour(PatchNetwork& network, const ConnectPlan& plan, std::size_t colour, ConnectReport& report) {
    const std::size_t first = plan.colour_start[colour], segments = plan.colour_start[colour + 1] - first;
    const std::size_t chunks = detail::chunk_count(segments, kSegmentGrain, kMaxChunks);
    detail::EdgeRunResult results[kMaxChunks];
    auto task = [&](std::size_t c) {
        detail::EdgeRunResult& out = results[c];
        out = {};
        const std::size_t hi = first + detail::chunk_begin(segments, chunks, c + 1);
        for (std::size_t s = first + detail::chunk_begin(segments, chunks, c); s < hi; ++s) {
            const std::uint32_t lo = plan.segment_start[s];
            const detail::EdgeRunResult r =
                plan.keep_while_g1.empty()
                    ? detail::connect_edges(network.patches.data(), network.patches.size(), network.edges.data(),
                                            plan.edge_order.data() + lo, plan.segment_start[s + 1] - lo)
                    : connect_segment_keeping(network, plan, lo, plan.segment_start[s + 1]);
            out.least_squares += r.least_squares;
            if (out.failed == detail::kNoEdge) out.failed = r.failed; // the chunk's first failing segment
        }
    };
    detail::run_chunks(plan.parallel_for, chunks, task);
    std::uint32_t failed = detail::kNoEdge;
    for (std::size_t c = 0; c < chunks; ++c) {
        report.least_squares_edges += results[c].least_squares;
        if (failed == detail::kNoEdge) failed = results[c].failed;
    }
    if (failed == detail::kNoEdge) return {};
    // The failed edge is as it was; connect_g1 gives the same error again, with its message.
    const SharedEdge& e = network.edges[failed];
    G1Options keep_points;
    keep_points.project_end_points = false;
    Result<G1Connection> r = connect_g1(network.patches[e.a], e.ea, network.patches[e.b], e.eb, e.reversed, keep_points);
    const Error error = r ? Error{ErrorCode::degenerate, "connect_g1 refused the edge, then accepted it"} : r.error();
    return Error{error.code, describe(e, failed) + ": " + error.message};
}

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
    // Vertices of one valence next to each other (stably), so that the vertex
    // step fills its blocks of eight; their order changes nothing else.
    std::vector<std::uint32_t> roots;
    for (std::uint32_t c = 0; c < n * 4; ++c) {
        if (members[c].size() >= 2) roots.push_back(c);
    }
    std::stable_sort(roots.begin(), roots.end(),
                     [&](std::uint32_t x, std::uint32_t y) { return members[x].size() < members[y].size(); });
    plan.vertex_start.push_back(0);
    for (std::uint32_t root : roots) {
        for (std::uint32_t c : members[root]) {
            plan.corners.push_back(c);
            plan.orientation.push_back(std::int8_t(orientation[c]));
        }
        plan.vertex_start.push_back(std::uint32_t(plan.corners.size()));
    }
    order_edges(network, plan);
    if (std::any_of(network.edges.begin(), network.edges.end(), [](const SharedEdge& e) { return e.keep_while_g1; })) {
        for (const SharedEdge& e : network.edges) plan.keep_while_g1.push_back(e.keep_while_g1 ? 1 : 0);
    }
    return plan;
}

namespace {

// connect_all's checks of the plan against the network.
Status check_plan(const PatchNetwork& network, const ConnectPlan& plan) {
    if (plan.patch_count != network.patches.size() || plan.edge_count != network.edges.size()) {
        return Error{ErrorCode::invalid_argument, "connect_all: the plan was made for " +
                                                      std::to_string(plan.patch_count) + " patches and " +
                                                      std::to_string(plan.edge_count) + " edges, the network has " +
                                                      std::to_string(network.patches.size()) + " and " +
                                                      std::to_string(network.edges.size())};
    }
    if (plan.edge_order.size() != network.edges.size() || plan.segment_start.empty() ||
        plan.segment_start.back() != plan.edge_order.size() ||
        (!plan.colour_start.empty() && plan.colour_start.back() + 1 != plan.segment_start.size())) {
        return Error{ErrorCode::invalid_argument, "connect_all: the plan has no edge order for its " +
                                                      std::to_string(plan.edge_count) + " edges (make it with make_connect_plan)"};
    }
    if (!plan.keep_while_g1.empty() && plan.keep_while_g1.size() != plan.edge_count) {
        return Error{ErrorCode::invalid_argument, "connect_all: the plan's keep_while_g1 has " + std::to_string(plan.keep_while_g1.size()) +
                                                      " entries for its " + std::to_string(plan.edge_count) + " edges"};
    }
    return {};
}

// The vertex planes, then the edges colour by colour.
Result<ConnectReport> connect_planned(PatchNetwork& network, const ConnectPlan& plan) {
    ConnectReport report;
    plane_all_vertices(network, plan, report);
    for (std::size_t colour = 0; colour + 1 < plan.colour_start.size(); ++colour) {
        if (Status s = connect_colour(network, plan, colour, report); !s) return s.error();
    }
    return report;
}

} // namespace

Result<ConnectReport> connect_all(PatchNetwork& network, const ConnectPlan& plan) {
    if (Status s = check_plan(network, plan); !s) return s.error();
    // Once per frame, before anything moves, instead of both patches at every edge.
    if (Status s = check_all_finite(network, plan.parallel_for); !s) return s.error();
    return connect_planned(network, plan);
}

Result<ConnectReport> detail::connect_all_unchecked_points(PatchNetwork& network, const ConnectPlan& plan) {
    if (Status s = check_plan(network, plan); !s) return s.error();
    return connect_planned(network, plan);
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
