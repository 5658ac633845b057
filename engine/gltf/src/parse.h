// Internal to gregfold::gltf: from the file to tinygltf's model. The bytes
// are checked by the importer (the GLB container, the raw JSON) before
// tinygltf parses them, and every call into tinygltf is inside a try.
#pragma once

#include <string>
#include <vector>

#include "gregfold/gltf.h"
#include "import_detail.h"
#include "json_check.h"
#include "tinygltf_include.h"

namespace gregfold::gltf_detail {

struct Parsed {
    tinygltf::Model model;
    std::vector<bool> buffer_missing; // buffers the file gives no data for
    std::string warning;              // tinygltf's, if any
    std::vector<FoldExtras> folds;    // extras.gregfold_fold of nodes and meshes, checked
};

Result<Parsed> parse_file(const fs::path& path, const GltfOptions& options, Budget& budget);

} // namespace gregfold::gltf_detail
