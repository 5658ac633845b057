// Quad recovery (gregfold/quad_recovery.h) and the Catmull-Clark limit
// surface (gregfold/limit_surface.h) over cages made here
// (tests/gltf/cages.h): a triangulated quad tube, a 40 x 40 grid with tight
// non-planar folds, a UV sphere with fan poles. The limit surface is checked
// against OpenSubdiv's own evaluation of the same cage.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numeric>
#include <random>
#include <set>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <gregfold/connect.h>
#include <gregfold/evaluate.h>
#include <gregfold/garment_builder.h>
#include <gregfold/limit_surface.h>
#include <gregfold/network.h>
#include <gregfold/network_fold.h>
#include <gregfold/garment.h>
#include <gregfold/skinning.h>

#include "geometry_util.h"
#include <gregfold/quad_recovery.h>

#if GREGFOLD_HAVE_OPENSUBDIV
#include <opensubdiv/far/patchMap.h>
#include <opensubdiv/far/patchTableFactory.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#endif

#include "gltf/cages.h"

using namespace gregfold;
using namespace gregfold_test;

namespace {

constexpr int kGrid = 40;

// The recovered quads of a grid mesh are its cells: each has the four
// vertices of one cell (indices j * (side + 1) + i), each cell once.
std::size_t cells_recovered(const QuadCage& cage, int side) {
    std::set<std::uint32_t> cells;
    for (const CageFace& f : cage.faces) {
        if (f.corners != 4) continue;
        std::array<std::uint32_t, 4> v = f.v;
        std::sort(v.begin(), v.end());
        const std::uint32_t w = std::uint32_t(side + 1);
        const std::uint32_t i = v[0] % w, j = v[0] / w;
        const std::array<std::uint32_t, 4> cell = {v[0], v[0] + 1, v[0] + w, v[0] + w + 1};
        if (v == cell && i < std::uint32_t(side) && j < std::uint32_t(side)) cells.insert(v[0]);
    }
    return cells.size();
}

TriangleMesh shuffled_triangles(TriangleMesh m, unsigned seed) {
    std::vector<std::size_t> order(m.indices.size() / 3);
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), std::mt19937(seed));
    std::vector<std::uint32_t> idx;
    for (std::size_t t : order) idx.insert(idx.end(), m.indices.begin() + std::ptrdiff_t(3 * t), m.indices.begin() + std::ptrdiff_t(3 * t + 3));
    m.indices = std::move(idx);
    return m;
}

// The largest angle between the two triangles of a cell (how non-planar the drape's quads are).
double max_cell_dihedral_degrees(const TriangleMesh& m) {
    double worst = 0.0;
    for (std::size_t t = 0; t + 5 < m.indices.size(); t += 6) {
        auto normal = [&](std::size_t k) {
            const glm::vec3 a = m.positions[m.indices[k]], b = m.positions[m.indices[k + 1]], c = m.positions[m.indices[k + 2]];
            return glm::normalize(glm::cross(b - a, c - a));
        };
        worst = std::max(worst, std::acos(std::clamp(double(glm::dot(normal(t), normal(t + 3))), -1.0, 1.0)) * 57.29577951308232);
    }
    return worst;
}

TEST(QuadRecovery, TriangulatedTubeRecoversEveryQuad) {
    Result<QuadCage> c = recover_quads(quad_tube(24, 12, 3.0f));
    ASSERT_TRUE(c) << c.error().message;
    EXPECT_EQ(c.value().report.quads, 24u * 12u);
    EXPECT_EQ(c.value().report.triangles_left, 0u);
}

TEST(QuadRecovery, FoldedGridRecoversEveryCellAlongEitherDiagonal) {
    const TriangleMesh grid = folded_grid(kGrid, 0.025f);
    std::printf("folded grid: cells up to %.1f degrees out of plane across their diagonal\n", max_cell_dihedral_degrees(grid));
    Result<QuadCage> c = recover_quads(grid);
    ASSERT_TRUE(c) << c.error().message;
    std::printf("folded grid: %zu quads, %zu of them over 60 degrees\n", c.value().report.quads, c.value().report.sharp_quads);
    EXPECT_EQ(c.value().report.triangles_left, 0u);
    EXPECT_EQ(cells_recovered(c.value(), kGrid), std::size_t(kGrid * kGrid));
}

TEST(QuadRecovery, FoldedGridRecoversEveryCellWhateverTheTriangleOrder) {
    Result<QuadCage> c = recover_quads(shuffled_triangles(folded_grid(kGrid, 0.025f), 7));
    ASSERT_TRUE(c) << c.error().message;
    EXPECT_EQ(cells_recovered(c.value(), kGrid), std::size_t(kGrid * kGrid));
}

TEST(QuadRecovery, SpherePolesStayTriangles) {
    Result<QuadCage> c = recover_quads(uv_sphere(32, 16));
    ASSERT_TRUE(c) << c.error().message;
    EXPECT_EQ(c.value().report.quads, 32u * 14u);
    EXPECT_EQ(c.value().report.triangles_left, 64u);
    for (const CageFace& f : c.value().faces) {
        if (f.corners == 3) {
            EXPECT_TRUE(f.v[0] == 0 || f.v[0] == c.value().positions.size() - 1) << "a triangle off the poles";
        }
    }
}

TEST(QuadRecovery, InterpolatingBuildKeepsTheFoldedGridsQuads) {
    Result<GarmentBuild> b = build_garment(folded_grid(kGrid, 0.025f), {false});
    ASSERT_TRUE(b) << b.error().message;
    EXPECT_EQ(b.value().report.quads_paired, std::size_t(kGrid * kGrid));
    EXPECT_EQ(b.value().report.triangles_split, 0u);
    EXPECT_EQ(b.value().report.patches, std::size_t(kGrid * kGrid));
}

#if GREGFOLD_HAVE_OPENSUBDIV

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

struct OsdPoint {
    glm::dvec3 p{0.0};
    void Clear(void* = nullptr) { p = glm::dvec3(0.0); }
    void AddWithWeight(const OsdPoint& s, float w) { p += double(w) * s.p; }
};

// OpenSubdiv's own evaluation of the cage the build's patches are the faces of.
struct Reference {
    LimitCage cage;
    std::unique_ptr<Far::TopologyRefiner> refiner;
    std::unique_ptr<Far::PatchTable> table;
    std::vector<OsdPoint> points; // the refiner's vertices at every level, then local points
    std::unique_ptr<Far::PatchMap> map;
    std::vector<glm::dvec3> limit; // of the cage's vertices

    glm::dvec3 at(int face, double u, double v) const {
        const Far::PatchTable::PatchHandle* h = map->FindPatch(face, u, v);
        double w[20];
        table->EvaluateBasis(*h, u, v, w);
        const Far::ConstIndexArray cv = table->GetPatchVertices(*h);
        glm::dvec3 p(0.0);
        for (int k = 0; k < cv.size(); ++k) p += w[k] * points[std::size_t(cv[k])].p;
        return p;
    }

    glm::dvec3 normal_at(int face, double u, double v) const {
        const Far::PatchTable::PatchHandle* h = map->FindPatch(face, u, v);
        double w[20], wu[20], wv[20];
        table->EvaluateBasis(*h, u, v, w, wu, wv);
        const Far::ConstIndexArray cv = table->GetPatchVertices(*h);
        glm::dvec3 du(0.0), dv(0.0);
        for (int k = 0; k < cv.size(); ++k) {
            du += wu[k] * points[std::size_t(cv[k])].p;
            dv += wv[k] * points[std::size_t(cv[k])].p;
        }
        return glm::normalize(glm::cross(du, dv));
    }
};

std::unique_ptr<Reference> reference(const TriangleMesh& mesh, int isolation) {
    auto r = std::make_unique<Reference>();
    r->cage = limit_cage(recover_quads(mesh).value()).value();
    std::vector<int> counts(r->cage.faces.size(), 4), idx, pairs;
    for (const auto& f : r->cage.faces) idx.insert(idx.end(), f.begin(), f.end());
    for (const auto& c : r->cage.creases) pairs.insert(pairs.end(), {int(c[0]), int(c[1])});
    std::vector<float> sharp(r->cage.creases.size(), Sdc::Crease::SHARPNESS_INFINITE);
    Far::TopologyDescriptor d;
    d.numVertices = int(r->cage.positions.size());
    d.numFaces = int(counts.size());
    d.numVertsPerFace = counts.data();
    d.vertIndicesPerFace = idx.data();
    d.numCreases = int(sharp.size());
    d.creaseVertexIndexPairs = pairs.data();
    d.creaseWeights = sharp.data();
    Sdc::Options sdc;
    sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
    using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
    r->refiner.reset(Factory::Create(d, Factory::Options(Sdc::SCHEME_CATMARK, sdc)));
    std::vector<OsdPoint> base(r->cage.positions.size());
    for (std::size_t v = 0; v < base.size(); ++v) base[v].p = glm::dvec3(r->cage.positions[v]);
    {
        // The limit positions, on the unrefined cage.
        std::unique_ptr<Far::TopologyRefiner> flat(Factory::Create(d, Factory::Options(Sdc::SCHEME_CATMARK, sdc)));
        std::vector<OsdPoint> lim(base.size());
        OsdPoint* out = lim.data();
        Far::PrimvarRefiner(*flat).Limit(base.data(), out);
        for (const OsdPoint& p : lim) r->limit.push_back(p.p);
    }
    Far::PatchTableFactory::Options options(isolation);
    options.useInfSharpPatch = true;
    options.SetEndCapType(Far::PatchTableFactory::Options::ENDCAP_GREGORY_BASIS);
    r->refiner->RefineAdaptive(options.GetRefineAdaptiveOptions());
    r->table.reset(Far::PatchTableFactory::Create(*r->refiner, options));
    r->points.resize(std::size_t(r->refiner->GetNumVerticesTotal() + r->table->GetNumLocalPoints()));
    std::copy(base.begin(), base.end(), r->points.begin());
    Far::PrimvarRefiner primvar(*r->refiner);
    OsdPoint* src = r->points.data();
    for (int level = 1; level <= r->refiner->GetMaxLevel(); ++level) {
        OsdPoint* dst = src + r->refiner->GetLevel(level - 1).GetNumVertices();
        primvar.Interpolate(level, src, dst);
        src = dst;
    }
    r->table->ComputeLocalPointValues(r->points.data(), r->points.data() + r->refiner->GetNumVerticesTotal());
    r->map = std::make_unique<Far::PatchMap>(*r->table);
    return r;
}

// A patch whose four neighbours are exact bicubics too keeps the exact limit
// (connect_all only touches the edges of end caps).
std::vector<bool> away_from_end_caps(const GarmentBuild& b) {
    std::vector<bool> regular(b.network.patches.size());
    for (std::size_t p = 0; p < regular.size(); ++p) regular[p] = is_bezier(b.network.patches[p]);
    std::vector<bool> away = regular;
    for (const SharedEdge& e : b.network.edges) {
        if (!regular[e.b]) away[e.a] = false;
        if (!regular[e.a]) away[e.b] = false;
    }
    return away;
}

struct Figures {
    double corner = 0.0;  // largest patch corner distance to OpenSubdiv's limit position
    double regular = 0.0; // largest distance to OpenSubdiv's surface, patches away from end caps
    double capped = 0.0;  // the same, on and beside end caps
    double own = 0.0;     // OpenSubdiv's own error there: its isolation-0 end caps to the deep limit
    double size = 0.0;    // the cage's bounding box diagonal
};

Figures compare(const GarmentBuild& b, const Reference& r, const Reference& end_caps) {
    Figures f;
    glm::dvec3 lo(1e30), hi(-1e30);
    for (const glm::vec3& p : r.cage.positions) {
        lo = glm::min(lo, glm::dvec3(p));
        hi = glm::max(hi, glm::dvec3(p));
    }
    f.size = glm::length(hi - lo);
    const std::vector<bool> away = away_from_end_caps(b);
    for (std::size_t p = 0; p < b.network.patches.size(); ++p) {
        const Patch& patch = b.network.patches[p];
        const auto& q = r.cage.faces[p];
        const int corner_index[4] = {0, 3, 15, 12};
        for (int k = 0; k < 4; ++k) f.corner = std::max(f.corner, glm::length(glm::dvec3(patch.points[std::size_t(corner_index[k])]) - r.limit[q[std::size_t(k)]]));
        for (int j = 1; j < 4; ++j) {
            for (int i = 1; i < 4; ++i) {
                const double u = i / 4.0, v = j / 4.0;
                const double d = glm::length(evaluate_precise(patch, u, v).position - r.at(int(p), u, v));
                (away[p] ? f.regular : f.capped) = std::max(away[p] ? f.regular : f.capped, d);
                if (!away[p]) f.own = std::max(f.own, glm::length(end_caps.at(int(p), u, v) - r.at(int(p), u, v)));
            }
        }
    }
    return f;
}

using test::cusps;

struct Case {
    const char* name;
    TriangleMesh mesh;
};

void expect_limit_surface(const Case& c) {
    Result<GarmentBuild> built = build_limit_surface(c.mesh);
    ASSERT_TRUE(built) << built.error().message;
    const GarmentBuild& b = built.value();
    const GarmentBuildReport& rep = b.report;
    // Watertight: every interior cage edge is one bitwise-shared boundary curve.
    ASSERT_TRUE(validate(b.network)) << validate(b.network).error().message;
    EXPECT_EQ(find_shared_edges(b.network.patches).edges.size(), b.network.edges.size() + rep.crease_edges);
    EXPECT_LT(rep.max_g1_error_degrees, 0.01);
    EXPECT_EQ(cusps(b.network), 0u);
    const std::unique_ptr<Reference> level0 = reference(c.mesh, 0);
    const std::unique_ptr<Reference> deep = reference(c.mesh, 6);
    const Figures f0 = compare(b, *level0, *level0), f6 = compare(b, *deep, *level0);
    std::printf("%s: %zu patches (%zu Gregory), G1 %.2e deg; to OpenSubdiv: corners %.2e from Limit(), %.2e away from end caps; "
                "on and beside end caps %.2e from its end caps and %.2e from its level-6 limit, where its own end caps are %.2e "
                "off (cage size %.3f)\n",
                c.name, rep.patches, rep.gregory_patches, rep.max_g1_error_degrees, f0.corner, f0.regular, f0.capped, f6.capped,
                f6.own, f0.size);
    EXPECT_LT(f0.corner, 1e-6 * f0.size);
    EXPECT_LT(f0.regular, 1e-6 * f0.size);
    // Where the limit has no bicubic form: no further from it than
    // OpenSubdiv's own Gregory end caps are (the sphere: 1.68e-2, the build
    // being those end caps; 2.49e-2 while connect_all joined the poles' edges).
    EXPECT_LE(f6.capped, f6.own + 1e-6 * f0.size);
}

TEST(LimitSurface, TubeIsTheWatertightG1LimitSurface) { expect_limit_surface({"tube", quad_tube(24, 12, 3.0f)}); }
TEST(LimitSurface, FoldedGridIsTheWatertightG1LimitSurface) { expect_limit_surface({"folded grid", folded_grid(kGrid, 0.025f)}); }
TEST(LimitSurface, SphereWithFanPolesIsTheWatertightG1LimitSurface) { expect_limit_surface({"sphere", uv_sphere(32, 16)}); }

// The largest angle between a patch's normal and the limit's (OpenSubdiv at
// isolation 6) at interior samples (9 x 9, edges included) of the patches
// with a corner of valence over 8; with their count.
struct PoleFigures {
    std::size_t patches = 0;
    double normal_degrees = 0.0, position = 0.0;
};

PoleFigures high_valence_errors(const GarmentBuild& b, const Reference& deep) {
    std::vector<int> valence(deep.cage.positions.size(), 0);
    for (const auto& q : deep.cage.faces) {
        for (std::uint32_t v : q) ++valence[v];
    }
    PoleFigures f;
    for (std::size_t p = 0; p < b.network.patches.size(); ++p) {
        const auto& q = deep.cage.faces[p];
        if (std::none_of(q.begin(), q.end(), [&](std::uint32_t v) { return valence[v] > 8; })) continue;
        ++f.patches;
        for (int j = 0; j <= 8; ++j) {
            for (int i = 0; i <= 8; ++i) {
                const double u = i / 8.0, v = j / 8.0;
                if ((i == 0 || i == 8) && (j == 0 || j == 8)) continue; // a corner may be the pole, normal undefined in Far's basis
                const SurfacePointD s = evaluate_precise(b.network.patches[p], u, v);
                const double c = std::clamp(glm::dot(glm::normalize(s.normal), deep.normal_at(int(p), u, v)), -1.0, 1.0);
                f.normal_degrees = std::max(f.normal_degrees, std::acos(c) * 57.29577951308232);
                f.position = std::max(f.position, glm::length(s.position - deep.at(int(p), u, v)));
            }
        }
    }
    return f;
}

// The sphere's fan poles have valence 32. connect_all on the edges there bent
// the normal beside the pole by 12.5 degrees; OpenSubdiv's end caps left as
// they are there are 0.94 degrees off (docs/gltf.md#limit-surface).
TEST(LimitSurface, SphereNormalsAroundTheValence32PolesFollowTheLimit) {
    const TriangleMesh m = uv_sphere(32, 16);
    Result<GarmentBuild> built = build_limit_surface(m, {false});
    ASSERT_TRUE(built) << built.error().message;
    const std::unique_ptr<Reference> deep = reference(m, 6);
    const PoleFigures f = high_valence_errors(built.value(), *deep);
    std::printf("sphere poles: %zu patches of %zu around them; normal up to %.3f deg and position up to %.2e from the level-6 limit\n",
                f.patches, built.value().network.patches.size(), f.normal_degrees, f.position);
    EXPECT_GT(f.patches, 0u);
    EXPECT_LT(f.normal_degrees, 1.0);
}

// The valence of every vertex of the cage the patches are the faces of.
std::vector<int> valences(const LimitCage& cage) {
    std::vector<int> valence(cage.positions.size(), 0);
    for (const auto& q : cage.faces) {
        for (std::uint32_t v : q) ++valence[v];
    }
    return valence;
}

// The sphere as the golden image has it (tests/vulkan/test_golden.cpp): its
// pole axis turned off every coordinate axis, so no coordinate is exact.
TriangleMesh turned_sphere() {
    TriangleMesh m = uv_sphere(32, 16);
    const glm::vec3 axis = glm::normalize(glm::vec3(-0.3f, 0.9f, 0.0f)), x(0.0f, 0.0f, 1.0f), y = glm::cross(axis, x);
    for (glm::vec3& p : m.positions) p = p.x * x + p.y * y + p.z * axis;
    return m;
}

// The end caps around the sphere's poles that have no corner at a pole:
// those beside the valence-3 vertices the fan triangles' refinement makes,
// where the shadow edge of the golden image runs. Their normals against the
// limit's at 17 x 17 samples, edges included: 2.26 degrees off while
// connect_all joined their edges, 0.37 now (docs/gltf.md#limit-surface).
TEST(LimitSurface, SphereNormalsBesideThePolesValence3VerticesFollowTheLimit) {
    const TriangleMesh m = uv_sphere(32, 16);
    Result<GarmentBuild> built = build_limit_surface(m, {false});
    ASSERT_TRUE(built) << built.error().message;
    const std::unique_ptr<Reference> deep = reference(m, 6);
    const std::vector<int> valence = valences(deep->cage);
    std::size_t patches = 0;
    double worst = 0.0;
    for (std::size_t p = 0; p < built.value().network.patches.size(); ++p) {
        const auto& q = deep->cage.faces[p];
        const bool beside_valence3 = std::any_of(q.begin(), q.end(), [&](std::uint32_t v) { return valence[v] == 3; });
        const bool at_pole = std::any_of(q.begin(), q.end(), [&](std::uint32_t v) { return valence[v] > 8; });
        if (!beside_valence3 || at_pole) continue;
        ++patches;
        for (int j = 0; j <= 16; ++j) {
            for (int i = 0; i <= 16; ++i) {
                const SurfacePointD s = evaluate_precise(built.value().network.patches[p], i / 16.0, j / 16.0);
                const double c = std::clamp(glm::dot(glm::normalize(s.normal), deep->normal_at(int(p), i / 16.0, j / 16.0)), -1.0, 1.0);
                worst = std::max(worst, std::acos(c) * 57.29577951308232);
            }
        }
    }
    std::printf("sphere: %zu end caps beside the poles' valence-3 vertices, normal up to %.3f deg from the level-6 limit\n", patches, worst);
    EXPECT_EQ(patches, 128u); // two of the three quads of each of the 64 fan triangles
    EXPECT_LT(worst, 0.5);
}

// Turned as the golden image has it, the sphere's end caps summed in float
// were 1.46e-2 degrees out of G1 at the valence-32 poles; every edge of a
// patch around a pole stays within the build's G1 bound.
TEST(LimitSurface, TurnedSphereIsG1AcrossEveryEdgeAroundItsPoles) {
    const TriangleMesh m = turned_sphere();
    Result<GarmentBuild> built = build_limit_surface(m, {false});
    ASSERT_TRUE(built) << built.error().message;
    const GarmentBuild& b = built.value();
    const LimitCage cage = limit_cage(recover_quads(m).value()).value();
    const std::vector<int> valence = valences(cage);
    auto around_pole = [&](std::uint32_t p) {
        const auto& q = cage.faces[p];
        return std::any_of(q.begin(), q.end(), [&](std::uint32_t v) { return valence[v] == 3 || valence[v] > 8; });
    };
    std::size_t edges = 0;
    double worst = 0.0;
    for (const SharedEdge& e : b.network.edges) {
        if (!around_pole(e.a) && !around_pole(e.b)) continue;
        ++edges;
        Result<double> g1 = g1_error_degrees(b.network.patches[e.a], e.ea, b.network.patches[e.b], e.eb, e.reversed);
        ASSERT_TRUE(g1) << g1.error().message;
        worst = std::max(worst, g1.value());
    }
    std::printf("turned sphere: %zu edges around the poles, G1 up to %.2e deg\n", edges, worst);
    EXPECT_GT(edges, 0u);
    EXPECT_LT(worst, 0.01);
}

// Three triangles on one edge (a fin): no limit surface; the error names the edge.
TEST(LimitSurface, NonManifoldCageIsAnErrorNamingTheEdge) {
    TriangleMesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0.5f, 1, 0}, {0.5f, -1, 0}, {0.5f, 0, 1}};
    m.indices = {0, 1, 2, 1, 0, 3, 0, 1, 4};
    Result<GarmentBuild> b = build_limit_surface(m);
    ASSERT_FALSE(b);
    EXPECT_EQ(b.error().code, ErrorCode::invalid_argument);
    EXPECT_NE(b.error().message.find("build_limit_surface: the cage edge between vertices 0 and 1 has 3 faces"), std::string::npos)
        << b.error().message;
}

// A flat grid bent 90 degrees along its middle column, each side with its
// own normals there (split normals, a hard edge): the edge stays sharp.
TEST(LimitSurface, SplitNormalsStayASharpCrease) {
    const int side = 8;
    TriangleMesh m;
    auto vertex = [&](int i, int j, bool right) {
        const float x = float(i - side / 2);
        m.positions.emplace_back(x <= 0.0f ? x : 0.0f, float(j), x <= 0.0f ? 0.0f : x);
        m.normals.push_back(right ? glm::vec3(-1, 0, 0) : glm::vec3(0, 0, 1));
        return std::uint32_t(m.positions.size() - 1);
    };
    for (int j = 0; j < side; ++j) {
        for (int i = 0; i < side; ++i) {
            const bool right = i >= side / 2;
            put_quad(m.indices, vertex(i, j, right), vertex(i + 1, j, right), vertex(i + 1, j + 1, right), vertex(i, j + 1, right), coin(std::uint32_t(i), std::uint32_t(j)));
        }
    }
    Result<GarmentBuild> built = build_limit_surface(m);
    ASSERT_TRUE(built) << built.error().message;
    const GarmentBuild& b = built.value();
    EXPECT_EQ(b.report.crease_edges, std::size_t(side));
    EXPECT_EQ(find_shared_edges(b.network.patches).edges.size(), b.network.edges.size() + b.report.crease_edges);
    EXPECT_LT(b.report.max_g1_error_degrees, 0.01);
    // The crease curve is the cage's fold line x = z = 0, and the two sides
    // meet there at the cage's 90 degrees.
    double off_line = 0.0, off_plane = 0.0;
    std::size_t crease_curves = 0;
    for (const Patch& p : b.network.patches) {
        for (Edge e : {Edge::u0, Edge::u1, Edge::v0, Edge::v1}) {
            const CubicBezier c = boundary_curve(p, e);
            bool on_fold = true;
            for (const glm::vec3& q : c.points) on_fold = on_fold && std::abs(q.x) < 1e-6f && std::abs(q.z) < 1e-6f;
            if (!on_fold) continue;
            ++crease_curves;
            for (int k = 0; k <= 8; ++k) {
                const UV uv = edge_uv(e, float(k) / 8.0f);
                const SurfacePointD s = evaluate_precise(p, uv.u, uv.v);
                off_line = std::max(off_line, std::hypot(s.position.x, s.position.z));
                off_plane = std::max(off_plane, 1.0 - std::max(std::abs(s.normal.x), std::abs(s.normal.z)));
            }
        }
    }
    EXPECT_EQ(crease_curves, std::size_t(2 * side)); // each crease edge, from either side
    EXPECT_LT(off_line, 1e-6);
    EXPECT_LT(off_plane, 1e-9) << "a side's normal at the crease is not its cage plane's";
}

TEST(LimitSurface, FoldSeamAndSkinSurviveTheRefinementAroundTriangles) {
    TriangleMesh m = uv_sphere(32, 16);
    m.fold.assign(m.positions.size(), 0.0f);
    m.joints.assign(m.positions.size(), glm::uvec4(0, 1, 0, 0));
    m.weights.resize(m.positions.size());
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
        const float t = 0.5f * (m.positions[v].z + 1.0f);
        m.weights[v] = glm::vec4(1.0f - t, t, 0.0f, 0.0f);
        if (std::abs(m.positions[v].z) < 1e-4f) m.fold[v] = 1.0f; // the equator ring
    }
    Result<GarmentBuild> built = build_limit_surface(m, {false});
    ASSERT_TRUE(built) << built.error().message;
    const GarmentBuild& b = built.value();
    // The sphere is refined once (it has triangles): each of the 32 ring edges is two.
    EXPECT_EQ(b.fold.seam.size(), 64u);
    EXPECT_TRUE(make_network_fold(b.network, b.fold)) << "the seam is not one chain or ring";
    ASSERT_EQ(b.skin.size(), b.network.patches.size() * kPatchPoints);
    for (std::size_t p = 0; p < b.network.patches.size(); ++p) {
        for (int k = 0; k < kPatchPoints; ++k) {
            const PointSkin& s = b.skin[p * kPatchPoints + std::size_t(k)];
            const float z = b.network.patches[p].points[std::size_t(k)].z;
            EXPECT_NEAR(s.weights[0] + s.weights[1] + s.weights[2] + s.weights[3], 1.0f, 1e-5f);
            const float upper = s.joints[0] == 1 ? s.weights[0] : s.weights[1];
            if (std::abs(z) > 0.1f) {
                EXPECT_EQ(upper > 0.5f, z > 0.0f) << "patch " << p << " point " << k;
            }
        }
    }
}

// The sphere skinned to two joints, the lower pole's (0) and the upper's (1),
// blended by height (smoothstep), so each pole's patches move nearly rigidly.
TriangleMesh skinned_sphere() {
    TriangleMesh m = uv_sphere(32, 16);
    m.joints.assign(m.positions.size(), glm::uvec4(0, 1, 0, 0));
    for (const glm::vec3& p : m.positions) {
        const float t = 0.5f * (p.z + 1.0f), w = t * t * (3.0f - 2.0f * t);
        m.weights.emplace_back(1.0f - w, w, 0.0f, 0.0f);
    }
    return m;
}

// The largest angle between the normals of two networks of the same
// patches, at 17 x 17 samples of the patches around the poles, over
// those with a corner at a pole and those beside a valence-3 vertex.
struct NormalFigures {
    double pole = 0.0, valence3 = 0.0;
};

NormalFigures normal_errors(const PatchNetwork& n, const LimitCage& cage, const Reference* deep, const PatchNetwork* against) {
    const std::vector<int> valence = valences(cage);
    NormalFigures f;
    for (std::size_t p = 0; p < n.patches.size(); ++p) {
        const auto& q = cage.faces[p];
        const bool at_pole = std::any_of(q.begin(), q.end(), [&](std::uint32_t v) { return valence[v] > 8; });
        const bool beside3 = std::any_of(q.begin(), q.end(), [&](std::uint32_t v) { return valence[v] == 3; });
        if (!at_pole && !beside3) continue;
        for (int j = 0; j <= 16; ++j) {
            for (int i = 0; i <= 16; ++i) {
                if ((i == 0 || i == 16) && (j == 0 || j == 16)) continue; // a corner may be the pole
                const double u = i / 16.0, v = j / 16.0;
                const glm::dvec3 got = glm::normalize(evaluate_precise(n.patches[p], u, v).normal);
                const glm::dvec3 want = deep ? deep->normal_at(int(p), u, v)
                                             : glm::normalize(evaluate_precise(against->patches[p], u, v).normal);
                const double deg = std::acos(std::clamp(glm::dot(got, want), -1.0, 1.0)) * 57.29577951308232;
                double& slot = at_pole ? f.pole : f.valence3;
                slot = std::max(slot, deg);
            }
        }
    }
    return f;
}

// The upper joint turned by `degrees` about x through the centre.
std::array<glm::mat4, 2> sphere_pose(float degrees) {
    return {glm::mat4(1.0f), glm::rotate(glm::mat4(1.0f), glm::radians(degrees), glm::vec3(1.0f, 0.0f, 0.0f))};
}

// Built as a garment, the sphere's runtime (skin, then connect_all on its
// plan every frame) keeps the build's normals around the poles: at rest the
// limit's error stays OpenSubdiv's own (connect_g1's twins made it 12.58
// degrees at the poles and 2.26 beside the valence-3 vertices), and posed
// the patches stay where the skin takes the build (12.63 and 2.32 degrees
// off before), while every edge stays G1. The skin moves the poles nearly
// rigidly but breaks G1 elsewhere by up to 4.3 degrees, which the runtime
// mends (docs/gltf.md#limit-surface).
TEST(LimitSurface, GarmentFromTheSphereKeepsItsPoleNormalsThroughTheRuntime) {
    const TriangleMesh m = skinned_sphere();
    Result<GarmentBuild> built = build_limit_surface(m, {false});
    ASSERT_TRUE(built) << built.error().message;
    const GarmentBuild& b = built.value();
    const std::unique_ptr<Reference> deep = reference(m, 6);
    const NormalFigures build_rest = normal_errors(b.network, deep->cage, deep.get(), nullptr);
    Result<Garment> made = garment_from_build(b, GarmentFromBuildDesc{});
    ASSERT_TRUE(made) << made.error().message;
    Garment& g = made.value();
    for (float degrees : {0.0f, 40.0f, 60.0f}) {
        const std::array<glm::mat4, 2> joints = sphere_pose(degrees);
        Result<GarmentFrame> frame = update_garment(g, joints);
        ASSERT_TRUE(frame) << frame.error().message;
        PatchNetwork skinned = b.network;
        ASSERT_TRUE(skin_points(b.network.patches, b.skin, joints, skinned.patches));
        const NormalFigures to_limit = normal_errors(g.network, deep->cage, deep.get(), nullptr);
        const NormalFigures to_build = normal_errors(g.network, deep->cage, nullptr, &skinned);
        const double g1 = max_g1_error_degrees(g.network).value(), skinned_g1 = max_g1_error_degrees(skinned).value();
        std::printf("sphere garment, upper joint at %.0f deg: G1 %.2e deg (the frame's %.2e; the skinned build's %.2e); normals "
                    "%.3f deg at the poles and %.3f beside valence 3 from the skinned build, %.3f and %.3f from the rest limit "
                    "(the build %.3f and %.3f)\n",
                    degrees, g1, frame.value().max_g1_error_degrees, skinned_g1, to_build.pole, to_build.valence3, to_limit.pole,
                    to_limit.valence3, build_rest.pole, build_rest.valence3);
        EXPECT_LT(g1, 0.01);
        EXPECT_LT(frame.value().max_g1_error_degrees, 0.01);
        EXPECT_LT(to_build.pole, 0.05);
        EXPECT_LT(to_build.valence3, 0.05);
        if (degrees == 0.0f) {
            EXPECT_LE(to_limit.pole, build_rest.pole + 0.01);
            EXPECT_LE(to_limit.valence3, build_rest.valence3 + 0.01);
        }
    }
}

#endif


} // namespace
