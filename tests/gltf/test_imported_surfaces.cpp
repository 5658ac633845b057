// The surfaces built from the glTF fixtures of tests/data (written by
// tests/gltf/make_fixtures.py, docs/gltf.md#fixtures), by both builds: the
// interpolating build_garment and the limit-surface build_limit_surface. For
// each fixture and build, one behaviour a test, as issue 11's "Done when"
// asks: every quad recovered where the source was all quads; watertight; G1
// on every joined edge; no cusps; no self-crossing triangles on the
// tessellated surface where the input mesh has none; within a stated
// distance of the cage's limit surface (limit build) or through the input
// vertices (interpolating build). Then the skinned and painted sleeves
// posed at the end of their own clip through the garment runtime, as
// gregfold-import --animation does, must not cross themselves where the
// posed input does not; and each check is shown to fail on a surface broken
// on purpose.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <ostream>
#include <random>
#include <string>
#include <unordered_map>
#include <vector>

#include <glm/geometric.hpp>

#include <gregfold/evaluate.h>
#include <gregfold/garment.h>
#include <gregfold/garment_builder.h>
#include <gregfold/gltf.h>
#include <gregfold/limit_surface.h>
#include <gregfold/network.h>
#include <gregfold/quad_recovery.h>

#include "geometry_util.h"

using namespace gregfold;
namespace fs = std::filesystem;

namespace {

constexpr int kSamples = 9; // per patch side in the tessellation: 8 x 8 cells, 128 triangles

struct Fixture {
    const char* name;
    // The triangles the script writes as triangles, not as halves of a
    // quad: the sphere's two fans of 16, the painted sleeve's wrist fan of 16,
    // the tapering sleeve's 4 in the ring where it loses 4 columns.
    std::size_t source_triangles;
};

constexpr Fixture kFixtures[] = {{"tube", 0},      {"skinned_sleeve", 0}, {"folded_grid", 0},
                                 {"uv_sphere", 32}, {"fold_sleeve", 16},   {"fold_sleeve_quads", 0},
                                 {"fold_sleeve_taper", 4}};
constexpr Fixture kPosedFixtures[] = {{"skinned_sleeve", 0}, {"fold_sleeve", 16}, {"fold_sleeve_quads", 0}, {"fold_sleeve_taper", 4}};

enum class Build { interpolating, limit };

struct Case {
    Fixture fixture;
    Build build;
};

// How gtest prints a parameter (ctest lists it beside the test's name).
void PrintTo(const Fixture& f, std::ostream* os) { *os << f.name; }
void PrintTo(const Case& c, std::ostream* os) { *os << c.fixture.name << (c.build == Build::limit ? ", limit build" : ", interpolating build"); }

std::string case_name(const testing::TestParamInfo<Case>& info) {
    return std::string(info.param.fixture.name) + (info.param.build == Build::limit ? "_limit" : "_interpolating");
}

std::vector<Case> cases(const Fixture* begin, const Fixture* end) {
    std::vector<Case> out;
    for (const Fixture* f = begin; f != end; ++f) {
        for (Build b : {Build::interpolating, Build::limit}) out.push_back({*f, b});
    }
    return out;
}

struct Imported {
    GltfMesh file;
    GarmentBuild build;
};

// The fixture loaded and built; fails the test (and returns false) on an error.
bool import(const Case& c, Imported& out) {
    Result<GltfMesh> m = load_gltf(fs::path(GREGFOLD_GLTF_FIXTURES) / (std::string(c.fixture.name) + ".gltf"));
    EXPECT_TRUE(m) << m.error().message;
    if (!m) return false;
    out.file = std::move(m.value());
    Result<GarmentBuild> b = c.build == Build::limit ? build_limit_surface(out.file.mesh) : build_garment(out.file.mesh);
    EXPECT_TRUE(b) << b.error().message;
    if (!b) return false;
    out.build = std::move(b.value());
    return true;
}

std::vector<glm::dvec3> to_double(const std::vector<PackedVec3>& v) { return {v.begin(), v.end()}; }

// Where crossing pairs are, for the report: the patches (or input
// triangles) of the first few and the centroid of the first.
std::string where(const test::WeldedSoup& s, const std::vector<std::uint64_t>& pairs, const char* unit) {
    std::string text;
    for (std::size_t k = 0; k < std::min<std::size_t>(pairs.size(), 4); ++k) {
        const std::uint32_t a = std::uint32_t(pairs[k] >> 32), b = std::uint32_t(pairs[k] & 0xffffffffu);
        text += std::string(k ? ", " : " (") + unit + " " + std::to_string(s.source[a]) + " x " + std::to_string(s.source[b]);
    }
    if (!pairs.empty()) {
        const auto& t = s.triangles[std::size_t(pairs[0] >> 32)];
        const glm::dvec3 c = (s.vertices[t[0]] + s.vertices[t[1]] + s.vertices[t[2]]) / 3.0;
        char at[96];
        std::snprintf(at, sizeof(at), "; the first at (%.4f, %.4f, %.4f))", c.x, c.y, c.z);
        text += at;
    }
    return text;
}

// ---------------------------------------------------------------------------
// An independent Catmull-Clark limit: the all-quad cage the limit build's
// patches are the faces of (limit_cage), refined by the Catmull-Clark rules
// with its infinitely sharp edges (boundaries, and split normals; a corner
// where a vertex has one face, as Sdc's VTX_BOUNDARY_EDGE_AND_CORNER), then
// taken to the limit by the limit masks. Each cage face keeps a grid of its
// refined vertices, so face f's vertex (i, j) is the limit at (u, v) =
// (i, j) / 2^level of patch f.

struct QuadMesh {
    std::vector<glm::dvec3> p;
    std::vector<std::array<std::uint32_t, 4>> q;
    std::vector<std::array<std::uint32_t, 2>> sharp;
};

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) { return (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b); }

// Per vertex: its edge neighbours, those across a sharp (or boundary) edge,
// the diagonal corner of each of its quads, and its quads.
struct Ring {
    std::vector<std::uint32_t> neighbours, sharp, diagonals, faces;
};

std::vector<Ring> rings(const QuadMesh& m) {
    std::unordered_map<std::uint64_t, int> faces_on, sharp;
    for (const auto& q : m.q) {
        for (int k = 0; k < 4; ++k) ++faces_on[edge_key(q[std::size_t(k)], q[std::size_t((k + 1) % 4)])];
    }
    for (const auto& e : m.sharp) sharp[edge_key(e[0], e[1])] = 1;
    std::vector<Ring> r(m.p.size());
    for (std::size_t f = 0; f < m.q.size(); ++f) {
        const auto& q = m.q[f];
        for (int k = 0; k < 4; ++k) {
            const std::uint32_t v = q[std::size_t(k)], next = q[std::size_t((k + 1) % 4)], prev = q[std::size_t((k + 3) % 4)];
            Ring& ring = r[v];
            ring.faces.push_back(std::uint32_t(f));
            ring.diagonals.push_back(q[std::size_t((k + 2) % 4)]);
            for (std::uint32_t w : {next, prev}) {
                if (std::find(ring.neighbours.begin(), ring.neighbours.end(), w) != ring.neighbours.end()) continue;
                ring.neighbours.push_back(w);
                if (faces_on[edge_key(v, w)] == 1 || sharp.count(edge_key(v, w))) ring.sharp.push_back(w);
            }
        }
    }
    return r;
}

bool is_corner(const Ring& r) { return r.sharp.size() > 2 || r.faces.size() == 1; }

// One Catmull-Clark step; `grids` (per cage face, (m + 1)^2 vertex indices,
// i + (m + 1) j) become the refined mesh's (2m + 1)^2, and the refined
// mesh's quads are the grids' cells, face by face.
void refine(QuadMesh& m, std::vector<std::vector<std::uint32_t>>& grids, int& cells) {
    const std::vector<Ring> r = rings(m);
    std::unordered_map<std::uint64_t, std::uint32_t> edge_point;
    std::unordered_map<std::uint64_t, int> sharp;
    for (const auto& e : m.sharp) sharp[edge_key(e[0], e[1])] = 1;
    std::vector<glm::dvec3> face_point(m.q.size());
    for (std::size_t f = 0; f < m.q.size(); ++f) face_point[f] = (m.p[m.q[f][0]] + m.p[m.q[f][1]] + m.p[m.q[f][2]] + m.p[m.q[f][3]]) / 4.0;
    QuadMesh out;
    out.p.resize(m.p.size());
    for (std::size_t v = 0; v < m.p.size(); ++v) {
        const Ring& ring = r[v];
        if (is_corner(ring)) out.p[v] = m.p[v];
        else if (ring.sharp.size() == 2) out.p[v] = (m.p[ring.sharp[0]] + 6.0 * m.p[v] + m.p[ring.sharp[1]]) / 8.0;
        else {
            const double n = double(ring.neighbours.size());
            glm::dvec3 faces(0.0), mids(0.0);
            for (std::uint32_t f : ring.faces) faces += face_point[f];
            for (std::uint32_t w : ring.neighbours) mids += 0.5 * (m.p[v] + m.p[w]);
            out.p[v] = (faces / double(ring.faces.size()) + 2.0 * mids / n + (n - 3.0) * m.p[v]) / n;
        }
    }
    // Edge points: the midpoint on a sharp or boundary edge, else the mean
    // of its ends and its two faces' points.
    std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> edge_faces;
    for (std::size_t f = 0; f < m.q.size(); ++f) {
        for (int k = 0; k < 4; ++k) edge_faces[edge_key(m.q[f][std::size_t(k)], m.q[f][std::size_t((k + 1) % 4)])].push_back(std::uint32_t(f));
    }
    for (const auto& [key, faces] : edge_faces) {
        const std::uint32_t a = std::uint32_t(key >> 32), b = std::uint32_t(key & 0xffffffffu);
        const bool hard = faces.size() != 2 || sharp.count(key);
        edge_point[key] = std::uint32_t(out.p.size());
        out.p.push_back(hard ? 0.5 * (m.p[a] + m.p[b]) : (m.p[a] + m.p[b] + face_point[faces[0]] + face_point[faces[1]]) / 4.0);
    }
    const std::uint32_t first_face_point = std::uint32_t(out.p.size());
    out.p.insert(out.p.end(), face_point.begin(), face_point.end());
    for (const auto& e : m.sharp) {
        const std::uint32_t mid = edge_point.at(edge_key(e[0], e[1]));
        out.sharp.push_back({e[0], mid});
        out.sharp.push_back({mid, e[1]});
    }
    const int w = cells + 1, w2 = 2 * cells + 1;
    for (std::size_t f = 0; f < grids.size(); ++f) {
        const std::vector<std::uint32_t>& g = grids[f];
        std::vector<std::uint32_t> n(std::size_t(w2 * w2));
        for (int j = 0; j <= cells; ++j) {
            for (int i = 0; i <= cells; ++i) {
                const std::uint32_t v = g[std::size_t(i + w * j)];
                n[std::size_t(2 * i + w2 * 2 * j)] = v;
                if (i < cells) n[std::size_t(2 * i + 1 + w2 * 2 * j)] = edge_point.at(edge_key(v, g[std::size_t(i + 1 + w * j)]));
                if (j < cells) n[std::size_t(2 * i + w2 * (2 * j + 1))] = edge_point.at(edge_key(v, g[std::size_t(i + w * (j + 1))]));
                if (i < cells && j < cells) {
                    const std::size_t cell = f * std::size_t(cells * cells) + std::size_t(i + cells * j); // its index in m.q
                    n[std::size_t(2 * i + 1 + w2 * (2 * j + 1))] = first_face_point + std::uint32_t(cell);
                }
            }
        }
        grids[f] = std::move(n);
    }
    cells *= 2;
    for (const auto& g : grids) {
        for (int j = 0; j < cells; ++j) {
            for (int i = 0; i < cells; ++i) {
                const std::size_t a = std::size_t(i + (cells + 1) * j);
                out.q.push_back({g[a], g[a + 1], g[a + std::size_t(cells) + 2], g[a + std::size_t(cells) + 1]});
            }
        }
    }
    m = std::move(out);
}

// The limit positions of every vertex: a corner stays; a crease vertex
// (two sharp edges) takes the cubic B-spline's (e_a + 4 v + e_b) / 6; a
// smooth vertex of valence n in an all-quad mesh
// (n^2 v + 4 sum e_i + sum d_i) / (n (n + 5)), e_i its edge neighbours and
// d_i its quads' diagonal corners (the Catmull-Clark limit mask).
std::vector<glm::dvec3> limit_positions(const QuadMesh& m) {
    const std::vector<Ring> r = rings(m);
    std::vector<glm::dvec3> out(m.p.size());
    for (std::size_t v = 0; v < m.p.size(); ++v) {
        const Ring& ring = r[v];
        if (is_corner(ring)) out[v] = m.p[v];
        else if (ring.sharp.size() == 2) out[v] = (m.p[ring.sharp[0]] + 4.0 * m.p[v] + m.p[ring.sharp[1]]) / 6.0;
        else {
            const double n = double(ring.neighbours.size());
            glm::dvec3 sum = n * n * m.p[v];
            for (std::uint32_t w : ring.neighbours) sum += 4.0 * m.p[w];
            for (std::uint32_t d : ring.diagonals) sum += m.p[d];
            out[v] = sum / (n * (n + 5.0));
        }
    }
    return out;
}

// Per cage face, the limit at (i, j) / 2^level, i + (2^level + 1) j.
std::vector<std::vector<glm::dvec3>> reference_limit(const LimitCage& cage, int level) {
    QuadMesh m;
    m.p = to_double(cage.positions);
    m.q = cage.faces;
    m.sharp = cage.creases;
    std::vector<std::vector<std::uint32_t>> grids;
    for (const auto& f : cage.faces) grids.push_back({f[0], f[1], f[3], f[2]}); // (0,0) (1,0) (0,1) (1,1)
    int cells = 1;
    for (int k = 0; k < level; ++k) refine(m, grids, cells);
    const std::vector<glm::dvec3> limit = limit_positions(m);
    std::vector<std::vector<glm::dvec3>> out(grids.size());
    for (std::size_t f = 0; f < grids.size(); ++f) {
        for (std::uint32_t v : grids[f]) out[f].push_back(limit[v]);
    }
    return out;
}

struct LimitDistance {
    double exact = 0.0;   // largest distance on patches that are bicubic with bicubic neighbours (the exact limit)
    // Largest on and beside Gregory end caps, as a share of that patch's
    // size (its longer corner diagonal): patches whose corners all have
    // valence 8 or less, and the others.
    double capped = 0.0, high_valence = 0.0;
    double corners = 0.0; // largest at patch corners (set to the exact limit everywhere)
    double size = 0.0;    // the cage's bounding box diagonal
};

LimitDistance limit_distance(const GarmentBuild& b, const LimitCage& cage, int level) {
    const std::vector<std::vector<glm::dvec3>> ref = reference_limit(cage, level);
    std::vector<bool> regular(b.network.patches.size());
    for (std::size_t p = 0; p < regular.size(); ++p) regular[p] = is_bezier(b.network.patches[p]);
    std::vector<bool> exact = regular;
    for (const SharedEdge& e : b.network.edges) {
        if (!regular[e.b]) exact[e.a] = false;
        if (!regular[e.a]) exact[e.b] = false;
    }
    std::vector<int> valence(cage.positions.size(), 0);
    for (const auto& f : cage.faces) {
        for (std::uint32_t v : f) ++valence[v];
    }
    LimitDistance d;
    d.size = test::detail::box_diagonal(to_double(cage.positions));
    const int m = 1 << level;
    for (std::size_t p = 0; p < b.network.patches.size(); ++p) {
        const Patch& patch = b.network.patches[p];
        const bool high = std::any_of(cage.faces[p].begin(), cage.faces[p].end(), [&](std::uint32_t v) { return valence[v] > 8; });
        double& capped = high ? d.high_valence : d.capped;
        const double patch_size = std::max(glm::length(glm::dvec3(patch.points[0]) - glm::dvec3(patch.points[15])),
                                           glm::length(glm::dvec3(patch.points[3]) - glm::dvec3(patch.points[12])));
        for (int j = 0; j <= m; ++j) {
            for (int i = 0; i <= m; ++i) {
                const double e = glm::length(evaluate_precise(patch, double(i) / m, double(j) / m).position - ref[p][std::size_t(i + (m + 1) * j)]);
                if ((i == 0 || i == m) && (j == 0 || j == m)) d.corners = std::max(d.corners, e);
                if (exact[p]) d.exact = std::max(d.exact, e);
                else capped = std::max(capped, e / patch_size);
            }
        }
    }
    return d;
}

// ---------------------------------------------------------------------------
// Posing, as gregfold-import --animation does (samples/import/main.cpp): the
// garment runtime without a body, the _FOLD seam driven by the file's
// driver, the clip in 9 frames from its first key to its last.

constexpr int kClipFrames = 9;

struct Posed {
    PatchNetwork network;           // at the clip's end
    std::vector<glm::dvec3> input;  // the input mesh's positions skinned by the same joints (linear blend)
    std::size_t seam_edges = 0;
    double drive = 0.0;
    double slide = 0.0;             // the area step's, at the clip's end
};

// held_area_offset: the area step's rest area off by this fraction (its
// answer moved within or past its stop).
bool pose_at_clip_end(const Imported& im, Posed& out, double held_area_offset = 0.0) {
    const GltfMesh& m = im.file;
    EXPECT_FALSE(m.animations.empty());
    EXPECT_FALSE(im.build.skin.empty());
    if (m.animations.empty() || im.build.skin.empty()) return false;
    GarmentDesc desc;
    if (!im.build.fold.seam.empty()) {
        GarmentSeamDesc seam{im.build.fold, JointAngleDriver{}};
        use_fold_driver(m.fold_driver, seam.fold);
        if (m.fold_driver.given) seam.driver = m.fold_driver.driver;
        desc.seams.push_back(std::move(seam));
    }
    Result<Garment> made = make_garment(im.build.network, im.build.skin, desc);
    EXPECT_TRUE(made) << made.error().message;
    if (!made) return false;
    Garment& g = made.value();
    g.area.rest_area *= 1.0 + held_area_offset;
    const GltfAnimation& clip = m.animations[0];
    std::vector<glm::mat4> joints(m.skin.joint_names.size());
    GltfPoseScratch scratch;
    for (int k = 0; k < kClipFrames; ++k) {
        const double t = double(clip.start) + (double(clip.end) - double(clip.start)) * k / (kClipFrames - 1);
        EXPECT_TRUE(animated_joint_matrices(m.skin, clip, t, scratch, joints));
        Result<GarmentFrame> f = update_garment(g, joints);
        EXPECT_TRUE(f) << "frame " << k << ": " << f.error().message;
        if (!f) return false;
        out.slide = f.value().slide;
        out.drive = f.value().drives.empty() ? 0.0 : f.value().drives[0];
    }
    out.network = g.network;
    out.seam_edges = im.build.fold.seam.size();
    out.input.resize(m.mesh.positions.size());
    for (std::size_t v = 0; v < out.input.size(); ++v) {
        glm::dvec4 sum(0.0);
        double total = 0.0;
        for (int k = 0; k < 4; ++k) {
            const double w = m.mesh.weights[v][k];
            sum += w * glm::dmat4(joints[m.mesh.joints[v][k]]) * glm::dvec4(glm::dvec3(m.mesh.positions[v]), 1.0);
            total += w;
        }
        out.input[v] = total > 0.0 ? glm::dvec3(sum) / total : glm::dvec3(m.mesh.positions[v]);
    }
    return true;
}

// ---------------------------------------------------------------------------

class ImportedSurface : public testing::TestWithParam<Case> {
protected:
    void SetUp() override {
        if (GetParam().build == Build::limit && !limit_surface_available()) GTEST_SKIP() << "built without OpenSubdiv";
        ok_ = import(GetParam(), im_);
    }
    Imported im_;
    bool ok_ = false;
};

TEST_P(ImportedSurface, RecoversEveryQuadOfTheSource) {
    ASSERT_TRUE(ok_);
    const GarmentBuildReport& r = im_.build.report;
    const std::size_t quads = (r.triangles - GetParam().fixture.source_triangles) / 2;
    std::printf("  %s: %zu triangles, %zu quads paired (the source has %zu), %zu triangles left, %zu patches\n",
                case_name({GetParam(), 0}).c_str(), r.triangles, r.quads_paired, quads, r.triangles_split, r.patches);
    EXPECT_EQ(r.quads_paired, quads);
    EXPECT_EQ(r.triangles_split, GetParam().fixture.source_triangles);
    if (GetParam().fixture.source_triangles == 0) {
        EXPECT_EQ(r.patches, quads) << "an all-quad source gets one patch a quad";
    }
}

// Watertight: every patch edge the build joins or keeps as a crease is one
// bitwise-shared boundary curve, and the welded tessellation has the input
// mesh's Euler characteristic and open boundary loops (a crack adds a loop).
TEST_P(ImportedSurface, IsWatertight) {
    ASSERT_TRUE(ok_);
    const PatchNetwork& net = im_.build.network;
    ASSERT_TRUE(validate(net)) << validate(net).error().message;
    const std::size_t shared = find_shared_edges(net.patches).edges.size(), expected = net.edges.size() + im_.build.report.crease_edges;
    const test::SoupTopology input = test::topology(test::welded_mesh(to_double(im_.file.mesh.positions), im_.file.mesh.indices));
    const test::SoupTopology surface = test::topology(test::welded_tessellation(net, kSamples));
    std::printf("  %s: Euler characteristic %lld (input %lld), %zu boundary loops (input %zu), %zu non-manifold edges\n",
                case_name({GetParam(), 0}).c_str(), surface.euler, input.euler, surface.boundary_loops, input.boundary_loops,
                surface.non_manifold_edges);
    EXPECT_EQ(surface.euler, input.euler);
    EXPECT_EQ(surface.boundary_loops, input.boundary_loops);
    EXPECT_EQ(surface.non_manifold_edges, 0u);
    EXPECT_EQ(shared, expected) << "patch edges joined or creased whose two boundary curves are not bitwise the same";
}

// G1 within 0.01 degrees on every joined edge (crease edges, split normals
// the artist made hard, are G0 on purpose and not joined).
TEST_P(ImportedSurface, IsG1OnEveryJoinedEdge) {
    ASSERT_TRUE(ok_);
    const Result<double> g1 = max_g1_error_degrees(im_.build.network);
    ASSERT_TRUE(g1) << g1.error().message;
    std::printf("  %s: G1 %.3g deg over %zu joined edges (%zu crease edges)\n", case_name({GetParam(), 0}).c_str(), g1.value(),
                im_.build.network.edges.size(), im_.build.report.crease_edges);
    EXPECT_LT(g1.value(), 0.01);
}

TEST_P(ImportedSurface, HasNoCusps) {
    ASSERT_TRUE(ok_);
    const std::size_t cusps = test::cusps(im_.build.network);
    EXPECT_EQ(cusps, 0u);
}

TEST_P(ImportedSurface, HasNoSelfCrossingTrianglesWhereTheInputHasNone) {
    ASSERT_TRUE(ok_);
    const auto t0 = std::chrono::steady_clock::now();
    const test::WeldedSoup input = test::welded_mesh(to_double(im_.file.mesh.positions), im_.file.mesh.indices);
    const test::WeldedSoup surface = test::welded_tessellation(im_.build.network, kSamples);
    const std::vector<std::uint64_t> in = test::self_intersections(input), out = test::self_intersections(surface);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::printf("  %s: self-crossing pairs: input %zu of %zu triangles, tessellated %zu of %zu triangles%s (%.0f ms)\n",
                case_name({GetParam(), 0}).c_str(), in.size(), input.triangles.size(), out.size(), surface.triangles.size(),
                where(surface, out, "patches").c_str(), ms);
    if (!in.empty()) GTEST_SKIP() << "the input crosses itself (" << in.size() << " pairs): nothing to hold the surface to";
    EXPECT_EQ(out.size(), 0u) << where(surface, out, "patches");
}

INSTANTIATE_TEST_SUITE_P(Fixtures, ImportedSurface, testing::ValuesIn(cases(std::begin(kFixtures), std::end(kFixtures))), case_name);

// The limit build against the independent refinement above (2 levels: 25
// samples a patch): bicubic patches away from end caps, and every corner,
// are the exact limit (1e-6 of the cage's size; float control points);
// on and beside OpenSubdiv's Gregory end caps, within 5% of the patch's size
// (its corner diagonal) where every corner has valence 8 or less, and 20%
// at a higher valence (the sphere's poles and the wrist's fan centre, valence
// 16), where OpenSubdiv's own end caps are that far from the limit
// (docs/gltf.md#limit-surface).
class ImportedLimitSurface : public testing::TestWithParam<Fixture> {};

TEST_P(ImportedLimitSurface, LiesOnTheCagesCatmullClarkLimitSurface) {
    if (!limit_surface_available()) GTEST_SKIP() << "built without OpenSubdiv";
    Imported im;
    ASSERT_TRUE(import({GetParam(), Build::limit}, im));
    Result<QuadCage> q = recover_quads(im.file.mesh);
    ASSERT_TRUE(q) << q.error().message;
    Result<LimitCage> cage = limit_cage(q.value());
    ASSERT_TRUE(cage) << cage.error().message;
    ASSERT_EQ(cage.value().faces.size(), im.build.network.patches.size());
    const LimitDistance d = limit_distance(im.build, cage.value(), 2);
    std::printf("  %s: to the Catmull-Clark limit: corners %.2e, exact patches %.2e (cage size %.3f); on and beside the %zu "
                "Gregory end caps %.3g%% of their size, %.3g%% at a corner of valence over 8\n",
                GetParam().name, d.corners, d.exact, d.size, im.build.report.gregory_patches, 100.0 * d.capped, 100.0 * d.high_valence);
    EXPECT_LT(d.corners, 1e-6 * d.size);
    EXPECT_LT(d.exact, 1e-6 * d.size);
    EXPECT_LT(d.capped, 0.05);
    EXPECT_LT(d.high_valence, 0.20);
}

INSTANTIATE_TEST_SUITE_P(Fixtures, ImportedLimitSurface, testing::ValuesIn(kFixtures),
                         [](const testing::TestParamInfo<Fixture>& i) { return std::string(i.param.name); });

// The interpolating build passes through the input's vertices: each is a
// patch corner, within 1e-6 of the mesh's size.
class ImportedInterpolatingSurface : public testing::TestWithParam<Fixture> {};

// The largest distance from an input vertex to the nearest patch corner
// (corners hashed in cells of a thousandth of the mesh's size).
double farthest_input_vertex_from_a_corner(const TriangleMesh& mesh, const PatchNetwork& net) {
    const double width = 1e-3 * test::detail::box_diagonal(to_double(mesh.positions));
    auto cell = [&](const glm::dvec3& p, int dx, int dy, int dz) {
        const glm::i64vec3 c = glm::i64vec3(glm::floor(p / width)) + glm::i64vec3(dx, dy, dz);
        return std::uint64_t(c.x) * 73856093u ^ std::uint64_t(c.y) * 19349663u ^ std::uint64_t(c.z) * 83492791u;
    };
    std::unordered_map<std::uint64_t, std::vector<glm::dvec3>> cells;
    for (const Patch& p : net.patches) {
        for (int c : {0, 3, 12, 15}) cells[cell(glm::dvec3(p.points[std::size_t(c)]), 0, 0, 0)].emplace_back(p.points[std::size_t(c)]);
    }
    double worst = 0.0;
    for (const PackedVec3& v : mesh.positions) {
        double nearest = 1e300; // no corner in the 27 cells about it: reported as 1e300
        for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dz = -1; dz <= 1; ++dz) {
                    const auto it = cells.find(cell(glm::dvec3(v), dx, dy, dz));
                    if (it == cells.end()) continue;
                    for (const glm::dvec3& c : it->second) nearest = std::min(nearest, glm::length(c - glm::dvec3(v)));
                }
        worst = std::max(worst, nearest);
    }
    return worst;
}

TEST_P(ImportedInterpolatingSurface, PassesThroughEveryInputVertex) {
    Imported im;
    ASSERT_TRUE(import({GetParam(), Build::interpolating}, im));
    const double size = test::detail::box_diagonal(to_double(im.file.mesh.positions));
    const double worst = farthest_input_vertex_from_a_corner(im.file.mesh, im.build.network);
    std::printf("  %s: the farthest input vertex is %.2e from a patch corner (mesh size %.3f)\n", GetParam().name, worst, size);
    EXPECT_LE(worst, 1e-6 * size);
}

INSTANTIATE_TEST_SUITE_P(Fixtures, ImportedInterpolatingSurface, testing::ValuesIn(kFixtures),
                         [](const testing::TestParamInfo<Fixture>& i) { return std::string(i.param.name); });

// The skinned and painted sleeves at the end of their own clip: the fold
// layers cloth over cloth, and must not pass it through itself where the
// input mesh, posed by the same joints, does not cross.
class PosedImportedSurface : public testing::TestWithParam<Case> {};

TEST_P(PosedImportedSurface, HasNoSelfCrossingTrianglesWhereThePosedInputHasNone) {
    if (GetParam().build == Build::limit && !limit_surface_available()) GTEST_SKIP() << "built without OpenSubdiv";
    Imported im;
    ASSERT_TRUE(import(GetParam(), im));
    Posed posed;
    ASSERT_TRUE(pose_at_clip_end(im, posed));
    const test::WeldedSoup input = test::welded_mesh(posed.input, im.file.mesh.indices);
    const test::WeldedSoup surface = test::welded_tessellation(posed.network, kSamples);
    const std::vector<std::uint64_t> in = test::self_intersections(input), out = test::self_intersections(surface);
    std::printf("  %s at the clip's end (drive %.3f, %zu seam edges): self-crossing pairs: posed input %zu, tessellated %zu%s\n",
                case_name({GetParam(), 0}).c_str(), posed.drive, posed.seam_edges, in.size(), out.size(),
                where(surface, out, "patches").c_str());
    if (!in.empty()) GTEST_SKIP() << "the posed input crosses itself (" << in.size() << " pairs): nothing to hold the surface to";
    EXPECT_EQ(out.size(), 0u) << where(surface, out, "patches");
}

// The area step stops where the held area is within 2e-5 of rest, so any
// slide that leaves it within that is its answer (a warm start moved
// fold_sleeve's by 1e-5 and crossed its limit cap 30 times). Rest areas
// off by the stop and by 50 times it move the solved slide by 0.25% and
// -12%/+13% on fold_sleeve's limit build: each must still make every frame
// and leave the surface uncrossed (docs/fold.md#area-hold).
TEST_P(PosedImportedSurface, HasNoSelfCrossingTrianglesUnderASlideOffByTheAreaStepsTolerance) {
    if (GetParam().build == Build::limit && !limit_surface_available()) GTEST_SKIP() << "built without OpenSubdiv";
    Imported im;
    ASSERT_TRUE(import(GetParam(), im));
    for (double off : {-1e-3, -2e-5, 2e-5, 1e-3}) {
        Posed posed;
        ASSERT_TRUE(pose_at_clip_end(im, posed, off)) << "held area off by " << off;
        const test::WeldedSoup input = test::welded_mesh(posed.input, im.file.mesh.indices);
        if (!test::self_intersections(input).empty()) GTEST_SKIP() << "the posed input crosses itself";
        const test::WeldedSoup surface = test::welded_tessellation(posed.network, kSamples);
        const std::vector<std::uint64_t> out = test::self_intersections(surface);
        std::printf("  %s, held area off by %+g: slide %.7f, self-crossing pairs %zu\n", case_name({GetParam(), 0}).c_str(), off,
                    posed.slide, out.size());
        EXPECT_EQ(out.size(), 0u) << "held area off by " << off << where(surface, out, "patches");
    }
}

// Every curve two patches share bitwise at rest, joined or a crease the
// mesh marks, is still one curve at the clip's end (docs/fold.md#creases-stay-closed):
// connect_all's vertex pass left fold_sleeve's wrist rim 1.2e-7 apart.
TEST_P(PosedImportedSurface, KeepsEveryCurveSharedAtRestShared) {
    if (GetParam().build == Build::limit && !limit_surface_available()) GTEST_SKIP() << "built without OpenSubdiv";
    Imported im;
    ASSERT_TRUE(import(GetParam(), im));
    Posed posed;
    ASSERT_TRUE(pose_at_clip_end(im, posed));
    const std::size_t rest = find_shared_edges(im.build.network.patches).edges.size();
    const std::size_t after = find_shared_edges(posed.network.patches).edges.size();
    std::printf("  %s: curves shared bitwise at rest %zu, at the clip's end %zu (joined edges %zu)\n", case_name({GetParam(), 0}).c_str(),
                rest, after, im.build.network.edges.size());
    EXPECT_EQ(after, rest);
}

INSTANTIATE_TEST_SUITE_P(Fixtures, PosedImportedSurface, testing::ValuesIn(cases(std::begin(kPosedFixtures), std::end(kPosedFixtures))),
                         case_name);

// ---------------------------------------------------------------------------
// Each check fails on a surface broken on purpose: the tube, built through
// its vertices (or as its limit surface), with one patch damaged.

class BrokenSurface : public testing::Test {
protected:
    void SetUp() override { ASSERT_TRUE(import({kFixtures[0], Build::interpolating}, im_)); }
    // The patch at the tube's middle (its centre nearest the mesh's centroid).
    std::size_t middle_patch() const {
        glm::dvec3 c(0.0);
        for (const PackedVec3& v : im_.file.mesh.positions) c += glm::dvec3(v);
        c /= double(im_.file.mesh.positions.size());
        std::size_t best = 0;
        double nearest = 1e300;
        for (std::size_t p = 0; p < im_.build.network.patches.size(); ++p) {
            const double d = glm::length(evaluate_precise(im_.build.network.patches[p], 0.5, 0.5).position - c);
            if (d < nearest) {
                nearest = d;
                best = p;
            }
        }
        return best;
    }
    Imported im_;
};

constexpr int kInterior[8] = {5, 6, 9, 10, 16, 17, 18, 19};

TEST_F(BrokenSurface, SelfCrossingCountSeesAPatchPushedThroughTheOppositeWall) {
    PatchNetwork net = im_.build.network;
    Patch& p = net.patches[middle_patch()];
    // Its interior points 1.5 diameters across the tube: its middle bulges
    // through the opposite wall (the middle takes 9/16 of their move).
    const glm::dvec3 centre = evaluate_precise(p, 0.5, 0.5).position;
    glm::dvec3 axis_point(0.0);
    for (const PackedVec3& v : im_.file.mesh.positions) axis_point += glm::dvec3(v);
    axis_point /= double(im_.file.mesh.positions.size());
    const glm::dvec3 across = 3.0 * (axis_point - centre) * 2.0;
    for (int k : kInterior) p.points[std::size_t(k)] += glm::vec3(across);
    const std::size_t crossings = test::self_intersections(test::welded_tessellation(net, kSamples)).size();
    std::printf("  the tube with a patch pushed through the opposite wall: %zu self-crossing pairs\n", crossings);
    EXPECT_GT(crossings, 0u);
}

TEST_F(BrokenSurface, WatertightCheckSeesACrack) {
    PatchNetwork net = im_.build.network;
    const SharedEdge e = net.edges[0];
    // One boundary point of one side of a joined edge, off by a millimetre.
    const CubicBezier before = boundary_curve(net.patches[e.a], e.ea);
    for (std::size_t k = 0; k < kPatchPoints; ++k) {
        if (net.patches[e.a].points[k] == before.points[1]) net.patches[e.a].points[k] += glm::vec3(0.0f, 0.0f, 0.001f);
    }
    const test::SoupTopology input = test::topology(test::welded_mesh(to_double(im_.file.mesh.positions), im_.file.mesh.indices));
    const test::SoupTopology cracked = test::topology(test::welded_tessellation(net, kSamples));
    std::printf("  the tube with a crack: %zu boundary loops (input %zu), Euler characteristic %lld (input %lld)\n", cracked.boundary_loops,
                input.boundary_loops, cracked.euler, input.euler);
    EXPECT_LT(find_shared_edges(net.patches).edges.size(), net.edges.size());
    EXPECT_NE(cracked.boundary_loops, input.boundary_loops);
}

TEST_F(BrokenSurface, G1CheckSeesABentTwin) {
    PatchNetwork net = im_.build.network;
    net.patches[middle_patch()].points[5] += glm::vec3(0.0f, 0.0f, 0.002f);
    const Result<double> g1 = max_g1_error_degrees(net);
    ASSERT_TRUE(g1) << g1.error().message;
    std::printf("  the tube with a twin moved 2 mm: G1 %.3g deg\n", g1.value());
    EXPECT_GT(g1.value(), 0.01);
}

TEST_F(BrokenSurface, InputVertexCheckSeesAMovedCorner) {
    PatchNetwork net = im_.build.network;
    const glm::vec3 corner = net.patches[0].points[0];
    for (Patch& p : net.patches) {
        for (PackedVec3& q : p.points) {
            if (q == corner) q += glm::vec3(0.0f, 0.0f, 0.001f); // every copy: the surface no longer reaches that vertex
        }
    }
    const double size = test::detail::box_diagonal(to_double(im_.file.mesh.positions));
    const double worst = farthest_input_vertex_from_a_corner(im_.file.mesh, net);
    std::printf("  the tube with a corner moved 1 mm: the farthest input vertex is %.2e from a patch corner\n", worst);
    EXPECT_GT(worst, 1e-6 * size);
}

TEST_F(BrokenSurface, LimitDistanceSeesAMovedControlPoint) {
    if (!limit_surface_available()) GTEST_SKIP() << "built without OpenSubdiv";
    Imported limit;
    ASSERT_TRUE(import({kFixtures[0], Build::limit}, limit));
    const LimitCage cage = limit_cage(recover_quads(limit.file.mesh).value()).value();
    for (int k : kInterior) limit.build.network.patches[middle_patch()].points[std::size_t(k)] += glm::vec3(0.0f, 0.0f, 0.001f);
    const LimitDistance d = limit_distance(limit.build, cage, 2);
    std::printf("  the tube's limit surface with a patch's interior moved 1 mm: %.2e from the limit (cage size %.3f)\n", d.exact, d.size);
    EXPECT_GT(d.exact, 1e-6 * d.size);
}

// The triangle test against a plain one: two triangles meet exactly where
// an edge of one passes through the other (Moller and Trumbore's
// ray-triangle test on each of the six edges), on random pairs, half of
// them nearly parallel (planes 1e-4 radians apart, 1e-3 apart at most),
// where the planes' common line is ill-conditioned.
bool edge_through_triangle(const glm::dvec3& p, const glm::dvec3& q, const glm::dvec3 t[3]) {
    const glm::dvec3 d = q - p, e1 = t[1] - t[0], e2 = t[2] - t[0], h = glm::cross(d, e2);
    const double a = glm::dot(e1, h);
    if (std::abs(a) < 1e-14) return false;
    const glm::dvec3 s = p - t[0], c = glm::cross(s, e1);
    const double u = glm::dot(s, h) / a, v = glm::dot(d, c) / a, w = glm::dot(e2, c) / a;
    return u >= 0.0 && v >= 0.0 && u + v <= 1.0 && w >= 0.0 && w <= 1.0;
}

TEST(SelfCrossingCheck, TriangleTestAgreesWithEdgesThroughTrianglesOnRandomPairs) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> r(-1.0, 1.0);
    auto random_point = [&] { return glm::dvec3(r(rng), r(rng), r(rng)); };
    int disagree = 0, meet = 0;
    constexpr int kPairs = 20000;
    for (int k = 0; k < kPairs; ++k) {
        glm::dvec3 a[3] = {random_point(), random_point(), random_point()}, b[3];
        if (k % 2 == 0) {
            for (glm::dvec3& v : b) v = random_point();
        } else {
            const double angle = 1e-4 * r(rng);
            const glm::dvec3 axis = glm::normalize(random_point()), shift = 0.3 * random_point();
            const glm::dvec3 n = glm::normalize(glm::cross(a[1] - a[0], a[2] - a[0]));
            const double offset = 1e-3 * r(rng);
            for (int i = 0; i < 3; ++i) {
                const glm::dvec3 v = 0.7 * a[(i + 1) % 3] + shift; // Rodrigues' rotation by `angle` about `axis`
                b[i] = v * std::cos(angle) + glm::cross(axis, v) * std::sin(angle) + axis * glm::dot(axis, v) * (1.0 - std::cos(angle)) + offset * n;
            }
        }
        bool expected = false;
        for (int i = 0; i < 3; ++i) {
            expected = expected || edge_through_triangle(a[i], a[(i + 1) % 3], b) || edge_through_triangle(b[i], b[(i + 1) % 3], a);
        }
        meet += expected;
        disagree += expected != test::triangles_intersect(a, b, 1e-9);
    }
    std::printf("  %d random pairs, %d of them meeting: %d disagreements\n", kPairs, meet, disagree);
    EXPECT_GT(meet, kPairs / 20);
    EXPECT_EQ(disagree, 0);
}

// ---------------------------------------------------------------------------
// Every patch edge whose boundary curve another patch edge also has is
// joined (in network.edges) or a crease: the builder finds shared edges by
// the quad mesh's vertex ids, so an edge whose two sides reach the same
// points by different vertices is left out, and connect_all's vertex pass
// (docs/g1-connection.md#vertex-planes) then moves each side's copy of its
// edge points by its own rounding, a crack of 1e-7 m. So the curves are
// matched within 1e-5 m here (the crack's size, and 1000 times below any
// fixture's edge), not bitwise: joined and crease curves are bitwise one
// after the build, a missed one is no longer.
struct EdgeCurve {
    std::uint32_t patch;
    Edge edge;
    std::array<glm::vec3, 4> p;
};

bool same_curve(const EdgeCurve& x, const EdgeCurve& y, float tolerance) {
    bool fwd = true, back = true;
    for (int i = 0; i < 4; ++i) {
        fwd = fwd && glm::length(x.p[std::size_t(i)] - y.p[std::size_t(i)]) <= tolerance;
        back = back && glm::length(x.p[std::size_t(i)] - y.p[std::size_t(3 - i)]) <= tolerance;
    }
    return fwd || back;
}

std::uint64_t patch_edge_key(std::uint32_t patch, Edge e) { return (std::uint64_t(patch) << 3) | std::uint64_t(e); }

// The pairs of patch edges with the same boundary curve (within
// `tolerance`) that are neither joined nor bitwise one (a crease).
std::size_t unjoined_shared_curves(const PatchNetwork& net, float tolerance) {
    std::vector<EdgeCurve> curves;
    for (std::uint32_t p = 0; p < net.patches.size(); ++p) {
        for (Edge e : {Edge::u0, Edge::u1, Edge::v0, Edge::v1}) {
            const EdgeIndices idx = edge_indices(e);
            EdgeCurve c{p, e, {}};
            for (int i = 0; i < 4; ++i) c.p[std::size_t(i)] = net.patches[p].points[std::size_t(idx.boundary[std::size_t(i)])];
            if (glm::length(c.p[0] - c.p[3]) > tolerance) curves.push_back(c); // a pole's collapsed edge is no curve
        }
    }
    std::unordered_map<std::uint64_t, std::uint64_t> paired; // patch edge -> the patch edge it is joined to or creased with
    for (const SharedEdge& e : net.edges) paired[patch_edge_key(e.a, e.ea)] = patch_edge_key(e.b, e.eb);
    for (const SharedEdge& e : find_shared_edges(net.patches).edges) paired[patch_edge_key(e.a, e.ea)] = patch_edge_key(e.b, e.eb);
    std::size_t missed = 0;
    for (std::size_t i = 0; i < curves.size(); ++i) {
        for (std::size_t j = i + 1; j < curves.size(); ++j) {
            if (curves[i].patch == curves[j].patch || !same_curve(curves[i], curves[j], tolerance)) continue;
            const std::uint64_t a = patch_edge_key(curves[i].patch, curves[i].edge), b = patch_edge_key(curves[j].patch, curves[j].edge);
            const auto ia = paired.find(a), ib = paired.find(b);
            if (!(ia != paired.end() && ia->second == b) && !(ib != paired.end() && ib->second == a)) ++missed;
        }
    }
    return missed;
}

TEST_P(ImportedSurface, EveryEdgeWhosePointsAreSharedIsJoined) {
    ASSERT_TRUE(ok_);
    const std::size_t missed = unjoined_shared_curves(im_.build.network, 1e-5f);
    std::printf("  %s: %zu patch edge pairs share a boundary curve but are neither joined nor a crease\n",
                case_name({GetParam(), 0}).c_str(), missed);
    EXPECT_EQ(missed, 0u);
}

// The check above on the tube with one joined edge left out of
// network.edges and one side's copy of an edge point moved by 1e-7 m, the
// crack connect_all leaves on such an edge.
TEST(UnjoinedSharedCurveCheck, SeesAnEdgeLeftOutOfTheNetwork) {
    Imported im;
    ASSERT_TRUE(import({kFixtures[0], Build::interpolating}, im));
    PatchNetwork net = im.build.network;
    ASSERT_EQ(unjoined_shared_curves(net, 1e-5f), 0u);
    const SharedEdge e = net.edges.front();
    net.edges.erase(net.edges.begin());
    net.patches[e.a].points[std::size_t(edge_indices(e.ea).boundary[1])] += glm::vec3(0.0f, 1e-7f, 0.0f);
    EXPECT_EQ(unjoined_shared_curves(net, 1e-5f), 1u);
}

} // namespace
