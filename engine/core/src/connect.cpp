#include "gregfold/connect.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include <glm/geometric.hpp>

#include "gregfold/evaluate.h"

#include "connect_kernels.h"

namespace gregfold {
namespace {

using dvec3 = glm::dvec3;

std::string edge_name(const char* which, Edge e) { return std::string(which) + " edge " + to_string(e); }

// b ~ k a + h c in the least-squares sense (the normal equations of eq. 3.9).
struct Fit {
    double k, h, residual;
    bool ok;
};
Fit fit_plane(const dvec3& b, const dvec3& a, const dvec3& c) {
    const double aa = glm::dot(a, a), ac = glm::dot(a, c), cc = glm::dot(c, c);
    const double det = aa * cc - ac * ac; // |a x c|^2
    if (!(det > 1e-20 * aa * cc) || !(aa > 0.0) || !(cc > 0.0)) return {0.0, 0.0, 0.0, false};
    const double ab = glm::dot(a, b), cb = glm::dot(c, b);
    const double k = (ab * cc - ac * cb) / det;
    const double h = (aa * cb - ac * ab) / det;
    return {k, h, glm::length(b - (k * a + h * c)), true};
}

// The unit normal at parameter t of a patch's boundary edge from the edge's
// eight points alone: along the edge the derivative of its boundary cubic,
// across it the (cross-derivative) of docs/gregory-patch.md#twins-and-edges
// (the twins of the other edges drop out there). A few dozen operations
// instead of evaluate_precise's 20-point basis with its rational blends;
// where this tangent plane is undefined (a collapsed corner) evaluate_precise
// decides, with its limit from inside the patch.
dvec3 edge_normal(const Patch& patch, Edge edge, float t) {
    const EdgeIndices idx = edge_indices(edge);
    const double x = double(t), y = 1.0 - x;
    const double b[4] = {y * y * y, 3.0 * x * y * y, 3.0 * x * x * y, x * x * x};
    const double d[4] = {-3.0 * y * y, 3.0 * y * y - 6.0 * x * y, 6.0 * x * y - 3.0 * x * x, 3.0 * x * x};
    const dvec3 origin(patch.points[idx.boundary[0]]);
    dvec3 along(0.0), across(0.0);
    for (int i = 0; i < 4; ++i) {
        const dvec3 p = dvec3(patch.points[idx.boundary[i]]) - origin;
        along += d[i] * p;
        across += (3.0 * b[i]) * (dvec3(patch.points[idx.inner[i]]) - origin - p);
    }
    dvec3 du = along, dv = across;
    switch (edge) {
    case Edge::u0: du = across; dv = along; break;
    case Edge::u1: du = -across; dv = along; break;
    case Edge::v0: break;
    case Edge::v1: dv = -across; break;
    }
    const dvec3 n = glm::cross(du, dv);
    const double len = glm::length(n);
    if (len > 1e-12 * glm::length(du) * glm::length(dv) && len > 0.0) return n / len; // evaluate_precise's test
    const UV at = edge_uv(edge, t);
    return evaluate_precise(patch, at.u, at.v).normal;
}

// Edge direction in the patch's counter-clockwise boundary loop (v0, u1, v1, u0).
int loop_sign(Edge e) { return (e == Edge::v0 || e == Edge::u1) ? 1 : -1; }

} // namespace

bool consistent_orientation(Edge edge_a, Edge edge_b, bool reversed) {
    // Two consistently oriented faces run a shared edge in opposite directions.
    return loop_sign(edge_a) * loop_sign(edge_b) * (reversed ? -1 : 1) == -1;
}

Result<G1Connection> connect_g1(Patch& a, Edge edge_a, Patch& b, Edge edge_b, bool reversed,
                                const G1Options& options) {
    EdgeIndices ia = edge_indices(edge_a);
    EdgeIndices ib = edge_indices(edge_b);
    if (reversed) {
        std::reverse(ib.boundary.begin(), ib.boundary.end());
        std::reverse(ib.inner.begin(), ib.inner.end());
    }
    for (const Patch* p : {&a, &b}) {
        if (Status s = check_finite(*p); !s) {
            return Error{ErrorCode::non_finite, std::string("connect_g1: patch ") + (p == &a ? "a" : "b") + ": " +
                                                    s.error().message};
        }
    }

    dvec3 V[4];
    for (int i = 0; i < 4; ++i) V[i] = dvec3(a.points[ia.boundary[i]]);
    const dvec3 c[3] = {V[1] - V[0], V[2] - V[1], V[3] - V[2]};
    const double polygon = glm::length(c[0]) + glm::length(c[1]) + glm::length(c[2]);
    double gap = 0.0;
    for (int i = 0; i < 4; ++i) gap = std::max(gap, glm::length(dvec3(b.points[ib.boundary[i]]) - V[i]));
    if (gap > 1e-5 * polygon) {
        return Error{ErrorCode::not_watertight, "connect_g1: " + edge_name("a's", edge_a) + " and " +
                                                    edge_name("b's", edge_b) + (reversed ? " (reversed)" : "") +
                                                    " do not share their boundary points (gap " +
                                                    std::to_string(gap) + ")"};
    }
    if (!(glm::length(c[0]) > 0.0) || !(glm::length(c[2]) > 0.0)) {
        return Error{ErrorCode::degenerate,
                     "connect_g1: " + edge_name("a's", edge_a) + " has a collapsed end segment (c0 or c2 is zero)"};
    }

    const dvec3 a0 = dvec3(a.points[ia.inner[0]]) - V[0];
    const dvec3 a3 = dvec3(a.points[ia.inner[3]]) - V[3];
    dvec3 b0 = dvec3(b.points[ib.inner[0]]) - V[0];
    dvec3 b3 = dvec3(b.points[ib.inner[3]]) - V[3];

    G1Connection out;
    if (options.smooth_crossing_curves) {
        if (!(glm::length(a0) > 0.0) || !(glm::length(a3) > 0.0)) {
            return Error{ErrorCode::degenerate, "connect_g1: a0 or a3 is zero on " + edge_name("a's", edge_a)};
        }
        b0 = -glm::length(b0) / glm::length(a0) * a0;
        b3 = -glm::length(b3) / glm::length(a3) * a3;
    }
    const Fit f0 = fit_plane(b0, a0, c[0]);
    const Fit f3 = fit_plane(b3, a3, c[2]);
    if (!f0.ok || !f3.ok) {
        return Error{ErrorCode::degenerate, "connect_g1: on " + edge_name("a's", edge_a) +
                                                ", the cross-boundary vector at the " + (f0.ok ? "end" : "start") +
                                                " is zero or parallel to the edge (no tangent plane)"};
    }
    out.k0 = f0.k;
    out.h0 = f0.h;
    out.k1 = f3.k;
    out.h1 = f3.h;
    // Float storage leaves residuals near 1e-7 of the vectors' size; above
    // that b0 was really off the plane.
    const double tol0 = 1e-5 * (glm::length(b0) + glm::length(a0) + glm::length(c[0]));
    const double tol3 = 1e-5 * (glm::length(b3) + glm::length(a3) + glm::length(c[2]));
    const bool move0 = (f0.residual > tol0 && options.project_end_points) || options.smooth_crossing_curves;
    const bool move3 = (f3.residual > tol3 && options.project_end_points) || options.smooth_crossing_curves;
    out.least_squares = f0.residual > tol0 || f3.residual > tol3;
    out.folded = !(out.k0 < 0.0) || !(out.k1 < 0.0);
    out.moved = std::max(move0 ? f0.residual : 0.0, move3 ? f3.residual : 0.0);
    if (move0) b0 = f0.k * a0 + f0.h * c[0];
    if (move3) b3 = f3.k * a3 + f3.h * c[2];

    // Eq. 3.7: a's cross-boundary vectors become linear along the edge.
    const dvec3 a1 = (2.0 * a0 + a3) / 3.0;
    const dvec3 a2 = (a0 + 2.0 * a3) / 3.0;
    const double k0 = out.k0, h0 = out.h0, k1 = out.k1, h1 = out.h1;
    dvec3 b1, b2;
    if (options.formula == G1Formula::corrected) {
        // Spec section 3: the cubic Bernstein coefficients of k(t) a(t) + h(t) c(t).
        b1 = ((k1 - k0) * a0 + 3.0 * k0 * a1 + 2.0 * h0 * c[1] + h1 * c[0]) / 3.0;
        b2 = (3.0 * k1 * a2 - (k1 - k0) * a3 + h0 * c[2] + 2.0 * h1 * c[1]) / 3.0;
    } else {
        // Seed eq. 3.8 as printed.
        b1 = (k1 - k0) * a0 + 3.0 * k0 * a1 + 2.0 * h0 * c[1] + h1 * c[0];
        b2 = 3.0 * k1 * a2 - (k1 - k0) * a3 + h0 * c[2] + 2.0 * h1 * c[1];
    }

    for (int i = 0; i < 4; ++i) b.points[ib.boundary[i]] = a.points[ia.boundary[i]];
    a.points[ia.inner[1]] = glm::vec3(V[1] + a1);
    a.points[ia.inner[2]] = glm::vec3(V[2] + a2);
    if (move0) b.points[ib.inner[0]] = glm::vec3(V[0] + b0);
    if (move3) b.points[ib.inner[3]] = glm::vec3(V[3] + b3);
    b.points[ib.inner[1]] = glm::vec3(V[1] + b1);
    b.points[ib.inner[2]] = glm::vec3(V[2] + b2);
    return out;
}

namespace detail {

Result<double> g1_worst_radians(const Patch& a, Edge edge_a, const Patch& b, Edge edge_b, bool reversed, int samples,
                                double floor, double tan_floor) {
    samples = std::max(samples, 2);
    const double sign = consistent_orientation(edge_a, edge_b, reversed) ? 1.0 : -1.0;
    double worst = floor;
    // atan2 is within an ulp or two, far inside this margin: a sample whose
    // tangent is this far below tan_floor is below floor.
    const double skip_below = tan_floor * (1.0 - 1e-9);
    for (int i = 0; i < samples; ++i) {
        const float t = float(i) / float(samples - 1);
        const dvec3 na = edge_normal(a, edge_a, t);
        const dvec3 nb = sign * edge_normal(b, edge_b, reversed ? 1.0f - t : t);
        if (!(glm::dot(na, na) > 0.5) || !(glm::dot(nb, nb) > 0.5)) {
            return Error{ErrorCode::degenerate, "g1_error_degrees: undefined normal at t = " + std::to_string(t) +
                                                    " on " + edge_name("a's", edge_a) + " / " +
                                                    edge_name("b's", edge_b)};
        }
        const double across = glm::length(glm::cross(na, nb)), along = glm::dot(na, nb);
        if (along > 0.0 && across <= skip_below * along) continue;
        // atan2 keeps small angles accurate where acos of a dot product would not.
        worst = std::max(worst, std::atan2(across, along));
    }
    return worst;
}

} // namespace detail

Result<double> g1_error_degrees(const Patch& a, Edge edge_a, const Patch& b, Edge edge_b, bool reversed,
                                int samples) {
    Result<double> worst = detail::g1_worst_radians(a, edge_a, b, edge_b, reversed, samples, 0.0, 0.0);
    if (!worst) return worst.error();
    return worst.value() * 180.0 / std::numbers::pi;
}

} // namespace gregfold
