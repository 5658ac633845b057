#include "gregfold/evaluate.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/geometric.hpp>

#include "evaluate_detail.h"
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
// Grid evaluation.
//
// Samples go in blocks of kBlock; a block's weights are stored as 60 rows of
// kBlock floats (20 position weights, 20 du weights, 20 dv weights), so the
// kernel reads them as whole vectors and broadcasts each control point
// coordinate: per sample, 20 points x 3 outputs x 3 coordinates = 180
// multiply-adds.

namespace {

constexpr int kBlock = 8;
constexpr int kRows = 3 * kPatchPoints;

#if defined(__GNUC__)
typedef float vfloat __attribute__((vector_size(kBlock * sizeof(float))));
#define GF_HAVE_VECTOR_EXT 1
#endif

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__has_attribute)
#if __has_attribute(target_clones)
// One build serves every x86-64 machine; the x86-64-v3 clone (AVX2, FMA) is
// picked at load time by CPU features. ("arch=haswell" would test the CPU
// model and never match an AMD CPU.)
#define GF_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
#endif
#ifndef GF_CLONES
#define GF_CLONES
#endif

GF_CLONES
void grid_kernel(const float* __restrict weights, int samples, const Patch* __restrict patches,
                 std::size_t patch_count, glm::vec3* __restrict positions, glm::vec3* __restrict normals,
                 int* __restrict degenerate_count) {
    const int blocks = (samples + kBlock - 1) / kBlock;
    int degenerate = 0;
    for (std::size_t p = 0; p < patch_count; ++p) {
        // Relative to P0, as in eval_partials().
        const glm::vec3 origin = patches[p].points[0];
        glm::vec3 pts[kPatchPoints];
        for (int k = 0; k < kPatchPoints; ++k) pts[k] = patches[p].points[k] - origin;
#ifdef GF_HAVE_VECTOR_EXT
        // Each coordinate broadcast once per patch, not once per block.
        vfloat splat[3 * kPatchPoints];
        for (int k = 0; k < kPatchPoints; ++k) {
            for (int c = 0; c < 3; ++c) splat[3 * k + c] = vfloat{} + pts[k][c];
        }
#endif
        glm::vec3* out_pos = positions + p * samples;
        glm::vec3* out_nrm = normals + p * samples;
        for (int b = 0; b < blocks; ++b) {
            const float* w = weights + static_cast<std::size_t>(b) * kRows * kBlock;
#ifdef GF_HAVE_VECTOR_EXT
            vfloat px{}, py{}, pz{}, ux{}, uy{}, uz{}, vx{}, vy{}, vz{};
            for (int k = 0; k < kPatchPoints; ++k) {
                vfloat wp, wu, wv;
                __builtin_memcpy(&wp, w + k * kBlock, sizeof(vfloat));
                __builtin_memcpy(&wu, w + (kPatchPoints + k) * kBlock, sizeof(vfloat));
                __builtin_memcpy(&wv, w + (2 * kPatchPoints + k) * kBlock, sizeof(vfloat));
                const vfloat x = splat[3 * k], y = splat[3 * k + 1], z = splat[3 * k + 2];
                px += wp * x; py += wp * y; pz += wp * z;
                ux += wu * x; uy += wu * y; uz += wu * z;
                vx += wv * x; vy += wv * y; vz += wv * z;
            }
            const vfloat nx = uy * vz - uz * vy;
            const vfloat ny = uz * vx - ux * vz;
            const vfloat nz = ux * vy - uy * vx;
            const vfloat len2 = nx * nx + ny * ny + nz * nz;
            const vfloat ulen2 = ux * ux + uy * uy + uz * uz;
            const vfloat vlen2 = vx * vx + vy * vy + vz * vz;
#else
            float px[kBlock] = {}, py[kBlock] = {}, pz[kBlock] = {}, ux[kBlock] = {}, uy[kBlock] = {},
                  uz[kBlock] = {}, vx[kBlock] = {}, vy[kBlock] = {}, vz[kBlock] = {};
            for (int k = 0; k < kPatchPoints; ++k) {
                const float x = pts[k].x, y = pts[k].y, z = pts[k].z;
                for (int s = 0; s < kBlock; ++s) {
                    const float wp = w[k * kBlock + s], wu = w[(kPatchPoints + k) * kBlock + s],
                                wv = w[(2 * kPatchPoints + k) * kBlock + s];
                    px[s] += wp * x; py[s] += wp * y; pz[s] += wp * z;
                    ux[s] += wu * x; uy[s] += wu * y; uz[s] += wu * z;
                    vx[s] += wv * x; vy[s] += wv * y; vz[s] += wv * z;
                }
            }
            float nx[kBlock], ny[kBlock], nz[kBlock], len2[kBlock], ulen2[kBlock], vlen2[kBlock];
            for (int s = 0; s < kBlock; ++s) {
                nx[s] = uy[s] * vz[s] - uz[s] * vy[s];
                ny[s] = uz[s] * vx[s] - ux[s] * vz[s];
                nz[s] = ux[s] * vy[s] - uy[s] * vx[s];
                len2[s] = nx[s] * nx[s] + ny[s] * ny[s] + nz[s] * nz[s];
                ulen2[s] = ux[s] * ux[s] + uy[s] * uy[s] + uz[s] * uz[s];
                vlen2[s] = vx[s] * vx[s] + vy[s] * vy[s] + vz[s] * vz[s];
            }
#endif
            const int base = b * kBlock;
            const int count = std::min(kBlock, samples - base);
            for (int s = 0; s < count; ++s) {
                out_pos[base + s] = origin + glm::vec3(px[s], py[s], pz[s]);
                // Same test as normal_defined(): sin(angle(du, dv)) > 1e-6.
                if (len2[s] > 1e-12f * ulen2[s] * vlen2[s] && len2[s] > 0.0f) {
                    const float inv = 1.0f / std::sqrt(len2[s]);
                    out_nrm[base + s] = glm::vec3(nx[s] * inv, ny[s] * inv, nz[s] * inv);
                } else {
                    out_nrm[base + s] = glm::vec3(0.0f); // resolved by the caller
                    ++degenerate;
                }
            }
        }
    }
    *degenerate_count = degenerate;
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
    const int samples = nu * nv;
    const int blocks = (samples + kBlock - 1) / kBlock;
    basis.weights.assign(static_cast<std::size_t>(blocks) * kRows * kBlock, 0.0f);
    for (int s = 0; s < samples; ++s) {
        const double u = double(s % nu) / double(nu - 1);
        const double v = double(s / nu) / double(nv - 1);
        double w[20], wu[20], wv[20];
        gf_gregory_basis<double>(u, v, w, wu, wv);
        float* block = basis.weights.data() + static_cast<std::size_t>(s / kBlock) * kRows * kBlock;
        const int lane = s % kBlock;
        for (int k = 0; k < kPatchPoints; ++k) {
            block[k * kBlock + lane] = float(w[k]);
            block[(kPatchPoints + k) * kBlock + lane] = float(wu[k]);
            block[(2 * kPatchPoints + k) * kBlock + lane] = float(wv[k]);
        }
    }
    return basis;
}

Status evaluate_grid(const GridBasis& basis, std::span<const Patch> patches, std::span<glm::vec3> positions,
                     std::span<glm::vec3> normals) {
    const std::size_t samples = std::size_t(basis.nu) * std::size_t(basis.nv);
    const std::size_t blocks = (samples + kBlock - 1) / kBlock;
    if (samples == 0 || basis.weights.size() != blocks * kRows * kBlock) {
        return Error{ErrorCode::invalid_argument, "evaluate_grid: basis was not made by make_grid_basis"};
    }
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
    int degenerate = 0;
    grid_kernel(basis.weights.data(), int(samples), patches.data(), patches.size(), positions.data(),
                normals.data(), &degenerate);
    if (degenerate > 0) {
        // Rare (collapsed edges): give those samples evaluate()'s normal.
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

} // namespace gregfold
