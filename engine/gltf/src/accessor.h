// Internal to gregfold::gltf: reading accessors, every offset, stride and
// count checked in overflow-checked 64-bit arithmetic, every allocation
// charged to the import's budget first, and the component types each use
// allows (docs/gltf.md#attributes, with KHR_mesh_quantization).
#pragma once

#include <string>
#include <vector>

#include <glm/vec4.hpp>

#include "gregfold/gltf.h"
#include "import_detail.h"
#include "tinygltf_include.h"

namespace gregfold::gltf_detail {

enum class Norm { plain, normalized, either };

struct Format {
    int component; // TINYGLTF_COMPONENT_TYPE_*
    Norm norm;
};

// The component types (and normalized flags) one use of an accessor takes.
struct AccessorRule {
    const char* name;
    std::vector<Format> formats;
    const char* allowed; // the formats in words, for messages
};

// Components per element of a TINYGLTF_TYPE_* (0 for MAT2 and MAT3, which no use takes).
int component_count(int type);

// The rule for POSITION, NORMAL, TEXCOORD_0, JOINTS_0, WEIGHTS_0, _FOLD,
// indices, sparse indices, inverseBindMatrices, or an animation sampler's
// input or translation, rotation or scale output; `quantized` when the file
// uses KHR_mesh_quantization.
const AccessorRule& accessor_rule(const std::string& use, bool quantized = false);

// Empty when the rule allows the accessor's format; else what it is and
// what the rule takes ("signed short, but JOINTS_0 must be ...").
std::string format_problem(int component, bool normalized, const AccessorRule& rule);

struct Reader {
    const tinygltf::Model& model;
    const fs::path& file;
    const GltfOptions& options;
    Budget& budget;
    const std::vector<bool>& buffer_missing; // buffers the file gives no data for

    // The accessor exists and has at most options.max_elements elements.
    Status check_count(int index, const std::string& where) const;

    // Every element of an accessor as up to four doubles (a MAT4 takes four
    // slots, its columns); zeros where it has no bufferView.
    Result<std::vector<glm::dvec4>> read(int index, const std::string& user) const;

private:
    Result<const unsigned char*> view_data(int view_index, std::uint64_t offset, std::uint64_t count, std::uint64_t element,
                                           std::uint64_t& stride, const std::string& where) const;
    Status apply_sparse(const tinygltf::Accessor& acc, std::vector<glm::dvec4>& out, const std::string& where) const;
};

} // namespace gregfold::gltf_detail
