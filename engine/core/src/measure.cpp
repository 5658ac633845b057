#include "gregfold/measure.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include "area_rule.h"
#include "evaluate_detail.h"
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
                    }
                }
            }
        }
        return r;
    }();
    return rule;
}

double patch_area(const Patch& patch, const AreaRule& rule) {
    // Relative to P0, as the evaluator does (the derivative weights sum to 0).
    const glm::dvec3 origin(patch.points[0]);
    glm::dvec3 rel[20];
    for (int k = 0; k < 20; ++k) rel[k] = glm::dvec3(patch.points[std::size_t(k)]) - origin;
    double area = 0.0;
    for (int n = 0; n < rule.nodes; ++n) {
        glm::dvec3 du(0.0), dv(0.0);
        const double* wu = rule.wu.data() + std::size_t(n) * 20;
        const double* wv = rule.wv.data() + std::size_t(n) * 20;
        for (int k = 1; k < 20; ++k) {
            du += wu[k] * rel[k];
            dv += wv[k] * rel[k];
        }
        area += rule.weight[std::size_t(n)] * glm::length(glm::cross(du, dv));
    }
    return area;
}

} // namespace detail
} // namespace gregfold
