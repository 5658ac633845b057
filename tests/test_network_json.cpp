#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <gregfold/network_json.h>

#include "test_util.h"

using namespace gregfold;

namespace {

PatchNetwork sample_network() {
    std::mt19937 rng(60);
    PatchNetwork net;
    net.patches = {test::random_patch(rng, 0.0f), test::random_patch(rng, 3.0f)};
    for (int j = 0; j < 4; ++j) net.patches[1].at(0, j) = net.patches[0].at(3, j);
    net.patches[1].points[7] = glm::vec3(0.1f, -1e-30f, 3.4e38f); // awkward but finite floats
    net.edges = {{0, Edge::u1, 1, Edge::u0, false}, {1, Edge::v1, 0, Edge::v0, true}};
    return net;
}

std::filesystem::path temp_file(const std::string& name) {
    return std::filesystem::temp_directory_path() / ("gregfold_test_" + name);
}

Error parse_fails(const std::string& text) {
    Result<PatchNetwork> r = from_json(text, "bad.json");
    EXPECT_FALSE(r) << text;
    return r ? Error{} : r.error();
}

std::string twenty_points(const std::string& point = "[0,0,0]") {
    std::string s = "[";
    for (int k = 0; k < 20; ++k) s += (k ? "," : "") + point;
    return s + "]";
}

} // namespace

TEST(NetworkJson, RoundTripIsExact) {
    const PatchNetwork net = sample_network();
    Result<PatchNetwork> back = from_json(to_json(net));
    ASSERT_TRUE(back) << back.error().message;
    ASSERT_EQ(back.value().patches.size(), 2u);
    for (std::size_t p = 0; p < 2; ++p) EXPECT_EQ(back.value().patches[p].points, net.patches[p].points);
    ASSERT_EQ(back.value().edges.size(), 2u);
    const SharedEdge& e = back.value().edges[1];
    EXPECT_EQ(e.a, 1u);
    EXPECT_EQ(e.ea, Edge::v1);
    EXPECT_EQ(e.b, 0u);
    EXPECT_EQ(e.eb, Edge::v0);
    EXPECT_TRUE(e.reversed);
}

TEST(NetworkJson, WritesTheDocumentedFormat) {
    const std::string text = to_json(sample_network());
    EXPECT_NE(text.find("\"patches\": ["), std::string::npos);
    EXPECT_NE(text.find("{\"a\": 0, \"ea\": \"u1\", \"b\": 1, \"eb\": \"u0\", \"reversed\": false}"), std::string::npos);
    EXPECT_NE(text.find("0.1,"), std::string::npos) << "shortest float text";
}

TEST(NetworkJson, ReadsHandWrittenFilesWithOptionalFields) {
    const std::string text = "{\"patches\": [" + twenty_points("[1, 2.5, -3e2]") + ", " + twenty_points() +
                             "], \"edges\": [{\"a\": 0, \"ea\": \"u1\", \"b\": 1, \"eb\": \"u0\"}], \"drive\": 0.5}";
    Result<PatchNetwork> r = from_json(text);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(r.value().patches[0].points[19], glm::vec3(1.0f, 2.5f, -300.0f));
    EXPECT_FALSE(r.value().edges[0].reversed);
    EXPECT_TRUE(from_json("{\"patches\": []}"));
}

TEST(NetworkJson, SaveAndLoadAFile) {
    const std::filesystem::path path = temp_file("roundtrip.json");
    ASSERT_TRUE(save_json(sample_network(), path));
    Result<PatchNetwork> r = load_json(path);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(r.value().patches[1].points, sample_network().patches[1].points);
    std::filesystem::remove(path);
}

TEST(NetworkJson, MissingFileAndUnwritablePathAreIoErrors) {
    Result<PatchNetwork> r = load_json(temp_file("does_not_exist.json"));
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::io);
    EXPECT_NE(r.error().message.find("does_not_exist.json"), std::string::npos);
    EXPECT_EQ(save_json(sample_network(), "/nonexistent_dir/x.json").error().code, ErrorCode::io);
}

TEST(NetworkJson, TruncatedFileIsAParseErrorNamingTheFile) {
    const std::string text = to_json(sample_network());
    const std::filesystem::path path = temp_file("truncated.json");
    for (std::size_t cut : {std::size_t(0), std::size_t(1), text.size() / 3, text.size() - 3}) {
        std::ofstream(path, std::ios::binary).write(text.data(), std::streamsize(cut));
        Result<PatchNetwork> r = load_json(path);
        ASSERT_FALSE(r) << cut;
        EXPECT_EQ(r.error().code, ErrorCode::parse);
        EXPECT_NE(r.error().message.find("truncated.json"), std::string::npos);
    }
    std::filesystem::remove(path);
}

TEST(NetworkJson, EveryTruncationOfAValidDocumentFailsCleanly) {
    const std::string text = to_json(sample_network());
    std::size_t accepted = 0;
    for (std::size_t cut = 0; cut < text.size(); ++cut) accepted += from_json(text.substr(0, cut)) ? 1 : 0;
    // Only a cut inside the trailing whitespace can still be a whole document.
    EXPECT_LE(accepted, 1u);
}

TEST(NetworkJson, StructuralErrorsNameTheElement) {
    EXPECT_NE(parse_fails("[1, 2]").message.find("expected an object"), std::string::npos);
    EXPECT_NE(parse_fails("{\"edges\": []}").message.find("\"patches\""), std::string::npos);
    EXPECT_NE(parse_fails("{\"patches\": [[[0,0,0]]]}").message.find("patches[0]"), std::string::npos);
    const std::string p2 = "{\"patches\": [" + twenty_points() + ", ";
    EXPECT_NE(parse_fails(p2 + twenty_points("[0,0]") + "]}").message.find("patches[1][0]"), std::string::npos);
    EXPECT_NE(parse_fails(p2 + twenty_points("[0,\"x\",0]") + "]}").message.find("coordinate 1"), std::string::npos);
    EXPECT_NE(parse_fails(p2 + twenty_points("[0,0,1e39]") + "]}").message.find("not a finite float"), std::string::npos);
}

TEST(NetworkJson, EdgeErrorsNameTheEdge) {
    const std::string base = "{\"patches\": [" + twenty_points() + ", " + twenty_points() + "], \"edges\": [";
    auto edge = [&](const std::string& e) { return parse_fails(base + e + "]}").message; };
    EXPECT_NE(edge("{\"a\": 0, \"ea\": \"u1\", \"b\": 2, \"eb\": \"u0\"}").find("out of range"), std::string::npos);
    EXPECT_NE(edge("{\"a\": -1, \"ea\": \"u1\", \"b\": 1, \"eb\": \"u0\"}").find("\"a\""), std::string::npos);
    EXPECT_NE(edge("{\"a\": 0, \"ea\": \"u2\", \"b\": 1, \"eb\": \"u0\"}").find("\"ea\""), std::string::npos);
    EXPECT_NE(edge("{\"a\": 0, \"ea\": \"u1\", \"b\": 1}").find("\"eb\""), std::string::npos);
    EXPECT_NE(edge("{\"a\": 0, \"ea\": \"u1\", \"b\": 1, \"eb\": \"u0\", \"reversed\": 1}").find("reversed"),
              std::string::npos);
    EXPECT_NE(edge("{\"a\": 0, \"ea\": \"u1\", \"b\": 1, \"eb\": \"u0\"}, 7").find("edges[1]"), std::string::npos);
    EXPECT_NE(parse_fails("{\"patches\": [], \"edges\": 3}").message.find("\"edges\""), std::string::npos);
}

TEST(NetworkJson, InvalidJsonIsAParseError) {
    const Error e = parse_fails("{\"patches\": [,]}");
    EXPECT_EQ(e.code, ErrorCode::parse);
    EXPECT_NE(e.message.find("bad.json: invalid JSON"), std::string::npos);
    parse_fails("");
    parse_fails(std::string("{\"patches\": \0]}", 15));
}

// The streaming reader gives what a parse tree checked afterwards gave
// (docs/network-json.md#validation); tests/fuzz/ compares the two on every input.

TEST(NetworkJson, EdgesMayComeBeforePatches) {
    const std::string text = "{\"edges\": [{\"a\": 1, \"ea\": \"u0\", \"b\": 0, \"eb\": \"u1\", \"reversed\": true}], \"patches\": [" +
                             twenty_points() + ", " + twenty_points("[1,2,3]") + "]}";
    Result<PatchNetwork> r = from_json(text);
    ASSERT_TRUE(r) << r.error().message;
    ASSERT_EQ(r.value().edges.size(), 1u);
    EXPECT_EQ(r.value().edges[0].a, 1u);
    EXPECT_TRUE(r.value().edges[0].reversed);
    const std::string out_of_range = "{\"edges\": [{\"a\": 2, \"ea\": \"u0\", \"b\": 0, \"eb\": \"u1\"}], \"patches\": [" +
                                     twenty_points() + ", " + twenty_points() + "]}";
    EXPECT_NE(parse_fails(out_of_range).message.find("edges[0]: \"a\" = 2 is out of range (2 patches)"), std::string::npos);
}

TEST(NetworkJson, ARepeatedKeyTakesItsLastValueEvenAfterABadOne) {
    const std::string text = "{\"patches\": 7, \"edges\": [1], \"patches\": [[[0,0]]], \"patches\": [" + twenty_points() +
                             "], \"edges\": [{\"a\": 0, \"a\": \"x\", \"ea\": \"u0\", \"b\": 0, \"eb\": \"u1\", \"a\": 0, \"reversed\": 2, "
                             "\"reversed\": false}]}";
    Result<PatchNetwork> r = from_json(text);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(r.value().patches.size(), 1u);
    EXPECT_EQ(r.value().edges.size(), 1u);
    EXPECT_NE(parse_fails("{\"patches\": [" + twenty_points() + "], \"patches\": {}}").message.find("expected \"patches\""),
              std::string::npos);
}

TEST(NetworkJson, UnknownMembersOfAnyDepthAreSkipped) {
    const std::string deep = std::string(100000, '[') + "{\"patches\": 1}" + std::string(100000, ']');
    const std::string text = "{\"drive\": " + deep + ", \"patches\": [" + twenty_points("[1,2,3]") +
                             "], \"edges\": [], \"x\": {\"patches\": null, \"edges\": 3}}";
    Result<PatchNetwork> r = from_json(text);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(r.value().patches[0].points[4], glm::vec3(1, 2, 3));
}

TEST(NetworkJson, ASyntaxErrorAnywhereIsReportedBeforeAFormatError) {
    const Error e = parse_fails("{\"patches\": [[1]], \"edges\": [3], }");
    EXPECT_NE(e.message.find("bad.json: invalid JSON"), std::string::npos) << e.message;
    EXPECT_NE(parse_fails("[1, 2] 3").message.find("invalid JSON"), std::string::npos);
    EXPECT_NE(parse_fails("{\"patches\": [1e400]}").message.find("invalid JSON"), std::string::npos) << "number overflow";
}

TEST(NetworkJson, TheFirstProblemInTheDocumentedOrderIsTheOneReported) {
    const std::string p2 = "{\"patches\": [" + twenty_points() + ", ";
    // A patch's length before its points, a point's length before its coordinates.
    EXPECT_NE(parse_fails(p2 + "[[0,\"x\"], [0]]]}").message.find("patches[1]: expected an array of 20 points"),
              std::string::npos);
    std::string twenty_one = twenty_points("\"x\"");
    twenty_one.insert(1, "[0,0,0],");
    EXPECT_NE(parse_fails(p2 + twenty_one + "]}").message.find("patches[1]: expected an array of 20 points"), std::string::npos);
    EXPECT_NE(parse_fails(p2 + twenty_points("[\"x\",0,0,0]") + "]}").message.find("patches[1][0]: expected [x, y, z]"),
              std::string::npos);
    EXPECT_NE(parse_fails(p2 + twenty_points("[0,1e39,\"x\"]") + "]}").message.find("coordinate 1 is not a finite float"),
              std::string::npos);
    // An earlier edge's range before a later edge's types; within an edge, "a" before "b" before the names.
    const std::string base = "{\"patches\": [" + twenty_points() + "], \"edges\": [";
    EXPECT_NE(parse_fails(base + "{\"a\": 0, \"ea\": \"u0\", \"b\": 1, \"eb\": \"u1\"}, 5]}").message.find("edges[0]: \"b\" = 1"),
              std::string::npos);
    EXPECT_NE(parse_fails(base + "{\"a\": 3, \"b\": -1}]}").message.find("edges[0]: \"a\" = 3 is out of range"), std::string::npos);
    EXPECT_NE(parse_fails(base + "{\"ea\": \"x\", \"b\": -1, \"a\": 0}]}").message.find("edges[0]: \"b\" must be"),
              std::string::npos);
    EXPECT_NE(parse_fails(base + "{\"a\": 0, \"b\": 0, \"eb\": 1, \"ea\": \"u0\", \"reversed\": 0}]}").message.find("\"eb\" must be"),
              std::string::npos);
}

TEST(NetworkJson, LoadJsonStreamsTheFileWithFromJsonsResults) {
    const std::filesystem::path path = temp_file("streamed.json");
    const std::string good = to_json(sample_network());
    for (const std::string& text : {good, good.substr(0, good.size() / 2), std::string("{\"patches\": [[1]]}")}) {
        std::ofstream(path, std::ios::binary).write(text.data(), std::streamsize(text.size()));
        Result<PatchNetwork> loaded = load_json(path);
        Result<PatchNetwork> parsed = from_json(text, path.string());
        ASSERT_EQ(bool(loaded), bool(parsed));
        if (loaded) {
            EXPECT_EQ(loaded.value().patches.size(), parsed.value().patches.size());
        } else {
            EXPECT_EQ(loaded.error().message, parsed.error().message);
        }
    }
    std::filesystem::remove(path);
}
