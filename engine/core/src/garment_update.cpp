// update_garment: one frame of the garment runtime (docs/fold.md#garment-runtime).
// Everything here runs on buffers make_garment sized: no allocation unless
// an error message is built.
#include "gregfold/garment.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "garment_area.h"

namespace gregfold {
namespace {

Error bad(ErrorCode code, const std::string& what) { return Error{code, "update_garment: " + what}; }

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
        if (Status s = skin_points_dual_quaternion(g.rest.patches, g.skin, g.joint_motions, g.folded.patches); !s) return s;
    } else if (Status s = skin_points(g.rest.patches, g.skin, joints, g.folded.patches); !s) {
        return s;
    }
    if (!g.posed_body.empty()) push_each(g, g.folded, false);
    // The area step's slide directions. Neighbouring groups mostly have
    // bitwise the same skin (a ring's points): their dual-quaternion blend is
    // made once, the same operations on the same inputs as blending each.
    const PointSkin* last = nullptr;
    DualQuaternion q;
    for (std::size_t i = 0; i < g.area.slide_groups.size(); ++i) {
        const PointRef& r = g.groups.refs[g.groups.start[g.area.slide_groups[i]]];
        const PointSkin& skin = g.skin[std::size_t(r.patch) * kPatchPoints + r.point];
        if (g.skin_method != SkinMethod::dual_quaternion) {
            g.slide_direction[i] = skinned_direction(g, skin, joints, g.area.slide_rest[i]);
            continue;
        }
        if (last == nullptr || std::memcmp(last, &skin, sizeof(PointSkin)) != 0) {
            q = blend(skin, g.joint_motions);
            last = &skin;
        }
        const glm::vec3 d = transform_direction(q, g.area.slide_rest[i]);
        const float l = glm::length(d);
        g.slide_direction[i] = l > 0.0f ? d / l : g.area.slide_rest[i]; // as skinned_direction
    }
    return {};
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
    for (std::uint32_t group = 0; group < g.groups.size(); ++group) {
        const std::uint32_t first = g.groups.start[group], end = g.groups.start[group + 1];
        const glm::vec3 p = at(net, g.groups.refs[first]);
        const std::span<const float> margins = with_margins ? margins_of(g, group) : std::span<const float>();
        const glm::vec3 q = push_out(g.posed_body, p, g.body.clearance, margins);
        if (q == p) continue;
        for (std::uint32_t i = first; i < end; ++i) at(net, g.groups.refs[i]) = q;
    }
}

// 3. The body constraint after the fold (docs/fold.md#body-constraint):
// each fold cluster (V, A, B) moves as one by the largest push any of its
// points needs, the seam's edge points follow, then every group is pushed
// on its own (a no-op for the clusters unless their normals differ).
void push_out_of_body(Garment& g) {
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
    push_each(g, g.network, true);
}

// One trial of the area step at slide lambda, from the folded cage: slide,
// body, connect; returns (held area - rest) / rest (docs/fold.md#area-hold).
Result<double> trial(Garment& g, double lambda) {
    std::copy(g.folded.patches.begin(), g.folded.patches.end(), g.network.patches.begin());
    for (std::size_t i = 0; lambda != 0.0 && i < g.area.slide_groups.size(); ++i) {
        const std::uint32_t group = g.area.slide_groups[i];
        const glm::vec3 step = float(lambda) * g.slide_direction[i];
        for (std::uint32_t k = g.groups.start[group]; k < g.groups.start[group + 1]; ++k) at(g.network, g.groups.refs[k]) += step;
    }
    push_out_of_body(g);
    if (Result<ConnectReport> r = connect_all(g.network, g.plan); !r) return bad(r.error().code, r.error().message);
    const detail::PackedAreaRule& rule = detail::packed_area_rule();
    g.held_area = 0.0;
    for (std::uint32_t p : g.area.held_patches) g.held_area += detail::packed_patch_area(g.network.patches[p], rule);
    return g.area.held_patches.empty() ? 0.0 : (g.held_area - g.area.rest_area) / g.area.rest_area;
}

struct AreaSolve {
    double slide = 0.0, drift = 0.0;
    int evaluations = 0;
};

// 4. The secant of docs/fold.md#area-hold, from `start` (the previous
// surface iteration's answer, 0 at first). The network ends at its last trial.
Result<AreaSolve> hold_area(Garment& g, double start) {
    AreaSolve out;
    double l0 = start;
    Result<double> e0 = trial(g, l0);
    if (!e0) return e0.error();
    double f0 = e0.value();
    out = {l0, f0, 1};
    const bool active = g.hold_area && !g.area.slide_groups.empty() && g.area.seam_length > 0.0;
    if (!active || std::abs(f0) <= 2e-5) return out;
    const double limit = g.area.max_slide;
    // The held patches lose about two seam lengths of area per unit of slide
    // (one at each side's far boundary), as on the sleeve.
    double l1 = std::clamp(l0 + f0 * g.area.rest_area / (2.0 * g.area.seam_length), -limit, limit);
    for (int it = 0; it < 8; ++it) {
        Result<double> e1 = trial(g, l1);
        if (!e1) return e1.error();
        const double f1 = e1.value();
        out = {l1, f1, out.evaluations + 1};
        if (std::abs(f1) <= 2e-5 || f1 == f0) break;
        const double next = std::clamp(l1 - f1 * (l1 - l0) / (f1 - f0), -limit, limit);
        l0 = l1;
        f0 = f1;
        l1 = next;
    }
    return out;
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
        float& margin = g.margins[std::size_t(group) * g.posed_body.size() + capsule];
        margin = std::max(margin, float(held));
    }
}

// The surface against the body: patches whose control hull (inside a
// sphere about their centre) is clear of a capsule by the clearance are
// not sampled for it. Returns the smallest signed distance of a sample.
Result<double> check_surface(Garment& g, bool raise) {
    double nearest = std::numeric_limits<double>::infinity();
    const int n = g.body.surface_samples;
    const double aim = g.body.clearance;
    for (std::uint32_t p = 0; p < g.network.patches.size(); ++p) {
        const Patch& patch = g.network.patches[p];
        glm::vec3 centre(0.0f);
        for (const glm::vec3& q : patch.points) centre += q;
        centre /= float(kPatchPoints);
        float reach = 0.0f;
        for (const glm::vec3& q : patch.points) reach = std::max(reach, glm::length(q - centre));
        bool sampled = false;
        for (std::size_t k = 0; k < g.posed_body.size(); ++k) {
            const PosedCapsule& c = g.posed_body[k];
            if (double(signed_distance(c, centre) - reach) > aim) continue;
            if (!sampled) {
                const Status ok = evaluate_grid(g.sampler.basis, std::span(&patch, 1), g.sampler.positions, g.sampler.normals);
                if (!ok) return bad(ok.error().code, "patch " + std::to_string(p) + ": " + ok.error().message);
                sampled = true;
            }
            for (int s = 0; s < n * n; ++s) {
                const double d = double(signed_distance(c, g.sampler.positions[std::size_t(s)]));
                nearest = std::min(nearest, d);
                if (raise && d < aim) raise_margins(g, p, double(s % n) / double(n - 1), double(s / n) / double(n - 1), k, aim - d);
            }
        }
    }
    return nearest;
}

// The frame's figures (after the last connect_all).
Status report(Garment& g, const GarmentUpdateOptions& o, GarmentFrame& f) {
    const detail::PackedAreaRule& rule = detail::packed_area_rule();
    double area = g.held_area; // the last trial's
    for (std::uint32_t p : g.area.free_patches) area += detail::packed_patch_area(g.network.patches[p], rule);
    f.area_drift_percent = 100.0 * (area - g.rest_total_area) / g.rest_total_area;
    for (const Patch& p : g.network.patches) {
        for (const glm::vec3& q : p.points) {
            f.min_point_clearance = std::min(f.min_point_clearance, double(signed_distance(g.posed_body, q).distance));
        }
    }
    for (std::size_t i = 0; o.g1_samples > 0 && i < g.network.edges.size(); ++i) {
        const SharedEdge& e = g.network.edges[i];
        Result<double> r = g1_error_degrees(g.network.patches[e.a], e.ea, g.network.patches[e.b], e.eb, e.reversed, o.g1_samples);
        if (!r) return bad(r.error().code, "edges[" + std::to_string(i) + "]: " + r.error().message);
        f.max_g1_error_degrees = std::max(f.max_g1_error_degrees, r.value());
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
