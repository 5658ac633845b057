// gregfold/dual_quaternion_skinning.h: control points that follow a skeleton
// by blending rigid motions instead of matrices.
//
// Linear blend skinning (skinning.h) averages the joints' matrices, which
// shrinks the cage wherever two joints that have turned far apart share a
// point: a sleeve's shoulder ring, half arm and half torso, collapses to half
// its width at a 180-degree raise. Blending the joints' unit dual
// quaternions and normalising keeps every point's motion rigid, so a ring
// between a still torso and a raised arm turns about the shoulder joint by a
// blended angle and keeps its size (docs/fold.md#skinning-the-cage).
#pragma once

#include "gregfold/core_export.h"
#include "gregfold/packed_types.h"

#include <cstdint>
#include <span>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>

#include "gregfold/patch.h"
#include "gregfold/result.h"
#include "gregfold/skinning.h"

namespace gregfold {

// A rigid motion p -> rotate(real, p) + t, with dual = t * real / 2 (t a
// pure quaternion). real is a unit quaternion.
struct DualQuaternion {
    PackedQuat real{1.0f, 0.0f, 0.0f, 0.0f};
    PackedQuat dual{0.0f, 0.0f, 0.0f, 0.0f};
};

// q and -q are the same rotation, but a blend of two joints turns the way
// their signs say: which sign each joint's quaternion takes.
enum class QuaternionSign : std::uint8_t {
    near_identity, // real.w >= 0: the short way from the bind pose
    near_previous, // on the side of out's current entry (the previous frame's), so a
                   // joint that turns past a half turn from another keeps turning the
                   // same way instead of jumping to the other side
};

// The dual quaternion of each joint matrix. Each matrix must be a rotation
// and a translation (orthonormal columns within 1e-3, determinant positive,
// last row 0 0 0 1) with finite entries; errors name the joint (out is then
// unchanged). Allocates nothing. out holds one entry per matrix.
GREGFOLD_CORE_API Status to_dual_quaternions(std::span<const glm::mat4> joint_matrices, std::span<DualQuaternion> out,
                           QuaternionSign sign = QuaternionSign::near_identity);

// The blend of a point's joints, weights renormalised, normalised; each
// joint's quaternion is taken with the sign to_dual_quaternions gave it (no
// flip towards the heaviest joint: at a half turn between two joints that
// flip jumps from one way round to the other). A point with all weights 0
// gets the identity. Joint indices must be valid (skin_points_dual_quaternion
// checks).
GREGFOLD_CORE_API DualQuaternion blend(const PointSkin& skin, std::span<const DualQuaternion> joints);

// The motion applied to a point and to a direction.
GREGFOLD_CORE_API glm::vec3 transform_point(const DualQuaternion& q, const glm::vec3& p);
GREGFOLD_CORE_API glm::vec3 transform_direction(const DualQuaternion& q, const glm::vec3& d);

// skin_points with blended rigid motions: rest and out hold the same number
// of patches, skin 20 entries a patch. Errors for mismatched sizes or a
// joint index past joints. Allocates nothing.
GREGFOLD_CORE_API Status skin_points_dual_quaternion(std::span<const Patch> rest, std::span<const PointSkin> skin,
                                   std::span<const DualQuaternion> joints, std::span<Patch> out);

} // namespace gregfold
