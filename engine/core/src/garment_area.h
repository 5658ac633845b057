// Internal to the core: the garment's per-frame area, the 4 x 4 Gauss rule
// on 2 x 2 cells the sleeve uses (docs/gregory-patch.md#patch-area), laid out
// node-minor in float so that one patch's 64 nodes are summed as vectors. Rest and current areas
// use the same rule, so its quadrature error cancels in the drift.
#pragma once

#include <vector>

#include "gregfold/patch.h"

namespace gregfold::detail {

struct PackedAreaRule {
    static constexpr int kNodes = 64;
    std::vector<float> weight; // per node, scaled to [0, 1]^2
    std::vector<float> wu, wv; // [point * kNodes + node], points 1..19 relative to point 0
};
const PackedAreaRule& packed_area_rule();
double packed_patch_area(const Patch& patch, const PackedAreaRule& rule);

} // namespace gregfold::detail
