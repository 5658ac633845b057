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
// tessellating, and the ratios. The compute path (gregfold/vulkan/evaluator.h)
// uploads the cages as the patch path does, tessellates them with a compute
// shader into the host's vertex buffer (positions and normals interleaved as
// the host's MeshVertex; the indices once, as the mesh path's) and draws them
// with the mesh path's pipeline: two submissions a frame, the evaluation's
// and the frame's, since the host's render() begins rendering itself.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include <gregfold/evaluate.h>
#include <gregfold/vulkan/evaluator.h>
#include <gregfold/vulkan/renderer.h>

#include "camera.h"
#include "device.h"
#include "mesh_renderer.h"
#include "render_target.h"
#include "resources.h"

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

// One configuration's line: the three paths' median frame times, in path order.
void print_row(int n, int level, std::size_t triangles, const std::array<double, 3>& ms, double patch_bytes,
               double mesh_bytes, double tess_ms, double eval_ms) {
    const double pm = ms[0], mm = ms[1], cm = ms[2];
    std::printf("%8d %6d %10zu %10.2f %10.2f %10.2f %10.2f %10.2f %13.0f %13.0f %9.1f   (mesh CPU tessellation %.2f ms;"
                " compute evaluation %.2f ms, %.0f B written on the device)\n",
                n, level, triangles, pm, mm, cm, pm > 0 ? mm / pm : 0.0, pm > 0 ? cm / pm : 0.0, patch_bytes, mesh_bytes,
                mesh_bytes / patch_bytes, tess_ms, eval_ms, mesh_bytes);
    std::fflush(stdout);
}

// The tessellator's triangles on a (level + 1)^2 grid per patch.
std::vector<std::uint32_t> grid_indices(int n, int level) {
    const int g = level + 1;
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
    return indices;
}

enum class Path { patch, mesh, compute };

// One evaluation into `target`, submitted and waited for.
Status evaluate_on_device(headless::Device& d, vulkan::Evaluator& e, const vulkan::PatchBuffer& pb, std::uint64_t frame,
                std::uint32_t level, const vulkan::EvaluateTarget& target) {
    Status recorded;
    const Status submitted = headless::submit_and_wait(d, [&](VkCommandBuffer cmd) {
        Result<vulkan::EvaluateStats> st = vulkan::record_evaluate(e, cmd, pb, frame, {}, level, target);
        if (!st) recorded = st.error();
    });
    return submitted ? recorded : submitted;
}

// The compute path's mesh: the evaluator writes positions and normals into
// the host's interleaved MeshVertex buffer and, once, the indices.
struct ComputeMesh {
    headless::Mesh mesh;
    vulkan::EvaluateTarget vertices; // per frame: positions and normals
};

ComputeMesh make_compute_mesh(headless::Device& d, vulkan::Evaluator& e, const vulkan::PatchBuffer& pb,
                              std::uint64_t frame, int n, int level) {
    const vulkan::EvaluateOutputBytes bytes = vulkan::evaluate_output_bytes(std::uint64_t(n), std::uint32_t(level));
    ComputeMesh c;
    c.mesh.vertices = headless::create_buffer(d, bytes.vertices * sizeof(headless::MeshVertex),
                                              VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT)
                          .value();
    c.mesh.indices = headless::create_buffer(d, bytes.index_bytes,
                                             VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDEX_BUFFER_BIT)
                         .value();
    c.mesh.index_count = std::uint32_t(bytes.indices);
    const VkDeviceSize size = c.mesh.vertices.size;
    c.vertices.positions = {c.mesh.vertices.buffer, 0, size, sizeof(headless::MeshVertex)};
    c.vertices.normals = {c.mesh.vertices.buffer, 12, size - 12, sizeof(headless::MeshVertex)};
    vulkan::EvaluateTarget indices;
    indices.indices = {c.mesh.indices.buffer, 0, bytes.index_bytes, 0};
    const Status ok = evaluate_on_device(d, e, pb, frame, std::uint32_t(level), indices);
    if (!ok) {
        std::fprintf(stderr, "compute path: %s\n", ok.error().message.c_str());
        std::exit(1);
    }
    return c;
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
    vulkan::Evaluator* evaluator = vulkan::create_evaluator({d.context(), 64}).value();
    // "compute" uploads the patch path's bytes; its mesh (the mesh path's
    // bytes) is written on the device.
    std::printf("%8s %6s %10s %10s %10s %10s %10s %10s %13s %13s %9s\n", "patches", "level", "triangles", "patch ms",
                "mesh ms", "compute ms", "mesh/patch", "comp/patch", "patch B/frame", "mesh B/frame", "B ratio");
    std::uint64_t frame = 0; // counts on over every configuration: frame slots see increasing frame numbers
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
            const std::vector<std::uint32_t> indices = grid_indices(n, level);
            headless::Mesh mesh = headless::create_mesh(d, verts, indices).value();
            vulkan::DrawSettings s;
            s.view_proj = camera(n);
            s.width = W;
            s.height = H;
            s.tess_level = float(level);
            std::vector<double> patch_ms, mesh_ms, compute_ms, tess_ms, eval_ms;
            if (!vulkan::upload(*pb, frame, patches)) std::exit(1);
            ComputeMesh computed = make_compute_mesh(d, *evaluator, *pb, frame++, n, level);
            const auto run = [&](Path path) {
                std::vector<double>& out = path == Path::mesh ? mesh_ms : path == Path::patch ? patch_ms : compute_ms;
                const Clock::time_point start = Clock::now();
                for (int f = 0; f < 200; ++f) {
                    const Clock::time_point t0 = Clock::now();
                    Status ok;
                    if (path == Path::mesh) {
                        (void)evaluate_grid(basis, patches, pos, nrm);
                        for (std::size_t v = 0; v < pos.size(); ++v) verts[v] = {pos[v], nrm[v]};
                        const Clock::time_point t1 = Clock::now();
                        tess_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
                        headless::update_mesh(mesh, verts);
                        ok = headless::render(d, *target, glm::vec4(1), [&](VkCommandBuffer cmd) -> Status {
                            headless::draw_mesh(cmd, mesh_renderer, mesh, s.view_proj, s.base_color, s.light_direction, W, H);
                            return {};
                        });
                    } else if (path == Path::patch) {
                        ok = vulkan::upload(*pb, frame, patches);
                        if (ok) {
                            ok = headless::render(d, *target, glm::vec4(1), [&](VkCommandBuffer cmd) -> Status {
                                Result<vulkan::DrawStats> st = vulkan::record_draw(*renderer, cmd, *pb, frame, s);
                                return st ? Status{} : Status{st.error()};
                            });
                        }
                        ++frame;
                    } else {
                        ok = vulkan::upload(*pb, frame, patches);
                        if (ok) ok = evaluate_on_device(d, *evaluator, *pb, frame, std::uint32_t(level), computed.vertices);
                        eval_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
                        if (ok) {
                            ok = headless::render(d, *target, glm::vec4(1), [&](VkCommandBuffer cmd) -> Status {
                                headless::draw_mesh(cmd, mesh_renderer, computed.mesh, s.view_proj, s.base_color,
                                                    s.light_direction, W, H);
                                return {};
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
            run(Path::patch);
            run(Path::mesh);
            run(Path::compute);
            print_row(n, level, indices.size() / 3, {median(patch_ms), median(mesh_ms), median(compute_ms)},
                      double(n) * sizeof(Patch), double(verts.size()) * sizeof(headless::MeshVertex), median(tess_ms),
                      median(eval_ms));
            headless::destroy_buffer(d, computed.mesh.vertices);
            headless::destroy_buffer(d, computed.mesh.indices);
            headless::destroy_mesh(d, mesh);
        }
        vulkan::destroy_patch_buffer(pb);
    }
    headless::destroy_mesh_renderer(d, mesh_renderer);
    vulkan::destroy_evaluator(evaluator);
    vulkan::destroy_renderer(renderer);
    headless::destroy_target(d, target);
    headless::destroy_device(&d);
    return 0;
}
