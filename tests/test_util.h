// Helpers shared by the core tests: random cages, reference formulas and
// reparameterisation of patches.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <random>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>

#include <gregfold/evaluate.h>
#include <gregfold/patch.h>

namespace gregfold::test {

// The grid kernels' accuracy measure (docs/figures.md#evaluation-rate): the
// float spacing at |x|, and a patch's extent from P0 (its largest
// |P_k - P_0| coordinate), the scale its sums relative to P0 round at.
inline double float_spacing(double x) {
    const float f = float(std::fabs(x));
    return double(std::nextafter(f, INFINITY)) - double(f);
}

inline double extent_from_p0(const Patch& p) {
    double e = 0.0;
    for (const glm::vec3& q : p.points) {
        for (int c = 0; c < 3; ++c) e = std::max(e, std::fabs(double(q[c]) - double(p.points[0][c])));
    }
    return e;
}

inline glm::vec3 random_vec(std::mt19937& rng, float lo, float hi) {
    std::uniform_real_distribution<float> d(lo, hi);
    return {d(rng), d(rng), d(rng)};
}

// A wavy cage over [x0, x0+3] x [0, 3] with independent twins: a genuine
// Gregory patch (not Bezier).
inline Patch random_patch(std::mt19937& rng, float x0 = 0.0f, float noise = 0.3f) {
    Patch p;
    for (int j = 0; j < 4; ++j) {
        for (int i = 0; i < 4; ++i) p.at(i, j) = glm::vec3(x0 + float(i), float(j), 0.0f) + random_vec(rng, -noise, noise);
    }
    for (int j = 1; j <= 2; ++j) {
        for (int i = 1; i <= 2; ++i) p.at(i, j, 1) = glm::vec3(x0 + float(i), float(j), 0.0f) + random_vec(rng, -noise, noise);
    }
    return p;
}

// Tensor-product Bernstein evaluation of a 4x4 grid, in double.
inline glm::dvec3 bezier_reference(const std::array<glm::vec3, 16>& grid, double u, double v) {
    auto b = [](int i, double t) {
        const double c[4] = {1, 3, 3, 1};
        return c[i] * std::pow(t, i) * std::pow(1.0 - t, 3 - i);
    };
    glm::dvec3 s(0.0);
    for (int j = 0; j < 4; ++j) {
        for (int i = 0; i < 4; ++i) s += b(i, u) * b(j, v) * glm::dvec3(grid[i + 4 * j]);
    }
    return s;
}

// One of the square's 8 symmetries applied to the parameter domain: the new
// patch at (u', v') is the old one at (u, v) = map(u', v'), where the map
// first flips u' and/or v', then swaps them.
struct Symmetry {
    bool flip_u = false, flip_v = false, swap = false;
};

inline void map_grid(const Symmetry& s, int i_new, int j_new, int& i_old, int& j_old) {
    int a = s.flip_u ? 3 - i_new : i_new;
    int b = s.flip_v ? 3 - j_new : j_new;
    if (s.swap) std::swap(a, b);
    i_old = a;
    j_old = b;
}

inline UV map_uv(const Symmetry& s, float u_new, float v_new) {
    float a = s.flip_u ? 1.0f - u_new : u_new;
    float b = s.flip_v ? 1.0f - v_new : v_new;
    if (s.swap) std::swap(a, b);
    return {a, b};
}

// Flips keep which twin governs which edge; a swap exchanges them (k = 1 - k).
inline Patch reparameterize(const Patch& p, const Symmetry& s) {
    Patch q;
    for (int j = 0; j < 4; ++j) {
        for (int i = 0; i < 4; ++i) {
            int io, jo;
            map_grid(s, i, j, io, jo);
            const bool interior = (i == 1 || i == 2) && (j == 1 || j == 2);
            if (!interior) {
                q.at(i, j) = p.at(io, jo);
                continue;
            }
            for (int k = 0; k < 2; ++k) q.at(i, j, k) = p.at(io, jo, s.swap ? 1 - k : k);
        }
    }
    return q;
}

inline Symmetry random_symmetry(std::mt19937& rng) {
    std::uniform_int_distribution<int> bit(0, 1);
    return {bit(rng) == 1, bit(rng) == 1, bit(rng) == 1};
}

// The edge of a patch whose boundary curve runs from `start` to `end` (or
// back), found by its corner points; `reversed` tells the direction.
inline bool find_edge(const Patch& p, const glm::vec3& start, const glm::vec3& end, Edge& edge, bool& reversed) {
    for (Edge e : {Edge::u0, Edge::u1, Edge::v0, Edge::v1}) {
        const CubicBezier c = boundary_curve(p, e);
        if (c.points[0] == start && c.points[3] == end) { edge = e; reversed = false; return true; }
        if (c.points[0] == end && c.points[3] == start) { edge = e; reversed = true; return true; }
    }
    return false;
}

// A random rigid motion with scale.
inline glm::mat4 random_motion(std::mt19937& rng) {
    const glm::vec3 axis = glm::normalize(random_vec(rng, -1.0f, 1.0f) + glm::vec3(1e-3f));
    std::uniform_real_distribution<float> angle(0.0f, 6.2831853f), scale(0.2f, 5.0f);
    glm::mat4 m = glm::mat4_cast(glm::angleAxis(angle(rng), axis));
    m = glm::scale(glm::mat4(1.0f), glm::vec3(scale(rng))) * m;
    m[3] = glm::vec4(random_vec(rng, -10.0f, 10.0f), 1.0f);
    return m;
}

inline Patch transformed(const Patch& p, const glm::mat4& m) {
    Patch q;
    for (int k = 0; k < kPatchPoints; ++k) q.points[k] = glm::vec3(m * glm::vec4(p.points[k], 1.0f));
    return q;
}

} // namespace gregfold::test
