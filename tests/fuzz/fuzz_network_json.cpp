// libFuzzer harness: a patch network JSON document goes through from_json
// and load_json and, when it reads, on into connect_all. Invariants
// (tests/fuzz/README.md):
// - nothing crashes, leaks or trips AddressSanitizer or UBSan;
// - from_json gives exactly what the parse-tree reader it replaced gives
//   (network_json_reference.h): the same network bit for bit, or the same
//   error message;
// - load_json of the same bytes as a file gives the same, its errors naming the file;
// - every error message starts with the source name and says something;
// - a network read has only finite points and survives to_json/from_json bit for bit;
// - connect_all either fails with a message or leaves every point finite.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include <gregfold/network.h>
#include <gregfold/network_json.h>

#include "fuzz_harness.h"
#include "network_json_reference.h"

namespace {

using namespace gregfold;

constexpr std::string_view kSource = "fuzz-input.json";

bool same_network(const PatchNetwork& a, const PatchNetwork& b) {
    if (a.patches.size() != b.patches.size() || a.edges.size() != b.edges.size()) return false;
    for (std::size_t p = 0; p < a.patches.size(); ++p) {
        if (std::memcmp(a.patches[p].points.data(), b.patches[p].points.data(), sizeof(a.patches[p].points)) != 0) return false;
    }
    for (std::size_t i = 0; i < a.edges.size(); ++i) {
        const SharedEdge &x = a.edges[i], &y = b.edges[i];
        if (x.a != y.a || x.ea != y.ea || x.b != y.b || x.eb != y.eb || x.reversed != y.reversed) return false;
    }
    return true;
}

std::string describe(const Result<PatchNetwork>& r) {
    if (!r) return "error: " + r.error().message;
    return "network of " + std::to_string(r.value().patches.size()) + " patches, " +
           std::to_string(r.value().edges.size()) + " edges";
}

// Two readings of the same bytes agree: same network, or same error once
// each message's source name is replaced by the other's.
void check_same(const Result<PatchNetwork>& a, const Result<PatchNetwork>& b, const std::string& b_source,
                const char* what) {
    GREGFOLD_FUZZ_CHECK(bool(a) == bool(b), std::string(what) + ": " + describe(a) + " | " + describe(b));
    if (a) {
        GREGFOLD_FUZZ_CHECK(same_network(a.value(), b.value()), std::string(what) + ": the networks differ");
        return;
    }
    const std::string& m = b.error().message;
    const std::string rebased = m.compare(0, b_source.size(), b_source) == 0
                                    ? std::string(kSource) + m.substr(b_source.size())
                                    : m;
    GREGFOLD_FUZZ_CHECK(a.error().code == b.error().code && a.error().message == rebased,
                        std::string(what) + ":\n  " + a.error().message + "\n  " + m);
}

void check_error(const Error& e) {
    GREGFOLD_FUZZ_CHECK(e.message.compare(0, kSource.size() + 2, std::string(kSource) + ": ") == 0 &&
                            e.message.size() > kSource.size() + 2,
                        "the message does not start with the source name: " + e.message);
}

void check_network(PatchNetwork& net) {
    GREGFOLD_FUZZ_CHECK(fuzz::first_non_finite_patch(net.patches) < 0, "from_json returned a non-finite point");
    const Result<PatchNetwork> again = from_json(to_json(net), kSource);
    GREGFOLD_FUZZ_CHECK(again && same_network(again.value(), net), "to_json/from_json round trip: " + describe(again));
    Result<ConnectReport> connected = connect_all(net);
    if (!connected) {
        GREGFOLD_FUZZ_CHECK(!connected.error().message.empty(), "connect_all failed without a message");
        return;
    }
    GREGFOLD_FUZZ_CHECK(std::isfinite(connected.value().max_vertex_move), "connect_all's max_vertex_move is non-finite");
    const long bad = fuzz::first_non_finite_patch(net.patches);
    GREGFOLD_FUZZ_CHECK(bad < 0, "connect_all made patch " + std::to_string(bad) + " non-finite");
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    Result<PatchNetwork> streamed = from_json(text, kSource);
    check_same(streamed, fuzz::dom_from_json(text, kSource), std::string(kSource), "from_json vs the parse-tree reader");
    const std::filesystem::path path = fuzz::write_input(data, size, std::string(kSource));
    check_same(streamed, load_json(path), path.string(), "from_json vs load_json");
    if (!streamed) {
        check_error(streamed.error());
        return 0;
    }
    check_network(streamed.value());
    return 0;
}
