// The whole per-frame CPU path of a garment: follow the body, fold,
// reconnect (every edge G1), hold the area, and pack the control points into
// the upload buffer, for the sample's sleeve (8 x 3 patches) and a synthetic
// sleeve of 10,000 patches (100 x 100), beside a plain memcpy of the same
// bytes in the same run. One thread. The sample's sleeve also runs as a
// Garment (gregfold/garment.h: joint matrices in, dual-quaternion skin, fold
// driver, body constraint on an arm capsule and a shoulder sphere with its
// surface check, area step, reconnection, the frame's figures), timed as
// process CPU time; and the shoulder sample's own garment (its skin and body
// proxy), with and without the fold's figures (gregfold/fold_measure.h).
//
//   gregfold_bench_sleeve [google-benchmark flags]
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include <glm/trigonometric.hpp>

#include <gregfold/fold_measure.h>
#include <gregfold/garment.h>
#include <gregfold/sleeve.h>

using namespace gregfold;

namespace {

SleeveDesc desc(int around, int along) {
    SleeveDesc d; // the shoulder sample's sleeve, with `along` rows of its row length
    d.length *= float(along) / float(d.along);
    d.around = around;
    d.along = along;
    return d;
}

void frame_path(benchmark::State& state, int around, int along) {
    Sleeve s = make_sleeve(desc(around, along)).value();
    std::vector<Patch> upload(s.network.patches.size()); // stands in for the mapped GPU region
    ArmPose pose;
    int f = 0;
    for (auto _ : state) {
        const double raise = 90.0 * (1.0 - std::cos(0.1 * double(f++)));
        pose.angle = float(raise * 3.14159265358979 / 180.0);
        Result<SleeveUpdate> u = update_sleeve(s, pose, raise / 180.0);
        if (!u) state.SkipWithError(u.error().message.c_str());
        std::memcpy(upload.data(), s.network.patches.data(), upload.size() * sizeof(Patch));
        benchmark::DoNotOptimize(upload.data());
        benchmark::ClobberMemory();
    }
    state.counters["patches_per_s"] =
        benchmark::Counter(double(state.iterations()) * double(upload.size()), benchmark::Counter::kIsRate);
    state.counters["bytes"] = double(upload.size() * sizeof(Patch));
}

void memcpy_path(benchmark::State& state, int patches) {
    const std::vector<Patch> src(static_cast<std::size_t>(patches));
    std::vector<Patch> dst(src.size());
    for (auto _ : state) {
        std::memcpy(dst.data(), src.data(), dst.size() * sizeof(Patch));
        benchmark::DoNotOptimize(dst.data());
        benchmark::ClobberMemory();
    }
    state.counters["patches_per_s"] =
        benchmark::Counter(double(state.iterations()) * double(patches), benchmark::Counter::kIsRate);
}

// The sample's sleeve through update_garment, on the sample's arm (a capsule
// of radius 0.72 from the shoulder joint) and shoulder ball (a sphere of 0.8).
// report_g1: the frame's G1 figure (3 points an edge, the default) measured too.
void garment_path(benchmark::State& state, bool report_g1) {
    BodyConstraintDesc body;
    body.capsules.push_back({1, {0.0f, 0.0f, 0.0f}, {0.0f, -4.4f, 0.0f}, 0.72f});
    body.capsules.push_back({0, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f}, 0.8f});
    Result<Garment> made = garment_from_sleeve(make_sleeve(desc(8, 3)).value(), body);
    if (!made) {
        state.SkipWithError(made.error().message.c_str());
        return;
    }
    Garment& g = made.value();
    std::vector<Patch> upload(g.network.patches.size());
    GarmentUpdateOptions options;
    options.g1_samples = report_g1 ? GarmentUpdateOptions{}.g1_samples : 0;
    ArmPose pose;
    int f = 0;
    for (auto _ : state) {
        const double raise = 90.0 * (1.0 - std::cos(0.1 * double(f++)));
        pose.angle = float(raise * 3.14159265358979 / 180.0);
        const std::array<glm::mat4, 2> joints = sleeve_joint_matrices(pose);
        Result<GarmentFrame> u = update_garment(g, joints, options);
        if (!u) state.SkipWithError(u.error().message.c_str());
        std::memcpy(upload.data(), g.network.patches.data(), upload.size() * sizeof(Patch));
        benchmark::DoNotOptimize(upload.data());
        benchmark::ClobberMemory();
    }
    state.counters["patches_per_s"] =
        benchmark::Counter(double(state.iterations()) * double(upload.size()), benchmark::Counter::kIsRate);
    state.counters["bytes"] = double(upload.size() * sizeof(Patch));
}

// The shoulder sample's garment as the sample builds it (samples/shoulder/
// scene.h: the sleeve's top ring following the shoulder fully, the body
// proxy's parts within the sleeve's reach, about the joint at the origin):
// update_garment with the body constraint and its surface check, then the
// upload copy. fold_figures: measure_fold (the layered share and the
// overhang, level 16) as well, as the sample prints it each frame.
void sample_garment_path(benchmark::State& state, bool fold_figures) {
    SleeveDesc d = desc(8, 3);
    d.skin_top_weight = 1.0f; // as sleeve_desc() in samples/shoulder/scene.h
    d.row_lengths = {0.9f, 1.9f, 1.4f};
    d.lift_ratio = 0.22f;
    d.max_fold = 5.2f;
    d.drive_curve = DriveCurve::ease_out;
    d.drive_from = glm::radians(30.0f);
    const glm::vec3 down{0.0f, -1.0f, 0.0f}, torso{-3.3f, 0.0f, 0.0f};
    BodyConstraintDesc body;
    body.capsules.push_back({0, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f}, 0.8f});
    body.capsules.push_back({1, {0.0f, 0.0f, 0.0f}, 4.4f * down, 0.72f});
    body.capsules.push_back({1, 4.4f * down, 8.0f * down, 0.55f});
    body.capsules.push_back({1, 8.3f * down, 9.1f * down, 0.5f});
    body.capsules.push_back({0, torso + glm::vec3(-1.5f, -0.3f, 0.0f), torso + glm::vec3(1.5f, -0.3f, 0.0f), 0.6f});
    body.capsules.push_back({0, torso + glm::vec3(0.0f, -2.85f, 0.0f), torso + glm::vec3(0.0f, -1.45f, 0.0f), 1.6f});
    Result<Garment> made = garment_from_sleeve(make_sleeve(d).value(), body);
    if (!made) {
        state.SkipWithError(made.error().message.c_str());
        return;
    }
    Garment& g = made.value();
    Result<FoldMeasure> measure = make_fold_measure(g, 17);
    if (!measure) {
        state.SkipWithError(measure.error().message.c_str());
        return;
    }
    std::vector<Patch> upload(g.network.patches.size());
    ArmPose pose;
    int f = 0;
    for (auto _ : state) {
        const double raise = 90.0 * (1.0 - std::cos(0.1 * double(f++)));
        pose.angle = float(raise * 3.14159265358979 / 180.0);
        const std::array<glm::mat4, 2> joints = sleeve_joint_matrices(pose);
        Result<GarmentFrame> u = update_garment(g, joints);
        if (!u) state.SkipWithError(u.error().message.c_str());
        if (fold_figures) {
            Result<FoldFigures> figures = measure_fold(measure.value(), g);
            if (!figures) state.SkipWithError(figures.error().message.c_str());
            benchmark::DoNotOptimize(figures);
        }
        std::memcpy(upload.data(), g.network.patches.data(), upload.size() * sizeof(Patch));
        benchmark::DoNotOptimize(upload.data());
        benchmark::ClobberMemory();
    }
    state.counters["bytes"] = double(upload.size() * sizeof(Patch));
}

void BM_SampleSleeve_FramePath(benchmark::State& s) { frame_path(s, 8, 3); }
void BM_SampleGarment_Update(benchmark::State& s) { sample_garment_path(s, false); }
void BM_SampleGarment_UpdateAndFoldFigures(benchmark::State& s) { sample_garment_path(s, true); }
void BM_SampleSleeve_GarmentPath(benchmark::State& s) { garment_path(s, true); }
void BM_SampleSleeve_GarmentPathWithoutG1Figure(benchmark::State& s) { garment_path(s, false); }
void BM_SampleSleeve_Memcpy(benchmark::State& s) { memcpy_path(s, 24); }
void BM_Sleeve10k_FramePath(benchmark::State& s) { frame_path(s, 100, 100); }
void BM_Sleeve10k_Memcpy(benchmark::State& s) { memcpy_path(s, 10000); }
BENCHMARK(BM_SampleSleeve_FramePath)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SampleSleeve_GarmentPath)->Unit(benchmark::kMicrosecond)->MeasureProcessCPUTime();
BENCHMARK(BM_SampleSleeve_GarmentPathWithoutG1Figure)->Unit(benchmark::kMicrosecond)->MeasureProcessCPUTime();
BENCHMARK(BM_SampleGarment_Update)->Unit(benchmark::kMicrosecond)->MeasureProcessCPUTime();
BENCHMARK(BM_SampleGarment_UpdateAndFoldFigures)->Unit(benchmark::kMicrosecond)->MeasureProcessCPUTime();
BENCHMARK(BM_SampleSleeve_Memcpy)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Sleeve10k_FramePath)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Sleeve10k_Memcpy)->Unit(benchmark::kMicrosecond);

class TimeReporter : public benchmark::ConsoleReporter {
public:
    std::map<std::string, double> cpu_us;
    void ReportRuns(const std::vector<Run>& runs) override {
        for (const Run& r : runs) {
            if (r.run_type != Run::RT_Iteration) continue;
            cpu_us[r.run_name.function_name] = r.GetAdjustedCPUTime(); // without the /process_time suffix
        }
        ConsoleReporter::ReportRuns(runs);
    }
};

} // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    TimeReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    std::printf("\nsummary (CPU time per frame, one thread)\n");
    for (const char* g : {"SampleSleeve", "Sleeve10k"}) {
        const double path = reporter.cpu_us[std::string("BM_") + g + "_FramePath"];
        const double copy = reporter.cpu_us[std::string("BM_") + g + "_Memcpy"];
        std::printf("  %-13s frame path %10.1f us, memcpy of the same bytes %8.2f us, ratio %.0fx\n", g, path, copy,
                    copy > 0 ? path / copy : 0.0);
    }
    // CPU time (the garment cases measure the process's; the others their
    // thread's, the same for this one-thread run).
    const double garment = reporter.cpu_us["BM_SampleSleeve_GarmentPath"];
    const double bare = reporter.cpu_us["BM_SampleSleeve_GarmentPathWithoutG1Figure"];
    const double sleeve = reporter.cpu_us["BM_SampleSleeve_FramePath"];
    const double copy = reporter.cpu_us["BM_SampleSleeve_Memcpy"];
    std::printf("  SampleSleeve  garment path (body, figures) %8.1f us CPU (%.1f without the G1 figure), update_sleeve path "
                "%.1f us CPU (garment/sleeve %.2fx), memcpy %.2f us CPU (ratio %.0fx)\n",
                garment, bare, sleeve, sleeve > 0 ? garment / sleeve : 0.0, copy, copy > 0 ? garment / copy : 0.0);
    const double sample = reporter.cpu_us["BM_SampleGarment_Update"];
    const double figures = reporter.cpu_us["BM_SampleGarment_UpdateAndFoldFigures"];
    std::printf("  SampleGarment the sample's garment (update_garment, body included) %8.1f us CPU, memcpy of the same "
                "bytes %.2f us CPU (ratio %.0fx); with measure_fold (level 16) %.1f us CPU\n",
                sample, copy, copy > 0 ? sample / copy : 0.0, figures);
    return 0;
}
