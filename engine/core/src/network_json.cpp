#include "gregfold/network_json.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <system_error>
#include <vector>

#include <nlohmann/json.hpp>

namespace gregfold {
namespace {

// Written with float as the number type, so numbers print as the shortest
// text that reads back as the same float.
using FloatJson = nlohmann::basic_json<std::map, std::vector, std::string, bool, std::int64_t, std::uint64_t, float>;
using Json = nlohmann::json;

constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t(1) << 30;

Error format_error(std::string_view source, const std::string& where, const std::string& what) {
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

std::string indexed(const char* name, std::size_t i) { return std::string(name) + "[" + std::to_string(i) + "]"; }

// One JSON value as the reader is told of it: its kind and, for a scalar,
// what it holds. A container's contents follow as further events.
struct Value {
    enum Kind { null, boolean, integer, unsigned_integer, floating, string, object, array };
    Kind kind = null;
    double number = 0.0;          // integer, unsigned_integer, floating
    std::uint64_t unsigned_value = 0; // unsigned_integer
    bool flag = false;            // boolean
    const std::string* text = nullptr; // string

    bool is_number() const { return kind == integer || kind == unsigned_integer || kind == floating; }
    bool opens() const { return kind == object || kind == array; }
};

// An element of "edges" as read; the last of a repeated member counts, as
// in a JSON object.
struct EdgeFields {
    enum State : std::uint8_t { missing, invalid, valid };
    bool object = true; // false: the element is not an object
    std::array<std::uint64_t, 2> index{}; // "a", "b"
    std::array<State, 2> index_state{missing, missing};
    std::array<Edge, 2> edge{}; // "ea", "eb"
    std::array<State, 2> edge_state{missing, missing};
    bool reversed = false;
    State reversed_state = missing; // missing means false
};

// An edge whose members all have the right types; its indices are checked
// against the number of patches once the whole document is read.
struct RawEdge {
    std::uint64_t a = 0, b = 0;
    Edge ea{}, eb{};
    bool reversed = false;
};

// The first problem of an element, kept until it is known to count.
struct Problem {
    std::string where, what;
    bool empty() const { return what.empty(); }
};

// The checks of one edge, in the order the format lists them (docs/network-json.md#validation):
// "a" then "b" (type, then range), "ea", "eb", "reversed".
std::optional<std::string> edge_problem(const EdgeFields& f, std::size_t patches) {
    if (!f.object) return "expected an object";
    for (std::size_t i = 0; i < 2; ++i) {
        const std::string key = i == 0 ? "\"a\"" : "\"b\"";
        if (f.index_state[i] != EdgeFields::valid) return key + " must be a non-negative integer";
        if (f.index[i] >= patches) {
            return key + " = " + std::to_string(f.index[i]) + " is out of range (" + std::to_string(patches) + " patches)";
        }
    }
    for (std::size_t i = 0; i < 2; ++i) {
        if (f.edge_state[i] != EdgeFields::valid) {
            return std::string(i == 0 ? "\"ea\"" : "\"eb\"") + " must be one of u0, u1, v0, v1";
        }
    }
    if (f.reversed_state == EdgeFields::invalid) return "\"reversed\" must be true or false";
    return std::nullopt;
}

bool types_valid(const EdgeFields& f) {
    return f.object && f.index_state[0] == EdgeFields::valid && f.index_state[1] == EdgeFields::valid &&
           f.edge_state[0] == EdgeFields::valid && f.edge_state[1] == EdgeFields::valid &&
           f.reversed_state != EdgeFields::invalid;
}

EdgeFields fields_of(const RawEdge& e) {
    EdgeFields f;
    f.index = {e.a, e.b};
    f.index_state = {EdgeFields::valid, EdgeFields::valid};
    f.edge = {e.ea, e.eb};
    f.edge_state = {EdgeFields::valid, EdgeFields::valid};
    f.reversed = e.reversed;
    return f;
}

// nlohmann::json's SAX handler for the format: it fills the patches and
// edges as the parser reports them, with no parse tree
// (docs/network-json.md#limits). Whatever it does not need (unknown members,
// the rest of an element already found wrong) it skips by counting depth.
// It gives the result a parse tree would: a syntax error anywhere wins, a
// repeated key's last value counts, and the first problem in the
// documented order of checks is the one reported, so every problem is only
// recorded while parsing and judged by finish().
class NetworkReader {
public:
    explicit NetworkReader(std::string_view source) : source_(source) {}

    bool null() { return value(Value{}); }
    bool boolean(bool b) {
        Value v{Value::boolean};
        v.flag = b;
        return value(v);
    }
    bool number_integer(std::int64_t x) {
        Value v{Value::integer};
        v.number = double(x);
        return value(v);
    }
    bool number_unsigned(std::uint64_t x) {
        Value v{Value::unsigned_integer};
        v.number = double(x);
        v.unsigned_value = x;
        return value(v);
    }
    bool number_float(double x, const std::string& /*text*/) {
        Value v{Value::floating};
        v.number = x;
        return value(v);
    }
    bool string(std::string& s) {
        Value v{Value::string};
        v.text = &s;
        return value(v);
    }
    bool binary(Json::binary_t& /*bytes*/) { return value(Value{}); } // never in JSON text
    bool start_object(std::size_t /*elements*/) { return value(Value{Value::object}); }
    bool start_array(std::size_t /*elements*/) { return value(Value{Value::array}); }
    bool key(std::string& name);
    bool end_object() { return end(); }
    bool end_array() { return end(); }
    bool parse_error(std::size_t /*position*/, const std::string& /*token*/, const nlohmann::detail::exception& e) {
        syntax_error_ = e.what();
        return false;
    }

    // The network, or the error a parse tree's checks would give.
    Result<PatchNetwork> finish(bool parsed);

private:
    enum class Frame : std::uint8_t { top, patches, patch, point, edges, edge };
    enum class Member : std::uint8_t { other, patches, edges, a, b, ea, eb, reversed };

    bool value(const Value& v);
    bool end();
    void skip(const Value& v) { skip_depth_ = v.opens() ? 1 : 0; }
    void open(Frame f) { frames_[depth_++] = f; }
    void top_member(const Value& v);
    void patch_element(const Value& v);
    void point_element(const Value& v);
    void coordinate(const Value& v);
    void end_point();
    void end_patch();
    void edge_element(const Value& v);
    void edge_member(const Value& v);
    void end_edge();
    Result<PatchNetwork> finish_edges();

    std::string_view source_;
    std::string syntax_error_;
    std::array<Frame, 4> frames_{}; // the containers being read: top, patches, patch, point at most
    std::size_t depth_ = 0;
    std::size_t skip_depth_ = 0; // > 0: inside a value being skipped
    Member member_ = Member::other; // the member whose value comes next

    bool root_seen_ = false, root_object_ = false;
    // "patches" (its last occurrence)
    bool patches_seen_ = false, patches_array_ = false;
    std::size_t patch_index_ = 0, points_ = 0, coords_ = 0;
    Patch patch_{};
    Problem patches_problem_, point_problem_;
    std::string coord_problem_;
    PatchNetwork network_;
    // "edges" (its last occurrence)
    bool edges_seen_ = false, edges_array_ = false;
    std::size_t edge_index_ = 0;
    EdgeFields fields_;
    std::vector<RawEdge> raw_edges_;       // the elements before the first one with a wrong type
    std::optional<std::size_t> bad_edge_;  // that element
    EdgeFields bad_fields_;
};

bool NetworkReader::value(const Value& v) {
    if (skip_depth_ > 0) {
        if (v.opens()) ++skip_depth_;
        return true;
    }
    if (depth_ == 0) {
        root_seen_ = true;
        root_object_ = v.kind == Value::object;
        if (root_object_) open(Frame::top);
        else skip(v);
        return true;
    }
    switch (frames_[depth_ - 1]) {
    case Frame::top: top_member(v); break;
    case Frame::patches: patch_element(v); break;
    case Frame::patch: point_element(v); break;
    case Frame::point: coordinate(v); break;
    case Frame::edges: edge_element(v); break;
    case Frame::edge: edge_member(v); break;
    }
    return true;
}

bool NetworkReader::key(std::string& name) {
    if (skip_depth_ > 0) return true;
    if (frames_[depth_ - 1] == Frame::top) {
        member_ = name == "patches" ? Member::patches : name == "edges" ? Member::edges : Member::other;
    } else {
        member_ = name == "a"          ? Member::a
                  : name == "b"        ? Member::b
                  : name == "ea"       ? Member::ea
                  : name == "eb"       ? Member::eb
                  : name == "reversed" ? Member::reversed
                                       : Member::other;
    }
    return true;
}

bool NetworkReader::end() {
    if (skip_depth_ > 0) {
        --skip_depth_;
        return true;
    }
    switch (frames_[--depth_]) {
    case Frame::point: end_point(); break;
    case Frame::patch: end_patch(); break;
    case Frame::edge: end_edge(); break;
    case Frame::top:
    case Frame::patches:
    case Frame::edges: break;
    }
    return true;
}

// A top-level member: a repeated "patches" or "edges" replaces the earlier one.
void NetworkReader::top_member(const Value& v) {
    const bool array = v.kind == Value::array;
    if (member_ == Member::patches) {
        patches_seen_ = true;
        patches_array_ = array;
        patch_index_ = 0;
        patches_problem_ = {};
        network_.patches = {};
    } else if (member_ == Member::edges) {
        edges_seen_ = true;
        edges_array_ = array;
        edge_index_ = 0;
        raw_edges_ = {};
        bad_edge_.reset();
    }
    if (member_ != Member::other && array) open(member_ == Member::patches ? Frame::patches : Frame::edges);
    else skip(v);
}

void NetworkReader::patch_element(const Value& v) {
    const std::size_t p = patch_index_++;
    if (!patches_problem_.empty() || v.kind != Value::array) {
        if (patches_problem_.empty()) {
            patches_problem_ = {indexed("patches", p), "expected an array of 20 points"};
            network_.patches = {};
        }
        skip(v);
        return;
    }
    points_ = 0;
    point_problem_ = {};
    open(Frame::patch);
}

void NetworkReader::point_element(const Value& v) {
    const std::size_t k = points_++;
    if (k >= std::size_t(kPatchPoints) || !point_problem_.empty() || v.kind != Value::array) {
        if (k < std::size_t(kPatchPoints) && point_problem_.empty()) point_problem_ = {indexed("", k), "expected [x, y, z]"};
        skip(v);
        return;
    }
    coords_ = 0;
    coord_problem_.clear();
    open(Frame::point);
}

void NetworkReader::coordinate(const Value& v) {
    const std::size_t c = coords_++;
    if (c >= 3 || !coord_problem_.empty()) {
        skip(v);
        return;
    }
    if (!v.is_number()) {
        coord_problem_ = "coordinate " + std::to_string(c) + " is not a number";
        skip(v);
    } else if (!(std::abs(v.number) <= double(std::numeric_limits<float>::max()))) {
        coord_problem_ = "coordinate " + std::to_string(c) + " is not a finite float";
    } else {
        patch_.points[points_ - 1][int(c)] = float(v.number);
    }
}

void NetworkReader::end_point() {
    if (coords_ != 3) point_problem_ = {indexed("", points_ - 1), "expected [x, y, z]"};
    else if (!coord_problem_.empty()) point_problem_ = {indexed("", points_ - 1), coord_problem_};
}

void NetworkReader::end_patch() {
    const std::string where = indexed("patches", patch_index_ - 1);
    if (points_ != std::size_t(kPatchPoints)) patches_problem_ = {where, "expected an array of 20 points"};
    else if (!point_problem_.empty()) patches_problem_ = {where + point_problem_.where, point_problem_.what};
    if (patches_problem_.empty()) network_.patches.push_back(patch_);
    else network_.patches = {};
}

void NetworkReader::edge_element(const Value& v) {
    const std::size_t i = edge_index_++;
    if (bad_edge_) {
        skip(v);
        return;
    }
    fields_ = EdgeFields{};
    if (v.kind == Value::object) {
        open(Frame::edge);
        return;
    }
    fields_.object = false;
    bad_edge_ = i;
    bad_fields_ = fields_;
    skip(v);
}

void NetworkReader::edge_member(const Value& v) {
    const auto state = [](bool ok) { return ok ? EdgeFields::valid : EdgeFields::invalid; };
    switch (member_) {
    case Member::a:
    case Member::b: {
        const std::size_t i = member_ == Member::a ? 0 : 1;
        fields_.index_state[i] = state(v.kind == Value::unsigned_integer);
        fields_.index[i] = v.unsigned_value;
        break;
    }
    case Member::ea:
    case Member::eb: {
        const std::size_t i = member_ == Member::ea ? 0 : 1;
        fields_.edge_state[i] = state(v.kind == Value::string && edge_from_name(*v.text, fields_.edge[i]));
        break;
    }
    case Member::reversed:
        fields_.reversed_state = state(v.kind == Value::boolean);
        fields_.reversed = v.flag;
        break;
    case Member::other:
    case Member::patches:
    case Member::edges: break;
    }
    skip(v);
}

void NetworkReader::end_edge() {
    if (types_valid(fields_)) {
        raw_edges_.push_back({fields_.index[0], fields_.index[1], fields_.edge[0], fields_.edge[1], fields_.reversed});
    } else {
        bad_edge_ = edge_index_ - 1;
        bad_fields_ = fields_;
    }
}

Result<PatchNetwork> NetworkReader::finish(bool parsed) {
    if (!parsed || !root_seen_) {
        return Error{ErrorCode::parse, std::string(source_) + ": invalid JSON: " + syntax_error_};
    }
    if (!root_object_) return format_error(source_, "top level", "expected an object");
    if (!patches_seen_ || !patches_array_) return format_error(source_, "top level", "expected \"patches\": an array");
    if (!patches_problem_.empty()) return format_error(source_, patches_problem_.where, patches_problem_.what);
    if (!edges_seen_) return std::move(network_); // a network of unconnected patches
    if (!edges_array_) return format_error(source_, "top level", "\"edges\" must be an array");
    return finish_edges();
}

Result<PatchNetwork> NetworkReader::finish_edges() {
    const std::size_t patches = network_.patches.size();
    for (std::size_t i = 0; i < raw_edges_.size(); ++i) {
        if (const auto problem = edge_problem(fields_of(raw_edges_[i]), patches)) {
            return format_error(source_, indexed("edges", i), *problem);
        }
    }
    if (bad_edge_) return format_error(source_, indexed("edges", *bad_edge_), edge_problem(bad_fields_, patches).value());
    network_.edges.reserve(raw_edges_.size());
    for (const RawEdge& e : raw_edges_) {
        network_.edges.push_back({std::uint32_t(e.a), e.ea, std::uint32_t(e.b), e.eb, e.reversed});
    }
    raw_edges_ = {};
    return std::move(network_);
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
    NetworkReader reader(source);
    const bool parsed = Json::sax_parse(text.begin(), text.end(), &reader);
    return reader.finish(parsed);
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
    // Streamed: the text is never held whole (docs/network-json.md#limits).
    const std::string source = path.string();
    NetworkReader reader(source);
    const bool parsed = Json::sax_parse(file, &reader);
    if (file.bad()) return Error{ErrorCode::io, source + ": read failed"};
    return reader.finish(parsed);
}

} // namespace gregfold
