// Internal to the core: connect_all's per-frame kernels (connect_kernels.h),
// included by connect_kernels.cpp once per instruction set, each time inside
// its own namespace and target (no include guard, no includes of its own).

#include "lanes.inl"


// Corners 0..3 at (u,v) = (0,0), (1,0), (1,1), (0,1), and their edge points
// (along u, along v), as in network.cpp.
constexpr int kCornerPoint[4] = {point_index(0, 0), point_index(3, 0), point_index(3, 3), point_index(0, 3)};
constexpr int kCornerEdgePoint[4][2] = {{point_index(1, 0), point_index(0, 1)},
                                        {point_index(2, 0), point_index(3, 1)},
                                        {point_index(2, 3), point_index(3, 2)},
                                        {point_index(1, 3), point_index(0, 2)}};

// edge_indices() as a table, with b's order reversed when the edge is.
struct EdgePoints {
    int boundary[4];
    int inner[4];
};
constexpr EdgePoints edge_points(Edge e, bool reversed) {
    EdgePoints p{};
    for (int t = 0; t < 4; ++t) {
        const int i = reversed ? 3 - t : t;
        switch (e) {
        case Edge::u0: p.boundary[t] = point_index(0, i); p.inner[t] = point_index(1, i, 1); break;
        case Edge::u1: p.boundary[t] = point_index(3, i); p.inner[t] = point_index(2, i, 1); break;
        case Edge::v0: p.boundary[t] = point_index(i, 0); p.inner[t] = point_index(i, 1, 0); break;
        case Edge::v1: p.boundary[t] = point_index(i, 3); p.inner[t] = point_index(i, 2, 0); break;
        }
    }
    return p;
}
constexpr EdgePoints kEdgePoints[2][4] = {
    {edge_points(Edge::u0, false), edge_points(Edge::u1, false), edge_points(Edge::v0, false), edge_points(Edge::v1, false)},
    {edge_points(Edge::u0, true), edge_points(Edge::u1, true), edge_points(Edge::v0, true), edge_points(Edge::v1, true)}};

// Every point the kernels read is one of the first 16 of its patch, so the
// 16-byte loads of lanes.h (a point and the next one's x) stay in the patch.
constexpr bool reads_stay_in_patch() {
    for (int k = 0; k < 4; ++k) {
        if (kCornerPoint[k] > 15 || kCornerEdgePoint[k][0] > 15 || kCornerEdgePoint[k][1] > 15) return false;
    }
    for (const auto& by_edge : kEdgePoints) {
        for (const EdgePoints& p : by_edge) {
            for (int t = 0; t < 4; ++t) {
                if (p.boundary[t] > 15) return false;
            }
            if (p.inner[0] > 15 || p.inner[3] > 15) return false;
        }
    }
    return true;
}
static_assert(reads_stay_in_patch());

GREGFOLD_KERNEL_INLINE const unsigned char* point_bytes(const Patch& p, int index) {
    return reinterpret_cast<const unsigned char*>(p.points.data()) + std::size_t(index) * sizeof(glm::vec3);
}

#if GREGFOLD_KERNEL_ISA >= 4
// Lanes [0, count) as an AVX-512 mask.
GREGFOLD_KERNEL_INLINE __mmask8 first_lanes(int count) { return __mmask8((1u << count) - 1u); }
GREGFOLD_KERNEL_INLINE __mmask8 mask_bits(Mask m) { return _mm512_movepi64_mask(__m512i(m)); }
// The lanes of v rounded to float (as to_floats) and stored at base + at[l]
// for the lanes in `lanes`: two scatters (x and y together as one 64-bit
// element a lane, then z) instead of a store per lane and component. The
// targets of one call are distinct points.
GREGFOLD_KERNEL_INLINE void scatter_points(unsigned char* base, __mmask8 lanes, Offsets at, const V3& v) {
    const LaneF x = to_lane_f(v.x), y = to_lane_f(v.y);
    const PairsF xy = __builtin_shufflevector(x, y, 0, 8, 1, 9, 2, 10, 3, 11, 4, 12, 5, 13, 6, 14, 7, 15);
    _mm512_mask_i32scatter_epi64(base, lanes, __m256i(at), __m512i(xy), 1);
    _mm256_mask_i32scatter_ps(reinterpret_cast<float*>(base) + 2, lanes, __m256i(at), __m256(to_lane_f(v.z)), 1);
}
#endif

// ---------------------------------------------------------------- vertices

// Where corner j of every lane's vertex keeps its point and its two edge
// points (along u, along v), and the sign its du x dv enters the sum with:
// the corner's orientation, and -1 at corners 1 and 3. There du x dv is
// (c - e_u) x (e_v - c) or (e_u - c) x (c - e_v), that is
// -(e_u - c) x (e_v - c); flipping a sign is exact, so this is the
// reference's sum (docs/g1-connection.md#vertex-planes, label (vertex-plane)).
struct CornerRefs {
#if GREGFOLD_KERNEL_ISA >= 3
    Offsets c, e[2]; // byte offsets from the first patch
#else
    const unsigned char* c[kLanes];
    const unsigned char* e[2][kLanes];
#endif
    Lane sign;
};

// Vertices of one valence, one per lane; corners up to kSaved keep their
// edge points' loads for the projection.
constexpr int kSaved = 8;
struct VertexBlock {
    int count = 0;     // real lanes; the others repeat the last one and store nothing
    int valence = 0;
    std::uint32_t first[kLanes]; // index into plan.corners of each lane's first corner
    V3 vertex;                    // the first corner's point, as the reference takes it
    V3 normal;
    Mask planar;                  // the vertex has a plane (|sum| > 1e-9)
    V3 edge_point[kSaved][2];
    CornerRefs refs[kSaved];
};

#if GREGFOLD_KERNEL_ISA >= 3
struct CornerTables {
    std::int32_t at[3][8]; // by corner 0..3 (then unused): the corner point, e_u, e_v as byte offsets
};
constexpr CornerTables make_corner_tables() {
    CornerTables t{};
    for (int k = 0; k < 4; ++k) {
        t.at[0][k] = int(sizeof(glm::vec3)) * kCornerPoint[k];
        t.at[1][k] = int(sizeof(glm::vec3)) * kCornerEdgePoint[k][0];
        t.at[2][k] = int(sizeof(glm::vec3)) * kCornerEdgePoint[k][1];
    }
    return t;
}
constexpr CornerTables kCornerTables = make_corner_tables();

GREGFOLD_KERNEL_INLINE CornerRefs corner_refs(const VertexBlock& b, const ConnectPlan& plan, int j) {
    Offsets first;
    std::memcpy(&first, b.first, sizeof(first));
    const Offsets slot = first + j;
    // Each lane's orientation byte from the aligned 4-byte word that holds
    // it, by one gather instead of eight byte loads: such a word never
    // crosses a page (or the allocation's 16-byte granule), so the bytes
    // read past the array's end are only ever its allocation's padding.
    const Offsets word = gather_i32(reinterpret_cast<const unsigned char*>(plan.orientation.data()), slot & ~3);
    const Offsets orientation = (word << (24 - 8 * (slot & 3))) >> 24; // the byte, sign-extended
    const Offsets corner = gather_i32(reinterpret_cast<const unsigned char*>(plan.corners.data()), slot * 4);
    const Offsets k = corner & 3, patch = (corner >> 2) * std::int32_t(sizeof(Patch));
    CornerRefs r;
    r.c = patch + lookup8(kCornerTables.at[0], k);
    r.e[0] = patch + lookup8(kCornerTables.at[1], k);
    r.e[1] = patch + lookup8(kCornerTables.at[2], k);
#if GREGFOLD_KERNEL_ISA >= 4
    r.sign = Lane(_mm512_maskz_cvtepi32_pd(__mmask8(0xff), __m256i(orientation * (1 - 2 * (k & 1))))); // as to_lane: one instruction
#else
    r.sign = __builtin_convertvector(orientation * (1 - 2 * (k & 1)), Lane);
#endif
    return r;
}
GREGFOLD_KERNEL_INLINE V3 load_corner_point(const Patch* patches, const CornerRefs& r) {
    return gather_at(reinterpret_cast<const unsigned char*>(patches), r.c);
}
GREGFOLD_KERNEL_INLINE V3 load_edge_point(const Patch* patches, const CornerRefs& r, int which) {
    return gather_at(reinterpret_cast<const unsigned char*>(patches), r.e[which]);
}
GREGFOLD_KERNEL_INLINE glm::vec3* edge_point_target(Patch* patches, const CornerRefs& r, int which, int lane) {
    return reinterpret_cast<glm::vec3*>(reinterpret_cast<unsigned char*>(patches) + r.e[which][lane]);
}
#else
GREGFOLD_KERNEL_INLINE CornerRefs corner_refs(const VertexBlock& b, const Patch* patches, const ConnectPlan& plan, int j) {
    CornerRefs r;
    for (int l = 0; l < kLanes; ++l) {
        const std::uint32_t slot = b.first[l] + std::uint32_t(j);
        const std::uint32_t corner = plan.corners[slot];
        const Patch& p = patches[corner / 4];
        const int k = int(corner % 4);
        r.c[l] = point_bytes(p, kCornerPoint[k]);
        r.e[0][l] = point_bytes(p, kCornerEdgePoint[k][0]);
        r.e[1][l] = point_bytes(p, kCornerEdgePoint[k][1]);
        r.sign[l] = double(k % 2 == 0 ? plan.orientation[slot] : -plan.orientation[slot]);
    }
    return r;
}
GREGFOLD_KERNEL_INLINE V3 load_corner_point(const Patch*, const CornerRefs& r) { return gather(r.c); }
GREGFOLD_KERNEL_INLINE V3 load_edge_point(const Patch*, const CornerRefs& r, int which) { return gather(r.e[which]); }
GREGFOLD_KERNEL_INLINE glm::vec3* edge_point_target(Patch*, const CornerRefs& r, int which, int lane) {
    return reinterpret_cast<glm::vec3*>(const_cast<unsigned char*>(r.e[which][lane]));
}
#endif

GREGFOLD_KERNEL_INLINE CornerRefs refs_of(const VertexBlock& b, const Patch* patches, const ConnectPlan& plan, int j) {
#if GREGFOLD_KERNEL_ISA >= 3
    (void)patches;
    return corner_refs(b, plan, j);
#else
    return corner_refs(b, patches, plan, j);
#endif
}

// du x dv of corner j of every lane, its points loaded (and kept for the
// projection where j < kSaved, whose places are already in b.refs).
GREGFOLD_KERNEL_INLINE V3 corner_cross(VertexBlock& b, const Patch* patches, const ConnectPlan& plan, int j) {
    const CornerRefs r = j < kSaved ? b.refs[j] : refs_of(b, patches, plan, j);
    const V3 c = load_corner_point(patches, r), eu = load_edge_point(patches, r, 0), ev = load_edge_point(patches, r, 1);
    if (j == 0) b.vertex = c;
    if (j < kSaved) {
        b.edge_point[j][0] = eu;
        b.edge_point[j][1] = ev;
    }
    return cross(eu - c, ev - c);
}

// Adds a corner's oriented unit du x dv (n, with the corner's sign) to
// every lane's sum.
GREGFOLD_KERNEL_INLINE void add_corner_normal(VertexBlock& b, const V3& n, Lane sign) {
    const Lane len = lane_sqrt(dot(n, n));
    const Mask use = len > 0.0;
    const V3 sum = b.normal + (sign / select(use, len, splat(1.0))) * n; // mirrored patches vote for one plane
    b.normal = select(use, sum, b.normal);
}

// Corner j's s_c (docs/g1-connection.md#vertex-planes).
GREGFOLD_KERNEL_INLINE Lane corner_sign(const VertexBlock& b, const Patch* patches, const ConnectPlan& plan, int j) {
    return j < kSaved ? b.refs[j].sign : refs_of(b, patches, plan, j).sign;
}

GREGFOLD_KERNEL_INLINE void normalise(VertexBlock& b) {
    const Lane len = lane_sqrt(dot(b.normal, b.normal));
    b.planar = len > 1e-9;
    b.normal = (1.0 / select(b.planar, len, splat(1.0))) * b.normal; // one division, not three
}

// Edge point `which` (0: along u, 1: along v) of corner j of every lane,
// against its vertex's plane: the lanes whose point is off the plane
// (`move`), and those within a hair of the bound |off| <= 1e-6 |d| that the
// squares cannot decide (`unsure`; the square root decides them, lane by
// lane, when storing). A point within the bound is in the plane to float
// rounding and is left bitwise as it is, so copies on edges that are not
// joined (creases) stay equal. No comparison is negated: a negated one is
// "unordered or ..." to the compiler, which it then does lane by lane.
struct Projection {
    V3 e;
    Lane off, dd;
    Mask move, unsure;
};
GREGFOLD_KERNEL_INLINE Projection project(const VertexBlock& b, const V3& e) {
    const V3 d = e - b.vertex;
    const Lane off = dot(d, b.normal);
    const Lane off2 = off * off, dd = dot(d, d);
    const Mask move = b.planar & (off2 > 1.000001e-12 * dd);
    const Mask unsure = b.planar & (off2 > 0.999999e-12 * dd) & (off2 <= 1.000001e-12 * dd);
    return {e, off, dd, move, unsure};
}

GREGFOLD_KERNEL_INLINE V3 edge_points_of(const VertexBlock& b, const Patch* patches, const ConnectPlan& plan, int j,
                                         int which) {
    if (j < kSaved) return b.edge_point[j][which];
    return load_edge_point(patches, refs_of(b, patches, plan, j), which);
}

#if GREGFOLD_KERNEL_ISA >= 4
// Moves the off-plane edge points of corner j onto their planes and keeps,
// lane by lane, the largest move in `worst`. The tests of project() on
// AVX-512 masks (`live`: the real lanes with a plane): the lanes that move
// are the sure ones and the unsure ones the square root decides, as the
// scalar test below, then one scatter. A maximum does not depend on its
// order, and every move kept is > 0 (the others +0), so reducing `worst`
// at the end gives the bits of the lane-by-lane std::max.
GREGFOLD_KERNEL_INLINE void move_edge_points(const VertexBlock& b, __mmask8 live, Patch* patches, const ConnectPlan& plan,
                                             int j, int which, Lane& worst) {
    const V3 e = edge_points_of(b, patches, plan, j, which);
    const V3 d = e - b.vertex;
    const Lane off = dot(d, b.normal);
    const __m512d off2 = __m512d(off * off), dd = __m512d(dot(d, d));
    const __mmask8 over = _mm512_mask_cmp_pd_mask(live, off2, __m512d(1.000001e-12 * Lane(dd)), _CMP_GT_OQ);
    const __mmask8 near = _mm512_mask_cmp_pd_mask(live, off2, __m512d(0.999999e-12 * Lane(dd)), _CMP_GT_OQ);
    __mmask8 write = over;
    const __mmask8 unsure = near & __mmask8(~over);
    if (unsure != 0) {
        write |= _mm512_mask_cmp_pd_mask(unsure, __m512d(lane_abs(off)), __m512d(1e-6 * lane_sqrt(Lane(dd))), _CMP_GT_OQ);
    }
    if (write == 0) return;
    const CornerRefs r = j < kSaved ? b.refs[j] : refs_of(b, patches, plan, j);
    scatter_points(reinterpret_cast<unsigned char*>(patches), write, r.e[which], e - off * b.normal);
    worst = lane_max(worst, Lane(_mm512_maskz_mov_pd(write, __m512d(lane_abs(off)))));
}
#else
// Moves the off-plane edge points of corner j onto their planes; returns
// the largest move.
GREGFOLD_KERNEL_INLINE double move_edge_points(const VertexBlock& b, Patch* patches, const ConnectPlan& plan, int j,
                                               int which) {
    const Projection p = project(b, edge_points_of(b, patches, plan, j, which));
    if (none(p.move | p.unsure)) return 0.0;
    const CornerRefs r = j < kSaved ? b.refs[j] : refs_of(b, patches, plan, j);
    float x[kLanes], y[kLanes], z[kLanes];
    to_floats(p.e - p.off * b.normal, x, y, z);
    double worst = 0.0;
    for (int l = 0; l < b.count; ++l) {
        if (!p.move[l] && !(p.unsure[l] && std::abs(p.off[l]) > 1e-6 * std::sqrt(p.dd[l]))) continue;
        *edge_point_target(patches, r, which, l) = glm::vec3(x[l], y[l], z[l]);
        worst = std::max(worst, std::abs(double(p.off[l])));
    }
    return worst;
}
#endif

// N blocks of vertices of one valence: V corners each (V > 0, so the loops
// unroll and the corners' square roots and divisions overlap), or
// b.valence (V = 0). Two blocks side by side (N = 2) give the processor two
// independent chains of square roots and divisions to overlap.
template <int V, int N>
GREGFOLD_KERNEL_INLINE void plane_blocks(VertexBlock* b, Patch* patches, const ConnectPlan& plan, VertexChunkResult& out,
                                         Lane& worst) {
    const int m = V > 0 ? V : b[0].valence;
    for (int n = 0; n < N; ++n) b[n].normal = {splat(0.0), splat(0.0), splat(0.0)};
    // Where the corners are, first: the gathers of the points depend on
    // them, and one corner's chain of gathers, square root and division is
    // longer than the processor looks ahead.
    for (int j = 0; j < std::min(m, kSaved); ++j) {
        for (int n = 0; n < N; ++n) b[n].refs[j] = refs_of(b[n], patches, plan, j);
    }
    // Corner j's loads and cross product, then corner j - 1's square root
    // and division: the latter's input is ready, so the two chains overlap
    // (in the order loads, root and division of one corner, the processor
    // waits on each corner's loads and then on its root). The sum takes the
    // corners in the same order.
    V3 pending[N];
    for (int n = 0; n < N; ++n) pending[n] = corner_cross(b[n], patches, plan, 0);
    for (int j = 1; j < m; ++j) {
        for (int n = 0; n < N; ++n) {
            const V3 next = corner_cross(b[n], patches, plan, j);
            add_corner_normal(b[n], pending[n], corner_sign(b[n], patches, plan, j - 1));
            pending[n] = next;
        }
    }
    for (int n = 0; n < N; ++n) add_corner_normal(b[n], pending[n], corner_sign(b[n], patches, plan, m - 1));
    for (int n = 0; n < N; ++n) normalise(b[n]);
    for (int n = 0; n < N; ++n) {
#if GREGFOLD_KERNEL_ISA >= 4
        const __mmask8 live = first_lanes(b[n].count) & mask_bits(b[n].planar);
        out.degenerate += b[n].count - __builtin_popcount(unsigned(live));
        for (int j = 0; j < m; ++j) {
            for (int which = 0; which < 2; ++which) move_edge_points(b[n], live, patches, plan, j, which, worst);
        }
#else
        (void)worst;
        for (int l = 0; l < b[n].count; ++l) out.degenerate += b[n].planar[l] ? 0 : 1;
        // First only whether any edge point of the block moves, with one test
        // (with AVX-512 each corner's scatter costs less than testing twice).
        Mask any = {};
        for (int j = 0; j < m; ++j) {
            for (int which = 0; which < 2; ++which) {
                const Projection p = project(b[n], edge_points_of(b[n], patches, plan, j, which));
                any = any | p.move | p.unsure;
            }
        }
        if (none(any)) continue;
        for (int j = 0; j < m; ++j) {
            for (int which = 0; which < 2; ++which) {
                out.max_move = std::max(out.max_move, move_edge_points(b[n], patches, plan, j, which));
            }
        }
#endif
    }
}

// Up to kLanes consecutive vertices from v (before last) of v's valence.
GREGFOLD_KERNEL_INLINE void form_block(VertexBlock& b, const ConnectPlan& plan, std::size_t v, std::size_t last) {
    b.count = 0;
    b.valence = int(plan.vertex_start[v + 1] - plan.vertex_start[v]);
    while (b.count < kLanes && v + std::size_t(b.count) < last &&
           int(plan.vertex_start[v + std::size_t(b.count) + 1] - plan.vertex_start[v + std::size_t(b.count)]) == b.valence) {
        b.first[b.count] = plan.vertex_start[v + std::size_t(b.count)];
        ++b.count;
    }
    for (int l = b.count; l < kLanes; ++l) b.first[l] = b.first[b.count - 1];
}

// ------------------------------------------------------------------- edges

struct EdgeBlock {
#if GREGFOLD_KERNEL_ISA >= 3
    Offsets twin[4]; // a's twins 1 and 2, b's twins 1 and 2 (what the block writes), as byte offsets from the first patch
#else
    glm::vec3* twin[4][kLanes]; // a's twins 1 and 2, b's twins 1 and 2: what the block writes
#endif
    Mask shared; // b's boundary points are bitwise a's (no watertightness check, nothing to copy)
    V3 v[4], a0, a3, b0, b3;
};

// float to double is one-to-one (signed zeros included), so equal bits in
// double are equal bits in float.
GREGFOLD_KERNEL_INLINE Mask same_bits(const V3& p, const V3& q) {
    return (bits_of(p.x) == bits_of(q.x)) & (bits_of(p.y) == bits_of(q.y)) & (bits_of(p.z) == bits_of(q.z));
}

#if GREGFOLD_KERNEL_ISA >= 3
// With AVX2: the eight edges' fields and points by hardware gathers at byte
// offsets (patches of up to kMaxGatherPatches, checked by the dispatcher),
// the point indices looked up per edge kind by a permute.
struct EdgeTables {
    std::int32_t a[8][8]; // by a's edge: V0..V3, inner 0 and 3, twins 1 and 2, as byte offsets in the patch
    std::int32_t b[8][8]; // by b's edge + 4 (reversed): inner 0 and 3, V0..V3 (b's copies), twins 1 and 2
};
constexpr EdgeTables make_edge_tables() {
    EdgeTables t{};
    constexpr int point = int(sizeof(glm::vec3));
    for (int e = 0; e < 8; ++e) {
        const EdgePoints& ia = kEdgePoints[0][e % 4];
        const EdgePoints& ib = kEdgePoints[e / 4][e % 4];
        const int a[8] = {ia.boundary[0], ia.boundary[1], ia.boundary[2], ia.boundary[3],
                          ia.inner[0],    ia.inner[3],    ia.inner[1],    ia.inner[2]};
        const int b[8] = {ib.inner[0],    ib.inner[3],    ib.boundary[0], ib.boundary[1],
                          ib.boundary[2], ib.boundary[3], ib.inner[1],    ib.inner[2]};
        for (int k = 0; k < 8; ++k) {
            t.a[k][e] = point * a[k];
            t.b[k][e] = point * b[k];
        }
    }
    return t;
}
constexpr EdgeTables kEdgeTables = make_edge_tables();

GREGFOLD_KERNEL_INLINE void load_edges(EdgeBlock& k, Patch* patches, const SharedEdge* edges, const std::uint32_t* order,
                                       int count) {
    Offsets index; // a short block repeats its last edge
    if (count == kLanes) {
        std::memcpy(&index, order, sizeof(index));
    } else {
        for (int l = 0; l < kLanes; ++l) index[l] = std::int32_t(order[std::min(l, count - 1)]);
    }
    // At most two edges a patch, so these offsets stay under 2^31 too.
    const Offsets record = index * std::int32_t(sizeof(SharedEdge));
    // Each record's (a, ea) and (b, eb, reversed) as two 64-bit elements:
    // two gathers, not four.
    const unsigned char* e = reinterpret_cast<const unsigned char*>(edges);
    static_assert(offsetof(SharedEdge, ea) == offsetof(SharedEdge, a) + 4 && offsetof(SharedEdge, b) == 8 &&
                  offsetof(SharedEdge, eb) == offsetof(SharedEdge, b) + 4 &&
                  offsetof(SharedEdge, reversed) == offsetof(SharedEdge, eb) + 1);
    const Mask a_ea = Mask(gather_xy(e + offsetof(SharedEdge, a), record));
    const Mask b_eb = Mask(gather_xy(e + offsetof(SharedEdge, b), record));
    const Offsets pa = __builtin_convertvector(a_ea, Offsets) * std::int32_t(sizeof(Patch));
    const Offsets pb = __builtin_convertvector(b_eb, Offsets) * std::int32_t(sizeof(Patch));
    const Offsets ea = __builtin_convertvector(a_ea >> 32, Offsets) & 0xff; // the bytes after it are padding
    const Offsets eb_rev = __builtin_convertvector(b_eb >> 32, Offsets); // eb, then `reversed`
    const Offsets kind_b = (eb_rev & 0xff) + 4 * ((eb_rev >> 8) & 0xff);
    const unsigned char* base = reinterpret_cast<const unsigned char*>(patches);
    Offsets at_a[8], at_b[8];
    for (int t = 0; t < 8; ++t) {
        at_a[t] = pa + lookup8(kEdgeTables.a[t], ea);
        at_b[t] = pb + lookup8(kEdgeTables.b[t], kind_b);
    }
    // b's copies of the boundary points only for the test that they are a's
    // bitwise: compared as floats, not converted (for finite points, as
    // same_bits would; a NaN lane is not solved here either way).
    PointsF boundary[4];
    for (int t = 0; t < 4; ++t) {
        boundary[t] = gather_floats(base, at_a[t]);
        k.v[t] = to_v3(boundary[t]);
    }
    k.a0 = gather_at(base, at_a[4]);
    k.a3 = gather_at(base, at_a[5]);
    k.b0 = gather_at(base, at_b[0]);
    k.b3 = gather_at(base, at_b[1]);
    Mask shared = splat_mask(-1);
    for (int t = 0; t < 4; ++t) shared = shared & same_float_bits(gather_floats(base, at_b[2 + t]), boundary[t]);
    k.shared = shared;
    k.twin[0] = at_a[6];
    k.twin[1] = at_a[7];
    k.twin[2] = at_b[6];
    k.twin[3] = at_b[7];
}
#else
GREGFOLD_KERNEL_INLINE void load_edges(EdgeBlock& k, Patch* patches, const SharedEdge* edges, const std::uint32_t* order,
                                       int count) {
    // V0..V3, a's inner 0 and 3, b's inner 0 and 3, b's copies of V0..V3.
    const unsigned char* at[12][kLanes];
    for (int l = 0; l < kLanes; ++l) {
        const SharedEdge& e = edges[order[std::min(l, count - 1)]];
        Patch& pa = patches[e.a];
        Patch& pb = patches[e.b];
        const EdgePoints& ia = kEdgePoints[0][int(e.ea)];
        const EdgePoints& ib = kEdgePoints[e.reversed ? 1 : 0][int(e.eb)];
        for (int t = 0; t < 4; ++t) {
            at[t][l] = point_bytes(pa, ia.boundary[t]);
            at[8 + t][l] = point_bytes(pb, ib.boundary[t]);
        }
        at[4][l] = point_bytes(pa, ia.inner[0]);
        at[5][l] = point_bytes(pa, ia.inner[3]);
        at[6][l] = point_bytes(pb, ib.inner[0]);
        at[7][l] = point_bytes(pb, ib.inner[3]);
        k.twin[0][l] = &pa.points[std::size_t(ia.inner[1])];
        k.twin[1][l] = &pa.points[std::size_t(ia.inner[2])];
        k.twin[2][l] = &pb.points[std::size_t(ib.inner[1])];
        k.twin[3][l] = &pb.points[std::size_t(ib.inner[2])];
    }
    for (int t = 0; t < 4; ++t) k.v[t] = gather(at[t]);
    k.a0 = gather(at[4]);
    k.a3 = gather(at[5]);
    k.b0 = gather(at[6]);
    k.b3 = gather(at[7]);
    Mask shared = splat_mask(-1);
    for (int t = 0; t < 4; ++t) shared = shared & same_bits(gather(at[8 + t]), k.v[t]);
    k.shared = shared;
}
#endif

// b ~ k a + h c by the normal equations of (G1-kh), docs/g1-connection.md#finding-k-and-h,
// as connect.cpp's fit_plane. Whether the residual is over connect_g1's
// tolerance 1e-5 (|b| + |a| + |c|) is decided from rr against the square of
// that tolerance from float lengths (float_length_sum: relative error under
// 3e-7, so under 1e-6 in the square): `below` and `above` are sure answers
// outside a window of 1% either side, wide against that error and against
// the reciprocal's few ulps in k and h (connect_g1 divides), which a fit
// with det > 1e-12 aa cc (sin^2 of the angle of a and c) turns into under
// 1e-10 / sin of r near the tolerance, so 2e-4 of rr at most. A lane with
// neither (in the window, ill-conditioned, or squares outside that range)
// is left to connect_g1's own test (residual_above), as
// docs/g1-connection.md#per-frame-plan says. The squares alone (rr against
// their largest and their sum) left 15% of the benchmark garment's edges
// to it; these leave 0.16%.
struct LaneFit {
    Lane k, h;
    Mask ok, below, above;
};
GREGFOLD_KERNEL_INLINE LaneFit fit_plane(const V3& b, const V3& a, const V3& c) {
    const Lane aa = dot(a, a), ac = dot(a, c), cc = dot(c, c);
    const Lane det = aa * cc - ac * ac;
    const Mask ok = (det > 1e-20 * aa * cc) & (aa > 0.0) & (cc > 0.0);
    const Lane d = select(ok, det, splat(1.0));
    const Lane ab = dot(a, b), cb = dot(c, b);
    const Lane inverse = 1.0 / d; // one division for both
    const Lane k = (ab * cc - ac * cb) * inverse;
    const Lane h = (aa * cb - ac * ab) * inverse;
    const V3 r = b - (k * a + h * c);
    const Lane rr = dot(r, r), bb = dot(b, b);
    const Lane squares = (aa + bb) + cc;
    const Mask decidable = (det > 1e-12 * aa * cc) & (squares > 1e-30) & (squares < 1e30);
    const Lane t = 1e-5 * float_length_sum(bb, aa, cc);
    const Lane tt = t * t;
    return {k, h, ok, decidable & (rr < 0.99 * tt), decidable & (rr > 1.01 * tt)};
}

// connect_g1's own test of an end, residual > 1e-5 (|b| + |a| + |c|), for
// the lanes whose squares leave it open: its k and h (divided, as it
// divides), its residual and lengths (square roots of glm::dot's sums), in
// its order, so the same answer to the bit. The twins do not depend on it
// (connect_all does not move the end points): it only counts the edge as
// least squares, so such an edge need not go through connect_g1.
GREGFOLD_KERNEL_INLINE Mask residual_above(const V3& b, const V3& a, const V3& c, Mask ok) {
    const Lane aa = dot(a, a), ac = dot(a, c), cc = dot(c, c);
    const Lane det = select(ok, aa * cc - ac * ac, splat(1.0));
    const Lane ab = dot(a, b), cb = dot(c, b);
    const Lane k = (ab * cc - ac * cb) / det;
    const Lane h = (aa * cb - ac * ab) / det;
    const V3 r = b - (k * a + h * c);
    const Lane tolerance = 1e-5 * ((lane_sqrt(dot(b, b)) + lane_sqrt(aa)) + lane_sqrt(cc));
    return lane_sqrt(dot(r, r)) > tolerance;
}

struct EdgeSolution {
    V3 twin_a1, twin_a2, twin_b1, twin_b2;
    Mask fast;          // solved here; otherwise connect_g1 decides
    Mask least_squares; // an end was off its plane (residual over tolerance)
};

// connect_g1's arithmetic for every lane: (G1-a), (G1-kh), (G1-b1), (G1-b2)
// of docs/g1-connection.md#b1-and-b2, in its order of operations except that
// divisions are multiplications by the reciprocal.
GREGFOLD_KERNEL_INLINE EdgeSolution solve_edges(const EdgeBlock& k) {
    const V3 c0 = k.v[1] - k.v[0], c1 = k.v[2] - k.v[1], c2 = k.v[3] - k.v[2];
    const V3 a0 = k.a0 - k.v[0], a3 = k.a3 - k.v[3];
    const V3 b0 = k.b0 - k.v[0], b3 = k.b3 - k.v[3];
    const LaneFit f0 = fit_plane(b0, a0, c0);
    const LaneFit f3 = fit_plane(b3, a3, c2);
    const Lane k0 = f0.k, h0 = f0.h, k1 = f3.k, h1 = f3.h;
    // Thirds by multiplying: twelve divisions a lane would cost more than the rest.
    constexpr double third = 1.0 / 3.0;
    const V3 a1 = third * (2.0 * a0 + a3);
    const V3 a2 = third * (a0 + 2.0 * a3);
    const V3 b1 = third * ((k1 - k0) * a0 + (3.0 * k0) * a1 + (2.0 * h0) * c1 + h1 * c0);
    const V3 b2 = third * ((3.0 * k1) * a2 - (k1 - k0) * a3 + h0 * c2 + (2.0 * h1) * c1);
    // `above` excludes `below`, so an edge is least squares when either end
    // is above. Where fit_plane does not decide an end (a residual within 1%
    // of the tolerance: on the 10,000-patch benchmark garment, 90 units from
    // the origin, float rounding puts the residuals near it), connect_g1's test.
    const Mask fast = k.shared & f0.ok & f3.ok;
    Mask least_squares = f0.above | f3.above;
    const Mask undecided = fast & ~((f0.below | f0.above) & (f3.below | f3.above));
    if (!none(undecided)) {
        least_squares = residual_above(b0, a0, c0, f0.ok) | residual_above(b3, a3, c2, f3.ok);
    }
    return {k.v[1] + a1, k.v[2] + a2, k.v[1] + b1, k.v[2] + b2, fast, least_squares};
}

#if GREGFOLD_KERNEL_ISA >= 3
GREGFOLD_KERNEL_INLINE glm::vec3* twin_target(Patch* patches, const EdgeBlock& k, int t, int l) {
    return reinterpret_cast<glm::vec3*>(reinterpret_cast<unsigned char*>(patches) + k.twin[t][l]);
}
#else
GREGFOLD_KERNEL_INLINE glm::vec3* twin_target(Patch*, const EdgeBlock& k, int t, int l) { return k.twin[t][l]; }
#endif

// Writes the twins of lanes [0, count) up to the first lane the block could
// not solve; returns how many it wrote.
GREGFOLD_KERNEL_INLINE int store_edges(Patch* patches, const EdgeBlock& k, const EdgeSolution& s, int count,
                                       int& least_squares) {
#if GREGFOLD_KERNEL_ISA >= 4
    const __mmask8 lanes = first_lanes(count);
    if ((mask_bits(s.fast) & lanes) == lanes) { // the usual case: every lane solved here
        unsigned char* base = reinterpret_cast<unsigned char*>(patches);
        scatter_points(base, lanes, k.twin[0], s.twin_a1);
        scatter_points(base, lanes, k.twin[1], s.twin_a2);
        scatter_points(base, lanes, k.twin[2], s.twin_b1);
        scatter_points(base, lanes, k.twin[3], s.twin_b2);
        least_squares += __builtin_popcount(unsigned(mask_bits(s.least_squares) & lanes));
        return count;
    }
#endif
    float x[4][kLanes], y[4][kLanes], z[4][kLanes];
    to_floats(s.twin_a1, x[0], y[0], z[0]);
    to_floats(s.twin_a2, x[1], y[1], z[1]);
    to_floats(s.twin_b1, x[2], y[2], z[2]);
    to_floats(s.twin_b2, x[3], y[3], z[3]);
    for (int l = 0; l < count; ++l) {
        if (!s.fast[l]) return l;
        for (int t = 0; t < 4; ++t) *twin_target(patches, k, t, l) = glm::vec3(x[t][l], y[t][l], z[t][l]);
        least_squares += s.least_squares[l] ? 1 : 0;
    }
    return count;
}

std::size_t first_non_finite(const Patch* patches, std::size_t first, std::size_t last) {
    constexpr std::size_t kBlock = 16;
    constexpr std::uint32_t kExponent = 0x7f800000u; // all ones: infinity or NaN
    for (std::size_t p0 = first; p0 < last; p0 += kBlock) {
        const std::size_t p1 = std::min(last, p0 + kBlock);
        // A branch-free test of the whole block on the bits, then a search
        // only where it fails.
        std::uint32_t bad = 0;
        for (std::size_t p = p0; p < p1; ++p) {
            const unsigned char* bytes = reinterpret_cast<const unsigned char*>(patches[p].points.data());
            for (std::size_t i = 0; i < 3 * kPatchPoints; ++i) {
                std::uint32_t u;
                std::memcpy(&u, bytes + 4 * i, 4);
                bad |= std::uint32_t((u & kExponent) == kExponent);
            }
        }
        if (!bad) continue;
        for (std::size_t p = p0; p < p1; ++p) {
            if (!check_finite(patches[p])) return p;
        }
    }
    return last;
}

VertexChunkResult plane_vertices(Patch* patches, const ConnectPlan& plan, std::size_t first, std::size_t last) {
    VertexChunkResult out;
    VertexBlock b[4];
    Lane worst = splat(0.0); // AVX-512: the largest move lane by lane
    std::size_t v = first;
    while (v < last) {
        form_block(b[0], plan, v, last);
        v += std::size_t(b[0].count);
        // A quad mesh's inside: four blocks at a time where there are four
        // full ones (their vertices write disjoint points), else two.
        int quads = 1;
        while (quads < 4 && b[quads - 1].valence == 4 && b[quads - 1].count == kLanes && v < last) {
            form_block(b[quads], plan, v, last);
            if (b[quads].valence != 4) break;
            v += std::size_t(b[quads].count);
            ++quads;
        }
        if (quads == 4) {
            plane_blocks<4, 4>(b, patches, plan, out, worst);
            continue;
        }
        if (quads >= 2) {
            plane_blocks<4, 2>(b, patches, plan, out, worst);
            if (quads == 3) plane_blocks<4, 1>(b + 2, patches, plan, out, worst);
            continue;
        }
        switch (b[0].valence) {
        case 2: plane_blocks<2, 1>(b, patches, plan, out, worst); break; // open boundaries
        case 3: plane_blocks<3, 1>(b, patches, plan, out, worst); break;
        case 4: plane_blocks<4, 1>(b, patches, plan, out, worst); break;
        default: plane_blocks<0, 1>(b, patches, plan, out, worst); break;
        }
    }
#if GREGFOLD_KERNEL_ISA >= 4
    worst = lane_max(worst, __builtin_shufflevector(worst, worst, 4, 5, 6, 7, 0, 1, 2, 3));
    worst = lane_max(worst, __builtin_shufflevector(worst, worst, 2, 3, 0, 1, 6, 7, 4, 5));
    worst = lane_max(worst, __builtin_shufflevector(worst, worst, 1, 0, 3, 2, 5, 4, 7, 6));
    out.max_move = worst[0];
#endif
    return out;
}

EdgeRunResult connect_edges(Patch* patches, const SharedEdge* edges, const std::uint32_t* order, std::size_t count, bool fall_back) {
    G1Options keep_points; // as the reference: the vertex pass has made the ends coplanar
    keep_points.project_end_points = false;
    EdgeRunResult out;
    std::size_t i = 0;
    while (i < count) {
        const int n = int(std::min<std::size_t>(kLanes, count - i));
        EdgeBlock k;
        load_edges(k, patches, edges, order + i, n);
        const int stored = store_edges(patches, k, solve_edges(k), n, out.least_squares);
        i += std::size_t(stored);
        if (stored == n) continue;
        if (!fall_back) {
            out.failed = order[i];
            return out;
        }
        // connect_g1 for this one, as the reference would. It may copy a's
        // boundary points onto b's, which the edges after it read: they are
        // loaded again, so the run gives what edge-by-edge connection gives.
        const SharedEdge& e = edges[order[i]];
        Result<G1Connection> r = connect_g1(patches[e.a], e.ea, patches[e.b], e.eb, e.reversed, keep_points);
        if (!r) {
            out.failed = order[i];
            return out;
        }
        out.least_squares += r.value().least_squares ? 1 : 0;
        ++i;
    }
    return out;
}
