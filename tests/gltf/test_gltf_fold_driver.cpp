// The fold's driver from the file (extras.gregfold_fold, docs/gltf.md#extras)
// and the fold amount as a length (docs/fold.md#fold-amount).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include <gregfold/evaluate.h>
#include <gregfold/fold_measure.h>
#include <gregfold/garment.h>
#include <gregfold/measure.h>
#include <gregfold/garment_builder.h>
#include <gregfold/gltf.h>
#include <gregfold/limit_surface.h>
#include <gregfold/network.h>
#include <gregfold/network_fold.h>

#include "assets.h"
#include "rig.h"

using namespace gregfold;
using namespace gregfold_test;

namespace {

constexpr auto npos = std::string::npos;

const fs::path kFoldSleeve = fs::path(GREGFOLD_GLTF_FIXTURES) / "fold_sleeve.gltf";

// shoulder (node 1) > upper_arm (node 2, 1 down) > forearm (node 3, 1 further down): joints 0, 1, 2.
Rig arm_rig(const std::string& fold_json) {
    Rig rig;
    rig.mesh_node = R"({"mesh":0,"skin":0,"extras":{"gregfold_fold":)" + fold_json + "}}";
    rig.nodes = {R"({"name":"shoulder","children":[2]})", R"({"name":"upper_arm","translation":[0,-1,0],"children":[3]})",
                 R"({"name":"forearm","translation":[0,-1,0]})"};
    rig.skin = R"({"joints":[1,2,3]})";
    return rig;
}

std::string rig_error(const std::string& name, const Rig& rig) {
    const std::string e = load_error(write_rig(name, rig));
    EXPECT_NE(e.find(name + ".gltf: "), npos) << e;
    return e;
}

} // namespace

TEST(GltfFoldDriver, TheFixturesDriverIsReadWithItsJointsResolved) {
    Result<GltfMesh> m = load_gltf(kFoldSleeve);
    ASSERT_TRUE(m) << m.error().message;
    const GltfFoldDriver& d = m.value().fold_driver;
    ASSERT_TRUE(d.given);
    EXPECT_EQ(d.source, "mesh 0 'sleeve'");
    EXPECT_EQ(m.value().skin.joint_names[d.driver.joint], "upper_arm");
    EXPECT_EQ(m.value().skin.joint_names[d.driver.reference_joint], "shoulder");
    EXPECT_EQ(d.driver.curve, DriveCurve::ease_out);
    EXPECT_NEAR(d.driver.angle_from, glm::radians(20.0f), 1e-6f);
    EXPECT_NEAR(d.driver.angle_to, glm::radians(120.0f), 1e-6f);
    EXPECT_FLOAT_EQ(d.max_fold, 0.016f);
    EXPECT_EQ(d.lift_side, glm::vec3(0.0f, 1.0f, 0.0f));
}

// The bone, from upper_arm to its child forearm at rest, points down the arm.
TEST(GltfFoldDriver, TheBoneRunsFromTheJointToItsChildJointAtRest) {
    Result<GltfMesh> m = load_gltf(write_rig("fd_bone", arm_rig(R"({"joint":"upper_arm","relative_to":"shoulder","max_fold":0.1})")));
    ASSERT_TRUE(m) << m.error().message;
    const JointAngleDriver& d = m.value().fold_driver.driver;
    EXPECT_NEAR(glm::length(d.bone - glm::vec3(0.0f, -1.0f, 0.0f)), 0.0f, 1e-6f);
    EXPECT_EQ(d.reference, d.bone);
    EXPECT_NEAR(glm::length(m.value().fold_driver.lift_side - glm::vec3(0.0f, 1.0f, 0.0f)), 0.0f, 1e-6f) << "default: up the bone";
}

// docs/gltf.md#extras: `reach` is a length in the file's units; without it
// the fold bends cloth kReachPerFold of its amount from the seam.
TEST(GltfFoldDriver, TheReachIsTheFilesOrElseTheDefaultShareOfTheAmount) {
    Result<GltfMesh> given = load_gltf(write_rig("fd_reach", arm_rig(R"({"joint":"upper_arm","max_fold":0.1,"reach":0.25})")));
    ASSERT_TRUE(given) << given.error().message;
    EXPECT_FLOAT_EQ(given.value().fold_driver.reach, 0.25f);
    Result<GltfMesh> absent = load_gltf(write_rig("fd_no_reach", arm_rig(R"({"joint":"upper_arm","max_fold":0.1})")));
    ASSERT_TRUE(absent) << absent.error().message;
    EXPECT_FLOAT_EQ(absent.value().fold_driver.reach, kReachPerFold * 0.1f);
    NetworkFoldDesc seam;
    use_fold_driver(given.value().fold_driver, seam);
    EXPECT_FLOAT_EQ(seam.reach, 0.25f);
}

TEST(GltfFoldDriver, WithoutRelativeToTheParentJointIsTheReference) {
    Result<GltfMesh> m = load_gltf(write_rig("fd_parent", arm_rig(R"({"joint":"forearm","max_fold":0.1})")));
    ASSERT_TRUE(m) << m.error().message;
    EXPECT_EQ(m.value().fold_driver.reference_name, "upper_arm");
}

// Posed by the file's own clip (the fixture's upper_arm at 0, 60 and 120
// degrees at 0, 1 and 2 s), the drive follows the file's curve.
TEST(GltfFoldDriver, TheDriveAlongTheFixturesClipFollowsItsCurve) {
    Result<GltfMesh> m = load_gltf(kFoldSleeve);
    ASSERT_TRUE(m) << m.error().message;
    ASSERT_EQ(m.value().animations.size(), 1u);
    const GltfFoldDriver& d = m.value().fold_driver;
    std::vector<glm::mat4> joints(m.value().skin.joint_names.size());
    GltfPoseScratch scratch;
    for (auto [time, degrees] : {std::pair{0.0, 0.0}, {0.5, 30.0}, {1.0, 60.0}, {2.0, 120.0}}) {
        ASSERT_TRUE(animated_joint_matrices(m.value().skin, m.value().animations[0], time, scratch, joints));
        Result<double> drive = drive_from_pose(d.driver, joints);
        ASSERT_TRUE(drive) << drive.error().message;
        const double x = std::clamp((degrees - 20.0) / 100.0, 0.0, 1.0);
        EXPECT_NEAR(drive.value(), x * (2.0 - x), 1e-5) << "at " << time << " s";
    }
}

TEST(GltfFoldDriver, HostileValuesAreErrorsNamingTheFileTheNodeAndTheKey) {
    const std::pair<const char*, const char*> cases[] = {
        {R"({"joint":"upper_arm","max_fold":-1})", "node 0 extras.gregfold_fold max_fold is -1, not a length from 0 to 1e8"},
        {R"({"joint":"upper_arm","max_fold":"0.1"})", "node 0 extras.gregfold_fold max_fold is \"0.1\", not a length"},
        {R"({"joint":"upper_arm","max_fold":1e30})", "max_fold is 1e+30, not a length"},
        {R"({"joint":"upper_arm"})", "node 0 extras.gregfold_fold has no max_fold"},
        {R"({"max_fold":0.1})", "node 0 extras.gregfold_fold has no joint"},
        {R"({"joint":5,"max_fold":0.1})", "node 0 extras.gregfold_fold joint is 5, not a joint name"},
        {R"({"joint":"elbow","max_fold":0.1})", "joint 'elbow' is not a joint of skin 0 (its joints: 'shoulder', 'upper_arm', 'forearm')"},
        {R"({"joint":"upper_arm","relative_to":"upper_arm","max_fold":0.1})", "relative_to is the joint itself ('upper_arm')"},
        {R"({"joint":"shoulder","max_fold":0.1})", "has no relative_to, and joint 'shoulder' has no parent joint"},
        // 4294967316 is 20 as a 32-bit int, which is what tinygltf's copy of extras would hold.
        {R"({"joint":"upper_arm","from_degrees":4294967316,"max_fold":0.1})", "from_degrees is 4294967316, not an angle from 0 to 180 degrees"},
        {R"({"joint":"upper_arm","from_degrees":90,"to_degrees":90,"max_fold":0.1})", "from_degrees equals to_degrees (90)"},
        {R"({"joint":"upper_arm","curve":"bouncy","max_fold":0.1})", "curve is \"bouncy\", not \"linear\", \"smoothstep\" or \"ease_out\""},
        {R"({"joint":"upper_arm","lift_side":[0,0,0],"max_fold":0.1})", "lift_side is [0,0,0], not a direction"},
        {R"({"joint":"upper_arm","lift_side":[0,null,1],"max_fold":0.1})", "lift_side is [0,null,1], not a direction"},
        {R"({"joint":"upper_arm","bone":[1,2],"max_fold":0.1})", "bone is [1,2], not a direction"},
        {R"({"joint":"upper_arm","lift_ratio":-0.5,"max_fold":0.1})", "lift_ratio is -0.5, not a ratio from 0 to 10"},
        {R"({"joint":"upper_arm","reach":-0.2,"max_fold":0.1})", "node 0 extras.gregfold_fold reach is -0.2, not a length from 0 to 1e8"},
        {R"([1,2,3])", "node 0 extras.gregfold_fold is [1,2,3], not a JSON object"},
    };
    int k = 0;
    for (const auto& [json, expected] : cases) {
        const std::string e = rig_error("fd_hostile_" + std::to_string(k++), arm_rig(json));
        EXPECT_NE(e.find(expected), npos) << json << "\n" << e;
    }
}

// Only an imported node's or mesh's driver can apply, so only theirs are errors.
TEST(GltfFoldDriver, ABadDriverOnANodeThatIsNotImportedIsNoError) {
    Rig rig = arm_rig(R"({"joint":"upper_arm","max_fold":0.1})");
    rig.nodes[0] = R"({"name":"shoulder","children":[2],"extras":{"gregfold_fold":{"joint":"upper_arm","max_fold":-1}}})";
    Result<GltfMesh> m = load_gltf(write_rig("fd_not_imported", rig));
    ASSERT_TRUE(m) << m.error().message;
    EXPECT_EQ(m.value().fold_driver.source, "node 0");
}

TEST(GltfFoldDriver, ADriverOnAMeshWithoutASkinIsAnError) {
    const std::string e =
        load_error(write_gltf("fd_no_skin", grid_asset(2, 2, 2, "fd_no_skin.bin", R"(,"name":"cloth","extras":{"gregfold_fold":{"joint":"arm","max_fold":1}})")));
    EXPECT_NE(e.find("fd_no_skin.gltf: node 0 'cloth' extras.gregfold_fold names joint 'arm', but no imported mesh is skinned"), npos) << e;
}

TEST(GltfFoldDriver, TheNodesDriverOverridesItsMeshsWithAWarning) {
    Asset a = arm_rig(R"({"joint":"upper_arm","max_fold":0.1})").asset("fd_both.bin");
    replace_once(a, R"({"name":"quad",)", R"({"name":"quad","extras":{"gregfold_fold":{"joint":"forearm","max_fold":0.5}},)");
    Result<GltfMesh> m = load_gltf(write_gltf("fd_both", a));
    ASSERT_TRUE(m) << m.error().message;
    EXPECT_EQ(m.value().fold_driver.joint_name, "upper_arm");
    EXPECT_EQ(m.value().fold_driver.source, "node 0");
    bool warned = false;
    for (const std::string& w : m.value().warnings) warned = warned || w.find("mesh 0 'quad' extras.gregfold_fold is ignored") != npos;
    EXPECT_TRUE(warned);
}

TEST(GltfFoldDriver, UnknownKeysAreIgnoredWithAWarning) {
    Result<GltfMesh> m = load_gltf(write_rig("fd_unknown", arm_rig(R"({"joint":"upper_arm","max_fold":0.1,"max_fld":3})")));
    ASSERT_TRUE(m) << m.error().message;
    bool warned = false;
    for (const std::string& w : m.value().warnings) warned = warned || w.find("extras.gregfold_fold: unknown key 'max_fld' ignored") != npos;
    EXPECT_TRUE(warned);
}

namespace {

// A tube of radius 1 and length 3 along -y, `around` x `rows` quads, _FOLD
// painted on the ring one unit down (rows a multiple of 3).
TriangleMesh painted_tube(int around, int rows) {
    TriangleMesh m;
    for (int r = 0; r <= rows; ++r) {
        for (int k = 0; k < around; ++k) {
            const float a = 2.0f * std::numbers::pi_v<float> * float(k) / float(around);
            m.positions.push_back({std::cos(a), -3.0f * float(r) / float(rows), std::sin(a)});
            m.normals.push_back({std::cos(a), 0.0f, std::sin(a)});
            m.fold.push_back(r == rows / 3 ? 1.0f : 0.0f);
        }
    }
    for (int r = 0; r < rows; ++r) {
        for (int k = 0; k < around; ++k) {
            const auto at = [&](int rr, int kk) { return std::uint32_t(rr * around + kk % around); };
            m.indices.insert(m.indices.end(), {at(r, k), at(r, k + 1), at(r + 1, k + 1), at(r, k), at(r + 1, k + 1), at(r + 1, k)});
        }
    }
    return m;
}

// The largest distance a surface point moves (each patch on a 9 x 9 grid)
// when the seam folds at drive 1 and the network is reconnected.
// The mesh's build at rest and folded by its painted seam at drive 1, then
// reconnected; `reach` as NetworkFoldDesc::reach where given.
struct RestAndFolded {
    PatchNetwork rest, folded;
};

RestAndFolded fold_fully(const TriangleMesh& mesh, FoldUnit unit, float max_fold, std::optional<float> reach = std::nullopt) {
    Result<GarmentBuild> b = build_garment(mesh);
    EXPECT_TRUE(b) << b.error().message;
    NetworkFoldDesc desc = b.value().fold;
    EXPECT_FALSE(desc.seam.empty());
    desc.unit = unit;
    desc.max_fold = max_fold;
    if (reach) desc.reach = *reach;
    Result<NetworkFold> fold = make_network_fold(b.value().network, desc);
    EXPECT_TRUE(fold) << fold.error().message;
    RestAndFolded out{b.value().network, b.value().network};
    EXPECT_TRUE(apply_fold(out.folded, fold.value(), 1.0));
    EXPECT_TRUE(connect_all(out.folded));
    return out;
}

double fold_distance(const TriangleMesh& mesh, FoldUnit unit, float max_fold) {
    const RestAndFolded n = fold_fully(mesh, unit, max_fold);
    const PatchNetwork& folded = n.folded;
    double worst = 0.0;
    for (std::size_t p = 0; p < folded.patches.size(); ++p) {
        for (int i = 0; i <= 8; ++i) {
            for (int j = 0; j <= 8; ++j) {
                const glm::vec3 a = evaluate(n.rest.patches[p], float(i) / 8.0f, float(j) / 8.0f).position;
                const glm::vec3 c = evaluate(folded.patches[p], float(i) / 8.0f, float(j) / 8.0f).position;
                worst = std::max(worst, double(glm::length(c - a)));
            }
        }
    }
    return worst;
}

} // namespace

// docs/fold.md#fold-amount: the same tube divided twice as finely each way
// folds by the same distance when max_fold is a length (within 3%: the
// finer tube's rings are rounder), where in crossing-edge units it folds
// half as far.
TEST(NetworkFoldAmount, ALengthFoldsAGarmentDividedTwiceAsFinelyByTheSameDistance) {
    const double coarse = fold_distance(painted_tube(12, 6), FoldUnit::length, 0.3f);
    const double fine = fold_distance(painted_tube(24, 12), FoldUnit::length, 0.3f);
    RecordProperty("distances", std::to_string(coarse) + " " + std::to_string(fine));
    EXPECT_GT(coarse, 0.1);
    EXPECT_NEAR(fine / coarse, 1.0, 0.03) << coarse << " " << fine;
}

TEST(NetworkFoldAmount, InCrossingEdgeUnitsAFinerGarmentFoldsLess) {
    const double coarse = fold_distance(painted_tube(12, 6), FoldUnit::crossing_edge, 1.0f);
    const double fine = fold_distance(painted_tube(24, 12), FoldUnit::crossing_edge, 1.0f);
    RecordProperty("distances", std::to_string(coarse) + " " + std::to_string(fine));
    EXPECT_NEAR(fine / coarse, 0.5, 0.05) << coarse << " " << fine;
}

namespace {

// How far from the seam, at rest along the tube, the fold moves the surface
// (each patch on a 9 x 9 grid): the farthest sample that moves more than 5%
// of the largest move, with `reach` as NetworkFoldDesc::reach.
double fold_footprint(const TriangleMesh& mesh, float max_fold, float reach) {
    const RestAndFolded n = fold_fully(mesh, FoldUnit::length, max_fold, reach);
    const PatchNetwork& folded = n.folded;
    std::vector<std::pair<double, double>> moves; // (distance from the seam's ring at y = -1, move)
    double largest = 0.0;
    for (std::size_t p = 0; p < folded.patches.size(); ++p) {
        for (int i = 0; i <= 8; ++i) {
            for (int j = 0; j <= 8; ++j) {
                const glm::vec3 a = evaluate(n.rest.patches[p], float(i) / 8.0f, float(j) / 8.0f).position;
                const glm::vec3 c = evaluate(folded.patches[p], float(i) / 8.0f, float(j) / 8.0f).position;
                moves.push_back({std::abs(double(a.y) + 1.0), double(glm::length(c - a))});
                largest = std::max(largest, moves.back().second);
            }
        }
    }
    double footprint = 0.0;
    for (const auto& [from_seam, move] : moves) {
        if (move > 0.05 * largest) footprint = std::max(footprint, from_seam);
    }
    return footprint;
}

} // namespace

// docs/fold.md#fold-reach: with a reach the fold bends the same stretch of
// cloth on either side of the seam however finely the garment is divided;
// without one it bends one patch each side, half as far on the finer tube.
TEST(NetworkFoldReach, TheFoldBendsTheSameStretchOfClothHoweverFinelyTheGarmentIsDivided) {
    const double coarse = fold_footprint(painted_tube(12, 6), 0.3f, 0.6f);
    const double fine = fold_footprint(painted_tube(24, 12), 0.3f, 0.6f);
    const double coarse_patch = fold_footprint(painted_tube(12, 6), 0.3f, 0.0f);
    const double fine_patch = fold_footprint(painted_tube(24, 12), 0.3f, 0.0f);
    RecordProperty("footprints", std::to_string(coarse) + " " + std::to_string(fine) + " " + std::to_string(coarse_patch) + " " +
                                     std::to_string(fine_patch));
    EXPECT_NEAR(fine / coarse, 1.0, 0.2) << coarse << " " << fine;
    EXPECT_GT(fine, 0.5) << "the band reaches past the seam's own patches (0.25 long on the fine tube)";
    EXPECT_NEAR(fine_patch / coarse_patch, 0.5, 0.1) << coarse_patch << " " << fine_patch;
}

TEST(NetworkFoldReach, ANegativeOrNonFiniteReachIsAnErrorNamingIt) {
    Result<GarmentBuild> b = build_garment(painted_tube(12, 6));
    ASSERT_TRUE(b) << b.error().message;
    for (float reach : {-0.1f, std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN()}) {
        NetworkFoldDesc desc = b.value().fold;
        desc.reach = reach;
        Result<NetworkFold> fold = make_network_fold(b.value().network, desc);
        ASSERT_FALSE(fold) << reach;
        EXPECT_NE(fold.error().message.find("reach"), std::string::npos) << fold.error().message;
    }
}

namespace {

// The fine tube (rows 0.25 long) folded at drive 1 by 0.5 over a reach of
// 0.6, reconnected, and the fold on it.
struct BandFold {
    PatchNetwork rest, folded;
    NetworkFold fold;
};

BandFold band_fold() {
    Result<GarmentBuild> b = build_garment(painted_tube(24, 12));
    EXPECT_TRUE(b) << b.error().message;
    NetworkFoldDesc desc = b.value().fold;
    desc.unit = FoldUnit::length;
    desc.max_fold = 0.5f;
    desc.reach = 0.6f;
    Result<NetworkFold> fold = make_network_fold(b.value().network, desc);
    EXPECT_TRUE(fold) << fold.error().message;
    BandFold out{b.value().network, b.value().network, fold.value()};
    EXPECT_TRUE(apply_fold(out.folded, out.fold, 1.0));
    EXPECT_TRUE(connect_all(out.folded));
    return out;
}

// Seam vertex 0's overhang by `plan` on the n x n grid of every patch.
double vertex_overhang(const PatchNetwork& net, OverhangPlan& plan, int n) {
    std::vector<glm::vec3> grid(net.patches.size() * std::size_t(n * n));
    for (std::size_t p = 0; p < net.patches.size(); ++p) {
        for (int j = 0; j < n; ++j) {
            for (int i = 0; i < n; ++i) {
                grid[p * std::size_t(n * n) + std::size_t(j * n + i)] = evaluate(net.patches[p], float(i) / float(n - 1), float(j) / float(n - 1)).position;
            }
        }
    }
    measure_overhang(plan, grid, n);
    return plan.overhang[0];
}

} // namespace

// docs/fold.md#overhang: with a reach the lip lies rows out from the seam,
// where a cross-section of the seam patches alone does not find it. Over
// the band the overhang is the dense cross-section's at that vertex: every
// surface sample within 2 degrees of its plane around the tube, the lifting
// side's furthest along d (from the lifting side to the tucking one) less
// the tucking side's nearest.
TEST(FoldMeasure, WithAReachTheOverhangFindsTheLipAndTheTuckOverTheBand) {
    const BandFold f = band_fold();
    ASSERT_GT(f.fold.band_steps, 3u);
    constexpr int n = 17;
    Result<OverhangPlan> band = make_overhang_plan(f.rest, f.fold, n);
    ASSERT_TRUE(band) << band.error().message;
    NetworkFold first_rows = f.fold;
    first_rows.band_steps = 0; // the seam patches' lines only
    Result<OverhangPlan> first = make_overhang_plan(f.rest, first_rows, n);
    ASSERT_TRUE(first) << first.error().message;
    const double over_band = vertex_overhang(f.folded, band.value(), n);
    const double over_first = vertex_overhang(f.folded, first.value(), n);

    const NetworkFold::Vertex& v = f.fold.vertices[0];
    const glm::vec3 at_rest = f.rest.patches[v.v.patch].points[v.v.point];
    const glm::vec3 at_v = f.folded.patches[v.v.patch].points[v.v.point];
    const bool lifts_up = f.rest.patches[v.a.front().patch].points[v.a.front().point].y > at_rest.y;
    const glm::vec3 d(0.0f, lifts_up ? -1.0f : 1.0f, 0.0f);
    const float angle = std::atan2(at_rest.z, at_rest.x);
    double furthest = 0.0, nearest = 0.0;
    for (std::size_t p = 0; p < f.rest.patches.size(); ++p) {
        for (int j = 0; j <= 64; ++j) {
            for (int i = 0; i <= 64; ++i) {
                const glm::vec3 r = evaluate(f.rest.patches[p], float(i) / 64.0f, float(j) / 64.0f).position;
                const float off = std::remainder(std::atan2(r.z, r.x) - angle, 2.0f * std::numbers::pi_v<float>);
                if (std::abs(off) > glm::radians(2.0f)) continue;
                const double along = glm::dot(evaluate(f.folded.patches[p], float(i) / 64.0f, float(j) / 64.0f).position - at_v, d);
                const bool lifting = glm::dot(r - at_rest, d) < 0.0f;
                if (lifting) furthest = std::max(furthest, along);
                else nearest = std::min(nearest, along);
            }
        }
    }
    const double dense = furthest - nearest;
    RecordProperty("overhangs", std::to_string(over_band) + " " + std::to_string(over_first) + " " + std::to_string(dense));
    EXPECT_GT(dense, 0.1);
    EXPECT_NEAR(over_band, dense, 0.05 * dense) << "first rows only: " << over_first;
    EXPECT_LT(over_first, 0.9 * dense) << "the seam patches alone miss part of the lip or the tuck";
}

// docs/fold.md#area-hold: with a reach the slide fades in over the band
// (slide-ramp) and every patch is held. The fine tube folded by 0.5 over a
// reach of 0.6 at drive 1 keeps its whole area (patch_area, the measure
// apart from the step's rule) within 0.1% of rest, G1 below 0.01 degrees.
TEST(NetworkFoldReach, WithAReachTheAreaStepHoldsTheWholeGarmentAndFadesItsSlideIn) {
    Result<GarmentBuild> b = build_garment(painted_tube(24, 12));
    ASSERT_TRUE(b) << b.error().message;
    GarmentSeamDesc seam{b.value().fold, JointAngleDriver{}};
    seam.fold.unit = FoldUnit::length;
    seam.fold.max_fold = 0.5f;
    seam.fold.reach = 0.6f;
    seam.driver.joint = 1;
    seam.driver.reference_joint = 0;
    GarmentDesc desc;
    desc.seams.push_back(seam);
    PointSkin still;
    still.weights = {1.0f, 0.0f, 0.0f, 0.0f};
    const std::vector<PointSkin> skin(b.value().network.patches.size() * kPatchPoints, still);
    Result<Garment> g = make_garment(b.value().network, skin, desc);
    ASSERT_TRUE(g) << g.error().message;
    EXPECT_TRUE(g.value().area.free_patches.empty());
    ASSERT_EQ(g.value().area.slide_weight.size(), g.value().area.slide_groups.size());
    const auto [lightest, heaviest] = std::minmax_element(g.value().area.slide_weight.begin(), g.value().area.slide_weight.end());
    EXPECT_GT(*lightest, 0.0f);
    EXPECT_LT(*lightest, 0.5f) << "the slide starts small";
    EXPECT_EQ(*heaviest, 1.0f);
    const std::vector<glm::mat4> joints(2, glm::mat4(1.0f));
    const double drive = 1.0;
    GarmentUpdateOptions o;
    o.drive_override = std::span(&drive, 1);
    Result<GarmentFrame> f = update_garment(g.value(), joints, o);
    ASSERT_TRUE(f) << f.error().message;
    double rest = 0.0, now = 0.0;
    for (const Patch& p : b.value().network.patches) rest += patch_area(p);
    for (const Patch& p : g.value().network.patches) now += patch_area(p);
    RecordProperty("drift_percent", std::to_string(100.0 * (now - rest) / rest));
    RecordProperty("slide", std::to_string(f.value().slide));
    EXPECT_GT(f.value().slide, 0.0);
    EXPECT_LT(std::abs(now - rest) / rest, 1e-3);
    EXPECT_LT(f.value().max_g1_error_degrees, 0.01);
}

namespace {

// _FOLD on the painted ring of painted_tube tapering from 1 at angle 0 to
// 0.4 opposite, as tests/data/fold_sleeve_taper.gltf paints its ring.
float taper_weight(float angle) { return 0.4f + 0.3f * (1.0f + std::cos(angle)); }

TriangleMesh taper_painted_tube(int around, int rows) {
    TriangleMesh m = painted_tube(around, rows);
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
        if (m.fold[i] > 0.0f) m.fold[i] = taper_weight(std::atan2(m.positions[i].z, m.positions[i].x));
    }
    return m;
}

// Per seam vertex of `b`'s fold (reach 0, max_fold 0.2 as a length): its
// painted weight at its angle and how far its crossing point A moves at
// drive 1, as (weight, move) pairs.
std::vector<std::pair<double, double>> painted_moves(const GarmentBuild& b) {
    NetworkFoldDesc desc = b.fold;
    desc.unit = FoldUnit::length;
    desc.max_fold = 0.2f;
    Result<NetworkFold> fold = make_network_fold(b.network, desc);
    EXPECT_TRUE(fold) << fold.error().message;
    if (!fold) return {};
    PatchNetwork folded = b.network;
    EXPECT_TRUE(apply_fold(folded, fold.value(), 1.0));
    std::vector<std::pair<double, double>> out;
    for (const NetworkFold::Vertex& v : fold.value().vertices) {
        const glm::vec3 at = b.network.patches[v.v.patch].points[v.v.point];
        const PointRef& a = v.a.front();
        const glm::vec3 moved = folded.patches[a.patch].points[a.point] - b.network.patches[a.patch].points[a.point];
        out.push_back({taper_weight(std::atan2(at.z, at.x)), glm::length(moved)});
    }
    return out;
}

void expect_moves_follow_the_paint(const std::vector<std::pair<double, double>>& moves, const char* build) {
    ASSERT_FALSE(moves.empty()) << build;
    // The move a unit weight makes: the most heavily painted vertex's.
    const auto heaviest = std::max_element(moves.begin(), moves.end());
    const double unit = heaviest->second / heaviest->first;
    double lightest = 1.0;
    for (const auto& [w, move] : moves) lightest = std::min(lightest, w);
    EXPECT_LT(lightest, 0.45) << build << ": the ring's light side is among the seam vertices";
    for (const auto& [w, move] : moves) EXPECT_NEAR(move / unit, w, 1e-3) << build << ": a vertex painted " << w;
}

} // namespace

// docs/gltf.md#fold-attribute: a ring painted from 1.0 on one side to 0.4 on
// the other folds each seam vertex by its own weight on either build, so
// the crossing points' moves keep the paint's ratio (a lost weight folds
// by 1: its move / unit would read 1 where 0.4 was painted).
TEST(GltfFoldWeights, APaintedTaperReachesEachSeamVertexOnTheInterpolatingBuild) {
    Result<GarmentBuild> b = build_garment(taper_painted_tube(24, 12));
    ASSERT_TRUE(b) << b.error().message;
    expect_moves_follow_the_paint(painted_moves(b.value()), "interpolating build");
}

TEST(GltfFoldWeights, APaintedTaperReachesEachSeamVertexOnTheLimitBuild) {
    if (!limit_surface_available()) GTEST_SKIP() << "built without OpenSubdiv";
    Result<GarmentBuild> b = build_limit_surface(taper_painted_tube(24, 12));
    ASSERT_TRUE(b) << b.error().message;
    expect_moves_follow_the_paint(painted_moves(b.value()), "limit build");
}
