#include "gregfold/gltf.h"

#include <algorithm>
#include <cmath>
#include <new>
#include <string>

#include <glm/glm.hpp>

#include "accessor.h"
#include "parse.h"
#include "scene.h"
#include "skeleton.h"

namespace gregfold {
namespace {

using namespace gltf_detail;

// Past this the builder's float arithmetic (squared lengths of cross
// products of edges) overflows, which it would report as a degenerate
// triangle; an import says so instead (docs/gltf.md#limits).
constexpr double kMaxCoordinate = 1e8;

// What the mesh arrays hold per vertex: position, normal, uv, fold weight,
// joints and weights (each primitive pads the optional ones it lacks).
constexpr std::uint64_t kBytesPerVertex =
    2 * sizeof(glm::vec3) + sizeof(glm::vec2) + sizeof(float) + sizeof(glm::uvec4) + sizeof(glm::vec4);

bool uses_extension(const tinygltf::Model& model, const std::string& name) {
    return std::find(model.extensionsUsed.begin(), model.extensionsUsed.end(), name) != model.extensionsUsed.end() ||
           std::find(model.extensionsRequired.begin(), model.extensionsRequired.end(), name) != model.extensionsRequired.end();
}

// What the imported primitives add up to. An optional attribute is kept only
// if every primitive has it, so each primitive pads the ones it lacks.
struct Import {
    Import(const Parsed& parsed, const fs::path& p, const GltfOptions& o, Budget& budget)
        : model(parsed.model), path(p), options(o), quantized(uses_extension(parsed.model, "KHR_mesh_quantization")),
          reader{parsed.model, p, o, budget, parsed.buffer_missing} {}

    const tinygltf::Model& model;
    const fs::path& path;
    const GltfOptions& options;
    const bool quantized;
    Reader reader;
    GltfMesh out;
    bool all_normals = true, all_uvs = true, all_skin = true;
    bool any_fold = false; // _FOLD is kept if any primitive has it (0 where one has none)
    std::vector<glm::vec3> normals;
    std::vector<glm::vec2> uvs;
    std::vector<glm::uvec4> joints;
    std::vector<glm::vec4> weights;
    std::vector<float> fold;
    int skin_used = -1;
    int skin_node = -1;       // the first node the skin is used by
    glm::mat4 skin_world{1.0f}; // and its world transform, which the import applied
    std::string skipped; // the first primitive skipped for having no POSITION
};

// The accessor's component type is one `use` allows (docs/gltf.md#attributes).
Status check_format(const Import& im, int accessor, const std::string& use, const std::string& label) {
    const tinygltf::Accessor& acc = im.model.accessors[std::size_t(accessor)];
    const std::string problem = format_problem(acc.componentType, acc.normalized, accessor_rule(use, im.quantized));
    if (problem.empty()) return {};
    return fail(im.path, label + ": accessor " + std::to_string(accessor) + " is " + problem);
}

// The primitive's attribute `name` where it has `comps` components, a
// format the attribute allows and one element per position; store is given
// each element. False when absent.
template <class Store>
Result<bool> read_attribute(const Import& im, const tinygltf::Primitive& prim, const std::string& where, const char* name, int comps,
                            std::size_t n, Store&& store) {
    const auto it = prim.attributes.find(name);
    if (it == prim.attributes.end()) return false;
    const std::string label = where + " " + name;
    if (it->second < 0 || std::size_t(it->second) >= im.model.accessors.size() ||
        component_count(im.model.accessors[std::size_t(it->second)].type) != comps) {
        return fail(im.path, label + ": accessor " + std::to_string(it->second) + " is missing or not " + std::to_string(comps) + " components");
    }
    if (Status s = check_format(im, it->second, name, label); !s) return s.error();
    Result<std::vector<glm::dvec4>> a = im.reader.read(it->second, label);
    if (!a) return a.error();
    if (a.value().size() != n) {
        return fail(im.path, label + " has " + std::to_string(a.value().size()) + " elements for " + std::to_string(n) + " positions");
    }
    for (const glm::dvec4& v : a.value()) store(v);
    return true;
}

// A world-space position the builder can work with: finite, and small
// enough that its arithmetic does not overflow.
Status check_position(const Import& im, const std::string& where, std::size_t i, const glm::vec4& w) {
    if (!std::isfinite(w.x) || !std::isfinite(w.y) || !std::isfinite(w.z)) {
        return fail(im.path, where + ": node transform makes POSITION element " + std::to_string(i) + " non-finite");
    }
    const double largest = std::max({std::abs(double(w.x)), std::abs(double(w.y)), std::abs(double(w.z))});
    if (largest > kMaxCoordinate) {
        return fail(im.path, where + ": POSITION element " + std::to_string(i) + " coordinates overflow: " + number(largest) +
                                 " (node transforms applied) is beyond 1e8, where the builder's float arithmetic overflows");
    }
    return {};
}

// The primitive's POSITIONs in world space, appended to the mesh; their count.
Result<std::size_t> add_positions(Import& im, const tinygltf::Primitive& prim, const std::string& where, const glm::mat4& world) {
    const auto position = prim.attributes.find("POSITION");
    if (position == prim.attributes.end()) return fail(im.path, where + " has no POSITION");
    const int a = position->second;
    if (a < 0 || std::size_t(a) >= im.model.accessors.size() || im.model.accessors[std::size_t(a)].type != TINYGLTF_TYPE_VEC3) {
        return fail(im.path, where + " POSITION: accessor " + std::to_string(a) + " is missing or not VEC3");
    }
    if (Status s = check_format(im, a, "POSITION", where + " POSITION"); !s) return s.error();
    Result<std::vector<glm::dvec4>> p = im.reader.read(a, where + " POSITION");
    if (!p) return p.error();
    for (std::size_t i = 0; i < p.value().size(); ++i) {
        const glm::dvec4& v = p.value()[i];
        if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
            return fail(im.path, where + " POSITION accessor " + std::to_string(a) + " element " + std::to_string(i) + " is not finite");
        }
        const glm::vec4 w = world * glm::vec4(float(v.x), float(v.y), float(v.z), 1.0f);
        if (Status s = check_position(im, where, i, w); !s) return s.error();
        im.out.mesh.positions.push_back(glm::vec3(w));
    }
    return p.value().size();
}

// NORMAL, TEXCOORD_0 and _FOLD of the primitive's n vertices, the ones it
// lacks padded with zeros.
Status add_surface_attributes(Import& im, const tinygltf::Primitive& prim, const std::string& where, std::size_t n, const glm::mat4& world) {
    const glm::mat3 normal_matrix = glm::transpose(glm::inverse(glm::mat3(world)));
    Result<bool> has_n = read_attribute(im, prim, where, "NORMAL", 3, n, [&](const glm::dvec4& v) {
        glm::vec3 nn = normal_matrix * glm::vec3(float(v.x), float(v.y), float(v.z));
        const float l = glm::length(nn);
        im.normals.push_back(std::isfinite(l) && l > 0.0f ? nn / l : glm::vec3(0.0f));
    });
    if (!has_n) return has_n.error();
    Result<bool> has_uv =
        read_attribute(im, prim, where, "TEXCOORD_0", 2, n, [&](const glm::dvec4& v) { im.uvs.push_back(glm::vec2(float(v.x), float(v.y))); });
    if (!has_uv) return has_uv.error();
    Result<bool> has_fold = read_attribute(im, prim, where, "_FOLD", 1, n, [&](const glm::dvec4& v) { im.fold.push_back(float(v.x)); });
    if (!has_fold) return has_fold.error();
    const std::size_t count = im.out.mesh.positions.size();
    im.any_fold = im.any_fold || has_fold.value();
    im.all_normals = im.all_normals && has_n.value();
    im.all_uvs = im.all_uvs && has_uv.value();
    if (!has_fold.value()) im.fold.resize(count, 0.0f);
    if (!has_n.value()) im.normals.resize(count, glm::vec3(0.0f));
    if (!has_uv.value()) im.uvs.resize(count, glm::vec2(0.0f));
    return {};
}

// JOINTS_0 (unsigned, so the cast is exact) and WEIGHTS_0, or zeros. With
// the node's skin (skin >= 0), every joint index must name one of its joints.
Status add_skin_attributes(Import& im, const tinygltf::Primitive& prim, const std::string& where, std::size_t n, int skin) {
    const std::size_t first = im.joints.size();
    Result<bool> has_j = read_attribute(im, prim, where, "JOINTS_0", 4, n, [&](const glm::dvec4& v) { im.joints.push_back(glm::uvec4(v)); });
    if (!has_j) return has_j.error();
    if (has_j.value() && skin >= 0) {
        const std::size_t joints = im.model.skins[std::size_t(skin)].joints.size();
        for (std::size_t i = first; i < im.joints.size(); ++i) {
            for (int c = 0; c < 4; ++c) {
                if (im.joints[i][c] < joints) continue;
                return fail(im.path, where + " JOINTS_0: accessor " + std::to_string(prim.attributes.at("JOINTS_0")) + " element " +
                                         std::to_string(i - first) + " joint " + std::to_string(c) + " = " + std::to_string(im.joints[i][c]) +
                                         " is out of range (skin " + std::to_string(skin) + " has " + std::to_string(joints) + " joints)");
            }
        }
    }
    Result<bool> has_w = read_attribute(im, prim, where, "WEIGHTS_0", 4, n, [&](const glm::dvec4& v) { im.weights.push_back(glm::vec4(v)); });
    if (!has_w) return has_w.error();
    const std::size_t count = im.out.mesh.positions.size();
    im.all_skin = im.all_skin && has_j.value() && has_w.value();
    if (!(has_j.value() && has_w.value())) {
        im.joints.resize(count, glm::uvec4(0));
        im.weights.resize(count, glm::vec4(0.0f));
    }
    return {};
}

// A count that is not a multiple of 3 leaves an incomplete triangle, which
// glTF does not draw (the validator warns): it is dropped, with a warning.
std::size_t whole_triangles(Import& im, const std::string& what, std::size_t count) {
    if (count % 3 != 0) {
        im.out.warnings.push_back(im.path.string() + ": " + what + " is not a multiple of 3; the last " + std::to_string(count % 3) +
                                  " are ignored");
    }
    return count - count % 3;
}

// The primitive's triangles, on its n vertices from `base` on.
Status add_indices(Import& im, const tinygltf::Primitive& prim, const std::string& where, std::size_t base, std::size_t n) {
    std::vector<std::uint32_t>& indices = im.out.mesh.indices;
    if (prim.indices < 0) {
        const std::size_t used = whole_triangles(im, where + ": " + std::to_string(n) + " vertices without indices", n);
        for (std::size_t i = 0; i < used; ++i) indices.push_back(std::uint32_t(base + i));
        return {};
    }
    const std::string name = "indices accessor " + std::to_string(prim.indices);
    double restart = -1.0; // the largest value of the type: primitive restart, which glTF forbids
    if (std::size_t(prim.indices) < im.model.accessors.size()) {
        const tinygltf::Accessor& acc = im.model.accessors[std::size_t(prim.indices)];
        const std::string problem = format_problem(acc.componentType, acc.normalized, accessor_rule("indices"));
        if (acc.type != TINYGLTF_TYPE_SCALAR || !problem.empty()) {
            return fail(im.path, where + ": " + name + " is not unsigned integer scalars" + (problem.empty() ? "" : " (it is " + problem + ")"));
        }
        restart = acc.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ? 255.0
                  : acc.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 65535.0 : 4294967295.0;
    }
    Result<std::vector<glm::dvec4>> idx = im.reader.read(prim.indices, where + " indices");
    if (!idx) return idx.error();
    const std::size_t used = whole_triangles(im, where + ": " + std::to_string(idx.value().size()) + " indices", idx.value().size());
    for (std::size_t i = 0; i < idx.value().size(); ++i) {
        const double v = idx.value()[i].x; // an unsigned integer, exact in a double
        if (v == restart) {
            return fail(im.path, where + ": " + name + " index " + std::to_string(i) + " = " + std::to_string(std::uint64_t(v)) +
                                     " is the primitive restart value, which glTF forbids");
        }
        if (!(v < double(n))) {
            return fail(im.path, where + ": " + name + " index " + std::to_string(i) + " = " + std::to_string(std::uint64_t(v)) +
                                     " is out of range (" + std::to_string(n) + " vertices)");
        }
        if (i < used) indices.push_back(std::uint32_t(base + std::size_t(v)));
    }
    return {};
}

std::string primitive_name(const tinygltf::Mesh& m, std::size_t pi) { return "mesh '" + m.name + "' primitive " + std::to_string(pi); }

Status add_primitive(Import& im, const tinygltf::Mesh& m, std::size_t pi, const glm::mat4& world, int skin) {
    const tinygltf::Primitive& prim = m.primitives[pi];
    const std::string where = primitive_name(m, pi);
    const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES) return fail(im.path, where + ": mode " + std::to_string(mode) + " is not triangles (4)");
    if (prim.attributes.find("POSITION") == prim.attributes.end()) { // glTF: such a primitive is not drawn
        if (im.skipped.empty()) im.skipped = where + " has no POSITION";
        im.out.warnings.push_back(im.path.string() + ": " + where + " has no POSITION; skipped");
        return {};
    }
    const std::size_t base = im.out.mesh.positions.size();
    Result<std::size_t> n = add_positions(im, prim, where, world);
    if (!n) return n.error();
    if (Status s = add_surface_attributes(im, prim, where, n.value(), world); !s) return s;
    if (Status s = add_skin_attributes(im, prim, where, n.value(), skin); !s) return s;
    if (Status s = add_indices(im, prim, where, base, n.value()); !s) return s;
    ++im.out.primitives;
    return {};
}

// The element count of an accessor a primitive uses (0 if it does not
// exist, which reading it reports), within options.max_elements.
Result<std::uint64_t> planned_count(const Import& im, int accessor, const std::string& label) {
    if (accessor < 0 || std::size_t(accessor) >= im.model.accessors.size()) return std::uint64_t(0);
    if (Status s = im.reader.check_count(accessor, label + ": accessor " + std::to_string(accessor)); !s) return s.error();
    return std::uint64_t(im.model.accessors[std::size_t(accessor)].count);
}

// The mesh arrays of every primitive of every instance, charged to the
// budget and reserved before any accessor is read.
Status reserve_output(Import& im, const std::vector<MeshInstance>& instances) {
    std::optional<std::uint64_t> vertices = 0, indices = 0;
    for (const MeshInstance& inst : instances) {
        const tinygltf::Mesh& m = im.model.meshes[std::size_t(inst.mesh)];
        for (std::size_t pi = 0; pi < m.primitives.size(); ++pi) {
            const tinygltf::Primitive& prim = m.primitives[pi];
            const auto position = prim.attributes.find("POSITION");
            Result<std::uint64_t> v = planned_count(im, position == prim.attributes.end() ? -1 : position->second, primitive_name(m, pi) + " POSITION");
            if (!v) return v.error();
            Result<std::uint64_t> i = prim.indices < 0 ? v : planned_count(im, prim.indices, primitive_name(m, pi) + " indices");
            if (!i) return i.error();
            vertices = checked_add(vertices, v.value());
            indices = checked_add(indices, i.value());
        }
    }
    const std::string what = "the imported mesh (" + (vertices ? std::to_string(*vertices) : "over 2^64") + " vertices, " +
                             (indices ? std::to_string(*indices) : "over 2^64") + " indices)";
    if (Status s = im.reader.budget.charge(checked_add(checked_mul(vertices, kBytesPerVertex), checked_mul(indices, 4)), what); !s) return s;
    const std::size_t nv = std::size_t(*vertices);
    im.out.mesh.positions.reserve(nv);
    im.out.mesh.indices.reserve(std::size_t(*indices));
    im.normals.reserve(nv);
    im.uvs.reserve(nv);
    im.fold.reserve(nv);
    im.joints.reserve(nv);
    im.weights.reserve(nv);
    return {};
}

// The optional attributes that the import keeps, moved into the mesh.
void keep_attributes(Import& im) {
    TriangleMesh& mesh = im.out.mesh;
    if (im.any_fold) mesh.fold = std::move(im.fold);
    if (im.all_normals) mesh.normals = std::move(im.normals);
    if (im.all_uvs) mesh.uvs = std::move(im.uvs);
    if (im.all_skin) {
        mesh.joints = std::move(im.joints);
        mesh.weights = std::move(im.weights);
    }
}

// The inverse bind matrices of the skin's joints (identity when absent, as glTF says).
Status read_inverse_binds(Import& im, const tinygltf::Skin& skin, const std::string& where) {
    GltfSkinInfo& out = im.out.skin;
    const tinygltf::Model& model = im.model;
    out.inverse_bind.assign(skin.joints.size(), glm::mat4(1.0f));
    if (skin.inverseBindMatrices < 0) return {};
    const std::string ibm_where = where + " inverseBindMatrices";
    if (model.accessors.size() <= std::size_t(skin.inverseBindMatrices) ||
        model.accessors[std::size_t(skin.inverseBindMatrices)].type != TINYGLTF_TYPE_MAT4) {
        return fail(im.path, ibm_where + " is not a MAT4 accessor");
    }
    if (Status s = check_format(im, skin.inverseBindMatrices, "inverseBindMatrices", ibm_where); !s) return s;
    Result<std::vector<glm::dvec4>> ibm = im.reader.read(skin.inverseBindMatrices, ibm_where);
    if (!ibm) return ibm.error();
    if (ibm.value().size() != 4 * skin.joints.size()) {
        return fail(im.path, ibm_where + " has " + std::to_string(ibm.value().size() / 4) + " matrices for " +
                                 std::to_string(skin.joints.size()) + " joints");
    }
    for (std::size_t j = 0; j < skin.joints.size(); ++j) {
        for (int c = 0; c < 4; ++c) {
            const glm::dvec4& column = ibm.value()[4 * j + std::size_t(c)];
            if (!std::isfinite(column.x) || !std::isfinite(column.y) || !std::isfinite(column.z) || !std::isfinite(column.w)) {
                return fail(im.path, ibm_where + ": accessor " + std::to_string(skin.inverseBindMatrices) + " matrix " + std::to_string(j) +
                                         " is not finite");
            }
            out.inverse_bind[j][c] = glm::vec4(column);
        }
    }
    return {};
}

// The first skin an imported node uses: its joints, their inverse binds,
// the skeleton and the animations that move it.
Status read_skin(Import& im) {
    const tinygltf::Model& model = im.model;
    if (im.skin_used < 0 || std::size_t(im.skin_used) >= model.skins.size()) return {};
    const tinygltf::Skin& skin = model.skins[std::size_t(im.skin_used)];
    GltfSkinInfo& out = im.out.skin;
    const std::string where = "skin " + std::to_string(im.skin_used);
    for (int j : skin.joints) {
        if (j < 0 || std::size_t(j) >= model.nodes.size()) return fail(im.path, where + " joint " + std::to_string(j) + " does not exist");
        out.joint_names.push_back(model.nodes[std::size_t(j)].name);
    }
    out.skin = im.skin_used;
    if (Status s = read_inverse_binds(im, skin, where); !s) return s;
    if (Status s = read_skeleton(model, im.path, im.skin_node, im.skin_world, out); !s) return s;
    return read_animations(im.reader, out, im.out.animations, im.out.warnings);
}

// Joint `name`'s index in the skin (docs/gltf.md#extras).
Result<std::uint32_t> fold_joint(const Import& im, const FoldExtras& f, const char* key, const std::string& name) {
    const std::vector<std::string>& names = im.out.skin.joint_names;
    const auto it = std::find(names.begin(), names.end(), name);
    if (it != names.end()) return std::uint32_t(it - names.begin());
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "'" : ", '") + n + "'";
    return fail(im.path, f.where + " " + key + " '" + name + "' is not a joint of skin " + std::to_string(im.out.skin.skin) + " (its joints: " +
                             list + ")");
}

// Rest world transforms of the skeleton's nodes (parents come first).
std::vector<glm::mat4> rest_worlds(const GltfSkinInfo& skin) {
    std::vector<glm::mat4> world(skin.nodes.size());
    for (std::size_t n = 0; n < skin.nodes.size(); ++n) {
        const std::int32_t p = skin.nodes[n].parent;
        world[n] = p >= 0 ? world[std::size_t(p)] * skin.nodes[n].local : skin.nodes[n].local;
    }
    return world;
}

// The joint's bone at rest, in the imported positions' space: towards its
// first child joint, else its local +y (Blender's bone axis).
Result<glm::vec3> rest_bone(const Import& im, const FoldExtras& f, std::uint32_t joint) {
    const GltfSkinInfo& skin = im.out.skin;
    const std::vector<glm::mat4> world = rest_worlds(skin);
    const std::uint32_t node = skin.joint_nodes[joint];
    const glm::vec3 at(world[node][3]);
    glm::vec3 bone(0.0f);
    for (std::uint32_t j = 0; j < skin.joint_nodes.size() && bone == glm::vec3(0.0f); ++j) {
        if (skin.nodes[skin.joint_nodes[j]].parent == std::int32_t(node)) bone = glm::vec3(world[skin.joint_nodes[j]][3]) - at;
    }
    if (!(glm::length(bone) > 1e-6f * std::max(1.0f, glm::length(at)))) bone = glm::mat3(world[node]) * glm::vec3(0.0f, 1.0f, 0.0f);
    const float l = glm::length(bone);
    if (!std::isfinite(l) || !(l > 0.0f)) return fail(im.path, f.where + ": joint '" + f.joint + "' has no bone direction at rest; give \"bone\"");
    return bone / l;
}

// The reference joint when relative_to is absent: the nearest ancestor that is a joint.
Result<std::uint32_t> parent_joint(const Import& im, const FoldExtras& f, std::uint32_t joint) {
    const GltfSkinInfo& skin = im.out.skin;
    for (std::int32_t n = skin.nodes[skin.joint_nodes[joint]].parent; n >= 0; n = skin.nodes[std::size_t(n)].parent) {
        const auto it = std::find(skin.joint_nodes.begin(), skin.joint_nodes.end(), std::uint32_t(n));
        if (it != skin.joint_nodes.end()) return std::uint32_t(it - skin.joint_nodes.begin());
    }
    return fail(im.path, f.where + " has no relative_to, and joint '" + f.joint + "' has no parent joint to measure against");
}

// docs/gltf.md#extras: the names resolved, the bone found, the driver made.
Result<GltfFoldDriver> resolve_fold(const Import& im, const FoldExtras& f) {
    if (im.out.skin.skin < 0) return fail(im.path, f.where + " names joint '" + f.joint + "', but no imported mesh is skinned");
    GltfFoldDriver out;
    out.given = true;
    out.source = f.where.substr(0, f.where.size() - std::string(" extras.gregfold_fold").size());
    Result<std::uint32_t> joint = fold_joint(im, f, "joint", f.joint);
    if (!joint) return joint.error();
    Result<std::uint32_t> reference = f.relative_to.empty() ? parent_joint(im, f, joint.value()) : fold_joint(im, f, "relative_to", f.relative_to);
    if (!reference) return reference.error();
    if (reference.value() == joint.value()) return fail(im.path, f.where + " relative_to is the joint itself ('" + f.joint + "')");
    Result<glm::vec3> bone = f.has_bone ? Result<glm::vec3>(glm::vec3(glm::normalize(f.bone))) : rest_bone(im, f, joint.value());
    if (!bone) return bone.error();
    out.joint_name = f.joint;
    out.reference_name = im.out.skin.joint_names[reference.value()];
    JointAngleDriver& d = out.driver;
    d.joint = joint.value();
    d.reference_joint = reference.value();
    d.bone = d.reference = bone.value(); // the raise relative to the reference joint: 0 at rest (docs/fold.md#fold-drivers)
    d.angle_from = float(glm::radians(f.from_degrees));
    d.angle_to = float(glm::radians(f.to_degrees));
    d.curve = f.curve == "smoothstep" ? DriveCurve::smoothstep : f.curve == "ease_out" ? DriveCurve::ease_out : DriveCurve::linear;
    out.max_fold = float(f.max_fold);
    out.lift_ratio = float(f.lift_ratio);
    out.reach = f.reach >= 0.0 ? float(f.reach) : kReachPerFold * out.max_fold;
    out.lift_side = f.has_lift_side ? glm::vec3(glm::normalize(f.lift_side)) : -bone.value();
    if (Status s = validate_driver(d); !s) return fail(im.path, f.where + ": " + s.error().message);
    return out;
}

// The first imported node, or else its mesh, that gives a fold driver;
// others are ignored with a warning.
Status read_fold_driver(Import& im, const std::vector<FoldExtras>& folds, const std::vector<MeshInstance>& instances) {
    const FoldExtras* chosen = nullptr;
    for (const MeshInstance& inst : instances) {
        for (const FoldExtras& f : folds) {
            if (!(f.node >= 0 && f.node == inst.node) && !(f.mesh >= 0 && f.mesh == inst.mesh)) continue;
            if (!f.error.empty()) return Error{ErrorCode::parse, f.error};
            if (!chosen) {
                chosen = &f;
            } else if (&f != chosen) {
                im.out.warnings.push_back(im.path.string() + ": " + f.where + " is ignored: " + chosen->where + " drives the fold");
            }
        }
    }
    if (!chosen) return {};
    for (const std::string& w : chosen->warnings) im.out.warnings.push_back(w);
    Result<GltfFoldDriver> d = resolve_fold(im, *chosen);
    if (!d) return d.error();
    im.out.fold_driver = std::move(d.value());
    return {};
}

// A required extension that changes where the geometry is cannot be ignored.
Status check_required_extensions(const tinygltf::Model& model, const fs::path& path) {
    for (const std::string& e : model.extensionsRequired) {
        if (e == "KHR_draco_mesh_compression" || e == "EXT_meshopt_compression" || e == "EXT_mesh_gpu_instancing") {
            return fail(path, "the file requires the extension " + e + ", which the importer does not support");
        }
    }
    return {};
}

Result<GltfMesh> load(const fs::path& path, const GltfOptions& options) {
    Budget budget(path, options.max_memory_bytes);
    Result<Parsed> parsed = parse_file(path, options, budget);
    if (!parsed) return parsed.error();
    if (Status s = check_required_extensions(parsed.value().model, path); !s) return s.error();
    Import im(parsed.value(), path, options, budget);
    if (!parsed.value().warning.empty()) im.out.warnings.push_back(parsed.value().warning);
    Result<std::vector<MeshInstance>> instances = mesh_instances(im.model, path, options.mesh);
    if (!instances) return instances.error();
    if (Status s = reserve_output(im, instances.value()); !s) return s.error();
    for (const MeshInstance& inst : instances.value()) {
        const tinygltf::Mesh& m = im.model.meshes[std::size_t(inst.mesh)];
        for (std::size_t pi = 0; pi < m.primitives.size(); ++pi) {
            if (Status s = add_primitive(im, m, pi, inst.world, inst.skin); !s) return s.error();
        }
        if (inst.skin >= 0 && im.skin_used < 0) {
            im.skin_used = inst.skin;
            im.skin_node = inst.node;
            im.skin_world = inst.world;
        }
    }
    if (im.out.primitives == 0 && !im.skipped.empty()) return fail(path, im.skipped);
    if (im.out.primitives == 0) {
        return fail(path, options.mesh.empty() ? "no mesh primitives in the default scene"
                                               : "no mesh named '" + options.mesh + "' in the default scene");
    }
    keep_attributes(im);
    if (Status s = read_skin(im); !s) return s.error();
    if (Status s = read_fold_driver(im, parsed.value().folds, instances.value()); !s) return s.error();
    return std::move(im.out);
}

} // namespace

void use_fold_driver(const GltfFoldDriver& file_driver, NetworkFoldDesc& seam) {
    if (!file_driver.given) return;
    seam.max_fold = file_driver.max_fold;
    seam.unit = FoldUnit::length;
    seam.lift_ratio = file_driver.lift_ratio;
    seam.lift_side = file_driver.lift_side;
    seam.reach = file_driver.reach;
}

Result<GltfMesh> load_gltf(const fs::path& path, const GltfOptions& options) {
    // The budget keeps an import's allocations bounded; this catches the
    // process's own limit (ulimit -v) being lower, and anything else thrown.
    try {
        return load(path, options);
    } catch (const std::bad_alloc&) {
        return gltf_detail::fail(path, "out of memory while importing (the process ran out below the import's budget of " +
                                           std::to_string(options.max_memory_bytes) + " bytes)");
    } catch (const std::exception& e) {
        return gltf_detail::fail(path, std::string("import failed: ") + e.what());
    }
}

} // namespace gregfold
