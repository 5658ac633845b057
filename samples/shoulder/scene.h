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
inline const glm::vec3 kCloth{0.86f, 0.33f, 0.42f}, kSkin{0.98f, 0.84f, 0.72f}, kLight{0.45f, 0.85f, 0.5f};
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
// (upper arm 4.4, forearm 3.6, a hand), the other arm hanging still. Each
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

inline constexpr float kTorsoX = 3.1f; // the body's centre line; the arm hangs 3.3 to the right of it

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
        {0, left + 4.4f * down, left + 8.0f * down, 0.55f, false},    // the other forearm and hand
        {0, left + 8.3f * down, left + 9.1f * down, 0.5f, false},
        {0, j, j, 0.8f, false},                                       // shoulder ball (inside the bodice's cap)
        {1, j, j + 4.4f * down, 0.72f, false},                        // upper arm, under the sleeve
        {1, j + 4.4f * down, j + 8.0f * down, 0.55f, false},          // forearm, the elbow straight
        {1, j + 8.3f * down, j + 9.1f * down, 0.5f, false},           // hand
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
// large ones (head, torso, shoulder caps) 32.
inline headless::MeshData part_mesh(const glm::vec3& a, const glm::vec3& b, float r) {
    const bool large = r >= 1.0f;
    return glm::length(b - a) > 0.0f ? headless::make_capsule(a, b, r, large ? 32 : 20, large ? 8 : 5)
                                     : headless::make_sphere(a, r, large ? 32 : 20, large ? 12 : 8);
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

// The bodice: the torso's parts and the shoulder cap, on the torso joint (still).
inline headless::MeshData bodice_mesh() {
    const glm::vec3 left{2.0f * kTorsoX - kShoulderJoint.x, kShoulderJoint.y, kShoulderJoint.z};
    headless::MeshData m = part_mesh(kShoulderJoint, kShoulderJoint, kBodiceCapRadius);
    headless::append(m, part_mesh(left, left, kBodiceCapRadius));
    for (const BodyPart& p : body_parts()) {
        if (p.bodice) headless::append(m, part_mesh(p.a, p.b, p.radius + 0.03f)); // cloth a thickness over the body
    }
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

// A garment imported from glTF (shoulder --garment): it follows the arm by
// its own skin when the file has one (skin_points on the control cage), else
// the way the built-in sleeve does (each control point turned about the
// joint by a weight that grows down the arm), and folds along the seam its
// _FOLD weights mark (gregfold/network_fold.h), the row nearer the shoulder
// lifting. No area step: the drift is reported.
struct ImportedGarment {
    PatchNetwork rest, network;
    ConnectPlan plan;
    NetworkFold fold;
    bool folds = false;
    // With a skin in the file: its joints drive the cage; joints whose name
    // contains "arm" turn with the sample's arm, the rest stay.
    std::vector<PointSkin> skin;
    std::vector<bool> joint_is_arm;
    std::vector<glm::mat4> joint_matrices;
};

inline float skin_weight(const glm::vec3& p) {
    const SleeveDesc d = sleeve_desc();
    const float down = glm::dot(p - d.top_center, d.axis) / d.skin_blend_length;
    const float x = std::clamp(down, 0.0f, 1.0f);
    return d.skin_top_weight + (1.0f - d.skin_top_weight) * x * x * (3.0f - 2.0f * x);
}

inline Status update_imported(ImportedGarment& g, double raise_deg) {
    const float angle = float(glm::radians(raise_deg));
    if (!g.skin.empty()) {
        const glm::mat4 arm = glm::translate(glm::mat4(1.0f), kShoulderJoint) *
                              glm::rotate(glm::mat4(1.0f), angle, glm::vec3(0, 0, 1)) *
                              glm::translate(glm::mat4(1.0f), -kShoulderJoint);
        for (std::size_t j = 0; j < g.joint_matrices.size(); ++j) g.joint_matrices[j] = g.joint_is_arm[j] ? arm : glm::mat4(1.0f);
        if (Status s = skin_points(g.rest.patches, g.skin, g.joint_matrices, g.network.patches); !s) return s;
    } else for (std::size_t p = 0; p < g.rest.patches.size(); ++p) {
        for (int k = 0; k < kPatchPoints; ++k) {
            const glm::vec3 q = g.rest.patches[p].points[std::size_t(k)] - kShoulderJoint;
            const float a = skin_weight(g.rest.patches[p].points[std::size_t(k)]) * angle;
            const float c = std::cos(a), s = std::sin(a);
            g.network.patches[p].points[std::size_t(k)] = kShoulderJoint + glm::vec3(c * q.x - s * q.y, s * q.x + c * q.y, q.z);
        }
    }
    if (g.folds) {
        if (Status s = apply_fold(g.network, g.fold, raise_deg / 180.0); !s) return s;
    }
    Result<ConnectReport> r = connect_all(g.network, g.plan);
    if (!r) return r.error();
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
    return drawn ? Status{} : Status{drawn.error()};
}

// ---- The fold's lip line and the shadow under it. The seam (the ring of
// edges the lifting row shares with the tucking row) is known exactly, so
// the host draws it from the patches on the CPU rather than detecting it on
// screen: a camera-facing ink ribbon along the seam, tapering where the fold
// fades out around the arm, and a soft dark band on the tucked row just
// below it, both depth-tested (the cloth in front hides them).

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

// Appends the seam's ink ribbon and shadow band (triangles) for the
// garment's first seam in `net`, this frame; nothing where the fold is not
// formed. Fades: width and darkness go with smoothstep(0.2, 0.6) of the
// drive and smoothstep(0.1, 0.6) of the fold weight around the arm.
struct SeamEdge {
    const Patch* lip;
    const Patch* tuck;
    Edge lip_edge, tuck_edge;
};

// The seam's edges: those a lifting-row patch shares with a tucking-row one.
inline std::vector<SeamEdge> seam_edges(const NetworkFold& fold, const PatchNetwork& net) {
    std::vector<bool> lifts(net.patches.size(), false), tucks(net.patches.size(), false);
    for (const NetworkFold::Vertex& v : fold.vertices) {
        for (const PointRef& r : v.a) lifts[r.patch] = true;
        for (const PointRef& r : v.b) tucks[r.patch] = true;
    }
    std::vector<SeamEdge> edges;
    for (const SharedEdge& e : net.edges) {
        if (lifts[e.a] && tucks[e.b]) edges.push_back({&net.patches[e.a], &net.patches[e.b], e.ea, e.eb});
        if (lifts[e.b] && tucks[e.a]) edges.push_back({&net.patches[e.b], &net.patches[e.a], e.eb, e.ea});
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
    constexpr float kReach = 0.6f;
    float reach[kSamples + 1];
    int best = 0;
    for (int i = 0; i <= kSamples; ++i) {
        const glm::vec2 uv = edge_uv(e.lip_edge, t, kReach * float(i) / kSamples);
        reach[i] = glm::dot(evaluate(*e.lip, uv.x, uv.y).position, down);
        if (reach[i] > reach[best]) best = i;
    }
    float at = float(best);
    if (best > 0 && best < kSamples) {
        const float a = reach[best - 1], b = reach[best], c = reach[best + 1], curve = a - 2.0f * b + c;
        if (curve < 0.0f) at += std::clamp(0.5f * (a - c) / curve, -0.5f, 0.5f);
    }
    const glm::vec2 uv = edge_uv(e.lip_edge, t, kReach * at / kSamples);
    return evaluate(*e.lip, uv.x, uv.y).position;
}

// The ink ribbon along one lip edge (`edge`, kLipSteps + 1 points):
// camera-facing, `ink_pixels` wide on screen where the fold is full,
// narrowing to nothing where it fades.
inline void append_lip_ink(std::span<const glm::vec3> edge, std::span<const float> fade, const LipStrokeView& view,
                           std::vector<headless::StrokeVertex>& out) {
    const glm::vec4 ink(kInk, 1.0f);
    glm::vec3 prev_l(0.0f), prev_r(0.0f);
    for (std::size_t i = 0; i < edge.size(); ++i) {
        const glm::vec3 tangent = edge[std::min(i + 1, edge.size() - 1)] - edge[i > 0 ? i - 1 : 0];
        const glm::vec3 to_eye = view.eye - edge[i];
        const float dist = glm::length(to_eye);
        const float half = 0.5f * view.ink_pixels * view.world_per_pixel * dist * fade[i];
        glm::vec3 side = glm::cross(tangent, to_eye / dist);
        side = glm::length(side) > 1e-9f ? glm::normalize(side) * half : glm::vec3(0.0f);
        const glm::vec3 centre = edge[i] + to_eye / dist * 0.04f; // in front of its own cloth
        const glm::vec3 l = centre - side, r = centre + side;
        if (i > 0) {
            for (const glm::vec3& q : {prev_l, prev_r, r, prev_l, r, l}) out.push_back({q, ink, 0.0f});
        }
        prev_l = l;
        prev_r = r;
    }
}

// The shadow under the lip: a dark tone on the tucked row, from under the
// lip to a hard edge just past it; the lip hides the part it overhangs.
inline void append_lip_shadow(const SeamEdge& e, std::span<const glm::vec3> edge, std::span<const float> fade,
                              const glm::vec3& down, const LipStrokeView& view, std::vector<headless::StrokeVertex>& out) {
    constexpr int kBands = 6;
    constexpr float kDepth = 0.6f;
    const glm::vec3 shade = kCloth * glm::vec3(0.36f, 0.30f, 0.46f);
    const auto vertex = [&](float t, float in) -> headless::StrokeVertex {
        const glm::vec2 uv = edge_uv(e.tuck_edge, t, in);
        const glm::vec3 p = evaluate(*e.tuck, uv.x, uv.y).position;
        // The nearest point of the lip's edge (a polyline), so the band's
        // edge follows it without steps.
        glm::vec3 q = edge[0];
        float q_fade = fade[0], best = std::numeric_limits<float>::infinity();
        for (std::size_t i = 0; i + 1 < edge.size(); ++i) {
            const glm::vec3 d = edge[i + 1] - edge[i];
            const float len2 = glm::dot(d, d);
            const float k = len2 > 0.0f ? std::clamp(glm::dot(p - edge[i], d) / len2, 0.0f, 1.0f) : 0.0f;
            const glm::vec3 c = edge[i] + k * d;
            if (glm::length(p - c) < best) best = glm::length(p - c), q = c, q_fade = fade[i] + k * (fade[i + 1] - fade[i]);
        }
        // A hard-edged band, as cel shading draws a cast shadow: 0.35 deep
        // past the lip where the fold is full, narrowing with it.
        const float below = glm::dot(p - q, down);
        const float cut = q_fade > 0.0f ? below / (0.35f * q_fade) : 2.0f;
        return {p + glm::normalize(view.eye - p) * 0.03f, glm::vec4(shade, 0.75f), cut};
    };
    std::array<headless::StrokeVertex, (kLipSteps + 1) * (kBands + 1)> grid;
    for (int i = 0; i <= kLipSteps; ++i) {
        for (int j = 0; j <= kBands; ++j) grid[std::size_t(i * (kBands + 1) + j)] = vertex(float(i) / kLipSteps, kDepth * float(j) / kBands);
    }
    for (int i = 0; i < kLipSteps; ++i) {
        for (int j = 0; j < kBands; ++j) {
            const int c = i * (kBands + 1) + j;
            for (int k : {c, c + kBands + 1, c + kBands + 2, c, c + kBands + 2, c + 1}) out.push_back(grid[std::size_t(k)]);
        }
    }
}

// Appends the lip's shadow band, then its ink line (triangles), for the
// garment's first seam in `net` this frame; nothing where the fold is not
// formed: both fade with smoothstep(0.2, 0.6) of the drive and
// smoothstep(0.1, 0.6) of the fold weight around the arm.
inline void append_lip_strokes(const Garment& g, const PatchNetwork& net, const LipStrokeView& view,
                               std::vector<headless::StrokeVertex>& out) {
    if (g.seams.empty() || g.drives.empty()) return;
    const NetworkFold& fold = g.seams[0].fold;
    const float drive_fade = smooth_step(0.2f, 0.6f, float(g.drives[0]));
    if (drive_fade <= 0.0f) return;
    const std::vector<SeamEdge> edges = seam_edges(fold, net);
    glm::vec3 lips(0.0f), tucks(0.0f);
    for (const SeamEdge& e : edges) {
        for (const glm::vec3& q : e.lip->points) lips += q;
        for (const glm::vec3& q : e.tuck->points) tucks += q;
    }
    const glm::vec3 down = glm::normalize(tucks - lips);
    std::vector<glm::vec3> lip_edges(edges.size() * (kLipSteps + 1));
    std::vector<float> fades(lip_edges.size());
    for (std::size_t k = 0; k < edges.size(); ++k) {
        for (int i = 0; i <= kLipSteps; ++i) {
            const float t = float(i) / kLipSteps;
            const glm::vec2 uv = edge_uv(edges[k].lip_edge, t, 0.0f);
            const glm::vec3 on_seam = evaluate(*edges[k].lip, uv.x, uv.y).position;
            lip_edges[k * (kLipSteps + 1) + std::size_t(i)] = lip_edge_point(edges[k], t, down);
            fades[k * (kLipSteps + 1) + std::size_t(i)] = drive_fade * smooth_step(0.1f, 0.6f, seam_weight_at(net, fold, on_seam));
        }
    }
    const auto span_of = [&](auto& v, std::size_t k) { return std::span(v).subspan(k * (kLipSteps + 1), kLipSteps + 1); };
    for (std::size_t k = 0; k < edges.size(); ++k) {
        append_lip_shadow(edges[k], span_of(lip_edges, k), span_of(fades, k), down, view, out);
    }
    for (std::size_t k = 0; k < edges.size(); ++k) append_lip_ink(span_of(lip_edges, k), span_of(fades, k), view, out);
}

} // namespace shoulder
