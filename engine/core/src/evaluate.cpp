#include "gregfold/evaluate.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/geometric.hpp>

#include "evaluate_detail.h"
#include "grid_kernel.h"
#include "grid_layout.h"
#include "gregfold/gpu/gregory_basis.h"

namespace gregfold {
namespace {

template <class Real>
struct Eval {
    glm::vec<3, Real> position, du, dv;
};

template <class Real>
Eval<Real> eval_partials(const Patch& patch, Real u, Real v) {
    Real w[20], wu[20], wv[20];
    gf_gregory_basis<Real>(u, v, w, wu, wv);
    // Relative to P0: the weights sum to 1 (and their derivatives to 0), so
    // this is the same sum without the rounding a far-off origin adds, and a
    // patch of equal points gets exactly zero derivatives.
    const glm::vec<3, Real> origin(patch.points[0]);
    Eval<Real> e{glm::vec<3, Real>(0), glm::vec<3, Real>(0), glm::vec<3, Real>(0)};
    for (int k = 1; k < kPatchPoints; ++k) {
        const glm::vec<3, Real> p = glm::vec<3, Real>(patch.points[k]) - origin;
        e.position += w[k] * p;
        e.du += wu[k] * p;
        e.dv += wv[k] * p;
    }
    e.position += origin;
    return e;
}

// The tangent plane is undefined where du x dv vanishes relative to |du||dv|.
template <class Real>
bool normal_defined(const glm::vec<3, Real>& n, const glm::vec<3, Real>& du, const glm::vec<3, Real>& dv) {
    const Real rel = sizeof(Real) == 4 ? Real(1e-6) : Real(1e-12);
    const Real len = glm::length(n);
    return len > rel * glm::length(du) * glm::length(dv) && len > Real(0);
}

template <class Real>
glm::vec<3, Real> unit_normal(const Patch& patch, Real u, Real v, const Eval<Real>& at) {
    glm::vec<3, Real> n = glm::cross(at.du, at.dv);
    if (normal_defined(n, at.du, at.dv)) return n / glm::length(n);
    if (!std::isfinite(n.x + n.y + n.z)) return n; // non-finite input stays visible
    // A collapsed edge (e.g. P00 == P10) leaves du or dv zero at the corner;
    // the normal's limit is taken from just inside the patch.
    for (Real step : {Real(1e-4), Real(1e-3), Real(1e-2), Real(1e-1)}) {
        const Real uu = u + step * (Real(0.5) - u);
        const Real vv = v + step * (Real(0.5) - v);
        const Eval<Real> in = eval_partials<Real>(patch, uu, vv);
        n = glm::cross(in.du, in.dv);
        if (normal_defined(n, in.du, in.dv)) return n / glm::length(n);
    }
    return glm::vec<3, Real>(0);
}

template <class Real>
Real clamp01(Real t) {
    return std::isnan(t) ? t : std::clamp(t, Real(0), Real(1));
}

} // namespace

double detail::area_element(const Patch& patch, double u, double v) {
    const Eval<double> e = eval_partials<double>(patch, u, v);
    return glm::length(glm::cross(e.du, e.dv));
}

SurfacePoint evaluate(const Patch& patch, float u, float v) {
    u = clamp01(u);
    v = clamp01(v);
    const Eval<float> e = eval_partials<float>(patch, u, v);
    return {e.position, e.du, e.dv, unit_normal<float>(patch, u, v, e)};
}

SurfacePointD evaluate_precise(const Patch& patch, double u, double v) {
    u = clamp01(u);
    v = clamp01(v);
    const Eval<double> e = eval_partials<double>(patch, u, v);
    return {e.position, e.du, e.dv, unit_normal<double>(patch, u, v, e)};
}

// ---------------------------------------------------------------------------
// Grid evaluation: the table and kernels are in grid_layout.h and
// grid_*.cpp; here the checks, the choice of kernel and the undefined normals.

namespace {

bool cpu_has(detail::GridIsa isa) {
#ifdef GF_GRID_X86
    // Called before main by a static initialiser perhaps: make sure the
    // feature bits are read. (They include the OS's support of the registers.)
    __builtin_cpu_init();
    const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
                      __builtin_cpu_supports("popcnt");
    if (isa == detail::GridIsa::avx2) return avx2;
    if (isa == detail::GridIsa::avx512) return avx2 && __builtin_cpu_supports("avx512f");
#endif
    return isa == detail::GridIsa::scalar;
}

detail::GridIsa best_isa() {
    // Picked once: the CPU does not change under a running process.
    static const detail::GridIsa best = cpu_has(detail::GridIsa::avx512) ? detail::GridIsa::avx512
                                        : cpu_has(detail::GridIsa::avx2) ? detail::GridIsa::avx2
                                                                         : detail::GridIsa::scalar;
    return best;
}

detail::GridKernel kernel_of(detail::GridIsa isa) {
    switch (isa == detail::GridIsa::best ? best_isa() : isa) {
#ifdef GF_GRID_X86
    case detail::GridIsa::avx512: return detail::grid_kernel_avx512;
    case detail::GridIsa::avx2: return detail::grid_kernel_avx2;
#endif
    default: return detail::grid_kernel_scalar;
    }
}

Status check_grid_arguments(const GridBasis& basis, std::span<const Patch> patches,
                            std::span<glm::vec3> positions, std::span<glm::vec3> normals) {
    const bool sized = basis.nu >= 2 && basis.nv >= 2 && basis.nu <= 1025 && basis.nv <= 1025;
    if (!sized || basis.weights.size() != detail::grid_layout(basis.nu, basis.nv).size() + detail::kTableSlack ||
        !(basis.weights[0] >= 0.0f && basis.weights[0] < 16.0f && basis.weights[0] == float(int(basis.weights[0])))) {
        return Error{ErrorCode::invalid_argument, "evaluate_grid: basis was not made by make_grid_basis"};
    }
    const std::size_t samples = std::size_t(basis.nu) * std::size_t(basis.nv);
    const std::size_t needed = patches.size() * samples;
    if (positions.size() != needed || normals.size() != needed) {
        return Error{ErrorCode::invalid_argument,
                     "evaluate_grid: " + std::to_string(patches.size()) + " patches x " + std::to_string(samples) +
                         " samples need " + std::to_string(needed) + " positions and normals, got " +
                         std::to_string(positions.size()) + " and " + std::to_string(normals.size())};
    }
    for (std::size_t p = 0; p < patches.size(); ++p) {
        if (Status s = check_finite(patches[p]); !s) {
            return Error{ErrorCode::non_finite, "evaluate_grid: patches[" + std::to_string(p) + "]: " + s.error().message};
        }
    }
    return {};
}

} // namespace

Result<GridBasis> make_grid_basis(int nu, int nv) {
    if (nu < 2 || nv < 2 || nu > 1025 || nv > 1025) {
        return Error{ErrorCode::invalid_argument, "make_grid_basis: grid " + std::to_string(nu) + "x" +
                                                      std::to_string(nv) + " outside [2, 1025]^2"};
    }
    GridBasis basis;
    basis.nu = nu;
    basis.nv = nv;
    const detail::GridLayout layout = detail::grid_layout(nu, nv);
    basis.weights.assign(layout.size() + detail::kTableSlack, 0.0f);
    const int lead = detail::table_lead(basis.weights.data());
    basis.weights[0] = float(lead);
    detail::fill_grid_table(layout, basis.weights.data() + 1 + lead);
    return basis;
}

bool detail::grid_isa_supported(GridIsa isa) { return isa == GridIsa::best || cpu_has(isa); }

const char* detail::grid_isa_name(GridIsa isa) {
    switch (isa == GridIsa::best ? best_isa() : isa) {
    case GridIsa::avx512: return "avx512";
    case GridIsa::avx2: return "avx2";
    default: return "scalar";
    }
}

Status detail::evaluate_grid_with(GridIsa isa, const GridBasis& basis, std::span<const Patch> patches,
                                  std::span<glm::vec3> positions, std::span<glm::vec3> normals) {
    if (!grid_isa_supported(isa)) {
        return Error{ErrorCode::invalid_argument,
                     std::string("evaluate_grid: this CPU cannot run the ") + grid_isa_name(isa) + " kernel"};
    }
    if (Status s = check_grid_arguments(basis, patches, positions, normals); !s) return s;
    GridJob job;
    job.layout = grid_layout(basis.nu, basis.nv);
    job.table = basis.weights.data() + 1 + int(basis.weights[0]);
    job.patches = patches.data();
    job.patch_count = patches.size();
    job.positions = positions.data();
    job.normals = normals.data();
    if (kernel_of(isa)(job) > 0) {
        // Rare (collapsed edges): give those samples evaluate()'s normal.
        const std::size_t samples = std::size_t(job.layout.samples);
        for (std::size_t p = 0; p < patches.size(); ++p) {
            for (std::size_t s = 0; s < samples; ++s) {
                glm::vec3& n = normals[p * samples + s];
                if (n == glm::vec3(0.0f)) {
                    const float u = float(s % basis.nu) / float(basis.nu - 1);
                    const float v = float(s / basis.nu) / float(basis.nv - 1);
                    n = evaluate(patches[p], u, v).normal;
                }
            }
        }
    }
    return {};
}

Status evaluate_grid(const GridBasis& basis, std::span<const Patch> patches, std::span<glm::vec3> positions,
                     std::span<glm::vec3> normals) {
    return detail::evaluate_grid_with(detail::GridIsa::best, basis, patches, positions, normals);
}

} // namespace gregfold
