#include "gregfold/gltf.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <set>
#include <string>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#endif
#include <tiny_gltf.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace gregfold {
namespace {

namespace fs = std::filesystem;

Error fail(const fs::path& file, const std::string& what) { return Error{ErrorCode::parse, file.string() + ": " + what}; }

// What the filesystem callbacks allow: files under the glTF's folder, up to a size.
struct Sandbox {
    fs::path root;
    std::uint64_t max_bytes = 0;
    std::string violation; // the first refused URI, for the error message
};

// Relative paths are the file's folder's, never the process's working directory.
fs::path resolve(const fs::path& root, const std::string& p) {
    const fs::path path(p);
    return path.is_absolute() ? path : root / path;
}

// The folder itself (an empty URI) counts as inside: it is simply not a file.
bool inside(const fs::path& root, const fs::path& p) {
    std::error_code ec;
    const fs::path canon = fs::weakly_canonical(p, ec);
    if (ec) return false;
    std::string r = root.string(), c = canon.string();
    while (c.size() > 1 && c.back() == '/') c.pop_back();
    if (c == r) return true;
    return c.size() > r.size() && c.compare(0, r.size(), r) == 0 && (c[r.size()] == '/' || r.back() == '/');
}

bool sandbox_exists(const std::string& path, void* user) {
    auto* box = static_cast<Sandbox*>(user);
    const fs::path full = resolve(box->root, path);
    if (!inside(box->root, full)) {
        if (box->violation.empty()) box->violation = "external URI '" + path + "' points outside the file's folder";
        return false;
    }
    std::error_code ec;
    return fs::is_regular_file(full, ec);
}

std::string sandbox_expand(const std::string& path, void*) { return path; }

bool sandbox_read(std::vector<unsigned char>* out, std::string* err, const std::string& relative, void* user) {
    auto* box = static_cast<Sandbox*>(user);
    const std::string path = resolve(box->root, relative).string();
    if (!inside(box->root, path) || !fs::is_regular_file(path)) {
        if (box->violation.empty()) box->violation = "external URI '" + path + "' points outside the file's folder";
        if (err) *err = box->violation;
        return false;
    }
    std::error_code ec;
    const std::uintmax_t size = fs::file_size(path, ec);
    if (ec || size > box->max_bytes) {
        if (err) *err = "cannot read '" + path + "' (missing or over the size limit)";
        return false;
    }
    std::ifstream f(path, std::ios::binary);
    out->resize(size);
    if (size > 0 && !f.read(reinterpret_cast<char*>(out->data()), std::streamsize(size))) {
        if (err) *err = "cannot read '" + path + "'";
        return false;
    }
    return true;
}

bool sandbox_write(std::string*, const std::string&, const std::vector<unsigned char>&, void*) { return false; }

// Images are not needed to build a garment, and are not decoded.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
    return true;
}

int component_size(int type) {
    switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
    }
}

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

double read_component(const unsigned char* p, int type, bool normalized) {
    switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
        std::int8_t v;
        std::memcpy(&v, p, 1);
        return normalized ? std::max(double(v) / 127.0, -1.0) : double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? double(p[0]) / 255.0 : double(p[0]);
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
        std::int16_t v;
        std::memcpy(&v, p, 2);
        return normalized ? std::max(double(v) / 32767.0, -1.0) : double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        std::uint16_t v;
        std::memcpy(&v, p, 2);
        return normalized ? double(v) / 65535.0 : double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
        std::uint32_t v;
        std::memcpy(&v, p, 4);
        return double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
        float v;
        std::memcpy(&v, p, 4);
        return double(v);
    }
    default: return 0.0;
    }
}

struct Reader {
    const tinygltf::Model& model;
    const fs::path& file;
    const GltfOptions& options;

    // Checked [offset, offset + stride * (count - 1) + element) inside a view and its buffer.
    Result<const unsigned char*> view_data(int view_index, std::size_t offset, std::size_t count, std::size_t element,
                                           std::size_t& stride, const std::string& where) const {
        if (view_index < 0 || std::size_t(view_index) >= model.bufferViews.size()) {
            return fail(file, where + ": bufferView " + std::to_string(view_index) + " does not exist");
        }
        const tinygltf::BufferView& view = model.bufferViews[std::size_t(view_index)];
        if (view.buffer < 0 || std::size_t(view.buffer) >= model.buffers.size()) {
            return fail(file, where + ": bufferView " + std::to_string(view_index) + " names buffer " +
                                  std::to_string(view.buffer) + ", which does not exist");
        }
        const std::vector<unsigned char>& data = model.buffers[std::size_t(view.buffer)].data;
        if (stride == 0) stride = view.byteStride != 0 ? view.byteStride : element;
        if (stride < element) {
            return fail(file, where + ": byteStride " + std::to_string(stride) + " is smaller than an element (" +
                                  std::to_string(element) + " bytes)");
        }
        // In 64-bit arithmetic, with counts already capped, this cannot overflow.
        const std::uint64_t end = std::uint64_t(offset) + (count ? std::uint64_t(stride) * (count - 1) + element : 0);
        if (end > view.byteLength || std::uint64_t(view.byteOffset) + view.byteLength > data.size()) {
            return fail(file, where + " runs past its buffer (needs " + std::to_string(end) + " bytes of bufferView " +
                                  std::to_string(view_index) + ", which has " + std::to_string(view.byteLength) +
                                  " in a buffer of " + std::to_string(data.size()) + ")");
        }
        return data.data() + view.byteOffset + offset;
    }

    // Every element of an accessor as up to four doubles.
    Result<std::vector<glm::dvec4>> read(int index, const std::string& user) const {
        const std::string where = user + ": accessor " + std::to_string(index);
        if (index < 0 || std::size_t(index) >= model.accessors.size()) return fail(file, where + " does not exist");
        const tinygltf::Accessor& acc = model.accessors[std::size_t(index)];
        const int csize = component_size(acc.componentType), ccount = component_count(acc.type);
        if (csize == 0 || ccount == 0) return fail(file, where + " has an unsupported component type or type");
        if (acc.count > options.max_elements) {
            return fail(file, where + " has " + std::to_string(acc.count) + " elements, over the limit of " +
                                  std::to_string(options.max_elements));
        }
        const std::size_t element = std::size_t(csize) * std::size_t(ccount);
        // Up to four doubles an element; a MAT4 takes four (its columns).
        const std::size_t slots = ccount == 16 ? 4 : 1;
        std::vector<glm::dvec4> out(acc.count * slots, glm::dvec4(0.0));
        if (acc.bufferView >= 0) {
            std::size_t stride = 0;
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
            const std::size_t n = std::size_t(std::max(acc.sparse.count, 0));
            if (n > acc.count) return fail(file, where + ": sparse count " + std::to_string(n) + " exceeds its count");
            const int isize = component_size(acc.sparse.indices.componentType);
            if (isize == 0 || acc.sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT) {
                return fail(file, where + ": sparse indices have an invalid component type");
            }
            std::size_t istride = std::size_t(isize), vstride = element;
            Result<const unsigned char*> idx = view_data(acc.sparse.indices.bufferView, std::size_t(std::max(acc.sparse.indices.byteOffset, 0)),
                                                          n, std::size_t(isize), istride, where + " sparse indices");
            if (!idx) return idx.error();
            Result<const unsigned char*> val = view_data(acc.sparse.values.bufferView, std::size_t(std::max(acc.sparse.values.byteOffset, 0)),
                                                          n, element, vstride, where + " sparse values");
            if (!val) return val.error();
            for (std::size_t s = 0; s < n; ++s) {
                const double target = read_component(idx.value() + s * istride, acc.sparse.indices.componentType, false);
                if (!(target < double(acc.count))) {
                    return fail(file, where + ": sparse index " + std::to_string(s) + " = " + std::to_string(std::uint64_t(target)) +
                                          " is out of range (" + std::to_string(acc.count) + " elements)");
                }
                for (int c = 0; c < ccount; ++c) {
                    out[std::size_t(target) * slots + std::size_t(c / 4)][c % 4] =
                        read_component(val.value() + s * vstride + std::size_t(c * csize), acc.componentType, acc.normalized);
                }
            }
        }
        return out;
    }
};

glm::mat4 local_transform(const tinygltf::Node& node) {
    if (node.matrix.size() == 16) {
        glm::mat4 m;
        for (int k = 0; k < 16; ++k) glm::value_ptr(m)[k] = float(node.matrix[std::size_t(k)]);
        return m;
    }
    glm::mat4 m(1.0f);
    if (node.translation.size() == 3) {
        m = glm::translate(m, glm::vec3(float(node.translation[0]), float(node.translation[1]), float(node.translation[2])));
    }
    if (node.rotation.size() == 4) {
        m *= glm::mat4_cast(glm::quat(float(node.rotation[3]), float(node.rotation[0]), float(node.rotation[1]), float(node.rotation[2])));
    }
    if (node.scale.size() == 3) m = glm::scale(m, glm::vec3(float(node.scale[0]), float(node.scale[1]), float(node.scale[2])));
    return m;
}

bool read_file_prefix(const fs::path& path, unsigned char (&bytes)[20], std::size_t& got) {
    std::ifstream f(path, std::ios::binary);
    if (!f) return false;
    f.read(reinterpret_cast<char*>(bytes), 20);
    got = std::size_t(f.gcount());
    return true;
}

// A regular file within the size limit, as check_file found it.
struct FileHead {
    std::uintmax_t size = 0;
    bool glb = false;
};

// The 12-byte header and the JSON chunk's 8-byte header, checked before tinygltf sees them.
Status check_glb_header(const fs::path& path, const unsigned char (&head)[20], std::size_t got, std::uintmax_t size) {
    if (got < 20) return fail(path, "bad GLB header: the file is " + std::to_string(size) + " bytes, shorter than its headers");
    std::uint32_t version, length, chunk_length, chunk_type;
    std::memcpy(&version, head + 4, 4);
    std::memcpy(&length, head + 8, 4);
    std::memcpy(&chunk_length, head + 12, 4);
    std::memcpy(&chunk_type, head + 16, 4);
    if (version != 2) return fail(path, "bad GLB header: version " + std::to_string(version) + ", expected 2");
    if (length != size) {
        return fail(path, "bad GLB header: it declares " + std::to_string(length) + " bytes, the file has " + std::to_string(size) +
                              (length > size ? " (truncated?)" : ""));
    }
    if (chunk_type != 0x4E4F534Au || std::uint64_t(chunk_length) + 20 > size) {
        return fail(path, "bad GLB header: the first chunk is not a JSON chunk inside the file");
    }
    return {};
}

Result<FileHead> check_file(const fs::path& path, const GltfOptions& options) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) return Error{ErrorCode::io, path.string() + ": no such file"};
    FileHead file;
    file.size = fs::file_size(path, ec);
    if (ec) return Error{ErrorCode::io, path.string() + ": " + ec.message()};
    if (file.size > options.max_file_bytes) {
        return Error{ErrorCode::io, path.string() + ": " + std::to_string(file.size) + " bytes, over the limit of " +
                                        std::to_string(options.max_file_bytes)};
    }
    unsigned char head[20] = {};
    std::size_t got = 0;
    if (!read_file_prefix(path, head, got)) return Error{ErrorCode::io, path.string() + ": cannot open"};
    file.glb = got >= 4 && std::memcmp(head, "glTF", 4) == 0;
    if (file.glb) {
        if (Status s = check_glb_header(path, head, got, file.size); !s) return s.error();
    }
    return file;
}

// tinygltf reads external buffers only through the sandbox, and decodes no images.
Status parse_gltf(const fs::path& path, const FileHead& file, const GltfOptions& options, tinygltf::Model& model, std::string& warn) {
    std::error_code ec;
    Sandbox box;
    box.root = fs::weakly_canonical(fs::absolute(path), ec).parent_path();
    box.max_bytes = options.max_file_bytes;
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(skip_image, nullptr);
    loader.SetFsCallbacks({sandbox_exists, sandbox_expand, sandbox_read, sandbox_write, &box});
    std::string err;
    bool ok = false;
    {
        std::vector<unsigned char> bytes(file.size);
        std::ifstream f(path, std::ios::binary);
        if (file.size > 0 && !f.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(file.size))) {
            return Error{ErrorCode::io, path.string() + ": read failed"};
        }
        const std::string base = box.root.string();
        ok = file.glb ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), unsigned(bytes.size()), base)
                      : loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                                   unsigned(bytes.size()), base);
    }
    // A refused URI is the error to report, whatever tinygltf made of the refusal.
    if (!box.violation.empty()) return fail(path, box.violation);
    if (!ok) {
        while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
        return fail(path, err.empty() ? "not a glTF 2.0 file" : err);
    }
    return {};
}

// What the imported primitives add up to. An optional attribute is kept only
// if every primitive has it, so each primitive pads the ones it lacks.
struct Import {
    Import(const tinygltf::Model& m, const fs::path& p, const GltfOptions& o) : model(m), path(p), options(o), reader{m, p, o} {}

    const tinygltf::Model& model;
    const fs::path& path;
    const GltfOptions& options;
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
    std::set<int> visiting; // the nodes on the current path, to catch cycles
};

// The primitive where its attribute `name` has `comps` components and one
// element per position; store is given each element. False when absent.
template <class Store>
Result<bool> read_attribute(const Import& im, const tinygltf::Primitive& prim, const std::string& where, const char* name, int comps,
                            std::size_t n, Store&& store) {
    const auto it = prim.attributes.find(name);
    if (it == prim.attributes.end()) return false;
    if (it->second < 0 || std::size_t(it->second) >= im.model.accessors.size() ||
        component_count(im.model.accessors[std::size_t(it->second)].type) != comps) {
        return fail(im.path, where + " " + name + ": accessor " + std::to_string(it->second) + " is missing or not " +
                                 std::to_string(comps) + " components");
    }
    Result<std::vector<glm::dvec4>> a = im.reader.read(it->second, where + " " + name);
    if (!a) return a.error();
    if (a.value().size() != n) {
        return fail(im.path, where + " " + name + " has " + std::to_string(a.value().size()) + " elements for " + std::to_string(n) +
                                 " positions");
    }
    for (const glm::dvec4& v : a.value()) store(v);
    return true;
}

// The primitive's POSITIONs in world space, appended to the mesh; their count.
Result<std::size_t> add_positions(Import& im, const tinygltf::Primitive& prim, const std::string& where, const glm::mat4& world) {
    const auto position = prim.attributes.find("POSITION");
    if (position == prim.attributes.end()) return fail(im.path, where + " has no POSITION");
    if (position->second < 0 || std::size_t(position->second) >= im.model.accessors.size() ||
        im.model.accessors[std::size_t(position->second)].type != TINYGLTF_TYPE_VEC3) {
        return fail(im.path, where + " POSITION: accessor " + std::to_string(position->second) + " is missing or not VEC3");
    }
    Result<std::vector<glm::dvec4>> p = im.reader.read(position->second, where + " POSITION");
    if (!p) return p.error();
    for (std::size_t i = 0; i < p.value().size(); ++i) {
        const glm::dvec4& v = p.value()[i];
        if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
            return fail(im.path, where + " POSITION accessor " + std::to_string(position->second) + " element " + std::to_string(i) +
                                     " is not finite");
        }
        const glm::vec4 w = world * glm::vec4(float(v.x), float(v.y), float(v.z), 1.0f);
        if (!std::isfinite(w.x) || !std::isfinite(w.y) || !std::isfinite(w.z)) {
            return fail(im.path, where + ": node transform makes POSITION element " + std::to_string(i) + " non-finite");
        }
        im.out.mesh.positions.push_back(glm::vec3(w));
    }
    return p.value().size();
}

// NORMAL, TEXCOORD_0, _FOLD, JOINTS_0 and WEIGHTS_0 of the primitive's n
// vertices, the ones it lacks padded with zeros.
Status add_attributes(Import& im, const tinygltf::Primitive& prim, const std::string& where, std::size_t n, const glm::mat4& world) {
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
    if (!has_fold.value()) im.fold.resize(count, 0.0f);
    Result<bool> has_j = read_attribute(im, prim, where, "JOINTS_0", 4, n, [&](const glm::dvec4& v) { im.joints.push_back(glm::uvec4(v)); });
    if (!has_j) return has_j.error();
    Result<bool> has_w = read_attribute(im, prim, where, "WEIGHTS_0", 4, n, [&](const glm::dvec4& v) { im.weights.push_back(glm::vec4(v)); });
    if (!has_w) return has_w.error();
    im.all_normals = im.all_normals && has_n.value();
    im.all_uvs = im.all_uvs && has_uv.value();
    im.all_skin = im.all_skin && has_j.value() && has_w.value();
    if (!has_n.value()) im.normals.resize(count, glm::vec3(0.0f));
    if (!has_uv.value()) im.uvs.resize(count, glm::vec2(0.0f));
    if (!(has_j.value() && has_w.value())) {
        im.joints.resize(count, glm::uvec4(0));
        im.weights.resize(count, glm::vec4(0.0f));
    }
    return {};
}

// The primitive's triangles, on its n vertices from `base` on.
Status add_indices(Import& im, const tinygltf::Primitive& prim, const std::string& where, std::size_t base, std::size_t n) {
    std::vector<std::uint32_t>& indices = im.out.mesh.indices;
    if (prim.indices < 0) {
        if (n % 3 != 0) return fail(im.path, where + ": " + std::to_string(n) + " vertices without indices is not a multiple of 3");
        for (std::size_t i = 0; i < n; ++i) indices.push_back(std::uint32_t(base + i));
        return {};
    }
    Result<std::vector<glm::dvec4>> idx = im.reader.read(prim.indices, where + " indices");
    if (!idx) return idx.error();
    if (idx.value().size() % 3 != 0) {
        return fail(im.path, where + ": " + std::to_string(idx.value().size()) + " indices is not a multiple of 3");
    }
    const tinygltf::Accessor& acc = im.model.accessors[std::size_t(prim.indices)];
    if (acc.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT || acc.type != TINYGLTF_TYPE_SCALAR) {
        return fail(im.path, where + ": indices accessor " + std::to_string(prim.indices) + " is not unsigned integer scalars");
    }
    for (std::size_t i = 0; i < idx.value().size(); ++i) {
        const double v = idx.value()[i].x;
        if (!(v >= 0.0 && v < double(n))) {
            return fail(im.path, where + ": indices accessor " + std::to_string(prim.indices) + " index " + std::to_string(i) + " = " +
                                     std::to_string(std::uint64_t(v)) + " is out of range (" + std::to_string(n) + " vertices)");
        }
        indices.push_back(std::uint32_t(base + std::size_t(v)));
    }
    return {};
}

Status add_primitive(Import& im, const tinygltf::Mesh& m, std::size_t pi, const glm::mat4& world) {
    const tinygltf::Primitive& prim = m.primitives[pi];
    const std::string where = "mesh '" + m.name + "' primitive " + std::to_string(pi);
    const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES) return fail(im.path, where + ": mode " + std::to_string(mode) + " is not triangles (4)");
    const std::size_t base = im.out.mesh.positions.size();
    Result<std::size_t> n = add_positions(im, prim, where, world);
    if (!n) return n.error();
    if (Status s = add_attributes(im, prim, where, n.value(), world); !s) return s;
    if (Status s = add_indices(im, prim, where, base, n.value()); !s) return s;
    ++im.out.primitives;
    return {};
}

// The default scene's nodes, depth first, transforms composed. A node met
// again on its own path (a cycle, which glTF forbids) is an error.
Status visit(Import& im, int ni, const glm::mat4& parent, int depth) {
    const tinygltf::Model& model = im.model;
    if (ni < 0 || std::size_t(ni) >= model.nodes.size()) return fail(im.path, "node " + std::to_string(ni) + " does not exist");
    if (depth > 256 || !im.visiting.insert(ni).second) return fail(im.path, "node " + std::to_string(ni) + " is part of a cycle");
    const tinygltf::Node& node = model.nodes[std::size_t(ni)];
    const glm::mat4 world = parent * local_transform(node);
    if (node.mesh >= 0) {
        if (std::size_t(node.mesh) >= model.meshes.size()) {
            return fail(im.path, "node " + std::to_string(ni) + " names mesh " + std::to_string(node.mesh) + ", which does not exist");
        }
        const tinygltf::Mesh& m = model.meshes[std::size_t(node.mesh)];
        if (im.options.mesh.empty() || m.name == im.options.mesh) {
            for (std::size_t pi = 0; pi < m.primitives.size(); ++pi) {
                if (Status s = add_primitive(im, m, pi, world); !s) return s;
            }
            if (node.skin >= 0 && im.skin_used < 0) im.skin_used = node.skin;
        }
    }
    for (int child : node.children) {
        if (Status s = visit(im, child, world, depth + 1); !s) return s;
    }
    im.visiting.erase(ni);
    return {};
}

std::vector<int> scene_roots(const tinygltf::Model& model) {
    if (model.scenes.empty()) {
        std::vector<int> roots; // no scene: every node
        for (std::size_t i = 0; i < model.nodes.size(); ++i) roots.push_back(int(i));
        return roots;
    }
    const int scene = model.defaultScene >= 0 && std::size_t(model.defaultScene) < model.scenes.size() ? model.defaultScene : 0;
    return model.scenes[std::size_t(scene)].nodes;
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

// The joints of the first skin an imported node uses, and their inverse binds.
Status read_skin(Import& im) {
    const tinygltf::Model& model = im.model;
    if (im.skin_used < 0 || std::size_t(im.skin_used) >= model.skins.size()) return {};
    const tinygltf::Skin& skin = model.skins[std::size_t(im.skin_used)];
    GltfSkinInfo& out = im.out.skin;
    for (int j : skin.joints) {
        out.joint_names.push_back(j >= 0 && std::size_t(j) < model.nodes.size() ? model.nodes[std::size_t(j)].name : "");
    }
    out.inverse_bind.assign(skin.joints.size(), glm::mat4(1.0f));
    if (skin.inverseBindMatrices < 0) return {};
    const std::string where = "skin " + std::to_string(im.skin_used) + " inverseBindMatrices";
    if (model.accessors.size() <= std::size_t(skin.inverseBindMatrices) ||
        model.accessors[std::size_t(skin.inverseBindMatrices)].type != TINYGLTF_TYPE_MAT4) {
        return fail(im.path, where + " is not a MAT4 accessor");
    }
    Result<std::vector<glm::dvec4>> ibm = im.reader.read(skin.inverseBindMatrices, where);
    if (!ibm) return ibm.error();
    if (ibm.value().size() != 4 * skin.joints.size()) {
        return fail(im.path, where + " has " + std::to_string(ibm.value().size() / 4) + " matrices for " +
                                 std::to_string(skin.joints.size()) + " joints");
    }
    for (std::size_t j = 0; j < skin.joints.size(); ++j) {
        for (int c = 0; c < 4; ++c) out.inverse_bind[j][c] = glm::vec4(ibm.value()[4 * j + std::size_t(c)]);
    }
    return {};
}

} // namespace

Result<GltfMesh> load_gltf(const fs::path& path, const GltfOptions& options) {
    Result<FileHead> file = check_file(path, options);
    if (!file) return file.error();
    tinygltf::Model model;
    std::string warn;
    if (Status s = parse_gltf(path, file.value(), options, model, warn); !s) return s.error();

    Import im(model, path, options);
    if (!warn.empty()) im.out.warnings.push_back(warn);
    for (int r : scene_roots(model)) {
        if (Status s = visit(im, r, glm::mat4(1.0f), 0); !s) return s.error();
    }
    if (im.out.primitives == 0) {
        return fail(path, options.mesh.empty() ? "no mesh primitives in the default scene"
                                               : "no mesh named '" + options.mesh + "' in the default scene");
    }
    keep_attributes(im);
    if (Status s = read_skin(im); !s) return s.error();
    return std::move(im.out);
}

} // namespace gregfold
