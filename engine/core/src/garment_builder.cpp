#include "gregfold/garment_builder.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <string>
#include <unordered_map>

#include <glm/geometric.hpp>

namespace gregfold {
namespace {

using dvec3 = glm::dvec3;

struct Face {
    std::vector<std::uint32_t> v;  // welded vertex ids, counter-clockwise (3 or 4)
    std::vector<glm::vec3> n;      // the face's normal at each corner
};

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
    return (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
}

glm::vec3 face_normal(const std::vector<glm::vec3>& p, const std::vector<std::uint32_t>& v) {
    glm::vec3 n(0.0f);
    for (std::size_t i = 0; i < v.size(); ++i) n += glm::cross(p[v[i]], p[v[(i + 1) % v.size()]]); // Newell
    const float l = glm::length(n);
    return l > 0.0f ? n / l : glm::vec3(0.0f);
}

bool same_normal(const glm::vec3& a, const glm::vec3& b) { return glm::dot(a, b) > 0.99985f; } // within 1 degree

double angle_deg(const dvec3& a, const dvec3& b) {
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) * 57.29577951308232;
}

// Quality of the quad p0..p3 (lower is better), or a negative value when it is
// not acceptable (non-convex, too sharp, too far from planar).
double quad_quality(const std::array<dvec3, 4>& p, const dvec3& n1, const dvec3& n2) {
    const dvec3 n = glm::normalize(n1 + n2);
    double worst = 0.0;
    for (int i = 0; i < 4; ++i) {
        const dvec3 prev = p[(i + 3) % 4] - p[i], next = p[(i + 1) % 4] - p[i];
        if (glm::dot(glm::cross(next, prev), n) <= 0.0) return -1.0; // reflex or degenerate corner
        const double a = angle_deg(next, prev);
        if (a < 25.0 || a > 155.0) return -1.0;
        worst = std::max(worst, std::abs(a - 90.0));
    }
    const double dihedral = angle_deg(n1, n2);
    if (dihedral > 40.0) return -1.0;
    return worst + 0.5 * dihedral;
}

struct EdgeUse {
    std::uint32_t face;
    int local; // edge local from v[local] to v[local + 1]
};

// A skin as joint -> weight, blended freely and cut to four at the end.
struct SkinMix {
    std::array<std::pair<std::uint32_t, float>, 16> w{};
    int n = 0;
    void add(std::uint32_t joint, float weight) {
        if (weight == 0.0f) return;
        for (int i = 0; i < n; ++i) {
            if (w[std::size_t(i)].first == joint) {
                w[std::size_t(i)].second += weight;
                return;
            }
        }
        if (n < 16) w[std::size_t(n++)] = {joint, weight};
    }
    void add(const SkinMix& o, float scale) {
        for (int i = 0; i < o.n; ++i) add(o.w[std::size_t(i)].first, scale * o.w[std::size_t(i)].second);
    }
    PointSkin top4() const {
        std::array<std::pair<std::uint32_t, float>, 16> s = w;
        std::sort(s.begin(), s.begin() + n, [](const auto& a, const auto& b) { return a.second > b.second; });
        PointSkin out;
        float total = 0.0f;
        for (int i = 0; i < std::min(n, 4); ++i) total += s[std::size_t(i)].second;
        for (int i = 0; i < std::min(n, 4) && total > 0.0f; ++i) {
            out.joints[i] = s[std::size_t(i)].first;
            out.weights[i] = s[std::size_t(i)].second / total;
        }
        return out;
    }
};

SkinMix normalized_skin(const glm::uvec4& joints, const glm::vec4& weights) {
    SkinMix m;
    for (int k = 0; k < 4; ++k) {
        if (std::isfinite(weights[k]) && weights[k] > 0.0f) m.add(joints[k], weights[k]);
    }
    return m;
}

} // namespace

Result<GarmentBuild> build_garment(const TriangleMesh& mesh, const GarmentBuildOptions& options) {
    GarmentBuild out;
    GarmentBuildReport& rep = out.report;
    if (mesh.indices.size() % 3 != 0) {
        return Error{ErrorCode::invalid_argument, "build_garment: index count " + std::to_string(mesh.indices.size()) +
                                                      " is not a multiple of 3"};
    }
    const bool has_normals = !mesh.normals.empty();
    if (has_normals && mesh.normals.size() != mesh.positions.size()) {
        return Error{ErrorCode::invalid_argument, "build_garment: " + std::to_string(mesh.normals.size()) +
                                                      " normals for " + std::to_string(mesh.positions.size()) + " positions"};
    }
    rep.triangles = mesh.indices.size() / 3;
    if (rep.triangles == 0) return Error{ErrorCode::invalid_argument, "build_garment: the mesh has no triangles"};

    if (!mesh.fold.empty() && mesh.fold.size() != mesh.positions.size()) {
        return Error{ErrorCode::invalid_argument, "build_garment: " + std::to_string(mesh.fold.size()) + " fold weights for " +
                                                      std::to_string(mesh.positions.size()) + " positions"};
    }
    const bool has_skin = !mesh.joints.empty() && mesh.joints.size() == mesh.positions.size() &&
                          mesh.weights.size() == mesh.positions.size();
    // 1. Weld bitwise-equal positions.
    std::vector<glm::vec3> pos;
    std::vector<SkinMix> vskin; // per welded vertex, with a skin
    std::vector<std::uint32_t> weld(mesh.positions.size());
    {
        std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> buckets;
        for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
            const glm::vec3& p = mesh.positions[i];
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
                return Error{ErrorCode::non_finite, "build_garment: position " + std::to_string(i) + " is not finite"};
            }
            std::uint32_t bits[3];
            std::memcpy(bits, &p, sizeof(bits));
            const std::uint64_t h = (std::uint64_t(bits[0]) * 73856093u) ^ (std::uint64_t(bits[1]) * 19349663u) ^
                                    (std::uint64_t(bits[2]) * 83492791u);
            std::uint32_t id = std::uint32_t(pos.size());
            for (std::uint32_t cand : buckets[h]) {
                if (pos[cand] == p) id = cand;
            }
            if (id == pos.size()) {
                buckets[h].push_back(id);
                pos.push_back(p);
                if (has_skin) vskin.push_back(normalized_skin(mesh.joints[i], mesh.weights[i]));
            }
            weld[i] = id;
        }
    }

    // Triangles as faces with their corner normals; degenerate ones are errors.
    std::vector<Face> tris(rep.triangles);
    for (std::size_t t = 0; t < rep.triangles; ++t) {
        Face& f = tris[t];
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t i = mesh.indices[3 * t + std::size_t(k)];
            if (i >= mesh.positions.size()) {
                return Error{ErrorCode::invalid_argument, "build_garment: triangle " + std::to_string(t) + " index " +
                                                              std::to_string(i) + " is out of range (" +
                                                              std::to_string(mesh.positions.size()) + " positions)"};
            }
            f.v.push_back(weld[i]);
        }
        const glm::vec3 e1 = pos[f.v[1]] - pos[f.v[0]], e2 = pos[f.v[2]] - pos[f.v[0]];
        const float area2 = glm::length(glm::cross(e1, e2));
        if (f.v[0] == f.v[1] || f.v[1] == f.v[2] || f.v[0] == f.v[2] ||
            !(area2 > 1e-12f * std::max(glm::dot(e1, e1), glm::dot(e2, e2)))) {
            return Error{ErrorCode::degenerate, "build_garment: triangle " + std::to_string(t) + " (indices " +
                                                    std::to_string(mesh.indices[3 * t]) + ", " +
                                                    std::to_string(mesh.indices[3 * t + 1]) + ", " +
                                                    std::to_string(mesh.indices[3 * t + 2]) + ") is degenerate"};
        }
    }
    // Without NORMAL, the area-weighted vertex normals (no split normals, no creases).
    std::vector<glm::vec3> area_normal(pos.size(), glm::vec3(0.0f));
    if (!has_normals) {
        for (const Face& f : tris) {
            const glm::vec3 c = glm::cross(pos[f.v[1]] - pos[f.v[0]], pos[f.v[2]] - pos[f.v[0]]);
            for (std::uint32_t v : f.v) area_normal[v] += c;
        }
        for (glm::vec3& n : area_normal) n = glm::normalize(n);
    }
    for (std::size_t t = 0; t < rep.triangles; ++t) {
        Face& f = tris[t];
        const glm::vec3 fn = face_normal(pos, f.v);
        for (int k = 0; k < 3; ++k) {
            glm::vec3 n = has_normals ? fn : area_normal[f.v[std::size_t(k)]];
            if (has_normals) {
                const glm::vec3 given = mesh.normals[mesh.indices[3 * t + std::size_t(k)]];
                const float l = glm::length(given);
                if (std::isfinite(l) && l > 0.0f) n = given / l;
            }
            f.n.push_back(n);
        }
    }

    // 2. Pair triangles into quads, best quality first.
    std::unordered_map<std::uint64_t, std::vector<EdgeUse>> tri_edges;
    for (std::uint32_t t = 0; t < tris.size(); ++t) {
        for (int k = 0; k < 3; ++k) tri_edges[edge_key(tris[t].v[k], tris[t].v[(k + 1) % 3])].push_back({t, k});
    }
    struct Candidate {
        double quality;
        std::uint32_t t1, t2;
        int k1, k2;
    };
    std::vector<Candidate> candidates;
    for (const auto& [key, uses] : tri_edges) {
        if (uses.size() != 2) continue;
        const Face &a = tris[uses[0].face], &b = tris[uses[1].face];
        const int ka = uses[0].local, kb = uses[1].local;
        // Consistent winding: b runs the shared edge the other way.
        if (a.v[std::size_t(ka)] != b.v[std::size_t((kb + 1) % 3)]) continue;
        const bool crease = !same_normal(a.n[std::size_t(ka)], b.n[std::size_t((kb + 1) % 3)]) ||
                            !same_normal(a.n[std::size_t((ka + 1) % 3)], b.n[std::size_t(kb)]);
        if (crease) continue;
        // Quad o_a, x, o_b, y where a = (x, y, o_a) from its shared edge.
        const std::uint32_t x = a.v[std::size_t(ka)], y = a.v[std::size_t((ka + 1) % 3)];
        const std::uint32_t oa = a.v[std::size_t((ka + 2) % 3)], ob = b.v[std::size_t((kb + 2) % 3)];
        const std::array<dvec3, 4> q = {dvec3(pos[oa]), dvec3(pos[x]), dvec3(pos[ob]), dvec3(pos[y])};
        const double quality = quad_quality(q, dvec3(face_normal(pos, a.v)), dvec3(face_normal(pos, b.v)));
        if (quality >= 0.0) candidates.push_back({quality, uses[0].face, uses[1].face, ka, kb});
    }
    std::sort(candidates.begin(), candidates.end(), [](const Candidate& l, const Candidate& r) {
        return l.quality != r.quality ? l.quality < r.quality : std::pair(l.t1, l.t2) < std::pair(r.t1, r.t2);
    });
    std::vector<bool> used(tris.size(), false);
    std::vector<Face> faces;
    for (const Candidate& c : candidates) {
        if (used[c.t1] || used[c.t2]) continue;
        used[c.t1] = used[c.t2] = true;
        const Face &a = tris[c.t1], &b = tris[c.t2];
        const std::size_t ka = std::size_t(c.k1), kb = std::size_t(c.k2);
        Face q;
        q.v = {a.v[(ka + 2) % 3], a.v[ka], b.v[(kb + 2) % 3], a.v[(ka + 1) % 3]};
        q.n = {a.n[(ka + 2) % 3], a.n[ka], b.n[(kb + 2) % 3], a.n[(ka + 1) % 3]};
        faces.push_back(std::move(q));
        ++rep.quads_paired;
    }
    std::vector<Face> leftovers;
    for (std::uint32_t t = 0; t < tris.size(); ++t) {
        if (!used[t]) leftovers.push_back(tris[t]);
    }

    // Leftover triangles: split every face at edge midpoints and its centre.
    if (!leftovers.empty()) {
        rep.triangles_split = leftovers.size();
        rep.quads_subdivided = faces.size();
        for (Face& l : leftovers) faces.push_back(std::move(l));
        std::unordered_map<std::uint64_t, std::uint32_t> midpoint;
        auto mid = [&](std::uint32_t a, std::uint32_t b) {
            const std::uint64_t k = edge_key(a, b);
            auto it = midpoint.find(k);
            if (it != midpoint.end()) return it->second;
            const std::uint32_t id = std::uint32_t(pos.size());
            // From the ordered pair, so both faces compute the same point.
            pos.push_back(0.5f * (pos[std::min(a, b)] + pos[std::max(a, b)]));
            if (has_skin) {
                SkinMix m;
                m.add(vskin[a], 0.5f);
                m.add(vskin[b], 0.5f);
                vskin.push_back(m);
            }
            midpoint.emplace(k, id);
            return id;
        };
        std::vector<Face> split;
        for (const Face& f : faces) {
            const std::size_t n = f.v.size();
            glm::vec3 centre(0.0f), centre_normal(0.0f);
            for (std::size_t i = 0; i < n; ++i) {
                centre += pos[f.v[i]];
                centre_normal += f.n[i];
            }
            const std::uint32_t c = std::uint32_t(pos.size());
            pos.push_back(centre / float(n));
            if (has_skin) {
                SkinMix m;
                for (std::size_t i = 0; i < n; ++i) m.add(vskin[f.v[i]], 1.0f / float(n));
                vskin.push_back(m);
            }
            centre_normal = glm::normalize(centre_normal);
            for (std::size_t i = 0; i < n; ++i) {
                const std::size_t prev = (i + n - 1) % n, next = (i + 1) % n;
                Face q;
                q.v = {f.v[i], mid(f.v[i], f.v[next]), c, mid(f.v[prev], f.v[i])};
                q.n = {f.n[i], glm::normalize(f.n[i] + f.n[next]), centre_normal, glm::normalize(f.n[prev] + f.n[i])};
                split.push_back(std::move(q));
            }
        }
        faces = std::move(split);
    }
    rep.patches = faces.size();

    // Edges of the quad mesh and what they are.
    std::unordered_map<std::uint64_t, std::vector<EdgeUse>> edges;
    for (std::uint32_t f = 0; f < faces.size(); ++f) {
        for (int k = 0; k < 4; ++k) edges[edge_key(faces[f].v[std::size_t(k)], faces[f].v[std::size_t((k + 1) % 4)])].push_back({f, k});
    }
    enum class Kind { interior, boundary, crease, non_manifold };
    std::unordered_map<std::uint64_t, Kind> kind;
    for (const auto& [key, uses] : edges) {
        Kind k = Kind::interior;
        if (uses.size() == 1) k = Kind::boundary;
        else if (uses.size() > 2) k = Kind::non_manifold;
        else {
            const Face &a = faces[uses[0].face], &b = faces[uses[1].face];
            const std::size_t ka = std::size_t(uses[0].local), kb = std::size_t(uses[1].local);
            const std::uint32_t a0 = a.v[ka];
            // b's normals at the same two vertices, whichever way b runs the edge.
            const glm::vec3 bn_at_a0 = b.v[kb] == a0 ? b.n[kb] : b.n[(kb + 1) % 4];
            const glm::vec3 bn_at_a1 = b.v[kb] == a0 ? b.n[(kb + 1) % 4] : b.n[kb];
            if (!same_normal(a.n[ka], bn_at_a0) || !same_normal(a.n[(ka + 1) % 4], bn_at_a1)) k = Kind::crease;
        }
        kind[key] = k;
        rep.boundary_edges += k == Kind::boundary;
        rep.crease_edges += k == Kind::crease;
        rep.non_manifold_edges += k == Kind::non_manifold;
    }

    // Per vertex: the smooth normal (mean of its corner normals) and its
    // boundary neighbours.
    std::vector<glm::vec3> vnormal(pos.size(), glm::vec3(0.0f));
    std::vector<std::vector<std::uint32_t>> boundary_neighbours(pos.size());
    for (const Face& f : faces) {
        for (std::size_t i = 0; i < 4; ++i) vnormal[f.v[i]] += f.n[i];
    }
    for (const auto& [key, k] : kind) {
        if (k != Kind::boundary) continue;
        const std::uint32_t a = std::uint32_t(key >> 32), b = std::uint32_t(key & 0xffffffffu);
        boundary_neighbours[a].push_back(b);
        boundary_neighbours[b].push_back(a);
    }
    for (glm::vec3& n : vnormal) {
        const float l = glm::length(n);
        n = l > 0.0f ? n / l : glm::vec3(0.0f, 0.0f, 1.0f);
    }

    // 3. Edge points: a third of the way along the edge, in the tangent plane
    //    of the face's side of the vertex; computed per directed edge so that
    //    both faces of an edge get bitwise the same point.
    auto edge_point = [&](const Face& f, std::size_t i, std::size_t j) -> glm::vec3 {
        const std::uint32_t a = f.v[i], b = f.v[j];
        const glm::vec3 pa = pos[a], d = pos[b] - pa;
        const float third = glm::length(d) / 3.0f;
        const Kind k = kind[edge_key(a, b)];
        const bool crease_vertex = !same_normal(f.n[i], vnormal[a]);
        const glm::vec3 n = crease_vertex ? f.n[i] : vnormal[a];
        glm::vec3 t;
        if (k == Kind::crease) {
            // Both sides' planes hold the crease's tangent: their intersection.
            const auto& uses = edges[edge_key(a, b)];
            const Face& other = faces[uses[0].face].v == f.v ? faces[uses[1].face] : faces[uses[0].face];
            glm::vec3 n_other = n;
            for (std::size_t m = 0; m < 4; ++m) {
                if (other.v[m] == a) n_other = other.n[m];
            }
            // Order the pair so both faces compute the same direction.
            const glm::vec3 c = glm::cross(n, n_other);
            t = glm::length(c) > 1e-6f ? glm::normalize(c) : glm::normalize(d);
            if (glm::dot(t, d) < 0.0f) t = -t;
        } else if (k == Kind::boundary && boundary_neighbours[a].size() == 2) {
            // Smooth along the boundary: the two boundary tangents are opposite.
            const std::uint32_t b0 = std::min(boundary_neighbours[a][0], boundary_neighbours[a][1]);
            const std::uint32_t b1 = std::max(boundary_neighbours[a][0], boundary_neighbours[a][1]);
            glm::vec3 along = pos[b1] - pos[b0];
            along -= glm::dot(along, n) * n;
            t = glm::length(along) > 0.0f ? glm::normalize(along) : glm::normalize(d);
            if (b == b0) t = -t;
        } else {
            t = d - glm::dot(d, n) * n;
            t = glm::length(t) > 0.0f ? glm::normalize(t) : glm::normalize(d);
        }
        return pa + third * t;
    };

    out.network.patches.resize(faces.size());
    for (std::size_t fi = 0; fi < faces.size(); ++fi) {
        const Face& f = faces[fi];
        Patch& p = out.network.patches[fi];
        p.at(0, 0) = pos[f.v[0]];
        p.at(3, 0) = pos[f.v[1]];
        p.at(3, 3) = pos[f.v[2]];
        p.at(0, 3) = pos[f.v[3]];
        p.at(1, 0) = edge_point(f, 0, 1);
        p.at(2, 0) = edge_point(f, 1, 0);
        p.at(3, 1) = edge_point(f, 1, 2);
        p.at(3, 2) = edge_point(f, 2, 1);
        p.at(2, 3) = edge_point(f, 2, 3);
        p.at(1, 3) = edge_point(f, 3, 2);
        p.at(0, 2) = edge_point(f, 3, 0);
        p.at(0, 1) = edge_point(f, 0, 3);
        // Interior points by the parallelogram rule; shared edges get theirs from connect_all.
        for (int k = 0; k < 2; ++k) {
            p.at(1, 1, k) = p.at(1, 0) + p.at(0, 1) - p.at(0, 0);
            p.at(2, 1, k) = p.at(2, 0) + p.at(3, 1) - p.at(3, 0);
            p.at(1, 2, k) = p.at(0, 2) + p.at(1, 3) - p.at(0, 3);
            p.at(2, 2, k) = p.at(2, 3) + p.at(3, 2) - p.at(3, 3);
        }
    }

    // Each control point's skin: the corners' skins blended bilinearly at the
    // point's grid position (twins share their grid position's).
    if (has_skin) {
        out.skin.resize(faces.size() * kPatchPoints);
        for (std::size_t fi = 0; fi < faces.size(); ++fi) {
            const Face& f = faces[fi];
            for (int j = 0; j < 4; ++j) {
                for (int i = 0; i < 4; ++i) {
                    const float u = float(i) / 3.0f, v = float(j) / 3.0f;
                    SkinMix m;
                    m.add(vskin[f.v[0]], (1 - u) * (1 - v));
                    m.add(vskin[f.v[1]], u * (1 - v));
                    m.add(vskin[f.v[2]], u * v);
                    m.add(vskin[f.v[3]], (1 - u) * v);
                    const PointSkin ps = m.top4();
                    out.skin[fi * kPatchPoints + std::size_t(point_index(i, j, 0))] = ps;
                    out.skin[fi * kPatchPoints + std::size_t(point_index(i, j, 1))] = ps;
                }
            }
        }
    }

    // The joined edges: interior, manifold, smooth.
    // Quad edge k runs v[k] -> v[k+1]; as a patch edge (and where its
    // parameter starts): 0 = v0 (from v0), 1 = u1 (from v1), 2 = v1 (from v3),
    // 3 = u0 (from v0).
    const Edge patch_edge[4] = {Edge::v0, Edge::u1, Edge::v1, Edge::u0};
    auto param_start = [&](const Face& f, int k) { return k == 2 ? f.v[3] : (k == 3 ? f.v[0] : f.v[std::size_t(k)]); };
    for (const auto& [key, uses] : edges) {
        if (kind[key] != Kind::interior) continue;
        const EdgeUse &x = uses[0], &y = uses[1];
        out.network.edges.push_back({x.face, patch_edge[x.local], y.face, patch_edge[y.local],
                                     param_start(faces[x.face], x.local) != param_start(faces[y.face], y.local)});
    }
    std::sort(out.network.edges.begin(), out.network.edges.end(), [](const SharedEdge& l, const SharedEdge& r) {
        return std::pair(l.a, int(l.ea)) < std::pair(r.a, int(r.ea));
    });

    // 4. G1 across every joined edge.
    Result<ConnectReport> connected = connect_all(out.network);
    if (!connected) return Error{connected.error().code, "build_garment: " + connected.error().message};
    // The fold seam the weights mark.
    if (!mesh.fold.empty()) {
        std::vector<float> weight(pos.size(), 0.0f); // subdivision's new vertices stay at 0
        for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
            weight[weld[i]] = std::max(weight[weld[i]], std::isfinite(mesh.fold[i]) ? std::clamp(mesh.fold[i], 0.0f, 1.0f) : 0.0f);
        }
        auto bits = [](const glm::vec3& p) {
            std::uint32_t b[3];
            std::memcpy(b, &p, sizeof(b));
            return (std::uint64_t(b[0]) * 73856093u) ^ (std::uint64_t(b[1]) * 19349663u) ^ (std::uint64_t(b[2]) * 83492791u);
        };
        std::unordered_multimap<std::uint64_t, std::uint32_t> by_position;
        for (std::uint32_t v = 0; v < pos.size(); ++v) by_position.emplace(bits(pos[v]), v);
        auto weight_at = [&](const glm::vec3& p) {
            const auto range = by_position.equal_range(bits(p));
            for (auto it = range.first; it != range.second; ++it) {
                if (pos[it->second] == p) return weight[it->second];
            }
            return 0.0f;
        };
        for (std::uint32_t e = 0; e < out.network.edges.size(); ++e) {
            const SharedEdge& se = out.network.edges[e];
            const EdgeIndices idx = edge_indices(se.ea);
            const glm::vec3 p0 = out.network.patches[se.a].points[idx.boundary[0]];
            const glm::vec3 p3 = out.network.patches[se.a].points[idx.boundary[3]];
            const float w0 = weight_at(p0), w3 = weight_at(p3);
            if (w0 > 0.0f && w3 > 0.0f) {
                out.fold.seam.push_back(e);
                for (auto [p, w] : {std::pair{p0, w0}, std::pair{p3, w3}}) {
                    bool known = false;
                    for (const FoldWeight& fw : out.fold.weights) known = known || fw.position == p;
                    if (!known) out.fold.weights.push_back({p, w});
                }
            }
        }
    }
    if (options.measure_g1) {
        Result<double> g1 = max_g1_error_degrees(out.network);
        if (!g1) return Error{g1.error().code, "build_garment: " + g1.error().message};
        rep.max_g1_error_degrees = g1.value();
    }
    return out;
}

} // namespace gregfold
