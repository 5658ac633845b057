// The PatchBuffer's layout, shared by patch_buffer.cpp and renderer.cpp.
#pragma once

#include <array>
#include <cstdint>

#include <vulkan/vulkan.h>

#include "gregfold/vulkan/patch_buffer.h"

#include "vk_functions.h"

namespace gregfold::vulkan {

inline constexpr std::uint32_t kMaxFramesInFlight = 8;
// Control cage lines per patch: 12 + 12 grid lines through the k=0 points,
// and 4 joining each interior twin pair.
inline constexpr std::uint32_t kCageIndicesPerPatch = 2 * 28;

struct PatchBuffer {
    detail::Functions fn; // loaded from the Context it was created with
    VkBuffer buffer = VK_NULL_HANDLE; // frames_in_flight regions of max_patches * 240 bytes
    VkDeviceMemory memory = VK_NULL_HANDLE;
    void* mapped = nullptr;
    VkBuffer cage_indices = VK_NULL_HANDLE; // uint32 line list for max_patches cages
    VkDeviceMemory cage_memory = VK_NULL_HANDLE;
    std::uint32_t max_patches = 0;
    std::uint32_t frames_in_flight = 0;
    VkDeviceSize region_bytes = 0;
    std::array<std::uint32_t, kMaxFramesInFlight> patch_count{};
    std::array<bool, kMaxFramesInFlight> uploaded{};
    UploadStats stats;
};

} // namespace gregfold::vulkan
