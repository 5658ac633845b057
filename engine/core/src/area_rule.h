// Internal to the core: a patch's area with the basis precomputed at fixed
// quadrature nodes (measure.cpp), for the per-frame area step, where calling
// the basis per sample would cost most of the frame.
#pragma once

#include <vector>

#include "gregfold/patch.h"

namespace gregfold::detail {

// The Gregory basis derivatives at the nodes of a tensor Gauss-Legendre rule
// (order x order points on cells x cells squares), computed once: with it a
// patch's area is a fixed combination of its points (no basis per sample).
struct AreaRule {
    static constexpr int kMaxNodes = 64; // the per-frame kernel's fixed width (the 4 x 4 on 2 x 2 rule has 64), a multiple of 16
    int nodes = 0;
    std::vector<double> weight; // quadrature weight per node (already scaled to [0,1]^2)
    std::vector<double> wu, wv; // 20 per node
    // The same weights point-major, kMaxNodes per point (zero past `nodes`),
    // so the kernel's inner loop runs over contiguous nodes (in blocks of 8,
    // which stay within kMaxNodes).
    std::vector<double> wu_by_point, wv_by_point;
};
// 4 x 4 Gauss points on each of 2 x 2 cells (the sleeve's area step).
const AreaRule& area_rule_4x4_on_2x2();
// The area by `rule` (at most kMaxNodes nodes, docs/gregory-patch.md#patch-area),
// vectorised over the nodes.
double patch_area(const Patch& patch, const AreaRule& rule);

} // namespace gregfold::detail
