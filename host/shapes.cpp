#include "shapes.h"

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

void append(MeshData& into, const MeshData& more) {
    const std::uint32_t base = std::uint32_t(into.vertices.size());
    into.vertices.insert(into.vertices.end(), more.vertices.begin(), more.vertices.end());
    for (std::uint32_t i : more.indices) into.indices.push_back(base + i);
}

} // namespace gregfold::headless
