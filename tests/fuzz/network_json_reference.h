// The network JSON reader as it was before it streamed (nlohmann::json's
// parse tree, then checks), kept verbatim as the fuzzer's oracle: the
// streaming reader in engine/core/src/network_json.cpp must give the same
// network or the same error message for every input
// (docs/network-json.md#limits).
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include <gregfold/network.h>
#include <gregfold/result.h>

namespace gregfold::fuzz {
namespace dom_detail {

using Json = nlohmann::json;

inline Error dom_error(std::string_view source, const std::string& where, const std::string& what) {
    return Error{ErrorCode::parse, std::string(source) + ": " + where + ": " + what};
}

inline bool edge_from_name(const std::string& name, Edge& out) {
    if (name == "u0") out = Edge::u0;
    else if (name == "u1") out = Edge::u1;
    else if (name == "v0") out = Edge::v0;
    else if (name == "v1") out = Edge::v1;
    else return false;
    return true;
}

} // namespace dom_detail

inline Result<PatchNetwork> dom_from_json(std::string_view text, std::string_view source) {
    using dom_detail::Json;
    using dom_detail::dom_error;
    using dom_detail::edge_from_name;
    Json doc;
    try {
        doc = Json::parse(text.begin(), text.end());
    } catch (const Json::exception& e) {
        return Error{ErrorCode::parse, std::string(source) + ": invalid JSON: " + e.what()};
    }
    if (!doc.is_object()) return dom_error(source, "top level", "expected an object");
    const auto patches_it = doc.find("patches");
    if (patches_it == doc.end() || !patches_it->is_array()) {
        return dom_error(source, "top level", "expected \"patches\": an array");
    }
    PatchNetwork network;
    network.patches.reserve(patches_it->size());
    for (std::size_t p = 0; p < patches_it->size(); ++p) {
        const Json& jp = (*patches_it)[p];
        const std::string where = "patches[" + std::to_string(p) + "]";
        if (!jp.is_array() || jp.size() != std::size_t(kPatchPoints)) {
            return dom_error(source, where, "expected an array of 20 points");
        }
        Patch patch;
        for (int k = 0; k < kPatchPoints; ++k) {
            const Json& q = jp[std::size_t(k)];
            const std::string wq = where + "[" + std::to_string(k) + "]";
            if (!q.is_array() || q.size() != 3) return dom_error(source, wq, "expected [x, y, z]");
            for (int c = 0; c < 3; ++c) {
                const Json& x = q[std::size_t(c)];
                if (!x.is_number()) return dom_error(source, wq, "coordinate " + std::to_string(c) + " is not a number");
                const double wide = x.get<double>();
                if (!(std::abs(wide) <= double(std::numeric_limits<float>::max()))) {
                    return dom_error(source, wq, "coordinate " + std::to_string(c) + " is not a finite float");
                }
                patch.points[k][c] = float(wide);
            }
        }
        network.patches.push_back(patch);
    }
    const auto edges_it = doc.find("edges");
    if (edges_it == doc.end()) return network; // a network of unconnected patches
    if (!edges_it->is_array()) return dom_error(source, "top level", "\"edges\" must be an array");
    network.edges.reserve(edges_it->size());
    for (std::size_t i = 0; i < edges_it->size(); ++i) {
        const Json& je = (*edges_it)[i];
        const std::string where = "edges[" + std::to_string(i) + "]";
        if (!je.is_object()) return dom_error(source, where, "expected an object");
        SharedEdge e;
        for (const char* key : {"a", "b"}) {
            const auto it = je.find(key);
            if (it == je.end() || !it->is_number_unsigned()) {
                return dom_error(source, where, std::string("\"") + key + "\" must be a non-negative integer");
            }
            const std::uint64_t index = it->get<std::uint64_t>();
            if (index >= network.patches.size()) {
                return dom_error(source, where, std::string("\"") + key + "\" = " + std::to_string(index) +
                                                      " is out of range (" + std::to_string(network.patches.size()) +
                                                      " patches)");
            }
            (key[0] == 'a' ? e.a : e.b) = std::uint32_t(index);
        }
        for (const char* key : {"ea", "eb"}) {
            const auto it = je.find(key);
            Edge edge{};
            if (it == je.end() || !it->is_string() || !edge_from_name(it->get<std::string>(), edge)) {
                return dom_error(source, where, std::string("\"") + key + "\" must be one of u0, u1, v0, v1");
            }
            (key[1] == 'a' ? e.ea : e.eb) = edge;
        }
        if (const auto it = je.find("reversed"); it != je.end()) {
            if (!it->is_boolean()) return dom_error(source, where, "\"reversed\" must be true or false");
            e.reversed = it->get<bool>();
        }
        network.edges.push_back(e);
    }
    return network;
}

} // namespace gregfold::fuzz
