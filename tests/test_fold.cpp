// The seed's two-patch fold (docs/fold.md#seed-fold), its words turned into numbers.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include <gregfold/evaluate.h>
#include <gregfold/fold.h>
#include <gregfold/measure.h>

using namespace gregfold;

namespace {

constexpr float kWidth = 3.0f;
constexpr double kLargestT = 2.0; // S0_200 ends a third of a patch past the seam

// The cross-section across the seam at v = 0.5 (x is across, y is up).
struct Section {
    std::vector<glm::vec2> s0, s1;
};
Section cross_section(const SeedFoldResult& f, int samples = 200) {
    Section s;
    for (int i = 0; i <= samples; ++i) {
        const float u = float(i) / float(samples);
        const glm::vec3 a = evaluate(f.s0, u, 0.5f).position, b = evaluate(f.s1, u, 0.5f).position;
        s.s0.push_back({a.x, a.y});
        s.s1.push_back({b.x, b.y});
    }
    return s;
}

// The heights of a polyline where it crosses x.
std::vector<float> heights_at(const std::vector<glm::vec2>& line, float x) {
    std::vector<float> ys;
    for (std::size_t i = 1; i < line.size(); ++i) {
        const glm::vec2 a = line[i - 1], b = line[i];
        if ((a.x - x) * (b.x - x) <= 0.0f && a.x != b.x) ys.push_back(a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x));
    }
    return ys;
}

double seam_error(const SeedFoldResult& f) { return g1_error_degrees(f.s0, Edge::u1, f.s1, Edge::u0, false).value(); }

} // namespace

TEST(SeedFold, RestIsUnchangedAtZero) {
    const TwoPatchFold rest = seed_rest_pair(kWidth, kWidth);
    const SeedFoldResult f = apply_seed_fold(rest, 0.0).value();
    for (int k = 0; k < kPatchPoints; ++k) {
        EXPECT_LT(glm::length(f.s0.points[k] - rest.s0.points[k]), 1e-6f) << k;
        EXPECT_LT(glm::length(f.s1.points[k] - rest.s1.points[k]), 1e-6f) << k;
    }
}

TEST(SeedFold, StepOneMovesTheSeamSidePointsFiveToOne) {
    const TwoPatchFold rest = seed_rest_pair(kWidth, kWidth);
    SeedFoldOptions opts;
    opts.cloth_correction = false;
    const SeedFoldResult f = apply_seed_fold(rest, 1.5, opts).value();
    for (int j : {0, 3}) {
        const glm::vec3 d = f.s0.at(2, j) - rest.s0.at(2, j);
        EXPECT_NEAR(d.x, 1.5f, 1e-6f);
        EXPECT_NEAR(d.y, 0.3f, 1e-6f);
        EXPECT_EQ(d.z, 0.0f);
    }
}

TEST(SeedFold, CorrectedSeamIsG1ForEveryT) {
    const TwoPatchFold rest = seed_rest_pair(kWidth, kWidth);
    double worst = 0.0;
    for (double t = 0.0; t <= kLargestT + 1e-9; t += 0.05) worst = std::max(worst, seam_error(apply_seed_fold(rest, t).value()));
    EXPECT_LT(worst, 0.01);
    std::printf("  corrected seam: max G1 error %.2e deg over t in [0, %.1f]\n", worst, kLargestT);
}

TEST(SeedFold, UncorrectedSeamCreasesOnceTheFoldMatters) {
    // Fig. 5.2: without step 2's correction the seam shows a crease.
    const TwoPatchFold rest = seed_rest_pair(kWidth, kWidth);
    SeedFoldOptions off;
    off.seam_correction = false;
    for (double t = 0.25; t <= kLargestT + 1e-9; t += 0.25) {
        const double err = seam_error(apply_seed_fold(rest, t, off).value());
        EXPECT_GT(err, 1.0) << "t " << t;
        if (t == 0.5 || t == kLargestT) std::printf("  uncorrected seam at t = %.2f: G1 error %.2f deg\n", t, err);
    }
}

TEST(SeedFold, CrossSectionGoesForwardBackAndForwardAgain) {
    const TwoPatchFold rest = seed_rest_pair(kWidth, kWidth);
    const SeedFoldResult f = apply_seed_fold(rest, kLargestT).value();
    const Section s = cross_section(f);
    const float seam_x = s.s0.back().x;
    float peak = -1e9f, trough = 1e9f;
    for (const glm::vec2& p : s.s0) peak = std::max(peak, p.x);
    for (const glm::vec2& p : s.s1) trough = std::min(trough, p.x);
    EXPECT_GT(peak, seam_x) << "S0 overhangs the seam (forward)";
    EXPECT_LT(trough, seam_x) << "S1 starts backwards (back)";
    EXPECT_GT(s.s1.back().x, peak) << "and ends forward again";
    const double backtrack = peak - trough;
    EXPECT_GT(backtrack, 0.05 * kWidth) << "the backtrack is more than 5% of the patch width";
    std::printf("  t = %.1f: overhang peak x %.3f, seam x %.3f, tuck trough x %.3f: backtrack %.3f (%.1f%% of width)\n",
                kLargestT, peak, seam_x, trough, backtrack, 100.0 * backtrack / kWidth);
}

TEST(SeedFold, TuckedClothGoesUnderTheLiftedCloth) {
    const TwoPatchFold rest = seed_rest_pair(kWidth, kWidth);
    const SeedFoldResult f = apply_seed_fold(rest, kLargestT).value();
    const Section s = cross_section(f);
    float peak = -1e9f;
    for (const glm::vec2& p : s.s0) peak = std::max(peak, p.x);
    int checked = 0;
    double min_gap = 1e9;
    // S1 wherever it lies below S0's extent, away from the seam point they share.
    for (std::size_t i = 4; i < s.s1.size(); ++i) {
        const glm::vec2 p = s.s1[i];
        if (p.x >= peak) continue;
        const std::vector<float> above = heights_at(s.s0, p.x);
        ASSERT_FALSE(above.empty());
        const float lowest = *std::min_element(above.begin(), above.end());
        EXPECT_LT(p.y, lowest) << "S1 sample " << i << " at x " << p.x;
        min_gap = std::min(min_gap, double(lowest - p.y));
        ++checked;
    }
    EXPECT_GT(checked, 10);
    std::printf("  %d samples of S1 lie under S0; smallest vertical gap %.4f\n", checked, min_gap);
}

TEST(SeedFold, OuterColumnsMoveInwardMonotonicallyWithT) {
    // Fig. 5.4, 5.5: the outer edges slide in as the fold grows.
    const TwoPatchFold rest = seed_rest_pair(kWidth, kWidth);
    float prev0 = rest.s0.at(0, 0).x, prev1 = rest.s1.at(3, 0).x;
    for (double t = 0.1; t <= kLargestT + 1e-9; t += 0.1) {
        const SeedFoldResult f = apply_seed_fold(rest, t).value();
        for (int j = 0; j < 4; ++j) {
            EXPECT_EQ(f.s0.at(0, j).x, f.s0.at(0, 0).x) << "the column moves as one";
            EXPECT_EQ(f.s1.at(3, j).x, f.s1.at(3, 0).x);
        }
        EXPECT_GE(f.s0.at(0, 0).x, prev0) << "t " << t;
        EXPECT_LE(f.s1.at(3, 0).x, prev1) << "t " << t;
        prev0 = f.s0.at(0, 0).x;
        prev1 = f.s1.at(3, 0).x;
    }
    EXPECT_GT(prev0, rest.s0.at(0, 0).x + 0.1f);
    EXPECT_LT(prev1, rest.s1.at(3, 0).x - 0.1f);
}

TEST(SeedFold, WithoutClothCorrectionTheOuterColumnsStay) {
    const TwoPatchFold rest = seed_rest_pair(kWidth, kWidth);
    SeedFoldOptions opts;
    opts.cloth_correction = false;
    const SeedFoldResult f = apply_seed_fold(rest, kLargestT, opts).value();
    EXPECT_EQ(f.shift_s0, 0.0);
    for (int j = 0; j < 4; ++j) EXPECT_EQ(f.s0.at(0, j), rest.s0.at(0, j));
    // ...and the fold adds cloth: its area grows.
    const double rest_area = patch_area(rest.s0) + patch_area(rest.s1);
    EXPECT_GT(patch_area(f.s0) + patch_area(f.s1), rest_area * 1.01);
}

TEST(SeedFold, SeedsOneStepLengthCorrectionDoesNotHoldTheArea) {
    // Recorded so the sleeve's iterated correction has a baseline to beat.
    const TwoPatchFold rest = seed_rest_pair(kWidth, kWidth);
    const double rest_area = patch_area(rest.s0) + patch_area(rest.s1);
    const SeedFoldResult f = apply_seed_fold(rest, kLargestT).value();
    const double drift = 100.0 * (patch_area(f.s0) + patch_area(f.s1) - rest_area) / rest_area;
    std::printf("  seed's one-step correction at t = %.1f: area drift %.2f%%\n", kLargestT, drift);
    EXPECT_GT(std::abs(drift), 0.5);
}

TEST(SeedFold, BadInputIsAnError) {
    const TwoPatchFold rest = seed_rest_pair(kWidth, kWidth);
    EXPECT_EQ(apply_seed_fold(rest, std::nan("")).error().code, ErrorCode::non_finite);
    Patch s1 = rest.s1;
    s1.at(0, 2).y += 0.5f;
    Result<TwoPatchFold> bad = make_two_patch_fold(rest.s0, s1);
    ASSERT_FALSE(bad);
    EXPECT_EQ(bad.error().code, ErrorCode::not_watertight);
}
