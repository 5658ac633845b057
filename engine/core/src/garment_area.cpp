#include "garment_area.h"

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

} // namespace gregfold::detail
