// glTF import: round trips, attributes, and bad input that must be a clear
// error (never a crash). Every file is written by the test itself.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gregfold/garment_builder.h>
#include <gregfold/evaluate.h>
#include <gregfold/gltf.h>

#include "gltf/assets.h"

using namespace gregfold;
namespace fs = std::filesystem;

using namespace gregfold_test;

TEST(Gltf, QuadGridRoundTripsThroughGltfWithExternalBuffer) {
    const fs::path p = write_gltf("grid", grid_asset(4, 3, 2, "grid.bin"));
    Result<GltfMesh> m = load_gltf(p);
    ASSERT_TRUE(m) << m.error().message;
    EXPECT_EQ(m.value().mesh.indices.size(), 4u * 3u * 6u);
    Result<GarmentBuild> b = build_garment(m.value().mesh);
    ASSERT_TRUE(b) << b.error().message;
    EXPECT_EQ(b.value().report.quads_paired, 12u);
    EXPECT_EQ(b.value().report.patches, 12u);
    EXPECT_LT(b.value().report.max_g1_error_degrees, 0.01);
}

TEST(Gltf, GlbAndEmbeddedBuffersLoadTheSameTriangles) {
    const Asset a = grid_asset(3, 2, 4, "");
    const fs::path g = temp_dir() / "grid.glb";
    write(g, glb(a));
    const fs::path e = write_gltf("embedded", grid_asset(3, 2, 4, "embedded"));
    Result<GltfMesh> mg = load_gltf(g), me = load_gltf(e);
    ASSERT_TRUE(mg) << mg.error().message;
    ASSERT_TRUE(me) << me.error().message;
    EXPECT_EQ(mg.value().mesh.positions, me.value().mesh.positions);
    EXPECT_EQ(mg.value().mesh.indices, me.value().mesh.indices);
}

TEST(Gltf, EveryIndexTypeAndNoIndices) {
    std::size_t patches[4] = {};
    int k = 0;
    for (int bytes : {1, 2, 4, 0}) {
        const fs::path p = write_gltf("idx" + std::to_string(bytes), grid_asset(3, 3, bytes, "idx" + std::to_string(bytes) + ".bin"));
        Result<GltfMesh> m = load_gltf(p);
        ASSERT_TRUE(m) << bytes << ": " << m.error().message;
        Result<GarmentBuild> b = build_garment(m.value().mesh);
        ASSERT_TRUE(b) << b.error().message;
        patches[k++] = b.value().report.patches;
    }
    for (std::size_t p : patches) EXPECT_EQ(p, 9u) << "unindexed triangles weld back into the same grid";
}

TEST(Gltf, NodeTransformsAreApplied) {
    const fs::path p = write_gltf("moved", grid_asset(2, 2, 2, "moved.bin", ",\"translation\":[10,0,0],\"scale\":[2,2,2]"));
    Result<GltfMesh> m = load_gltf(p);
    ASSERT_TRUE(m) << m.error().message;
    EXPECT_EQ(m.value().mesh.positions[1], glm::vec3(12.0f, 0.0f, 2.0f * 0.3f * std::sin(0.8f)));
}

TEST(Gltf, MissingAndTruncatedFilesAreErrors) {
    EXPECT_NE(load_error(temp_dir() / "nope.gltf").find("no such file"), std::string::npos);
    const Asset a = grid_asset(2, 2, 2, "");
    std::vector<std::uint8_t> bytes = glb(a);
    bytes.resize(bytes.size() / 2);
    const fs::path t = temp_dir() / "truncated.glb";
    write(t, bytes);
    EXPECT_NE(load_error(t).find("bad GLB header"), std::string::npos);
}

TEST(Gltf, InvalidJsonAndBadGlbHeaderAreErrors) {
    const fs::path j = temp_dir() / "broken.gltf";
    write(j, std::string("{\"asset\": {\"version\": \"2.0\"}, \"meshes\": [ {"));
    EXPECT_NE(load_error(j).find("broken.gltf"), std::string::npos);
    std::vector<std::uint8_t> bytes = glb(grid_asset(2, 2, 2, ""));
    bytes[4] = 7; // version 7
    const fs::path h = temp_dir() / "version.glb";
    write(h, bytes);
    EXPECT_NE(load_error(h).find("version 7"), std::string::npos);
    const fs::path tiny = temp_dir() / "tiny.glb";
    write(tiny, std::string("glTF"));
    EXPECT_NE(load_error(tiny).find("bad GLB header"), std::string::npos);
}

TEST(Gltf, AccessorPastItsBufferIsAnError) {
    Asset a = grid_asset(2, 2, 2, "past.bin");
    const std::string from = "\"count\":9,\"type\":\"VEC3\"";
    ASSERT_NE(a.json.find(from), std::string::npos);
    a.json.replace(a.json.find(from), from.size(), "\"count\":90,\"type\":\"VEC3\"");
    const std::string e = load_error(write_gltf("past", a));
    EXPECT_NE(e.find("accessor 0"), std::string::npos) << e;
}

TEST(Gltf, IndexOutOfRangeNamesTheIndex) {
    Asset a = grid_asset(2, 2, 2, "range.bin");
    const std::size_t first_index = 9 * 12;
    a.bin[first_index + 2] = 200; // the second index becomes 200
    const std::string e = load_error(write_gltf("range", a));
    EXPECT_NE(e.find("index 1 = 200 is out of range"), std::string::npos) << e;
}

TEST(Gltf, NonFinitePositionNamesTheElement) {
    Asset a = grid_asset(2, 2, 2, "nan.bin");
    const float nan = std::nanf("");
    std::memcpy(&a.bin[4 * 12 + 4], &nan, 4); // element 4, y
    const std::string e = load_error(write_gltf("nan", a));
    EXPECT_NE(e.find("element 4 is not finite"), std::string::npos) << e;
}

TEST(Gltf, DegenerateTrianglesAreErrorsOfTheBuilder) {
    Asset a = grid_asset(2, 2, 2, "degenerate.bin");
    a.bin[9 * 12 + 2] = a.bin[9 * 12 + 0]; // second index = first
    a.bin[9 * 12 + 3] = a.bin[9 * 12 + 1];
    Result<GltfMesh> m = load_gltf(write_gltf("degenerate", a));
    ASSERT_TRUE(m);
    Result<GarmentBuild> b = build_garment(m.value().mesh);
    ASSERT_FALSE(b);
    EXPECT_NE(b.error().message.find("triangle 0"), std::string::npos) << b.error().message;
}

TEST(Gltf, NonTriangleModesAreErrors) {
    Asset a = grid_asset(2, 2, 2, "lines.bin");
    a.json.replace(a.json.find("\"indices\":1"), 11, "\"indices\":1,\"mode\":1");
    EXPECT_NE(load_error(write_gltf("lines", a)).find("mode 1 is not triangles"), std::string::npos);
}

TEST(Gltf, ExternalUriOutsideTheFolderIsRefused) {
    const Asset a = grid_asset(2, 2, 2, "../outside.bin");
    write(temp_dir().parent_path() / "outside.bin", a.bin);
    const fs::path p = temp_dir() / "sub" / "escape.gltf";
    write(p, a.json);
    write(temp_dir() / "sub" / "escape.bin", a.bin);
    const std::string e = load_error(p);
    EXPECT_NE(e.find("outside the file's folder"), std::string::npos) << e;
}

TEST(Gltf, HugeCountsAreRefusedBeforeAllocating) {
    Asset a = grid_asset(2, 2, 2, "huge.bin");
    const std::string from = "\"count\":9,\"type\":\"VEC3\"";
    a.json.replace(a.json.find(from), from.size(), "\"count\":4000000000,\"type\":\"VEC3\"");
    const std::string e = load_error(write_gltf("huge", a));
    EXPECT_NE(e.find("over the limit"), std::string::npos) << e;
}

TEST(Gltf, NamedMeshOnlyAndMissingName) {
    const fs::path p = write_gltf("named", grid_asset(2, 2, 2, "named.bin"));
    GltfOptions o;
    o.mesh = "shirt";
    EXPECT_TRUE(load_gltf(p, o));
    o.mesh = "trousers";
    Result<GltfMesh> r = load_gltf(p, o);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("no mesh named 'trousers'"), std::string::npos);
}

TEST(Gltf, EveryTruncationOfAGlbFailsCleanly) {
    const std::vector<std::uint8_t> full = glb(grid_asset(2, 1, 2, ""));
    const fs::path p = temp_dir() / "cut.glb";
    int accepted = 0;
    for (std::size_t cut = 0; cut < full.size(); cut += 7) {
        write(p, std::vector<std::uint8_t>(full.begin(), full.begin() + std::ptrdiff_t(cut)));
        accepted += load_gltf(p).ok() ? 1 : 0;
    }
    EXPECT_EQ(accepted, 0);
}

TEST(Gltf, SkinJointsWeightsAndBindMatricesAreKept) {
    // The grid with JOINTS_0 (u8 x4), WEIGHTS_0 (float x4) and a two-joint skin.
    Asset a = grid_asset(1, 1, 2, "skin.bin");
    const std::size_t base = a.bin.size();
    for (int v = 0; v < 4; ++v) {
        for (std::uint8_t j : {std::uint8_t(0), std::uint8_t(1), std::uint8_t(0), std::uint8_t(0)}) a.bin.push_back(j);
    }
    const std::size_t weights_at = a.bin.size();
    for (int v = 0; v < 4; ++v) {
        for (float w : {0.25f * float(v), 1.0f - 0.25f * float(v), 0.0f, 0.0f}) append(a.bin, w);
    }
    const std::size_t ibm_at = a.bin.size();
    for (int j = 0; j < 2; ++j) {
        for (int k = 0; k < 16; ++k) append(a.bin, float(k % 5 == 0 ? 1.0f : 0.0f) + (k == 12 ? float(j + 1) : 0.0f));
    }
    auto replace = [&](const std::string& from, const std::string& to) { replace_once(a, from, to); };
    replace("\"attributes\":{\"POSITION\":0}", "\"attributes\":{\"POSITION\":0,\"JOINTS_0\":2,\"WEIGHTS_0\":3}");
    replace("\"nodes\":[{\"mesh\":0}]", "\"nodes\":[{\"mesh\":0,\"skin\":0},{\"name\":\"shoulder\"},{\"name\":\"elbow\"}]");
    replace("\"meshes\"", "\"skins\":[{\"joints\":[1,2],\"inverseBindMatrices\":4}],\"meshes\"");
    replace("\"byteLength\":" + std::to_string(base) + "}],\"bufferViews\"",
            "\"byteLength\":" + std::to_string(a.bin.size()) + "}],\"bufferViews\"");
    replace("],\"accessors\":[", ",{\"buffer\":0,\"byteOffset\":" + std::to_string(base) + ",\"byteLength\":16}"
            ",{\"buffer\":0,\"byteOffset\":" + std::to_string(weights_at) + ",\"byteLength\":64}"
            ",{\"buffer\":0,\"byteOffset\":" + std::to_string(ibm_at) + ",\"byteLength\":128}],\"accessors\":[");
    replace("\"type\":\"SCALAR\"}]", "\"type\":\"SCALAR\"},{\"bufferView\":2,\"componentType\":5121,\"count\":4,\"type\":\"VEC4\"},"
            "{\"bufferView\":3,\"componentType\":5126,\"count\":4,\"type\":\"VEC4\"},"
            "{\"bufferView\":4,\"componentType\":5126,\"count\":2,\"type\":\"MAT4\"}]");
    Result<GltfMesh> m = load_gltf(write_gltf("skin", a));
    ASSERT_TRUE(m) << m.error().message;
    ASSERT_EQ(m.value().mesh.joints.size(), 4u);
    EXPECT_EQ(m.value().mesh.joints[2], glm::uvec4(0, 1, 0, 0));
    EXPECT_EQ(m.value().mesh.weights[3], glm::vec4(0.75f, 0.25f, 0.0f, 0.0f));
    ASSERT_EQ(m.value().skin.joint_names.size(), 2u);
    EXPECT_EQ(m.value().skin.joint_names[1], "elbow");
    EXPECT_EQ(m.value().skin.inverse_bind[1][3], glm::vec4(2.0f, 0.0f, 0.0f, 1.0f)) << "translation column of joint 1";
}

TEST(Gltf, FoldWeightsMarkTheSeamAndTheFoldRunsOnTheImportedGarment) {
    // A 4 x 3 grid with _FOLD = 1 along the row y = 1 (a seam across it).
    Asset a = grid_asset(4, 3, 2, "fold.bin");
    const std::size_t base = a.bin.size();
    for (int j = 0; j <= 3; ++j) {
        for (int i = 0; i <= 4; ++i) append(a.bin, j == 1 ? 1.0f : 0.0f);
    }
    auto replace = [&](const std::string& from, const std::string& to) { replace_once(a, from, to); };
    replace("\"attributes\":{\"POSITION\":0}", "\"attributes\":{\"POSITION\":0,\"_FOLD\":2}");
    replace("\"byteLength\":" + std::to_string(base) + "}],\"bufferViews\"", "\"byteLength\":" + std::to_string(a.bin.size()) + "}],\"bufferViews\"");
    replace("],\"accessors\":[", ",{\"buffer\":0,\"byteOffset\":" + std::to_string(base) + ",\"byteLength\":80}],\"accessors\":[");
    replace("\"type\":\"SCALAR\"}]", "\"type\":\"SCALAR\"},{\"bufferView\":2,\"componentType\":5126,\"count\":20,\"type\":\"SCALAR\"}]");
    Result<GltfMesh> m = load_gltf(write_gltf("fold", a));
    ASSERT_TRUE(m) << m.error().message;
    ASSERT_EQ(m.value().mesh.fold.size(), 20u);
    Result<GarmentBuild> b = build_garment(m.value().mesh);
    ASSERT_TRUE(b) << b.error().message;
    NetworkFoldDesc desc = b.value().fold;
    EXPECT_EQ(desc.seam.size(), 4u) << "the four edges along y = 1";
    desc.lift_side = {0.0f, -1.0f, 0.0f}; // the row below the seam lifts
    Result<NetworkFold> fold = make_network_fold(b.value().network, desc);
    ASSERT_TRUE(fold) << fold.error().message;
    EXPECT_EQ(fold.value().vertices.size(), 5u);
    PatchNetwork net = b.value().network;
    ASSERT_TRUE(apply_fold(net, fold.value(), 1.0));
    ASSERT_TRUE(connect_all(net));
    EXPECT_LT(max_g1_error_degrees(net).value(), 0.01);
    // The lifted row (its corners at y <= 1) overhangs the seam line y = 1.
    float peak = -1e9f;
    int lifted = 0;
    for (const Patch& p : net.patches) {
        if (std::max({p.at(0, 0).y, p.at(3, 0).y, p.at(0, 3).y, p.at(3, 3).y}) > 1.0f) continue;
        ++lifted;
        for (int i = 0; i <= 20; ++i) {
            for (int j = 0; j <= 20; ++j) peak = std::max(peak, evaluate(p, float(i) / 20.0f, float(j) / 20.0f).position.y);
        }
    }
    EXPECT_EQ(lifted, 4);
    EXPECT_GT(peak, 1.05f);
}

TEST(Gltf, InterleavedAttributesWithAByteStride) {
    // POSITION and NORMAL interleaved in one view, byteStride 24.
    Asset a = grid_asset(2, 2, 2, "stride.bin");
    const std::size_t positions = 9;
    std::vector<std::uint8_t> inter;
    for (std::size_t v = 0; v < positions; ++v) {
        inter.insert(inter.end(), a.bin.begin() + std::ptrdiff_t(12 * v), a.bin.begin() + std::ptrdiff_t(12 * v + 12));
        append(inter, glm::vec3(0.0f, 0.0f, 1.0f));
    }
    const std::vector<std::uint8_t> tail(a.bin.begin() + std::ptrdiff_t(12 * positions), a.bin.end());
    a.bin = inter;
    a.bin.insert(a.bin.end(), tail.begin(), tail.end());
    auto replace = [&](const std::string& from, const std::string& to) { replace_once(a, from, to); };
    replace("{\"buffer\":0,\"byteOffset\":0,\"byteLength\":108}", "{\"buffer\":0,\"byteOffset\":0,\"byteLength\":216,\"byteStride\":24}");
    replace("{\"buffer\":0,\"byteOffset\":108,", "{\"buffer\":0,\"byteOffset\":216,");
    replace("\"attributes\":{\"POSITION\":0}", "\"attributes\":{\"POSITION\":0,\"NORMAL\":2}");
    replace("\"byteLength\":" + std::to_string(tail.size() + 108) + "}],\"bufferViews\"", "\"byteLength\":" + std::to_string(a.bin.size()) + "}],\"bufferViews\"");
    replace("\"type\":\"SCALAR\"}]", "\"type\":\"SCALAR\"},{\"bufferView\":0,\"byteOffset\":12,\"componentType\":5126,\"count\":9,\"type\":\"VEC3\"}]");
    Result<GltfMesh> m = load_gltf(write_gltf("stride", a));
    ASSERT_TRUE(m) << m.error().message;
    const Result<GltfMesh> plain = load_gltf(write_gltf("plain", grid_asset(2, 2, 2, "plain.bin")));
    EXPECT_EQ(m.value().mesh.positions, plain.value().mesh.positions);
    ASSERT_EQ(m.value().mesh.normals.size(), 9u);
    EXPECT_EQ(m.value().mesh.normals[4], glm::vec3(0.0f, 0.0f, 1.0f));
}

TEST(Gltf, SparseAccessorsOverrideTheirBase) {
    // Vertex 4's position replaced through a sparse accessor.
    Asset a = grid_asset(2, 2, 2, "sparse.bin");
    const std::size_t at = a.bin.size();
    append(a.bin, std::uint16_t(4));
    append(a.bin, std::uint16_t(0));
    append(a.bin, glm::vec3(1.0f, 1.0f, 5.0f));
    auto replace = [&](const std::string& from, const std::string& to) { replace_once(a, from, to); };
    replace("\"byteLength\":" + std::to_string(at) + "}],\"bufferViews\"", "\"byteLength\":" + std::to_string(a.bin.size()) + "}],\"bufferViews\"");
    replace("],\"accessors\":[", ",{\"buffer\":0,\"byteOffset\":" + std::to_string(at) + ",\"byteLength\":2},{\"buffer\":0,\"byteOffset\":" +
                                     std::to_string(at + 4) + ",\"byteLength\":12}],\"accessors\":[");
    replace("\"min\":[0,0,-1],\"max\":[99,99,99]}", "\"min\":[0,0,-1],\"max\":[99,99,99],\"sparse\":{\"count\":1,"
            "\"indices\":{\"bufferView\":2,\"componentType\":5123},\"values\":{\"bufferView\":3}}}");
    Result<GltfMesh> m = load_gltf(write_gltf("sparse", a));
    ASSERT_TRUE(m) << m.error().message;
    EXPECT_EQ(m.value().mesh.positions[4], glm::vec3(1.0f, 1.0f, 5.0f));
    EXPECT_EQ(m.value().mesh.positions[3].x, 0.0f);
    // A sparse index past the count is an error naming it.
    a.bin[at] = 77;
    const std::string e = load_error(write_gltf("sparse", a)); // the JSON names sparse.bin
    EXPECT_NE(e.find("sparse index 0 = 77 is out of range"), std::string::npos) << e;
}
