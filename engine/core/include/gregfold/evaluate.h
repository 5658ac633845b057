// gregfold/evaluate.h: points, partial derivatives and normals of a Gregory patch.
#pragma once

#include "gregfold/core_export.h"
#include "gregfold/packed_types.h"

#include <cstddef>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "gregfold/patch.h"
#include "gregfold/result.h"

namespace gregfold {

struct SurfacePoint {
    PackedVec3 position{0.0f};
    PackedVec3 du{0.0f};     // dS/du, analytic (including the rational blend's derivative)
    PackedVec3 dv{0.0f};     // dS/dv
    PackedVec3 normal{0.0f}; // unit du x dv; see evaluate() for degenerate points
};

// S(u, v) of docs/gregory-patch.md#formula for (u, v) in [0,1]^2 (clamped), with both first
// partials and the unit normal. Finite and continuous everywhere, corners
// included. Where du x dv vanishes (a collapsed edge at a corner) the normal
// is the limit taken from slightly inside the patch; where the whole patch is
// degenerate it is zero. Non-finite control points give non-finite output.
GREGFOLD_CORE_API SurfacePoint evaluate(const Patch& patch, float u, float v);

// The same evaluation in double precision, for measurements (lengths, areas,
// G1 error) that need more than float's seven digits.
struct SurfacePointD {
    PackedDVec3 position{0.0};
    PackedDVec3 du{0.0};
    PackedDVec3 dv{0.0};
    PackedDVec3 normal{0.0};
};
GREGFOLD_CORE_API SurfacePointD evaluate_precise(const Patch& patch, double u, double v);

// Evaluation on a fixed grid of samples, shared by every patch: because the
// Gregory weights depend only on (u, v), each sample is a fixed linear
// combination of the 20 points and the grid's weights are computed once.
//
// Sample s = i + nu*j lies at (u, v) = (i/(nu-1), j/(nv-1)).
struct GridBasis {
    int nu = 0;
    int nv = 0;
    // Weights laid out for the batch kernel (an alignment header, then blocks
    // of 16 samples of 20 weights each); opaque to callers. A copy still
    // evaluates correctly, but may lose the table's 64-byte alignment.
    std::vector<float> weights;
};

// Weights of an nu x nv grid; nu, nv in [2, 1025].
GREGFOLD_CORE_API Result<GridBasis> make_grid_basis(int nu, int nv);

// Positions and unit normals of every grid sample of every patch.
// positions and normals must each hold patches.size() * nu * nv entries and
// are written patch-major: entry p * nu * nv + s. Single-threaded; call it on
// disjoint sub-spans from several threads to go wider. Returns an error (and
// writes nothing) when a span has the wrong size or a patch has a non-finite
// point (named in the message). Degenerate normals follow evaluate(): where
// du x dv vanishes the sample gets evaluate()'s normal, bit for bit.
//
// The surface is summed as a tensor-product Bezier patch plus the four twin
// corrections (docs/gregory-patch.md#formula), by a kernel picked once, at the
// first call, from the CPU's features: AVX-512, else AVX2 with FMA, else
// portable code. The AVX-512 and AVX2 kernels give the same bits; none gives
// evaluate()'s bits. Against the surface evaluated in double, a position
// coordinate is within 6 ulps of max(|coordinate|, the patch's extent from
// P0) and a normal component within 6 x 2^-24 of the normal's rounding
// sensitivity (docs/figures.md#evaluation-rate; tested).
GREGFOLD_CORE_API Status evaluate_grid(const GridBasis& basis, std::span<const Patch> patches,
                     std::span<glm::vec3> positions, std::span<glm::vec3> normals);

} // namespace gregfold
