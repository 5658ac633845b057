#include "accessor.h"

#include <algorithm>
#include <cstring>
#include <map>

namespace gregfold::gltf_detail {
namespace {

constexpr int kByte = TINYGLTF_COMPONENT_TYPE_BYTE, kUByte = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
constexpr int kShort = TINYGLTF_COMPONENT_TYPE_SHORT, kUShort = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
constexpr int kUInt = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, kFloat = TINYGLTF_COMPONENT_TYPE_FLOAT;

int component_size(int type) {
    switch (type) {
    case kByte:
    case kUByte: return 1;
    case kShort:
    case kUShort: return 2;
    case kUInt:
    case kFloat: return 4;
    default: return 0;
    }
}

template <class T>
T load(const unsigned char* p) {
    T v;
    std::memcpy(&v, p, sizeof(T));
    return v;
}

double read_component(const unsigned char* p, int type, bool normalized) {
    switch (type) {
    case kByte: return normalized ? std::max(double(load<std::int8_t>(p)) / 127.0, -1.0) : double(load<std::int8_t>(p));
    case kUByte: return normalized ? double(p[0]) / 255.0 : double(p[0]);
    case kShort: return normalized ? std::max(double(load<std::int16_t>(p)) / 32767.0, -1.0) : double(load<std::int16_t>(p));
    case kUShort: return normalized ? double(load<std::uint16_t>(p)) / 65535.0 : double(load<std::uint16_t>(p));
    case kUInt: return double(load<std::uint32_t>(p));
    case kFloat: return double(load<float>(p));
    default: return 0.0;
    }
}

std::string component_name(int component) {
    switch (component) {
    case kByte: return "signed byte";
    case kUByte: return "unsigned byte";
    case kShort: return "signed short";
    case kUShort: return "unsigned short";
    case TINYGLTF_COMPONENT_TYPE_INT: return "signed int";
    case kUInt: return "unsigned int";
    case kFloat: return "float";
    case TINYGLTF_COMPONENT_TYPE_DOUBLE: return "double";
    default: return "component type " + std::to_string(component);
    }
}

// Every byte and short type, normalized or not (KHR_mesh_quantization).
std::vector<Format> quantized_integers(std::vector<Format> base) {
    for (int c : {kByte, kUByte, kShort, kUShort}) base.push_back({c, Norm::either});
    return base;
}

const std::map<std::string, AccessorRule>& rules(bool quantized) {
    static const std::map<std::string, AccessorRule> base = {
        {"POSITION", {"POSITION", {{kFloat, Norm::plain}}, "float"}},
        {"NORMAL", {"NORMAL", {{kFloat, Norm::plain}}, "float"}},
        {"TEXCOORD_0", {"TEXCOORD_0", {{kFloat, Norm::plain}, {kUByte, Norm::normalized}, {kUShort, Norm::normalized}},
                        "float, or normalized unsigned byte or unsigned short"}},
        {"JOINTS_0", {"JOINTS_0", {{kUByte, Norm::plain}, {kUShort, Norm::plain}}, "unsigned byte or unsigned short, not normalized"}},
        {"WEIGHTS_0", {"WEIGHTS_0", {{kFloat, Norm::plain}, {kUByte, Norm::normalized}, {kUShort, Norm::normalized}},
                       "float, or normalized unsigned byte or unsigned short"}},
        // A custom attribute: any vertex attribute format (not unsigned int); integers are clamped to [0, 1] later.
        {"_FOLD", {"_FOLD", quantized_integers({{kFloat, Norm::plain}}), "float, or a byte or short, normalized or not"}},
        {"indices", {"indices", {{kUByte, Norm::plain}, {kUShort, Norm::plain}, {kUInt, Norm::plain}},
                     "unsigned byte, unsigned short or unsigned int"}},
        {"inverseBindMatrices", {"inverseBindMatrices", {{kFloat, Norm::plain}}, "float"}},
        // Animation samplers (docs/gltf.md#animations): key times are floats,
        // and so are translations and scales; rotations may be normalized integers.
        {"input", {"input", {{kFloat, Norm::plain}}, "float"}},
        {"translation", {"translation", {{kFloat, Norm::plain}}, "float"}},
        {"scale", {"scale", {{kFloat, Norm::plain}}, "float"}},
        {"rotation", {"rotation", {{kFloat, Norm::plain}, {kByte, Norm::normalized}, {kUByte, Norm::normalized}, {kShort, Norm::normalized},
                                   {kUShort, Norm::normalized}}, "float, or a normalized byte or short"}},
    };
    static const std::map<std::string, AccessorRule> with_quantization = [] {
        std::map<std::string, AccessorRule> q = base;
        q["POSITION"] = {"POSITION", quantized_integers({{kFloat, Norm::plain}}),
                         "float, or a byte or short, normalized or not (KHR_mesh_quantization)"};
        q["NORMAL"] = {"NORMAL", {{kFloat, Norm::plain}, {kByte, Norm::normalized}, {kShort, Norm::normalized}},
                       "float, or a normalized signed byte or signed short (KHR_mesh_quantization)"};
        q["TEXCOORD_0"] = {"TEXCOORD_0", quantized_integers({{kFloat, Norm::plain}}),
                           "float, or a byte or short, normalized or not (KHR_mesh_quantization)"};
        return q;
    }();
    return quantized ? with_quantization : base;
}

} // namespace

int component_count(int type) {
    switch (type) {
    case TINYGLTF_TYPE_MAT4: return 16;
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    default: return 0;
    }
}

const AccessorRule& accessor_rule(const std::string& use, bool quantized) { return rules(quantized).at(use); }

std::string format_problem(int component, bool normalized, const AccessorRule& rule) {
    for (const Format& f : rule.formats) {
        if (f.component == component && (f.norm == Norm::either || (f.norm == Norm::normalized) == normalized)) return {};
    }
    return (normalized ? "normalized " : "") + component_name(component) + ", but " + rule.name + " must be " + rule.allowed;
}

Status Reader::check_count(int index, const std::string& where) const {
    if (index < 0 || std::size_t(index) >= model.accessors.size()) return fail(file, where + " does not exist");
    const tinygltf::Accessor& acc = model.accessors[std::size_t(index)];
    if (acc.count > options.max_elements) {
        return fail(file, where + " has " + std::to_string(acc.count) + " elements, over the limit of " + std::to_string(options.max_elements));
    }
    return {};
}

// [offset, offset + stride * (count - 1) + element) inside the view, and the
// view inside its buffer, every sum and product overflow-checked.
Result<const unsigned char*> Reader::view_data(int view_index, std::uint64_t offset, std::uint64_t count, std::uint64_t element,
                                               std::uint64_t& stride, const std::string& where) const {
    const std::string view_name = "bufferView " + std::to_string(view_index);
    if (view_index < 0 || std::size_t(view_index) >= model.bufferViews.size()) return fail(file, where + ": " + view_name + " does not exist");
    const tinygltf::BufferView& view = model.bufferViews[std::size_t(view_index)];
    if (view.buffer < 0 || std::size_t(view.buffer) >= model.buffers.size()) {
        return fail(file, where + ": " + view_name + " names buffer " + std::to_string(view.buffer) + ", which does not exist");
    }
    if (std::size_t(view.buffer) < buffer_missing.size() && buffer_missing[std::size_t(view.buffer)]) {
        return fail(file, where + ": " + view_name + " is in buffer " + std::to_string(view.buffer) +
                              ", which has no data (no uri, and not the GLB's BIN chunk)");
    }
    const std::vector<unsigned char>& data = model.buffers[std::size_t(view.buffer)].data;
    if (stride == 0) stride = view.byteStride != 0 ? view.byteStride : element;
    if (stride < element) {
        return fail(file, where + ": byteStride " + std::to_string(stride) + " is smaller than an element (" + std::to_string(element) + " bytes)");
    }
    const std::optional<std::uint64_t> view_end = checked_add(view.byteOffset, view.byteLength);
    if (!view_end || *view_end > data.size()) {
        return fail(file, where + ": " + view_name + " (byteOffset " + std::to_string(view.byteOffset) + ", byteLength " +
                              std::to_string(view.byteLength) + ") runs past its buffer " + std::to_string(view.buffer) + ", which has " +
                              std::to_string(data.size()) + " bytes");
    }
    const std::optional<std::uint64_t> end =
        count == 0 ? std::optional<std::uint64_t>(offset) : checked_add(offset, checked_add(checked_mul(stride, count - 1), element));
    if (!end || *end > view.byteLength) {
        return fail(file, where + " runs past its buffer (needs " + (end ? std::to_string(*end) : "more than 2^64") + " bytes of " +
                              view_name + ", which has " + std::to_string(view.byteLength) + " in a buffer of " +
                              std::to_string(data.size()) + ")");
    }
    return data.data() + view.byteOffset + offset;
}

Result<std::vector<glm::dvec4>> Reader::read(int index, const std::string& user) const {
    const std::string where = user + ": accessor " + std::to_string(index);
    if (Status s = check_count(index, where); !s) return s.error();
    const tinygltf::Accessor& acc = model.accessors[std::size_t(index)];
    const int csize = component_size(acc.componentType), ccount = component_count(acc.type);
    if (csize == 0 || ccount == 0) return fail(file, where + " has an unsupported component type or type");
    const std::uint64_t element = std::uint64_t(csize) * std::uint64_t(ccount);
    const std::size_t slots = ccount == 16 ? 4 : 1;
    // Charged before the allocation: a small file may declare huge counts.
    if (Status s = budget.charge(checked_mul(acc.count, slots * sizeof(glm::dvec4)), where); !s) return s.error();
    std::vector<glm::dvec4> out(acc.count * slots, glm::dvec4(0.0));
    if (acc.bufferView >= 0) {
        std::uint64_t stride = 0;
        Result<const unsigned char*> base = view_data(acc.bufferView, acc.byteOffset, acc.count, element, stride, where);
        if (!base) return base.error();
        for (std::size_t i = 0; i < acc.count; ++i) {
            for (int c = 0; c < ccount; ++c) {
                out[i * slots + std::size_t(c / 4)][c % 4] =
                    read_component(base.value() + i * stride + std::size_t(c * csize), acc.componentType, acc.normalized);
            }
        }
    }
    if (acc.sparse.isSparse) {
        if (Status s = apply_sparse(acc, out, where); !s) return s.error();
    }
    return out;
}

// Sparse indices are unsigned (a signed -1 would pass a range check done in
// doubles and write before the array), each below the accessor's count.
Status Reader::apply_sparse(const tinygltf::Accessor& acc, std::vector<glm::dvec4>& out, const std::string& where) const {
    const int csize = component_size(acc.componentType), ccount = component_count(acc.type);
    const std::size_t slots = ccount == 16 ? 4 : 1;
    const std::uint64_t n = std::uint64_t(std::max(acc.sparse.count, 0));
    if (n > acc.count) return fail(file, where + ": sparse count " + std::to_string(n) + " exceeds its count");
    const int itype = acc.sparse.indices.componentType;
    if (const std::string bad = format_problem(itype, false, accessor_rule("indices")); !bad.empty()) {
        return fail(file, where + ": sparse indices have an invalid component type (" + component_name(itype) +
                              "; sparse indices must be unsigned byte, unsigned short or unsigned int)");
    }
    const std::uint64_t isize = std::uint64_t(component_size(itype)), element = std::uint64_t(csize) * std::uint64_t(ccount);
    std::uint64_t istride = isize, vstride = element;
    Result<const unsigned char*> idx = view_data(acc.sparse.indices.bufferView, std::uint64_t(std::max(acc.sparse.indices.byteOffset, 0)),
                                                 n, isize, istride, where + " sparse indices");
    if (!idx) return idx.error();
    Result<const unsigned char*> val = view_data(acc.sparse.values.bufferView, std::uint64_t(std::max(acc.sparse.values.byteOffset, 0)),
                                                 n, element, vstride, where + " sparse values");
    if (!val) return val.error();
    for (std::size_t s = 0; s < n; ++s) {
        const std::uint64_t target = std::uint64_t(read_component(idx.value() + s * istride, itype, false));
        if (target >= acc.count) {
            return fail(file, where + ": sparse index " + std::to_string(s) + " = " + std::to_string(target) + " is out of range (" +
                                  std::to_string(acc.count) + " elements)");
        }
        for (int c = 0; c < ccount; ++c) {
            out[target * slots + std::size_t(c / 4)][c % 4] =
                read_component(val.value() + s * vstride + std::size_t(c * csize), acc.componentType, acc.normalized);
        }
    }
    return {};
}

} // namespace gregfold::gltf_detail
