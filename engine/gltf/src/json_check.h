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

#include "import_detail.h"

namespace gregfold::gltf_detail {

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
};

// Parses `json` (the .gltf file or the GLB's JSON chunk), checks the
// properties tinygltf would misread and the bufferViews against their
// buffers, and writes it back for tinygltf with integral numbers written as
// integers (glTF allows 1.0 for 1), images left out (they are never
// decoded) and buffers without data given a 1-byte stand-in.
Result<PreparedJson> prepare_json(const fs::path& file, std::string_view json, bool has_bin_chunk);

} // namespace gregfold::gltf_detail
