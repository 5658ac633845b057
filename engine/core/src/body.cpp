#include "gregfold/body.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/geometric.hpp>

#include "isa_clones.h"

namespace gregfold {
namespace {

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::string name(std::size_t i) { return "capsule " + std::to_string(i); }

// A unit vector normal to the axis (any, when the axis is a point), for a
// point that sits exactly on it and so has no normal of its own.
glm::vec3 any_normal(const PosedCapsule& c) {
    const glm::vec3 axis = c.b - c.a;
    const glm::vec3 pick = std::abs(axis.x) <= std::abs(axis.y) && std::abs(axis.x) <= std::abs(axis.z) ? glm::vec3(1, 0, 0)
                           : std::abs(axis.y) <= std::abs(axis.z)                                      ? glm::vec3(0, 1, 0)
                                                                                                       : glm::vec3(0, 0, 1);
    const glm::vec3 n = glm::cross(axis, pick);
    const float l = glm::length(n);
    return l > 0.0f ? n / l : glm::vec3(0.0f, 1.0f, 0.0f);
}

} // namespace

Status validate_capsules(std::span<const Capsule> capsules) {
    for (std::size_t i = 0; i < capsules.size(); ++i) {
        const Capsule& c = capsules[i];
        if (!finite(c.a) || !finite(c.b)) return Error{ErrorCode::non_finite, name(i) + ": an end point is not finite"};
        if (!std::isfinite(c.radius) || !(c.radius > 0.0f)) {
            return Error{ErrorCode::invalid_argument, name(i) + ": radius " + std::to_string(c.radius) + " is not a positive number"};
        }
    }
    return {};
}

Status pose_capsules(std::span<const Capsule> capsules, std::span<const glm::mat4> joints, std::span<PosedCapsule> out) {
    if (out.size() != capsules.size()) {
        return Error{ErrorCode::invalid_argument, "pose_capsules: " + std::to_string(capsules.size()) + " capsules, " +
                                                      std::to_string(out.size()) + " outputs"};
    }
    for (std::size_t i = 0; i < capsules.size(); ++i) {
        const Capsule& c = capsules[i];
        if (c.joint >= joints.size()) {
            return Error{ErrorCode::invalid_argument, name(i) + " names joint " + std::to_string(c.joint) + ", past the " +
                                                          std::to_string(joints.size()) + " joint matrices"};
        }
        const glm::mat4& m = joints[c.joint];
        out[i].a = glm::vec3(m * glm::vec4(c.a, 1.0f));
        out[i].b = glm::vec3(m * glm::vec4(c.b, 1.0f));
        out[i].radius = c.radius;
        if (!finite(out[i].a) || !finite(out[i].b)) {
            return Error{ErrorCode::non_finite, name(i) + ": joint_matrices[" + std::to_string(c.joint) + "] is not finite"};
        }
    }
    return {};
}

glm::vec3 closest_point_on_axis(const PosedCapsule& c, const glm::vec3& p) {
    const glm::vec3 ab = c.b - c.a;
    const float len2 = glm::dot(ab, ab);
    if (!(len2 > 0.0f)) return c.a;
    return c.a + std::clamp(glm::dot(p - c.a, ab) / len2, 0.0f, 1.0f) * ab;
}

float signed_distance(const PosedCapsule& c, const glm::vec3& p) { return glm::length(p - closest_point_on_axis(c, p)) - c.radius; }

namespace {

// signed_distance's operations, in its order, on n points: the loop
// vectorises (three points' coordinates de-interleaved a vector at a time),
// and with this file's -ffp-contract=off every clone rounds as the scalar
// function does.
GREGFOLD_ISA_CLONES
void signed_distances_kernel(const PosedCapsule& c, const glm::vec3* p, std::size_t n, float* out) {
    const float ax = c.a.x, ay = c.a.y, az = c.a.z, r = c.radius;
    const float abx = c.b.x - ax, aby = c.b.y - ay, abz = c.b.z - az;
    const float len2 = abx * abx + aby * aby + abz * abz;
    if (!(len2 > 0.0f)) { // a sphere: closest_point_on_axis is a
        for (std::size_t i = 0; i < n; ++i) {
            const float dx = p[i].x - ax, dy = p[i].y - ay, dz = p[i].z - az;
            out[i] = std::sqrt(dx * dx + dy * dy + dz * dz) - r;
        }
        return;
    }
    for (std::size_t i = 0; i < n; ++i) {
        const float dx = p[i].x - ax, dy = p[i].y - ay, dz = p[i].z - az;
        float t = (dx * abx + dy * aby + dz * abz) / len2;
        t = t < 0.0f ? 0.0f : (1.0f < t ? 1.0f : t); // std::clamp's order
        const float ex = p[i].x - (ax + t * abx), ey = p[i].y - (ay + t * aby), ez = p[i].z - (az + t * abz);
        out[i] = std::sqrt(ex * ex + ey * ey + ez * ez) - r;
    }
}

} // namespace

void signed_distances(const PosedCapsule& c, std::span<const glm::vec3> points, std::span<float> out) {
    signed_distances_kernel(c, points.data(), std::min(points.size(), out.size()), out.data());
}

BodyDistance signed_distance(std::span<const PosedCapsule> body, const glm::vec3& p) {
    BodyDistance best;
    for (std::size_t i = 0; i < body.size(); ++i) {
        const float d = signed_distance(body[i], p);
        if (d < best.distance) best = {d, std::uint32_t(i)};
    }
    return best;
}

glm::vec3 push_out(std::span<const PosedCapsule> body, const glm::vec3& p, float clearance, std::span<const float> extra,
                   int sweeps) {
    glm::vec3 q = p;
    for (int s = 0; s < sweeps; ++s) {
        bool moved = false;
        for (std::size_t i = 0; i < body.size(); ++i) {
            const PosedCapsule& c = body[i];
            const glm::vec3 axis = closest_point_on_axis(c, q);
            const glm::vec3 out = q - axis;
            const float d = glm::length(out), hold = c.radius + clearance + (i < extra.size() ? extra[i] : 0.0f);
            if (d >= hold) continue;
            q = axis + hold * (d > 1e-12f * hold ? out / d : any_normal(c));
            moved = true;
        }
        if (!moved) break;
    }
    return q;
}

namespace {

constexpr std::size_t kPushBlock = 64;

// push_out's two sweeps on up to kPushBlock points held as coordinates
// (x, y, z), each capsule's test and move as a select over the block: the
// same operations in the same order, so the same bits with every clone
// (this file does not contract). A capsule none of the block's points is
// inside moves none of them, so its move is skipped; and a sweep that moves
// nothing leaves the next one nothing to move, so it ends the block as it
// ends push_out.
// The points' coordinates are split into x, y, z here and joined again at
// the end, in this cloned function (outside it they would be copied a float
// at a time, for baseline x86-64: a third of the push).
GREGFOLD_ISA_CLONES
void push_block(const PosedCapsule* body, std::size_t capsules, const glm::vec3* normals, float clearance, const float* margins,
                glm::vec3* points, std::size_t n) {
    float x[kPushBlock], y[kPushBlock], z[kPushBlock];
    for (std::size_t j = 0; j < n; ++j) x[j] = points[j].x, y[j] = points[j].y, z[j] = points[j].z;
    float holds[16][kPushBlock]; // per capsule: radius + clearance + margin, as push_out adds them
    for (std::size_t i = 0; i < capsules; ++i) {
        const float base = body[i].radius + clearance;
        for (std::size_t j = 0; j < n; ++j) holds[i][j] = base + (margins != nullptr ? margins[j * capsules + i] : 0.0f);
    }
    float cxs[kPushBlock], cys[kPushBlock], czs[kPushBlock], ds[kPushBlock];
    for (int sweep = 0; sweep < 2; ++sweep) {
        bool moved = false;
        for (std::size_t i = 0; i < capsules; ++i) {
            const PosedCapsule& c = body[i];
            const float ax = c.a.x, ay = c.a.y, az = c.a.z;
            const float abx = c.b.x - ax, aby = c.b.y - ay, abz = c.b.z - az;
            const float len2 = abx * abx + aby * aby + abz * abz;
            const bool segment = len2 > 0.0f;
            const float* hold_of = holds[i];
            int inside_any = 0;
            for (std::size_t j = 0; j < n; ++j) {
                const float dx = x[j] - ax, dy = y[j] - ay, dz = z[j] - az;
                float t = (dx * abx + dy * aby + dz * abz) / len2;
                t = t < 0.0f ? 0.0f : (1.0f < t ? 1.0f : t);
                const float cx = segment ? ax + t * abx : ax, cy = segment ? ay + t * aby : ay, cz = segment ? az + t * abz : az;
                const float ox = x[j] - cx, oy = y[j] - cy, oz = z[j] - cz;
                const float d = std::sqrt(ox * ox + oy * oy + oz * oz);
                cxs[j] = cx;
                cys[j] = cy;
                czs[j] = cz;
                ds[j] = d;
                inside_any |= !(d >= hold_of[j]) ? 1 : 0;
            }
            if (inside_any == 0) continue;
            moved = true;
            const float nx = normals[i].x, ny = normals[i].y, nz = normals[i].z;
            for (std::size_t j = 0; j < n; ++j) {
                const float cx = cxs[j], cy = cys[j], cz = czs[j], d = ds[j];
                const float ox = x[j] - cx, oy = y[j] - cy, oz = z[j] - cz;
                const float hold = hold_of[j];
                const bool along = d > 1e-12f * hold;
                const float ux = along ? ox / d : nx, uy = along ? oy / d : ny, uz = along ? oz / d : nz;
                const bool inside = !(d >= hold);
                x[j] = inside ? cx + hold * ux : x[j];
                y[j] = inside ? cy + hold * uy : y[j];
                z[j] = inside ? cz + hold * uz : z[j];
            }
        }
        if (!moved) break;
    }
    for (std::size_t j = 0; j < n; ++j) points[j] = glm::vec3(x[j], y[j], z[j]);
}

} // namespace

void push_out_points(std::span<const PosedCapsule> body, float clearance, std::span<const float> margins,
                     std::span<glm::vec3> points) {
    glm::vec3 normals[16];
    const std::size_t capsules = body.size();
    if (capsules == 0) return;
    if (capsules > 16) { // the block kernel keeps the capsules' normals on the stack
        for (std::size_t j = 0; j < points.size(); ++j) {
            points[j] = push_out(body, points[j], clearance, margins.empty() ? margins : margins.subspan(j * capsules, capsules));
        }
        return;
    }
    for (std::size_t i = 0; i < capsules; ++i) normals[i] = any_normal(body[i]);
    for (std::size_t first = 0; first < points.size(); first += kPushBlock) {
        const std::size_t n = std::min(kPushBlock, points.size() - first);
        push_block(body.data(), capsules, normals, clearance, margins.empty() ? nullptr : margins.data() + first * capsules,
                   points.data() + first, n);
    }
}

Result<SurfaceSampler> make_surface_sampler(std::size_t patch_count, int n) {
    Result<GridBasis> basis = make_grid_basis(n, n);
    if (!basis) return Error{basis.error().code, "make_surface_sampler: " + basis.error().message};
    SurfaceSampler s;
    s.basis = std::move(basis.value());
    s.positions.resize(patch_count * std::size_t(n) * std::size_t(n));
    s.normals.resize(s.positions.size());
    return s;
}

Result<Penetration> measure_penetration(SurfaceSampler& s, std::span<const Patch> patches, std::span<const PosedCapsule> body) {
    const std::size_t per_patch = std::size_t(s.basis.nu) * std::size_t(s.basis.nv);
    if (s.positions.size() != patches.size() * per_patch) {
        return Error{ErrorCode::invalid_argument, "measure_penetration: the sampler holds " + std::to_string(s.positions.size()) +
                                                      " samples, " + std::to_string(patches.size()) + " patches need " +
                                                      std::to_string(patches.size() * per_patch)};
    }
    if (Status ok = evaluate_grid(s.basis, patches, s.positions, s.normals); !ok) {
        return Error{ok.error().code, "measure_penetration: " + ok.error().message};
    }
    Penetration r;
    for (std::size_t i = 0; i < s.positions.size(); ++i) {
        bool inside = false;
        for (std::size_t c = 0; c < body.size(); ++c) {
            const double d = double(signed_distance(body[c], s.positions[i]));
            r.min_clearance = std::min(r.min_clearance, d);
            if (d >= 0.0) continue;
            inside = true;
            const double percent = -100.0 * d / double(body[c].radius);
            if (percent > r.worst_percent) {
                r.worst_percent = percent;
                r.worst_depth = -d;
                r.capsule = std::uint32_t(c);
                r.patch = std::uint32_t(i / per_patch);
            }
        }
        r.samples_inside += inside ? 1u : 0u;
    }
    return r;
}

Result<Penetration> measure_penetration(std::span<const Patch> patches, std::span<const PosedCapsule> body, int n) {
    Result<SurfaceSampler> s = make_surface_sampler(patches.size(), n);
    if (!s) return s.error();
    return measure_penetration(s.value(), patches, body);
}

} // namespace gregfold
