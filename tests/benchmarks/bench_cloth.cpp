// The seed's table 4.1, measured: Bullet's soft-body cloth (btSoftBody)
// beside the Gregory sleeve on the same garment and the same arm raise.
//
//   gregfold_bench_cloth [--frames N] [--markdown FILE] [--picture FILE.png]
//
// Same work for both: the sample's sleeve (radius 1.05, length 4.2, around
// the arm capsule of radius 0.72) while the arm rises from 0 to 180 degrees
// and falls back. The cloth is a tube mesh with as many vertices as the
// tessellated Gregory sleeve at the sample's level 24 (24 patches x 25^2),
// and a finer one with about twice as many; structural links and bending
// constraints, the top ring pinned to the shoulder, collision with the arm
// as a kinematic capsule, 10 position iterations, a 1/60 s frame in four
// fixed 1/240 s substeps.
//
// Per frame, for each: CPU time (median, 95th percentile), bytes uploaded to
// the GPU (control cages, or cloth vertices with normals), smoothness
// (largest and mean angle between normals of adjacent rendered triangles),
// area drift, and whether a tuck-under fold appears (the backtrack of the
// lateral line along the arm, as in the fold tests).
#include <algorithm>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include <btBulletDynamicsCommon.h>
#include <BulletSoftBody/btDefaultSoftBodySolver.h>
#include <BulletSoftBody/btSoftBodyHelpers.h>
#include <BulletSoftBody/btSoftBodyRigidBodyCollisionConfiguration.h>
#include <BulletSoftBody/btSoftRigidDynamicsWorld.h>

#include <glm/gtc/matrix_transform.hpp>

#include <gregfold/evaluate.h>
#include <gregfold/sleeve.h>
#include <gregfold/vulkan/renderer.h>

#include "camera.h"
#include "device.h"
#include "image_io.h"
#include "mesh_renderer.h"
#include "render_target.h"

using namespace gregfold;
// The "CPU ms" columns: this thread's CPU time, not the wall clock, so other
// work on the machine does not count (each garment steps on this thread).
double thread_cpu_ms() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return 1e3 * double(t.tv_sec) + 1e-6 * double(t.tv_nsec);
}

namespace {

const glm::vec3 kJoint{0.0f, 0.0f, 0.0f};
const float kRadius = SleeveDesc{}.radius, kLength = SleeveDesc{}.length;
constexpr float kArmRadius = 0.72f;
constexpr int kLevel = 24; // the sample's tessellation level

SleeveDesc sleeve_desc() {
    SleeveDesc d; // the shoulder sample's sleeve, hung from kJoint
    d.top_center += kJoint;
    return d;
}

double raise_at(int f, int frames) { return 90.0 * (1.0 - std::cos(2.0 * std::numbers::pi * f / (frames - 1))); }

glm::vec3 rotate_z(const glm::vec3& p, float a) {
    const glm::vec3 q = p - kJoint;
    return kJoint + glm::vec3(std::cos(a) * q.x - std::sin(a) * q.y, std::sin(a) * q.x + std::cos(a) * q.y, q.z);
}

// Triangles and their adjacency (by shared vertex pairs) of a mesh.
struct Surface {
    std::vector<glm::vec3> pos;
    std::vector<std::array<std::uint32_t, 3>> tris;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> adjacent; // triangle pairs sharing an edge
};

void build_adjacency(Surface& s) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> first;
    for (std::uint32_t t = 0; t < s.tris.size(); ++t) {
        for (int k = 0; k < 3; ++k) {
            auto e = std::minmax(s.tris[t][k], s.tris[t][(k + 1) % 3]);
            auto [it, fresh] = first.emplace(e, t);
            if (!fresh) s.adjacent.push_back({it->second, t});
        }
    }
}

struct Smoothness {
    double max_deg = 0.0, mean_deg = 0.0;
};
Smoothness smoothness(const Surface& s) {
    Smoothness out;
    double sum = 0.0;
    for (auto [a, b] : s.adjacent) {
        auto normal = [&](std::uint32_t t) {
            const auto& v = s.tris[t];
            return glm::normalize(glm::cross(s.pos[v[1]] - s.pos[v[0]], s.pos[v[2]] - s.pos[v[0]]));
        };
        const glm::vec3 na = normal(a), nb = normal(b);
        const double deg = std::atan2(double(glm::length(glm::cross(na, nb))), double(glm::dot(na, nb))) * 57.29577951308232;
        if (!std::isfinite(deg)) continue;
        out.max_deg = std::max(out.max_deg, deg);
        sum += deg;
    }
    out.mean_deg = s.adjacent.empty() ? 0.0 : sum / double(s.adjacent.size());
    return out;
}

double area(const Surface& s) {
    double a = 0.0;
    for (const auto& t : s.tris) a += 0.5 * double(glm::length(glm::cross(s.pos[t[1]] - s.pos[t[0]], s.pos[t[2]] - s.pos[t[0]])));
    return a;
}

bool finite(const Surface& s) {
    for (const glm::vec3& p : s.pos) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return false;
    }
    return true;
}

// How far the lateral line (from the shoulder down) goes back along the arm.
double backtrack(const std::vector<glm::vec3>& line, const glm::vec3& arm_axis) {
    double best = 0.0, furthest = -1e30;
    for (const glm::vec3& p : line) {
        const double x = glm::dot(p, arm_axis);
        furthest = std::max(furthest, x);
        best = std::max(best, furthest - x);
    }
    return best;
}

struct Series {
    std::string name;
    std::size_t vertices = 0;
    std::vector<double> cpu_ms;
    double bytes_per_frame = 0.0;
    Smoothness worst;
    double mean_sum = 0.0;
    int frames = 0;
    double max_drift = 0.0;
    double max_backtrack = 0.0;
    bool all_finite = true;

    void add(const Surface& s, double rest_area, double ms, double back) {
        cpu_ms.push_back(ms);
        const Smoothness sm = smoothness(s);
        worst.max_deg = std::max(worst.max_deg, sm.max_deg);
        mean_sum += sm.mean_deg;
        ++frames;
        max_drift = std::max(max_drift, std::abs(area(s) - rest_area) / rest_area);
        max_backtrack = std::max(max_backtrack, back);
        all_finite = all_finite && finite(s);
    }
    double percentile(double q) const {
        std::vector<double> v = cpu_ms;
        std::sort(v.begin(), v.end());
        return v.empty() ? 0.0 : v[std::min(v.size() - 1, std::size_t(q * double(v.size())))];
    }
};

// ---- Gregory: the sleeve, tessellated at the sample's level for measuring.
struct GregoryRun {
    Sleeve sleeve = make_sleeve(sleeve_desc()).value();
    GridBasis basis = make_grid_basis(kLevel + 1, kLevel + 1).value();
    Surface surface;
    std::vector<glm::vec3> pos, nrm;

    GregoryRun() {
        const std::size_t g = kLevel + 1, n = sleeve.network.patches.size();
        pos.resize(n * g * g);
        nrm.resize(pos.size());
        // Weld the patches' grids by position so adjacency crosses patch edges.
        tessellate();
        std::map<std::array<float, 3>, std::uint32_t> weld;
        std::vector<std::uint32_t> id(pos.size());
        for (std::size_t i = 0; i < pos.size(); ++i) {
            const std::array<float, 3> k = {std::round(pos[i].x * 1e4f), std::round(pos[i].y * 1e4f), std::round(pos[i].z * 1e4f)};
            id[i] = weld.emplace(k, std::uint32_t(weld.size())).first->second;
        }
        surface.pos.resize(weld.size());
        weld_ids = id;
        for (std::size_t p = 0; p < n; ++p) {
            for (std::size_t j = 0; j < g - 1; ++j) {
                for (std::size_t i = 0; i < g - 1; ++i) {
                    const std::size_t a = p * g * g + j * g + i;
                    surface.tris.push_back({id[a], id[a + 1], id[a + g + 1]});
                    surface.tris.push_back({id[a], id[a + g + 1], id[a + g]});
                }
            }
        }
        build_adjacency(surface);
    }
    std::vector<std::uint32_t> weld_ids;
    void tessellate() { (void)evaluate_grid(basis, sleeve.network.patches, pos, nrm); }
    void refresh_surface() {
        tessellate();
        for (std::size_t i = 0; i < pos.size(); ++i) surface.pos[weld_ids[i]] = pos[i];
    }
    std::vector<glm::vec3> lateral_line() const {
        std::vector<glm::vec3> line;
        for (int row = 0; row < sleeve.desc.along; ++row) {
            const Patch& p = sleeve.network.patches[std::size_t(row * sleeve.desc.around)];
            for (int i = 0; i <= 60; ++i) line.push_back(evaluate(p, 0.0f, float(i) / 60.0f).position);
        }
        return line;
    }
};

// ---- Bullet: a cloth tube.
struct ClothRun {
    int around, rings;
    btSoftBodyRigidBodyCollisionConfiguration config;
    btCollisionDispatcher dispatcher{&config};
    btDbvtBroadphase broadphase;
    btSequentialImpulseConstraintSolver solver;
    btDefaultSoftBodySolver soft_solver;
    btSoftRigidDynamicsWorld world{&dispatcher, &broadphase, &solver, &config, &soft_solver};
    btSoftBody* cloth = nullptr;
    btCapsuleShape arm_shape{kArmRadius, 4.4f - 2.0f * kArmRadius};
    btDefaultMotionState arm_motion; // a kinematic body's motion state gives Bullet its velocity
    btRigidBody* arm = nullptr;
    std::vector<glm::vec3> rest;
    Surface surface;

    ClothRun(int around_, int rings_) : around(around_), rings(rings_) {
        world.setGravity(btVector3(0, -9.8f, 0));
        btSoftBodyWorldInfo& info = world.getWorldInfo();
        info.m_gravity = btVector3(0, -9.8f, 0);
        info.m_sparsesdf.Initialize();
        std::vector<btScalar> verts;
        const glm::vec3 top = kJoint + glm::vec3(0.0f, -0.3f, 0.0f);
        for (int r = 0; r < rings; ++r) {
            for (int k = 0; k < around; ++k) {
                const float t = 2.0f * std::numbers::pi_v<float> * float(k) / float(around);
                const glm::vec3 p = top + glm::vec3(kRadius * std::cos(t), -kLength * float(r) / float(rings - 1), kRadius * std::sin(t));
                rest.push_back(p);
                verts.insert(verts.end(), {p.x, p.y, p.z});
            }
        }
        std::vector<int> tris;
        for (int r = 0; r + 1 < rings; ++r) {
            for (int k = 0; k < around; ++k) {
                const int a = r * around + k, b = r * around + (k + 1) % around, c = b + around, d = a + around;
                tris.insert(tris.end(), {a, b, c, a, c, d});
                surface.tris.push_back({std::uint32_t(a), std::uint32_t(b), std::uint32_t(c)});
                surface.tris.push_back({std::uint32_t(a), std::uint32_t(c), std::uint32_t(d)});
            }
        }
        build_adjacency(surface);
        cloth = btSoftBodyHelpers::CreateFromTriMesh(info, verts.data(), tris.data(), int(tris.size() / 3), false);
        cloth->m_materials[0]->m_kLST = 1.0f;
        cloth->m_materials[0]->m_kAST = 1.0f;
        cloth->generateBendingConstraints(2, cloth->m_materials[0]);
        cloth->m_cfg.piterations = 10;
        cloth->m_cfg.kDF = 0.4f;
        cloth->m_cfg.kDP = 0.01f;
        cloth->m_cfg.kCHR = 1.0f;
        cloth->m_cfg.collisions = btSoftBody::fCollision::SDF_RS | btSoftBody::fCollision::VF_SS;
        cloth->getCollisionShape()->setMargin(0.04f);
        cloth->setTotalMass(0.3f, true);
        for (int k = 0; k < around; ++k) cloth->setMass(k, 0.0f); // the top ring is pinned to the shoulder
        world.addSoftBody(cloth);
        btTransform tr;
        tr.setIdentity();
        arm = new btRigidBody(btRigidBody::btRigidBodyConstructionInfo(0.0f, &arm_motion, &arm_shape));
        arm->setCollisionFlags(arm->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
        arm->setActivationState(DISABLE_DEACTIVATION);
        set_arm(0.0f);
        world.addRigidBody(arm);
        surface.pos = rest;
    }
    ~ClothRun() {
        world.removeSoftBody(cloth);
        delete cloth;
        world.removeRigidBody(arm);
        delete arm;
    }
    void set_arm(float angle) {
        // The capsule's axis is y; it hangs from the joint and turns with the raise.
        const glm::vec3 centre = rotate_z(kJoint + glm::vec3(0.0f, -2.2f, 0.0f), angle);
        btTransform tr;
        tr.setIdentity();
        tr.setOrigin(btVector3(centre.x, centre.y, centre.z));
        tr.setRotation(btQuaternion(btVector3(0, 0, 1), angle));
        arm_motion.setWorldTransform(tr);
    }
    void step(float angle) {
        set_arm(angle);
        // The pinned ring follows the shoulder as the sleeve's top ring does (weight 0.75).
        for (int k = 0; k < around; ++k) {
            const glm::vec3 p = rotate_z(rest[std::size_t(k)], 0.75f * angle);
            cloth->m_nodes[k].m_x = btVector3(p.x, p.y, p.z);
            cloth->m_nodes[k].m_q = cloth->m_nodes[k].m_x;
        }
        // A 1/60 s frame in four fixed 1/240 s substeps, as cloth users run it.
        world.stepSimulation(1.0f / 60.0f, 4, 1.0f / 240.0f);
        for (int i = 0; i < cloth->m_nodes.size(); ++i) {
            const btVector3& x = cloth->m_nodes[i].m_x;
            surface.pos[std::size_t(i)] = glm::vec3(x.x(), x.y(), x.z());
        }
    }
    std::vector<glm::vec3> lateral_line() const {
        std::vector<glm::vec3> line;
        for (int r = 0; r < rings; ++r) line.push_back(surface.pos[std::size_t(r * around)]);
        return line;
    }
};

Result<headless::Image> render_pair(headless::Device& d, const GregoryRun& g, const ClothRun& c, double raise) {
    // The two garments side by side (the cloth 7 units to the right), at one arm angle.
    const std::uint32_t W = 480, H = 360;
    headless::Target* t = headless::create_target(d, W, H).value();
    vulkan::Renderer* r = headless::create_renderer_for(d, *t).value();
    vulkan::PatchBuffer* pb = vulkan::create_patch_buffer(d.context(), {64, 1}).value();
    Status ok = vulkan::upload(*pb, 0, g.sleeve.network.patches);
    headless::MeshRenderer host = headless::create_mesh_renderer(d, t->color_format, t->depth_format).value();
    std::vector<headless::MeshVertex> verts;
    std::vector<std::uint32_t> idx;
    for (const glm::vec3& p : c.surface.pos) verts.push_back({p + glm::vec3(7.0f, 0.0f, 0.0f), glm::vec3(0.0f)});
    for (const auto& tri : c.surface.tris) {
        const glm::vec3 n = glm::normalize(glm::cross(c.surface.pos[tri[1]] - c.surface.pos[tri[0]], c.surface.pos[tri[2]] - c.surface.pos[tri[0]]));
        for (std::uint32_t v : tri) {
            verts[v].normal += n;
            idx.push_back(v);
        }
    }
    for (headless::MeshVertex& v : verts) v.normal = glm::normalize(v.normal);
    headless::Mesh mesh = headless::create_mesh(d, verts, idx).value();
    const glm::vec3 centre = rotate_z(kJoint + glm::vec3(0.0f, -2.0f, 0.0f), float(glm::radians(raise))) + glm::vec3(3.5f, 0.0f, 0.0f);
    const glm::vec3 eye = centre + glm::vec3(0.0f, 2.0f, 14.0f);
    vulkan::DrawSettings s;
    s.view_proj = headless::view_projection(eye, centre, 45.0f, float(W) / float(H));
    s.camera_position = eye;
    s.width = W;
    s.height = H;
    s.tess_level = float(kLevel);
    s.outline = true;
    if (ok) {
        ok = headless::render(d, *t, glm::vec4(0.80f, 0.86f, 0.93f, 1.0f), [&](VkCommandBuffer cmd) -> Status {
            headless::draw_mesh(cmd, host, mesh, s.view_proj, glm::vec3(0.55f, 0.62f, 0.86f), s.light_direction, W, H);
            Result<vulkan::DrawStats> st = vulkan::record_draw(*r, cmd, *pb, 0, s);
            return st ? Status{} : Status{st.error()};
        });
    }
    headless::Image img = headless::copy_pixels(*t);
    headless::destroy_mesh(d, mesh);
    headless::destroy_mesh_renderer(d, host);
    vulkan::destroy_patch_buffer(pb);
    vulkan::destroy_renderer(r);
    headless::destroy_target(d, t);
    if (!ok) return ok.error();
    return img;
}

} // namespace

int main(int argc, char** argv) {
    int frames = 121;
    std::string markdown, picture;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--frames" && i + 1 < argc) frames = std::max(3, std::atoi(argv[++i]));
        else if (a == "--markdown" && i + 1 < argc) markdown = argv[++i];
        else if (a == "--picture" && i + 1 < argc) picture = argv[++i];
        else {
            std::fprintf(stderr, "usage: %s [--frames N] [--markdown FILE] [--picture FILE.png]\n", argv[0]);
            return 2;
        }
    }
    GregoryRun gregory;
    const std::size_t gregory_vertices = gregory.pos.size(); // rendered vertices, 24 x 25^2
    // Tubes with about as many vertices, and about twice as many.
    const int around1 = 120, rings1 = int(gregory_vertices / std::size_t(around1));
    const int around2 = 170, rings2 = int(2 * gregory_vertices / std::size_t(around2));
    ClothRun cloth1(around1, rings1), cloth2(around2, rings2);

    Series sg, s1, s2;
    sg.name = "Gregory sleeve (24 patches, level 24)";
    s1.name = "Bullet cloth, same vertices";
    s2.name = "Bullet cloth, finer";
    sg.vertices = gregory_vertices;
    s1.vertices = std::size_t(around1 * rings1);
    s2.vertices = std::size_t(around2 * rings2);
    sg.bytes_per_frame = double(gregory.sleeve.network.patches.size() * sizeof(Patch));
    s1.bytes_per_frame = double(s1.vertices) * 24.0;
    s2.bytes_per_frame = double(s2.vertices) * 24.0;
    gregory.refresh_surface();
    const double g_rest = area(gregory.surface), c1_rest = area(cloth1.surface), c2_rest = area(cloth2.surface);
    const float row = kLength / 3.0f;
    std::vector<headless::Image> tiles;
    Result<headless::Device*> dev = picture.empty() ? Result<headless::Device*>(Error{ErrorCode::invalid_argument, ""})
                                                    : headless::create_device({false});
    std::printf("%d frames of the raise 0 -> 180 -> 0 degrees\n", frames);
    for (int f = 0; f < frames; ++f) {
        const double raise = raise_at(f, frames);
        const float angle = float(glm::radians(raise));
        const glm::vec3 arm_axis = rotate_z(kJoint + glm::vec3(0, -1, 0), angle) - kJoint;
        ArmPose pose;
        pose.joint = kJoint;
        pose.angle = angle;
        double t0 = thread_cpu_ms();
        const Result<SleeveUpdate> updated = update_sleeve(gregory.sleeve, pose, raise / 180.0);
        const double g_ms = thread_cpu_ms() - t0;
        if (!updated) {
            std::fprintf(stderr, "gregfold_bench_cloth: %s\n", updated.error().message.c_str());
            if (dev) headless::destroy_device(dev.value());
            return 1;
        }
        gregory.refresh_surface();
        sg.add(gregory.surface, g_rest, g_ms, backtrack(gregory.lateral_line(), arm_axis) / row);
        t0 = thread_cpu_ms();
        cloth1.step(angle);
        const double c1_ms = thread_cpu_ms() - t0;
        s1.add(cloth1.surface, c1_rest, c1_ms, backtrack(cloth1.lateral_line(), arm_axis) / row);
        t0 = thread_cpu_ms();
        cloth2.step(angle);
        const double c2_ms = thread_cpu_ms() - t0;
        s2.add(cloth2.surface, c2_rest, c2_ms, backtrack(cloth2.lateral_line(), arm_axis) / row);
        // The picture: the frames at 90 degrees (a quarter through) and 180 (half way).
        if (dev && (f == (frames - 1) / 4 || f == (frames - 1) / 2)) {
            Result<headless::Image> pair = render_pair(*dev.value(), gregory, cloth1, raise);
            if (!pair) {
                std::fprintf(stderr, "gregfold_bench_cloth: %s\n", pair.error().message.c_str());
                headless::destroy_device(dev.value());
                return 1;
            }
            tiles.push_back(std::move(pair.value()));
        }
    }

    auto row_of = [&](const Series& s) {
        char line[512];
        std::snprintf(line, sizeof(line), "| %s | %zu | %.3f | %.3f | %.0f | %.2f | %.3f | %.2f | %s (%.1f%%) |", s.name.c_str(),
                      s.vertices, s.percentile(0.5), s.percentile(0.95), s.bytes_per_frame, s.worst.max_deg,
                      s.frames ? s.mean_sum / s.frames : 0.0, 100.0 * s.max_drift, s.max_backtrack > 0.05 ? "yes" : "no",
                      100.0 * s.max_backtrack);
        return std::string(line);
    };
    std::string table =
        "| garment | rendered vertices | CPU ms/frame (median) | CPU ms/frame (p95) | bytes uploaded/frame | max angle between adjacent triangles (deg) | mean angle (deg) | max area drift (%) | tuck-under fold (backtrack, % of a row) |\n"
        "|---|---|---|---|---|---|---|---|---|\n" +
        row_of(sg) + "\n" + row_of(s1) + "\n" + row_of(s2) + "\n";
    std::printf("\n%s", table.c_str());
    const bool complete = sg.frames == frames && s1.frames == frames && s2.frames == frames;
    const bool finite_all = sg.all_finite && s1.all_finite && s2.all_finite;
    std::printf("\ntable complete: %s, finite geometry for the whole motion: %s\n", complete ? "yes" : "no", finite_all ? "yes" : "no");
    if (!markdown.empty()) std::ofstream(markdown) << table;
    if (dev && !tiles.empty()) {
        headless::Image sheet = tiles[0];
        if (tiles.size() > 1) {
            sheet.height += tiles[1].height;
            sheet.rgba.insert(sheet.rgba.end(), tiles[1].rgba.begin(), tiles[1].rgba.end());
        }
        const Status written = headless::write_png(picture, sheet);
        headless::destroy_device(dev.value());
        if (!written) {
            std::fprintf(stderr, "gregfold_bench_cloth: %s\n", written.error().message.c_str());
            return 1;
        }
        std::printf("wrote %s (Gregory left, cloth right; top %.0f, bottom %.0f degrees)\n", picture.c_str(),
                    raise_at((frames - 1) / 4, frames), raise_at((frames - 1) / 2, frames));
    }
    return complete && finite_all ? 0 : 1;
}
