// gregfold/packed_types.h: the GLM types the public structs hold, with GLM's
// packed qualifier named explicitly. In a normal build each is the glm type
// itself (GLM's default qualifier is packed_highp: PackedVec3 is glm::vec3),
// so the library's code and ABI do not change. A host built with
// GLM_FORCE_DEFAULT_ALIGNED_GENTYPES, whose glm::vec3 is 16 bytes and
// glm::mat4 16-byte aligned, still sees every public struct with the
// library's sizes and offsets (tests/test_glm_aligned.cpp compares them).
// They convert to and from the host's aligned types implicitly; GLM's
// arithmetic operators take one qualifier, so such a host converts before
// mixing them: `p.at(i, j) = glm::vec3(p.at(i, j)) + offset`.
#pragma once

#include <glm/ext/quaternion_float.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace gregfold {

using PackedVec2 = glm::vec<2, float, glm::packed_highp>;
using PackedVec3 = glm::vec<3, float, glm::packed_highp>;
using PackedVec4 = glm::vec<4, float, glm::packed_highp>;
using PackedUVec4 = glm::vec<4, glm::uint, glm::packed_highp>;
using PackedDVec3 = glm::vec<3, double, glm::packed_highp>;
using PackedMat4 = glm::mat<4, 4, float, glm::packed_highp>;
using PackedQuat = glm::qua<float, glm::packed_highp>;

} // namespace gregfold
