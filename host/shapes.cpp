#include "shapes.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

namespace gregfold::headless {

MeshData make_capsule(const glm::vec3& a, const glm::vec3& b, float radius, int segments, int rings) {
    MeshData m;
    const glm::vec3 axis = glm::normalize(b - a);
    const glm::vec3 helper = std::abs(axis.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    const glm::vec3 side = glm::normalize(glm::cross(axis, helper));
    const glm::vec3 up = glm::cross(side, axis);
    // Latitude rows from the pole beyond a (-90 deg) to the pole beyond b (+90 deg).
    const int rows = 2 * rings + 2;
    for (int r = 0; r < rows; ++r) {
        const bool top = r > rings;
        const int k = top ? r - 1 : r;
        const float lat = std::numbers::pi_v<float> * (float(k) / float(2 * rings) - 0.5f);
        const glm::vec3 centre = top ? b : a;
        for (int s = 0; s <= segments; ++s) {
            const float lon = 2.0f * std::numbers::pi_v<float> * float(s) / float(segments);
            const glm::vec3 n = std::cos(lat) * (std::cos(lon) * side + std::sin(lon) * up) + std::sin(lat) * axis;
            m.vertices.push_back({centre + radius * n, n});
        }
    }
    const std::uint32_t row = std::uint32_t(segments + 1);
    for (int r = 0; r + 1 < rows; ++r) {
        for (int s = 0; s < segments; ++s) {
            const std::uint32_t i = std::uint32_t(r) * row + std::uint32_t(s);
            m.indices.insert(m.indices.end(), {i, i + row, i + 1, i + 1, i + row, i + row + 1});
        }
    }
    return m;
}

MeshData make_sphere(const glm::vec3& centre, float radius, int segments, int rings) {
    // Two hemispheres a hair apart: make_capsule's rows, with a direction to build them on.
    const glm::vec3 half{0.0f, 1e-4f * radius, 0.0f};
    return make_capsule(centre - half, centre + half, radius, segments, rings);
}

MeshData make_lathe(const glm::vec3& base, const glm::vec3& axis, const std::vector<glm::vec2>& profile, int segments) {
    MeshData m;
    const glm::vec3 helper = std::abs(axis.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    const glm::vec3 side = glm::normalize(glm::cross(axis, helper));
    const glm::vec3 up = glm::cross(side, axis);
    const std::size_t n = profile.size();
    for (std::size_t r = 0; r < n; ++r) {
        // The profile's tangent from its neighbours; the outward normal is it turned a quarter.
        const glm::vec2 d = profile[std::min(r + 1, n - 1)] - profile[r > 0 ? r - 1 : 0];
        const glm::vec2 nrm = glm::length(d) > 0.0f ? glm::normalize(glm::vec2(-d.y, d.x)) : glm::vec2(0.0f, 1.0f);
        for (int s = 0; s <= segments; ++s) {
            const float lon = 2.0f * std::numbers::pi_v<float> * float(s) / float(segments);
            const glm::vec3 radial = std::cos(lon) * side + std::sin(lon) * up;
            m.vertices.push_back({base + profile[r].x * axis + profile[r].y * radial, nrm.x * axis + nrm.y * radial});
        }
    }
    const std::uint32_t row = std::uint32_t(segments + 1);
    for (std::uint32_t r = 0; r + 1 < std::uint32_t(n); ++r) {
        for (std::uint32_t s = 0; s < std::uint32_t(segments); ++s) {
            const std::uint32_t i = r * row + s;
            m.indices.insert(m.indices.end(), {i, i + row, i + 1, i + 1, i + row, i + row + 1});
        }
    }
    return m;
}

std::vector<glm::vec2> tapered_capsule_profile(float length, float r0, float r1, int rings) {
    // The common tangent cone of the two spheres meets each at polar angle
    // pi/2 + alpha from its pole, sin(alpha) = (r0 - r1) / length.
    const float alpha = std::asin(std::clamp((r0 - r1) / length, -0.999f, 0.999f));
    const float half_pi = 0.5f * std::numbers::pi_v<float>;
    std::vector<glm::vec2> p;
    for (int i = 0; i <= rings; ++i) { // from the pole beyond 0 to the tangent circle
        const float a = -half_pi + (half_pi + alpha) * float(i) / float(rings);
        p.push_back({r0 * std::sin(a), r0 * std::cos(a)});
    }
    for (int i = 0; i <= rings; ++i) { // from the tangent circle to the pole beyond `length`
        const float a = alpha + (half_pi - alpha) * float(i) / float(rings);
        p.push_back({length + r1 * std::sin(a), r1 * std::cos(a)});
    }
    return p;
}

void append(MeshData& into, const MeshData& more) {
    const std::uint32_t base = std::uint32_t(into.vertices.size());
    into.vertices.insert(into.vertices.end(), more.vertices.begin(), more.vertices.end());
    for (std::uint32_t i : more.indices) into.indices.push_back(base + i);
}

} // namespace gregfold::headless
