// C++ mirror of shaders/gregfold_push.glsl.
#pragma once

#include <cstddef>
#include <cstdint>

#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

namespace gregfold::vulkan::detail {

struct PushConstants {
    glm::mat4 view_proj;
    glm::vec4 camera;     // xyz camera position; w fixed level or 0 (adaptive)
    glm::vec4 base_color; // rgb; a pixels per segment
    glm::vec4 light;      // xyz unit direction to light; w largest level
    glm::uvec4 misc;      // viewport w, h; shading mode; first patch id of the draw
};
static_assert(sizeof(PushConstants) == 128, "must fit the 128 bytes every device offers");
static_assert(offsetof(PushConstants, camera) == 64 && offsetof(PushConstants, base_color) == 80 &&
                  offsetof(PushConstants, light) == 96 && offsetof(PushConstants, misc) == 112,
              "offsets must match shaders/gregfold_push.glsl");

constexpr std::uint32_t kShadeFlat = 4; // GF_SHADE_FLAT
constexpr std::uint32_t kPatchBaseOffset = offsetof(PushConstants, misc) + 3 * sizeof(std::uint32_t);

} // namespace gregfold::vulkan::detail
