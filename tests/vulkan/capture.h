// Reading back the vertices the TES evaluated (the renderer's capture mode).
#pragma once

#include <cstring>
#include <vector>

#include <glm/vec3.hpp>

#include "headless.h"

namespace gregfold::test {

struct CapturedVertex {
    glm::vec3 position;
    float u;
    glm::vec3 normal;
    float v;
    std::uint32_t patch, pad[3];
};
static_assert(sizeof(CapturedVertex) == 48, "matches the TES's capture record");

struct CaptureBuffer {
    headless::Buffer buffer;
    std::uint32_t capacity = 0;

    void reset() {
        auto* header = static_cast<std::uint32_t*>(buffer.mapped);
        header[0] = 0;
        header[1] = capacity;
    }
    std::uint32_t count() const { return static_cast<const std::uint32_t*>(buffer.mapped)[0]; }
    std::vector<CapturedVertex> vertices() const {
        const std::uint32_t n = std::min(count(), capacity);
        std::vector<CapturedVertex> out(n);
        std::memcpy(out.data(), static_cast<const char*>(buffer.mapped) + 16, n * sizeof(CapturedVertex));
        return out;
    }
};

inline CaptureBuffer make_capture(headless::Device& d, std::uint32_t capacity) {
    CaptureBuffer c;
    c.capacity = capacity;
    c.buffer = headless::create_buffer(d, 16 + VkDeviceSize(capacity) * sizeof(CapturedVertex),
                                       VK_BUFFER_USAGE_STORAGE_BUFFER_BIT)
                   .value();
    c.reset();
    return c;
}

} // namespace gregfold::test
