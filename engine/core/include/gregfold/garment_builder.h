// gregfold/garment_builder.h: a garment's triangle mesh becomes a
// watertight, G1 network of Gregory patches.
//
// 1. Positions are welded (bitwise-equal positions are one vertex). A
//    triangle on the same three vertices as an earlier one (a duplicate, or
//    the back of a two-sided copy) is dropped with a warning in the report.
// 2. Triangle pairs are recombined into quads by a maximum matching
//    (gregfold/quad_recovery.h: best-first on quality, how close the quad's
//    angles unfolded about its diagonal are to 90 degrees and how flat it is,
//    then augmenting paths; sharp pairs only where smooth ones leave
//    triangles over). The quads are kept as they are (a quad mesh exported
//    as triangles comes back as its quads); each leftover triangle is split
//    into 3 quads, and only the strips of quads needed to end its
//    T-junctions are split (into 2, or 3 where a strip turns), with the new
//    vertices on the unsplit surface and skins and fold weights interpolated
//    (docs/gltf.md#local-split).
// 3. One patch per quad: corners on the vertices, edge points along each
//    edge in the vertex's tangent plane (the vertex normal: NORMAL when
//    given, else the recovered faces' normal by Max's weights), at the
//    handle length of the circular arc the edge bends along, so neighbours
//    share identical boundary points. Along an open boundary the two
//    boundary edge points of a vertex are made opposite, so the boundary
//    curve is smooth, except at the corner of one face (a grid's corner),
//    whose edges keep their own directions so the corner is not degenerate.
//    Where the mesh has split normals (a deliberate hard
//    edge) the edge is kept as a crease: its points lie on the line where
//    the two sides' tangent planes meet and it is not joined G1.
// 4. connect_all makes every interior edge G1; each crease curve is then
//    copied from one side to the other, so both stay bitwise one curve.
#pragma once

#include "gregfold/core_export.h"

#include <cstddef>
#include <string>
#include <vector>

#include "gregfold/mesh.h"
#include "gregfold/network.h"
#include "gregfold/network_fold.h"
#include "gregfold/patch_uv.h"
#include "gregfold/skinning.h"
#include "gregfold/result.h"

namespace gregfold {

struct GarmentBuildReport {
    std::size_t triangles = 0;          // in the mesh, repeated ones included
    // Triangles on the same three (welded) vertices as an earlier one, in
    // the same winding (a duplicate) or the opposite (the back of a
    // two-sided copy): dropped, each named in `warnings`.
    std::size_t duplicate_triangles = 0;
    std::size_t quads_paired = 0;      // quads made from two triangles
    std::size_t triangles_split = 0;   // leftover triangles split into 3 quads each
    std::size_t quads_subdivided = 0;  // quads split (into 2, 3 or 4) to end those triangles' T-junctions
    std::size_t patches = 0;
    // build_limit_surface only (gregfold/limit_surface.h): patches that are
    // Gregory end caps (at extraordinary vertices, irregular boundaries and
    // around triangles); the rest are the limit surface's exact bicubics.
    std::size_t gregory_patches = 0;
    std::size_t boundary_edges = 0;    // open edges (neckline, hem, cuffs)
    std::size_t non_manifold_edges = 0; // edges of three or more triangles: left unjoined
    std::size_t crease_edges = 0;      // split-normal edges kept as creases
    double max_g1_error_degrees = 0.0; // over the joined interior edges (when measured)
    std::vector<std::string> warnings; // what was dropped and why (the first 20 repeated triangles by name)
};

struct GarmentBuildOptions {
    // Measure max_g1_error_degrees (101 points an edge, in double): most of
    // the time of a large build; the network is G1 either way.
    bool measure_g1 = true;
};

struct GarmentBuild {
    PatchNetwork network;
    GarmentBuildReport report;
    // The fold seam the mesh's fold weights mark (TriangleMesh::fold): every
    // joined edge whose two vertices have a weight above 0, with those
    // weights; empty without fold weights. Ready for make_network_fold (set
    // lift_side to the side that should lift; +y by default).
    NetworkFoldDesc fold;
    // With TriangleMesh::joints/weights: the skin of every control point (20
    // a patch), blended bilinearly from the quad's corners (for skin_points).
    std::vector<PointSkin> skin;
    // With TriangleMesh::uvs (TEXCOORD_0): each patch's UVs at its corners,
    // taken per face corner (so UV seams survive the weld), interpolated at
    // the corners of split faces; for PatchBuffer's upload_uvs(). Empty
    // without UVs.
    std::vector<PatchUv> uvs;
};

// Errors name the triangle or vertex at fault: out-of-range indices,
// non-finite positions, degenerate triangles (a repeated vertex or zero area).
// Repeated triangles (duplicates, two-sided copies) are not errors: they are
// dropped and reported (GarmentBuildReport::duplicate_triangles, warnings).
GREGFOLD_CORE_API Result<GarmentBuild> build_garment(const TriangleMesh& mesh, const GarmentBuildOptions& options = {});

} // namespace gregfold
