#include "glb.h"

#include <cstdio>
#include <cstring>

namespace gregfold::gltf_detail {
namespace {

constexpr std::uint32_t kMagic = 0x46546C67u; // "glTF"
constexpr std::uint32_t kJson = 0x4E4F534Au;  // "JSON"
constexpr std::uint32_t kBin = 0x004E4942u;   // "BIN\0"

std::uint32_t u32_at(const std::vector<unsigned char>& bytes, std::uint64_t at) {
    std::uint32_t v;
    std::memcpy(&v, bytes.data() + at, 4);
    return v; // GLB is little-endian, as are the machines Gregfold builds for
}

// A chunk type as its four characters where printable, else in hex.
std::string type_name(std::uint32_t type) {
    char c[4];
    std::memcpy(c, &type, 4);
    bool printable = true;
    for (char ch : c) printable = printable && ((ch >= 32 && ch < 127) || ch == 0);
    if (printable) {
        std::string name = "'";
        for (int i = 0; i < 4 && c[i] != 0; ++i) name += c[i];
        return name + "'";
    }
    char hex[16];
    std::snprintf(hex, sizeof(hex), "0x%08x", type);
    return hex;
}

Status check_header(const fs::path& file, const std::vector<unsigned char>& bytes) {
    const std::uint64_t size = bytes.size();
    if (size >= 4 && u32_at(bytes, 0) != kMagic) return fail(file, "bad GLB header: the magic is " + type_name(u32_at(bytes, 0)) + ", not 'glTF'");
    if (size < 20) return fail(file, "bad GLB header: the file is " + std::to_string(size) + " bytes, shorter than its headers");
    const std::uint32_t version = u32_at(bytes, 4), length = u32_at(bytes, 8);
    if (version != 2) return fail(file, "bad GLB header: version " + std::to_string(version) + ", expected 2");
    if (length != size) {
        return fail(file, "bad GLB header: it declares " + std::to_string(length) + " bytes, the file has " + std::to_string(size) +
                              (length > size ? " (truncated?)" : ""));
    }
    return {};
}

// One chunk at `at`: its header and data inside the file and 4-byte aligned;
// `end` is where the next one starts.
Status check_chunk(const fs::path& file, const std::vector<unsigned char>& bytes, std::uint64_t at, int k, std::uint64_t& end) {
    const std::uint64_t size = bytes.size();
    const std::string where = "bad GLB chunk " + std::to_string(k) + " at byte " + std::to_string(at);
    if (size - at < 8) return fail(file, where + ": its 8-byte header runs past the end of the file (" + std::to_string(size) + " bytes)");
    const std::uint32_t length = u32_at(bytes, at), type = u32_at(bytes, at + 4);
    // The 8-byte header counts: data from at + 8 to at + 8 + length.
    end = at + 8 + std::uint64_t(length);
    if (k == 0 && (type != kJson || end > size)) {
        return fail(file, "bad GLB header: the first chunk is not a JSON chunk inside the file (type " + type_name(type) + ", " +
                              std::to_string(length) + " bytes from byte 20; the file has " + std::to_string(size) + ")");
    }
    const std::string named = where + " (" + type_name(type) + ")";
    if (end > size) {
        return fail(file, named + ": its " + std::to_string(length) + " bytes of data end at byte " + std::to_string(end) +
                              ", past the end of the file (" + std::to_string(size) + " bytes)");
    }
    if (length % 4 != 0) return fail(file, named + ": its length " + std::to_string(length) + " is not a multiple of 4");
    if (k == 0 && length == 0) return fail(file, named + ": the JSON chunk is empty");
    if (k > 0 && type == kJson) return fail(file, named + ": a second JSON chunk");
    if (k > 1 && type == kBin) return fail(file, named + ": a BIN chunk must be the second chunk");
    return {};
}

} // namespace

Result<GlbChunks> check_glb(const fs::path& file, const std::vector<unsigned char>& bytes) {
    if (Status s = check_header(file, bytes); !s) return s.error();
    GlbChunks out;
    std::uint64_t at = 12;
    for (int k = 0; at < bytes.size(); ++k) {
        std::uint64_t end = 0;
        if (Status s = check_chunk(file, bytes, at, k, end); !s) return s.error();
        const std::uint32_t type = u32_at(bytes, at + 4);
        if (k == 0) {
            out.json_offset = at + 8;
            out.json_length = end - out.json_offset;
        } else if (k == 1 && type == kBin) {
            out.has_bin = true;
            out.bin_offset = at + 8;
            out.bin_length = end - out.bin_offset;
        } // other types: skipped, as the specification asks
        at = end;
    }
    return out;
}

std::vector<unsigned char> make_glb(const std::string& json, const unsigned char* bin, std::uint64_t bin_length) {
    const std::uint64_t json_length = (json.size() + 3) / 4 * 4;
    const std::uint64_t bin_at = 20 + json_length;
    const std::uint64_t total = bin_at + (bin_length > 0 ? 8 + bin_length : 0);
    std::vector<unsigned char> out(total, ' ');
    const std::uint32_t header[5] = {kMagic, 2, std::uint32_t(total), std::uint32_t(json_length), kJson};
    std::memcpy(out.data(), header, sizeof(header));
    if (!json.empty()) std::memcpy(out.data() + 20, json.data(), json.size());
    if (bin_length > 0) {
        const std::uint32_t chunk[2] = {std::uint32_t(bin_length), kBin};
        std::memcpy(out.data() + bin_at, chunk, sizeof(chunk));
        std::memcpy(out.data() + bin_at + 8, bin, bin_length);
    }
    return out;
}

} // namespace gregfold::gltf_detail
