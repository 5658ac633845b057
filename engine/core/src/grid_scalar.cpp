// The grid table, its chunks, and the portable kernel (grid_layout.h).
#include <algorithm>
#include <cmath>

#include "grid_layout.h"
#include "gregfold/gpu/gregory_basis.h"

namespace gregfold::detail {

GridLayout grid_layout(int nu, int nv) {
    GridLayout g;
    g.nu = nu;
    g.nv = nv;
    g.samples = nu * nv;
    g.blocks = (g.samples + kLanes - 1) / kLanes;
    // Room for whole-vector reads of rows from any chunk's first row: a
    // chunk's factor windows end before its last row + kLanes.
    g.row_stride = (nv + 2 * kLanes - 1) / kLanes * kLanes;
    return g;
}

GridChunk next_chunk(const GridLayout& g, int block_begin) {
    const auto row_of = [&](int sample) { return std::min(sample, g.samples - 1) / g.nu; };
    GridChunk c;
    c.block_begin = block_begin;
    c.row_lo = row_of(block_begin * kLanes);
    int b = block_begin;
    // One block spans at most kLanes rows (< kChunkRows), so a chunk has at
    // least one block.
    while (b < g.blocks && b - block_begin < kChunkBlocks &&
           row_of(b * kLanes + kLanes - 1) - c.row_lo < kChunkRows) {
        ++b;
    }
    c.block_end = b;
    c.rows = row_of(b * kLanes - 1) - c.row_lo + 1;
    return c;
}

PatchTerms patch_terms(const Patch& patch) {
    // Relative to P0, as in evaluate(): the weights sum to 1 (their
    // derivatives to 0), so far-off patches lose no digits and a patch of equal
    // points gets exactly zero derivatives. Differences straight from the
    // points: one rounding each.
    PatchTerms t;
    const glm::vec3 origin = patch.points[0];
    const auto put = [](float (&to)[3], const glm::vec3& v) {
        for (int c = 0; c < 3; ++c) to[c] = v[c];
    };
    put(t.origin, origin);
    for (int k = 0; k < 16; ++k) put(t.b[k], patch.points[k] - origin);
    for (int j = 0; j < 4; ++j) {
        for (int i = 0; i < 3; ++i) put(t.du[i + 3 * j], patch.points[i + 1 + 4 * j] - patch.points[i + 4 * j]);
    }
    for (int j = 0; j < 3; ++j) {
        for (int i = 0; i < 4; ++i) put(t.dv[i + 4 * j], patch.points[i + 4 * (j + 1)] - patch.points[i + 4 * j]);
    }
    for (int tw = 0; tw < kTwins; ++tw) put(t.d[tw], patch.points[kTwinK1[tw]] - patch.points[kTwinK0[tw]]);
    return t;
}

namespace {

// B_i(t), i = 0..3, and 3 Q_i(t), i = 0..2 (grid_layout.h), in double.
void bernstein_and_quadratic(double t, double (&b)[4], double (&q3)[3]) {
    double d[4];
    gf_bernstein3<double>(t, b, d);
    const double s = 1.0 - t;
    q3[0] = 3.0 * s * s;
    q3[1] = 6.0 * t * s;
    q3[2] = 3.0 * t * t;
}

} // namespace

void fill_grid_table(const GridLayout& g, float* table) {
    // Everything in double, rounded once to float.
    for (int r = 0; r < g.nv; ++r) {
        double b[4], q3[3];
        bernstein_and_quadratic(double(r) / double(g.nv - 1), b, q3);
        for (int j = 0; j < 4; ++j) table[j * g.row_stride + r] = float(b[j]);
        for (int j = 0; j < 3; ++j) table[(4 + j) * g.row_stride + r] = float(q3[j]);
    }
    for (int s = 0; s < g.blocks * kLanes; ++s) {
        float* lane = table + g.block_offset(s / kLanes) + s % kLanes;
        // Lanes past the last sample: zero weights, and the last row, so that
        // a block never reaches beyond the grid's rows.
        lane[kRowOf * kLanes] = float(std::min(s, g.samples - 1) / g.nu);
        if (s >= g.samples) continue;
        const double u = double(s % g.nu) / double(g.nu - 1);
        const double v = double(s / g.nu) / double(g.nv - 1);
        double w[20], wu[20], wv[20], bu[4], q3[3];
        gf_gregory_basis<double>(u, v, w, wu, wv);
        bernstein_and_quadratic(u, bu, q3);
        for (int i = 0; i < 4; ++i) lane[(kBu + i) * kLanes] = float(bu[i]);
        for (int i = 0; i < 3; ++i) lane[(kQu + i) * kLanes] = float(q3[i]);
        for (int tw = 0; tw < kTwins; ++tw) {
            lane[(kTwin + 3 * tw) * kLanes] = float(w[kTwinK1[tw]]);
            lane[(kTwin + 3 * tw + 1) * kLanes] = float(wu[kTwinK1[tw]]);
            lane[(kTwin + 3 * tw + 2) * kLanes] = float(wv[kTwinK1[tw]]);
        }
    }
}

namespace {

// C_i, D_i and E_i of one grid row (grid_layout.h), at f[kFactorC + 3 i + c]
// and so on.
void scalar_row_factors(const GridLayout& g, const float* table, const PatchTerms& t, int row, float* f) {
    const auto rows = [&](int array) { return table[array * g.row_stride + row]; };
    for (int c = 0; c < 3; ++c) {
        for (int i = 0; i < 4; ++i) {
            float pos = 0.0f, dv = 0.0f;
            for (int j = 0; j < 4; ++j) pos += rows(j) * t.b[i + 4 * j][c];
            for (int j = 0; j < 3; ++j) dv += rows(4 + j) * t.dv[i + 4 * j][c];
            f[kFactorC + 3 * i + c] = pos;
            f[kFactorE + 3 * i + c] = dv;
        }
        for (int i = 0; i < 3; ++i) {
            float du = 0.0f;
            for (int j = 0; j < 4; ++j) du += rows(j) * t.du[i + 3 * j][c];
            f[kFactorD + 3 * i + c] = du;
        }
    }
}

// One sample; returns false where the normal is undefined (then zero).
bool scalar_sample(const float* lane, const float* f, const PatchTerms& t, glm::vec3& pos, glm::vec3& nrm) {
    glm::vec3 p(0.0f), du(0.0f), dv(0.0f);
    for (int i = 0; i < 4; ++i) {
        const float bu = lane[(kBu + i) * kLanes];
        for (int c = 0; c < 3; ++c) {
            p[c] += bu * f[kFactorC + 3 * i + c];
            dv[c] += bu * f[kFactorE + 3 * i + c];
        }
    }
    for (int i = 0; i < 3; ++i) {
        const float qu = lane[(kQu + i) * kLanes];
        for (int c = 0; c < 3; ++c) du[c] += qu * f[kFactorD + 3 * i + c];
    }
    for (int tw = 0; tw < kTwins; ++tw) {
        const float* w = lane + (kTwin + 3 * tw) * kLanes;
        for (int c = 0; c < 3; ++c) {
            p[c] += w[0] * t.d[tw][c];
            du[c] += w[kLanes] * t.d[tw][c];
            dv[c] += w[2 * kLanes] * t.d[tw][c];
        }
    }
    pos = glm::vec3(t.origin[0], t.origin[1], t.origin[2]) + p;
    const glm::vec3 n(du.y * dv.z - du.z * dv.y, du.z * dv.x - du.x * dv.z, du.x * dv.y - du.y * dv.x);
    const float len2 = n.x * n.x + n.y * n.y + n.z * n.z;
    const float ulen2 = du.x * du.x + du.y * du.y + du.z * du.z;
    const float vlen2 = dv.x * dv.x + dv.y * dv.y + dv.z * dv.z;
    // The test of normal_defined() in evaluate.cpp: sin(angle(du, dv)) > 1e-6.
    if (len2 > 1e-12f * ulen2 * vlen2 && len2 > 0.0f) {
        nrm = n * (1.0f / std::sqrt(len2));
        return true;
    }
    nrm = glm::vec3(0.0f);
    return false;
}

} // namespace

std::size_t grid_kernel_scalar(const GridJob& job) {
    const GridLayout& g = job.layout;
    std::size_t undefined = 0;
    for (std::size_t p = 0; p < job.patch_count; ++p) {
        const PatchTerms t = patch_terms(job.patches[p]);
        glm::vec3* pos = job.positions + p * std::size_t(g.samples);
        glm::vec3* nrm = job.normals + p * std::size_t(g.samples);
        for (int row = 0; row < g.nv; ++row) {
            float f[kFactors];
            scalar_row_factors(g, job.table, t, row, f);
            for (int s = row * g.nu; s < (row + 1) * g.nu; ++s) {
                const float* lane = job.table + g.block_offset(s / kLanes) + s % kLanes;
                undefined += scalar_sample(lane, f, t, pos[s], nrm[s]) ? 0 : 1;
            }
        }
    }
    return undefined;
}

} // namespace gregfold::detail
