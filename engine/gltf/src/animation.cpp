// Posing a skin: sampling animation channels and composing the skeleton
// into joint matrices (docs/gltf.md#sampling, docs/gltf.md#joint-matrices).
// Nothing here allocates once the scratch has the skeleton's size, except
// an error's message.
#include <algorithm>
#include <cmath>
#include <string>

#include <glm/glm.hpp>

#include "gregfold/gltf.h"
#include "scene.h"

namespace gregfold {
namespace {

// Shortest-path spherical interpolation of unit quaternions (x, y, z, w),
// docs/gltf.md#sampling, equation (slerp).
glm::vec4 slerp_shortest(const glm::vec4& a, glm::vec4 b, float u) {
    float d = glm::dot(a, b);
    if (d < 0.0f) { // q and -q are the same rotation: take the nearer one
        b = -b;
        d = -d;
    }
    if (d > 0.9995f) return glm::normalize(glm::mix(a, b, u)); // nearly equal: sin(theta) would lose all precision
    const float theta = std::acos(d), s = std::sin(theta);
    return (std::sin((1.0f - u) * theta) / s) * a + (std::sin(u * theta) / s) * b;
}

glm::vec4 unit_if_rotation(const GltfChannel& c, const glm::vec4& v) {
    if (c.path != GltfChannelPath::rotation) return v;
    const float len = glm::length(v);
    return len > 0.0f && std::isfinite(len) ? v / len : glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
}

void apply(const GltfChannel& c, const glm::vec4& v, GltfTrs& trs) {
    switch (c.path) {
    case GltfChannelPath::translation: trs.translation = glm::vec3(v); break;
    case GltfChannelPath::rotation: trs.rotation = glm::quat(v.w, v.x, v.y, v.z); break;
    case GltfChannelPath::scale: trs.scale = glm::vec3(v); break;
    }
}

Error misuse(const char* function, const std::string& what) { return Error{ErrorCode::invalid_argument, std::string(function) + ": " + what}; }

// Locals, then worlds (parents first), then joint matrices; clip may be null (rest).
Status pose(const char* function, const GltfSkinInfo& skin, const GltfAnimation* clip, double time, GltfPoseScratch& scratch,
            std::span<glm::mat4> joint_matrices) {
    const std::size_t n = skin.nodes.size(), joints = skin.joint_nodes.size();
    if (joint_matrices.size() != joints) {
        return misuse(function, std::to_string(joint_matrices.size()) + " joint matrices for a skin of " + std::to_string(joints) + " joints");
    }
    if (skin.inverse_bind.size() != joints) {
        return misuse(function, std::to_string(skin.inverse_bind.size()) + " inverse bind matrices for " + std::to_string(joints) + " joints");
    }
    if (scratch.local.size() != n || scratch.world.size() != n) {
        scratch.local.resize(n);
        scratch.world.resize(n);
    }
    for (std::size_t i = 0; i < n; ++i) scratch.local[i] = skin.nodes[i].rest;
    if (clip) {
        if (!std::isfinite(time)) return misuse(function, "the time is not finite");
        for (const GltfChannel& c : clip->channels) {
            if (c.node >= n) return misuse(function, "a channel of the clip targets skeleton node " + std::to_string(c.node) + " of " + std::to_string(n));
            apply(c, channel_value_at(c, time), scratch.local[c.node]);
        }
    }
    for (std::size_t i = 0; i < n; ++i) {
        const GltfSkeletonNode& node = skin.nodes[i];
        const glm::mat4 local = node.has_matrix ? node.local : gltf_detail::trs_matrix(scratch.local[i]);
        if (node.parent >= std::int32_t(i) || node.parent < -1) {
            return misuse(function, "skeleton node " + std::to_string(i) + " has parent " + std::to_string(node.parent) + ", not an earlier node");
        }
        scratch.world[i] = node.parent < 0 ? local : scratch.world[std::size_t(node.parent)] * local;
    }
    for (std::size_t j = 0; j < joints; ++j) {
        const std::uint32_t node = skin.joint_nodes[j];
        if (node >= n) return misuse(function, "joint " + std::to_string(j) + " is skeleton node " + std::to_string(node) + " of " + std::to_string(n));
        joint_matrices[j] = scratch.world[node] * skin.inverse_bind[j] * skin.world_to_mesh;
    }
    return {};
}

} // namespace

glm::vec4 channel_value_at(const GltfChannel& c, double time) {
    const std::size_t keys = c.times.size();
    const bool cubic = c.interpolation == GltfInterpolation::cubic_spline;
    const std::size_t per_key = cubic ? 3 : 1;
    if (keys == 0 || c.values.size() < per_key * keys) return glm::vec4(0.0f);
    const auto value = [&](std::size_t k) { return c.values[per_key * k + (cubic ? 1 : 0)]; };
    // Clamped at both ends (a NaN time gives the first key).
    if (!(time > double(c.times.front()))) return unit_if_rotation(c, value(0));
    if (time >= double(c.times.back())) return unit_if_rotation(c, value(keys - 1));
    const std::size_t k = std::size_t(std::upper_bound(c.times.begin(), c.times.end(), time, [](double t, float key) { return t < double(key); }) -
                                      c.times.begin()) - 1; // times[k] <= time < times[k + 1]
    const double t0 = double(c.times[k]), td = double(c.times[k + 1]) - t0;
    const float u = float((time - t0) / td);
    switch (c.interpolation) {
    case GltfInterpolation::step: return unit_if_rotation(c, value(k));
    case GltfInterpolation::linear:
        return c.path == GltfChannelPath::rotation ? slerp_shortest(value(k), value(k + 1), u) : glm::mix(value(k), value(k + 1), u);
    case GltfInterpolation::cubic_spline: break;
    }
    // Cubic Hermite with the out-tangent of key k and the in-tangent of key
    // k + 1, both scaled by the interval (docs/gltf.md#sampling, equation (hermite)).
    const float u2 = u * u, u3 = u2 * u, d = float(td);
    const glm::vec4 out_tangent = c.values[3 * k + 2], in_tangent = c.values[3 * (k + 1)];
    const glm::vec4 p = (2.0f * u3 - 3.0f * u2 + 1.0f) * value(k) + d * (u3 - 2.0f * u2 + u) * out_tangent +
                        (-2.0f * u3 + 3.0f * u2) * value(k + 1) + d * (u3 - u2) * in_tangent;
    return unit_if_rotation(c, p);
}

Status rest_joint_matrices(const GltfSkinInfo& skin, GltfPoseScratch& scratch, std::span<glm::mat4> joint_matrices) {
    return pose("rest_joint_matrices", skin, nullptr, 0.0, scratch, joint_matrices);
}

Status animated_joint_matrices(const GltfSkinInfo& skin, const GltfAnimation& clip, double time, GltfPoseScratch& scratch,
                               std::span<glm::mat4> joint_matrices) {
    return pose("animated_joint_matrices", skin, &clip, time, scratch, joint_matrices);
}

} // namespace gregfold
