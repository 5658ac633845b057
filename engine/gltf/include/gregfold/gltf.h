// gregfold/gltf.h: garment meshes from glTF 2.0 (.gltf with external or
// embedded buffers, and .glb), for gregfold/garment_builder.h.
//
// Part of the gregfold::gltf target (it adds tinygltf); gregfold::core does
// not depend on it. glTF files are untrusted input: every index, offset and
// count is checked before it is used, and every problem is an Error naming
// the file and the mesh, primitive, accessor or index at fault.
#pragma once

#include "gregfold/gltf_export.h"
#include "gregfold/packed_types.h"

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "gregfold/fold_driver.h"
#include "gregfold/mesh.h"
#include "gregfold/network_fold.h"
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

// A node's local transform, glTF's T * R * S (docs/gltf.md#skeleton).
struct GltfTrs {
    PackedVec3 translation{0.0f};
    PackedQuat rotation{1.0f, 0.0f, 0.0f, 0.0f}; // unit (glm's constructor takes w first)
    PackedVec3 scale{1.0f};
};

// One node of a skin's skeleton: a joint, or an ancestor of one.
struct GltfSkeletonNode {
    std::string name;
    std::uint32_t node = 0;  // index in the file's nodes
    std::int32_t parent = -1; // index in GltfSkinInfo::nodes; -1: a root of the file's node tree
    GltfTrs rest;             // the file's translation, rotation and scale (identity where absent)
    bool has_matrix = false;  // the file gives `matrix` instead: never animated (glTF forbids it)
    PackedMat4 local{1.0f};    // the local transform at rest: the matrix, or rest as T * R * S
};

struct GltfSkinInfo {
    std::vector<std::string> joint_names;   // of the first skin used by an imported node
    std::vector<PackedMat4> inverse_bind;    // one per joint (identity when the file gives none)
    // The skeleton (docs/gltf.md#skeleton): every joint and every ancestor
    // of one, parents before children, and each joint's place among them.
    std::vector<GltfSkeletonNode> nodes;
    std::vector<std::uint32_t> joint_nodes; // one per joint, an index in nodes
    // The inverse of the transform the import applied to the skinned mesh
    // (its node's world transform), so joint matrices act on the imported
    // positions (docs/gltf.md#joint-matrices).
    PackedMat4 world_to_mesh{1.0f};
    int skin = -1; // the skin's index in the file; -1 when there is none
};

enum class GltfInterpolation : std::uint8_t { linear, step, cubic_spline };
enum class GltfChannelPath : std::uint8_t { translation, rotation, scale };

// One animated property of one skeleton node (docs/gltf.md#animations).
struct GltfChannel {
    std::uint32_t node = 0; // index in GltfSkinInfo::nodes
    GltfChannelPath path = GltfChannelPath::translation;
    GltfInterpolation interpolation = GltfInterpolation::linear;
    std::vector<float> times; // seconds, finite, strictly increasing, at least one
    // One value per key (xyz; a rotation is a unit quaternion x, y, z, w),
    // or for cubic_spline three per key: in-tangent, value, out-tangent.
    std::vector<PackedVec4> values;
};

struct GltfAnimation {
    std::string name;
    std::uint32_t index = 0;     // in the file's animations
    float start = 0.0f, end = 0.0f; // the first and last key time over its channels
    std::vector<GltfChannel> channels;
};

// The fold's driver as the file gives it: extras.gregfold_fold on an
// imported node or its mesh (docs/gltf.md#extras). Directions are in the
// space of the imported positions (the scene's: node transforms applied),
// max_fold a length in its units (FoldUnit::length).
struct GltfFoldDriver {
    bool given = false;            // false: the file gives none (the API's driver applies)
    std::string source;            // "node <n> '<name>'" or "mesh <m> '<name>'"
    std::string joint_name, reference_name;
    JointAngleDriver driver;       // joint indices into GltfSkinInfo::joint_names; angles in radians
    float max_fold = 0.0f;
    float lift_ratio = 0.2f;
    PackedVec3 lift_side{0.0f, 1.0f, 0.0f};
    float reach = 0.0f;            // the file's `reach`, else kReachPerFold * max_fold (docs/gltf.md#extras)
};

// The default reach per unit of fold amount: the shoulder sample's own
// sleeve bends its lifting row (0.9 long) by 4.2 of its 0.3 crossing edges,
// 1.26, so a file's fold bends cloth 0.9 / 1.26 of its amount from the seam
// (docs/fold.md#the-samples-fold).
inline constexpr float kReachPerFold = 0.9f / 1.26f;

// The file's fold amount, reach and lifting side on a seam (the seam and its
// weights are the builder's, from _FOLD): max_fold as a length, reach,
// lift_ratio, lift_side. A driver that is not given leaves the seam as it is.
GREGFOLD_GLTF_API void use_fold_driver(const GltfFoldDriver& file_driver, NetworkFoldDesc& seam);

struct GltfMesh {
    TriangleMesh mesh;       // all imported primitives, node transforms applied, world space
    std::size_t primitives = 0;
    GltfSkinInfo skin;       // empty when no imported node is skinned
    GltfFoldDriver fold_driver; // given when the file has one (docs/gltf.md#extras)
    std::vector<GltfAnimation> animations; // every clip that moves skin.nodes (none without a skin)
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
//
// Skins and animations (docs/gltf.md#skins, docs/gltf.md#animations): the
// first skin an imported node uses, with its skeleton, and every animation
// channel that targets a node of that skeleton. JOINTS_0 values must be
// below the skin's joint count; animation samplers are checked whole (key
// times finite and strictly increasing, outputs of the right type and
// count, finite, quaternions not zero).
//
// The fold's driver (docs/gltf.md#extras): extras.gregfold_fold on an
// imported node or its mesh, every value checked from the raw JSON and its
// joints resolved against the skin, in GltfMesh::fold_driver.
GREGFOLD_GLTF_API Result<GltfMesh> load_gltf(const std::filesystem::path& path, const GltfOptions& options = {});

// What posing a skeleton works in: one entry per skeleton node. Sized on
// first use; reused, it makes the functions below allocate nothing.
struct GltfPoseScratch {
    std::vector<GltfTrs> local;
    std::vector<PackedMat4> world;
};

// A channel's value at `time` (docs/gltf.md#sampling): clamped to the first
// and last keys, LINEAR interpolated (rotations by shortest-path slerp),
// STEP held, CUBICSPLINE by its Hermite tangents; a rotation comes out a
// unit quaternion (x, y, z, w). A channel without keys, or with fewer
// values than its keys need, gives (0, 0, 0, 0).
GREGFOLD_GLTF_API glm::vec4 channel_value_at(const GltfChannel& channel, double time);

// The skin's joint matrices with every node at rest: joint_matrices[j] =
// world(joint j) * inverse_bind[j] * world_to_mesh (docs/gltf.md#joint-matrices),
// what skin_points and update_garment take. Errors when joint_matrices
// does not hold one matrix per joint.
GREGFOLD_GLTF_API Status rest_joint_matrices(const GltfSkinInfo& skin, GltfPoseScratch& scratch, std::span<glm::mat4> joint_matrices);

// The same with `clip` evaluated at `time` (seconds; clamped to each
// channel's keys): animated nodes take their channels' values, the rest
// their rest transforms. Errors for a non-finite time, a clip whose
// channels name nodes the skin lacks, or a joint_matrices size mismatch.
GREGFOLD_GLTF_API Status animated_joint_matrices(const GltfSkinInfo& skin, const GltfAnimation& clip, double time, GltfPoseScratch& scratch,
                               std::span<glm::mat4> joint_matrices);

} // namespace gregfold
