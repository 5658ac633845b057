#include "gregfold/dual_quaternion_skinning.h"

#include <cmath>
#include <cstring>
#include <string>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

namespace gregfold {
namespace {

Error not_rigid(std::size_t joint, const std::string& why) {
    return Error{ErrorCode::invalid_argument, "to_dual_quaternions: joint_matrices[" + std::to_string(joint) + "] " + why +
                                                  " (dual-quaternion skinning needs a rotation and a translation)"};
}

Status check_rigid(const glm::mat4& m, std::size_t joint) {
    for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) {
            if (!std::isfinite(m[c][r])) {
                return Error{ErrorCode::non_finite, "to_dual_quaternions: joint_matrices[" + std::to_string(joint) +
                                                        "] has a non-finite entry"};
            }
        }
    }
    const glm::mat3 r(m);
    for (int i = 0; i < 3; ++i) {
        if (std::abs(glm::dot(r[i], r[i]) - 1.0f) > 1e-3f) return not_rigid(joint, "has a scaled column");
        if (std::abs(glm::dot(r[i], r[(i + 1) % 3])) > 1e-3f) return not_rigid(joint, "has non-orthogonal columns");
    }
    if (glm::dot(glm::cross(r[0], r[1]), r[2]) <= 0.0f) return not_rigid(joint, "mirrors (negative determinant)");
    if (std::abs(m[0][3]) > 1e-6f || std::abs(m[1][3]) > 1e-6f || std::abs(m[2][3]) > 1e-6f || std::abs(m[3][3] - 1.0f) > 1e-6f) {
        return not_rigid(joint, "is projective (last row not 0 0 0 1)");
    }
    return {};
}

} // namespace

Status to_dual_quaternions(std::span<const glm::mat4> joints, std::span<DualQuaternion> out, QuaternionSign sign) {
    if (out.size() != joints.size()) {
        return Error{ErrorCode::invalid_argument, "to_dual_quaternions: " + std::to_string(joints.size()) + " matrices, " +
                                                      std::to_string(out.size()) + " outputs"};
    }
    for (std::size_t j = 0; j < joints.size(); ++j) {
        if (Status s = check_rigid(joints[j], j); !s) return s;
    }
    for (std::size_t j = 0; j < joints.size(); ++j) {
        glm::quat real = glm::normalize(glm::quat_cast(glm::mat3(joints[j])));
        const float side = sign == QuaternionSign::near_previous ? glm::dot(real, out[j].real) : real.w;
        if (side < 0.0f) real = -real;
        const glm::vec3 t(joints[j][3]);
        out[j].real = real;
        out[j].dual = 0.5f * (glm::quat(0.0f, t.x, t.y, t.z) * real);
    }
    return {};
}

DualQuaternion blend(const PointSkin& skin, std::span<const DualQuaternion> joints) {
    int heaviest = -1;
    glm::quat real(0.0f, 0.0f, 0.0f, 0.0f), dual(0.0f, 0.0f, 0.0f, 0.0f);
    for (int k = 0; k < 4; ++k) {
        const float w = skin.weights[k];
        if (w == 0.0f) continue;
        if (heaviest < 0 || w > skin.weights[heaviest]) heaviest = k;
        real += w * joints[skin.joints[k]].real;
        dual += w * joints[skin.joints[k]].dual;
    }
    if (heaviest < 0) return DualQuaternion{};
    const float n = glm::length(real);
    // Opposite joints cancel (a half turn apart, equal weights): no blend exists.
    if (!(n > 1e-6f)) return joints[skin.joints[heaviest]];
    return DualQuaternion{real / n, dual / n};
}

glm::vec3 transform_direction(const DualQuaternion& q, const glm::vec3& d) { return q.real * d; }

namespace {

// t = 2 dual conj(real): its vector part (the blend's real and dual need
// not be exactly orthogonal, so the scalar part is dropped).
glm::vec3 translation_of(const DualQuaternion& q) {
    const glm::vec3 r(q.real.x, q.real.y, q.real.z), d(q.dual.x, q.dual.y, q.dual.z);
    return 2.0f * (q.real.w * d - q.dual.w * r + glm::cross(r, d));
}

bool same_skin(const PointSkin& a, const PointSkin& b) { return std::memcmp(&a, &b, sizeof(PointSkin)) == 0; }

} // namespace

glm::vec3 transform_point(const DualQuaternion& q, const glm::vec3& p) { return q.real * p + translation_of(q); }

Status skin_points_dual_quaternion(std::span<const Patch> rest, std::span<const PointSkin> skin,
                                   std::span<const DualQuaternion> joints, std::span<Patch> out) {
    if (rest.size() != out.size() || skin.size() != rest.size() * kPatchPoints) {
        return Error{ErrorCode::invalid_argument, "skin_points_dual_quaternion: " + std::to_string(rest.size()) +
                                                      " rest patches, " + std::to_string(out.size()) + " out, " +
                                                      std::to_string(skin.size()) + " point skins (20 a patch needed)"};
    }
    for (std::size_t i = 0; i < skin.size(); ++i) {
        for (int k = 0; k < 4; ++k) {
            if (skin[i].weights[k] != 0.0f && skin[i].joints[k] >= joints.size()) {
                return Error{ErrorCode::invalid_argument, "skin_points_dual_quaternion: point " + std::to_string(i) + " names joint " +
                                                              std::to_string(skin[i].joints[k]) + " of " +
                                                              std::to_string(joints.size())};
            }
        }
    }
    // Runs of points with bitwise the same skin (a patch's row of points on
    // one ring, say) share one blend and its translation: the same
    // operations on the same inputs, so the same bits as blending each.
    DualQuaternion q;
    glm::vec3 t(0.0f);
    const PointSkin* last = nullptr;
    for (std::size_t p = 0; p < rest.size(); ++p) {
        for (int k = 0; k < kPatchPoints; ++k) {
            const std::size_t i = p * kPatchPoints + std::size_t(k);
            if (last == nullptr || !same_skin(*last, skin[i])) {
                q = blend(skin[i], joints);
                t = translation_of(q);
                last = &skin[i];
            }
            out[p].points[std::size_t(k)] = q.real * rest[p].points[std::size_t(k)] + t;
        }
    }
    return {};
}

} // namespace gregfold
