// gregfold/connect.h: G1 connection of two patches across a shared edge
// (docs/g1-connection.md#the-condition) and the measure of how G1 a shared
// edge is.
#pragma once

#include "gregfold/core_export.h"

#include "gregfold/patch.h"
#include "gregfold/result.h"

namespace gregfold {

// Which form of the b1/b2 formula to use. `corrected` is the one derived in
// docs/g1-connection.md#b1-and-b2 (and the only one that gives G1);
// `seed_printed` is the seed's eq. 3.8 as printed (no factor 1/3; its k2 read
// as k0), kept to document the correction (docs/g1-connection.md#correction-to-the-seed).
enum class G1Formula { corrected, seed_printed };

struct G1Options {
    G1Formula formula = G1Formula::corrected;
    // Also make the boundary curves that cross the edge G1 at its end points
    // (docs/g1-connection.md#smooth-end-points): b0 is set opposite to a0 and b3
    // opposite to a3, keeping their lengths (then h0 = h1 = 0, k0, k1 < 0).
    bool smooth_crossing_curves = false;
    // Move b0 / b3 onto the plane of a0, c0 / a3, c2 when they are off it
    // (see G1Connection::least_squares). false keeps them where they are, as
    // the seed's uncorrected seam does (fig. 5.2): the twins still follow the
    // least-squares k, h, and the edge's end points are not G1.
    bool project_end_points = true;
};

// The coefficients of b(t) = k(t) a(t) + h(t) c(t) (docs/g1-connection.md#finding-k-and-h).
struct G1Connection {
    double k0 = 0.0, h0 = 0.0, k1 = 0.0, h1 = 0.0;
    // b0 (or b3) was not in the plane of a0, c0 (or a3, c2): k, h were solved
    // by least squares and b's point was moved onto the plane by `moved`
    // (this moves a boundary point of the crossing edge of b).
    bool least_squares = false;
    double moved = 0.0;
    // k0 or k1 >= 0: at that end b's side of the surface doubles back over
    // a's. The tangent planes still agree, but the surface folds there (the
    // G1 error, which compares oriented normals, reads near 180 degrees).
    bool folded = false;
};

// Makes the tangent planes of a and b agree along their shared edge: sets a's
// two twins of edge_a by eq. 3.7 and b's two twins of edge_b by the b1/b2
// formula. `reversed` says the edge runs in opposite directions on the two
// patches (parameter t on a is 1 - t on b).
//
// The edge's four boundary points must coincide on both patches (within
// 1e-5 of the edge's length; b's copies are then set to a's exactly), else
// ErrorCode::not_watertight. Non-finite points give ErrorCode::non_finite; a
// collapsed edge, or a cross-boundary vector parallel to the edge at an end
// point, ErrorCode::degenerate. On error neither patch is changed.
GREGFOLD_CORE_API Result<G1Connection> connect_g1(Patch& a, Edge edge_a, Patch& b, Edge edge_b, bool reversed,
                                const G1Options& options = {});

// True when the shared edge pairs the two patches with the same orientation
// (their normals du x dv agree on a smooth surface); false when one of them
// is mirrored, which g1_error_degrees compensates for.
GREGFOLD_CORE_API bool consistent_orientation(Edge edge_a, Edge edge_b, bool reversed);

// G1 error of a shared edge: the largest angle, in degrees, between the two
// patches' unit normals at `samples` evenly spaced points along it (101 by
// default, end points included), computed in double precision. Orientation
// is compensated (see consistent_orientation), so a fold-back reads 180.
// ErrorCode::degenerate where a normal is undefined on the edge.
GREGFOLD_CORE_API Result<double> g1_error_degrees(const Patch& a, Edge edge_a, const Patch& b, Edge edge_b, bool reversed,
                                int samples = 101);

} // namespace gregfold
