// Internal to gregfold::gltf: the GLB container, checked by the importer
// itself before tinygltf sees any of it (tinygltf 2.7.0 checks the BIN
// chunk's length without its 8-byte header and reads past the buffer);
// docs/gltf.md#glb-container.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "import_detail.h"

namespace gregfold::gltf_detail {

// Where the JSON and BIN chunks' data lie in the file's bytes.
struct GlbChunks {
    std::uint64_t json_offset = 0, json_length = 0;
    bool has_bin = false;
    std::uint64_t bin_offset = 0, bin_length = 0;
};

// The 12-byte header and every chunk: each chunk's 8-byte header and data
// inside the file, 4-byte aligned, JSON first, BIN (optional) second, other
// chunk types skipped. Errors start with "bad GLB".
Result<GlbChunks> check_glb(const fs::path& file, const std::vector<unsigned char>& bytes);

// A GLB that holds exactly `json` (padded with spaces) and the BIN chunk's
// data (omitted when empty): the only layout handed to tinygltf.
std::vector<unsigned char> make_glb(const std::string& json, const unsigned char* bin, std::uint64_t bin_length);

} // namespace gregfold::gltf_detail
