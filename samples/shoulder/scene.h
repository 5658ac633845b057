// The shoulder scene shared by the headless run and the window: the body
// (host meshes), the sleeve's description and the arm's pose.
#pragma once

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include <gregfold/sleeve.h>

#include "shapes.h"

namespace shoulder {

using namespace gregfold;

inline const glm::vec3 kShoulderJoint{6.4f, -1.45f, -1.5f};
inline const glm::vec3 kCloth{0.86f, 0.33f, 0.42f}, kSkin{0.98f, 0.84f, 0.72f}, kLight{0.45f, 0.85f, 0.5f};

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
    SleeveDesc d;
    d.top_center = kShoulderJoint + glm::vec3(0.0f, -0.3f, 0.0f);
    d.axis = {0.0f, -1.0f, 0.0f};
    d.lateral = {1.0f, 0.0f, 0.0f}; // the outer side of the arm faces up once raised
    d.radius = 1.05f;
    d.length = 4.2f;
    d.skin_blend_length = 2.8f;
    return d;
}

inline ArmPose pose_of(double raise_deg) {
    ArmPose p;
    p.joint = kShoulderJoint;
    p.rotation_axis = {0.0f, 0.0f, 1.0f};
    p.angle = float(glm::radians(raise_deg));
    return p;
}

// The window mode (window.cpp): orbit camera, keys for the arm and the views.
int run_window(int exit_after_frames, bool validate);

} // namespace shoulder
