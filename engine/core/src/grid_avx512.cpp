// The grid kernel for AVX-512 (16 samples a vector), picked at run time by
// evaluate.cpp; the rest of the library is compiled for baseline x86-64.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>

#include "grid_layout.h"

#ifdef GF_GRID_X86
#include <immintrin.h>

#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx512f,avx2,fma,popcnt"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx512f,avx2,fma,popcnt")
// GCC 12's AVX-512 intrinsics warn on their own placeholder for the unused
// pass-through operand (_mm512_undefined_ps; GCC bug 105593, fixed in 13).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace gregfold::detail {
namespace {

#include "grid_simd.h"

// Permute indices that interleave 16 samples' x, y, z into three vectors of
// vec3s: out[o] = permute2(permute2(x, kFirst[o], y), kSecond[o], z), where
// element e of out[o] is float 16 o + e of the interleaved run, sample
// (16 o + e) / 3, coordinate (16 o + e) % 3. Index 16 + n picks the second
// source's lane n.
constexpr std::array<std::array<int, 16>, 3> interleave_indices(bool second) {
    std::array<std::array<int, 16>, 3> idx{};
    for (int o = 0; o < 3; ++o) {
        for (int e = 0; e < 16; ++e) {
            const int sample = (16 * o + e) / 3, coord = (16 * o + e) % 3;
            if (!second) idx[o][e] = coord == 1 ? 16 + sample : sample; // x or y (z's lanes filled next)
            else idx[o][e] = coord == 2 ? 16 + sample : e;              // z, or keep x / y
        }
    }
    return idx;
}
constexpr auto kFirst = interleave_indices(false);
constexpr auto kSecond = interleave_indices(true);

struct V512 {
    static constexpr int W = 16;
    using F = __m512;
    using I = __m512i;
    using M = __mmask16;
    static GF_SIMD_INLINE F load(const float* p) { return _mm512_loadu_ps(p); }
    static GF_SIMD_INLINE void store(float* p, F a) { _mm512_storeu_ps(p, a); }
    static GF_SIMD_INLINE F set1(float a) { return _mm512_set1_ps(a); }
    static GF_SIMD_INLINE F mul(F a, F b) { return _mm512_mul_ps(a, b); }
    static GF_SIMD_INLINE F add(F a, F b) { return _mm512_add_ps(a, b); }
    static GF_SIMD_INLINE F fmadd(F a, F b, F c) { return _mm512_fmadd_ps(a, b, c); }
    static GF_SIMD_INLINE F fmsub(F a, F b, F c) { return _mm512_fmsub_ps(a, b, c); }
    static GF_SIMD_INLINE F sqrt(F a) { return _mm512_sqrt_ps(a); }
    static GF_SIMD_INLINE F div(F a, F b) { return _mm512_div_ps(a, b); }
    static GF_SIMD_INLINE F permute(F table, I idx) { return _mm512_permutexvar_ps(idx, table); }
    static GF_SIMD_INLINE I rows(const float* r, int base) {
        return _mm512_sub_epi32(_mm512_cvttps_epi32(load(r)), _mm512_set1_epi32(base));
    }
    static GF_SIMD_INLINE M defined(F len2, F threshold) {
        const M above = _mm512_cmp_ps_mask(len2, threshold, _CMP_GT_OQ);
        return _mm512_mask_cmp_ps_mask(above, len2, _mm512_setzero_ps(), _CMP_GT_OQ);
    }
    static GF_SIMD_INLINE F zero_unless(M ok, F a) { return _mm512_maskz_mov_ps(ok, a); }
    static GF_SIMD_INLINE int undefined(M ok, int count) {
        const unsigned valid = count >= 16 ? 0xffffu : (1u << count) - 1u;
        return __builtin_popcount(valid & ~unsigned(ok));
    }
    static GF_SIMD_INLINE I index(const std::array<int, 16>& a) { return _mm512_loadu_si512(a.data()); }
    static GF_SIMD_INLINE void store3(float* dst, F x, F y, F z, int count) {
        F out[3];
        for (int o = 0; o < 3; ++o) {
            out[o] = _mm512_permutex2var_ps(_mm512_permutex2var_ps(x, index(kFirst[o]), y), index(kSecond[o]), z);
        }
        if (count == 16) {
            for (int o = 0; o < 3; ++o) _mm512_storeu_ps(dst + 16 * o, out[o]);
            return;
        }
        // The grid's last block: only its samples' floats.
        const int floats = 3 * count;
        for (int o = 0; o < 3; ++o) {
            const int n = std::clamp(floats - 16 * o, 0, 16);
            _mm512_mask_storeu_ps(dst + 16 * o, M(n >= 16 ? 0xffffu : (1u << n) - 1u), out[o]);
        }
    }
};

std::size_t run_avx512(const GridJob& job) { return simd_kernel<V512>(job); }

} // namespace
} // namespace gregfold::detail

#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC diagnostic pop
#pragma GCC pop_options
#endif

namespace gregfold::detail {
// Outside the target region: a plain declaration's definition, not a
// target-specific version of it.
std::size_t grid_kernel_avx512(const GridJob& job) { return run_avx512(job); }
} // namespace gregfold::detail

#endif // GF_GRID_X86
