// make_garment and the two ways to a Garment: everything found once, so
// that update_garment (garment_update.cpp) allocates nothing.
#include "gregfold/garment.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <deque>
#include <limits>
#include <map>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "gregfold/measure.h"

#include "garment_area.h"
#include "garment_chunks.h"
#include "skinning_detail.h"

namespace gregfold {
namespace {

constexpr std::uint32_t kFar = std::numeric_limits<std::uint32_t>::max();
// Control-point steps from a seam where the slide starts: the seam patches'
// far boundaries (docs/fold.md#area-hold).
constexpr std::uint32_t kSlideSteps = 3;

using Key = std::array<std::uint32_t, 3>;
Key key_of(const glm::vec3& p) {
    Key k;
    std::memcpy(k.data(), &p, sizeof(k));
    return k;
}

Error bad(ErrorCode code, const std::string& what) { return Error{code, "make_garment: " + what}; }

// Copies of every boundary point by bitwise position at rest (the network
// is watertight, so shared points are bitwise equal: network_fold.cpp finds
// its copies the same way).
PointGroups find_point_groups(const PatchNetwork& net) {
    PointGroups g;
    std::map<Key, std::vector<PointRef>> copies;
    for (std::uint32_t p = 0; p < net.patches.size(); ++p) {
        for (int slot = 0; slot < 16; ++slot) {
            if (is_boundary_point(slot)) copies[key_of(net.patches[p].points[std::size_t(slot)])].push_back({p, std::uint8_t(slot)});
        }
    }
    // Numbered in the order of their first copy (patch, then slot), so that
    // the per-frame loops over groups walk the patches forwards; no result
    // depends on the numbering (every group is pushed, slid and held on its own).
    std::vector<const std::vector<PointRef>*> order;
    for (const auto& entry : copies) order.push_back(&entry.second);
    std::sort(order.begin(), order.end(), [](const std::vector<PointRef>* x, const std::vector<PointRef>* y) {
        return std::pair(x->front().patch, x->front().point) < std::pair(y->front().patch, y->front().point);
    });
    g.slot_group.assign(net.patches.size() * 16, PointGroups::kNoGroup);
    g.start.push_back(0);
    for (const std::vector<PointRef>* group : order) {
        for (const PointRef& r : *group) {
            g.slot_group[std::size_t(r.patch) * 16 + r.point] = std::uint32_t(g.start.size() - 1);
            g.refs.push_back(r);
        }
        g.start.push_back(std::uint32_t(g.refs.size()));
    }
    return g;
}

// The control-point graph: groups first, then each patch's four interior
// grid slots; neighbours along the 4 x 4 grid.
struct PointGraph {
    std::vector<std::vector<std::uint32_t>> next;
    std::vector<glm::vec3> position;
};

std::uint32_t node_of(const PointGroups& g, std::uint32_t patch, int slot) {
    const std::uint32_t group = g.slot_group[std::size_t(patch) * 16 + std::size_t(slot)];
    if (group != PointGroups::kNoGroup) return group;
    const int interior = (slot / 4 - 1) * 2 + (slot % 4 - 1); // slots 5, 6, 9, 10
    return std::uint32_t(g.size() + std::size_t(patch) * 4 + std::size_t(interior));
}

PointGraph point_graph(const PatchNetwork& net, const PointGroups& g) {
    PointGraph graph;
    graph.next.resize(g.size() + net.patches.size() * 4);
    graph.position.resize(graph.next.size());
    for (std::uint32_t p = 0; p < net.patches.size(); ++p) {
        for (int slot = 0; slot < 16; ++slot) {
            const std::uint32_t n = node_of(g, p, slot);
            graph.position[n] = net.patches[p].points[std::size_t(slot)];
            if (slot % 4 < 3) {
                const std::uint32_t m = node_of(g, p, slot + 1);
                graph.next[n].push_back(m);
                graph.next[m].push_back(n);
            }
            if (slot < 12) {
                const std::uint32_t m = node_of(g, p, slot + 4);
                graph.next[n].push_back(m);
                graph.next[m].push_back(n);
            }
        }
    }
    return graph;
}

// Breadth-first steps from the seams' boundary points.
std::vector<std::uint32_t> steps_from_seams(const PatchNetwork& net, const PointGroups& g, const PointGraph& graph,
                                            std::span<const GarmentSeamDesc> seams) {
    std::vector<std::uint32_t> steps(graph.next.size(), kFar);
    std::deque<std::uint32_t> queue;
    for (const GarmentSeamDesc& s : seams) {
        for (std::uint32_t e : s.fold.seam) {
            const SharedEdge& edge = net.edges[e];
            for (int i : edge_indices(edge.ea).boundary) {
                const std::uint32_t n = node_of(g, edge.a, i);
                if (steps[n] == kFar) queue.push_back(n);
                steps[n] = 0;
            }
        }
    }
    while (!queue.empty()) {
        const std::uint32_t n = queue.front();
        queue.pop_front();
        for (std::uint32_t m : graph.next[n]) {
            if (steps[m] != kFar) continue;
            steps[m] = steps[n] + 1;
            queue.push_back(m);
        }
    }
    return steps;
}

// 1 for each patch edge (patch * 4 + Edge) a SharedEdge joins.
std::vector<std::uint8_t> joined_patch_edges(const PatchNetwork& net) {
    std::vector<std::uint8_t> joined(net.patches.size() * 4, 0);
    for (const SharedEdge& e : net.edges) {
        joined[std::size_t(e.a) * 4 + std::size_t(e.ea)] = 1;
        joined[std::size_t(e.b) * 4 + std::size_t(e.eb)] = 1;
    }
    return joined;
}

// The twins of the edges connect_all leaves (not in net.edges), each with
// the grid points beside it (AreaHoldPlan::twin_start): such a twin sets
// the derivative across its edge (docs/gregory-patch.md#twins-and-edges)
// and nothing else moves it, so left behind by the slide it turns the strip
// along the edge back.
void open_edge_twins(const PatchNetwork& net, AreaHoldPlan& plan) {
    const std::vector<std::uint8_t> joined = joined_patch_edges(net);
    std::vector<std::uint32_t> start{0};
    for (std::uint32_t p = 0; p < net.patches.size(); ++p) {
        for (Edge edge : {Edge::u0, Edge::u1, Edge::v0, Edge::v1}) {
            if (joined[std::size_t(p) * 4 + std::size_t(edge)]) continue;
            const EdgeIndices idx = edge_indices(edge);
            // inner[1], inner[2]: the edge's twins, beside boundary[1] and
            // boundary[2], whose nearer ends are boundary[0] (beside inner[0]
            // on the crossing edge) and boundary[3] (beside inner[3]).
            for (std::size_t i : {1u, 2u}) {
                const std::size_t end = i == 1 ? 0 : 3;
                plan.twin_point.push_back(p * kPatchPoints + std::uint32_t(idx.inner[i]));
                plan.twin_grid.insert(plan.twin_grid.end(), {std::uint8_t(idx.boundary[i]), std::uint8_t(idx.inner[end]),
                                                             std::uint8_t(idx.boundary[end])});
            }
        }
        start.push_back(std::uint32_t(plan.twin_point.size()));
    }
    if (!plan.twin_point.empty()) plan.twin_start = std::move(start);
}

// A point whose every neighbour is one step nearer, the unit vectors to
// them cancelling (their mean under a half), is a pole of the steps (a
// closed cap's centre): every way leads to the seam, and the mean is
// rounding (4e-7 at fold_sleeve.gltf's valence-16 wrist). A far corner of a
// sheet, its two neighbours nearer at a right angle (0.71), is not one.
bool is_pole(const PointGraph& graph, const std::vector<std::uint32_t>& steps, std::uint32_t n) {
    if (steps[n] == kFar || graph.next[n].empty()) return false;
    glm::vec3 towards(0.0f);
    for (std::uint32_t m : graph.next[n]) {
        if (steps[m] + 1 != steps[n]) return false;
        const glm::vec3 d = graph.position[m] - graph.position[n];
        if (glm::length(d) > 0.0f) towards += glm::normalize(d);
    }
    return glm::length(towards) < 0.5f * float(graph.next[n].size());
}

// A pole does not slide, and the slide fades in over the 3 steps around it
// (q / 3 at q steps), so that the cap's first patches stretch evenly rather
// than at the pole alone. Within kCapSteps of the pole the direction turns
// from the seams' (the steps' level sets are ragged on a cap: two points
// 1.3e-3 apart on fold_sleeve.gltf's limit cap slid 70 degrees apart) to
// the pole's radial one, all of it up to 3 steps, none at kCapSteps, so the
// cap is scaled about its pole, not pulled apart (docs/fold.md#area-hold).
constexpr std::uint32_t kCapSteps = 2 * kSlideSteps;

void fade_towards_poles(const PointGraph& graph, const std::vector<std::uint32_t>& steps, const PointGroups& g, AreaHoldPlan& plan) {
    std::vector<std::uint32_t> from_pole(graph.next.size(), kFar), pole_of(graph.next.size(), kFar);
    std::deque<std::uint32_t> queue;
    for (std::uint32_t n = 0; n < g.size(); ++n) {
        if (!is_pole(graph, steps, n)) continue;
        from_pole[n] = 0;
        pole_of[n] = n;
        queue.push_back(n);
    }
    if (queue.empty()) return;
    while (!queue.empty()) {
        const std::uint32_t n = queue.front();
        queue.pop_front();
        for (std::uint32_t m : graph.next[n]) {
            if (from_pole[m] != kFar || from_pole[n] + 1 >= kCapSteps) continue;
            from_pole[m] = from_pole[n] + 1;
            pole_of[m] = pole_of[n];
            queue.push_back(m);
        }
    }
    if (plan.slide_weight.empty()) plan.slide_weight.assign(plan.slide_groups.size(), 1.0f);
    for (std::size_t i = 0; i < plan.slide_groups.size(); ++i) {
        const std::uint32_t n = plan.slide_groups[i], q = from_pole[n];
        if (q >= kCapSteps) continue;
        if (q < kSlideSteps) plan.slide_weight[i] *= float(q) / float(kSlideSteps);
        const glm::vec3 radial = graph.position[n] - graph.position[pole_of[n]];
        if (!(glm::length(radial) > 0.0f)) continue;
        const float t = q <= kSlideSteps ? 0.0f : float(q - kSlideSteps) / float(kCapSteps - kSlideSteps);
        const glm::vec3 d = (1.0f - t) * glm::normalize(radial) + t * glm::vec3(plan.slide_rest[i]);
        if (glm::length(d) > 0.0f) plan.slide_rest[i] = glm::normalize(d);
    }
}

// The area step's plan: which groups slide, towards where, and which
// patches' area it holds (docs/fold.md#area-hold).
AreaHoldPlan area_hold_plan(const PatchNetwork& net, const PointGroups& g, std::span<const GarmentSeamDesc> seams,
                            std::span<const GarmentSeam> folds) {
    AreaHoldPlan plan;
    open_edge_twins(net, plan);
    if (seams.empty()) {
        for (std::uint32_t p = 0; p < net.patches.size(); ++p) plan.free_patches.push_back(p);
        return plan;
    }
    const PointGraph graph = point_graph(net, g);
    const std::vector<std::uint32_t> steps = steps_from_seams(net, g, graph, seams);
    // A fold with a reach bends the cloth further than the seam patches
    // (docs/fold.md#fold-reach): the slide starts past its band, at the
    // next patch boundary (a multiple of 3 steps), and the held patches
    // grow with it.
    std::uint32_t slide_steps = kSlideSteps;
    for (const GarmentSeam& s : folds) slide_steps = std::max(slide_steps, s.fold.band_steps);
    // With a reach the slide fades in over the band past the seam patches'
    // first row (docs/fold.md#area-hold, (slide-ramp)): a rigid slide past
    // the control-point spacing at its start would fold the net over itself.
    // Without one it starts at full weight, bit for bit as before.
    const std::uint32_t ramp_from = slide_steps > kSlideSteps ? kSlideSteps : slide_steps;
    for (std::uint32_t group = 0; group < g.size(); ++group) {
        if (steps[group] == kFar || (steps[group] <= ramp_from && steps[group] < slide_steps)) continue;
        if (is_pole(graph, steps, group)) continue; // its unit vectors cancel: no direction (fade_towards_poles)
        glm::vec3 towards(0.0f);
        for (std::uint32_t m : graph.next[group]) {
            const glm::vec3 d = graph.position[m] - graph.position[group];
            if (steps[m] + 1 == steps[group] && glm::length(d) > 0.0f) towards += glm::normalize(d);
        }
        if (!(glm::length(towards) > 0.0f)) continue;
        plan.slide_groups.push_back(group);
        plan.slide_rest.push_back(glm::normalize(towards));
        if (ramp_from < slide_steps) {
            const float w = std::min(1.0f, float(steps[group] - ramp_from) / float(slide_steps - ramp_from));
            plan.slide_weight.push_back(w);
        }
    }
    fade_towards_poles(graph, steps, g, plan);
    const detail::PackedAreaRule& rule = detail::packed_area_rule();
    // With a reach every patch is held (docs/fold.md#area-hold): the band
    // and the ramp turn the cloth over several rows, and what the skin and
    // the body's push do past them is held too.
    plan.hold_all = ramp_from < slide_steps;
    for (std::uint32_t p = 0; p < net.patches.size(); ++p) {
        std::uint32_t nearest = kFar;
        for (int slot = 0; slot < 16; ++slot) nearest = std::min(nearest, steps[node_of(g, p, slot)]);
        if (nearest > slide_steps && !plan.hold_all) {
            plan.free_patches.push_back(p);
            continue;
        }
        plan.held_patches.push_back(p);
        plan.rest_area += detail::packed_patch_area(net.patches[p], rule);
    }
    double across = 0.0;
    std::size_t vertices = 0;
    for (const GarmentSeam& s : folds) {
        for (const NetworkFold::Vertex& v : s.fold.vertices) {
            const PointRef a = v.a.front();
            across += 3.0 * double(glm::length(net.patches[a.patch].points[a.point] - net.patches[v.v.patch].points[v.v.point]));
            ++vertices;
        }
    }
    for (const GarmentSeamDesc& s : seams) {
        for (std::uint32_t e : s.fold.seam) {
            plan.seam_length += polyline_length(boundary_curve(net.patches[net.edges[e].a], net.edges[e].ea), 8);
        }
    }
    // Half the band across the seam: 3 |A - V| a patch, slide_steps / 3 patches.
    plan.max_slide = vertices ? 0.5 * across / double(vertices) * double(slide_steps / kSlideSteps) : 0.0;
    return plan;
}

// Each seam vertex's V, A and B as one cluster, and the seam edges' inner
// points as followers of the clusters at their ends.
BodyConstraintPlan constraint_plan(const PatchNetwork& net, const PointGroups& g, std::span<const GarmentSeamDesc> seams,
                                   std::span<const GarmentSeam> folds) {
    BodyConstraintPlan plan;
    plan.moved_with_fold.assign(g.size(), 0);
    std::vector<std::uint32_t> cluster_of(g.size(), kFar);
    auto group = [&](const PointRef& r) { return g.slot_group[std::size_t(r.patch) * 16 + r.point]; };
    for (const GarmentSeam& s : folds) {
        for (const NetworkFold::Vertex& v : s.fold.vertices) {
            const BodyConstraintPlan::Cluster c{{group(v.v), group(v.a.front()), group(v.b.front())}};
            if (cluster_of[c.groups[0]] != kFar) continue;
            cluster_of[c.groups[0]] = std::uint32_t(plan.clusters.size());
            for (std::uint32_t m : c.groups) plan.moved_with_fold[m] = 1;
            plan.clusters.push_back(c);
        }
    }
    for (const GarmentSeamDesc& s : seams) {
        for (std::uint32_t e : s.fold.seam) {
            const SharedEdge& edge = net.edges[e];
            const std::array<int, 4> b = edge_indices(edge.ea).boundary;
            const std::uint32_t from = cluster_of[g.slot_group[std::size_t(edge.a) * 16 + std::size_t(b[0])]];
            const std::uint32_t to = cluster_of[g.slot_group[std::size_t(edge.a) * 16 + std::size_t(b[3])]];
            if (from == kFar || to == kFar) continue;
            for (int i : {1, 2}) {
                const std::uint32_t m = g.slot_group[std::size_t(edge.a) * 16 + std::size_t(b[std::size_t(i)])];
                if (plan.moved_with_fold[m]) continue;
                plan.moved_with_fold[m] = 1;
                plan.followers.push_back({m, from, to, float(i) / 3.0f});
            }
        }
    }
    return plan;
}

// The area trials' region (TrialRegion): the vertices of the held patches,
// the patches around them, their edges and groups.
TrialRegion trial_region(const PatchNetwork& net, const ConnectPlan& full, const PointGroups& groups, const AreaHoldPlan& area) {
    TrialRegion r;
    if (area.held_patches.empty()) return r;
    std::vector<std::uint8_t> held(net.patches.size(), 0), in_region(net.patches.size(), 0);
    for (std::uint32_t p : area.held_patches) held[p] = 1;
    r.plan.patch_count = full.patch_count;
    r.plan.edge_count = full.edge_count;
    r.plan.vertex_start.push_back(0);
    for (std::size_t v = 0; v + 1 < full.vertex_start.size(); ++v) {
        bool needed = false;
        for (std::uint32_t i = full.vertex_start[v]; i < full.vertex_start[v + 1]; ++i) needed = needed || held[full.corners[i] / 4];
        if (!needed) continue;
        for (std::uint32_t i = full.vertex_start[v]; i < full.vertex_start[v + 1]; ++i) {
            r.plan.corners.push_back(full.corners[i]);
            r.plan.orientation.push_back(full.orientation[i]);
            in_region[full.corners[i] / 4] = 1;
        }
        r.plan.vertex_start.push_back(std::uint32_t(r.plan.corners.size()));
    }
    for (std::uint32_t p : area.held_patches) in_region[p] = 1; // a held patch with no shared vertex
    for (std::uint32_t p = 0; p < net.patches.size(); ++p) {
        if (in_region[p]) r.patches.push_back(p);
    }
    for (std::uint32_t e : full.edge_order) {
        if (held[net.edges[e].a] || held[net.edges[e].b]) r.edges.push_back(e);
    }
    r.ref_start.push_back(0);
    for (std::uint32_t g = 0; g < groups.size(); ++g) {
        for (std::uint32_t k = groups.start[g]; k < groups.start[g + 1]; ++k) {
            if (in_region[groups.refs[k].patch]) r.refs.push_back(groups.refs[k]);
        }
        if (r.refs.size() == r.ref_start.back()) continue;
        r.groups.push_back(g);
        for (std::size_t k = r.ref_start.back() + 1; k < r.refs.size(); ++k) {
            const PointRef& first = r.refs[r.ref_start.back()];
            r.copy_pairs.push_back({first.patch * kPatchPoints + first.point, r.refs[k].patch * kPatchPoints + r.refs[k].point});
        }
        r.ref_start.push_back(std::uint32_t(r.refs.size()));
    }
    r.held_points.resize(area.held_patches.size());
    r.changed_at.resize(area.held_patches.size());
    r.changed_patches.resize(area.held_patches.size());
    r.changed_areas.resize(area.held_patches.size());
    return r;
}

Status check_skin(std::span<const PointSkin> skin, std::size_t patches, std::size_t& joint_count) {
    if (skin.size() != patches * kPatchPoints) {
        return bad(ErrorCode::invalid_argument, std::to_string(skin.size()) + " point skins for " + std::to_string(patches) +
                                                    " patches (20 a patch needed)");
    }
    for (std::size_t i = 0; i < skin.size(); ++i) {
        for (int k = 0; k < 4; ++k) {
            const float w = skin[i].weights[k];
            if (!std::isfinite(w) || w < 0.0f) {
                return bad(ErrorCode::invalid_argument, "control point " + std::to_string(i % kPatchPoints) + " of patch " +
                                                            std::to_string(i / kPatchPoints) + " has weight " + std::to_string(w));
            }
            if (w != 0.0f) joint_count = std::max(joint_count, std::size_t(skin[i].joints[k]) + 1);
        }
    }
    return {};
}

Status check_body(const BodyConstraintDesc& b, std::size_t& joint_count) {
    if (Status s = validate_capsules(b.capsules); !s) return bad(s.error().code, "body " + s.error().message);
    if (!std::isfinite(b.clearance) || !(b.clearance > 0.0f)) {
        return bad(ErrorCode::invalid_argument, "body clearance " + std::to_string(b.clearance) + " must be positive (a cloth thickness)");
    }
    if (b.surface_samples < 2 || b.surface_samples > 64) return bad(ErrorCode::invalid_argument, "body surface_samples must be in [2, 64]");
    if (b.surface_iterations < 0 || b.surface_iterations > 32) {
        return bad(ErrorCode::invalid_argument, "body surface_iterations must be in [0, 32]");
    }
    for (const Capsule& c : b.capsules) joint_count = std::max(joint_count, std::size_t(c.joint) + 1);
    return {};
}

Result<std::vector<GarmentSeam>> make_seams(const PatchNetwork& rest, std::span<const GarmentSeamDesc> seams, std::size_t& joint_count) {
    std::vector<GarmentSeam> out;
    for (std::size_t i = 0; i < seams.size(); ++i) {
        const std::string name = "seam " + std::to_string(i) + ": ";
        if (Status s = validate_driver(seams[i].driver); !s) return bad(s.error().code, name + s.error().message);
        Result<NetworkFold> fold = make_network_fold(rest, seams[i].fold);
        if (!fold) return bad(fold.error().code, name + fold.error().message);
        out.push_back({std::move(fold.value()), seams[i].driver});
        joint_count = std::max({joint_count, std::size_t(seams[i].driver.joint) + 1, std::size_t(seams[i].driver.reference_joint) + 1});
    }
    return out;
}

// The per-frame buffers, sized once.
Status size_buffers(Garment& g) {
    g.network = g.rest;
    g.folded.patches = g.rest.patches;
    g.joint_motions.resize(g.joint_count);
    g.posed_body.resize(g.body.capsules.size());
    g.margins.assign(g.groups.size() * g.body.capsules.size(), 0.0f);
    g.margins_before.assign(g.margins.size(), 0.0f);
    g.cluster_move.resize(g.constraint.clusters.size());
    std::vector<std::uint32_t> cluster_of(g.groups.size(), PointGroups::kNoGroup);
    g.clusters_apart = true;
    for (std::size_t c = 0; c < g.constraint.clusters.size(); ++c) {
        for (std::uint32_t m : g.constraint.clusters[c].groups) {
            if (cluster_of[m] != PointGroups::kNoGroup && cluster_of[m] != c) g.clusters_apart = false;
            cluster_of[m] = std::uint32_t(c);
        }
    }
    g.slide_direction.resize(g.area.slide_groups.size());
    g.slot_slide.assign(g.rest.patches.size() * 16, PointGroups::kNoGroup);
    for (std::size_t i = 0; i < g.area.slide_groups.size(); ++i) {
        const std::uint32_t group = g.area.slide_groups[i];
        for (std::uint32_t k = g.groups.start[group]; k < g.groups.start[group + 1]; ++k) {
            g.slot_slide[std::size_t(g.groups.refs[k].patch) * 16 + g.groups.refs[k].point] = std::uint32_t(i);
        }
    }
    g.patch_groups.assign(g.rest.patches.size() + 1, std::uint32_t(g.groups.size()));
    for (std::size_t group = g.groups.size(); group-- > 0;) { // numbered by first copy: each patch's groups are a run
        g.patch_groups[g.groups.refs[g.groups.start[group]].patch] = std::uint32_t(group);
    }
    for (std::size_t p = g.rest.patches.size(); p-- > 0;) g.patch_groups[p] = std::min(g.patch_groups[p], g.patch_groups[p + 1]);
    for (std::size_t group = 1; group < g.groups.size(); ++group) { // else the trials copy and slide one step at a time
        if (g.groups.refs[g.groups.start[group]].patch < g.groups.refs[g.groups.start[group - 1]].patch) g.patch_groups.clear();
    }
    g.group_position.resize(g.groups.size());
    g.group_slot.assign(g.patch_groups.empty() ? 0 : g.groups.size(), 0);
    for (std::size_t p = 0; !g.patch_groups.empty() && p < g.rest.patches.size(); ++p) {
        for (std::size_t s = 16; s-- > 0;) { // downwards: the lowest slot of each of the patch's own groups last
            const std::uint32_t m = g.groups.slot_group[p * 16 + s];
            if (m != PointGroups::kNoGroup && m >= g.patch_groups[p] && m < g.patch_groups[p + 1]) g.group_slot[m] = std::uint8_t(s);
        }
    }
    std::map<std::array<std::uint32_t, 8>, std::uint32_t> classes; // a skin's bits
    auto class_of = [&](const PointSkin& skin) {
        std::array<std::uint32_t, 8> key;
        static_assert(sizeof(key) == sizeof(PointSkin));
        std::memcpy(key.data(), &skin, sizeof(key));
        const auto [it, fresh] = classes.emplace(key, std::uint32_t(g.skin_classes.size()));
        if (fresh) g.skin_classes.push_back(skin);
        return it->second;
    };
    for (const PointSkin& skin : g.skin) g.point_class.push_back(class_of(skin));
    g.block_class = detail::block_classes(g.point_class);
    for (std::uint32_t group : g.area.slide_groups) {
        const PointRef& r = g.groups.refs[g.groups.start[group]];
        g.slide_class.push_back(g.point_class[std::size_t(r.patch) * kPatchPoints + r.point]);
    }
    g.class_motion.resize(g.skin_classes.size());
    g.class_translation.resize(g.skin_classes.size());
    g.drives.assign(g.seams.size(), 0.0);
    g.fold_amounts.assign(g.seams.size(), 0.0);
    Result<SurfaceSampler> sampler = make_surface_sampler(1, g.body.surface_samples);
    if (!sampler) return sampler.error();
    g.sampler = std::move(sampler.value());
    const std::size_t samples = detail::garment_patch_chunks(g.rest.patches.size()) * g.sampler.positions.size();
    g.chunk_positions.resize(samples);
    g.chunk_normals.resize(samples);
    g.surface_bounds.resize(g.rest.patches.size() * g.body.capsules.size());
    g.point_bounds.assign(g.rest.patches.size(), -std::numeric_limits<double>::infinity());
    g.patch_areas.resize(g.rest.patches.size());
    return {};
}

// The boundary points of every patch edge pair whose curves are bitwise one
// at rest but which no SharedEdge joins: a crease (fold_sleeve.gltf's wrist
// rim, written twice with two normals) or any curve the caller left
// unjoined. connect_all's vertex pass projects each side's copies onto that
// side's own plane, so posed they parted by up to 1.2e-7 (48 copies on
// fold_sleeve's wrist), a crack; each `to` takes its `from` after it.
std::vector<Garment::CreaseCopy> crease_copies(const PatchNetwork& rest) {
    const std::vector<std::uint8_t> joined = joined_patch_edges(rest);
    // Copies linked through several creases (a vertex where creases meet)
    // all take one: the first of their set, found by union-find, so the
    // copying order does not matter.
    std::map<std::uint32_t, std::uint32_t> parent; // patch * kPatchPoints + point
    auto root = [&](std::uint32_t k) {
        while (parent[k] != k) k = parent[k] = parent[parent[k]];
        return k;
    };
    auto key = [](std::uint32_t patch, int point) { return patch * std::uint32_t(kPatchPoints) + std::uint32_t(point); };
    for (const SharedEdge& e : find_shared_edges(rest.patches).edges) {
        if (joined[std::size_t(e.a) * 4 + std::size_t(e.ea)] || joined[std::size_t(e.b) * 4 + std::size_t(e.eb)]) continue;
        const EdgeIndices from = edge_indices(e.ea), to = edge_indices(e.eb);
        for (std::size_t k = 0; k < 4; ++k) {
            const std::uint32_t x = key(e.a, from.boundary[k]), y = key(e.b, to.boundary[e.reversed ? 3 - k : k]);
            parent.try_emplace(x, x);
            parent.try_emplace(y, y);
            const std::uint32_t rx = root(x), ry = root(y);
            if (rx != ry) parent[std::max(rx, ry)] = std::min(rx, ry);
        }
    }
    std::vector<Garment::CreaseCopy> out;
    for (const auto& entry : parent) {
        const std::uint32_t k = entry.first, r = root(k);
        if (r == k) continue;
        out.push_back({PointRef{r / std::uint32_t(kPatchPoints), std::uint8_t(r % kPatchPoints)},
                       PointRef{k / std::uint32_t(kPatchPoints), std::uint8_t(k % kPatchPoints)}});
    }
    return out;
}

// The connected rest pose and everything found on it: seams, point groups,
// the area, body and trial plans.
Status plan_rest(Garment& g, const PatchNetwork& rest, std::span<const PointSkin> skin, const GarmentDesc& desc) {
    g.rest = rest;
    g.joint_count = 0;
    g.crease_copies = crease_copies(rest);
    if (Result<ConnectReport> r = connect_all(g.rest, g.plan); !r) return bad(r.error().code, "rest: " + r.error().message);
    for (const Garment::CreaseCopy& c : g.crease_copies) g.rest.patches[c.to.patch].points[c.to.point] = g.rest.patches[c.from.patch].points[c.from.point];
    if (Status s = check_skin(skin, rest.patches.size(), g.joint_count); !s) return s.error();
    if (Status s = check_body(desc.body, g.joint_count); !s) return s.error();
    Result<std::vector<GarmentSeam>> seams = make_seams(g.rest, desc.seams, g.joint_count);
    if (!seams) return seams.error();
    g.seams = std::move(seams.value());
    g.groups = find_point_groups(g.rest);
    g.area = area_hold_plan(g.rest, g.groups, desc.seams, g.seams);
    g.constraint = constraint_plan(g.rest, g.groups, desc.seams, g.seams);
    g.region = trial_region(g.rest, g.plan, g.groups, g.area);
    return {};
}

} // namespace

Result<Garment> make_garment(const PatchNetwork& rest, std::span<const PointSkin> skin, const GarmentDesc& desc) {
    Garment g;
    if (desc.skin_method != SkinMethod::linear_blend && desc.skin_method != SkinMethod::dual_quaternion) {
        return bad(ErrorCode::invalid_argument, "unknown skin_method");
    }
    Result<ConnectPlan> plan = make_connect_plan(rest);
    if (!plan) return bad(plan.error().code, plan.error().message);
    g.plan = std::move(plan.value());
    if (Status s = plan_rest(g, rest, skin, desc); !s) return s.error();
    // Kept edges (SharedEdge::keep_while_g1) where the fold moves points
    // are joined as every other edge, as the fold and the area trials
    // (which join their region's edges) expect (docs/gltf.md#limit-surface).
    if (!g.plan.keep_while_g1.empty() && !g.region.edges.empty()) {
        for (std::uint32_t e : g.region.edges) g.plan.keep_while_g1[e] = 0;
        if (Status s = plan_rest(g, rest, skin, desc); !s) return s.error();
    }
    g.skin.assign(skin.begin(), skin.end());
    // Every copy of a shared point takes its group's first copy's skin: a
    // builder that blends weights per patch gives the copies weights a few
    // ulps apart, the skinned copies then part by ~1e-7, and connect_g1
    // refused a short edge of fold_sleeve_taper.gltf under a slide 1e-5 off
    // (docs/fold.md#skinning-the-cage).
    for (std::size_t m = 0; m < g.groups.size(); ++m) {
        const PointRef& first = g.groups.refs[g.groups.start[m]];
        const PointSkin shared = g.skin[std::size_t(first.patch) * kPatchPoints + first.point];
        for (std::uint32_t k = g.groups.start[m] + 1; k < g.groups.start[m + 1]; ++k) {
            g.skin[std::size_t(g.groups.refs[k].patch) * kPatchPoints + g.groups.refs[k].point] = shared;
        }
    }
    g.skin_method = desc.skin_method;
    g.body = desc.body;
    g.hold_area = desc.hold_area;
    const detail::PackedAreaRule& rule = detail::packed_area_rule();
    for (const Patch& p : g.rest.patches) g.rest_total_area += detail::packed_patch_area(p, rule);
    if (Status s = size_buffers(g); !s) return bad(s.error().code, s.error().message);
    return g;
}

std::array<glm::mat4, 2> sleeve_joint_matrices(const ArmPose& pose) {
    const glm::vec3 axis = glm::length(pose.rotation_axis) > 0.0f ? glm::normalize(pose.rotation_axis) : glm::vec3(0, 0, 1);
    const glm::mat4 arm = glm::translate(glm::mat4(1.0f), pose.joint) * glm::rotate(glm::mat4(1.0f), pose.angle, axis) *
                          glm::translate(glm::mat4(1.0f), -pose.joint);
    return {glm::mat4(1.0f), arm};
}

Result<Garment> garment_from_sleeve(const Sleeve& s, const BodyConstraintDesc& body, SkinMethod skin_method) {
    const SleeveDesc& d = s.desc;
    if (!d.seam_correction) return Error{ErrorCode::unsupported, "garment_from_sleeve: a fold seam always tucks (seam_correction off)"};
    GarmentDesc desc;
    desc.body = body;
    desc.skin_method = skin_method;
    GarmentSeamDesc seam;
    // The ring seam: row fold_row - 1's v1 edges (tests/test_network_fold.cpp's ring_seam).
    for (std::uint32_t i = 0; i < s.network.edges.size(); ++i) {
        const SharedEdge& e = s.network.edges[i];
        if (e.ea == Edge::v1 && int(e.a) / d.around == d.fold_row - 1) seam.fold.seam.push_back(i);
    }
    seam.fold.lift_side = -d.axis; // the row towards the shoulder lifts
    const int ring = 3 * d.fold_row;
    for (int v = 0; v < d.around; ++v) {
        seam.fold.weights.push_back({s.rest[std::size_t(ring * s.columns + 3 * v)], s.fold_weight[std::size_t(v)]});
    }
    seam.fold.max_fold = d.max_fold;
    seam.fold.lift_ratio = d.lift_ratio;
    seam.driver.bone = d.axis;
    seam.driver.reference = d.axis;
    seam.driver.curve = d.drive_curve;
    seam.driver.angle_from = d.drive_from;
    seam.driver.angle_to = d.drive_to;
    desc.seams.push_back(seam);
    // Two joints: point (i, j) of row q lies on lattice ring 3q + j.
    std::vector<PointSkin> skin(s.network.patches.size() * kPatchPoints);
    for (std::size_t p = 0; p < s.network.patches.size(); ++p) {
        const int row = int(p) / d.around;
        for (int k = 0; k < kPatchPoints; ++k) {
            const int j = k < 16 ? k / 4 : (k - 16) / 2 + 1;
            const float w = s.ring_weight[std::size_t(3 * row + j)];
            skin[p * kPatchPoints + std::size_t(k)] = PointSkin{glm::uvec4(0, 1, 0, 0), glm::vec4(1.0f - w, w, 0.0f, 0.0f)};
        }
    }
    return make_garment(s.network, skin, desc);
}

Result<Garment> garment_from_build(const GarmentBuild& build, const GarmentFromBuildDesc& d) {
    if (build.skin.empty()) {
        return Error{ErrorCode::invalid_argument, "garment_from_build: the build has no skin (the mesh had no joints and weights)"};
    }
    GarmentDesc desc;
    desc.body = d.body;
    desc.skin_method = d.skin_method;
    if (!build.fold.seam.empty()) {
        GarmentSeamDesc seam{build.fold, d.driver};
        seam.fold.lift_side = d.lift_side;
        desc.seams.push_back(std::move(seam));
    }
    return make_garment(build.network, build.skin, desc);
}

} // namespace gregfold
