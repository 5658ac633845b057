#include "gregfold/vulkan/patch_buffer.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <string>
#include <vector>

#include "patch_buffer_impl.h"
#include "vk_util.h"

namespace gregfold::vulkan {
namespace {

// A host-visible, host-coherent buffer, mapped.
Status create_mapped_buffer(const detail::Functions& fn, const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage,
                            VkBuffer& buffer, VkDeviceMemory& memory, void** mapped) {
    VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    bi.size = size;
    bi.usage = usage;
    bi.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    GF_VK_TRY(fn.vkCreateBuffer(ctx.device, &bi, ctx.allocator, &buffer));
    VkMemoryRequirements req;
    fn.vkGetBufferMemoryRequirements(ctx.device, buffer, &req);
    const int type = detail::find_memory_type(fn, ctx.physical_device, req.memoryTypeBits,
                                              VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
    if (type < 0) return Error{ErrorCode::unsupported, "no host-visible, host-coherent memory type for the patch buffer"};
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    ai.allocationSize = req.size;
    ai.memoryTypeIndex = std::uint32_t(type);
    GF_VK_TRY(fn.vkAllocateMemory(ctx.device, &ai, ctx.allocator, &memory));
    GF_VK_TRY(fn.vkBindBufferMemory(ctx.device, buffer, memory, 0));
    GF_VK_TRY(fn.vkMapMemory(ctx.device, memory, 0, VK_WHOLE_SIZE, 0, mapped));
    return {};
}

// Whether every coordinate is finite: without its sign bit, a NaN or an
// infinity is at least 0x7F800000 (every exponent bit set), any finite
// float below. One branch-free pass (about 25 ns a patch).
bool is_finite(const Patch& patch) {
    std::array<std::uint32_t, kPatchPoints * 3> bits;
    static_assert(sizeof(bits) == sizeof(Patch));
    std::memcpy(bits.data(), &patch, sizeof(Patch));
    std::uint32_t largest = 0;
    for (const std::uint32_t b : bits) largest = std::max(largest, b & 0x7FFFFFFFu);
    return largest < 0x7F800000u;
}

// What a non-finite patch is written as: all 20 points at the origin.
const Patch kCollapsed = [] {
    Patch p;
    p.points.fill(glm::vec3(0.0f));
    return p;
}();

// Cage lines of one patch, as canonical point indices.
std::vector<std::uint32_t> cage_lines() {
    std::vector<std::uint32_t> lines;
    for (int j = 0; j < 4; ++j) {
        for (int i = 0; i < 3; ++i) {
            lines.push_back(std::uint32_t(point_index(i, j)));
            lines.push_back(std::uint32_t(point_index(i + 1, j)));
            lines.push_back(std::uint32_t(point_index(j, i)));
            lines.push_back(std::uint32_t(point_index(j, i + 1)));
        }
    }
    for (int j = 1; j <= 2; ++j) {
        for (int i = 1; i <= 2; ++i) {
            lines.push_back(std::uint32_t(point_index(i, j, 0)));
            lines.push_back(std::uint32_t(point_index(i, j, 1)));
        }
    }
    return lines;
}

} // namespace

Result<PatchBuffer*> create_patch_buffer(const Context& ctx, const PatchBufferCreateInfo& info) {
    if (info.max_patches == 0 || info.frames_in_flight == 0 || info.frames_in_flight > kMaxFramesInFlight) {
        return Error{ErrorCode::invalid_argument, "create_patch_buffer: max_patches must be > 0 and frames_in_flight in [1, 8] (got " +
                                                      std::to_string(info.max_patches) + ", " +
                                                      std::to_string(info.frames_in_flight) + ")"};
    }
    detail::Functions fn;
    GF_TRY(detail::load_functions(ctx, "create_patch_buffer", fn));
    auto* pb = new PatchBuffer;
    pb->fn = fn;
    pb->max_patches = info.max_patches;
    pb->frames_in_flight = info.frames_in_flight;
    pb->region_bytes = VkDeviceSize(info.max_patches) * sizeof(Patch);
    pb->stats.frames_in_flight = info.frames_in_flight;
    pb->stats.max_patches = info.max_patches;
    Status s = create_mapped_buffer(fn, ctx, pb->region_bytes * info.frames_in_flight, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT,
                                    pb->buffer, pb->memory, &pb->mapped);
    void* cage_mapped = nullptr;
    if (s) {
        s = create_mapped_buffer(fn, ctx, VkDeviceSize(info.max_patches) * kCageIndicesPerPatch * sizeof(std::uint32_t),
                                 VK_BUFFER_USAGE_INDEX_BUFFER_BIT, pb->cage_indices, pb->cage_memory, &cage_mapped);
    }
    if (!s) {
        destroy_patch_buffer(ctx, pb);
        return s.error();
    }
    const std::vector<std::uint32_t> lines = cage_lines();
    auto* out = static_cast<std::uint32_t*>(cage_mapped);
    for (std::uint32_t p = 0; p < info.max_patches; ++p) {
        for (std::uint32_t k = 0; k < kCageIndicesPerPatch; ++k) *out++ = p * kPatchPoints + lines[k];
    }
    fn.vkUnmapMemory(ctx.device, pb->cage_memory);
    return pb;
}

void destroy_patch_buffer(const Context& ctx, PatchBuffer* pb) {
    if (!pb) return;
    const detail::Functions& fn = pb->fn;
    if (pb->mapped) fn.vkUnmapMemory(ctx.device, pb->memory);
    fn.vkDestroyBuffer(ctx.device, pb->buffer, ctx.allocator);
    fn.vkFreeMemory(ctx.device, pb->memory, ctx.allocator);
    fn.vkDestroyBuffer(ctx.device, pb->cage_indices, ctx.allocator);
    fn.vkFreeMemory(ctx.device, pb->cage_memory, ctx.allocator);
    delete pb;
}

Status upload(PatchBuffer& pb, std::uint64_t frame, std::span<const Patch> patches) {
    if (patches.size() > pb.max_patches) {
        return Error{ErrorCode::invalid_argument, "upload: " + std::to_string(patches.size()) +
                                                      " patches exceed the buffer's max_patches of " +
                                                      std::to_string(pb.max_patches)};
    }
    const std::uint32_t slot = std::uint32_t(frame % pb.frames_in_flight);
    const std::size_t bytes = patches.size_bytes();
    auto* region = static_cast<Patch*>(static_cast<void*>(static_cast<char*>(pb.mapped) + slot * pb.region_bytes));
    if (bytes > 0) std::memcpy(region, patches.data(), bytes);
    // A non-finite patch keeps its slot (and id) but becomes one point, which
    // draws nothing (patch_buffer.h); the source is scanned, not the mapped
    // memory, which may be slow to read.
    pb.stats.non_finite_patches = 0;
    pb.stats.first_non_finite_patch = kNoPatch;
    for (std::size_t p = 0; p < patches.size(); ++p) {
        if (is_finite(patches[p])) continue;
        std::memcpy(&region[p], &kCollapsed, sizeof(Patch));
        if (pb.stats.non_finite_patches++ == 0) pb.stats.first_non_finite_patch = std::uint32_t(p);
    }
    pb.patch_count[slot] = std::uint32_t(patches.size());
    pb.uploaded[slot] = true;
    pb.stats.patches = std::uint32_t(patches.size());
    pb.stats.bytes_last_upload = bytes;
    pb.stats.bytes_total += bytes;
    return {};
}

UploadStats upload_stats(const PatchBuffer& pb) { return pb.stats; }

} // namespace gregfold::vulkan
