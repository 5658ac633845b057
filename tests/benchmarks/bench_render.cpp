// Frame time of Gregfold's tessellated patches beside the same surfaces as a
// CPU-tessellated indexed mesh with the same triangles, at 1280x720, on
// whatever Vulkan device the headless host finds (lavapipe on CI).
//
//   gregfold_bench_render [--patches 1,100,2000] [--levels 4,16,32] [--seconds S]
//
// Per configuration it prints the median frame time of each path (record,
// submit, wait, read-back; no validation layer), the bytes each uploads per
// frame (the patch path uploads control cages; the mesh path, deforming like
// the cloth, re-uploads its vertices), the CPU time the mesh path spends
// tessellating, and the ratios.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include <gregfold/evaluate.h>
#include <gregfold/vulkan/renderer.h>

#include "camera.h"
#include "device.h"
#include "mesh_renderer.h"
#include "render_target.h"

using namespace gregfold;
using Clock = std::chrono::steady_clock;

namespace {

std::vector<int> parse_list(const char* text) {
    std::vector<int> out;
    std::stringstream ss(text);
    std::string item;
    while (std::getline(ss, item, ',')) out.push_back(std::atoi(item.c_str()));
    return out;
}

std::vector<Patch> tiled_patches(int n) {
    const int side = int(std::ceil(std::sqrt(double(n))));
    std::vector<Patch> out;
    for (int p = 0; p < n; ++p) {
        const float x0 = float(p % side) - 0.5f * float(side), y0 = float(p / side) - 0.5f * float(side);
        std::array<glm::vec3, 16> g;
        for (int k = 0; k < 16; ++k) {
            const float x = x0 + 0.95f / 3.0f * float(k % 4), y = y0 + 0.95f / 3.0f * float(k / 4);
            g[k] = glm::vec3(x, y, 0.15f * std::sin(2.0f * x) * std::cos(1.5f * y));
        }
        Patch patch = make_bezier_patch(g);
        patch.at(1, 1, 1).z += 0.1f; // a genuine Gregory patch
        out.push_back(patch);
    }
    return out;
}

glm::mat4 camera(int n) {
    const float side = std::ceil(std::sqrt(float(n)));
    return headless::view_projection(glm::vec3(0.0f, -0.4f * side, 1.4f * side + 1.5f), glm::vec3(0.0f), 45.0f,
                                     1280.0f / 720.0f, 0.1f, 1000.0f);
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}

} // namespace

int main(int argc, char** argv) {
    std::vector<int> counts{1, 100, 2000}, levels{4, 16, 32};
    double seconds = 1.0;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--patches" && i + 1 < argc) counts = parse_list(argv[++i]);
        else if (a == "--levels" && i + 1 < argc) levels = parse_list(argv[++i]);
        else if (a == "--seconds" && i + 1 < argc) seconds = std::atof(argv[++i]);
        else {
            std::fprintf(stderr, "usage: %s [--patches 1,100,2000] [--levels 4,16,32] [--seconds S]\n", argv[0]);
            return 2;
        }
    }
    Result<headless::Device*> dev = headless::create_device({false});
    if (!dev) {
        std::fprintf(stderr, "gregfold_bench_render: %s\n", dev.error().message.c_str());
        return 1;
    }
    headless::Device& d = *dev.value();
    const std::uint32_t W = 1280, H = 720;
    headless::Target* target = headless::create_target(d, W, H).value();
    vulkan::Renderer* renderer = headless::create_renderer_for(d, *target).value();
    headless::MeshRenderer mesh_renderer = headless::create_mesh_renderer(d, target->color_format, target->depth_format).value();

    std::printf("device: %s, %ux%u, median of frames within ~%.1f s per path\n", d.name.c_str(), W, H, seconds);
    std::printf("%8s %6s %10s %12s %12s %10s %13s %13s %9s\n", "patches", "level", "triangles", "patch ms", "mesh ms",
                "mesh/patch", "patch B/frame", "mesh B/frame", "B ratio");
    for (int n : counts) {
        const std::vector<Patch> patches = tiled_patches(n);
        vulkan::PatchBuffer* pb = vulkan::create_patch_buffer(d.context(), {std::uint32_t(n), 2}).value();
        for (int level : levels) {
            const int g = level + 1;
            // The mesh path: the same (u, v) grid as the tessellator's equal
            // spacing at this level, so the same vertices and triangles.
            const GridBasis basis = make_grid_basis(g, g).value();
            std::vector<glm::vec3> pos(std::size_t(n) * g * g), nrm(pos.size());
            std::vector<headless::MeshVertex> verts(pos.size());
            std::vector<std::uint32_t> indices;
            indices.reserve(std::size_t(n) * level * level * 6);
            for (int p = 0; p < n; ++p) {
                const std::uint32_t base = std::uint32_t(p * g * g);
                for (int j = 0; j < level; ++j) {
                    for (int i = 0; i < level; ++i) {
                        const std::uint32_t a = base + std::uint32_t(j * g + i);
                        indices.insert(indices.end(), {a, a + 1, a + std::uint32_t(g) + 1, a, a + std::uint32_t(g) + 1, a + std::uint32_t(g)});
                    }
                }
            }
            headless::Mesh mesh = headless::create_mesh(d, verts, indices).value();
            vulkan::DrawSettings s;
            s.view_proj = camera(n);
            s.width = W;
            s.height = H;
            s.tess_level = float(level);
            std::vector<double> patch_ms, mesh_ms, tess_ms;
            std::uint64_t frame = 0;
            const auto run = [&](bool mesh_path) {
                std::vector<double>& out = mesh_path ? mesh_ms : patch_ms;
                const Clock::time_point start = Clock::now();
                for (int f = 0; f < 200; ++f) {
                    const Clock::time_point t0 = Clock::now();
                    Status ok;
                    if (mesh_path) {
                        (void)evaluate_grid(basis, patches, pos, nrm);
                        for (std::size_t v = 0; v < pos.size(); ++v) verts[v] = {pos[v], nrm[v]};
                        const Clock::time_point t1 = Clock::now();
                        tess_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
                        headless::update_mesh(mesh, verts);
                        ok = headless::render(d, *target, glm::vec4(1), [&](VkCommandBuffer cmd) -> Status {
                            headless::draw_mesh(cmd, mesh_renderer, mesh, s.view_proj, s.base_color, s.light_direction, W, H);
                            return {};
                        });
                    } else {
                        ok = vulkan::upload(*pb, frame, patches);
                        if (ok) {
                            ok = headless::render(d, *target, glm::vec4(1), [&](VkCommandBuffer cmd) -> Status {
                                Result<vulkan::DrawStats> st = vulkan::record_draw(*renderer, cmd, *pb, frame, s);
                                return st ? Status{} : Status{st.error()};
                            });
                        }
                        ++frame;
                    }
                    if (!ok) {
                        std::fprintf(stderr, "render failed: %s\n", ok.error().message.c_str());
                        std::exit(1);
                    }
                    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
                    if (f > 0 || seconds <= 0.0) out.push_back(ms); // frame 0 warms up
                    if (f >= 2 && std::chrono::duration<double>(Clock::now() - start).count() > seconds) break;
                }
            };
            run(false);
            run(true);
            const double pm = median(patch_ms), mm = median(mesh_ms);
            const double patch_bytes = double(n) * sizeof(Patch);
            const double mesh_bytes = double(verts.size()) * sizeof(headless::MeshVertex);
            std::printf("%8d %6d %10zu %12.2f %12.2f %10.2f %13.0f %13.0f %9.1f   (mesh CPU tessellation %.2f ms)\n", n,
                        level, indices.size() / 3, pm, mm, pm > 0 ? mm / pm : 0.0, patch_bytes, mesh_bytes,
                        mesh_bytes / patch_bytes, median(tess_ms));
            std::fflush(stdout);
            headless::destroy_mesh(d, mesh);
        }
        vulkan::destroy_patch_buffer(d.context(), pb);
    }
    headless::destroy_mesh_renderer(d, mesh_renderer);
    vulkan::destroy_renderer(renderer);
    headless::destroy_target(d, target);
    headless::destroy_device(&d);
    return 0;
}
