// The garment the window's arm wears, through the core's garment runtime
// (gregfold/garment.h) whichever it is: the built-in sleeve
// (garment_from_sleeve) or a glTF garment (--garment: build_garment, then
// make_garment with its skin and _FOLD seam). Each frame update_garment
// takes the arm's joint matrices (sleeve_joint_matrices) and nothing else,
// as the headless run does.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>

#include <gregfold/garment.h>

namespace shoulder {

struct WindowGarment {
    gregfold::Garment garment;
    std::vector<std::uint8_t> joint_is_arm; // per garment joint: 1 turns with the arm, 0 stays with the torso
    std::vector<glm::mat4> joints;          // this frame's, one a garment joint
    std::vector<double> no_fold;            // a 0 drive a seam: the override while the fold is off
    std::string description;                // what it is, for the console
};

// The built-in sleeve on the body (joint 0 the torso, 1 the arm).
gregfold::Result<WindowGarment> make_sleeve_garment();

// A garment from glTF. With a skin in the file, its joints drive the cage:
// those whose name contains "arm" turn with the arm, the others stay; two
// joints are added after them (torso, arm) for the body's capsules and the
// fold's driver. Without one, each control point follows the arm by the
// sleeve's skin weight down the arm. Errors name the file.
gregfold::Result<WindowGarment> import_window_garment(const std::filesystem::path& path);

// One frame for the arm at `raise_deg`; with `fold` false every seam's drive is 0.
gregfold::Result<gregfold::GarmentFrame> update_window_garment(WindowGarment& g, double raise_deg, bool fold);

} // namespace shoulder
