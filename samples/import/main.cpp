// gregfold-import: a glTF garment becomes a G1 Gregory patch network.
//
//   gregfold-import garment.glb [--mesh NAME] --out network.json
//
// Writes the core's JSON format (gregfold/network_json.h) and prints a
// summary: triangles, quads paired, triangles split, patches, boundary,
// crease and non-manifold edges, the max G1 error over the interior edges,
// and the time taken. Bad input is a message naming the problem and exit 1.
#include <chrono>
#include <cstdio>
#include <string>

#include <gregfold/garment_builder.h>
#include <gregfold/gltf.h>
#include <gregfold/network_json.h>

int main(int argc, char** argv) {
    std::string in, out;
    gregfold::GltfOptions options;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--out" && i + 1 < argc) out = argv[++i];
        else if (a == "--mesh" && i + 1 < argc) options.mesh = argv[++i];
        else if (!a.empty() && a[0] != '-' && in.empty()) in = a;
        else {
            in.clear();
            break;
        }
    }
    if (in.empty() || out.empty()) {
        std::fprintf(stderr, "usage: %s garment.(gltf|glb) [--mesh NAME] --out network.json\n", argv[0]);
        return 2;
    }
    const auto t0 = std::chrono::steady_clock::now();
    gregfold::Result<gregfold::GltfMesh> loaded = gregfold::load_gltf(in, options);
    if (!loaded) {
        std::fprintf(stderr, "gregfold-import: %s\n", loaded.error().message.c_str());
        return 1;
    }
    const auto t1 = std::chrono::steady_clock::now();
    gregfold::Result<gregfold::GarmentBuild> built = gregfold::build_garment(loaded.value().mesh);
    if (!built) {
        std::fprintf(stderr, "gregfold-import: %s: %s\n", in.c_str(), built.error().message.c_str());
        return 1;
    }
    const auto t2 = std::chrono::steady_clock::now();
    if (gregfold::Status s = gregfold::save_json(built.value().network, out); !s) {
        std::fprintf(stderr, "gregfold-import: %s\n", s.error().message.c_str());
        return 1;
    }
    for (const std::string& w : loaded.value().warnings) std::fprintf(stderr, "gregfold-import: warning: %s\n", w.c_str());
    const gregfold::GarmentBuildReport& r = built.value().report;
    auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
    std::printf("%s: %zu primitive(s), %zu triangles\n", in.c_str(), loaded.value().primitives, r.triangles);
    std::printf("  quads paired %zu, triangles split %zu (quads subdivided %zu)\n", r.quads_paired, r.triangles_split,
                r.quads_subdivided);
    std::printf("  patches %zu, joined edges %zu, boundary edges %zu, crease edges %zu, non-manifold edges %zu\n",
                r.patches, built.value().network.edges.size(), r.boundary_edges, r.crease_edges, r.non_manifold_edges);
    std::printf("  max G1 error over interior edges %.6f deg\n", r.max_g1_error_degrees);
    std::printf("  skin: %s\n", loaded.value().mesh.joints.empty() ? "none" : (std::to_string(loaded.value().skin.joint_names.size()) + " joints kept").c_str());
    std::printf("  time: load %.1f ms, build %.1f ms\n", ms(t0, t1), ms(t1, t2));
    std::printf("  wrote %s\n", out.c_str());
    return 0;
}
