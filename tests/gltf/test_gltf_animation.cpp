// glTF skeletons and animations: the joint hierarchy, inverse bind
// matrices, sampling (LINEAR with slerp, STEP, CUBICSPLINE, clamping) and
// the joint matrices they give (docs/gltf.md#skeleton, #animations,
// #sampling, #joint-matrices). Every file but the sample's sleeve is written
// by its test (tests/gltf/rig.h); expected values are computed by hand in
// the comments.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include <gregfold/gltf.h>

#include "rig.h"

using namespace gregfold;
using namespace gregfold_test;

namespace {

constexpr float kTol = 1e-5f;
const float kHalf = std::sqrt(0.5f); // sin 45 = cos 45

GltfMesh load_ok(const fs::path& p) {
    Result<GltfMesh> m = load_gltf(p);
    EXPECT_TRUE(m) << (m ? "" : m.error().message);
    return m ? std::move(m.value()) : GltfMesh{};
}

void expect_near(const glm::mat4& a, const glm::mat4& b) {
    for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) EXPECT_NEAR(a[c][r], b[c][r], kTol) << "column " << c << " row " << r;
    }
}

void expect_near(const glm::vec3& a, const glm::vec3& b) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a[k], b[k], kTol) << "component " << k;
}

// Joint 0's matrix with `clip` (an index in the file's clips) at `time`.
glm::mat4 joint0_at(const GltfMesh& m, std::size_t clip, double time) {
    GltfPoseScratch scratch;
    std::vector<glm::mat4> joints(m.skin.joint_nodes.size());
    if (clip >= m.animations.size()) {
        ADD_FAILURE() << "no clip " << clip;
        return glm::mat4(0.0f);
    }
    const Status s = animated_joint_matrices(m.skin, m.animations[clip], time, scratch, joints);
    EXPECT_TRUE(s) << (s ? "" : s.error().message);
    return joints.empty() ? glm::mat4(0.0f) : joints[0];
}

// A rig of one joint (node 1, at rest at the origin) with one channel.
GltfMesh one_channel(const std::string& name, const char* path, const std::vector<float>& times, const std::vector<float>& values,
                     const char* type, const char* interpolation) {
    Rig rig;
    rig.nodes = {R"({"name":"bone"})"};
    rig.animate(1, path, times, values, type, interpolation);
    return load_ok(write_rig(name, rig));
}

glm::vec3 translation(const glm::mat4& m) { return glm::vec3(m[3]); }

} // namespace

TEST(GltfAnimation, JointWorldTransformsComposeFromTheRootDown) {
    // armature (a non-joint ancestor): T(0,0,10); shoulder (joint 0): T(1,2,3) R(90 deg about z) S(2);
    // elbow (joint 1): T(1,0,0). By hand, elbow's world = T(0,0,10) T(1,2,3) Rz90 S2 T(1,0,0):
    // its columns are Rz90 S2 = (0,2,0), (-2,0,0), (0,0,2), and its origin (1,2,13) + Rz90 S2 (1,0,0) = (1,4,13).
    Rig rig;
    rig.nodes = {R"({"name":"armature","translation":[0,0,10],"children":[2]})",
                 "{\"name\":\"shoulder\",\"translation\":[1,2,3],\"rotation\":[0,0," + std::to_string(kHalf) + "," + std::to_string(kHalf) +
                     "],\"scale\":[2,2,2],\"children\":[3]}",
                 R"({"name":"elbow","translation":[1,0,0]})"};
    rig.skin = R"({"joints":[2,3]})";
    const GltfMesh m = load_ok(write_rig("anim_hierarchy", rig));
    ASSERT_EQ(m.skin.nodes.size(), 3u) << "the two joints and their non-joint ancestor";
    GltfPoseScratch scratch;
    std::array<glm::mat4, 2> joints{};
    ASSERT_TRUE(rest_joint_matrices(m.skin, scratch, joints));
    const glm::mat4 shoulder(glm::vec4(0, 2, 0, 0), glm::vec4(-2, 0, 0, 0), glm::vec4(0, 0, 2, 0), glm::vec4(1, 2, 13, 1));
    const glm::mat4 elbow(glm::vec4(0, 2, 0, 0), glm::vec4(-2, 0, 0, 0), glm::vec4(0, 0, 2, 0), glm::vec4(1, 4, 13, 1));
    expect_near(joints[0], shoulder);
    expect_near(joints[1], elbow);
}

TEST(GltfAnimation, ANodeGivenByAMatrixComposesAsThatMatrix) {
    // root: matrix T(0,3,0) (column-major, translation in the last column); bone: T(1,0,0). By hand: T(1,3,0).
    Rig rig;
    rig.nodes = {R"({"name":"root","matrix":[1,0,0,0,0,1,0,0,0,0,1,0,0,3,0,1],"children":[2]})", R"({"name":"bone","translation":[1,0,0]})"};
    rig.skin = R"({"joints":[2]})";
    const GltfMesh m = load_ok(write_rig("anim_matrix", rig));
    GltfPoseScratch scratch;
    std::array<glm::mat4, 1> joints{};
    ASSERT_TRUE(rest_joint_matrices(m.skin, scratch, joints));
    expect_near(joints[0], glm::mat4(glm::vec4(1, 0, 0, 0), glm::vec4(0, 1, 0, 0), glm::vec4(0, 0, 1, 0), glm::vec4(1, 3, 0, 1)));
}

TEST(GltfAnimation, MissingInverseBindMatricesAreIdentity) {
    Rig rig;
    rig.nodes = {R"({"name":"bone","translation":[5,0,0]})"};
    const GltfMesh m = load_ok(write_rig("anim_no_ibm", rig));
    ASSERT_EQ(m.skin.inverse_bind.size(), 1u);
    expect_near(m.skin.inverse_bind[0], glm::mat4(1.0f));
    GltfPoseScratch scratch;
    std::array<glm::mat4, 1> joints{};
    ASSERT_TRUE(rest_joint_matrices(m.skin, scratch, joints));
    expect_near(translation(joints[0]), {5, 0, 0}); // the joint's world transform alone moves the mesh
}

TEST(GltfAnimation, InverseBindMatricesCancelTheRestPose) {
    Rig rig;
    rig.nodes = {R"({"name":"bone","translation":[5,0,0]})"};
    const int ibm = rig.add({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -5, 0, 0, 1}, 1, "MAT4");
    rig.skin = "{\"joints\":[1],\"inverseBindMatrices\":" + std::to_string(ibm) + "}";
    const GltfMesh m = load_ok(write_rig("anim_ibm", rig));
    GltfPoseScratch scratch;
    std::array<glm::mat4, 1> joints{};
    ASSERT_TRUE(rest_joint_matrices(m.skin, scratch, joints));
    expect_near(joints[0], glm::mat4(1.0f));
}

TEST(GltfAnimation, JointMatricesActOnPositionsTheMeshNodesTransformAlreadyMoved) {
    // The quad's node is at T(0,0,2), so its positions are imported 2 up. glTF poses a vertex v of the
    // mesh as world(bone) v = T(0,0,2) v, which is where the import already put it: M = T(0,0,2) T(0,0,-2) = I.
    Rig rig;
    rig.mesh_node = R"({"mesh":0,"skin":0,"translation":[0,0,2]})";
    rig.nodes = {R"({"name":"bone","translation":[0,0,2]})"};
    const GltfMesh m = load_ok(write_rig("anim_mesh_node", rig));
    EXPECT_EQ(m.mesh.positions[0].z, 2.0f);
    GltfPoseScratch scratch;
    std::array<glm::mat4, 1> joints{};
    ASSERT_TRUE(rest_joint_matrices(m.skin, scratch, joints));
    expect_near(joints[0], glm::mat4(1.0f));
}

TEST(GltfAnimation, LinearTranslationAtAMidKeyTimeIsTheLerp) {
    // Keys (0,0,0) at 0 s and (4,2,0) at 2 s: a quarter of the way at 0.5 s is (1, 0.5, 0).
    const GltfMesh m = one_channel("anim_linear", "translation", {0, 2}, {0, 0, 0, 4, 2, 0}, "VEC3", "LINEAR");
    expect_near(translation(joint0_at(m, 0, 0.5)), {1, 0.5f, 0});
}

TEST(GltfAnimation, StepHoldsTheEarlierKeyUntilTheNext) {
    const GltfMesh m = one_channel("anim_step", "translation", {0, 1, 2}, {1, 0, 0, 2, 0, 0, 3, 0, 0}, "VEC3", "STEP");
    expect_near(translation(joint0_at(m, 0, 0.99)), {1, 0, 0});
    expect_near(translation(joint0_at(m, 0, 1.5)), {2, 0, 0});
}

TEST(GltfAnimation, CubicSplineAtAMidKeyTimeFollowsTheHermiteTangents) {
    // Keys at 1 s and 3 s (interval d = 2): key 0 value (0,0,0), out-tangent b0 = (1,0,0); key 1
    // in-tangent a1 = (0,2,0), value (4,0,0). The unused tangents are 100s. At 2 s, u = 1/2:
    // p = (2u^3-3u^2+1) v0 + d (u^3-2u^2+u) b0 + (-2u^3+3u^2) v1 + d (u^3-u^2) a1
    //   = 0.5 v0 + 2 (0.125) b0 + 0.5 v1 + 2 (-0.125) a1 = (0.25,0,0) + (2,0,0) + (0,-0.5,0) = (2.25, -0.5, 0).
    const GltfMesh m = one_channel("anim_cubic", "translation", {1, 3},
                                   {100, 100, 100, 0, 0, 0, 1, 0, 0, /* key 1 */ 0, 2, 0, 4, 0, 0, 100, 100, 100}, "VEC3", "CUBICSPLINE");
    expect_near(translation(joint0_at(m, 0, 2.0)), {2.25f, -0.5f, 0});
}

TEST(GltfAnimation, LinearRotationAtAMidKeyTimeIsTheSlerp) {
    // Identity at 0 s, 90 deg about z at 1 s: at 0.5 s, 45 deg, so x turns to (cos 45, sin 45, 0).
    const GltfMesh m = one_channel("anim_slerp", "rotation", {0, 1}, {0, 0, 0, 1, 0, 0, kHalf, kHalf}, "VEC4", "LINEAR");
    expect_near(glm::vec3(joint0_at(m, 0, 0.5) * glm::vec4(1, 0, 0, 0)), {kHalf, kHalf, 0});
}

TEST(GltfAnimation, SlerpTakesTheShortestPath) {
    // The second key is -q for q = 90 deg about z: the same rotation. The short way at 0.5 s is
    // +45 deg; interpolating the raw components would go the long way (-135 deg).
    const GltfMesh m = one_channel("anim_short", "rotation", {0, 1}, {0, 0, 0, 1, 0, 0, -kHalf, -kHalf}, "VEC4", "LINEAR");
    expect_near(glm::vec3(joint0_at(m, 0, 0.5) * glm::vec4(1, 0, 0, 0)), {kHalf, kHalf, 0});
}

TEST(GltfAnimation, TimesBeforeTheFirstKeyAndAfterTheLastAreClamped) {
    const GltfMesh m = one_channel("anim_clamp", "translation", {1, 2}, {1, 0, 0, 3, 0, 0}, "VEC3", "LINEAR");
    expect_near(translation(joint0_at(m, 0, 0.0)), {1, 0, 0});
    expect_near(translation(joint0_at(m, 0, 7.0)), {3, 0, 0});
}

TEST(GltfAnimation, ChannelsReplaceOnlyTheirOwnPath) {
    // The bone rests at T(5,0,0) with scale 2; a rotation channel leaves both.
    Rig rig;
    rig.nodes = {R"({"name":"bone","translation":[5,0,0],"scale":[2,2,2]})"};
    rig.animate(1, "rotation", {0, 1}, {0, 0, 0, 1, 0, 0, kHalf, kHalf}, "VEC4");
    const GltfMesh m = load_ok(write_rig("anim_paths", rig));
    const glm::mat4 j = joint0_at(m, 0, 1.0);
    expect_near(translation(j), {5, 0, 0});
    expect_near(glm::vec3(j * glm::vec4(1, 0, 0, 0)), {0, 2, 0}); // x turned 90 deg and scaled by 2
}

TEST(GltfAnimation, ChannelsOnNodesOutsideTheSkeletonAreDroppedWithAWarning) {
    Rig rig;
    rig.nodes = {R"({"name":"bone"})", R"({"name":"prop"})"};
    rig.animate(2, "translation", {0, 1}, {0, 0, 0, 1, 0, 0}, "VEC3");
    const GltfMesh m = load_ok(write_rig("anim_outside", rig));
    EXPECT_TRUE(m.animations.empty());
    ASSERT_FALSE(m.warnings.empty());
    EXPECT_NE(m.warnings.back().find("moves no node of the skeleton"), std::string::npos) << m.warnings.back();
}

TEST(GltfAnimation, JointMatricesOfTheWrongCountAreAnError) {
    Rig rig;
    rig.nodes = {R"({"name":"bone"})"};
    const GltfMesh m = load_ok(write_rig("anim_count", rig));
    GltfPoseScratch scratch;
    std::array<glm::mat4, 2> two{};
    const Status s = rest_joint_matrices(m.skin, scratch, two);
    ASSERT_FALSE(s);
    EXPECT_NE(s.error().message.find("2 joint matrices for a skin of 1 joints"), std::string::npos) << s.error().message;
}

#ifdef GREGFOLD_SAMPLE_SLEEVE
namespace {

// Linear blend skinning of the imported vertices (docs/gltf.md#skins).
glm::vec3 skinned(const TriangleMesh& mesh, std::size_t v, const std::vector<glm::mat4>& joints) {
    glm::vec4 p(0.0f);
    for (int k = 0; k < 4; ++k) p += mesh.weights[v][k] * (joints[mesh.joints[v][k]] * glm::vec4(mesh.positions[v], 1.0f));
    return glm::vec3(p);
}

} // namespace

TEST(GltfAnimation, SampleSleeveRestPoseSkinsEveryVertexToItself) {
    const GltfMesh m = load_ok(GREGFOLD_SAMPLE_SLEEVE);
    ASSERT_EQ(m.mesh.joints.size(), m.mesh.positions.size());
    GltfPoseScratch scratch;
    std::vector<glm::mat4> joints(m.skin.joint_nodes.size());
    ASSERT_TRUE(rest_joint_matrices(m.skin, scratch, joints));
    float worst = 0.0f;
    for (std::size_t v = 0; v < m.mesh.positions.size(); ++v) worst = std::max(worst, glm::length(skinned(m.mesh, v, joints) - m.mesh.positions[v]));
    EXPECT_LT(worst, 1e-5f) << "without inverse bind matrices this is 6.73 (upper_arm's translation)";
}

TEST(GltfAnimation, SampleSleeveRaiseClipTurnsTheSleeveAboutTheShoulder) {
    // raise_arm: 90 deg about +z at 1 s, about the shoulder joint (upper_arm's rest origin).
    const GltfMesh m = load_ok(GREGFOLD_SAMPLE_SLEEVE);
    ASSERT_EQ(m.animations.size(), 1u);
    EXPECT_EQ(m.animations[0].name, "raise_arm");
    GltfPoseScratch scratch;
    std::vector<glm::mat4> joints(m.skin.joint_nodes.size());
    ASSERT_TRUE(animated_joint_matrices(m.skin, m.animations[0], 1.0, scratch, joints));
    const glm::vec3 shoulder(6.4f, -1.45f, -1.5f);
    for (std::size_t v = 0; v < m.mesh.positions.size(); ++v) {
        const glm::vec3 q = m.mesh.positions[v] - shoulder;
        expect_near(skinned(m.mesh, v, joints), shoulder + glm::vec3(-q.y, q.x, q.z));
    }
}
#endif
