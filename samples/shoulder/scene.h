// The shoulder scene shared by the headless run and the window: the body
// (host meshes), the sleeve's description, the arm's pose, and how the two
// are drawn.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include <gregfold/body.h>
#include <gregfold/garment.h>
#include <gregfold/network_fold.h>
#include <gregfold/skinning.h>
#include <gregfold/sleeve.h>
#include <gregfold/vulkan/renderer.h>

#include "camera.h"
#include "mesh_renderer.h"
#include "shapes.h"

namespace shoulder {

using namespace gregfold;

inline const glm::vec3 kShoulderJoint{6.4f, -1.45f, -1.5f};
inline const glm::vec3 kCloth{0.86f, 0.33f, 0.42f}, kSkin{0.98f, 0.84f, 0.72f}, kLight{0.45f, 0.85f, 0.5f};
inline const glm::vec4 kBackground{0.80f, 0.86f, 0.93f, 1.0f};

inline ArmPose pose_of(double raise_deg) {
    ArmPose p;
    p.joint = kShoulderJoint;
    p.rotation_axis = {0.0f, 0.0f, 1.0f};
    p.angle = float(glm::radians(raise_deg));
    return p;
}

// The body, anime proportions about the sleeve's shoulder joint: a large
// head on a slim neck, narrow shoulders, a short torso, a long straight arm
// (upper arm 4.4, forearm 3.6, a hand), the other arm hanging still. Each
// part is a capsule (a sphere when a == b) on a joint of garment_from_sleeve's
// skin: 0 the torso, 1 the raised arm. Every part is also in the collision
// proxy, so the skin drawn is exactly what the cloth is kept out of (the
// bodice is drawn a cloth thickness over its parts).
struct BodyPart {
    std::uint32_t joint;
    glm::vec3 a, b;
    float radius;
    bool bodice; // drawn in the garment's colour: the torso and the other arm wear the bodice the sleeve is sewn to
};

inline constexpr float kTorsoX = 3.1f; // the body's centre line; the arm hangs 3.3 to the right of it

inline std::vector<BodyPart> body_parts() {
    const glm::vec3 j = kShoulderJoint, down{0.0f, -1.0f, 0.0f};
    const glm::vec3 left{2.0f * kTorsoX - j.x, j.y, j.z}; // the other shoulder, its arm hanging still
    const float z = j.z, x = kTorsoX;
    return {
        {0, {x, -4.3f, z}, {x, -2.9f, z}, 1.6f, true},                // chest (bodice): clear of the hanging sleeve
        {0, {x, -6.6f, z}, {x, -4.6f, z}, 1.3f, true},                // waist
        {0, {x, -8.2f, z}, {x, -7.2f, z}, 1.5f, true},                // hips
        {0, {x - 1.5f, -1.75f, z}, {x + 1.5f, -1.75f, z}, 0.6f, true}, // shoulders, stopping short of the sleeve
        {0, left, left, 0.8f, true},                                  // the other shoulder and upper arm, sleeved
        {0, left, left + 4.4f * down, 0.78f, true},
        {0, {x, -1.6f, z}, {x, 0.4f, z}, 0.42f, false},               // neck
        {0, {x, 2.05f, z}, {x, 2.05f, z}, 1.5f, false},               // cranium: about a quarter of the figure shown
        {0, {x, 1.7f, z + 0.15f}, {x, 0.75f, z + 0.5f}, 0.95f, false}, // jaw: a pointed chin, forward, blending into the cranium
        {0, left + 4.4f * down, left + 8.0f * down, 0.55f, false},    // the other forearm and hand
        {0, left + 8.3f * down, left + 9.1f * down, 0.5f, false},
        {0, j, j, 0.8f, false},                                       // shoulder ball (inside the bodice's cap)
        {1, j, j + 4.4f * down, 0.72f, false},                        // upper arm, under the sleeve
        {1, j + 4.4f * down, j + 8.0f * down, 0.55f, false},          // forearm, the elbow straight
        {1, j + 8.3f * down, j + 9.1f * down, 0.5f, false},           // hand
    };
}

// The bodice's cap over the shoulder: cloth, not body (no collision), a
// little larger than the sleeve's top ring (1.09 from the joint, which the
// arm's skin turns about the joint without changing), so the ring reads as
// sewn into the armhole and its open rim is never seen.
inline constexpr float kBodiceCapRadius = 1.17f;

// The collision proxy: every body part, the cloth held one thickness out.
inline BodyConstraintDesc body_proxy() {
    BodyConstraintDesc b;
    for (const BodyPart& p : body_parts()) b.capsules.push_back({p.joint, p.a, p.b, p.radius});
    b.clearance = 0.02f;
    return b;
}

inline headless::MeshData part_mesh(const glm::vec3& a, const glm::vec3& b, float r) {
    return glm::length(b - a) > 0.0f ? headless::make_capsule(a, b, r) : headless::make_sphere(a, r);
}

// The skin-coloured parts posed for the arm at `raise_deg`, the way the
// proxy is posed (the same joint matrices), so mesh and proxy coincide.
inline headless::MeshData body_mesh(double raise_deg) {
    const std::array<glm::mat4, 2> joints = sleeve_joint_matrices(pose_of(raise_deg));
    headless::MeshData m;
    for (const BodyPart& p : body_parts()) {
        if (p.bodice) continue;
        const glm::mat4& t = joints[p.joint];
        headless::append(m, part_mesh(glm::vec3(t * glm::vec4(p.a, 1.0f)), glm::vec3(t * glm::vec4(p.b, 1.0f)), p.radius));
    }
    return m;
}

// The bodice: the torso's parts and the shoulder cap, on the torso joint (still).
inline headless::MeshData bodice_mesh() {
    const glm::vec3 left{2.0f * kTorsoX - kShoulderJoint.x, kShoulderJoint.y, kShoulderJoint.z};
    headless::MeshData m = part_mesh(kShoulderJoint, kShoulderJoint, kBodiceCapRadius);
    headless::append(m, part_mesh(left, left, kBodiceCapRadius));
    for (const BodyPart& p : body_parts()) {
        if (p.bodice) headless::append(m, part_mesh(p.a, p.b, p.radius + 0.03f)); // cloth a thickness over the body
    }
    return m;
}

inline SleeveDesc sleeve_desc() {
    SleeveDesc d; // the defaults, hung from the body's shoulder; lateral +x faces up once raised
    d.top_center += kShoulderJoint;
    d.skin_top_weight = 1.0f; // the top ring follows the shoulder fully (issue 10): the fold is made square to the arm
    return d;
}

// A garment imported from glTF (shoulder --garment): it follows the arm by
// its own skin when the file has one (skin_points on the control cage), else
// the way the built-in sleeve does (each control point turned about the
// joint by a weight that grows down the arm), and folds along the seam its
// _FOLD weights mark (gregfold/network_fold.h), the row nearer the shoulder
// lifting. No area step: the drift is reported.
struct ImportedGarment {
    PatchNetwork rest, network;
    ConnectPlan plan;
    NetworkFold fold;
    bool folds = false;
    // With a skin in the file: its joints drive the cage; joints whose name
    // contains "arm" turn with the sample's arm, the rest stay.
    std::vector<PointSkin> skin;
    std::vector<bool> joint_is_arm;
    std::vector<glm::mat4> joint_matrices;
};

inline float skin_weight(const glm::vec3& p) {
    const SleeveDesc d = sleeve_desc();
    const float down = glm::dot(p - d.top_center, d.axis) / d.skin_blend_length;
    const float x = std::clamp(down, 0.0f, 1.0f);
    return d.skin_top_weight + (1.0f - d.skin_top_weight) * x * x * (3.0f - 2.0f * x);
}

inline Status update_imported(ImportedGarment& g, double raise_deg) {
    const float angle = float(glm::radians(raise_deg));
    if (!g.skin.empty()) {
        const glm::mat4 arm = glm::translate(glm::mat4(1.0f), kShoulderJoint) *
                              glm::rotate(glm::mat4(1.0f), angle, glm::vec3(0, 0, 1)) *
                              glm::translate(glm::mat4(1.0f), -kShoulderJoint);
        for (std::size_t j = 0; j < g.joint_matrices.size(); ++j) g.joint_matrices[j] = g.joint_is_arm[j] ? arm : glm::mat4(1.0f);
        if (Status s = skin_points(g.rest.patches, g.skin, g.joint_matrices, g.network.patches); !s) return s;
    } else for (std::size_t p = 0; p < g.rest.patches.size(); ++p) {
        for (int k = 0; k < kPatchPoints; ++k) {
            const glm::vec3 q = g.rest.patches[p].points[std::size_t(k)] - kShoulderJoint;
            const float a = skin_weight(g.rest.patches[p].points[std::size_t(k)]) * angle;
            const float c = std::cos(a), s = std::sin(a);
            g.network.patches[p].points[std::size_t(k)] = kShoulderJoint + glm::vec3(c * q.x - s * q.y, s * q.x + c * q.y, q.z);
        }
    }
    if (g.folds) {
        if (Status s = apply_fold(g.network, g.fold, raise_deg / 180.0); !s) return s;
    }
    Result<ConnectReport> r = connect_all(g.network, g.plan);
    if (!r) return r.error();
    return {};
}

// The settings both modes draw the cloth with, seen from `eye` looking at
// `look`; each mode adds its level and views.
inline vulkan::DrawSettings view_settings(const glm::vec3& eye, const glm::vec3& look, std::uint32_t width,
                                          std::uint32_t height, float fov_deg = 40.0f) {
    vulkan::DrawSettings s;
    s.view_proj = headless::view_projection(eye, look, fov_deg, float(width) / float(height));
    s.camera_position = eye;
    s.light_direction = kLight;
    s.base_color = kCloth;
    s.width = width;
    s.height = height;
    s.outline_pixels = 2.0f;
    return s;
}

// Inside the host's rendering: the body and the bodice as the host's own
// meshes, then the garment through gregfold, from the cages uploaded for `frame`.
inline Status draw_scene(VkCommandBuffer cmd, const headless::MeshRenderer& host, const headless::Mesh& body,
                         const headless::Mesh& bodice, vulkan::Renderer& renderer, const vulkan::PatchBuffer& cages,
                         std::uint64_t frame, const vulkan::DrawSettings& s) {
    headless::draw_mesh(cmd, host, body, s.view_proj, kSkin, kLight, s.width, s.height);
    headless::draw_mesh(cmd, host, bodice, s.view_proj, kCloth, kLight, s.width, s.height);
    Result<vulkan::DrawStats> drawn = vulkan::record_draw(renderer, cmd, cages, frame, s);
    return drawn ? Status{} : Status{drawn.error()};
}

// The window mode (window.cpp): orbit camera, keys for the arm and the views.
// `keys`: characters to press one per frame from the first (for tests; e.g.
// "WCOS+-" toggles every view once), as if typed.
int run_window(int exit_after_frames, bool validate, const std::string& keys = "");

} // namespace shoulder
