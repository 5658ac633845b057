#include "gregfold/fold.h"

#include <cmath>
#include <string>

#include <glm/geometric.hpp>

#include "gregfold/measure.h"

namespace gregfold {

Result<TwoPatchFold> make_two_patch_fold(const Patch& s0, const Patch& s1) {
    for (const Patch* p : {&s0, &s1}) {
        if (Status s = check_finite(*p); !s) {
            return Error{ErrorCode::non_finite, std::string("make_two_patch_fold: ") + (p == &s0 ? "S0" : "S1") + ": " +
                                                    s.error().message};
        }
    }
    for (int j = 0; j < 4; ++j) {
        if (s0.at(3, j) != s1.at(0, j)) {
            return Error{ErrorCode::not_watertight, "make_two_patch_fold: S0's u=1 edge is not S1's u=0 edge (point " +
                                                        std::to_string(j) + " differs)"};
        }
    }
    TwoPatchFold rest;
    rest.s0 = s0;
    rest.s1 = s1;
    rest.rest_length_s0 = polyline_length(boundary_curve(s0, Edge::v0), 100);
    rest.rest_length_s1 = polyline_length(boundary_curve(s1, Edge::v0), 100);
    return rest;
}

TwoPatchFold seed_rest_pair(float width, float depth) {
    Patch s0, s1;
    std::array<glm::vec3, 16> g0, g1;
    for (int j = 0; j < 4; ++j) {
        for (int i = 0; i < 4; ++i) {
            const float z = -depth * float(j) / 3.0f;
            g0[i + 4 * j] = glm::vec3(width * float(i) / 3.0f, 0.0f, z);
            g1[i + 4 * j] = glm::vec3(width + width * float(i) / 3.0f, 0.0f, z);
        }
    }
    for (int j = 0; j < 4; ++j) g1[4 * j] = g0[3 + 4 * j]; // bitwise-shared seam
    return make_two_patch_fold(make_bezier_patch(g0), make_bezier_patch(g1)).value();
}

Result<SeedFoldResult> apply_seed_fold(const TwoPatchFold& rest, double t, const SeedFoldOptions& options) {
    if (!std::isfinite(t)) return Error{ErrorCode::non_finite, "apply_seed_fold: fold amount is not finite"};
    SeedFoldResult out;
    out.s0 = rest.s0;
    out.s1 = rest.s1;
    Patch& s0 = out.s0;
    Patch& s1 = out.s1;

    // Step 1 (eq. 4.1-4.3): the seam-side boundary points of S0 move 5 : 1.
    const glm::vec3 move = float(t) * options.direction;
    s0.at(2, 0) = rest.s0.at(2, 0) + move;
    s0.at(2, 3) = rest.s0.at(2, 3) + move;

    // Step 2: reconnect. The correction (docs/g1-connection.md#smooth-end-points):
    // S1_100 = V0 - a0 and S1_130 = V3 - a3, S1's crossing curves mirroring
    // S0's at the seam (k0 = k1 = -1, h0 = h1 = 0), so they are G1 there too
    // and both outer columns are pulled in alike in step 3.
    if (options.seam_correction) {
        s1.at(1, 0) = s0.at(3, 0) - (s0.at(2, 0) - s0.at(3, 0));
        s1.at(1, 3) = s0.at(3, 3) - (s0.at(2, 3) - s0.at(3, 3));
    }
    G1Options g1;
    g1.project_end_points = options.seam_correction;
    Result<G1Connection> seam = connect_g1(s0, Edge::u1, s1, Edge::u0, false, g1);
    if (!seam) return Error{seam.error().code, "apply_seed_fold: step 2: " + seam.error().message};
    out.seam = seam.value();

    // Step 3 (eq. 4.4): give back the cloth the fold took.
    if (options.cloth_correction) {
        out.shift_s0 = polyline_length(boundary_curve(s0, Edge::v0), 100) - rest.rest_length_s0;
        out.shift_s1 = polyline_length(boundary_curve(s1, Edge::v0), 100) - rest.rest_length_s1;
        for (int j = 0; j < 4; ++j) {
            s0.at(0, j).x += float(out.shift_s0);
            s1.at(3, j).x -= float(out.shift_s1);
        }
    }
    return out;
}

} // namespace gregfold
