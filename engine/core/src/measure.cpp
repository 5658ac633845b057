#include "gregfold/measure.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>

#include <glm/geometric.hpp>

#include "area_rule.h"
#include "evaluate_detail.h"
#include "isa_clones.h"
#include "gregfold/gpu/gregory_basis.h"

namespace gregfold {
namespace {

// Gauss-Legendre nodes and weights on [-1, 1], computed once per order by
// Newton's method on the Legendre polynomial (exact to double rounding).
struct GaussRule {
    int order = 0;
    std::array<double, 16> x{};
    std::array<double, 16> w{};
};

GaussRule make_gauss_rule(int n) {
    GaussRule rule;
    rule.order = n;
    for (int i = 0; i < n; ++i) {
        double x = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
        double dp = 1.0;
        for (int it = 0; it < 100; ++it) {
            double p0 = 1.0, p1 = x;
            for (int k = 2; k <= n; ++k) {
                const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            dp = n * (x * p1 - p0) / (x * x - 1.0);
            const double dx = p1 / dp;
            x -= dx;
            if (std::abs(dx) < 1e-16) break;
        }
        rule.x[i] = x;
        rule.w[i] = 2.0 / ((1.0 - x * x) * dp * dp);
    }
    return rule;
}

const GaussRule& gauss_rule(int n) {
    static const std::array<GaussRule, 17> rules = [] {
        std::array<GaussRule, 17> r{};
        for (int n = 1; n <= 16; ++n) r[n] = make_gauss_rule(n);
        return r;
    }();
    return rules[std::clamp(n, 1, 16)];
}

glm::dvec3 curve_derivative(const CubicBezier& c, double t) {
    const double s = 1.0 - t;
    const glm::dvec3 p0(c.points[0]), p1(c.points[1]), p2(c.points[2]), p3(c.points[3]);
    return 3.0 * (s * s * (p1 - p0) + 2.0 * s * t * (p2 - p1) + t * t * (p3 - p2));
}

double speed_integral(const CubicBezier& c, double a, double b, const GaussRule& rule) {
    const double half = 0.5 * (b - a), mid = 0.5 * (a + b);
    double sum = 0.0;
    for (int i = 0; i < rule.order; ++i) sum += rule.w[i] * glm::length(curve_derivative(c, mid + half * rule.x[i]));
    return sum * half;
}

double adaptive_length(const CubicBezier& c, double a, double b, double whole, double tol, int depth) {
    const GaussRule& rule = gauss_rule(10);
    const double m = 0.5 * (a + b);
    const double left = speed_integral(c, a, m, rule), right = speed_integral(c, m, b, rule);
    if (depth >= 30 || std::abs(left + right - whole) <= tol) return left + right;
    return adaptive_length(c, a, m, left, 0.5 * tol, depth + 1) + adaptive_length(c, m, b, right, 0.5 * tol, depth + 1);
}

} // namespace

glm::dvec3 evaluate(const CubicBezier& c, double t) {
    const double s = 1.0 - t;
    return s * s * s * glm::dvec3(c.points[0]) + 3.0 * s * s * t * glm::dvec3(c.points[1]) +
           3.0 * s * t * t * glm::dvec3(c.points[2]) + t * t * t * glm::dvec3(c.points[3]);
}

double polyline_length(const CubicBezier& curve, int segments) {
    segments = std::max(segments, 1);
    double length = 0.0;
    glm::dvec3 prev = evaluate(curve, 0.0);
    for (int i = 1; i <= segments; ++i) {
        const glm::dvec3 next = evaluate(curve, double(i) / segments);
        length += glm::length(next - prev);
        prev = next;
    }
    return length;
}

double curve_length(const CubicBezier& curve) {
    const double whole = speed_integral(curve, 0.0, 1.0, gauss_rule(10));
    // Absolute tolerance scaled by the control polygon, an upper bound of the length.
    const double polygon = glm::length(glm::dvec3(curve.points[1] - curve.points[0])) +
                           glm::length(glm::dvec3(curve.points[2] - curve.points[1])) +
                           glm::length(glm::dvec3(curve.points[3] - curve.points[2]));
    if (!(polygon > 0.0)) return std::isfinite(polygon) ? 0.0 : polygon;
    return adaptive_length(curve, 0.0, 1.0, whole, 1e-13 * polygon, 0);
}

double patch_area(const Patch& patch, int order, int cells) {
    const GaussRule& rule = gauss_rule(order);
    cells = std::clamp(cells, 1, 64);
    const double h = 1.0 / cells;
    double area = 0.0;
    for (int cj = 0; cj < cells; ++cj) {
        for (int ci = 0; ci < cells; ++ci) {
            for (int j = 0; j < rule.order; ++j) {
                const double v = h * (cj + 0.5 * (rule.x[j] + 1.0));
                for (int i = 0; i < rule.order; ++i) {
                    const double u = h * (ci + 0.5 * (rule.x[i] + 1.0));
                    area += rule.w[i] * rule.w[j] * detail::area_element(patch, u, v);
                }
            }
        }
    }
    return area * 0.25 * h * h;
}

namespace detail {

const AreaRule& area_rule_4x4_on_2x2() {
    static const AreaRule rule = [] { // built on first use
        AreaRule r;
        const GaussRule& g = gauss_rule(4);
        const int cells_n = 2;
        const double h = 1.0 / cells_n;
        for (int cj = 0; cj < cells_n; ++cj) {
            for (int ci = 0; ci < cells_n; ++ci) {
                for (int j = 0; j < g.order; ++j) {
                    for (int i = 0; i < g.order; ++i) {
                        const double u = h * (ci + 0.5 * (g.x[std::size_t(i)] + 1.0));
                        const double v = h * (cj + 0.5 * (g.x[std::size_t(j)] + 1.0));
                        double w[20], wu[20], wv[20];
                        gf_gregory_basis<double>(u, v, w, wu, wv);
                        r.weight.push_back(g.w[std::size_t(i)] * g.w[std::size_t(j)] * 0.25 * h * h);
                        r.wu.insert(r.wu.end(), wu, wu + 20);
                        r.wv.insert(r.wv.end(), wv, wv + 20);
                        ++r.nodes;
                        if (r.nodes > AreaRule::kMaxNodes) continue; // cannot happen: 4 x 4 x 2 x 2 = kMaxNodes
                        r.wu_by_point.resize(20 * AreaRule::kMaxNodes);
                        r.wv_by_point.resize(20 * AreaRule::kMaxNodes);
                        for (int k = 0; k < 20; ++k) {
                            r.wu_by_point[std::size_t(k * AreaRule::kMaxNodes + r.nodes - 1)] = wu[k];
                            r.wv_by_point[std::size_t(k * AreaRule::kMaxNodes + r.nodes - 1)] = wv[k];
                        }
                    }
                }
            }
        }
        return r;
    }();
    return rule;
}

#if defined(__GNUC__)
// Eight nodes at a time: one vector of doubles per coordinate of du and dv.
using Nodes = double __attribute__((vector_size(64)));
#else
struct Nodes { // lane by lane where there are no vector extensions
    double v[8];
    double& operator[](int l) { return v[l]; }
    double operator[](int l) const { return v[l]; }
    friend Nodes operator+(Nodes a, Nodes b) { for (int l = 0; l < 8; ++l) a.v[l] += b.v[l]; return a; }
    friend Nodes operator-(Nodes a, Nodes b) { for (int l = 0; l < 8; ++l) a.v[l] -= b.v[l]; return a; }
    friend Nodes operator*(Nodes a, Nodes b) { for (int l = 0; l < 8; ++l) a.v[l] *= b.v[l]; return a; }
    friend Nodes operator*(Nodes a, double b) { for (int l = 0; l < 8; ++l) a.v[l] *= b; return a; }
};
#endif

GREGFOLD_ISA_CLONES
double patch_area(const Patch& patch, const AreaRule& rule) {
    // The reference's sums node by node, eight nodes to a vector, each
    // node's terms still added in the order k = 1..19 and the nodes' areas
    // in node order: the same bits, many nodes at once. The weights are
    // zero past rule.nodes and kMaxNodes is a multiple of 16, so the
    // vectors never read past the rule.
    constexpr int kMax = AreaRule::kMaxNodes, kBlock = 8;
    if (rule.nodes > kMax) return std::numeric_limits<double>::quiet_NaN(); // no such rule is built
    // Relative to P0, as the evaluator does (the derivative weights sum to 0).
    const glm::dvec3 origin(patch.points[0]);
    double rx[20], ry[20], rz[20];
    for (int k = 0; k < 20; ++k) {
        rx[k] = double(patch.points[std::size_t(k)].x) - origin.x;
        ry[k] = double(patch.points[std::size_t(k)].y) - origin.y;
        rz[k] = double(patch.points[std::size_t(k)].z) - origin.z;
    }
    // Two blocks at once: twelve independent sums hide the adds' latency.
    double area = 0.0;
    for (int n0 = 0; n0 < rule.nodes; n0 += 2 * kBlock) {
        Nodes ux{}, uy{}, uz{}, vx{}, vy{}, vz{}, ux2{}, uy2{}, uz2{}, vx2{}, vy2{}, vz2{};
        for (int k = 1; k < 20; ++k) {
            Nodes wu, wv, wu2, wv2;
            const double* at_u = rule.wu_by_point.data() + std::size_t(k * kMax + n0);
            const double* at_v = rule.wv_by_point.data() + std::size_t(k * kMax + n0);
            std::memcpy(&wu, at_u, sizeof(wu));
            std::memcpy(&wv, at_v, sizeof(wv));
            std::memcpy(&wu2, at_u + kBlock, sizeof(wu2));
            std::memcpy(&wv2, at_v + kBlock, sizeof(wv2));
            ux = ux + wu * rx[k];
            uy = uy + wu * ry[k];
            uz = uz + wu * rz[k];
            vx = vx + wv * rx[k];
            vy = vy + wv * ry[k];
            vz = vz + wv * rz[k];
            ux2 = ux2 + wu2 * rx[k];
            uy2 = uy2 + wu2 * ry[k];
            uz2 = uz2 + wu2 * rz[k];
            vx2 = vx2 + wv2 * rx[k];
            vy2 = vy2 + wv2 * ry[k];
            vz2 = vz2 + wv2 * rz[k];
        }
        const Nodes nx = uy * vz - vy * uz, ny = uz * vx - vz * ux, nz = ux * vy - vx * uy; // glm::cross
        const Nodes nx2 = uy2 * vz2 - vy2 * uz2, ny2 = uz2 * vx2 - vz2 * ux2, nz2 = ux2 * vy2 - vx2 * uy2;
        const Nodes len2 = nx * nx + ny * ny + nz * nz, len2_2 = nx2 * nx2 + ny2 * ny2 + nz2 * nz2;
        const int in_block = std::min(kBlock, rule.nodes - n0), in_block2 = std::min(kBlock, rule.nodes - n0 - kBlock);
        for (int l = 0; l < in_block; ++l) area += rule.weight[std::size_t(n0 + l)] * std::sqrt(len2[l]);
        for (int l = 0; l < in_block2; ++l) area += rule.weight[std::size_t(n0 + kBlock + l)] * std::sqrt(len2_2[l]);
    }
    return area;
}

} // namespace detail
} // namespace gregfold
