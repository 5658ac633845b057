// Hostile glTF: each file is crafted by the test to hit one defect that
// used to crash, hang, allocate without bound or mislead, and must now be a
// clear error naming the file and the accessor, index or node at fault (or,
// for legal files that used to be refused, import).
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <string>
#include <vector>

#include <gregfold/gltf.h>

#include "assets.h"
#include "rig.h"

using namespace gregfold;
using namespace gregfold_test;

namespace {

constexpr auto npos = std::string::npos;

// The 2 x 2 grid's JSON names its buffer's length in these two places.
std::string buffer_length(const Asset& a) { return "\"byteLength\":" + std::to_string(a.bin.size()) + "}],\"bufferViews\""; }

// The error for `a` written as NAME.gltf (+ NAME.bin), checked to name the file.
std::string error_of(const std::string& name, const Asset& a, const GltfOptions& options = {}) {
    const std::string e = load_error(write_gltf(name, a), options);
    EXPECT_NE(e.find(name + ".gltf: "), npos) << e;
    return e;
}

std::string glb_error(const std::string& name, const std::vector<std::uint8_t>& bytes) {
    const fs::path p = temp_dir() / (name + ".glb");
    write(p, bytes);
    const std::string e = load_error(p);
    EXPECT_NE(e.find(name + ".glb: "), npos) << e;
    return e;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

} // namespace

// Row 1: byteOffsets were added without an overflow check; near 2^64 the
// sum wrapped and the read went before the buffer.
TEST(Gltf, OffsetsNear2To64AreErrorsNotWrappedReads) {
    Asset a = grid_asset(2, 2, 2, "h_wrap.bin");
    replace_once(a, "{\"bufferView\":0,\"componentType\":5126", "{\"bufferView\":0,\"byteOffset\":18446744073709551612,\"componentType\":5126");
    std::string e = error_of("h_wrap", a);
    EXPECT_NE(e.find("POSITION: accessor 0 runs past its buffer (needs more than 2^64 bytes of bufferView 0"), npos) << e;

    Asset v = grid_asset(2, 2, 2, "h_wrap_view.bin");
    replace_once(v, "{\"buffer\":0,\"byteOffset\":0,", "{\"buffer\":0,\"byteOffset\":18446744073709551600,");
    e = error_of("h_wrap_view", v);
    EXPECT_NE(e.find("bufferView 0 (byteOffset 18446744073709551600, byteLength 108) runs past its buffer 0, which has 156 bytes"), npos) << e;
}

// Row 2: tinygltf checks the BIN chunk's length without its 8-byte header,
// reading up to 8 bytes past the file; the importer checks every chunk.
TEST(Gltf, GlbChunksAreCheckedWithTheirHeaders) {
    const Asset a = grid_asset(2, 2, 2, "");
    std::string e = glb_error("h_bin_past", glb_with(a.json, &a.bin, std::uint32_t(a.bin.size() + 8)));
    EXPECT_NE(e.find("bad GLB chunk 1 at byte"), npos) << e;
    EXPECT_NE(e.find("('BIN'): its 164 bytes of data end at byte"), npos) << e;
    EXPECT_NE(e.find("past the end of the file"), npos) << e;
    e = glb_error("h_bin_odd", glb_with(a.json, &a.bin, std::uint32_t(a.bin.size() - 2)));
    EXPECT_NE(e.find("bad GLB chunk 1"), npos) << e;
    e = glb_error("h_two_bins", glb_with(a.json, &a.bin, std::uint32_t(a.bin.size()), {{0x004E4942u, a.bin}}));
    EXPECT_NE(e.find("bad GLB chunk 2"), npos) << e;
    EXPECT_NE(e.find("a BIN chunk must be the second chunk"), npos) << e;
    std::vector<std::uint8_t> cut = glb_with(a.json, &a.bin, std::uint32_t(a.bin.size()));
    cut.insert(cut.end(), {1, 2, 3, 4}); // 4 bytes: half a chunk header
    const std::uint32_t total = std::uint32_t(cut.size());
    std::memcpy(cut.data() + 8, &total, 4);
    e = glb_error("h_half_header", cut);
    EXPECT_NE(e.find("bad GLB chunk 2 at byte"), npos) << e;
    EXPECT_NE(e.find("its 8-byte header runs past the end of the file"), npos) << e;
    // Chunks of unknown types are skipped, as the specification asks, even
    // in place of the BIN chunk (tinygltf refused that).
    const fs::path ok = temp_dir() / "h_unknown_chunk.glb";
    write(ok, glb_with(grid_asset(2, 2, 2, "embedded").json, nullptr, 0, {{0x54584554u, {1, 2, 3, 4}}}));
    Result<GltfMesh> m = load_gltf(ok);
    ASSERT_TRUE(m) << m.error().message;
    EXPECT_EQ(m.value().mesh.positions.size(), 9u);
}

// Row 3: a GLB whose buffer has byteLength 0 made tinygltf throw
// std::out_of_range, uncaught: SIGABRT.
TEST(Gltf, ZeroLengthBufferIsAnErrorNotAnAbort) {
    Asset a = grid_asset(2, 2, 2, "");
    replace_once(a, buffer_length(a), "\"byteLength\":0}],\"bufferViews\"");
    const std::string e = glb_error("h_zero_buffer", glb(a));
    EXPECT_NE(e.find("buffer 0 byteLength 0 is below its minimum of 1"), npos) << e;
}

// Row 4: nodes must form strict trees. A node reachable along several paths
// was visited once per path (exponential); each such file is now an error
// naming the node.
TEST(Gltf, NodesMustFormStrictTrees) {
    struct Case {
        const char* scenes;
        const char* nodes;
        const char* expect;
    } cases[] = {
        {"[0]", "[{\"children\":[1,1]},{\"mesh\":0}]", "node 1 is listed twice among the children of node 0; glTF nodes must form strict trees"},
        {"[0,1]", "[{\"children\":[2]},{\"children\":[2]},{\"mesh\":0}]", "node 2 has two parents, nodes 0 and 1"},
        {"[0,0]", "[{\"mesh\":0}]", "scene 0 lists node 0 twice"},
        {"[0,1]", "[{\"children\":[1]},{\"mesh\":0}]", "scene 0 lists node 1 as a root, but it is a child of node 0"},
        {"[0]", "[{\"mesh\":0},{\"children\":[2]},{\"children\":[1]}]", "node 1 is part of a cycle"},
        {"[0]", "[{\"children\":[0],\"mesh\":0}]", "node 0 is part of a cycle"},
        {"[0]", "[{\"children\":[7],\"mesh\":0}]", "node 7 does not exist (a child of node 0)"},
    };
    int k = 0;
    for (const Case& c : cases) {
        const std::string name = "h_tree" + std::to_string(k++);
        Asset a = grid_asset(2, 2, 2, name + ".bin");
        replace_once(a, "\"scenes\":[{\"nodes\":[0]}]", std::string("\"scenes\":[{\"nodes\":") + c.scenes + "}]");
        replace_once(a, "\"nodes\":[{\"mesh\":0}]", std::string("\"nodes\":") + c.nodes);
        const std::string e = error_of(name, a);
        EXPECT_NE(e.find(c.expect), npos) << e;
    }
}

TEST(Gltf, NodesReachableByManyPathsFailFastInsteadOfExponentially) {
    // 60 nodes, each listing the next twice: 2^60 paths to the mesh.
    std::string nodes = "[";
    for (int i = 0; i < 60; ++i) nodes += "{\"children\":[" + std::to_string(i + 1) + "," + std::to_string(i + 1) + "]},";
    nodes += "{\"mesh\":0}]";
    Asset a = grid_asset(2, 2, 2, "h_paths.bin");
    replace_once(a, "\"nodes\":[{\"mesh\":0}]", "\"nodes\":" + nodes);
    const auto t0 = std::chrono::steady_clock::now();
    const std::string e = error_of("h_paths", a);
    EXPECT_LT(seconds_since(t0), 2.0);
    EXPECT_NE(e.find("node 1 is listed twice among the children of node 0"), npos) << e;
}

// Also: without scenes every node was a root, so a child node's mesh was
// imported once for itself and once under its parent.
TEST(Gltf, WithoutScenesEachParentlessNodeIsImportedOnce) {
    Asset a = grid_asset(2, 2, 2, "h_noscene.bin");
    replace_once(a, "\"scene\":0,\"scenes\":[{\"nodes\":[0]}],", "");
    replace_once(a, "\"nodes\":[{\"mesh\":0}]", "\"nodes\":[{\"mesh\":0,\"children\":[1]},{\"mesh\":0,\"translation\":[10,0,0]}]");
    Result<GltfMesh> m = load_gltf(write_gltf("h_noscene", a));
    ASSERT_TRUE(m) << m.error().message;
    EXPECT_EQ(m.value().primitives, 2u);
    EXPECT_EQ(m.value().mesh.positions.size(), 18u);
    EXPECT_EQ(m.value().mesh.positions[9].x, 10.0f) << "the child, under its parent";
    // A bare mesh file (no scenes, no nodes) imports its meshes.
    Asset bare = grid_asset(2, 2, 2, "h_bare.bin");
    replace_once(bare, "\"scene\":0,\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0}],", "");
    Result<GltfMesh> b = load_gltf(write_gltf("h_bare", bare));
    ASSERT_TRUE(b) << b.error().message;
    EXPECT_EQ(b.value().mesh.positions.size(), 9u);
}

// Row 5: the element cap was per accessor and applied after allocating; an
// 822-byte file took 614 MB. The import's budget is checked before.
TEST(Gltf, MemoryBudgetIsCheckedBeforeAllocating) {
    // Three primitives reading one 19,999,998-element accessor with no
    // bufferView (zeros, legal): each under the element cap.
    const std::string prim = "{\"attributes\":{\"POSITION\":0}}";
    Asset a;
    a.json = "{\"asset\":{\"version\":\"2.0\"},\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0}],\"meshes\":[{\"primitives\":[" + prim + "," +
             prim + "," + prim + "]}],\"accessors\":[{\"componentType\":5126,\"count\":19999998,\"type\":\"VEC3\"}]}";
    const auto t0 = std::chrono::steady_clock::now();
    const std::string e = error_of("h_budget", a);
    EXPECT_LT(seconds_since(t0), 1.0) << "refused before allocating";
    EXPECT_LT(a.json.size(), 822u);
    EXPECT_NE(e.find("the imported mesh (59999994 vertices, 59999994 indices) needs 4319999568 bytes, over the import's memory budget of "
                     "1073741824 bytes"),
              npos)
        << e;
    // The budget is an option, and a small one refuses a small file, naming what went over.
    GltfOptions tiny;
    tiny.max_memory_bytes = 100;
    EXPECT_NE(error_of("h_budget_tiny", grid_asset(2, 2, 2, "h_budget_tiny.bin"), tiny).find("reading the file needs"), npos);
}

// The smallest budget the file imports with (the budget is deterministic).
std::uint64_t smallest_budget(const fs::path& p) {
    std::uint64_t lo = 1, hi = std::uint64_t(1) << 30;
    while (lo < hi) {
        GltfOptions o;
        o.max_memory_bytes = (lo + hi) / 2;
        if (load_gltf(p, o)) hi = o.max_memory_bytes;
        else lo = o.max_memory_bytes + 1;
    }
    return lo;
}

TEST(Gltf, MemoryBudgetCountsEveryPrimitivesUseOfAnAccessor) {
    Asset one = grid_asset(2, 2, 2, "h_use1.bin"), three = grid_asset(2, 2, 2, "h_use3.bin");
    replace_once(three, "\"primitives\":[{\"attributes\":{\"POSITION\":0},\"indices\":1}]",
                 "\"primitives\":[{\"attributes\":{\"POSITION\":0},\"indices\":1},{\"attributes\":{\"POSITION\":0},\"indices\":1},"
                 "{\"attributes\":{\"POSITION\":0},\"indices\":1}]");
    const std::uint64_t b1 = smallest_budget(write_gltf("h_use1", one)), b3 = smallest_budget(write_gltf("h_use3", three));
    // Two more uses of 9 positions and 24 indices: their mesh arrays (68 and
    // 4 bytes each) and their reads (32 bytes an element), each counted.
    EXPECT_GE(b3 - b1, 2u * (9 * 68 + 24 * 4) + 2u * (9 + 24) * 32) << b1 << " " << b3;
    GltfOptions o;
    o.max_memory_bytes = b3 - 1;
    const std::string e = error_of("h_use3", three, o);
    EXPECT_NE(e.find("mesh 'shirt' primitive 2 indices: accessor 1 needs 768 bytes, over the import's memory budget"), npos) << e;
}

// Row 6: component types follow the specification for every attribute (a
// float JOINTS_0 was cast to unsigned: undefined behaviour).
TEST(Gltf, AttributeComponentTypesFollowTheSpecification) {
    struct Case {
        const char* attribute;
        const char* accessor; // accessor 2, no bufferView (zeros): only its format matters
        const char* expect;
    } cases[] = {
        {"JOINTS_0", "\"componentType\":5126,\"type\":\"VEC4\"", "JOINTS_0: accessor 2 is float, but JOINTS_0 must be unsigned byte or unsigned short"},
        {"JOINTS_0", "\"componentType\":5120,\"type\":\"VEC4\"", "JOINTS_0: accessor 2 is signed byte, but"},
        {"JOINTS_0", "\"componentType\":5121,\"normalized\":true,\"type\":\"VEC4\"", "JOINTS_0: accessor 2 is normalized unsigned byte, but"},
        {"WEIGHTS_0", "\"componentType\":5121,\"type\":\"VEC4\"", "WEIGHTS_0: accessor 2 is unsigned byte, but WEIGHTS_0 must be float, or normalized"},
        {"WEIGHTS_0", "\"componentType\":5122,\"normalized\":true,\"type\":\"VEC4\"", "WEIGHTS_0: accessor 2 is normalized signed short"},
        {"NORMAL", "\"componentType\":5121,\"normalized\":true,\"type\":\"VEC3\"", "NORMAL: accessor 2 is normalized unsigned byte, but NORMAL must be float"},
        {"TEXCOORD_0", "\"componentType\":5123,\"type\":\"VEC2\"", "TEXCOORD_0: accessor 2 is unsigned short, but TEXCOORD_0 must be"},
        {"_FOLD", "\"componentType\":5125,\"type\":\"SCALAR\"", "_FOLD: accessor 2 is unsigned int, but _FOLD must be"},
    };
    int k = 0;
    for (const Case& c : cases) {
        const std::string name = "h_format" + std::to_string(k++);
        Asset a = grid_asset(2, 2, 2, name + ".bin");
        replace_once(a, "\"attributes\":{\"POSITION\":0}", std::string("\"attributes\":{\"POSITION\":0,\"") + c.attribute + "\":2}");
        replace_once(a, "\"type\":\"SCALAR\"}]", std::string("\"type\":\"SCALAR\"},{\"count\":9,") + c.accessor + "}]");
        const std::string e = error_of(name, a);
        EXPECT_NE(e.find(std::string("mesh 'shirt' primitive 0 ") + c.expect), npos) << e;
    }
    Asset p = grid_asset(2, 2, 2, "h_format_pos.bin");
    replace_once(p, "{\"bufferView\":0,\"componentType\":5126", "{\"bufferView\":0,\"componentType\":5123,\"normalized\":true");
    std::string e = error_of("h_format_pos", p);
    EXPECT_NE(e.find("POSITION: accessor 0 is normalized unsigned short, but POSITION must be float"), npos) << e;
    // Legal formats load; KHR_mesh_quantization allows quantized positions.
    Asset ok = grid_asset(2, 2, 2, "h_format_ok.bin");
    replace_once(ok, "\"attributes\":{\"POSITION\":0}", "\"attributes\":{\"POSITION\":0,\"JOINTS_0\":2,\"WEIGHTS_0\":3}");
    replace_once(ok, "\"type\":\"SCALAR\"}]", "\"type\":\"SCALAR\"},{\"count\":9,\"componentType\":5123,\"type\":\"VEC4\"},"
                                             "{\"count\":9,\"componentType\":5121,\"normalized\":true,\"type\":\"VEC4\"}]");
    Result<GltfMesh> m = load_gltf(write_gltf("h_format_ok", ok));
    EXPECT_TRUE(m) << m.error().message;
    Asset q = grid_asset(2, 2, 2, "h_format_q.bin");
    replace_once(q, "{\"bufferView\":0,\"componentType\":5126,\"count\":9", "{\"componentType\":5122,\"normalized\":true,\"count\":9");
    replace_once(q, "\"asset\":{\"version\":\"2.0\"},", "\"asset\":{\"version\":\"2.0\"},\"extensionsUsed\":[\"KHR_mesh_quantization\"],"
                                                      "\"extensionsRequired\":[\"KHR_mesh_quantization\"],");
    Result<GltfMesh> mq = load_gltf(write_gltf("h_format_q", q));
    EXPECT_TRUE(mq) << mq.error().message;
}

// Row 7: signed index types were accepted (a negative index is undefined
// behaviour), and a signed sparse index -1 wrote before the array.
TEST(Gltf, SignedIndicesAndSignedSparseIndicesAreRefused) {
    Asset a = grid_asset(2, 2, 2, "h_signed.bin");
    replace_once(a, "\"componentType\":5123,\"count\":24", "\"componentType\":5122,\"count\":24");
    std::string e = error_of("h_signed", a);
    EXPECT_NE(e.find("mesh 'shirt' primitive 0: indices accessor 1 is not unsigned integer scalars (it is signed short"), npos) << e;

    Asset s = grid_asset(2, 2, 2, "h_signed_sparse.bin");
    const std::string old_length = buffer_length(s);
    const std::size_t at = s.bin.size();
    s.bin.insert(s.bin.end(), {0xFF, 0, 0, 0}); // index -1 as a signed byte
    append(s.bin, glm::vec3(1.0f, 1.0f, 5.0f));
    replace_once(s, old_length, "\"byteLength\":" + std::to_string(s.bin.size()) + "}],\"bufferViews\"");
    replace_once(s, "],\"accessors\":[", ",{\"buffer\":0,\"byteOffset\":" + std::to_string(at) + ",\"byteLength\":1},{\"buffer\":0,\"byteOffset\":" +
                                          std::to_string(at + 4) + ",\"byteLength\":12}],\"accessors\":[");
    replace_once(s, "\"max\":[99,99,99]}", "\"max\":[99,99,99],\"sparse\":{\"count\":1,\"indices\":{\"bufferView\":2,\"componentType\":5120},"
                                           "\"values\":{\"bufferView\":3}}}");
    e = error_of("h_signed_sparse", s);
    EXPECT_NE(e.find("POSITION: accessor 0: sparse indices have an invalid component type (signed byte; sparse indices must be unsigned"), npos) << e;
}

// Row 9: messages that named the wrong problem.
TEST(Gltf, ABufferViewPastItsBufferSaysSo) {
    Asset a = grid_asset(2, 2, 2, "h_view_past.bin");
    replace_once(a, "\"byteOffset\":0,\"byteLength\":108}", "\"byteOffset\":0,\"byteLength\":3888}");
    const std::string e = error_of("h_view_past", a);
    EXPECT_NE(e.find("bufferView 0 (byteOffset 0, byteLength 3888) runs past its buffer 0, which has 156 bytes"), npos) << e;
}

TEST(Gltf, DeepNodeChainsImport) {
    // 300 deep was reported as "part of a cycle"; the traversal has no depth limit.
    for (int depth : {300, 20000}) {
        std::string nodes = "[";
        for (int i = 0; i + 1 < depth; ++i) nodes += "{\"translation\":[1,0,0],\"children\":[" + std::to_string(i + 1) + "]},";
        nodes += "{\"translation\":[1,0,0],\"mesh\":0}]";
        Asset a = grid_asset(2, 2, 2, "h_deep.bin");
        replace_once(a, "\"nodes\":[{\"mesh\":0}]", "\"nodes\":" + nodes);
        Result<GltfMesh> m = load_gltf(write_gltf("h_deep", a));
        ASSERT_TRUE(m) << m.error().message;
        EXPECT_EQ(m.value().mesh.positions[0].x, float(depth));
    }
}

TEST(Gltf, HugeCoordinatesSayTheyOverflow) {
    // Finite, but past what the builder's float arithmetic takes: it said "degenerate triangle".
    const fs::path scaled = write_gltf("h_huge", grid_asset(2, 2, 2, "h_huge.bin", ",\"scale\":[1e30,1e30,1e30]"));
    std::string e = load_error(scaled);
    EXPECT_NE(e.find("h_huge.gltf: mesh 'shirt' primitive 0: POSITION element 1 coordinates overflow"), npos) << e;
    Asset raw = grid_asset(2, 2, 2, "h_huge_raw.bin");
    const float big = 3e38f;
    std::memcpy(&raw.bin[4 * 12 + 8], &big, 4); // element 4, z
    e = error_of("h_huge_raw", raw);
    EXPECT_NE(e.find("POSITION element 4 coordinates overflow"), npos) << e;
}

TEST(Gltf, BadGlbMagicAndEmptyFilesSaySo) {
    std::vector<std::uint8_t> bytes = glb(grid_asset(2, 2, 2, ""));
    bytes[3] = 'X';
    std::string e = glb_error("h_magic", bytes);
    EXPECT_NE(e.find("bad GLB header: the magic is 'glTX', not 'glTF'"), npos) << e;
    write(temp_dir() / "h_binary.gltf", std::string("\x01\x02junk", 6));
    e = load_error(temp_dir() / "h_binary.gltf");
    EXPECT_NE(e.find("h_binary.gltf: not a glTF file: neither a GLB (no 'glTF' magic) nor JSON"), npos) << e;
    write(temp_dir() / "h_bom.gltf", "\xEF\xBB\xBF" + grid_asset(2, 2, 2, "embedded").json);
    e = load_error(temp_dir() / "h_bom.gltf");
    EXPECT_NE(e.find("h_bom.gltf: the JSON starts with a byte order mark, which glTF forbids"), npos) << e;
    for (const char* name : {"h_empty.gltf", "h_empty.glb"}) {
        write(temp_dir() / name, std::string());
        e = load_error(temp_dir() / name);
        EXPECT_NE(e.find(std::string(name) + ": the file is empty"), npos) << e;
    }
}

// Row 10: tinygltf reads the sparse count and offsets (and every index) as
// int: 2^40 became 0 and the sparse values were silently ignored.
TEST(Gltf, IntegersTinygltfWouldTruncateAreCheckedFromTheRawJson) {
    const std::string sparse = "\"sparse\":{\"count\":COUNT,\"indices\":{\"bufferView\":1,\"byteOffset\":OFFSET,\"componentType\":5123},"
                               "\"values\":{\"bufferView\":0}}";
    auto with_sparse = [&](const std::string& count, const std::string& offset) {
        Asset a = grid_asset(2, 2, 2, "h_truncate.bin");
        std::string s = sparse;
        s.replace(s.find("COUNT"), 5, count);
        s.replace(s.find("OFFSET"), 6, offset);
        replace_once(a, "\"max\":[99,99,99]}", "\"max\":[99,99,99]," + s + "}");
        return a;
    };
    std::string e = error_of("h_truncate", with_sparse("1099511627776", "0"));
    EXPECT_NE(e.find("accessor 0: sparse count 1099511627776 exceeds its count (9)"), npos) << e;
    e = error_of("h_truncate_offset", with_sparse("1", "4294967296"));
    EXPECT_NE(e.find("accessor 0 sparse indices byteOffset 4294967296 is over 2147483647 (tinygltf reads it as a 32-bit int)"), npos) << e;
    Asset m = grid_asset(2, 2, 2, "h_truncate_mesh.bin");
    replace_once(m, "\"nodes\":[{\"mesh\":0}]", "\"nodes\":[{\"mesh\":4294967296}]");
    e = error_of("h_truncate_mesh", m);
    EXPECT_NE(e.find("node 0 mesh is 4294967296, not an index"), npos) << e;
    // tinygltf silently dropped a primitive without attributes, renumbering the rest.
    Asset p = grid_asset(2, 2, 2, "h_no_attributes.bin");
    replace_once(p, "\"primitives\":[{\"attributes\":{\"POSITION\":0},\"indices\":1}]",
                 "\"primitives\":[{\"indices\":1},{\"attributes\":{\"POSITION\":0},\"indices\":1}]");
    e = error_of("h_no_attributes", p);
    EXPECT_NE(e.find("mesh 0 primitive 0 has no attributes"), npos) << e;
    Asset n = grid_asset(2, 2, 2, "h_negative.bin");
    replace_once(n, "\"attributes\":{\"POSITION\":0}", "\"attributes\":{\"POSITION\":0,\"NORMAL\":-1}");
    e = error_of("h_negative", n);
    EXPECT_NE(e.find("mesh 0 primitive 0 attributes NORMAL is -1, not an index"), npos) << e;
}

// Nesting is limited before tinygltf (which parses extras recursively) sees it.
TEST(Gltf, JsonNestedTooDeeplyIsAnError) {
    Asset a = grid_asset(2, 2, 2, "h_nested.bin");
    replace_once(a, "\"nodes\":[{\"mesh\":0}]", "\"nodes\":[{\"mesh\":0,\"extras\":" + std::string(100000, '[') + std::string(100000, ']') + "}]");
    const std::string e = error_of("h_nested", a);
    EXPECT_NE(e.find("JSON nested deeper than 128 levels"), npos) << e;
}

// Legal files tinygltf or the importer refused: integers written as 1.0,
// an indices accessor without a bufferView (zeros), a vertex count that
// leaves an incomplete triangle (ignored, with a warning).
TEST(Gltf, LegalFilesThatWereRefusedImport) {
    Asset a = grid_asset(2, 2, 2, "h_legal.bin");
    replace_once(a, "\"count\":9,", "\"count\":9.0,");
    replace_once(a, "\"nodes\":[{\"mesh\":0}]", "\"nodes\":[{\"mesh\":0e0}]");
    Result<GltfMesh> m = load_gltf(write_gltf("h_legal", a));
    ASSERT_TRUE(m) << m.error().message;
    EXPECT_EQ(m.value().mesh.indices.size(), 24u);
    Asset z = grid_asset(2, 2, 2, "h_legal_zero.bin");
    replace_once(z, "{\"bufferView\":1,\"componentType\":5123", "{\"componentType\":5123");
    Result<GltfMesh> mz = load_gltf(write_gltf("h_legal_zero", z));
    ASSERT_TRUE(mz) << mz.error().message;
    EXPECT_EQ(mz.value().mesh.indices, std::vector<std::uint32_t>(24, 0u));
    Asset r = grid_asset(2, 2, 0, "h_legal_rest.bin");
    replace_once(r, "\"count\":24,\"type\":\"VEC3\"", "\"count\":23,\"type\":\"VEC3\"");
    Result<GltfMesh> mr = load_gltf(write_gltf("h_legal_rest", r));
    ASSERT_TRUE(mr) << mr.error().message;
    EXPECT_EQ(mr.value().mesh.indices.size(), 21u);
    ASSERT_EQ(mr.value().warnings.size(), 1u);
    EXPECT_NE(mr.value().warnings[0].find("23 vertices without indices is not a multiple of 3; the last 2 are ignored"), npos);
}

TEST(Gltf, PrimitiveRestartIndicesAndUnsupportedRequiredExtensionsAreRefused) {
    Asset a = grid_asset(2, 2, 1, "h_restart.bin");
    a.bin[9 * 12 + 4] = 255;
    std::string e = error_of("h_restart", a);
    EXPECT_NE(e.find("indices accessor 1 index 4 = 255 is the primitive restart value"), npos) << e;
    Asset d = grid_asset(2, 2, 2, "h_draco.bin");
    replace_once(d, "\"asset\":{\"version\":\"2.0\"},", "\"asset\":{\"version\":\"2.0\"},\"extensionsRequired\":[\"KHR_draco_mesh_compression\"],");
    e = error_of("h_draco", d);
    EXPECT_NE(e.find("requires the extension KHR_draco_mesh_compression"), npos) << e;
}

// Skeletons and animations (docs/gltf.md#skeleton, docs/gltf.md#animations):
// everything posing reads is checked when the file loads, so posing never
// meets a bad index, a bad count or a non-finite value.
namespace {

// A one-joint rig (node 1) with one translation channel of these keys.
Rig translation_rig(const std::vector<float>& times, const std::vector<float>& values, const char* interpolation = "LINEAR") {
    Rig rig;
    rig.nodes = {R"({"name":"bone"})"};
    rig.animate(1, "translation", times, values, "VEC3", interpolation);
    return rig;
}

std::string rig_error(const std::string& name, const Rig& rig) { return error_of(name, rig.asset(name + ".bin")); }

} // namespace

TEST(Gltf, JointIndicesPastTheSkinsJointsAreErrors) {
    Rig rig(glm::uvec4(0, 3, 0, 0));
    rig.nodes = {R"({"name":"bone"})"};
    const std::string e = rig_error("h_joint_index", rig);
    EXPECT_NE(e.find("mesh 'quad' primitive 0 JOINTS_0: accessor 1 element 0 joint 1 = 3 is out of range (skin 0 has 1 joints)"), npos) << e;
}

TEST(Gltf, ACycleAmongSkeletonNodesIsAnError) {
    Rig rig;
    rig.nodes = {R"({"name":"a","children":[2]})", R"({"name":"b","children":[1]})"};
    rig.skin = R"({"joints":[1,2]})";
    const std::string e = rig_error("h_joint_cycle", rig);
    EXPECT_NE(e.find("is part of a cycle"), npos) << e;
}

TEST(Gltf, SamplerOutputCountsThatDisagreeWithTheKeyTimesAreErrors) {
    std::string e = rig_error("h_keys_count", translation_rig({0, 1, 2}, {0, 0, 0, 1, 0, 0}));
    EXPECT_NE(e.find("animation 0 channel 0 sampler 0 output: accessor 5 has 2 elements for 3 key times"), npos) << e;
    e = rig_error("h_keys_cubic", translation_rig({0, 1}, {0, 0, 0, 1, 0, 0}, "CUBICSPLINE"));
    EXPECT_NE(e.find("has 2 elements for 2 key times (CUBICSPLINE needs 3 a key: in-tangent, value, out-tangent)"), npos) << e;
}

TEST(Gltf, KeyTimesThatDoNotStrictlyIncreaseAreErrors) {
    const std::string e = rig_error("h_keys_order", translation_rig({0, 1, 1}, {0, 0, 0, 1, 0, 0, 2, 0, 0}));
    EXPECT_NE(e.find("animation 0 channel 0 sampler 0 input: accessor 4 key time 2 = 1 is not after key time 1 = 1"), npos) << e;
}

TEST(Gltf, NonFiniteKeyTimesValuesAndInverseBindsAreErrors) {
    const float inf = INFINITY;
    std::string e = rig_error("h_keys_nan", translation_rig({0, std::nanf("")}, {0, 0, 0, 1, 0, 0}));
    EXPECT_NE(e.find("input: accessor 4 key time 1 is not finite"), npos) << e;
    e = rig_error("h_values_inf", translation_rig({0, 1}, {0, 0, 0, inf, 0, 0}));
    EXPECT_NE(e.find("output: accessor 5 element 1 is not finite"), npos) << e;
    Rig rig;
    rig.nodes = {R"({"name":"bone"})"};
    const int ibm = rig.add({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, inf, 0, 0, 1}, 1, "MAT4");
    rig.skin = "{\"joints\":[1],\"inverseBindMatrices\":" + std::to_string(ibm) + "}";
    e = rig_error("h_ibm_inf", rig);
    EXPECT_NE(e.find("skin 0 inverseBindMatrices: accessor 4 matrix 0 is not finite"), npos) << e;
}

TEST(Gltf, SamplerAccessorsOfTheWrongTypeAreErrors) {
    Rig input;
    input.nodes = {R"({"name":"bone"})"};
    input.animate(1, "translation", {0, 1, 2, 3}, {0, 0, 0, 1, 0, 0}, "VEC3");
    Asset a = input.asset("h_type_input.bin");
    replace_once(a, "\"count\":4,\"type\":\"SCALAR\"", "\"count\":2,\"type\":\"VEC2\"");
    std::string e = error_of("h_type_input", a);
    EXPECT_NE(e.find("sampler 0 input: accessor 4 is not SCALAR"), npos) << e;
    Rig rotation;
    rotation.nodes = {R"({"name":"bone"})"};
    rotation.animate(1, "rotation", {0, 1}, {0, 0, 0, 1, 0, 0}, "VEC3");
    e = rig_error("h_type_rotation", rotation);
    EXPECT_NE(e.find("sampler 0 output: accessor 5 is not VEC4"), npos) << e;
    Asset b = translation_rig({0, 1}, {0, 0, 0, 1, 0, 0}).asset("h_type_component.bin");
    replace_once(b, "{\"componentType\":5126,\"count\":2,\"type\":\"VEC3\"", "{\"componentType\":5121,\"count\":2,\"type\":\"VEC3\"");
    e = error_of("h_type_component", b);
    EXPECT_NE(e.find("output: accessor 5 is unsigned byte, but translation must be float"), npos) << e;
}

TEST(Gltf, ChannelsNamingMissingSamplersNodesOrPathsAreErrors) {
    Asset a = translation_rig({0, 1}, {0, 0, 0, 1, 0, 0}).asset("h_channel_sampler.bin");
    replace_once(a, "\"sampler\":0", "\"sampler\":3");
    std::string e = error_of("h_channel_sampler", a);
    EXPECT_NE(e.find("animation 0 channel 0: sampler 3 does not exist (the animation has 1)"), npos) << e;
    Asset b = translation_rig({0, 1}, {0, 0, 0, 1, 0, 0}).asset("h_channel_node.bin");
    replace_once(b, "\"node\":1,", "\"node\":9,");
    e = error_of("h_channel_node", b);
    EXPECT_NE(e.find("animation 0 channel 0: target node 9 does not exist"), npos) << e;
    Asset c = translation_rig({0, 1}, {0, 0, 0, 1, 0, 0}).asset("h_channel_path.bin");
    replace_once(c, "\"path\":\"translation\"", "\"path\":\"colour\"");
    e = error_of("h_channel_path", c);
    EXPECT_NE(e.find("target path 'colour' is not translation, rotation, scale or weights"), npos) << e;
    Asset d = translation_rig({0, 1}, {0, 0, 0, 1, 0, 0}).asset("h_channel_negative.bin");
    replace_once(d, "\"sampler\":0", "\"sampler\":-1");
    e = error_of("h_channel_negative", d);
    EXPECT_NE(e.find("animation 0 channel 0 sampler is -1, not an index"), npos) << e;
}

TEST(Gltf, TwoChannelsOnOneNodeAndPathAreAnError) {
    Asset a = translation_rig({0, 1}, {0, 0, 0, 1, 0, 0}).asset("h_channel_twice.bin");
    replace_once(a, "\"channels\":[{\"sampler\":0,\"target\":{\"node\":1,\"path\":\"translation\"}}]",
                 "\"channels\":[{\"sampler\":0,\"target\":{\"node\":1,\"path\":\"translation\"}},"
                 "{\"sampler\":0,\"target\":{\"node\":1,\"path\":\"translation\"}}]");
    const std::string e = error_of("h_channel_twice", a);
    EXPECT_NE(e.find("animation 0 channel 1 targets node 1 translation again"), npos) << e;
}

TEST(Gltf, AnimatingANodeGivenByAMatrixIsAnError) {
    Rig rig = translation_rig({0, 1}, {0, 0, 0, 1, 0, 0});
    rig.nodes = {R"({"name":"bone","matrix":[1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1]})"};
    const std::string e = rig_error("h_channel_matrix", rig);
    EXPECT_NE(e.find("target node 1 has a matrix, and glTF forbids animating a node given by a matrix"), npos) << e;
}

TEST(Gltf, UnknownInterpolationsAndZeroQuaternionsAreErrors) {
    std::string e = rig_error("h_interpolation", translation_rig({0, 1}, {0, 0, 0, 1, 0, 0}, "BEZIER"));
    EXPECT_NE(e.find("animation 0 channel 0 sampler 0 interpolation 'BEZIER' is not LINEAR, STEP or CUBICSPLINE"), npos) << e;
    Rig rig;
    rig.nodes = {R"({"name":"bone"})"};
    rig.animate(1, "rotation", {0, 1}, {0, 0, 0, 1, 0, 0, 0, 0}, "VEC4");
    e = rig_error("h_zero_quaternion", rig);
    EXPECT_NE(e.find("output: accessor 5 element 1 is a zero quaternion, not a rotation"), npos) << e;
}

TEST(Gltf, ASingularSkinnedMeshTransformIsAnError) {
    Rig rig;
    rig.nodes = {R"({"name":"bone"})"};
    rig.mesh_node = R"({"mesh":0,"skin":0,"scale":[0,0,0]})";
    const std::string e = rig_error("h_singular", rig);
    EXPECT_NE(e.find("node 0 (skinned by skin 0) has a singular world transform"), npos) << e;
}
