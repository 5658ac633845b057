// Internal to the core: the loops of connect_all's per-frame path
// (network.cpp), eight vertices or edges at a time in double precision, in
// copies for several instruction sets (connect_kernels.cpp). They
// compute the formulas of docs/g1-connection.md#vertex-planes and
// docs/g1-connection.md#edges in the reference's order, except that a
// division by a length, a determinant or 3 is a multiplication by its
// reciprocal (an ulp of double at most, far below the float the points are
// stored in: in the tests and the benchmark every stored point comes out
// bitwise as before). What they drop is per-edge work that cannot change the
// result: the NaN check of both patches at every edge (connect_all checks
// every point once) and connect_g1's divisions and square roots for its
// least-squares test where the residual is clear of the tolerance (then
// decided from the squares and the tolerance from float lengths), and in
// the vertex pass square roots whose only use is a comparison that the
// squares already decide.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>

#include "gregfold/network.h"

namespace gregfold::detail {

inline constexpr std::uint32_t kNoEdge = std::numeric_limits<std::uint32_t>::max();

// Index of the first patch in [first, last) with a NaN or infinite control
// point, or last when there is none.
std::size_t first_non_finite(const Patch* patches, std::size_t first, std::size_t last);

struct VertexChunkResult {
    int degenerate = 0;
    double max_move = 0.0;
};

// The vertex-plane step for the plan's vertices [first, last): writes only
// the edge points of those vertices' corners.
VertexChunkResult plane_vertices(Patch* patches, const ConnectPlan& plan, std::size_t first, std::size_t last);

struct EdgeRunResult {
    int least_squares = 0;
    std::uint32_t failed = kNoEdge; // the edge connect_g1 refused (unchanged; the run stopped there)
};

// The edge step (connect_g1 with project_end_points = false) for the edges
// order[0, count), indices into edges, one after another: the result is
// what connect_g1 on each in turn gives. Eight at a time where it can be:
// an edge whose boundary points are not bitwise shared (connect_g1 would
// check and copy them) or that is degenerate goes through connect_g1
// itself, and the edges after it are loaded again. An edge whose end
// residual is within 1% of its tolerance (too close for the tolerance from
// float lengths to decide) is decided by connect_g1's own test, in lanes
// (it only counts the edge as least squares). Without `fall_back`, an
// edge the kernels cannot take is not given to connect_g1 but reported as
// refused (failed) and the run stops there: then only boundary points are
// read and only the edges' own twins written, so runs of edges that share
// no twin may go at once (the garment's region trials).
EdgeRunResult connect_edges(Patch* patches, std::size_t patch_count, const SharedEdge* edges, const std::uint32_t* order,
                            std::size_t count, bool fall_back = true);

// g1_error_degrees' largest angle in radians, at least `floor`: samples
// whose angle is surely below floor (tan_floor = tan(floor)) skip their
// atan2, so a running maximum over many edges costs few. floor = 0 gives
// g1_error_degrees' angle exactly. The same errors.
Result<double> g1_worst_radians(const Patch& a, Edge edge_a, const Patch& b, Edge edge_b, bool reversed, int samples,
                                double floor, double tan_floor);

// connect_all without its pass over every point for a non-finite one (the
// plan's checks and every step as connect_all): for a caller that finds a
// non-finite point anyway after the connection. On such a point the
// kernels compute NaNs, and an edge that cannot take them goes through
// connect_g1, which refuses it (an error naming the edge); the network is
// then partly connected.
Result<ConnectReport> connect_all_unchecked_points(PatchNetwork& network, const ConnectPlan& plan);

// For tests: run the copies for instruction sets up to `highest` (1
// baseline, 3 x86-64-v3, 4 x86-64-v4, as far as the CPU has them; 4 is the
// default), and return the one now in use. Every copy gives the same bits.
int set_kernel_isa(int highest);

} // namespace gregfold::detail
