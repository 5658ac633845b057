// Internal to the core: the sleeve's per-frame loops over its control-point
// lattice (sleeve.cpp), vectorised per instruction set (isa_clones.h). Each
// computes exactly what the scalar loop it replaces computed, operation for
// operation, so the sleeve's output is bitwise unchanged.
#pragma once

#include <cstddef>

#include <glm/vec3.hpp>

namespace gregfold::detail {

// out[i] = joint + Rodrigues' rotation of rest[i] - joint about the unit
// axis k by the angle whose cosine and sine are c and s, for i in [0, n).
void rotate_points(const glm::vec3* rest, glm::vec3* out, std::size_t n, const glm::vec3& joint, const glm::vec3& k,
                   float c, float s);

// p[i] += step (sign > 0) or p[i] -= step (sign < 0), for i in [0, n).
void shift_points(glm::vec3* p, std::size_t n, const glm::vec3& step, int sign);

} // namespace gregfold::detail
