// gregfold/limit_surface.h: a garment's patches as the Catmull-Clark limit
// surface of its quad-dominant cage (docs/gltf.md#limit-surface), built on
// OpenSubdiv's Far. The alternative to build_garment for meshes that are a
// subdivision cage (Blender's Subdivision Surface modifier) rather than the
// final surface.
//
// 1. recover_quads turns the triangles back into the cage's quads.
// 2. If the cage has a triangle (or any non-quad), it is refined once
//    uniformly, so every face is a quad and every extraordinary vertex is
//    isolated; otherwise the cage is used as it is.
// 3. One patch per face of that all-quad cage, in its order: the exact
//    bicubic limit (B-spline to Bezier) where the face is regular, an
//    OpenSubdiv Gregory basis end cap elsewhere. Corners are the exact limit
//    positions (Far::PrimvarRefiner::Limit); neighbours share their boundary
//    curves exactly (a regular side's curve wins).
// 4. No connect_all: the end caps are G1 with each other and with the
//    regular patches beside them already (within 0.01 degrees once the edge
//    points around each end-cap vertex are put on one plane), and
//    connect_all's twins would turn the normal away from the limit's (2.3
//    degrees beside a valence-3 vertex, 12.6 beside a valence-32 pole).
//    An end cap's edges have SharedEdge::keep_while_g1 set, so a garment's
//    connect_all leaves it while it stays G1 and nudges its twins back
//    where a frame's skin broke that, rather than joining it afresh.
//    Split normals become infinitely sharp creases, left unjoined.
// Skin and _FOLD weights reach the control points as positions do (the
// same refinement and stencils for the skin; the fold weights interpolated
// along painted edges only, so a seam painted one vertex wide stays one).
//
// Optional: without OpenSubdiv (GREGFOLD_WITH_OPENSUBDIV off, or libosd-dev
// missing) build_limit_surface returns ErrorCode::unsupported and
// limit_surface_available() is false.
#pragma once

#include "gregfold/gltf_export.h"
#include "gregfold/packed_types.h"

#include <array>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "gregfold/garment_builder.h"
#include "gregfold/quad_recovery.h"
#include "gregfold/result.h"

namespace gregfold {

struct LimitSurfaceOptions {
    bool measure_g1 = true; // as GarmentBuildOptions::measure_g1
};

// The all-quad cage whose faces are the limit build's patches (patch i is
// face i, its corners v[0..3] at (u, v) = (0,0), (1,0), (1,1), (0,1)), with
// its infinitely sharp edges. Plain data, for checking the build against an
// independent evaluation of the same limit surface.
struct LimitCage {
    std::vector<PackedVec3> positions;
    std::vector<std::array<std::uint32_t, 4>> faces;
    std::vector<std::array<std::uint32_t, 2>> creases;
    bool refined = false; // the recovered cage had a non-quad and was refined once
};

GREGFOLD_GLTF_API bool limit_surface_available();

// The errors of recover_quads (named "build_limit_surface: ..."), and
// ErrorCode::invalid_argument for a non-manifold cage edge (three or more
// faces) or inconsistent winding, which the limit surface cannot have.
GREGFOLD_GLTF_API Result<LimitCage> limit_cage(const QuadCage& cage);

GREGFOLD_GLTF_API Result<GarmentBuild> build_limit_surface(const TriangleMesh& mesh, const LimitSurfaceOptions& options = {});

} // namespace gregfold
