// The body a garment is worn on: capsules and spheres on joints, and the
// penetration of a tessellated surface into them (docs/fold.md#body-proxy,
// docs/fold.md#penetration).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <gregfold/body.h>

using namespace gregfold;

namespace {

// A flat Bezier patch over [-h, h]^2 at height z.
Patch flat_patch(float h, float z) {
    std::array<glm::vec3, 16> grid;
    for (int j = 0; j < 4; ++j) {
        for (int i = 0; i < 4; ++i) grid[std::size_t(i + 4 * j)] = {-h + 2.0f * h * float(i) / 3.0f, -h + 2.0f * h * float(j) / 3.0f, z};
    }
    return make_bezier_patch(grid);
}

PosedCapsule unit_sphere() { return PosedCapsule{{0, 0, 0}, {0, 0, 0}, 1.0f}; }

} // namespace

TEST(Body, SphereIsACapsuleWithEqualEnds) {
    const PosedCapsule sphere = unit_sphere();
    EXPECT_FLOAT_EQ(signed_distance(sphere, {0, 0, 2}), 1.0f);
    EXPECT_FLOAT_EQ(signed_distance(sphere, {0, 0.5f, 0}), -0.5f);
    const PosedCapsule capsule{{0, 0, 0}, {0, 4, 0}, 0.5f};
    EXPECT_FLOAT_EQ(signed_distance(capsule, {1, 2, 0}), 0.5f) << "beside the segment: distance to the axis";
    EXPECT_FLOAT_EQ(signed_distance(capsule, {0, 5, 0}), 0.5f) << "past an end: distance to the end's sphere";
}

TEST(Body, PosingMovesTheEndsByTheJointsMatrix) {
    const std::vector<Capsule> body{{1, {0, 0, 0}, {0, -4, 0}, 0.7f}, {0, {1, 2, 3}, {1, 2, 3}, 0.8f}};
    const glm::mat4 arm = glm::rotate(glm::mat4(1.0f), glm::radians(90.0f), glm::vec3(0, 0, 1));
    const std::vector<glm::mat4> joints{glm::translate(glm::mat4(1.0f), {0, 1, 0}), arm};
    std::vector<PosedCapsule> posed(body.size());
    ASSERT_TRUE(pose_capsules(body, joints, posed));
    EXPECT_LT(glm::length(posed[0].b - glm::vec3(4, 0, 0)), 1e-5f) << "the arm turned up to +x";
    EXPECT_EQ(posed[1].a, glm::vec3(1, 3, 3));
    EXPECT_EQ(posed[1].b, posed[1].a) << "a sphere stays a sphere";
    EXPECT_EQ(posed[0].radius, 0.7f);
}

TEST(Body, PushOutPutsThePointAtTheClearanceAlongTheNormal) {
    const std::vector<PosedCapsule> body{{{0, 0, 0}, {0, 4, 0}, 0.5f}};
    const glm::vec3 q = push_out(body, {0.2f, 1.0f, 0.1f}, 0.05f);
    EXPECT_NEAR(signed_distance(body[0], q), 0.05f, 1e-6f);
    EXPECT_NEAR(q.y, 1.0f, 1e-6f) << "along the capsule's normal: no slide along the axis";
    EXPECT_NEAR(q.z / q.x, 0.5f, 1e-5f) << "straight out from the axis";
    EXPECT_EQ(push_out(body, {2, 1, 0}, 0.05f), glm::vec3(2, 1, 0)) << "outside: untouched";
    EXPECT_NEAR(signed_distance(body[0], push_out(body, {0, 2, 0}, 0.05f)), 0.05f, 1e-6f) << "on the axis: out along some normal";
}

TEST(Body, ControlPointsOutsideDoNotKeepTheSurfaceOutside) {
    // A flat patch over the unit sphere's top at height 0.9: all 16 of its
    // points (the nearest, (+-1/3, +-1/3, 0.9), at 1.016) lie outside, but
    // the middle of the surface, (0, 0, 0.9), is 0.1 inside. The convex hull
    // property keeps a surface inside a convex body its points are in, never
    // outside one.
    const Patch p = flat_patch(1.0f, 0.9f);
    const std::vector<PosedCapsule> body{unit_sphere()};
    for (const glm::vec3& q : p.points) ASSERT_GT(signed_distance(body[0], q), 0.0f);
    const Penetration pen = measure_penetration(std::span(&p, 1), body, 17).value();
    EXPECT_NEAR(pen.worst_percent, 10.0, 1e-3) << "the middle sample, 0.1 deep in a sphere of radius 1";
    EXPECT_GT(pen.samples_inside, 0u);
    std::printf("  all control points outside, surface %.2f%% of the radius inside (%zu of 289 samples)\n", pen.worst_percent,
                pen.samples_inside);
}

TEST(Body, ControlPointsInsideAConvexBodyKeepTheSurfaceInside) {
    const Patch p = flat_patch(0.5f, 0.3f); // every point within 0.8 of the centre
    const std::vector<PosedCapsule> body{unit_sphere()};
    for (const glm::vec3& q : p.points) ASSERT_LT(signed_distance(body[0], q), 0.0f);
    const Penetration pen = measure_penetration(std::span(&p, 1), body, 17).value();
    EXPECT_EQ(pen.samples_inside, 289u);
    EXPECT_LT(pen.min_clearance, 0.0);
}

TEST(Body, PenetrationIsTheDeepestSampleInPercentOfItsCapsulesRadius) {
    // A plane at z = 0.25 through a capsule of radius 0.5 along x: the
    // samples above the axis are 0.25 deep, half the radius.
    const Patch p = flat_patch(1.0f, 0.25f);
    const std::vector<PosedCapsule> body{{{-3, 0, 0}, {3, 0, 0}, 2.0f}, {{-3, 0, 0}, {3, 0, 0}, 0.5f}};
    const std::vector<PosedCapsule> thin{body[1]};
    const Penetration pen = measure_penetration(std::span(&p, 1), thin, 9).value();
    EXPECT_NEAR(pen.worst_percent, 50.0, 1e-3);
    EXPECT_NEAR(pen.worst_depth, 0.25, 1e-6);
    const Penetration both = measure_penetration(std::span(&p, 1), body, 9).value();
    EXPECT_EQ(both.capsule, 0u) << "the worst is relative to the capsule it is in: 1.75 of 2.0";
    EXPECT_NEAR(both.worst_percent, 87.5, 1e-3);
    const std::vector<PosedCapsule> far_below{{{0, 0, -5}, {0, 0, -5}, 1.0f}};
    EXPECT_EQ(measure_penetration(std::span(&p, 1), far_below, 9).value().worst_percent, 0.0);
}

TEST(Body, BadCapsulesAreErrorsNamingTheCapsule) {
    std::vector<Capsule> body{{0, {0, 0, 0}, {0, 1, 0}, 0.5f}, {0, {0, 0, 0}, {0, 0, 0}, 0.0f}};
    Status s = validate_capsules(body);
    ASSERT_FALSE(s);
    EXPECT_NE(s.error().message.find("capsule 1"), std::string::npos) << s.error().message;
    EXPECT_NE(s.error().message.find("radius"), std::string::npos) << s.error().message;
    body[1] = {0, {0, std::nanf(""), 0}, {0, 0, 0}, 1.0f};
    EXPECT_EQ(validate_capsules(body).error().code, ErrorCode::non_finite);
    body[1] = {3, {0, 0, 0}, {0, 0, 0}, 1.0f};
    std::vector<PosedCapsule> posed(2);
    const std::vector<glm::mat4> joints(2, glm::mat4(1.0f));
    s = pose_capsules(body, joints, posed);
    ASSERT_FALSE(s);
    EXPECT_NE(s.error().message.find("capsule 1 names joint 3"), std::string::npos) << s.error().message;
}

namespace {

// Points around and inside an arm capsule and a sphere: beside the segment,
// past its ends, on its axis, exactly at the clearance, far away.
std::vector<glm::vec3> probe_points() {
    std::vector<glm::vec3> p;
    for (int i = 0; i < 157; ++i) {
        const float a = 0.37f * float(i), r = 0.05f * float(i % 31);
        p.push_back({r * std::cos(a), 0.3f - 0.04f * float(i), r * std::sin(a)});
    }
    p.push_back({0.0f, -2.0f, 0.0f});   // on the axis
    p.push_back({0.74f, -1.0f, 0.0f});  // at radius + clearance
    p.push_back({50.0f, 3.0f, -7.0f});  // far
    return p;
}

std::vector<PosedCapsule> arm_and_ball() {
    return {{{0.0f, 0.0f, 0.0f}, {0.0f, -4.4f, 0.0f}, 0.72f}, {{0.1f, 0.2f, 0.0f}, {0.1f, 0.2f, 0.0f}, 0.8f}};
}

} // namespace

TEST(Body, SignedDistancesAreBitwiseSignedDistance) {
    const std::vector<glm::vec3> points = probe_points();
    std::vector<float> out(points.size());
    for (const PosedCapsule& c : arm_and_ball()) {
        signed_distances(c, points, out);
        for (std::size_t i = 0; i < points.size(); ++i) {
            const float one = signed_distance(c, points[i]);
            EXPECT_EQ(std::memcmp(&out[i], &one, sizeof(float)), 0) << "point " << i << ": " << out[i] << " vs " << one;
        }
    }
}

TEST(Body, PushOutPointsIsBitwisePushOut) {
    const std::vector<glm::vec3> points = probe_points();
    const std::vector<PosedCapsule> body = arm_and_ball();
    std::vector<float> margins(points.size() * body.size());
    for (std::size_t i = 0; i < margins.size(); ++i) margins[i] = 0.01f * float(i % 5);
    for (bool with_margins : {false, true}) {
        std::vector<glm::vec3> pushed = points;
        push_out_points(body, 0.02f, with_margins ? std::span<const float>(margins) : std::span<const float>(), pushed);
        int moved = 0;
        for (std::size_t i = 0; i < points.size(); ++i) {
            const std::span<const float> m =
                with_margins ? std::span<const float>(margins).subspan(i * body.size(), body.size()) : std::span<const float>();
            const glm::vec3 one = push_out(body, points[i], 0.02f, m);
            EXPECT_EQ(std::memcmp(&pushed[i], &one, sizeof(glm::vec3)), 0) << "point " << i;
            moved += one != points[i] ? 1 : 0;
        }
        EXPECT_GT(moved, 20) << "points inside were pushed";
    }
}
