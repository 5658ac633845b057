// Simple host-side meshes for the samples and benchmarks.
#pragma once

#include <vector>

#include <glm/mat4x4.hpp>

#include "mesh_renderer.h"

namespace gregfold::headless {

struct MeshData {
    std::vector<MeshVertex> vertices;
    std::vector<std::uint32_t> indices;
};

// A capsule of `radius` around the segment from `a` to `b`, `segments`
// around and `rings` per hemisphere; counter-clockwise seen from outside.
MeshData make_capsule(const glm::vec3& a, const glm::vec3& b, float radius, int segments = 32, int rings = 8);

// A sphere of `radius` about `centre`: a capsule whose axis has no length,
// its poles on the y axis (make_capsule needs a direction from a to b).
MeshData make_sphere(const glm::vec3& centre, float radius, int segments = 32, int rings = 12);

// Appends `more` to `into`, offsetting its indices.
void append(MeshData& into, const MeshData& more);

} // namespace gregfold::headless
