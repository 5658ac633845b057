// gregfold/fold_measure.h: whether a fold worn on a body has its shape,
// measured on the tessellated surface (docs/fold.md#the-fold-on-a-body):
//
//   - the layered share (docs/fold.md#layered-share): the share of the
//     cloth's area that has cloth again within a short distance along its
//     normal, the band a fold's lip and tuck add;
//   - the overhang (docs/fold.md#overhang) at every seam vertex: how far the
//     lifted cloth reaches past the place where the tucked cloth turns back,
//     along the cross-seam direction.
//
// Both sample every patch on the n x n grid a tessellation at level n - 1
// has for vertices. A FoldMeasure made once for a garment holds every buffer,
// so measure_fold allocates nothing per frame.
#pragma once

#include "gregfold/core_export.h"
#include "gregfold/packed_types.h"

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "gregfold/evaluate.h"
#include "gregfold/network.h"
#include "gregfold/network_fold.h"
#include "gregfold/result.h"

namespace gregfold {

struct Garment;

struct LayeredShare {
    double share = 0.0;        // layered area / area, 0..1
    double layered_area = 0.0; // of the triangles whose centre is layered
    double area = 0.0;         // of every triangle
    std::size_t layered_triangles = 0, triangles = 0;
};

// The tessellation and its bounding boxes, sized once for a patch count.
struct LayerSampler {
    GridBasis basis; // n x n
    int n = 0;
    float reach = 0.0f; // D: half the mean rest length of the patches' edges
    std::vector<PackedVec3> positions, normals; // n * n a patch, patch-major
    // A tree of boxes over each patch's cells, the same shape for every
    // patch: node k covers cells [i0, i1) x [j0, j1); its subtree ends
    // before node `skip`; a leaf holds at most 2 x 2 cells. The nodes are in
    // preorder (children after their parent), the boxes rebuilt each
    // measurement, patch-major.
    struct Node {
        std::uint16_t i0, j0, i1, j1;
        std::uint32_t skip;
        bool leaf;
    };
    std::vector<Node> nodes;
    std::vector<PackedVec3> box_lo, box_hi; // patches * nodes
};

// n in [2, 129] samples a patch side (a tessellation at level n - 1). D comes
// from `rest`'s boundary curves. Errors for a bad n or an empty network.
GREGFOLD_CORE_API Result<LayerSampler> make_layer_sampler(const PatchNetwork& rest, int n = 17);

// docs/fold.md#layered-share. Errors when the sampler was made for another
// patch count or a patch is not finite.
GREGFOLD_CORE_API Result<LayeredShare> measure_layered_share(LayerSampler& sampler, std::span<const Patch> patches);

// One seam vertex's two crossing lines on the tessellation: the lifting
// patch's boundary through V and A, and the tucking patch's through V and B,
// each as grid samples from V outwards; with a reach, each goes on across
// the band's patch rows (docs/fold.md#overhang), one OverhangLine a patch.
struct OverhangLine {
    std::uint32_t patch = 0;
    std::uint32_t first = 0; // grid sample at V
    std::int32_t step = 1;   // to the next sample along the line
};

struct OverhangPlan {
    struct Vertex {
        std::vector<OverhangLine> lifted, tucked; // from V outwards, a patch row each
    };
    std::vector<Vertex> vertices; // as NetworkFold::vertices
    std::vector<double> overhang; // this measurement's, per vertex (scene units)
};

// The lines of each seam vertex of `fold`, found on `rest` (the network the
// fold was made on), for an n x n grid. Errors when a vertex has no copy of
// A in its lifting patch or no tucking patch with V as a corner.
GREGFOLD_CORE_API Result<OverhangPlan> make_overhang_plan(const PatchNetwork& rest, const NetworkFold& fold, int n);

// docs/fold.md#overhang at every vertex of the plan, from grid samples a
// LayerSampler (or anything with the same layout) evaluated for `patches`:
// along d, the unit direction from the lifted line's far end to the tucked
// line's, the lifted line's furthest sample minus the tucked line's
// nearest. 0 at rest; positive where the lifted cloth reaches past the tuck.
GREGFOLD_CORE_API void measure_overhang(OverhangPlan& plan, std::span<const glm::vec3> grid_positions, int n);

// Both figures for a garment: one sampler, one overhang plan a seam.
struct FoldMeasure {
    LayerSampler layers;
    std::vector<OverhangPlan> seams;
};

struct FoldFigures {
    LayeredShare layers;
    double max_overhang = 0.0;                    // over every seam vertex
    std::uint32_t max_overhang_seam = 0, max_overhang_vertex = 0;
    std::span<const double> overhang;             // seam 0's, per vertex (into the measure; valid until the next call)
};

GREGFOLD_CORE_API Result<FoldMeasure> make_fold_measure(const Garment& garment, int n = 17);

// The figures of garment.network (this frame's). Allocates nothing.
GREGFOLD_CORE_API Result<FoldFigures> measure_fold(FoldMeasure& measure, const Garment& garment);

} // namespace gregfold
