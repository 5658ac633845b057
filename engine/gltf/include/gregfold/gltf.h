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
    // The memory one import may allocate, in bytes (default 1 GiB). Every
    // large allocation is charged before it is made, and the import fails
    // with an error naming what went over instead: the file's bytes and the
    // copy handed to tinygltf; each buffer's byteLength (plus its data URI,
    // which is copied while decoding); the output mesh, 68 bytes a vertex
    // and 4 an index over every primitive of every node that uses a mesh;
    // and each accessor every time a primitive or skin reads it, 32 bytes an
    // element (128 for a MAT4). The sum is an upper bound on the import's
    // large allocations, not its peak (accessors are freed once copied).
    std::uint64_t max_memory_bytes = std::uint64_t(1) << 30;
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
// scene (or of the named mesh), with node transforms applied. Without
// scenes: every node that has no parent, and if no node has a mesh, every
// mesh once. POSITION is required; NORMAL, TEXCOORD_0, JOINTS_0 and
// WEIGHTS_0 are used when present on every primitive.
//
// What is refused (docs/gltf.md#limits and docs/gltf.md#errors): nodes
// that do not form strict trees (a node with two parents, a child listed
// twice, a scene root listed twice or that is another node's child, a
// cycle); component types the glTF specification does not allow for the
// use (POSITION and NORMAL float VEC3; TEXCOORD_0 float or normalized
// unsigned byte/short; JOINTS_0 unsigned byte/short; WEIGHTS_0 float or
// normalized unsigned byte/short; indices and sparse indices unsigned
// byte/short/int; inverseBindMatrices float MAT4; KHR_mesh_quantization
// widens POSITION, NORMAL and TEXCOORD_0 as that extension says);
// coordinates beyond 1e8 after node transforms; an import over
// max_memory_bytes.
//
// Marking folds: a custom vertex attribute `_FOLD` (SCALAR: float, or a
// byte or short, normalized or not, clamped to [0, 1]) paints a fold
// weight 0..1 per vertex (0 where a primitive has none); the edges between
// two painted vertices form the fold seam (GarmentBuild::fold), each
// vertex's weight its share of the fold.
// Unsigned indices of any width, or none; byte strides; sparse accessors;
// accessors without a bufferView (zeros). Primitive modes other than
// triangles are errors. External URIs must stay inside the file's folder;
// images are never read.
Result<GltfMesh> load_gltf(const std::filesystem::path& path, const GltfOptions& options = {});

} // namespace gregfold
