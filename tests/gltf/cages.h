// Subdivision cages as an exporter writes them (every quad two consecutive
// triangles), made procedurally: a tube, a draped grid with tight folds, a UV
// sphere with triangle-fan poles. Used by the quad-recovery and limit-surface
// tests and the import benchmark.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <gregfold/mesh.h>

namespace gregfold_test {

// Quad a b c d (counter-clockwise) as two triangles along the diagonal a-c
// or, with `other_diagonal`, b-d.
inline void put_quad(std::vector<std::uint32_t>& idx, std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d,
                     bool other_diagonal) {
    if (other_diagonal) {
        idx.insert(idx.end(), {a, b, d, b, c, d});
    } else {
        idx.insert(idx.end(), {a, b, c, a, c, d});
    }
}

// A deterministic hash bit, to mix the two diagonals.
inline bool coin(std::uint32_t i, std::uint32_t j) {
    std::uint32_t h = i * 73856093u ^ j * 19349663u;
    h ^= h >> 13;
    h *= 0x5bd1e995u;
    h ^= h >> 15;
    return (h & 1u) != 0;
}

// An open tube along z: `around` quads round, `along` quads long, radius 1,
// outward facing, the diagonals mixed.
inline gregfold::TriangleMesh quad_tube(int around, int along, float length) {
    gregfold::TriangleMesh m;
    for (int j = 0; j <= along; ++j) {
        for (int i = 0; i < around; ++i) {
            const float a = 6.2831853f * float(i) / float(around);
            m.positions.emplace_back(std::cos(a), std::sin(a), length * float(j) / float(along));
        }
    }
    auto at = [&](int i, int j) { return std::uint32_t(j * around + (i % around)); };
    for (int j = 0; j < along; ++j) {
        for (int i = 0; i < around; ++i) put_quad(m.indices, at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1), coin(std::uint32_t(i), std::uint32_t(j)));
    }
    return m;
}

// A side x side grid of unit-`cell` squares bent without stretching into
// folds whose ridges run at 30 degrees to the grid: the cross-section is
// the arc-length curve of tangent angle 1.1 sin(2 pi s / (4 cells)), so
// every quad keeps its right angles and edge lengths but is non-planar,
// folded about its diagonal as a simulated drape is. Diagonals mixed.
inline gregfold::TriangleMesh folded_grid(int side, float cell) {
    gregfold::TriangleMesh m;
    const float phi = 0.5235988f, wavelength = 4.0f * cell, amplitude = 1.1f;
    auto section = [&](float s) { // (X, Z) at arc length s, Simpson's rule
        const int n = 64;
        float x = 0.0f, z = 0.0f;
        for (int k = 0; k <= n; ++k) {
            const float t = s * float(k) / float(n);
            const float w = (k == 0 || k == n) ? 1.0f : (k % 2 ? 4.0f : 2.0f);
            const float th = amplitude * std::sin(6.2831853f * t / wavelength);
            x += w * std::cos(th);
            z += w * std::sin(th);
        }
        return glm::vec2(x, z) * (s / (3.0f * float(n)));
    };
    for (int j = 0; j <= side; ++j) {
        for (int i = 0; i <= side; ++i) {
            const float x = float(i) * cell, y = float(j) * cell;
            const float p = x * std::cos(phi) + y * std::sin(phi), q = -x * std::sin(phi) + y * std::cos(phi);
            const glm::vec2 xz = section(p);
            // Back to the grid's frame: p's direction bends, q stays straight.
            m.positions.emplace_back(xz.x * std::cos(phi) - q * std::sin(phi), xz.x * std::sin(phi) + q * std::cos(phi), xz.y);
        }
    }
    auto at = [&](int i, int j) { return std::uint32_t(j * (side + 1) + i); };
    for (int j = 0; j < side; ++j) {
        for (int i = 0; i < side; ++i) put_quad(m.indices, at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1), coin(std::uint32_t(i), std::uint32_t(j)));
    }
    return m;
}

// A UV sphere of radius 1: `segments` round, `rings` bands, the two polar
// bands triangle fans, the rest quads with mixed diagonals.
inline gregfold::TriangleMesh uv_sphere(int segments, int rings) {
    gregfold::TriangleMesh m;
    m.positions.emplace_back(0.0f, 0.0f, -1.0f);
    for (int r = 1; r < rings; ++r) {
        const float polar = 3.14159265f * float(r) / float(rings);
        for (int s = 0; s < segments; ++s) {
            const float a = 6.2831853f * float(s) / float(segments);
            m.positions.emplace_back(std::sin(polar) * std::cos(a), std::sin(polar) * std::sin(a), -std::cos(polar));
        }
    }
    m.positions.emplace_back(0.0f, 0.0f, 1.0f);
    const std::uint32_t top = std::uint32_t(m.positions.size() - 1);
    auto at = [&](int s, int r) { return std::uint32_t(1 + (r - 1) * segments + (s % segments)); };
    for (int s = 0; s < segments; ++s) m.indices.insert(m.indices.end(), {0u, at(s + 1, 1), at(s, 1)});
    for (int r = 1; r < rings - 1; ++r) {
        for (int s = 0; s < segments; ++s) put_quad(m.indices, at(s, r), at(s + 1, r), at(s + 1, r + 1), at(s, r + 1), coin(std::uint32_t(s), std::uint32_t(r)));
    }
    for (int s = 0; s < segments; ++s) m.indices.insert(m.indices.end(), {top, at(s, rings - 1), at(s + 1, rings - 1)});
    return m;
}

} // namespace gregfold_test
