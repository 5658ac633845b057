// gregfold/patch_uv.h: a patch's place in the garment's texture (its UV map,
// glTF TEXCOORD_0), so that a fabric texture can be mapped on the cloth.
//
// A Gregory patch's own (u, v) runs 0..1 on every patch; the garment's UVs
// are given at the patch's four corners and blended bilinearly inside, which
// is exact for the quads of a mesh whose UV map is affine per quad and close
// for any other (docs/gltf.md#texture-coordinates).
#pragma once

#include "gregfold/packed_types.h"

#include <array>

#include <glm/vec2.hpp>

namespace gregfold {

struct PatchUv {
    // At the patch's corners, in the order of their control points 0, 3, 12,
    // 15: (u, v) = (0, 0), (1, 0), (0, 1), (1, 1).
    std::array<PackedVec2, 4> corners{};
};

// The garment UV at the patch's (u, v): bilinear in the corners.
inline glm::vec2 uv_at(const PatchUv& uv, float u, float v) {
    const glm::vec2 bottom = uv.corners[0] + u * (uv.corners[1] - uv.corners[0]);
    const glm::vec2 top = uv.corners[2] + u * (uv.corners[3] - uv.corners[2]);
    return bottom + v * (top - bottom);
}

} // namespace gregfold
