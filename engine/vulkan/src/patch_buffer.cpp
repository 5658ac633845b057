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

VkDeviceSize align_up(VkDeviceSize bytes) { return (bytes + kStreamAlignment - 1) / kStreamAlignment * kStreamAlignment; }

std::string span_text(std::uint32_t begin, std::uint64_t end) {
    return "[" + std::to_string(begin) + ", " + std::to_string(end) + ")";
}

// Whether the info's counts are valid, with the message when not.
Status check_counts(const PatchBufferCreateInfo& info) {
    if (info.max_patches == 0 || (!info.persistent && (info.frames_in_flight == 0 || info.frames_in_flight > kMaxFramesInFlight))) {
        return Error{ErrorCode::invalid_argument, "create_patch_buffer: max_patches must be > 0 and frames_in_flight in [1, 8] (got " +
                                                      std::to_string(info.max_patches) + ", " +
                                                      std::to_string(info.frames_in_flight) + ")"};
    }
    return {};
}

// The stream layout (patch_buffer.h, patch_buffer_bytes) into pb's offsets.
void lay_out(PatchBuffer& pb, const PatchBufferCreateInfo& info) {
    pb.max_patches = info.max_patches;
    pb.persistent = info.persistent;
    pb.regions = info.persistent ? 1u : info.frames_in_flight;
    pb.region_bytes = align_up(VkDeviceSize(info.max_patches) * kPatchBytes);
    pb.uv_offset = pb.regions * pb.region_bytes;
    pb.cage_offset = pb.uv_offset + align_up(VkDeviceSize(info.max_patches) * kUvBytesPerPatch);
    pb.total_bytes = pb.cage_offset + align_up(VkDeviceSize(info.max_patches) * kCageBytesPerPatch);
}

// A buffer of the library's own, bound to memory with `wanted` properties
// (mapped when host-visible).
Status create_owned(const detail::Functions& fn, const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage,
                    VkMemoryPropertyFlags wanted, const char* what, BufferPart& part) {
    VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    bi.size = size;
    bi.usage = usage;
    bi.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    part.owned = true;
    GF_VK_TRY(fn.vkCreateBuffer(ctx.device, &bi, ctx.allocator, &part.buffer));
    VkMemoryRequirements req;
    fn.vkGetBufferMemoryRequirements(ctx.device, part.buffer, &req);
    const int type = detail::find_memory_type(fn, ctx.physical_device, req.memoryTypeBits, wanted);
    if (type < 0) {
        return Error{ErrorCode::unsupported, std::string("create_patch_buffer: no memory type for the ") + what};
    }
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    ai.allocationSize = req.size;
    ai.memoryTypeIndex = std::uint32_t(type);
    GF_VK_TRY(fn.vkAllocateMemory(ctx.device, &ai, ctx.allocator, &part.memory));
    GF_VK_TRY(fn.vkBindBufferMemory(ctx.device, part.buffer, part.memory, 0));
    if (wanted & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) {
        void* mapped = nullptr;
        GF_VK_TRY(fn.vkMapMemory(ctx.device, part.memory, 0, VK_WHOLE_SIZE, 0, &mapped));
        part.mapped = static_cast<char*>(mapped);
    }
    detail::set_object_name(fn, VK_OBJECT_TYPE_BUFFER, part.buffer, what);
    return {};
}

// The host's buffer, checked against what its role needs.
Status adopt_host(const HostBuffer& host, VkDeviceSize size, VkBufferUsageFlags usage, bool needs_mapping,
                  const char* role, BufferPart& part) {
    const std::string where = std::string("create_patch_buffer: ") + role + ": ";
    if (host.offset % kStreamAlignment != 0) {
        return Error{ErrorCode::invalid_argument, where + "offset " + std::to_string(host.offset) + " is not a multiple of 256"};
    }
    if (host.size < size) {
        return Error{ErrorCode::invalid_argument, where + "size " + std::to_string(host.size) + " below the " +
                                                      std::to_string(size) + " bytes patch_buffer_bytes() asks for"};
    }
    if ((host.usage & usage) != usage) {
        return Error{ErrorCode::invalid_argument, where + "usage lacks flags patch_buffer_usage() asks for (missing 0x" +
                                                      [&] {
                                                          char hex[16];
                                                          std::snprintf(hex, sizeof(hex), "%x", usage & ~host.usage);
                                                          return std::string(hex);
                                                      }() + ")"};
    }
    if (needs_mapping && !host.mapped) {
        return Error{ErrorCode::invalid_argument, where + "mapped is null; this buffer is written by the CPU"};
    }
    part.buffer = host.buffer;
    part.offset = host.offset;
    part.owned = false;
    part.mapped = needs_mapping ? static_cast<char*>(host.mapped) : nullptr;
    return {};
}

// The buffer draws read and, for device_local, the staging buffer.
Status make_parts(PatchBuffer& pb, const Context& ctx, const PatchBufferCreateInfo& info) {
    const bool local = info.memory == PatchMemory::device_local;
    const VkBufferUsageFlags draw_usage = patch_buffer_usage(info.memory);
    pb.usage = info.host_buffer.buffer ? info.host_buffer.usage : draw_usage | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    if (info.host_buffer.buffer) {
        GF_TRY(adopt_host(info.host_buffer, pb.total_bytes, draw_usage, !local, "host_buffer", pb.draw));
    } else {
        const VkMemoryPropertyFlags props = local ? VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT
                                                  : VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
        GF_TRY(create_owned(pb.fn, ctx, pb.total_bytes, pb.usage, props, local ? "patch buffer (device-local)" : "patch buffer",
                            pb.draw));
    }
    if (!local) {
        pb.write = pb.draw.mapped;
        return {};
    }
    const VkBufferUsageFlags staging_usage = patch_buffer_usage(info.memory, true);
    if (info.host_staging.buffer) {
        GF_TRY(adopt_host(info.host_staging, pb.total_bytes, staging_usage, true, "host_staging", pb.staging));
    } else {
        GF_TRY(create_owned(pb.fn, ctx, pb.total_bytes, staging_usage,
                            VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT,
                            "patch buffer staging", pb.staging));
    }
    pb.write = pb.staging.mapped;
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

// The UV stream zeroed (patches never given UVs read zeros) and the cage
// indices written, where upload() writes.
void write_constant_streams(PatchBuffer& pb) {
    std::memset(pb.write + pb.uv_offset, 0, std::size_t(pb.cage_offset - pb.uv_offset));
    const std::vector<std::uint32_t> lines = cage_lines();
    auto* out = reinterpret_cast<std::uint32_t*>(pb.write + pb.cage_offset);
    for (std::uint32_t p = 0; p < pb.max_patches; ++p) {
        for (std::uint32_t k = 0; k < kCageIndicesPerPatch; ++k) *out++ = p * kPatchPoints + lines[k];
    }
    pb.cage_staged = pb.memory == PatchMemory::device_local;
}

void add_span(std::vector<PatchSpan>& spans, PatchSpan s) {
    if (s.begin == s.end) return;
    std::vector<PatchSpan> merged;
    merged.reserve(spans.size() + 1);
    bool placed = false;
    auto push = [&](PatchSpan x) {
        if (!merged.empty() && x.begin <= merged.back().end) {
            merged.back().end = std::max(merged.back().end, x.end);
        } else {
            merged.push_back(x);
        }
    };
    for (const PatchSpan& e : spans) {
        if (!placed && s.begin <= e.begin) {
            push(s);
            placed = true;
        }
        push(e);
    }
    if (!placed) push(s);
    spans = std::move(merged);
}

PatchSpan hull(PatchSpan a, PatchSpan b) {
    if (a.begin == a.end) return b;
    if (b.begin == b.end) return a;
    return {std::min(a.begin, b.begin), std::max(a.end, b.end)};
}

bool overlaps(PatchSpan a, PatchSpan b) { return a.begin < b.end && b.begin < a.end; }

std::string spans_text(const std::vector<PatchSpan>& spans) {
    if (spans.empty()) return "none";
    std::string out;
    for (const PatchSpan& s : spans) out += (out.empty() ? "" : ", ") + span_text(s.begin, s.end);
    return out;
}

Status range_error(const char* caller, const char* what, std::uint32_t first, std::size_t count, std::uint32_t max) {
    return Error{ErrorCode::invalid_argument, std::string(caller) + ": " + what + " " +
                                                  span_text(first, std::uint64_t(first) + count) +
                                                  " past the buffer's max_patches of " + std::to_string(max) +
                                                  "; nothing written"};
}

} // namespace

VkDeviceSize patch_buffer_bytes(const PatchBufferCreateInfo& info) {
    if (!check_counts(info)) return 0;
    PatchBuffer layout;
    lay_out(layout, info);
    return layout.total_bytes;
}

VkBufferUsageFlags patch_buffer_usage(PatchMemory memory, bool staging) {
    if (staging) return VK_BUFFER_USAGE_TRANSFER_SRC_BIT;
    const VkBufferUsageFlags draw = VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_INDEX_BUFFER_BIT;
    return memory == PatchMemory::device_local ? draw | VK_BUFFER_USAGE_TRANSFER_DST_BIT : draw;
}

Result<PatchBuffer*> create_patch_buffer(const Context& ctx, const PatchBufferCreateInfo& info) {
    GF_TRY(check_counts(info));
    if (info.memory != PatchMemory::host_visible && info.memory != PatchMemory::device_local) {
        return Error{ErrorCode::invalid_argument, "create_patch_buffer: memory is neither host_visible nor device_local"};
    }
    detail::Functions fn;
    GF_TRY(detail::load_functions(ctx, "create_patch_buffer", fn));
    auto* pb = new PatchBuffer;
    pb->fn = fn;
    pb->device = ctx.device;
    pb->allocator = ctx.allocator;
    pb->memory = info.memory;
    lay_out(*pb, info);
    pb->stats.frames_in_flight = pb->regions;
    pb->stats.max_patches = info.max_patches;
    if (Status s = make_parts(*pb, ctx, info); !s) {
        destroy_patch_buffer(pb);
        return s.error();
    }
    write_constant_streams(*pb);
    return pb;
}

void destroy_patch_buffer(PatchBuffer* pb) {
    if (!pb) return;
    for (BufferPart* part : {&pb->draw, &pb->staging}) {
        if (!part->owned) continue;
        if (part->mapped) pb->fn.vkUnmapMemory(pb->device, part->memory);
        pb->fn.vkDestroyBuffer(pb->device, part->buffer, pb->allocator);
        pb->fn.vkFreeMemory(pb->device, part->memory, pb->allocator);
    }
    delete pb;
}

std::uint32_t frame_region(const PatchBuffer& pb, std::uint64_t frame) { return region_index(pb, frame); }

Status upload(PatchBuffer& pb, std::uint64_t frame, std::span<const Patch> patches) {
    return upload(pb, frame, 0, patches);
}

Status upload(PatchBuffer& pb, std::uint64_t frame, std::uint32_t first, std::span<const Patch> patches) {
    if (first > pb.max_patches || patches.size() > pb.max_patches - first) {
        return range_error("upload", "patches", first, patches.size(), pb.max_patches);
    }
    const std::uint32_t count = std::uint32_t(patches.size());
    RegionState& state = pb.region[region_index(pb, frame)];
    if (!pb.persistent && state.used && state.frame != frame) state.uploaded.clear(); // another frame's: forgotten
    auto* region = reinterpret_cast<Patch*>(pb.write + region_index(pb, frame) * pb.region_bytes) + first;
    if (count > 0) std::memcpy(region, patches.data(), patches.size_bytes());
    // A non-finite patch keeps its slot (and id) but becomes one point, which
    // draws nothing (patch_buffer.h); the source is scanned, not the mapped
    // memory, which may be slow to read.
    pb.stats.non_finite_patches = 0;
    pb.stats.first_non_finite_patch = kNoPatch;
    for (std::uint32_t p = 0; p < count; ++p) {
        if (is_finite(patches[p])) continue;
        std::memcpy(&region[p], &kCollapsed, sizeof(Patch));
        if (pb.stats.non_finite_patches++ == 0) pb.stats.first_non_finite_patch = p;
    }
    state.used = true;
    state.frame = frame;
    add_span(state.uploaded, {first, first + count});
    if (pb.memory == PatchMemory::device_local) state.staged = hull(state.staged, {first, first + count});
    pb.stats.first_patch = first;
    pb.stats.patches = count;
    pb.stats.bytes_last_upload = patches.size_bytes();
    pb.stats.bytes_total += patches.size_bytes();
    return {};
}

Status upload_uvs(PatchBuffer& pb, std::uint32_t first, std::span<const PatchUv> uvs) {
    if (first > pb.max_patches || uvs.size() > pb.max_patches - first) {
        return range_error("upload_uvs", "UVs of patches", first, uvs.size(), pb.max_patches);
    }
    auto* out = reinterpret_cast<glm::vec2*>(pb.write + pb.uv_offset + first * kUvBytesPerPatch);
    for (const PatchUv& uv : uvs) {
        std::array<glm::vec2, kPatchPoints> points{};
        std::copy(uv.corners.begin(), uv.corners.end(), points.begin());
        std::memcpy(out, points.data(), sizeof(points));
        out += kPatchPoints;
    }
    if (pb.memory == PatchMemory::device_local) pb.uv_staged = hull(pb.uv_staged, {first, first + std::uint32_t(uvs.size())});
    pb.stats.bytes_total += uvs.size() * kUvBytesPerPatch;
    return {};
}

Status record_upload(PatchBuffer& pb, VkCommandBuffer cmd, std::uint64_t frame) {
    if (pb.memory != PatchMemory::device_local) return {};
    if (!cmd) return Error{ErrorCode::invalid_argument, "record_upload: cmd is VK_NULL_HANDLE"};
    const std::uint32_t index = region_index(pb, frame);
    RegionState& state = pb.region[index];
    std::vector<VkBufferCopy> copies;
    auto copy = [&](VkDeviceSize at, VkDeviceSize bytes) {
        if (bytes > 0) copies.push_back({pb.staging.offset + at, pb.draw.offset + at, bytes});
    };
    copy(index * pb.region_bytes + state.staged.begin * kPatchBytes, (state.staged.end - state.staged.begin) * kPatchBytes);
    if (pb.cage_staged) {
        copy(pb.uv_offset, pb.total_bytes - pb.uv_offset); // zeroed and given UVs, and the cage indices
    } else {
        copy(pb.uv_offset + pb.uv_staged.begin * kUvBytesPerPatch, (pb.uv_staged.end - pb.uv_staged.begin) * kUvBytesPerPatch);
    }
    if (copies.empty()) return {};
    const detail::Functions& fn = pb.fn;
    // Earlier submissions' reads (and copies) of these bytes finish first:
    // a write-after-read hazard needs only the execution dependency.
    VkMemoryBarrier before{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    before.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    before.dstAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    fn.vkCmdPipelineBarrier(cmd,
                            VK_PIPELINE_STAGE_VERTEX_INPUT_BIT | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT |
                                VK_PIPELINE_STAGE_TRANSFER_BIT,
                            VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 1, &before, 0, nullptr, 0, nullptr);
    fn.vkCmdCopyBuffer(cmd, pb.staging.buffer, pb.draw.buffer, std::uint32_t(copies.size()), copies.data());
    VkMemoryBarrier after{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    after.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    after.dstAccessMask = VK_ACCESS_VERTEX_ATTRIBUTE_READ_BIT | VK_ACCESS_INDEX_READ_BIT | VK_ACCESS_SHADER_READ_BIT;
    fn.vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT,
                            VK_PIPELINE_STAGE_VERTEX_INPUT_BIT | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 1, &after, 0,
                            nullptr, 0, nullptr);
    for (const VkBufferCopy& c : copies) pb.stats.bytes_copied_total += c.size;
    state.staged = {};
    pb.uv_staged = {};
    pb.cage_staged = false;
    return {};
}

Result<PatchRange> resolve_draw_range(const PatchBuffer& pb, std::uint64_t frame, PatchRange requested, const char* caller) {
    const std::string where = std::string(caller) + ": ";
    const std::uint32_t index = region_index(pb, frame);
    const RegionState& state = pb.region[index];
    if (!state.used || (!pb.persistent && state.frame != frame)) {
        return Error{ErrorCode::invalid_argument, where + "nothing uploaded for frame " + std::to_string(frame)};
    }
    const std::uint32_t end = state.uploaded.empty() ? 0u : state.uploaded.back().end;
    PatchRange r = requested;
    if (r.count == kAllPatches) {
        if (r.first > 0 && r.first >= end) {
            return Error{ErrorCode::invalid_argument, where + "no patches from " + std::to_string(r.first) +
                                                          " on uploaded for frame " + std::to_string(frame) + " (region " +
                                                          std::to_string(index) + " holds " + spans_text(state.uploaded) + ")"};
        }
        r.count = end - r.first;
    }
    if (r.first > pb.max_patches || r.count > pb.max_patches - r.first) {
        return Error{ErrorCode::invalid_argument, where + "patches " + span_text(r.first, std::uint64_t(r.first) + r.count) +
                                                      " past the buffer's max_patches of " + std::to_string(pb.max_patches)};
    }
    if (r.count == 0) return r; // an empty upload or range draws nothing
    const PatchSpan span{r.first, r.first + r.count};
    if (!holds(pb, state, frame, span)) {
        return Error{ErrorCode::invalid_argument, where + "patches " + span_text(span.begin, span.end) +
                                                      " not uploaded for frame " + std::to_string(frame) + " (region " +
                                                      std::to_string(index) + " holds " + spans_text(state.uploaded) + ")"};
    }
    if (overlaps(state.staged, span) || overlaps(pb.uv_staged, span) || pb.cage_staged) {
        return Error{ErrorCode::invalid_argument, where + "patches " + span_text(span.begin, span.end) + " of frame " +
                                                      std::to_string(frame) + " are staged but not copied: call "
                                                      "record_upload(buffer, cmd, " + std::to_string(frame) +
                                                      ") outside rendering before the draw"};
    }
    return r;
}

UploadStats upload_stats(const PatchBuffer& pb) { return pb.stats; }

} // namespace gregfold::vulkan
