// The garment frame's kernels one at a time, on the state of one frame of
// bench_frame's 10,000-patch garment (the synthetic sleeve on an arm capsule
// and a shoulder sphere, dual-quaternion skin): connect_all's vertex planes,
// edges and finiteness check (engine/core/src/connect_kernels.h), the body
// push of every group's point (push_out_points, one point at a time with
// push_out for scale), the held patches' areas (garment_area.h) and the
// skinning of the cage by class (skinning_detail.h). Each iteration restores
// its input (not timed). One thread; CPU time per call.
//
//   gregfold_bench_kernels [--benchmark_repetitions=3] [google-benchmark flags]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <numbers>
#include <span>
#include <vector>

#include <gregfold/body.h>
#include <gregfold/garment.h>
#include <gregfold/network.h>
#include <gregfold/sleeve.h>

#include "../../engine/core/src/connect_kernels.h"
#include "../../engine/core/src/garment_area.h"
#include "../../engine/core/src/skinning_detail.h"

using namespace gregfold;

namespace {

// bench_frame's garment_10k at frame 21 of its cycle's poses (the raise
// near 90 degrees, where the body pushes and the area step slides).
struct Frame {
    Garment g;
    std::vector<Patch> unconnected; // the network as connect_all finds it (the trial's input)
    std::vector<Patch> planed;      // after the vertex planes (the edges' input)
    std::vector<glm::vec3> points;  // each group's point, as push_each reads them
};

Frame make_frame() {
    SleeveDesc d;
    d.length *= 100.0f / float(d.along);
    d.around = 100;
    d.along = 100;
    BodyConstraintDesc body;
    body.capsules.push_back({1, {0.0f, 0.0f, 0.0f}, {0.0f, -4.4f * float(d.along) / 3.0f, 0.0f}, 0.72f});
    body.capsules.push_back({0, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f}, 0.8f});
    Frame f{garment_from_sleeve(make_sleeve(d).value(), body).value(), {}, {}, {}};
    const double raise = 90.0 * (1.0 - std::cos(0.1 * 21.0));
    ArmPose pose;
    pose.angle = float(raise * std::numbers::pi / 180.0);
    GarmentUpdateOptions o;
    o.g1_samples = 0;
    o.measure_area = false;
    o.measure_point_clearance = false;
    const std::array<glm::mat4, 2> joints = sleeve_joint_matrices(pose);
    if (!update_garment(f.g, joints, o)) std::abort();
    // The trial's input: the folded cage with every copy of a point set alike
    // (what the slide and the push leave).
    f.unconnected = f.g.folded.patches;
    for (Patch& p : f.unconnected) {
        for (int j = 1; j <= 2; ++j) {
            for (int i = 1; i <= 2; ++i) p.at(i, j, 1) = p.at(i, j, 0);
        }
    }
    f.planed = f.unconnected;
    detail::plane_vertices(f.planed.data(), f.g.plan, 0, f.g.plan.vertex_start.size() - 1);
    for (std::size_t group = 0; group < f.g.groups.size(); ++group) {
        const PointRef& r = f.g.groups.refs[f.g.groups.start[group]];
        f.points.push_back(f.unconnected[r.patch].points[r.point]);
    }
    return f;
}

Frame& frame() {
    static Frame f = make_frame();
    return f;
}

void restore(std::vector<Patch>& to, const std::vector<Patch>& from) { std::memcpy(to.data(), from.data(), from.size() * sizeof(Patch)); }

// Points of a that are not bitwise b's (for the vertex planes: how many
// edge points they move, each a scatter's lane).
std::size_t moved_points(const std::vector<Patch>& a, const std::vector<Patch>& b) {
    std::size_t n = 0;
    for (std::size_t p = 0; p < a.size(); ++p) {
        for (std::size_t i = 0; i < kPatchPoints; ++i) n += std::memcmp(&a[p].points[i], &b[p].points[i], sizeof(glm::vec3)) != 0 ? 1 : 0;
    }
    return n;
}

void BM_Kernel_PlaneVertices(benchmark::State& state) {
    Frame& f = frame();
    std::vector<Patch> work = f.unconnected;
    for (auto _ : state) {
        state.PauseTiming();
        restore(work, f.unconnected);
        state.ResumeTiming();
        const detail::VertexChunkResult r = detail::plane_vertices(work.data(), f.g.plan, 0, f.g.plan.vertex_start.size() - 1);
        benchmark::DoNotOptimize(r);
        benchmark::ClobberMemory();
    }
    state.counters["moved"] = double(moved_points(f.unconnected, f.planed));
}

// Edges whose boundary points are not bitwise the same on both patches (the
// edge kernel leaves them to connect_g1).
double unshared_edges(const std::vector<Patch>& patches, const std::vector<SharedEdge>& edges) {
    double n = 0.0;
    for (const SharedEdge& e : edges) {
        const EdgeIndices ia = edge_indices(e.ea), ib = edge_indices(e.eb);
        for (int t = 0; t < 4; ++t) {
            const int tb = e.reversed ? 3 - t : t;
            if (std::memcmp(&patches[e.a].points[std::size_t(ia.boundary[t])], &patches[e.b].points[std::size_t(ib.boundary[tb])],
                            sizeof(glm::vec3)) != 0) {
                n += 1.0;
                break;
            }
        }
    }
    return n;
}

void BM_Kernel_ConnectEdges(benchmark::State& state) {
    Frame& f = frame();
    std::vector<Patch> work = f.planed;
    const ConnectPlan& plan = f.g.plan;
    for (auto _ : state) {
        state.PauseTiming();
        restore(work, f.planed);
        state.ResumeTiming();
        int least_squares = 0;
        for (std::size_t s = 0; s + 1 < plan.segment_start.size(); ++s) {
            const std::uint32_t lo = plan.segment_start[s];
            const detail::EdgeRunResult r = detail::connect_edges(work.data(), work.size(), f.g.network.edges.data(),
                                                                  plan.edge_order.data() + lo, plan.segment_start[s + 1] - lo);
            least_squares += r.least_squares;
        }
        benchmark::DoNotOptimize(least_squares);
        benchmark::ClobberMemory();
    }
    state.counters["unshared"] = unshared_edges(f.planed, f.g.network.edges);
}

void BM_Kernel_FirstNonFinite(benchmark::State& state) {
    Frame& f = frame();
    for (auto _ : state) benchmark::DoNotOptimize(detail::first_non_finite(f.unconnected.data(), 0, f.unconnected.size()));
}

void push_points(benchmark::State& state, bool batch) {
    Frame& f = frame();
    std::vector<glm::vec3> work = f.points;
    const std::size_t k = f.g.posed_body.size();
    for (auto _ : state) {
        state.PauseTiming();
        std::copy(f.points.begin(), f.points.end(), work.begin());
        state.ResumeTiming();
        if (batch) {
            push_out_points(f.g.posed_body, f.g.body.clearance, f.g.margins, work);
        } else {
            for (std::size_t j = 0; j < work.size(); ++j) {
                work[j] = push_out(f.g.posed_body, work[j], f.g.body.clearance, std::span<const float>(f.g.margins).subspan(j * k, k));
            }
        }
        benchmark::ClobberMemory();
    }
    state.counters["points"] = double(work.size());
}
void BM_Kernel_PushOutPoints(benchmark::State& state) { push_points(state, true); }
void BM_Kernel_PushOutOneByOne(benchmark::State& state) { push_points(state, false); }

void BM_Kernel_HeldAreas(benchmark::State& state) {
    Frame& f = frame();
    const detail::PackedAreaRule& rule = detail::packed_area_rule();
    const std::vector<std::uint32_t>& held = f.g.area.held_patches;
    std::vector<double> out(held.size());
    for (auto _ : state) {
        detail::packed_patch_areas(f.g.network.patches.data(), held.data(), held.size(), rule, out.data());
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.counters["patches"] = double(held.size());
}

void BM_Kernel_SkinByClass(benchmark::State& state) {
    Frame& f = frame();
    Garment& g = f.g;
    std::vector<Patch> out(g.rest.patches.size());
    for (auto _ : state) {
        detail::skin_patches_by_class(g.rest.patches.data(), g.point_class.data(), g.class_motion.data(), g.class_translation.data(),
                                      out.data(), 0, out.size());
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
}

} // namespace

BENCHMARK(BM_Kernel_PlaneVertices)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Kernel_ConnectEdges)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Kernel_FirstNonFinite)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Kernel_PushOutPoints)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Kernel_PushOutOneByOne)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Kernel_HeldAreas)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Kernel_SkinByClass)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
