// shoulder: the sample shoulder scene, headless by default.
//
// A stylised torso and arm, drawn by the sample itself as ordinary meshes
// (the way a host engine draws its own geometry), wearing a sleeve of 8 x 3
// Gregory patches drawn by gregfold::vulkan. The arm rises and falls; the
// sleeve follows it (its control points rotate with the shoulder joint) and
// the raise angle (0..180 degrees) drives the fold along the ring seam near
// the shoulder: the upper row lifts and overhangs, the row below tucks in
// under it, deepest on the outer side of the arm (gregfold/sleeve.h).
//
//   shoulder [--out DIR] [--frames N] [--size WxH] [--dump-patches DIR] [--garment FILE]
//   shoulder --window [--exit-after N] [--validate]      (see window.cpp)
//
// Writes DIR/frames/frame_NNN.png, DIR/contact_sheet.png (the fold forming
// over the motion, the seed's fig. 5.1 as one picture), DIR/seam_correction.png
// (the seed's two-patch seam without and with the correction, figs. 5.2 /
// 5.3) and prints per frame: max G1 error (deg), area drift (%), CPU update
// time (us), frame time (ms).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include <gregfold/fold.h>
#include <gregfold/measure.h>
#include <gregfold/network.h>
#include <gregfold/network_json.h>
#include <gregfold/garment_builder.h>
#include <gregfold/gltf.h>
#include <gregfold/sleeve.h>
#include <gregfold/vulkan/renderer.h>

#include "headless.h"
#include "mesh_renderer.h"
#include "scene.h"
#include "shapes.h"

using namespace gregfold;
using namespace shoulder;
using Clock = std::chrono::steady_clock;

namespace {

constexpr double kLargestFold = 2.0; // fold amount t at a fully raised arm (180 degrees)
struct Options {
    bool window = false;
    int exit_after = 0; // window mode: close after this many frames (0: when the user does)
    bool validate = false;
    std::string keys; // window mode: keys to press, one a frame (tests)
    std::filesystem::path out = "out/shoulder";
    std::filesystem::path dump;
    std::filesystem::path garment; // --garment: a glTF garment instead of the built-in sleeve
    int frames = 24;
    std::uint32_t width = 640, height = 400;
};

PatchNetwork fold_network(const TwoPatchFold& rest, double t, const SeedFoldOptions& opts) {
    const SeedFoldResult f = apply_seed_fold(rest, t, opts).value();
    return PatchNetwork{{f.s0, f.s1}, {{0, Edge::u1, 1, Edge::u0, false}}};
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

bool parse(int argc, char** argv, Options& o) {
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto next = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
        if (a == "--window") {
            o.window = true;
        } else if (a == "--validate") {
            o.validate = true;
        } else if (a == "--keys") {
            const char* v = next();
            if (!v) return false;
            o.keys = v;
        } else if (a == "--exit-after") {
            const char* v = next();
            if (!v || (o.exit_after = std::atoi(v)) < 1) return false;
        } else if (a == "--out") {
            const char* v = next();
            if (!v) return false;
            o.out = v;
        } else if (a == "--garment") {
            const char* v = next();
            if (!v) return false;
            o.garment = v;
        } else if (a == "--dump-patches") {
            const char* v = next();
            if (!v) return false;
            o.dump = v;
        } else if (a == "--frames") {
            const char* v = next();
            if (!v || (o.frames = std::atoi(v)) < 2 || o.frames > 10000) return false;
        } else if (a == "--size") {
            const char* v = next();
            unsigned w = 0, h = 0;
            if (!v || std::sscanf(v, "%ux%u", &w, &h) != 2 || w < 16 || h < 16 || w > 8192 || h > 8192) return false;
            o.width = w;
            o.height = h;
        } else {
            return false;
        }
    }
    return true;
}

} // namespace

int main(int argc, char** argv) {
    Options opt;
    if (!parse(argc, argv, opt)) {
        std::fprintf(stderr, "usage: %s [--out DIR] [--frames N>=2] [--size WxH] [--dump-patches DIR] [--garment FILE.gltf|.glb]\n"
                             "       %s --window [--exit-after N] [--validate] [--keys KEYS]\n", argv[0], argv[0]);
        return 2;
    }
    if (opt.window) return shoulder::run_window(opt.exit_after, opt.validate, opt.keys);
    Result<headless::Device*> dev = headless::create_device({false});
    if (!dev) {
        std::fprintf(stderr, "shoulder: %s\n", dev.error().message.c_str());
        return 1;
    }
    headless::Device& d = *dev.value();
    const std::uint32_t W = opt.width, H = opt.height;
    headless::Target* target = headless::create_target(d, W, H).value();
    Result<vulkan::Renderer*> renderer = headless::create_renderer_for(d, *target);
    if (!renderer) {
        std::fprintf(stderr, "shoulder: %s\n", renderer.error().message.c_str());
        return 1;
    }
    vulkan::PatchBuffer* cages = vulkan::create_patch_buffer(d.context(), {64, 2}).value();
    headless::MeshRenderer host = headless::create_mesh_renderer(d, target->color_format, target->depth_format, true).value();
    headless::MeshData body = body_mesh(0.0);
    headless::Mesh body_gpu = headless::create_mesh(d, body.vertices, body.indices).value();

    const TwoPatchFold rest = seed_rest_pair(3.0f, 3.0f);
    Result<Sleeve> made = make_sleeve(sleeve_desc());
    if (!made) {
        std::fprintf(stderr, "shoulder: %s\n", made.error().message.c_str());
        return 1;
    }
    Sleeve sleeve = std::move(made.value());
    ImportedGarment imported;
    const bool use_import = !opt.garment.empty();
    if (use_import) {
        Result<GltfMesh> mesh = load_gltf(opt.garment);
        if (!mesh) {
            std::fprintf(stderr, "shoulder: %s\n", mesh.error().message.c_str());
            return 1;
        }
        Result<GarmentBuild> built = build_garment(mesh.value().mesh);
        if (!built) {
            std::fprintf(stderr, "shoulder: %s: %s\n", opt.garment.string().c_str(), built.error().message.c_str());
            return 1;
        }
        imported.rest = built.value().network;
        imported.network = imported.rest;
        if (!built.value().skin.empty() && !mesh.value().skin.joint_names.empty()) {
            imported.skin = built.value().skin;
            for (const std::string& name : mesh.value().skin.joint_names) {
                imported.joint_is_arm.push_back(name.find("arm") != std::string::npos);
            }
            imported.joint_matrices.resize(imported.joint_is_arm.size());
        }
        imported.plan = make_connect_plan(imported.network).value();
        NetworkFoldDesc fold = built.value().fold;
        fold.lift_side = -sleeve_desc().axis; // the row nearer the shoulder lifts
        if (!fold.seam.empty()) {
            Result<NetworkFold> f = make_network_fold(imported.rest, fold);
            if (!f) {
                std::fprintf(stderr, "shoulder: %s: %s\n", opt.garment.string().c_str(), f.error().message.c_str());
                return 1;
            }
            imported.fold = std::move(f.value());
            imported.folds = true;
        }
        std::printf("shoulder: garment %s: %zu patches, %s, %s\n", opt.garment.string().c_str(), imported.rest.patches.size(),
                    imported.folds ? (std::to_string(fold.seam.size()) + " seam edges from _FOLD").c_str()
                                   : "no _FOLD seam (it follows the arm without folding)",
                    imported.skin.empty() ? "no skin (positions follow the arm)"
                                          : (std::to_string(imported.joint_is_arm.size()) + " skin joints drive the cage").c_str());
    }
    PatchNetwork& garment = use_import ? imported.network : sleeve.network;
    const double rest_area = total_area(use_import ? imported.rest : sleeve.network);
    std::error_code ec;
    std::filesystem::create_directories(opt.out / "frames", ec);
    if (!opt.dump.empty()) std::filesystem::create_directories(opt.dump, ec);
    std::printf("shoulder: %s, %ux%u, %d frames, writing to %s\n", d.name.c_str(), W, H, opt.frames, opt.out.string().c_str());

    std::uint64_t frame_index = 0;
    // Renders one picture of the scene; returns the frame time in ms.
    auto render = [&](const PatchNetwork& net, double raise_deg, const glm::vec3& eye, const glm::vec3& look,
                      vulkan::Shading shading, headless::Image* out) -> double {
        const Clock::time_point t0 = Clock::now();
        headless::update_mesh(body_gpu, body_mesh(raise_deg).vertices);
        (void)vulkan::upload(*cages, frame_index, net.patches);
        vulkan::DrawSettings s;
        s.view_proj = headless::view_projection(eye, look, 40.0f, float(W) / float(H));
        s.camera_position = eye;
        s.light_direction = kLight;
        s.base_color = kCloth;
        s.width = W;
        s.height = H;
        s.tess_level = 24.0f;
        s.shading = shading;
        s.outline = shading == vulkan::Shading::cel; // ink lines on silhouettes and the fold's lip
        s.outline_pixels = 2.0f;
        Status ok = headless::render(d, *target, glm::vec4(0.80f, 0.86f, 0.93f, 1.0f), [&](VkCommandBuffer cmd) -> Status {
            headless::draw_mesh(cmd, host, body_gpu, s.view_proj, kSkin, kLight, W, H);
            Result<vulkan::DrawStats> st = vulkan::record_draw(*renderer.value(), cmd, *cages, frame_index, s);
            return st ? Status{} : Status{st.error()};
        });
        ++frame_index;
        if (!ok) {
            std::fprintf(stderr, "shoulder: render failed: %s\n", ok.error().message.c_str());
            std::exit(1);
        }
        if (out) *out = headless::copy_pixels(*target);
        return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    };

    const glm::vec3 front_eye{5.0f, 1.0f, 15.0f}, look{5.0f, -0.8f, -1.5f};
    std::printf("%6s %8s %8s %14s %12s %16s %14s\n", "frame", "raise", "fold", "max G1 (deg)", "area drift", "CPU update (us)",
                "frame (ms)");
    double worst_g1 = 0.0, worst_drift = 0.0;
    auto update = [&](double raise, double& update_us) {
        const Clock::time_point u0 = Clock::now();
        if (use_import) {
            const Status ok = update_imported(imported, raise);
            update_us = std::chrono::duration<double, std::micro>(Clock::now() - u0).count();
            if (!ok) {
                std::fprintf(stderr, "shoulder: %s\n", ok.error().message.c_str());
                std::exit(1);
            }
            SleeveUpdate u;
            u.fold_amount = imported.folds ? double(imported.fold.max_fold) * raise / 180.0 : 0.0;
            return u;
        }
        Result<SleeveUpdate> u = update_sleeve(sleeve, pose_of(raise), raise / 180.0);
        update_us = std::chrono::duration<double, std::micro>(Clock::now() - u0).count();
        if (!u) {
            std::fprintf(stderr, "shoulder: %s\n", u.error().message.c_str());
            std::exit(1);
        }
        return u.value();
    };
    for (int f = 0; f < opt.frames; ++f) {
        // Up and down again: 0 -> 180 -> 0 degrees.
        const double raise = 90.0 * (1.0 - std::cos(2.0 * std::numbers::pi * f / (opt.frames - 1)));
        double update_us = 0.0;
        const SleeveUpdate u = update(raise, update_us);
        const PatchNetwork& net = garment;
        const double g1 = max_g1_error_degrees(net).value();
        const double drift = 100.0 * (total_area(net) - rest_area) / rest_area;
        worst_g1 = std::max(worst_g1, g1);
        worst_drift = std::max(worst_drift, std::abs(drift));
        headless::Image img;
        const double frame_ms = render(net, raise, front_eye, look, vulkan::Shading::cel, &img);
        char name[64];
        std::snprintf(name, sizeof(name), "frame_%03d.png", f);
        if (Status s = headless::write_png(opt.out / "frames" / name, img); !s) {
            std::fprintf(stderr, "shoulder: %s\n", s.error().message.c_str());
            return 1;
        }
        if (!opt.dump.empty()) {
            std::string json = to_json(net);
            json.insert(1, "\n  \"drive\": " + std::to_string(raise) + ",\n  \"fold_amount\": " + std::to_string(u.fold_amount) + ",");
            std::snprintf(name, sizeof(name), "frame_%03d.json", f);
            std::FILE* file = std::fopen((opt.dump / name).string().c_str(), "wb");
            if (!file || std::fwrite(json.data(), 1, json.size(), file) != json.size()) {
                std::fprintf(stderr, "shoulder: cannot write %s\n", (opt.dump / name).string().c_str());
                return 1;
            }
            std::fclose(file);
        }
        std::printf("%6d %7.1f° %8.3f %14.6f %11.3f%% %16.1f %14.2f\n", f, raise, u.fold_amount, g1, drift, update_us, frame_ms);
    }

    // The fold forming over the motion (fig. 5.1): the shoulder close up.
    std::vector<headless::Image> tiles;
    const glm::vec3 close_eye = kShoulderJoint + glm::vec3(1.6f, 1.8f, 11.5f), close_look = kShoulderJoint + glm::vec3(1.6f, 0.4f, 0.0f);
    for (int i = 0; i < 8; ++i) {
        const double raise = 180.0 * i / 7.0;
        double us = 0.0;
        update(raise, us);
        headless::Image img;
        render(garment, raise, close_eye, close_look, vulkan::Shading::cel, &img);
        tiles.push_back(std::move(img));
    }
    if (Status s = headless::write_png(opt.out / "contact_sheet.png", contact_sheet(tiles, 4)); !s) {
        std::fprintf(stderr, "shoulder: %s\n", s.error().message.c_str());
        return 1;
    }

    // The seed's two-patch seam without (left) and with (right) the
    // correction, cel-shaded (top) and as normals (bottom), at t = 2.
    tiles.clear();
    const glm::vec3 seam_eye{4.6f, 4.2f, 3.5f}, seam_look{3.2f, 0.0f, -1.5f};
    SeedFoldOptions uncorrected;
    uncorrected.seam_correction = false;
    for (vulkan::Shading shading : {vulkan::Shading::cel, vulkan::Shading::normals}) {
        for (bool corrected : {false, true}) {
            headless::Image img;
            // The seed's own set-up: the two patches alone (the body far below, arm down).
            render(fold_network(rest, kLargestFold, corrected ? SeedFoldOptions{} : uncorrected), 0.0, seam_eye, seam_look,
                   shading, &img);
            tiles.push_back(std::move(img));
        }
    }
    if (Status s = headless::write_png(opt.out / "seam_correction.png", contact_sheet(tiles, 2)); !s) {
        std::fprintf(stderr, "shoulder: %s\n", s.error().message.c_str());
        return 1;
    }
    const PatchNetwork crease = fold_network(rest, kLargestFold, uncorrected);
    std::printf("over the motion: max G1 error %.6f deg, max |area drift| %.3f%%\n", worst_g1, worst_drift);
    std::printf("seam at t = %.1f without the correction: G1 error %.2f deg\n", kLargestFold,
                max_g1_error_degrees(crease).value());
    std::printf("wrote %s/frames/frame_*.png, %s/contact_sheet.png, %s/seam_correction.png\n", opt.out.string().c_str(),
                opt.out.string().c_str(), opt.out.string().c_str());

    headless::destroy_mesh(d, body_gpu);
    headless::destroy_mesh_renderer(d, host);
    vulkan::destroy_patch_buffer(d.context(), cages);
    vulkan::destroy_renderer(renderer.value());
    headless::destroy_target(d, target);
    headless::destroy_device(&d);
    return 0;
}
