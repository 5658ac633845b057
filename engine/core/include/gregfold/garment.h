// gregfold/garment.h: the garment runtime. One Garment owns everything a
// frame needs, and update_garment() turns joint matrices into a connected,
// folded, body-clear patch network (docs/fold.md#garment-runtime):
//
//   1. skin: the rest cage follows the joints (linear blend, skinning.h, or
//      blended rigid motions, dual_quaternion_skinning.h), and is pushed out
//      of the body so that the fold is made on cloth lying on it;
//   2. fold: each fold seam (network_fold.h) at the drive its driver reads
//      from the pose (fold_driver.h), or an explicit override;
//   3. body: every boundary control point outside the collision proxy
//      (body.h) by a clearance, copies of a shared point moved alike, each
//      seam vertex with its two crossing points as one piece (the fold's
//      layers keep their order);
//   4. area: the cloth beyond the seams slides towards them by the amount
//      that returns the area around the seams to rest (secant), steps 3 and
//      5 re-run at each trial;
//   5. connect_all (a plan made once) makes every shared edge G1;
//   then the tessellated surface is checked against the proxy, and where a
//   sample is nearer than the clearance the points around it are held
//   further out and steps 3-5 run again.
//
// After make_garment, update_garment allocates nothing. Its per-patch and
// per-point steps run in chunks through plan.parallel_for when the host
// sets one: chunks and the order their results are combined in depend only
// on the garment, so the result is bitwise that of one thread.
#pragma once

#include "gregfold/core_export.h"
#include "gregfold/packed_types.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "gregfold/body.h"
#include "gregfold/dual_quaternion_skinning.h"
#include "gregfold/fold_driver.h"
#include "gregfold/garment_builder.h"
#include "gregfold/network.h"
#include "gregfold/network_fold.h"
#include "gregfold/result.h"
#include "gregfold/skinning.h"
#include "gregfold/sleeve.h"

namespace gregfold {

enum class SkinMethod : std::uint8_t {
    linear_blend,    // skin_points: the glTF convention; joints that turn far apart shrink the points they share
    dual_quaternion, // skin_points_dual_quaternion: rigid per point; joint matrices must be rigid
};

struct BodyConstraintDesc {
    std::vector<Capsule> capsules; // empty: no body
    float clearance = 0.02f;       // the cloth's thickness: boundary points and surface held this far outside (> 0)
    // Per patch side, for the check against the tessellated surface (2..64);
    // 6 missed a sag 0.55% of the arm's radius deep on the lip (docs/fold.md#body-constraint).
    int surface_samples = 8;
    int surface_iterations = 6;    // re-runs of steps 3-5 at most when the surface is too near (0..32)
    // The held patches' surface sampled at the area step's first trial, their
    // margins raised there as the check would raise them, so that a frame
    // seldom re-runs (docs/fold.md#held-patches-sampled-first); only where
    // surface_iterations > 0. Off: margins come from the check after the
    // area step alone.
    bool sample_held_first = true;
};

struct GarmentSeamDesc {
    NetworkFoldDesc fold;
    JointAngleDriver driver;
};

struct GarmentDesc {
    std::vector<GarmentSeamDesc> seams;
    BodyConstraintDesc body;
    SkinMethod skin_method = SkinMethod::linear_blend;
    bool hold_area = true;
};

struct GarmentSeam {
    NetworkFold fold;
    JointAngleDriver driver;
};

// Every copy of each shared boundary point, found at creation by bitwise
// position at rest: group g is refs[start[g] .. start[g + 1]).
struct PointGroups {
    std::vector<std::uint32_t> start;
    std::vector<PointRef> refs;
    std::vector<std::uint32_t> slot_group; // patch * 16 + grid slot (i + 4 j) -> group; kNoGroup for interior slots
    static constexpr std::uint32_t kNoGroup = 0xffffffffu;

    std::size_t size() const { return start.empty() ? 0 : start.size() - 1; }
};

// The area step's plan (docs/fold.md#area-hold), made once.
struct AreaHoldPlan {
    // The slide starts S control-point steps from the seams: S = 3 (the seam
    // patches' far boundaries), or a reach's band_steps (docs/fold.md#fold-reach).
    std::vector<std::uint32_t> slide_groups; // groups S or more steps from a seam (with a reach: more than 3)
    std::vector<PackedVec3> slide_rest;       // per slide group: unit direction towards the seam, at rest
    std::vector<float> slide_weight;         // per slide group: its share of the slide, fading in from 3 steps to S (slide-ramp); empty: all 1
    // The twins connect_all never writes (of edges not in network.edges: open
    // boundaries, creases): after each trial's slide each moves as the grid
    // beside it (docs/fold.md#area-hold). Patch p's are
    // [twin_start[p], twin_start[p + 1]); twin_point = patch * 20 + canonical
    // index; twin_grid[3 k .. 3 k + 2]: the canonical indices of the boundary
    // point beside twin k on its edge, the point beside it on the edge crossing
    // at the nearer end, and that end's corner. twin_start empty: none.
    std::vector<std::uint32_t> twin_start, twin_point;
    std::vector<std::uint8_t> twin_grid;
    std::vector<std::uint32_t> held_patches; // patches with a point within S steps of a seam (with a reach: all): their area is held
    std::vector<std::uint32_t> free_patches; // the others
    double rest_area = 0.0;                  // of held_patches, the 4 x 4 on 2 x 2 rule
    double seam_length = 0.0;                // all seams, rest
    double max_slide = 0.0;                  // half the band across the seam (S / 3 patches)
    bool hold_all = false;                   // with a reach: every patch held, every trial on the whole garment
};

// How the body constraint moves the points around each fold seam, made once
// (docs/fold.md#body-constraint): at each seam vertex V its crossing points
// A and B move with it as one piece, so the fold's layers keep their order
// when the body pushes the fold out; the seam's edge points between two
// vertices follow them; every other group is pushed on its own.
struct BodyConstraintPlan {
    struct Cluster {
        std::array<std::uint32_t, 3> groups; // V, A, B
    };
    struct Follower {
        std::uint32_t group;
        std::uint32_t from, to; // clusters at the seam edge's two ends
        float t;                // share of `to`'s move: 1/3 or 2/3
    };
    std::vector<Cluster> clusters;
    std::vector<Follower> followers;
    std::vector<std::uint8_t> moved_with_fold; // per group: 1 when a cluster or a follower moves it
};

// What the area step's trials need (docs/fold.md#area-hold): a trial only
// yields the held patches' area, and after connect_all a patch's points
// depend only on the points, before it, of the patches sharing a vertex with
// it (vertex planes read their own vertex's corners; an edge reads its two
// patches' boundary points, which no other edge changes while every copy of
// a shared point is bitwise the same). So a trial copies, slides, pushes and
// connects this region alone, and only the last one runs on everything.
struct TrialRegion {
    ConnectPlan plan;                     // the vertices of held patches' corners, in connect_all's order, their corners in its order
    std::vector<std::uint32_t> patches;   // every patch at one of those vertices
    std::vector<std::uint32_t> edges;     // the edges with a held patch, in connect_all's order
    std::vector<std::uint32_t> groups;    // the groups with a point in `patches`
    // group i's copies in `patches`: refs[ref_start[i] .. ref_start[i + 1]) (a group on the region's
    // edge also has copies outside it, which a region trial leaves alone)
    std::vector<std::uint32_t> ref_start;
    std::vector<PointRef> refs;
    // Per copy in `refs` after its group's first: that first copy's point and
    // its own, each as patch * 20 + canonical index (the pairs a region
    // trial checks are bitwise the same, with no loop of its own a group).
    std::vector<std::array<std::uint32_t, 2>> copy_pairs;
    // Scratch for a surface re-run's first trial (docs/fold.md#area-hold),
    // sized with the region: the held patches' points at its start, and the
    // entries of area.held_patches it changed (their patches and areas).
    std::vector<Patch> held_points;
    std::vector<std::uint32_t> changed_at, changed_patches;
    std::vector<double> changed_areas;
};

struct Garment {
    PatchNetwork rest;    // bind pose, connected
    PatchNetwork network; // this frame's result
    ConnectPlan plan;
    std::vector<PointSkin> skin; // 20 a patch, canonical order
    SkinMethod skin_method = SkinMethod::linear_blend;
    std::vector<GarmentSeam> seams;
    BodyConstraintDesc body;
    bool hold_area = true;
    std::size_t joint_count = 0; // joint_matrices must hold at least this many (the skin, drivers and capsules name them)
    PointGroups groups;
    // Boundary points of curves two patches share bitwise at rest without a
    // SharedEdge (a crease the mesh marks): after each connect_all each
    // `to` takes its `from`, so the curve stays one (docs/fold.md#creases-stay-closed).
    struct CreaseCopy {
        PointRef from, to;
    };
    std::vector<CreaseCopy> crease_copies;
    AreaHoldPlan area;
    BodyConstraintPlan constraint;
    TrialRegion region;
    double rest_total_area = 0.0;

    // Per-frame buffers, sized by make_garment.
    PatchNetwork folded;                      // skinned, pushed out, folded: where each area trial starts (patches only)
    std::vector<DualQuaternion> joint_motions; // this frame's; their signs follow the last frame's (docs/fold.md#skinning-the-cage)
    std::vector<PosedCapsule> posed_body;
    std::vector<float> margins;               // group * capsules + capsule: held this much further out than the clearance
    std::vector<float> margins_before;        // before a re-run's raise: put back when the re-run did not help
    bool margins_raised = false;              // a check may have left a margin above 0: the next frame clears them
    std::vector<PackedVec3> cluster_move;      // per cluster, this trial
    bool clusters_apart = false;              // no group in two clusters: their pushes can be taken at once
    double held_area = 0.0;                   // of area.held_patches, this trial
    std::vector<PackedVec3> slide_direction;   // per slide group, this frame
    // A whole trial copies, slides and reads each group's point in one pass
    // over the patches (docs/fold.md#garment-runtime): slot_slide[patch * 16 +
    // grid slot] indexes area.slide_groups (kNoGroup: not slid); the groups
    // first copied in patch p are [patch_groups[p], patch_groups[p + 1]);
    // group_position is each group's point after the slide (this trial).
    std::vector<std::uint32_t> slot_slide, patch_groups;
    std::vector<PackedVec3> group_position;
    // Per group (with patch_groups): the grid slot of its first copy, its
    // lowest slot in its first patch, which group_position is read from
    // (50 KB where slot_group is 640 KB: those passes are bound by memory).
    std::vector<std::uint8_t> group_slot;
    // The skin's distinct entries (bitwise), each blended once a frame for
    // dual-quaternion skinning: point_class[patch * 20 + point] and
    // slide_class[slide group] index them.
    std::vector<PointSkin> skin_classes;
    std::vector<std::uint32_t> point_class, slide_class;
    std::vector<std::uint32_t> block_class; // per 64 entries of point_class: their one class, or 0xffffffff (several)
    std::vector<DualQuaternion> class_motion;
    std::vector<PackedVec3> class_translation;
    SurfaceSampler sampler;                   // its basis; one patch's samples
    // The surface check's samples, one patch's worth per chunk of patches
    // (chunks run at once on the host's threads).
    std::vector<PackedVec3> chunk_positions, chunk_normals;
    std::vector<double> surface_bounds;       // patch * capsules + capsule: the surface check's bound (+infinity: done or not looked at)
    std::vector<double> point_bounds;         // per patch, the last check's: below each of its control points' distances to the body
    std::vector<double> patch_areas;          // per entry of area.held_patches or area.free_patches, this trial
    std::vector<double> drives, fold_amounts; // per seam, this frame
};

// Errors name the problem: a network make_connect_plan rejects, a skin of
// the wrong size or with non-finite or negative weights, a bad capsule or
// clearance, a seam make_network_fold rejects, a bad driver.
GREGFOLD_CORE_API Result<Garment> make_garment(const PatchNetwork& rest, std::span<const PointSkin> skin, const GarmentDesc& desc);

// The procedural sleeve as a garment: its network, its ring seam as a
// NetworkFold (fold weights, max_fold and lift_ratio from the sleeve), a
// two-joint skin (joint 0 the torso, joint 1 the arm; each ring's weight on
// the arm is the sleeve's ring weight) and a driver on the arm's raise
// (SleeveDesc's drive_curve from drive_from to drive_to degrees: by default
// linear, 0 at 0 and 1 at 180; the shoulder sample front-loads it).
GREGFOLD_CORE_API Result<Garment> garment_from_sleeve(const Sleeve& sleeve, const BodyConstraintDesc& body,
                                    SkinMethod skin_method = SkinMethod::dual_quaternion);

// The joint matrices garment_from_sleeve's skin expects for an ArmPose:
// the torso still, the arm turned about the shoulder joint.
GREGFOLD_CORE_API std::array<glm::mat4, 2> sleeve_joint_matrices(const ArmPose& pose);

struct GarmentFromBuildDesc {
    PackedVec3 lift_side{0.0f, 1.0f, 0.0f}; // of each seam edge's patches, the one further this way lifts
    JointAngleDriver driver;
    BodyConstraintDesc body;
    SkinMethod skin_method = SkinMethod::linear_blend;
};

// A built garment (garment_builder.h) with its skin and, when the mesh
// painted one, its fold seam. Errors when the build has no skin.
GREGFOLD_CORE_API Result<Garment> garment_from_build(const GarmentBuild& build, const GarmentFromBuildDesc& desc);

// The frame's figures (GarmentFrame) cost more than the rest of the frame
// together at 10,000 patches (docs/fold.md#garment-runtime): a host that
// does not show them every frame turns them off here, or on most frames.
struct GarmentUpdateOptions {
    std::span<const double> drive_override; // empty: the drivers; else one drive a seam (tests, tools)
    int g1_samples = 3;                      // points an edge (ends and middle) for the G1 figure (0: not measured)
    bool measure_area = true;                // the whole garment's area drift (false: area_drift_percent is NaN)
    bool measure_point_clearance = true;     // min_point_clearance (false: NaN)
    // Empty, or one patch for each of the network's: the frame's control
    // points are also written there (the host's mapped upload region, say),
    // by the last pass that reads them (the surface check's bounds, on the
    // host's threads; without a body, a copy at the end), so the host need
    // not read the 2.4 MB of a 10,000-patch network again to upload it.
    // Bitwise garment.network's after a frame that succeeds; unspecified
    // after one that fails (docs/fold.md#garment-runtime). A size other
    // than the network's is an error; the network's own patches, nothing
    // to copy.
    std::span<Patch> upload;
};

struct GarmentFrame {
    double max_g1_error_degrees = 0.0;  // over every shared edge, g1_samples points each
    double area_drift_percent = 0.0;    // whole garment, (area - rest) / rest
    double held_area_drift_percent = 0.0; // the area step's patches, what it solves for
    // Smallest signed distances to the proxy's surface (negative: inside), of
    // any control point and of any surface sample of the pairs (patch,
    // capsule) the check looks at: those where the ball about the patch's
    // centre holding its control points comes within the clearance. Exact,
    // though most of those pairs are bounded, not sampled (docs/fold.md#surface-bound).
    double min_point_clearance = std::numeric_limits<double>::infinity();
    double min_surface_clearance = std::numeric_limits<double>::infinity();
    double slide = 0.0;                 // the area step's solution
    int area_evaluations = 0;
    int region_trials = 0;              // of them, run on the held patches' region alone (TrialRegion)
    int surface_iterations = 0;         // re-runs of steps 3-5
    std::span<const double> drives;       // per seam, 0..1 (into the garment; valid until the next update)
    std::span<const double> fold_amounts; // per seam, max_fold * drive
};

// One frame. joint_matrices: joint_count or more skinning matrices (pose x
// inverse bind). The result is in garment.network. Errors (joint index out
// of range, non-finite or, for dual_quaternion, non-rigid matrices, an
// override of the wrong size) leave the network as it was.
GREGFOLD_CORE_API Result<GarmentFrame> update_garment(Garment& garment, std::span<const glm::mat4> joint_matrices,
                                    const GarmentUpdateOptions& options = {});

} // namespace gregfold
