#include "sleeve_kernels.h"

#include <cstring>

#include "isa_clones.h"

namespace gregfold::detail {

// The points as floats x, y, z, x, ...: plain loops over three interleaved
// streams, which the compiler vectorises in every clone. The arithmetic is
// sleeve.cpp's rotate() (glm's cross and dot) in its order of operations.
GREGFOLD_ISA_CLONES
void rotate_points(const glm::vec3* rest, glm::vec3* out, std::size_t n, const glm::vec3& joint, const glm::vec3& k,
                   float c, float s) {
    const float jx = joint.x, jy = joint.y, jz = joint.z, kx = k.x, ky = k.y, kz = k.z, one_c = 1.0f - c;
    const float* in = &rest[0].x;
    float* to = &out[0].x;
    for (std::size_t i = 0; i < n; ++i) {
        const float vx = in[3 * i] - jx, vy = in[3 * i + 1] - jy, vz = in[3 * i + 2] - jz;
        const float cx = ky * vz - vy * kz, cy = kz * vx - vz * kx, cz = kx * vy - vx * ky; // cross(k, v)
        const float d = (kx * vx + ky * vy + kz * vz) * one_c;                            // dot(k, v) (1 - c)
        to[3 * i] = jx + ((vx * c + cx * s) + kx * d);
        to[3 * i + 1] = jy + ((vy * c + cy * s) + ky * d);
        to[3 * i + 2] = jz + ((vz * c + cz * s) + kz * d);
    }
}

GREGFOLD_ISA_CLONES
void shift_points(glm::vec3* p, std::size_t n, const glm::vec3& step, int sign) {
    const float sx = step.x, sy = step.y, sz = step.z;
    float* f = &p[0].x;
    if (sign > 0) {
        for (std::size_t i = 0; i < n; ++i) {
            f[3 * i] += sx;
            f[3 * i + 1] += sy;
            f[3 * i + 2] += sz;
        }
    } else {
        for (std::size_t i = 0; i < n; ++i) {
            f[3 * i] -= sx;
            f[3 * i + 1] -= sy;
            f[3 * i + 2] -= sz;
        }
    }
}

} // namespace gregfold::detail
