// gregfold-import: a glTF garment becomes a G1 Gregory patch network.
//
//   gregfold-import garment.glb [--mesh NAME] [--surface interpolate|limit] --out network.json
//   gregfold-import garment.glb [--mesh NAME] [--surface interpolate|limit] [--out network.json]
//                   --animation NAME|INDEX --frames N --dump-patches DIR
//
// --surface picks the build: build_garment's patches through the mesh's
// vertices (the default), or the Catmull-Clark limit surface of the mesh
// as a subdivision cage (gregfold/limit_surface.h, on OpenSubdiv).
// Writes the core's JSON format (gregfold/network_json.h) and prints a
// summary: triangles, quads paired, triangles split, patches, boundary,
// crease and non-manifold edges, the max G1 error over the interior edges,
// and the time taken. With --animation, the garment runtime
// (gregfold/garment.h) poses the garment along the file's clip, N frames
// from its first key to its last, skinned by the file's skeleton, folded by
// the file's driver (docs/gltf.md#extras) along the _FOLD seam, its area held
// and reconnected, and writes DIR/frame_NNN.json with a line a frame
// (docs/gltf.md#command-line). Bad input is a message naming the problem and
// exit 1; bad arguments, the usage and exit 2.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <gregfold/fold_measure.h>
#include <gregfold/garment.h>
#include <gregfold/garment_builder.h>
#include <gregfold/gltf.h>
#include <gregfold/limit_surface.h>
#include <gregfold/network_json.h>

namespace {

using namespace gregfold;

struct Args {
    std::string in, out, mesh, animation, dump;
    int frames = 0;
    bool limit = false;    // --surface limit
    bool hold_area = true; // --no-area-hold turns the area step off
};

// False on a malformed command line.
bool parse_args(int argc, char** argv, Args& a) {
    for (int i = 1; i < argc; ++i) {
        const std::string s = argv[i];
        const bool has_value = i + 1 < argc;
        if (s == "--out" && has_value) a.out = argv[++i];
        else if (s == "--mesh" && has_value) a.mesh = argv[++i];
        else if (s == "--animation" && has_value) a.animation = argv[++i];
        else if (s == "--dump-patches" && has_value) a.dump = argv[++i];
        else if (s == "--no-area-hold") a.hold_area = false;
        else if (s == "--surface" && has_value) {
            const std::string v = argv[++i];
            if (v != "interpolate" && v != "limit") return false;
            a.limit = v == "limit";
        }
        else if (s == "--frames" && has_value) {
            char* end = nullptr;
            const long n = std::strtol(argv[++i], &end, 10);
            if (*end != '\0' || n < 1 || n > 10000) return false;
            a.frames = int(n);
        } else if (!s.empty() && s[0] != '-' && a.in.empty()) a.in = s;
        else return false;
    }
    const bool animated = !a.animation.empty() || a.frames > 0 || !a.dump.empty();
    if (animated && (a.animation.empty() || a.frames == 0 || a.dump.empty())) return false;
    return !a.in.empty() && (!a.out.empty() || animated);
}

int failed(const std::string& message) {
    std::fprintf(stderr, "gregfold-import: %s\n", message.c_str());
    return 1;
}

// The clip by name, or by its index in the file (all digits).
Result<const GltfAnimation*> find_clip(const GltfMesh& m, const std::string& file, const std::string& which) {
    std::string known;
    for (const GltfAnimation& a : m.animations) known += (known.empty() ? "" : ", ") + std::to_string(a.index) + " '" + a.name + "'";
    if (known.empty()) known = "none";
    const bool index = std::all_of(which.begin(), which.end(), [](char c) { return c >= '0' && c <= '9'; });
    for (const GltfAnimation& a : m.animations) {
        if (index ? std::to_string(a.index) == which : a.name == which) return &a;
    }
    if (index) {
        return Error{ErrorCode::invalid_argument, file + ": animation index " + which +
                                                      " is out of range or does not move the skin (the clips that move it: " + known + ")"};
    }
    return Error{ErrorCode::invalid_argument, file + ": no animation named '" + which + "' moves the skin (the clips that do: " + known + ")"};
}

// The garment: the build's network and skin, and its _FOLD seam with the
// file's driver where it gives one (the API's defaults otherwise).
Result<Garment> make_posed_garment(const GltfMesh& m, const GarmentBuild& b, bool hold_area) {
    GarmentDesc desc;
    desc.hold_area = hold_area;
    if (!b.fold.seam.empty()) {
        GarmentSeamDesc seam{b.fold, JointAngleDriver{}};
        use_fold_driver(m.fold_driver, seam.fold);
        if (m.fold_driver.given) seam.driver = m.fold_driver.driver;
        desc.seams.push_back(std::move(seam));
    }
    return make_garment(b.network, b.skin, desc);
}

// The largest relative change of a patch edge's length (corner to corner) from rest, percent.
double max_edge_stretch_percent(const PatchNetwork& rest, const PatchNetwork& now) {
    double worst = 0.0;
    constexpr int corners[4] = {0, 3, 15, 12};
    for (std::size_t p = 0; p < rest.patches.size(); ++p) {
        for (int k = 0; k < 4; ++k) {
            const int a = corners[k], c = corners[(k + 1) % 4];
            const double r = glm::length(glm::dvec3(rest.patches[p].points[a]) - glm::dvec3(rest.patches[p].points[c]));
            const double n = glm::length(glm::dvec3(now.patches[p].points[a]) - glm::dvec3(now.patches[p].points[c]));
            if (r > 0.0) worst = std::max(worst, std::abs(n / r - 1.0) * 100.0);
        }
    }
    return worst;
}

std::string frame_path(const std::string& dir, int k) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%03d.json", k);
    return (std::filesystem::path(dir) / name).string();
}

// --animation: the clip's frames, each posed, written and summarised.
int run_clip(const Args& args, const GltfMesh& m, const GarmentBuild& b) {
    if (m.skin.skin < 0 || b.skin.empty()) return failed(args.in + ": --animation needs a skinned mesh, and the file has no skin (JOINTS_0 and WEIGHTS_0 on a node with a skin)");
    Result<const GltfAnimation*> clip = find_clip(m, args.in, args.animation);
    if (!clip) return failed(clip.error().message);
    Result<Garment> made = make_posed_garment(m, b, args.hold_area);
    if (!made) return failed(args.in + ": " + made.error().message);
    Garment& g = made.value();
    std::error_code ec;
    std::filesystem::create_directories(args.dump, ec);
    if (ec) return failed(args.dump + ": cannot create the folder (" + ec.message() + ")");
    const GltfAnimation& a = *clip.value();
    std::printf("  clip %u '%s', %.3f to %.3f s, %d frames; fold: %s\n", a.index, a.name.c_str(), double(a.start), double(a.end), args.frames,
                g.seams.empty() ? "none (no _FOLD seam)"
                : m.fold_driver.given ? ("joint '" + m.fold_driver.joint_name + "' against '" + m.fold_driver.reference_name + "', max_fold " +
                                         std::to_string(m.fold_driver.max_fold) + ", reach " + std::to_string(m.fold_driver.reach) + " (" + m.fold_driver.source + " extras)").c_str()
                                      : "the API's default driver (joint 1 against joint 0)");
    std::vector<glm::mat4> joints(m.skin.joint_names.size());
    GltfPoseScratch scratch;
    double g1 = 0.0, drift = 0.0, stretch = 0.0;
    for (int k = 0; k < args.frames; ++k) {
        const double t = args.frames == 1 ? double(a.end) : double(a.start) + (double(a.end) - double(a.start)) * k / (args.frames - 1);
        if (Status s = animated_joint_matrices(m.skin, a, t, scratch, joints); !s) return failed(args.in + ": " + s.error().message);
        Result<GarmentFrame> f = update_garment(g, joints);
        if (!f) return failed(args.in + ": frame " + std::to_string(k) + ": " + f.error().message);
        const std::string path = frame_path(args.dump, k);
        if (Status s = save_json(g.network, path); !s) return failed(s.error().message);
        const double st = max_edge_stretch_percent(g.rest, g.network);
        const double drive = f.value().drives.empty() ? 0.0 : f.value().drives[0];
        std::printf("  frame %03d t %.3f s: drive %.3f, G1 max %.6f deg, area drift %+.3f%%, max edge stretch %.2f%% (area step slide %.4g)\n", k,
                    t, drive, f.value().max_g1_error_degrees, f.value().area_drift_percent, st, f.value().slide);
        g1 = std::max(g1, f.value().max_g1_error_degrees);
        drift = std::max(drift, std::abs(f.value().area_drift_percent));
        stretch = std::max(stretch, st);
    }
    std::printf("  over the clip: G1 max %.6f deg, area drift max %.3f%%, max edge stretch %.2f%%\n", g1, drift, stretch);
    if (!g.seams.empty()) {
        Result<LayerSampler> sampler = make_layer_sampler(g.rest);
        Result<LayeredShare> share = sampler ? measure_layered_share(sampler.value(), g.network.patches) : Result<LayeredShare>(sampler.error());
        if (!share) return failed(args.in + ": " + share.error().message);
        std::printf("  layered share at the clip's end %.3f%%\n", share.value().share * 100.0);
    }
    std::printf("  wrote %s .. %s\n", frame_path(args.dump, 0).c_str(), frame_path(args.dump, args.frames - 1).c_str());
    return 0;
}

void print_summary(const std::string& in, bool limit, const GltfMesh& m, const GarmentBuild& b, double load_ms, double build_ms) {
    const GarmentBuildReport& r = b.report;
    std::printf("%s: %zu primitive(s), %zu triangles\n", in.c_str(), m.primitives, r.triangles);
    std::printf("  surface: %s\n", limit ? "the cage's limit surface (build_limit_surface)" : "through the vertices (build_garment)");
    std::printf("  quads paired %zu, triangles split %zu (quads subdivided %zu)\n", r.quads_paired, r.triangles_split, r.quads_subdivided);
    std::printf("  patches %zu, joined edges %zu, boundary edges %zu, crease edges %zu, non-manifold edges %zu\n", r.patches,
                b.network.edges.size(), r.boundary_edges, r.crease_edges, r.non_manifold_edges);
    std::printf("  max G1 error over interior edges %.6f deg\n", r.max_g1_error_degrees);
    std::printf("  skin: %s\n", m.mesh.joints.empty() ? "none" : (std::to_string(m.skin.joint_names.size()) + " joints kept").c_str());
    std::printf("  fold seam: %zu edges from _FOLD\n", b.fold.seam.size());
    std::printf("  time: load %.1f ms, build %.1f ms\n", load_ms, build_ms);
}

} // namespace

int main(int argc, char** argv) {
    Args args;
    if (!parse_args(argc, argv, args)) {
        std::fprintf(stderr,
                     "usage: %s garment.(gltf|glb) [--mesh NAME] [--surface interpolate|limit] --out network.json\n"
                     "       %s garment.(gltf|glb) [--mesh NAME] [--surface interpolate|limit] [--out network.json]\n"
                     "              --animation NAME|INDEX --frames N --dump-patches DIR [--no-area-hold]\n"
                     "       (N from 1 to 10000)\n",
                     argv[0], argv[0]);
        return 2;
    }
    GltfOptions options;
    options.mesh = args.mesh;
    const auto t0 = std::chrono::steady_clock::now();
    Result<GltfMesh> loaded = load_gltf(args.in, options);
    if (!loaded) return failed(loaded.error().message);
    const auto t1 = std::chrono::steady_clock::now();
    Result<GarmentBuild> built = args.limit ? build_limit_surface(loaded.value().mesh) : build_garment(loaded.value().mesh);
    if (!built) return failed(args.in + ": " + built.error().message);
    const auto t2 = std::chrono::steady_clock::now();
    for (const std::string& w : loaded.value().warnings) std::fprintf(stderr, "gregfold-import: warning: %s\n", w.c_str());
    auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
    print_summary(args.in, args.limit, loaded.value(), built.value(), ms(t0, t1), ms(t1, t2));
    if (!args.out.empty()) {
        if (Status s = save_json(built.value().network, args.out); !s) return failed(s.error().message);
        std::printf("  wrote %s\n", args.out.c_str());
    }
    return args.animation.empty() ? 0 : run_clip(args, loaded.value(), built.value());
}
