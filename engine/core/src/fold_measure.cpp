// The layered share and the overhang of docs/fold.md#the-fold-on-a-body, on
// the tessellated surface. Everything per measurement runs on buffers made
// once: no allocation unless an error message is built.
#include "gregfold/fold_measure.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include <glm/geometric.hpp>

#include "gregfold/garment.h"
#include "gregfold/measure.h"

namespace gregfold {
namespace {

// Cell (i, j)'s two triangles, as gregfold's tessellation and the tests'
// tessellate() split it: (a, a+1, a+n+1) and (a, a+n+1, a+n).
struct Triangle {
    glm::vec3 p0, p1, p2;
};

Triangle triangle_of(const glm::vec3* grid, int n, int i, int j, int half) {
    const int a = j * n + i;
    if (half == 0) return {grid[a], grid[a + 1], grid[a + n + 1]};
    return {grid[a], grid[a + n + 1], grid[a + n]};
}

constexpr float kMiss = std::numeric_limits<float>::quiet_NaN();

// Where the line c + s d meets the triangle, if it does (Moller-Trumbore),
// as s; NaN when it misses or runs parallel.
float line_hit(const Triangle& t, const glm::vec3& c, const glm::vec3& d) {
    const glm::vec3 e1 = t.p1 - t.p0, e2 = t.p2 - t.p0;
    const glm::vec3 q = glm::cross(d, e2);
    const float det = glm::dot(e1, q);
    if (!(std::abs(det) > 1e-20f)) return kMiss;
    const float inv = 1.0f / det;
    const glm::vec3 r = c - t.p0;
    const float u = glm::dot(r, q) * inv;
    if (u < 0.0f || u > 1.0f) return kMiss;
    const glm::vec3 w = glm::cross(r, e1);
    const float v = glm::dot(d, w) * inv;
    if (v < 0.0f || u + v > 1.0f) return kMiss;
    return glm::dot(e2, w) * inv;
}

// Whether the segment c + s d, |s| <= reach, meets the box (the slab test;
// inv_d = 1 / d, infinite along an axis d is normal to).
bool segment_meets_box(const glm::vec3& c, const glm::vec3& inv_d, float reach, const glm::vec3& lo, const glm::vec3& hi) {
    // Along an axis d is normal to, a and b are both infinite of one sign
    // outside the slab (no overlap) and of opposite signs inside it (no
    // limit); the padding keeps c off the faces, where 0 * inf would be NaN.
    float enter = -reach, leave = reach;
    for (int k = 0; k < 3; ++k) {
        const float a = (lo[k] - c[k]) * inv_d[k], b = (hi[k] - c[k]) * inv_d[k];
        enter = std::max(enter, std::min(a, b));
        leave = std::min(leave, std::max(a, b));
    }
    return enter <= leave;
}

// The tree of LayerSampler::nodes over cells [i0, i1) x [j0, j1), halving
// the longer side down to 2 x 2 cells.
void build_tree(std::vector<LayerSampler::Node>& nodes, int i0, int j0, int i1, int j1) {
    const std::size_t at = nodes.size();
    const bool leaf = i1 - i0 <= 2 && j1 - j0 <= 2;
    nodes.push_back({std::uint16_t(i0), std::uint16_t(j0), std::uint16_t(i1), std::uint16_t(j1), 0, leaf});
    if (!leaf && i1 - i0 >= j1 - j0) {
        build_tree(nodes, i0, j0, (i0 + i1) / 2, j1);
        build_tree(nodes, (i0 + i1) / 2, j0, i1, j1);
    } else if (!leaf) {
        build_tree(nodes, i0, j0, i1, (j0 + j1) / 2);
        build_tree(nodes, i0, (j0 + j1) / 2, i1, j1);
    }
    nodes[at].skip = std::uint32_t(nodes.size());
}

// Each node's box, leaves from their vertices and the others from their
// children (after them in preorder, so built from the back).
void build_boxes(LayerSampler& s, std::size_t patches) {
    const int n = s.n;
    const std::size_t count = s.nodes.size();
    const glm::vec3 pad(1e-4f * s.reach); // so that rounding never loses a triangle lying in a face
    for (std::size_t p = 0; p < patches; ++p) {
        const glm::vec3* grid = s.positions.data() + p * std::size_t(n * n);
        glm::vec3* lo = s.box_lo.data() + p * count;
        glm::vec3* hi = s.box_hi.data() + p * count;
        for (std::size_t k = count; k-- > 0;) {
            const LayerSampler::Node& node = s.nodes[k];
            if (node.leaf) {
                lo[k] = hi[k] = grid[node.j0 * n + node.i0];
                for (int j = node.j0; j <= node.j1; ++j) {
                    for (int i = node.i0; i <= node.i1; ++i) {
                        lo[k] = glm::min(lo[k], grid[j * n + i]);
                        hi[k] = glm::max(hi[k], grid[j * n + i]);
                    }
                }
                lo[k] -= pad;
                hi[k] += pad;
                continue;
            }
            const std::size_t second = s.nodes[k + 1].skip;
            lo[k] = glm::min(lo[k + 1], lo[second]);
            hi[k] = glm::max(hi[k + 1], hi[second]);
        }
    }
}

// True when the segment c + s d, 0.02 D < |s| <= D, meets a triangle of the
// tessellation other than triangle `self` (docs/fold.md#layered-share).
bool layered(const LayerSampler& s, std::size_t patches, const glm::vec3& c, const glm::vec3& d, std::size_t self) {
    const int n = s.n, cells = n - 1;
    const float reach = s.reach, near = 0.02f * reach;
    const glm::vec3 inv_d = 1.0f / d;
    const std::size_t count = s.nodes.size();
    for (std::size_t p = 0; p < patches; ++p) {
        const glm::vec3* grid = s.positions.data() + p * std::size_t(n * n);
        const glm::vec3* lo = s.box_lo.data() + p * count;
        const glm::vec3* hi = s.box_hi.data() + p * count;
        for (std::size_t k = 0; k < count;) {
            const LayerSampler::Node& node = s.nodes[k];
            if (!segment_meets_box(c, inv_d, reach, lo[k], hi[k])) {
                k = node.skip;
                continue;
            }
            ++k;
            if (!node.leaf) continue;
            for (int j = node.j0; j < node.j1; ++j) {
                for (int i = node.i0; i < node.i1; ++i) {
                    for (int half = 0; half < 2; ++half) {
                        const std::size_t index = (p * std::size_t(cells * cells) + std::size_t(j * cells + i)) * 2 + std::size_t(half);
                        if (index == self) continue;
                        const float hit = line_hit(triangle_of(grid, n, i, j, half), c, d);
                        if (std::abs(hit) > near && std::abs(hit) <= reach) return true;
                    }
                }
            }
        }
    }
    return false;
}

// The slot of `position` among patch p's corners, or -1.
int corner_at(const Patch& p, const glm::vec3& position) {
    for (int slot : {0, 3, 12, 15}) {
        if (std::memcmp(&p.points[std::size_t(slot)], &position, sizeof(glm::vec3)) == 0) return slot;
    }
    return -1;
}

// The grid line along the patch edge through corner slot `v` and boundary
// slot `a` next to it, from V outwards; false when they share no edge.
bool line_through(std::uint32_t patch, int v, int a, int n, OverhangLine& line) {
    const int vi = v % 4, vj = v / 4, ai = a % 4, aj = a / 4;
    const int last = n - 1;
    line.patch = patch;
    if (vi == ai && std::abs(aj - vj) == 1) { // along v, at u = vi / 3
        const int i = vi == 0 ? 0 : last;
        line.first = std::uint32_t((vj == 0 ? 0 : last) * n + i);
        line.step = vj == 0 ? n : -n;
        return true;
    }
    if (vj == aj && std::abs(ai - vi) == 1) { // along u, at v = vj / 3
        const int j = vj == 0 ? 0 : last;
        line.first = std::uint32_t(j * n + (vi == 0 ? 0 : last));
        line.step = vi == 0 ? 1 : -1;
        return true;
    }
    return false;
}

// The grid line of `patch` that starts at `t` (0 or 1) along `edge` and
// runs into the patch, across it.
OverhangLine line_from_edge(std::uint32_t patch, Edge edge, int t, int n) {
    const int last = n - 1, along = t * last;
    switch (edge) {
    case Edge::u0: return {patch, std::uint32_t(along * n), 1};
    case Edge::u1: return {patch, std::uint32_t(along * n + last), -1};
    case Edge::v0: return {patch, std::uint32_t(along), n};
    default: return {patch, std::uint32_t(last * n + along), -n};
    }
}

// The line that goes on from `line`'s far end into the patch across the
// edge there; false at an open edge.
bool next_line(const PatchNetwork& net, const OverhangLine& line, int n, OverhangLine& next) {
    const int last = n - 1, i = int(line.first) % n, j = int(line.first) / n;
    const bool along_v = line.step == n || line.step == -n;
    const Edge out = along_v ? (line.step > 0 ? Edge::v1 : Edge::v0) : (line.step > 0 ? Edge::u1 : Edge::u0);
    const int t = (along_v ? i : j) == last ? 1 : 0;
    for (const SharedEdge& e : net.edges) {
        const bool from_a = e.a == line.patch && e.ea == out, from_b = e.b == line.patch && e.eb == out;
        if (!from_a && !from_b) continue;
        next = line_from_edge(from_a ? e.b : e.a, from_a ? e.eb : e.ea, e.reversed ? 1 - t : t, n);
        return true;
    }
    return false;
}

// `first` and the lines after it, `rows` patch rows in all (fewer at an open edge).
std::vector<OverhangLine> band_lines(const PatchNetwork& net, const OverhangLine& first, std::uint32_t rows, int n) {
    std::vector<OverhangLine> lines{first};
    OverhangLine next;
    while (lines.size() < rows && next_line(net, lines.back(), n, next)) lines.push_back(next);
    return lines;
}

} // namespace

Result<LayerSampler> make_layer_sampler(const PatchNetwork& rest, int n) {
    if (n < 2 || n > 129) return Error{ErrorCode::invalid_argument, "make_layer_sampler: n = " + std::to_string(n) + " is outside [2, 129]"};
    if (rest.patches.empty()) return Error{ErrorCode::invalid_argument, "make_layer_sampler: the network has no patches"};
    Result<GridBasis> basis = make_grid_basis(n, n);
    if (!basis) return Error{basis.error().code, "make_layer_sampler: " + basis.error().message};
    LayerSampler s;
    s.basis = std::move(basis.value());
    s.n = n;
    double edges = 0.0;
    for (const Patch& p : rest.patches) {
        for (Edge e : {Edge::u0, Edge::u1, Edge::v0, Edge::v1}) edges += curve_length(boundary_curve(p, e));
    }
    s.reach = float(0.5 * edges / double(4 * rest.patches.size()));
    if (!(s.reach > 0.0f) || !std::isfinite(s.reach)) {
        return Error{ErrorCode::degenerate, "make_layer_sampler: the patches' edges have no length"};
    }
    const std::size_t patches = rest.patches.size();
    s.positions.resize(patches * std::size_t(n * n));
    s.normals.resize(s.positions.size());
    build_tree(s.nodes, 0, 0, n - 1, n - 1);
    s.box_lo.resize(patches * s.nodes.size());
    s.box_hi.resize(s.box_lo.size());
    return s;
}

Result<LayeredShare> measure_layered_share(LayerSampler& s, std::span<const Patch> patches) {
    const std::size_t per_patch = std::size_t(s.n * s.n);
    if (s.positions.size() != patches.size() * per_patch) {
        return Error{ErrorCode::invalid_argument, "measure_layered_share: the sampler was made for " +
                                                      std::to_string(s.positions.size() / std::max<std::size_t>(per_patch, 1)) +
                                                      " patches, not " + std::to_string(patches.size())};
    }
    if (Status ok = evaluate_grid(s.basis, patches, s.positions, s.normals); !ok) {
        return Error{ok.error().code, "measure_layered_share: " + ok.error().message};
    }
    build_boxes(s, patches.size());
    LayeredShare r;
    const int n = s.n, cells = n - 1;
    for (std::size_t p = 0; p < patches.size(); ++p) {
        const glm::vec3* grid = s.positions.data() + p * per_patch;
        for (int j = 0; j < cells; ++j) {
            for (int i = 0; i < cells; ++i) {
                for (int half = 0; half < 2; ++half) {
                    const Triangle t = triangle_of(grid, n, i, j, half);
                    const glm::vec3 normal = glm::cross(t.p1 - t.p0, t.p2 - t.p0);
                    const float twice_area = glm::length(normal);
                    ++r.triangles;
                    if (!(twice_area > 0.0f)) continue;
                    r.area += 0.5 * double(twice_area);
                    const std::size_t self = (p * std::size_t(cells * cells) + std::size_t(j * cells + i)) * 2 + std::size_t(half);
                    const glm::vec3 centre = (t.p0 + t.p1 + t.p2) / 3.0f;
                    if (!layered(s, patches.size(), centre, normal / twice_area, self)) continue;
                    ++r.layered_triangles;
                    r.layered_area += 0.5 * double(twice_area);
                }
            }
        }
    }
    r.share = r.area > 0.0 ? r.layered_area / r.area : 0.0;
    return r;
}

Result<OverhangPlan> make_overhang_plan(const PatchNetwork& rest, const NetworkFold& fold, int n) {
    OverhangPlan plan;
    auto fail = [](std::size_t i, const char* what) {
        return Error{ErrorCode::invalid_argument, "make_overhang_plan: seam vertex " + std::to_string(i) + ": " + what};
    };
    for (std::size_t i = 0; i < fold.vertices.size(); ++i) {
        const NetworkFold::Vertex& v = fold.vertices[i];
        const glm::vec3 position = rest.patches[v.v.patch].points[v.v.point];
        OverhangLine lifted_line, tucked_line;
        bool lifted = false, tucked = false;
        for (const PointRef& a : v.a) {
            if (!lifted && a.patch == v.v.patch) lifted = line_through(a.patch, v.v.point, a.point, n, lifted_line);
        }
        for (const PointRef& b : v.b) {
            const int corner = tucked ? -1 : corner_at(rest.patches[b.patch], position);
            if (corner >= 0) tucked = line_through(b.patch, corner, b.point, n, tucked_line);
        }
        if (!lifted) return fail(i, "no copy of A beside V in the lifting patch");
        if (!tucked) return fail(i, "no tucking patch with V as a corner beside B");
        // The band's rows: band_steps control-point steps, 3 a patch row.
        const std::uint32_t rows = std::max<std::uint32_t>(1, fold.band_steps / 3);
        plan.vertices.push_back({band_lines(rest, lifted_line, rows, n), band_lines(rest, tucked_line, rows, n)});
    }
    plan.overhang.assign(plan.vertices.size(), 0.0);
    return plan;
}

void measure_overhang(OverhangPlan& plan, std::span<const glm::vec3> grid, int n) {
    const std::size_t per_patch = std::size_t(n * n);
    auto sample = [&](const OverhangLine& l, int k) {
        return grid[std::size_t(l.patch) * per_patch + std::size_t(std::int64_t(l.first) + std::int64_t(k) * l.step)];
    };
    for (std::size_t i = 0; i < plan.vertices.size(); ++i) {
        const OverhangPlan::Vertex& v = plan.vertices[i];
        const glm::vec3 at_v = sample(v.lifted.front(), 0);
        const glm::vec3 across = sample(v.tucked.back(), n - 1) - sample(v.lifted.back(), n - 1);
        const float length = glm::length(across);
        if (!(length > 0.0f)) {
            plan.overhang[i] = 0.0;
            continue;
        }
        const glm::vec3 d = across / length;
        double furthest = 0.0, nearest = 0.0; // V itself is on both lines
        for (const OverhangLine& l : v.lifted) {
            for (int k = 1; k < n; ++k) furthest = std::max(furthest, double(glm::dot(sample(l, k) - at_v, d)));
        }
        for (const OverhangLine& l : v.tucked) {
            for (int k = 1; k < n; ++k) nearest = std::min(nearest, double(glm::dot(sample(l, k) - at_v, d)));
        }
        plan.overhang[i] = furthest - nearest;
    }
}

Result<FoldMeasure> make_fold_measure(const Garment& g, int n) {
    Result<LayerSampler> layers = make_layer_sampler(g.rest, n);
    if (!layers) return layers.error();
    FoldMeasure m;
    m.layers = std::move(layers.value());
    for (std::size_t i = 0; i < g.seams.size(); ++i) {
        Result<OverhangPlan> plan = make_overhang_plan(g.rest, g.seams[i].fold, n);
        if (!plan) return Error{plan.error().code, "seam " + std::to_string(i) + ": " + plan.error().message};
        m.seams.push_back(std::move(plan.value()));
    }
    return m;
}

Result<FoldFigures> measure_fold(FoldMeasure& m, const Garment& g) {
    if (m.seams.size() != g.seams.size()) {
        return Error{ErrorCode::invalid_argument, "measure_fold: the measure was made for " + std::to_string(m.seams.size()) +
                                                      " seams, the garment has " + std::to_string(g.seams.size())};
    }
    Result<LayeredShare> layers = measure_layered_share(m.layers, g.network.patches);
    if (!layers) return layers.error();
    FoldFigures f;
    f.layers = layers.value();
    for (std::size_t s = 0; s < m.seams.size(); ++s) {
        measure_overhang(m.seams[s], m.layers.positions, m.layers.n);
        for (std::size_t v = 0; v < m.seams[s].overhang.size(); ++v) {
            if (m.seams[s].overhang[v] <= f.max_overhang) continue;
            f.max_overhang = m.seams[s].overhang[v];
            f.max_overhang_seam = std::uint32_t(s);
            f.max_overhang_vertex = std::uint32_t(v);
        }
    }
    if (!m.seams.empty()) f.overhang = m.seams[0].overhang;
    return f;
}

} // namespace gregfold
