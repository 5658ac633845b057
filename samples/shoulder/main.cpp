// shoulder: the sample shoulder scene, headless by default.
//
// A figure of anime proportions, drawn by the sample itself as ordinary
// meshes (the way a host engine draws its own geometry), its left arm
// (on the viewer's right: the figure faces the camera) wearing a sleeve of 8 x 3 Gregory patches drawn by gregfold::vulkan. The
// arm rises and falls; the sleeve is the core's garment runtime
// (gregfold/garment.h): the sample hands it the arm's two joint matrices a
// frame, and it skins the cage, folds the ring seam near the shoulder by the
// raise (the upper row lifts and overhangs, the row below tucks in under it,
// deepest on the outer side of the arm), keeps the cloth outside the body's
// capsules (the drawn ones), holds the area and reconnects every edge G1.
//
//   shoulder [--out DIR] [--frames N] [--size WxH] [--write-every N] [--level L] [--dump-patches DIR]
//            [--garment FILE [--joint-map FILE_JOINT=BODY_JOINT,...] [--fit SCALE,X,Y,Z]] [--trim-heap]
//            [--write-on-loop]
//   shoulder --window [--garment FILE [...]] [--exit-after N] [--validate] [--keys KEYS] [--screenshot FILE]
//   shoulder --help    (the options and the window's keys: options.cpp, window_keys.h)
//
// Writes DIR/frames/frame_NNN.png, DIR/contact_sheet.png (the fold forming
// over the motion, the seed's fig. 5.1, and seen along the seam, fig. 2.3),
// DIR/closeup_sheet.png (the shoulder at 0, 90, 135, 180 degrees),
// DIR/seam_correction.png (the seed's two-patch seam without and with the
// correction, figs. 5.2 / 5.3) and prints per frame: max G1 error (deg), area
// drift (%), the nearest control point and surface sample to the body, the
// surface's penetration (%), CPU update time (us), frame time (ms).
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include <gregfold/body.h>
#include <gregfold/fold.h>
#include <gregfold/fold_measure.h>
#include <gregfold/garment.h>
#include <gregfold/measure.h>
#include <gregfold/network.h>
#include <gregfold/network_json.h>
#include <gregfold/garment_builder.h>
#include <gregfold/gltf.h>
#include <gregfold/sleeve.h>
#include <gregfold/vulkan/renderer.h>

#include "bitmap_font.h"
#include "device.h"
#include "frame_writer.h"
#include "image_io.h"
#include "mesh_renderer.h"
#include "options.h"
#include "render_target.h"
#include "scene.h"
#include "shapes.h"
#include "vk_check.h"
#include "window_garment.h"

using namespace gregfold;
using namespace shoulder;
using Clock = std::chrono::steady_clock;

namespace {

constexpr double kLargestFold = 2.0; // fold amount t at a fully raised arm (180 degrees)

Result<PatchNetwork> fold_network(const TwoPatchFold& rest, double t, const SeedFoldOptions& opts) {
    Result<SeedFoldResult> f = apply_seed_fold(rest, t, opts);
    if (!f) return f.error();
    return PatchNetwork{{f.value().s0, f.value().s1}, {{0, Edge::u1, 1, Edge::u0, false}}};
}

double total_area(const PatchNetwork& net) {
    double a = 0.0;
    for (const Patch& p : net.patches) a += patch_area(p);
    return a;
}

// Tiles equally sized images into a grid, `columns` wide, with a border.
headless::Image contact_sheet(const std::vector<headless::Image>& tiles, int columns) {
    const int rows = int((tiles.size() + std::size_t(columns) - 1) / std::size_t(columns));
    const std::uint32_t tw = tiles[0].width, th = tiles[0].height, pad = 6;
    headless::Image sheet;
    sheet.width = std::uint32_t(columns) * (tw + pad) + pad;
    sheet.height = std::uint32_t(rows) * (th + pad) + pad;
    sheet.rgba.assign(std::size_t(sheet.width) * sheet.height * 4, 40);
    for (std::size_t i = 0; i < tiles.size(); ++i) {
        const std::uint32_t x0 = pad + std::uint32_t(i % std::size_t(columns)) * (tw + pad);
        const std::uint32_t y0 = pad + std::uint32_t(i / std::size_t(columns)) * (th + pad);
        for (std::uint32_t y = 0; y < th; ++y) {
            std::memcpy(&sheet.rgba[(std::size_t(y0 + y) * sheet.width + x0) * 4], &tiles[i].rgba[std::size_t(y) * tw * 4],
                        std::size_t(tw) * 4);
        }
    }
    for (std::size_t i = 3; i < sheet.rgba.size(); i += 4) sheet.rgba[i] = 255;
    return sheet;
}

// What the headless run draws with: the host's device and offscreen target,
// gregfold's renderer and cages, and the body as the host's own mesh.
// One offscreen target and the pipelines made for its sample count.
struct TargetPass {
    headless::Target* target = nullptr;
    vulkan::Renderer* renderer = nullptr;
    headless::MeshRenderer host;
};

struct Gpu {
    headless::Device* device = nullptr;
    // MSAA costs lavapipe about 3.5x a frame at 1280x720 (13 -> 50 ms, at
    // 2 samples as at 4), so only the pictures written are antialiased
    // (kSamples); the frames that are only timed draw single-sampled.
    TargetPass aliased, antialiased;
    vulkan::PatchBuffer* cages = nullptr;
    headless::Mesh body;   // the skin-coloured parts, rewritten for each pose
    headless::Mesh bodice; // on the torso joint: made once
    headless::Mesh hair;   // hair and eyes, on the torso joint: made once
    headless::Buffer strokes; // the fold lip's ink and shadow triangles, rewritten for each picture
    std::vector<headless::StrokeVertex> stroke_vertices;
    const Garment* garment = nullptr; // the garment whose first seam's lip is inked; null for one without a seam
    std::uint64_t frame_index = 0; // one a picture: the cages' frame slot
    headless::Image picture;       // the motion's frames, read back into one image (no allocation a frame)
    float level = 0.0f;            // tessellation level; 0: adaptive, kPixelsPerSegment on screen
    float low_level = 0.0f, high_level = 0.0f; // the last picture's edge levels, fewest and most
};

// MSAA: the samples of the pictures written.
constexpr VkSampleCountFlagBits kSamples = VK_SAMPLE_COUNT_4_BIT;
// Whole triangles; a frame needs at most about 11,200: the shadow 1,152 an
// overhanging seam edge, the lip's ink 96 a seam edge, the rim 72 an open edge
// (an imported garment's shadow is coarsened to fit 12,000, append_lip_strokes:
// 12,600 strokes in all at most on tests/data/fold_sleeve_taper.gltf).
constexpr std::size_t kMaxStrokeVertices = 3 * 6000;
// The rim's ink ribbon over the outline's width: centred on the rim, so on
// the silhouette about half of it shows past the cloth, as wide as the outline.
constexpr float kRimInk = 1.8f;

// Adaptive tessellation: about this many pixels a segment along every edge.
constexpr float kPixelsPerSegment = 6.0f;
constexpr float kLargestLevel = 64.0f; // the renderer's default max_tess_level

// The level gregory.tesc gives a patch edge under adaptive tessellation,
// computed the same way on the CPU (the GPU does not report its levels):
// the projected length of the edge's four boundary points over the pixels
// a segment, rounded up and clamped; off-screen or non-finite, the largest.
float adaptive_edge_level(const vulkan::DrawSettings& s, const Patch& p, const int (&edge)[4]) {
    glm::vec2 screen[4];
    for (int i = 0; i < 4; ++i) {
        const glm::vec4 c = s.view_proj * glm::vec4(p.points[std::size_t(edge[i])], 1.0f);
        if (!(c.w > 1e-6f)) return kLargestLevel;
        screen[i] = (glm::vec2(c) / c.w * 0.5f + 0.5f) * glm::vec2(float(s.width), float(s.height));
    }
    const float len = (glm::length(screen[0] - screen[1]) + glm::length(screen[2] - screen[3])) +
                      glm::length(screen[1] - screen[2]);
    if (!std::isfinite(len)) return kLargestLevel;
    return std::clamp(std::ceil(len / kPixelsPerSegment), 1.0f, kLargestLevel);
}

// The fewest and most segments any edge of the network gets in this view.
void note_levels(Gpu& g, const PatchNetwork& net, const vulkan::DrawSettings& s) {
    if (s.tess_level > 0.0f) {
        g.low_level = g.high_level = s.tess_level;
        return;
    }
    static constexpr int kEdges[4][4] = {{0, 4, 8, 12}, {0, 1, 2, 3}, {3, 7, 11, 15}, {12, 13, 14, 15}};
    g.low_level = kLargestLevel;
    g.high_level = 1.0f;
    for (const Patch& p : net.patches) {
        for (const auto& e : kEdges) {
            const float l = adaptive_edge_level(s, p, e);
            g.low_level = std::min(g.low_level, l);
            g.high_level = std::max(g.high_level, l);
        }
    }
}

Status create_pass(headless::Device& d, std::uint32_t width, std::uint32_t height, VkSampleCountFlagBits samples,
                   TargetPass& p) {
    Result<headless::Target*> target = headless::create_target(d, width, height, samples);
    if (!target) return target.error();
    p.target = target.value();
    Result<vulkan::Renderer*> renderer = headless::create_renderer_for(d, *p.target);
    if (!renderer) return renderer.error();
    p.renderer = renderer.value();
    Result<headless::MeshRenderer> host =
        headless::create_mesh_renderer(d, p.target->color_format, p.target->depth_format, true, samples);
    if (!host) return host.error();
    p.host = host.value();
    return {};
}

void destroy_pass(headless::Device& d, TargetPass& p) {
    headless::destroy_mesh_renderer(d, p.host);
    vulkan::destroy_renderer(p.renderer);
    headless::destroy_target(d, p.target);
    p = TargetPass{};
}

// `patches`: the most any picture uploads (the garment's, or the seed's two).
Status create_gpu(Gpu& g, const Options& opt, std::uint32_t patches) {
    const std::uint32_t width = opt.width, height = opt.height;
    g.level = opt.level;
    headless::DeviceOptions options;
    options.validation = false;
    options.keep_heap_on_cpu_device = opt.keep_heap;
    Result<headless::Device*> device = headless::create_device(options);
    if (!device) return device.error();
    g.device = device.value();
    headless::Device& d = *g.device;
    HOST_TRY(create_pass(d, width, height, VK_SAMPLE_COUNT_1_BIT, g.aliased));
    HOST_TRY(create_pass(d, width, height, kSamples, g.antialiased));
    Result<vulkan::PatchBuffer*> cages = vulkan::create_patch_buffer(d.context(), {std::max(patches, 2u), 2});
    if (!cages) return cages.error();
    g.cages = cages.value();
    const headless::MeshData body = body_mesh(0.0);
    Result<headless::Mesh> body_gpu = headless::create_mesh(d, body.vertices, body.indices);
    if (!body_gpu) return body_gpu.error();
    g.body = body_gpu.value();
    const headless::MeshData bodice = bodice_mesh();
    Result<headless::Mesh> bodice_gpu = headless::create_mesh(d, bodice.vertices, bodice.indices);
    if (!bodice_gpu) return bodice_gpu.error();
    g.bodice = bodice_gpu.value();
    const headless::MeshData hair = hair_mesh();
    Result<headless::Mesh> hair_gpu = headless::create_mesh(d, hair.vertices, hair.indices);
    if (!hair_gpu) return hair_gpu.error();
    g.hair = hair_gpu.value();
    Result<headless::Buffer> strokes =
        headless::create_buffer(d, kMaxStrokeVertices * sizeof(headless::StrokeVertex), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    if (!strokes) return strokes.error();
    g.strokes = strokes.value();
    g.stroke_vertices.reserve(kMaxStrokeVertices);
    return {};
}

void destroy_gpu(Gpu& g) {
    if (!g.device) return;
    headless::Device& d = *g.device;
    headless::destroy_mesh(d, g.body);
    headless::destroy_mesh(d, g.bodice);
    headless::destroy_mesh(d, g.hair);
    headless::destroy_buffer(d, g.strokes);
    vulkan::destroy_patch_buffer(g.cages);
    destroy_pass(d, g.aliased);
    destroy_pass(d, g.antialiased);
    headless::destroy_device(g.device);
    g = Gpu{};
}

// Where a picture is seen from, and how the cloth is shaded.
struct View {
    glm::vec3 eye, look;
    vulkan::Shading shading = vulkan::Shading::cel;
    float fov_deg = 28.0f; // long lens: little perspective distortion of the body's proportions
    bool body = true;      // false: the cloth alone (the seed's two patches)
};

// What a picture must hold: spheres (a point and a radius).
struct Bound {
    glm::vec3 centre;
    float radius;
};

// The camera turned `azimuth` degrees from the front (+z) towards the arm's
// side (+x), raised `elevation`, `fov_deg` tall at `aspect`, placed as near
// as it can be with every bound inside the picture and `margin` (a share of
// the half-picture) spare on each side: looking at the middle of the
// bounds as the camera sees them, as far back as the bound that needs the
// most room asks (its offset over the half-angle's tangent, plus its depth
// towards the eye, so perspective does not push it out).
View framed_view(std::span<const Bound> bounds, float azimuth, float elevation, float fov_deg, float aspect,
                 float margin = 0.05f) {
    const float az = glm::radians(azimuth), el = glm::radians(elevation);
    const glm::vec3 back{std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el)};
    const glm::vec3 right = glm::normalize(glm::cross(-back, glm::vec3(0, 1, 0))), up = glm::cross(right, -back);
    glm::vec2 lo(std::numeric_limits<float>::infinity()), hi(-lo);
    float depth = 0.0f;
    for (const Bound& b : bounds) {
        const glm::vec2 q(glm::dot(b.centre, right), glm::dot(b.centre, up));
        lo = glm::min(lo, q - b.radius);
        hi = glm::max(hi, q + b.radius);
        depth += glm::dot(b.centre, back) / float(bounds.size());
    }
    const glm::vec2 mid = 0.5f * (lo + hi);
    glm::vec3 look = mid.x * right + mid.y * up + depth * back;
    const float tan_v = std::tan(glm::radians(0.5f * fov_deg)) * (1.0f - margin), tan_h = tan_v * aspect;
    float distance = 0.0f;
    const auto fit_distance = [&] {
        distance = 0.0f;
        for (const Bound& b : bounds) {
            const glm::vec3 rel = b.centre - look;
            const float toward = glm::dot(rel, back);
            distance = std::max({distance, toward + (std::abs(glm::dot(rel, right)) + b.radius) / tan_h,
                                 toward + (std::abs(glm::dot(rel, up)) + b.radius) / tan_v});
        }
    };
    fit_distance();
    // Perspective spreads the near bounds more than the far ones: centre the
    // bounds as the camera sees them (their extents over their depth), a few
    // times, each time fitting the distance again.
    for (int pass = 0; pass < 4; ++pass) {
        const glm::vec3 eye = look + distance * back;
        glm::vec2 seen_lo(std::numeric_limits<float>::infinity()), seen_hi(-seen_lo);
        for (const Bound& b : bounds) {
            const glm::vec3 rel = b.centre - eye;
            const float ahead = std::max(glm::dot(rel, -back), 1e-3f);
            const glm::vec2 q = glm::vec2(glm::dot(rel, right), glm::dot(rel, up)) / ahead;
            seen_lo = glm::min(seen_lo, q - b.radius / ahead);
            seen_hi = glm::max(seen_hi, q + b.radius / ahead);
        }
        const glm::vec2 off = 0.5f * (seen_lo + seen_hi) * distance;
        look += off.x * right + off.y * up;
        fit_distance();
    }
    View v{look + distance * back, look};
    v.fov_deg = fov_deg;
    return v;
}

// The figure's parts posed at `raise_deg` as bounds: the head and hair, the
// shoulders, and the raised arm (shoulder to hand); `arm_only`: the raised
// arm, and the shoulder it hangs from, alone.
void add_figure_bounds(double raise_deg, bool arm_only, std::vector<Bound>& out) {
    const std::array<glm::mat4, 2> joints = sleeve_joint_matrices(pose_of(raise_deg));
    for (const BodyPart& p : body_parts()) {
        const bool head = p.a.y > -2.0f && p.joint == 0 && !p.bodice;
        if (arm_only ? p.joint != 1 : !(p.joint == 1 || head)) continue;
        const glm::mat4& t = joints[p.joint];
        for (const glm::vec3& q : {p.a, p.b}) out.push_back({glm::vec3(t * glm::vec4(q, 1.0f)), p.radius});
    }
    out.push_back({kShoulderJoint, kBodiceCapRadius});
    if (!arm_only) out.push_back({glm::vec3(2.0f * kTorsoX - kShoulderJoint.x, kShoulderJoint.y, kShoulderJoint.z), kBodiceCapRadius});
}

// Three-quarter from the front and the body's other side (so the fold,
// deepest on the arm's outer side, which faces up and then towards the head
// as the arm rises, faces the camera where it is largest), 35 degrees round
// (the arm sweeps across the picture and away, not flat in it; further
// round, the head, nearer the camera, covers more of the raised sleeve: at
// 180 degrees it already hides the lip's inner end), 12 degrees above, a
// 28-degree lens (little perspective distortion of the body's proportions).
constexpr float kThreeQuarterAzimuth = -35.0f, kThreeQuarterElevation = 12.0f, kLens = 28.0f;
constexpr float kPictureAspect = 1.6f; // the pictures' width over height by default (640 x 400)

// The motion's camera: one for every raise, framing the head and the arm
// (sleeve and hand) over the whole sweep, 0 to 180 degrees every 10, so no
// raise crops them.
View motion_view() {
    std::vector<Bound> bounds;
    for (int raise = 0; raise <= 180; raise += 10) add_figure_bounds(raise, false, bounds);
    return framed_view(bounds, kThreeQuarterAzimuth, kThreeQuarterElevation, kLens, kPictureAspect);
}

const View kThreeQuarterView = motion_view();
const View kSeamView{{4.6f, 4.2f, 3.5f}, {3.2f, 0.0f, -1.5f}, vulkan::Shading::cel, 40.0f, false}; // the seed's two patches

// Renders one picture of the scene into `out`; returns the frame time in ms.
// Antialiased (MSAA) unless `aliased`: the motion's frames that are timed but not written.
Result<double> render_picture(Gpu& g, const PatchNetwork& net, double raise_deg, const View& view, headless::Image& out,
                              bool aliased = false) {
    const TargetPass& pass = aliased ? g.aliased : g.antialiased;
    const Clock::time_point t0 = Clock::now();
    headless::Target& t = *pass.target;
    headless::update_mesh(g.body, body_mesh(raise_deg).vertices);
    HOST_TRY(upload_cages(*g.cages, g.frame_index, net.patches));
    vulkan::DrawSettings s = view_settings(view.eye, view.look, t.width, t.height, view.fov_deg);
    s.tess_level = g.level;
    s.pixels_per_segment = kPixelsPerSegment;
    s.shading = view.shading;
    note_levels(g, net, s);
    s.outline = view.shading == vulkan::Shading::cel; // ink lines on silhouettes and the fold's lip
    g.stroke_vertices.clear();
    if (view.body && s.outline) {
        const LipStrokeView lip{view.eye, 2.0f * std::tan(glm::radians(0.5f * view.fov_deg)) / float(t.height),
                                2.2f * s.outline_pixels};
        if (g.garment && net.patches.size() == g.garment->network.patches.size()) {
            append_lip_strokes(*g.garment, net, lip, g.stroke_vertices);
        }
        // The top ring's ink fades in with the raise (from 103 deg, where it
        // leaves the cap) and stays at 45% of the rim's width, under the lip's.
        const float top_share = 0.45f * smooth_step(103.0f, 130.0f, float(raise_deg));
        append_rim_ink(net, lip, kRimInk * s.outline_pixels, glm::vec4(kShoulderJoint, kBodiceCapRadius), top_share,
                       g.stroke_vertices);
        g.stroke_vertices.resize(std::min(g.stroke_vertices.size(), kMaxStrokeVertices));
        std::memcpy(g.strokes.mapped, g.stroke_vertices.data(), g.stroke_vertices.size() * sizeof(headless::StrokeVertex));
    }
    const auto stroke_count = std::uint32_t(g.stroke_vertices.size());
    const Status ok = headless::render(*g.device, t, kBackground, [&](VkCommandBuffer cmd) -> Status {
        if (view.body) {
            HOST_TRY(draw_scene(cmd, pass.host, g.body, g.bodice, *pass.renderer, *g.cages, g.frame_index, s, &g.hair));
            headless::draw_strokes(cmd, pass.host, g.strokes, stroke_count, s.view_proj, t.width, t.height);
            return Status{};
        }
        Result<vulkan::DrawStats> drawn = vulkan::record_draw(*pass.renderer, cmd, *g.cages, g.frame_index, s);
        if (!drawn) return Error{drawn.error().code, "draw: " + drawn.error().message};
        return Status{};
    });
    ++g.frame_index;
    if (!ok) return Error{ok.error().code, "render failed: " + ok.error().message, ok.error().api_result};
    headless::copy_pixels(t, out);
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// The garment the arm wears, through the core's garment runtime (skin, fold
// driven by the raise, body proxy, area hold, reconnection): the built-in
// sleeve, or one imported from glTF and placed on the body (window_garment.h).
struct WornGarment {
    Garment sleeve;
    SampleGarment imported;
    bool use_import = false;
    double rest_area = 0.0;
    std::vector<Capsule> proxy;      // body_proxy(), for the figures of either garment
    std::vector<PosedCapsule> posed; // this frame's
    SurfaceSampler sampler;          // level 16: 17 x 17 samples a patch
    FoldMeasure fold_measure;        // the worn garment's overhang and layered share (docs/fold.md#the-fold-on-a-body)

    // The fold's figures where the garment has a seam (on 1,600 patches the
    // layered share costs a loaded lavapipe machine seconds a frame).
    bool measure_fold = false;

    const Garment& worn() const { return use_import ? imported.garment : sleeve; }

    PatchNetwork& network() { return use_import ? imported.garment.network : sleeve.network; }
};

Status set_up_garment(const Options& opt, WornGarment& g) {
    Result<Sleeve> made = make_sleeve(sleeve_desc());
    if (!made) return made.error();
    const BodyConstraintDesc body = body_proxy();
    Result<Garment> garment = garment_from_sleeve(made.value(), body);
    if (!garment) return garment.error();
    g.sleeve = std::move(garment.value());
    g.use_import = !opt.garment.empty();
    if (g.use_import) {
        Result<SampleGarment> imported = import_garment_on_body(opt.garment, placement_options(opt));
        if (!imported) return imported.error();
        g.imported = std::move(imported.value());
        std::printf("shoulder: garment %s\n", g.imported.description.c_str());
        for (const std::string& line : g.imported.placement) std::printf("shoulder: %s\n", line.c_str());
        Result<GarmentFrame> rest = update_sample_garment(g.imported, 0.0, true);
        if (!rest) return Error{rest.error().code, "the garment at rest: " + rest.error().message};
        std::printf("shoulder: %s\n", describe(measure_on_arm(g.imported.garment.network, 0.0)).c_str());
    }
    g.rest_area = total_area(g.use_import ? g.imported.garment.rest : g.sleeve.rest);
    g.proxy = body.capsules;
    g.posed.resize(g.proxy.size());
    Result<SurfaceSampler> sampler = make_surface_sampler(g.network().patches.size(), 17);
    if (!sampler) return sampler.error();
    g.sampler = std::move(sampler.value());
    Result<FoldMeasure> fold = make_fold_measure(g.worn(), 17);
    if (!fold && !g.use_import) return fold.error();
    // An imported garment whose seam the measure cannot follow still runs.
    if (!fold) std::printf("shoulder: no fold figures: %s\n", fold.error().message.c_str());
    else g.fold_measure = std::move(fold.value()), g.measure_fold = !g.worn().seams.empty();
    return {};
}

// One frame's figures beside the network: the fold, and how near the cloth
// comes to the body (negative: inside).
struct Step {
    double fold_amount = 0.0;
    double point_clearance = 0.0;   // nearest control point to the proxy
    double surface_clearance = 0.0; // nearest tessellated sample (17 x 17 a patch)
    double penetration = 0.0;       // deepest sample inside, % of that capsule's radius
    // The fold on the tessellated surface: the largest overhang
    // (docs/fold.md#overhang; 0 without a seam) and the layered share
    // (docs/fold.md#layered-share).
    double overhang = std::numeric_limits<double>::quiet_NaN();
    double layered_share = std::numeric_limits<double>::quiet_NaN();
};

// One step of the CPU module for the arm at `raise` degrees, timed (the
// update alone, not the figures measured after it).
Result<Step> step_garment(WornGarment& g, double raise, double& update_us) {
    const std::array<glm::mat4, 2> joints = sleeve_joint_matrices(pose_of(raise));
    const Clock::time_point u0 = Clock::now();
    Step step;
    GarmentUpdateOptions options;
    options.g1_samples = 0; // measured below on every frame's network, the same way for either garment
    Result<GarmentFrame> frame =
        g.use_import ? update_sample_garment(g.imported, raise, true, options) : update_garment(g.sleeve, joints, options);
    update_us = std::chrono::duration<double, std::micro>(Clock::now() - u0).count();
    if (!frame) return frame.error();
    step.fold_amount = frame.value().fold_amounts.empty() ? 0.0 : frame.value().fold_amounts[0];
    step.point_clearance = frame.value().min_point_clearance;
    HOST_TRY(pose_capsules(g.proxy, joints, g.posed));
    Result<Penetration> pen = measure_penetration(g.sampler, g.network().patches, g.posed);
    if (!pen) return pen.error();
    step.surface_clearance = pen.value().min_clearance;
    step.penetration = pen.value().worst_percent;
    return step;
}

// The frame's patch network in the core's JSON format, with the drive (the
// raise, degrees) and the fold amount first, to 6 decimals as they always
// were (the raise's cosine leaves 134.99999999999997 for 135), and last the
// body: the frame's collision proxy in the patches' space, a sphere as a
// capsule with a == b.
Status write_patch_dump(const std::filesystem::path& path, const PatchNetwork& net, double raise, double fold_amount,
                        std::span<const PosedCapsule> body) {
    const auto six_decimals = [](double x) { return std::round(x * 1e6) / 1e6; };
    nlohmann::ordered_json doc;
    doc["drive"] = six_decimals(raise);
    doc["fold_amount"] = six_decimals(fold_amount);
    const nlohmann::ordered_json network = nlohmann::ordered_json::parse(to_json(net), nullptr, false);
    if (network.is_discarded()) return Error{ErrorCode::parse, path.string() + ": to_json wrote invalid JSON"};
    for (const auto& [key, value] : network.items()) doc[key] = value;
    nlohmann::ordered_json capsules = nlohmann::ordered_json::array();
    for (const PosedCapsule& c : body) {
        const auto point = [&](const glm::vec3& p) {
            return nlohmann::ordered_json{six_decimals(p.x), six_decimals(p.y), six_decimals(p.z)};
        };
        capsules.push_back({{"a", point(c.a)}, {"b", point(c.b)}, {"r", six_decimals(c.radius)}});
    }
    doc["body"]["capsules"] = std::move(capsules);
    std::ofstream file(path, std::ios::binary);
    file << doc.dump(2) << '\n';
    if (!file) return Error{ErrorCode::io, "cannot write " + path.string()};
    return {};
}

// The worst figures over the motion, and its times a frame.
struct Motion {
    double worst_g1 = 0.0, worst_drift = 0.0;
    double nearest_point = std::numeric_limits<double>::infinity(), nearest_surface = nearest_point;
    double worst_penetration = 0.0;
    double max_overhang = 0.0, overhang_raise = 0.0, max_layered_share = 0.0;
    double top_raise = -1.0, top_overhang = 0.0, top_layered_share = 0.0; // at the motion's highest raise
    double farthest_from_arm = 0.0; // an imported garment's: its box centre's largest distance from the upper arm's axis
    // render: upload, draw, read back; loop: the whole frame; figures: the
    // part of the loop that measured the printed figures
    std::vector<double> render_ms, loop_ms, figures_ms;
    std::optional<FrameWriterStats> writer; // the writer thread's (none with --write-on-loop)
};

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
    return v[v.size() / 2];
}

// One frame of the motion: update, measure, render, write (through
// `writer`, or on the loop when it is null: --write-on-loop), print its row.
Status play_frame(Gpu& gpu, WornGarment& g, const Options& opt, int f, Motion& m, FrameWriter* writer) {
    const Clock::time_point start = Clock::now();
    // Up and down again: 0 -> 180 -> 0 degrees.
    const double raise = 90.0 * (1.0 - std::cos(2.0 * std::numbers::pi * f / (opt.frames - 1)));
    double update_us = 0.0;
    Result<Step> u = step_garment(g, raise, update_us);
    if (!u) return u.error();
    Step& st = u.value();
    const PatchNetwork& net = g.network();
    Result<double> g1 = max_g1_error_degrees(net);
    if (!g1) return g1.error();
    const double drift = 100.0 * (total_area(net) - g.rest_area) / g.rest_area;
    if (g.measure_fold) {
        Result<FoldFigures> fold = measure_fold(g.fold_measure, g.worn());
        if (!fold) return fold.error();
        st.overhang = fold.value().max_overhang;
        st.layered_share = fold.value().layers.share;
        if (st.overhang > m.max_overhang) m.max_overhang = st.overhang, m.overhang_raise = raise;
        m.max_layered_share = std::max(m.max_layered_share, st.layered_share);
        if (raise > m.top_raise) m.top_raise = raise, m.top_overhang = st.overhang, m.top_layered_share = st.layered_share;
    }
    if (g.use_import) m.farthest_from_arm = std::max(m.farthest_from_arm, measure_on_arm(net, raise).centre_to_axis);
    // What the frame spent measuring the figures printed (penetration, G1,
    // area, the fold's): a host running the garment would not pay it.
    const double figures_ms =
        std::chrono::duration<double, std::milli>(Clock::now() - start).count() - update_us / 1000.0;
    m.worst_g1 = std::max(m.worst_g1, g1.value());
    m.worst_drift = std::max(m.worst_drift, std::abs(drift));
    m.nearest_point = std::min(m.nearest_point, st.point_clearance);
    m.nearest_surface = std::min(m.nearest_surface, st.surface_clearance);
    m.worst_penetration = std::max(m.worst_penetration, st.penetration);
    const bool written = f % opt.write_every == 0 || f == opt.frames - 1;
    Result<double> frame_ms = render_picture(gpu, net, raise, kThreeQuarterView, gpu.picture, !written);
    if (!frame_ms) return frame_ms.error();
    char name[64];
    if (written && writer) {
        HOST_TRY(writer->submit(f, gpu.picture));
    } else if (written) {
        std::snprintf(name, sizeof(name), "frame_%03d.png", f);
        HOST_TRY(headless::write_png(opt.out / "frames" / name, gpu.picture));
    }
    if (!opt.dump.empty()) {
        std::snprintf(name, sizeof(name), "frame_%03d.json", f);
        HOST_TRY(write_patch_dump(opt.dump / name, net, raise, st.fold_amount, g.posed));
    }
    const double loop_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    m.render_ms.push_back(frame_ms.value());
    m.loop_ms.push_back(loop_ms);
    m.figures_ms.push_back(figures_ms);
    std::printf("%6d %7.1f° %8.3f %14.6f %11.3f%% %11.4f %11.4f %9.2f%% %9.3f %8.3f %16.1f %5.0f-%-5.0f %12.2f %10.2f "
                "%12.2f\n",
                f, raise, st.fold_amount, g1.value(), drift, st.point_clearance, st.surface_clearance, st.penetration,
                st.overhang, st.layered_share, update_us, gpu.low_level, gpu.high_level, frame_ms.value(), loop_ms,
                figures_ms);
    return {};
}

// The frames of the motion, with the figures of each.
Result<Motion> play_motion(Gpu& gpu, WornGarment& g, const Options& opt) {
    std::error_code ec;
    std::filesystem::create_directories(opt.out / "frames", ec);
    if (!opt.dump.empty()) std::filesystem::create_directories(opt.dump, ec);
    std::printf("shoulder: %s, %ux%u, %d frames, writing to %s\n", gpu.device->name.c_str(), opt.width, opt.height,
                opt.frames, opt.out.string().c_str());
    std::printf("%6s %8s %8s %14s %12s %11s %11s %10s %9s %8s %16s %11s %12s %10s %12s\n", "frame", "raise", "fold",
                "max G1 (deg)", "area drift", "pt clear", "surf clear", "penetr.", "overhang", "layered",
                "CPU update (us)", "levels", "render (ms)", "loop (ms)", "figures (ms)");
    Motion m;
    m.render_ms.reserve(std::size_t(opt.frames));
    m.loop_ms.reserve(std::size_t(opt.frames));
    m.figures_ms.reserve(std::size_t(opt.frames));
    // Two buffers: one encode (about 39 ms at 1280x720) takes under two of
    // the loop's frames, so from --write-every 2 the loop should seldom wait
    // (the summary says how long it did); at 1 it waits for the encoder, as
    // long as it would have spent encoding itself.
    std::optional<FrameWriter> writer;
    if (!opt.write_on_loop) writer.emplace(opt.out / "frames", 2, opt.width, opt.height);
    Status played;
    for (int f = 0; f < opt.frames && played; ++f) played = play_frame(gpu, g, opt, f, m, writer ? &*writer : nullptr);
    if (writer) {
        const Status written = writer->finish(); // every picture written, or every failure reported
        m.writer = writer->stats();
        if (played && !written) played = written;
    }
    if (!played) return played.error();
    return m;
}

// Along the seam where the fold is deepest (the lateral side, whose ring
// tangent is the z axis): straight from the front at the shoulder's height,
// so the arm's outer silhouette is the fold's cross-section (the seed's fig.
// 2.3), framed on the whole sleeve (its control points), the arm, the hand
// and the head of this raise.
View side_view(const PatchNetwork& net, double raise_deg, float aspect) {
    std::vector<Bound> bounds;
    for (const Patch& p : net.patches) {
        for (const glm::vec3& q : p.points) bounds.push_back({q, 0.05f});
    }
    add_figure_bounds(raise_deg, false, bounds);
    return framed_view(bounds, 0.0f, 0.0f, kLens, aspect, 0.08f);
}

// The fold forming over the motion (fig. 5.1): rows 1-2 the eight raises
// 0..180 from the motion's three-quarter direction through one camera, row
// 3 four of them (0, 60, 120, 180) seen along the seam, the fold's
// cross-section on the silhouette.
Status write_contact_sheet(Gpu& gpu, WornGarment& g, const Options& opt) {
    std::vector<headless::Image> tiles;
    const auto shoot = [&](double raise, const View& view) -> Status {
        double us = 0.0;
        Result<Step> u = step_garment(g, raise, us);
        if (!u) return u.error();
        headless::Image img;
        Result<double> ms = render_picture(gpu, g.network(), raise, view, img);
        if (!ms) return ms.error();
        tiles.push_back(std::move(img));
        return {};
    };
    const float aspect = float(opt.width) / float(opt.height);
    // One camera for the eight, framed on the head and arm at all of them
    // (with room round the hand), so the sequence does not jump in scale.
    std::vector<Bound> sweep;
    for (int i = 0; i < 8; ++i) add_figure_bounds(180.0 * i / 7.0, false, sweep);
    const View motion = framed_view(sweep, kThreeQuarterAzimuth, kThreeQuarterElevation, kLens, aspect, 0.1f);
    for (int i = 0; i < 8; ++i) HOST_TRY(shoot(180.0 * i / 7.0, motion));
    for (int i = 0; i < 4; ++i) {
        double us = 0.0;
        Result<Step> u = step_garment(g, 60.0 * i, us);
        if (!u) return u.error();
        HOST_TRY(shoot(60.0 * i, side_view(g.network(), 60.0 * i, aspect)));
    }
    return headless::write_png(opt.out / "contact_sheet.png", contact_sheet(tiles, 4));
}

// The shoulder close up at 0, 90, 135 and 180 degrees, three-quarter from
// the front and above, each framed on the whole sleeve and the shoulder cap.
Status write_closeup_sheet(Gpu& gpu, WornGarment& g, const Options& opt) {
    std::vector<headless::Image> tiles;
    for (double raise : {0.0, 90.0, 135.0, 180.0}) {
        double us = 0.0;
        Result<Step> u = step_garment(g, raise, us);
        if (!u) return u.error();
        std::vector<Bound> bounds{{kShoulderJoint, kBodiceCapRadius}};
        for (const Patch& p : g.network().patches) {
            for (const glm::vec3& q : p.points) bounds.push_back({q, 0.05f});
        }
        const View view = framed_view(bounds, kThreeQuarterAzimuth, 14.0f, kLens, float(opt.width) / float(opt.height), 0.08f);
        headless::Image img;
        Result<double> ms = render_picture(gpu, g.network(), raise, view, img);
        if (!ms) return ms.error();
        tiles.push_back(std::move(img));
    }
    return headless::write_png(opt.out / "closeup_sheet.png", contact_sheet(tiles, 2));
}

// `text` written into `img` with its top left at pixel (x, y), each font
// pixel `scale` pixels square, in the ink's colour (bitmap_font.h).
void stamp_text(headless::Image& img, std::string_view text, int x, int y, int scale) {
    const glm::u8vec3 ink(glm::clamp(kInk * 255.0f, 0.0f, 255.0f));
    for (std::size_t c = 0; c < text.size(); ++c) {
        const char* rows = glyph_rows(text[c]);
        if (!rows) rows = glyph_rows('?');
        for (int r = 0; r < kGlyphRows * scale; ++r) {
            for (int k = 0; k < kGlyphColumns * scale; ++k) {
                const int px = x + (int(c) * kGlyphAdvance) * scale + k, py = y + r;
                if (rows[(r / scale) * kGlyphColumns + k / scale] != '#' || px < 0 || py < 0 || px >= int(img.width) ||
                    py >= int(img.height)) {
                    continue;
                }
                std::uint8_t* p = &img.rgba[(std::size_t(py) * img.width + std::size_t(px)) * 4];
                p[0] = ink.r, p[1] = ink.g, p[2] = ink.b;
            }
        }
    }
}

// The upper figure posed at `raise_deg` as bounds: the head and hair, the
// torso to the waist, the other arm to the elbow and the raised arm to its
// hand, so a picture holding them shows the head, both shoulders and
// anything worn on the raised arm, the figure as large as that allows.
void add_upper_figure_bounds(double raise_deg, std::vector<Bound>& out) {
    const std::array<glm::mat4, 2> joints = sleeve_joint_matrices(pose_of(raise_deg));
    for (const BodyPart& p : body_parts()) {
        if (p.joint == 0 && std::min(p.a.y, p.b.y) < -7.0f) continue; // hips, legs, the other forearm: may leave the picture
        const glm::mat4& t = joints[p.joint];
        for (const glm::vec3& q : {p.a, p.b}) out.push_back({glm::vec3(t * glm::vec4(q, 1.0f)), p.radius});
    }
}

// `img` with a band of `rows` rows of its own top-left colour (the sky)
// added above it, so a label written there covers none of the picture.
headless::Image with_label_band(const headless::Image& img, std::uint32_t rows) {
    headless::Image out;
    out.width = img.width;
    out.height = img.height + rows;
    out.rgba.resize(std::size_t(out.width) * out.height * 4);
    for (std::size_t i = 0; i < std::size_t(out.width) * rows; ++i) std::memcpy(&out.rgba[i * 4], img.rgba.data(), 4);
    std::memcpy(&out.rgba[std::size_t(out.width) * rows * 4], img.rgba.data(), img.rgba.size());
    return out;
}

// --strip: the garment at 0, 90 and 180 degrees side by side, three-quarter
// from the front, each column's camera framed on the upper figure at that
// raise alone (add_upper_figure_bounds), never on the garment, so every
// file's row is seen through the same three cameras and the rows compare;
// the file's name and the raise are written in a band above each tile: a
// row of the README's sheet of imported garments
// (samples/shoulder/imported_garments.py stacks the rows).
Status write_strip(Gpu& gpu, WornGarment& g, const Options& opt) {
    std::vector<headless::Image> tiles;
    const std::string name = opt.garment.empty() ? std::string("built-in sleeve") : opt.garment.stem().string();
    const int scale = opt.height >= 300 ? 2 : 1;
    for (double raise : {0.0, 90.0, 180.0}) {
        double us = 0.0;
        Result<Step> u = step_garment(g, raise, us);
        if (!u) return u.error();
        std::vector<Bound> bounds;
        add_upper_figure_bounds(raise, bounds);
        const View view = framed_view(bounds, kThreeQuarterAzimuth, kThreeQuarterElevation, kLens,
                                      float(opt.width) / float(opt.height), 0.06f);
        headless::Image img;
        Result<double> ms = render_picture(gpu, g.network(), raise, view, img);
        if (!ms) return ms.error();
        headless::Image tile = with_label_band(img, std::uint32_t((kGlyphRows + 6) * scale));
        stamp_text(tile, name + "  " + std::to_string(int(raise)) + " DEG", 4 * scale, 3 * scale, scale);
        tiles.push_back(std::move(tile));
    }
    return headless::write_png(opt.strip, contact_sheet(tiles, 3));
}

// The seed's two-patch seam without (left) and with (right) the
// correction, cel-shaded (top) and as normals (bottom), at t = 2.
Status write_seam_comparison(Gpu& gpu, const TwoPatchFold& rest, const Options& opt) {
    std::vector<headless::Image> tiles;
    SeedFoldOptions uncorrected;
    uncorrected.seam_correction = false;
    for (vulkan::Shading shading : {vulkan::Shading::cel, vulkan::Shading::normals}) {
        for (bool corrected : {false, true}) {
            Result<PatchNetwork> net = fold_network(rest, kLargestFold, corrected ? SeedFoldOptions{} : uncorrected);
            if (!net) return net.error();
            View view = kSeamView;
            view.shading = shading;
            headless::Image img;
            // The seed's own set-up: the two patches alone (the body far below, arm down).
            Result<double> ms = render_picture(gpu, net.value(), 0.0, view, img);
            if (!ms) return ms.error();
            tiles.push_back(std::move(img));
        }
    }
    return headless::write_png(opt.out / "seam_correction.png", contact_sheet(tiles, 2));
}

Status print_summary(const Motion& m, const TwoPatchFold& rest, const Options& opt) {
    SeedFoldOptions uncorrected;
    uncorrected.seam_correction = false;
    Result<PatchNetwork> crease = fold_network(rest, kLargestFold, uncorrected);
    if (!crease) return crease.error();
    Result<double> crease_g1 = max_g1_error_degrees(crease.value());
    if (!crease_g1) return crease_g1.error();
    const std::string out = opt.out.string();
    std::printf("over the motion: max G1 error %.6f deg, max |area drift| %.3f%%\n", m.worst_g1, m.worst_drift);
    std::printf("over the motion: nearest control point %.4f, nearest surface sample %.4f outside the body; worst "
                "penetration %.2f%% of a capsule's radius\n",
                m.nearest_point, m.nearest_surface, m.worst_penetration);
    if (!opt.garment.empty()) {
        std::printf("over the motion: the garment's centre at most %.3f from the upper arm's axis\n", m.farthest_from_arm);
        if (m.top_raise >= 0.0) {
            std::printf("over the motion: largest overhang %.4f at %.0f deg, largest layered share %.4f; at the highest "
                        "raise (%.1f deg) overhang %.4f, layered share %.4f\n",
                        m.max_overhang, m.overhang_raise, m.max_layered_share, m.top_raise, m.top_overhang,
                        m.top_layered_share);
        } else {
            std::printf("over the motion: no fold figures (no fold seam, or one the fold measure cannot follow)\n");
        }
    } else {
        const double radius = sleeve_desc().radius;
        std::printf("over the motion: largest overhang %.3f (%.0f%% of the sleeve's radius) at %.0f deg, largest "
                    "layered share %.3f\n",
                    m.max_overhang, 100.0 * m.max_overhang / radius, m.overhang_raise, m.max_layered_share);
    }
    double total_ms = 0.0, figures_ms = 0.0;
    for (double ms : m.loop_ms) total_ms += ms;
    for (double ms : m.figures_ms) figures_ms += ms;
    const double frames = double(std::max<std::size_t>(m.loop_ms.size(), 1));
    const double mean_loop = total_ms / frames, mean_bare = (total_ms - figures_ms) / frames;
    std::printf("render frame %.2f ms (median); loop %.2f ms (median), %.2f ms (mean: %.1f frames/s; %.1f frames/s "
                "without the %.2f ms of measuring the figures), a picture written every %d frames\n",
                median(m.render_ms), median(m.loop_ms), mean_loop, mean_loop > 0.0 ? 1000.0 / mean_loop : 0.0,
                mean_bare > 0.0 ? 1000.0 / mean_bare : 0.0, figures_ms / frames, opt.write_every);
    if (m.writer) {
        std::printf("frames written by the writer thread: %d; the loop waited for it %.2f ms in all (%d of the %d "
                    "frames); it finished %.2f ms after the last frame\n",
                    m.writer->written, m.writer->waited_ms, m.writer->waits, int(m.loop_ms.size()), m.writer->finish_ms);
    } else {
        std::printf("frames written on the loop (--write-on-loop)\n");
    }
    std::printf("seam at t = %.1f without the correction: G1 error %.2f deg\n", kLargestFold, crease_g1.value());
    std::printf("wrote %s/frames/frame_*.png, %s/contact_sheet.png, %s/closeup_sheet.png, %s/seam_correction.png\n",
                out.c_str(), out.c_str(), out.c_str(), out.c_str());
    return {};
}

// The headless run: the motion's frames, the contact sheet, the seam
// comparison, the summary.
Status run_headless(Gpu& gpu, const Options& opt) {
    const TwoPatchFold rest = seed_rest_pair(3.0f, 3.0f);
    WornGarment garment;
    HOST_TRY(set_up_garment(opt, garment));
    HOST_TRY(create_gpu(gpu, opt, std::uint32_t(garment.network().patches.size())));
    gpu.garment = garment.worn().seams.empty() ? nullptr : &garment.worn(); // its first seam's lip is inked
    // Lavapipe compiles a pipeline's code at its first draw: one untimed
    // picture with each target's pipelines, as an engine warms its pipelines
    // at load, so neither set's compile lands in the motion's frame times.
    for (bool aliased : {true, false}) {
        Result<double> warm = render_picture(gpu, garment.network(), 0.0, kThreeQuarterView, gpu.picture, aliased);
        if (!warm) return warm.error();
    }
    Result<Motion> motion = play_motion(gpu, garment, opt);
    if (!motion) return motion.error();
    HOST_TRY(write_contact_sheet(gpu, garment, opt));
    HOST_TRY(write_closeup_sheet(gpu, garment, opt));
    if (!opt.strip.empty()) HOST_TRY(write_strip(gpu, garment, opt));
    HOST_TRY(write_seam_comparison(gpu, rest, opt));
    return print_summary(motion.value(), rest, opt);
}

} // namespace

int main(int argc, char** argv) {
    Result<Options> opt = parse_args(argc, argv);
    if (!opt) {
        std::fprintf(stderr, "shoulder: %s\n", opt.error().message.c_str());
        print_usage(stderr, argv[0]);
        return 2;
    }
    if (opt.value().help) {
        print_usage(stdout, argv[0]);
        return 0;
    }
    if (opt.value().window) return shoulder::run_window(opt.value());
    Gpu gpu;
    const Status ran = run_headless(gpu, opt.value());
    destroy_gpu(gpu);
    if (!ran) {
        std::fprintf(stderr, "shoulder: %s\n", ran.error().message.c_str());
        return 1;
    }
    return 0;
}
