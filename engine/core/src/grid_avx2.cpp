// The grid kernel for AVX2 + FMA (8 samples a vector), picked at run time by
// evaluate.cpp where AVX-512 is missing; the rest of the library is compiled
// for baseline x86-64.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "grid_layout.h"

#ifdef GF_GRID_X86
#include <immintrin.h>

#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2,fma,popcnt"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2,fma,popcnt")
#endif

namespace gregfold::detail {
namespace {

#include "grid_simd.h"

struct V256 {
    static constexpr int W = 8;
    using F = __m256;
    using I = __m256i;
    using M = __m256; // all-ones lanes where true
    static GF_SIMD_INLINE F load(const float* p) { return _mm256_loadu_ps(p); }
    static GF_SIMD_INLINE void store(float* p, F a) { _mm256_storeu_ps(p, a); }
    static GF_SIMD_INLINE F set1(float a) { return _mm256_set1_ps(a); }
    static GF_SIMD_INLINE F mul(F a, F b) { return _mm256_mul_ps(a, b); }
    static GF_SIMD_INLINE F add(F a, F b) { return _mm256_add_ps(a, b); }
    static GF_SIMD_INLINE F fmadd(F a, F b, F c) { return _mm256_fmadd_ps(a, b, c); }
    static GF_SIMD_INLINE F fmsub(F a, F b, F c) { return _mm256_fmsub_ps(a, b, c); }
    static GF_SIMD_INLINE F sqrt(F a) { return _mm256_sqrt_ps(a); }
    static GF_SIMD_INLINE F div(F a, F b) { return _mm256_div_ps(a, b); }
    static GF_SIMD_INLINE F permute(F table, I idx) { return _mm256_permutevar8x32_ps(table, idx); }
    static GF_SIMD_INLINE I rows(const float* r, int base) {
        return _mm256_sub_epi32(_mm256_cvttps_epi32(load(r)), _mm256_set1_epi32(base));
    }
    static GF_SIMD_INLINE M defined(F len2, F threshold) {
        return _mm256_and_ps(_mm256_cmp_ps(len2, threshold, _CMP_GT_OQ),
                             _mm256_cmp_ps(len2, _mm256_setzero_ps(), _CMP_GT_OQ));
    }
    static GF_SIMD_INLINE F zero_unless(M ok, F a) { return _mm256_and_ps(ok, a); }
    static GF_SIMD_INLINE int undefined(M ok, int count) {
        const unsigned valid = count >= 8 ? 0xffu : (1u << count) - 1u;
        return __builtin_popcount(valid & ~unsigned(_mm256_movemask_ps(ok)));
    }
    // x, y, z of 8 samples as 8 vec3s: per 128-bit half, [x0 y0 z0 x1],
    // [y1 z1 x2 y2], [z2 x3 y3 z3] by in-lane permutes and blends, then the
    // halves put in order.
    static GF_SIMD_INLINE void store3(float* dst, F x, F y, F z, int count) {
        const F px = _mm256_permute_ps(x, 0x6c); // x0 x3 x2 x1
        const F py = _mm256_permute_ps(y, 0xb1); // y1 y0 y3 y2
        const F pz = _mm256_permute_ps(z, 0xc6); // z2 z1 z0 z3
        const F a = _mm256_blend_ps(_mm256_blend_ps(px, py, 0x22), pz, 0x44);
        const F b = _mm256_blend_ps(_mm256_blend_ps(py, pz, 0x22), px, 0x44);
        const F c = _mm256_blend_ps(_mm256_blend_ps(pz, px, 0x22), py, 0x44);
        const F out[3] = {_mm256_permute2f128_ps(a, b, 0x20), _mm256_permute2f128_ps(c, a, 0x30),
                          _mm256_permute2f128_ps(b, c, 0x31)};
        if (count == 8) {
            for (int o = 0; o < 3; ++o) _mm256_storeu_ps(dst + 8 * o, out[o]);
            return;
        }
        // The grid's last samples: only their floats.
        alignas(32) float tmp[24];
        for (int o = 0; o < 3; ++o) _mm256_store_ps(tmp + 8 * o, out[o]);
        std::memcpy(dst, tmp, sizeof(float) * 3 * std::size_t(count));
    }
};

std::size_t run_avx2(const GridJob& job) { return simd_kernel<V256>(job); }

} // namespace
} // namespace gregfold::detail

#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif

namespace gregfold::detail {
// Outside the target region: a plain declaration's definition, not a
// target-specific version of it.
std::size_t grid_kernel_avx2(const GridJob& job) { return run_avx2(job); }
} // namespace gregfold::detail

#endif // GF_GRID_X86
