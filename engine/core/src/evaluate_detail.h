// Internal to the core: the piece of evaluate.cpp that measure.cpp uses.
#pragma once

#include "gregfold/patch.h"

namespace gregfold::detail {

// |dS/du x dS/dv| at (u, v), in double: the area integrand (no normal, no
// degenerate-point fallback, which an integrand does not need).
double area_element(const Patch& patch, double u, double v);

} // namespace gregfold::detail
