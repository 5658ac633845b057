// Internal to gregfold::gltf: the glTF JSON, checked from the raw text
// before tinygltf parses it. tinygltf 2.7.0 reads every index, the sparse
// count and the sparse byteOffsets as int (2^40 becomes 0) and silently
// ignores a negative or fractional value, so those are checked here, where
// the file's own numbers are still visible (docs/gltf.md#json-checks).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "import_detail.h"

namespace gregfold::gltf_detail {

// A node's or a mesh's extras.gregfold_fold, every value checked from the
// raw JSON (tinygltf's copy of extras truncates integers to int and drops
// nulls and empty arrays): docs/gltf.md#extras. The joint names are
// resolved against the skin later (gltf.cpp).
struct FoldExtras {
    int node = -1, mesh = -1; // which one gave it (the other is -1)
    std::string where;        // "node 0 'sleeve' extras.gregfold_fold"
    std::string joint, relative_to; // relative_to empty: the joint's parent joint
    double from_degrees = 0.0, to_degrees = 180.0;
    std::string curve = "linear";
    double max_fold = 0.0;    // the scene's units
    double lift_ratio = 0.2;
    double reach = -1.0;      // the scene's units; -1: not given
    bool has_lift_side = false, has_bone = false;
    glm::dvec3 lift_side{0.0}, bone{0.0};
    std::vector<std::string> warnings; // unknown keys, ignored
    std::string error;                 // the first bad value's message (the file named); empty when every value is good
};

// JSON objects and arrays nest at most this deep (tinygltf parses extras
// and extensions recursively; a deeper file would overflow the stack).
constexpr int kMaxJsonDepth = 128;

struct PreparedJson {
    std::string text;                         // what tinygltf parses
    std::vector<bool> buffer_missing;         // no uri and not the GLB's BIN chunk: the buffer has no data
    std::optional<std::uint64_t> buffer_bytes = 0; // what tinygltf allocates for the buffers (empty: overflow)
    std::uint64_t largest_buffer = 0;         // the largest declared byteLength: no external file larger is read
    // Primitives whose indices accessor has no bufferView (legal: zeros, or
    // sparse values), which tinygltf refuses: their indices are hidden from
    // tinygltf and set back afterwards.
    struct Indices {
        int mesh, primitive, accessor;
    };
    std::vector<Indices> hidden_indices;
    std::vector<FoldExtras> folds; // nodes' first, then meshes'
};

// Parses `json` (the .gltf file or the GLB's JSON chunk), checks the
// properties tinygltf would misread and the bufferViews against their
// buffers, and writes it back for tinygltf with integral numbers written as
// integers (glTF allows 1.0 for 1), images left out (they are never
// decoded) and buffers without data given a 1-byte stand-in. The fold
// drivers in extras are read and checked here too.
Result<PreparedJson> prepare_json(const fs::path& file, std::string_view json, bool has_bin_chunk);

} // namespace gregfold::gltf_detail
