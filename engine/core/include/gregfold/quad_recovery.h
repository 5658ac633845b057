// gregfold/quad_recovery.h: the quad-dominant cage a triangle mesh was
// made from (docs/gltf.md#quad-recovery).
//
// Exporters write every quad as two triangles. recover_quads welds the
// positions (as build_garment does), drops repeated triangles, and pairs
// triangles back into quads with a maximum matching over the triangle
// adjacency graph: best-first on quality, then augmenting paths, first over
// pairs whose dihedral is at most 60 degrees and only then over sharper
// ones, never across a crease (split normals). A mesh that was all quads,
// including the non-planar quads of a simulated drape, comes back as all its
// quads; genuine triangles (a UV sphere's fan poles) stay triangles.
// build_garment uses the same matching.
#pragma once

#include "gregfold/core_export.h"
#include "gregfold/packed_types.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "gregfold/mesh.h"
#include "gregfold/result.h"

namespace gregfold {

struct CageFace {
    std::array<std::uint32_t, 4> v{};       // cage vertices, counter-clockwise; v[3] unused for a triangle
    std::array<PackedVec3, 4> normal{};      // the corner normals (NORMAL, or area-weighted); unequal across an edge: a crease
    std::array<std::uint32_t, 4> source{};  // the mesh index each corner came from (for per-corner attributes such as UVs)
    std::uint8_t corners = 4;               // 3 or 4
};

struct QuadRecoveryReport {
    std::size_t triangles = 0;           // in the mesh, repeated ones included
    std::size_t duplicate_triangles = 0; // dropped (see GarmentBuildReport)
    std::size_t quads = 0;               // recovered from two triangles each
    std::size_t sharp_quads = 0;         // of those, paired across a dihedral over 60 degrees (no other pairing was perfect)
    std::size_t triangles_left = 0;      // triangles no quad took
    std::vector<std::string> warnings;
};

struct QuadCage {
    std::vector<PackedVec3> positions;   // welded: bitwise-equal mesh positions are one vertex
    std::vector<CageFace> faces;        // quads first, then the triangles left, each in input order of its first triangle
    std::vector<std::uint32_t> welded;  // mesh position -> cage vertex
    // Per cage vertex, when the mesh has them (else empty): the skin of the
    // first mesh vertex welded into it, and the largest fold weight (0..1).
    std::vector<PackedUVec4> joints;
    std::vector<PackedVec4> weights;
    std::vector<float> fold;
    QuadRecoveryReport report;
};

// The same errors as build_garment (out-of-range indices, non-finite
// positions, degenerate triangles, mismatched attribute sizes), named
// "recover_quads: ...".
GREGFOLD_CORE_API Result<QuadCage> recover_quads(const TriangleMesh& mesh);

} // namespace gregfold
