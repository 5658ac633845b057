#include "json_check.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <utility>

#include <nlohmann/json.hpp>

namespace gregfold::gltf_detail {
namespace {

using json = nlohmann::json;

constexpr std::uint64_t kMaxIndex = std::uint64_t(std::numeric_limits<int>::max()); // tinygltf stores indices as int
constexpr std::uint64_t kAny = std::numeric_limits<std::uint64_t>::max();

// A value for a message: short, whatever the file holds.
std::string shown(const json& v) {
    std::string s = v.dump();
    return s.size() > 40 ? s.substr(0, 37) + "..." : s;
}

const json* member(const json& o, const char* key) {
    const auto it = o.find(key);
    return it == o.end() ? nullptr : &*it;
}

// 1.0 for 1 is legal glTF (and what some writers emit), but tinygltf only
// takes JSON integers. -0.0 stays a float, so no sign is lost.
void make_integral(json& v) {
    const double x = v.get<double>();
    if (!std::isfinite(x) || x != std::floor(x) || std::abs(x) > 9007199254740992.0 || (x == 0.0 && std::signbit(x))) return;
    if (x >= 0.0) {
        v = std::uint64_t(x);
    } else {
        v = std::int64_t(x);
    }
}

// Iteratively (a hostile file may nest deeply): the depth limit, and
// integral floats made integers.
Status normalize(const fs::path& file, json& root) {
    std::vector<std::pair<json*, int>> stack{{&root, 1}};
    while (!stack.empty()) {
        auto [v, depth] = stack.back();
        stack.pop_back();
        if (v->is_number_float()) make_integral(*v);
        if (!v->is_structured()) continue;
        if (depth > kMaxJsonDepth) return fail(file, "JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
        for (json& child : *v) stack.emplace_back(&child, depth + 1);
    }
    return {};
}

Status index_value(const fs::path& file, const json& v, const std::string& what) {
    if (v.is_number_unsigned() && v.get<std::uint64_t>() <= kMaxIndex) return {};
    return fail(file, what + " is " + shown(v) + ", not an index (an integer from 0 to " + std::to_string(kMaxIndex) + ")");
}

Status optional_index(const fs::path& file, const json& o, const char* key, const std::string& what) {
    const json* v = member(o, key);
    return v ? index_value(file, *v, what + " " + key) : Status{};
}

Status required_index(const fs::path& file, const json& o, const char* key, const std::string& what) {
    if (!member(o, key)) return fail(file, what + " has no " + key);
    return optional_index(file, o, key, what);
}

Status index_array(const fs::path& file, const json& o, const char* key, const std::string& what) {
    const json* a = member(o, key);
    if (!a) return {};
    if (!a->is_array()) return fail(file, what + " " + key + " is not an array");
    for (std::size_t i = 0; i < a->size(); ++i) {
        if (Status s = index_value(file, (*a)[i], what + " " + key + "[" + std::to_string(i) + "]"); !s) return s;
    }
    return {};
}

// A size or offset: a non-negative integer in [lo, hi]; `out` keeps its
// value when the property is absent and not required.
Status size_value(const fs::path& file, const json& o, const char* key, const std::string& what, bool required, std::uint64_t& out,
                  std::uint64_t lo = 0, std::uint64_t hi = kAny) {
    const json* v = member(o, key);
    if (!v) return required ? fail(file, what + " has no " + key) : Status{};
    if (!v->is_number_unsigned()) return fail(file, what + " " + key + " is " + shown(*v) + ", not a non-negative integer");
    out = v->get<std::uint64_t>();
    if (out < lo) return fail(file, what + " " + key + " " + std::to_string(out) + " is below its minimum of " + std::to_string(lo));
    if (out > hi) {
        return fail(file, what + " " + key + " " + std::to_string(out) + " is over " + std::to_string(hi) +
                              (hi == kMaxIndex ? " (tinygltf reads it as a 32-bit int)" : ""));
    }
    return {};
}

// Each object of the top-level array `key`, as "<singular> <i>".
template <class F>
Status each(const fs::path& file, const json& root, const char* key, const char* singular, F&& f) {
    const json* a = member(root, key);
    if (!a) return {};
    if (!a->is_array()) return fail(file, std::string(key) + " is not an array");
    for (std::size_t i = 0; i < a->size(); ++i) {
        const std::string what = std::string(singular) + " " + std::to_string(i);
        if (!(*a)[i].is_object()) return fail(file, what + " is not a JSON object");
        if (Status s = f((*a)[i], i, what); !s) return s;
    }
    return {};
}

std::size_t count_of(const json& root, const char* key) {
    const json* a = member(root, key);
    return a && a->is_array() ? a->size() : 0;
}

} // namespace

namespace {

// The buffers' declared lengths, which buffers have no data, and what
// tinygltf will allocate for them.
Status check_buffers(const fs::path& file, const json& root, bool has_bin_chunk, PreparedJson& out, std::vector<std::uint64_t>& lengths) {
    return each(file, root, "buffers", "buffer", [&](const json& o, std::size_t i, const std::string& what) -> Status {
        std::uint64_t length = 0;
        // byteLength 0 is invalid glTF, and makes tinygltf 2.7.0 throw on a GLB.
        if (Status s = size_value(file, o, "byteLength", what, true, length, 1); !s) return s;
        const json* uri = member(o, "uri");
        if (uri && !uri->is_string()) return fail(file, what + " uri is not a string");
        const bool has_uri = uri && !uri->get_ref<const std::string&>().empty();
        const bool missing = !has_uri && !(has_bin_chunk && i == 0);
        lengths.push_back(length);
        out.buffer_missing.push_back(missing);
        // A data URI is copied while it is decoded; a missing buffer gets a 1-byte stand-in.
        const std::uint64_t bytes = missing ? 1 : length;
        out.buffer_bytes = checked_add(out.buffer_bytes, checked_add(bytes, has_uri ? uri->get_ref<const std::string&>().size() : 0));
        if (!missing) out.largest_buffer = std::max(out.largest_buffer, length);
        return {};
    });
}

Status check_buffer_views(const fs::path& file, const json& root, const std::vector<std::uint64_t>& lengths) {
    return each(file, root, "bufferViews", "bufferView", [&](const json& o, std::size_t, const std::string& what) -> Status {
        if (Status s = required_index(file, o, "buffer", what); !s) return s;
        const std::uint64_t b = o.at("buffer").get<std::uint64_t>();
        if (b >= lengths.size()) return fail(file, what + " names buffer " + std::to_string(b) + ", which does not exist");
        std::uint64_t offset = 0, length = 0, stride = 0;
        if (Status s = size_value(file, o, "byteOffset", what, false, offset); !s) return s;
        if (Status s = size_value(file, o, "byteLength", what, true, length, 1); !s) return s;
        if (Status s = size_value(file, o, "byteStride", what, false, stride); !s) return s;
        const std::optional<std::uint64_t> end = checked_add(offset, length);
        if (!end || *end > lengths[b]) {
            return fail(file, what + " (byteOffset " + std::to_string(offset) + ", byteLength " + std::to_string(length) +
                                  ") runs past its buffer " + std::to_string(b) + ", which has " + std::to_string(lengths[b]) + " bytes");
        }
        return {};
    });
}

// tinygltf reads the sparse count and both byteOffsets as int.
Status check_sparse(const fs::path& file, const json& accessor, std::uint64_t count, const std::string& what) {
    const json* sparse = member(accessor, "sparse");
    if (!sparse) return {};
    if (!sparse->is_object()) return fail(file, what + " sparse is not a JSON object");
    std::uint64_t n = 0;
    if (Status s = size_value(file, *sparse, "count", what + " sparse", true, n, 1); !s) return s;
    if (n > count) return fail(file, what + ": sparse count " + std::to_string(n) + " exceeds its count (" + std::to_string(count) + ")");
    if (n > kMaxIndex) return fail(file, what + ": sparse count " + std::to_string(n) + " is over " + std::to_string(kMaxIndex));
    for (const char* part : {"indices", "values"}) {
        const std::string where = what + " sparse " + part;
        const json* p = member(*sparse, part);
        if (!p || !p->is_object()) return fail(file, where + " is missing or not a JSON object");
        std::uint64_t offset = 0, type = 0;
        if (Status s = required_index(file, *p, "bufferView", where); !s) return s;
        if (Status s = size_value(file, *p, "byteOffset", where, false, offset, 0, kMaxIndex); !s) return s;
        if (part[0] == 'i') {
            if (Status s = size_value(file, *p, "componentType", where, true, type, 0, kMaxIndex); !s) return s;
        }
    }
    return {};
}

Status check_accessors(const fs::path& file, const json& root) {
    return each(file, root, "accessors", "accessor", [&](const json& o, std::size_t, const std::string& what) -> Status {
        std::uint64_t offset = 0, count = 0, type = 0;
        if (Status s = optional_index(file, o, "bufferView", what); !s) return s;
        if (Status s = size_value(file, o, "byteOffset", what, false, offset); !s) return s;
        if (Status s = size_value(file, o, "count", what, true, count); !s) return s;
        if (Status s = size_value(file, o, "componentType", what, true, type); !s) return s;
        return check_sparse(file, o, count, what);
    });
}

// Attribute and morph-target maps: every value an accessor index.
Status index_map(const fs::path& file, const json& m, const std::string& what) {
    if (!m.is_object()) return fail(file, what + " is not a JSON object");
    for (auto it = m.begin(); it != m.end(); ++it) {
        if (Status s = index_value(file, it.value(), what + " " + it.key()); !s) return s;
    }
    return {};
}

Status check_primitive(const fs::path& file, const json& p, const std::string& what) {
    if (!p.is_object()) return fail(file, what + " is not a JSON object");
    for (const char* key : {"indices", "mode", "material"}) {
        if (Status s = optional_index(file, p, key, what); !s) return s;
    }
    // Required: tinygltf silently drops a primitive without it, which would
    // shift the later primitives' numbers.
    const json* attributes = member(p, "attributes");
    if (!attributes) return fail(file, what + " has no attributes");
    if (Status s = index_map(file, *attributes, what + " attributes"); !s) return s;
    const json* targets = member(p, "targets");
    if (!targets) return {};
    if (!targets->is_array()) return fail(file, what + " targets is not an array");
    for (std::size_t t = 0; t < targets->size(); ++t) {
        if (Status s = index_map(file, (*targets)[t], what + " targets[" + std::to_string(t) + "]"); !s) return s;
    }
    return {};
}

Status check_meshes(const fs::path& file, const json& root) {
    return each(file, root, "meshes", "mesh", [&](const json& o, std::size_t, const std::string& what) -> Status {
        const json* prims = member(o, "primitives");
        if (!prims || !prims->is_array()) return fail(file, what + " primitives is missing or not an array");
        for (std::size_t p = 0; p < prims->size(); ++p) {
            if (Status s = check_primitive(file, (*prims)[p], what + " primitive " + std::to_string(p)); !s) return s;
        }
        return {};
    });
}

Status check_nodes_scenes_skins(const fs::path& file, const json& root) {
    Status s = each(file, root, "nodes", "node", [&](const json& o, std::size_t, const std::string& what) -> Status {
        for (const char* key : {"mesh", "skin", "camera"}) {
            if (Status e = optional_index(file, o, key, what); !e) return e;
        }
        return index_array(file, o, "children", what);
    });
    if (!s) return s;
    s = each(file, root, "scenes", "scene", [&](const json& o, std::size_t, const std::string& what) {
        return index_array(file, o, "nodes", what);
    });
    if (!s) return s;
    s = each(file, root, "skins", "skin", [&](const json& o, std::size_t, const std::string& what) -> Status {
        if (Status e = optional_index(file, o, "inverseBindMatrices", what); !e) return e;
        if (Status e = optional_index(file, o, "skeleton", what); !e) return e;
        return index_array(file, o, "joints", what);
    });
    if (!s) return s;
    if (Status e = optional_index(file, root, "scene", "the default"); !e) return e;
    if (const json* scene = member(root, "scene"); scene && scene->get<std::uint64_t>() >= count_of(root, "scenes")) {
        return fail(file, "the default scene " + shown(*scene) + " does not exist (the file has " +
                              std::to_string(count_of(root, "scenes")) + " scenes)");
    }
    return {};
}

// Animation channels' sampler and target node, samplers' input and output
// (docs/gltf.md#animations): tinygltf reads them as int.
Status check_animations(const fs::path& file, const json& root) {
    return each(file, root, "animations", "animation", [&](const json& o, std::size_t, const std::string& what) -> Status {
        for (const char* key : {"channels", "samplers"}) {
            const json* a = member(o, key);
            if (a && !a->is_array()) return fail(file, what + " " + key + " is not an array");
        }
        const json* channels = member(o, "channels");
        for (std::size_t c = 0; channels && c < channels->size(); ++c) {
            const std::string where = what + " channel " + std::to_string(c);
            const json& ch = (*channels)[c];
            if (!ch.is_object()) return fail(file, where + " is not a JSON object");
            if (Status s = required_index(file, ch, "sampler", where); !s) return s;
            const json* target = member(ch, "target");
            if (!target || !target->is_object()) return fail(file, where + " target is missing or not a JSON object");
            if (Status s = optional_index(file, *target, "node", where + " target"); !s) return s;
        }
        const json* samplers = member(o, "samplers");
        for (std::size_t k = 0; samplers && k < samplers->size(); ++k) {
            const std::string where = what + " sampler " + std::to_string(k);
            if (!(*samplers)[k].is_object()) return fail(file, where + " is not a JSON object");
            if (Status s = required_index(file, (*samplers)[k], "input", where); !s) return s;
            if (Status s = required_index(file, (*samplers)[k], "output", where); !s) return s;
        }
        return {};
    });
}

// One number of a gregfold_fold object: finite and in [lo, hi] (the
// message says `rule`); `out` keeps its default when the key is absent.
Status fold_number(const fs::path& file, const json& o, const char* key, const FoldExtras& f, bool required, double lo, double hi,
                   const char* rule, double& out) {
    const json* v = member(o, key);
    if (!v) return required ? fail(file, f.where + " has no " + key) : Status{};
    if (!v->is_number() || !std::isfinite(v->get<double>()) || v->get<double>() < lo || v->get<double>() > hi) {
        return fail(file, f.where + " " + key + " is " + shown(*v) + ", not " + rule);
    }
    out = v->get<double>();
    return {};
}

Status fold_string(const fs::path& file, const json& o, const char* key, const FoldExtras& f, bool required, std::string& out) {
    const json* v = member(o, key);
    if (!v) return required ? fail(file, f.where + " has no " + key) : Status{};
    if (!v->is_string() || v->get<std::string>().empty()) return fail(file, f.where + " " + key + " is " + shown(*v) + ", not a joint name (a string)");
    out = v->get<std::string>();
    return {};
}

// Three finite numbers, not all zero.
Status fold_direction(const fs::path& file, const json& o, const char* key, const FoldExtras& f, bool& given, glm::dvec3& out) {
    const json* v = member(o, key);
    if (!v) return {};
    bool ok = v->is_array() && v->size() == 3;
    for (std::size_t k = 0; ok && k < 3; ++k) {
        ok = (*v)[k].is_number() && std::isfinite((*v)[k].get<double>());
        if (ok) out[int(k)] = (*v)[k].get<double>();
    }
    if (!ok || out == glm::dvec3(0.0)) return fail(file, f.where + " " + key + " is " + shown(*v) + ", not a direction (three finite numbers, not all 0)");
    given = true;
    return {};
}

// docs/gltf.md#extras: every key's type and range.
Result<FoldExtras> read_fold(const fs::path& file, const json& o, const std::string& where) {
    FoldExtras f;
    f.where = where;
    if (!o.is_object()) return fail(file, where + " is " + shown(o) + ", not a JSON object");
    constexpr double kMaxLength = 1e8; // the importer's coordinate limit (docs/gltf.md#limits)
    if (Status s = fold_string(file, o, "joint", f, true, f.joint); !s) return s.error();
    if (Status s = fold_string(file, o, "relative_to", f, false, f.relative_to); !s) return s.error();
    if (Status s = fold_number(file, o, "from_degrees", f, false, 0.0, 180.0, "an angle from 0 to 180 degrees", f.from_degrees); !s) return s.error();
    if (Status s = fold_number(file, o, "to_degrees", f, false, 0.0, 180.0, "an angle from 0 to 180 degrees", f.to_degrees); !s) return s.error();
    if (f.from_degrees == f.to_degrees) return fail(file, where + " from_degrees equals to_degrees (" + number(f.to_degrees) + "): the curve has no span");
    if (Status s = fold_number(file, o, "max_fold", f, true, 0.0, kMaxLength, "a length from 0 to 1e8", f.max_fold); !s) return s.error();
    if (Status s = fold_number(file, o, "lift_ratio", f, false, 0.0, 10.0, "a ratio from 0 to 10", f.lift_ratio); !s) return s.error();
    if (Status s = fold_number(file, o, "reach", f, false, 0.0, kMaxLength, "a length from 0 to 1e8", f.reach); !s) return s.error();
    if (const json* c = member(o, "curve")) {
        if (!c->is_string() || (*c != "linear" && *c != "smoothstep" && *c != "ease_out")) {
            return fail(file, where + " curve is " + shown(*c) + ", not \"linear\", \"smoothstep\" or \"ease_out\"");
        }
        f.curve = c->get<std::string>();
    }
    if (Status s = fold_direction(file, o, "lift_side", f, f.has_lift_side, f.lift_side); !s) return s.error();
    if (Status s = fold_direction(file, o, "bone", f, f.has_bone, f.bone); !s) return s.error();
    for (auto it = o.begin(); it != o.end(); ++it) {
        static const char* const known[] = {"joint", "relative_to", "from_degrees", "to_degrees", "max_fold", "lift_ratio", "reach", "curve", "lift_side", "bone"};
        if (std::find(std::begin(known), std::end(known), it.key()) == std::end(known)) {
            f.warnings.push_back(file.string() + ": " + where + ": unknown key '" + it.key() + "' ignored");
        }
    }
    return f;
}

// Every node's and mesh's extras.gregfold_fold (docs/gltf.md#extras). A
// bad one is kept with its error, which fails the load only if the node or
// mesh is imported.
Status read_folds(const fs::path& file, const json& root, PreparedJson& out) {
    for (const bool nodes : {true, false}) {
        Status s = each(file, root, nodes ? "nodes" : "meshes", nodes ? "node" : "mesh",
                        [&](const json& o, std::size_t i, const std::string& what) -> Status {
            const json* extras = member(o, "extras");
            const json* fold = extras && extras->is_object() ? member(*extras, "gregfold_fold") : nullptr;
            if (!fold) return {};
            const json* name = member(o, "name");
            const std::string named = name && name->is_string() ? " '" + name->get<std::string>() + "'" : "";
            const std::string where = what + named + " extras.gregfold_fold";
            Result<FoldExtras> f = read_fold(file, *fold, where);
            FoldExtras kept = f ? std::move(f.value()) : FoldExtras{};
            if (!f) {
                kept.where = where;
                kept.error = f.error().message;
            }
            (nodes ? kept.node : kept.mesh) = int(i);
            out.folds.push_back(std::move(kept));
            return {};
        });
        if (!s) return s;
    }
    return {};
}

// Indices accessors without a bufferView, taken out of their primitives.
void hide_indices_without_view(json& root, PreparedJson& prepared) {
    const json* accessors = member(root, "accessors");
    json* meshes = root.contains("meshes") ? &root["meshes"] : nullptr;
    if (!accessors || !meshes) return;
    for (std::size_t m = 0; m < meshes->size(); ++m) {
        json& prims = (*meshes)[m]["primitives"];
        for (std::size_t p = 0; p < prims.size(); ++p) {
            const json* indices = member(prims[p], "indices");
            if (!indices) continue;
            const std::uint64_t a = indices->get<std::uint64_t>();
            if (a >= accessors->size() || !(*accessors)[a].is_object() || member((*accessors)[a], "bufferView")) continue;
            prepared.hidden_indices.push_back({int(m), int(p), int(a)});
            prims[p].erase("indices");
        }
    }
}

// What tinygltf gets: no images, and a 1-byte stand-in for each buffer with
// no data (the importer refuses to read from those).
std::string for_tinygltf(json& root, PreparedJson& prepared) {
    root.erase("images");
    if (json* buffers = root.contains("buffers") ? &root["buffers"] : nullptr) {
        for (std::size_t i = 0; i < prepared.buffer_missing.size(); ++i) {
            if (!prepared.buffer_missing[i]) continue;
            (*buffers)[i]["uri"] = "data:application/octet-stream;base64,AA==";
            (*buffers)[i]["byteLength"] = 1;
        }
    }
    hide_indices_without_view(root, prepared);
    return root.dump();
}

} // namespace

Result<PreparedJson> prepare_json(const fs::path& file, std::string_view text, bool has_bin_chunk) {
    if (text.empty()) return fail(file, "the file is empty");
    if (text.substr(0, 3) == "\xEF\xBB\xBF") return fail(file, "the JSON starts with a byte order mark, which glTF forbids");
    json root;
    try {
        root = json::parse(text.begin(), text.end());
    } catch (const json::parse_error& e) {
        return fail(file, std::string("not valid JSON: ") + e.what());
    }
    if (!root.is_object()) return fail(file, "not a glTF file: the JSON is not an object");
    if (Status s = normalize(file, root); !s) return s.error();
    PreparedJson out;
    std::vector<std::uint64_t> lengths;
    if (Status s = check_buffers(file, root, has_bin_chunk, out, lengths); !s) return s.error();
    if (Status s = check_buffer_views(file, root, lengths); !s) return s.error();
    if (Status s = check_accessors(file, root); !s) return s.error();
    if (Status s = check_meshes(file, root); !s) return s.error();
    if (Status s = check_nodes_scenes_skins(file, root); !s) return s.error();
    if (Status s = check_animations(file, root); !s) return s.error();
    if (Status s = read_folds(file, root, out); !s) return s.error();
    out.text = for_tinygltf(root, out);
    return out;
}

} // namespace gregfold::gltf_detail
