// gregfold/network_json.h: the patch network's JSON file format.
//
// The interchange format written by the shoulder sample (--dump-patches) and
// the glTF importer (gregfold-import), simple enough to check with any JSON
// tool:
//
//   {
//     "patches": [ [[x,y,z], ... 20 points in canonical order], ... ],
//     "edges": [ {"a": 0, "ea": "u1", "b": 1, "eb": "u0", "reversed": false}, ... ]
//   }
//
// - Points are in gregfold/patch.h's canonical order (docs/gregory-patch.md#canonical-order), as
//   numbers that round-trip float exactly.
// - "a", "b" index "patches"; "ea", "eb" name edges: "u0" is the edge u=0 run
//   along v, "u1" the edge u=1 along v, "v0" the edge v=0 along u, "v1" the
//   edge v=1 along u. "reversed" (optional, default false) says the edge runs
//   in opposite directions on the two patches: the point at parameter t on a
//   is at 1 - t on b.
// - Other top-level keys are ignored, so writers may add their own
//   (e.g. the shoulder sample's drive value).
#pragma once

#include "gregfold/core_export.h"

#include <filesystem>
#include <string>
#include <string_view>

#include "gregfold/network.h"
#include "gregfold/result.h"

namespace gregfold {

GREGFOLD_CORE_API std::string to_json(const PatchNetwork& network);

// Parses the format above. Errors name `source` (a file name, for messages)
// and the offending element, e.g. "garment.json: patches[3][7]: ...".
// Only structure and values are checked; call validate() for topology.
//
// Memory (docs/network-json.md#limits): no parse tree is built. The parser's
// events fill the network directly, so beyond the caller's text this holds
// the network it returns (240 bytes a patch, 24 an edge while reading),
// at most twice that while its vectors grow, and the longest single token.
GREGFOLD_CORE_API Result<PatchNetwork> from_json(std::string_view text, std::string_view source = "<json>");

GREGFOLD_CORE_API Status save_json(const PatchNetwork& network, const std::filesystem::path& path);

// Reads and parses a file; files over 1 GiB are refused rather than read.
// The file is streamed through the parser, never held whole: the memory is
// from_json's without the text (a 185 MB file of 250,000 patches peaks at
// 68 MB). Same results and messages as from_json, `source` being the path.
GREGFOLD_CORE_API Result<PatchNetwork> load_json(const std::filesystem::path& path);

} // namespace gregfold
