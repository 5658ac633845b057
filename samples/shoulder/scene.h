// The shoulder scene shared by the headless run and the window: the body
// (host meshes), the sleeve's description, the arm's pose, and how the two
// are drawn.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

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

inline headless::MeshData body_mesh(double raise_deg) {
    const float a = float(glm::radians(raise_deg));
    const glm::vec3 dir(std::sin(a), -std::cos(a), 0.0f);
    headless::MeshData m = headless::make_capsule({0.5f, -7.0f, -1.5f}, {0.5f, -2.4f, -1.5f}, 2.3f); // torso
    headless::append(m, headless::make_capsule({1.0f, -1.25f, -1.5f}, {5.6f, -1.25f, -1.5f}, 0.72f)); // shoulder
    headless::append(m, headless::make_capsule({5.6f, -1.25f, -1.5f}, kShoulderJoint, 0.8f));         // joint
    headless::append(m, headless::make_capsule(kShoulderJoint, kShoulderJoint + 4.4f * dir, 0.72f));  // arm
    headless::append(m, headless::make_capsule({0.5f, -1.0f, -1.5f}, {0.5f, 1.2f, -1.5f}, 0.6f));     // neck
    return m;
}

inline SleeveDesc sleeve_desc() {
    SleeveDesc d; // the defaults, hung from the body's shoulder; lateral +x faces up once raised
    d.top_center += kShoulderJoint;
    return d;
}

inline ArmPose pose_of(double raise_deg) {
    ArmPose p;
    p.joint = kShoulderJoint;
    p.rotation_axis = {0.0f, 0.0f, 1.0f};
    p.angle = float(glm::radians(raise_deg));
    return p;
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
                                          std::uint32_t height) {
    vulkan::DrawSettings s;
    s.view_proj = headless::view_projection(eye, look, 40.0f, float(width) / float(height));
    s.camera_position = eye;
    s.light_direction = kLight;
    s.base_color = kCloth;
    s.width = width;
    s.height = height;
    s.outline_pixels = 2.0f;
    return s;
}

// Inside the host's rendering: the body as the host's own mesh, then the
// garment through gregfold, from the cages uploaded for `frame`.
inline Status draw_scene(VkCommandBuffer cmd, const headless::MeshRenderer& host, const headless::Mesh& body,
                         vulkan::Renderer& renderer, const vulkan::PatchBuffer& cages, std::uint64_t frame,
                         const vulkan::DrawSettings& s) {
    headless::draw_mesh(cmd, host, body, s.view_proj, kSkin, kLight, s.width, s.height);
    Result<vulkan::DrawStats> drawn = vulkan::record_draw(renderer, cmd, cages, frame, s);
    return drawn ? Status{} : Status{drawn.error()};
}

// The window mode (window.cpp): orbit camera, keys for the arm and the views.
// `keys`: characters to press one per frame from the first (for tests; e.g.
// "WCOS+-" toggles every view once), as if typed.
int run_window(int exit_after_frames, bool validate, const std::string& keys = "");

} // namespace shoulder
