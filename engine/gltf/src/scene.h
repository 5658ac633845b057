// Internal to gregfold::gltf: which meshes an import takes, and where
// (docs/gltf.md#scene-and-nodes, docs/gltf.md#node-trees).
// glTF nodes must form disjoint strict trees (a node has at most one parent
// and is not its own ancestor, a scene lists each root once and only
// roots); that is checked for every node before anything is visited, so
// the traversal visits each node once, with an explicit stack: any depth
// is fine, and nothing is visited once per path.
#pragma once

#include <string>
#include <vector>

#include <glm/mat4x4.hpp>

#include "gregfold/gltf.h"
#include "import_detail.h"
#include "tinygltf_include.h"

namespace gregfold::gltf_detail {

struct MeshInstance {
    int node = -1;   // -1: a mesh imported without a node (a file with no scenes and no node with a mesh)
    int mesh = 0;
    int skin = -1;
    glm::mat4 world{1.0f};
};

// Each node's parent (-1 for none), the nodes checked to form strict trees
// (docs/gltf.md#node-trees).
Result<std::vector<int>> node_parents(const tinygltf::Model& model, const fs::path& path);

// A node's local transform: its TRS (rotation normalised; a zero quaternion
// is the identity) and its local matrix, every value checked to be a finite
// float.
Result<GltfSkeletonNode> node_transform(const fs::path& path, const tinygltf::Node& node, int ni);

// T * R * S (docs/gltf.md#skeleton).
glm::mat4 trs_matrix(const GltfTrs& t);

// The meshes (all, or those named `only`) of the default scene, depth first,
// node transforms composed. Without scenes: the nodes that have no parent;
// and if no node has a mesh, every mesh once, untransformed.
Result<std::vector<MeshInstance>> mesh_instances(const tinygltf::Model& model, const fs::path& path, const std::string& only);

} // namespace gregfold::gltf_detail
