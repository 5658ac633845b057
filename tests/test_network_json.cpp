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
