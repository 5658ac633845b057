#include "skeleton.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <utility>

#include <glm/glm.hpp>

#include "scene.h"

namespace gregfold::gltf_detail {
namespace {

bool finite(const glm::mat4& m) {
    for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) {
            if (!std::isfinite(m[c][r])) return false;
        }
    }
    return true;
}

struct Channel {
    const tinygltf::AnimationChannel& channel;
    const tinygltf::AnimationSampler& sampler;
    std::uint32_t slot; // in GltfSkinInfo::nodes
    GltfChannelPath path;
    std::string where; // "animation <a> channel <c>"
};

Result<GltfInterpolation> interpolation_of(const fs::path& path, const std::string& name, const std::string& where) {
    if (name == "LINEAR" || name.empty()) return GltfInterpolation::linear;
    if (name == "STEP") return GltfInterpolation::step;
    if (name == "CUBICSPLINE") return GltfInterpolation::cubic_spline;
    return fail(path, where + " interpolation '" + name + "' is not LINEAR, STEP or CUBICSPLINE");
}

// The accessor exists, has `type` (TINYGLTF_TYPE_*) and a format the use allows.
Status check_sampler_accessor(const Reader& reader, int accessor, int type, const char* type_name, const std::string& use,
                              const std::string& where) {
    if (accessor < 0 || std::size_t(accessor) >= reader.model.accessors.size()) {
        return fail(reader.file, where + ": accessor " + std::to_string(accessor) + " does not exist");
    }
    const tinygltf::Accessor& acc = reader.model.accessors[std::size_t(accessor)];
    if (acc.type != type) return fail(reader.file, where + ": accessor " + std::to_string(accessor) + " is not " + type_name);
    const std::string problem = format_problem(acc.componentType, acc.normalized, accessor_rule(use));
    if (!problem.empty()) return fail(reader.file, where + ": accessor " + std::to_string(accessor) + " is " + problem);
    return {};
}

// Key times: at least one, finite, strictly increasing (docs/gltf.md#animations).
Status read_times(const Reader& reader, const Channel& c, GltfChannel& out) {
    const std::string where = c.where + " sampler " + std::to_string(c.channel.sampler) + " input";
    const int input = c.sampler.input;
    if (Status s = check_sampler_accessor(reader, input, TINYGLTF_TYPE_SCALAR, "SCALAR", "input", where); !s) return s;
    Result<std::vector<glm::dvec4>> t = reader.read(input, where);
    if (!t) return t.error();
    const std::string name = where + ": accessor " + std::to_string(input);
    if (t.value().empty()) return fail(reader.file, name + " has no key times");
    out.times.reserve(t.value().size());
    for (std::size_t k = 0; k < t.value().size(); ++k) {
        const double v = t.value()[k].x;
        if (!std::isfinite(v)) return fail(reader.file, name + " key time " + std::to_string(k) + " is not finite");
        if (k > 0 && !(float(v) > out.times.back())) {
            return fail(reader.file, name + " key time " + std::to_string(k) + " = " + number(v) + " is not after key time " +
                                         std::to_string(k - 1) + " = " + number(out.times.back()) + " (key times must strictly increase)");
        }
        out.times.push_back(float(v));
    }
    return {};
}

// Values: one per key (three for CUBICSPLINE), finite; rotations normalised
// (their tangents are not).
Status read_values(const Reader& reader, const Channel& c, GltfChannel& out) {
    const std::string where = c.where + " sampler " + std::to_string(c.channel.sampler) + " output";
    const bool rotation = c.path == GltfChannelPath::rotation;
    const int output = c.sampler.output;
    if (Status s = check_sampler_accessor(reader, output, rotation ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3, rotation ? "VEC4" : "VEC3",
                                          c.channel.target_path, where);
        !s) {
        return s;
    }
    Result<std::vector<glm::dvec4>> v = reader.read(output, where);
    if (!v) return v.error();
    const std::string name = where + ": accessor " + std::to_string(output);
    const bool cubic = out.interpolation == GltfInterpolation::cubic_spline;
    const std::size_t per_key = cubic ? 3 : 1;
    if (v.value().size() != per_key * out.times.size()) {
        return fail(reader.file, name + " has " + std::to_string(v.value().size()) + " elements for " + std::to_string(out.times.size()) +
                                     " key times" + (cubic ? " (CUBICSPLINE needs 3 a key: in-tangent, value, out-tangent)" : ""));
    }
    out.values.reserve(v.value().size());
    for (std::size_t k = 0; k < v.value().size(); ++k) {
        glm::dvec4 e = v.value()[k];
        if (!rotation) e.w = 0.0;
        const double len = glm::length(e);
        if (!std::isfinite(len) || len > double(std::numeric_limits<float>::max())) {
            return fail(reader.file, name + " element " + std::to_string(k) + " is not finite");
        }
        if (rotation && (!cubic || k % 3 == 1)) {
            if (len == 0.0) return fail(reader.file, name + " element " + std::to_string(k) + " is a zero quaternion, not a rotation");
            e /= len;
        }
        out.values.push_back(glm::vec4(e));
    }
    return {};
}

Result<GltfChannelPath> path_of(const std::string& p) {
    if (p == "translation") return GltfChannelPath::translation;
    if (p == "rotation") return GltfChannelPath::rotation;
    if (p == "scale") return GltfChannelPath::scale;
    return Error{ErrorCode::parse, p};
}

// Skipped channels, counted for one warning an animation.
struct Skipped {
    std::size_t outside = 0, weights = 0;
};

// The channel's target, checked; false when it is skipped.
Result<bool> channel_target(const Reader& reader, const tinygltf::Animation& a, std::size_t ci, const std::vector<std::int32_t>& slot,
                            const GltfSkinInfo& skin, Skipped& skipped, std::string& where, GltfChannelPath& path) {
    const tinygltf::AnimationChannel& ch = a.channels[ci];
    where += " channel " + std::to_string(ci);
    if (ch.sampler < 0 || std::size_t(ch.sampler) >= a.samplers.size()) {
        return fail(reader.file, where + ": sampler " + std::to_string(ch.sampler) + " does not exist (the animation has " +
                                     std::to_string(a.samplers.size()) + ")");
    }
    if (ch.target_node < 0 || std::size_t(ch.target_node) >= slot.size()) {
        return fail(reader.file, where + ": target node " + std::to_string(ch.target_node) + " does not exist");
    }
    if (ch.target_path == "weights") {
        ++skipped.weights;
        return false;
    }
    Result<GltfChannelPath> p = path_of(ch.target_path);
    if (!p) return fail(reader.file, where + ": target path '" + ch.target_path + "' is not translation, rotation, scale or weights");
    path = p.value();
    const std::int32_t s = slot[std::size_t(ch.target_node)];
    if (s < 0) {
        ++skipped.outside;
        return false;
    }
    if (skin.nodes[std::size_t(s)].has_matrix) {
        return fail(reader.file, where + ": target node " + std::to_string(ch.target_node) +
                                     " has a matrix, and glTF forbids animating a node given by a matrix");
    }
    return true;
}

Result<GltfAnimation> read_animation(const Reader& reader, std::size_t ai, const std::vector<std::int32_t>& slot, const GltfSkinInfo& skin,
                                     Skipped& skipped) {
    const tinygltf::Animation& a = reader.model.animations[ai];
    GltfAnimation out;
    out.name = a.name;
    out.index = std::uint32_t(ai);
    std::set<std::pair<int, int>> targets; // (node, path): each at most once (glTF)
    for (std::size_t ci = 0; ci < a.channels.size(); ++ci) {
        std::string where = "animation " + std::to_string(ai);
        GltfChannelPath path = GltfChannelPath::translation;
        Result<bool> used = channel_target(reader, a, ci, slot, skin, skipped, where, path);
        if (!used) return used.error();
        if (!used.value()) continue;
        const tinygltf::AnimationChannel& ch = a.channels[ci];
        if (!targets.insert({ch.target_node, int(path)}).second) {
            return fail(reader.file, where + " targets node " + std::to_string(ch.target_node) + " " + ch.target_path +
                                         " again (glTF allows one channel a node and path in an animation)");
        }
        const tinygltf::AnimationSampler& sampler = a.samplers[std::size_t(ch.sampler)];
        const Channel c{ch, sampler, std::uint32_t(slot[std::size_t(ch.target_node)]), path, where};
        GltfChannel g;
        g.node = c.slot;
        g.path = path;
        Result<GltfInterpolation> interp = interpolation_of(reader.file, sampler.interpolation, where + " sampler " + std::to_string(ch.sampler));
        if (!interp) return interp.error();
        g.interpolation = interp.value();
        if (Status s = read_times(reader, c, g); !s) return s.error();
        if (Status s = read_values(reader, c, g); !s) return s.error();
        out.start = out.channels.empty() ? g.times.front() : std::min(out.start, g.times.front());
        out.end = out.channels.empty() ? g.times.back() : std::max(out.end, g.times.back());
        out.channels.push_back(std::move(g));
    }
    return out;
}

} // namespace

Status read_skeleton(const tinygltf::Model& model, const fs::path& path, int mesh_node, const glm::mat4& mesh_world, GltfSkinInfo& skin) {
    Result<std::vector<int>> parents = node_parents(model, path);
    if (!parents) return parents.error();
    const std::vector<int>& parent = parents.value();
    const std::vector<int>& joints = model.skins[std::size_t(skin.skin)].joints;
    // The joints and every ancestor (each walk stops at a node already in).
    std::vector<char> in(parent.size(), 0);
    for (int j : joints) {
        for (int v = j; v >= 0 && !in[std::size_t(v)]; v = parent[std::size_t(v)]) in[std::size_t(v)] = 1;
    }
    // Depth first from the roots, so every parent comes before its children.
    std::vector<std::int32_t> slot(parent.size(), -1);
    std::vector<int> stack;
    for (std::size_t i = parent.size(); i-- > 0;) {
        if (in[i] && parent[i] < 0) stack.push_back(int(i));
    }
    while (!stack.empty()) {
        const int v = stack.back();
        stack.pop_back();
        Result<GltfSkeletonNode> n = node_transform(path, model.nodes[std::size_t(v)], v);
        if (!n) return n.error();
        n.value().parent = parent[std::size_t(v)] < 0 ? -1 : slot[std::size_t(parent[std::size_t(v)])];
        slot[std::size_t(v)] = std::int32_t(skin.nodes.size());
        skin.nodes.push_back(std::move(n.value()));
        const std::vector<int>& children = model.nodes[std::size_t(v)].children;
        for (auto c = children.rbegin(); c != children.rend(); ++c) {
            if (in[std::size_t(*c)]) stack.push_back(*c);
        }
    }
    for (int j : joints) skin.joint_nodes.push_back(std::uint32_t(slot[std::size_t(j)]));
    skin.world_to_mesh = glm::inverse(mesh_world);
    if (glm::determinant(mesh_world) == 0.0f || !finite(skin.world_to_mesh)) {
        return fail(path, "node " + std::to_string(mesh_node) + " (skinned by skin " + std::to_string(skin.skin) +
                              ") has a singular world transform, so joint matrices cannot act on its imported positions");
    }
    return {};
}

Status read_animations(const Reader& reader, const GltfSkinInfo& skin, std::vector<GltfAnimation>& out, std::vector<std::string>& warnings) {
    if (skin.nodes.empty()) return {};
    std::vector<std::int32_t> slot(reader.model.nodes.size(), -1);
    for (std::size_t i = 0; i < skin.nodes.size(); ++i) slot[skin.nodes[i].node] = std::int32_t(i);
    for (std::size_t ai = 0; ai < reader.model.animations.size(); ++ai) {
        Skipped skipped;
        Result<GltfAnimation> a = read_animation(reader, ai, slot, skin, skipped);
        if (!a) return a.error();
        const std::string name = "animation " + std::to_string(ai) + " '" + a.value().name + "'";
        if (skipped.outside + skipped.weights > 0) {
            warnings.push_back(reader.file.string() + ": " + name + ": " + std::to_string(skipped.outside) +
                               " channels on nodes outside skin " + std::to_string(skin.skin) + "'s skeleton and " +
                               std::to_string(skipped.weights) + " on morph weights are ignored");
        }
        if (a.value().channels.empty()) {
            warnings.push_back(reader.file.string() + ": " + name + " moves no node of the skeleton; not kept");
            continue;
        }
        out.push_back(std::move(a.value()));
    }
    return {};
}

} // namespace gregfold::gltf_detail
