#include "gregfold/dual_quaternion_skinning.h"

#include <cmath>
#include <cstring>
#include <string>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "isa_clones.h"
#include "skinning_detail.h"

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

namespace detail {
namespace {

// One patch's points, each by its own rotation (quaternion x, y, z, w) and
// translation, as glm's quaternion times vector (v + 2 (w uv + uuv), uv = q x
// v, uuv = q x uv) plus t: the same operations in the same order, a point a
// lane (this file does not contract, so every clone gives the same bits).
struct PatchMotion {
    float qx[kPatchPoints], qy[kPatchPoints], qz[kPatchPoints], qw[kPatchPoints];
    float tx[kPatchPoints], ty[kPatchPoints], tz[kPatchPoints];
    float px[kPatchPoints], py[kPatchPoints], pz[kPatchPoints];
};

GREGFOLD_ISA_CLONES
void move_points(PatchMotion& m) {
    for (int k = 0; k < kPatchPoints; ++k) {
        const float qx = m.qx[k], qy = m.qy[k], qz = m.qz[k], qw = m.qw[k];
        const float vx = m.px[k], vy = m.py[k], vz = m.pz[k];
        const float ux = qy * vz - vy * qz, uy = qz * vx - vz * qx, uz = qx * vy - vx * qy;
        const float wx = qy * uz - uy * qz, wy = qz * ux - uz * qx, wz = qx * uy - ux * qy;
        m.px[k] = (vx + (ux * qw + wx) * 2.0f) + m.tx[k];
        m.py[k] = (vy + (uy * qw + wy) * 2.0f) + m.ty[k];
        m.pz[k] = (vz + (uz * qw + wz) * 2.0f) + m.tz[k];
    }
}

} // namespace

void skin_patches_dual_quaternion(const Patch* rest, const PointSkin* skin, std::span<const DualQuaternion> joints, Patch* out,
                                  std::size_t first, std::size_t last) {
    // Runs of points with bitwise the same skin (a patch's row of points on
    // one ring, say) share one blend and its translation: the same
    // operations on the same inputs, so the same bits as blending each.
    DualQuaternion q;
    glm::vec3 t(0.0f);
    const PointSkin* previous = nullptr;
    PatchMotion m;
    for (std::size_t p = first; p < last; ++p) {
        for (int k = 0; k < kPatchPoints; ++k) {
            const std::size_t i = p * kPatchPoints + std::size_t(k);
            if (previous == nullptr || !same_skin(*previous, skin[i])) {
                q = blend(skin[i], joints);
                t = translation_of(q);
                previous = &skin[i];
            }
            m.qx[k] = q.real.x, m.qy[k] = q.real.y, m.qz[k] = q.real.z, m.qw[k] = q.real.w;
            m.tx[k] = t.x, m.ty[k] = t.y, m.tz[k] = t.z;
            const glm::vec3& r = rest[p].points[std::size_t(k)];
            m.px[k] = r.x, m.py[k] = r.y, m.pz[k] = r.z;
        }
        move_points(m);
        for (int k = 0; k < kPatchPoints; ++k) out[p].points[std::size_t(k)] = glm::vec3(m.px[k], m.py[k], m.pz[k]);
    }
}

void blend_skins(std::span<const PointSkin> skins, std::span<const DualQuaternion> joints, DualQuaternion* motion,
                 glm::vec3* translation) {
    for (std::size_t c = 0; c < skins.size(); ++c) {
        motion[c] = blend(skins[c], joints);
        translation[c] = translation_of(motion[c]);
    }
}

void skin_patches_by_class(const Patch* rest, const std::uint32_t* point_class, const DualQuaternion* motion,
                           const glm::vec3* translation, Patch* out, std::size_t first, std::size_t last) {
    PatchMotion m;
    for (std::size_t p = first; p < last; ++p) {
        for (int k = 0; k < kPatchPoints; ++k) {
            const std::uint32_t c = point_class[p * kPatchPoints + std::size_t(k)];
            const glm::quat& q = motion[c].real;
            m.qx[k] = q.x, m.qy[k] = q.y, m.qz[k] = q.z, m.qw[k] = q.w;
            m.tx[k] = translation[c].x, m.ty[k] = translation[c].y, m.tz[k] = translation[c].z;
            const glm::vec3& r = rest[p].points[std::size_t(k)];
            m.px[k] = r.x, m.py[k] = r.y, m.pz[k] = r.z;
        }
        move_points(m);
        for (int k = 0; k < kPatchPoints; ++k) out[p].points[std::size_t(k)] = glm::vec3(m.px[k], m.py[k], m.pz[k]);
    }
}

} // namespace detail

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
    detail::skin_patches_dual_quaternion(rest.data(), skin.data(), joints, out.data(), 0, rest.size());
    return {};
}

} // namespace gregfold
