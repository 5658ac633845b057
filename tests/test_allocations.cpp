// The per-frame CPU path allocates nothing: every operator new in this test
// binary is counted.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include <gregfold/garment.h>
#include <gregfold/sleeve.h>

#include "test_pool.h"

#include "count_allocations.h"

using namespace gregfold;

TEST(Allocations, SleeveUpdateAllocatesNothingPerFrame) {
    Sleeve s = make_sleeve(SleeveDesc{}).value(); // the shoulder sample's sleeve
    ArmPose pose;
    pose.angle = 0.3f;
    ASSERT_TRUE(update_sleeve(s, pose, 0.2)); // the first frame may warm up (it does not, but is not counted)
    const std::size_t before = g_allocations.load();
    for (int f = 0; f < 50; ++f) {
        pose.angle = 3.0f * float(f) / 50.0f;
        Result<SleeveUpdate> u = update_sleeve(s, pose, double(f) / 50.0);
        ASSERT_TRUE(u.ok());
    }
    EXPECT_EQ(g_allocations.load() - before, 0u) << "heap allocations in 50 frames";
    // The counter is live: an allocation here is seen.
    const std::size_t mark = g_allocations.load();
    auto* probe = new int(7);
    EXPECT_EQ(g_allocations.load(), mark + 1);
    delete probe;
}

TEST(Allocations, GarmentUpdateAllocatesNothingPerFrame) {
    // The sample's sleeve as a garment on an arm capsule and a shoulder
    // sphere, through frames where the body pushes the cloth and margins are
    // raised, with either skin: with the held patches sampled first, and
    // without, where the surface check re-runs the constraint.
    for (SkinMethod method : {SkinMethod::dual_quaternion, SkinMethod::linear_blend}) {
        for (bool held_first : {true, false}) {
            BodyConstraintDesc body;
            body.sample_held_first = held_first;
            body.capsules.push_back({1, {0.0f, 0.0f, 0.0f}, {0.0f, -4.4f, 0.0f}, 0.72f});
            body.capsules.push_back({0, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f}, 0.8f});
            Garment g = garment_from_sleeve(make_sleeve(SleeveDesc{}).value(), body, method).value();
            ArmPose pose;
            pose.angle = 0.3f;
            ASSERT_TRUE(update_garment(g, sleeve_joint_matrices(pose))); // not counted
            const std::size_t before = g_allocations.load();
            int re_runs = 0;
            for (int f = 0; f < 50; ++f) {
                pose.angle = 3.14159265f * float(f) / 49.0f;
                const std::array<glm::mat4, 2> joints = sleeve_joint_matrices(pose);
                Result<GarmentFrame> u = update_garment(g, joints);
                ASSERT_TRUE(u.ok());
                re_runs += u.value().surface_iterations;
            }
            EXPECT_EQ(g_allocations.load() - before, 0u) << "heap allocations in 50 frames" << (held_first ? ", held first" : "");
            if (!held_first) {
                EXPECT_GT(re_runs, 0) << "the surface check's re-runs were exercised";
            }
        }
    }
}

TEST(Allocations, GarmentUpdateOnAJobSystemAllocatesNothing) {
    // 40 x 24 patches: several chunks of patches, groups and edges.
    SleeveDesc d;
    d.length *= 24.0f / float(d.along);
    d.around = 40;
    d.along = 24;
    BodyConstraintDesc body;
    body.capsules.push_back({1, {0.0f, 0.0f, 0.0f}, {0.0f, -4.4f * 8.0f, 0.0f}, 0.72f});
    body.capsules.push_back({0, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f}, 0.8f});
    Garment g = garment_from_sleeve(make_sleeve(d).value(), body).value();
    test::TestPool pool(2);
    g.plan.parallel_for = pool.parallel_for();
    ArmPose pose;
    pose.angle = 0.3f;
    ASSERT_TRUE(update_garment(g, sleeve_joint_matrices(pose))); // not counted
    std::vector<Patch> upload(g.network.patches.size()); // written by the frame itself, in chunks
    GarmentUpdateOptions o;
    o.upload = upload;
    const int runs_before = pool.runs.load();
    const std::size_t before = g_allocations.load();
    for (int f = 0; f < 20; ++f) {
        pose.angle = 3.0f * float(f) / 20.0f;
        const std::array<glm::mat4, 2> joints = sleeve_joint_matrices(pose);
        ASSERT_TRUE(update_garment(g, joints, o).ok());
    }
    EXPECT_EQ(g_allocations.load() - before, 0u) << "heap allocations in 20 frames";
    EXPECT_GT(pool.runs.load(), runs_before) << "the frames went through the job system";
}

TEST(Allocations, SleeveUpdateOnAJobSystemAllocatesNothing) {
    // 40 x 40 patches: enough that connect_all's vertices and edges and the
    // area step are handed to the job system in chunks.
    SleeveDesc d;
    d.length *= 40.0f / float(d.along);
    d.around = 40;
    d.along = 40;
    Sleeve s = make_sleeve(d).value();
    test::TestPool pool(2);
    s.plan.parallel_for = pool.parallel_for();
    ArmPose pose;
    pose.angle = 0.3f;
    ASSERT_TRUE(update_sleeve(s, pose, 0.2)); // not counted
    const int runs_before = pool.runs.load();
    const std::size_t before = g_allocations.load();
    for (int f = 0; f < 20; ++f) {
        pose.angle = 3.0f * float(f) / 20.0f;
        Result<SleeveUpdate> u = update_sleeve(s, pose, double(f) / 20.0);
        ASSERT_TRUE(u.ok());
    }
    EXPECT_EQ(g_allocations.load() - before, 0u) << "heap allocations in 20 frames";
    EXPECT_GT(pool.runs.load(), runs_before) << "the job system was used";
}
