// gregfold/skinning.h: control points that follow a skeleton.
//
// Linear blend skinning of the control cage itself: each of a network's
// points carries up to four joints and weights (from the garment's mesh,
// see GarmentBuild::skin), and every frame
//   p' = sum_i weight_i * joint_matrix[joint_i] * p_rest.
// Skinning the cage (not the tessellated surface) keeps the per-frame CPU
// cost at 20 points a patch; connect_all afterwards restores G1.
#pragma once

#include "gregfold/core_export.h"
#include "gregfold/packed_types.h"

#include <array>
#include <cstdint>
#include <span>
#include <utility>

#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

#include "gregfold/patch.h"
#include "gregfold/result.h"

namespace gregfold {

struct PointSkin {
    PackedUVec4 joints{0u};
    PackedVec4 weights{0.0f}; // sum 1 (or all 0: the point stays at rest)
};

// A skin being blended, as a mesh builder makes new points from old ones:
// joint -> weight for up to 16 joints, summed as the points are (by the
// builder's interpolation or refinement weights), then cut to the four
// largest shares. Negative shares (a refinement stencil's phantom points)
// count as 0.
struct GREGFOLD_CORE_API SkinBlend {
    std::array<std::pair<std::uint32_t, float>, 16> w{};
    int n = 0; // joints in w

    void add(std::uint32_t joint, float weight); // 0 is ignored; past 16 joints, dropped
    void add(const SkinBlend& other, float scale);
    // The four largest, renormalised to sum 1 (all 0 when none is positive).
    PointSkin top4() const;
};

// rest and out hold the same number of patches; skin holds 20 entries a
// patch, in canonical order. Errors for mismatched sizes or a joint index
// past joint_matrices. Allocates nothing.
GREGFOLD_CORE_API Status skin_points(std::span<const Patch> rest, std::span<const PointSkin> skin, std::span<const glm::mat4> joint_matrices,
                   std::span<Patch> out);

} // namespace gregfold
