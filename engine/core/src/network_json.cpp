#include "gregfold/network_json.h"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <system_error>
#include <vector>

#include <nlohmann/json.hpp>

namespace gregfold {
namespace {

// Written with float as the number type, so numbers print as the shortest
// text that reads back to the same float; read as double, so a value out of
// float's range gets an error naming its element.
using FloatJson = nlohmann::basic_json<std::map, std::vector, std::string, bool, std::int64_t, std::uint64_t, float>;
using Json = nlohmann::json;

constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t(1) << 30;

Error parse_error(std::string_view source, const std::string& where, const std::string& what) {
    return Error{ErrorCode::parse, std::string(source) + ": " + where + ": " + what};
}

bool edge_from_name(const std::string& name, Edge& out) {
    if (name == "u0") out = Edge::u0;
    else if (name == "u1") out = Edge::u1;
    else if (name == "v0") out = Edge::v0;
    else if (name == "v1") out = Edge::v1;
    else return false;
    return true;
}

} // namespace

std::string to_json(const PatchNetwork& network) {
    // Written by hand, one patch per line: diffable and fast for large networks.
    std::string out = "{\n  \"patches\": [";
    for (std::size_t p = 0; p < network.patches.size(); ++p) {
        out += p == 0 ? "\n    [" : ",\n    [";
        for (int k = 0; k < kPatchPoints; ++k) {
            const glm::vec3& q = network.patches[p].points[k];
            out += k == 0 ? "[" : ", [";
            out += FloatJson(q.x).dump() + ", " + FloatJson(q.y).dump() + ", " + FloatJson(q.z).dump() + "]";
        }
        out += "]";
    }
    out += network.patches.empty() ? "],\n  \"edges\": [" : "\n  ],\n  \"edges\": [";
    for (std::size_t i = 0; i < network.edges.size(); ++i) {
        const SharedEdge& e = network.edges[i];
        out += i == 0 ? "\n    " : ",\n    ";
        out += "{\"a\": " + std::to_string(e.a) + ", \"ea\": \"" + to_string(e.ea) + "\", \"b\": " +
               std::to_string(e.b) + ", \"eb\": \"" + to_string(e.eb) + "\", \"reversed\": " +
               (e.reversed ? "true" : "false") + "}";
    }
    out += network.edges.empty() ? "]\n}\n" : "\n  ]\n}\n";
    return out;
}

Result<PatchNetwork> from_json(std::string_view text, std::string_view source) {
    Json doc;
    try {
        doc = Json::parse(text.begin(), text.end());
    } catch (const Json::exception& e) {
        return Error{ErrorCode::parse, std::string(source) + ": invalid JSON: " + e.what()};
    }
    if (!doc.is_object()) return parse_error(source, "top level", "expected an object");
    const auto patches_it = doc.find("patches");
    if (patches_it == doc.end() || !patches_it->is_array()) {
        return parse_error(source, "top level", "expected \"patches\": an array");
    }
    PatchNetwork network;
    network.patches.reserve(patches_it->size());
    for (std::size_t p = 0; p < patches_it->size(); ++p) {
        const Json& jp = (*patches_it)[p];
        const std::string where = "patches[" + std::to_string(p) + "]";
        if (!jp.is_array() || jp.size() != std::size_t(kPatchPoints)) {
            return parse_error(source, where, "expected an array of 20 points");
        }
        Patch patch;
        for (int k = 0; k < kPatchPoints; ++k) {
            const Json& q = jp[std::size_t(k)];
            const std::string wq = where + "[" + std::to_string(k) + "]";
            if (!q.is_array() || q.size() != 3) return parse_error(source, wq, "expected [x, y, z]");
            for (int c = 0; c < 3; ++c) {
                const Json& x = q[std::size_t(c)];
                if (!x.is_number()) return parse_error(source, wq, "coordinate " + std::to_string(c) + " is not a number");
                const double wide = x.get<double>();
                if (!(std::abs(wide) <= double(std::numeric_limits<float>::max()))) {
                    return parse_error(source, wq, "coordinate " + std::to_string(c) + " is not a finite float");
                }
                patch.points[k][c] = float(wide);
            }
        }
        network.patches.push_back(patch);
    }
    const auto edges_it = doc.find("edges");
    if (edges_it == doc.end()) return network; // a network of unconnected patches
    if (!edges_it->is_array()) return parse_error(source, "top level", "\"edges\" must be an array");
    network.edges.reserve(edges_it->size());
    for (std::size_t i = 0; i < edges_it->size(); ++i) {
        const Json& je = (*edges_it)[i];
        const std::string where = "edges[" + std::to_string(i) + "]";
        if (!je.is_object()) return parse_error(source, where, "expected an object");
        SharedEdge e;
        for (const char* key : {"a", "b"}) {
            const auto it = je.find(key);
            if (it == je.end() || !it->is_number_unsigned()) {
                return parse_error(source, where, std::string("\"") + key + "\" must be a non-negative integer");
            }
            const std::uint64_t index = it->get<std::uint64_t>();
            if (index >= network.patches.size()) {
                return parse_error(source, where, std::string("\"") + key + "\" = " + std::to_string(index) +
                                                      " is out of range (" + std::to_string(network.patches.size()) +
                                                      " patches)");
            }
            (key[0] == 'a' ? e.a : e.b) = std::uint32_t(index);
        }
        for (const char* key : {"ea", "eb"}) {
            const auto it = je.find(key);
            Edge edge{};
            if (it == je.end() || !it->is_string() || !edge_from_name(it->get<std::string>(), edge)) {
                return parse_error(source, where, std::string("\"") + key + "\" must be one of u0, u1, v0, v1");
            }
            (key[1] == 'a' ? e.ea : e.eb) = edge;
        }
        if (const auto it = je.find("reversed"); it != je.end()) {
            if (!it->is_boolean()) return parse_error(source, where, "\"reversed\" must be true or false");
            e.reversed = it->get<bool>();
        }
        network.edges.push_back(e);
    }
    return network;
}

Status save_json(const PatchNetwork& network, const std::filesystem::path& path) {
    std::ofstream file(path, std::ios::binary | std::ios::trunc);
    if (!file) return Error{ErrorCode::io, path.string() + ": cannot open for writing"};
    const std::string text = to_json(network);
    file.write(text.data(), std::streamsize(text.size()));
    file.close();
    if (!file) return Error{ErrorCode::io, path.string() + ": write failed"};
    return {};
}

Result<PatchNetwork> load_json(const std::filesystem::path& path) {
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (ec) return Error{ErrorCode::io, path.string() + ": " + ec.message()};
    if (size > kMaxFileBytes) {
        return Error{ErrorCode::io, path.string() + ": " + std::to_string(size) + " bytes is over the 1 GiB limit"};
    }
    std::ifstream file(path, std::ios::binary);
    if (!file) return Error{ErrorCode::io, path.string() + ": cannot open for reading"};
    std::string text(size, '\0');
    file.read(text.data(), std::streamsize(size));
    if (std::uintmax_t(file.gcount()) != size) return Error{ErrorCode::io, path.string() + ": read failed"};
    return from_json(text, path.string());
}

} // namespace gregfold
