// Import and patch-build time for a garment of about 50,000 triangles: a
// curved 158 x 158 quad grid written as a .glb of triangles, loaded with
// load_gltf and turned into a G1 network by build_garment (the
// vertex-interpolating build) and by build_limit_surface (the cage's
// Catmull-Clark limit on OpenSubdiv), beside OpenSubdiv's own share of the
// latter (topology, isolation-0 patch table with Gregory end caps, local
// points, limit positions) and its uniform refinement to level 2.
//
//   gregfold_bench_import [google-benchmark flags]
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <vector>

#include <gregfold/garment_builder.h>
#include <gregfold/gltf.h>
#include <gregfold/limit_surface.h>
#include <gregfold/quad_recovery.h>

#if GREGFOLD_HAVE_OPENSUBDIV
#include <opensubdiv/far/patchTableFactory.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#endif

using namespace gregfold;

namespace {

constexpr int kSide = 158; // 158 x 158 quads = 49,928 triangles

template <class T>
void put(std::vector<std::uint8_t>& out, const T& v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    out.insert(out.end(), p, p + sizeof(T));
}

const std::filesystem::path& garment_file() {
    static const std::filesystem::path path = [] {
        std::vector<std::uint8_t> bin;
        for (int j = 0; j <= kSide; ++j) {
            for (int i = 0; i <= kSide; ++i) {
                const float x = float(i) * 0.05f, y = float(j) * 0.05f;
                put(bin, glm::vec3(x, y, 0.3f * std::sin(2.0f * x) * std::cos(1.5f * y)));
            }
        }
        const std::size_t pos_bytes = bin.size();
        std::size_t indices = 0;
        for (int j = 0; j < kSide; ++j) {
            for (int i = 0; i < kSide; ++i) {
                const std::uint32_t a = std::uint32_t(j * (kSide + 1) + i), b = a + 1, c = a + kSide + 2, d = a + kSide + 1;
                for (std::uint32_t k : {a, b, c, a, c, d}) put(bin, k);
                indices += 6;
            }
        }
        const std::size_t vcount = std::size_t(kSide + 1) * (kSide + 1);
        std::string json = "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0}],"
                           "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"indices\":1}]}],"
                           "\"buffers\":[{\"byteLength\":" + std::to_string(bin.size()) + "}],"
                           "\"bufferViews\":[{\"buffer\":0,\"byteLength\":" + std::to_string(pos_bytes) +
                           "},{\"buffer\":0,\"byteOffset\":" + std::to_string(pos_bytes) + ",\"byteLength\":" +
                           std::to_string(bin.size() - pos_bytes) + "}],"
                           "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":" + std::to_string(vcount) +
                           ",\"type\":\"VEC3\",\"min\":[0,0,-1],\"max\":[9,9,1]},{\"bufferView\":1,\"componentType\":5125,"
                           "\"count\":" + std::to_string(indices) + ",\"type\":\"SCALAR\"}]}";
        while (json.size() % 4) json += ' ';
        std::vector<std::uint8_t> glb;
        put(glb, std::uint32_t(0x46546C67));
        put(glb, std::uint32_t(2));
        put(glb, std::uint32_t(12 + 8 + json.size() + 8 + bin.size()));
        put(glb, std::uint32_t(json.size()));
        put(glb, std::uint32_t(0x4E4F534A));
        glb.insert(glb.end(), json.begin(), json.end());
        put(glb, std::uint32_t(bin.size()));
        put(glb, std::uint32_t(0x004E4942));
        glb.insert(glb.end(), bin.begin(), bin.end());
        const std::filesystem::path p = std::filesystem::temp_directory_path() / "gregfold_bench_garment.glb";
        std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(glb.data()), std::streamsize(glb.size()));
        return p;
    }();
    return path;
}

void BM_LoadGltf(benchmark::State& state) {
    for (auto _ : state) {
        Result<GltfMesh> m = load_gltf(garment_file());
        if (!m) state.SkipWithError(m.error().message.c_str());
        benchmark::DoNotOptimize(m);
    }
    state.counters["triangles"] = double(kSide * kSide * 2);
}
BENCHMARK(BM_LoadGltf)->Unit(benchmark::kMillisecond);

void build(benchmark::State& state, bool measure) {
    const TriangleMesh mesh = load_gltf(garment_file()).value().mesh;
    std::size_t patches = 0;
    double g1 = 0.0;
    GarmentBuildOptions options;
    options.measure_g1 = measure;
    for (auto _ : state) {
        Result<GarmentBuild> b = build_garment(mesh, options);
        if (!b) state.SkipWithError(b.error().message.c_str());
        patches = b.value().report.patches;
        g1 = b.value().report.max_g1_error_degrees;
        benchmark::DoNotOptimize(b);
    }
    state.counters["patches"] = double(patches);
    if (measure) state.counters["max_g1_deg"] = g1;
}
void BM_BuildGarment(benchmark::State& state) { build(state, false); }
void BM_BuildGarmentAndMeasureG1(benchmark::State& state) { build(state, true); }
BENCHMARK(BM_BuildGarment)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BuildGarmentAndMeasureG1)->Unit(benchmark::kMillisecond);

void limit(benchmark::State& state, bool measure) {
    const TriangleMesh mesh = load_gltf(garment_file()).value().mesh;
    std::size_t patches = 0;
    double g1 = 0.0;
    LimitSurfaceOptions options;
    options.measure_g1 = measure;
    for (auto _ : state) {
        Result<GarmentBuild> b = build_limit_surface(mesh, options);
        if (!b) {
            state.SkipWithError(b.error().message.c_str());
            return;
        }
        patches = b.value().report.patches;
        g1 = b.value().report.max_g1_error_degrees;
        benchmark::DoNotOptimize(b);
    }
    state.counters["patches"] = double(patches);
    if (measure) state.counters["max_g1_deg"] = g1;
}
void BM_BuildLimitSurface(benchmark::State& state) { limit(state, false); }
void BM_BuildLimitSurfaceAndMeasureG1(benchmark::State& state) { limit(state, true); }
BENCHMARK(BM_BuildLimitSurface)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BuildLimitSurfaceAndMeasureG1)->Unit(benchmark::kMillisecond);

#if GREGFOLD_HAVE_OPENSUBDIV
namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

struct OsdPoint {
    float p[3];
    void Clear(void* = nullptr) { p[0] = p[1] = p[2] = 0.0f; }
    void AddWithWeight(const OsdPoint& s, float w) {
        for (int k = 0; k < 3; ++k) p[k] += w * s.p[k];
    }
};

// The recovered cage as OpenSubdiv's descriptor takes it.
struct OsdCage {
    LimitCage cage;
    std::vector<int> counts, indices;
    std::vector<OsdPoint> points;
};

const OsdCage& osd_cage() {
    static const OsdCage c = [] {
        OsdCage o;
        o.cage = limit_cage(recover_quads(load_gltf(garment_file()).value().mesh).value()).value();
        o.counts.assign(o.cage.faces.size(), 4);
        for (const auto& f : o.cage.faces) o.indices.insert(o.indices.end(), f.begin(), f.end());
        for (const glm::vec3& p : o.cage.positions) o.points.push_back({{p.x, p.y, p.z}});
        return o;
    }();
    return c;
}

std::unique_ptr<Far::TopologyRefiner> osd_refiner(const OsdCage& c) {
    Far::TopologyDescriptor d;
    d.numVertices = int(c.cage.positions.size());
    d.numFaces = int(c.counts.size());
    d.numVertsPerFace = c.counts.data();
    d.vertIndicesPerFace = c.indices.data();
    Sdc::Options sdc;
    sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
    using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
    return std::unique_ptr<Far::TopologyRefiner>(Factory::Create(d, Factory::Options(Sdc::SCHEME_CATMARK, sdc)));
}

// OpenSubdiv's part of build_limit_surface, alone.
void BM_OpenSubdivPatchTableAndLimit(benchmark::State& state) {
    const OsdCage& c = osd_cage();
    for (auto _ : state) {
        std::unique_ptr<Far::TopologyRefiner> refiner = osd_refiner(c);
        Far::PatchTableFactory::Options options(0);
        options.SetEndCapType(Far::PatchTableFactory::Options::ENDCAP_GREGORY_BASIS);
        options.useInfSharpPatch = true;
        options.generateVaryingTables = false;
        refiner->RefineAdaptive(options.GetRefineAdaptiveOptions());
        std::unique_ptr<Far::PatchTable> table(Far::PatchTableFactory::Create(*refiner, options));
        std::vector<OsdPoint> points(c.points.size() + std::size_t(table->GetNumLocalPoints()));
        std::copy(c.points.begin(), c.points.end(), points.begin());
        if (table->GetNumLocalPoints() > 0) table->ComputeLocalPointValues(points.data(), points.data() + c.points.size());
        std::vector<OsdPoint> limit(c.points.size());
        OsdPoint* out = limit.data();
        Far::PrimvarRefiner(*refiner).Limit(c.points.data(), out);
        benchmark::DoNotOptimize(limit.data());
    }
    state.counters["faces"] = double(c.counts.size());
}
BENCHMARK(BM_OpenSubdivPatchTableAndLimit)->Unit(benchmark::kMillisecond);

// OpenSubdiv's classic use: uniform refinement to level 2 and the positions there.
void BM_OpenSubdivUniformRefineLevel2(benchmark::State& state) {
    const OsdCage& c = osd_cage();
    std::size_t faces = 0;
    for (auto _ : state) {
        std::unique_ptr<Far::TopologyRefiner> refiner = osd_refiner(c);
        Far::TopologyRefiner::UniformOptions uniform(2);
        uniform.fullTopologyInLastLevel = false;
        refiner->RefineUniform(uniform);
        std::vector<OsdPoint> points(std::size_t(refiner->GetNumVerticesTotal()));
        std::copy(c.points.begin(), c.points.end(), points.begin());
        Far::PrimvarRefiner primvar(*refiner);
        OsdPoint* src = points.data();
        for (int level = 1; level <= 2; ++level) {
            OsdPoint* dst = src + refiner->GetLevel(level - 1).GetNumVertices();
            primvar.Interpolate(level, src, dst);
            src = dst;
        }
        faces = std::size_t(refiner->GetLevel(2).GetNumFaces());
        benchmark::DoNotOptimize(points.data());
    }
    state.counters["faces"] = double(faces);
}
BENCHMARK(BM_OpenSubdivUniformRefineLevel2)->Unit(benchmark::kMillisecond);
#endif

} // namespace

BENCHMARK_MAIN();
