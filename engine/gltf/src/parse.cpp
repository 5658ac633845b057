#include "parse.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <limits>
#include <string_view>

#include "glb.h"
#include "json_check.h"

namespace gregfold::gltf_detail {
namespace {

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
        if (err) *err = "cannot read '" + path + "' (missing, or larger than any buffer's byteLength or the file size limit)";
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

// Is the file a GLB? By its magic, or by its name when the magic is wrong
// (then the GLB check reports the bad magic, not a JSON syntax error).
bool is_glb(const fs::path& path, const std::vector<unsigned char>& bytes) {
    if (bytes.size() >= 4 && std::equal(bytes.begin(), bytes.begin() + 4, "glTF")) return true;
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext == ".glb" && !bytes.empty();
}

// The whole file, within the size limit and charged to the budget.
Result<std::vector<unsigned char>> read_file(const fs::path& path, const GltfOptions& options, Budget& budget) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) return Error{ErrorCode::io, path.string() + ": no such file"};
    const std::uintmax_t size = fs::file_size(path, ec);
    if (ec) return Error{ErrorCode::io, path.string() + ": " + ec.message()};
    if (size > options.max_file_bytes) {
        return Error{ErrorCode::io, path.string() + ": " + std::to_string(size) + " bytes, over the limit of " +
                                        std::to_string(options.max_file_bytes)};
    }
    if (Status s = budget.charge(size, "reading the file"); !s) return s.error();
    std::ifstream f(path, std::ios::binary);
    if (!f) return Error{ErrorCode::io, path.string() + ": cannot open"};
    std::vector<unsigned char> bytes(size);
    if (size > 0 && !f.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(size))) {
        return Error{ErrorCode::io, path.string() + ": read failed"};
    }
    return bytes;
}

// What tinygltf parses: the checked JSON, and for a GLB a container rebuilt
// around it and the BIN chunk (so tinygltf only ever sees a well-formed one).
struct ForTinygltf {
    bool glb = false;
    std::vector<unsigned char> bytes;
    PreparedJson json;
};

Result<ForTinygltf> prepare(const fs::path& path, std::vector<unsigned char> file, Budget& budget) {
    ForTinygltf out;
    out.glb = is_glb(path, file);
    GlbChunks chunks;
    std::string_view json(reinterpret_cast<const char*>(file.data()), file.size());
    if (out.glb) {
        Result<GlbChunks> c = check_glb(path, file);
        if (!c) return c.error();
        chunks = c.value();
        json = json.substr(chunks.json_offset, chunks.json_length);
    } else if (const std::size_t at = json.find_first_not_of(" \t\r\n"); at != std::string_view::npos && json[at] != '{' && json[at] != '\xEF') {
        return fail(path, "not a glTF file: neither a GLB (no 'glTF' magic) nor JSON (it does not start with '{')");
    }
    Result<PreparedJson> prepared = prepare_json(path, json, chunks.has_bin && chunks.bin_length > 0);
    if (!prepared) return prepared.error();
    out.json = std::move(prepared.value());
    if (Status s = budget.charge(out.json.buffer_bytes, "the file's buffers"); !s) return s.error();
    if (Status s = budget.charge(checked_add(out.json.text.size(), out.glb ? chunks.bin_length + 28 : 0), "the copy for tinygltf"); !s) {
        return s.error();
    }
    if (out.glb) out.bytes = make_glb(out.json.text, file.data() + chunks.bin_offset, chunks.bin_length);
    if (std::max(out.bytes.size(), out.json.text.size()) > std::numeric_limits<unsigned>::max()) {
        return fail(path, "over 4 GiB, more than tinygltf can parse");
    }
    return out;
}

// tinygltf reads external buffers only through the sandbox and decodes no
// images; whatever it throws becomes an error naming the file.
Status run_tinygltf(const fs::path& path, const ForTinygltf& in, const GltfOptions& options, Parsed& out) {
    std::error_code ec;
    Sandbox box;
    box.root = fs::weakly_canonical(fs::absolute(path), ec).parent_path();
    // tinygltf insists an external file is exactly its buffer's byteLength: none larger is read.
    box.max_bytes = std::min(options.max_file_bytes, in.json.largest_buffer);
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(skip_image, nullptr);
    loader.SetFsCallbacks({sandbox_exists, sandbox_expand, sandbox_read, sandbox_write, &box});
    std::string err;
    bool ok = false;
    try {
        const std::string base = box.root.string();
        ok = in.glb ? loader.LoadBinaryFromMemory(&out.model, &err, &out.warning, in.bytes.data(), unsigned(in.bytes.size()), base)
                    : loader.LoadASCIIFromString(&out.model, &err, &out.warning, in.json.text.data(), unsigned(in.json.text.size()), base);
    } catch (const std::exception& e) {
        return fail(path, std::string("tinygltf failed: ") + e.what());
    } catch (...) {
        return fail(path, "tinygltf failed with an unknown exception");
    }
    // A refused URI is the error to report, whatever tinygltf made of the refusal.
    if (!box.violation.empty()) return fail(path, box.violation);
    if (!ok) {
        while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
        return fail(path, err.empty() ? "not a glTF 2.0 file" : err);
    }
    return {};
}

} // namespace

Result<Parsed> parse_file(const fs::path& path, const GltfOptions& options, Budget& budget) {
    Result<std::vector<unsigned char>> file = read_file(path, options, budget);
    if (!file) return file.error();
    // The file's bytes are dropped once the copy for tinygltf exists.
    Result<ForTinygltf> in = prepare(path, std::move(file.value()), budget);
    if (!in) return in.error();
    Parsed out;
    if (Status s = run_tinygltf(path, in.value(), options, out); !s) return s.error();
    out.buffer_missing = std::move(in.value().json.buffer_missing);
    out.folds = std::move(in.value().json.folds);
    for (const PreparedJson::Indices& h : in.value().json.hidden_indices) {
        // The JSON check makes tinygltf keep every mesh and primitive, in order; checked all the same.
        if (std::size_t(h.mesh) >= out.model.meshes.size() || std::size_t(h.primitive) >= out.model.meshes[std::size_t(h.mesh)].primitives.size()) {
            return fail(path, "mesh " + std::to_string(h.mesh) + " primitive " + std::to_string(h.primitive) + " was dropped by tinygltf");
        }
        out.model.meshes[std::size_t(h.mesh)].primitives[std::size_t(h.primitive)].indices = h.accessor;
    }
    return out;
}

} // namespace gregfold::gltf_detail
