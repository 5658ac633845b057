// The Gregory basis: the 20 weights of a patch's control points at (u, v) and
// their partial derivatives. Written once in the common subset of C++ and
// GLSL so that the CPU core and the tessellation evaluation shader compute the
// same formula (docs/gregory-patch.md#formula). C++ includes it as is (Real is a template
// parameter); a shader defines GF_GLSL before including it (Real is float).
//
// With w, wu, wv from gf_gregory_basis:
//   S(u,v)    = sum_k w[k]  P_k
//   dS/du     = sum_k wu[k] P_k
//   dS/dv     = sum_k wv[k] P_k
// for P_k in the canonical order of gregfold/patch.h. The weights are
// non-negative and sum to one (so S lies in the convex hull of the points).
#ifndef GREGFOLD_GREGORY_BASIS_H
#define GREGFOLD_GREGORY_BASIS_H

#ifndef GF_GLSL
#define GF_TEMPLATE template <class Real>
#define GF_INLINE inline
#define GF_OUT(T) T&
#define GF_OUT_ARRAY(T, name, n) T (&name)[n]
#else
#define Real float
#define GF_TEMPLATE
#define GF_INLINE
#define GF_OUT(T) out T
#define GF_OUT_ARRAY(T, name, n) out T name[n]
#endif

// Cubic Bernstein polynomials B_i(t) and their derivatives (docs/gregory-patch.md#formula).
GF_TEMPLATE GF_INLINE void gf_bernstein3(Real t, GF_OUT_ARRAY(Real, b, 4), GF_OUT_ARRAY(Real, d, 4))
{
    Real s = Real(1) - t;
    b[0] = s * s * s;
    b[1] = Real(3) * t * s * s;
    b[2] = Real(3) * t * t * s;
    b[3] = t * t * t;
    d[0] = Real(-3) * s * s;
    d[1] = Real(3) * s * (s - Real(2) * t);
    d[2] = Real(3) * t * (Real(2) * s - t);
    d[3] = Real(3) * t * t;
}

// The rational blend of one twin pair, Q = (f P_k0 + g P_k1) / (f + g)
// (docs/gregory-patch.md#formula), as the share a = f/(f+g) of the k=0 twin and its partial
// derivatives; f depends on u only (derivative df), g on v only (dg).
// At the patch corner where f + g = 0 the share is 0/0; there the pair's
// Bernstein weight and its derivatives vanish too, so any finite share gives
// the surface's limit. The threshold only keeps (f+g)^2 from underflowing in
// float; the weight it multiplies is below 1e-23 there.
GF_TEMPLATE GF_INLINE void gf_twin_share(Real f, Real g, Real df, Real dg,
                                         GF_OUT(Real) a, GF_OUT(Real) a_u, GF_OUT(Real) a_v)
{
    Real d = f + g;
    if (d < Real(1e-12)) {
        a = Real(0.5);
        a_u = Real(0);
        a_v = Real(0);
        return;
    }
    Real inv2 = Real(1) / (d * d);
    a = f / d;
    a_u = df * g * inv2;
    a_v = -f * dg * inv2;
}

// Splits the grid weight of interior slot k0 between twins k0 and k1.
#define GF_SPLIT_TWIN(k0, k1, f, g, df, dg)                                    \
    {                                                                          \
        Real a_;                                                               \
        Real a_u_;                                                             \
        Real a_v_;                                                             \
        gf_twin_share(f, g, df, dg, a_, a_u_, a_v_);                           \
        Real w_ = w[k0];                                                       \
        Real wu_ = wu[k0];                                                     \
        Real wv_ = wv[k0];                                                     \
        w[k0] = w_ * a_;                                                       \
        w[k1] = w_ * (Real(1) - a_);                                           \
        wu[k0] = wu_ * a_ + w_ * a_u_;                                         \
        wu[k1] = wu_ * (Real(1) - a_) - w_ * a_u_;                             \
        wv[k0] = wv_ * a_ + w_ * a_v_;                                         \
        wv[k1] = wv_ * (Real(1) - a_) - w_ * a_v_;                             \
    }

// The 20 weights at (u, v) and their u and v derivatives (docs/gregory-patch.md#formula,
// eq. 3.1-3.6 of the seed), in the canonical point order.
GF_TEMPLATE GF_INLINE void gf_gregory_basis(Real u, Real v, GF_OUT_ARRAY(Real, w, 20),
                                            GF_OUT_ARRAY(Real, wu, 20), GF_OUT_ARRAY(Real, wv, 20))
{
    Real bu[4];
    Real du[4];
    Real bv[4];
    Real dv[4];
    gf_bernstein3(u, bu, du);
    gf_bernstein3(v, bv, dv);
    for (int j = 0; j < 4; ++j) {
        for (int i = 0; i < 4; ++i) {
            w[i + 4 * j] = bu[i] * bv[j];
            wu[i + 4 * j] = du[i] * bv[j];
            wv[i + 4 * j] = bu[i] * dv[j];
        }
    }
    Real one = Real(1);
    // Q11 = (u P110 + v P111)/(u + v), Q21 = ((1-u) P210 + v P211)/((1-u) + v),
    // Q12 = (u P120 + (1-v) P121)/(u + (1-v)), Q22 = ((1-u) P220 + (1-v) P221)/((1-u) + (1-v)).
    GF_SPLIT_TWIN(5, 16, u, v, one, one)
    GF_SPLIT_TWIN(6, 17, one - u, v, -one, one)
    GF_SPLIT_TWIN(9, 18, u, one - v, one, -one)
    GF_SPLIT_TWIN(10, 19, one - u, one - v, -one, -one)
}

#undef GF_SPLIT_TWIN
#ifdef GF_GLSL
#undef Real
#endif

#endif // GREGFOLD_GREGORY_BASIS_H
