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

// A surface of revolution about the axis through `base` along unit `axis`:
// `profile` lists (height along the axis, radius) from one end to the other,
// each end at radius 0 so the surface closes. The normals come from the
// profile's slope, so a smooth profile shades without the creases a union of
// capsules of different radii leaves where they meet.
MeshData make_lathe(const glm::vec3& base, const glm::vec3& axis, const std::vector<glm::vec2>& profile, int segments = 32);

// The profile of a capsule whose radius changes along it (a sphere of `r0`
// at height 0 and one of `r1` at `length`, joined by their common tangent
// cone), `rings` rows per end: for make_lathe.
std::vector<glm::vec2> tapered_capsule_profile(float length, float r0, float r1, int rings = 8);

// Appends `more` to `into`, offsetting its indices.
void append(MeshData& into, const MeshData& more);

} // namespace gregfold::headless
