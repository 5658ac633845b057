// Internal to the core: pieces of evaluate.cpp other core files use.
#pragma once

#include <vector>

#include "gregfold/patch.h"

namespace gregfold::detail {

// |dS/du x dS/dv| at (u, v), in double: the area integrand (no normal, no
// degenerate-point fallback, which an integrand does not need).
double area_element(const Patch& patch, double u, double v);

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
