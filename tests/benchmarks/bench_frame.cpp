// The garment's per-frame CPU path at 10,000 patches, today's code against
// the library's, in the same run: a synthetic sleeve of 100 x 100 patches
// (make_sleeve, as bench_sleeve's synthetic case) moved by update_sleeve every
// frame, plus the copy into an upload buffer; connect_all alone on the same
// network; and, for scale, the sample's 8 x 3 sleeve. "Today's" is a verbatim copy, below, of the code before the
// per-frame kernels (the vertex planes and connect_g1 edge by edge, the
// scalar area rule, the sleeve update that calls them); the library's runs on
// one thread and on two (a small spinning pool passed as the plan's
// ParallelFor). The garment runtime's full path (update_garment: skin,
// fold, body constraint, area step, connect_all, surface check, the frame's
// figures) runs on the same 10,000-patch sleeve as a Garment, on an arm
// capsule along the whole sleeve and a shoulder sphere, on one thread and two,
// with its figures and without them (GarmentUpdateOptions), writing each
// frame into an upload buffer itself (GarmentUpdateOptions::upload; the
// HostCopy rows copy the network there after the frame instead, as the rows
// did up to session 7); its rows time a
// cycle of 8 frames over the raise (the summary divides by 8), and its
// Consecutive rows the same raise as 120 consecutive frames at 60 a second.
//
// One-thread rows report CPU time per frame; two-thread rows report wall
// time (the CPU time of the calling thread alone would hide the helper's).
// With --benchmark_repetitions=N the summary takes each row's fastest run.
// After the timings it checks that every path gives the same garment: the
// G1 error of the last frame, the area drift of every frame, and whether the
// control points are bitwise equal; and the garment runtime's 8 frames on
// one thread against two (and against a file of an earlier build's, with
// GREGFOLD_GARMENT_REFERENCE=FILE: written when missing, else compared), and
// the 120 consecutive frames on one thread against two.
//
//   gregfold_bench_frame [--benchmark_repetitions=5] [google-benchmark flags]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include <glm/geometric.hpp>

#include <gregfold/garment.h>
#include <gregfold/gpu/gregory_basis.h>
#include <gregfold/network.h>
#include <gregfold/sleeve.h>

using namespace gregfold;

// The core's hook (engine/core/src/connect_kernels.h): which instruction
// set's copy of connect_all's kernels runs (1 baseline, 3 AVX2, 4 AVX-512).
namespace gregfold::detail {
int set_kernel_isa(int highest);
}

namespace today {

// ---- network.cpp's connect_all(network, plan) before the kernels.
constexpr int kCornerPoint[4] = {point_index(0, 0), point_index(3, 0), point_index(3, 3), point_index(0, 3)};
constexpr int kCornerEdgePoint[4][2] = {{point_index(1, 0), point_index(0, 1)},
                                        {point_index(2, 0), point_index(3, 1)},
                                        {point_index(2, 3), point_index(3, 2)},
                                        {point_index(1, 3), point_index(0, 2)}};

glm::dvec3 corner_normal(const Patch& p, int corner) {
    const glm::dvec3 v(p.points[kCornerPoint[corner]]);
    const glm::dvec3 eu(p.points[kCornerEdgePoint[corner][0]]);
    const glm::dvec3 ev(p.points[kCornerEdgePoint[corner][1]]);
    const glm::dvec3 du = (corner == 0 || corner == 3) ? eu - v : v - eu;
    const glm::dvec3 dv = (corner == 0 || corner == 1) ? ev - v : v - ev;
    return glm::cross(du, dv);
}

Result<ConnectReport> connect_all(PatchNetwork& network, const ConnectPlan& plan) {
    ConnectReport report;
    for (std::size_t vtx = 0; vtx + 1 < plan.vertex_start.size(); ++vtx) {
        const std::uint32_t first = plan.vertex_start[vtx], last = plan.vertex_start[vtx + 1];
        ++report.shared_vertices;
        const std::uint32_t c0 = plan.corners[first];
        const glm::dvec3 v(network.patches[c0 / 4].points[kCornerPoint[c0 % 4]]);
        glm::dvec3 normal(0.0);
        for (std::uint32_t i = first; i < last; ++i) {
            const std::uint32_t c = plan.corners[i];
            const glm::dvec3 nc = corner_normal(network.patches[c / 4], int(c % 4));
            const double len = glm::length(nc);
            if (len > 0.0) normal += double(plan.orientation[i]) / len * nc;
        }
        const double len = glm::length(normal);
        if (!(len > 1e-9)) {
            ++report.degenerate_vertices;
            continue;
        }
        normal /= len;
        for (std::uint32_t i = first; i < last; ++i) {
            const std::uint32_t c = plan.corners[i];
            Patch& p = network.patches[c / 4];
            for (int idx : kCornerEdgePoint[c % 4]) {
                const glm::dvec3 e(p.points[idx]);
                const double off = glm::dot(e - v, normal);
                if (std::abs(off) <= 1e-6 * glm::length(e - v)) continue;
                report.max_vertex_move = std::max(report.max_vertex_move, std::abs(off));
                p.points[idx] = glm::vec3(e - off * normal);
            }
        }
    }
    for (std::size_t i = 0; i < network.edges.size(); ++i) {
        const SharedEdge& e = network.edges[i];
        G1Options keep_points;
        keep_points.project_end_points = false;
        Result<G1Connection> r =
            connect_g1(network.patches[e.a], e.ea, network.patches[e.b], e.eb, e.reversed, keep_points);
        if (!r) return r.error();
        if (r.value().least_squares) ++report.least_squares_edges;
    }
    return report;
}

// ---- measure.cpp's area rule and detail::patch_area before the kernels.
struct AreaRule {
    int nodes = 0;
    std::vector<double> weight, wu, wv;
};

// measure.cpp's Gauss-Legendre nodes (Newton's method on the Legendre polynomial).
void gauss_rule(int n, double* x, double* w) {
    for (int i = 0; i < n; ++i) {
        double t = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
        double dp = 1.0;
        for (int it = 0; it < 100; ++it) {
            double p0 = 1.0, p1 = t;
            for (int k = 2; k <= n; ++k) {
                const double p2 = ((2.0 * k - 1.0) * t * p1 - (k - 1.0) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            dp = n * (t * p1 - p0) / (t * t - 1.0);
            const double dx = p1 / dp;
            t -= dx;
            if (std::abs(dx) < 1e-16) break;
        }
        x[i] = t;
        w[i] = 2.0 / ((1.0 - t * t) * dp * dp);
    }
}

const AreaRule& area_rule_4x4_on_2x2() {
    static const AreaRule rule = [] {
        AreaRule r;
        double x[4], w[4];
        gauss_rule(4, x, w);
        const double h = 0.5;
        for (int cj = 0; cj < 2; ++cj) {
            for (int ci = 0; ci < 2; ++ci) {
                for (int j = 0; j < 4; ++j) {
                    for (int i = 0; i < 4; ++i) {
                        const double u = h * (ci + 0.5 * (x[i] + 1.0)), v = h * (cj + 0.5 * (x[j] + 1.0));
                        double wt[20], wu[20], wv[20];
                        gf_gregory_basis<double>(u, v, wt, wu, wv);
                        r.weight.push_back(w[i] * w[j] * 0.25 * h * h);
                        r.wu.insert(r.wu.end(), wu, wu + 20);
                        r.wv.insert(r.wv.end(), wv, wv + 20);
                        ++r.nodes;
                    }
                }
            }
        }
        return r;
    }();
    return rule;
}

double patch_area(const Patch& patch, const AreaRule& rule) {
    const glm::dvec3 origin(patch.points[0]);
    glm::dvec3 rel[20];
    for (int k = 0; k < 20; ++k) rel[k] = glm::dvec3(patch.points[std::size_t(k)]) - origin;
    double area = 0.0;
    for (int n = 0; n < rule.nodes; ++n) {
        glm::dvec3 du(0.0), dv(0.0);
        const double* wu = rule.wu.data() + std::size_t(n) * 20;
        const double* wv = rule.wv.data() + std::size_t(n) * 20;
        for (int k = 1; k < 20; ++k) {
            du += wu[k] * rel[k];
            dv += wv[k] * rel[k];
        }
        area += rule.weight[std::size_t(n)] * glm::length(glm::cross(du, dv));
    }
    return area;
}

// ---- sleeve.cpp's update_sleeve before the kernels (same Sleeve, same steps).
glm::vec3 rotate(const glm::vec3& v, const glm::vec3& k, float c, float s) {
    return v * c + glm::cross(k, v) * s + k * (glm::dot(k, v) * (1.0f - c));
}

glm::vec3& at(Sleeve& s, int ring, int column) {
    return s.lattice[std::size_t(ring) * std::size_t(s.columns) +
                     std::size_t((column % s.columns + s.columns) % s.columns)];
}

void pack(Sleeve& s, PatchNetwork& into) {
    const int around = s.desc.around;
    const int rows = int(into.patches.size()) / around;
    for (int q = 0; q < rows; ++q) {
        for (int k = 0; k < around; ++k) {
            Patch& p = into.patches[std::size_t(q * around + k)];
            for (int j = 0; j < 4; ++j) {
                for (int i = 0; i < 4; ++i) {
                    const glm::vec3& v = at(s, 3 * q + j, 3 * k + i);
                    p.at(i, j, 0) = v;
                    if ((i == 1 || i == 2) && (j == 1 || j == 2)) p.at(i, j, 1) = v;
                }
            }
        }
    }
}

double seam_rows_area(const Sleeve& s, const PatchNetwork& net) {
    double area = 0.0;
    const std::size_t n = std::size_t((s.desc.fold_row + 1) * s.desc.around);
    const AreaRule& rule = area_rule_4x4_on_2x2();
    for (std::size_t p = 0; p < n; ++p) area += patch_area(net.patches[p], rule);
    return area;
}

Result<SleeveUpdate> update_sleeve(Sleeve& s, const ArmPose& pose, double drive) {
    const SleeveDesc& d = s.desc;
    const glm::vec3 k = pose.rotation_axis / glm::length(pose.rotation_axis);
    SleeveUpdate out;
    out.fold_amount = double(d.max_fold) * std::clamp(drive, 0.0, 1.0);
    for (int r = 0; r < s.rings; ++r) {
        const float a = s.ring_weight[std::size_t(r)] * pose.angle;
        const float c = std::cos(a), sn = std::sin(a);
        for (int col = 0; col < s.columns; ++col) {
            const std::size_t i = std::size_t(r) * std::size_t(s.columns) + std::size_t(col);
            s.lattice[i] = pose.joint + rotate(s.rest[i] - pose.joint, k, c, sn);
        }
    }
    const int seam = 3 * d.fold_row;
    const float ca = std::cos(pose.angle), sa = std::sin(pose.angle);
    const glm::vec3 arm_axis = rotate(d.axis, k, ca, sa);
    for (int v = 0; v < d.around; ++v) {
        const int col = 3 * v;
        const glm::vec3 V = at(s, seam, col), A = at(s, seam - 1, col), B = at(s, seam + 1, col);
        const glm::vec3 ring_tangent = at(s, seam, col + 1) - at(s, seam, col - 1);
        const glm::vec3 across = B - A;
        glm::vec3 n = glm::cross(ring_tangent, across);
        n /= glm::length(n);
        const glm::vec3 dir = glm::normalize(across - glm::dot(across, n) * n);
        const float t = float(out.fold_amount) * s.fold_weight[std::size_t(v)];
        const glm::vec3 moved = A + t * glm::length(A - V) * (dir + d.lift_ratio * n);
        at(s, seam - 1, col) = moved;
        if (d.seam_correction) at(s, seam + 1, col) = 2.0f * V - moved;
    }
    const std::size_t ring_size = std::size_t(s.columns);
    auto apply_slide = [&](double lambda, double previous) {
        const glm::vec3 step = float(lambda - previous) * arm_axis;
        for (int r = 0; r <= seam - 3; ++r) {
            for (std::size_t c = 0; c < ring_size; ++c) s.lattice[std::size_t(r) * ring_size + c] += step;
        }
        for (int r = seam + 3; r < s.rings; ++r) {
            for (std::size_t c = 0; c < ring_size; ++c) s.lattice[std::size_t(r) * ring_size + c] -= step;
        }
    };
    auto area_error = [&]() -> Result<double> {
        pack(s, s.seam_rows);
        if (Result<ConnectReport> r = today::connect_all(s.seam_rows, s.seam_rows_plan); !r) return r.error();
        return (seam_rows_area(s, s.seam_rows) - s.rest_area) / s.rest_area;
    };
    double l0 = 0.0;
    Result<double> e0 = area_error();
    if (!e0) return e0.error();
    double f0 = e0.value();
    const double circumference = 2.0 * std::numbers::pi * double(d.radius);
    double l1 = f0 * s.rest_area / (2.0 * circumference);
    double current = 0.0, f1 = f0;
    out.area_iterations = 1;
    for (int it = 0; it < 8 && std::abs(f1) > 2e-5; ++it) {
        apply_slide(l1, current);
        current = l1;
        Result<double> e1 = area_error();
        if (!e1) return e1.error();
        f1 = e1.value();
        ++out.area_iterations;
        if (std::abs(f1) <= 2e-5 || f1 == f0) break;
        const double limit = 0.5 * double(d.length) / double(d.along);
        const double next = std::clamp(l1 - f1 * (l1 - l0) / (f1 - f0), -limit, limit);
        l0 = l1;
        f0 = f1;
        l1 = next;
    }
    out.slide = current;
    out.area_drift = f1;
    pack(s, s.network);
    if (Result<ConnectReport> r = today::connect_all(s.network, s.plan); !r) return r.error();
    return out;
}

} // namespace today

namespace {

// A host's job system stand-in: `workers` threads that spin briefly, then
// sleep, waiting for work; the calling thread takes part. Chunks are claimed
// with a compare-and-swap on (job, next chunk), so a helper that wakes late
// can never take a chunk of a later job.
class SpinPool {
public:
    explicit SpinPool(int workers) {
        for (int i = 0; i < workers; ++i) threads_.emplace_back([this] { work_loop(); });
    }
    ~SpinPool() {
        stop_.store(true);
        job_.fetch_add(1);
        job_.notify_all();
        for (std::thread& t : threads_) t.join();
    }
    ParallelFor parallel_for() { return {&SpinPool::run, this}; }

private:
    static void run(void* host, std::size_t count, ParallelFor::Task task, void* data) {
        auto& pool = *static_cast<SpinPool*>(host);
        pool.task_ = task;
        pool.data_ = data;
        pool.count_ = count;
        pool.done_.store(0, std::memory_order_relaxed);
        const std::uint64_t job = pool.job_.load(std::memory_order_relaxed) + 1;
        pool.next_.store(job << 32, std::memory_order_release);
        pool.job_.store(job, std::memory_order_release);
        if (pool.sleepers_.load() > 0) pool.job_.notify_all();
        pool.take_chunks(job);
        while (pool.done_.load(std::memory_order_acquire) < count) std::this_thread::yield();
    }
    void take_chunks(std::uint64_t job) {
        std::uint64_t v = next_.load(std::memory_order_acquire);
        for (;;) {
            if ((v >> 32) != job || (v & 0xffffffffu) >= count_) return;
            if (!next_.compare_exchange_weak(v, v + 1, std::memory_order_acq_rel)) continue;
            task_(data_, std::size_t(v & 0xffffffffu));
            done_.fetch_add(1, std::memory_order_release);
            v = next_.load(std::memory_order_acquire);
        }
    }
    // Polls of the job counter before sleeping: about 0.1 ms here, longer
    // than the garment frame's serial stretches (the area step's region
    // trials), so the helper is awake for the next loop instead of paying a
    // wake-up (tens of us, more on a loaded VM) at each.
    static constexpr int kSpins = 200000;
    void work_loop() {
        std::uint64_t seen = 0;
        while (!stop_.load()) {
            std::uint64_t job = job_.load(std::memory_order_acquire);
            for (int spin = 0; job == seen && spin < kSpins; ++spin) job = job_.load(std::memory_order_acquire);
            if (job == seen) {
                sleepers_.fetch_add(1);
                job_.wait(seen);
                sleepers_.fetch_sub(1);
                continue;
            }
            seen = job;
            take_chunks(job);
        }
    }
    std::vector<std::thread> threads_;
    std::atomic<std::uint64_t> job_{0}, next_{0};
    std::atomic<std::size_t> done_{0};
    std::atomic<int> sleepers_{0};
    std::atomic<bool> stop_{false};
    ParallelFor::Task task_ = nullptr;
    void* data_ = nullptr;
    std::size_t count_ = 0;
};

SleeveDesc synthetic_desc(int around = 100, int along = 100) {
    SleeveDesc d; // the shoulder sample's sleeve, `along` rows of its row length, `around` patches around
    d.length *= float(along) / float(d.along);
    d.around = around;
    d.along = along;
    return d;
}

// The raise at `phase` of its cycle: 0 degrees at 0, 180 at pi, 0 again at 2 pi.
ArmPose pose_of_phase(double phase, double& drive) {
    const double raise = 90.0 * (1.0 - std::cos(phase));
    ArmPose pose;
    pose.angle = float(raise * std::numbers::pi / 180.0);
    drive = raise / 180.0;
    return pose;
}

ArmPose pose_of_frame(int f, double& drive) { return pose_of_phase(0.1 * double(f), drive); }

enum class Path { today, library };

void frame_path(benchmark::State& state, Path path, int threads, int around = 100, int along = 100) {
    Sleeve s = make_sleeve(synthetic_desc(around, along)).value();
    SpinPool pool(threads - 1);
    if (threads > 1) s.plan.parallel_for = s.seam_rows_plan.parallel_for = pool.parallel_for();
    std::vector<Patch> upload(s.network.patches.size()); // stands in for the mapped GPU region
    int f = 0;
    for (auto _ : state) {
        double drive = 0.0;
        const ArmPose pose = pose_of_frame(f++, drive);
        Result<SleeveUpdate> u = path == Path::today ? today::update_sleeve(s, pose, drive) : update_sleeve(s, pose, drive);
        if (!u) state.SkipWithError(u.error().message.c_str());
        std::memcpy(upload.data(), s.network.patches.data(), upload.size() * sizeof(Patch));
        benchmark::DoNotOptimize(upload.data());
        benchmark::ClobberMemory();
    }
    state.counters["patches"] = double(upload.size());
}

// connect_all alone: each iteration restores the packed, unconnected network
// of one frame (not timed) and connects it.
void connect_path(benchmark::State& state, Path path, int threads) {
    Sleeve s = make_sleeve(synthetic_desc()).value();
    double drive = 0.0;
    if (!update_sleeve(s, pose_of_frame(20, drive), drive)) state.SkipWithError("update_sleeve failed");
    std::vector<Patch> packed = s.network.patches;
    for (Patch& p : packed) { // as pack() leaves them: every interior twin pair equal
        for (int j = 1; j <= 2; ++j) {
            for (int i = 1; i <= 2; ++i) p.at(i, j, 1) = p.at(i, j, 0);
        }
    }
    SpinPool pool(threads - 1);
    if (threads > 1) s.plan.parallel_for = pool.parallel_for();
    for (auto _ : state) {
        state.PauseTiming();
        std::memcpy(s.network.patches.data(), packed.data(), packed.size() * sizeof(Patch));
        state.ResumeTiming();
        Result<ConnectReport> r = path == Path::today ? today::connect_all(s.network, s.plan) : connect_all(s.network, s.plan);
        if (!r) state.SkipWithError(r.error().message.c_str());
        benchmark::ClobberMemory();
    }
    state.counters["edges"] = double(s.network.edges.size());
}

// update_garment on the 10,000-patch sleeve: the sample's arm (a capsule of
// radius 0.72 from the shoulder joint, here as long as the sleeve) and its
// shoulder ball (a sphere of 0.8), the dual-quaternion skin, the frame's
// figures with their G1 measure (3 points an edge, the default).
Garment garment_10k() {
    const SleeveDesc d = synthetic_desc();
    BodyConstraintDesc body;
    body.capsules.push_back({1, {0.0f, 0.0f, 0.0f}, {0.0f, -4.4f * float(d.along) / 3.0f, 0.0f}, 0.72f});
    body.capsules.push_back({0, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f}, 0.8f});
    return garment_from_sleeve(make_sleeve(d).value(), body).value();
}

// One iteration is kGarmentCycle frames, the raise from 0 to 180 degrees
// and back in steps of 0.7 rad of pose_of_frame's phase (the poses
// run_frames checks): the frames' costs differ (1 to 12 area trials), so a
// fixed cycle keeps the mix the same whatever the iteration count.
constexpr int kGarmentCycle = 8;

// The same raise as a game shows it, frame after frame at 60 frames a
// second: 0 to 180 degrees in one second and back in the next, 120 frames
// a cycle (consecutive frames 1.5 degrees apart at most), where the 8
// frames above are up to 60 degrees apart: what a frame costs in a game.
constexpr int kConsecutiveCycle = 120;

enum class Motion { far_apart, consecutive };

int cycle_of(Motion m) { return m == Motion::far_apart ? kGarmentCycle : kConsecutiveCycle; }

std::array<glm::mat4, 2> joints_of_frame(Motion m, int f) {
    double drive = 0.0;
    const ArmPose pose = m == Motion::far_apart ? pose_of_frame(7 * f, drive)
                                                : pose_of_phase(2.0 * std::numbers::pi * double(f) / double(kConsecutiveCycle), drive);
    return sleeve_joint_matrices(pose);
}

enum class Upload { by_the_frame, host_copy };

void garment_path(benchmark::State& state, int threads, const GarmentUpdateOptions& options = {}, Motion motion = Motion::far_apart,
                  Upload how = Upload::by_the_frame) {
    Garment g = garment_10k();
    SpinPool pool(threads - 1);
    if (threads > 1) g.plan.parallel_for = pool.parallel_for();
    // Stands in for the mapped GPU region: update_garment writes the frame's
    // control points there itself, in its last pass over them
    // (GarmentUpdateOptions::upload), or (host_copy, as sessions up to 7
    // timed it) the host copies the network there after the frame.
    std::vector<Patch> upload(g.network.patches.size());
    GarmentUpdateOptions with_upload = options;
    if (how == Upload::by_the_frame) with_upload.upload = upload;
    double evaluations = 0.0, region_trials = 0.0;
    const int cycle = cycle_of(motion);
    for (auto _ : state) {
        for (int f = 0; f < cycle; ++f) {
            const std::array<glm::mat4, 2> joints = joints_of_frame(motion, f);
            Result<GarmentFrame> u = update_garment(g, joints, with_upload);
            if (!u) state.SkipWithError(u.error().message.c_str());
            evaluations += u ? double(u.value().area_evaluations) : 0.0;
            region_trials += u ? double(u.value().region_trials) : 0.0;
            if (how == Upload::host_copy) std::memcpy(upload.data(), g.network.patches.data(), upload.size() * sizeof(Patch));
            benchmark::DoNotOptimize(upload.data());
            benchmark::ClobberMemory();
        }
    }
    const double frames = double(cycle * std::max<benchmark::IterationCount>(state.iterations(), 1));
    state.counters["patches"] = double(upload.size());
    state.counters["area_trials"] = evaluations / frames;
    state.counters["region_trials"] = region_trials / frames;
}

// The frame without its figures (GarmentUpdateOptions): no G1 measure, no
// whole-garment area, no point clearance.
GarmentUpdateOptions without_figures() {
    GarmentUpdateOptions o;
    o.g1_samples = 0;
    o.measure_area = false;
    o.measure_point_clearance = false;
    return o;
}

void BM_SampleFrame_Today(benchmark::State& s) { frame_path(s, Path::today, 1, 8, 3); }
void BM_SampleFrame_Library_1Thread(benchmark::State& s) { frame_path(s, Path::library, 1, 8, 3); }
void BM_Frame_Today(benchmark::State& s) { frame_path(s, Path::today, 1); }
void BM_Frame_Library_1Thread(benchmark::State& s) { frame_path(s, Path::library, 1); }
void BM_Frame_Library_2Threads(benchmark::State& s) { frame_path(s, Path::library, 2); }
void BM_Garment_1Thread(benchmark::State& s) { garment_path(s, 1); }
void BM_Garment_2Threads(benchmark::State& s) { garment_path(s, 2); }
void BM_GarmentNoFigures_1Thread(benchmark::State& s) { garment_path(s, 1, without_figures()); }
void BM_GarmentNoFigures_2Threads(benchmark::State& s) { garment_path(s, 2, without_figures()); }
void BM_GarmentConsecutive_1Thread(benchmark::State& s) { garment_path(s, 1, {}, Motion::consecutive); }
void BM_GarmentConsecutive_2Threads(benchmark::State& s) { garment_path(s, 2, {}, Motion::consecutive); }
void BM_GarmentConsecutiveNoFigures_1Thread(benchmark::State& s) { garment_path(s, 1, without_figures(), Motion::consecutive); }
void BM_GarmentConsecutiveNoFigures_2Threads(benchmark::State& s) { garment_path(s, 2, without_figures(), Motion::consecutive); }
// As sessions up to 7 timed it: the host copies the network after the frame.
void BM_GarmentConsecutiveNoFiguresHostCopy_1Thread(benchmark::State& s) {
    garment_path(s, 1, without_figures(), Motion::consecutive, Upload::host_copy);
}
void BM_GarmentConsecutiveNoFiguresHostCopy_2Threads(benchmark::State& s) {
    garment_path(s, 2, without_figures(), Motion::consecutive, Upload::host_copy);
}
void BM_ConnectAll_Today(benchmark::State& s) { connect_path(s, Path::today, 1); }
void BM_ConnectAll_Library_1Thread(benchmark::State& s) { connect_path(s, Path::library, 1); }
void BM_ConnectAll_Library_2Threads(benchmark::State& s) { connect_path(s, Path::library, 2); }
BENCHMARK(BM_SampleFrame_Today)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SampleFrame_Library_1Thread)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Frame_Today)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Frame_Library_1Thread)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Frame_Library_2Threads)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_Garment_1Thread)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Garment_2Threads)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_GarmentNoFigures_1Thread)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GarmentNoFigures_2Threads)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_GarmentConsecutive_1Thread)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GarmentConsecutive_2Threads)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_GarmentConsecutiveNoFigures_1Thread)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GarmentConsecutiveNoFigures_2Threads)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_GarmentConsecutiveNoFiguresHostCopy_1Thread)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GarmentConsecutiveNoFiguresHostCopy_2Threads)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_ConnectAll_Today)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ConnectAll_Library_1Thread)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ConnectAll_Library_2Threads)->Unit(benchmark::kMicrosecond)->UseRealTime();

// Keeps each benchmark's fastest repetition (--benchmark_repetitions=N): on
// a machine shared with other work the fastest is the least disturbed.
class TimeReporter : public benchmark::ConsoleReporter {
public:
    std::map<std::string, double> cpu_us, wall_us;
    void ReportRuns(const std::vector<Run>& runs) override {
        for (const Run& r : runs) {
            if (r.run_type != Run::RT_Iteration) continue;
            keep_min(cpu_us, r.run_name.function_name, r.GetAdjustedCPUTime());
            keep_min(wall_us, r.run_name.function_name, r.GetAdjustedRealTime());
        }
        ConsoleReporter::ReportRuns(runs);
    }

private:
    static void keep_min(std::map<std::string, double>& m, const std::string& name, double t) {
        auto [it, fresh] = m.emplace(name, t);
        if (!fresh) it->second = std::min(it->second, t);
    }
};

// The same frames on every path: G1 error of the last, area drift of each,
// and the points compared bit for bit.
struct Outcome {
    std::vector<Patch> patches;
    std::vector<double> drift;
    double g1 = 0.0;
};

Outcome run_frames(Path path, int threads, int frames) {
    Sleeve s = make_sleeve(synthetic_desc()).value();
    SpinPool pool(threads - 1);
    if (threads > 1) s.plan.parallel_for = s.seam_rows_plan.parallel_for = pool.parallel_for();
    Outcome out;
    for (int f = 0; f < frames; ++f) {
        double drive = 0.0;
        const ArmPose pose = pose_of_frame(f * 7, drive);
        Result<SleeveUpdate> u = path == Path::today ? today::update_sleeve(s, pose, drive) : update_sleeve(s, pose, drive);
        out.drift.push_back(u ? u.value().area_drift : std::nan(""));
    }
    out.patches = s.network.patches;
    Result<double> g1 = max_g1_error_degrees(s.network);
    out.g1 = g1 ? g1.value() : std::nan("");
    return out;
}

std::size_t differing_floats(const std::vector<Patch>& x, const std::vector<Patch>& y) {
    std::size_t n = 0;
    for (std::size_t p = 0; p < std::min(x.size(), y.size()); ++p) {
        for (int k = 0; k < kPatchPoints; ++k) {
            for (int c = 0; c < 3; ++c) n += std::memcmp(&x[p].points[k][c], &y[p].points[k][c], sizeof(float)) != 0;
        }
    }
    return n;
}

// The garment path's 8 frames (garment_path's cycle, with its figures) on
// `threads` threads: every frame's control points and figures.
struct GarmentOutcome {
    std::vector<Patch> patches;  // frame after frame
    std::vector<double> figures; // per frame: G1, area drift, held drift, point and surface clearance, slide, trials, re-runs
};

GarmentOutcome garment_frames(int threads) {
    Garment g = garment_10k();
    SpinPool pool(threads - 1);
    if (threads > 1) g.plan.parallel_for = pool.parallel_for();
    GarmentOutcome out;
    for (int f = 0; f < kGarmentCycle; ++f) {
        double drive = 0.0;
        Result<GarmentFrame> u = update_garment(g, sleeve_joint_matrices(pose_of_frame(7 * f, drive)));
        const GarmentFrame r = u ? u.value() : GarmentFrame{};
        out.figures.insert(out.figures.end(), {r.max_g1_error_degrees, r.area_drift_percent, r.held_area_drift_percent, r.min_point_clearance,
                                               r.min_surface_clearance, r.slide, double(r.area_evaluations), double(r.surface_iterations)});
        out.patches.insert(out.patches.end(), g.network.patches.begin(), g.network.patches.end());
    }
    return out;
}

// The garment's frames on one thread against two, and, where the
// environment names a file (GREGFOLD_GARMENT_REFERENCE), against the one
// thread frames written there by an earlier build (written when missing).
void print_garment_bits() {
    const GarmentOutcome one = garment_frames(1), two = garment_frames(2);
    double g1 = 0.0, drift = 0.0, held = 0.0, trials = 0.0;
    for (std::size_t f = 0; f < one.figures.size(); f += 8) {
        g1 = std::max(g1, one.figures[f]);
        drift = std::max(drift, std::abs(one.figures[f + 1]));
        held = std::max(held, std::abs(one.figures[f + 2]));
        trials += one.figures[f + 6];
    }
    std::printf("  garment runtime over its %d frames: max G1 %.3e deg, largest |area drift| %.3e%%, |held drift| %.3e%%, %.2f area "
                "trials a frame; 2 threads vs 1: %zu of %zu floats differ, figures %s\n",
                kGarmentCycle, g1, drift, held, trials / kGarmentCycle, differing_floats(one.patches, two.patches),
                one.patches.size() * kPatchPoints * 3,
                std::memcmp(one.figures.data(), two.figures.data(), one.figures.size() * sizeof(double)) == 0 ? "equal" : "DIFFER");
    const char* path = std::getenv("GREGFOLD_GARMENT_REFERENCE");
    if (path == nullptr) return;
    GarmentOutcome ref{std::vector<Patch>(one.patches.size()), std::vector<double>(one.figures.size())};
    if (FILE* in = std::fopen(path, "rb")) {
        const bool read = std::fread(ref.patches.data(), sizeof(Patch), ref.patches.size(), in) == ref.patches.size() &&
                          std::fread(ref.figures.data(), sizeof(double), ref.figures.size(), in) == ref.figures.size();
        std::fclose(in);
        float largest = 0.0f;
        for (std::size_t p = 0; read && p < ref.patches.size(); ++p) {
            for (int k = 0; k < kPatchPoints; ++k) largest = std::max(largest, glm::length(ref.patches[p].points[k] - one.patches[p].points[k]));
        }
        std::printf("  against %s: %s%zu floats differ (largest move %.3e), figures %s\n", path, read ? "" : "unreadable; ",
                    differing_floats(ref.patches, one.patches), double(largest),
                    std::memcmp(ref.figures.data(), one.figures.data(), one.figures.size() * sizeof(double)) == 0 ? "equal" : "DIFFER");
        return;
    }
    if (FILE* out = std::fopen(path, "wb")) {
        std::fwrite(one.patches.data(), sizeof(Patch), one.patches.size(), out);
        std::fwrite(one.figures.data(), sizeof(double), one.figures.size(), out);
        std::fclose(out);
        std::printf("  wrote the garment's frames to %s\n", path);
    }
}

// The consecutive frames (garment_path's Motion::consecutive) on one thread
// and on two side by side: the floats and figures that differ over the
// cycle, the largest G1 error and area drifts, the trials a frame.
void print_consecutive_bits() {
    Garment one = garment_10k(), two = garment_10k();
    SpinPool pool(1);
    two.plan.parallel_for = pool.parallel_for();
    std::size_t floats = 0, figures = 0;
    double g1 = 0.0, drift = 0.0, held = 0.0, trials = 0.0, regions = 0.0, reruns = 0.0;
    for (int f = 0; f < kConsecutiveCycle; ++f) {
        const std::array<glm::mat4, 2> joints = joints_of_frame(Motion::consecutive, f);
        const Result<GarmentFrame> a = update_garment(one, joints), b = update_garment(two, joints);
        if (!a || !b) {
            std::printf("  consecutive frames: frame %d failed: %s\n", f, (!a ? a.error() : b.error()).message.c_str());
            return;
        }
        const GarmentFrame& x = a.value();
        const GarmentFrame& y = b.value();
        const double fx[] = {x.max_g1_error_degrees, x.area_drift_percent, x.held_area_drift_percent, x.min_point_clearance,
                             x.min_surface_clearance, x.slide, double(x.area_evaluations), double(x.surface_iterations)};
        const double fy[] = {y.max_g1_error_degrees, y.area_drift_percent, y.held_area_drift_percent, y.min_point_clearance,
                             y.min_surface_clearance, y.slide, double(y.area_evaluations), double(y.surface_iterations)};
        figures += std::memcmp(fx, fy, sizeof(fx)) != 0;
        floats += differing_floats(one.network.patches, two.network.patches);
        g1 = std::max(g1, x.max_g1_error_degrees);
        drift = std::max(drift, std::abs(x.area_drift_percent));
        held = std::max(held, std::abs(x.held_area_drift_percent));
        trials += double(x.area_evaluations);
        regions += double(x.region_trials);
        reruns += double(x.surface_iterations);
    }
    std::printf("  garment runtime over %d consecutive frames: max G1 %.3e deg, largest |area drift| %.3e%%, |held drift| %.3e%%, "
                "%.2f area trials a frame (%.2f of them on the region alone), %.2f surface re-runs; 2 threads vs 1: %zu floats and %zu frames' "
                "figures differ\n",
                kConsecutiveCycle, g1, drift, held, trials / kConsecutiveCycle, regions / kConsecutiveCycle, reruns / kConsecutiveCycle, floats,
                figures);
}

void print_summary(TimeReporter& rep) {
    auto cpu = [&](const char* n) { return rep.cpu_us[n]; };
    auto wall = [&](const char* n) { return rep.wall_us[n]; };
    std::printf("\nsummary, 10,000-patch sleeve, fastest of the repetitions (one thread: CPU time per frame; two "
                "threads: wall time per frame); connect_all's kernels for x86-64 level %d\n",
                gregfold::detail::set_kernel_isa(4));
    for (const char* what : {"Frame", "ConnectAll"}) {
        const std::string b = std::string("BM_") + what;
        const double today_cpu = cpu((b + "_Today").c_str()), one_cpu = cpu((b + "_Library_1Thread").c_str());
        const double one_wall = wall((b + "_Library_1Thread").c_str()), two_wall = wall((b + "_Library_2Threads").c_str());
        std::printf("  %-11s today %8.1f us CPU | library, 1 thread %8.1f us CPU (%.2fx), %8.1f us wall | "
                    "2 threads %8.1f us wall (%.2fx the 1-thread wall)\n",
                    std::strcmp(what, "Frame") == 0 ? "whole frame" : "connect_all", today_cpu, one_cpu,
                    today_cpu / one_cpu, one_wall, two_wall, one_wall / two_wall);
    }
    for (const char* what : {"Garment", "GarmentNoFigures", "GarmentConsecutive", "GarmentConsecutiveNoFigures", "GarmentConsecutiveNoFiguresHostCopy"}) {
        const std::string b = std::string("BM_") + what;
        const bool consecutive = b.find("Consecutive") != std::string::npos, figures = b.find("NoFigures") == std::string::npos;
        const bool host_copy = b.find("HostCopy") != std::string::npos;
        const double cycle = consecutive ? kConsecutiveCycle : kGarmentCycle;
        const double one_cpu = cpu((b + "_1Thread").c_str()) / cycle, one_wall = wall((b + "_1Thread").c_str()) / cycle;
        const double two_wall = wall((b + "_2Threads").c_str()) / cycle;
        std::printf("  garment runtime (update_garment, 10,000 patches, arm capsule and shoulder sphere%s, %s, %s), a frame: "
                    "1 thread %8.1f us CPU, %8.1f us wall | 2 threads %8.1f us wall (%.2fx the 1-thread wall)\n",
                    figures ? ", with its figures" : ", figures off", consecutive ? "120 consecutive frames" : "8 far-apart frames",
                    host_copy ? "the host copying the network to upload after it" : "writing the upload itself", one_cpu, one_wall, two_wall,
                    one_wall / two_wall);
    }
    std::printf("  the sample's sleeve (24 patches): today %.1f us CPU | library, 1 thread %.1f us CPU (%.2fx)\n",
                cpu("BM_SampleFrame_Today"), cpu("BM_SampleFrame_Library_1Thread"),
                cpu("BM_SampleFrame_Today") / cpu("BM_SampleFrame_Library_1Thread"));
    const int frames = 12;
    const Outcome t = run_frames(Path::today, 1, frames), one = run_frames(Path::library, 1, frames),
                  two = run_frames(Path::library, 2, frames);
    double worst_drift[3] = {0.0, 0.0, 0.0};
    for (int f = 0; f < frames; ++f) {
        worst_drift[0] = std::max(worst_drift[0], std::abs(t.drift[std::size_t(f)]));
        worst_drift[1] = std::max(worst_drift[1], std::abs(one.drift[std::size_t(f)]));
        worst_drift[2] = std::max(worst_drift[2], std::abs(two.drift[std::size_t(f)]));
    }
    std::printf("  over %d frames: max G1 error of the last frame today %.3e deg, library 1 thread %.3e, 2 threads %.3e\n",
                frames, t.g1, one.g1, two.g1);
    std::printf("  largest |area drift| (seam rows) today %.3e, library 1 thread %.3e, 2 threads %.3e\n", worst_drift[0],
                worst_drift[1], worst_drift[2]);
    std::printf("  control points differing from today's: 1 thread %zu, 2 threads %zu of %zu floats; "
                "2 threads vs 1 thread: %zu\n",
                differing_floats(t.patches, one.patches), differing_floats(t.patches, two.patches),
                t.patches.size() * kPatchPoints * 3, differing_floats(one.patches, two.patches));
    print_garment_bits();
    print_consecutive_bits();
}

} // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    TimeReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    print_summary(reporter);
    return 0;
}
