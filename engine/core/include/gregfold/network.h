// gregfold/network.h: a garment's patches and the edges they share.
#pragma once

#include "gregfold/core_export.h"

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "gregfold/connect.h"
#include "gregfold/patch.h"
#include "gregfold/result.h"

namespace gregfold {

// Edge ea of patch a is edge eb of patch b; `reversed` when they run in
// opposite directions (the point at t on a is at 1 - t on b).
struct SharedEdge {
    std::uint32_t a = 0;
    Edge ea = Edge::u1;
    std::uint32_t b = 0;
    Edge eb = Edge::u0;
    bool reversed = false;
    // Set by a builder whose own boundary and twins already make the edge
    // G1 and should stay (build_limit_surface: OpenSubdiv's end caps, whose
    // normals connect_g1's twins would turn away from the limit's). A plan
    // made from the network (make_connect_plan) joins such an edge only
    // where it is no longer G1, as after a deformation
    // (docs/gltf.md#limit-surface). False: joined always, as before.
    bool keep_while_g1 = false;
};

struct PatchNetwork {
    std::vector<Patch> patches;
    std::vector<SharedEdge> edges;
};

struct SharedEdgeSearch {
    std::vector<SharedEdge> edges;
    std::size_t non_manifold = 0; // boundary curves found on three or more patch edges, left out
};

// The shared edges of patches whose boundary curves have bitwise-equal
// control points (in the same or the opposite order), as a mesh-to-patch
// builder or a copy produces them. O(n log n).
GREGFOLD_CORE_API SharedEdgeSearch find_shared_edges(std::span<const Patch> patches);

// Checks indices (patches in range, no patch edge shared twice, no edge
// shared with itself), finite control points and that every shared edge's
// boundary points coincide. The message names the edge or patch at fault.
GREGFOLD_CORE_API Status validate(const PatchNetwork& network);

struct ConnectReport {
    int shared_vertices = 0;         // vertices where two or more patches meet
    int degenerate_vertices = 0;     // of those, with no tangent plane (left as they were)
    double max_vertex_move = 0.0;    // largest move of an edge point onto its vertex's tangent plane
    int least_squares_edges = 0;     // edges whose end points were still off their planes (left in place)
};

// Makes every shared edge G1. First, at each vertex where patches meet, the
// edge points around it (the boundary points next to the vertex on every
// incident edge) are projected onto one tangent plane, the mean of the
// patches' corner planes (each oriented through the shared edges), so that
// each edge's b0 lies in the plane of its a0 and c0 and no connection has to
// move a shared point. Then
// connect_g1 runs on every shared edge, never moving a boundary point (the
// network stays watertight); each edge is governed by its own
// twins, so the order does not matter. An edge with keep_while_g1 is left
// as it is while G1, or nudged back (see ConnectPlan::keep_while_g1). On
// error the network may be partly connected; call validate() first to rule
// out bad input.
GREGFOLD_CORE_API Result<ConnectReport> connect_all(PatchNetwork& network);

// The host's job system, optionally lent to connect_all through its plan.
// run(host, count, task, task_data) must call task(task_data, i) exactly once
// for every i in [0, count), on any of the host's threads and in any order,
// and return only when every call has returned. connect_all's results do not
// depend on how the calls are spread (they are bitwise those of run == null,
// which runs the tasks in order on the calling thread). It stays
// allocation-free if run does not allocate.
struct ParallelFor {
    using Task = void (*)(void* task_data, std::size_t index);
    void (*run)(void* host, std::size_t count, Task task, void* task_data) = nullptr;
    void* host = nullptr; // handed back to run untouched
};

// connect_all's topology, computed once for networks whose points move but
// whose patches and edges stay (a garment's per-frame update): which patch
// corners meet at each vertex and how they are oriented, and the order and
// colouring of the edges for joining them in parallel.
struct ConnectPlan {
    std::vector<std::uint32_t> vertex_start; // vertex v's corners: [vertex_start[v], vertex_start[v+1])
    std::vector<std::uint32_t> corners;      // patch * 4 + corner, corners 0..3 at (0,0), (1,0), (1,1), (0,1)
    std::vector<std::int8_t> orientation;    // +1 / -1 per corner, relative to its vertex's first
    // The edges (indices into network.edges) in the order connect_all joins
    // them, as segments of neighbouring edges: segment s is
    // edge_order[segment_start[s], segment_start[s+1]), joined in that order.
    // No two segments of one colour touch the same patch, so they can be
    // joined at once (on the host's threads); colour c is segments
    // [colour_start[c], colour_start[c+1]), and colours run one after another.
    std::vector<std::uint32_t> edge_order;
    std::vector<std::uint32_t> segment_start;
    std::vector<std::uint32_t> colour_start;
    std::size_t patch_count = 0;
    std::size_t edge_count = 0;
    // Per edge, 1 where the edge's keep_while_g1 was set: connect_all leaves
    // it as it is while its G1 error (kKeptEdgeSamples points, after the
    // vertex planes) is within kKeptEdgeDegrees, and joins it otherwise.
    // Empty when no edge is kept (every edge joined, as before).
    std::vector<std::uint8_t> keep_while_g1;
    static constexpr double kKeptEdgeDegrees = 0.005; // half the runtime's G1 bound (0.01)
    static constexpr int kKeptEdgeSamples = 9;
    // Optional: set it after make_connect_plan to spread connect_all's work
    // over the host's threads (a sleeve's update_sleeve uses its plan's).
    ParallelFor parallel_for;
};

// Validates the network (see validate()) and builds its plan.
GREGFOLD_CORE_API Result<ConnectPlan> make_connect_plan(const PatchNetwork& network);

// connect_all with a plan made for this network's topology: allocates
// nothing, for per-frame use (with plan.parallel_for, on the host's threads).
// Every control point is checked for NaN and infinity once, before anything
// moves (the error names the patch); the per-edge watertightness and
// degeneracy checks of connect_g1 still apply. On an edge error the colours
// before it are connected, each segment of its colour up to its own first
// failing edge, and the error names the failing edge of the first such
// segment.
GREGFOLD_CORE_API Result<ConnectReport> connect_all(PatchNetwork& network, const ConnectPlan& plan);

// The largest g1_error_degrees over all shared edges (0 with no edges).
GREGFOLD_CORE_API Result<double> max_g1_error_degrees(const PatchNetwork& network);

} // namespace gregfold
