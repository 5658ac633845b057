// Shared by the glTF tests: assets written by the tests themselves (a quad
// grid as glTF text with its buffer, as GLB, embedded), edited as text so a
// test can corrupt exactly one thing.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include <gregfold/gltf.h>

namespace gregfold_test {

using namespace gregfold;
namespace fs = std::filesystem;

inline fs::path temp_dir() {
    const fs::path d = fs::temp_directory_path() / "gregfold_gltf_tests";
    fs::create_directories(d / "sub");
    return d;
}

inline std::string base64(const std::vector<std::uint8_t>& data) {
    static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < data.size(); i += 3) {
        const std::uint32_t n = (std::uint32_t(data[i]) << 16) | (i + 1 < data.size() ? std::uint32_t(data[i + 1]) << 8 : 0) |
                                (i + 2 < data.size() ? data[i + 2] : 0);
        out += t[(n >> 18) & 63];
        out += t[(n >> 12) & 63];
        out += i + 1 < data.size() ? t[(n >> 6) & 63] : '=';
        out += i + 2 < data.size() ? t[n & 63] : '=';
    }
    return out;
}

template <class T>
inline void append(std::vector<std::uint8_t>& bin, const T& v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    bin.insert(bin.end(), p, p + sizeof(T));
}

// A quad grid over a curved height field written as triangles: positions
// (float3), then indices of `index_bytes` (1, 2 or 4; 0: no indices, the
// triangles spelled out). JSON is built as text so tests can corrupt it.
struct Asset {
    std::string json;
    std::vector<std::uint8_t> bin;
};

inline Asset grid_asset(int n, int m, int index_bytes, const std::string& buffer_uri, const std::string& node_extra = "") {
    std::vector<glm::vec3> verts;
    for (int j = 0; j <= m; ++j) {
        for (int i = 0; i <= n; ++i) verts.push_back({float(i), float(j), 0.3f * std::sin(0.8f * float(i)) + 0.1f * float(j * j) * 0.2f});
    }
    std::vector<std::uint32_t> idx;
    for (int j = 0; j < m; ++j) {
        for (int i = 0; i < n; ++i) {
            const std::uint32_t a = std::uint32_t(j * (n + 1) + i), b = a + 1, c = a + std::uint32_t(n) + 2, d = a + std::uint32_t(n) + 1;
            idx.insert(idx.end(), {a, b, c, a, c, d});
        }
    }
    Asset a;
    std::size_t vcount = verts.size();
    if (index_bytes == 0) { // unindexed: spell the triangles out
        std::vector<glm::vec3> flat;
        for (std::uint32_t i : idx) flat.push_back(verts[i]);
        verts = flat;
        vcount = verts.size();
    }
    for (const glm::vec3& v : verts) append(a.bin, v);
    const std::size_t pos_bytes = a.bin.size();
    for (std::uint32_t i : idx) {
        if (index_bytes == 1) append(a.bin, std::uint8_t(i));
        if (index_bytes == 2) append(a.bin, std::uint16_t(i));
        if (index_bytes == 4) append(a.bin, i);
    }
    while (a.bin.size() % 4) a.bin.push_back(0);
    const int ctype = index_bytes == 1 ? 5121 : index_bytes == 2 ? 5123 : 5125;
    std::string views = "{\"buffer\":0,\"byteOffset\":0,\"byteLength\":" + std::to_string(pos_bytes) + "}";
    std::string accessors = "{\"bufferView\":0,\"componentType\":5126,\"count\":" + std::to_string(vcount) +
                            ",\"type\":\"VEC3\",\"min\":[0,0,-1],\"max\":[99,99,99]}";
    std::string prim = "{\"attributes\":{\"POSITION\":0}";
    if (index_bytes) {
        views += ",{\"buffer\":0,\"byteOffset\":" + std::to_string(pos_bytes) + ",\"byteLength\":" +
                 std::to_string(idx.size() * std::size_t(index_bytes)) + "}";
        accessors += ",{\"bufferView\":1,\"componentType\":" + std::to_string(ctype) + ",\"count\":" +
                     std::to_string(idx.size()) + ",\"type\":\"SCALAR\"}";
        prim += ",\"indices\":1";
    }
    prim += "}";
    const std::string uri = buffer_uri == "embedded" ? "data:application/octet-stream;base64," + base64(a.bin) : buffer_uri;
    a.json = "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0]}],"
             "\"nodes\":[{\"mesh\":0" + node_extra + "}],"
             "\"meshes\":[{\"name\":\"shirt\",\"primitives\":[" + prim + "]}],"
             "\"buffers\":[{" + (uri.empty() ? std::string() : "\"uri\":\"" + uri + "\",") +
             "\"byteLength\":" + std::to_string(a.bin.size()) + "}],"
             "\"bufferViews\":[" + views + "],\"accessors\":[" + accessors + "]}";
    return a;
}

inline void write(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary).write(s.data(), std::streamsize(s.size())); }
inline void write(const fs::path& p, const std::vector<std::uint8_t>& s) {
    std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(s.data()), std::streamsize(s.size()));
}

inline std::vector<std::uint8_t> glb(const Asset& a) {
    std::string json = a.json;
    while (json.size() % 4) json += ' ';
    std::vector<std::uint8_t> out;
    append(out, std::uint32_t(0x46546C67));
    append(out, std::uint32_t(2));
    append(out, std::uint32_t(12 + 8 + json.size() + 8 + a.bin.size()));
    append(out, std::uint32_t(json.size()));
    append(out, std::uint32_t(0x4E4F534A));
    out.insert(out.end(), json.begin(), json.end());
    append(out, std::uint32_t(a.bin.size()));
    append(out, std::uint32_t(0x004E4942));
    out.insert(out.end(), a.bin.begin(), a.bin.end());
    return out;
}

inline fs::path write_gltf(const std::string& name, const Asset& a) {
    const fs::path dir = temp_dir();
    write(dir / (name + ".bin"), a.bin);
    write(dir / (name + ".gltf"), a.json);
    return dir / (name + ".gltf");
}

// Edits the asset's JSON text at the first `from` (which must be there).
inline void replace_once(Asset& a, const std::string& from, const std::string& to) {
    const std::size_t at = a.json.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    a.json.replace(at, from.size(), to);
}

inline std::string load_error(const fs::path& p, const GltfOptions& options = {}) {
    Result<GltfMesh> r = load_gltf(p, options);
    EXPECT_FALSE(r) << p;
    return r ? std::string() : r.error().message;
}

// A GLB of the JSON text and a BIN chunk whose declared length is
// `bin_declared` (its data is `bin` either way), then `extra` chunks.
struct Chunk {
    std::uint32_t type;
    std::vector<std::uint8_t> data;
};

inline std::vector<std::uint8_t> glb_with(std::string json, const std::vector<std::uint8_t>* bin, std::uint32_t bin_declared,
                                          const std::vector<Chunk>& extra = {}) {
    while (json.size() % 4) json += ' ';
    std::vector<std::uint8_t> out;
    append(out, std::uint32_t(0x46546C67));
    append(out, std::uint32_t(2));
    append(out, std::uint32_t(0)); // the total, set below
    append(out, std::uint32_t(json.size()));
    append(out, std::uint32_t(0x4E4F534A));
    out.insert(out.end(), json.begin(), json.end());
    if (bin) {
        append(out, bin_declared);
        append(out, std::uint32_t(0x004E4942));
        out.insert(out.end(), bin->begin(), bin->end());
    }
    for (const Chunk& c : extra) {
        append(out, std::uint32_t(c.data.size()));
        append(out, c.type);
        out.insert(out.end(), c.data.begin(), c.data.end());
    }
    const std::uint32_t total = std::uint32_t(out.size());
    std::memcpy(out.data() + 8, &total, 4);
    return out;
}

} // namespace gregfold_test
