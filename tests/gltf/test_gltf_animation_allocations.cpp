// Posing a glTF skin allocates nothing once its scratch is sized: every
// operator new in this test binary is counted (as tests/test_allocations.cpp does).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include <gregfold/gltf.h>

#include "../count_allocations.h"

using namespace gregfold;

TEST(GltfAnimationAllocations, EvaluatingAClipAllocatesNothingWithAReusedScratch) {
    Result<GltfMesh> m = load_gltf(GREGFOLD_SAMPLE_SLEEVE);
    ASSERT_TRUE(m) << m.error().message;
    ASSERT_FALSE(m.value().animations.empty());
    const GltfAnimation& clip = m.value().animations[0];
    GltfPoseScratch scratch;
    std::vector<glm::mat4> joints(m.value().skin.joint_nodes.size());
    ASSERT_TRUE(animated_joint_matrices(m.value().skin, clip, 0.0, scratch, joints)); // sizes the scratch
    const std::size_t before = g_allocations.load();
    for (int f = 0; f <= 100; ++f) {
        const Status s = animated_joint_matrices(m.value().skin, clip, double(clip.end) * f / 100.0, scratch, joints);
        ASSERT_TRUE(s.ok());
        ASSERT_TRUE(rest_joint_matrices(m.value().skin, scratch, joints).ok());
    }
    EXPECT_EQ(g_allocations.load() - before, 0u) << "heap allocations in 101 poses";
}
