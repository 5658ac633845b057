// gregfold/gltf.h: garment meshes from glTF 2.0 (.gltf with external or
// embedded buffers, and .glb), for gregfold/garment_builder.h.
//
// Part of the gregfold::gltf target (it adds tinygltf); gregfold::core does
// not depend on it. glTF files are untrusted input: every index, offset and
// count is checked before it is used, and every problem is an Error naming
// the file and the mesh, primitive, accessor or index at fault.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>

#include "gregfold/mesh.h"
#include "gregfold/result.h"

namespace gregfold {

struct GltfOptions {
    std::string mesh;                                    // only the mesh of this name; empty: every mesh in the default scene
    std::uint64_t max_file_bytes = std::uint64_t(1) << 30; // the file and each external buffer
    std::size_t max_elements = 20'000'000;                 // per accessor: larger counts are refused before allocating
};

struct GltfSkinInfo {
    std::vector<std::string> joint_names;   // of the first skin used by an imported node
    std::vector<glm::mat4> inverse_bind;    // one per joint (identity when the file gives none)
};

struct GltfMesh {
    TriangleMesh mesh;       // all imported primitives, node transforms applied, world space
    std::size_t primitives = 0;
    GltfSkinInfo skin;       // empty when no imported node is skinned
    std::vector<std::string> warnings;
};

// Loads the triangles of every mesh primitive reachable from the default
// scene (or of the named mesh), with node transforms applied. POSITION is
// required; NORMAL, TEXCOORD_0, JOINTS_0 and WEIGHTS_0 are used when present
// on every primitive.
//
// Marking folds: a custom vertex attribute `_FOLD` (SCALAR, float or
// normalized integer) paints a fold weight 0..1 per vertex (0 where a
// primitive has none); the edges between two painted vertices form the fold
// seam (GarmentBuild::fold), each vertex's weight its share of the fold. Indices of any component type, or none; byte strides;
// sparse accessors. Primitive modes other than triangles are errors.
// External URIs must stay inside the file's folder.
Result<GltfMesh> load_gltf(const std::filesystem::path& path, const GltfOptions& options = {});

} // namespace gregfold
