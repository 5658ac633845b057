// gregfold/body.h: the body a garment is worn on, as a collision proxy of
// capsules and spheres, each following a joint (docs/fold.md#body-proxy);
// the depth of cloth inside it; and the tessellated surface's penetration,
// the figure of docs/fold.md#penetration.
#pragma once

#include "gregfold/core_export.h"
#include "gregfold/packed_types.h"

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "gregfold/evaluate.h"
#include "gregfold/patch.h"
#include "gregfold/result.h"

namespace gregfold {

// The points within `radius` of the segment a-b; a sphere when a == b. The
// ends are in the joint's bind (rest) space: joint_matrices[joint] carries
// them into the pose (the radius is not scaled).
struct Capsule {
    std::uint32_t joint = 0;
    PackedVec3 a{0.0f};
    PackedVec3 b{0.0f};
    float radius = 0.0f;
};

// A capsule in the pose.
struct PosedCapsule {
    PackedVec3 a{0.0f};
    PackedVec3 b{0.0f};
    float radius = 0.0f;
};

// Errors name the capsule: non-finite ends, a radius that is not positive
// and finite. Joint indices are checked against the matrices when posing.
GREGFOLD_CORE_API Status validate_capsules(std::span<const Capsule> capsules);

// out[i] = capsules[i] moved by its joint's matrix. Errors name the capsule
// whose joint is past joint_matrices, or whose matrix is not finite.
// Allocates nothing on success.
GREGFOLD_CORE_API Status pose_capsules(std::span<const Capsule> capsules, std::span<const glm::mat4> joint_matrices,
                     std::span<PosedCapsule> out);

// The point of segment a-b nearest to p.
GREGFOLD_CORE_API glm::vec3 closest_point_on_axis(const PosedCapsule& c, const glm::vec3& p);

// Signed distance from p to the capsule's surface: negative inside.
GREGFOLD_CORE_API float signed_distance(const PosedCapsule& c, const glm::vec3& p);

// signed_distance(c, points[i]) into out[i] for every i below both sizes:
// the same bits, several points at a time (for per-frame checks).
GREGFOLD_CORE_API void signed_distances(const PosedCapsule& c, std::span<const glm::vec3> points, std::span<float> out);

// The smallest signed distance to any capsule of the body (+infinity for an
// empty body), and which capsule gives it.
struct BodyDistance {
    float distance = std::numeric_limits<float>::infinity();
    std::uint32_t capsule = 0;
};
GREGFOLD_CORE_API BodyDistance signed_distance(std::span<const PosedCapsule> body, const glm::vec3& p);

// p moved out of every capsule to at least radius + clearance (+ extra[i]
// for capsule i, when extra is not empty) from its axis, along the capsule's
// normal (the direction from the axis to p); capsules in order, `sweeps`
// times (a point between two capsules settles in a few). A point exactly on
// an axis goes out along a fixed direction normal to it.
GREGFOLD_CORE_API glm::vec3 push_out(std::span<const PosedCapsule> body, const glm::vec3& p, float clearance,
                   std::span<const float> extra = {}, int sweeps = 2);

// push_out(body, points[j], clearance, margins j, 2) for every point, in
// place: margins is empty (none) or holds body.size() entries a point, point
// j's at [j * body.size(), (j + 1) * body.size()). The same bits, several
// points at a time (for per-frame use; allocates nothing).
GREGFOLD_CORE_API void push_out_points(std::span<const PosedCapsule> body, float clearance, std::span<const float> margins,
                     std::span<glm::vec3> points);

// docs/fold.md#penetration on the tessellated surface: every patch sampled
// on an n x n grid (evaluate_grid), each sample's depth inside each capsule.
struct Penetration {
    double worst_percent = 0.0;  // deepest sample inside a capsule, % of that capsule's radius; 0: none inside
    double worst_depth = 0.0;    // the same depth in scene units
    std::uint32_t capsule = 0;   // of the worst sample
    std::uint32_t patch = 0;
    std::size_t samples_inside = 0;
    double min_clearance = std::numeric_limits<double>::infinity(); // smallest signed distance of any sample to the proxy
};

// The grid and buffers the measurement needs, made once for a patch count
// so the measurement allocates nothing per frame.
struct SurfaceSampler {
    GridBasis basis;
    std::vector<PackedVec3> positions;
    std::vector<PackedVec3> normals;
};
// n in [2, 1025] samples a side.
GREGFOLD_CORE_API Result<SurfaceSampler> make_surface_sampler(std::size_t patch_count, int n);

// Errors when the sampler was made for another patch count, or for
// non-finite control points (evaluate_grid's message).
GREGFOLD_CORE_API Result<Penetration> measure_penetration(SurfaceSampler& sampler, std::span<const Patch> patches,
                                        std::span<const PosedCapsule> body);
// The same with a sampler made for the call.
GREGFOLD_CORE_API Result<Penetration> measure_penetration(std::span<const Patch> patches, std::span<const PosedCapsule> body, int n);

} // namespace gregfold
