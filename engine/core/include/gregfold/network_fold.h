// gregfold/network_fold.h: the fold on any patch network, such as an
// imported garment's: the seed's method (docs/fold.md#seed-fold) along a seam that
// is a chain of shared edges, each seam vertex treated in its own frame as
// gregfold/sleeve.h does for its ring.
//
// At each seam vertex V, with A the lifting side's crossing point (the edge
// point next to V on the crossing edge of the lifting side) and B the
// tucking side's: A moves by t |A - V| (d + lift_ratio n) from where it is
// before the fold, d the unit cross-seam tangent from the lifting side into
// the tucking side, n the surface normal; then B = 2V - A (the seam
// correction). t = max_fold * drive * weight(V) with max_fold in units of
// |A - V| (FoldUnit::crossing_edge, the seed's), or A moves by
// t (d + lift_ratio n) with max_fold a length in the garment's own units
// (FoldUnit::length: the same distance however finely the garment is
// divided; docs/fold.md#fold-amount). Every copy of A and B (the
// patches on both sides of each crossing edge) moves alike, so the network
// stays watertight. Call connect_all afterwards (a plan made once serves
// every frame).
#pragma once

#include "gregfold/core_export.h"
#include "gregfold/packed_types.h"

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "gregfold/network.h"
#include "gregfold/result.h"

namespace gregfold {

struct FoldWeight {
    PackedVec3 position; // a seam vertex, exactly (bitwise) as in the network
    float weight;       // its share of the fold, 0..1
};

// What NetworkFoldDesc::max_fold is measured in (docs/fold.md#fold-amount).
// crossing_edge keeps the sleeve's and the seed's figures; a garment whose
// patches are finer folds less in it, so a file's fold is a length.
// Conversion: max_fold(length) = max_fold(crossing_edge) * |A - V|, |A - V|
// a third of the crossing edge for the builder's patches.
enum class FoldUnit : std::uint8_t {
    crossing_edge, // units of |A - V|, measured each frame
    length,        // the garment's units (metres for a Blender file)
};

struct NetworkFoldDesc {
    std::vector<std::uint32_t> seam;  // indices into network.edges, a chain or a ring
    PackedVec3 lift_side{0, 1, 0};     // of each seam edge's two patches, the one whose centre lies further this way lifts
    std::vector<FoldWeight> weights;  // seam vertices not listed get weight 1
    float lift_ratio = 0.2f;          // the seed's 5 : 1
    float max_fold = 2.0f;            // fold amount at drive 1, in `unit`s
    FoldUnit unit = FoldUnit::crossing_edge;
    // How far from the seam the fold bends the cloth, a length in the
    // garment's units (docs/fold.md#fold-reach). 0: only the crossing points
    // A and B move (the seed's and the sleeve's fold, one patch each side);
    // > 0: every boundary point within `reach` of the seam on either side
    // moves, so the fold's size is the garment's, not its patches'.
    float reach = 0.0f;
};

struct PointRef {
    std::uint32_t patch;
    std::uint8_t point; // canonical index
};

struct NetworkFold {
    struct Vertex {
        PointRef v;                  // the seam vertex
        PointRef ring_prev, ring_next; // seam edge points on either side (for the seam tangent); equal at a chain's end
        std::vector<PointRef> a, b;  // copies of A (lifting side) and B (tucking side)
        float weight = 1.0f;
    };
    std::vector<Vertex> vertices;
    float lift_ratio = 0.2f;
    float max_fold = 2.0f;
    FoldUnit unit = FoldUnit::crossing_edge;
    float reach = 0.0f;
    // The band (docs/fold.md#fold-reach): every boundary point fewer than
    // band_steps control-point steps from the seam (the first patch boundary
    // past twice `reach`), each a group of copies
    // band_refs[band_start[k] .. band_start[k + 1]). It moves by
    // band_coefficient[k] times the seam's move and band_pull[k] times its
    // pull, both interpolated between seam vertices band_from[k] and
    // band_to[k] at band_along[k] (0..1). Empty when reach is 0; the area
    // step's slide starts at band_steps.
    std::uint32_t band_steps = 0;
    std::vector<std::uint32_t> band_start;
    std::vector<PointRef> band_refs;
    std::vector<std::uint32_t> band_from, band_to;
    std::vector<float> band_along, band_coefficient, band_pull;
    // apply_fold's per-vertex moves and pulls, sized once here so that it
    // allocates nothing; one apply_fold at a time per NetworkFold.
    mutable std::vector<PackedVec3> vertex_moves, vertex_pulls;
};

// Finds the seam vertices and the copies of their crossing points. Errors
// name the seam edge at fault (out of range, not a chain, a vertex without
// crossing points on one side), or the field (max_fold or lift_ratio not
// finite, max_fold negative, an unknown unit, reach negative or not finite).
GREGFOLD_CORE_API Result<NetworkFold> make_network_fold(const PatchNetwork& network, const NetworkFoldDesc& desc);

// Steps 1-2 of the fold on the network's current points (drive clamped to
// [0, 1]). It does not reconnect: call connect_all next. Allocates nothing.
GREGFOLD_CORE_API Status apply_fold(PatchNetwork& network, const NetworkFold& fold, double drive);

} // namespace gregfold
