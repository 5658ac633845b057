// gregfold/measure.h: lengths and areas, computed in double precision.
#pragma once

#include "gregfold/core_export.h"

#include "gregfold/patch.h"

namespace gregfold {

// The point of a cubic Bezier at t in [0, 1].
GREGFOLD_CORE_API glm::dvec3 evaluate(const CubicBezier& curve, double t);

// Length of the polyline through the curve at t = i/segments, i = 0..segments:
// the seed's eq. 4.4 with segments = 100. segments < 1 is taken as 1.
GREGFOLD_CORE_API double polyline_length(const CubicBezier& curve, int segments = 100);

// Arc length by adaptive Gauss-Legendre quadrature to a relative tolerance of
// about 1e-12 (well under the 1e-9 the tests ask for).
GREGFOLD_CORE_API double curve_length(const CubicBezier& curve);

// Surface area, the integral of |dS/du x dS/dv| over [0,1]^2, by tensor
// Gauss-Legendre quadrature with `order` points per direction on each of
// cells x cells sub-squares (order clamped to [1, 16], cells to [1, 64]).
// Exact for flat parallelogram patches; for curved patches the defaults give
// about 1e-8 relative error on the cages the tests use.
GREGFOLD_CORE_API double patch_area(const Patch& patch, int order = 8, int cells = 4);

} // namespace gregfold
