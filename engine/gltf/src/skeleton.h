// Internal to gregfold::gltf: a skin's skeleton (its joints and their
// ancestors, with rest transforms) and the animations that move it, read
// and checked whole so that posing them can never fail on the file's data
// (docs/gltf.md#skeleton, docs/gltf.md#animations).
#pragma once

#include <string>
#include <vector>

#include <glm/mat4x4.hpp>

#include "accessor.h"
#include "gregfold/gltf.h"
#include "import_detail.h"
#include "tinygltf_include.h"

namespace gregfold::gltf_detail {

// Fills skin.nodes, skin.joint_nodes and skin.world_to_mesh for skin.skin,
// whose joints are already checked to exist. mesh_node (a node index) and
// mesh_world are the skinned mesh instance the import transformed.
Status read_skeleton(const tinygltf::Model& model, const fs::path& path, int mesh_node, const glm::mat4& mesh_world, GltfSkinInfo& skin);

// Every animation with a channel on a node of skin.nodes; channels on other
// nodes, and morph-target weights, are skipped with a warning.
Status read_animations(const Reader& reader, const GltfSkinInfo& skin, std::vector<GltfAnimation>& out, std::vector<std::string>& warnings);

} // namespace gregfold::gltf_detail
