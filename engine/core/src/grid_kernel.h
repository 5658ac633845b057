// Internal to the core, and included by path by the evaluation tests and
// benchmark only: evaluate_grid with a chosen kernel, so that every kernel
// this machine can run is tested and timed in one process. Not installed.
#pragma once

#include <span>

#include "gregfold/evaluate.h"

namespace gregfold::detail {

// best: what evaluate_grid uses (picked once, by CPU features).
enum class GridIsa { best, scalar, avx2, avx512 };

// Whether this build has the kernel and this CPU (and OS) can run it.
bool grid_isa_supported(GridIsa isa);
// "scalar", "avx2" or "avx512"; for best, the one it stands for.
const char* grid_isa_name(GridIsa isa);

// evaluate_grid() with the given kernel; an unsupported one is an
// invalid_argument error.
Status evaluate_grid_with(GridIsa isa, const GridBasis& basis, std::span<const Patch> patches,
                          std::span<glm::vec3> positions, std::span<glm::vec3> normals);

} // namespace gregfold::detail
