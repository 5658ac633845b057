// gregfold/patch.h: the bicubic Gregory patch and its 20 control points.
//
// Canonical order (docs/gregory-patch.md#canonical-order; also the GPU upload order):
//
//     v
//     ^   12 ---- 13 ---- 14 ---- 15        index = i + 4*j on the 4x4 grid,
//     |    |       |       |       |        i along u, j along v.
//     |    8 -- 9/18 -- 10/19 -- 11         Interior grid slots 5, 6, 9, 10 hold
//     |    |       |       |       |        the k=0 twins P110 P210 P120 P220;
//     |    4 -- 5/16 --  6/17 --  7         16..19 hold the k=1 twins
//     |    |       |       |       |        P111 P211 P121 P221.
//     |    0 ----  1 ----  2 ----  3
//     +---------------------------------> u
//
// The k=0 twins set the cross-boundary derivative on the v=0 and v=1 edges,
// the k=1 twins on the u=0 and u=1 edges. With every pair equal the patch is
// the bicubic Bezier patch of its 4x4 grid.
#pragma once

#include "gregfold/core_export.h"
#include "gregfold/packed_types.h"

#include <array>
#include <cstdint>

#include <glm/vec3.hpp>

#include "gregfold/result.h"

namespace gregfold {

inline constexpr int kPatchPoints = 20;

// Index of P_ijk in the canonical order. k matters only for the four interior
// points (i, j in {1, 2}); boundary points ignore it.
constexpr int point_index(int i, int j, int k = 0) {
    const bool interior = (i == 1 || i == 2) && (j == 1 || j == 2);
    if (!interior || k == 0) return i + 4 * j;
    return 16 + (i - 1) + 2 * (j - 1);
}

// Whether canonical index `index` is one of the 12 boundary points (the
// grid's outer ring); the twins (5, 6, 9, 10 and 16..19) are not.
constexpr bool is_boundary_point(int index) {
    return index < 16 && (index % 4 == 0 || index % 4 == 3 || index < 4 || index >= 12);
}

// A control point as uploaded: three tightly packed floats (PackedVec3,
// gregfold/packed_types.h), whatever GLM options the host is built with.

struct Patch {
    std::array<PackedVec3, kPatchPoints> points{}; // canonical order, see above

    PackedVec3& at(int i, int j, int k = 0) { return points[point_index(i, j, k)]; }
    const PackedVec3& at(int i, int j, int k = 0) const { return points[point_index(i, j, k)]; }
};
static_assert(sizeof(Patch) == kPatchPoints * 3 * sizeof(float), "Patch must pack as 20 vec3 for upload");

// The four boundary edges. u0 is the edge u=0 run along v (parameter t = v),
// v1 the edge v=1 run along u (t = u), and so on.
enum class Edge : std::uint8_t { u0, u1, v0, v1 };

GREGFOLD_CORE_API const char* to_string(Edge edge);

// A cubic Bezier curve, e.g. a patch boundary.
struct CubicBezier {
    std::array<PackedVec3, 4> points{};
};

struct Bounds {
    PackedVec3 min{0.0f};
    PackedVec3 max{0.0f};
};

// The Gregory patch equal to the bicubic Bezier patch of grid[i + 4*j]: each
// interior twin pair gets the grid's interior point.
GREGFOLD_CORE_API Patch make_bezier_patch(const std::array<glm::vec3, 16>& grid);

// True when every interior twin pair is equal (the patch is a Bezier patch).
GREGFOLD_CORE_API bool is_bezier(const Patch& patch);

// The boundary curve of one edge, ordered by increasing edge parameter t.
GREGFOLD_CORE_API CubicBezier boundary_curve(const Patch& patch, Edge edge);

// Axis-aligned bounds of the 20 control points. The surface lies in their
// convex hull (the basis is non-negative and sums to one), hence in these bounds.
GREGFOLD_CORE_API Bounds control_bounds(const Patch& patch);

// ErrorCode::non_finite naming the first NaN or infinite control point, if
// any. evaluate() does not check (NaN in, NaN out); the functions that can
// fail do, through this.
GREGFOLD_CORE_API Status check_finite(const Patch& patch);

// (u, v) of the point at parameter t along an edge.
struct UV {
    float u;
    float v;
};
GREGFOLD_CORE_API UV edge_uv(Edge edge, float t);

// Canonical indices of one edge, ordered by increasing edge parameter t:
// boundary[i] are its four boundary points V_i, inner[i] the points next to
// them across the edge (inner[0] and inner[3] are boundary points of the
// crossing edges, inner[1] and inner[2] the twins that govern this edge).
struct EdgeIndices {
    std::array<int, 4> boundary;
    std::array<int, 4> inner;
};
GREGFOLD_CORE_API EdgeIndices edge_indices(Edge edge);

} // namespace gregfold
