// gregfold/fold.h: the seed's two-patch fold (docs/fold.md#seed-fold), step by step.
//
// Two patches S0 (left) and S1 (right), S0's u=1 edge being S1's u=0 edge,
// at rest. For a fold amount t >= 0:
//   1. S0_200 and S0_230 (S0's boundary points next to the seam) move from
//      rest by t * direction (the seed's x:y = 5:1, eq. 4.1-4.3);
//   2. the seam is reconnected (docs/g1-connection.md#b1-and-b2): S0's seam twins by eq. 3.7,
//      and with the seam correction S1_100 and S1_130 are set opposite to
//      S0's a0 and a3 (b0 = -a0, b3 = -a3), then S1's twins by b1/b2;
//   3. with the cloth correction, S0's outer column S0_000..S0_030 moves by
//      l' - l along +x (l, l': rest and current length of S0's v=0 curve as
//      the 100-segment polyline of eq. 4.4), S1's outer column by its own
//      l' - l along -x.
// Each correction can be switched off to reproduce the seed's figures.
#pragma once

#include "gregfold/core_export.h"
#include "gregfold/packed_types.h"

#include <glm/vec3.hpp>

#include "gregfold/connect.h"
#include "gregfold/patch.h"
#include "gregfold/result.h"

namespace gregfold {

struct SeedFoldOptions {
    PackedVec3 direction{1.0f, 0.2f, 0.0f}; // per unit of t: x : y = 5 : 1, z fixed (eq. 4.1)
    bool seam_correction = true;           // step 2's S1_100, S1_130 opposite to a0, a3
    bool cloth_correction = true;          // step 3
};

// The rest state: both patches and the rest lengths of step 3.
struct TwoPatchFold {
    Patch s0, s1;
    double rest_length_s0 = 0.0; // S0's v=0 curve, eq. 4.4
    double rest_length_s1 = 0.0; // S1's v=0 curve, eq. 4.4
};

// Checks that S0's u=1 edge is S1's u=0 edge (same points, same direction).
GREGFOLD_CORE_API Result<TwoPatchFold> make_two_patch_fold(const Patch& s0, const Patch& s1);

// The seed's set-up: two flat w x h Bezier patches side by side in the
// y = 0 plane (y is up, the fold lifts along +y), S0 over x in [0, w],
// S1 over [w, 2w], v running along -z so that du x dv = +y.
GREGFOLD_CORE_API TwoPatchFold seed_rest_pair(float width = 3.0f, float depth = 3.0f);

struct SeedFoldResult {
    Patch s0, s1;
    G1Connection seam;     // the reconnection of step 2
    double shift_s0 = 0.0; // step 3: how far S0's outer column moved along +x
    double shift_s1 = 0.0; // ... and S1's along -x
};

// Steps 1-3 for fold amount t (any real; 0 is rest) from the rest state.
GREGFOLD_CORE_API Result<SeedFoldResult> apply_seed_fold(const TwoPatchFold& rest, double t, const SeedFoldOptions& options = {});

} // namespace gregfold
