#include "garment_area.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "gregfold/gpu/gregory_basis.h"

#include "isa_clones.h"

namespace gregfold::detail {

const PackedAreaRule& packed_area_rule() {
    static const PackedAreaRule rule = [] { // built on first use
        // 4-point Gauss-Legendre on [-1, 1] (docs/gregory-patch.md#patch-area).
        constexpr double x[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526};
        constexpr double w[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};
        constexpr int cells = 2;
        constexpr double h = 1.0 / cells;
        PackedAreaRule r;
        r.weight.resize(PackedAreaRule::kNodes);
        r.wu.resize(std::size_t(kPatchPoints) * PackedAreaRule::kNodes);
        r.wv.resize(r.wu.size());
        int n = 0;
        for (int cj = 0; cj < cells; ++cj) {
            for (int ci = 0; ci < cells; ++ci) {
                for (int j = 0; j < 4; ++j) {
                    for (int i = 0; i < 4; ++i, ++n) {
                        double b[20], bu[20], bv[20];
                        gf_gregory_basis<double>(h * (ci + 0.5 * (x[i] + 1.0)), h * (cj + 0.5 * (x[j] + 1.0)), b, bu, bv);
                        r.weight[std::size_t(n)] = float(w[i] * w[j] * 0.25 * h * h);
                        for (int k = 0; k < kPatchPoints; ++k) {
                            r.wu[std::size_t(k * PackedAreaRule::kNodes + n)] = float(bu[k]);
                            r.wv[std::size_t(k * PackedAreaRule::kNodes + n)] = float(bv[k]);
                        }
                    }
                }
            }
        }
        return r;
    }();
    return rule;
}

// Cloned per instruction set (the node loops vectorise 4, 8 or 16 wide);
// the sum over nodes stays in order, so every clone gives the same bits.
GREGFOLD_ISA_CLONES
double packed_patch_area(const Patch& patch, const PackedAreaRule& rule) {
    constexpr int N = PackedAreaRule::kNodes;
    // Relative to P0 (the derivative weights sum to 0), as patch_area does.
    std::array<float, N> ux{}, uy{}, uz{}, vx{}, vy{}, vz{};
    const glm::vec3 origin = patch.points[0];
    for (int k = 1; k < kPatchPoints; ++k) {
        const glm::vec3 r = patch.points[std::size_t(k)] - origin;
        const float* wu = rule.wu.data() + std::size_t(k * N);
        const float* wv = rule.wv.data() + std::size_t(k * N);
        for (int n = 0; n < N; ++n) {
            ux[n] += wu[n] * r.x;
            uy[n] += wu[n] * r.y;
            uz[n] += wu[n] * r.z;
            vx[n] += wv[n] * r.x;
            vy[n] += wv[n] * r.y;
            vz[n] += wv[n] * r.z;
        }
    }
    float area = 0.0f;
    for (int n = 0; n < N; ++n) {
        const float cx = uy[n] * vz[n] - uz[n] * vy[n];
        const float cy = uz[n] * vx[n] - ux[n] * vz[n];
        const float cz = ux[n] * vy[n] - uy[n] * vx[n];
        area += rule.weight[std::size_t(n)] * std::sqrt(cx * cx + cy * cy + cz * cz);
    }
    return double(area);
}

namespace {

constexpr std::size_t kAreaLanes = kPackedAreaLanes;

struct AreaLanes {
    float x[kPatchPoints][kAreaLanes], y[kPatchPoints][kAreaLanes], z[kPatchPoints][kAreaLanes]; // point k of lane l
};

// packed_patch_area on kAreaLanes patches, a patch a lane: node by node,
// each node's derivatives summed over points 1..19 in order and the area
// summed over the nodes in order, as packed_patch_area sums them, so each
// lane's bits are its; the sums stay in registers and the 64-long chain of
// adds is 16 chains at once.
GREGFOLD_ISA_CLONES
void lane_areas(const AreaLanes& p, const PackedAreaRule& rule, float* __restrict out) {
    constexpr int N = PackedAreaRule::kNodes;
    float rx[kPatchPoints][kAreaLanes], ry[kPatchPoints][kAreaLanes], rz[kPatchPoints][kAreaLanes];
    for (int k = 1; k < kPatchPoints; ++k) { // relative to P0, as packed_patch_area
        for (std::size_t l = 0; l < kAreaLanes; ++l) {
            rx[k][l] = p.x[k][l] - p.x[0][l];
            ry[k][l] = p.y[k][l] - p.y[0][l];
            rz[k][l] = p.z[k][l] - p.z[0][l];
        }
    }
    const float* wu = rule.wu.data();
    const float* wv = rule.wv.data();
    float area[kAreaLanes] = {};
    for (int n = 0; n < N; ++n) {
        float ux[kAreaLanes] = {}, uy[kAreaLanes] = {}, uz[kAreaLanes] = {}, vx[kAreaLanes] = {}, vy[kAreaLanes] = {}, vz[kAreaLanes] = {};
        for (int k = 1; k < kPatchPoints; ++k) {
            const float a = wu[k * N + n], b = wv[k * N + n];
            for (std::size_t l = 0; l < kAreaLanes; ++l) {
                ux[l] += a * rx[k][l];
                uy[l] += a * ry[k][l];
                uz[l] += a * rz[k][l];
                vx[l] += b * rx[k][l];
                vy[l] += b * ry[k][l];
                vz[l] += b * rz[k][l];
            }
        }
        const float w = rule.weight[std::size_t(n)];
        for (std::size_t l = 0; l < kAreaLanes; ++l) {
            const float cx = uy[l] * vz[l] - uz[l] * vy[l];
            const float cy = uz[l] * vx[l] - ux[l] * vz[l];
            const float cz = ux[l] * vy[l] - uy[l] * vx[l];
            area[l] += w * std::sqrt(cx * cx + cy * cy + cz * cz);
        }
    }
    for (std::size_t l = 0; l < kAreaLanes; ++l) out[l] = area[l];
}

} // namespace

void packed_patch_areas(const Patch* patches, const std::uint32_t* list, std::size_t count, const PackedAreaRule& rule, double* out) {
    AreaLanes lanes;
    float areas[kAreaLanes];
    for (std::size_t block = 0; block < count; block += kAreaLanes) {
        const std::size_t n = std::min(kAreaLanes, count - block);
        for (std::size_t l = 0; l < kAreaLanes; ++l) { // the last block padded with its last patch
            const Patch& patch = patches[list[block + std::min(l, n - 1)]];
            for (int k = 0; k < kPatchPoints; ++k) {
                lanes.x[k][l] = patch.points[std::size_t(k)].x;
                lanes.y[k][l] = patch.points[std::size_t(k)].y;
                lanes.z[k][l] = patch.points[std::size_t(k)].z;
            }
        }
        lane_areas(lanes, rule, areas);
        for (std::size_t l = 0; l < n; ++l) out[block + l] = double(areas[l]);
    }
}

} // namespace gregfold::detail
