// Reading back the vertices the TES evaluated (the renderer's capture mode).
#pragma once

#include <cstring>
#include <vector>

#include <glm/vec3.hpp>

#include <gregfold/gpu/layout.h>

#include "resources.h"

namespace gregfold::test {

// One captured vertex, decoded from the record the capturing TES appends
// (gregfold::gpu::CapturedVertex).
struct CapturedVertex {
    glm::vec3 position;
    float u;
    glm::vec3 normal;
    float v;
    std::uint32_t patch;
};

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
        std::vector<gpu::CapturedVertex> records(n);
        std::memcpy(records.data(), static_cast<const char*>(buffer.mapped) + GF_CAPTURE_HEADER_BYTES,
                    n * sizeof(gpu::CapturedVertex));
        std::vector<CapturedVertex> out;
        out.reserve(n);
        for (const gpu::CapturedVertex& r : records) {
            out.push_back({glm::vec3(r.position_u), r.position_u.w, glm::vec3(r.normal_v), r.normal_v.w, r.patch_id.x});
        }
        return out;
    }
};

inline CaptureBuffer make_capture(headless::Device& d, std::uint32_t capacity) {
    CaptureBuffer c;
    c.capacity = capacity;
    c.buffer = headless::create_buffer(d, GF_CAPTURE_HEADER_BYTES + VkDeviceSize(capacity) * sizeof(gpu::CapturedVertex),
                                       VK_BUFFER_USAGE_STORAGE_BUFFER_BIT)
                   .value();
    c.reset();
    return c;
}

} // namespace gregfold::test
