#include "window_garment.h"

#include <gregfold/garment_builder.h>
#include <gregfold/gltf.h>

#include "scene.h"

namespace shoulder {

namespace {

Error in_file(const std::filesystem::path& path, const Error& e) { return Error{e.code, path.string() + ": " + e.message}; }

// Without a skin in the file: torso and arm (joints 0 and 1) blended by the
// sleeve's weight down the arm at each control point's rest position.
std::vector<PointSkin> skin_down_the_arm(const PatchNetwork& rest) {
    std::vector<PointSkin> skin;
    skin.reserve(rest.patches.size() * kPatchPoints);
    for (const Patch& p : rest.patches) {
        for (const glm::vec3& q : p.points) {
            const float w = skin_weight(q);
            skin.push_back(PointSkin{glm::uvec4(0, 1, 0, 0), glm::vec4(1.0f - w, w, 0.0f, 0.0f)});
        }
    }
    return skin;
}

// The description for a built garment whose file joints come first
// (`file_joints` of them), the torso and the arm after them.
GarmentDesc imported_desc(const GarmentBuild& build, std::uint32_t file_joints) {
    GarmentDesc desc;
    desc.body = body_proxy();
    for (Capsule& c : desc.body.capsules) c.joint += file_joints;
    desc.skin_method = file_joints > 0 ? SkinMethod::linear_blend : SkinMethod::dual_quaternion;
    if (!build.fold.seam.empty()) {
        GarmentSeamDesc seam{build.fold, {}};
        seam.fold.lift_side = -sleeve_desc().axis; // the row nearer the shoulder lifts
        seam.driver.joint = file_joints + 1;
        seam.driver.reference_joint = file_joints;
        seam.driver.bone = seam.driver.reference = sleeve_desc().axis;
        desc.seams.push_back(std::move(seam));
    }
    return desc;
}

void size_frame_buffers(WindowGarment& g) {
    g.joints.assign(g.joint_is_arm.size(), glm::mat4(1.0f));
    g.no_fold.assign(g.garment.seams.size(), 0.0);
}

} // namespace

Result<WindowGarment> make_sleeve_garment() {
    Result<Sleeve> sleeve = make_sleeve(sleeve_desc());
    if (!sleeve) return sleeve.error();
    Result<Garment> garment = garment_from_sleeve(sleeve.value(), body_proxy());
    if (!garment) return garment.error();
    WindowGarment g;
    g.garment = std::move(garment.value());
    g.joint_is_arm = {0, 1};
    g.description = "the built-in sleeve, " + std::to_string(g.garment.rest.patches.size()) + " patches";
    size_frame_buffers(g);
    return g;
}

Result<WindowGarment> import_window_garment(const std::filesystem::path& path) {
    Result<GltfMesh> mesh = load_gltf(path);
    if (!mesh) return mesh.error();
    Result<GarmentBuild> built = build_garment(mesh.value().mesh);
    if (!built) return in_file(path, built.error());
    const std::vector<std::string>& names = mesh.value().skin.joint_names;
    const bool file_skin = !built.value().skin.empty() && !names.empty();
    WindowGarment g;
    if (file_skin) {
        for (const std::string& name : names) g.joint_is_arm.push_back(name.find("arm") != std::string::npos ? 1 : 0);
    }
    const auto file_joints = std::uint32_t(g.joint_is_arm.size());
    g.joint_is_arm.push_back(0); // torso
    g.joint_is_arm.push_back(1); // arm
    const GarmentDesc desc = imported_desc(built.value(), file_joints);
    const std::vector<PointSkin> skin = file_skin ? built.value().skin : skin_down_the_arm(built.value().network);
    Result<Garment> garment = make_garment(built.value().network, skin, desc);
    if (!garment) return in_file(path, garment.error());
    g.garment = std::move(garment.value());
    const std::string seam = desc.seams.empty() ? std::string("no _FOLD seam")
                                                : std::to_string(desc.seams[0].fold.seam.size()) + " seam edges from _FOLD";
    const std::string skin_note = file_skin ? std::to_string(file_joints) + " skin joints drive the cage" : "no skin";
    g.description = path.string() + ", " + std::to_string(g.garment.rest.patches.size()) + " patches, " + seam + ", " +
                    skin_note;
    size_frame_buffers(g);
    return g;
}

Result<GarmentFrame> update_window_garment(WindowGarment& g, double raise_deg, bool fold) {
    const std::array<glm::mat4, 2> body = sleeve_joint_matrices(pose_of(raise_deg));
    for (std::size_t j = 0; j < g.joints.size(); ++j) g.joints[j] = body[g.joint_is_arm[j]];
    GarmentUpdateOptions options;
    if (!fold) options.drive_override = g.no_fold;
    return update_garment(g.garment, g.joints, options);
}

} // namespace shoulder
