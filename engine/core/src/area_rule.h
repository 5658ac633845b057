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
    int nodes = 0;
    std::vector<double> weight; // quadrature weight per node (already scaled to [0,1]^2)
    std::vector<double> wu, wv; // 20 per node
};
// 4 x 4 Gauss points on each of 2 x 2 cells (the sleeve's area step).
const AreaRule& area_rule_4x4_on_2x2();
double patch_area(const Patch& patch, const AreaRule& rule);

} // namespace gregfold::detail
