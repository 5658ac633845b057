#include <gtest/gtest.h>

#include <cmath>

#include <gregfold/measure.h>

#include "test_util.h"

using namespace gregfold;

namespace {

// A planar parabola written as a cubic Bezier (a degree-elevated quadratic
// with control points q0, q1, q2) and its closed-form arc length,
// L = 2 * integral_0^1 |A t + B| dt with A = q0 - 2 q1 + q2, B = q1 - q0.
struct Parabola {
    CubicBezier curve;
    double exact_length;
};

Parabola make_parabola(glm::dvec3 q0, glm::dvec3 q1, glm::dvec3 q2) {
    Parabola p;
    p.curve.points = {glm::vec3(q0), glm::vec3((q0 + 2.0 * q1) / 3.0), glm::vec3((2.0 * q1 + q2) / 3.0), glm::vec3(q2)};
    // Recover the quadratic's points from the stored floats so the reference
    // describes exactly the curve being measured.
    const glm::dvec3 c0(p.curve.points[0]), c1(p.curve.points[1]), c3(p.curve.points[3]);
    q0 = c0;
    q2 = c3;
    q1 = (3.0 * c1 - c0) / 2.0;
    const glm::dvec3 A = q0 - 2.0 * q1 + q2, B = q1 - q0;
    const long double a = glm::dot(A, A), b = 2.0L * glm::dot(A, B), c = glm::dot(B, B);
    auto F = [&](long double t) {
        const long double q = std::sqrt(a * t * t + b * t + c);
        return ((2 * a * t + b) * q) / (4 * a) +
               ((4 * a * c - b * b) / (8 * a * std::sqrt(a))) * std::log(2 * std::sqrt(a) * q + 2 * a * t + b);
    };
    p.exact_length = double(2.0L * (F(1) - F(0)));
    return p;
}

} // namespace

TEST(Measure, AccurateLengthMatchesTheParabolaClosedFormTo1e9) {
    // Only valid when the cubic is an exact degree elevation, which holds for
    // control points representable in float: the middle points are chosen so.
    const Parabola p = make_parabola({0, 0, 0}, {1.5, 3, 0}, {3, 0, 0});
    const CubicBezier& c = p.curve;
    // Check the elevation survived float rounding (c2 from c1 and the ends).
    const glm::dvec3 q1 = (3.0 * glm::dvec3(c.points[1]) - glm::dvec3(c.points[0])) / 2.0;
    ASSERT_LT(glm::length(glm::dvec3(c.points[2]) - (2.0 * q1 + glm::dvec3(c.points[3])) / 3.0), 1e-15);
    const double len = curve_length(c);
    EXPECT_LT(std::abs(len - p.exact_length) / p.exact_length, 1e-9) << len << " vs " << p.exact_length;
}

TEST(Measure, AccurateLengthOfAStraightSegmentIsItsLength) {
    // Uneven parameter speed along a line: length is still |P3 - P0|.
    CubicBezier c{{glm::vec3(0, 0, 0), glm::vec3(0.1f, 0.2f, 0.2f), glm::vec3(2.5f, 5.0f, 5.0f), glm::vec3(3, 6, 6)}};
    EXPECT_NEAR(curve_length(c), 9.0, 9.0 * 1e-12);
}

TEST(Measure, PolylineLengthConvergesToTheAccurateLength) {
    std::mt19937 rng(30);
    for (int trial = 0; trial < 10; ++trial) {
        CubicBezier c{{test::random_vec(rng, -2, 2), test::random_vec(rng, -2, 2), test::random_vec(rng, -2, 2),
                       test::random_vec(rng, -2, 2)}};
        const double exact = curve_length(c);
        double prev_err = 1e300;
        for (int n : {1, 10, 100, 1000, 10000}) {
            const double poly = polyline_length(c, n);
            const double err = exact - poly;
            EXPECT_GE(err, -1e-12) << "a chord is never longer than its arc";
            EXPECT_LE(err, prev_err);
            if (n >= 10) {
                EXPECT_LT(err, 0.05 * prev_err + 1e-12) << "second-order convergence, n " << n;
            }
            prev_err = err;
        }
        EXPECT_LT(prev_err / exact, 1e-7);
    }
}

TEST(Measure, SeedPolylineUsesHundredSegments) {
    std::mt19937 rng(31);
    CubicBezier c{{test::random_vec(rng, -2, 2), test::random_vec(rng, -2, 2), test::random_vec(rng, -2, 2),
                   test::random_vec(rng, -2, 2)}};
    EXPECT_EQ(polyline_length(c), polyline_length(c, 100));
}

TEST(Measure, FlatSquarePatchAreaIsExact) {
    std::array<glm::vec3, 16> grid;
    for (int j = 0; j < 4; ++j) {
        for (int i = 0; i < 4; ++i) grid[i + 4 * j] = glm::vec3(float(i), float(j), 0.0f) * 0.5f;
    }
    const Patch square = make_bezier_patch(grid); // the square [0,1.5]^2, exact in float
    EXPECT_NEAR(patch_area(square), 2.25, 1e-13);
    EXPECT_NEAR(patch_area(square, 1, 1), 2.25, 1e-13);
    // Tilted 45 degrees out of the xy plane (y copied into z): area x sqrt(2).
    Patch tilted = square;
    for (glm::vec3& q : tilted.points) q = glm::vec3(q.x, q.y, q.y);
    EXPECT_NEAR(patch_area(tilted), 2.25 * std::sqrt(2.0), 1e-12);
}

TEST(Measure, AreaOfACurvedPatchConverges) {
    std::mt19937 rng(32);
    const Patch p = test::random_patch(rng, 0.0f, 0.6f);
    const double fine = patch_area(p, 16, 16);
    EXPECT_LT(std::abs(patch_area(p) - fine) / fine, 1e-7);
    // Twins tilted differently change the area; a sanity bound: at least the flat footprint's order.
    EXPECT_GT(fine, 4.0);
}
