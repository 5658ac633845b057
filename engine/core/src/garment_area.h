// Internal to the core: the garment's per-frame area, the 4 x 4 Gauss rule
// on 2 x 2 cells the sleeve uses (docs/gregory-patch.md#patch-area), laid out
// node-minor in float so that one patch's 64 nodes are summed as vectors. Rest and current areas
// use the same rule, so its quadrature error cancels in the drift.
#pragma once

#include <cstddef>
#include <cstdint>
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
// out[i] = packed_patch_area(patches[list[i]]) for i < count, to the bit:
// kPackedAreaLanes patches a time as lanes, each lane's sums in the same
// order (the last block padded with its last patch).
inline constexpr std::size_t kPackedAreaLanes = 16;
void packed_patch_areas(const Patch* patches, const std::uint32_t* list, std::size_t count, const PackedAreaRule& rule, double* out);

} // namespace gregfold::detail
