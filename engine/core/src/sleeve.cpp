#include "gregfold/sleeve.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include <glm/geometric.hpp>

#include "gregfold/measure.h"

#include "area_rule.h"
#include "parallel.h"
#include "sleeve_kernels.h"

namespace gregfold {
namespace {

// Rodrigues' rotation of v about the unit axis k by angle a.
glm::vec3 rotate(const glm::vec3& v, const glm::vec3& k, float c, float s) {
    return v * c + glm::cross(k, v) * s + k * (glm::dot(k, v) * (1.0f - c));
}

float smoothstep01(float x) {
    x = std::clamp(x, 0.0f, 1.0f);
    return x * x * (3.0f - 2.0f * x);
}

// Per-frame loops cut into chunks of about this many points or patches for
// the host's threads (parallel.h); one result slot each is not needed here.
constexpr std::size_t kPointGrain = 16384, kPatchGrain = 2048, kMaxChunks = 64;

glm::vec3& at(Sleeve& s, int ring, int column) {
    return s.lattice[std::size_t(ring) * std::size_t(s.columns) + std::size_t((column % s.columns + s.columns) % s.columns)];
}

// Patches from the lattice: patch (row q, column k) takes P(i, j) from lattice
// (3q + j, 3k + i); interior twins start equal (connect_all sets them). Rows
// [q0, q1) of `into`; P(0..3, j) are four consecutive lattice points (the
// last patch of a row closes the tube on column 0), so no index wraps but that one.
void pack_rows(const Sleeve& s, PatchNetwork& into, int q0, int q1) {
    const int around = s.desc.around;
    const std::size_t columns = std::size_t(s.columns);
    for (int q = q0; q < q1; ++q) {
        for (int j = 0; j < 4; ++j) {
            const glm::vec3* ring = s.lattice.data() + std::size_t(3 * q + j) * columns;
            for (int k = 0; k < around; ++k) {
                Patch& p = into.patches[std::size_t(q * around + k)];
                const std::size_t c0 = std::size_t(3 * k);
                // Point by point (a 36-byte memcpy becomes a slow `rep movs` here).
                p.at(0, j, 0) = ring[c0];
                p.at(1, j, 0) = ring[c0 + 1];
                p.at(2, j, 0) = ring[c0 + 2];
                p.at(3, j, 0) = ring[c0 + 3 < columns ? c0 + 3 : 0];
                if (j == 1 || j == 2) {
                    p.at(1, j, 1) = p.at(1, j, 0);
                    p.at(2, j, 1) = p.at(2, j, 0);
                }
            }
        }
    }
}

// Rows at a time, through the host's threads when the sleeve's plan has them
// (each row is written by one task; the result does not depend on how they
// are spread).
void pack(const Sleeve& s, PatchNetwork& into, const ParallelFor& parallel) {
    const int rows = int(into.patches.size()) / s.desc.around;
    const std::size_t chunks = detail::chunk_count(into.patches.size(), kPatchGrain, kMaxChunks);
    auto task = [&](std::size_t c) {
        pack_rows(s, into, int(detail::chunk_begin(std::size_t(rows), chunks, c)),
                  int(detail::chunk_begin(std::size_t(rows), chunks, c + 1)));
    };
    detail::run_chunks(parallel, chunks, task);
}

// Step 1 for rings [r0, r1): each ring rotated about the joint by its skin
// weight times the raise (sleeve.h).
void follow_body(Sleeve& s, const ArmPose& pose, const glm::vec3& k, int r0, int r1) {
    const std::size_t columns = std::size_t(s.columns);
    for (int r = r0; r < r1; ++r) {
        const float a = s.ring_weight[std::size_t(r)] * pose.angle;
        const float c = std::cos(a), sn = std::sin(a);
        const std::size_t i = std::size_t(r) * columns;
        detail::rotate_points(s.rest.data() + i, s.lattice.data() + i, columns, pose.joint, k, c, sn);
    }
}

// Row q's rest length along the arm.
double row_length(const Sleeve& s, int q) {
    const std::size_t columns = std::size_t(s.columns);
    return double(glm::length(s.rest[std::size_t(3 * q + 3) * columns] - s.rest[std::size_t(3 * q) * columns]));
}

// The patches' areas are computed a batch at a time, on the host's threads
// when there are some, and summed in patch order: the same sum, bit for bit,
// however they are spread.
double seam_rows_area(const Sleeve& s, const PatchNetwork& net, const ParallelFor& parallel) {
    constexpr std::size_t kBatch = 256, kAreaGrain = 64; // a patch is about half a microsecond
    double area = 0.0, areas[kBatch];
    const std::size_t n = std::size_t((s.desc.fold_row + 1) * s.desc.around);
    const detail::AreaRule& rule = detail::area_rule_4x4_on_2x2();
    for (std::size_t first = 0; first < n; first += kBatch) {
        const std::size_t count = std::min(kBatch, n - first);
        const std::size_t chunks = detail::chunk_count(count, kAreaGrain, kMaxChunks);
        auto task = [&](std::size_t c) {
            const std::size_t hi = detail::chunk_begin(count, chunks, c + 1);
            for (std::size_t i = detail::chunk_begin(count, chunks, c); i < hi; ++i) {
                areas[i] = detail::patch_area(net.patches[first + i], rule);
            }
        };
        detail::run_chunks(parallel, chunks, task);
        for (std::size_t i = 0; i < count; ++i) area += areas[i];
    }
    return area;
}

Error bad(const std::string& what) { return Error{ErrorCode::invalid_argument, "make_sleeve: " + what}; }

// Each lattice ring's distance along the axis from top_center: rows of
// desc.row_lengths (or length / along each), each row's four rings a third
// of it apart (docs/fold.md#sleeve-geometry).
Result<std::vector<float>> ring_offsets(const SleeveDesc& d) {
    std::vector<float> offset(std::size_t(3 * d.along + 1));
    if (d.row_lengths.empty()) { // even rows, as before row_lengths existed (bitwise)
        for (std::size_t r = 0; r < offset.size(); ++r) offset[r] = d.length * float(r) / float(offset.size() - 1);
        return offset;
    }
    const std::vector<float>& rows = d.row_lengths;
    if (rows.size() != std::size_t(d.along)) {
        return bad("row_lengths has " + std::to_string(rows.size()) + " entries, along is " + std::to_string(d.along));
    }
    double sum = 0.0;
    for (std::size_t q = 0; q < rows.size(); ++q) {
        if (!(rows[q] > 0.0f) || !std::isfinite(rows[q])) return bad("row_lengths[" + std::to_string(q) + "] must be positive");
        sum += double(rows[q]);
    }
    if (std::abs(sum - double(d.length)) > 1e-4 * double(d.length)) {
        return bad("row_lengths sum to " + std::to_string(sum) + ", not length " + std::to_string(d.length));
    }
    float top = 0.0f;
    for (int q = 0; q < d.along; ++q) {
        for (int j = 0; j < 3; ++j) offset[std::size_t(3 * q + j)] = top + rows[std::size_t(q)] * float(j) / 3.0f;
        top += rows[std::size_t(q)];
    }
    offset.back() = d.length;
    return offset;
}

} // namespace

Result<Sleeve> make_sleeve(const SleeveDesc& d) {
    if (d.around < 4) return bad("around must be at least 4");
    if (d.along < 2) return bad("along must be at least 2");
    if (d.fold_row < 1 || d.fold_row >= d.along) return bad("fold_row must be in [1, along - 1]");
    if (!(d.radius > 0.0f) || !(d.length > 0.0f)) return bad("radius and length must be positive");
    if (std::abs(glm::length(d.axis) - 1.0f) > 1e-3f || std::abs(glm::length(d.lateral) - 1.0f) > 1e-3f ||
        std::abs(glm::dot(d.axis, d.lateral)) > 1e-3f) {
        return bad("axis and lateral must be orthogonal unit vectors");
    }
    if (!(d.skin_blend_length > 0.0f) || d.skin_top_weight < 0.0f || d.skin_top_weight > 1.0f) {
        return bad("skin_top_weight must be in [0, 1] and skin_blend_length positive");
    }
    Result<std::vector<float>> rows = ring_offsets(d);
    if (!rows) return rows.error();
    const std::vector<float>& offset = rows.value(); // per lattice ring, along the axis from top_center
    if (d.skin_blend_length > offset[std::size_t(3 * (d.fold_row + 1))] + 1e-4f) {
        return bad("skin_blend_length must end by the ring below the seam rows, so the rows past them move rigidly");
    }
    Sleeve s;
    s.desc = d;
    s.rings = 3 * d.along + 1;
    s.columns = 3 * d.around;
    const glm::vec3 side = glm::cross(d.axis, d.lateral); // lateral x side = -axis: around runs so du x dv points out
    // Cubic arcs: handle length 4/3 tan(pi / (2 around)) of the radius.
    const float h = 4.0f / 3.0f * std::tan(std::numbers::pi_v<float> / (2.0f * float(d.around)));
    std::vector<glm::vec3> ring(std::size_t(s.columns));
    for (int k = 0; k < d.around; ++k) {
        const float t0 = 2.0f * std::numbers::pi_v<float> * float(k) / float(d.around);
        const float t1 = 2.0f * std::numbers::pi_v<float> * float(k + 1) / float(d.around);
        const glm::vec3 r0 = std::cos(t0) * d.lateral + std::sin(t0) * side;
        const glm::vec3 r1 = std::cos(t1) * d.lateral + std::sin(t1) * side;
        const glm::vec3 g0 = -std::sin(t0) * d.lateral + std::cos(t0) * side;
        const glm::vec3 g1 = -std::sin(t1) * d.lateral + std::cos(t1) * side;
        ring[std::size_t(3 * k)] = d.radius * r0;
        ring[std::size_t(3 * k + 1)] = d.radius * (r0 + h * g0);
        ring[std::size_t(3 * k + 2)] = d.radius * (r1 - h * g1);
        s.fold_weight.push_back(float(std::pow(0.5 * (1.0 + std::cos(double(t0))), double(d.fold_spread))));
    }
    s.rest.resize(std::size_t(s.rings) * std::size_t(s.columns));
    for (int r = 0; r < s.rings; ++r) {
        const float along = offset[std::size_t(r)];
        for (int c = 0; c < s.columns; ++c) {
            s.rest[std::size_t(r) * std::size_t(s.columns) + std::size_t(c)] = d.top_center + along * d.axis + ring[std::size_t(c)];
        }
        s.ring_weight.push_back(d.skin_top_weight + (1.0f - d.skin_top_weight) * smoothstep01(along / d.skin_blend_length));
    }
    s.lattice = s.rest;
    s.network.patches.resize(std::size_t(d.along * d.around));
    for (int q = 0; q < d.along; ++q) {
        for (int k = 0; k < d.around; ++k) {
            const std::uint32_t p = std::uint32_t(q * d.around + k);
            const std::uint32_t next = std::uint32_t(q * d.around + (k + 1) % d.around);
            s.network.edges.push_back({p, Edge::u1, next, Edge::u0, false});
            if (q + 1 < d.along) s.network.edges.push_back({p, Edge::v1, p + std::uint32_t(d.around), Edge::v0, false});
        }
    }
    pack(s, s.network, ParallelFor{});
    Result<ConnectPlan> plan = make_connect_plan(s.network);
    if (!plan) return Error{plan.error().code, "make_sleeve: " + plan.error().message};
    s.plan = std::move(plan.value());
    if (Result<ConnectReport> r = connect_all(s.network, s.plan); !r) return r.error();
    s.rest_area = seam_rows_area(s, s.network, ParallelFor{});

    const std::uint32_t prefix = std::uint32_t(std::min(d.fold_row + 3, d.along) * d.around);
    s.seam_rows.patches.assign(s.network.patches.begin(), s.network.patches.begin() + prefix);
    for (const SharedEdge& e : s.network.edges) {
        if (e.a < prefix && e.b < prefix) s.seam_rows.edges.push_back(e);
    }
    Result<ConnectPlan> rows_plan = make_connect_plan(s.seam_rows);
    if (!rows_plan) return Error{rows_plan.error().code, "make_sleeve: " + rows_plan.error().message};
    s.seam_rows_plan = std::move(rows_plan.value());
    return s;
}

Result<SleeveUpdate> update_sleeve(Sleeve& s, const ArmPose& pose, double drive) {
    if (!std::isfinite(drive) || !std::isfinite(pose.angle)) {
        return Error{ErrorCode::non_finite, "update_sleeve: drive or pose angle is not finite"};
    }
    const float axis_len = glm::length(pose.rotation_axis);
    if (!(axis_len > 0.0f)) return Error{ErrorCode::invalid_argument, "update_sleeve: rotation_axis is zero"};
    const SleeveDesc& d = s.desc;
    const glm::vec3 k = pose.rotation_axis / axis_len;
    SleeveUpdate out;
    out.fold_amount = double(d.max_fold) * std::clamp(drive, 0.0, 1.0);
    s.seam_rows_plan.parallel_for = s.plan.parallel_for; // the host lends its job system through s.plan

    // 1. Follow the body, rings at a time (on the host's threads, if any).
    const std::size_t ring_chunks = detail::chunk_count(s.lattice.size(), kPointGrain, kMaxChunks);
    auto follow = [&](std::size_t c) {
        follow_body(s, pose, k, int(detail::chunk_begin(std::size_t(s.rings), ring_chunks, c)),
                    int(detail::chunk_begin(std::size_t(s.rings), ring_chunks, c + 1)));
    };
    detail::run_chunks(s.plan.parallel_for, ring_chunks, follow);
    const int seam = 3 * d.fold_row;
    const float ca = std::cos(pose.angle), sa = std::sin(pose.angle);
    const glm::vec3 arm_axis = rotate(d.axis, k, ca, sa); // the rows past the seam have weight 1

    // 2. Fold at every seam vertex, in its own frame.
    for (int v = 0; v < d.around; ++v) {
        const int col = 3 * v;
        const glm::vec3 V = at(s, seam, col), A = at(s, seam - 1, col), B = at(s, seam + 1, col);
        const glm::vec3 ring_tangent = at(s, seam, col + 1) - at(s, seam, col - 1);
        const glm::vec3 across = B - A;
        glm::vec3 n = glm::cross(ring_tangent, across);
        const float nl = glm::length(n);
        if (!(nl > 0.0f)) return Error{ErrorCode::degenerate, "update_sleeve: no tangent plane at seam vertex " + std::to_string(v)};
        n /= nl;
        const glm::vec3 dir = glm::normalize(across - glm::dot(across, n) * n);
        const float t = float(out.fold_amount) * s.fold_weight[std::size_t(v)];
        const glm::vec3 moved = A + t * glm::length(A - V) * (dir + d.lift_ratio * n);
        at(s, seam - 1, col) = moved;
        if (d.seam_correction) at(s, seam + 1, col) = 2.0f * V - moved; // b0 = -a0
    }

    // 3. Hold the area: slide the rings beyond the seam rows towards the seam.
    const std::size_t ring_size = std::size_t(s.columns);
    auto apply_slide = [&](double lambda, double previous) {
        const glm::vec3 step = float(lambda - previous) * arm_axis;
        const std::size_t above = std::size_t(std::max(seam - 2, 0)) * ring_size;      // rings 0 .. seam - 3
        const std::size_t below = std::size_t(seam + 3) * ring_size;                    // rings seam + 3 ..
        detail::shift_points(s.lattice.data(), above, step, +1);
        detail::shift_points(s.lattice.data() + below, s.lattice.size() - below, step, -1);
    };
    auto area_error = [&]() -> Result<double> {
        pack(s, s.seam_rows, ParallelFor{}); // four rows: not worth a dispatch
        if (Result<ConnectReport> r = connect_all(s.seam_rows, s.seam_rows_plan); !r) return r.error();
        return (seam_rows_area(s, s.seam_rows, s.plan.parallel_for) - s.rest_area) / s.rest_area;
    };
    double l0 = 0.0;
    Result<double> e0 = area_error();
    if (!e0) return e0.error();
    double f0 = e0.value();
    // The seam rows lose about two ring lengths of area per unit of slide.
    const double circumference = 2.0 * std::numbers::pi * double(d.radius);
    double l1 = f0 * s.rest_area / (2.0 * circumference);
    double current = 0.0, f1 = f0;
    out.area_iterations = 1;
    for (int it = 0; it < 8 && std::abs(f1) > 2e-5; ++it) {
        apply_slide(l1, current);
        current = l1;
        Result<double> e1 = area_error();
        if (!e1) return e1.error();
        f1 = e1.value();
        ++out.area_iterations;
        if (std::abs(f1) <= 2e-5 || f1 == f0) break;
        // Secant step, kept within half a row so a bad step cannot fold the tube.
        const double limit = 0.5 * std::min(row_length(s, d.fold_row - 1), row_length(s, d.fold_row));
        const double next = std::clamp(l1 - f1 * (l1 - l0) / (f1 - f0), -limit, limit);
        l0 = l1;
        f0 = f1;
        l1 = next;
    }
    out.slide = current;
    out.area_drift = f1;

    // 4. The whole garment, connected.
    pack(s, s.network, s.plan.parallel_for);
    if (Result<ConnectReport> r = connect_all(s.network, s.plan); !r) return r.error();
    return out;
}

} // namespace gregfold
