// Positions + normals per second on a 17x17 grid for 10^4 Gregory patches,
// single-threaded, with in the same run: Gregfold's grid evaluator, a
// straightforward per-sample evaluation (gregfold::evaluate), and
// OpenSubdiv's Osd::CpuEvaluator::EvalPatches on the same patches and
// samples (positions plus du, dv, normals from their cross product).
// Prints the ratios at the end.
//
//   gregfold_bench_evaluate [google-benchmark flags]

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include <gregfold/evaluate.h>

#ifdef GREGFOLD_HAVE_OPENSUBDIV
#include <opensubdiv/far/patchDescriptor.h>
#include <opensubdiv/osd/bufferDescriptor.h>
#include <opensubdiv/osd/cpuEvaluator.h>
#include <opensubdiv/osd/types.h>
#endif

using namespace gregfold;

namespace {

constexpr int kPatches = 10000;
constexpr int kGrid = 17;
constexpr int kSamples = kGrid * kGrid;

const std::vector<Patch>& patches() {
    static const std::vector<Patch> all = [] {
        std::mt19937 rng(7);
        std::uniform_real_distribution<float> d(-0.3f, 0.3f);
        std::vector<Patch> v(kPatches);
        for (int p = 0; p < kPatches; ++p) {
            const float x0 = float(3 * (p % 100)), y0 = float(3 * (p / 100));
            for (int j = 0; j < 4; ++j) {
                for (int i = 0; i < 4; ++i) v[p].at(i, j) = glm::vec3(x0 + i + d(rng), y0 + j + d(rng), d(rng));
            }
            for (int j = 1; j <= 2; ++j) {
                for (int i = 1; i <= 2; ++i) v[p].at(i, j, 1) = glm::vec3(x0 + i + d(rng), y0 + j + d(rng), d(rng));
            }
        }
        return v;
    }();
    return all;
}

void set_rate(benchmark::State& state) {
    state.counters["samples_per_s"] =
        benchmark::Counter(double(state.iterations()) * kPatches * kSamples, benchmark::Counter::kIsRate);
}

void BM_Gregfold_GridEvaluate(benchmark::State& state) {
    const GridBasis basis = make_grid_basis(kGrid, kGrid).value();
    std::vector<glm::vec3> pos(std::size_t(kPatches) * kSamples), nrm(pos.size());
    for (auto _ : state) {
        if (!evaluate_grid(basis, patches(), pos, nrm)) state.SkipWithError("evaluate_grid failed");
        benchmark::DoNotOptimize(pos.data());
        benchmark::DoNotOptimize(nrm.data());
        benchmark::ClobberMemory();
    }
    set_rate(state);
}
BENCHMARK(BM_Gregfold_GridEvaluate)->Unit(benchmark::kMillisecond)->MinTime(1.0);

void BM_Reference_PerSampleEvaluate(benchmark::State& state) {
    std::vector<glm::vec3> pos(std::size_t(kPatches) * kSamples), nrm(pos.size());
    for (auto _ : state) {
        std::size_t o = 0;
        for (const Patch& p : patches()) {
            for (int j = 0; j < kGrid; ++j) {
                for (int i = 0; i < kGrid; ++i, ++o) {
                    const SurfacePoint s = evaluate(p, float(i) / (kGrid - 1), float(j) / (kGrid - 1));
                    pos[o] = s.position;
                    nrm[o] = s.normal;
                }
            }
        }
        benchmark::DoNotOptimize(pos.data());
        benchmark::DoNotOptimize(nrm.data());
        benchmark::ClobberMemory();
    }
    set_rate(state);
}
BENCHMARK(BM_Reference_PerSampleEvaluate)->Unit(benchmark::kMillisecond)->MinTime(1.0);

#ifdef GREGFOLD_HAVE_OPENSUBDIV
namespace Osd = OpenSubdiv::Osd;
namespace Far = OpenSubdiv::Far;

// OpenSubdiv's GREGORY_BASIS order (spec appendix) -> Gregfold's canonical index.
constexpr int kOsdToCanonical[20] = {0, 1, 4, 5, 16, 3, 7, 2, 17, 6, 15, 14, 11, 10, 19, 12, 8, 13, 18, 9};

struct OsdSetup {
    std::vector<float> points;
    std::vector<int> indices;
    std::vector<Osd::PatchParam> params;
    std::vector<Osd::PatchCoord> coords;
    Osd::PatchArray array{Far::PatchDescriptor(Far::PatchDescriptor::GREGORY_BASIS), kPatches, 0, 0};
};

const OsdSetup& osd_setup() {
    static const OsdSetup setup = [] {
        OsdSetup s;
        s.points.resize(std::size_t(kPatches) * 20 * 3);
        s.indices.resize(std::size_t(kPatches) * 20);
        s.params.resize(kPatches);
        for (int p = 0; p < kPatches; ++p) {
            for (int k = 0; k < 20; ++k) {
                const glm::vec3& q = patches()[p].points[kOsdToCanonical[k]];
                for (int c = 0; c < 3; ++c) s.points[(std::size_t(p) * 20 + k) * 3 + c] = q[c];
                s.indices[std::size_t(p) * 20 + k] = p * 20 + k;
            }
            s.params[p].Set(p, 0, 0, 0, false, 0, 0, true);
            s.params[p].sharpness = 0.0f;
        }
        for (int p = 0; p < kPatches; ++p) {
            for (int j = 0; j < kGrid; ++j) {
                for (int i = 0; i < kGrid; ++i) {
                    Far::PatchTable::PatchHandle h;
                    h.arrayIndex = 0;
                    h.patchIndex = p;
                    h.vertIndex = p * 20;
                    s.coords.emplace_back(h, float(i) / (kGrid - 1), float(j) / (kGrid - 1));
                }
            }
        }
        return s;
    }();
    return setup;
}

void BM_OpenSubdiv_EvalPatches(benchmark::State& state) {
    const OsdSetup& s = osd_setup();
    const Osd::BufferDescriptor desc(0, 3, 3);
    const std::size_t n = s.coords.size();
    std::vector<float> pos(n * 3), du(n * 3), dv(n * 3);
    std::vector<glm::vec3> nrm(n);
    for (auto _ : state) {
        const bool ok = Osd::CpuEvaluator::EvalPatches(s.points.data(), desc, pos.data(), desc, du.data(), desc,
                                                       dv.data(), desc, int(n), s.coords.data(), &s.array,
                                                       s.indices.data(), s.params.data());
        if (!ok) state.SkipWithError("EvalPatches failed");
        for (std::size_t i = 0; i < n; ++i) {
            const glm::vec3 a(du[3 * i], du[3 * i + 1], du[3 * i + 2]), b(dv[3 * i], dv[3 * i + 1], dv[3 * i + 2]);
            nrm[i] = glm::normalize(glm::cross(a, b));
        }
        benchmark::DoNotOptimize(pos.data());
        benchmark::DoNotOptimize(nrm.data());
        benchmark::ClobberMemory();
    }
    set_rate(state);
}
BENCHMARK(BM_OpenSubdiv_EvalPatches)->Unit(benchmark::kMillisecond)->MinTime(1.0);

// The same surface: OpenSubdiv's positions against Gregfold's, so the ratio
// compares equal work.
double osd_max_position_difference() {
    const OsdSetup& s = osd_setup();
    const Osd::BufferDescriptor desc(0, 3, 3);
    const int n = 50 * kSamples; // the first 50 patches
    std::vector<float> pos(std::size_t(n) * 3);
    Osd::CpuEvaluator::EvalPatches(s.points.data(), desc, pos.data(), desc, n, s.coords.data(), &s.array,
                                   s.indices.data(), s.params.data());
    double worst = 0.0;
    for (int i = 0; i < n; ++i) {
        const SurfacePointD ref = evaluate_precise(patches()[i / kSamples], double(i % kGrid) / (kGrid - 1),
                                                   double((i % kSamples) / kGrid) / (kGrid - 1));
        worst = std::max(worst, glm::length(glm::dvec3(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]) - ref.position));
    }
    return worst;
}
#endif

// Keeps each benchmark's rate for the summary.
class RateReporter : public benchmark::ConsoleReporter {
public:
    std::map<std::string, double> rates;
    void ReportRuns(const std::vector<Run>& runs) override {
        for (const Run& r : runs) {
            const auto it = r.counters.find("samples_per_s");
            if (it != r.counters.end() && r.run_type == Run::RT_Iteration) rates[r.benchmark_name()] = it->second;
        }
        ConsoleReporter::ReportRuns(runs);
    }
};

} // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    std::printf("%d patches x %dx%d samples, positions + unit normals, one thread\n", kPatches, kGrid, kGrid);
    RateReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    const double grid = reporter.rates["BM_Gregfold_GridEvaluate/min_time:1.000"];
    const double ref = reporter.rates["BM_Reference_PerSampleEvaluate/min_time:1.000"];
    std::printf("\nsummary (samples per second, single thread)\n");
    std::printf("  gregfold evaluate_grid   %12.3e\n", grid);
    std::printf("  per-sample evaluate()    %12.3e   grid / per-sample = %.1fx\n", ref, ref > 0 ? grid / ref : 0.0);
#ifdef GREGFOLD_HAVE_OPENSUBDIV
    const double osd = reporter.rates["BM_OpenSubdiv_EvalPatches/min_time:1.000"];
    std::printf("  OpenSubdiv EvalPatches   %12.3e   grid / OpenSubdiv = %.1fx\n", osd, osd > 0 ? grid / osd : 0.0);
    std::printf("  OpenSubdiv vs gregfold positions: max difference %.2e (same surface)\n",
                osd_max_position_difference());
#else
    std::printf("  OpenSubdiv: not built (install libosd-dev and reconfigure)\n");
#endif
    return 0;
}
