#include "scene.h"

#include <cmath>
#include <limits>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

namespace gregfold::gltf_detail {
namespace {

constexpr const char* kTreeRule = "; glTF nodes must form strict trees";

// A transform value must be a finite float (converting a larger double to
// float is undefined behaviour).
Status check_floats(const fs::path& path, const std::vector<double>& values, int node, const char* what) {
    for (std::size_t k = 0; k < values.size(); ++k) {
        if (!std::isfinite(values[k]) || std::abs(values[k]) > double(std::numeric_limits<float>::max())) {
            return fail(path, "node " + std::to_string(node) + " " + what + "[" + std::to_string(k) + "] is " + number(values[k]) +
                                  ", not a finite float");
        }
    }
    return {};
}

} // namespace

glm::mat4 trs_matrix(const GltfTrs& t) {
    glm::mat4 m = glm::mat4_cast(t.rotation);
    m[0] *= t.scale.x;
    m[1] *= t.scale.y;
    m[2] *= t.scale.z;
    m[3] = glm::vec4(t.translation, 1.0f);
    return m;
}

Result<GltfSkeletonNode> node_transform(const fs::path& path, const tinygltf::Node& node, int ni) {
    for (auto [values, name] : {std::pair{&node.matrix, "matrix"}, {&node.translation, "translation"}, {&node.rotation, "rotation"},
                                {&node.scale, "scale"}}) {
        if (Status s = check_floats(path, *values, ni, name); !s) return s.error();
    }
    GltfSkeletonNode out;
    out.name = node.name;
    out.node = std::uint32_t(ni);
    if (node.matrix.size() == 16) {
        out.has_matrix = true;
        for (int k = 0; k < 16; ++k) glm::value_ptr(out.local)[k] = float(node.matrix[std::size_t(k)]);
        return out;
    }
    if (node.translation.size() == 3) out.rest.translation = glm::vec3(float(node.translation[0]), float(node.translation[1]), float(node.translation[2]));
    if (node.rotation.size() == 4) {
        // glTF requires a unit quaternion; in floats a written one is only
        // nearly unit. Normalised in double, so large finite values do not overflow.
        const glm::dvec4 q(node.rotation[0], node.rotation[1], node.rotation[2], node.rotation[3]);
        const double len = glm::length(q);
        if (len > 0.0 && std::isfinite(len)) out.rest.rotation = glm::quat(float(q.w / len), float(q.x / len), float(q.y / len), float(q.z / len));
    }
    if (node.scale.size() == 3) out.rest.scale = glm::vec3(float(node.scale[0]), float(node.scale[1]), float(node.scale[2]));
    out.local = trs_matrix(out.rest);
    return out;
}

namespace {

Result<glm::mat4> local_transform(const fs::path& path, const tinygltf::Node& node, int ni) {
    Result<GltfSkeletonNode> t = node_transform(path, node, ni);
    if (!t) return t.error();
    return t.value().local;
}

// Following parents from each node (at most one each) must end at a root.
Status check_acyclic(const fs::path& path, const std::vector<int>& parent) {
    std::vector<char> state(parent.size(), 0); // 0 unseen, 1 on the current walk, 2 leads to a root
    std::vector<int> walk;
    for (std::size_t start = 0; start < parent.size(); ++start) {
        int v = int(start);
        while (v >= 0 && state[std::size_t(v)] == 0) {
            state[std::size_t(v)] = 1;
            walk.push_back(v);
            v = parent[std::size_t(v)];
        }
        if (v >= 0 && state[std::size_t(v)] == 1) return fail(path, "node " + std::to_string(v) + " is part of a cycle");
        for (int w : walk) state[std::size_t(w)] = 2;
        walk.clear();
    }
    return {};
}

// The default scene's roots, each a root and listed once; without scenes,
// the nodes that have no parent.
Result<std::vector<int>> scene_roots(const tinygltf::Model& model, const fs::path& path, const std::vector<int>& parent) {
    std::vector<int> roots;
    if (model.scenes.empty()) {
        for (std::size_t i = 0; i < parent.size(); ++i) {
            if (parent[i] < 0) roots.push_back(int(i));
        }
        return roots;
    }
    const int scene = model.defaultScene >= 0 ? model.defaultScene : 0;
    if (std::size_t(scene) >= model.scenes.size()) return fail(path, "the default scene " + std::to_string(scene) + " does not exist");
    const std::string name = "scene " + std::to_string(scene);
    std::vector<char> listed(model.nodes.size(), 0);
    for (int r : model.scenes[std::size_t(scene)].nodes) {
        if (r < 0 || std::size_t(r) >= model.nodes.size()) return fail(path, "node " + std::to_string(r) + " does not exist");
        if (listed[std::size_t(r)]) return fail(path, name + " lists node " + std::to_string(r) + " twice" + kTreeRule);
        if (parent[std::size_t(r)] >= 0) {
            return fail(path, name + " lists node " + std::to_string(r) + " as a root, but it is a child of node " +
                                  std::to_string(parent[std::size_t(r)]) + kTreeRule);
        }
        listed[std::size_t(r)] = 1;
        roots.push_back(r);
    }
    return roots;
}

// The node's mesh, if it has one to import.
Status add_instance(const tinygltf::Model& model, const fs::path& path, int ni, const glm::mat4& world, const std::string& only,
                    std::vector<MeshInstance>& out) {
    const tinygltf::Node& node = model.nodes[std::size_t(ni)];
    if (node.mesh < 0) return {};
    const std::string name = "node " + std::to_string(ni);
    if (std::size_t(node.mesh) >= model.meshes.size()) {
        return fail(path, name + " names mesh " + std::to_string(node.mesh) + ", which does not exist");
    }
    if (node.skin >= 0 && std::size_t(node.skin) >= model.skins.size()) {
        return fail(path, name + " names skin " + std::to_string(node.skin) + ", which does not exist");
    }
    if (only.empty() || model.meshes[std::size_t(node.mesh)].name == only) out.push_back({ni, node.mesh, node.skin, world});
    return {};
}

} // namespace

// Each node's parent (-1 for none), every child checked to exist and to
// have no other parent.
Result<std::vector<int>> node_parents(const tinygltf::Model& model, const fs::path& path) {
    std::vector<int> parent(model.nodes.size(), -1);
    for (std::size_t p = 0; p < model.nodes.size(); ++p) {
        for (int c : model.nodes[p].children) {
            const std::string child = "node " + std::to_string(c);
            if (c < 0 || std::size_t(c) >= model.nodes.size()) return fail(path, child + " does not exist (a child of node " + std::to_string(p) + ")");
            if (std::size_t(c) == p) return fail(path, child + " is part of a cycle (it is its own child)");
            int& pc = parent[std::size_t(c)];
            if (pc == int(p)) return fail(path, child + " is listed twice among the children of node " + std::to_string(p) + kTreeRule);
            if (pc >= 0) return fail(path, child + " has two parents, nodes " + std::to_string(pc) + " and " + std::to_string(p) + kTreeRule);
            pc = int(p);
        }
    }
    if (Status s = check_acyclic(path, parent); !s) return s.error();
    return parent;
}

Result<std::vector<MeshInstance>> mesh_instances(const tinygltf::Model& model, const fs::path& path, const std::string& only) {
    Result<std::vector<int>> parent = node_parents(model, path);
    if (!parent) return parent.error();
    std::vector<MeshInstance> out;
    bool any_node_mesh = false;
    for (const tinygltf::Node& n : model.nodes) any_node_mesh = any_node_mesh || n.mesh >= 0;
    if (model.scenes.empty() && !any_node_mesh) { // a bare mesh file
        for (std::size_t m = 0; m < model.meshes.size(); ++m) {
            if (only.empty() || model.meshes[m].name == only) out.push_back({-1, int(m), -1, glm::mat4(1.0f)});
        }
        return out;
    }
    Result<std::vector<int>> roots = scene_roots(model, path, parent.value());
    if (!roots) return roots.error();
    // Depth first, children in order, with an explicit stack: a tree, so each node once.
    std::vector<std::pair<int, glm::mat4>> stack;
    for (auto r = roots.value().rbegin(); r != roots.value().rend(); ++r) stack.emplace_back(*r, glm::mat4(1.0f));
    while (!stack.empty()) {
        const auto [ni, parent_world] = stack.back();
        stack.pop_back();
        Result<glm::mat4> local = local_transform(path, model.nodes[std::size_t(ni)], ni);
        if (!local) return local.error();
        const glm::mat4 world = parent_world * local.value();
        if (Status s = add_instance(model, path, ni, world, only, out); !s) return s.error();
        const std::vector<int>& children = model.nodes[std::size_t(ni)].children;
        for (auto c = children.rbegin(); c != children.rend(); ++c) stack.emplace_back(*c, world);
    }
    return out;
}

} // namespace gregfold::gltf_detail
