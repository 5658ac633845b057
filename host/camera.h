// The camera the tests, benchmarks and samples look through.
#pragma once

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace gregfold::headless {

// A camera at `eye` looking at `target` (y up), projected into Vulkan clip
// space (y down, depth 0..1), as gregfold::vulkan::DrawSettings::view_proj wants.
glm::mat4 view_projection(const glm::vec3& eye, const glm::vec3& target, float fov_deg, float aspect,
                          float near_plane = 0.1f, float far_plane = 100.0f);

} // namespace gregfold::headless
