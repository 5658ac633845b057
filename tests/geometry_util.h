// Tessellated-surface checks for the tests: a triangle soup of a patch
// network and a search for triangles of it that cross each other.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include <glm/glm.hpp>

#include <gregfold/evaluate.h>
#include <gregfold/network.h>

namespace gregfold::test {

// Neighbouring samples of a patch (9 x 9) whose normals turn by more than
// 60 degrees: a cusp or a fold-over.
inline std::size_t cusps(const PatchNetwork& net) {
    std::size_t n = 0;
    for (const Patch& p : net.patches) {
        glm::dvec3 normal[9][9];
        for (int j = 0; j < 9; ++j) {
            for (int i = 0; i < 9; ++i) normal[i][j] = evaluate_precise(p, i / 8.0, j / 8.0).normal;
        }
        for (int j = 0; j < 9; ++j) {
            for (int i = 0; i < 9; ++i) {
                if (i + 1 < 9 && glm::dot(normal[i][j], normal[i + 1][j]) < 0.5) ++n;
                if (j + 1 < 9 && glm::dot(normal[i][j], normal[i][j + 1]) < 0.5) ++n;
            }
        }
    }
    return n;
}

struct TriangleSoup {
    std::vector<glm::vec3> vertices;
    std::vector<std::array<std::uint32_t, 3>> triangles;
};

// Each patch on an (L+1) x (L+1) grid, two triangles a cell.
inline TriangleSoup tessellate(const PatchNetwork& net, int level) {
    TriangleSoup soup;
    const int g = level + 1;
    const GridBasis basis = make_grid_basis(g, g).value();
    std::vector<glm::vec3> pos(net.patches.size() * std::size_t(g * g)), nrm(pos.size());
    (void)evaluate_grid(basis, net.patches, pos, nrm);
    soup.vertices = pos;
    for (std::size_t p = 0; p < net.patches.size(); ++p) {
        const std::uint32_t base = std::uint32_t(p * std::size_t(g * g));
        for (int j = 0; j < level; ++j) {
            for (int i = 0; i < level; ++i) {
                const std::uint32_t a = base + std::uint32_t(j * g + i);
                soup.triangles.push_back({a, a + 1, a + std::uint32_t(g) + 1});
                soup.triangles.push_back({a, a + std::uint32_t(g) + 1, a + std::uint32_t(g)});
            }
        }
    }
    return soup;
}

namespace detail {

// Interval of a triangle on the line where it meets the other's plane.
inline bool line_interval(const float p[3], const float d[3], float& lo, float& hi) {
    // The vertex alone on its side of the plane.
    int lone = -1;
    if ((d[0] > 0) != (d[1] > 0) && (d[0] > 0) != (d[2] > 0)) lone = 0;
    else if ((d[1] > 0) != (d[0] > 0) && (d[1] > 0) != (d[2] > 0)) lone = 1;
    else if ((d[2] > 0) != (d[0] > 0) && (d[2] > 0) != (d[1] > 0)) lone = 2;
    if (lone < 0) return false;
    const int a = (lone + 1) % 3, b = (lone + 2) % 3;
    const float ta = p[lone] + (p[a] - p[lone]) * d[lone] / (d[lone] - d[a]);
    const float tb = p[lone] + (p[b] - p[lone]) * d[lone] / (d[lone] - d[b]);
    lo = std::min(ta, tb);
    hi = std::max(ta, tb);
    return true;
}

} // namespace detail

// True when the triangles cross: each straddles the other's plane and their
// intervals on the planes' common line overlap (the interval test for
// triangle pairs). Coplanar or merely touching pairs count as not crossing.
inline bool triangles_cross(const glm::vec3 t1[3], const glm::vec3 t2[3]) {
    const glm::vec3 n2 = glm::cross(t2[1] - t2[0], t2[2] - t2[0]);
    const glm::vec3 n1 = glm::cross(t1[1] - t1[0], t1[2] - t1[0]);
    const float e1 = 1e-6f * glm::length(n1), e2 = 1e-6f * glm::length(n2);
    float d1[3], d2[3];
    for (int i = 0; i < 3; ++i) {
        d1[i] = glm::dot(n2, t1[i] - t2[0]);
        d2[i] = glm::dot(n1, t2[i] - t1[0]);
        if (std::abs(d1[i]) < e2) return false; // touching the other's plane: not a crossing
        if (std::abs(d2[i]) < e1) return false;
    }
    if ((d1[0] > 0) == (d1[1] > 0) && (d1[1] > 0) == (d1[2] > 0)) return false;
    if ((d2[0] > 0) == (d2[1] > 0) && (d2[1] > 0) == (d2[2] > 0)) return false;
    const glm::vec3 dir = glm::cross(n1, n2);
    float p1[3], p2[3];
    for (int i = 0; i < 3; ++i) {
        p1[i] = glm::dot(dir, t1[i]);
        p2[i] = glm::dot(dir, t2[i]);
    }
    float lo1, hi1, lo2, hi2;
    if (!detail::line_interval(p1, d1, lo1, hi1) || !detail::line_interval(p2, d2, lo2, hi2)) return false;
    return lo1 < hi2 && lo2 < hi1;
}

// Pairs of triangles that cross, among those sharing no vertex (within
// `weld` of each other, so neighbours across patch edges are not counted).
inline std::size_t count_crossings(const TriangleSoup& soup, float weld, std::vector<std::uint64_t>* pairs = nullptr) {
    const std::size_t n = soup.triangles.size();
    std::vector<glm::vec3> lo(n), hi(n);
    float mean_extent = 0.0f;
    for (std::size_t t = 0; t < n; ++t) {
        lo[t] = hi[t] = soup.vertices[soup.triangles[t][0]];
        for (int k = 1; k < 3; ++k) {
            lo[t] = glm::min(lo[t], soup.vertices[soup.triangles[t][k]]);
            hi[t] = glm::max(hi[t], soup.vertices[soup.triangles[t][k]]);
        }
        const glm::vec3 e = hi[t] - lo[t];
        mean_extent += std::max(e.x, std::max(e.y, e.z));
    }
    const float cell = 2.0f * mean_extent / float(std::max<std::size_t>(n, 1)) + 1e-6f;
    auto key = [](int x, int y, int z) {
        return (std::int64_t(x) * 73856093) ^ (std::int64_t(y) * 19349663) ^ (std::int64_t(z) * 83492791);
    };
    std::unordered_map<std::int64_t, std::vector<std::uint32_t>> grid;
    for (std::size_t t = 0; t < n; ++t) {
        const glm::ivec3 a(glm::floor(lo[t] / cell)), b(glm::floor(hi[t] / cell));
        for (int x = a.x; x <= b.x; ++x)
            for (int y = a.y; y <= b.y; ++y)
                for (int z = a.z; z <= b.z; ++z) grid[key(x, y, z)].push_back(std::uint32_t(t));
    }
    auto shares_vertex = [&](std::size_t s, std::size_t t) {
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                if (glm::length(soup.vertices[soup.triangles[s][i]] - soup.vertices[soup.triangles[t][j]]) <= weld) return true;
        return false;
    };
    std::size_t crossings = 0;
    std::vector<std::uint64_t> seen;
    for (const auto& [k, list] : grid) {
        for (std::size_t i = 0; i < list.size(); ++i) {
            for (std::size_t j = i + 1; j < list.size(); ++j) {
                const std::uint32_t s = std::min(list[i], list[j]), t = std::max(list[i], list[j]);
                if (glm::any(glm::lessThan(hi[s], lo[t])) || glm::any(glm::lessThan(hi[t], lo[s]))) continue;
                if (shares_vertex(s, t)) continue;
                const glm::vec3 a[3] = {soup.vertices[soup.triangles[s][0]], soup.vertices[soup.triangles[s][1]],
                                        soup.vertices[soup.triangles[s][2]]};
                const glm::vec3 b[3] = {soup.vertices[soup.triangles[t][0]], soup.vertices[soup.triangles[t][1]],
                                        soup.vertices[soup.triangles[t][2]]};
                if (triangles_cross(a, b)) seen.push_back((std::uint64_t(s) << 32) | t);
            }
        }
    }
    std::sort(seen.begin(), seen.end());
    crossings = std::size_t(std::unique(seen.begin(), seen.end()) - seen.begin());
    if (pairs) pairs->assign(seen.begin(), seen.begin() + std::ptrdiff_t(crossings));
    return crossings;
}

} // namespace gregfold::test
