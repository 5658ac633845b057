// Shared by the glTF skeleton and animation tests: a skinned quad whose
// skeleton, skin and animations each test writes as JSON text, with float
// accessors appended to one buffer (tests/gltf/assets.h writes it out).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec4.hpp>

#include "assets.h"

namespace gregfold_test {

// Node 0 is the quad, skinned by skin 0; nodes 1.. are the test's. Mesh
// accessors: 0 POSITION, 1 JOINTS_0 (unsigned byte), 2 WEIGHTS_0, 3 indices.
struct Rig {
    std::vector<std::uint8_t> bin;
    std::vector<std::string> views, accessors;
    std::string mesh_node = R"({"mesh":0,"skin":0})";
    std::vector<std::string> nodes;      // nodes 1.. as JSON objects
    std::string skin = R"({"joints":[1]})"; // skin 0
    std::vector<std::string> animations; // as JSON objects
    std::size_t joints_at = 0;           // where JOINTS_0's 16 bytes are in bin

    explicit Rig(glm::uvec4 joints = glm::uvec4(0)) {
        add({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}, 4, "VEC3");
        joints_at = view_bytes(std::vector<std::uint8_t>(16), 4, "{\"componentType\":5121,\"count\":4,\"type\":\"VEC4\"");
        for (std::size_t v = 0; v < 4; ++v) {
            for (int c = 0; c < 4; ++c) bin[joints_at + 4 * v + std::size_t(c)] = std::uint8_t(joints[c]);
        }
        add({1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}, 4, "VEC4");
        const std::vector<std::uint8_t> idx{0, 0, 1, 0, 2, 0, 0, 0, 2, 0, 3, 0}; // 0 1 2, 0 2 3 as little-endian unsigned shorts
        view_bytes(idx, 6, "{\"componentType\":5123,\"count\":6,\"type\":\"SCALAR\"");
    }

    // A float accessor of `count` elements of `type` (extra: more members); its index.
    int add(const std::vector<float>& values, std::size_t count, const char* type, const std::string& extra = "") {
        std::vector<std::uint8_t> bytes;
        for (float f : values) append(bytes, f);
        view_bytes(bytes, count, "{\"componentType\":5126,\"count\":" + std::to_string(count) + ",\"type\":\"" + type + "\"" + extra);
        return int(accessors.size()) - 1;
    }

    // One sampler on one channel: key times, values, interpolation, target.
    void animate(int node, const char* path, const std::vector<float>& times, const std::vector<float>& values, const char* type,
                 const char* interpolation = "LINEAR") {
        const int in = add(times, times.size(), "SCALAR");
        const std::size_t per = std::string(type) == "VEC4" ? 4 : 3;
        const int out = add(values, values.size() / per, type);
        animations.push_back("{\"name\":\"clip" + std::to_string(animations.size()) + "\",\"channels\":[{\"sampler\":0,\"target\":{\"node\":" +
                             std::to_string(node) + ",\"path\":\"" + path + "\"}}],\"samplers\":[{\"input\":" + std::to_string(in) +
                             ",\"output\":" + std::to_string(out) + ",\"interpolation\":\"" + interpolation + "\"}]}");
    }

    Asset asset(const std::string& buffer_uri) const {
        Asset a;
        a.bin = bin;
        auto join = [](const std::vector<std::string>& v) {
            std::string s;
            for (const std::string& e : v) s += (s.empty() ? "" : ",") + e;
            return s;
        };
        std::vector<std::string> all_nodes{mesh_node};
        all_nodes.insert(all_nodes.end(), nodes.begin(), nodes.end());
        a.json = "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0]}],\"nodes\":[" + join(all_nodes) +
                 "],\"skins\":[" + skin + "],\"meshes\":[{\"name\":\"quad\",\"primitives\":[{\"attributes\":{\"POSITION\":0,\"JOINTS_0\":1,"
                 "\"WEIGHTS_0\":2},\"indices\":3}]}]," + (animations.empty() ? "" : "\"animations\":[" + join(animations) + "],") + "\"buffers\":[{\"uri\":\"" + buffer_uri +
                 "\",\"byteLength\":" + std::to_string(bin.size()) + "}],\"bufferViews\":[" + join(views) + "],\"accessors\":[" +
                 join(accessors) + "]}";
        return a;
    }

private:
    std::size_t view_bytes(const std::vector<std::uint8_t>& bytes, std::size_t, const std::string& accessor_head) {
        const std::size_t at = bin.size();
        bin.insert(bin.end(), bytes.begin(), bytes.end());
        while (bin.size() % 4) bin.push_back(0);
        views.push_back("{\"buffer\":0,\"byteOffset\":" + std::to_string(at) + ",\"byteLength\":" + std::to_string(bytes.size()) + "}");
        accessors.push_back(accessor_head + ",\"bufferView\":" + std::to_string(views.size() - 1) + "}");
        return at;
    }
};

// The rig written as NAME.gltf and NAME.bin in the tests' folder.
inline fs::path write_rig(const std::string& name, const Rig& rig) { return write_gltf(name, rig.asset(name + ".bin")); }

} // namespace gregfold_test
