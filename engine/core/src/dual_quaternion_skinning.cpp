#include "gregfold/dual_quaternion_skinning.h"

#include <algorithm>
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

namespace {

// Points [first, last) of the patches as one run (a patch is 20 points, so
// the run need not stop at patches), kMoveBlock points at a time: a block of
// one class with that class's values held, else each point's class gathered
// into lanes, then move_points' operations in its
// order on every lane, in one function with no helpers so that each
// instruction-set clone vectorises the arithmetic (this file does not
// contract, so every clone gives the bits of the baseline and of
// move_points).
// With block_class (block_classes: per kMoveBlock points from point 0, their
// one class or kMixedBlock) the blocks are those, and a block of one class
// reads no point's class: the pass is bound by memory, and the classes were
// a quarter of the bytes it read (docs/fold.md#skinning-the-cage).
constexpr std::size_t kMoveBlock = 64;
constexpr std::uint32_t kMixedBlock = 0xffffffffu;

GREGFOLD_ISA_CLONES
void move_points_by_class(const float* __restrict rest, const std::uint32_t* __restrict point_class,
                          const std::uint32_t* __restrict block_class, const DualQuaternion* __restrict motion,
                          const glm::vec3* __restrict translation, float* __restrict out, std::size_t first, std::size_t last) {
    float qx[kMoveBlock], qy[kMoveBlock], qz[kMoveBlock], qw[kMoveBlock], tx[kMoveBlock], ty[kMoveBlock], tz[kMoveBlock];
    float px[kMoveBlock], py[kMoveBlock], pz[kMoveBlock];
    for (std::size_t block = first, next = first; block < last; block = next) {
        next = block_class != nullptr ? std::min(last, (block / kMoveBlock + 1) * kMoveBlock) : std::min(last, block + kMoveBlock);
        const std::size_t n = next - block;
        const float* r = rest + 3 * block;
        float* o = out + 3 * block;
        // Most blocks are of one class (a ring's runs of points are hundreds
        // long). An or of differences, not a chain of &&: it vectorises.
        std::uint32_t c0 = 0, differ = 0;
        if (block_class != nullptr) {
            c0 = block_class[block / kMoveBlock];
            differ = c0 == kMixedBlock ? 1u : 0u;
        } else {
            c0 = point_class[block];
            for (std::size_t l = 1; l < n; ++l) differ |= point_class[block + l] ^ c0;
        }
        if (differ == 0) { // the same operations with the class's values held, no gather
            const float sx = motion[c0].real.x, sy = motion[c0].real.y, sz = motion[c0].real.z, sw = motion[c0].real.w;
            const float ax = translation[c0].x, ay = translation[c0].y, az = translation[c0].z;
            // Read and written in place: the vectoriser splits the points'
            // coordinates with permutes in registers, no staging arrays.
            for (std::size_t l = 0; l < n; ++l) {
                const float vx = r[3 * l], vy = r[3 * l + 1], vz = r[3 * l + 2];
                const float ux = sy * vz - vy * sz, uy = sz * vx - vz * sx, uz = sx * vy - vx * sy;
                const float wx = sy * uz - uy * sz, wy = sz * ux - uz * sx, wz = sx * uy - ux * sy;
                o[3 * l] = (vx + (ux * sw + wx) * 2.0f) + ax;
                o[3 * l + 1] = (vy + (uy * sw + wy) * 2.0f) + ay;
                o[3 * l + 2] = (vz + (uz * sw + wz) * 2.0f) + az;
            }
            continue;
        }
        for (std::size_t l = 0; l < n; ++l) {
            const std::uint32_t c = point_class[block + l];
            qx[l] = motion[c].real.x, qy[l] = motion[c].real.y, qz[l] = motion[c].real.z, qw[l] = motion[c].real.w;
            tx[l] = translation[c].x, ty[l] = translation[c].y, tz[l] = translation[c].z;
            px[l] = r[3 * l], py[l] = r[3 * l + 1], pz[l] = r[3 * l + 2];
        }
        for (std::size_t l = n; l < kMoveBlock; ++l) qx[l] = qy[l] = qz[l] = qw[l] = tx[l] = ty[l] = tz[l] = px[l] = py[l] = pz[l] = 0.0f;
        for (std::size_t l = 0; l < kMoveBlock; ++l) { // every lane, so the loop has a fixed count (spare lanes unused)
            const float vx = px[l], vy = py[l], vz = pz[l];
            const float ux = qy[l] * vz - vy * qz[l], uy = qz[l] * vx - vz * qx[l], uz = qx[l] * vy - vx * qy[l];
            const float wx = qy[l] * uz - uy * qz[l], wy = qz[l] * ux - uz * qx[l], wz = qx[l] * uy - ux * qy[l];
            px[l] = (vx + (ux * qw[l] + wx) * 2.0f) + tx[l];
            py[l] = (vy + (uy * qw[l] + wy) * 2.0f) + ty[l];
            pz[l] = (vz + (uz * qw[l] + wz) * 2.0f) + tz[l];
        }
        for (std::size_t l = 0; l < n; ++l) o[3 * l] = px[l], o[3 * l + 1] = py[l], o[3 * l + 2] = pz[l];
    }
}

} // namespace

void skin_patches_by_class(const Patch* rest, const std::uint32_t* point_class, const DualQuaternion* motion,
                           const glm::vec3* translation, Patch* out, std::size_t first, std::size_t last, const std::uint32_t* block_class) {
    static_assert(sizeof(Patch) == sizeof(float) * 3 * kPatchPoints);
    move_points_by_class(&rest[0].points[0].x, point_class, block_class, motion, translation, &out[0].points[0].x, first * kPatchPoints,
                         last * kPatchPoints);
}

std::vector<std::uint32_t> block_classes(std::span<const std::uint32_t> point_class) {
    std::vector<std::uint32_t> out((point_class.size() + kMoveBlock - 1) / kMoveBlock);
    for (std::size_t b = 0; b < out.size(); ++b) {
        const std::size_t end = std::min(point_class.size(), (b + 1) * kMoveBlock);
        out[b] = point_class[b * kMoveBlock];
        for (std::size_t i = b * kMoveBlock; i < end; ++i) {
            if (point_class[i] != out[b]) out[b] = kMixedBlock;
        }
    }
    return out;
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
