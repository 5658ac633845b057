// gregfold/vulkan/patch_buffer.h: control cages on their way to the GPU.
//
// A PatchBuffer holds the control points of up to max_patches patches (240
// bytes each, 20 points in canonical order) in one region per frame in
// flight, or in a single region for a persistent buffer, plus one UV stream
// and the control cages' line indices. Many garments share one buffer: each
// takes a range of patch indices, uploads it with upload(buffer, frame,
// first_patch, patches) and is drawn with DrawSettings::patches.
//
// Frame slots. Frame number N picks region N % frames_in_flight
// (frame_region()); a persistent buffer has one region, which every frame
// picks. upload() for frame N writes region N % F only. A draw of frame N
// reads region N % F and, as the previous frame's positions (vertex binding
// 1, for motion vectors), region (N - 1) % F when frame N - 1 was uploaded
// there, so region N % F is read by the draws of frames N - F and
// N - F + 1. Before upload() for frame N the host's fence must therefore
// show frame N - F + 1 done. A host that waits for frame N - K before
// recording frame N (K frames in flight, one fence per frame slot) creates
// the buffer with frames_in_flight = K + 1; with frames_in_flight = K, only
// while no pipeline reads the previous positions. With frames_in_flight = 1
// the host waits for the previous frame before every upload. A
// device_local buffer's staging region N % F is guarded by the same fence
// (frame N - F's record_upload() copied from it); its device-local region
// is written by the GPU itself, ordered by record_upload()'s barriers.
//
// A persistent buffer's one region (and the UV stream of any buffer) is
// written while no submitted work reads it: upload once after creation (or
// after the host waited for every frame in flight), then draw it on every
// later frame without uploading again.
//
// Memory. By default the library allocates one host-visible, host-coherent
// buffer, mapped for its lifetime; upload() writes it and draws read it.
// With PatchMemory::device_local, draws read device-local memory and
// upload() writes a host-visible staging copy of the same layout; the host
// then calls record_upload() for the frame, outside rendering, before its
// draws. Either buffer can be the host's own (HostBuffer, e.g. a VMA
// allocation or a range of an engine's big buffer): patch_buffer_bytes()
// says how large, patch_buffer_usage() which usage flags it needs.
//
// Threading: upload(), upload_uvs() and record_upload() change the buffer's
// bookkeeping: one thread at a time per buffer, and not while another thread
// records a draw from it. record_draw() only reads it: several threads may
// draw one buffer at once. Different buffers are independent.
#pragma once

#include "gregfold/vulkan_export.h"

#include <cstdint>
#include <span>

#include <vulkan/vulkan.h>

#include "gregfold/patch.h"
#include "gregfold/patch_uv.h"
#include "gregfold/result.h"
#include "gregfold/vulkan/context.h"

namespace gregfold::vulkan {

inline constexpr std::uint32_t kAllPatches = 0xFFFFFFFFu;

// Which patches of a buffer a draw draws: `count` from index `first`, or
// with kAllPatches every one from `first` to the end of the last patch
// uploaded for the frame. Every patch in the range must have been uploaded
// for the frame drawn (an error otherwise, naming the frame and the range).
// Patch ids (the patch-id view, the capture's patch field, gl_PrimitiveID
// based) count from the range's first patch, so a garment uploaded as one
// range keeps its own patch indices as ids.
struct PatchRange {
    std::uint32_t first = 0;
    std::uint32_t count = kAllPatches;
};

enum class PatchMemory : std::uint32_t {
    host_visible = 0, // draws read mapped host-visible, host-coherent memory that upload() writes
    device_local = 1, // draws read device-local memory; upload() writes staging, record_upload() copies
};

// A range of a buffer the host owns and keeps alive until
// destroy_patch_buffer(). The library binds, maps and frees nothing of it.
struct HostBuffer {
    VkBuffer buffer = VK_NULL_HANDLE; // VK_NULL_HANDLE: the library allocates its own
    VkDeviceSize offset = 0;          // a multiple of 256 (every stream's start is 256-aligned)
    VkDeviceSize size = 0;            // at least patch_buffer_bytes(info)
    // The host's mapping of `offset`, in host-coherent memory: required for
    // the buffer draws read when memory is host_visible and for the staging
    // buffer; ignored for the device-local buffer.
    void* mapped = nullptr;
    // The usage flags the buffer was created with (Vulkan cannot be asked):
    // they must include patch_buffer_usage() for its role.
    VkBufferUsageFlags usage = 0;
};

struct PatchBufferCreateInfo {
    std::uint32_t max_patches = 0;      // capacity, in patches, of each region and of the UV stream
    std::uint32_t frames_in_flight = 2; // 1..8 regions; ignored when persistent
    bool persistent = false;            // one region, uploaded once and drawn on any frame
    PatchMemory memory = PatchMemory::host_visible;
    HostBuffer host_buffer{};  // the buffer draws read, when the host provides it
    HostBuffer host_staging{}; // device_local only: the staging buffer, when the host provides it
};

// Bytes the buffer draws read needs (and, for device_local, its staging
// buffer too): the regions, then the UV stream (160 bytes a patch), then the
// cage indices (224 bytes a patch), each rounded up to 256 bytes. 0 for an
// invalid info.
GREGFOLD_VULKAN_API VkDeviceSize patch_buffer_bytes(const PatchBufferCreateInfo& info);

// Usage flags a HostBuffer must have been created with. The buffer draws
// read: VERTEX_BUFFER | INDEX_BUFFER (the cage lines), with TRANSFER_DST
// for device_local; add STORAGE_BUFFER to evaluate it with the compute path
// (evaluator.h). The staging buffer: TRANSFER_SRC. The library's own
// buffer draws read has STORAGE_BUFFER too.
GREGFOLD_VULKAN_API VkBufferUsageFlags patch_buffer_usage(PatchMemory memory, bool staging = false);

struct PatchBuffer; // opaque

// Errors (invalid_argument): max_patches 0, frames_in_flight outside
// [1, 8], a HostBuffer too small, misaligned, unmapped where it must be
// mapped, or lacking a usage flag (each message names which).
[[nodiscard]] GREGFOLD_VULKAN_API Result<PatchBuffer*> create_patch_buffer(const Context& context, const PatchBufferCreateInfo& info);

// Waits for nothing; the host must have retired the GPU work using this
// buffer (e.g. vkDeviceWaitIdle at shutdown). Frees only what the library
// allocated; a HostBuffer stays the host's. Null is ignored.
GREGFOLD_VULKAN_API void destroy_patch_buffer(PatchBuffer* buffer);
// The earlier form; the context is not needed.
[[deprecated("use destroy_patch_buffer(buffer)")]] inline void destroy_patch_buffer(const Context&, PatchBuffer* buffer) {
    destroy_patch_buffer(buffer);
}

// The region frame number `frame` picks: frame % frames_in_flight, or 0 for
// a persistent buffer.
GREGFOLD_VULKAN_API std::uint32_t frame_region(const PatchBuffer& buffer, std::uint64_t frame);

// Copies the patches into indices first_patch.. of frame `frame`'s region
// (the staging copy of it for device_local) and marks them uploaded for that
// frame. The region's earlier uploads for the same frame number stay (so
// several garments fill one frame); an upload for a newer frame number
// forgets the region's older uploads. A persistent buffer ignores `frame`
// and keeps every upload. A range past max_patches is an error, and nothing
// is written.
//
// Non-finite patches are skipped, not refused: a patch with a NaN or
// infinite coordinate still takes its place in the region, so every patch
// keeps its index (and id), but its 240 bytes are written as 20 copies of
// the origin instead, and the renderer draws nothing of it: the tessellation
// control stage discards a patch whose 20 points are all one point
// (shaders/gregory.tesc), and its cage lines have zero length. No NaN or
// infinity ever reaches the GPU. The upload still succeeds; upload_stats()
// reports how many were skipped and the first one's index in `patches`.
[[nodiscard]] GREGFOLD_VULKAN_API Status upload(PatchBuffer& buffer, std::uint64_t frame, std::uint32_t first_patch,
                            std::span<const Patch> patches);
// The whole-garment form: first_patch 0.
[[nodiscard]] GREGFOLD_VULKAN_API Status upload(PatchBuffer& buffer, std::uint64_t frame, std::span<const Patch> patches);

// The garment UVs (gregfold/patch_uv.h) of patches first_patch.., into the
// UV stream shared by every frame (vertex binding 2: 20 vec2 a patch, one
// per control point; entries 0..3 hold corners[0..3], the rest are zero).
// Patches never given UVs read zeros. Written while no submitted work reads
// the buffer (see above). A range past max_patches is an error, and nothing
// is written.
[[nodiscard]] GREGFOLD_VULKAN_API Status upload_uvs(PatchBuffer& buffer, std::uint32_t first_patch, std::span<const PatchUv> uvs);

// Device-local buffers: records into `cmd`, outside any rendering, the copy
// of what upload() and upload_uvs() staged since the last record_upload() of
// the same region (the cage indices and the zeroed UV stream on the first
// call), between two barriers: one after the vertex-input, index and
// compute reads of earlier submissions, one making the copy visible to the
// vertex input (and to compute shaders) of later commands. record_draw() of
// a frame with staged patches not yet recorded is an error. A host-visible
// buffer needs no copy: this records nothing and succeeds.
[[nodiscard]] GREGFOLD_VULKAN_API Status record_upload(PatchBuffer& buffer, VkCommandBuffer cmd, std::uint64_t frame);

inline constexpr std::uint32_t kNoPatch = 0xFFFFFFFFu;

struct UploadStats {
    std::uint32_t first_patch = 0;         // the latest upload's first index in the buffer
    std::uint32_t patches = 0;             // in the latest upload, skipped ones included
    std::uint32_t non_finite_patches = 0;  // of those, skipped for a NaN or infinite coordinate
    std::uint32_t first_non_finite_patch = kNoPatch; // the first skipped one's index in that upload, or kNoPatch
    std::uint64_t bytes_last_upload = 0;   // bytes upload() wrote last time
    std::uint64_t bytes_total = 0;         // bytes upload() and upload_uvs() wrote since creation
    std::uint64_t bytes_copied_total = 0;  // device_local: bytes record_upload() copied since creation
    std::uint32_t frames_in_flight = 0;    // regions: 1 for a persistent buffer
    std::uint32_t max_patches = 0;
};
GREGFOLD_VULKAN_API UploadStats upload_stats(const PatchBuffer& buffer);

} // namespace gregfold::vulkan
