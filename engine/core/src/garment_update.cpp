// update_garment: one frame of the garment runtime (docs/fold.md#garment-runtime).
// Everything here runs on buffers make_garment sized: no allocation unless
// an error message is built.
#include "gregfold/garment.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <numbers>
#include <string>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

#include "garment_area.h"
#include "connect_kernels.h"
#include "garment_chunks.h"
#include "garment_surface.h"
#include "isa_clones.h"
#include "skinning_detail.h"

namespace gregfold {
namespace {

Error bad(ErrorCode code, const std::string& what) { return Error{code, "update_garment: " + what}; }

using detail::chunk_begin;

// fn(first, last) for every chunk of n items of `grain` (garment_chunks.h),
// on the host's threads when the plan has them.
template <class Fn>
void for_chunks(const Garment& g, std::size_t n, std::size_t grain, Fn&& fn) {
    const std::size_t chunks = detail::chunk_count(n, grain, detail::kGarmentMaxChunks);
    auto task = [&](std::size_t c) { fn(c, chunk_begin(n, chunks, c), chunk_begin(n, chunks, c + 1)); };
    detail::run_chunks(g.plan.parallel_for, chunks, task);
}

glm::vec3& at(PatchNetwork& n, const PointRef& r) { return n.patches[r.patch].points[r.point]; }

bool finite(const glm::mat4& m) {
    for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) {
            if (!std::isfinite(m[c][r])) return false;
        }
    }
    return true;
}

// The first thing that names a joint past the matrices, for the message.
std::string joint_past(const Garment& g, std::size_t given) {
    for (std::size_t i = 0; i < g.body.capsules.size(); ++i) {
        if (g.body.capsules[i].joint >= given) {
            return "capsule " + std::to_string(i) + " names joint " + std::to_string(g.body.capsules[i].joint);
        }
    }
    for (std::size_t i = 0; i < g.seams.size(); ++i) {
        const JointAngleDriver& d = g.seams[i].driver;
        if (d.joint >= given || d.reference_joint >= given) {
            return "seam " + std::to_string(i) + "'s driver names joint " + std::to_string(std::max(d.joint, d.reference_joint));
        }
    }
    for (std::size_t i = 0; i < g.skin.size(); ++i) {
        for (int k = 0; k < 4; ++k) {
            if (g.skin[i].weights[k] != 0.0f && g.skin[i].joints[k] >= given) {
                return "control point " + std::to_string(i % kPatchPoints) + " of patch " + std::to_string(i / kPatchPoints) +
                       " names joint " + std::to_string(g.skin[i].joints[k]);
            }
        }
    }
    return "joint " + std::to_string(g.joint_count - 1) + " is named";
}

Status check_input(const Garment& g, std::span<const glm::mat4> joints, const GarmentUpdateOptions& o) {
    if (joints.size() < g.joint_count) {
        return bad(ErrorCode::invalid_argument, joint_past(g, joints.size()) + ", past the " + std::to_string(joints.size()) +
                                                    " joint matrices given");
    }
    for (std::size_t j = 0; j < g.joint_count; ++j) {
        if (!finite(joints[j])) return bad(ErrorCode::non_finite, "joint_matrices[" + std::to_string(j) + "] has a non-finite entry");
    }
    if (!o.drive_override.empty() && o.drive_override.size() != g.seams.size()) {
        return bad(ErrorCode::invalid_argument, std::to_string(o.drive_override.size()) + " drive overrides for " +
                                                    std::to_string(g.seams.size()) + " seams");
    }
    for (std::size_t i = 0; i < o.drive_override.size(); ++i) {
        if (!std::isfinite(o.drive_override[i])) {
            return bad(ErrorCode::non_finite, "drive_override[" + std::to_string(i) + "] is not finite");
        }
    }
    if (o.g1_samples < 0 || o.g1_samples == 1) return bad(ErrorCode::invalid_argument, "g1_samples must be 0 or at least 2");
    if (!o.upload.empty() && o.upload.size() != g.network.patches.size()) {
        return bad(ErrorCode::invalid_argument, "an upload of " + std::to_string(o.upload.size()) + " patches for a network of " +
                                                    std::to_string(g.network.patches.size()));
    }
    return {};
}

void push_each(Garment& g, PatchNetwork& net, bool with_margins, const glm::vec3* positions = nullptr);
void slide_directions(Garment& g, std::span<const glm::mat4> joints, std::size_t first, std::size_t end);

// The direction d carried by one control point's skin (unit).
glm::vec3 skinned_direction(const Garment& g, const PointSkin& s, std::span<const glm::mat4> joints, const glm::vec3& d) {
    glm::vec3 r(0.0f);
    if (g.skin_method == SkinMethod::dual_quaternion) {
        r = transform_direction(blend(s, g.joint_motions), d);
    } else {
        float total = 0.0f;
        for (int k = 0; k < 4; ++k) {
            if (s.weights[k] == 0.0f) continue;
            r += s.weights[k] * (glm::mat3(joints[s.joints[k]]) * d);
            total += s.weights[k];
        }
        if (!(total > 0.0f)) r = d;
    }
    const float l = glm::length(r);
    return l > 0.0f ? r / l : d;
}

// group_position of the groups first copied in patches [lo, hi) of net,
// read while those patches are at hand (for push_each).
// A group's first copy is its lowest slot in its first patch (group_slot,
// made once: a byte a group, where walking the patch's slot_group read 13
// times the bytes, and these passes are bound by memory).
void read_group_positions(Garment& g, const PatchNetwork& net, std::size_t lo, std::size_t hi) {
    const std::uint8_t* __restrict slot = g.group_slot.data();
    const std::uint32_t* __restrict first = g.patch_groups.data();
    glm::vec3* __restrict out = g.group_position.data();
    for (std::size_t p = lo; p < hi; ++p) {
        const glm::vec3* points = net.patches[p].points.data();
        for (std::uint32_t m = first[p]; m < first[p + 1]; ++m) out[m] = points[slot[m]];
    }
}

// 1. Skin (and, with a body, push the skinned cage out of it: the fold is
// made on cloth that lies outside the body, in its frame).
Status skin_cage(Garment& g, std::span<const glm::mat4> joints) {
    if (g.skin_method == SkinMethod::dual_quaternion) {
        const Status ok = to_dual_quaternions(joints.first(g.joint_count), g.joint_motions, QuaternionSign::near_previous);
        if (!ok) return bad(ok.error().code, ok.error().message);
        // Each distinct skin blended once (a ring's points share theirs).
        detail::blend_skins(g.skin_classes, g.joint_motions, g.class_motion.data(), g.class_translation.data());
    }
    // make_garment checked the skin against joint_count, check_input the
    // matrices' count: the unchecked loops, a chunk of patches each.
    for_chunks(g, g.rest.patches.size(), detail::kGarmentPatchGrain, [&](std::size_t, std::size_t lo, std::size_t hi) {
        if (g.skin_method == SkinMethod::dual_quaternion) {
            detail::skin_patches_by_class(g.rest.patches.data(), g.point_class.data(), g.class_motion.data(), g.class_translation.data(),
                                          g.folded.patches.data(), lo, hi, g.block_class.data());
        } else {
            detail::skin_patches_linear(g.rest.patches.data(), g.skin.data(), joints.data(), g.folded.patches.data(), lo, hi);
        }
        if (!g.patch_groups.empty()) read_group_positions(g, g.folded, lo, hi);
    });
    if (!g.posed_body.empty()) push_each(g, g.folded, false, g.patch_groups.empty() ? nullptr : g.group_position.data());
    for_chunks(g, g.area.slide_groups.size(), detail::kGarmentGroupGrain,
               [&](std::size_t, std::size_t lo, std::size_t hi) { slide_directions(g, joints, lo, hi); });
    return {};
}

constexpr std::size_t kDirectionBlock = 64;

// Slide directions [first, last) with dual quaternions: each group's class
// rotation (blended once per distinct skin in skin_cage) applied to its rest
// direction as transform_direction does (glm's quaternion times vector:
// v + 2 (w uv + uuv), uv = q x v, uuv = q x uv), then divided by its length
// as glm::length gives it ((x x + y y) + z z, then the root), the rest
// direction where that is 0: skinned_direction's operations in its order,
// gathered into lanes a block at a time, in one function with no helpers so
// each instruction-set clone vectorises the arithmetic (this file does not
// contract: the same bits in every clone).
GREGFOLD_ISA_CLONES
void rotate_slide_directions(const std::uint32_t* __restrict slide_class, const DualQuaternion* __restrict motion,
                             const glm::vec3* __restrict rest, glm::vec3* __restrict out, std::size_t first, std::size_t last) {
    float qx[kDirectionBlock], qy[kDirectionBlock], qz[kDirectionBlock], qw[kDirectionBlock];
    float dx[kDirectionBlock], dy[kDirectionBlock], dz[kDirectionBlock];
    for (std::size_t block = first; block < last; block += kDirectionBlock) {
        const std::size_t n = std::min(kDirectionBlock, last - block);
        // Most blocks are of one class (as in skin_patches_by_class): its
        // rotation held, no gather (an or of differences: it vectorises).
        const std::uint32_t c0 = slide_class[block];
        std::uint32_t differ = 0;
        for (std::size_t l = 1; l < n; ++l) differ |= slide_class[block + l] ^ c0;
        if (differ == 0) {
            const glm::quat& q = motion[c0].real;
            const float sx = q.x, sy = q.y, sz = q.z, sw = q.w;
            for (std::size_t l = 0; l < n; ++l) {
                const float vx = rest[block + l].x, vy = rest[block + l].y, vz = rest[block + l].z;
                const float ux = sy * vz - vy * sz, uy = sz * vx - vz * sx, uz = sx * vy - vx * sy;
                const float wx = sy * uz - uy * sz, wy = sz * ux - uz * sx, wz = sx * uy - ux * sy;
                const float rx = vx + (ux * sw + wx) * 2.0f, ry = vy + (uy * sw + wy) * 2.0f, rz = vz + (uz * sw + wz) * 2.0f;
                const float length = std::sqrt((rx * rx + ry * ry) + rz * rz);
                const bool some = length > 0.0f;
                const float safe = some ? length : 1.0f;
                out[block + l] = glm::vec3(some ? rx / safe : vx, some ? ry / safe : vy, some ? rz / safe : vz);
            }
            continue;
        }
        for (std::size_t l = 0; l < n; ++l) {
            const glm::quat& q = motion[slide_class[block + l]].real;
            qx[l] = q.x, qy[l] = q.y, qz[l] = q.z, qw[l] = q.w;
            dx[l] = rest[block + l].x, dy[l] = rest[block + l].y, dz[l] = rest[block + l].z;
        }
        for (std::size_t l = n; l < kDirectionBlock; ++l) qx[l] = qy[l] = qz[l] = qw[l] = dx[l] = dy[l] = dz[l] = 0.0f;
        for (std::size_t l = 0; l < kDirectionBlock; ++l) { // every lane: a fixed count (spare lanes unused)
            const float vx = dx[l], vy = dy[l], vz = dz[l];
            const float ux = qy[l] * vz - vy * qz[l], uy = qz[l] * vx - vz * qx[l], uz = qx[l] * vy - vx * qy[l];
            const float wx = qy[l] * uz - uy * qz[l], wy = qz[l] * ux - uz * qx[l], wz = qx[l] * uy - ux * qy[l];
            const float rx = vx + (ux * qw[l] + wx) * 2.0f, ry = vy + (uy * qw[l] + wy) * 2.0f, rz = vz + (uz * qw[l] + wz) * 2.0f;
            const float length = std::sqrt((rx * rx + ry * ry) + rz * rz);
            const bool some = length > 0.0f;
            const float safe = some ? length : 1.0f;
            dx[l] = some ? rx / safe : vx;
            dy[l] = some ? ry / safe : vy;
            dz[l] = some ? rz / safe : vz;
        }
        for (std::size_t l = 0; l < n; ++l) out[block + l] = glm::vec3(dx[l], dy[l], dz[l]);
    }
}

// The area step's slide directions [first, last). With dual quaternions
// each distinct skin was blended once (skin_cage): the same operations on
// the same inputs as blending each group's.
void slide_directions(Garment& g, std::span<const glm::mat4> joints, std::size_t first, std::size_t end) {
    if (g.skin_method == SkinMethod::dual_quaternion) {
        rotate_slide_directions(g.slide_class.data(), g.class_motion.data(), g.area.slide_rest.data(), g.slide_direction.data(), first, end);
    } else {
        for (std::size_t i = first; i < end; ++i) {
            const PointRef& r = g.groups.refs[g.groups.start[g.area.slide_groups[i]]];
            g.slide_direction[i] = skinned_direction(g, g.skin[std::size_t(r.patch) * kPatchPoints + r.point], joints, g.area.slide_rest[i]);
        }
    }
    // (slide-ramp): the fade-in of docs/fold.md#area-hold, only with a reach.
    if (g.area.slide_weight.empty()) return;
    for (std::size_t i = first; i < end; ++i) g.slide_direction[i] *= g.area.slide_weight[i];
}

// 2. Each seam folded at its drive (docs/fold.md#fold-drivers).
Status fold_seams(Garment& g, std::span<const glm::mat4> joints, const GarmentUpdateOptions& o) {
    for (std::size_t i = 0; i < g.seams.size(); ++i) {
        double drive = 0.0;
        if (!o.drive_override.empty()) {
            drive = o.drive_override[i];
        } else {
            Result<double> d = drive_from_pose(g.seams[i].driver, joints);
            if (!d) return bad(d.error().code, "seam " + std::to_string(i) + ": " + d.error().message);
            drive = d.value();
        }
        g.drives[i] = std::clamp(drive, 0.0, 1.0);
        g.fold_amounts[i] = double(g.seams[i].fold.max_fold) * g.drives[i];
        if (Status s = apply_fold(g.folded, g.seams[i].fold, g.drives[i]); !s) {
            return bad(s.error().code, "seam " + std::to_string(i) + ": " + s.error().message);
        }
    }
    return {};
}

std::span<const float> margins_of(const Garment& g, std::uint32_t group) {
    const std::size_t k = g.posed_body.size();
    return std::span<const float>(g.margins).subspan(std::size_t(group) * k, k);
}

void move_group(Garment& g, PatchNetwork& net, std::uint32_t group, const glm::vec3& step) {
    for (std::uint32_t k = g.groups.start[group]; k < g.groups.start[group + 1]; ++k) at(net, g.groups.refs[k]) += step;
}

constexpr std::size_t kEachBlock = 256, kEachCapsules = 16;

// a == b (glm's exact comparison), its three compares in one test: the
// same answer, one branch, in the push loops that skip unmoved points.
inline bool unmoved(const glm::vec3& a, const glm::vec3& b) {
    return (int(a.x == b.x) & int(a.y == b.y) & int(a.z == b.z)) != 0;
}

// Whether push_out would move each of n points (flags[j] 1 where it
// would), and whether any: a point at least its hold from every capsule's
// axis where it starts is left there by push_out's first sweep, which then
// ends it. push_block's distance and hold (radius + clearance, then the
// margin), the same operations in its order: the same answer for every
// point. holds: scratch. Cloned and without helpers, so that it
// vectorises over the packed points (only about 60 of 50,300 groups move).
GREGFOLD_ISA_CLONES
bool points_to_move(const PosedCapsule* body, std::size_t capsules, float clearance, const float* __restrict margins,
                    const glm::vec3* __restrict points, std::size_t n, float* __restrict holds, std::int32_t* __restrict flags) {
    for (std::size_t j = 0; j < n; ++j) flags[j] = 0;
    for (std::size_t i = 0; i < capsules; ++i) {
        const PosedCapsule& c = body[i];
        const float base = c.radius + clearance;
        if (margins != nullptr && capsules == 2) { // an arm and a shoulder: a fixed stride, which vectorises
            for (std::size_t j = 0; j < n; ++j) holds[j] = base + margins[j * 2 + i];
        } else if (margins != nullptr) {
            for (std::size_t j = 0; j < n; ++j) holds[j] = base + margins[j * capsules + i];
        } else {
            for (std::size_t j = 0; j < n; ++j) holds[j] = base + 0.0f; // push_out's sum with no margin
        }
        const float ax = c.a.x, ay = c.a.y, az = c.a.z;
        const float abx = c.b.x - ax, aby = c.b.y - ay, abz = c.b.z - az;
        const float len2 = abx * abx + aby * aby + abz * abz;
        const bool segment = len2 > 0.0f;
        for (std::size_t j = 0; j < n; ++j) {
            const float px = points[j].x, py = points[j].y, pz = points[j].z;
            const float dx = px - ax, dy = py - ay, dz = pz - az;
            float t = (dx * abx + dy * aby + dz * abz) / len2;
            t = t < 0.0f ? 0.0f : (1.0f < t ? 1.0f : t);
            const float cx = segment ? ax + t * abx : ax, cy = segment ? ay + t * aby : ay, cz = segment ? az + t * abz : az;
            const float ox = px - cx, oy = py - cy, oz = pz - cz;
            const float d = std::sqrt(ox * ox + oy * oy + oz * oz);
            flags[j] |= !(d >= holds[j]) ? 1 : 0;
        }
    }
    std::int32_t any = 0;
    for (std::size_t j = 0; j < n; ++j) any |= flags[j];
    return any != 0;
}

// Groups [block, block + n) of push_each, their points at `before`: those
// points_to_move finds are gathered with their margins, pushed
// (push_out_points: each point's push is its own, so the same bits as
// pushing the whole block) and written to every copy where they moved.
void push_each_block(Garment& g, PatchNetwork& net, bool with_margins, const glm::vec3* before, std::size_t block, std::size_t n) {
    const std::size_t k = g.posed_body.size();
    float holds[kEachBlock], held[kEachBlock * kEachCapsules];
    std::int32_t flags[kEachBlock];
    std::uint32_t moving[kEachBlock];
    glm::vec3 after[kEachBlock];
    const float* margins = with_margins ? g.margins.data() + block * k : nullptr;
    if (!points_to_move(g.posed_body.data(), k, g.body.clearance, margins, before, n, holds, flags)) return;
    std::size_t count = 0;
    for (std::size_t j = 0; j < n; ++j) {
        if (flags[j] == 0) continue;
        moving[count] = std::uint32_t(j);
        after[count] = before[j];
        if (margins != nullptr) std::copy_n(margins + j * k, k, held + count * k);
        ++count;
    }
    push_out_points(g.posed_body, g.body.clearance, margins != nullptr ? std::span<const float>(held, count * k) : std::span<const float>(),
                    std::span(after, count));
    for (std::size_t m = 0; m < count; ++m) {
        const std::size_t j = moving[m];
        if (unmoved(after[m], before[j])) continue;
        const std::uint32_t group = std::uint32_t(block + j);
        for (std::uint32_t i = g.groups.start[group]; i < g.groups.start[group + 1]; ++i) at(net, g.groups.refs[i]) = after[m];
    }
}

// Each group on its own out of the body by the clearance (plus its margin),
// every copy set alike.
// positions: each group's point (its first copy), else read from net.
void push_each(Garment& g, PatchNetwork& net, bool with_margins, const glm::vec3* positions) {
    const std::size_t k = g.posed_body.size();
    for_chunks(g, g.groups.size(), detail::kGarmentGroupGrain, [&](std::size_t, std::size_t lo, std::size_t hi) {
        glm::vec3 gathered[kEachBlock], after[kEachBlock];
        for (std::size_t block = lo; block < hi; block += kEachBlock) { // groups own disjoint points
            const std::size_t n = std::min(kEachBlock, hi - block);
            const glm::vec3* before = positions != nullptr ? positions + block : gathered;
            if (positions == nullptr) {
                for (std::size_t j = 0; j < n; ++j) gathered[j] = at(net, g.groups.refs[g.groups.start[block + j]]);
            }
            if (k <= kEachCapsules) {
                push_each_block(g, net, with_margins, before, block, n);
                continue;
            }
            std::copy_n(before, n, after); // more capsules than the block's margins hold: the whole block pushed
            const std::span<const float> margins =
                with_margins ? std::span<const float>(g.margins).subspan(block * k, n * k) : std::span<const float>();
            push_out_points(g.posed_body, g.body.clearance, margins, std::span(after, n));
            for (std::size_t j = 0; j < n; ++j) {
                if (unmoved(after[j], before[j])) continue;
                for (std::uint32_t i = g.groups.start[block + j]; i < g.groups.start[block + j + 1]; ++i) at(net, g.groups.refs[i]) = after[j];
            }
        }
    });
}

// Lane blocks (detail::kPackedAreaLanes patches) an area chunk at least: a
// region trial's 300 held patches are 19 blocks, 4 chunks of 4 or 5, which
// two threads share 10:9 (chunks of 128 patches went 11:8) with no block
// padded but the last.
constexpr std::size_t kAreaGrainBlocks = 5;

// out[i]: the area of patches[i], in chunks of whole lane blocks.
void measure_areas(Garment& g, std::span<const std::uint32_t> patches, double* out) {
    const detail::PackedAreaRule& rule = detail::packed_area_rule();
    constexpr std::size_t lanes = detail::kPackedAreaLanes;
    for_chunks(g, (patches.size() + lanes - 1) / lanes, kAreaGrainBlocks, [&](std::size_t, std::size_t lo, std::size_t hi) {
        const std::size_t first = lo * lanes, last = std::min(patches.size(), hi * lanes);
        detail::packed_patch_areas(g.network.patches.data(), patches.data() + first, last - first, rule, out + first);
    });
}

// start plus the areas of `patches` (into g.patch_areas, a chunk each),
// added in order: the bits of adding them one after another.
double sum_of_areas(Garment& g, double start, std::span<const std::uint32_t> patches) {
    measure_areas(g, patches, g.patch_areas.data());
    double area = start;
    for (std::size_t i = 0; i < patches.size(); ++i) area += g.patch_areas[i];
    return area;
}

// The region trial's loops run in chunks through the host's threads (a
// region is a few hundred patches, 400 on the 10,000-patch sleeve, so its
// chunks are smaller than the whole garment's); each chunk writes points no
// other touches, so the bits are those of one thread.
constexpr std::size_t kRegionPatchGrain = 128, kRegionGroupGrain = 576, kRegionVertexGrain = 128, kRegionEdgeGrain = 192;
// Held patches a chunk of their sampling before the area step (a patch's
// bound is about 0.1 us, its samples, where taken, about 1 us).
constexpr std::size_t kHeldSampleGrain = 64;

// As push_each, on the trial region's groups [lo, hi) and their copies in
// it, a block at a time: those points_to_move finds are pushed
// (push_out_points: push_out's bits), as push_each_block pushes them.
void push_region_groups(Garment& g, std::size_t lo, std::size_t hi) {
    const TrialRegion& r = g.region;
    const std::size_t k = g.posed_body.size();
    auto write = [&](std::size_t i, const glm::vec3& p) {
        for (std::uint32_t c = r.ref_start[i]; c < r.ref_start[i + 1]; ++c) at(g.network, r.refs[c]) = p;
    };
    if (k > kEachCapsules) { // more capsules than a block's margins hold: one group at a time
        for (std::size_t i = lo; i < hi; ++i) {
            const glm::vec3 before = at(g.network, r.refs[r.ref_start[i]]);
            glm::vec3 after = before;
            push_out_points(g.posed_body, g.body.clearance, margins_of(g, r.groups[i]), std::span(&after, 1));
            if (!unmoved(after, before)) write(i, after);
        }
        return;
    }
    glm::vec3 before[kEachBlock], after[kEachBlock];
    float margins[kEachBlock * kEachCapsules], held[kEachBlock * kEachCapsules], holds[kEachBlock];
    std::int32_t flags[kEachBlock];
    std::uint32_t moving[kEachBlock];
    for (std::size_t block = lo; block < hi; block += kEachBlock) {
        const std::size_t n = std::min(kEachBlock, hi - block);
        for (std::size_t j = 0; j < n; ++j) {
            before[j] = at(g.network, r.refs[r.ref_start[block + j]]);
            std::copy_n(g.margins.data() + std::size_t(r.groups[block + j]) * k, k, margins + j * k);
        }
        // As push_each_block: only the few points push_out may move are pushed.
        if (!points_to_move(g.posed_body.data(), k, g.body.clearance, margins, before, n, holds, flags)) continue;
        std::size_t count = 0;
        for (std::size_t j = 0; j < n; ++j) {
            if (flags[j] == 0) continue;
            moving[count] = std::uint32_t(j);
            after[count] = before[j];
            std::copy_n(margins + j * k, k, held + count * k);
            ++count;
        }
        push_out_points(g.posed_body, g.body.clearance, std::span<const float>(held, count * k), std::span(after, count));
        for (std::size_t m = 0; m < count; ++m) {
            if (!unmoved(after[m], before[moving[m]])) write(block + moving[m], after[m]);
        }
    }
}

// The region's groups in chunks (groups own disjoint points).
void push_region(Garment& g) {
    for_chunks(g, g.region.groups.size(), kRegionGroupGrain, [&](std::size_t, std::size_t lo, std::size_t hi) { push_region_groups(g, lo, hi); });
}

constexpr std::size_t kClusterBlock = 64;

// Clusters [first, first + n)'s largest steps (n <= kClusterBlock) into
// cluster_move: every group's point pushed at once (push_out_points:
// push_out's bits with its margins), the steps compared in the cluster's
// order as push_out_of_body compares them one at a time. Only where no
// group is in two clusters (clusters_apart): no cluster's move then
// changes another's points.
void cluster_steps(Garment& g, const glm::vec3* positions, std::size_t first, std::size_t n) {
    const std::size_t k = g.posed_body.size();
    glm::vec3 before[3 * kClusterBlock], after[3 * kClusterBlock];
    float held[3 * kClusterBlock * kEachCapsules];
    for (std::size_t i = 0; i < 3 * n; ++i) {
        const std::uint32_t m = g.constraint.clusters[first + i / 3].groups[i % 3];
        before[i] = after[i] = positions != nullptr ? positions[m] : at(g.network, g.groups.refs[g.groups.start[m]]);
        std::copy_n(g.margins.data() + std::size_t(m) * k, k, held + i * k);
    }
    push_out_points(g.posed_body, g.body.clearance, std::span<const float>(held, 3 * n * k), std::span(after, 3 * n));
    for (std::size_t c = 0; c < n; ++c) {
        glm::vec3 largest(0.0f);
        for (std::size_t i = 3 * c; i < 3 * c + 3; ++i) {
            const glm::vec3 step = after[i] - before[i];
            if (glm::dot(step, step) > glm::dot(largest, largest)) largest = step;
        }
        g.cluster_move[first + c] = largest;
    }
}

// 3. The body constraint after the fold (docs/fold.md#body-constraint):
// each fold cluster (V, A, B) moves as one by the largest push any of its
// points needs, the seam's edge points follow, then every group is pushed
// on its own (a no-op for the clusters unless their normals differ).
// With `positions` (a whole trial's group_position) each group's point is
// read from there and kept up to date with its copies' moves.
void push_out_of_body(Garment& g, bool whole = true) {
    if (g.posed_body.empty()) return;
    const BodyConstraintPlan& plan = g.constraint;
    glm::vec3* positions = whole && !g.patch_groups.empty() ? g.group_position.data() : nullptr;
    auto move = [&](std::uint32_t m, const glm::vec3& step) {
        move_group(g, g.network, m, step);
        if (positions != nullptr) positions[m] += step; // as its first copy moved
    };
    const bool at_once = g.clusters_apart && g.posed_body.size() <= kEachCapsules;
    for (std::size_t c = 0; c < plan.clusters.size(); ++c) {
        if (at_once && c % kClusterBlock == 0) cluster_steps(g, positions, c, std::min(kClusterBlock, plan.clusters.size() - c));
        glm::vec3 largest = at_once ? glm::vec3(g.cluster_move[c]) : glm::vec3(0.0f);
        for (std::size_t i = 0; !at_once && i < 3; ++i) {
            const std::uint32_t m = plan.clusters[c].groups[i];
            const glm::vec3 p = positions != nullptr ? positions[m] : at(g.network, g.groups.refs[g.groups.start[m]]);
            const glm::vec3 step = push_out(g.posed_body, p, g.body.clearance, margins_of(g, m)) - p;
            if (glm::dot(step, step) > glm::dot(largest, largest)) largest = step;
        }
        g.cluster_move[c] = largest;
        if (largest == glm::vec3(0.0f)) continue;
        for (std::uint32_t m : plan.clusters[c].groups) move(m, largest);
    }
    for (const BodyConstraintPlan::Follower& f : plan.followers) {
        const glm::vec3 step = (1.0f - f.t) * g.cluster_move[f.from] + f.t * g.cluster_move[f.to];
        if (step != glm::vec3(0.0f)) move(f.group, step);
    }
    if (whole) {
        push_each(g, g.network, true, positions);
        return;
    }
    push_region(g);
}

// connect_all for a whole trial. With a body, the surface check that ends
// every area step refuses a patch with a non-finite point (surface_bounds
// reads all 20), and connect_g1 an edge the kernels cannot take, so
// connect_all's own pass over the 2.4 MB of points of the 10,000-patch
// sleeve for one (about 0.07 ms a trial) is left out; a point
// that the connection overwrites is then no error (docs/fold.md#garment-runtime).
Result<ConnectReport> connect_trial(Garment& g) {
    if (g.posed_body.empty()) return connect_all(g.network, g.plan);
    return detail::connect_all_unchecked_points(g.network, g.plan);
}

// The twins [first, last) of area.twin_point, which connect_all never
// writes, moved by the slide as the grid beside each: by the move of the
// boundary point beside it plus that of the point beside it on the crossing
// edge, less their corner's ((open-twin) of docs/fold.md#area-hold: a rigid
// slide moves the twin with its edge, and where the slide starts at the
// edge the crossing edge's points stay and so does the twin). Before the
// body's push, which moves boundary points alone as it always has. A twin
// whose three points did not move keeps its bits.
void carry_open_twins(Garment& g, std::uint32_t first, std::uint32_t last) {
    const std::uint32_t* __restrict point = g.area.twin_point.data();
    const std::uint8_t* __restrict grid = g.area.twin_grid.data();
    for (std::uint32_t k = first; k < last; ++k) {
        const Patch& folded = g.folded.patches[point[k] / kPatchPoints];
        Patch& out = g.network.patches[point[k] / kPatchPoints];
        const std::uint8_t b = grid[3 * k], c = grid[3 * k + 1], e = grid[3 * k + 2];
        const glm::vec3 db = out.points[b] - folded.points[b], dc = out.points[c] - folded.points[c], de = out.points[e] - folded.points[e];
        if (db == glm::vec3(0.0f) && dc == glm::vec3(0.0f) && de == glm::vec3(0.0f)) continue;
        out.points[point[k] % kPatchPoints] = glm::vec3(folded.points[point[k] % kPatchPoints]) + ((db + dc) - de);
    }
}

// One patch's copy of the folded cage, then its slid slots (`slide`: the
// patch's 16 slot_slide entries) moved by float(lambda) times their
// direction: the bits of copying and then sliding each copy, for whole
// trials and region trials alike.
inline void copy_and_slide_patch(const Patch& folded, Patch& out, const std::uint32_t* __restrict slide, const glm::vec3* __restrict direction,
                                 double lambda) {
    const float l = float(lambda);
    out = folded;
    for (std::size_t s = 0; lambda != 0.0 && s < 16; ++s) {
        if (slide[s] != PointGroups::kNoGroup) out.points[s] += l * direction[slide[s]];
    }
}

// A whole trial's copy of the folded cage and its slide in one pass over
// the patches, each patch's copy then its slid slots (the slide's step and
// sum, so the bits of copying and then sliding each copy), and each group's
// point read while its first copy's patch is at hand (group_position), so
// the body's pushes need not gather it from the network again.
void copy_and_slide(Garment& g, double lambda) {
    for_chunks(g, g.folded.patches.size(), detail::kGarmentPatchGrain, [&](std::size_t, std::size_t lo, std::size_t hi) {
        const Patch* __restrict folded = g.folded.patches.data();
        Patch* __restrict network = g.network.patches.data();
        const std::uint32_t* __restrict slot_slide = g.slot_slide.data();
        const glm::vec3* __restrict direction = g.slide_direction.data();
        for (std::size_t p = lo; p < hi; ++p) copy_and_slide_patch(folded[p], network[p], slot_slide + p * 16, direction, lambda);
        read_group_positions(g, g.network, lo, hi);
    });
}

// One trial of the area step at slide lambda, from the folded cage: slide,
// body, connect; returns (held area - rest) / rest (docs/fold.md#area-hold).
// Without `measure` the held area is left as it is (the last region trial's
// at this lambda: the same bits) and 0 returned.
Result<double> trial(Garment& g, double lambda, bool measure = true) {
    if (!g.patch_groups.empty()) {
        copy_and_slide(g, lambda);
    } else {
        for_chunks(g, g.folded.patches.size(), detail::kGarmentPatchGrain, [&](std::size_t, std::size_t lo, std::size_t hi) {
            std::copy(g.folded.patches.begin() + std::ptrdiff_t(lo), g.folded.patches.begin() + std::ptrdiff_t(hi),
                      g.network.patches.begin() + std::ptrdiff_t(lo));
        });
    }
    if (lambda != 0.0 && g.patch_groups.empty()) {
        for_chunks(g, g.area.slide_groups.size(), detail::kGarmentGroupGrain, [&](std::size_t, std::size_t lo, std::size_t hi) {
            for (std::size_t i = lo; i < hi; ++i) {
                const std::uint32_t group = g.area.slide_groups[i];
                const glm::vec3 step = float(lambda) * g.slide_direction[i];
                for (std::uint32_t k = g.groups.start[group]; k < g.groups.start[group + 1]; ++k) at(g.network, g.groups.refs[k]) += step;
            }
        });
    }
    if (lambda != 0.0) carry_open_twins(g, 0, std::uint32_t(g.area.twin_point.size()));
    push_out_of_body(g);
    if (Result<ConnectReport> r = connect_trial(g); !r) return bad(r.error().code, r.error().message);
    for (const Garment::CreaseCopy& c : g.crease_copies) at(g.network, c.to) = at(g.network, c.from);
    if (!measure) return 0.0;
    g.held_area = sum_of_areas(g, 0.0, g.area.held_patches);
    return g.area.held_patches.empty() ? 0.0 : (g.held_area - g.area.rest_area) / g.area.rest_area;
}

// Every copy of each region group's point bitwise the same, every region
// point finite: what makes a region trial exact (TrialRegion).
// Region patches [lo, hi): each one's copy of the folded cage, then its slid
// slots (copy_and_slide's step and sum: every copy in the region of a slid
// group moves by the same step), then its own open twins (no edge reads
// them; a patch outside the region keeps the last whole trial's points).
void copy_and_slide_region(Garment& g, double lambda, std::size_t lo, std::size_t hi) {
    const std::uint32_t* __restrict slot_slide = g.slot_slide.data();
    const glm::vec3* __restrict direction = g.slide_direction.data();
    for (std::size_t i = lo; i < hi; ++i) {
        const std::uint32_t p = g.region.patches[i];
        copy_and_slide_patch(g.folded.patches[p], g.network.patches[p], slot_slide + std::size_t(p) * 16, direction, lambda);
        if (lambda != 0.0 && !g.area.twin_start.empty()) carry_open_twins(g, g.area.twin_start[p], g.area.twin_start[p + 1]);
    }
}

// Whether any point of the listed patches is not finite (its exponent bits
// all set), over bit patterns without a branch, so that it vectorises.
GREGFOLD_ISA_CLONES
bool any_non_finite(const Patch* patches, const std::uint32_t* list, std::size_t n) {
    constexpr std::uint32_t kExponent = 0x7f800000u;
    constexpr std::size_t kFloats = sizeof(Patch::points) / sizeof(float);
    std::uint32_t infinite = 0;
    for (std::size_t i = 0; i < n; ++i) {
        std::uint32_t f[kFloats];
        std::memcpy(f, patches[list[i]].points.data(), sizeof(f));
        for (std::size_t k = 0; k < kFloats; ++k) infinite |= std::uint32_t((f[k] & kExponent) == kExponent);
    }
    return infinite != 0;
}

// Whether the copies in pairs [0, n) (TrialRegion::copy_pairs) are bitwise
// the same, branch-free over bit patterns.
bool copies_equal(const Patch* patches, const std::array<std::uint32_t, 2>* pairs, std::size_t n) {
    const auto* points = reinterpret_cast<const unsigned char*>(patches);
    auto bits = [&](std::uint32_t point) {
        std::array<std::uint32_t, 3> b;
        std::memcpy(b.data(), points + std::size_t(point) * sizeof(b), sizeof(b));
        return b;
    };
    std::uint32_t differ = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const std::array<std::uint32_t, 3> p = bits(pairs[i][0]), q = bits(pairs[i][1]);
        differ |= (p[0] ^ q[0]) | (p[1] ^ q[1]) | (p[2] ^ q[2]);
    }
    return differ == 0;
}

// In chunks of the region's patches, each with its share of the pairs.
bool region_exact(const Garment& g) {
    const TrialRegion& r = g.region;
    const std::size_t chunks = detail::chunk_count(r.patches.size(), kRegionPatchGrain, detail::kGarmentMaxChunks);
    bool exact[detail::kGarmentMaxChunks];
    for_chunks(g, r.patches.size(), kRegionPatchGrain, [&](std::size_t c, std::size_t lo, std::size_t hi) {
        const std::size_t first = chunk_begin(r.copy_pairs.size(), chunks, c), last = chunk_begin(r.copy_pairs.size(), chunks, c + 1);
        exact[c] = copies_equal(g.network.patches.data(), r.copy_pairs.data() + first, last - first) &&
                   !any_non_finite(g.network.patches.data(), r.patches.data() + lo, hi - lo);
    });
    return std::all_of(exact, exact + chunks, [](bool e) { return e; });
}

// A trial on the region alone (TrialRegion): the held area a whole trial
// gives, bit for bit; where the region's conditions fail or an edge is
// refused, a whole trial instead (which then also reports the error).
// The held area where g.patch_areas holds the held patches' areas at the
// points in region.held_points: a patch whose 20 points are bitwise those
// has that area, so only the others are measured again (a re-run's first
// trial, at the slide of the last: on the 10,000-patch sleeve its raised
// margins change 40 to 49 of the 300), then all are summed in order, as
// sum_of_areas sums them.
double held_area_of_changed_patches(Garment& g) {
    TrialRegion& r = g.region;
    const std::vector<std::uint32_t>& held = g.area.held_patches;
    std::size_t n = 0;
    for (std::uint32_t i = 0; i < held.size(); ++i) {
        if (std::memcmp(&r.held_points[i], &g.network.patches[held[i]], sizeof(Patch)) == 0) continue;
        r.changed_at[n] = i;
        r.changed_patches[n++] = held[i];
    }
    measure_areas(g, std::span<const std::uint32_t>(r.changed_patches.data(), n), r.changed_areas.data());
    for (std::size_t j = 0; j < n; ++j) g.patch_areas[r.changed_at[j]] = r.changed_areas[j];
    double area = 0.0;
    for (std::size_t i = 0; i < held.size(); ++i) area += g.patch_areas[i];
    return area;
}

// again: the network's held patches are those whose areas g.patch_areas
// holds, at this lambda (a surface re-run's first trial, and the first
// trial again with the margins its held patches raised).
Result<double> region_trial(Garment& g, double lambda, bool& whole, bool again = false) {
    TrialRegion& region = g.region;
    whole = false;
    // Every patch held (a reach, docs/fold.md#area-hold): the region is the
    // garment, and a region trial's partial reconnection read the area of a
    // network the frame's last, whole trial did not make (1.9% apart on
    // fold_sleeve_quads.gltf at 5 cm).
    if (g.area.hold_all) {
        whole = true;
        return trial(g, lambda);
    }
    const bool reuse = again && region.held_points.size() == g.area.held_patches.size();
    for (std::size_t i = 0; reuse && i < g.area.held_patches.size(); ++i) region.held_points[i] = g.network.patches[g.area.held_patches[i]];
    for_chunks(g, region.patches.size(), kRegionPatchGrain,
               [&](std::size_t, std::size_t lo, std::size_t hi) { copy_and_slide_region(g, lambda, lo, hi); });
    push_out_of_body(g, false);
    if (!region.patches.empty() && region_exact(g)) {
        for_chunks(g, region.plan.vertex_start.size() - 1, kRegionVertexGrain, [&](std::size_t, std::size_t lo, std::size_t hi) {
            detail::plane_vertices(g.network.patches.data(), region.plan, lo, hi); // each vertex writes its own corners' points
        });
        // The edges in chunks on the host's threads: an edge the kernels
        // take reads only boundary points and writes only its own twins, so
        // any order gives the same bits. One they cannot take (connect_g1
        // would read its whole patches, and may copy boundary points) is not
        // given to connect_g1 here: it sends the trial to the whole garment,
        // whose held area is the same (TrialRegion).
        const std::size_t chunks = detail::chunk_count(region.edges.size(), kRegionEdgeGrain, detail::kGarmentMaxChunks);
        bool refused[detail::kGarmentMaxChunks] = {};
        for_chunks(g, region.edges.size(), kRegionEdgeGrain, [&](std::size_t c, std::size_t lo, std::size_t hi) {
            refused[c] = detail::connect_edges(g.network.patches.data(), g.network.patches.size(), g.network.edges.data(),
                                               region.edges.data() + lo, hi - lo, false)
                             .failed != detail::kNoEdge;
        });
        if (std::none_of(refused, refused + chunks, [](bool r) { return r; })) {
            g.held_area = reuse ? held_area_of_changed_patches(g) : sum_of_areas(g, 0.0, g.area.held_patches);
            return (g.held_area - g.area.rest_area) / g.area.rest_area;
        }
    }
    whole = true;
    return trial(g, lambda);
}

struct AreaSolve {
    double slide = 0.0, drift = 0.0;
    int evaluations = 0, region_trials = 0;
};

bool raise_held_margins(Garment& g);

// 4. The secant of docs/fold.md#area-hold, from `start` (the previous
// surface iteration's answer, 0 at first; `again`: a re-run, whose network
// ends the last solve's trial at `start`). The network ends at its last trial.
Result<AreaSolve> hold_area(Garment& g, double start, bool again) {
    AreaSolve out;
    double l0 = start;
    const bool active = g.hold_area && !g.area.slide_groups.empty() && g.area.seam_length > 0.0 && !g.area.held_patches.empty();
    if (!active) {
        Result<double> e0 = trial(g, l0);
        if (!e0) return e0.error();
        return AreaSolve{l0, e0.value(), 1};
    }
    // Region trials, then the last one again on the whole garment.
    bool whole = false;
    auto finish = [&](const AreaSolve& solved) -> Result<AreaSolve> {
        if (whole) return solved;
        Result<double> e = trial(g, solved.slide, false); // the last region trial's lambda and held area
        if (!e) return e.error();
        return solved;
    };
    Result<double> e0 = region_trial(g, l0, whole, again);
    if (!e0) return e0.error();
    int first = 1, first_on_region = whole ? 0 : 1;
    // The frame's first trial again with the margins its held patches raised
    // (docs/fold.md#held-patches-sampled-first), where the check may raise
    // margins at all (surface_iterations > 0).
    const bool sample_held = g.body.sample_held_first && g.body.surface_iterations > 0 && !g.posed_body.empty() && !g.area.hold_all;
    if (!again && sample_held && raise_held_margins(g)) {
        g.margins_raised = true;
        e0 = region_trial(g, l0, whole, true); // only the held patches the margins moved measured again
        if (!e0) return e0.error();
        first = 2;
        first_on_region += whole ? 0 : 1;
    }
    double f0 = e0.value();
    out = {l0, f0, first, first_on_region};
    if (std::abs(f0) <= 2e-5) return finish(out);
    const double limit = g.area.max_slide;
    // The held patches lose about two seam lengths of area per unit of slide
    // (one at each side's far boundary), as on the sleeve.
    double l1 = std::clamp(l0 + f0 * g.area.rest_area / (2.0 * g.area.seam_length), -limit, limit);
    for (int it = 0; it < 8; ++it) {
        Result<double> e1 = region_trial(g, l1, whole);
        if (!e1) return e1.error();
        const double f1 = e1.value();
        out = {l1, f1, out.evaluations + 1, out.region_trials + (whole ? 0 : 1)};
        if (std::abs(f1) <= 2e-5 || f1 == f0) break;
        const double next = std::clamp(l1 - f1 * (l1 - l0) / (f1 - f0), -limit, limit);
        l0 = l1;
        f0 = f1;
        l1 = next;
    }
    return finish(out);
}

double bernstein(int i, double t) {
    const double s = 1.0 - t;
    switch (i) {
    case 0: return s * s * s;
    case 1: return 3.0 * t * s * s;
    case 2: return 3.0 * t * t * s;
    default: return t * t * t;
    }
}

// margin = max(margin, held), safe while other chunks raise the same
// group's margin: the largest value wins whatever the order.
void raise_to(float& margin, float held) {
    std::atomic_ref<float> m(margin);
    float now = m.load(std::memory_order_relaxed);
    while (now < held && !m.compare_exchange_weak(now, held, std::memory_order_relaxed)) {
    }
}

// A sample moves out by less than its patch's boundary points (the
// interior points it also depends on are reconnected, and the area step's
// slide takes some back), so a margin asks for 2.5 times the sample's
// deficit: one re-run then leaves the nearest sample 0.77 of the clearance
// out on the 10,000-patch sleeve and 1.15 to 1.55 on the 8 x 3 one (with 1
// they needed three and two re-runs). docs/fold.md#surface-margin-overshoot.
constexpr double kMarginOvershoot = 2.5;

// Where sample (u, v) of patch p is `deficit` nearer capsule c than the
// clearance, its patch's boundary points are held further out, each by its
// share of the sample times the overshoot (docs/fold.md#body-constraint).
void raise_margins(Garment& g, std::uint32_t p, double u, double v, std::size_t capsule, double deficit) {
    const PosedCapsule& c = g.posed_body[capsule];
    double peak = 0.0;
    for (int j = 0; j < 4; ++j) {
        for (int i = 0; i < 4; ++i) peak = std::max(peak, bernstein(i, u) * bernstein(j, v));
    }
    for (int slot = 0; slot < 16; ++slot) {
        const std::uint32_t group = g.groups.slot_group[std::size_t(p) * 16 + std::size_t(slot)];
        if (group == PointGroups::kNoGroup) continue;
        const double share = bernstein(slot % 4, u) * bernstein(slot / 4, v) / peak;
        const glm::vec3& q = g.network.patches[p].points[std::size_t(slot)];
        const double held = double(signed_distance(c, q)) - double(g.body.clearance) + kMarginOvershoot * deficit * share;
        raise_to(g.margins[std::size_t(group) * g.posed_body.size() + capsule], float(held));
    }
}

struct NearestSample {
    float distance;
    bool below; // some sample nearer than the clearance
};

// The smallest of n distances (NaNs skipped, as std::min skips them) and
// whether one is below `clearance`, 16 running minima at once so the loop
// vectorises; float to double is monotone, so this is the minimum the
// samples give in double.
NearestSample nearest_sample(const float* distance, std::size_t n, float clearance) {
    constexpr std::size_t kLanes = 16;
    float lane[kLanes];
    int below[kLanes];
    std::fill(std::begin(lane), std::end(lane), std::numeric_limits<float>::infinity());
    std::fill(std::begin(below), std::end(below), 0);
    std::size_t s = 0;
    for (; s + kLanes <= n; s += kLanes) {
        for (std::size_t l = 0; l < kLanes; ++l) {
            const float d = distance[s + l];
            lane[l] = d < lane[l] ? d : lane[l];
            below[l] |= d < clearance ? 1 : 0;
        }
    }
    for (; s < n; ++s) {
        lane[0] = distance[s] < lane[0] ? distance[s] : lane[0];
        below[0] |= distance[s] < clearance ? 1 : 0;
    }
    NearestSample out{lane[0], below[0] != 0};
    for (std::size_t l = 1; l < kLanes; ++l) {
        out.distance = lane[l] < out.distance ? lane[l] : out.distance;
        out.below = out.below || below[l] != 0;
    }
    return out;
}

struct SurfaceChunk {
    double nearest = std::numeric_limits<double>::infinity(); // of the samples this chunk took
    double least = std::numeric_limits<double>::infinity();   // the lowest bound of a pair not sampled yet
    std::size_t least_patch = 0;
    std::uint32_t failed = PointGroups::kNoGroup; // the first patch evaluate_grid refused
};

// No coordinate infinite or NaN (what evaluate_grid refuses).
bool finite_patch(const Patch& patch) {
    for (const glm::vec3& q : patch.points) {
        if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) return false;
    }
    return true;
}

// Of the scale of a patch's and a capsule's coordinates: about ten times
// what evaluate_grid's 6 ulps on a sample, signed_distances' rounding of it
// and the bound's own float rounding can take off (docs/fold.md#surface-bound).
constexpr float kSurfaceBoundSlack = 1e-5f;
constexpr std::size_t kBoundLanes = 16, kPatchFloats = kPatchPoints * 3;

using BoundVector = float __attribute__((vector_size(kBoundLanes * sizeof(float)))); // GCC's vector extension: lane-wise

struct BoundLanes {
    float x[kPatchPoints][kBoundLanes], y[kPatchPoints][kBoundLanes], z[kPatchPoints][kBoundLanes]; // point j of lane l
};

// kBoundLanes patches' points, lane by lane: 4 x 4 blocks (4 patches' 4
// floats) turned with SSE where there is SSE, else one float at a time.
void transpose_lanes(const float* points, BoundLanes& out) {
#if defined(__SSE2__)
    static_assert(kPatchPoints % 4 == 0 && kBoundLanes % 4 == 0);
    float* const axis[3] = {&out.x[0][0], &out.y[0][0], &out.z[0][0]};
    for (std::size_t l = 0; l < kBoundLanes; l += 4) {
        for (std::size_t j = 0; j < std::size_t(kPatchPoints); j += 4) { // 4 points: 12 floats, 3 blocks of 4
            __m128 r[12];
            for (std::size_t b = 0; b < 3; ++b) {
                for (std::size_t i = 0; i < 4; ++i) r[b * 4 + i] = _mm_loadu_ps(points + (l + i) * kPatchFloats + j * 3 + b * 4);
                _MM_TRANSPOSE4_PS(r[b * 4], r[b * 4 + 1], r[b * 4 + 2], r[b * 4 + 3]); // float j * 3 + b * 4 + i of patches l .. l + 3
            }
            for (std::size_t f = 0; f < 12; ++f) _mm_storeu_ps(axis[f % 3] + (j + f / 3) * kBoundLanes + l, r[f]);
        }
    }
#else
    for (std::size_t j = 0; j < std::size_t(kPatchPoints); ++j) {
        for (std::size_t l = 0; l < kBoundLanes; ++l) {
            out.x[j][l] = points[l * kPatchFloats + j * 3];
            out.y[j][l] = points[l * kPatchFloats + j * 3 + 1];
            out.z[j][l] = points[l * kPatchFloats + j * 3 + 2];
        }
    }
#endif
}

// The surface check's bounds of kBoundLanes patches against capsule c
// (docs/fold.md#surface-bound), lanes being patches so the loops vectorise:
// +infinity where the sphere about the patch's centre holding its control
// points is clear of the capsule by more than the clearance (`aim`), the
// pairs the figure does not look at (the centre summed in order and
// divided by 20, the sphere's radius the largest |q - centre| as
// signed_distances gives it for a sphere of radius 0: the square root is
// monotone, so the root of the largest square is the largest root, and
// the centre's distance as signed_distance gives it: the same bits). Else
// the surface lies in the control points' hull and the distance to the
// axis is convex, so every sample is at least the centre's distance plus
// the gradient n (axis to centre) times the hull's reach along n, less the
// slack; where the axis comes within a quarter of the sphere's radius of
// the centre, the sphere's bound.
GREGFOLD_ISA_CLONES
void bound_lanes(const BoundLanes& lanes, const PosedCapsule& c, float aim, float* __restrict centre_x, float* __restrict centre_y,
                 float* __restrict centre_z, float* __restrict reach, float* __restrict scale, bool spheres_done, double* __restrict bounds,
                 std::size_t stride, double* __restrict point_low) {
    const auto& x = lanes.x;
    const auto& y = lanes.y;
    const auto& z = lanes.z;
    if (!spheres_done) {
        float sx[kBoundLanes], sy[kBoundLanes], sz[kBoundLanes], big[kBoundLanes] = {}, wide[kBoundLanes] = {};
        // The sums as vectors of the 16 lanes, each lane's in the points'
        // order from 0 (the same bits): as a loop over lanes GCC turned
        // them into scalar chains, half this function's time.
        BoundVector vx = {}, vy = {}, vz = {};
        for (int j = 0; j < kPatchPoints; ++j) {
            BoundVector px, py, pz;
            std::memcpy(&px, x[j], sizeof(px));
            std::memcpy(&py, y[j], sizeof(py));
            std::memcpy(&pz, z[j], sizeof(pz));
            vx += px;
            vy += py;
            vz += pz;
        }
        std::memcpy(sx, &vx, sizeof(sx));
        std::memcpy(sy, &vy, sizeof(sy));
        std::memcpy(sz, &vz, sizeof(sz));
        for (int j = 0; j < kPatchPoints; ++j) {
            for (std::size_t l = 0; l < kBoundLanes; ++l) {
                const float ax = std::abs(x[j][l]), ay = std::abs(y[j][l]), az = std::abs(z[j][l]);
                const float m = ax > ay ? ax : ay;
                const float n = m > az ? m : az;
                big[l] = big[l] > n ? big[l] : n;
            }
        }
        for (std::size_t l = 0; l < kBoundLanes; ++l) {
            sx[l] /= float(kPatchPoints);
            sy[l] /= float(kPatchPoints);
            sz[l] /= float(kPatchPoints);
        }
        for (int j = 0; j < kPatchPoints; ++j) {
            for (std::size_t l = 0; l < kBoundLanes; ++l) {
                const float dx = x[j][l] - sx[l], dy = y[j][l] - sy[l], dz = z[j][l] - sz[l];
                wide[l] = std::max(wide[l], dx * dx + dy * dy + dz * dz);
            }
        }
        for (std::size_t l = 0; l < kBoundLanes; ++l) {
            centre_x[l] = sx[l];
            centre_y[l] = sy[l];
            centre_z[l] = sz[l];
            reach[l] = std::sqrt(wide[l]);
            scale[l] = big[l];
        }
    }
    const float abx = c.b.x - c.a.x, aby = c.b.y - c.a.y, abz = c.b.z - c.a.z;
    const float len2 = abx * abx + aby * aby + abz * abz;
    const float size = std::max({c.radius, std::abs(c.a.x), std::abs(c.a.y), std::abs(c.a.z), std::abs(c.b.x), std::abs(c.b.y), std::abs(c.b.z)});
    float nx[kBoundLanes], ny[kBoundLanes], nz[kBoundLanes], distance[kBoundLanes], low[kBoundLanes];
    bool tangent[kBoundLanes];
    for (std::size_t l = 0; l < kBoundLanes; ++l) { // closest_point_on_axis, then signed_distance, in their order
        float t = ((centre_x[l] - c.a.x) * abx + (centre_y[l] - c.a.y) * aby + (centre_z[l] - c.a.z) * abz) / len2;
        t = t < 0.0f ? 0.0f : (1.0f < t ? 1.0f : t);
        if (!(len2 > 0.0f)) t = 0.0f;
        const float px = len2 > 0.0f ? c.a.x + t * abx : c.a.x, py = len2 > 0.0f ? c.a.y + t * aby : c.a.y,
                    pz = len2 > 0.0f ? c.a.z + t * abz : c.a.z;
        const float ex = centre_x[l] - px, ey = centre_y[l] - py, ez = centre_z[l] - pz;
        const float axis = std::sqrt(ex * ex + ey * ey + ez * ez);
        distance[l] = axis - c.radius;
        tangent[l] = axis > 0.25f * reach[l]; // n then rounds by at most a tenth of the slack over the ball
        const float inv = tangent[l] ? 1.0f / axis : 0.0f;
        nx[l] = ex * inv;
        ny[l] = ey * inv;
        nz[l] = ez * inv;
        low[l] = 0.0f;
    }
    int looked_at = 0;
    for (std::size_t l = 0; l < kBoundLanes; ++l) looked_at |= double(distance[l] - reach[l]) > double(aim) ? 0 : 1;
    if (looked_at == 0) { // every lane clear of the capsule (a far sphere, most often): no bound to take
        for (std::size_t l = 0; l < kBoundLanes; ++l) {
            bounds[l * stride] = std::numeric_limits<double>::infinity();
            const double ball = double(distance[l] - reach[l]) - double(kSurfaceBoundSlack * std::max(size, scale[l]));
            point_low[l] = std::min(point_low[l], ball);
        }
        return;
    }
    for (int j = 0; j < kPatchPoints; ++j) {
        for (std::size_t l = 0; l < kBoundLanes; ++l) {
            low[l] = std::min(low[l], nx[l] * (x[j][l] - centre_x[l]) + ny[l] * (y[j][l] - centre_y[l]) + nz[l] * (z[j][l] - centre_z[l]));
        }
    }
    for (std::size_t l = 0; l < kBoundLanes; ++l) {
        const float hull = tangent[l] ? std::max(low[l], -reach[l]) : -reach[l];
        const double slack = double(kSurfaceBoundSlack * std::max(size, scale[l]));
        const double bound = double(distance[l] + hull) - slack;
        const bool clear = double(distance[l] - reach[l]) > double(aim);
        bounds[l * stride] = clear ? std::numeric_limits<double>::infinity() : bound;
        point_low[l] = std::min(point_low[l], clear ? double(distance[l] - reach[l]) - slack : bound);
    }
}

} // namespace

std::size_t detail::surface_bounds(const Patch* patches, std::size_t count, std::span<const PosedCapsule> body, float clearance,
                                   double* bounds, double* point_bounds, Patch* copy_to) {
    const std::size_t capsules = body.size();
    float cx[kBoundLanes], cy[kBoundLanes], cz[kBoundLanes], reach[kBoundLanes], scale[kBoundLanes];
    Patch short_block[kBoundLanes]; // the last patches, then the last one again
    double spare[kBoundLanes], point_low[kBoundLanes];
    BoundLanes transposed;
    for (std::size_t block = 0; block < count; block += kBoundLanes) {
        const std::size_t n = std::min(kBoundLanes, count - block);
        const Patch* lanes = patches + block;
        if (n < kBoundLanes) {
            for (std::size_t l = 0; l < kBoundLanes; ++l) short_block[l] = lanes[std::min(l, n - 1)];
            lanes = short_block;
        }
        static_assert(sizeof(Patch) == kPatchFloats * sizeof(float));
        transpose_lanes(&lanes[0].points[0].x, transposed);
        std::fill(std::begin(point_low), std::end(point_low), std::numeric_limits<double>::infinity());
        for (std::size_t k = 0; k < capsules; ++k) {
            double* out = bounds + block * capsules + k;
            if (n == kBoundLanes) {
                bound_lanes(transposed, body[k], clearance, cx, cy, cz, reach, scale, k > 0, out, capsules, point_low);
                continue;
            }
            bound_lanes(transposed, body[k], clearance, cx, cy, cz, reach, scale, k > 0, spare, 1, point_low);
            for (std::size_t l = 0; l < n; ++l) out[l * capsules] = spare[l];
        }
        for (std::size_t l = 0; point_bounds != nullptr && l < n; ++l) point_bounds[block + l] = point_low[l];
        for (std::size_t l = 0; l < n; ++l) { // a non-finite point leaves the centre non-finite
            if (!std::isfinite(cx[l] + cy[l] + cz[l]) && !finite_patch(patches[block + l])) return block + l;
        }
        if (copy_to != nullptr) std::memcpy(copy_to + block, patches + block, n * sizeof(Patch)); // its reads hit the cache
    }
    return count;
}

namespace {

// Patches [first, last)'s bounds against each capsule (detail::surface_bounds),
// into g.surface_bounds. The first patch with a non-finite point fails the
// chunk, as evaluate_grid would have.
void bound_surface_chunk(Garment& g, std::size_t first, std::size_t last, Patch* upload, SurfaceChunk& out) {
    const std::size_t capsules = g.posed_body.size();
    const std::size_t bad_patch =
        detail::surface_bounds(g.network.patches.data() + first, last - first, g.posed_body, g.body.clearance,
                               g.surface_bounds.data() + first * capsules, g.point_bounds.data() + first, upload ? upload + first : nullptr);
    if (bad_patch < last - first) out.failed = std::uint32_t(first + bad_patch);
}

// Samples patch p on chunk c's buffers against every capsule whose bound is
// below `limit`, and marks those pairs done (bound +infinity). Where raising,
// each sample nearer than the clearance raises its patch's margins
// (docs/fold.md#body-constraint). False when evaluate_grid refuses the patch.
bool sample_patch(Garment& g, bool raise, std::size_t c, std::size_t p, double limit, double& nearest) {
    const std::size_t capsules = g.posed_body.size();
    const std::size_t per_patch = g.sampler.positions.size();
    const std::span<glm::vec3> positions(g.chunk_positions.data() + c * per_patch, per_patch);
    const std::span<glm::vec3> normals(g.chunk_normals.data() + c * per_patch, per_patch);
    const int n = g.body.surface_samples;
    const double aim = g.body.clearance;
    float distance[64 * 64];
    bool sampled = false;
    for (std::size_t k = 0; k < capsules; ++k) {
        double& bound = g.surface_bounds[p * capsules + k];
        if (!(bound < limit)) continue;
        bound = std::numeric_limits<double>::infinity();
        if (!sampled) {
            if (!evaluate_grid(g.sampler.basis, std::span(&g.network.patches[p], 1), positions, normals)) return false;
            sampled = true;
        }
        signed_distances(g.posed_body[k], positions, std::span<float>(distance, per_patch));
        const NearestSample near = nearest_sample(distance, per_patch, g.body.clearance);
        nearest = std::min(nearest, double(near.distance));
        if (!raise || !near.below) continue;
        for (int s = 0; s < n * n; ++s) {
            const double d = double(distance[s]);
            if (d < aim) raise_margins(g, std::uint32_t(p), double(s % n) / double(n - 1), double(s / n) / double(n - 1), k, aim - d);
        }
    }
    return true;
}

// The area step's first trial (slide 0) leaves the held patches as a whole
// trial would (TrialRegion): each is bounded and sampled against the body
// as the surface check does, raising its margins where a sample is nearer
// than the clearance ((surface-margin) of docs/fold.md#body-constraint).
// True where one was. The margins a re-run raised all lay on the shoulder's
// trial region, so raised before the area step they spare the frame the
// re-run (docs/fold.md#held-patches-sampled-first). A patch evaluate_grid
// refuses ends its chunk's sampling; the surface check reports it.
bool raise_held_margins(Garment& g) {
    const std::size_t capsules = g.posed_body.size();
    const std::vector<std::uint32_t>& held = g.area.held_patches;
    // In chunks on the host's threads, each with its own sample buffers:
    // margins are raised to the largest value whatever the order (raise_to),
    // and the nearest is the least of the chunks'.
    const std::size_t chunks = detail::chunk_count(held.size(), kHeldSampleGrain, detail::garment_patch_chunks(g.network.patches.size()));
    double nearest[detail::kGarmentMaxChunks];
    auto task = [&](std::size_t c) {
        nearest[c] = std::numeric_limits<double>::infinity();
        const std::size_t lo = chunk_begin(held.size(), chunks, c), hi = chunk_begin(held.size(), chunks, c + 1);
        // Bounded a run of consecutive patches at a time, 16 to a call (one
        // patch a call padded its 16 lanes with copies of itself: a third of
        // the frame's bounds on the 10,000-patch sleeve). A bound reads only
        // the patch's points, so bounding the run before sampling any of it
        // gives the same bounds.
        for (std::size_t run = lo; run < hi;) {
            std::size_t end = run + 1;
            while (end < hi && held[end] == held[end - 1] + 1) ++end;
            const std::uint32_t first = held[run];
            detail::surface_bounds(&g.network.patches[first], end - run, g.posed_body, g.body.clearance,
                                   &g.surface_bounds[std::size_t(first) * capsules], &g.point_bounds[first]);
            for (; run < end; ++run) {
                if (!sample_patch(g, true, c, held[run], double(g.body.clearance), nearest[c])) return;
            }
        }
    };
    detail::run_chunks(g.plan.parallel_for, chunks, task);
    return std::any_of(nearest, nearest + chunks, [&](double n) { return n < double(g.body.clearance); });
}

// Patches [first, last): every pair with a bound below `limit` (and below
// the chunk's nearest sample so far, when `to_nearest`), sampled. The chunk's
// lowest remaining bound is kept for the next pass.
void sample_surface_chunk(Garment& g, bool raise, std::size_t c, std::size_t first, std::size_t last, double limit, bool to_nearest,
                          SurfaceChunk& out) {
    const std::size_t capsules = g.posed_body.size();
    out.least = std::numeric_limits<double>::infinity();
    for (std::size_t p = first; p < last; ++p) {
        // sample_patch only where a pair is below the limit: it does nothing
        // on the others, and calling it for each of the 10,000 patches (it
        // samples 48 to 143) cost 0.1 ms a frame, more than this test.
        const double below = to_nearest ? std::min(limit, out.nearest) : limit;
        bool any = false;
        for (std::size_t k = 0; k < capsules; ++k) any = any || g.surface_bounds[p * capsules + k] < below;
        if (any && !sample_patch(g, raise, c, p, below, out.nearest)) {
            out.failed = std::uint32_t(p);
            return;
        }
        for (std::size_t k = 0; k < capsules; ++k) {
            if (g.surface_bounds[p * capsules + k] < out.least) {
                out.least = g.surface_bounds[p * capsules + k];
                out.least_patch = p;
            }
        }
    }
}

// evaluate_grid's error for patch p again, with its message.
Error surface_error(Garment& g, std::uint32_t p) {
    const Status ok = evaluate_grid(g.sampler.basis, std::span(&g.network.patches[p], 1), g.sampler.positions, g.sampler.normals);
    return bad(ok ? ErrorCode::degenerate : ok.error().code,
               "patch " + std::to_string(p) + ": " + (ok ? "evaluate_grid refused, then accepted it" : ok.error().message));
}

// The surface against the body (docs/fold.md#surface-bound): the samples
// of the pairs (patch, capsule) the figure looks at, less those a hull bound
// shows cannot matter. Passes over chunks of patches: the bounds and every
// pair whose bound is below the clearance (all that can raise a margin or
// fall below half the clearance); then each chunk's lowest-bound pair below
// the nearest sample so far; then every pair whose bound is below it. A
// pair left out has no sample below the nearest taken, so the minimum is
// that of sampling every pair. Returns it.
Result<double> check_surface(Garment& g, bool raise, Patch* upload) {
    SurfaceChunk chunks[detail::kGarmentMaxChunks];
    const std::size_t count = detail::garment_patch_chunks(g.network.patches.size());
    const double aim = g.body.clearance;
    for_chunks(g, g.network.patches.size(), detail::kGarmentPatchGrain, [&](std::size_t c, std::size_t lo, std::size_t hi) {
        chunks[c] = SurfaceChunk{};
        bound_surface_chunk(g, lo, hi, upload, chunks[c]);
        if (chunks[c].failed == PointGroups::kNoGroup) sample_surface_chunk(g, raise, c, lo, hi, aim, false, chunks[c]);
    });
    for (int pass = 0;; ++pass) {
        double nearest = std::numeric_limits<double>::infinity();
        for (std::size_t c = 0; c < count; ++c) {
            if (chunks[c].failed != PointGroups::kNoGroup) return surface_error(g, chunks[c].failed);
            nearest = std::min(nearest, chunks[c].nearest);
        }
        if (pass == 2) return nearest;
        for_chunks(g, g.network.patches.size(), detail::kGarmentPatchGrain, [&](std::size_t c, std::size_t lo, std::size_t hi) {
            SurfaceChunk& chunk = chunks[c];
            if (!(chunk.least < nearest)) return;
            if (pass == 1) {
                sample_surface_chunk(g, false, c, lo, hi, nearest, true, chunk);
            } else if (!sample_patch(g, false, c, chunk.least_patch, nearest, chunk.nearest)) {
                chunk.failed = std::uint32_t(chunk.least_patch);
            }
        });
    }
}

// The smallest signed distance of any control point to the body.
// The last surface check's bounds (point_bounds, of this network) are
// below each patch's control points' distances: a patch whose bound is
// above the nearest point so far cannot hold a nearer one, so the chunk
// starts at its lowest bound and skips those (the same minimum).
double point_clearance(Garment& g) {
    double chunks[detail::kGarmentMaxChunks];
    for_chunks(g, g.network.patches.size(), detail::kGarmentPatchGrain, [&](std::size_t c, std::size_t lo, std::size_t hi) {
        double nearest = std::numeric_limits<double>::infinity();
        float best[kPatchPoints], d[kPatchPoints];
        const std::size_t first = std::size_t(std::min_element(g.point_bounds.begin() + std::ptrdiff_t(lo), g.point_bounds.begin() + std::ptrdiff_t(hi)) -
                                              g.point_bounds.begin());
        for (std::size_t i = lo; i <= hi; ++i) {
            const std::size_t p = i == lo ? first : i - 1; // the lowest bound's patch first, then the others in order
            if (i > lo && (p == first || g.point_bounds[p] > nearest)) continue;
            std::fill(std::begin(best), std::end(best), std::numeric_limits<float>::infinity());
            for (const PosedCapsule& capsule : g.posed_body) { // as signed_distance(body, q): the first smallest
                signed_distances(capsule, g.network.patches[p].points, d);
                for (int j = 0; j < kPatchPoints; ++j) best[j] = d[j] < best[j] ? d[j] : best[j];
            }
            for (float b : best) nearest = std::min(nearest, double(b));
        }
        chunks[c] = nearest;
    });
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < detail::garment_patch_chunks(g.network.patches.size()); ++c) nearest = std::min(nearest, chunks[c]);
    return nearest;
}

struct G1Chunk {
    double worst = 0.0;
    std::size_t failed = ~std::size_t(0); // the first edge g1_error_degrees refused
};

constexpr std::size_t kG1Lanes = 8;

// One side of kG1Lanes edges (an edge a lane): the edge's four boundary
// points and the four next to them, in double, and what edge_normal needs.
struct G1Side {
    double bx[4][kG1Lanes], by[4][kG1Lanes], bz[4][kG1Lanes], ix[4][kG1Lanes], iy[4][kG1Lanes], iz[4][kG1Lanes];
    // edge_normal's differences, the same at every sample (prepare_side):
    // p = b_i - b_0 and q = (inner_i - b_0) - p.
    double px[4][kG1Lanes], py[4][kG1Lanes], pz[4][kG1Lanes], qx[4][kG1Lanes], qy[4][kG1Lanes], qz[4][kG1Lanes];
    double u_edge[kG1Lanes];   // 1 on a u0 or u1 edge, else 0 (which derivative is along the edge)
    double flip[kG1Lanes];     // -1 on a u1 or v1 edge (the across derivative negated), else 1
    bool reversed[kG1Lanes];   // t runs 1 - t on this side
    double sign[kG1Lanes];     // the normal's orientation (b side)
    double x[kG1Lanes];        // this sample's parameter along the edge, as edge_normal takes it
};

// indices: edge_indices of each Edge, looked up once a chunk.
void gather_side(const Patch& patch, Edge edge, const EdgeIndices* indices, std::size_t l, G1Side& s) {
    const EdgeIndices& idx = indices[std::size_t(edge)];
    for (int i = 0; i < 4; ++i) {
        const glm::vec3& b = patch.points[std::size_t(idx.boundary[std::size_t(i)])];
        const glm::vec3& q = patch.points[std::size_t(idx.inner[std::size_t(i)])];
        s.bx[i][l] = double(b.x), s.by[i][l] = double(b.y), s.bz[i][l] = double(b.z);
        s.ix[i][l] = double(q.x), s.iy[i][l] = double(q.y), s.iz[i][l] = double(q.z);
    }
    s.u_edge[l] = edge == Edge::u0 || edge == Edge::u1 ? 1.0 : 0.0;
    s.flip[l] = edge == Edge::u1 || edge == Edge::v1 ? -1.0 : 1.0;
}

// The side's differences, once for all its samples (side_normals used to
// take them at each: the same operations on the same values).
GREGFOLD_ISA_CLONES
void prepare_side(G1Side& s) {
    for (int i = 0; i < 4; ++i) {
        for (std::size_t l = 0; l < kG1Lanes; ++l) {
            const double ox = s.bx[0][l], oy = s.by[0][l], oz = s.bz[0][l];
            s.px[i][l] = s.bx[i][l] - ox, s.py[i][l] = s.by[i][l] - oy, s.pz[i][l] = s.bz[i][l] - oz;
            s.qx[i][l] = (s.ix[i][l] - ox) - s.px[i][l], s.qy[i][l] = (s.iy[i][l] - oy) - s.py[i][l], s.qz[i][l] = (s.iz[i][l] - oz) - s.pz[i][l];
        }
    }
}

// edge_normal (connect.cpp) at t on every lane of a side, its operations in
// its order: the same bits. ok[l] false where its tangent plane test fails
// (edge_normal would then ask evaluate_precise: the edge goes the scalar way).
GREGFOLD_ISA_CLONES
void side_normals(const G1Side& s, double* __restrict nx, double* __restrict ny, double* __restrict nz, std::int64_t* __restrict ok) {
    for (std::size_t l = 0; l < kG1Lanes; ++l) {
        const double x = s.x[l], y = 1.0 - x;
        const double b0 = y * y * y, b1 = 3.0 * x * y * y, b2 = 3.0 * x * x * y, b3 = x * x * x;
        const double d0 = -3.0 * y * y, d1 = 3.0 * y * y - 6.0 * x * y, d2 = 6.0 * x * y - 3.0 * x * x, d3 = 3.0 * x * x;
        double alx = 0.0, aly = 0.0, alz = 0.0, acx = 0.0, acy = 0.0, acz = 0.0;
        alx += d0 * s.px[0][l], aly += d0 * s.py[0][l], alz += d0 * s.pz[0][l];
        acx += (3.0 * b0) * s.qx[0][l], acy += (3.0 * b0) * s.qy[0][l], acz += (3.0 * b0) * s.qz[0][l];
        alx += d1 * s.px[1][l], aly += d1 * s.py[1][l], alz += d1 * s.pz[1][l];
        acx += (3.0 * b1) * s.qx[1][l], acy += (3.0 * b1) * s.qy[1][l], acz += (3.0 * b1) * s.qz[1][l];
        alx += d2 * s.px[2][l], aly += d2 * s.py[2][l], alz += d2 * s.pz[2][l];
        acx += (3.0 * b2) * s.qx[2][l], acy += (3.0 * b2) * s.qy[2][l], acz += (3.0 * b2) * s.qz[2][l];
        alx += d3 * s.px[3][l], aly += d3 * s.py[3][l], alz += d3 * s.pz[3][l];
        acx += (3.0 * b3) * s.qx[3][l], acy += (3.0 * b3) * s.qy[3][l], acz += (3.0 * b3) * s.qz[3][l];
        const double flip = s.flip[l];
        const bool u_edge = s.u_edge[l] != 0.0;
        const double cx = flip * acx, cy = flip * acy, cz = flip * acz; // -across as a product by -1 (exact)
        const double dux = u_edge ? cx : alx, duy = u_edge ? cy : aly, duz = u_edge ? cz : alz;
        const double dvx = u_edge ? alx : cx, dvy = u_edge ? aly : cy, dvz = u_edge ? alz : cz;
        const double mx = duy * dvz - dvy * duz, my = duz * dvx - dvz * dux, mz = dux * dvy - dvx * duy;
        const double len = std::sqrt((mx * mx + my * my) + mz * mz);
        const double lu = std::sqrt((dux * dux + duy * duy) + duz * duz), lv = std::sqrt((dvx * dvx + dvy * dvy) + dvz * dvz);
        const bool fine = len > 1e-12 * lu * lv && len > 0.0;
        ok[l] = fine ? 1 : 0;
        const double safe = fine ? len : 1.0;
        nx[l] = s.sign[l] * (mx / safe), ny[l] = s.sign[l] * (my / safe), nz[l] = s.sign[l] * (mz / safe);
    }
}

// g1_worst_radians on kG1Lanes edges at once from `floor` (a lane an edge):
// worst[l] its value, scalar[l] where the edge must go the scalar way (a
// tangent plane test or a normal check fails). A floor below each edge's own
// (the block's, not raised edge by edge) skips fewer samples, and a skipped
// sample lies below the floor, so the chunk's maximum is the same.
void g1_lanes(G1Side& a, G1Side& b, int samples, double floor, double tan_floor, double* worst, bool* scalar) {
    double ax[kG1Lanes], ay[kG1Lanes], az[kG1Lanes], bx[kG1Lanes], by[kG1Lanes], bz[kG1Lanes];
    std::int64_t oka[kG1Lanes], okb[kG1Lanes];
    const double skip_below = tan_floor * (1.0 - 1e-9);
    for (std::size_t l = 0; l < kG1Lanes; ++l) worst[l] = floor, scalar[l] = false;
    for (int i = 0; i < samples; ++i) {
        const float t = float(i) / float(samples - 1);
        for (std::size_t l = 0; l < kG1Lanes; ++l) { // edge_normal's parameter, from the float t
            a.x[l] = double(a.reversed[l] ? 1.0f - t : t);
            b.x[l] = double(b.reversed[l] ? 1.0f - t : t);
        }
        side_normals(a, ax, ay, az, oka);
        side_normals(b, bx, by, bz, okb);
        for (std::size_t l = 0; l < kG1Lanes; ++l) {
            const bool unit = (ax[l] * ax[l] + ay[l] * ay[l]) + az[l] * az[l] > 0.5 && (bx[l] * bx[l] + by[l] * by[l]) + bz[l] * bz[l] > 0.5;
            if (oka[l] == 0 || okb[l] == 0 || !unit) {
                scalar[l] = true;
                continue;
            }
            const double cx = ay[l] * bz[l] - by[l] * az[l], cy = az[l] * bx[l] - bz[l] * ax[l], cz = ax[l] * by[l] - bx[l] * ay[l];
            const double across = std::sqrt((cx * cx + cy * cy) + cz * cz), along = (ax[l] * bx[l] + ay[l] * by[l]) + az[l] * bz[l];
            if (along > 0.0 && across <= skip_below * along) continue;
            worst[l] = std::max(worst[l], std::atan2(across, along));
        }
    }
}

// Edges [lo, hi) of chunk out: the running maximum in radians, kG1Lanes
// edges at a time (the last block padded with its last edge); an edge the
// lanes cannot take goes through g1_worst_radians, in the edges' order, so
// the first edge refused is the one the scalar loop would name.
void g1_chunk(const Garment& g, int samples, std::size_t lo, std::size_t hi, double& worst, G1Chunk& out) {
    G1Side a, b;
    const EdgeIndices indices[4] = {edge_indices(Edge::u0), edge_indices(Edge::u1), edge_indices(Edge::v0), edge_indices(Edge::v1)};
    double lane_worst[kG1Lanes], tan_worst = std::tan(worst);
    bool scalar[kG1Lanes];
    for (std::size_t block = lo; block < hi; block += kG1Lanes) {
        const std::size_t n = std::min(kG1Lanes, hi - block);
        for (std::size_t l = 0; l < kG1Lanes; ++l) {
            const SharedEdge& e = g.network.edges[block + std::min(l, n - 1)];
            gather_side(g.network.patches[e.a], e.ea, indices, l, a);
            gather_side(g.network.patches[e.b], e.eb, indices, l, b);
            a.reversed[l] = false, a.sign[l] = 1.0;
            b.reversed[l] = e.reversed, b.sign[l] = consistent_orientation(e.ea, e.eb, e.reversed) ? 1.0 : -1.0;
        }
        prepare_side(a);
        prepare_side(b);
        g1_lanes(a, b, samples, worst, tan_worst, lane_worst, scalar);
        for (std::size_t l = 0; l < n; ++l) {
            double v = lane_worst[l];
            if (scalar[l]) {
                const SharedEdge& e = g.network.edges[block + l];
                Result<double> r = detail::g1_worst_radians(g.network.patches[e.a], e.ea, g.network.patches[e.b], e.eb, e.reversed,
                                                            samples, worst, tan_worst);
                if (!r) {
                    out.failed = block + l;
                    return;
                }
                v = r.value();
            }
            if (v > worst) {
                worst = v;
                tan_worst = std::tan(worst);
            }
        }
    }
}

Status measure_g1(Garment& g, int samples, GarmentFrame& f) {
    const std::size_t edges = g.network.edges.size();
    G1Chunk chunks[detail::kGarmentMaxChunks];
    for_chunks(g, edges, detail::kGarmentEdgeGrain, [&](std::size_t c, std::size_t lo, std::size_t hi) {
        // The chunk's running maximum in radians (degrees = radians * 180 /
        // pi is monotone, so the maximum converts to the maximum in degrees).
        G1Chunk out;
        double worst = 0.0;
        g1_chunk(g, samples, lo, hi, worst, out);
        out.worst = worst * 180.0 / std::numbers::pi;
        chunks[c] = out;
    });
    for (std::size_t c = 0; c < detail::chunk_count(edges, detail::kGarmentEdgeGrain, detail::kGarmentMaxChunks); ++c) {
        if (chunks[c].failed != ~std::size_t(0)) {
            const std::size_t i = chunks[c].failed;
            const SharedEdge& e = g.network.edges[i];
            Result<double> r = g1_error_degrees(g.network.patches[e.a], e.ea, g.network.patches[e.b], e.eb, e.reversed, samples);
            return bad(r ? ErrorCode::degenerate : r.error().code,
                       "edges[" + std::to_string(i) + "]: " + (r ? "g1_error_degrees refused, then accepted it" : r.error().message));
        }
        f.max_g1_error_degrees = std::max(f.max_g1_error_degrees, chunks[c].worst);
    }
    return {};
}

// The frame's figures (after the last connect_all), those the options ask for.
Status report(Garment& g, const GarmentUpdateOptions& o, GarmentFrame& f) {
    f.area_drift_percent = std::numeric_limits<double>::quiet_NaN();
    if (o.measure_area) {
        const double area = sum_of_areas(g, g.held_area, g.area.free_patches); // the last trial's, then the rest
        f.area_drift_percent = 100.0 * (area - g.rest_total_area) / g.rest_total_area;
    }
    f.min_point_clearance = o.measure_point_clearance ? point_clearance(g) : std::numeric_limits<double>::quiet_NaN();
    if (o.g1_samples > 0) {
        if (Status s = measure_g1(g, o.g1_samples, f); !s) return s;
    }
    f.drives = g.drives;
    f.fold_amounts = g.fold_amounts;
    return {};
}

} // namespace

Result<GarmentFrame> update_garment(Garment& g, std::span<const glm::mat4> joints, const GarmentUpdateOptions& o) {
    if (Status s = check_input(g, joints, o); !s) return s.error();
    if (Status s = pose_capsules(g.body.capsules, joints, g.posed_body); !s) return bad(s.error().code, s.error().message);
    if (Status s = skin_cage(g, joints); !s) return s.error();
    if (Status s = fold_seams(g, joints, o); !s) return s.error();
    // Margins start at 0 each frame; a frame whose checks raised none left
    // them so (400 KB on the 10,000-patch sleeve, most frames).
    if (g.margins_raised) {
        for_chunks(g, g.groups.size(), detail::kGarmentGroupGrain, [&](std::size_t, std::size_t lo, std::size_t hi) {
            const std::size_t k = g.posed_body.size();
            std::fill(g.margins.begin() + std::ptrdiff_t(lo * k), g.margins.begin() + std::ptrdiff_t(hi * k), 0.0f);
        });
    }
    g.margins_raised = false;
    GarmentFrame f;
    // The network itself as the upload: nothing to copy.
    Patch* upload = o.upload.empty() || o.upload.data() == g.network.patches.data() ? nullptr : o.upload.data();
    double slide = 0.0, deficit_before = std::numeric_limits<double>::infinity();
    bool raised = false;
    for (int it = 0;; ++it) {
        Result<AreaSolve> solved = hold_area(g, slide, it > 0);
        if (!solved) return solved.error();
        raised = raised || g.margins_raised; // the held patches' own, before the area step
        slide = solved.value().slide;
        f.slide = slide;
        f.held_area_drift_percent = 100.0 * solved.value().drift;
        f.area_evaluations += solved.value().evaluations;
        f.region_trials += solved.value().region_trials;
        if (g.posed_body.empty()) {
            if (upload != nullptr) { // no surface check to write it
                for_chunks(g, g.network.patches.size(), detail::kGarmentPatchGrain, [&](std::size_t, std::size_t lo, std::size_t hi) {
                    std::copy(g.network.patches.data() + lo, g.network.patches.data() + hi, upload + lo);
                });
            }
            break;
        }
        const bool last = it >= g.body.surface_iterations;
        if (!last && it > 0) std::copy(g.margins.begin(), g.margins.end(), g.margins_before.begin());
        g.margins_raised = raised || !last; // until the check shows otherwise
        Result<double> nearest = check_surface(g, !last, upload);
        if (!nearest) return nearest.error();
        f.min_surface_clearance = nearest.value();
        // Only a sample nearer than the clearance raises a margin, and it is
        // nearer than the nearest sample reported.
        raised = raised || (!last && !(f.min_surface_clearance >= double(g.body.clearance)));
        g.margins_raised = raised;
        if (last || f.min_surface_clearance >= 0.5 * double(g.body.clearance)) break;
        const double deficit = double(g.body.clearance) - f.min_surface_clearance;
        // A re-run that did not shrink the deficit ends the frame, this raise
        // undone: where the cloth cannot be pushed off the body (a capsule
        // through a closed cap) each raise would add 2.5 deficits to the
        // margins, re-run after re-run (docs/fold.md#body-constraint).
        if (!(deficit < deficit_before)) {
            std::copy(g.margins_before.begin(), g.margins_before.end(), g.margins.begin());
            break;
        }
        deficit_before = deficit;
        f.surface_iterations = it + 1;
    }
    if (Status s = report(g, o, f); !s) return s.error();
    return f;
}

} // namespace gregfold
