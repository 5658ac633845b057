// gregfold/mesh.h: a triangle mesh, the plain data a garment arrives as
// (from glTF or any other loader) before it becomes a patch network.
#pragma once

#include "gregfold/packed_types.h"

#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace gregfold {

struct TriangleMesh {
    std::vector<PackedVec3> positions;     // required
    std::vector<PackedVec3> normals;       // empty, or one per position
    std::vector<PackedVec2> uvs;           // empty, or one per position
    std::vector<std::uint32_t> indices;   // three per triangle, counter-clockwise seen from outside
    // Skinning, when the source has it: four joints and weights per position.
    std::vector<PackedUVec4> joints;
    std::vector<PackedVec4> weights;
    // Where folds go, painted by the artist: a weight 0..1 per position (the
    // glTF attribute _FOLD). Empty when not given.
    std::vector<float> fold;
};

} // namespace gregfold
