#include "gregfold/body.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/geometric.hpp>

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
