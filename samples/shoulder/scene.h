// The shoulder scene shared by the headless run and the window: the body
// (host meshes), the sleeve's description, the arm's pose, and how the two
// are drawn.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include <gregfold/body.h>
#include <gregfold/evaluate.h>
#include <gregfold/garment.h>
#include <gregfold/network_fold.h>
#include <gregfold/skinning.h>
#include <gregfold/sleeve.h>
#include <gregfold/vulkan/renderer.h>

#include "camera.h"
#include "mesh_renderer.h"
#include "shapes.h"

namespace shoulder {

using namespace gregfold;

inline const glm::vec3 kShoulderJoint{6.4f, -1.45f, -1.5f};
// The light from above, in front and on the camera's side (-x), so most of
// what the three-quarter camera sees is lit and the shadow tone sits on the
// far sides (from the arm's side, half the torso's front was in shadow).
inline const glm::vec3 kCloth{0.86f, 0.33f, 0.42f}, kSkin{0.98f, 0.84f, 0.72f}, kLight{-0.3f, 0.85f, 0.55f};
inline const glm::vec3 kHair{0.24f, 0.20f, 0.34f}, kInk{0.16f, 0.09f, 0.12f};
inline const glm::vec4 kBackground{0.80f, 0.86f, 0.93f, 1.0f};

inline ArmPose pose_of(double raise_deg) {
    ArmPose p;
    p.joint = kShoulderJoint;
    p.rotation_axis = {0.0f, 0.0f, 1.0f};
    p.angle = float(glm::radians(raise_deg));
    return p;
}

// The body, anime proportions about the sleeve's shoulder joint: a large
// head on a slim neck, narrow shoulders, a short torso, a long straight arm
// (upper arm 4.4, forearm 3.6, a mitten hand with a thumb), the other arm hanging still. Each
// part is a capsule (a sphere when a == b) on a joint of garment_from_sleeve's
// skin: 0 the torso, 1 the raised arm. Every part is also in the collision
// proxy, so the skin drawn is exactly what the cloth is kept out of (the
// bodice is drawn a cloth thickness over its parts).
struct BodyPart {
    std::uint32_t joint;
    glm::vec3 a, b;
    float radius;
    bool bodice; // drawn in the garment's colour: the torso and the other arm wear the bodice the sleeve is sewn to
    bool hair = false; // drawn in the hair's colour (hair, eyes)
};

inline constexpr float kTorsoX = 3.1f; // the body's centre line; the raised arm (the figure's left, on the viewer's right) hangs 3.3 to +x of it

inline std::vector<BodyPart> body_parts() {
    const glm::vec3 j = kShoulderJoint, down{0.0f, -1.0f, 0.0f};
    const glm::vec3 left{2.0f * kTorsoX - j.x, j.y, j.z}; // the other shoulder, its arm hanging still
    const float z = j.z, x = kTorsoX;
    return {
        {0, {x, -4.3f, z}, {x, -2.9f, z}, 1.6f, true},                // chest (bodice): clear of the hanging sleeve
        {0, {x, -6.6f, z}, {x, -4.6f, z}, 1.3f, true},                // waist
        {0, {x, -8.2f, z}, {x, -7.2f, z}, 1.5f, true},                // hips
        {0, {x - 1.5f, -1.75f, z}, {x + 1.5f, -1.75f, z}, 0.6f, true}, // shoulders, stopping short of the sleeve
        {0, left, left, 0.8f, true},                                  // the other shoulder and upper arm, sleeved
        {0, left, left + 4.4f * down, 0.78f, true},
        {0, {x, -1.6f, z}, {x, 0.4f, z}, 0.42f, false},               // neck
        {0, {x, 2.05f, z}, {x, 2.05f, z}, 1.5f, false},               // cranium: about a quarter of the figure shown
        {0, {x, 1.7f, z + 0.15f}, {x, 0.75f, z + 0.5f}, 0.95f, false}, // jaw: a pointed chin, forward, blending into the cranium
        // Hair: a cap over the cranium's top and back, leaving the face; bangs
        // over the brow; two locks falling beside the jaw. Eyes: large and
        // low on the face, as anime draws them.
        {0, {x, 2.3f, z - 0.25f}, {x, 2.3f, z - 0.25f}, 1.62f, false, true},
        {0, {x - 0.75f, 3.0f, z + 0.75f}, {x + 0.75f, 3.0f, z + 0.75f}, 0.8f, false, true},
        {0, {x - 1.35f, 2.0f, z - 0.1f}, {x - 1.2f, 0.2f, z + 0.05f}, 0.4f, false, true},
        {0, {x + 1.35f, 2.0f, z - 0.1f}, {x + 1.2f, 0.2f, z + 0.05f}, 0.4f, false, true},
        // Legs, leaving the picture at its bottom edge: the figure stands
        // rather than ending in a pill at the hips.
        {0, {x - 0.75f, -8.6f, z}, {x - 0.8f, -14.0f, z}, 0.72f, false},
        {0, {x + 0.75f, -8.6f, z}, {x + 0.8f, -14.0f, z}, 0.72f, false},
        {0, {x - 0.55f, 1.85f, z + 1.2f}, {x - 0.55f, 1.45f, z + 1.2f}, 0.2f, false, true},
        {0, {x + 0.55f, 1.85f, z + 1.2f}, {x + 0.55f, 1.45f, z + 1.2f}, 0.2f, false, true},
        // A small smile, just out of the jaw's front (in the hair's colour, as the eyes).
        {0, {x - 0.22f, 0.95f, z + 1.38f}, {x, 0.88f, z + 1.42f}, 0.055f, false, true},
        {0, {x, 0.88f, z + 1.42f}, {x + 0.22f, 0.95f, z + 1.38f}, 0.055f, false, true},
        {0, left + 4.4f * down, left + 8.0f * down, 0.55f, false},    // the other forearm and hand
        // The other hand: a mitten, the thumb on its outer (-x) side.
        {0, left + 8.4f * down + glm::vec3(0.22f, 0, 0), left + 9.1f * down + glm::vec3(0.2f, 0, 0.05f), 0.3f, false},
        {0, left + 8.4f * down - glm::vec3(0.22f, 0, 0), left + 9.1f * down - glm::vec3(0.2f, 0, -0.05f), 0.3f, false},
        {0, left + 8.45f * down + glm::vec3(-0.42f, 0, 0.08f), left + 8.95f * down + glm::vec3(-0.62f, 0, 0.25f), 0.15f, false},
        {0, j, j, 0.8f, false},                                       // shoulder ball (inside the bodice's cap)
        {1, j, j + 4.4f * down, 0.72f, false},                        // upper arm, under the sleeve
        {1, j + 4.4f * down, j + 8.0f * down, 0.55f, false},          // forearm, the elbow straight
        // The hand: a mitten (two capsules side by side make a flat palm,
        // facing forward, fingers closed) with the thumb on its outer (+x)
        // side, thinner than the wrist seen edge on, wider seen flat.
        {1, j + 8.4f * down - glm::vec3(0.22f, 0, 0), j + 9.1f * down - glm::vec3(0.2f, 0, -0.05f), 0.3f, false},
        {1, j + 8.4f * down + glm::vec3(0.22f, 0, 0), j + 9.1f * down + glm::vec3(0.2f, 0, 0.05f), 0.3f, false},
        {1, j + 8.45f * down + glm::vec3(0.42f, 0, 0.08f), j + 8.95f * down + glm::vec3(0.62f, 0, 0.25f), 0.15f, false},
    };
}

// The bodice's cap over the shoulder: cloth, not body (no collision), a
// little larger than the sleeve's top ring (1.09 from the joint, which the
// arm's skin turns about the joint without changing), so the ring reads as
// sewn into the armhole and its open rim is never seen.
inline constexpr float kBodiceCapRadius = 1.17f;

// The collision proxy: every body part, the cloth held one thickness out.
inline BodyConstraintDesc body_proxy() {
    BodyConstraintDesc b;
    for (const BodyPart& p : body_parts()) b.capsules.push_back({p.joint, p.a, p.b, p.radius});
    b.clearance = 0.02f;
    return b;
}

// Lavapipe's frame is bound by the body's vertices (drawn twice, shaded and
// inked), so the thin parts get 20 segments around (a silhouette within 1.2%
// of the radius of the true circle, under a pixel in the close-ups) and the
// large ones (head, torso, shoulder caps) 32; the small ones (hands, eyes,
// mouth, under 0.35) 12, within 3.5% of their radius, 0.01.
inline headless::MeshData part_mesh(const glm::vec3& a, const glm::vec3& b, float r) {
    const bool large = r >= 1.0f, small = r < 0.35f; // the hand's, the eyes', the mouth's: 12 around
    const int around = large ? 32 : (small ? 12 : 20);
    return glm::length(b - a) > 0.0f ? headless::make_capsule(a, b, r, around, large ? 8 : (small ? 3 : 5))
                                     : headless::make_sphere(a, r, around, large ? 12 : 8);
}

// The skin-coloured parts posed for the arm at `raise_deg`, the way the
// proxy is posed (the same joint matrices), so mesh and proxy coincide.
inline headless::MeshData body_mesh(double raise_deg) {
    const std::array<glm::mat4, 2> joints = sleeve_joint_matrices(pose_of(raise_deg));
    headless::MeshData m;
    for (const BodyPart& p : body_parts()) {
        if (p.bodice || p.hair) continue;
        const glm::mat4& t = joints[p.joint];
        headless::append(m, part_mesh(glm::vec3(t * glm::vec4(p.a, 1.0f)), glm::vec3(t * glm::vec4(p.b, 1.0f)), p.radius));
    }
    return m;
}

// The hair and eyes, on the torso joint (still).
inline headless::MeshData hair_mesh() {
    headless::MeshData m;
    for (const BodyPart& p : body_parts()) {
        if (p.hair) headless::append(m, part_mesh(p.a, p.b, p.radius));
    }
    return m;
}

inline constexpr float kBodiceThickness = 0.03f; // the bodice drawn this far over the body's parts

// The radius of the union of the capsules `torso` (on the centre line) at
// height y; 0 outside them.
inline float torso_union_radius(std::span<const BodyPart> torso, float y) {
    float r = 0.0f;
    for (const BodyPart& p : torso) {
        const float lo = std::min(p.a.y, p.b.y), hi = std::max(p.a.y, p.b.y), R = p.radius + kBodiceThickness;
        const float off = y < lo ? lo - y : (y > hi ? y - hi : 0.0f);
        if (off < R) r = std::max(r, std::sqrt(R * R - off * off));
    }
    return r;
}

// The torso's bodice as one surface of revolution about the centre line:
// its profile the union of the chest, waist and hip capsules blurred along
// the height (a Gaussian, sigma 0.45), so its slope, and with it the
// shading's edge, changes smoothly down the torso instead of in the steps a
// union of capsules of different radii shows where they meet. The blur
// stays within 0.1 of the union: the bodice is drawn cloth, not the proxy.
inline headless::MeshData torso_bodice_mesh(std::span<const BodyPart> torso) {
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    for (const BodyPart& p : torso) {
        const float R = p.radius + kBodiceThickness;
        lo = std::min({lo, p.a.y - R, p.b.y - R});
        hi = std::max({hi, p.a.y + R, p.b.y + R});
    }
    constexpr int kRows = 48, kFine = 8 * kRows;
    constexpr float kSigma = 0.45f;
    const float step = (hi - lo) / kFine;
    std::array<float, kFine + 1> fine{};
    for (int i = 0; i <= kFine; ++i) fine[std::size_t(i)] = torso_union_radius(torso, lo + step * float(i));
    std::vector<glm::vec2> profile;
    for (int i = 0; i <= kRows; ++i) {
        const float y = lo + (hi - lo) * float(i) / kRows;
        float sum = 0.0f, weight = 0.0f;
        for (int k = 0; k <= kFine; ++k) {
            const float d = (y - (lo + step * float(k))) / kSigma;
            if (d * d > 16.0f) continue;
            const float w = std::exp(-0.5f * d * d);
            sum += w * fine[std::size_t(k)];
            weight += w;
        }
        // The ends close at the axis; near them the union's round caps.
        const bool end = i == 0 || i == kRows;
        const float union_r = torso_union_radius(torso, y);
        profile.push_back({y - lo, end ? 0.0f : std::max(sum / weight, union_r - 0.1f)});
    }
    const BodyPart& any = torso.front();
    return headless::make_lathe({any.a.x, lo, any.a.z}, {0.0f, 1.0f, 0.0f}, profile, 32);
}

// The bodice: the torso (torso_bodice_mesh), the other parts it covers, the
// shoulder caps, and between each cap and the shoulders bar a tapered
// capsule (drawn cloth only: not in the proxy, it lies on the torso's side
// of the cap, away from the sleeve), so the shoulder reads as one shape.
inline headless::MeshData bodice_mesh() {
    const glm::vec3 left{2.0f * kTorsoX - kShoulderJoint.x, kShoulderJoint.y, kShoulderJoint.z};
    headless::MeshData m = part_mesh(kShoulderJoint, kShoulderJoint, kBodiceCapRadius);
    headless::append(m, part_mesh(left, left, kBodiceCapRadius));
    std::vector<BodyPart> torso;
    for (const BodyPart& p : body_parts()) {
        if (!p.bodice) continue;
        const bool on_centre_line = p.a.x == kTorsoX && p.b.x == kTorsoX && p.a.z == p.b.z && p.a.y != p.b.y;
        if (on_centre_line) {
            torso.push_back(p);
            continue;
        }
        headless::append(m, part_mesh(p.a, p.b, p.radius + kBodiceThickness));
        if (p.a.y == p.b.y && p.a.x != p.b.x) { // the shoulders bar: bridge each end to its cap
            for (const auto& [end, cap] : {std::pair{p.a, left}, std::pair{p.b, kShoulderJoint}}) {
                const glm::vec3 axis = cap - end;
                const float length = glm::length(axis);
                headless::append(m, headless::make_lathe(end, axis / length,
                                                         headless::tapered_capsule_profile(length, p.radius + kBodiceThickness,
                                                                                           kBodiceCapRadius - 0.12f, 6),
                                                         24));
            }
        }
    }
    if (!torso.empty()) headless::append(m, torso_bodice_mesh(torso));
    return m;
}

inline SleeveDesc sleeve_desc() {
    SleeveDesc d; // the defaults, hung from the body's shoulder; lateral +x faces up once raised
    d.top_center += kShoulderJoint;
    d.skin_top_weight = 1.0f; // the top ring follows the shoulder fully, so the fold is made square to the arm (docs/fold.md#the-samples-fold)
    // The fold near the armhole, larger, strongest on the outer side and
    // reading from early in the raise (docs/fold.md#the-samples-fold).
    d.row_lengths = {0.9f, 1.9f, 1.4f};
    d.lift_ratio = 0.22f;
    d.max_fold = 5.2f;
    d.drive_curve = DriveCurve::ease_out;
    d.drive_from = glm::radians(30.0f);
    return d;
}

// The built-in sleeve's skin weight on the arm at `p` (rest, the sample's
// space): what an imported garment without a matched skin follows the arm by.
inline float skin_weight(const glm::vec3& p) {
    const SleeveDesc d = sleeve_desc();
    const float down = glm::dot(p - d.top_center, d.axis) / d.skin_blend_length;
    const float x = std::clamp(down, 0.0f, 1.0f);
    return d.skin_top_weight + (1.0f - d.skin_top_weight) * x * x * (3.0f - 2.0f * x);
}

// Every upload error with its frame and size. A non-finite patch, which the
// buffer keeps as a point that draws nothing, is an error here too: the
// garment's update went wrong, and a hole in the picture would hide it.
inline Status upload_cages(vulkan::PatchBuffer& cages, std::uint64_t frame, std::span<const Patch> patches) {
    const std::string what = "frame " + std::to_string(frame) + ": upload of " + std::to_string(patches.size()) + " patches: ";
    if (Status up = vulkan::upload(cages, frame, patches); !up) return Error{up.error().code, what + up.error().message};
    const vulkan::UploadStats st = vulkan::upload_stats(cages);
    if (st.non_finite_patches > 0) {
        return Error{ErrorCode::non_finite, what + std::to_string(st.non_finite_patches) +
                                                " not finite (the first: patch " + std::to_string(st.first_non_finite_patch) + ")"};
    }
    return {};
}

// The settings both modes draw the cloth with, seen from `eye` looking at
// `look`; each mode adds its level and views.
inline vulkan::DrawSettings view_settings(const glm::vec3& eye, const glm::vec3& look, std::uint32_t width,
                                          std::uint32_t height, float fov_deg = 40.0f) {
    vulkan::DrawSettings s;
    s.view_proj = headless::view_projection(eye, look, fov_deg, float(width) / float(height));
    s.camera_position = eye;
    s.light_direction = kLight;
    s.base_color = kCloth;
    s.width = width;
    s.height = height;
    // Ink about 2 pixels wide at 400 rows, thicker on larger pictures.
    s.outline_pixels = std::clamp(2.0f * float(height) / 400.0f, 1.5f, 6.0f);
    return s;
}

// Inside the host's rendering: the body, the hair (when given) and the
// bodice as the host's own meshes, each with its ink outline when the
// settings ink the cloth, then the garment through gregfold, from the cages
// uploaded for `frame`.
inline Status draw_scene(VkCommandBuffer cmd, const headless::MeshRenderer& host, const headless::Mesh& body,
                         const headless::Mesh& bodice, const vulkan::Renderer& renderer, const vulkan::PatchBuffer& cages,
                         std::uint64_t frame, const vulkan::DrawSettings& s, const headless::Mesh* hair = nullptr) {
    headless::draw_mesh(cmd, host, body, s.view_proj, kSkin, kLight, s.width, s.height, true);
    if (hair) headless::draw_mesh(cmd, host, *hair, s.view_proj, kHair, kLight, s.width, s.height);
    headless::draw_mesh(cmd, host, bodice, s.view_proj, kCloth, kLight, s.width, s.height);
    if (s.outline) {
        for (const headless::Mesh* m : {&body, hair, &bodice}) {
            if (m) headless::draw_mesh_ink(cmd, host, *m, s.view_proj, s.outline_color, s.outline_pixels, s.width, s.height);
        }
    }
    Result<vulkan::DrawStats> drawn = vulkan::record_draw(renderer, cmd, cages, frame, s);
    if (!drawn) return Error{drawn.error().code, "frame " + std::to_string(frame) + ": draw: " + drawn.error().message};
    return {};
}

// ---- The fold's lip line and the shadow under it. The seam (the ring of
// edges the lifting row shares with the tucking row) is known exactly, so
// the host draws it from the patches on the CPU rather than detecting it on
// screen: a camera-facing ink ribbon along the lip's edge, tapering at both
// ends of what is seen, and a dark wedge on the tucked row just below it,
// both depth-tested (the cloth in front hides them).

// (u, v) at `t` along `edge`, `inward` into the patch from it.
inline glm::vec2 edge_uv(Edge e, float t, float inward) {
    switch (e) {
    case Edge::u0: return {inward, t};
    case Edge::u1: return {1.0f - inward, t};
    case Edge::v0: return {t, inward};
    default: return {t, 1.0f - inward};
    }
}

inline float smooth_step(float e0, float e1, float x) {
    const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
    return t * t * (3.0f - 2.0f * t);
}

// The seam's fold weight nearest `p` (the seam vertices are the edges' ends).
inline float seam_weight_at(const PatchNetwork& net, const NetworkFold& fold, const glm::vec3& p) {
    float best = std::numeric_limits<float>::infinity(), w = 0.0f;
    for (const NetworkFold::Vertex& v : fold.vertices) {
        const float d = glm::length(net.patches[v.v.patch].points[v.v.point] - p);
        if (d < best) best = d, w = v.weight;
    }
    return w;
}

struct LipStrokeView {
    glm::vec3 eye;
    float world_per_pixel = 0.0f; // at unit distance from the eye: 2 tan(fov / 2) / height
    float ink_pixels = 3.0f;      // the lip line's widest
};

// One patch row of a fold's band on one side of a seam edge: the patch,
// its edge nearer the seam, and whether `t` along the seam edge runs the
// other way along it.
struct BandRow {
    const Patch* patch;
    Edge edge;
    bool flip;
};

struct SeamEdge {
    const Patch* lip;
    const Patch* tuck;
    Edge lip_edge, tuck_edge;
    // From the seam outwards, the lip's and the tuck's rows first: one row
    // each without a reach, the band's rows with one (docs/fold.md#fold-reach),
    // where the lip and the tucked cloth lie further from the seam.
    std::vector<BandRow> lip_rows, tuck_rows;
};

inline Edge opposite(Edge e) {
    switch (e) {
    case Edge::u0: return Edge::u1;
    case Edge::u1: return Edge::u0;
    case Edge::v0: return Edge::v1;
    default: return Edge::v0;
    }
}

// `rows` patch rows from patch p's edge `from` outwards, across the edges
// opposite (fewer at an open edge).
inline std::vector<BandRow> band_rows(const PatchNetwork& net, std::uint32_t p, Edge from, std::uint32_t rows) {
    std::vector<BandRow> out{{&net.patches[p], from, false}};
    while (out.size() < rows) {
        const Edge far = opposite(from);
        const SharedEdge* next = nullptr;
        for (const SharedEdge& e : net.edges) {
            if ((e.a == p && e.ea == far) || (e.b == p && e.eb == far)) next = &e;
        }
        if (!next) break;
        const bool from_a = next->a == p;
        p = from_a ? next->b : next->a;
        from = from_a ? next->eb : next->ea;
        out.push_back({&net.patches[p], from, out.back().flip != next->reversed});
    }
    return out;
}

// The band's surface at `t` along the seam edge and `s` rows out from it
// (s in [0, rows]).
inline SurfacePoint band_point(std::span<const BandRow> rows, float t, float s) {
    const std::size_t k = std::min(std::size_t(std::max(s, 0.0f)), rows.size() - 1);
    const BandRow& r = rows[k];
    const glm::vec2 uv = edge_uv(r.edge, r.flip ? 1.0f - t : t, s - float(k));
    return evaluate(*r.patch, uv.x, uv.y);
}

// The seam's edges: those a lifting-row patch shares with a tucking-row one.
inline std::vector<SeamEdge> seam_edges(const NetworkFold& fold, const PatchNetwork& net) {
    std::vector<bool> lifts(net.patches.size(), false), tucks(net.patches.size(), false);
    for (const NetworkFold::Vertex& v : fold.vertices) {
        for (const PointRef& r : v.a) lifts[r.patch] = true;
        for (const PointRef& r : v.b) tucks[r.patch] = true;
    }
    // 3 control-point steps a row. Each side's rows run in its own patch's
    // `t` (the tuck's is not turned to the lip's: the shadow finds the lip's
    // nearest point, wherever it is).
    const std::uint32_t rows = std::max<std::uint32_t>(1, fold.band_steps / 3);
    std::vector<SeamEdge> edges;
    for (const SharedEdge& e : net.edges) {
        if (lifts[e.a] && tucks[e.b]) {
            edges.push_back({&net.patches[e.a], &net.patches[e.b], e.ea, e.eb, band_rows(net, e.a, e.ea, rows), band_rows(net, e.b, e.eb, rows)});
        }
        if (lifts[e.b] && tucks[e.a]) {
            edges.push_back({&net.patches[e.b], &net.patches[e.a], e.eb, e.ea, band_rows(net, e.b, e.eb, rows), band_rows(net, e.a, e.ea, rows)});
        }
    }
    return edges;
}

constexpr int kLipSteps = 16; // samples along each seam edge

// The lip's edge at `t` along a seam edge: on the lifting row, within the
// 60% of it next to the seam, the point farthest along `down` (the arm,
// from the lifting row towards the tucking one), where the cloth turns back
// over the tuck; the seam itself where the row does not overhang. Sampled
// every 2.5% and refined by the parabola through the best three.
inline glm::vec3 lip_edge_point(const SeamEdge& e, float t, const glm::vec3& down) {
    constexpr int kSamples = 24;
    // One row: its 60% next to the seam. A band (docs/fold.md#fold-reach):
    // all its rows, the same 24 samples each, for the lip can lie rows out.
    const std::size_t rows = e.lip_rows.size();
    const float span = rows > 1 ? float(rows) : 0.6f;
    const int samples = kSamples * int(rows);
    std::vector<float> reach(std::size_t(samples) + 1);
    int best = 0;
    for (int i = 0; i <= samples; ++i) {
        reach[std::size_t(i)] = glm::dot(band_point(e.lip_rows, t, span * float(i) / float(samples)).position, down);
        if (reach[std::size_t(i)] > reach[std::size_t(best)]) best = i;
    }
    float at = float(best);
    if (best > 0 && best < samples) {
        const float a = reach[std::size_t(best - 1)], b = reach[std::size_t(best)], c = reach[std::size_t(best + 1)], curve = a - 2.0f * b + c;
        if (curve < 0.0f) at += std::clamp(0.5f * (a - c) / curve, -0.5f, 0.5f);
    }
    return band_point(e.lip_rows, t, span * at / float(samples)).position;
}

// One sample of the lip along the seam, this frame.
struct LipSample {
    glm::vec3 edge{0.0f}; // the lip's edge (lip_edge_point)
    float ink = 0.0f;     // the ink's width there, a share of the widest
    float reach = 0.0f;   // how far past the lip's edge, along the arm, its shadow falls
};

// The ink ribbon along one lip edge (kLipSteps + 1 samples): camera-facing,
// each sample's `ink` share of `ink_pixels` wide on screen, a little in front
// of its own cloth so the depth test keeps it on the lip and the cloth in
// front of it hides it. Always opaque ink, fading by narrowing to a point:
// a see-through ribbon reads as the tone under it (red on the shadow), not
// as a thinner line. Segments under kThinnestInk pixels at both ends are
// dropped: they would cover single MSAA samples here and there, dots.
constexpr float kThinnestInk = 0.5f;
inline void append_lip_ink(std::span<const LipSample> edge, const LipStrokeView& view,
                           std::vector<headless::StrokeVertex>& out) {
    glm::vec3 prev_l(0.0f), prev_r(0.0f);
    glm::vec4 prev_ink(kInk, 0.0f);
    for (std::size_t i = 0; i < edge.size(); ++i) {
        const glm::vec3 tangent = edge[std::min(i + 1, edge.size() - 1)].edge - edge[i > 0 ? i - 1 : 0].edge;
        const glm::vec3 to_eye = view.eye - edge[i].edge;
        const float dist = glm::length(to_eye);
        const float pixels = view.ink_pixels * edge[i].ink;
        const float half = 0.5f * pixels * view.world_per_pixel * dist;
        const glm::vec4 ink(kInk, 1.0f);
        glm::vec3 side = glm::cross(tangent, to_eye / dist);
        side = glm::length(side) > 1e-9f ? glm::normalize(side) * half : glm::vec3(0.0f);
        const glm::vec3 centre = edge[i].edge + to_eye / dist * 0.03f;
        const glm::vec3 l = centre - side, r = centre + side;
        if (i > 0 && std::max(pixels, view.ink_pixels * edge[i - 1].ink) >= kThinnestInk) {
            const headless::StrokeVertex pl{prev_l, prev_ink, 0.0f}, pr{prev_r, prev_ink, 0.0f}, cl{l, ink, 0.0f}, cr{r, ink, 0.0f};
            for (const headless::StrokeVertex& q : {pl, pr, cr, pl, cr, cl}) out.push_back(q);
        }
        prev_l = l;
        prev_r = r;
        prev_ink = ink;
    }
}

// The shadow under the lip: a dark tone on the tucked row, from under the
// lip (which hides the part it overhangs) to a hard edge `reach` past the
// lip's edge: a wedge, widest where the lip overhangs most, nothing where it
// does not. `bands_per_row` grid steps across each tucked row.
inline void append_lip_shadow(const SeamEdge& e, std::span<const LipSample> edge, const glm::vec3& down,
                              const LipStrokeView& view, int bands_per_row, std::vector<headless::StrokeVertex>& out) {
    // 0.6 of the tucking row; with a band, all of its rows: the tucked
    // cloth comes out from under the lip rows from the seam (a band's lip
    // edge lies past the first rows), and the shadow reaches up to 0.6 past it.
    const std::size_t rows = e.tuck_rows.size();
    const int kBands = bands_per_row * int(rows);
    const float kDepth = rows > 1 ? float(rows) : 0.6f;
    const glm::vec3 shade = kCloth * glm::vec3(0.36f, 0.30f, 0.46f);
    const auto vertex = [&](float t, float in) -> headless::StrokeVertex {
        const SurfacePoint sp = band_point(e.tuck_rows, t, in);
        const glm::vec3 p = sp.position;
        // The nearest point of the lip's edge (a polyline), so the wedge's
        // edge follows it without steps.
        glm::vec3 q = edge[0].edge;
        float q_reach = edge[0].reach, best = std::numeric_limits<float>::infinity();
        for (std::size_t i = 0; i + 1 < edge.size(); ++i) {
            const glm::vec3 d = edge[i + 1].edge - edge[i].edge;
            const float len2 = glm::dot(d, d);
            const float k = len2 > 0.0f ? std::clamp(glm::dot(p - edge[i].edge, d) / len2, 0.0f, 1.0f) : 0.0f;
            const glm::vec3 c = edge[i].edge + k * d;
            if (glm::length(p - c) < best) {
                best = glm::length(p - c), q = c, q_reach = edge[i].reach + k * (edge[i + 1].reach - edge[i].reach);
            }
        }
        // Under the lip (below < 0) the tone reaches back 2 reach, so it
        // ends with the reach, where the lip turns to the silhouette, too:
        // there the lip is too close over the tuck to hide it everywhere.
        const float below = glm::dot(p - q, down);
        // Nor where the tucked cloth turns edge-on (|n . view| under 0.3):
        // there its triangles are slivers that cover single MSAA samples, a
        // dotted trail along the silhouette.
        const float edge_on = smooth_step(0.15f, 0.3f, std::abs(glm::dot(sp.normal, glm::normalize(view.eye - p))));
        const float cut = q_reach > 1e-4f && edge_on > 1e-3f ? (below >= 0.0f ? below : -0.5f * below) / (q_reach * edge_on) : 2.0f;
        return {p + glm::normalize(view.eye - p) * 0.015f, glm::vec4(shade, 0.75f), cut};
    };
    std::vector<headless::StrokeVertex> grid(std::size_t((kLipSteps + 1) * (kBands + 1)));
    for (int i = 0; i <= kLipSteps; ++i) {
        for (int j = 0; j <= kBands; ++j) grid[std::size_t(i * (kBands + 1) + j)] = vertex(float(i) / kLipSteps, kDepth * float(j) / kBands);
    }
    // A triangle with one corner just inside the cut and the others far
    // out keeps a sliver at that corner (its share inside, (1 - c0)^2 /
    // ((c1 - c0)(c2 - c0)), under 5%): at a lone grid vertex inside, a dot
    // of one or two MSAA samples; dropped, so no dotted trails.
    const auto kept = [&](int a, int b, int c) {
        std::array<float, 3> cut{grid[std::size_t(a)].cut, grid[std::size_t(b)].cut, grid[std::size_t(c)].cut};
        std::sort(cut.begin(), cut.end());
        if (cut[0] > 1.0f) return false;
        if (cut[1] <= 1.0f) return true;
        return (1.0f - cut[0]) * (1.0f - cut[0]) >= 0.05f * (cut[1] - cut[0]) * (cut[2] - cut[0]);
    };
    for (int i = 0; i < kLipSteps; ++i) {
        for (int j = 0; j < kBands; ++j) {
            const int c = i * (kBands + 1) + j;
            for (const std::array<int, 3>& t : {std::array{c, c + kBands + 1, c + kBands + 2}, std::array{c, c + kBands + 2, c + 1}}) {
                if (!kept(t[0], t[1], t[2])) continue;
                for (int k : t) out.push_back(grid[std::size_t(k)]);
            }
        }
    }
}

// The lip sampled along every seam edge: its edge, how much it overhangs
// the seam along the arm (h), and from those the ink's width and the
// shadow's reach. The ink tapers to nothing at both ends of what is seen:
// where the lip stops overhanging (0.45 + 0.55 smoothstep(0, 0.6) of h over
// the largest h, at least 0.12; and of the fold weight), where h drops under
// kLipShown (no step shows in the outline there, so a line would float: a
// scratch) and where the seam turns away towards the silhouette
// (smoothstep(-0.05, 0.4) of the ring's outward direction towards the eye),
// so it never runs past the sleeve's outline. The shadow reaches
// kShadowReach + 0.8 h past the lip, at most 0.6, with the ink's taper along
// the lip (both ends), the drive and the fold's local amount (its weight
// over the seam's largest, from one seam vertex to the next: a ring painted
// 1 on top and 0.4 underneath casts a wedge, not an even band, where the
// lip's h, over 0.6 of the largest all round, leaves the ink its full
// width): the lip itself covers the first ~0.4 of
// it at 77-103 deg, the 0.6 makes it a patch of tone under the large lip,
// not a strip beside the line.
constexpr float kLipShown = 0.025f;  // overhang (h) below which no step shows in the outline, nor ink
constexpr float kShadowReach = 0.5f; // the shadow's least reach past the lip: under 0.4 the lip hides all but 1-2 px at 77-103 deg
inline std::vector<LipSample> sample_lip(const std::vector<SeamEdge>& edges, const PatchNetwork& net,
                                         const NetworkFold& fold, const glm::vec3& down, float drive_fade,
                                         const glm::vec3& eye) {
    std::vector<LipSample> samples(edges.size() * (kLipSteps + 1));
    std::vector<glm::vec3> seam(samples.size());
    glm::vec3 centre(0.0f);
    for (std::size_t k = 0; k < edges.size(); ++k) {
        for (int i = 0; i <= kLipSteps; ++i) {
            const float t = float(i) / kLipSteps;
            const glm::vec2 uv = edge_uv(edges[k].lip_edge, t, 0.0f);
            const std::size_t at = k * (kLipSteps + 1) + std::size_t(i);
            seam[at] = evaluate(*edges[k].lip, uv.x, uv.y).position;
            samples[at].edge = lip_edge_point(edges[k], t, down);
            centre += seam[at];
        }
    }
    centre /= float(std::max<std::size_t>(seam.size(), 1));
    // The fold's local amount along each edge, a share of the seam's
    // largest: its weight (docs/fold.md#fold-amount) from end to end.
    float heaviest = 0.0f;
    for (const NetworkFold::Vertex& v : fold.vertices) heaviest = std::max(heaviest, v.weight);
    std::vector<float> amount(samples.size(), 1.0f);
    for (std::size_t k = 0; heaviest > 0.0f && k < edges.size(); ++k) {
        const std::size_t first = k * (kLipSteps + 1);
        const float w0 = seam_weight_at(net, fold, seam[first]), w1 = seam_weight_at(net, fold, seam[first + kLipSteps]);
        for (int i = 0; i <= kLipSteps; ++i) amount[first + std::size_t(i)] = (w0 + (w1 - w0) * float(i) / kLipSteps) / heaviest;
    }
    std::vector<float> overhang(samples.size());
    float largest = 0.12f; // below this the lip is small, and drawn lighter
    for (std::size_t at = 0; at < samples.size(); ++at) {
        overhang[at] = std::max(0.0f, glm::dot(samples[at].edge - seam[at], down));
        largest = std::max(largest, overhang[at]);
    }
    for (std::size_t at = 0; at < samples.size(); ++at) {
        LipSample& s = samples[at];
        const float h = overhang[at];
        const float fold_fade = smooth_step(0.05f, 0.35f, seam_weight_at(net, fold, seam[at]));
        glm::vec3 out = s.edge - centre;
        out -= glm::dot(out, down) * down;
        const float facing = glm::length(out) > 1e-6f ? glm::dot(glm::normalize(out), glm::normalize(eye - s.edge)) : 0.0f;
        const float seen = smooth_step(-0.05f, 0.4f, facing);
        const float shown = smooth_step(kLipShown, 1.5f * kLipShown, h);
        s.ink = fold_fade * seen * shown * (0.45f + 0.55f * smooth_step(0.0f, 0.6f, h / largest));
        s.reach = drive_fade * s.ink * amount[at] * std::min(kShadowReach + 0.8f * h, 0.6f);
    }
    return samples;
}

// The ink along the network's open rims, the edges no other patch shares
// (a sleeve's cuff and its top ring): the library's inverted-hull outline
// inks silhouettes only and leaves an open tube's rim bare where it is seen
// inside the outline (the cuff against the wrist). A constant-width
// camera-facing ribbon of `pixels`, `kRimSteps` segments an edge, through
// append_lip_ink (so depth-tested the same way, the cloth in front hiding it).
// None inside the sphere `cap` (centre, radius): the bodice's shoulder cap
// covers the sleeve's top ring (0.08 under its surface), and a ribbon there
// only pokes through it in broken hairlines; the cap's own outline inks the
// armhole. The top ring (a rim within 2 cap radii of the cap's centre) is
// drawn `top_share` as wide, and tapers to nothing where the sleeve turns
// edge-on (smoothstep(0.1, 0.5) of |n . view|): drawn outline to outline at
// full weight it reads as a second line under the lip, a separate cuff.
constexpr int kRimSteps = 12;
inline void append_rim_ink(const PatchNetwork& net, const LipStrokeView& view, float pixels, const glm::vec4& cap,
                           float top_share, std::vector<headless::StrokeVertex>& out) {
    std::vector<bool> shared(net.patches.size() * 4, false);
    for (const SharedEdge& e : net.edges) {
        shared[std::size_t(e.a) * 4 + std::size_t(e.ea)] = true;
        shared[std::size_t(e.b) * 4 + std::size_t(e.eb)] = true;
    }
    LipStrokeView rim = view;
    rim.ink_pixels = pixels;
    std::array<LipSample, kRimSteps + 1> edge;
    std::array<float, kRimSteps + 1> taper{};
    for (std::size_t p = 0; p < net.patches.size(); ++p) {
        for (Edge e : {Edge::u0, Edge::u1, Edge::v0, Edge::v1}) {
            if (shared[p * 4 + std::size_t(e)]) continue;
            bool top = false;
            for (int i = 0; i <= kRimSteps; ++i) {
                const glm::vec2 uv = edge_uv(e, float(i) / kRimSteps, 0.0f);
                const SurfacePoint sp = evaluate(net.patches[p], uv.x, uv.y);
                const float from_cap = glm::length(sp.position - glm::vec3(cap));
                top = top || from_cap < 2.0f * cap.w;
                const float facing = std::abs(glm::dot(sp.normal, glm::normalize(view.eye - sp.position)));
                taper[std::size_t(i)] = smooth_step(0.1f, 0.5f, facing);
                edge[std::size_t(i)] = {sp.position, from_cap < cap.w ? 0.0f : 1.0f, 0.0f};
            }
            if (top) {
                for (int i = 0; i <= kRimSteps; ++i) edge[std::size_t(i)].ink *= top_share * taper[std::size_t(i)];
            }
            append_lip_ink(edge, rim, out);
        }
    }
}

// Appends the lip's shadow, then its ink line (triangles), for the
// garment's first seam in `net` this frame; nothing where the fold is not
// formed (the drive's smoothstep(0.2, 0.6)).
inline void append_lip_strokes(const Garment& g, const PatchNetwork& net, const LipStrokeView& view,
                               std::vector<headless::StrokeVertex>& out) {
    if (g.seams.empty() || g.drives.empty()) return;
    const NetworkFold& fold = g.seams[0].fold;
    const float drive_fade = smooth_step(0.2f, 0.6f, float(g.drives[0]));
    if (drive_fade <= 0.0f) return;
    const std::vector<SeamEdge> edges = seam_edges(fold, net);
    // Down the arm, lifting side to tucking side, from the band's far rows
    // ((fold-overhang) of docs/fold.md#overhang; the reach leaves them be): a
    // deep fold with a reach carries the first lifting row past the first
    // tucking one (fold_sleeve_quads.gltf: 1.17 against rows 0.4 long), and
    // from the first rows this turned round, the ink and the shadow on the
    // lip's far side, under it. Without a band the far rows are the first.
    glm::vec3 lips(0.0f), tucks(0.0f);
    for (const SeamEdge& e : edges) {
        for (const glm::vec3& q : e.lip_rows.back().patch->points) lips += q;
        for (const glm::vec3& q : e.tuck_rows.back().patch->points) tucks += q;
    }
    const glm::vec3 down = glm::normalize(tucks - lips);
    const std::vector<LipSample> samples = sample_lip(edges, net, fold, down, drive_fade, view.eye);
    const auto edge_of = [&](std::size_t k) { return std::span(samples).subspan(k * (kLipSteps + 1), kLipSteps + 1); };
    // The sample's stroke buffer holds 18,000 vertices and the ink lines
    // (the lip's, then the rims') come after the shadow: a band of 5 tucked
    // rows on a 16-edge ring (fold_sleeve_quads.gltf) made up to 38,000
    // shadow vertices at 12 steps a row, and the ink was cut off. The grid
    // is coarsened (12, 6, 3, then 1 step a row) until the shadow fits
    // kShadowBudget: fold_sleeve_taper.gltf's limit build (a 32-edge ring,
    // 9 tucked rows half as long) still made about 23,700 at 3 steps a row,
    // 30,800 strokes in all, and lost its lip's ink and its cuff's.
    constexpr std::size_t kShadowBudget = 12000;
    const std::size_t start = out.size();
    for (int per_row = 12;; per_row = per_row > 3 ? per_row / 2 : 1) {
        out.resize(start);
        for (std::size_t k = 0; k < edges.size(); ++k) { // the edges where the lip overhangs (about half the ring)
            const std::span<const LipSample> e = edge_of(k);
            if (std::any_of(e.begin(), e.end(), [](const LipSample& q) { return q.reach > 1e-4f; })) {
                append_lip_shadow(edges[k], e, down, view, per_row, out);
            }
        }
        if (out.size() - start <= kShadowBudget || per_row == 1) break;
    }
    for (std::size_t k = 0; k < edges.size(); ++k) append_lip_ink(edge_of(k), view, out);
}

} // namespace shoulder
