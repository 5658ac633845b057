// The PatchBuffer's layout, shared by patch_buffer.cpp, renderer.cpp and the
// evaluator: which bytes of which VkBuffer a draw of a frame reads.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <vulkan/vulkan.h>

#include "gregfold/vulkan/patch_buffer.h"

#include "vk_functions.h"

namespace gregfold::vulkan {

inline constexpr std::uint32_t kMaxFramesInFlight = 8;
// Control cage lines per patch: 12 + 12 grid lines through the k=0 points,
// and 4 joining each interior twin pair.
inline constexpr std::uint32_t kCageIndicesPerPatch = 2 * 28;
inline constexpr VkDeviceSize kPatchBytes = sizeof(Patch);                       // binding 0 and 1 stride 12
inline constexpr VkDeviceSize kUvBytesPerPatch = kPatchPoints * 2 * sizeof(float); // binding 2 stride 8
inline constexpr VkDeviceSize kCageBytesPerPatch = kCageIndicesPerPatch * sizeof(std::uint32_t);
// Every stream starts 256-aligned: the largest minStorageBufferOffsetAlignment
// Vulkan allows, so any stream can also be bound as a storage buffer.
inline constexpr VkDeviceSize kStreamAlignment = 256;

// Vertex bindings of the patch streams (the pipelines' vertex input).
inline constexpr std::uint32_t kBindingPositions = 0;
inline constexpr std::uint32_t kBindingPreviousPositions = 1;
inline constexpr std::uint32_t kBindingUvs = 2;
inline constexpr std::uint32_t kPatchStreamCount = 3;

// Half-open [begin, end) of patch indices.
struct PatchSpan {
    std::uint32_t begin = 0, end = 0;
};

// One region's bookkeeping.
struct RegionState {
    bool used = false;           // some frame number was uploaded here
    std::uint64_t frame = 0;     // the frame number its uploads are for (not for a persistent buffer)
    std::vector<PatchSpan> uploaded; // sorted, disjoint, merged
    PatchSpan staged;            // device_local: hull of what upload() wrote since record_upload()
};

// One VkBuffer range and, when the library made it, its memory.
struct BufferPart {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceSize offset = 0;
    VkDeviceMemory memory = VK_NULL_HANDLE; // VK_NULL_HANDLE: the host's
    bool owned = false;
    char* mapped = nullptr; // at `offset`
};

struct PatchBuffer {
    detail::Functions fn; // loaded from the Context it was created with
    VkDevice device = VK_NULL_HANDLE;
    const VkAllocationCallbacks* allocator = nullptr;
    PatchMemory memory = PatchMemory::host_visible;
    bool persistent = false;
    VkBufferUsageFlags usage = 0; // of `draw`
    BufferPart draw;    // what draws read
    BufferPart staging; // device_local: what upload() writes (host_visible: unused)
    char* write = nullptr; // where upload() writes: draw.mapped or staging.mapped
    std::uint32_t max_patches = 0;
    std::uint32_t regions = 0; // frames_in_flight, or 1 when persistent
    // Byte offsets from the part's offset: region r at r * region_bytes.
    VkDeviceSize region_bytes = 0;
    VkDeviceSize uv_offset = 0;
    VkDeviceSize cage_offset = 0;
    VkDeviceSize total_bytes = 0;
    std::array<RegionState, kMaxFramesInFlight> region{};
    PatchSpan uv_staged;       // device_local: hull of UVs written since the last copy
    bool cage_staged = false;  // device_local: cage indices and zeroed UVs not yet copied
    UploadStats stats;
};

// Which region frame `frame` reads (0 when persistent).
inline std::uint32_t region_index(const PatchBuffer& pb, std::uint64_t frame) {
    return pb.persistent ? 0u : std::uint32_t(frame % pb.regions);
}

// Offset in pb.draw.buffer of frame `frame`'s region.
inline VkDeviceSize region_offset(const PatchBuffer& pb, std::uint64_t frame) {
    return pb.draw.offset + region_index(pb, frame) * pb.region_bytes;
}

// Whether region state `r` holds every patch of `range` for frame `frame`.
inline bool holds(const PatchBuffer& pb, const RegionState& r, std::uint64_t frame, PatchSpan range) {
    if (!r.used || (!pb.persistent && r.frame != frame)) return false;
    for (const PatchSpan& s : r.uploaded) {
        if (s.begin <= range.begin && range.end <= s.end) return true;
    }
    return false;
}

// Offset in pb.draw.buffer of the previous frame's positions of `range`
// (vertex binding 1): region (frame - 1) % F when frame - 1 uploaded the
// whole range there, else frame's own region (a persistent buffer, frame 0,
// one region, or a range new this frame: no motion).
inline VkDeviceSize previous_region_offset(const PatchBuffer& pb, std::uint64_t frame, PatchSpan range) {
    if (pb.persistent || pb.regions < 2 || frame == 0) return region_offset(pb, frame);
    const std::uint32_t prev = region_index(pb, frame - 1);
    return holds(pb, pb.region[prev], frame - 1, range) ? region_offset(pb, frame - 1) : region_offset(pb, frame);
}
inline VkDeviceSize previous_region_offset(const PatchBuffer& pb, std::uint64_t frame) {
    const RegionState& r = pb.region[region_index(pb, frame)];
    const PatchSpan all{0, r.uploaded.empty() ? 0u : r.uploaded.back().end};
    return previous_region_offset(pb, frame, all);
}

// The UV stream (vertex binding 2), one for every frame.
inline VkBuffer uv_buffer(const PatchBuffer& pb) { return pb.draw.buffer; }
inline VkDeviceSize uv_offset(const PatchBuffer& pb) { return pb.draw.offset + pb.uv_offset; }

// The cage's uint32 line list (patch p's lines index its points p * 20 + k).
inline VkDeviceSize cage_index_offset(const PatchBuffer& pb) { return pb.draw.offset + pb.cage_offset; }

// The vertex buffers of one draw of `range` (already resolved) in frame
// `frame`, for vkCmdBindVertexBuffers(cmd, 0, kPatchStreamCount, ...):
// each binding starts at the range's first patch, so vertex (and cage
// index) numbers in the draw count from it.
struct PatchStreams {
    std::array<VkBuffer, kPatchStreamCount> buffers{};
    std::array<VkDeviceSize, kPatchStreamCount> offsets{};
};
inline PatchStreams patch_streams(const PatchBuffer& pb, std::uint64_t frame, PatchRange range) {
    const PatchSpan span{range.first, range.first + range.count};
    PatchStreams s;
    s.buffers.fill(pb.draw.buffer);
    s.offsets[kBindingPositions] = region_offset(pb, frame) + range.first * kPatchBytes;
    s.offsets[kBindingPreviousPositions] = previous_region_offset(pb, frame, span) + range.first * kPatchBytes;
    s.offsets[kBindingUvs] = uv_offset(pb) + range.first * kUvBytesPerPatch;
    return s;
}

// The range a draw of frame `frame` with `requested` draws: kAllPatches
// resolved, and checked to be uploaded for that frame (and, for
// device_local, copied by record_upload()). Errors are prefixed by `caller`
// and name the frame and the range.
Result<PatchRange> resolve_draw_range(const PatchBuffer& pb, std::uint64_t frame, PatchRange requested,
                                      const char* caller);

} // namespace gregfold::vulkan
