// The vector grid kernel (the formulation of grid_layout.h), written once over
// a set of vector operations V with V::W lanes. grid_avx2.cpp and
// grid_avx512.cpp include it inside their target region and an unnamed
// namespace, so each gets its own copy compiled for its instruction set and
// no inline function of one leaks into the other's callers. The two copies
// do the same operations in the same order, so they agree bit for bit.
//
// V provides F (float vector), I (int vector), load/store/set1, mul, add,
// fmadd (a b + c), fmsub (a b - c), sqrt, div, permute (lane k gets
// table[idx[k]]), rows (a block's grid rows relative to its first),
// defined (the normal test), zero_unless, undefined (count), store3 (W
// samples' x, y, z as interleaved vec3, count of them)).

#define GF_SIMD_INLINE inline __attribute__((always_inline))

template <class V>
struct Sums {
    typename V::F p[3], u[3], v[3]; // position - P0, dS/du, dS/dv
};

// Row factors sum_j w_j(v) p_j of n (3 or 4) weight rows and points p_j =
// pts[stride j][c], vectorised over the chunk's rows, stored to f[row - row_lo].
template <class V, int N>
GF_SIMD_INLINE void simd_factor(const typename V::F (&w)[N], const float (*pts)[3], int stride, int c, float* f) {
    typename V::F acc = V::mul(w[0], V::set1(pts[0][c]));
    for (int j = 1; j < N; ++j) acc = V::fmadd(w[j], V::set1(pts[stride * j][c]), acc);
    V::store(f, acc);
}

// C_i, D_i and E_i (grid_layout.h) of the chunk's rows, into
// scratch[q * kScratchRows + row - row_lo], q as in grid_layout.h.
template <class V>
GF_SIMD_INLINE void simd_row_factors(const GridJob& job, const PatchTerms& t, const GridChunk& c, float* scratch) {
    using F = typename V::F;
    const int stride = job.layout.row_stride;
    for (int r0 = 0; r0 < c.rows; r0 += V::W) {
        const float* rows = job.table + c.row_lo + r0;
        F bv[4], qv[3];
        for (int j = 0; j < 4; ++j) bv[j] = V::load(rows + j * stride);
        for (int j = 0; j < 3; ++j) qv[j] = V::load(rows + (4 + j) * stride);
        float* f = scratch + r0;
        for (int k = 0; k < 3; ++k) {
            for (int i = 0; i < 4; ++i) {
                simd_factor<V, 4>(bv, &t.b[i], 4, k, f + (kFactorC + 3 * i + k) * kScratchRows);
                simd_factor<V, 3>(qv, &t.dv[i], 4, k, f + (kFactorE + 3 * i + k) * kScratchRows);
            }
            for (int i = 0; i < 3; ++i) simd_factor<V, 4>(bv, &t.du[i], 3, k, f + (kFactorD + 3 * i + k) * kScratchRows);
        }
    }
}

// A row factor for every lane: one broadcast when the lanes share a row,
// else a permute of the rows starting at the lanes' first.
template <class V, bool OneRow>
GF_SIMD_INLINE typename V::F factor(const float* f, typename V::I rel) {
    if constexpr (OneRow) {
        return V::set1(*f);
    } else {
        return V::permute(V::load(f), rel);
    }
}

// The Bezier part (sum_i B_i(u) C_i(v) and its partials, grid_layout.h),
// then the four twin corrections.
template <class V, bool OneRow>
GF_SIMD_INLINE Sums<V> simd_sums(const float* lane, const float* fac, typename V::I rel, const PatchTerms& t) {
    using F = typename V::F;
    const auto row_factor = [&](int q) { return factor<V, OneRow>(fac + q * kScratchRows, rel); };
    Sums<V> s;
    const F bu0 = V::load(lane + kBu * kLanes), qu0 = V::load(lane + kQu * kLanes);
    for (int k = 0; k < 3; ++k) {
        s.p[k] = V::mul(bu0, row_factor(kFactorC + k));
        s.v[k] = V::mul(bu0, row_factor(kFactorE + k));
        s.u[k] = V::mul(qu0, row_factor(kFactorD + k));
    }
    for (int i = 1; i < 4; ++i) {
        const F bu = V::load(lane + (kBu + i) * kLanes);
        for (int k = 0; k < 3; ++k) {
            s.p[k] = V::fmadd(bu, row_factor(kFactorC + 3 * i + k), s.p[k]);
            s.v[k] = V::fmadd(bu, row_factor(kFactorE + 3 * i + k), s.v[k]);
        }
        if (i == 3) continue;
        const F qu = V::load(lane + (kQu + i) * kLanes);
        for (int k = 0; k < 3; ++k) s.u[k] = V::fmadd(qu, row_factor(kFactorD + 3 * i + k), s.u[k]);
    }
    for (int tw = 0; tw < kTwins; ++tw) {
        const float* w = lane + (kTwin + 3 * tw) * kLanes;
        const F wp = V::load(w), wu = V::load(w + kLanes), wv = V::load(w + 2 * kLanes);
        for (int k = 0; k < 3; ++k) {
            const F d = V::set1(t.d[tw][k]);
            s.p[k] = V::fmadd(wp, d, s.p[k]);
            s.u[k] = V::fmadd(wu, d, s.u[k]);
            s.v[k] = V::fmadd(wv, d, s.v[k]);
        }
    }
    return s;
}

// Unit normal (zero where undefined, docs/gregory-patch.md#corners), P0
// added back, both stored; returns the undefined normals among count lanes.
template <class V>
GF_SIMD_INLINE int simd_finish(const Sums<V>& s, const PatchTerms& t, int count, float* pos, float* nrm) {
    using F = typename V::F;
    const F nx = V::fmsub(s.u[1], s.v[2], V::mul(s.u[2], s.v[1]));
    const F ny = V::fmsub(s.u[2], s.v[0], V::mul(s.u[0], s.v[2]));
    const F nz = V::fmsub(s.u[0], s.v[1], V::mul(s.u[1], s.v[0]));
    const F len2 = V::fmadd(nz, nz, V::fmadd(ny, ny, V::mul(nx, nx)));
    const F ulen2 = V::fmadd(s.u[2], s.u[2], V::fmadd(s.u[1], s.u[1], V::mul(s.u[0], s.u[0])));
    const F vlen2 = V::fmadd(s.v[2], s.v[2], V::fmadd(s.v[1], s.v[1], V::mul(s.v[0], s.v[0])));
    // The test of normal_defined() in evaluate.cpp: sin(angle(du, dv)) > 1e-6.
    const auto ok = V::defined(len2, V::mul(V::mul(V::set1(1e-12f), ulen2), vlen2));
    const F inv = V::div(V::set1(1.0f), V::sqrt(len2));
    V::store3(pos, V::add(s.p[0], V::set1(t.origin[0])), V::add(s.p[1], V::set1(t.origin[1])),
              V::add(s.p[2], V::set1(t.origin[2])), count);
    V::store3(nrm, V::zero_unless(ok, V::mul(nx, inv)), V::zero_unless(ok, V::mul(ny, inv)),
              V::zero_unless(ok, V::mul(nz, inv)), count);
    return V::undefined(ok, count);
}

// Asks for the output's lines kAheadBlocks blocks on, for writing: the
// hardware's own prefetching does not start the reads-for-ownership early
// enough to hide them behind this kernel's arithmetic (measured on the
// development machine: 10-15% more samples a second at 10^4 patches).
inline constexpr int kAheadBlocks = 6;
GF_SIMD_INLINE void prefetch_output(const float* at) {
    const std::uintptr_t ahead = reinterpret_cast<std::uintptr_t>(at) + kAheadBlocks * kLanes * 3 * sizeof(float);
    for (int line = 0; line < 3; ++line) {
        __builtin_prefetch(reinterpret_cast<const void*>(ahead + 64 * line), 1, 3);
    }
}

// One patch through one chunk.
template <class V>
std::size_t simd_chunk(const GridJob& job, const GridChunk& c, std::size_t p, float* scratch) {
    const GridLayout& g = job.layout;
    const PatchTerms t = patch_terms(job.patches[p]);
    simd_row_factors<V>(job, t, c, scratch);
    const int chunk_first = c.block_begin * kLanes;
    const std::size_t at = 3 * (p * std::size_t(g.samples) + std::size_t(chunk_first));
    float* const pos = reinterpret_cast<float*>(job.positions) + at;
    float* const nrm = reinterpret_cast<float*>(job.normals) + at;
    std::size_t undefined = 0;
    for (int b = c.block_begin; b < c.block_end; ++b) {
        const float* block = job.table + g.block_offset(b);
        prefetch_output(pos + 3 * (b - c.block_begin) * kLanes);
        prefetch_output(nrm + 3 * (b - c.block_begin) * kLanes);
        for (int h = 0; h < kLanes; h += V::W) {
            const int first = b * kLanes + h;
            const int count = std::min(V::W, g.samples - first);
            if (count <= 0) break;
            const float* lane = block + h;
            const float* rows = lane + kRowOf * kLanes;
            const int base = int(rows[0]);
            const float* fac = scratch + (base - c.row_lo);
            const Sums<V> s = rows[V::W - 1] == rows[0] ? simd_sums<V, true>(lane, fac, V::rows(rows, base), t)
                                                       : simd_sums<V, false>(lane, fac, V::rows(rows, base), t);
            const int o = 3 * (first - chunk_first);
            undefined += simd_finish<V>(s, t, count, pos + o, nrm + o);
        }
    }
    return undefined;
}

// Patches in groups, each group through the grid chunk by chunk
// (grid_layout.h: the chunk's table stays in L1 while the group reuses it).
template <class V>
std::size_t simd_kernel(const GridJob& job) {
    // Zeroed: the whole-vector reads past a chunk's last row see defined
    // values (which no lane selects).
    alignas(64) float scratch[kFactors * kScratchRows] = {};
    std::size_t undefined = 0;
    for (std::size_t g0 = 0; g0 < job.patch_count; g0 += kPatchGroup) {
        const std::size_t g1 = std::min(job.patch_count, g0 + kPatchGroup);
        for (int b = 0; b < job.layout.blocks;) {
            const GridChunk c = next_chunk(job.layout, b);
            for (std::size_t p = g0; p < g1; ++p) undefined += simd_chunk<V>(job, c, p, scratch);
            b = c.block_end;
        }
    }
    return undefined;
}
