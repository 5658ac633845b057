// Internal to the core: eight doubles at a time for the per-frame kernels,
// included by connect_kernels.inl once per instruction set (see
// connect_kernels.cpp: no include guard, no includes of its own). With GCC 12+
// and Clang these are vector-extension types, so each operation is one
// instruction of the target's vector width: one on AVX-512, two on AVX2, four
// on SSE2. Elsewhere they are arrays worked lane by lane, with the same
// results. Every operation rounds as the scalar one it stands for (no
// contraction: see engine/core/CMakeLists.txt).

constexpr int kLanes = 8; // one AVX-512 register of doubles

#if defined(GREGFOLD_VECTOR_LANES)
using Lane = double __attribute__((vector_size(8 * kLanes)));
using Mask = std::int64_t __attribute__((vector_size(8 * kLanes)));
using LaneF = float __attribute__((vector_size(4 * kLanes)));
using Quad = double __attribute__((vector_size(32)));
using QuadF = float __attribute__((vector_size(16)));

GREGFOLD_KERNEL_INLINE Lane select(Mask m, Lane a, Lane b) { return m ? a : b; }

struct V3 {
    Lane x, y, z;
};

// The points at p[0..7] (x, y, z as floats; 16 bytes are read, so a point
// must be followed by 4 more bytes of its patch), one per lane, in double:
// eight 16-byte loads and a transpose instead of 24 single loads.
GREGFOLD_KERNEL_INLINE V3 gather(const unsigned char* const* p) {
    Quad q[kLanes];
    for (int l = 0; l < kLanes; ++l) {
        QuadF f;
        std::memcpy(&f, p[l], sizeof(f));
        q[l] = __builtin_convertvector(f, Quad);
    }
    const Lane q01 = __builtin_shufflevector(q[0], q[1], 0, 1, 2, 3, 4, 5, 6, 7);
    const Lane q23 = __builtin_shufflevector(q[2], q[3], 0, 1, 2, 3, 4, 5, 6, 7);
    const Lane q45 = __builtin_shufflevector(q[4], q[5], 0, 1, 2, 3, 4, 5, 6, 7);
    const Lane q67 = __builtin_shufflevector(q[6], q[7], 0, 1, 2, 3, 4, 5, 6, 7);
    const Lane xy03 = __builtin_shufflevector(q01, q23, 0, 4, 8, 12, 1, 5, 9, 13);
    const Lane z03 = __builtin_shufflevector(q01, q23, 2, 6, 10, 14, 3, 7, 11, 15);
    const Lane xy47 = __builtin_shufflevector(q45, q67, 0, 4, 8, 12, 1, 5, 9, 13);
    const Lane z47 = __builtin_shufflevector(q45, q67, 2, 6, 10, 14, 3, 7, 11, 15);
    return {__builtin_shufflevector(xy03, xy47, 0, 1, 2, 3, 8, 9, 10, 11),
            __builtin_shufflevector(xy03, xy47, 4, 5, 6, 7, 12, 13, 14, 15),
            __builtin_shufflevector(z03, z47, 0, 1, 2, 3, 8, 9, 10, 11)};
}

// Exact conversions between float and double lanes. GCC 12 splits
// __builtin_convertvector's widening into two 256-bit halves and an insert
// even where AVX-512 has one instruction for it (a fifth of the edge
// kernel's profile), so AVX-512 names the instruction.
GREGFOLD_KERNEL_INLINE Lane to_lane(LaneF f) {
#if GREGFOLD_KERNEL_ISA >= 4
    return Lane(_mm512_maskz_cvtps_pd(__mmask8(0xff), __m256(f))); // masked: GCC 12 warns of the unmasked form's undefined source
#else
    return __builtin_convertvector(f, Lane);
#endif
}
GREGFOLD_KERNEL_INLINE LaneF to_lane_f(Lane d) { // rounds as float(double) does
#if GREGFOLD_KERNEL_ISA >= 4
    return LaneF(_mm512_maskz_cvtpd_ps(__mmask8(0xff), __m512d(d)));
#else
    return __builtin_convertvector(d, LaneF);
#endif
}

#if GREGFOLD_KERNEL_ISA >= 3
// AVX2's hardware gathers: eight lanes' 32-bit values at byte offsets from a
// base (so at most 2 GiB apart), and a lookup in an eight-entry table.
using Offsets = std::int32_t __attribute__((vector_size(32)));
GREGFOLD_KERNEL_INLINE Offsets gather_i32(const unsigned char* base, Offsets at) {
    return Offsets(_mm256_i32gather_epi32(reinterpret_cast<const int*>(base), __m256i(at), 1));
}
GREGFOLD_KERNEL_INLINE Offsets lookup8(const std::int32_t* table, Offsets index) {
    Offsets t;
    std::memcpy(&t, table, sizeof(t));
    return Offsets(_mm256_permutevar8x32_epi32(__m256i(t), __m256i(index)));
}
// The points at base + at[l], one per lane, in double: x and y as one
// 64-bit element a lane, then split (16 elements gathered a point set, not 24).
using PairsF = float __attribute__((vector_size(8 * kLanes))); // (x, y) of each lane, in lane order
GREGFOLD_KERNEL_INLINE PairsF gather_xy(const unsigned char* base, Offsets at) {
#if GREGFOLD_KERNEL_ISA >= 4
    return PairsF(_mm512_mask_i32gather_epi64(_mm512_setzero_si512(), __mmask8(0xff), __m256i(at), base, 1)); // GCC 12's unmasked form warns
#else
    const __m128i lo = __m128i(__builtin_shufflevector(at, at, 0, 1, 2, 3));
    const __m128i hi = __m128i(__builtin_shufflevector(at, at, 4, 5, 6, 7));
    const long long* q = reinterpret_cast<const long long*>(base);
    const LaneF first = LaneF(_mm256_i32gather_epi64(q, lo, 1)), second = LaneF(_mm256_i32gather_epi64(q, hi, 1));
    return __builtin_shufflevector(first, second, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
#endif
}
// The points as gathered, in float: (x, y) pairs and z.
struct PointsF {
    PairsF xy;
    LaneF z;
};
GREGFOLD_KERNEL_INLINE PointsF gather_floats(const unsigned char* base, Offsets at) {
    return {gather_xy(base, at), LaneF(_mm256_i32gather_ps(reinterpret_cast<const float*>(base) + 2, __m256i(at), 1))};
}
GREGFOLD_KERNEL_INLINE V3 to_v3(const PointsF& p) {
    const LaneF x = __builtin_shufflevector(p.xy, p.xy, 0, 2, 4, 6, 8, 10, 12, 14);
    const LaneF y = __builtin_shufflevector(p.xy, p.xy, 1, 3, 5, 7, 9, 11, 13, 15);
    return {to_lane(x), to_lane(y), to_lane(p.z)};
}
GREGFOLD_KERNEL_INLINE V3 gather_at(const unsigned char* base, Offsets at) { return to_v3(gather_floats(base, at)); }
// Lanes whose points are bitwise equal, compared as gathered (no
// conversion): the bits of (x, y) as one 64-bit element, then z's.
GREGFOLD_KERNEL_INLINE Mask same_float_bits(const PointsF& p, const PointsF& q) {
    using Z = std::int32_t __attribute__((vector_size(4 * kLanes)));
    const Z z_equal = Z(p.z) == Z(q.z);
    return (Mask(p.xy) == Mask(q.xy)) & __builtin_convertvector(z_equal, Mask);
}
#endif

// The lanes rounded to float (as glm::vec3(dvec3) rounds), for storing.
GREGFOLD_KERNEL_INLINE void to_floats(const V3& v, float* x, float* y, float* z) {
    const LaneF fx = to_lane_f(v.x), fy = to_lane_f(v.y), fz = to_lane_f(v.z);
    std::memcpy(x, &fx, sizeof(fx));
    std::memcpy(y, &fy, sizeof(fy));
    std::memcpy(z, &fz, sizeof(fz));
}
#else
struct Mask {
    std::int64_t v[kLanes];
    std::int64_t& operator[](int l) { return v[l]; }
    std::int64_t operator[](int l) const { return v[l]; }
};
struct Lane {
    double v[kLanes];
    double& operator[](int l) { return v[l]; }
    double operator[](int l) const { return v[l]; }
};
#define GREGFOLD_LANEWISE(op, R, A, B, expr)            \
    inline R operator op(A a, B b) {                    \
        R r;                                            \
        for (int l = 0; l < kLanes; ++l) r.v[l] = expr; \
        return r;                                       \
    }
#define GREGFOLD_ARITH(op)                                    \
    GREGFOLD_LANEWISE(op, Lane, Lane, Lane, a.v[l] op b.v[l]) \
    GREGFOLD_LANEWISE(op, Lane, double, Lane, a op b.v[l])    \
    GREGFOLD_LANEWISE(op, Lane, Lane, double, a.v[l] op b)
#define GREGFOLD_COMPARE(op)                                          \
    GREGFOLD_LANEWISE(op, Mask, Lane, Lane, a.v[l] op b.v[l] ? -1 : 0) \
    GREGFOLD_LANEWISE(op, Mask, Lane, double, a.v[l] op b ? -1 : 0)
GREGFOLD_ARITH(+)
GREGFOLD_ARITH(-)
GREGFOLD_ARITH(*)
GREGFOLD_ARITH(/)
GREGFOLD_COMPARE(<)
GREGFOLD_COMPARE(<=)
GREGFOLD_COMPARE(>)
GREGFOLD_LANEWISE(==, Mask, Mask, Mask, a.v[l] == b.v[l] ? -1 : 0)
GREGFOLD_LANEWISE(&, Mask, Mask, Mask, a.v[l] & b.v[l])
GREGFOLD_LANEWISE(|, Mask, Mask, Mask, a.v[l] | b.v[l])
#undef GREGFOLD_COMPARE
#undef GREGFOLD_ARITH
#undef GREGFOLD_LANEWISE
inline Lane operator-(Lane a) {
    for (double& x : a.v) x = -x;
    return a;
}
inline Mask operator~(Mask a) {
    for (std::int64_t& x : a.v) x = ~x;
    return a;
}
inline Lane select(Mask m, Lane a, Lane b) {
    for (int l = 0; l < kLanes; ++l) a.v[l] = m.v[l] ? a.v[l] : b.v[l];
    return a;
}

struct V3 {
    Lane x, y, z;
};

inline V3 gather(const unsigned char* const* p) {
    V3 r;
    for (int l = 0; l < kLanes; ++l) {
        float f[3];
        std::memcpy(f, p[l], sizeof(f));
        r.x[l] = double(f[0]);
        r.y[l] = double(f[1]);
        r.z[l] = double(f[2]);
    }
    return r;
}

inline void to_floats(const V3& v, float* x, float* y, float* z) {
    for (int l = 0; l < kLanes; ++l) {
        x[l] = float(v.x[l]);
        y[l] = float(v.y[l]);
        z[l] = float(v.z[l]);
    }
}
#endif

GREGFOLD_KERNEL_INLINE Lane splat(double x) {
    Lane r;
    for (int l = 0; l < kLanes; ++l) r[l] = x;
    return r;
}
GREGFOLD_KERNEL_INLINE Lane lane_sqrt(Lane x) {
    Lane r;
    for (int l = 0; l < kLanes; ++l) r[l] = std::sqrt(x[l]); // one vector square root once vectorised
    return r;
}
// (sqrt(pp) + sqrt(qq)) + sqrt(rr) with each square rounded to float and
// the roots and sums in float: correctly rounded operations on every
// instruction set (so every copy gives the same bits). Relative error under
// 3e-7 where pp + qq + rr is in [1e-30, 1e30] (2^-25 from each rounded
// square, 2^-24 from each operation; a square too small for float's normal
// range adds under 1e-7).
#if defined(GREGFOLD_VECTOR_LANES)
GREGFOLD_KERNEL_INLINE Lane float_length_sum(Lane pp, Lane qq, Lane rr) {
    const LaneF f[3] = {to_lane_f(pp), to_lane_f(qq), to_lane_f(rr)};
    LaneF root[3];
    for (int i = 0; i < 3; ++i) {
        for (int l = 0; l < kLanes; ++l) root[i][l] = std::sqrt(f[i][l]); // one vector square root once vectorised
    }
    return to_lane((root[0] + root[1]) + root[2]);
}
#else
inline Lane float_length_sum(Lane pp, Lane qq, Lane rr) {
    Lane s;
    for (int l = 0; l < kLanes; ++l) {
        s[l] = double((std::sqrt(float(pp[l])) + std::sqrt(float(qq[l]))) + std::sqrt(float(rr[l])));
    }
    return s;
}
#endif
GREGFOLD_KERNEL_INLINE Lane lane_abs(Lane x) { return select(x < 0.0, -x, x); }
GREGFOLD_KERNEL_INLINE Lane lane_max(Lane a, Lane b) { return select(a < b, b, a); } // std::max's choice
#if defined(GREGFOLD_VECTOR_LANES)
GREGFOLD_KERNEL_INLINE bool none(Mask m) { // halves folded onto each other: three vector ors, not eight extractions
    m = m | __builtin_shufflevector(m, m, 4, 5, 6, 7, 0, 1, 2, 3);
    m = m | __builtin_shufflevector(m, m, 2, 3, 0, 1, 6, 7, 4, 5);
    m = m | __builtin_shufflevector(m, m, 1, 0, 3, 2, 5, 4, 7, 6);
    return m[0] == 0;
}
#else
inline bool none(Mask m) {
    std::int64_t any = 0;
    for (int l = 0; l < kLanes; ++l) any |= m[l];
    return any == 0;
}
#endif

// glm's vector operations, in glm's order of evaluation (so each lane rounds
// as the reference does).
GREGFOLD_KERNEL_INLINE V3 operator-(const V3& p, const V3& q) { return {p.x - q.x, p.y - q.y, p.z - q.z}; }
GREGFOLD_KERNEL_INLINE V3 operator+(const V3& p, const V3& q) { return {p.x + q.x, p.y + q.y, p.z + q.z}; }
GREGFOLD_KERNEL_INLINE V3 operator*(Lane s, const V3& p) { return {s * p.x, s * p.y, s * p.z}; }
GREGFOLD_KERNEL_INLINE V3 operator*(double s, const V3& p) { return {s * p.x, s * p.y, s * p.z}; }
GREGFOLD_KERNEL_INLINE V3 operator/(const V3& p, Lane s) { return {p.x / s, p.y / s, p.z / s}; }
GREGFOLD_KERNEL_INLINE V3 operator/(const V3& p, double s) { return {p.x / s, p.y / s, p.z / s}; }
GREGFOLD_KERNEL_INLINE Lane dot(const V3& p, const V3& q) { return p.x * q.x + p.y * q.y + p.z * q.z; }
GREGFOLD_KERNEL_INLINE V3 cross(const V3& p, const V3& q) {
    return {p.y * q.z - q.y * p.z, p.z * q.x - q.z * p.x, p.x * q.y - q.x * p.y};
}
GREGFOLD_KERNEL_INLINE V3 select(Mask m, const V3& p, const V3& q) {
    return {select(m, p.x, q.x), select(m, p.y, q.y), select(m, p.z, q.z)};
}

// The lanes' bits, to compare them as integers.
GREGFOLD_KERNEL_INLINE Mask bits_of(Lane x) {
    Mask m;
    std::memcpy(&m, &x, sizeof(m));
    return m;
}
GREGFOLD_KERNEL_INLINE Mask splat_mask(std::int64_t x) {
    Mask m;
    for (int l = 0; l < kLanes; ++l) m[l] = x;
    return m;
}

