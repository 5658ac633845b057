#include "camera.h"

#include <glm/gtc/matrix_transform.hpp>

namespace gregfold::headless {

glm::mat4 view_projection(const glm::vec3& eye, const glm::vec3& target, float fov_deg, float aspect, float near_plane,
                          float far_plane) {
    glm::mat4 proj = glm::perspective(glm::radians(fov_deg), aspect, near_plane, far_plane);
    proj[1][1] *= -1.0f; // Vulkan clip space: y down
    // glm's default perspective maps depth to [-1, 1]; Vulkan's is [0, 1].
    const glm::mat4 depth01(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0.5f, 0, 0, 0, 0.5f, 1);
    return depth01 * proj * glm::lookAt(eye, target, glm::vec3(0, 1, 0));
}

} // namespace gregfold::headless
