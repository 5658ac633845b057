#include "gregfold/network_fold.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <queue>
#include <string>

#include <glm/geometric.hpp>

#include "gregfold/evaluate.h"

namespace gregfold {
namespace {

glm::vec3 centre(const Patch& p) {
    glm::vec3 c(0.0f);
    for (const glm::vec3& q : p.points) c += q;
    return c / float(kPatchPoints);
}

using Key = std::array<std::uint32_t, 3>;
Key key_of(const glm::vec3& p) {
    Key k;
    std::memcpy(k.data(), &p, sizeof(k));
    return k;
}

glm::vec3& at(PatchNetwork& n, const PointRef& r) { return n.patches[r.patch].points[r.point]; }

// A seam point the band's distances start from: seam vertex `from`, or the
// seam edge's point `along` of the way to vertex `to`.
struct BandSource {
    std::uint32_t from = 0, to = 0;
    float along = 0.0f;
};

// (fold-reach) of docs/fold.md#fold-reach: the share of the seam's move at
// distance s from the seam, the cubic Bernstein weight the crossing point of
// one patch `reach` long would give the surface there.
float reach_coefficient(float s, float reach) {
    const float x = s / reach;
    return 3.0f * x * (1.0f - x) * (1.0f - x);
}

// (fold-gather) of docs/fold.md#fold-reach: the cloth the fold takes up
// comes in over twice its reach, so that the area step's slide, which moves
// the cloth past the band rigidly, need not move it much further than the
// band's far points (a slide past the next control point folds the net).
constexpr float kGatherReach = 2.0f;

// (fold-pull): how much longer one side's section grows when the fold moves
// the crossing point `across` along d (and lift_ratio times that off the
// surface) over a band `reach` long.
float section_growth(float across, float lift_ratio, float reach) {
    constexpr int kSamples = 32;
    const float tau = across / reach;
    float length = 0.0f;
    for (int i = 0; i < kSamples; ++i) {
        const float x = (float(i) + 0.5f) / float(kSamples);
        const float slope = 3.0f * (1.0f - x) * (1.0f - 3.0f * x); // d reach_coefficient / d(s / reach)
        const float along = 1.0f - tau * slope, off = lift_ratio * tau * slope;
        length += std::sqrt(along * along + off * off);
    }
    return reach * (length / float(kSamples) - 1.0f);
}

// The graph of the rest control net (each patch's 4 x 4 grid): boundary
// points by position, then each patch's four interior slots.
struct ControlNet {
    std::map<Key, std::uint32_t> id;
    std::vector<const std::vector<PointRef>*> refs; // per boundary node
    std::vector<glm::vec3> position;
    std::vector<std::vector<std::uint32_t>> next;
};

ControlNet control_net(const PatchNetwork& net, const std::map<Key, std::vector<PointRef>>& copies) {
    ControlNet c;
    for (const auto& [key, list] : copies) {
        c.id.emplace(key, std::uint32_t(c.refs.size()));
        c.refs.push_back(&list);
    }
    const std::size_t groups = c.refs.size();
    auto node = [&](std::uint32_t p, int k) {
        return is_boundary_point(k) ? c.id.at(key_of(net.patches[p].points[std::size_t(k)]))
                              : std::uint32_t(groups + p * 4 + std::size_t((k / 4 - 1) * 2 + (k % 4 - 1)));
    };
    c.next.resize(groups + net.patches.size() * 4);
    c.position.resize(c.next.size());
    for (std::uint32_t p = 0; p < net.patches.size(); ++p) {
        for (int k = 0; k < 16; ++k) {
            const std::uint32_t n = node(p, k);
            c.position[n] = net.patches[p].points[std::size_t(k)];
            for (int m : {k % 4 < 3 ? k + 1 : -1, k < 12 ? k + 4 : -1}) {
                if (m < 0) continue;
                c.next[n].push_back(node(p, m));
                c.next[node(p, m)].push_back(n);
            }
        }
    }
    return c;
}

// The band of docs/fold.md#fold-reach: each point's shortest path along the
// rest control net from the seam's points (its distance and the seam point
// it starts from) and its steps; the band is every boundary point within
// `reach`.
void find_band(const PatchNetwork& net, const std::map<Key, std::vector<PointRef>>& copies,
               const std::vector<std::pair<Key, BandSource>>& sources, float reach, NetworkFold& fold) {
    const ControlNet c = control_net(net, copies);
    std::vector<float> dist(c.next.size(), std::numeric_limits<float>::infinity());
    std::vector<std::uint32_t> steps(c.next.size(), std::numeric_limits<std::uint32_t>::max());
    std::vector<BandSource> source(c.next.size());
    std::vector<std::uint8_t> on_seam(c.next.size(), 0);
    using Item = std::pair<float, std::uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    std::vector<std::uint32_t> layer;
    for (const auto& [key, s] : sources) {
        const std::uint32_t n = c.id.at(key);
        dist[n] = 0.0f;
        steps[n] = 0;
        source[n] = s;
        on_seam[n] = 1;
        queue.push({0.0f, n});
        layer.push_back(n);
    }
    while (!queue.empty()) {
        const auto [d, n] = queue.top();
        queue.pop();
        if (d > dist[n]) continue;
        for (std::uint32_t m : c.next[n]) {
            const float dm = d + glm::length(c.position[m] - c.position[n]);
            if (dm >= dist[m]) continue;
            dist[m] = dm;
            source[m] = source[n];
            queue.push({dm, m});
        }
    }
    for (std::size_t i = 0; i < layer.size(); ++i) { // breadth first: the steps
        for (std::uint32_t m : c.next[layer[i]]) {
            if (steps[m] != std::numeric_limits<std::uint32_t>::max()) continue;
            steps[m] = steps[layer[i]] + 1;
            layer.push_back(m);
        }
    }
    const float gather = kGatherReach * reach;
    std::uint32_t last = 0;
    for (std::size_t n = 0; n < c.next.size(); ++n) {
        if (dist[n] < gather) last = std::max(last, steps[n]);
    }
    fold.band_steps = (last + 3) / 3 * 3;
    auto rest_of = [&](const PointRef& r) { return glm::vec3(net.patches[r.patch].points[r.point]); };
    fold.band_start.push_back(0);
    for (std::uint32_t n = 0; n < c.refs.size(); ++n) {
        if (on_seam[n] || steps[n] >= fold.band_steps) continue;
        const BandSource& s = source[n];
        const NetworkFold::Vertex &f = fold.vertices[s.from], &t = fold.vertices[s.to];
        const glm::vec3 seam_point = glm::mix(rest_of(f.v), rest_of(t.v), s.along);
        const glm::vec3 across = glm::mix(rest_of(f.b.front()) - rest_of(f.a.front()), rest_of(t.b.front()) - rest_of(t.a.front()), s.along);
        const float side = glm::dot(c.position[n] - seam_point, across) > 0.0f ? -1.0f : 1.0f; // across runs from lifting into tucking
        fold.band_refs.insert(fold.band_refs.end(), c.refs[n]->begin(), c.refs[n]->end());
        fold.band_start.push_back(std::uint32_t(fold.band_refs.size()));
        fold.band_from.push_back(s.from);
        fold.band_to.push_back(s.to);
        fold.band_along.push_back(s.along);
        fold.band_coefficient.push_back(dist[n] < reach ? side * reach_coefficient(dist[n], reach) : 0.0f);
        fold.band_pull.push_back(side * std::min(dist[n] / gather, 1.0f));
    }
}

// (sleeve-fold) at one seam vertex: its move, A' - A (docs/fold.md#fold-amount).
// Also gives d and the move's length along it, for the pull.
Result<glm::vec3> vertex_move(const PatchNetwork& net, const NetworkFold& fold, std::size_t i, float amount, glm::vec3* d_out = nullptr,
                              float* across_out = nullptr) {
    const NetworkFold::Vertex& v = fold.vertices[i];
    auto pos = [&](const PointRef& r) { return net.patches[r.patch].points[r.point]; };
    const glm::vec3 V = pos(v.v), A = pos(v.a[0]), B = pos(v.b[0]);
    glm::vec3 along = pos(v.ring_next) - pos(v.ring_prev);
    if (v.ring_next.patch == v.ring_prev.patch && v.ring_next.point == v.ring_prev.point) along = pos(v.ring_next) - V;
    const glm::vec3 across = B - A;
    glm::vec3 n = glm::cross(along, across);
    const float nl = glm::length(n);
    if (!(nl > 0.0f)) return Error{ErrorCode::degenerate, "apply_fold: no tangent plane at seam vertex " + std::to_string(i)};
    n /= nl;
    // Lift away from the lifting patch's back: its normal decides the side.
    const Patch& lp = net.patches[v.v.patch];
    const glm::vec3 patch_normal = evaluate(lp, v.v.point % 4 == 0 ? 0.0f : 1.0f, v.v.point < 4 ? 0.0f : 1.0f).normal;
    if (glm::dot(n, patch_normal) < 0.0f) n = -n;
    const glm::vec3 d = glm::normalize(across - glm::dot(across, n) * n);
    // docs/fold.md#fold-amount: the crossing edge's |A - V| is the unit, or the garment's own.
    const float unit = fold.unit == FoldUnit::length ? 1.0f : glm::length(A - V);
    if (d_out) *d_out = d;
    if (across_out) *across_out = amount * v.weight * unit;
    return amount * v.weight * unit * (d + fold.lift_ratio * n);
}

// The twin beside each boundary point that is not a corner, across its
// edge (inner[k] beside boundary[k], k = 1, 2: docs/gregory-patch.md#twins-and-edges);
// -1 at the corners.
const std::array<int, 16>& twin_beside() {
    static const std::array<int, 16> table = [] {
        std::array<int, 16> t;
        t.fill(-1);
        for (Edge e : {Edge::u0, Edge::u1, Edge::v0, Edge::v1}) {
            const EdgeIndices i = edge_indices(e);
            for (std::size_t k : {1u, 2u}) t[std::size_t(i.boundary[k])] = i.inner[k];
        }
        return t;
    }();
    return table;
}

// A moved boundary point with no other copy lies on an open edge, whose
// twins connect_all never writes: its twin moves with it, so the derivative
// across the edge keeps its direction (a twin left behind turns the strip
// along the edge back; docs/fold.md#area-hold). The fold translates the
// point, so the twin takes the same step.
void carry_open_twin(PatchNetwork& net, std::span<const PointRef> copies, const glm::vec3& step) {
    if (copies.size() != 1 || copies[0].point >= 16) return;
    const int twin = twin_beside()[copies[0].point];
    if (twin >= 0) net.patches[copies[0].patch].points[std::size_t(twin)] += step;
}

// The fold with a reach (docs/fold.md#fold-reach): every seam vertex's move
// first, from the points before any moves, then the band, then B = 2V - A'.
Status apply_band_fold(PatchNetwork& net, const NetworkFold& fold, float amount) {
    for (std::size_t i = 0; i < fold.vertices.size(); ++i) {
        glm::vec3 d(0.0f);
        float across = 0.0f;
        Result<glm::vec3> m = vertex_move(net, fold, i, amount, &d, &across);
        if (!m) return m.error();
        fold.vertex_moves[i] = m.value();
        fold.vertex_pulls[i] = section_growth(across, fold.lift_ratio, fold.reach) * d;
    }
    for (std::size_t k = 0; k + 1 < fold.band_start.size(); ++k) {
        const float a = fold.band_along[k];
        const glm::vec3 move = glm::mix(glm::vec3(fold.vertex_moves[fold.band_from[k]]), glm::vec3(fold.vertex_moves[fold.band_to[k]]), a);
        const glm::vec3 pull = glm::mix(glm::vec3(fold.vertex_pulls[fold.band_from[k]]), glm::vec3(fold.vertex_pulls[fold.band_to[k]]), a);
        const glm::vec3 before = at(net, fold.band_refs[fold.band_start[k]]);
        const glm::vec3 moved = before + fold.band_coefficient[k] * move + fold.band_pull[k] * pull;
        for (std::uint32_t r = fold.band_start[k]; r < fold.band_start[k + 1]; ++r) at(net, fold.band_refs[r]) = moved;
        const std::span<const PointRef> copies(fold.band_refs.data() + fold.band_start[k], fold.band_start[k + 1] - fold.band_start[k]);
        carry_open_twin(net, copies, moved - before);
    }
    for (const NetworkFold::Vertex& v : fold.vertices) {
        const glm::vec3 before = at(net, v.b[0]);
        const glm::vec3 mirrored = 2.0f * at(net, v.v) - at(net, v.a[0]); // b0 = -a0: the seam correction
        for (const PointRef& r : v.b) at(net, r) = mirrored;
        carry_open_twin(net, v.b, mirrored - before);
    }
    return {};
}

} // namespace

Result<NetworkFold> make_network_fold(const PatchNetwork& net, const NetworkFoldDesc& desc) {
    NetworkFold fold;
    fold.lift_ratio = desc.lift_ratio;
    fold.max_fold = desc.max_fold;
    fold.unit = desc.unit;
    if (!std::isfinite(desc.max_fold) || desc.max_fold < 0.0f) {
        return Error{ErrorCode::invalid_argument, "make_network_fold: max_fold " + std::to_string(desc.max_fold) + " is not a finite amount >= 0"};
    }
    if (!std::isfinite(desc.lift_ratio)) return Error{ErrorCode::invalid_argument, "make_network_fold: lift_ratio is not finite"};
    if (desc.unit != FoldUnit::crossing_edge && desc.unit != FoldUnit::length) {
        return Error{ErrorCode::invalid_argument, "make_network_fold: unknown unit"};
    }
    if (!std::isfinite(desc.reach) || desc.reach < 0.0f) {
        return Error{ErrorCode::invalid_argument, "make_network_fold: reach " + std::to_string(desc.reach) + " is not a finite length >= 0"};
    }
    fold.reach = desc.reach;
    if (desc.seam.empty()) return Error{ErrorCode::invalid_argument, "make_network_fold: the seam has no edges"};
    std::vector<std::pair<Key, BandSource>> sources; // the seam's points, for the band
    std::map<Key, std::size_t> index; // seam vertex position -> fold.vertices
    std::vector<int> seam_edges_at;   // per vertex: how many seam edges meet there
    for (std::size_t s = 0; s < desc.seam.size(); ++s) {
        const std::uint32_t ei = desc.seam[s];
        if (ei >= net.edges.size()) {
            return Error{ErrorCode::invalid_argument, "make_network_fold: seam[" + std::to_string(s) + "] = " + std::to_string(ei) +
                                                          " is not an edge of the network (" + std::to_string(net.edges.size()) + ")"};
        }
        const SharedEdge& e = net.edges[ei];
        if (e.a >= net.patches.size() || e.b >= net.patches.size()) {
            return Error{ErrorCode::invalid_argument, "make_network_fold: edges[" + std::to_string(ei) + "] names a missing patch"};
        }
        const bool a_lifts = glm::dot(centre(net.patches[e.a]), desc.lift_side) >= glm::dot(centre(net.patches[e.b]), desc.lift_side);
        const std::uint32_t lp = a_lifts ? e.a : e.b, tp = a_lifts ? e.b : e.a;
        const EdgeIndices li = edge_indices(a_lifts ? e.ea : e.eb), ti = edge_indices(a_lifts ? e.eb : e.ea);
        for (int end : {0, 3}) {
            const int tend = e.reversed ? 3 - end : end;
            const glm::vec3& vp = net.patches[lp].points[li.boundary[end]];
            auto [it, fresh] = index.emplace(key_of(vp), fold.vertices.size());
            if (fresh) {
                fold.vertices.emplace_back();
                seam_edges_at.push_back(0);
                NetworkFold::Vertex& v = fold.vertices.back();
                v.v = {lp, std::uint8_t(li.boundary[end])};
                v.ring_prev = v.ring_next = {lp, std::uint8_t(li.boundary[end == 0 ? 1 : 2])};
                for (const FoldWeight& w : desc.weights) {
                    if (key_of(w.position) == key_of(vp)) v.weight = w.weight;
                }
            } else {
                fold.vertices[it->second].ring_next = {lp, std::uint8_t(li.boundary[end == 0 ? 1 : 2])};
            }
            if (++seam_edges_at[it->second] > 2) {
                return Error{ErrorCode::invalid_argument, "make_network_fold: seam edge edges[" + std::to_string(ei) +
                                                              "]: three seam edges meet at one vertex (the seam must be a chain)"};
            }
            NetworkFold::Vertex& v = fold.vertices[it->second];
            v.a.push_back({lp, std::uint8_t(li.inner[end])});
            v.b.push_back({tp, std::uint8_t(ti.inner[tend])});
            sources.push_back({key_of(vp), {std::uint32_t(it->second), std::uint32_t(it->second), 0.0f}});
        }
        const std::uint32_t v0 = std::uint32_t(index.at(key_of(net.patches[lp].points[li.boundary[0]])));
        const std::uint32_t v3 = std::uint32_t(index.at(key_of(net.patches[lp].points[li.boundary[3]])));
        for (int k : {1, 2}) sources.push_back({key_of(net.patches[lp].points[li.boundary[std::size_t(k)]]), {v0, v3, float(k) / 3.0f}});
    }
    // Every copy of each A and B: the patches beyond the seam's ends share
    // the crossing edges too.
    std::map<Key, std::vector<PointRef>> copies;
    for (std::uint32_t p = 0; p < net.patches.size(); ++p) {
        for (int k = 0; k < kPatchPoints; ++k) {
            if (is_boundary_point(k)) copies[key_of(net.patches[p].points[std::size_t(k)])].push_back({p, std::uint8_t(k)});
        }
    }
    for (NetworkFold::Vertex& v : fold.vertices) {
        for (std::vector<PointRef>* list : {&v.a, &v.b}) {
            const PointRef first = list->front();
            *list = copies[key_of(net.patches[first.patch].points[first.point])];
        }
    }
    if (fold.reach > 0.0f) find_band(net, copies, sources, fold.reach, fold);
    fold.vertex_moves.assign(fold.vertices.size(), PackedVec3(0.0f));
    fold.vertex_pulls.assign(fold.vertices.size(), PackedVec3(0.0f));
    return fold;
}

Status apply_fold(PatchNetwork& net, const NetworkFold& fold, double drive) {
    if (!std::isfinite(drive)) return Error{ErrorCode::non_finite, "apply_fold: drive is not finite"};
    const float amount = fold.max_fold * float(std::clamp(drive, 0.0, 1.0));
    if (!fold.band_start.empty()) return apply_band_fold(net, fold, amount);
    for (std::size_t i = 0; i < fold.vertices.size(); ++i) {
        const NetworkFold::Vertex& v = fold.vertices[i];
        Result<glm::vec3> m = vertex_move(net, fold, i, amount);
        if (!m) return m.error();
        const glm::vec3 moved = at(net, v.a[0]) + m.value();
        for (const PointRef& r : v.a) at(net, r) = moved;
        carry_open_twin(net, v.a, m.value());
        const glm::vec3 before = at(net, v.b[0]);
        const glm::vec3 mirrored = 2.0f * at(net, v.v) - moved; // b0 = -a0: the seam correction
        for (const PointRef& r : v.b) at(net, r) = mirrored;
        carry_open_twin(net, v.b, mirrored - before);
    }
    return {};
}

} // namespace gregfold
