// Internal to the core: the skinning loops without their checks, for a
// range of patches, so that update_garment (whose skin and joint count
// make_garment checked once) can run them in chunks on the host's threads.
// The public skin_points / skin_points_dual_quaternion check, then run these
// over every patch: the same operations on the same inputs, the same bits.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/mat4x4.hpp>

#include "gregfold/dual_quaternion_skinning.h"
#include "gregfold/patch.h"
#include "gregfold/skinning.h"

namespace gregfold::detail {

// Patches [first, last): skin holds 20 entries a patch from patch 0, every
// weighted joint index below the joints given.
void skin_patches_linear(const Patch* rest, const PointSkin* skin, const glm::mat4* joints, Patch* out, std::size_t first,
                         std::size_t last);
void skin_patches_dual_quaternion(const Patch* rest, const PointSkin* skin, std::span<const DualQuaternion> joints, Patch* out,
                                  std::size_t first, std::size_t last);

// The same with the blends made once per distinct skin: blend_skins makes
// motion[c] = blend(skins[c]) and its translation; point i of the patches
// then moves by class point_class[i]'s (the same bits as blending each).
void blend_skins(std::span<const PointSkin> skins, std::span<const DualQuaternion> joints, DualQuaternion* motion,
                 glm::vec3* translation);
// With block_class (block_classes(point_class)), a block of 64 points of one
// class is moved without reading the points' classes: the same bits.
void skin_patches_by_class(const Patch* rest, const std::uint32_t* point_class, const DualQuaternion* motion,
                           const glm::vec3* translation, Patch* out, std::size_t first, std::size_t last,
                           const std::uint32_t* block_class = nullptr);
// Per 64 points of point_class from point 0: their one class, or 0xffffffff
// where they have several.
std::vector<std::uint32_t> block_classes(std::span<const std::uint32_t> point_class);

} // namespace gregfold::detail
