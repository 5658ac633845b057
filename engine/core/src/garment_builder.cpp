#include "gregfold/garment_builder.h"
#include "gregfold/quad_recovery.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <queue>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include <glm/geometric.hpp>

#include "gregfold/evaluate.h"

#include "triangle_matching.h"

namespace gregfold {
namespace {

using dvec3 = glm::dvec3;

struct Face {
    std::vector<std::uint32_t> v;  // welded vertex ids, counter-clockwise (3 or 4)
    std::vector<glm::vec3> n;      // the face's normal at each corner
    std::array<std::uint32_t, 4> src{}; // the mesh index of each corner (paired faces only)
    // The mesh's UV (TEXCOORD_0) at each corner: per face corner, so UV
    // seams survive the weld. Empty when the mesh has none.
    std::vector<glm::vec2> uv;
};

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
    return (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
}

// Bitwise-equal positions hash equal, which the weld and the fold weights'
// lookup rely on; -0 and +0 do not.
std::uint64_t position_hash(const glm::vec3& p) {
    std::uint32_t bits[3];
    std::memcpy(bits, &p, sizeof(bits));
    return (std::uint64_t(bits[0]) * 73856093u) ^ (std::uint64_t(bits[1]) * 19349663u) ^ (std::uint64_t(bits[2]) * 83492791u);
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

// The quad oa, x, ob, y of the triangles (x, y, oa) and (y, x, ob), judged
// unfolded about their shared diagonal x-y, so that the non-planar quad of a
// draped cloth is judged by its shape in the cloth: its quality (lower is
// better; negative when no corner may be there) and the dihedral between
// the two triangles.
struct QuadShape {
    double quality = -1.0;
    double dihedral = 0.0;
};

QuadShape quad_shape(const std::array<dvec3, 4>& p, const dvec3& n1, const dvec3& n2) {
    const dvec3 &oa = p[0], &x = p[1], &ob = p[2], &y = p[3];
    const double corner[4] = {angle_deg(x - oa, y - oa), angle_deg(oa - x, y - x) + angle_deg(ob - x, y - x),
                              angle_deg(y - ob, x - ob), angle_deg(x - y, oa - y) + angle_deg(x - y, ob - y)};
    double worst = 0.0;
    for (double a : corner) {
        if (!(a >= 25.0 && a <= 155.0)) return {};
        worst = std::max(worst, std::abs(a - 90.0));
    }
    const double dihedral = angle_deg(n1, n2);
    if (!(dihedral <= 150.0)) return {}; // folded back onto itself
    return {worst + 0.25 * dihedral, dihedral};
}

constexpr double kSharpDihedral = 60.0; // pairs over it are matched only where no other pairing is perfect

struct EdgeUse {
    std::uint32_t face;
    int local; // edge local from v[local] to v[local + 1]
};

SkinBlend normalized_skin(const glm::uvec4& joints, const glm::vec4& weights) {
    SkinBlend m;
    for (int k = 0; k < 4; ++k) {
        if (std::isfinite(weights[k]) && weights[k] > 0.0f) m.add(joints[k], weights[k]);
    }
    return m;
}

// Joints and weights of another size than the positions leave the garment
// unskinned; they are not an error.
bool has_skin(const TriangleMesh& mesh) {
    return !mesh.joints.empty() && mesh.joints.size() == mesh.positions.size() && mesh.weights.size() == mesh.positions.size();
}

Status check_sizes(const TriangleMesh& mesh) {
    if (mesh.indices.size() % 3 != 0) {
        return Error{ErrorCode::invalid_argument, "build_garment: index count " + std::to_string(mesh.indices.size()) +
                                                      " is not a multiple of 3"};
    }
    if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size()) {
        return Error{ErrorCode::invalid_argument, "build_garment: " + std::to_string(mesh.normals.size()) +
                                                      " normals for " + std::to_string(mesh.positions.size()) + " positions"};
    }
    if (!mesh.uvs.empty() && mesh.uvs.size() != mesh.positions.size()) {
        return Error{ErrorCode::invalid_argument, "build_garment: " + std::to_string(mesh.uvs.size()) + " uvs for " +
                                                      std::to_string(mesh.positions.size()) + " positions"};
    }
    if (mesh.indices.empty()) return Error{ErrorCode::invalid_argument, "build_garment: the mesh has no triangles"};
    if (!mesh.fold.empty() && mesh.fold.size() != mesh.positions.size()) {
        return Error{ErrorCode::invalid_argument, "build_garment: " + std::to_string(mesh.fold.size()) + " fold weights for " +
                                                      std::to_string(mesh.positions.size()) + " positions"};
    }
    return {};
}

// The patch mesh's vertices: the welded positions, then the local split's new ones.
struct Vertices {
    std::vector<glm::vec3> pos;
    std::vector<SkinBlend> skin; // one per vertex when the mesh has a skin, else empty
    std::vector<float> fold;   // one per vertex when the mesh has fold weights, else empty
};

struct Weld {
    Vertices verts;
    std::vector<std::uint32_t> of; // input position -> welded vertex
};

// 1. Bitwise-equal positions become one vertex, with the first one's skin.
Result<Weld> weld_positions(const TriangleMesh& mesh, bool skinned) {
    Weld w;
    w.of.resize(mesh.positions.size());
    std::vector<glm::vec3>& pos = w.verts.pos;
    std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> buckets;
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const glm::vec3& p = mesh.positions[i];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
            return Error{ErrorCode::non_finite, "build_garment: position " + std::to_string(i) + " is not finite"};
        }
        const std::uint64_t h = position_hash(p);
        std::uint32_t id = std::uint32_t(pos.size());
        for (std::uint32_t cand : buckets[h]) {
            if (pos[cand] == p) id = cand;
        }
        if (id == pos.size()) {
            buckets[h].push_back(id);
            pos.push_back(p);
            if (skinned) w.verts.skin.push_back(normalized_skin(mesh.joints[i], mesh.weights[i]));
        }
        w.of[i] = id;
    }
    return w;
}

std::string triangle_name(const TriangleMesh& mesh, std::size_t t) {
    return "triangle " + std::to_string(t) + " (indices " + std::to_string(mesh.indices[3 * t]) + ", " + std::to_string(mesh.indices[3 * t + 1]) +
           ", " + std::to_string(mesh.indices[3 * t + 2]) + ")";
}

// The triangles on the welded vertices; degenerate ones are errors.
Result<std::vector<Face>> welded_triangles(const TriangleMesh& mesh, const Weld& weld) {
    const std::vector<glm::vec3>& pos = weld.verts.pos;
    std::vector<Face> tris(mesh.indices.size() / 3);
    for (std::size_t t = 0; t < tris.size(); ++t) {
        Face& f = tris[t];
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t i = mesh.indices[3 * t + std::size_t(k)];
            if (i >= mesh.positions.size()) {
                return Error{ErrorCode::invalid_argument, "build_garment: triangle " + std::to_string(t) + " index " +
                                                              std::to_string(i) + " is out of range (" +
                                                              std::to_string(mesh.positions.size()) + " positions)"};
            }
            f.v.push_back(weld.of[i]);
        }
        const glm::vec3 e1 = pos[f.v[1]] - pos[f.v[0]], e2 = pos[f.v[2]] - pos[f.v[0]];
        const float area2 = glm::length(glm::cross(e1, e2));
        if (f.v[0] == f.v[1] || f.v[1] == f.v[2] || f.v[0] == f.v[2] ||
            !(area2 > 1e-12f * std::max(glm::dot(e1, e1), glm::dot(e2, e2)))) {
            return Error{ErrorCode::degenerate, "build_garment: " + triangle_name(mesh, t) + " is degenerate"};
        }
    }
    return tris;
}

// The triangles kept after dropping repeats, and the input triangle each one is.
struct KeptTriangles {
    std::vector<Face> tris;
    std::vector<std::size_t> source;
};

// A triangle's welded vertices from the smallest on, keeping the winding:
// two triangles on the same vertices have the same key in the same winding.
std::array<std::uint32_t, 3> rotated(const Face& f) {
    const std::size_t k = std::size_t(std::min_element(f.v.begin(), f.v.end()) - f.v.begin());
    return {f.v[k], f.v[(k + 1) % 3], f.v[(k + 2) % 3]};
}

struct TripleHash {
    std::size_t operator()(const std::array<std::uint32_t, 3>& v) const {
        return std::size_t((std::uint64_t(v[0]) * 73856093u) ^ (std::uint64_t(v[1]) * 19349663u) ^ (std::uint64_t(v[2]) * 83492791u));
    }
};

// 1b. A triangle on the same three welded vertices as an earlier one (in
// the same winding a duplicate, in the opposite the back of a two-sided
// copy) would make all three edges non-manifold and fold its patches back
// 180 degrees onto the first: it is dropped, with a warning in the report.
KeptTriangles drop_repeated_triangles(std::vector<Face> tris, const TriangleMesh& mesh, GarmentBuildReport& rep) {
    constexpr std::size_t kListed = 20; // warnings named one by one; the rest are counted
    KeptTriangles out;
    std::unordered_map<std::array<std::uint32_t, 3>, std::size_t, TripleHash> first; // sorted vertices -> kept triangle
    for (std::size_t t = 0; t < tris.size(); ++t) {
        const std::array<std::uint32_t, 3> key = rotated(tris[t]);
        std::array<std::uint32_t, 3> sorted = key;
        std::sort(sorted.begin(), sorted.end());
        const auto [it, inserted] = first.emplace(sorted, out.tris.size());
        if (inserted) {
            out.tris.push_back(std::move(tris[t]));
            out.source.push_back(t);
            continue;
        }
        const bool same_winding = rotated(out.tris[it->second]) == key;
        if (++rep.duplicate_triangles <= kListed) {
            rep.warnings.push_back("build_garment: " + triangle_name(mesh, t) + (same_winding ? " repeats " : " is the opposite side of ") +
                                   triangle_name(mesh, out.source[it->second]) + (same_winding ? "" : " (a two-sided copy)") + "; dropped");
        }
    }
    if (rep.duplicate_triangles > kListed) {
        rep.warnings.push_back("build_garment: " + std::to_string(rep.duplicate_triangles - kListed) + " more repeated triangles dropped");
    }
    return out;
}

// Without NORMAL, the area-weighted vertex normals (no split normals, no creases).
std::vector<glm::vec3> area_normals(const std::vector<Face>& tris, const std::vector<glm::vec3>& pos) {
    std::vector<glm::vec3> area_normal(pos.size(), glm::vec3(0.0f));
    for (const Face& f : tris) {
        const glm::vec3 c = glm::cross(pos[f.v[1]] - pos[f.v[0]], pos[f.v[2]] - pos[f.v[0]]);
        for (std::uint32_t v : f.v) area_normal[v] += c;
    }
    for (glm::vec3& n : area_normal) n = glm::normalize(n);
    return area_normal;
}

// A given normal that cannot be normalised falls back to the face's normal.
void add_corner_normals(std::vector<Face>& tris, const std::vector<std::size_t>& source, const TriangleMesh& mesh,
                        const std::vector<glm::vec3>& pos) {
    const bool has_normals = !mesh.normals.empty();
    const std::vector<glm::vec3> area_normal = has_normals ? std::vector<glm::vec3>() : area_normals(tris, pos);
    for (std::size_t t = 0; t < tris.size(); ++t) {
        Face& f = tris[t];
        const glm::vec3 fn = face_normal(pos, f.v);
        for (int k = 0; k < 3; ++k) {
            glm::vec3 n = has_normals ? fn : area_normal[f.v[std::size_t(k)]];
            if (has_normals) {
                const glm::vec3 given = mesh.normals[mesh.indices[3 * source[t] + std::size_t(k)]];
                const float l = glm::length(given);
                if (std::isfinite(l) && l > 0.0f) n = given / l;
            }
            f.n.push_back(n);
        }
    }
}

struct Candidate {
    double quality;
    std::uint32_t t1, t2;
    int k1, k2;
    bool sharp;
};

// Every pair of triangles that makes an acceptable quad, best quality first.
std::vector<Candidate> quad_candidates(const std::vector<Face>& tris, const std::vector<glm::vec3>& pos) {
    std::unordered_map<std::uint64_t, std::vector<EdgeUse>> tri_edges;
    for (std::uint32_t t = 0; t < tris.size(); ++t) {
        for (int k = 0; k < 3; ++k) tri_edges[edge_key(tris[t].v[k], tris[t].v[(k + 1) % 3])].push_back({t, k});
    }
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
        const QuadShape shape = quad_shape(q, dvec3(face_normal(pos, a.v)), dvec3(face_normal(pos, b.v)));
        if (shape.quality >= 0.0) {
            candidates.push_back({shape.quality, uses[0].face, uses[1].face, ka, kb, shape.dihedral > kSharpDihedral});
        }
    }
    std::sort(candidates.begin(), candidates.end(), [](const Candidate& l, const Candidate& r) {
        return l.quality != r.quality ? l.quality < r.quality : std::pair(l.t1, l.t2) < std::pair(r.t1, r.t2);
    });
    return candidates;
}

struct Pairing {
    std::vector<Face> quads;
    std::vector<Face> leftovers; // the triangles no quad took, in input order
    std::size_t sharp_quads = 0;
};

// 2. A maximum matching (best-first, then augmenting paths), over smooth
// pairs first and sharp ones only for the triangles those leave over.
Pairing pair_triangles(const std::vector<Face>& tris, const std::vector<glm::vec3>& pos) {
    Pairing out;
    const std::vector<Candidate> candidates = quad_candidates(tris, pos);
    std::vector<detail::MatchCandidate> graph(candidates.size());
    for (std::size_t i = 0; i < candidates.size(); ++i) graph[i] = {candidates[i].t1, candidates[i].t2, candidates[i].sharp ? 1 : 0};
    const std::vector<std::int32_t> mate = detail::maximum_matching(tris.size(), graph, 2);
    for (std::uint32_t t = 0; t < tris.size(); ++t) {
        if (mate[t] < 0) {
            out.leftovers.push_back(tris[t]);
            continue;
        }
        const Candidate& c = candidates[std::size_t(mate[t])];
        if (c.t1 != t) continue; // the quad is made once, at its first triangle
        const Face &a = tris[c.t1], &b = tris[c.t2];
        const std::size_t ka = std::size_t(c.k1), kb = std::size_t(c.k2);
        Face q;
        q.v = {a.v[(ka + 2) % 3], a.v[ka], b.v[(kb + 2) % 3], a.v[(ka + 1) % 3]};
        q.n = {a.n[(ka + 2) % 3], a.n[ka], b.n[(kb + 2) % 3], a.n[(ka + 1) % 3]};
        q.src = {a.src[(ka + 2) % 3], a.src[ka], b.src[(kb + 2) % 3], a.src[(ka + 1) % 3]};
        out.sharp_quads += c.sharp;
        out.quads.push_back(std::move(q));
    }
    return out;
}

// Without NORMAL, the vertex normals of the recovered faces by Max's
// weights (docs/gltf.md#welding, (max-normal)): each face corner adds
// e1 x e2 / (|e1|^2 |e2|^2) of its two edges. Exact where a vertex and its
// edge neighbours lie on a sphere, and, unlike the area-weighted normals of
// the triangles, blind to which diagonal each quad was cut along (those tilt
// a tube's normals by up to 2.5 degrees, the cel-shaded fluting).
void set_face_normals(Pairing& paired, const std::vector<glm::vec3>& pos) {
    std::vector<dvec3> sum(pos.size(), dvec3(0.0));
    auto corners = [&](auto&& visit) {
        for (std::vector<Face>* list : {&paired.quads, &paired.leftovers}) {
            for (Face& f : *list) {
                const std::size_t n = f.v.size();
                for (std::size_t i = 0; i < n; ++i) visit(f, i, n);
            }
        }
    };
    corners([&](const Face& f, std::size_t i, std::size_t n) {
        const dvec3 p(pos[f.v[i]]), e1 = dvec3(pos[f.v[(i + 1) % n]]) - p, e2 = dvec3(pos[f.v[(i + n - 1) % n]]) - p;
        sum[f.v[i]] += glm::cross(e1, e2) / (glm::dot(e1, e1) * glm::dot(e2, e2));
    });
    corners([&](Face& f, std::size_t i, std::size_t) {
        const double l = glm::length(sum[f.v[i]]);
        if (l > 0.0) f.n[i] = glm::vec3(sum[f.v[i]] / l);
    });
}

enum class Kind { interior, boundary, crease, non_manifold };

struct QuadEdge {
    std::vector<EdgeUse> uses;
    Kind kind = Kind::interior;
};

using EdgeMap = std::unordered_map<std::uint64_t, QuadEdge>;

Kind edge_kind(const std::vector<Face>& faces, const std::vector<EdgeUse>& uses) {
    if (uses.size() == 1) return Kind::boundary;
    if (uses.size() > 2) return Kind::non_manifold;
    const Face &a = faces[uses[0].face], &b = faces[uses[1].face];
    const std::size_t ka = std::size_t(uses[0].local), kb = std::size_t(uses[1].local);
    const std::uint32_t a0 = a.v[ka];
    // b's normals at the same two vertices, whichever way b runs the edge.
    const std::size_t na = a.v.size(), nb = b.v.size();
    const glm::vec3 bn_at_a0 = b.v[kb] == a0 ? b.n[kb] : b.n[(kb + 1) % nb];
    const glm::vec3 bn_at_a1 = b.v[kb] == a0 ? b.n[(kb + 1) % nb] : b.n[kb];
    if (!same_normal(a.n[ka], bn_at_a0) || !same_normal(a.n[(ka + 1) % na], bn_at_a1)) return Kind::crease;
    return Kind::interior;
}

// The edges of the quad mesh, the faces that use them and what they are.
EdgeMap classify_edges(const std::vector<Face>& faces) {
    EdgeMap edges;
    for (std::uint32_t f = 0; f < faces.size(); ++f) {
        const std::size_t n = faces[f].v.size();
        for (std::size_t k = 0; k < n; ++k) {
            edges[edge_key(faces[f].v[k], faces[f].v[(k + 1) % n])].uses.push_back({f, int(k)});
        }
    }
    for (auto& [key, e] : edges) e.kind = edge_kind(faces, e.uses);
    return edges;
}

void count_edges(const EdgeMap& edges, GarmentBuildReport& rep) {
    for (const auto& [key, e] : edges) {
        rep.boundary_edges += e.kind == Kind::boundary;
        rep.crease_edges += e.kind == Kind::crease;
        rep.non_manifold_edges += e.kind == Kind::non_manifold;
    }
}

struct VertexFrames {
    std::vector<glm::vec3> normal; // the smooth normal: the mean of the vertex's corner normals
    std::vector<std::vector<std::uint32_t>> boundary_neighbours;
    std::vector<std::uint32_t> corners; // how many face corners the vertex is
};

VertexFrames vertex_frames(const std::vector<Face>& faces, const EdgeMap& edges, std::size_t vertex_count) {
    VertexFrames out;
    out.normal.assign(vertex_count, glm::vec3(0.0f));
    out.boundary_neighbours.resize(vertex_count);
    out.corners.assign(vertex_count, 0u);
    for (const Face& f : faces) {
        for (std::size_t i = 0; i < f.v.size(); ++i) {
            out.normal[f.v[i]] += f.n[i];
            ++out.corners[f.v[i]];
        }
    }
    for (const auto& [key, e] : edges) {
        if (e.kind != Kind::boundary) continue;
        const std::uint32_t a = std::uint32_t(key >> 32), b = std::uint32_t(key & 0xffffffffu);
        out.boundary_neighbours[a].push_back(b);
        out.boundary_neighbours[b].push_back(a);
    }
    for (glm::vec3& n : out.normal) {
        const float l = glm::length(n);
        n = l > 0.0f ? n / l : glm::vec3(0.0f, 0.0f, 1.0f);
    }
    return out;
}

// What placing the edge points reads.
struct QuadMesh {
    const std::vector<glm::vec3>& pos;
    const std::vector<Face>& faces;
    const EdgeMap& edges;
    const VertexFrames& frames;
};

// Both sides' planes hold the crease's tangent: their intersection.
glm::vec3 crease_tangent(const QuadMesh& m, const Face& f, const QuadEdge& e, std::uint32_t a, const glm::vec3& n,
                         const glm::vec3& d) {
    const Face& other = m.faces[e.uses[0].face].v == f.v ? m.faces[e.uses[1].face] : m.faces[e.uses[0].face];
    glm::vec3 n_other = n;
    for (std::size_t k = 0; k < other.v.size(); ++k) {
        if (other.v[k] == a) n_other = other.n[k];
    }
    // Order the pair so both faces compute the same direction.
    const glm::vec3 c = glm::cross(n, n_other);
    glm::vec3 t = glm::length(c) > 1e-6f ? glm::normalize(c) : glm::normalize(d);
    if (glm::dot(t, d) < 0.0f) t = -t;
    return t;
}

// Smooth along the boundary: the two boundary tangents are opposite.
glm::vec3 boundary_tangent(const QuadMesh& m, std::uint32_t a, std::uint32_t b, const glm::vec3& n, const glm::vec3& d) {
    const std::vector<std::uint32_t>& nb = m.frames.boundary_neighbours[a];
    const std::uint32_t b0 = std::min(nb[0], nb[1]), b1 = std::max(nb[0], nb[1]);
    glm::vec3 along = m.pos[b1] - m.pos[b0];
    along -= glm::dot(along, n) * n;
    glm::vec3 t = glm::length(along) > 0.0f ? glm::normalize(along) : glm::normalize(d);
    if (b == b0) t = -t;
    return t;
}

// The distance of an edge point from its vertex: the handle of the cubic
// nearest the circular arc that leaves the vertex along `t` and reaches the
// edge's far end, |d| / (3 cos^2(alpha / 2)) with alpha the angle between the
// chord and `t` (docs/gltf.md#edge-points, (arc-handle)); a third of the chord
// on a straight edge. The angle is capped at 45 degrees (a quarter circle):
// at 60 the tight folds of tests/data/folded_grid.gltf showed 6 cusps, not 3.
float handle_length(const glm::vec3& d, const glm::vec3& t) {
    const float len = glm::length(d);
    if (!(len > 0.0f)) return 0.0f;
    const float cos_alpha = std::clamp(glm::dot(d, t) / len, 0.70710678f, 1.0f);
    return len / (1.5f * (1.0f + cos_alpha)); // 3 cos^2(alpha/2) = 1.5 (1 + cos alpha)
}

// 3. Along the edge v[i] -> v[j] by handle_length, in the tangent plane of
//    the face's side of the vertex; computed per directed edge so that both
//    faces of an edge get bitwise the same point.
glm::vec3 edge_point(const QuadMesh& m, const Face& f, std::size_t i, std::size_t j) {
    const std::uint32_t a = f.v[i], b = f.v[j];
    const glm::vec3 pa = m.pos[a], d = m.pos[b] - pa;
    const QuadEdge& e = m.edges.at(edge_key(a, b));
    const bool crease_vertex = !same_normal(f.n[i], m.frames.normal[a]);
    const glm::vec3 n = crease_vertex ? f.n[i] : m.frames.normal[a];
    glm::vec3 t;
    if (e.kind == Kind::crease) {
        t = crease_tangent(m, f, e, a, n, d);
    } else if (e.kind == Kind::boundary && m.frames.boundary_neighbours[a].size() == 2 && m.frames.corners[a] > 1) {
        t = boundary_tangent(m, a, b, n, d);
    } else {
        // Also a corner of one face (docs/gltf.md#open-boundaries): the boundary rule would turn its two edges'
        // tangents 180 degrees apart, a degenerate corner that folded two of tests/data/folded_grid.gltf's corner patches over.
        t = d - glm::dot(d, n) * n;
        t = glm::length(t) > 0.0f ? glm::normalize(t) : glm::normalize(d);
    }
    return pa + handle_length(d, t) * t;
}

// The interior points of the bicubic Coons patch of the four boundary curves
// (docs/gltf.md#edge-points, (coons-interior)), both twins equal: exact on a
// cylinder, as the parallelogram rule is, and bulging with the boundary on a
// doubly curved surface where the parallelogram rule leaves the interior flat.
// Shared edges get their twins from connect_all; open and crease edges keep these.
void set_coons_interior(Patch& p) {
    auto b = [&](int i, int j) { return glm::vec3(p.at(i, j)); };
    for (int cj = 0; cj < 2; ++cj) {
        for (int ci = 0; ci < 2; ++ci) {
            // Corner (ci, cj) in the patch's local frame: index r(i) runs from that corner inwards.
            auto at = [&](int i, int j) { return b(ci ? 3 - i : i, cj ? 3 - j : j); };
            const glm::vec3 q = (-4.0f * at(0, 0) + 6.0f * (at(0, 1) + at(1, 0)) - 2.0f * (at(0, 3) + at(3, 0)) +
                                 3.0f * (at(3, 1) + at(1, 3)) - at(3, 3)) / 9.0f;
            const int i = ci ? 2 : 1, j = cj ? 2 : 1;
            p.at(i, j, 0) = q;
            p.at(i, j, 1) = q;
        }
    }
}

Patch make_patch(const QuadMesh& m, const Face& f) {
    Patch p;
    p.at(0, 0) = m.pos[f.v[0]];
    p.at(3, 0) = m.pos[f.v[1]];
    p.at(3, 3) = m.pos[f.v[2]];
    p.at(0, 3) = m.pos[f.v[3]];
    p.at(1, 0) = edge_point(m, f, 0, 1);
    p.at(2, 0) = edge_point(m, f, 1, 0);
    p.at(3, 1) = edge_point(m, f, 1, 2);
    p.at(3, 2) = edge_point(m, f, 2, 1);
    p.at(2, 3) = edge_point(m, f, 2, 3);
    p.at(1, 3) = edge_point(m, f, 3, 2);
    p.at(0, 2) = edge_point(m, f, 3, 0);
    p.at(0, 1) = edge_point(m, f, 0, 3);
    set_coons_interior(p);
    return p;
}

std::vector<Patch> make_patches(const QuadMesh& m) {
    std::vector<Patch> patches(m.faces.size());
    for (std::size_t fi = 0; fi < m.faces.size(); ++fi) patches[fi] = make_patch(m, m.faces[fi]);
    return patches;
}

// 2b. Which edges are split where triangles are left over (docs/gltf.md#local-split):
// every edge of a leftover triangle (it becomes 3 quads), then, so that no
// quad keeps an odd number of split edges (a T-junction no quad can close),
// strips of quads from each such quad to the nearest other one or to an open
// boundary, each strip's crossed edges toggled (a T-join of the odd quads,
// paired greedily by shortest paths). A strip goes straight through a quad
// (two quads) for 1 and turns (three quads round a new centre) for 9 plus 3
// per unit of the quad's aspect ratio over 1: the turned quads' 45 and 135
// degree corners put the interpolated normal up to 4.7 degrees off on a
// sphere where straight strips keep it within 0.07, so strips turn only
// where going straight is much longer, and least in long thin quads.
// Empty when some quad cannot be paired: the caller then splits every edge.
class SplitEdges {
public:
    SplitEdges(const std::vector<Face>& faces, std::size_t quad_count, const EdgeMap& edges, const std::vector<glm::vec3>& pos)
        : faces_(faces), quads_(quad_count), edges_(edges), turn_(quad_count), from_(4 * quad_count),
          stamp_of_(4 * quad_count, 0) {
        for (std::size_t f = 0; f < quads_; ++f) {
            const Face& q = faces[f];
            auto len = [&](std::size_t k) { return glm::length(pos[q.v[(k + 1) % 4]] - pos[q.v[k]]); };
            const float a = len(0) + len(2), b = len(1) + len(3);
            const float aspect = std::min(a, b) > 0.0f ? std::max(a, b) / std::min(a, b) : 100.0f;
            turn_[f] = 8.0f + 3.0f * (std::min(aspect, 100.0f) - 1.0f);
        }
    }

    std::unordered_set<std::uint64_t> find() {
        for (std::size_t f = quads_; f < faces_.size(); ++f) {
            for (std::size_t k = 0; k < 3; ++k) marked_.insert(key(f, k));
        }
        odd_.assign(quads_, 0);
        for (std::size_t f = 0; f < quads_; ++f) {
            for (std::size_t k = 0; k < 4; ++k) odd_[f] ^= int(marked_.count(key(f, k)));
        }
        for (std::uint32_t f = 0; f < quads_; ++f) {
            if (odd_[f] && !close(f)) return {};
        }
        return std::move(marked_);
    }

private:
    static constexpr std::uint32_t kStart = ~0u;
    struct Step {
        float cost;
        std::uint32_t state;    // quad * 4 + the edge the strip entered it by
        std::uint32_t from;     // the state before, or kStart
        std::uint64_t boundary; // != 0: the strip ends through this open edge of `from`'s quad
        bool end;               // `state`'s quad is the odd quad that ends the strip
        bool operator>(const Step& o) const { return cost > o.cost; }
    };

    std::uint64_t key(std::size_t f, std::size_t k) const {
        const Face& face = faces_[f];
        return edge_key(face.v[k], face.v[(k + 1) % face.v.size()]);
    }
    void toggle(std::uint64_t k) {
        if (!marked_.erase(k)) marked_.insert(k);
    }
    // The extra cost of a strip crossing quad f by edges k1 and k2 (k1 < 0:
    // it starts or ends in f, turning against f's one split edge, if any).
    float turn(std::uint32_t f, int k1, int k2) const {
        if (k1 < 0) {
            int marks = 0, mark = 0;
            for (int k = 0; k < 4; ++k) {
                if (marked_.count(key(f, std::size_t(k)))) ++marks, mark = k;
            }
            k1 = marks == 1 ? mark : k2;
        }
        return (k1 - k2 + 4) % 2 ? turn_[f] : 0.0f;
    }
    // Where a strip in quad f (entered by `in`, or starting there) goes next.
    void expand(std::uint32_t f, int in, std::uint32_t state, float cost, std::uint32_t origin,
                std::priority_queue<Step, std::vector<Step>, std::greater<Step>>& queue) const {
        for (int k = 0; k < 4; ++k) {
            if (k == in) continue;
            const float c = cost + 1.0f + turn(f, in, k);
            const std::uint64_t e = key(f, std::size_t(k));
            const QuadEdge& qe = edges_.at(e);
            if (qe.kind == Kind::boundary) {
                queue.push({c, state, state, e, false});
                continue;
            }
            if (qe.uses.size() != 2) continue;
            const EdgeUse& other = qe.uses[0].face == f ? qe.uses[1] : qe.uses[0];
            if (other.face >= quads_ || other.face == origin) continue; // triangles' edges stay split
            const std::uint32_t next = 4 * other.face + std::uint32_t(other.local);
            if (stamp_of_[next] == stamp_) continue;
            if (odd_[other.face]) queue.push({c + turn(other.face, -1, other.local), next, state, 0, true});
            queue.push({c, next, state, 0, false});
        }
    }
    // The cheapest strip from odd quad `from` to another odd quad or an open
    // boundary: its edges toggled, both ends made even. False when there is none.
    bool close(std::uint32_t from) {
        ++stamp_;
        std::priority_queue<Step, std::vector<Step>, std::greater<Step>> queue;
        expand(from, -1, kStart, 0.0f, from, queue);
        while (!queue.empty()) {
            const Step s = queue.top();
            queue.pop();
            if (s.end || s.boundary != 0) {
                finish(s);
                odd_[from] = 0;
                return true;
            }
            if (stamp_of_[s.state] == stamp_) continue;
            stamp_of_[s.state] = stamp_;
            from_[s.state] = s.from;
            expand(s.state / 4, int(s.state % 4), s.state, s.cost, from, queue);
        }
        return false;
    }
    void finish(const Step& s) {
        if (s.boundary != 0) {
            toggle(s.boundary);
        } else {
            toggle(key(s.state / 4, s.state % 4));
            odd_[s.state / 4] = 0;
        }
        for (std::uint32_t p = s.from; p != kStart; p = from_[p]) toggle(key(p / 4, p % 4));
    }

    const std::vector<Face>& faces_;
    std::size_t quads_;
    const EdgeMap& edges_;
    std::vector<float> turn_;
    std::vector<std::uint32_t> from_;
    std::vector<std::uint32_t> stamp_of_;
    std::uint32_t stamp_ = 0;
    std::unordered_set<std::uint64_t> marked_;
    std::vector<int> odd_;
};

// The new vertices of a local split, on the surface the unsplit faces would
// make (docs/gltf.md#local-split): an edge's midpoint on its boundary cubic, a
// quad's centre on its patch, a triangle's centre on the cubic triangle of
// its edge points; their skins and fold weights interpolated (a fold weight
// only between painted vertices, so a seam one vertex wide stays one).
class Refiner {
public:
    Refiner(const QuadMesh& coarse, Vertices& verts) : m_(coarse), verts_(verts) {}

    // The midpoint of face f's edge from corner i, and f's normal there.
    std::pair<std::uint32_t, glm::vec3> mid(const Face& f, std::size_t i) {
        const std::size_t j = (i + 1) % f.v.size();
        const bool lo_first = f.v[i] < f.v[j];
        const std::size_t lo = lo_first ? i : j, hi = lo_first ? j : i;
        const std::uint32_t a = f.v[lo], b = f.v[hi];
        const glm::vec3 p1 = edge_point(m_, f, lo, hi), p2 = edge_point(m_, f, hi, lo);
        glm::vec3 tangent = m_.pos[b] + p2 - p1 - m_.pos[a];
        tangent = glm::length(tangent) > 0.0f ? glm::normalize(tangent) : tangent;
        glm::vec3 n = f.n[lo] + f.n[hi];
        n -= glm::dot(n, tangent) * tangent;
        n = glm::length(n) > 0.0f ? glm::normalize(n) : f.n[lo];
        const auto [it, added] = midpoint_.emplace(edge_key(a, b), std::uint32_t(verts_.pos.size()));
        if (added) {
            add_vertex(0.125f * (m_.pos[a] + 3.0f * (p1 + p2) + m_.pos[b]), {a, b}, {0.5f, 0.5f});
        }
        return {it->second, n};
    }

    // The centre of a quad (its patch at (1/2, 1/2)) or a triangle, and the normal there.
    std::pair<std::uint32_t, glm::vec3> centre(const Face& f) {
        const std::uint32_t id = std::uint32_t(verts_.pos.size());
        if (f.v.size() == 4) {
            const SurfacePoint s = evaluate(make_patch(m_, f), 0.5f, 0.5f);
            add_vertex(s.position, {f.v[0], f.v[1], f.v[2], f.v[3]}, {0.25f, 0.25f, 0.25f, 0.25f});
            return {id, s.normal};
        }
        // The cubic triangle of the six edge points (docs/gltf.md#local-split, (triangle-centre)).
        glm::vec3 corners(0.0f), edge(0.0f), n(0.0f);
        for (std::size_t i = 0; i < 3; ++i) {
            corners += m_.pos[f.v[i]];
            edge += edge_point(m_, f, i, (i + 1) % 3) + edge_point(m_, f, (i + 1) % 3, i);
            n += f.n[i];
        }
        const glm::vec3 b111 = 0.25f * edge - corners / 6.0f; // E + (E - V) / 2 with E = edge / 6, V = corners / 3
        const float third = 1.0f / 3.0f;
        add_vertex((corners + 3.0f * edge + 6.0f * b111) / 27.0f, {f.v[0], f.v[1], f.v[2]}, {third, third, third});
        return {id, glm::normalize(n)};
    }

private:
    void add_vertex(const glm::vec3& p, std::initializer_list<std::uint32_t> from, std::initializer_list<float> share) {
        verts_.pos.push_back(p);
        if (!verts_.skin.empty()) {
            SkinBlend mix;
            auto w = share.begin();
            for (std::uint32_t v : from) mix.add(verts_.skin[v], *w++);
            verts_.skin.push_back(mix);
        }
        if (!verts_.fold.empty()) {
            float fold = 0.0f;
            bool painted = true;
            auto w = share.begin();
            for (std::uint32_t v : from) {
                painted = painted && verts_.fold[v] > 0.0f;
                fold += *w++ * verts_.fold[v];
            }
            verts_.fold.push_back(painted ? fold : 0.0f);
        }
    }

    const QuadMesh& m_;
    Vertices& verts_;
    std::unordered_map<std::uint64_t, std::uint32_t> midpoint_;
};

Face quad_face(std::array<std::pair<std::uint32_t, glm::vec3>, 4> c) {
    Face q;
    for (const auto& [v, n] : c) {
        q.v.push_back(v);
        q.n.push_back(n);
    }
    return q;
}

// One face by its split edges: kept (none), two quads (two opposite), three
// around a new centre (two adjacent, turning the strip), n around the centre
// (all).
void split_face(const Face& f, const std::unordered_set<std::uint64_t>& marked, Refiner& r, std::vector<Face>& out) {
    const std::size_t n = f.v.size();
    std::array<bool, 4> cut{};
    int cuts = 0;
    for (std::size_t k = 0; k < n; ++k) cuts += (cut[k] = marked.count(edge_key(f.v[k], f.v[(k + 1) % n])) > 0);
    auto corner = [&](std::size_t k) { return std::pair(f.v[k % n], f.n[k % n]); };
    // The pieces' UVs: a corner keeps its own, a new vertex takes the mean
    // of this face's corners it lies between (this face's: a seam stays one).
    const bool has_uv = !f.uv.empty();
    std::vector<std::pair<std::uint32_t, glm::vec2>> uv_of;
    glm::vec2 mean_uv(0.0f);
    for (std::size_t k = 0; k < n && has_uv; ++k) {
        uv_of.emplace_back(f.v[k], f.uv[k]);
        mean_uv += f.uv[k] / float(n);
    }
    auto mid = [&](std::size_t k) {
        const auto m = r.mid(f, k);
        if (has_uv) uv_of.emplace_back(m.first, 0.5f * (f.uv[k % n] + f.uv[(k + 1) % n]));
        return m;
    };
    auto centre = [&] {
        const auto c = r.centre(f);
        if (has_uv) uv_of.emplace_back(c.first, mean_uv);
        return c;
    };
    const std::size_t first_piece = out.size();
    if (cuts == 0) {
        out.push_back(f);
    } else if (cuts == 2 && cut[0] == cut[2]) {
        const std::size_t k = cut[0] ? 0 : 1; // the cut edges are k and k + 2
        const auto m0 = mid(k), m2 = mid(k + 2);
        out.push_back(quad_face({corner(k), m0, m2, corner(k + 3)}));
        out.push_back(quad_face({m0, corner(k + 1), corner(k + 2), m2}));
    } else if (cuts == 2) {
        const std::size_t k = cut[0] && cut[1] ? 0 : (cut[1] && cut[2] ? 1 : (cut[2] && cut[3] ? 2 : 3)); // cut: k, k + 1
        const auto m1 = mid(k), m2 = mid((k + 1) % 4), x = centre();
        out.push_back(quad_face({m1, corner(k + 1), m2, x}));
        out.push_back(quad_face({x, m2, corner(k + 2), corner(k + 3)}));
        out.push_back(quad_face({corner(k), m1, x, corner(k + 3)}));
    } else {
        const auto c = centre();
        for (std::size_t i = 0; i < n; ++i) {
            out.push_back(quad_face({corner(i), mid(i), c, mid((i + n - 1) % n)}));
        }
    }
    for (std::size_t q = first_piece; q < out.size() && has_uv; ++q) {
        out[q].uv.clear();
        for (std::uint32_t v : out[q].v) {
            const auto it = std::find_if(uv_of.begin(), uv_of.end(), [v](const auto& e) { return e.first == v; });
            out[q].uv.push_back(it != uv_of.end() ? it->second : mean_uv);
        }
    }
}

// The quads of the patch mesh: the paired quads as they are when every
// triangle paired up, else the triangles and the strips of SplitEdges split
// (every face, if some T-junction cannot be closed).
std::vector<Face> all_quads(Pairing paired, Vertices& verts, GarmentBuildReport& rep) {
    rep.quads_paired = paired.quads.size();
    if (paired.leftovers.empty()) return std::move(paired.quads);
    rep.triangles_split = paired.leftovers.size();
    std::vector<Face> faces = std::move(paired.quads);
    for (Face& l : paired.leftovers) faces.push_back(std::move(l));
    const EdgeMap edges = classify_edges(faces);
    const VertexFrames frames = vertex_frames(faces, edges, verts.pos.size());
    const QuadMesh coarse{verts.pos, faces, edges, frames};
    std::unordered_set<std::uint64_t> marked = SplitEdges(faces, rep.quads_paired, edges, verts.pos).find();
    if (marked.empty()) {
        for (const auto& [key, e] : edges) marked.insert(key);
    }
    Refiner refiner(coarse, verts);
    std::vector<Face> split;
    for (std::size_t f = 0; f < faces.size(); ++f) {
        const std::size_t before = split.size();
        split_face(faces[f], marked, refiner, split);
        rep.quads_subdivided += f < rep.quads_paired && split.size() > before + 1;
    }
    return split;
}

// Each control point's skin: the corners' skins blended bilinearly at the
// point's grid position (twins share their grid position's).
std::vector<PointSkin> control_point_skins(const std::vector<Face>& faces, const std::vector<SkinBlend>& vskin) {
    std::vector<PointSkin> skin(faces.size() * kPatchPoints);
    for (std::size_t fi = 0; fi < faces.size(); ++fi) {
        const Face& f = faces[fi];
        for (int j = 0; j < 4; ++j) {
            for (int i = 0; i < 4; ++i) {
                const float u = float(i) / 3.0f, v = float(j) / 3.0f;
                SkinBlend m;
                m.add(vskin[f.v[0]], (1 - u) * (1 - v));
                m.add(vskin[f.v[1]], u * (1 - v));
                m.add(vskin[f.v[2]], u * v);
                m.add(vskin[f.v[3]], (1 - u) * v);
                const PointSkin ps = m.top4();
                skin[fi * kPatchPoints + std::size_t(point_index(i, j, 0))] = ps;
                skin[fi * kPatchPoints + std::size_t(point_index(i, j, 1))] = ps;
            }
        }
    }
    return skin;
}

// The joined edges: interior, manifold, smooth.
// Quad edge k runs v[k] -> v[k+1]; as a patch edge (and where its
// parameter starts): 0 = v0 (from v0), 1 = u1 (from v1), 2 = v1 (from v3),
// 3 = u0 (from v0).
constexpr Edge kPatchEdge[4] = {Edge::v0, Edge::u1, Edge::v1, Edge::u0};
std::uint32_t param_start(const Face& f, int k) { return k == 2 ? f.v[3] : (k == 3 ? f.v[0] : f.v[std::size_t(k)]); }

std::vector<SharedEdge> joined_edges(const std::vector<Face>& faces, const EdgeMap& edges) {
    std::vector<SharedEdge> joined;
    for (const auto& [key, e] : edges) {
        if (e.kind != Kind::interior) continue;
        const EdgeUse &x = e.uses[0], &y = e.uses[1];
        joined.push_back({x.face, kPatchEdge[x.local], y.face, kPatchEdge[y.local],
                          param_start(faces[x.face], x.local) != param_start(faces[y.face], y.local)});
    }
    std::sort(joined.begin(), joined.end(), [](const SharedEdge& l, const SharedEdge& r) {
        return std::pair(l.a, int(l.ea)) < std::pair(r.a, int(r.ea));
    });
    return joined;
}

// connect_all's vertex pass (docs/g1-connection.md#vertex-planes) moves an
// edge point onto the plane of the corners its joined edges glue together,
// and a crease's two sides are two such groups, so each side's copy of a
// crease point can move by its own rounding: on the wrist rim of
// tests/data/fold_sleeve.gltf 4 of the 32 crease curves came out 1 ulp apart
// (3.7e-9 m). Each crease curve is made one again by taking the first
// face's copy, which moves the other side's joined edges by that ulp only.
void rejoin_creases(const std::vector<Face>& faces, const EdgeMap& edges, std::vector<Patch>& patches) {
    for (const auto& [key, e] : edges) {
        if (e.kind != Kind::crease) continue;
        const EdgeUse &x = e.uses[0], &y = e.uses[1];
        const EdgeIndices from = edge_indices(kPatchEdge[x.local]), to = edge_indices(kPatchEdge[y.local]);
        const bool reversed = param_start(faces[x.face], x.local) != param_start(faces[y.face], y.local);
        for (std::size_t k = 0; k < 4; ++k) {
            patches[y.face].points[std::size_t(to.boundary[reversed ? 3 - k : k])] = patches[x.face].points[std::size_t(from.boundary[k])];
        }
    }
}

// The fold weight at a patch mesh position: its vertex's (a split's new
// vertices have interpolated ones), or 0 where no vertex is there.
class FoldWeights {
public:
    explicit FoldWeights(const Vertices& verts) : pos_(verts.pos), weight_(verts.fold) {
        for (std::uint32_t v = 0; v < pos_.size(); ++v) by_position_.emplace(position_hash(pos_[v]), v);
    }

    float at(const glm::vec3& p) const {
        const auto range = by_position_.equal_range(position_hash(p));
        for (auto it = range.first; it != range.second; ++it) {
            if (pos_[it->second] == p) return weight_[it->second];
        }
        return 0.0f;
    }

private:
    const std::vector<glm::vec3>& pos_;
    const std::vector<float>& weight_;
    std::unordered_multimap<std::uint64_t, std::uint32_t> by_position_;
};

// Per welded vertex, the largest of its positions' fold weights, clamped to
// [0, 1] (non-finite ones count as 0).
std::vector<float> welded_fold_weights(const TriangleMesh& mesh, const std::vector<std::uint32_t>& welded, std::size_t vertex_count) {
    std::vector<float> weight(vertex_count, 0.0f);
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const float w = std::isfinite(mesh.fold[i]) ? std::clamp(mesh.fold[i], 0.0f, 1.0f) : 0.0f;
        weight[welded[i]] = std::max(weight[welded[i]], w);
    }
    return weight;
}

// Each seam vertex once, in the order the seam first reaches it; == decides
// "the same", so -0 and +0 must share a bucket.
class SeamVertices {
public:
    void add(std::vector<FoldWeight>& weights, const glm::vec3& p, float w) {
        std::vector<std::size_t>& bucket = seen_[position_hash(with_positive_zeros(p))];
        for (std::size_t i : bucket) {
            if (weights[i].position == p) return;
        }
        bucket.push_back(weights.size());
        weights.push_back({p, w});
    }

private:
    static glm::vec3 with_positive_zeros(glm::vec3 p) {
        for (int k = 0; k < 3; ++k) {
            if (p[k] == 0.0f) p[k] = 0.0f;
        }
        return p;
    }
    std::unordered_map<std::uint64_t, std::vector<std::size_t>> seen_;
};

// The fold seam the weights mark: every joined edge with both ends painted.
NetworkFoldDesc fold_seam(const Vertices& verts, const PatchNetwork& net) {
    NetworkFoldDesc fold;
    const FoldWeights weight(verts);
    SeamVertices seen;
    for (std::uint32_t e = 0; e < net.edges.size(); ++e) {
        const SharedEdge& se = net.edges[e];
        const EdgeIndices idx = edge_indices(se.ea);
        const glm::vec3 p0 = net.patches[se.a].points[idx.boundary[0]];
        const glm::vec3 p3 = net.patches[se.a].points[idx.boundary[3]];
        const float w0 = weight.at(p0), w3 = weight.at(p3);
        if (w0 > 0.0f && w3 > 0.0f) {
            fold.seam.push_back(e);
            seen.add(fold.weights, p0, w0);
            seen.add(fold.weights, p3, w3);
        }
    }
    return fold;
}

// Every face corner's UV from the mesh index it came from (Face::src).
void set_corner_uvs(const TriangleMesh& mesh, Pairing& paired) {
    for (std::vector<Face>* faces : {&paired.quads, &paired.leftovers}) {
        for (Face& f : *faces) {
            f.uv.clear();
            for (std::size_t k = 0; k < f.v.size(); ++k) f.uv.push_back(mesh.uvs[f.src[k]]);
        }
    }
}

// The patches' corner UVs (gregfold/patch_uv.h: control points 0, 3, 12, 15
// are the face's corners 0, 1, 3, 2, as make_patch places them).
std::vector<PatchUv> patch_uvs(const std::vector<Face>& faces) {
    std::vector<PatchUv> uvs(faces.size());
    for (std::size_t i = 0; i < faces.size(); ++i) {
        const std::vector<glm::vec2>& c = faces[i].uv;
        if (c.size() == 4) uvs[i].corners = {c[0], c[1], c[3], c[2]};
    }
    return uvs;
}

// Steps 1 and 2: the welded vertices and the triangles paired into quads.
struct Paired {
    Weld weld;
    Pairing pairing;
};

Result<Paired> weld_and_pair(const TriangleMesh& mesh, bool skinned, GarmentBuildReport& rep) {
    if (Status s = check_sizes(mesh); !s) return s.error();
    rep.triangles = mesh.indices.size() / 3;
    Result<Weld> welding = weld_positions(mesh, skinned);
    if (!welding) return welding.error();
    Paired out{std::move(welding.value()), {}};
    Result<std::vector<Face>> welded = welded_triangles(mesh, out.weld);
    if (!welded) return welded.error();
    KeptTriangles kept = drop_repeated_triangles(std::move(welded.value()), mesh, rep);
    add_corner_normals(kept.tris, kept.source, mesh, out.weld.verts.pos);
    for (std::size_t t = 0; t < kept.tris.size(); ++t) {
        for (int k = 0; k < 3; ++k) kept.tris[t].src[std::size_t(k)] = mesh.indices[3 * kept.source[t] + std::size_t(k)];
    }
    out.pairing = pair_triangles(kept.tris, out.weld.verts.pos);
    return out;
}

CageFace cage_face(const Face& f) {
    CageFace c;
    c.corners = std::uint8_t(f.v.size());
    for (std::size_t k = 0; k < f.v.size(); ++k) {
        c.v[k] = f.v[k];
        c.normal[k] = f.n[k];
        c.source[k] = f.src[k];
    }
    return c;
}

std::string renamed(std::string message) {
    const std::string from = "build_garment:";
    if (message.rfind(from, 0) == 0) message.replace(0, from.size(), "recover_quads:");
    return message;
}

} // namespace

Result<QuadCage> recover_quads(const TriangleMesh& mesh) {
    GarmentBuildReport rep;
    Result<Paired> paired = weld_and_pair(mesh, false, rep);
    if (!paired) return Error{paired.error().code, renamed(paired.error().message)};
    QuadCage cage;
    cage.positions = std::move(paired.value().weld.verts.pos);
    cage.welded = std::move(paired.value().weld.of);
    const Pairing& p = paired.value().pairing;
    for (const Face& f : p.quads) cage.faces.push_back(cage_face(f));
    for (const Face& f : p.leftovers) cage.faces.push_back(cage_face(f));
    if (has_skin(mesh)) {
        cage.joints.assign(cage.positions.size(), glm::uvec4(0u));
        cage.weights.assign(cage.positions.size(), glm::vec4(0.0f));
        std::vector<bool> seen(cage.positions.size(), false);
        for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
            const std::uint32_t v = cage.welded[i];
            if (seen[v]) continue;
            seen[v] = true;
            cage.joints[v] = mesh.joints[i];
            cage.weights[v] = mesh.weights[i];
        }
    }
    if (!mesh.fold.empty()) {
        cage.fold.assign(cage.positions.size(), 0.0f);
        for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
            const float w = std::isfinite(mesh.fold[i]) ? std::clamp(mesh.fold[i], 0.0f, 1.0f) : 0.0f;
            cage.fold[cage.welded[i]] = std::max(cage.fold[cage.welded[i]], w);
        }
    }
    QuadRecoveryReport& r = cage.report;
    r.triangles = rep.triangles;
    r.duplicate_triangles = rep.duplicate_triangles;
    r.quads = p.quads.size();
    r.sharp_quads = p.sharp_quads;
    r.triangles_left = p.leftovers.size();
    for (std::string& w : rep.warnings) r.warnings.push_back(renamed(std::move(w)));
    return cage;
}

Result<GarmentBuild> build_garment(const TriangleMesh& mesh, const GarmentBuildOptions& options) {
    GarmentBuild out;
    GarmentBuildReport& rep = out.report;
    const bool skinned = has_skin(mesh);
    Result<Paired> paired = weld_and_pair(mesh, skinned, rep);
    if (!paired) return paired.error();
    Weld& weld = paired.value().weld;

    Vertices& verts = weld.verts;
    if (!mesh.uvs.empty()) set_corner_uvs(mesh, paired.value().pairing);
    if (mesh.normals.empty()) set_face_normals(paired.value().pairing, verts.pos);
    if (!mesh.fold.empty()) verts.fold = welded_fold_weights(mesh, weld.of, verts.pos.size());
    const std::vector<Face> faces = all_quads(std::move(paired.value().pairing), verts, rep);
    rep.patches = faces.size();
    const EdgeMap edges = classify_edges(faces);
    count_edges(edges, rep);
    const VertexFrames frames = vertex_frames(faces, edges, verts.pos.size());

    out.network.patches = make_patches({verts.pos, faces, edges, frames});
    if (!mesh.uvs.empty()) out.uvs = patch_uvs(faces);
    if (skinned) out.skin = control_point_skins(faces, verts.skin);
    out.network.edges = joined_edges(faces, edges);

    // 4. G1 across every joined edge.
    Result<ConnectReport> connected = connect_all(out.network);
    if (!connected) return Error{connected.error().code, "build_garment: " + connected.error().message};
    rejoin_creases(faces, edges, out.network.patches);
    if (!mesh.fold.empty()) out.fold = fold_seam(verts, out.network);
    if (options.measure_g1) {
        Result<double> g1 = max_g1_error_degrees(out.network);
        if (!g1) return Error{g1.error().code, "build_garment: " + g1.error().message};
        rep.max_g1_error_degrees = g1.value();
    }
    return out;
}

} // namespace gregfold
