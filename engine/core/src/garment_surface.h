// Internal to the core: the surface check's bound (docs/fold.md#surface-bound),
// for update_garment and its tests.
#pragma once

#include <cstddef>
#include <span>

#include "gregfold/body.h"
#include "gregfold/patch.h"

namespace gregfold::detail {

// bounds[p * body.size() + k], for each of `count` patches and each capsule:
// +infinity where the ball about the patch's centre (the mean of its 20
// points) holding its points is clear of the capsule by more than
// `clearance`, the pairs the surface figure does not look at; else a lower
// bound on the signed distance to the capsule of every point of the
// patch's surface as evaluate_grid samples it. With point_bounds, also per
// patch a lower bound on every control point's signed distance to the body
// (the surface's bound, or the ball's where the pair is not looked at).
// With copy_to, each block of patches is also copied there while it is at
// hand (GarmentUpdateOptions::upload). Returns the first patch with a
// non-finite point (its bounds are not to be used; the copy stops before
// its block), or `count`.
std::size_t surface_bounds(const Patch* patches, std::size_t count, std::span<const PosedCapsule> body, float clearance,
                           double* bounds, double* point_bounds = nullptr, Patch* copy_to = nullptr);

} // namespace gregfold::detail
