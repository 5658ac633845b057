#include "gregfold/network_fold.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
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
    if (desc.seam.empty()) return Error{ErrorCode::invalid_argument, "make_network_fold: the seam has no edges"};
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
        }
    }
    // Every copy of each A and B: the patches beyond the seam's ends share
    // the crossing edges too.
    std::map<Key, std::vector<PointRef>> copies;
    for (std::uint32_t p = 0; p < net.patches.size(); ++p) {
        for (int k = 0; k < kPatchPoints; ++k) {
            const bool boundary = k < 16 && (k % 4 == 0 || k % 4 == 3 || k < 4 || k >= 12);
            if (boundary) copies[key_of(net.patches[p].points[std::size_t(k)])].push_back({p, std::uint8_t(k)});
        }
    }
    for (NetworkFold::Vertex& v : fold.vertices) {
        for (std::vector<PointRef>* list : {&v.a, &v.b}) {
            const PointRef first = list->front();
            *list = copies[key_of(net.patches[first.patch].points[first.point])];
        }
    }
    return fold;
}

Status apply_fold(PatchNetwork& net, const NetworkFold& fold, double drive) {
    if (!std::isfinite(drive)) return Error{ErrorCode::non_finite, "apply_fold: drive is not finite"};
    const float amount = fold.max_fold * float(std::clamp(drive, 0.0, 1.0));
    for (std::size_t i = 0; i < fold.vertices.size(); ++i) {
        const NetworkFold::Vertex& v = fold.vertices[i];
        const glm::vec3 V = at(net, v.v), A = at(net, v.a[0]), B = at(net, v.b[0]);
        glm::vec3 along = at(net, v.ring_next) - at(net, v.ring_prev);
        if (v.ring_next.patch == v.ring_prev.patch && v.ring_next.point == v.ring_prev.point) along = at(net, v.ring_next) - V;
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
        const glm::vec3 moved = A + amount * v.weight * unit * (d + fold.lift_ratio * n);
        for (const PointRef& r : v.a) at(net, r) = moved;
        const glm::vec3 mirrored = 2.0f * V - moved; // b0 = -a0: the seam correction
        for (const PointRef& r : v.b) at(net, r) = mirrored;
    }
    return {};
}

} // namespace gregfold
