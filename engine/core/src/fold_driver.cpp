#include "gregfold/fold_driver.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

namespace gregfold {
namespace {

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

bool finite(const glm::mat4& m) {
    for (int c = 0; c < 4; ++c) {
        if (!finite(glm::vec3(m[c])) || !std::isfinite(m[c][3])) return false;
    }
    return true;
}

Error bad(ErrorCode code, const std::string& what) { return Error{code, "fold driver: " + what}; }

// The direction d of bind space carried by joint j's matrix.
Result<glm::dvec3> posed_direction(std::span<const glm::mat4> joints, std::uint32_t j, const glm::vec3& d, const char* name) {
    if (j >= joints.size()) {
        return bad(ErrorCode::invalid_argument, std::string(name) + " joint " + std::to_string(j) + " is past the " +
                                                    std::to_string(joints.size()) + " joint matrices");
    }
    if (!finite(joints[j])) return bad(ErrorCode::non_finite, "joint_matrices[" + std::to_string(j) + "] has a non-finite entry");
    const glm::dvec3 posed = glm::dmat3(glm::mat3(joints[j])) * glm::dvec3(d);
    if (!(glm::length(posed) > 1e-12)) {
        return bad(ErrorCode::degenerate, "joint_matrices[" + std::to_string(j) + "] sends the " + name + " direction to zero");
    }
    return posed;
}

} // namespace

Status validate_driver(const JointAngleDriver& d) {
    if (!finite(d.bone) || !(glm::length(d.bone) > 0.0f)) return bad(ErrorCode::invalid_argument, "bone direction is zero or not finite");
    if (!finite(d.reference) || !(glm::length(d.reference) > 0.0f)) {
        return bad(ErrorCode::invalid_argument, "reference direction is zero or not finite");
    }
    if (!std::isfinite(d.angle_from) || !std::isfinite(d.angle_to)) {
        return bad(ErrorCode::non_finite, "angle_from or angle_to is not finite");
    }
    if (d.angle_from == d.angle_to) return bad(ErrorCode::invalid_argument, "angle_from equals angle_to (the curve has no span)");
    if (d.curve != DriveCurve::linear && d.curve != DriveCurve::smoothstep && d.curve != DriveCurve::ease_out) {
        return bad(ErrorCode::invalid_argument, "unknown curve");
    }
    return {};
}

Result<double> joint_angle(const JointAngleDriver& d, std::span<const glm::mat4> joints) {
    Result<glm::dvec3> bone = posed_direction(joints, d.joint, d.bone, "bone");
    if (!bone) return bone.error();
    Result<glm::dvec3> reference = posed_direction(joints, d.reference_joint, d.reference, "reference");
    if (!reference) return reference.error();
    const glm::dvec3 a = bone.value(), b = reference.value();
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

double drive_of_angle(const JointAngleDriver& d, double angle) {
    const double x = std::clamp((angle - double(d.angle_from)) / (double(d.angle_to) - double(d.angle_from)), 0.0, 1.0);
    switch (d.curve) {
    case DriveCurve::smoothstep: return x * x * (3.0 - 2.0 * x);
    case DriveCurve::ease_out: return x * (2.0 - x);
    case DriveCurve::linear: break;
    }
    return x;
}

Result<double> drive_from_pose(const JointAngleDriver& d, std::span<const glm::mat4> joints) {
    Result<double> angle = joint_angle(d, joints);
    if (!angle) return angle.error();
    return drive_of_angle(d, angle.value());
}

} // namespace gregfold
