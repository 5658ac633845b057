// gregfold/fold_driver.h: a fold seam's drive read from the pose.
//
// A host passes joint matrices and nothing else; the drive (0..1, the
// `drive` of apply_fold) comes from the angle of one joint relative to
// another, e.g. the upper arm's raise relative to the torso: the angle
// between a bone direction carried by the moving joint's matrix and a
// reference direction carried by the other's, mapped through a curve
// (docs/fold.md#fold-drivers).
#pragma once

#include "gregfold/core_export.h"
#include "gregfold/packed_types.h"

#include <cstddef>
#include <cstdint>
#include <numbers>
#include <span>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "gregfold/result.h"

namespace gregfold {

enum class DriveCurve : std::uint8_t {
    linear,     // (angle - from) / (to - from), clamped to [0, 1]
    smoothstep, // the same, eased: x^2 (3 - 2x)
    ease_out,   // the same, front-loaded: 1 - (1 - x)^2 = x (2 - x) (a fold that reads early in the raise)
};

struct JointAngleDriver {
    std::uint32_t joint = 1;           // the moving joint (the upper arm)
    std::uint32_t reference_joint = 0; // the joint it is measured against (the torso)
    // Directions in the joints' bind (rest) space; the joint matrices'
    // linear parts carry them into the pose. Both at rest: the arm down.
    PackedVec3 bone{0.0f, -1.0f, 0.0f};
    PackedVec3 reference{0.0f, -1.0f, 0.0f};
    float angle_from = 0.0f;                   // radians: drive 0 at or below
    float angle_to = std::numbers::pi_v<float>; // radians: drive 1 at or above (may be below angle_from: the drive falls)
    DriveCurve curve = DriveCurve::linear;
};

// Errors name the field: non-finite or zero directions, non-finite angles,
// angle_from == angle_to, an unknown curve.
GREGFOLD_CORE_API Status validate_driver(const JointAngleDriver& driver);

// The angle in radians (0..pi) between the posed bone and the posed
// reference, by atan2 (accurate near 0 and pi). Errors for a joint index
// past joint_matrices, non-finite matrices or a direction a matrix sends to
// zero. Allocates nothing on success.
GREGFOLD_CORE_API Result<double> joint_angle(const JointAngleDriver& driver, std::span<const glm::mat4> joint_matrices);

// The curve alone: angle (radians) -> drive in [0, 1].
GREGFOLD_CORE_API double drive_of_angle(const JointAngleDriver& driver, double angle);

// drive_of_angle(joint_angle(...)).
GREGFOLD_CORE_API Result<double> drive_from_pose(const JointAngleDriver& driver, std::span<const glm::mat4> joint_matrices);

} // namespace gregfold
