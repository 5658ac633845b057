#include "gregfold/limit_surface.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <unordered_map>
#include <utility>

#include <glm/geometric.hpp>

#if GREGFOLD_HAVE_OPENSUBDIV
#include <opensubdiv/far/patchMap.h>
#include <opensubdiv/far/patchTableFactory.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#endif

namespace gregfold {

#if !GREGFOLD_HAVE_OPENSUBDIV

bool limit_surface_available() { return false; }

Result<LimitCage> limit_cage(const QuadCage&) {
    return Error{ErrorCode::unsupported, "limit_cage: Gregfold was built without OpenSubdiv (GREGFOLD_WITH_OPENSUBDIV)"};
}

Result<GarmentBuild> build_limit_surface(const TriangleMesh&, const LimitSurfaceOptions&) {
    return Error{ErrorCode::unsupported, "build_limit_surface: Gregfold was built without OpenSubdiv (GREGFOLD_WITH_OPENSUBDIV)"};
}

#else

namespace {

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

// OpenSubdiv's primvar interface (Clear, AddWithWeight) over a position,
// summed in double: an end cap's points at a valence-32 pole are sums over
// its whole ring, and summed in float they put the neighbouring caps at the
// turned sphere's pole 1.46e-2 degrees out of G1 (3.3e-3 in double;
// docs/gltf.md#limit-surface).
struct Point {
    glm::dvec3 p{0.0};
    void Clear(void* = nullptr) { p = glm::dvec3(0.0); }
    void AddWithWeight(const Point& s, float w) { p += double(w) * s.p; }
};

// A skin blended by the same stencils as the positions (SkinBlend, with
// the two members OpenSubdiv's primvar refiner calls).
struct Skin : SkinBlend {
    void Clear(void* = nullptr) { n = 0; }
    void AddWithWeight(const Skin& o, float s) { add(o, s); }
};

// A fold weight refined linearly, with the share of unpainted corners: a
// new vertex is painted only where every vertex it comes from is.
struct Fold {
    float w = 0.0f, unpainted = 0.0f;
    void Clear(void* = nullptr) { w = unpainted = 0.0f; }
    void AddWithWeight(const Fold& s, float k) {
        w += k * s.w;
        unpainted += k * s.unpainted;
    }
};

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) { return (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b); }

struct EdgeUse {
    std::uint32_t face = 0;
    int local = 0; // from corner local to local + 1
};
using EdgeTable = std::unordered_map<std::uint64_t, std::vector<EdgeUse>>;

// The faces as OpenSubdiv's descriptor takes them.
struct FlatFaces {
    std::vector<int> counts;
    std::vector<int> indices;
    std::vector<int> first;
    std::uint32_t at(std::uint32_t f, int k) const {
        return std::uint32_t(indices[std::size_t(first[f] + (k % counts[f]))]);
    }
};

FlatFaces flat_faces(const QuadCage& cage) {
    FlatFaces out;
    for (const CageFace& f : cage.faces) {
        out.first.push_back(int(out.indices.size()));
        out.counts.push_back(f.corners);
        for (int k = 0; k < f.corners; ++k) out.indices.push_back(int(f.v[std::size_t(k)]));
    }
    return out;
}

FlatFaces flat_faces(const std::vector<std::array<std::uint32_t, 4>>& quads) {
    FlatFaces out;
    for (const auto& q : quads) {
        out.first.push_back(int(out.indices.size()));
        out.counts.push_back(4);
        for (std::uint32_t v : q) out.indices.push_back(int(v));
    }
    return out;
}

// Every edge's faces; an edge of three or more faces, or two running it the
// same way, is an error: the limit surface needs a manifold, oriented cage.
Result<EdgeTable> edge_table(const FlatFaces& faces, const char* who) {
    EdgeTable edges;
    for (std::uint32_t f = 0; f < faces.counts.size(); ++f) {
        for (int k = 0; k < faces.counts[f]; ++k) edges[edge_key(faces.at(f, k), faces.at(f, k + 1))].push_back({f, k});
    }
    for (const auto& [key, uses] : edges) {
        const std::string name = std::string(who) + ": the cage edge between vertices " + std::to_string(key >> 32) + " and " +
                                 std::to_string(key & 0xffffffffu);
        if (uses.size() > 2) {
            return Error{ErrorCode::invalid_argument, name + " has " + std::to_string(uses.size()) +
                                                          " faces (non-manifold; build_garment leaves such edges unjoined)"};
        }
        if (uses.size() == 2 && faces.at(uses[0].face, uses[0].local) == faces.at(uses[1].face, uses[1].local)) {
            return Error{ErrorCode::invalid_argument, name + " runs the same way in faces " + std::to_string(uses[0].face) + " and " +
                                                          std::to_string(uses[1].face) + " (inconsistent winding)"};
        }
    }
    return edges;
}

bool same_normal(const glm::vec3& a, const glm::vec3& b) { return glm::dot(a, b) > 0.99985f; } // within 1 degree, as build_garment

// Split normals: the edges whose two faces' corner normals differ at either end.
std::vector<std::array<std::uint32_t, 2>> split_normal_creases(const QuadCage& cage, const EdgeTable& edges) {
    std::vector<std::array<std::uint32_t, 2>> creases;
    for (const auto& [key, uses] : edges) {
        if (uses.size() != 2) continue;
        const CageFace &a = cage.faces[uses[0].face], &b = cage.faces[uses[1].face];
        const int ka = uses[0].local, kb = uses[1].local;
        const std::size_t a0 = std::size_t(ka), a1 = std::size_t((ka + 1) % a.corners);
        const std::size_t b0 = std::size_t(kb), b1 = std::size_t((kb + 1) % b.corners);
        // b runs the edge the other way: its end is a's start.
        if (!same_normal(a.normal[a0], b.normal[b1]) || !same_normal(a.normal[a1], b.normal[b0])) {
            creases.push_back({std::uint32_t(key >> 32), std::uint32_t(key & 0xffffffffu)});
        }
    }
    std::sort(creases.begin(), creases.end());
    return creases;
}

std::unique_ptr<Far::TopologyRefiner> make_refiner(std::size_t vertices, const FlatFaces& faces,
                                                   const std::vector<std::array<std::uint32_t, 2>>& creases) {
    std::vector<int> pairs;
    for (const auto& c : creases) pairs.insert(pairs.end(), {int(c[0]), int(c[1])});
    const std::vector<float> sharpness(creases.size(), Sdc::Crease::SHARPNESS_INFINITE);
    Far::TopologyDescriptor d;
    d.numVertices = int(vertices);
    d.numFaces = int(faces.counts.size());
    d.numVertsPerFace = faces.counts.data();
    d.vertIndicesPerFace = faces.indices.data();
    d.numCreases = int(creases.size());
    d.creaseVertexIndexPairs = pairs.data();
    d.creaseWeights = sharpness.data();
    // Open boundaries are the boundary curves' B-splines; a corner of two
    // boundary edges stays where it is (Blender's "Keep Corners"), where
    // the patch is then exact (smooth corners are not: OpenSubdiv's
    // isolation-0 patch there interpolates the corner, off its limit).
    Sdc::Options sdc;
    sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
    using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
    return std::unique_ptr<Far::TopologyRefiner>(Factory::Create(d, Factory::Options(Sdc::SCHEME_CATMARK, sdc)));
}

// The all-quad cage the patches are the faces of, with its skin and fold.
struct Refined {
    LimitCage cage;
    std::vector<Skin> skin; // empty without a skin
    std::vector<float> fold; // empty without fold weights
};

std::vector<Skin> cage_skins(const QuadCage& cage) {
    std::vector<Skin> skin;
    if (cage.joints.empty()) return skin;
    skin.resize(cage.positions.size());
    for (std::size_t v = 0; v < skin.size(); ++v) {
        for (int k = 0; k < 4; ++k) {
            const float w = cage.weights[v][k];
            if (std::isfinite(w) && w > 0.0f) skin[v].add(cage.joints[v][k], w);
        }
    }
    return skin;
}

// One uniform Catmull-Clark step: every face becomes quads (a triangle 3,
// a quad 4) and every extraordinary vertex is isolated.
Result<Refined> refine_once(const QuadCage& cage, const FlatFaces& faces, const std::vector<std::array<std::uint32_t, 2>>& creases) {
    std::unique_ptr<Far::TopologyRefiner> refiner = make_refiner(cage.positions.size(), faces, creases);
    if (!refiner) return Error{ErrorCode::invalid_argument, "build_limit_surface: OpenSubdiv refused the cage's topology"};
    Far::TopologyRefiner::UniformOptions uniform(1);
    uniform.fullTopologyInLastLevel = true;
    refiner->RefineUniform(uniform);
    const Far::TopologyLevel& level = refiner->GetLevel(1);
    Far::PrimvarRefiner primvar(*refiner);
    Refined out;
    std::vector<Point> src(cage.positions.size()), dst(std::size_t(level.GetNumVertices()));
    for (std::size_t v = 0; v < src.size(); ++v) src[v].p = glm::dvec3(cage.positions[v]);
    Point* d = dst.data();
    primvar.Interpolate(1, src.data(), d);
    for (const Point& p : dst) out.cage.positions.push_back(glm::vec3(p.p));
    if (!cage.joints.empty()) {
        const std::vector<Skin> skin = cage_skins(cage);
        out.skin.resize(dst.size());
        Skin* d_skin = out.skin.data();
        primvar.Interpolate(1, skin.data(), d_skin);
    }
    if (!cage.fold.empty()) {
        std::vector<Fold> fsrc(cage.fold.size()), fdst(dst.size());
        for (std::size_t v = 0; v < fsrc.size(); ++v) fsrc[v] = {cage.fold[v], cage.fold[v] > 0.0f ? 0.0f : 1.0f};
        Fold* d_fold = fdst.data();
        primvar.InterpolateVarying(1, fsrc.data(), d_fold);
        for (const Fold& f : fdst) out.fold.push_back(f.unpainted > 1e-6f ? 0.0f : f.w);
    }
    for (int f = 0; f < level.GetNumFaces(); ++f) {
        const Far::ConstIndexArray v = level.GetFaceVertices(f);
        out.cage.faces.push_back({std::uint32_t(v[0]), std::uint32_t(v[1]), std::uint32_t(v[2]), std::uint32_t(v[3])});
    }
    for (int e = 0; e < level.GetNumEdges(); ++e) {
        if (level.GetEdgeSharpness(e) < Sdc::Crease::SHARPNESS_INFINITE) continue;
        const Far::ConstIndexArray v = level.GetEdgeVertices(e);
        out.cage.creases.push_back({std::uint32_t(std::min(v[0], v[1])), std::uint32_t(std::max(v[0], v[1]))});
    }
    std::sort(out.cage.creases.begin(), out.cage.creases.end());
    out.cage.refined = true;
    return out;
}

Result<Refined> refined_cage(const QuadCage& cage) {
    const FlatFaces faces = flat_faces(cage);
    Result<EdgeTable> edges = edge_table(faces, "build_limit_surface");
    if (!edges) return edges.error();
    const std::vector<std::array<std::uint32_t, 2>> creases = split_normal_creases(cage, edges.value());
    const bool all_quads = std::all_of(cage.faces.begin(), cage.faces.end(), [](const CageFace& f) { return f.corners == 4; });
    if (!all_quads) return refine_once(cage, faces, creases);
    Refined out;
    out.cage.positions = cage.positions;
    for (const CageFace& f : cage.faces) out.cage.faces.push_back(f.v);
    out.cage.creases = creases;
    out.skin = cage_skins(cage);
    out.fold = cage.fold;
    return out;
}

// The inverse of the cubic Bernstein matrix at t = 0, 1/3, 2/3, 1:
// sampling a bicubic there and applying it on both sides gives its Bezier
// points exactly (docs/gltf.md#limit-surface).
std::array<std::array<double, 4>, 4> inverse_bernstein_at_thirds() {
    double m[4][8];
    for (int a = 0; a < 4; ++a) {
        const double t = a / 3.0, s = 1.0 - t;
        const double b[4] = {s * s * s, 3 * t * s * s, 3 * t * t * s, t * t * t};
        for (int i = 0; i < 4; ++i) {
            m[a][i] = b[i];
            m[a][4 + i] = a == i ? 1.0 : 0.0;
        }
    }
    for (int c = 0; c < 4; ++c) { // Gauss-Jordan; the matrix is well conditioned
        int p = c;
        for (int r = c + 1; r < 4; ++r) {
            if (std::abs(m[r][c]) > std::abs(m[p][c])) p = r;
        }
        for (int k = 0; k < 8; ++k) std::swap(m[c][k], m[p][k]);
        const double d = m[c][c];
        for (int k = 0; k < 8; ++k) m[c][k] /= d;
        for (int r = 0; r < 4; ++r) {
            if (r == c) continue;
            const double f = m[r][c];
            for (int k = 0; k < 8; ++k) m[r][k] -= f * m[c][k];
        }
    }
    std::array<std::array<double, 4>, 4> inv{};
    for (int i = 0; i < 4; ++i) {
        for (int a = 0; a < 4; ++a) inv[std::size_t(i)][std::size_t(a)] = m[i][4 + a];
    }
    return inv;
}

// OpenSubdiv's Gregory basis order to the canonical one (docs/gregory-patch.md#opensubdiv-order).
constexpr int kOsdToCanonical[20] = {0, 1, 4, 5, 16, 3, 7, 2, 17, 6, 15, 14, 11, 10, 19, 12, 8, 13, 18, 9};

// Each of a patch's 20 points as a combination of the patch table's points.
struct PatchStencil {
    int count = 0;                                   // 16 (regular) or 20 (Gregory)
    std::array<int, 20> cv{};                        // into vertices then local points
    std::array<std::array<double, 20>, 20> weight{}; // [canonical point][cv]
    bool gregory = false;
};

PatchStencil patch_stencil(const Far::PatchTable& table, const Far::PatchTable::PatchHandle& h,
                           const std::array<std::array<double, 4>, 4>& inv) {
    PatchStencil s;
    const Far::ConstIndexArray cvs = table.GetPatchVertices(h);
    s.count = cvs.size();
    for (int c = 0; c < s.count; ++c) s.cv[std::size_t(c)] = cvs[c];
    if (table.GetPatchDescriptor(h).GetType() == Far::PatchDescriptor::GREGORY_BASIS) {
        s.gregory = true;
        for (int o = 0; o < 20; ++o) s.weight[std::size_t(kOsdToCanonical[o])][std::size_t(o)] = 1.0;
        return s;
    }
    // Regular (interior, boundary or corner): the bicubic sampled at the
    // thirds, then Q = inv * S * inv^T.
    double sample[4][4][16];
    for (int b = 0; b < 4; ++b) {
        for (int a = 0; a < 4; ++a) table.EvaluateBasis(h, a / 3.0, b / 3.0, sample[a][b]);
    }
    for (int j = 0; j < 4; ++j) {
        for (int i = 0; i < 4; ++i) {
            std::array<double, 20>& w = s.weight[std::size_t(point_index(i, j))];
            for (int b = 0; b < 4; ++b) {
                for (int a = 0; a < 4; ++a) {
                    const double k = inv[std::size_t(i)][std::size_t(a)] * inv[std::size_t(j)][std::size_t(b)];
                    for (int c = 0; c < 16; ++c) w[std::size_t(c)] += k * sample[a][b][c];
                }
            }
            if ((i == 1 || i == 2) && (j == 1 || j == 2)) s.weight[std::size_t(point_index(i, j, 1))] = w;
        }
    }
    return s;
}

// The patch table's points: the cage's vertices, then the end caps' local points.
template <class T>
std::vector<T> with_local_points(const Far::PatchTable& table, std::vector<T> values) {
    const std::size_t n = values.size();
    values.resize(n + std::size_t(table.GetNumLocalPoints()));
    if (table.GetNumLocalPoints() > 0) table.ComputeLocalPointValues(values.data(), values.data() + n);
    return values;
}

struct Patches {
    std::vector<Patch> patches;
    std::vector<bool> gregory;
    std::vector<PointSkin> skin;
};

// One patch per face: its stencil applied to the patch table's points,
// the corners then on the exact limit, bitwise the same in every patch there.
Result<Patches> limit_patches(const Refined& r, const Far::TopologyRefiner& refiner, const Far::PatchTable& table) {
    std::vector<Point> base(r.cage.positions.size());
    for (std::size_t v = 0; v < base.size(); ++v) base[v].p = glm::dvec3(r.cage.positions[v]);
    const std::vector<Point> points = with_local_points(table, base);
    const std::vector<Skin> skins = r.skin.empty() ? std::vector<Skin>() : with_local_points(table, r.skin);
    std::vector<Point> limit(base.size());
    Point* limit_out = limit.data();
    Far::PrimvarRefiner(refiner).Limit(base.data(), limit_out);
    const Far::PatchMap map(table);
    const std::array<std::array<double, 4>, 4> inv = inverse_bernstein_at_thirds();
    Patches out;
    out.patches.resize(r.cage.faces.size());
    out.gregory.resize(r.cage.faces.size());
    if (!skins.empty()) out.skin.resize(r.cage.faces.size() * kPatchPoints);
    for (std::size_t f = 0; f < r.cage.faces.size(); ++f) {
        const Far::PatchTable::PatchHandle* h = map.FindPatch(int(f), 0.5, 0.5);
        if (h == nullptr) return Error{ErrorCode::invalid_argument, "build_limit_surface: OpenSubdiv made no patch for face " + std::to_string(f)};
        const Far::PatchDescriptor::Type type = table.GetPatchDescriptor(*h).GetType();
        if (type != Far::PatchDescriptor::REGULAR && type != Far::PatchDescriptor::GREGORY_BASIS) {
            return Error{ErrorCode::unsupported, "build_limit_surface: OpenSubdiv made face " + std::to_string(f) +
                                                     " a patch of type " + std::to_string(int(type)) + ", neither regular nor Gregory basis"};
        }
        const PatchStencil s = patch_stencil(table, *h, inv);
        out.gregory[f] = s.gregory;
        for (int k = 0; k < kPatchPoints; ++k) {
            glm::dvec3 p(0.0);
            Skin skin;
            for (int c = 0; c < s.count; ++c) {
                const double w = s.weight[std::size_t(k)][std::size_t(c)];
                if (w == 0.0) continue;
                p += w * points[std::size_t(s.cv[std::size_t(c)])].p;
                if (!skins.empty()) skin.AddWithWeight(skins[std::size_t(s.cv[std::size_t(c)])], float(w));
            }
            out.patches[f].points[std::size_t(k)] = glm::vec3(p);
            if (!skins.empty()) out.skin[f * kPatchPoints + std::size_t(k)] = skin.top4();
        }
        const auto& q = r.cage.faces[f];
        out.patches[f].at(0, 0) = glm::vec3(limit[q[0]].p);
        out.patches[f].at(3, 0) = glm::vec3(limit[q[1]].p);
        out.patches[f].at(3, 3) = glm::vec3(limit[q[2]].p);
        out.patches[f].at(0, 3) = glm::vec3(limit[q[3]].p);
    }
    return out;
}

// Canonical indices of quad edge k (corner k to corner k + 1), in that order.
std::array<int, 4> edge_points(int k) {
    switch (k) {
    case 0: return {0, 1, 2, 3};
    case 1: return {3, 7, 11, 15};
    case 2: return {15, 14, 13, 12};
    default: return {12, 8, 4, 0};
    }
}

// Neighbours share one boundary curve: a regular side's (the exact limit)
// where there is one, else the mean of the two end caps'.
void share_boundaries(Patches& p, const EdgeTable& edges) {
    for (const auto& [key, uses] : edges) {
        if (uses.size() != 2) continue;
        EdgeUse x = uses[0], y = uses[1];
        if (p.gregory[x.face] && !p.gregory[y.face]) std::swap(x, y);
        const std::array<int, 4> ix = edge_points(x.local), iy = edge_points(y.local);
        Patch &a = p.patches[x.face], &b = p.patches[y.face];
        for (int i = 1; i <= 2; ++i) {
            glm::vec3& pa = a.points[std::size_t(ix[std::size_t(i)])];
            glm::vec3& pb = b.points[std::size_t(iy[std::size_t(3 - i)])];
            if (p.gregory[x.face] && p.gregory[y.face]) pa = 0.5f * (pa + pb);
            pb = pa;
        }
    }
}

// The cage vertices where an end cap has a corner, inside the surface and on
// no crease: where the edge points go onto one plane.
std::vector<bool> end_cap_vertices(const Refined& r, const EdgeTable& edges, const std::vector<bool>& gregory) {
    std::vector<bool> at(r.cage.positions.size(), false);
    for (std::size_t f = 0; f < r.cage.faces.size(); ++f) {
        if (!gregory[f]) continue;
        for (std::uint32_t v : r.cage.faces[f]) at[v] = true;
    }
    for (const auto& [key, uses] : edges) {
        const std::array<std::uint32_t, 2> ends = {std::uint32_t(key >> 32), std::uint32_t(key & 0xffffffffu)};
        if (uses.size() == 2 && !std::binary_search(r.cage.creases.begin(), r.cage.creases.end(), ends)) continue;
        at[ends[0]] = at[ends[1]] = false;
    }
    return at;
}

// Every patch's two edge points at such a vertex projected, in double, onto
// the plane through the vertex normal to the mean of its corners' normals:
// the end caps are G1 with each other by construction but their edge points
// there are off one plane by rounding (the turned sphere: 3.3e-3 degrees
// between neighbours at a vertex without this, 2.3e-3 with it). The plane
// is the end caps' own, not the limit's: at a valence-3 vertex theirs is
// 0.11 degrees off the limit's, and their twins follow theirs (projecting
// onto the limit's broke G1 by 0.61 degrees). Each copy of an edge point
// moves alike, so shared boundary curves stay bitwise shared
// (docs/gltf.md#limit-surface).
void put_edge_points_on_one_plane(Patches& p, const Refined& r, const std::vector<bool>& at) {
    // Corner k of a face (cage order) as canonical indices: the corner, then
    // its two edge points in the order whose cross product is du x dv.
    constexpr int corner[4][3] = {{0, 1, 4}, {3, 7, 2}, {15, 14, 11}, {12, 8, 13}};
    std::vector<glm::dvec3> normal(r.cage.positions.size(), glm::dvec3(0.0));
    for (int pass = 0; pass < 2; ++pass) {
        for (std::size_t f = 0; f < r.cage.faces.size(); ++f) {
            for (std::size_t k = 0; k < 4; ++k) {
                const std::uint32_t v = r.cage.faces[f][k];
                if (!at[v]) continue;
                Patch& patch = p.patches[f];
                const glm::dvec3 origin(patch.points[std::size_t(corner[k][0])]);
                const glm::dvec3 e1 = glm::dvec3(patch.points[std::size_t(corner[k][1])]) - origin;
                const glm::dvec3 e2 = glm::dvec3(patch.points[std::size_t(corner[k][2])]) - origin;
                if (pass == 0) {
                    const glm::dvec3 c = glm::cross(e1, e2);
                    if (glm::length(c) > 0.0) normal[v] += glm::normalize(c);
                    continue;
                }
                const double len = glm::length(normal[v]);
                if (!(len > 1e-9)) continue; // no plane (opposing corners): left as they are
                const glm::dvec3 n = normal[v] / len;
                patch.points[std::size_t(corner[k][1])] = glm::vec3(origin + e1 - glm::dot(e1, n) * n);
                patch.points[std::size_t(corner[k][2])] = glm::vec3(origin + e2 - glm::dot(e2, n) * n);
            }
        }
    }
}

// Every copy of a shared boundary point takes one skin: a regular patch's
// where one has the point (as its boundary curve is the one kept, step 5 of
// docs/gltf.md#limit-surface), else the first end cap's. Each patch blends
// its points' skins by its own stencil, so where an end cap meets a regular
// patch in a blended region (fold_sleeve_taper.gltf's transition ring, over
// the elbow's blend) the copies' skins differ by rounding, skinning moves
// them apart by an ulp, and connect_all finds the edge's boundary points no
// longer shared.
void share_boundary_skins(const std::vector<Patch>& patches, const std::vector<bool>& gregory, std::vector<PointSkin>& skin) {
    if (skin.empty()) return;
    std::unordered_map<std::uint64_t, std::vector<std::size_t>> seen; // position hash -> the kept copies there
    for (bool caps : {false, true}) {
        for (std::size_t f = 0; f < patches.size(); ++f) {
            if (gregory[f] != caps) continue;
            for (std::size_t k = 0; k < 16; ++k) {
                if (!is_boundary_point(int(k))) continue;
                const glm::vec3& q = patches[f].points[k];
                std::uint32_t bits[3];
                std::memcpy(bits, &q, sizeof(bits));
                std::vector<std::size_t>& bucket = seen[(std::uint64_t(bits[0]) * 0x9E3779B97F4A7C15ull) ^ (std::uint64_t(bits[1]) << 21) ^ bits[2]];
                const auto same = std::find_if(bucket.begin(), bucket.end(), [&](std::size_t i) {
                    return std::memcmp(&patches[i / kPatchPoints].points[i % kPatchPoints], &q, sizeof(q)) == 0;
                });
                if (same == bucket.end()) bucket.push_back(f * kPatchPoints + k);
                else skin[f * kPatchPoints + k] = skin[*same];
            }
        }
    }
}

struct Joined {
    std::vector<SharedEdge> all; // every interior edge that is not a crease
    std::size_t boundary = 0, crease = 0;
};

// Quad edge k as a patch edge and where its parameter starts, as build_garment.
Joined joined_edges(const Refined& r, const EdgeTable& edges) {
    const Edge patch_edge[4] = {Edge::v0, Edge::u1, Edge::v1, Edge::u0};
    auto param_start = [&](std::uint32_t f, int k) {
        const auto& q = r.cage.faces[f];
        return k == 2 ? q[3] : (k == 3 ? q[0] : q[std::size_t(k)]);
    };
    Joined out;
    for (const auto& [key, uses] : edges) {
        if (uses.size() == 1) {
            ++out.boundary;
            continue;
        }
        const std::array<std::uint32_t, 2> ends = {std::uint32_t(key >> 32), std::uint32_t(key & 0xffffffffu)};
        if (std::binary_search(r.cage.creases.begin(), r.cage.creases.end(), ends)) {
            ++out.crease;
            continue;
        }
        const EdgeUse &x = uses[0], &y = uses[1];
        const SharedEdge e{x.face, patch_edge[x.local], y.face, patch_edge[y.local], param_start(x.face, x.local) != param_start(y.face, y.local)};
        out.all.push_back(e);
    }
    auto order = [](const SharedEdge& l, const SharedEdge& m) { return std::pair(l.a, int(l.ea)) < std::pair(m.a, int(m.ea)); };
    std::sort(out.all.begin(), out.all.end(), order);
    return out;
}

// The seam: every joined edge whose two ends are painted.
NetworkFoldDesc fold_seam(const Refined& r, const PatchNetwork& net) {
    NetworkFoldDesc fold;
    if (r.fold.empty()) return fold;
    std::vector<bool> listed(r.cage.positions.size(), false);
    auto corner_vertex = [&](std::uint32_t patch, int index) {
        const auto& q = r.cage.faces[patch];
        return index == 0 ? q[0] : index == 3 ? q[1] : index == 15 ? q[2] : q[3];
    };
    for (std::uint32_t e = 0; e < net.edges.size(); ++e) {
        const SharedEdge& se = net.edges[e];
        const EdgeIndices idx = edge_indices(se.ea);
        const std::uint32_t v0 = corner_vertex(se.a, idx.boundary[0]), v3 = corner_vertex(se.a, idx.boundary[3]);
        if (!(r.fold[v0] > 0.0f && r.fold[v3] > 0.0f)) continue;
        fold.seam.push_back(e);
        for (const auto& [v, k] : {std::pair(v0, 0), std::pair(v3, 3)}) {
            if (listed[v]) continue;
            listed[v] = true;
            fold.weights.push_back({net.patches[se.a].points[std::size_t(idx.boundary[std::size_t(k)])], r.fold[v]});
        }
    }
    return fold;
}

struct Osd {
    std::unique_ptr<Far::TopologyRefiner> refiner;
    std::unique_ptr<Far::PatchTable> table;
};

// Isolation level 0: one patch per face, regular or a Gregory basis end cap.
Result<Osd> patch_table(const Refined& r) {
    Osd osd;
    osd.refiner = make_refiner(r.cage.positions.size(), flat_faces(r.cage.faces), r.cage.creases);
    if (!osd.refiner) return Error{ErrorCode::invalid_argument, "build_limit_surface: OpenSubdiv refused the cage's topology"};
    Far::PatchTableFactory::Options options(0);
    options.SetEndCapType(Far::PatchTableFactory::Options::ENDCAP_GREGORY_BASIS);
    options.useInfSharpPatch = true;
    options.generateVaryingTables = false;
    options.generateVaryingLocalPoints = false;
    osd.refiner->RefineAdaptive(options.GetRefineAdaptiveOptions());
    osd.table.reset(Far::PatchTableFactory::Create(*osd.refiner, options));
    if (!osd.table) return Error{ErrorCode::invalid_argument, "build_limit_surface: OpenSubdiv made no patch table"};
    return osd;
}

} // namespace

bool limit_surface_available() { return true; }

Result<LimitCage> limit_cage(const QuadCage& cage) {
    Result<Refined> r = refined_cage(cage);
    if (!r) return r.error();
    return std::move(r.value().cage);
}

Result<GarmentBuild> build_limit_surface(const TriangleMesh& mesh, const LimitSurfaceOptions& options) {
    Result<QuadCage> recovered = recover_quads(mesh);
    if (!recovered) {
        std::string m = recovered.error().message;
        if (m.rfind("recover_quads:", 0) == 0) m.replace(0, 14, "build_limit_surface:");
        return Error{recovered.error().code, m};
    }
    const QuadCage& cage = recovered.value();
    Result<Refined> refined = refined_cage(cage);
    if (!refined) return refined.error();
    const Refined& r = refined.value();
    Result<Osd> osd = patch_table(r);
    if (!osd) return osd.error();
    Result<Patches> made = limit_patches(r, *osd.value().refiner, *osd.value().table);
    if (!made) return made.error();
    Patches& p = made.value();
    Result<EdgeTable> edges = edge_table(flat_faces(r.cage.faces), "build_limit_surface");
    if (!edges) return edges.error();
    share_boundaries(p, edges.value());
    put_edge_points_on_one_plane(p, r, end_cap_vertices(r, edges.value(), p.gregory));
    Joined joined = joined_edges(r, edges.value());

    // No connect_all: OpenSubdiv's end caps are G1 with each other and with
    // the exact bicubics beside them already, and connect_all's twins (A's
    // cross derivative made linear, docs/g1-connection.md#choosing-a1-and-a2)
    // turned the normal 2.26 degrees off the limit's at the sphere's
    // valence-3 end caps and 12.6 at its poles (docs/gltf.md#limit-surface).
    GarmentBuild out;
    out.network.patches = std::move(p.patches);
    out.network.edges = std::move(joined.all);
    // An end cap's edges are G1 as built, with twins that follow the
    // limit: a garment's connect_all leaves them while they stay G1
    // (docs/gltf.md#limit-surface). Between two exact bicubics its twins
    // turn the normal by 0.04 degrees at most (the sphere) and cost less.
    for (SharedEdge& e : out.network.edges) e.keep_while_g1 = p.gregory[e.a] || p.gregory[e.b];
    out.skin = std::move(p.skin);
    share_boundary_skins(out.network.patches, p.gregory, out.skin);
    out.fold = fold_seam(r, out.network);

    GarmentBuildReport& rep = out.report;
    rep.triangles = cage.report.triangles;
    rep.duplicate_triangles = cage.report.duplicate_triangles;
    rep.quads_paired = cage.report.quads;
    rep.triangles_split = r.cage.refined ? cage.report.triangles_left : 0;
    rep.quads_subdivided = r.cage.refined ? cage.report.quads : 0;
    rep.patches = out.network.patches.size();
    rep.gregory_patches = std::size_t(std::count(p.gregory.begin(), p.gregory.end(), true));
    rep.boundary_edges = joined.boundary;
    rep.crease_edges = joined.crease;
    rep.warnings = cage.report.warnings;
    if (options.measure_g1) {
        Result<double> g1 = max_g1_error_degrees(out.network);
        if (!g1) return Error{g1.error().code, "build_limit_surface: " + g1.error().message};
        rep.max_g1_error_degrees = g1.value();
    }
    return out;
}

#endif

} // namespace gregfold
