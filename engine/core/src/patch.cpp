#include "gregfold/patch.h"

#include <cmath>
#include <string>

#include <glm/common.hpp>

namespace gregfold {

const char* to_string(Edge edge) {
    switch (edge) {
    case Edge::u0: return "u0";
    case Edge::u1: return "u1";
    case Edge::v0: return "v0";
    case Edge::v1: return "v1";
    }
    return "?";
}

Patch make_bezier_patch(const std::array<glm::vec3, 16>& grid) {
    Patch patch;
    for (int k = 0; k < 16; ++k) patch.points[k] = grid[k];
    for (int j = 1; j <= 2; ++j) {
        for (int i = 1; i <= 2; ++i) patch.at(i, j, 1) = patch.at(i, j, 0);
    }
    return patch;
}

bool is_bezier(const Patch& patch) {
    for (int j = 1; j <= 2; ++j) {
        for (int i = 1; i <= 2; ++i) {
            if (patch.at(i, j, 0) != patch.at(i, j, 1)) return false;
        }
    }
    return true;
}

EdgeIndices edge_indices(Edge edge) {
    switch (edge) {
    case Edge::u0: // V_t = P(0,t); across: P10, P111, P121, P13
        return {{point_index(0, 0), point_index(0, 1), point_index(0, 2), point_index(0, 3)},
                {point_index(1, 0), point_index(1, 1, 1), point_index(1, 2, 1), point_index(1, 3)}};
    case Edge::u1: // V_t = P(3,t); across: P20, P211, P221, P23
        return {{point_index(3, 0), point_index(3, 1), point_index(3, 2), point_index(3, 3)},
                {point_index(2, 0), point_index(2, 1, 1), point_index(2, 2, 1), point_index(2, 3)}};
    case Edge::v0: // V_t = P(t,0); across: P01, P110, P210, P31
        return {{point_index(0, 0), point_index(1, 0), point_index(2, 0), point_index(3, 0)},
                {point_index(0, 1), point_index(1, 1, 0), point_index(2, 1, 0), point_index(3, 1)}};
    case Edge::v1: // V_t = P(t,3); across: P02, P120, P220, P32
        return {{point_index(0, 3), point_index(1, 3), point_index(2, 3), point_index(3, 3)},
                {point_index(0, 2), point_index(1, 2, 0), point_index(2, 2, 0), point_index(3, 2)}};
    }
    return {};
}

CubicBezier boundary_curve(const Patch& patch, Edge edge) {
    const EdgeIndices idx = edge_indices(edge);
    CubicBezier curve;
    for (int i = 0; i < 4; ++i) curve.points[i] = patch.points[idx.boundary[i]];
    return curve;
}

Bounds control_bounds(const Patch& patch) {
    Bounds b{patch.points[0], patch.points[0]};
    for (const glm::vec3& p : patch.points) {
        b.min = glm::min(b.min, p);
        b.max = glm::max(b.max, p);
    }
    return b;
}

Status check_finite(const Patch& patch) {
    // Fast path: x * 0 is 0 for finite x and NaN otherwise, and the sum
    // vectorises; only a failing patch pays for finding the point.
    float probe = 0.0f;
    for (const glm::vec3& p : patch.points) probe += p.x * 0.0f + p.y * 0.0f + p.z * 0.0f;
    if (probe == 0.0f) return {};
    for (int k = 0; k < kPatchPoints; ++k) {
        const glm::vec3& p = patch.points[k];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
            return Error{ErrorCode::non_finite, "control point " + std::to_string(k) + " is not finite"};
        }
    }
    return {};
}

UV edge_uv(Edge edge, float t) {
    switch (edge) {
    case Edge::u0: return {0.0f, t};
    case Edge::u1: return {1.0f, t};
    case Edge::v0: return {t, 0.0f};
    case Edge::v1: return {t, 1.0f};
    }
    return {0.0f, 0.0f};
}

} // namespace gregfold
