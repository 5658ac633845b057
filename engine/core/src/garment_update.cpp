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

#include "garment_area.h"
#include "connect_kernels.h"
#include "garment_chunks.h"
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
    return {};
}

void push_each(Garment& g, PatchNetwork& net, bool with_margins);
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
                                          g.folded.patches.data(), lo, hi);
        } else {
            detail::skin_patches_linear(g.rest.patches.data(), g.skin.data(), joints.data(), g.folded.patches.data(), lo, hi);
        }
    });
    if (!g.posed_body.empty()) push_each(g, g.folded, false);
    for_chunks(g, g.area.slide_groups.size(), detail::kGarmentGroupGrain,
               [&](std::size_t, std::size_t lo, std::size_t hi) { slide_directions(g, joints, lo, hi); });
    return {};
}

// The area step's slide directions [first, last). With dual quaternions
// each distinct skin was blended once (skin_cage): the same operations on
// the same inputs as blending each group's.
void slide_directions(Garment& g, std::span<const glm::mat4> joints, std::size_t first, std::size_t end) {
    for (std::size_t i = first; i < end; ++i) {
        if (g.skin_method != SkinMethod::dual_quaternion) {
            const PointRef& r = g.groups.refs[g.groups.start[g.area.slide_groups[i]]];
            g.slide_direction[i] = skinned_direction(g, g.skin[std::size_t(r.patch) * kPatchPoints + r.point], joints, g.area.slide_rest[i]);
            continue;
        }
        const glm::vec3 d = transform_direction(g.class_motion[g.slide_class[i]], g.area.slide_rest[i]);
        const float l = glm::length(d);
        g.slide_direction[i] = l > 0.0f ? d / l : g.area.slide_rest[i]; // as skinned_direction
    }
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

// Each group on its own out of the body by the clearance (plus its margin),
// every copy set alike.
void push_each(Garment& g, PatchNetwork& net, bool with_margins) {
    constexpr std::size_t kBlock = 256;
    const std::size_t k = g.posed_body.size();
    for_chunks(g, g.groups.size(), detail::kGarmentGroupGrain, [&](std::size_t, std::size_t lo, std::size_t hi) {
        glm::vec3 before[kBlock], after[kBlock];
        for (std::size_t block = lo; block < hi; block += kBlock) { // groups own disjoint points
            const std::size_t n = std::min(kBlock, hi - block);
            for (std::size_t j = 0; j < n; ++j) before[j] = after[j] = at(net, g.groups.refs[g.groups.start[block + j]]);
            const std::span<const float> margins =
                with_margins ? std::span<const float>(g.margins).subspan(block * k, n * k) : std::span<const float>();
            push_out_points(g.posed_body, g.body.clearance, margins, std::span(after, n));
            for (std::size_t j = 0; j < n; ++j) {
                if (after[j] == before[j]) continue;
                for (std::uint32_t i = g.groups.start[block + j]; i < g.groups.start[block + j + 1]; ++i) at(net, g.groups.refs[i]) = after[j];
            }
        }
    });
}

// start plus the areas of `patches` (into g.patch_areas, a chunk each),
// added in order: the bits of adding them one after another.
double sum_of_areas(Garment& g, double start, std::span<const std::uint32_t> patches) {
    const detail::PackedAreaRule& rule = detail::packed_area_rule();
    for_chunks(g, patches.size(), detail::kGarmentPatchGrain, [&](std::size_t, std::size_t lo, std::size_t hi) {
        for (std::size_t i = lo; i < hi; ++i) g.patch_areas[i] = detail::packed_patch_area(g.network.patches[patches[i]], rule);
    });
    double area = start;
    for (std::size_t i = 0; i < patches.size(); ++i) area += g.patch_areas[i];
    return area;
}

// 3. The body constraint after the fold (docs/fold.md#body-constraint):
// each fold cluster (V, A, B) moves as one by the largest push any of its
// points needs, the seam's edge points follow, then every group is pushed
// on its own (a no-op for the clusters unless their normals differ).
void push_out_of_body(Garment& g, bool whole = true) {
    if (g.posed_body.empty()) return;
    const BodyConstraintPlan& plan = g.constraint;
    for (std::size_t c = 0; c < plan.clusters.size(); ++c) {
        glm::vec3 largest(0.0f);
        for (std::uint32_t m : plan.clusters[c].groups) {
            const glm::vec3 p = at(g.network, g.groups.refs[g.groups.start[m]]);
            const glm::vec3 step = push_out(g.posed_body, p, g.body.clearance, margins_of(g, m)) - p;
            if (glm::dot(step, step) > glm::dot(largest, largest)) largest = step;
        }
        g.cluster_move[c] = largest;
        if (largest == glm::vec3(0.0f)) continue;
        for (std::uint32_t m : plan.clusters[c].groups) move_group(g, g.network, m, largest);
    }
    for (const BodyConstraintPlan::Follower& f : plan.followers) {
        const glm::vec3 step = (1.0f - f.t) * g.cluster_move[f.from] + f.t * g.cluster_move[f.to];
        if (step != glm::vec3(0.0f)) move_group(g, g.network, f.group, step);
    }
    if (whole) {
        push_each(g, g.network, true);
        return;
    }
    const TrialRegion& r = g.region;
    for (std::size_t i = 0; i < r.groups.size(); ++i) { // as push_each, on the region's copies
        const glm::vec3 p = at(g.network, r.refs[r.ref_start[i]]);
        const glm::vec3 q = push_out(g.posed_body, p, g.body.clearance, margins_of(g, r.groups[i]));
        if (q == p) continue;
        for (std::uint32_t k = r.ref_start[i]; k < r.ref_start[i + 1]; ++k) at(g.network, r.refs[k]) = q;
    }
}

// One trial of the area step at slide lambda, from the folded cage: slide,
// body, connect; returns (held area - rest) / rest (docs/fold.md#area-hold).
Result<double> trial(Garment& g, double lambda) {
    for_chunks(g, g.folded.patches.size(), detail::kGarmentPatchGrain, [&](std::size_t, std::size_t lo, std::size_t hi) {
        std::copy(g.folded.patches.begin() + std::ptrdiff_t(lo), g.folded.patches.begin() + std::ptrdiff_t(hi),
                  g.network.patches.begin() + std::ptrdiff_t(lo));
    });
    if (lambda != 0.0) {
        for_chunks(g, g.area.slide_groups.size(), detail::kGarmentGroupGrain, [&](std::size_t, std::size_t lo, std::size_t hi) {
            for (std::size_t i = lo; i < hi; ++i) {
                const std::uint32_t group = g.area.slide_groups[i];
                const glm::vec3 step = float(lambda) * g.slide_direction[i];
                for (std::uint32_t k = g.groups.start[group]; k < g.groups.start[group + 1]; ++k) at(g.network, g.groups.refs[k]) += step;
            }
        });
    }
    push_out_of_body(g);
    if (Result<ConnectReport> r = connect_all(g.network, g.plan); !r) return bad(r.error().code, r.error().message);
    g.held_area = sum_of_areas(g, 0.0, g.area.held_patches);
    return g.area.held_patches.empty() ? 0.0 : (g.held_area - g.area.rest_area) / g.area.rest_area;
}

// Every copy of each region group's point bitwise the same, every region
// point finite: what makes a region trial exact (TrialRegion).
bool region_exact(const Garment& g) {
    const TrialRegion& r = g.region;
    for (std::size_t i = 0; i < r.groups.size(); ++i) {
        const glm::vec3& p = g.network.patches[r.refs[r.ref_start[i]].patch].points[r.refs[r.ref_start[i]].point];
        for (std::uint32_t k = r.ref_start[i] + 1; k < r.ref_start[i + 1]; ++k) {
            if (std::memcmp(&g.network.patches[r.refs[k].patch].points[r.refs[k].point], &p, sizeof(glm::vec3)) != 0) return false;
        }
    }
    for (std::uint32_t p : g.region.patches) {
        for (const glm::vec3& q : g.network.patches[p].points) {
            if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) return false;
        }
    }
    return true;
}

// A trial on the region alone (TrialRegion): the held area a whole trial
// gives, bit for bit; where the region's conditions fail or an edge is
// refused, a whole trial instead (which then also reports the error).
Result<double> region_trial(Garment& g, double lambda, bool& whole) {
    const TrialRegion& region = g.region;
    whole = false;
    for (std::uint32_t p : region.patches) g.network.patches[p] = g.folded.patches[p];
    for (std::size_t i = 0; lambda != 0.0 && i < region.slides.size(); ++i) {
        const std::uint32_t slide = region.slides[i], in = region.slide_of[i];
        const glm::vec3 step = float(lambda) * g.slide_direction[slide];
        for (std::uint32_t k = region.ref_start[in]; k < region.ref_start[in + 1]; ++k) at(g.network, region.refs[k]) += step;
    }
    push_out_of_body(g, false);
    if (!region.patches.empty() && region_exact(g)) {
        const std::size_t vertices = g.region.plan.vertex_start.size() - 1;
        detail::plane_vertices(g.network.patches.data(), g.region.plan, 0, vertices);
        const detail::EdgeRunResult r = detail::connect_edges(g.network.patches.data(), g.network.patches.size(), g.network.edges.data(),
                                                              g.region.edges.data(), g.region.edges.size());
        if (r.failed == detail::kNoEdge) {
            g.held_area = sum_of_areas(g, 0.0, g.area.held_patches);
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

// 4. The secant of docs/fold.md#area-hold, from `start` (the previous
// surface iteration's answer, 0 at first). The network ends at its last trial.
Result<AreaSolve> hold_area(Garment& g, double start) {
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
        Result<double> e = trial(g, solved.slide);
        if (!e) return e.error();
        return solved;
    };
    Result<double> e0 = region_trial(g, l0, whole);
    if (!e0) return e0.error();
    double f0 = e0.value();
    out = {l0, f0, 1, whole ? 0 : 1};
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

// Where sample (u, v) of patch p is `deficit` nearer capsule c than the
// clearance, its patch's boundary points are held further out, each by its
// share of the sample (docs/fold.md#body-constraint).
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
        const double held = double(signed_distance(c, q)) - double(g.body.clearance) + deficit * share;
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
    double nearest = std::numeric_limits<double>::infinity();
    std::uint32_t failed = PointGroups::kNoGroup; // the first patch evaluate_grid refused
};

// Patches [first, last) of the surface check, on chunk c's sample buffers.
SurfaceChunk check_surface_chunk(Garment& g, bool raise, std::size_t c, std::size_t first, std::size_t last) {
    SurfaceChunk out;
    const int n = g.body.surface_samples;
    const std::size_t per_patch = g.sampler.positions.size();
    const std::span<glm::vec3> positions(g.chunk_positions.data() + c * per_patch, per_patch);
    const std::span<glm::vec3> normals(g.chunk_normals.data() + c * per_patch, per_patch);
    float distance[64 * 64];
    const double aim = g.body.clearance;
    for (std::uint32_t p = std::uint32_t(first); p < last; ++p) {
        const Patch& patch = g.network.patches[p];
        glm::vec3 centre(0.0f);
        for (const glm::vec3& q : patch.points) centre += q;
        centre /= float(kPatchPoints);
        // |q - centre| of every point: a sphere of radius 0's signed distance, the same bits.
        float to_centre[kPatchPoints];
        signed_distances(PosedCapsule{centre, centre, 0.0f}, patch.points, to_centre);
        float reach = 0.0f;
        for (float d : to_centre) reach = std::max(reach, d);
        bool sampled = false;
        for (std::size_t k = 0; k < g.posed_body.size(); ++k) {
            const PosedCapsule& capsule = g.posed_body[k];
            if (double(signed_distance(capsule, centre) - reach) > aim) continue;
            if (!sampled) {
                if (!evaluate_grid(g.sampler.basis, std::span(&patch, 1), positions, normals)) {
                    out.failed = p;
                    return out;
                }
                sampled = true;
            }
            signed_distances(capsule, positions, std::span<float>(distance, per_patch));
            const NearestSample near = nearest_sample(distance, per_patch, g.body.clearance);
            out.nearest = std::min(out.nearest, double(near.distance));
            if (!raise || !near.below) continue;
            for (int s = 0; s < n * n; ++s) {
                const double d = double(distance[s]);
                if (d < aim) raise_margins(g, p, double(s % n) / double(n - 1), double(s / n) / double(n - 1), k, aim - d);
            }
        }
    }
    return out;
}

// The surface against the body: patches whose control hull (inside a
// sphere about their centre) is clear of a capsule by the clearance are
// not sampled for it. Returns the smallest signed distance of a sample.
Result<double> check_surface(Garment& g, bool raise) {
    SurfaceChunk chunks[detail::kGarmentMaxChunks];
    for_chunks(g, g.network.patches.size(), detail::kGarmentPatchGrain,
               [&](std::size_t c, std::size_t lo, std::size_t hi) { chunks[c] = check_surface_chunk(g, raise, c, lo, hi); });
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < detail::garment_patch_chunks(g.network.patches.size()); ++c) {
        if (chunks[c].failed != PointGroups::kNoGroup) { // evaluate_grid gives its error again, with its message
            const std::uint32_t p = chunks[c].failed;
            const Status ok = evaluate_grid(g.sampler.basis, std::span(&g.network.patches[p], 1), g.sampler.positions, g.sampler.normals);
            return bad(ok ? ErrorCode::degenerate : ok.error().code, "patch " + std::to_string(p) + ": " +
                                                                         (ok ? "evaluate_grid refused, then accepted it" : ok.error().message));
        }
        nearest = std::min(nearest, chunks[c].nearest);
    }
    return nearest;
}

// The smallest signed distance of any control point to the body.
double point_clearance(Garment& g) {
    double chunks[detail::kGarmentMaxChunks];
    for_chunks(g, g.network.patches.size(), detail::kGarmentPatchGrain, [&](std::size_t c, std::size_t lo, std::size_t hi) {
        double nearest = std::numeric_limits<double>::infinity();
        float best[kPatchPoints], d[kPatchPoints];
        for (std::size_t p = lo; p < hi; ++p) {
            std::fill(std::begin(best), std::end(best), std::numeric_limits<float>::infinity());
            for (const PosedCapsule& capsule : g.posed_body) { // as signed_distance(body, q): the first smallest
                signed_distances(capsule, g.network.patches[p].points, d);
                for (int i = 0; i < kPatchPoints; ++i) best[i] = d[i] < best[i] ? d[i] : best[i];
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

Status measure_g1(Garment& g, int samples, GarmentFrame& f) {
    const std::size_t edges = g.network.edges.size();
    G1Chunk chunks[detail::kGarmentMaxChunks];
    for_chunks(g, edges, detail::kGarmentEdgeGrain, [&](std::size_t c, std::size_t lo, std::size_t hi) {
        // The chunk's running maximum in radians (degrees = radians * 180 /
        // pi is monotone, so the maximum converts to the maximum in degrees).
        G1Chunk out;
        double worst = 0.0, tan_worst = 0.0;
        for (std::size_t i = lo; i < hi; ++i) {
            const SharedEdge& e = g.network.edges[i];
            Result<double> r = detail::g1_worst_radians(g.network.patches[e.a], e.ea, g.network.patches[e.b], e.eb, e.reversed,
                                                        samples, worst, tan_worst);
            if (!r) {
                out.failed = i;
                break;
            }
            if (r.value() > worst) {
                worst = r.value();
                tan_worst = std::tan(worst);
            }
        }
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
    std::fill(g.margins.begin(), g.margins.end(), 0.0f);
    GarmentFrame f;
    double slide = 0.0;
    for (int it = 0;; ++it) {
        Result<AreaSolve> solved = hold_area(g, slide);
        if (!solved) return solved.error();
        slide = solved.value().slide;
        f.slide = slide;
        f.held_area_drift_percent = 100.0 * solved.value().drift;
        f.area_evaluations += solved.value().evaluations;
        f.region_trials += solved.value().region_trials;
        if (g.posed_body.empty()) break;
        const bool last = it >= g.body.surface_iterations;
        Result<double> nearest = check_surface(g, !last);
        if (!nearest) return nearest.error();
        f.min_surface_clearance = nearest.value();
        if (last || f.min_surface_clearance >= 0.5 * double(g.body.clearance)) break;
        f.surface_iterations = it + 1;
    }
    if (Status s = report(g, o, f); !s) return s.error();
    return f;
}

} // namespace gregfold
