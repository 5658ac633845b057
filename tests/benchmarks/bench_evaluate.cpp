// Positions + unit normals per second on a 17x17 grid for 10^4 Gregory
// patches, one thread, with in the same run:
//   - BM_Today_GridEvaluate: the grid evaluator as it was before the
//     separable kernels (a verbatim copy below, namespace today), the
//     baseline of the speed-ups; _Portable: its baseline x86-64 clone alone,
//     what a CPU without AVX2 ran, beside the new scalar kernel;
//   - BM_Gregfold_GridEvaluate: evaluate_grid, the kernel this CPU picks;
//   - BM_Gregfold_GridEvaluate_AVX2 / _Scalar: the same with the AVX2 or the
//     portable kernel forced (detail::evaluate_grid_with);
//   - BM_Reference_PerSampleEvaluate: gregfold::evaluate at every sample;
//   - BM_OpenSubdiv_EvalPatches: Osd::CpuEvaluator::EvalPatches on the same
//     patches and samples (positions plus du, dv; normals from their cross
//     product).
// Rates are divided by the main thread's CPU time (Google Benchmark's
// default: neither UseRealTime nor MeasureProcessCPUTime), so time spent
// descheduled on a loaded machine does not count. Prints the ratios, and the
// accuracy of today's and the new kernels against the double-precision
// evaluation (docs/figures.md#evaluation-rate), at the end.
//
//   gregfold_bench_evaluate [google-benchmark flags]

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include <gregfold/evaluate.h>

// Not installed: the kernels by name, and the basis the old kernel used.
#include "../../engine/core/src/grid_kernel.h"
#include "../test_util.h"
#include "../../shaders/include/gregfold/gpu/gregory_basis.h"

#ifdef GREGFOLD_HAVE_OPENSUBDIV
#include <opensubdiv/far/patchDescriptor.h>
#include <opensubdiv/osd/bufferDescriptor.h>
#include <opensubdiv/osd/cpuEvaluator.h>
#include <opensubdiv/osd/types.h>
#endif

using namespace gregfold;

// ---------------------------------------------------------------------------
// Today's grid evaluator (engine/core/src/evaluate.cpp at commit 820037c),
// kept to measure the speed-up against in the same run: 180 multiply-adds a
// sample with the weights of all 20 points, the AVX2 clone on any x86-64-v3
// CPU, a scalar tail per sample.
namespace today {
namespace {

constexpr int kBlock = 8;
constexpr int kRows = 3 * kPatchPoints;

#if defined(__GNUC__)
typedef float vfloat __attribute__((vector_size(kBlock * sizeof(float))));
#define GF_HAVE_VECTOR_EXT 1
#endif

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__has_attribute)
#if __has_attribute(target_clones)
// One build serves every x86-64 machine; the x86-64-v3 clone (AVX2, FMA) is
// picked at load time by CPU features. ("arch=haswell" would test the CPU
// model and never match an AMD CPU.)
#define GF_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
#endif
#ifndef GF_CLONES
#define GF_CLONES
#endif

// (The body, verbatim, is inlined into the two entry points below: the
// library's one, with its clones, and the baseline-x86-64 clone alone, what a
// CPU without AVX2 ran.)
__attribute__((always_inline)) inline void grid_kernel_body(const float* __restrict weights, int samples,
                                                           const Patch* __restrict patches, std::size_t patch_count,
                                                           glm::vec3* __restrict positions,
                                                           glm::vec3* __restrict normals,
                                                           int* __restrict degenerate_count) {
    const int blocks = (samples + kBlock - 1) / kBlock;
    int degenerate = 0;
    for (std::size_t p = 0; p < patch_count; ++p) {
        // Relative to P0, as in eval_partials().
        const glm::vec3 origin = patches[p].points[0];
        glm::vec3 pts[kPatchPoints];
        for (int k = 0; k < kPatchPoints; ++k) pts[k] = patches[p].points[k] - origin;
#ifdef GF_HAVE_VECTOR_EXT
        // Each coordinate broadcast once per patch, not once per block.
        vfloat splat[3 * kPatchPoints];
        for (int k = 0; k < kPatchPoints; ++k) {
            for (int c = 0; c < 3; ++c) splat[3 * k + c] = vfloat{} + pts[k][c];
        }
#endif
        glm::vec3* out_pos = positions + p * samples;
        glm::vec3* out_nrm = normals + p * samples;
        for (int b = 0; b < blocks; ++b) {
            const float* w = weights + static_cast<std::size_t>(b) * kRows * kBlock;
#ifdef GF_HAVE_VECTOR_EXT
            vfloat px{}, py{}, pz{}, ux{}, uy{}, uz{}, vx{}, vy{}, vz{};
            for (int k = 0; k < kPatchPoints; ++k) {
                vfloat wp, wu, wv;
                __builtin_memcpy(&wp, w + k * kBlock, sizeof(vfloat));
                __builtin_memcpy(&wu, w + (kPatchPoints + k) * kBlock, sizeof(vfloat));
                __builtin_memcpy(&wv, w + (2 * kPatchPoints + k) * kBlock, sizeof(vfloat));
                const vfloat x = splat[3 * k], y = splat[3 * k + 1], z = splat[3 * k + 2];
                px += wp * x; py += wp * y; pz += wp * z;
                ux += wu * x; uy += wu * y; uz += wu * z;
                vx += wv * x; vy += wv * y; vz += wv * z;
            }
            const vfloat nx = uy * vz - uz * vy;
            const vfloat ny = uz * vx - ux * vz;
            const vfloat nz = ux * vy - uy * vx;
            const vfloat len2 = nx * nx + ny * ny + nz * nz;
            const vfloat ulen2 = ux * ux + uy * uy + uz * uz;
            const vfloat vlen2 = vx * vx + vy * vy + vz * vz;
#else
            float px[kBlock] = {}, py[kBlock] = {}, pz[kBlock] = {}, ux[kBlock] = {}, uy[kBlock] = {},
                  uz[kBlock] = {}, vx[kBlock] = {}, vy[kBlock] = {}, vz[kBlock] = {};
            for (int k = 0; k < kPatchPoints; ++k) {
                const float x = pts[k].x, y = pts[k].y, z = pts[k].z;
                for (int s = 0; s < kBlock; ++s) {
                    const float wp = w[k * kBlock + s], wu = w[(kPatchPoints + k) * kBlock + s],
                                wv = w[(2 * kPatchPoints + k) * kBlock + s];
                    px[s] += wp * x; py[s] += wp * y; pz[s] += wp * z;
                    ux[s] += wu * x; uy[s] += wu * y; uz[s] += wu * z;
                    vx[s] += wv * x; vy[s] += wv * y; vz[s] += wv * z;
                }
            }
            float nx[kBlock], ny[kBlock], nz[kBlock], len2[kBlock], ulen2[kBlock], vlen2[kBlock];
            for (int s = 0; s < kBlock; ++s) {
                nx[s] = uy[s] * vz[s] - uz[s] * vy[s];
                ny[s] = uz[s] * vx[s] - ux[s] * vz[s];
                nz[s] = ux[s] * vy[s] - uy[s] * vx[s];
                len2[s] = nx[s] * nx[s] + ny[s] * ny[s] + nz[s] * nz[s];
                ulen2[s] = ux[s] * ux[s] + uy[s] * uy[s] + uz[s] * uz[s];
                vlen2[s] = vx[s] * vx[s] + vy[s] * vy[s] + vz[s] * vz[s];
            }
#endif
            const int base = b * kBlock;
            const int count = std::min(kBlock, samples - base);
            for (int s = 0; s < count; ++s) {
                out_pos[base + s] = origin + glm::vec3(px[s], py[s], pz[s]);
                // Same test as normal_defined(): sin(angle(du, dv)) > 1e-6.
                if (len2[s] > 1e-12f * ulen2[s] * vlen2[s] && len2[s] > 0.0f) {
                    const float inv = 1.0f / std::sqrt(len2[s]);
                    out_nrm[base + s] = glm::vec3(nx[s] * inv, ny[s] * inv, nz[s] * inv);
                } else {
                    out_nrm[base + s] = glm::vec3(0.0f); // resolved by the caller
                    ++degenerate;
                }
            }
        }
    }
    *degenerate_count = degenerate;
}

GF_CLONES
void grid_kernel(const float* weights, int samples, const Patch* patches, std::size_t patch_count,
                 glm::vec3* positions, glm::vec3* normals, int* degenerate_count) {
    grid_kernel_body(weights, samples, patches, patch_count, positions, normals, degenerate_count);
}

void grid_kernel_portable(const float* weights, int samples, const Patch* patches, std::size_t patch_count,
                          glm::vec3* positions, glm::vec3* normals, int* degenerate_count) {
    grid_kernel_body(weights, samples, patches, patch_count, positions, normals, degenerate_count);
}

struct Basis {
    int nu = 0, nv = 0;
    std::vector<float> weights;
};

Basis make_basis(int nu, int nv) {
    Basis basis;
    basis.nu = nu;
    basis.nv = nv;
    const int samples = nu * nv;
    const int blocks = (samples + kBlock - 1) / kBlock;
    basis.weights.assign(static_cast<std::size_t>(blocks) * kRows * kBlock, 0.0f);
    for (int s = 0; s < samples; ++s) {
        const double u = double(s % nu) / double(nu - 1);
        const double v = double(s / nu) / double(nv - 1);
        double w[20], wu[20], wv[20];
        gf_gregory_basis<double>(u, v, w, wu, wv);
        float* block = basis.weights.data() + static_cast<std::size_t>(s / kBlock) * kRows * kBlock;
        const int lane = s % kBlock;
        for (int k = 0; k < kPatchPoints; ++k) {
            block[k * kBlock + lane] = float(w[k]);
            block[(kPatchPoints + k) * kBlock + lane] = float(wu[k]);
            block[(2 * kPatchPoints + k) * kBlock + lane] = float(wv[k]);
        }
    }
    return basis;
}

// evaluate_grid as it was: the same checks, kernel and fallback.
bool evaluate_grid(const Basis& basis, std::span<const Patch> patches, std::span<glm::vec3> positions,
                   std::span<glm::vec3> normals, bool portable = false) {
    const std::size_t samples = std::size_t(basis.nu) * std::size_t(basis.nv);
    if (positions.size() != patches.size() * samples || normals.size() != positions.size()) return false;
    for (const Patch& p : patches) {
        if (!check_finite(p)) return false;
    }
    int degenerate = 0;
    (portable ? grid_kernel_portable : grid_kernel)(basis.weights.data(), int(samples), patches.data(),
                                                    patches.size(), positions.data(), normals.data(), &degenerate);
    if (degenerate > 0) {
        for (std::size_t p = 0; p < patches.size(); ++p) {
            for (std::size_t s = 0; s < samples; ++s) {
                glm::vec3& n = normals[p * samples + s];
                if (n == glm::vec3(0.0f)) {
                    n = evaluate(patches[p], float(s % basis.nu) / float(basis.nu - 1),
                                 float(s / basis.nu) / float(basis.nv - 1))
                            .normal;
                }
            }
        }
    }
    return true;
}

} // namespace
} // namespace today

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

void today_grid_evaluate(benchmark::State& state, bool portable) {
    const today::Basis basis = today::make_basis(kGrid, kGrid);
    std::vector<glm::vec3> pos(std::size_t(kPatches) * kSamples), nrm(pos.size());
    for (auto _ : state) {
        if (!today::evaluate_grid(basis, patches(), pos, nrm, portable)) state.SkipWithError("today's evaluate_grid failed");
        benchmark::DoNotOptimize(pos.data());
        benchmark::DoNotOptimize(nrm.data());
        benchmark::ClobberMemory();
    }
    set_rate(state);
}

void BM_Today_GridEvaluate(benchmark::State& state) { today_grid_evaluate(state, false); }
BENCHMARK(BM_Today_GridEvaluate)->Unit(benchmark::kMillisecond)->MinTime(1.0);

// Today's baseline-x86-64 clone: the comparison for the scalar kernel.
void BM_Today_GridEvaluate_Portable(benchmark::State& state) { today_grid_evaluate(state, true); }
BENCHMARK(BM_Today_GridEvaluate_Portable)->Unit(benchmark::kMillisecond)->MinTime(1.0);

void grid_evaluate(benchmark::State& state, detail::GridIsa isa) {
    if (!detail::grid_isa_supported(isa)) {
        state.SkipWithError("this CPU cannot run the kernel");
        return;
    }
    const GridBasis basis = make_grid_basis(kGrid, kGrid).value();
    std::vector<glm::vec3> pos(std::size_t(kPatches) * kSamples), nrm(pos.size());
    for (auto _ : state) {
        if (!detail::evaluate_grid_with(isa, basis, patches(), pos, nrm)) state.SkipWithError("evaluate_grid failed");
        benchmark::DoNotOptimize(pos.data());
        benchmark::DoNotOptimize(nrm.data());
        benchmark::ClobberMemory();
    }
    set_rate(state);
}

// evaluate_grid itself: the kernel picked for this CPU.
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

void BM_Gregfold_GridEvaluate_AVX2(benchmark::State& state) { grid_evaluate(state, detail::GridIsa::avx2); }
BENCHMARK(BM_Gregfold_GridEvaluate_AVX2)->Unit(benchmark::kMillisecond)->MinTime(1.0);

void BM_Gregfold_GridEvaluate_Scalar(benchmark::State& state) { grid_evaluate(state, detail::GridIsa::scalar); }
BENCHMARK(BM_Gregfold_GridEvaluate_Scalar)->Unit(benchmark::kMillisecond)->MinTime(1.0);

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

// Accuracy against evaluate_precise (double) on the first patches, in the
// units of the tests (tests/test_evaluate.cpp, docs/figures.md#evaluation-rate):
// a position coordinate's error over the float spacing at max(|coordinate|,
// the patch's extent from P0), a normal component's over 2^-24 times
// 1 + extent (|du| + |dv|) / |du x dv|, the normal's sensitivity to
// rounding in du and dv.
struct Accuracy {
    double position = 0.0, normal = 0.0;
};

template <class Evaluate>
Accuracy accuracy_of(Evaluate&& evaluate_grid_fn) {
    constexpr int kChecked = 200;
    const std::vector<Patch> some(patches().begin(), patches().begin() + kChecked);
    std::vector<glm::vec3> pos(std::size_t(kChecked) * kSamples), nrm(pos.size());
    evaluate_grid_fn(std::span<const Patch>(some), std::span<glm::vec3>(pos), std::span<glm::vec3>(nrm));
    Accuracy a;
    for (int p = 0; p < kChecked; ++p) {
        const double extent = test::extent_from_p0(some[p]);
        for (int s = 0; s < kSamples; ++s) {
            const SurfacePointD r = evaluate_precise(some[p], double(s % kGrid) / (kGrid - 1), double(s / kGrid) / (kGrid - 1));
            const double cond = 1.0 + extent * (glm::length(r.du) + glm::length(r.dv)) / glm::length(glm::cross(r.du, r.dv));
            for (int c = 0; c < 3; ++c) {
                const std::size_t i = std::size_t(p) * kSamples + s;
                a.position = std::max(a.position, std::fabs(pos[i][c] - r.position[c]) /
                                                      test::float_spacing(std::max(std::fabs(r.position[c]), extent)));
                a.normal = std::max(a.normal, std::fabs(nrm[i][c] - r.normal[c]) / (std::ldexp(1.0, -24) * cond));
            }
        }
    }
    return a;
}

void print_accuracy() {
    std::printf("\naccuracy against the double-precision evaluation (200 patches; ulps as in the tests)\n");
    const today::Basis old_basis = today::make_basis(kGrid, kGrid);
    const Accuracy old = accuracy_of([&](auto p, auto pos, auto nrm) { today::evaluate_grid(old_basis, p, pos, nrm); });
    std::printf("  today's kernel            position %5.2f   normal %5.2f\n", old.position, old.normal);
    const GridBasis basis = make_grid_basis(kGrid, kGrid).value();
    for (detail::GridIsa isa : {detail::GridIsa::avx512, detail::GridIsa::avx2, detail::GridIsa::scalar}) {
        if (!detail::grid_isa_supported(isa)) continue;
        const Accuracy a = accuracy_of([&](auto p, auto pos, auto nrm) {
            (void)detail::evaluate_grid_with(isa, basis, p, pos, nrm);
        });
        std::printf("  %-6s kernel             position %5.2f   normal %5.2f\n", detail::grid_isa_name(isa), a.position,
                    a.normal);
    }
}

// Keeps each benchmark's rates (one per repetition) for the summary.
class RateReporter : public benchmark::ConsoleReporter {
public:
    std::map<std::string, std::vector<double>> rates;
    void ReportRuns(const std::vector<Run>& runs) override {
        for (const Run& r : runs) {
            const auto it = r.counters.find("samples_per_s");
            if (it != r.counters.end() && r.run_type == Run::RT_Iteration && !r.error_occurred) {
                const std::string name = r.benchmark_name();
                rates[name.substr(0, name.find('/'))].push_back(it->second);
            }
        }
        ConsoleReporter::ReportRuns(runs);
    }
    double median(const std::string& name) {
        std::vector<double> v = rates[name];
        if (v.empty()) return 0.0;
        std::sort(v.begin(), v.end());
        return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
    }
};

void print_row(const char* what, double rate, double today_rate) {
    std::printf("  %-34s %10.3e   %6.2fx today's\n", what, rate, today_rate > 0 ? rate / today_rate : 0.0);
}

void print_summary(RateReporter& reporter) {
    const double old = reporter.median("BM_Today_GridEvaluate");
    const double grid = reporter.median("BM_Gregfold_GridEvaluate");
    std::printf("\nsummary (samples per second, one thread, CPU time; median of %zu repetitions)\n",
                reporter.rates["BM_Gregfold_GridEvaluate"].size());
    print_row("today's evaluate_grid (avx2 clone)", old, old);
    print_row((std::string("evaluate_grid (") + detail::grid_isa_name(detail::GridIsa::best) + ")").c_str(), grid, old);
    print_row("evaluate_grid, avx2 kernel", reporter.median("BM_Gregfold_GridEvaluate_AVX2"), old);
    const double scalar = reporter.median("BM_Gregfold_GridEvaluate_Scalar");
    const double old_portable = reporter.median("BM_Today_GridEvaluate_Portable");
    print_row("evaluate_grid, scalar kernel", scalar, old);
    std::printf("  %-34s %10.3e   scalar kernel / it = %.2fx\n", "today's baseline x86-64 clone", old_portable,
                old_portable > 0 ? scalar / old_portable : 0.0);
    const double ref = reporter.median("BM_Reference_PerSampleEvaluate");
    std::printf("  %-34s %10.3e   grid / per-sample = %.1fx\n", "per-sample evaluate()", ref, ref > 0 ? grid / ref : 0.0);
#ifdef GREGFOLD_HAVE_OPENSUBDIV
    const double osd = reporter.median("BM_OpenSubdiv_EvalPatches");
    std::printf("  %-34s %10.3e   grid / OpenSubdiv = %.1fx (today's: %.1fx)\n", "OpenSubdiv EvalPatches", osd,
                osd > 0 ? grid / osd : 0.0, osd > 0 ? old / osd : 0.0);
    std::printf("  OpenSubdiv vs gregfold positions: max difference %.2e (same surface)\n",
                osd_max_position_difference());
#else
    std::printf("  OpenSubdiv: not built (install libosd-dev and reconfigure)\n");
#endif
}

} // namespace

int main(int argc, char** argv) {
    // Unless told otherwise: 3 repetitions in random order, so that a change
    // in the machine's other load falls on every evaluator alike.
    std::vector<char*> args(argv, argv + argc);
    const bool repetitions_given = std::any_of(args.begin(), args.end(), [](const char* a) {
        return std::string(a).rfind("--benchmark_repetitions", 0) == 0;
    });
    static char repetitions[] = "--benchmark_repetitions=3";
    static char interleave[] = "--benchmark_enable_random_interleaving=true";
    if (!repetitions_given) {
        args.insert(args.begin() + 1, {repetitions, interleave});
    }
    int count = int(args.size());
    benchmark::Initialize(&count, args.data());
    if (benchmark::ReportUnrecognizedArguments(count, args.data())) return 1;
    std::printf("%d patches x %dx%d samples, positions + unit normals, one thread\n", kPatches, kGrid, kGrid);
    RateReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    print_summary(reporter);
    print_accuracy();
    return 0;
}
