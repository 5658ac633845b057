#include "window_garment.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <span>
#include <tuple>

#include <glm/gtc/matrix_transform.hpp>

#include <gregfold/garment_builder.h>
#include <gregfold/gltf.h>
#include <gregfold/limit_surface.h>

#include "scene.h"
#include "vk_check.h"

namespace shoulder {

namespace {

Error in_file(const std::filesystem::path& path, const Error& e) { return Error{e.code, path.string() + ": " + e.message}; }

// Without a matched skin: torso and arm (joints 0 and 1) blended by the
// sleeve's weight down the arm at each control point's placed position.
std::vector<PointSkin> skin_down_the_arm(const PatchNetwork& rest) {
    std::vector<PointSkin> skin;
    skin.reserve(rest.patches.size() * kPatchPoints);
    for (const Patch& p : rest.patches) {
        for (const glm::vec3& q : p.points) {
            const float w = skin_weight(q);
            skin.push_back(PointSkin{glm::uvec4(0, 1, 0, 0), glm::vec4(1.0f - w, w, 0.0f, 0.0f)});
        }
    }
    return skin;
}

// The description for a built garment whose file joints come first
// (`file_joints` of them), the torso and the arm after them.
GarmentDesc imported_desc(const GarmentBuild& build, std::uint32_t file_joints, bool file_skin) {
    GarmentDesc desc;
    desc.body = body_proxy();
    for (Capsule& c : desc.body.capsules) c.joint += file_joints;
    desc.skin_method = file_skin ? SkinMethod::linear_blend : SkinMethod::dual_quaternion;
    if (!build.fold.seam.empty()) {
        GarmentSeamDesc seam{build.fold, {}};
        seam.fold.lift_side = -sleeve_desc().axis; // the row nearer the shoulder lifts
        seam.driver.joint = file_joints + 1;
        seam.driver.reference_joint = file_joints;
        seam.driver.bone = seam.driver.reference = sleeve_desc().axis;
        desc.seams.push_back(std::move(seam));
    }
    return desc;
}

const char* curve_name(DriveCurve c) {
    return c == DriveCurve::smoothstep ? "smoothstep" : (c == DriveCurve::ease_out ? "ease_out" : "linear");
}

// The file's fold driver on the placed garment (docs/gltf.md#extras). Its
// amount is a length in the file's units, so it scales with the placement
// (`to_body`, a uniform scale, a turn and an offset), and its directions
// turn with it. Its joints are the file's skin joints, which the sample
// poses (its arm applied to their rest): they drive the fold where the
// driver's joint follows the sample's arm and its reference does not; else
// (no matched skin, or joints the arm does not separate) the sample's arm
// against its torso reads the file's angles and curve. Returns how.
std::string use_file_driver(const GltfFoldDriver& file, const glm::mat4& to_body, std::span<const std::uint8_t> follows,
                            std::uint32_t file_joints, GarmentSeamDesc& seam) {
    const glm::mat3 turn(to_body);
    const float scale = glm::length(turn[0]);
    use_fold_driver(file, seam.fold);
    // The amount and the reach are lengths: they scale with the placement.
    // Without a reach in the file the fold bends the cloth as far from the
    // seam as the sample's own sleeve does for its amount, whatever the
    // file's patch size (kReachPerFold, docs/gltf.md#placing-a-garment-on-the-sample).
    seam.fold.max_fold *= scale;
    seam.fold.reach *= scale;
    seam.fold.lift_side = glm::normalize(turn * file.lift_side);
    const JointAngleDriver d = file.driver;
    seam.driver.angle_from = d.angle_from;
    seam.driver.angle_to = d.angle_to;
    seam.driver.curve = d.curve;
    const bool by_file_joints = d.joint < follows.size() && d.reference_joint < follows.size() && follows[d.joint] != 0 &&
                                follows[d.reference_joint] == 0;
    char text[400];
    std::snprintf(text, sizeof(text), "fold: the file's driver (%s): %s against %s, %.0f to %.0f deg, %s; max_fold %.4g x the placement's scale %.4g = %.4g, reach %.4g",
                  file.source.c_str(), file.joint_name.c_str(), file.reference_name.c_str(), glm::degrees(d.angle_from),
                  glm::degrees(d.angle_to), curve_name(d.curve), file.max_fold, scale, seam.fold.max_fold, seam.fold.reach);
    std::string how = text;
    if (by_file_joints) {
        seam.driver.joint = d.joint;
        seam.driver.reference_joint = d.reference_joint;
        seam.driver.bone = glm::normalize(turn * d.bone);
        seam.driver.reference = glm::normalize(turn * d.reference);
        return how + " (its joints posed by the sample's arm)";
    }
    seam.driver.joint = file_joints + 1;
    seam.driver.reference_joint = file_joints;
    return how + " (read on the sample's arm against its torso: the file's joints are not one on the arm and one off it)";
}

void size_frame_buffers(SampleGarment& g) {
    g.joints.assign(g.joint_is_arm.size(), glm::mat4(1.0f));
    g.no_fold.assign(g.garment.seams.size(), 0.0);
}

// ---- Matching the file's skin joints to the body's.

enum class BodyJoint : std::uint8_t { none, torso, upper_arm, forearm, hand };
constexpr const char* kBodyJointNames[] = {"none", "torso", "upper_arm", "forearm", "hand"};

std::optional<BodyJoint> body_joint_named(const std::string& name) {
    for (std::uint8_t i = 1; i < 5; ++i) {
        if (name == kBodyJointNames[i]) return BodyJoint(i);
    }
    return std::nullopt;
}

struct NameMatch {
    BodyJoint joint = BodyJoint::none;
    int rank = 0; // of several candidates for one body joint, the highest wins; --joint-map's outrank any name
};
constexpr int kMapped = 10;

// The name rules of window_garment.h.
NameMatch match_by_name(const std::string& name) {
    std::string n(name.size(), ' ');
    std::transform(name.begin(), name.end(), n.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (n.size() > 2) {
        const std::string tail = n.substr(n.size() - 2);
        if (tail == ".l" || tail == ".r" || tail == "_l" || tail == "_r") n.resize(n.size() - 2);
    }
    const auto has = [&](const char* word) { return n.find(word) != std::string::npos; };
    if (has("armature")) return {};
    if (has("forearm") || has("lowerarm") || has("lower_arm") || has("elbow")) return {BodyJoint::forearm, 1};
    if (has("hand") || has("wrist")) return {BodyJoint::hand, 1};
    if (has("upperarm") || has("upper_arm")) return {BodyJoint::upper_arm, 3};
    if (has("arm")) return {BodyJoint::upper_arm, 2};
    if (has("shoulder")) return {BodyJoint::upper_arm, 1};
    for (const char* torso : {"spine", "chest", "torso", "hips", "pelvis", "neck", "root"}) {
        if (has(torso)) return {BodyJoint::torso, 1};
    }
    return {};
}

// Each skin joint's world matrix with the skeleton at rest.
std::vector<glm::mat4> rest_world(const GltfSkinInfo& skin) {
    std::vector<glm::mat4> world(skin.nodes.size());
    for (std::size_t i = 0; i < skin.nodes.size(); ++i) {
        const GltfSkeletonNode& n = skin.nodes[i];
        world[i] = n.parent < 0 ? n.local : world[std::size_t(n.parent)] * n.local;
    }
    std::vector<glm::mat4> joints;
    for (std::uint32_t node : skin.joint_nodes) joints.push_back(world[node]);
    return joints;
}

struct SkeletonMatch {
    std::array<int, 5> chosen{-1, -1, -1, -1, -1}; // per BodyJoint: the file joint placed on it, -1 none
    std::vector<std::uint8_t> follows;             // per file joint: 1 turns with the arm
    std::string matched;                           // "FILE -> BODY, ..."
};

Result<std::vector<NameMatch>> match_joints(const std::vector<std::string>& names, const PlacementOptions& o) {
    std::vector<NameMatch> m;
    for (const std::string& n : names) m.push_back(match_by_name(n));
    for (const auto& [file, body] : o.joint_map) {
        const auto at = std::find(names.begin(), names.end(), file);
        if (at == names.end()) {
            std::string all;
            for (const std::string& n : names) all += (all.empty() ? "" : ", ") + n;
            return Error{ErrorCode::invalid_argument, "--joint-map: the skin has no joint '" + file + "' (its joints: " + all + ")"};
        }
        const std::optional<BodyJoint> joint = body_joint_named(body);
        if (!joint) {
            return Error{ErrorCode::invalid_argument,
                         "--joint-map: '" + body + "' is not a body joint (torso, upper_arm, forearm, hand)"};
        }
        m[std::size_t(at - names.begin())] = {*joint, kMapped};
    }
    return m;
}

// Which joint is placed on each arm joint, and which joints turn with the
// arm: the chosen ones and, through the file's hierarchy, the unmatched
// joints below one (a joint matched to the torso, or an arm joint not
// chosen, such as the other side's, stays and so do the joints below it).
Result<SkeletonMatch> match_skeleton(const GltfSkinInfo& skin, const std::vector<glm::mat4>& world, const PlacementOptions& o) {
    Result<std::vector<NameMatch>> named = match_joints(skin.joint_names, o);
    if (!named) return named.error();
    const std::vector<NameMatch>& m = named.value();
    SkeletonMatch s;
    for (BodyJoint part : {BodyJoint::upper_arm, BodyJoint::forearm, BodyJoint::hand}) {
        int& best = s.chosen[std::size_t(part)];
        for (std::size_t j = 0; j < m.size(); ++j) {
            if (m[j].joint != part) continue;
            const bool better = best < 0 || m[j].rank > m[std::size_t(best)].rank ||
                                (m[j].rank == m[std::size_t(best)].rank && world[j][3].x > world[std::size_t(best)][3].x);
            if (better) best = int(j);
        }
        if (best >= 0) {
            s.matched += (s.matched.empty() ? "" : ", ") + skin.joint_names[std::size_t(best)] + " -> " +
                         kBodyJointNames[std::size_t(part)];
        }
    }
    std::vector<int> node_joint(skin.nodes.size(), -1);
    for (std::size_t j = 0; j < skin.joint_nodes.size(); ++j) node_joint[skin.joint_nodes[j]] = int(j);
    std::vector<std::uint8_t> node_follows(skin.nodes.size(), 0);
    for (std::size_t i = 0; i < skin.nodes.size(); ++i) {
        const int parent = skin.nodes[i].parent;
        std::uint8_t f = parent < 0 ? 0 : node_follows[std::size_t(parent)];
        if (const int j = node_joint[i]; j >= 0 && m[std::size_t(j)].joint != BodyJoint::none) {
            const BodyJoint part = m[std::size_t(j)].joint;
            f = part != BodyJoint::torso && s.chosen[std::size_t(part)] == j ? 1 : 0;
        }
        node_follows[i] = f;
    }
    for (std::uint32_t node : skin.joint_nodes) s.follows.push_back(node_follows[node]);
    return s;
}

// ---- The placement: file space to the sample's.

struct Box {
    glm::vec3 lo{std::numeric_limits<float>::infinity()}, hi{-std::numeric_limits<float>::infinity()};
    void add(const glm::vec3& p) { lo = glm::min(lo, p), hi = glm::max(hi, p); }
    glm::vec3 size() const { return hi - lo; }
};

Box bounds(std::span<const Patch> patches) {
    Box b;
    for (const Patch& p : patches) {
        for (const glm::vec3& q : p.points) b.add(q);
    }
    return b;
}

// The upper arm's capsule (joint 1's first part: shoulder to elbow).
BodyPart upper_arm_part() {
    for (const BodyPart& p : body_parts()) {
        if (p.joint == 1) return p;
    }
    return {};
}

BodyPart forearm_part() {
    bool upper = false;
    for (const BodyPart& p : body_parts()) {
        if (p.joint != 1) continue;
        if (upper) return p;
        upper = true;
    }
    return {};
}

// The fit's scale: the box's largest side to the built-in sleeve's length.
Result<float> fit_scale(const Box& b) {
    const glm::vec3 s = b.size();
    const float largest = std::max({s.x, s.y, s.z});
    if (!(largest > 0.0f) || !std::isfinite(largest)) {
        return Error{ErrorCode::invalid_argument, "the garment has no extent to fit to the arm"};
    }
    return sleeve_desc().length / largest;
}

std::string vec_text(const glm::vec3& v) {
    char text[96];
    std::snprintf(text, sizeof(text), "(%.4g, %.4g, %.4g)", v.x, v.y, v.z);
    return text;
}

// How far off the body a garment laid against it starts: two cloth
// thicknesses, so the push (which acts inside one) leaves it where it is.
float laid_gap() { return 2.0f * body_proxy().clearance; }

// A closed garment (window_garment.h): its largest side three of the arm's
// radii, its box's back against the arm's front at the middle of the upper arm.
Result<glm::mat4> closed_fit_transform(const Box& b, std::string& how) {
    const BodyPart arm = upper_arm_part();
    const glm::vec3 size = b.size();
    const float largest = std::max({size.x, size.y, size.z});
    if (!(largest > 0.0f) || !std::isfinite(largest)) {
        return Error{ErrorCode::invalid_argument, "the garment has no extent to fit to the arm"};
    }
    const float s = 3.0f * arm.radius / largest;
    const glm::vec3 centre = 0.5f * (b.lo + b.hi), middle = 0.5f * (arm.a + arm.b);
    glm::vec3 offset = middle - s * centre;
    offset.z = arm.a.z + arm.radius + laid_gap() - s * b.lo.z;
    how = "fit transform: scale " + std::to_string(s) + ", offset " + vec_text(offset) +
          " (closed, no open edge to go round the arm: laid against its front)";
    return glm::translate(glm::mat4(1.0f), offset) * glm::scale(glm::mat4(1.0f), glm::vec3(s));
}

// The front (+z) of the arm and the shoulder ball at its joint, which is
// larger than the arm, as a garment laid against them meets it.
float arm_front_z() {
    float front = -std::numeric_limits<float>::infinity();
    for (const BodyPart& p : body_parts()) {
        const bool ball = p.a == kShoulderJoint && p.b == kShoulderJoint;
        if (ball || p.joint == 1) front = std::max({front, p.a.z + p.radius, p.b.z + p.radius});
    }
    return front;
}

// How far towards the arm (+x) the torso's and head's parts reach in the
// plane z = `z`, each part taken at its ends (the parts nearer the arm than
// the body's centre line, the shoulder ball, left out). A garment hung
// round the arm's axis must stay inside arm.x minus this on both sides: the
// raise turns its inner side out and its outer side in, past the head.
float torso_reach_x(float z) {
    const float middle = 0.5f * (kTorsoX + kShoulderJoint.x);
    float reach = kTorsoX;
    for (const BodyPart& p : body_parts()) {
        if (p.joint != 0 || std::max(p.a.x, p.b.x) > middle) continue;
        for (const glm::vec3& e : {p.a, p.b}) {
            const float dz = z - e.z;
            if (std::abs(dz) < p.radius) reach = std::max(reach, e.x + std::sqrt(p.radius * p.radius - dz * dz));
        }
    }
    return reach;
}

// A garment thinner than the arm (window_garment.h): its back against the
// front of the arm and shoulder, its top centre at the sleeve's top, and no
// wider than the room between the arm's axis and the torso or head allows.
glm::mat4 thin_fit_transform(const Box& b, float s, std::string& how, bool& wrap) {
    wrap = true;
    const float z = arm_front_z() + laid_gap();
    const float room = 2.0f * (kShoulderJoint.x - torso_reach_x(z) - laid_gap());
    const float fits = b.size().x > 0.0f ? room / b.size().x : s;
    const bool narrowed = fits < s;
    if (narrowed) s = fits;
    const glm::vec3 top{0.5f * (b.lo.x + b.hi.x), b.hi.y, 0.5f * (b.lo.z + b.hi.z)};
    glm::vec3 offset = sleeve_desc().top_center - s * top;
    offset.z = z - s * b.lo.z;
    how = "fit transform: scale " + std::to_string(s) + ", offset " + vec_text(offset) + " (thinner than the arm: laid against its front" +
          (narrowed ? ", " + std::to_string(room) + " wide to clear the torso and head" : "") + ", then wrapped round the upper arm)";
    return glm::translate(glm::mat4(1.0f), offset) * glm::scale(glm::mat4(1.0f), glm::vec3(s));
}

// A thin garment laid flat on the arm's front (thin_fit_transform) bent
// round the upper arm's axis, each point's distance across the arm (x from
// the axis) kept as arc length on the front plane's circle and its depth
// off that plane added to the radius: a bend without stretch
// (docs/gltf.md#placing-a-garment-on-the-sample). Laid flat, a panel wider
// than the arm stood out beside it, a card across the arm once raised.
// The bend is smooth and the patches small (0.086 of the folded grid's
// across a 0.84 radius): its G1 over the raise stays 0.00098 degrees.
void wrap_round_upper_arm(PatchNetwork& net) {
    const BodyPart arm = upper_arm_part();
    const float front = arm_front_z() + laid_gap();
    const float radius = front - arm.a.z;
    for (Patch& p : net.patches) {
        for (glm::vec3& q : p.points) {
            const float angle = (q.x - arm.a.x) / radius, r = radius + (q.z - front);
            q.x = arm.a.x + r * std::sin(angle);
            q.z = arm.a.z + r * std::cos(angle);
        }
    }
}

// p' = scale p + offset, the box's top centre onto the sleeve's, or against
// the arm's front (+z) when the garment is thinner than the arm.
Result<glm::mat4> fit_transform(const Box& b, bool closed, std::string& how, bool& wrap) {
    if (closed) return closed_fit_transform(b, how);
    Result<float> scaled = fit_scale(b);
    if (!scaled) return scaled.error();
    const float s = scaled.value();
    if (s * b.size().z < 2.0f * upper_arm_part().radius) return thin_fit_transform(b, s, how, wrap);
    const glm::vec3 top{0.5f * (b.lo.x + b.hi.x), b.hi.y, 0.5f * (b.lo.z + b.hi.z)};
    const glm::vec3 offset = sleeve_desc().top_center - s * top;
    how = "fit transform: scale " + std::to_string(s) + ", offset " + vec_text(offset) + " (the box's top centre on the sleeve's)";
    return glm::translate(glm::mat4(1.0f), offset) * glm::scale(glm::mat4(1.0f), glm::vec3(s));
}

// The rotation taking unit `from` onto unit `to`.
glm::mat4 turn_onto(const glm::vec3& from, const glm::vec3& to) {
    const glm::vec3 axis = glm::cross(from, to);
    const float sin_a = glm::length(axis), cos_a = glm::dot(from, to);
    if (sin_a < 1e-6f) {
        if (cos_a > 0.0f) return glm::mat4(1.0f);
        const glm::vec3 any = std::abs(from.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
        return glm::rotate(glm::mat4(1.0f), float(std::numbers::pi), glm::normalize(glm::cross(from, any)));
    }
    return glm::rotate(glm::mat4(1.0f), std::atan2(sin_a, cos_a), axis / sin_a);
}

// How far a garment reaches along `dir` from `from`: all its control
// points, and the corners of its open edges (an edge whose two corners no
// other patch shares: a crease's two patches share theirs, so only the rims
// count). A sleeve open at both ends reaches as far with its rims as with
// its cloth; one closed at the wrist does not.
struct Reach {
    float all = -std::numeric_limits<float>::infinity(), open = -std::numeric_limits<float>::infinity();
};

Reach reach_along(std::span<const Patch> patches, const glm::vec3& from, const glm::vec3& dir) {
    using Key = std::array<float, 6>;
    const auto key = [](const glm::vec3& a, const glm::vec3& b) {
        const bool less = std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z);
        const glm::vec3& p = less ? a : b;
        const glm::vec3& q = less ? b : a;
        return Key{p.x, p.y, p.z, q.x, q.y, q.z};
    };
    static constexpr int kCorners[4][2] = {{0, 0}, {3, 0}, {3, 3}, {0, 3}};
    std::map<Key, int> uses;
    for (const Patch& p : patches) {
        for (int e = 0; e < 4; ++e) {
            const auto* a = kCorners[e];
            const auto* b = kCorners[(e + 1) % 4];
            ++uses[key(p.at(a[0], a[1]), p.at(b[0], b[1]))];
        }
    }
    Reach r;
    for (const Patch& p : patches) {
        for (const glm::vec3& q : p.points) r.all = std::max(r.all, glm::dot(q - from, dir));
    }
    for (const auto& [k, n] : uses) {
        if (n != 1) continue;
        for (int c = 0; c < 2; ++c) r.open = std::max(r.open, glm::dot(glm::vec3(k[3 * c], k[3 * c + 1], k[3 * c + 2]) - from, dir));
    }
    return r;
}

// How far the sample's hand reaches down the arm from the shoulder joint.
float hand_reach() {
    float reach = 0.0f;
    for (const BodyPart& p : body_parts()) {
        if (p.joint != 1) continue;
        for (const glm::vec3& e : {p.a, p.b}) reach = std::max(reach, kShoulderJoint.y - e.y + p.radius);
    }
    return reach;
}

// A garment closed at its far end (its rims reach less than half as far as
// its cloth) scaled up to cover the hand, when the bone's scale `s` leaves
// the hand through its closed end (window_garment.h).
float cover_the_hand(std::span<const Patch> shown, const glm::vec3& shoulder, const glm::vec3& bone, float s, std::string& how) {
    const Reach r = reach_along(shown, shoulder, glm::normalize(bone));
    if (!(r.all > 0.0f) || r.open >= 0.5f * r.all) return s;
    const float cover = (hand_reach() + laid_gap()) / r.all;
    if (cover <= s) return s;
    how += "; closed at its far end: scale " + std::to_string(cover) + " to cover the hand (the bone's " + std::to_string(s) + ")";
    return cover;
}

// The upper arm's rest position onto the sample's shoulder; the bone to the
// forearm (or hand) onto the sample's and scaled to its length, else the
// fit's scale.
Result<glm::mat4> skeleton_transform(const std::vector<glm::mat4>& world, const SkeletonMatch& m, std::span<const Patch> shown_patches,
                                     const Box& shown, std::string& how) {
    const glm::vec3 shoulder = glm::vec3(world[std::size_t(m.chosen[std::size_t(BodyJoint::upper_arm)])][3]);
    const int fore = m.chosen[std::size_t(BodyJoint::forearm)], hand = m.chosen[std::size_t(BodyJoint::hand)];
    const int next = fore >= 0 ? fore : hand;
    const glm::vec3 target = fore >= 0 ? upper_arm_part().b : forearm_part().b; // the elbow, or the wrist
    const glm::vec3 bone = next >= 0 ? glm::vec3(world[std::size_t(next)][3]) - shoulder : glm::vec3(0.0f);
    const glm::mat4 to_shoulder = glm::translate(glm::mat4(1.0f), kShoulderJoint);
    const glm::mat4 from_file = glm::translate(glm::mat4(1.0f), -shoulder);
    if (glm::length(bone) > 1e-6f * std::max(glm::length(shoulder), 1.0f)) {
        const glm::vec3 arm = target - kShoulderJoint;
        const float bone_scale = glm::length(arm) / glm::length(bone);
        const glm::mat4 turn = turn_onto(glm::normalize(bone), glm::normalize(arm));
        how = "skeleton: " + m.matched + "; the bone to the " + (fore >= 0 ? "elbow" : "wrist") +
              " turned onto the arm's, scale " + std::to_string(bone_scale);
        const float s = cover_the_hand(shown_patches, shoulder, bone, bone_scale, how);
        return to_shoulder * glm::scale(glm::mat4(1.0f), glm::vec3(s)) * turn * from_file;
    }
    Result<float> s = fit_scale(shown);
    if (!s) return s.error();
    const glm::vec3 offset = kShoulderJoint - s.value() * shoulder;
    how = "skeleton: " + m.matched + " at the shoulder; scale " + std::to_string(s.value()) +
          " from the bounding box (no elbow or wrist joint matched), offset " + vec_text(offset);
    return to_shoulder * glm::scale(glm::mat4(1.0f), glm::vec3(s.value())) * from_file;
}

// The file's skin at rest (where a matched skeleton puts it), its joints'
// matrices and which of them turn with the arm; nothing when no skin joint
// matches the upper arm.
struct FileSkin {
    std::vector<glm::mat4> rest; // rest_joint_matrices
    std::vector<glm::mat4> world;
    SkeletonMatch match;
};

Result<std::optional<FileSkin>> match_file_skin(const GltfMesh& mesh, const GarmentBuild& build, const PlacementOptions& o) {
    if (build.skin.empty() || mesh.skin.joint_names.empty()) return std::optional<FileSkin>{};
    FileSkin f;
    f.rest.resize(mesh.skin.joint_names.size());
    GltfPoseScratch scratch;
    HOST_TRY(rest_joint_matrices(mesh.skin, scratch, f.rest));
    f.world = rest_world(mesh.skin);
    Result<SkeletonMatch> m = match_skeleton(mesh.skin, f.world, o);
    if (!m) return m.error();
    if (m.value().chosen[std::size_t(BodyJoint::upper_arm)] < 0) return std::optional<FileSkin>{};
    f.match = std::move(m.value());
    return std::optional<FileSkin>{std::move(f)};
}

Result<glm::mat4> placement(const GarmentBuild& build, const std::optional<FileSkin>& skin, const PlacementOptions& o,
                            std::string& how, bool& wrap) {
    if (o.fit) {
        how = "--fit: scale " + std::to_string(o.fit_scale) + ", offset " + vec_text(o.fit_offset);
        return glm::translate(glm::mat4(1.0f), o.fit_offset) * glm::scale(glm::mat4(1.0f), glm::vec3(o.fit_scale));
    }
    if (!skin) return fit_transform(bounds(build.network.patches), build.report.boundary_edges == 0, how, wrap);
    std::vector<Patch> shown(build.network.patches.size());
    HOST_TRY(skin_points(build.network.patches, build.skin, skin->rest, shown));
    return skeleton_transform(skin->world, skin->match, shown, bounds(shown), how);
}

// The patches, by --surface (window_garment.h): the limit surface by
// default where OpenSubdiv is built in, because a garment is modelled as a
// subdivision cage (what the artist sees in Blender is its limit surface).
Result<GarmentBuild> build_patches(const TriangleMesh& mesh, SurfaceBuild surface, std::string& how) {
    const bool automatic = surface == SurfaceBuild::automatic;
    if (surface == SurfaceBuild::limit || (automatic && limit_surface_available())) {
        how = std::string("surface: the cage's Catmull-Clark limit surface (build_limit_surface") +
              (automatic ? ", the default; --surface interpolate for a mesh that is the final surface)" : ")");
        return build_limit_surface(mesh);
    }
    how = std::string("surface: through the mesh's vertices (build_garment") +
          (automatic ? "; OpenSubdiv is not built in, so no limit surface)" : ")");
    return build_garment(mesh);
}

std::string joint_list(const std::vector<std::string>& names) {
    std::string all;
    for (const std::string& n : names) all += (all.empty() ? "" : ", ") + n;
    return all;
}

} // namespace

PlacementOptions placement_options(const Options& o) {
    PlacementOptions p;
    p.joint_map = o.joint_map;
    p.fit = o.fit;
    p.fit_scale = o.fit_scale;
    p.fit_offset = glm::vec3(o.fit_offset[0], o.fit_offset[1], o.fit_offset[2]);
    p.surface = o.surface;
    return p;
}

Result<SampleGarment> make_sleeve_garment() {
    Result<Sleeve> sleeve = make_sleeve(sleeve_desc());
    if (!sleeve) return sleeve.error();
    Result<Garment> garment = garment_from_sleeve(sleeve.value(), body_proxy());
    if (!garment) return garment.error();
    SampleGarment g;
    g.garment = std::move(garment.value());
    g.joint_is_arm = {0, 1};
    g.description = "the built-in sleeve, " + std::to_string(g.garment.rest.patches.size()) + " patches";
    size_frame_buffers(g);
    return g;
}

// The corner each of the build's fold weights sits on. make_network_fold
// finds a weight by its position, bitwise, so once the placement has moved
// the patches each weight must take its corner's new position (else every
// seam vertex folds by weight 1 and a painted taper is lost).
// Weights on no corner (none from the builders) keep their position.
std::vector<std::pair<std::size_t, PointRef>> fold_weight_corners(const GarmentBuild& build) {
    std::map<std::array<float, 3>, PointRef> corner;
    for (std::uint32_t p = 0; p < build.network.patches.size(); ++p) {
        for (int k : {0, 3, 12, 15}) {
            const glm::vec3& q = build.network.patches[p].points[std::size_t(k)];
            corner.emplace(std::array<float, 3>{q.x, q.y, q.z}, PointRef{p, std::uint8_t(k)});
        }
    }
    std::vector<std::pair<std::size_t, PointRef>> out;
    for (std::size_t i = 0; i < build.fold.weights.size(); ++i) {
        const PackedVec3& w = build.fold.weights[i].position;
        const auto it = corner.find({w.x, w.y, w.z});
        if (it != corner.end()) out.emplace_back(i, it->second);
    }
    return out;
}

// Over the made garment's first seam: how many seam vertices fold by less
// than the whole amount, and the weights' range (the painted _FOLD that
// reached the fold, docs/gltf.md#fold-attribute).
std::string fold_weight_text(const Garment& g) {
    if (g.seams.empty() || g.seams[0].fold.vertices.empty()) return "";
    float lo = 1.0f, hi = 0.0f;
    std::size_t below = 0;
    for (const NetworkFold::Vertex& v : g.seams[0].fold.vertices) {
        lo = std::min(lo, v.weight);
        hi = std::max(hi, v.weight);
        if (v.weight < 1.0f) ++below;
    }
    char text[160];
    std::snprintf(text, sizeof(text), "; fold weights %.3g to %.3g, %zu of %zu seam vertices below 1", lo, hi, below,
                  g.seams[0].fold.vertices.size());
    return text;
}

Result<SampleGarment> import_garment_on_body(const std::filesystem::path& path, const PlacementOptions& options) {
    Result<GltfMesh> mesh = load_gltf(path);
    if (!mesh) return mesh.error();
    std::string surface;
    Result<GarmentBuild> built = build_patches(mesh.value().mesh, options.surface, surface);
    if (!built) return in_file(path, built.error());
    GarmentBuild& build = built.value();
    Result<std::optional<FileSkin>> skin = match_file_skin(mesh.value(), build, options);
    if (!skin) return in_file(path, skin.error());
    SampleGarment g;
    std::string how;
    bool wrap = false;
    Result<glm::mat4> placed = placement(build, skin.value(), options, how, wrap);
    if (!placed) return in_file(path, placed.error());
    const glm::mat4& to_body = placed.value();
    const std::vector<std::pair<std::size_t, PointRef>> painted = fold_weight_corners(build);
    for (Patch& p : build.network.patches) {
        for (glm::vec3& q : p.points) q = glm::vec3(to_body * glm::vec4(q, 1.0f));
    }
    if (wrap) wrap_round_upper_arm(build.network);
    for (const auto& [i, at] : painted) build.fold.weights[i].position = build.network.patches[at.patch].points[at.point];
    const std::vector<std::string>& names = mesh.value().skin.joint_names;
    const bool file_skin = skin.value().has_value();
    if (file_skin) {
        const glm::mat4 to_file = glm::inverse(to_body);
        g.joint_is_arm = skin.value()->match.follows;
        for (const glm::mat4& r : skin.value()->rest) g.rest.push_back(to_body * r * to_file);
        g.rest.insert(g.rest.end(), 2, glm::mat4(1.0f));
    }
    const auto file_joints = std::uint32_t(g.joint_is_arm.size());
    g.joint_is_arm.push_back(0); // torso
    g.joint_is_arm.push_back(1); // arm
    GarmentDesc desc = imported_desc(build, file_joints, file_skin);
    std::string fold = "fold: the sample's arm against its torso, max_fold 2 crossing edges (the file gives no driver)";
    if (!desc.seams.empty() && mesh.value().fold_driver.given) {
        fold = use_file_driver(mesh.value().fold_driver, to_body, std::span(g.joint_is_arm).first(file_joints), file_joints,
                               desc.seams[0]);
    }
    const std::vector<PointSkin> skin_used = file_skin ? build.skin : skin_down_the_arm(build.network);
    Result<Garment> garment = make_garment(build.network, skin_used, desc);
    if (!garment) return in_file(path, garment.error());
    g.garment = std::move(garment.value());
    const std::string seam = desc.seams.empty() ? std::string("no _FOLD seam")
                                                : std::to_string(desc.seams[0].fold.seam.size()) + " seam edges from _FOLD";
    std::string skin_note = "no skin: the cage follows the arm by the sleeve's weights";
    if (file_skin) skin_note = std::to_string(file_joints) + " skin joints drive the cage";
    else if (!names.empty()) skin_note = "skin joints (" + joint_list(names) + ") not matched to the arm: the cage follows it by the sleeve's weights";
    g.description = path.string() + ", " + std::to_string(g.garment.rest.patches.size()) + " patches, " + seam + ", " + skin_note;
    g.placement.push_back(surface);
    g.placement.push_back("placement: " + how);
    if (!desc.seams.empty()) g.placement.push_back(fold + fold_weight_text(g.garment));
    size_frame_buffers(g);
    return g;
}

Result<GarmentFrame> update_sample_garment(SampleGarment& g, double raise_deg, bool fold, GarmentUpdateOptions options) {
    const std::array<glm::mat4, 2> body = sleeve_joint_matrices(pose_of(raise_deg));
    for (std::size_t j = 0; j < g.joints.size(); ++j) {
        g.joints[j] = g.rest.empty() ? body[g.joint_is_arm[j]] : body[g.joint_is_arm[j]] * g.rest[j];
    }
    if (!fold) options.drive_override = g.no_fold;
    return update_garment(g.garment, g.joints, options);
}

ArmPlacement measure_on_arm(const PatchNetwork& net, double raise_deg) {
    const BodyPart arm = upper_arm_part();
    const glm::mat4 pose = sleeve_joint_matrices(pose_of(raise_deg))[1];
    const glm::vec3 a = glm::vec3(pose * glm::vec4(arm.a, 1.0f)), b = glm::vec3(pose * glm::vec4(arm.b, 1.0f));
    const auto to_axis = [&](const glm::vec3& p) {
        const float t = std::clamp(glm::dot(p - a, b - a) / glm::dot(b - a, b - a), 0.0f, 1.0f);
        return double(glm::length(p - (a + t * (b - a))));
    };
    const Box box = bounds(net.patches);
    ArmPlacement m;
    m.lo = box.lo;
    m.hi = box.hi;
    m.arm_radius = arm.radius;
    m.centre_to_axis = to_axis(0.5f * (box.lo + box.hi));
    m.nearest_to_surface = std::numeric_limits<double>::infinity();
    m.farthest_to_surface = -std::numeric_limits<double>::infinity();
    for (const Patch& p : net.patches) {
        for (const glm::vec3& q : p.points) {
            const double d = to_axis(q) - arm.radius;
            m.nearest_to_surface = std::min(m.nearest_to_surface, d);
            m.farthest_to_surface = std::max(m.farthest_to_surface, d);
        }
    }
    return m;
}

std::string describe(const ArmPlacement& p) {
    char line[320];
    const glm::vec3 size = p.hi - p.lo;
    std::snprintf(line, sizeof(line),
                  "placed on the arm: bounding box (%.3f, %.3f, %.3f) to (%.3f, %.3f, %.3f), size %.3f x %.3f x %.3f; "
                  "centre %.3f from the upper arm's axis, nearest control point %.3f from its surface, farthest %.3f (radius %.2f)",
                  p.lo.x, p.lo.y, p.lo.z, p.hi.x, p.hi.y, p.hi.z, size.x, size.y, size.z, p.centre_to_axis,
                  p.nearest_to_surface, p.farthest_to_surface, p.arm_radius);
    return line;
}

} // namespace shoulder
