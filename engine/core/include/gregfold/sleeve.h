// gregfold/sleeve.h: a sleeve garment that follows the arm and folds at the
// shoulder, past the seed's limits (docs/fold.md#seed-limits: "more patches
// and more moved points"; docs/fold.md#sleeve): a closed tube of Gregory patches around a rounded arm, a
// fold seam along a whole ring of shared edges, the seed's treatment applied
// per seam vertex in the surface's own frame, the fold amount varying
// smoothly around the arm, and the cloth's area held to its rest value.
//
// Per frame, update_sleeve() (allocation-free):
//   1. follows the body: every control point is rotated about the shoulder
//      joint by its skin weight times the arm's raise angle (a rotation
//      about one joint, so blending angles never collapses the tube);
//   2. folds: at each seam vertex V with S0-side crossing point A (the row
//      above) and S1-side B (the row below), A moves by
//      t_k |A - V| (d + lift_ratio n), d the unit cross-seam tangent from S0
//      into S1, n the outward normal; then B = 2V - A (the seam correction,
//      b0 = -a0). t_k = max_fold * drive * ((1 + cos theta_k) / 2)^fold_spread,
//      theta_k the angle of the vertex from the `lateral` side;
//   3. holds the area: the rings beyond the two seam rows slide towards the
//      seam along the arm by lambda, solved by the secant method so that the
//      seam rows' area equals its rest value (the seed's one-step length
//      correction leaves several percent);
//   4. reconnects every shared edge G1 (connect_all with a precomputed plan).
#pragma once

#include "gregfold/core_export.h"
#include "gregfold/packed_types.h"

#include <cstdint>
#include <numbers>
#include <vector>

#include <glm/vec3.hpp>

#include "gregfold/fold_driver.h"
#include "gregfold/network.h"
#include "gregfold/result.h"

namespace gregfold {

// The defaults are the sleeve the tests and benchmarks use. max_fold 3 puts A
// two steps past the seam at a full drive. The shoulder sample moves it onto
// its body's shoulder, has its top ring follow the shoulder fully, shortens
// the first row and folds further and earlier in the raise
// (docs/fold.md#the-samples-fold).
struct SleeveDesc {
    PackedVec3 top_center{0.0f, -0.3f, 0.0f}; // centre of the shoulder-end ring, rest pose
    PackedVec3 axis{0.0f, -1.0f, 0.0f};       // unit, from the shoulder down the arm at rest
    PackedVec3 lateral{1.0f, 0.0f, 0.0f};     // unit, normal to axis: where the fold is deepest
    float radius = 1.05f;
    float length = 4.2f;
    int around = 8;   // patches around the arm, >= 4
    int along = 3;    // rows along it, >= 2
    // Each row's length from the shoulder end down: empty, length / along
    // each; else `along` positive lengths summing to `length`. A shorter
    // first row puts the seam, and so the fold, nearer the shoulder
    // (docs/fold.md#sleeve-geometry).
    std::vector<float> row_lengths;
    int fold_row = 1; // the seam is the ring between rows fold_row - 1 (lifts) and fold_row (tucks), 1..along-1
    float lift_ratio = 0.2f; // the seed's x : y = 5 : 1
    bool seam_correction = true; // step 2's B = 2V - A; off, B stays where the body put it (no tuck)
    float max_fold = 3.0f;   // fold amount at drive 1, in units of |A - V|
    float fold_spread = 1.0f; // the fold weight around the arm: ((1 + cos theta) / 2)^fold_spread
    // Skinning: weight top_weight at the shoulder-end ring rising smoothly to
    // 1 over blend_length along the arm (the rows past the seam must be at 1).
    float skin_top_weight = 0.75f;
    float skin_blend_length = 2.8f; // over the two seam rows
    // garment_from_sleeve's driver on the arm's raise (docs/fold.md#fold-drivers):
    // the drive goes from 0 at drive_from to 1 at drive_to (radians) along
    // drive_curve. The defaults are linear over 0..180 degrees.
    DriveCurve drive_curve = DriveCurve::linear;
    float drive_from = 0.0f;
    float drive_to = std::numbers::pi_v<float>;
};

struct ArmPose {
    PackedVec3 joint{0.0f};                  // the shoulder joint
    PackedVec3 rotation_axis{0.0f, 0.0f, 1.0f}; // unit
    float angle = 0.0f;                     // radians; the raise
};

struct Sleeve {
    SleeveDesc desc;
    int rings = 0, columns = 0;          // lattice of 4x4 control points: (3 along + 1) x (3 around)
    std::vector<PackedVec3> rest;         // lattice at rest, ring-major
    std::vector<PackedVec3> lattice;      // this frame's lattice
    std::vector<float> ring_weight;      // skin weight per ring
    std::vector<float> fold_weight;      // per seam vertex (around)
    PatchNetwork network;                // this frame's patches, patch = row * around + column
    ConnectPlan plan;
    // Rows 0..fold_row + 2, where step 3 iterates: the rows past them move
    // rigidly, so these decide the seam rows' area.
    PatchNetwork seam_rows;
    ConnectPlan seam_rows_plan;
    double rest_area = 0.0;              // area of rows 0..fold_row at rest

    int around() const { return desc.around; }
};

// Builds the sleeve at rest: a tube of Bezier patches (cubic arcs around)
// and its shared edges. Errors name the field out of range.
GREGFOLD_CORE_API Result<Sleeve> make_sleeve(const SleeveDesc& desc);

struct SleeveUpdate {
    double fold_amount = 0.0;  // max_fold * drive
    double slide = 0.0;        // lambda of step 3
    int area_iterations = 0;
    double area_drift = 0.0;   // (area - rest) / rest of rows 0..fold_row, after step 3
};

// One frame: body, fold (drive in [0, 1], clamped), area, reconnection.
// The result is in sleeve.network.
GREGFOLD_CORE_API Result<SleeveUpdate> update_sleeve(Sleeve& sleeve, const ArmPose& pose, double drive);

} // namespace gregfold
