// Tessellated-surface checks for the tests: a triangle soup of a patch
// network and a search for triangles of it that cross each other.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <utility>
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

// An indexed triangle mesh of a tessellation or of an input mesh, its
// vertices welded, so triangles that touch share indices: the
// self-intersection count below leaves out pairs that share a vertex.
struct WeldedSoup {
    std::vector<glm::dvec3> vertices;
    std::vector<std::array<std::uint32_t, 3>> triangles;
    std::vector<std::uint32_t> source; // per triangle: the patch (tessellation) or input triangle it came from
    double size = 0.0;                 // the bounding box diagonal
};

namespace detail {

inline double box_diagonal(const std::vector<glm::dvec3>& points) {
    glm::dvec3 lo(1e300), hi(-1e300);
    for (const glm::dvec3& p : points) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    return points.empty() ? 0.0 : glm::length(hi - lo);
}

// Vertices within `weld` of an earlier one take its index (a spatial hash
// of cells `weld` wide, the 27 cells about each vertex searched).
inline std::vector<std::uint32_t> weld_points(const std::vector<glm::dvec3>& points, double weld, std::vector<glm::dvec3>& kept) {
    auto key = [](glm::i64vec3 c) {
        return std::uint64_t(c.x) * 73856093u ^ std::uint64_t(c.y) * 19349663u ^ std::uint64_t(c.z) * 83492791u;
    };
    std::unordered_multimap<std::uint64_t, std::uint32_t> cells;
    std::vector<std::uint32_t> index(points.size());
    const double width = weld > 0.0 ? weld : 1e-9 * std::max(box_diagonal(points), 1e-300); // weld 0: bitwise-equal points only
    for (std::size_t k = 0; k < points.size(); ++k) {
        const glm::i64vec3 c(glm::floor(points[k] / width));
        std::uint32_t found = 0xffffffffu;
        for (int dx = -1; dx <= 1 && found == 0xffffffffu; ++dx)
            for (int dy = -1; dy <= 1 && found == 0xffffffffu; ++dy)
                for (int dz = -1; dz <= 1 && found == 0xffffffffu; ++dz) {
                    const auto range = cells.equal_range(key(c + glm::i64vec3(dx, dy, dz)));
                    for (auto it = range.first; it != range.second; ++it) {
                        if (glm::length(kept[it->second] - points[k]) <= weld) {
                            found = it->second;
                            break;
                        }
                    }
                }
        if (found == 0xffffffffu) {
            found = std::uint32_t(kept.size());
            kept.push_back(points[k]);
            cells.emplace(key(c), found);
        }
        index[k] = found;
    }
    return index;
}

// Triangles whose corners welded together are dropped.
inline void add_triangle(WeldedSoup& s, std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t source) {
    if (a == b || b == c || a == c) return;
    s.triangles.push_back({a, b, c});
    s.source.push_back(source);
}

} // namespace detail

// Each patch on an n x n grid of samples (evaluate_grid), two triangles a
// cell, samples within 1e-6 of the network's size welded: neighbours along a
// patch edge share their vertices there.
inline WeldedSoup welded_tessellation(const PatchNetwork& net, int n) {
    const GridBasis basis = make_grid_basis(n, n).value();
    std::vector<glm::vec3> pos(net.patches.size() * std::size_t(n * n)), nrm(pos.size());
    (void)evaluate_grid(basis, net.patches, pos, nrm);
    const std::vector<glm::dvec3> points(pos.begin(), pos.end());
    WeldedSoup s;
    s.size = detail::box_diagonal(points);
    const std::vector<std::uint32_t> at = detail::weld_points(points, 1e-6 * s.size, s.vertices);
    for (std::size_t p = 0; p < net.patches.size(); ++p) {
        const std::size_t base = p * std::size_t(n * n);
        for (int j = 0; j + 1 < n; ++j) {
            for (int i = 0; i + 1 < n; ++i) {
                const std::size_t a = base + std::size_t(j * n + i), b = a + 1, c = a + std::size_t(n) + 1, d = a + std::size_t(n);
                detail::add_triangle(s, at[a], at[b], at[c], std::uint32_t(p));
                detail::add_triangle(s, at[a], at[c], at[d], std::uint32_t(p));
            }
        }
    }
    return s;
}

// An input mesh's triangles, positions welded when bitwise equal (as the
// builders weld them).
inline WeldedSoup welded_mesh(const std::vector<glm::dvec3>& positions, const std::vector<std::uint32_t>& indices) {
    WeldedSoup s;
    s.size = detail::box_diagonal(positions);
    const std::vector<std::uint32_t> at = detail::weld_points(positions, 0.0, s.vertices);
    for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
        detail::add_triangle(s, at[indices[t]], at[indices[t + 1]], at[indices[t + 2]], std::uint32_t(t / 3));
    }
    return s;
}

// The welded mesh's topology: a surface without cracks has the Euler
// characteristic and open boundary loops of the mesh it was made from.
struct SoupTopology {
    long long euler = 0;             // V - E + F
    std::size_t boundary_edges = 0;  // edges of one triangle
    std::size_t boundary_loops = 0;  // connected chains of boundary edges
    std::size_t non_manifold_edges = 0;
};

inline SoupTopology topology(const WeldedSoup& s) {
    std::vector<std::uint64_t> edges; // (low << 32 | high), one entry a triangle side, sorted: a run is one edge
    edges.reserve(3 * s.triangles.size());
    for (const auto& t : s.triangles) {
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = std::min(t[std::size_t(k)], t[std::size_t((k + 1) % 3)]);
            const std::uint32_t b = std::max(t[std::size_t(k)], t[std::size_t((k + 1) % 3)]);
            edges.push_back((std::uint64_t(a) << 32) | b);
        }
    }
    std::sort(edges.begin(), edges.end());
    std::vector<bool> used(s.vertices.size(), false);
    for (const auto& t : s.triangles) used[t[0]] = used[t[1]] = used[t[2]] = true;
    SoupTopology r;
    std::vector<std::uint32_t> parent(s.vertices.size());
    for (std::uint32_t v = 0; v < parent.size(); ++v) parent[v] = v;
    auto find = [&](std::uint32_t v) {
        while (parent[v] != v) v = parent[v] = parent[parent[v]];
        return v;
    };
    std::vector<bool> on_boundary(s.vertices.size(), false);
    long long distinct = 0;
    for (std::size_t i = 0; i < edges.size();) {
        std::size_t j = i;
        while (j < edges.size() && edges[j] == edges[i]) ++j;
        ++distinct;
        if (j - i > 2) ++r.non_manifold_edges;
        if (j - i == 1) {
            ++r.boundary_edges;
            const std::uint32_t a = std::uint32_t(edges[i] >> 32), b = std::uint32_t(edges[i] & 0xffffffffu);
            on_boundary[a] = on_boundary[b] = true;
            parent[find(a)] = find(b);
        }
        i = j;
    }
    for (std::uint32_t v = 0; v < parent.size(); ++v) r.boundary_loops += on_boundary[v] && find(v) == v;
    r.euler = (long long)std::count(used.begin(), used.end(), true) - distinct + (long long)s.triangles.size();
    return r;
}

namespace detail {

// Orientation of c about the 2-D segment a b, 0 within eps (a length, times |b - a|).
inline int side_2d(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c, double eps) {
    const double o = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    const double tol = eps * glm::length(b - a);
    return o > tol ? 1 : o < -tol ? -1 : 0;
}

inline bool segments_meet_2d(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c, glm::dvec2 d, double eps) {
    const int s1 = side_2d(a, b, c, eps), s2 = side_2d(a, b, d, eps), s3 = side_2d(c, d, a, eps), s4 = side_2d(c, d, b, eps);
    if (s1 * s2 < 0 && s3 * s4 < 0) return true;
    auto on = [&](glm::dvec2 p, glm::dvec2 q, glm::dvec2 x, int side) {
        return side == 0 && glm::dot(x - p, x - q) <= eps * eps;
    };
    return on(a, b, c, s1) || on(a, b, d, s2) || on(c, d, a, s3) || on(c, d, b, s4);
}

inline bool inside_2d(const glm::dvec2 t[3], glm::dvec2 p, double eps) {
    const int a = side_2d(t[0], t[1], p, eps), b = side_2d(t[1], t[2], p, eps), c = side_2d(t[2], t[0], p, eps);
    return (a >= 0 && b >= 0 && c >= 0) || (a <= 0 && b <= 0 && c <= 0);
}

// Coplanar triangles (normal n): they meet if an edge of one crosses an
// edge of the other or one holds a corner of the other.
inline bool coplanar_meet(const glm::dvec3 a[3], const glm::dvec3 b[3], const glm::dvec3& n, double eps) {
    const glm::dvec3 m = glm::abs(n);
    const int drop = m.x >= m.y && m.x >= m.z ? 0 : m.y >= m.z ? 1 : 2;
    auto flat = [&](const glm::dvec3& p) { return drop == 0 ? glm::dvec2(p.y, p.z) : drop == 1 ? glm::dvec2(p.x, p.z) : glm::dvec2(p.x, p.y); };
    const glm::dvec2 p[3] = {flat(a[0]), flat(a[1]), flat(a[2])}, q[3] = {flat(b[0]), flat(b[1]), flat(b[2])};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            if (segments_meet_2d(p[i], p[(i + 1) % 3], q[j], q[(j + 1) % 3], eps)) return true;
    return inside_2d(p, q[0], eps) || inside_2d(q, p[0], eps);
}

} // namespace detail

// True when two triangles meet. As in Moller's test ("A fast
// triangle-triangle intersection test", 1997), in double: each corner's
// distance to the other's plane is taken as 0 within eps (a length), and a
// triangle wholly on one side of the other's plane does not meet it. Else
// the part of A in B's plane (a segment: its corners on the plane and its
// edges' crossings) is tested against B in that plane (A meets B exactly
// where that segment does), so nearly parallel planes, whose common line
// is ill-conditioned, are no trouble; a coplanar pair is tested in its plane.
// Touching within eps counts as meeting, so a crossing through a corner or
// an edge is not missed.
inline bool triangles_intersect(const glm::dvec3 a[3], const glm::dvec3 b[3], double eps) {
    const glm::dvec3 na = glm::cross(a[1] - a[0], a[2] - a[0]), nb = glm::cross(b[1] - b[0], b[2] - b[0]);
    if (glm::length(na) == 0.0 || glm::length(nb) == 0.0) return false;
    const glm::dvec3 ua = glm::normalize(na), ub = glm::normalize(nb);
    double da[3], db[3];
    for (int i = 0; i < 3; ++i) {
        da[i] = glm::dot(ub, a[i] - b[0]);
        db[i] = glm::dot(ua, b[i] - a[0]);
        if (std::abs(da[i]) <= eps) da[i] = 0.0;
        if (std::abs(db[i]) <= eps) db[i] = 0.0;
    }
    auto one_side = [](const double d[3]) { return (d[0] > 0 && d[1] > 0 && d[2] > 0) || (d[0] < 0 && d[1] < 0 && d[2] < 0); };
    if (one_side(da) || one_side(db)) return false;
    if (da[0] == 0.0 && da[1] == 0.0 && da[2] == 0.0) return detail::coplanar_meet(a, b, ub, eps);
    // The segment of A in B's plane.
    glm::dvec3 ends[6];
    int count = 0;
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3;
        if (da[i] == 0.0) ends[count++] = a[i] - glm::dot(ub, a[i] - b[0]) * ub;
        if ((da[i] < 0.0 && da[j] > 0.0) || (da[i] > 0.0 && da[j] < 0.0)) ends[count++] = a[i] + (a[j] - a[i]) * (da[i] / (da[i] - da[j]));
    }
    glm::dvec3 p = ends[0], q = ends[0];
    double longest = -1.0;
    for (int i = 0; i < count; ++i)
        for (int j = i; j < count; ++j)
            if (glm::length(ends[i] - ends[j]) > longest) {
                longest = glm::length(ends[i] - ends[j]);
                p = ends[i];
                q = ends[j];
            }
    const glm::dvec3 m = glm::abs(ub);
    const int drop = m.x >= m.y && m.x >= m.z ? 0 : m.y >= m.z ? 1 : 2;
    auto flat = [&](const glm::dvec3& x) { return drop == 0 ? glm::dvec2(x.y, x.z) : drop == 1 ? glm::dvec2(x.x, x.z) : glm::dvec2(x.x, x.y); };
    const glm::dvec2 t[3] = {flat(b[0]), flat(b[1]), flat(b[2])};
    const glm::dvec2 fp = flat(p), fq = flat(q);
    if (detail::inside_2d(t, fp, eps) || detail::inside_2d(t, fq, eps)) return true;
    for (int i = 0; i < 3; ++i)
        if (detail::segments_meet_2d(fp, fq, t[i], t[(i + 1) % 3], eps)) return true;
    return false;
}

// Pairs of triangles of a welded soup that meet but share no vertex (so no
// edge either), as (s << 32 | t), s < t, sorted. The pairs whose boxes
// overlap are found in a uniform grid of cells twice the mean triangle's
// extent; each pair is tested once, in the cell that holds the lowest corner
// of the two boxes' overlap. eps: 1e-6 of the soup's size unless given.
inline std::vector<std::uint64_t> self_intersections(const WeldedSoup& s, double eps = -1.0) {
    if (eps < 0.0) eps = 1e-6 * s.size;
    const std::size_t n = s.triangles.size();
    std::vector<glm::dvec3> lo(n), hi(n);
    double mean = 0.0;
    for (std::size_t t = 0; t < n; ++t) {
        lo[t] = glm::min(glm::min(s.vertices[s.triangles[t][0]], s.vertices[s.triangles[t][1]]), s.vertices[s.triangles[t][2]]) - eps;
        hi[t] = glm::max(glm::max(s.vertices[s.triangles[t][0]], s.vertices[s.triangles[t][1]]), s.vertices[s.triangles[t][2]]) + eps;
        const glm::dvec3 e = hi[t] - lo[t];
        mean += std::max(e.x, std::max(e.y, e.z));
    }
    const double cell = 2.0 * mean / double(std::max<std::size_t>(n, 1)) + 1e-30;
    auto cell_of = [&](const glm::dvec3& p) { return glm::i64vec3(glm::floor(p / cell)); };
    auto key = [](glm::i64vec3 c) {
        return (std::uint64_t(c.x) * 73856093u) ^ (std::uint64_t(c.y) * 19349663u) ^ (std::uint64_t(c.z) * 83492791u);
    };
    std::vector<std::pair<std::uint64_t, std::uint32_t>> entries;
    for (std::size_t t = 0; t < n; ++t) {
        const glm::i64vec3 a = cell_of(lo[t]), b = cell_of(hi[t]);
        for (std::int64_t x = a.x; x <= b.x; ++x)
            for (std::int64_t y = a.y; y <= b.y; ++y)
                for (std::int64_t z = a.z; z <= b.z; ++z) entries.emplace_back(key({x, y, z}), std::uint32_t(t));
    }
    std::sort(entries.begin(), entries.end());
    std::vector<std::uint64_t> found;
    for (std::size_t begin = 0; begin < entries.size();) {
        std::size_t end = begin;
        while (end < entries.size() && entries[end].first == entries[begin].first) ++end;
        for (std::size_t i = begin; i < end; ++i) {
            for (std::size_t j = i + 1; j < end; ++j) {
                const std::uint32_t u = entries[i].second, v = entries[j].second;
                if (glm::any(glm::lessThan(hi[u], lo[v])) || glm::any(glm::lessThan(hi[v], lo[u]))) continue;
                if (key(cell_of(glm::max(lo[u], lo[v]))) != entries[begin].first) continue; // tested in another cell
                const auto& p = s.triangles[u];
                const auto& q = s.triangles[v];
                bool shared = false;
                for (int k = 0; k < 3; ++k) shared = shared || p[std::size_t(k)] == q[0] || p[std::size_t(k)] == q[1] || p[std::size_t(k)] == q[2];
                if (shared) continue;
                const glm::dvec3 ta[3] = {s.vertices[p[0]], s.vertices[p[1]], s.vertices[p[2]]};
                const glm::dvec3 tb[3] = {s.vertices[q[0]], s.vertices[q[1]], s.vertices[q[2]]};
                if (triangles_intersect(ta, tb, eps)) found.push_back((std::uint64_t(std::min(u, v)) << 32) | std::max(u, v));
            }
        }
        begin = end;
    }
    std::sort(found.begin(), found.end());
    found.erase(std::unique(found.begin(), found.end()), found.end());
    return found;
}

} // namespace gregfold::test
