// gregfold-g1-demo: two curved Gregory patches joined along a shared edge.
// Evaluates them, prints the seam's G1 error before and after connect_g1
// (and with the seed's printed eq. 3.8, to show the correction), and writes
// the connected pair in the core's JSON format.
//
//   gregfold-g1-demo [--out DIR]     (default DIR: out/g1_demo)

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include <gregfold/connect.h>
#include <gregfold/evaluate.h>
#include <gregfold/measure.h>
#include <gregfold/network.h>
#include <gregfold/network_json.h>

using namespace gregfold;

namespace {

// A 4x4 Bezier grid over [x0, x0+3] x [0, 3] bent and twisted (so the seam
// curves out of any one plane, where eq. 3.8 as printed shows its error), with a
// bump so the seam is not trivially flat.
Patch bent_patch(float x0, float bump) {
    std::array<glm::vec3, 16> grid;
    for (int j = 0; j < 4; ++j) {
        for (int i = 0; i < 4; ++i) {
            const float x = x0 + float(i), y = float(j);
            grid[i + 4 * j] = glm::vec3(x, y, 0.08f * x * x + 0.05f * y * y + 0.04f * x * y * y);
        }
    }
    Patch p = make_bezier_patch(grid);
    p.at(1, 1, 0).z += bump;
    p.at(2, 2, 1).z -= bump;
    return p;
}

void print_seam(const char* label, const PatchNetwork& net) {
    const SharedEdge& e = net.edges[0];
    Result<double> err = g1_error_degrees(net.patches[e.a], e.ea, net.patches[e.b], e.eb, e.reversed);
    if (err) std::printf("  %-34s seam G1 error %10.6f deg\n", label, err.value());
    else std::printf("  %-34s %s\n", label, err.error().message.c_str());
}

} // namespace

int main(int argc, char** argv) {
    std::filesystem::path out_dir = "out/g1_demo";
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
            out_dir = argv[++i];
        } else {
            std::fprintf(stderr, "usage: %s [--out DIR]\n", argv[0]);
            return 2;
        }
    }

    PatchNetwork net;
    net.patches = {bent_patch(0.0f, 0.6f), bent_patch(3.0f, -0.4f)};
    net.edges = {{0, Edge::u1, 1, Edge::u0, false}};

    std::printf("gregfold-g1-demo: two bicubic Gregory patches sharing A.u1 = B.u0\n");
    const SurfacePoint mid = evaluate(net.patches[0], 0.5f, 0.5f);
    std::printf("  A(0.5, 0.5) = (%.4f, %.4f, %.4f), normal (%.4f, %.4f, %.4f)\n", mid.position.x, mid.position.y,
                mid.position.z, mid.normal.x, mid.normal.y, mid.normal.z);
    const CubicBezier seam = boundary_curve(net.patches[0], Edge::u1);
    std::printf("  seam length %.9f (polyline, eq. 4.4: %.9f)\n", curve_length(seam), polyline_length(seam, 100));
    std::printf("  areas A %.6f, B %.6f\n", patch_area(net.patches[0]), patch_area(net.patches[1]));
    print_seam("before connection:", net);

    PatchNetwork seed = net;
    G1Options printed;
    printed.formula = G1Formula::seed_printed;
    if (Result<G1Connection> r = connect_g1(seed.patches[0], Edge::u1, seed.patches[1], Edge::u0, false, printed); !r) {
        std::fprintf(stderr, "error: %s\n", r.error().message.c_str());
        return 1;
    }
    print_seam("seed's printed eq. 3.8:", seed);

    Result<ConnectReport> report = connect_all(net);
    if (!report) {
        std::fprintf(stderr, "error: %s\n", report.error().message.c_str());
        return 1;
    }
    print_seam("connect_all (docs/g1-connection.md):", net);
    const G1Connection coeffs = [&] {
        PatchNetwork copy = net;
        return connect_g1(copy.patches[0], Edge::u1, copy.patches[1], Edge::u0, false).value();
    }();
    std::printf("  k0 %.6f  h0 %.6f  k1 %.6f  h1 %.6f\n", coeffs.k0, coeffs.h0, coeffs.k1, coeffs.h1);

    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    const std::filesystem::path file = out_dir / "network.json";
    if (Status s = save_json(net, file); !s) {
        std::fprintf(stderr, "error: %s\n", s.error().message.c_str());
        return 1;
    }
    std::printf("  wrote %s\n", file.string().c_str());
    return 0;
}
