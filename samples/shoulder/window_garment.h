// The garment the sample's arm wears, in both modes (the window and the
// headless run), through the core's garment runtime (gregfold/garment.h):
// the built-in sleeve (garment_from_sleeve) or a glTF garment (--garment:
// build_garment, placed on the body, then make_garment with its skin and
// _FOLD seam). Each frame update_sample_garment takes the arm's raise.
//
// Placing an imported garment (docs/gltf.md#placing-a-garment-on-the-sample):
// - by its skeleton, where a skin joint matches the body's upper arm: each
//   skin joint is named onto a body joint by --joint-map, else by its name
//   (case-insensitive, a Blender side suffix .L .R _l _r ignored): elbow,
//   forearm, lowerarm, lower_arm: forearm; hand, wrist: hand; upperarm,
//   upper_arm: upper_arm, else arm, else shoulder (the most specific wins,
//   so a clavicle "shoulder" stays with the torso); spine, chest, torso,
//   hips, pelvis, neck, root: torso. Of several candidates for one arm
//   joint, the one furthest along +x at rest (the side the sample raises).
//   The upper arm's rest position goes to the sample's shoulder; with a
//   forearm (or hand) matched too, the bone between them is turned onto the
//   sample's arm and scaled to its length; else the scale is the bounding
//   box's. The matched arm joints and the joints below them in the file's
//   hierarchy turn with the sample's arm, the others stay; each joint's
//   matrix is the sample's pose applied to the file's own rest pose and
//   inverse bind matrix (rest_joint_matrices).
// - else by a fit transform: a uniform scale taking the bounding box's
//   largest side to the built-in sleeve's length, and an offset taking the
//   box's top centre to the sleeve's (a garment thinner than the arm is laid
//   against the front of the arm and shoulder instead of through it, and
//   made no wider than the room between the arm's axis and the torso and
//   head: the 4.2-wide drape met the chest at rest and the head raised),
//   then bent round the upper arm's axis without stretch (laid flat, the
//   3.43-wide folded grid stood out beside the arm, a card across it raised);
//   the cage follows the arm by the sleeve's own skin weights down the arm.
//   A closed garment (no open edge: a ball, a pouch) cannot go round the
//   arm: threaded on it, the body's push throws its cloth out on both sides
//   (the UV sphere came out 35 x 44 units, G1 180 deg). It is laid against
//   the arm's front at the middle of the upper arm instead, its largest side
//   three of the arm's radii.
// - A skinned garment closed at its far end (a sleeve closed at the wrist)
//   is scaled to cover the hand: with the hand through the closed end, no
//   push of its boundary points can clear the cap, and the garment runtime's
//   surface re-runs raise their margins until the cloth flies off (the
//   fold_sleeve fixture came out 9.5 x 17 units).
// - --fit SCALE,X,Y,Z replaces either transform.
//
// The patches: the cage's Catmull-Clark limit surface by default where the
// build has OpenSubdiv (garments are modelled as subdivision cages: what
// the artist saw in Blender is the limit surface), else through the
// vertices; --surface chooses. The fold: the file's driver where it gives
// one (docs/gltf.md#extras), its amount, a length, scaled with the
// placement; else the sample's arm against its torso.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <gregfold/garment.h>

#include "options.h"

namespace shoulder {

struct SampleGarment {
    gregfold::Garment garment;
    std::vector<std::uint8_t> joint_is_arm; // per garment joint: 1 turns with the arm, 0 stays with the torso
    // Per garment joint: the placed rest joint matrix (placement x the file's
    // rest joint matrix x placement^-1), the pose applied on top of it;
    // empty when every joint's is the identity (the built-in sleeve, a
    // garment without a matched skin).
    std::vector<glm::mat4> rest;
    std::vector<glm::mat4> joints; // this frame's, one a garment joint
    std::vector<double> no_fold;   // a 0 drive a seam: the override while the fold is off
    std::string description;       // what it is, for the console
    std::vector<std::string> placement; // how an imported garment was placed, a line each (empty for the sleeve)
};

struct PlacementOptions {
    std::vector<std::pair<std::string, std::string>> joint_map; // file joint -> torso, upper_arm, forearm or hand
    bool fit = false;                                           // fit_scale and fit_offset replace the placement
    float fit_scale = 1.0f;
    glm::vec3 fit_offset{0.0f};
    SurfaceBuild surface = SurfaceBuild::automatic;
};

// The command line's --joint-map, --fit and --surface.
PlacementOptions placement_options(const Options& o);

// The built-in sleeve on the body (joint 0 the torso, 1 the arm).
gregfold::Result<SampleGarment> make_sleeve_garment();

// A glTF garment placed on the body (above). Two joints are added after the
// file's skin joints (torso, arm) for the body's capsules and the fold's
// driver. Errors name the file, and a --joint-map entry naming a joint the
// skin lacks or a body joint that is not one of the four.
gregfold::Result<SampleGarment> import_garment_on_body(const std::filesystem::path& path, const PlacementOptions& options);

// One frame for the arm at `raise_deg`; with `fold` false every seam's drive is 0.
gregfold::Result<gregfold::GarmentFrame> update_sample_garment(SampleGarment& g, double raise_deg, bool fold,
                                                               gregfold::GarmentUpdateOptions options = {});

// Where `net` is against the sample's upper arm at `raise_deg`: its
// bounding box, the box centre's distance from the upper arm's axis and the
// nearest and farthest control points' from the arm's surface (negative:
// inside; the farthest says whether it lies on the arm or stands off it).
struct ArmPlacement {
    glm::vec3 lo{0.0f}, hi{0.0f};
    double centre_to_axis = 0.0, nearest_to_surface = 0.0, farthest_to_surface = 0.0, arm_radius = 0.0;
};
ArmPlacement measure_on_arm(const gregfold::PatchNetwork& net, double raise_deg);
std::string describe(const ArmPlacement& p); // one line, "placed on the arm: ..."

} // namespace shoulder
