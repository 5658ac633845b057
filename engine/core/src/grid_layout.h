// Internal to the core: the table make_grid_basis() writes and the grid
// kernels (grid_kernel_*.cpp) read, and the kernels themselves.
//
// The kernels evaluate the patch as a bicubic Bezier patch of its 16 grid
// points (the k=0 twins at the four interior slots) plus, per twin pair, the
// k=1 twin's share times the twins' difference
// (docs/gregory-patch.md#formula, with w_k0 + w_k1 = B_i(u) B_j(v)):
//
//   S  = sum_i B_i(u) C_i(v)          + sum_t w_t  (P_t1 - P_t0),  C_i  = sum_j B_j(v) P_ij
//   Su = sum_i 3 Q_i(u) D_i(v)        + sum_t wu_t (P_t1 - P_t0),  D_i  = sum_j B_j(v) (P_i+1,j - P_ij)
//   Sv = sum_i B_i(u) E_i(v)          + sum_t wv_t (P_t1 - P_t0),  E_i  = sum_j 3 Q_j(v) (P_i,j+1 - P_ij)
//
// B_i are the cubic Bernstein polynomials, Q_i (i = 0..2) the quadratic ones
// (a cubic's derivative is 3 sum_i Q_i (c_i+1 - c_i)), and w_t, wu_t, wv_t
// gf_gregory_basis's weights of the k=1 twin t (indices 16..19). The row
// factors C, D, E depend on the patch and the grid row only, so they are
// computed once per row, leaving 12 + 9 + 12 + 36 = 69 multiply-adds a sample
// instead of 20 x 9 = 180. The derivatives are positive combinations of
// differences of points, so they lose no digits to cancellation however
// close the points are.
#pragma once

#include <cstddef>
#include <cstdint>

#include "gregfold/evaluate.h"

namespace gregfold::detail {

// Samples go in blocks of kLanes consecutive sample indices (crossing grid
// rows); a block is kBlockRows rows of kLanes floats, one float per sample:
inline constexpr int kLanes = 16;
inline constexpr int kBu = 0;     // 4 rows: B_i(u), i = 0..3
inline constexpr int kQu = 4;     // 3 rows: 3 Q_i(u), i = 0..2
inline constexpr int kTwin = 7;   // 12 rows: twin t's w, wu, wv at kTwin + 3 t + {0, 1, 2}
inline constexpr int kRowOf = 19; // the sample's grid row, as a float (exact)
inline constexpr int kBlockRows = 20;
inline constexpr int kTwins = 4;

// Before the blocks, the per-row table: 7 arrays (B_j(v), j = 0..3, then
// 3 Q_j(v), j = 0..2) over the grid rows, padded so that whole vectors of
// rows can be read past the last row.
inline constexpr int kRowArrays = 7;

// Interior slot (k=0 twin) and its k=1 twin, per twin pair t
// (docs/gregory-patch.md#canonical-order).
inline constexpr int kTwinK0[kTwins] = {5, 6, 9, 10};
inline constexpr int kTwinK1[kTwins] = {16, 17, 18, 19};

// Samples are processed chunk by chunk, every patch of a group through one
// chunk before the next, so that a chunk's part of the table (at most
// kChunkBlocks x 1,280 bytes) stays in L1 while the group reuses it. A chunk
// spans at most kChunkRows grid rows, which bounds the per-patch row factors.
inline constexpr int kChunkBlocks = 24;
inline constexpr int kChunkRows = 64;
inline constexpr int kPatchGroup = 32;
// Row factors a patch needs per grid row, 3 coordinates each: C_i at
// kFactorC + 3 i + c, D_i at kFactorD + 3 i + c, E_i at kFactorE + 3 i + c.
inline constexpr int kFactorC = 0, kFactorD = 12, kFactorE = 21;
inline constexpr int kFactors = 33;
// Each factor's rows in the scratch: a chunk's rows plus one vector of slack
// for the kernels' whole-vector reads.
inline constexpr int kScratchRows = kChunkRows + kLanes;

struct GridLayout {
    int nu = 0, nv = 0, samples = 0, blocks = 0;
    int row_stride = 0; // floats per row array
    std::size_t block_offset(int b) const {
        return std::size_t(kRowArrays) * row_stride + std::size_t(b) * kBlockRows * kLanes;
    }
    std::size_t size() const { return block_offset(blocks); }
};

GridLayout grid_layout(int nu, int nv);

// GridBasis::weights holds, before the table, its offset in floats (as a
// float, in weights[0]) and the padding that makes the table start on a
// 64-byte line, so that no vector load of it straddles two lines (measured:
// 12% at 10^4 patches). A copied GridBasis keeps the offset of the original
// allocation: still correct, perhaps not aligned.
inline constexpr std::size_t kTableSlack = 16;
inline int table_lead(const float* weights) {
    const auto at = reinterpret_cast<std::uintptr_t>(weights + 1);
    return int(((64 - at % 64) % 64) / sizeof(float));
}
// Writes the table of a grid (layout.size() floats) in double precision,
// each value rounded once to float.
void fill_grid_table(const GridLayout& layout, float* table);

// A run of whole blocks [block_begin, block_end) over the grid rows
// [row_lo, row_lo + rows).
struct GridChunk {
    int block_begin = 0, block_end = 0, row_lo = 0, rows = 0;
};
GridChunk next_chunk(const GridLayout& g, int block_begin);

// Everything a kernel needs. Outputs are written patch-major; a sample whose
// normal is undefined (docs/gregory-patch.md#corners) gets a zero normal and
// is counted, for the caller to resolve.
struct GridJob {
    GridLayout layout;
    const float* table = nullptr;
    const Patch* patches = nullptr;
    std::size_t patch_count = 0;
    glm::vec3* positions = nullptr;
    glm::vec3* normals = nullptr;
};
using GridKernel = std::size_t (*)(const GridJob& job);

std::size_t grid_kernel_scalar(const GridJob& job);
#if defined(__x86_64__) && defined(__GNUC__)
#define GF_GRID_X86 1
std::size_t grid_kernel_avx2(const GridJob& job);
std::size_t grid_kernel_avx512(const GridJob& job);
#endif

// A patch's points arranged for the kernels: the 16 Bezier points relative
// to P0, b[i + 4j][c] (k=0 twins inside); their differences along u,
// du[i + 3j] = P_i+1,j - P_ij, and along v, dv[i + 4j] = P_i,j+1 - P_ij; the
// twin differences d[t][c] = P_t1 - P_t0; and P0.
struct PatchTerms {
    float origin[3];
    float b[16][3];
    float du[12][3];
    float dv[12][3];
    float d[kTwins][3];
};
PatchTerms patch_terms(const Patch& patch);

} // namespace gregfold::detail
