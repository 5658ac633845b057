// gregfold/vulkan/patch_buffer.h: control cages on their way to the GPU.
//
// A PatchBuffer is one persistently mapped, host-visible, host-coherent
// buffer split into one region per frame in flight. upload() writes the
// frame's region only, so writing frame N+1 never waits for the GPU reading
// frame N: the host's usual per-frame fence (the one that guards its command
// buffer for that frame slot) is all the synchronisation needed.
#pragma once

#include <cstdint>
#include <span>

#include "gregfold/patch.h"
#include "gregfold/result.h"
#include "gregfold/vulkan/context.h"

namespace gregfold::vulkan {

struct PatchBufferCreateInfo {
    std::uint32_t max_patches = 0;     // capacity of each frame's region
    std::uint32_t frames_in_flight = 2; // 1..8
};

struct PatchBuffer; // opaque

Result<PatchBuffer*> create_patch_buffer(const Context& context, const PatchBufferCreateInfo& info);

// Waits for nothing; the host must have retired the GPU work using this
// buffer (e.g. vkDeviceWaitIdle at shutdown). Null is ignored.
void destroy_patch_buffer(const Context& context, PatchBuffer* buffer);

// Copies the patches (20 points each, canonical order, 240 bytes a patch)
// into the region of frame `frame % frames_in_flight` and makes it the one
// record_draw() draws for that frame. More patches than max_patches is an
// error, and nothing is written.
//
// Non-finite patches are skipped, not refused: a patch with a NaN or
// infinite coordinate still takes its place in the region, so every patch
// keeps its index as its id (the patch-id view, the capture's patch field),
// but its 240 bytes are written as 20 copies of the origin instead, and the
// renderer draws nothing of it: the tessellation control stage discards a
// patch whose 20 points are all one point (shaders/gregory.tesc), and its
// cage lines have zero length. No NaN or infinity ever reaches the GPU. The
// upload still succeeds; upload_stats() reports how many were skipped and
// the index of the first.
Status upload(PatchBuffer& buffer, std::uint64_t frame, std::span<const Patch> patches);

inline constexpr std::uint32_t kNoPatch = 0xFFFFFFFFu;

struct UploadStats {
    std::uint32_t patches = 0;          // in the latest upload, skipped ones included (the ids 0..patches-1)
    std::uint32_t non_finite_patches = 0; // of those, skipped for a NaN or infinite coordinate
    std::uint32_t first_non_finite_patch = kNoPatch; // the index of the first skipped, or kNoPatch
    std::uint64_t bytes_last_upload = 0; // bytes written by the latest upload
    std::uint64_t bytes_total = 0;       // since creation
    std::uint32_t frames_in_flight = 0;
    std::uint32_t max_patches = 0;
};
UploadStats upload_stats(const PatchBuffer& buffer);

} // namespace gregfold::vulkan
