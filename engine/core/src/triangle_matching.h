// A maximum matching of triangles into quads (docs/gltf.md#quad-pairing).
#pragma once

#include <cstdint>
#include <vector>

namespace gregfold::detail {

// A pair of triangles that may become one quad.
struct MatchCandidate {
    std::uint32_t a = 0, b = 0; // triangles
    int tier = 0;               // lower tiers are preferred: a higher one is used only where a lower one leaves triangles unmatched
};

// For each of `nodes` triangles, the index of the candidate it is matched
// by, or -1. `candidates` are in order of preference (best first). Each tier
// in turn: its candidates taken best-first where both triangles are free,
// then augmenting paths (Edmonds' blossoms) over the candidates of this and
// lower tiers from every triangle still free, so the matching is maximum over
// those tiers.
std::vector<std::int32_t> maximum_matching(std::size_t nodes, const std::vector<MatchCandidate>& candidates, int tiers);

} // namespace gregfold::detail
