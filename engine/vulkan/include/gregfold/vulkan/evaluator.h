// gregfold/vulkan/evaluator.h: the compute path. Gregory patches tessellated
// by a compute shader into the host's own buffers, as an indexed triangle
// mesh (positions, normals, UVs, indices), for devices without tessellation
// shaders, for engines whose pipelines cannot take them (mesh-only material
// systems, ray-tracing BLAS builds, physics), or to tessellate once and draw
// a static garment many times.
//
// What it writes, at level L (an integer in [1, max_level]): for local patch
// r (0 for the range's first) and grid point (i, j), 0 <= i, j <= L, with
// g = L + 1,
//   vertex  r g^2 + j g + i   at (u, v) = (i / L, j / L),
// the same points, evaluated with the same basis and normal rule, as the
// tessellation path's equal spacing at level L (shaders/gregory_evaluate.comp
// and gregory.tese share gregfold/gpu/gregory_basis.h); and for each grid
// square (i, j), i, j < L, six indices at 6 (r L^2 + j L + i):
//   a, a+1, a+g+1,   a, a+g+1, a+g      with a = first_vertex + r g^2 + j g + i,
// a triangle list wound counter-clockwise in (u, v): with
// VK_FRONT_FACE_COUNTER_CLOCKWISE and a view-projection into Vulkan clip
// space (y down) the front face is the side du x dv points to, as on the
// tessellation path (renderer.h). A patch that upload() collapsed for a
// non-finite point (patch_buffer.h) comes out as (L+1)^2 vertices at the
// origin with zero normals: zero-area triangles that draw nothing.
//
// Positions are in the cage's space (the patch buffer's coordinates: a
// draw's model matrix is the host's to apply when it draws the mesh),
// normals unit (zero where the patch is degenerate). UVs as the TES gives
// them (gregfold/gpu/interface.glsl): the garment's (TEXCOORD_0), bilinear
// in the patch's corner UVs of the patch buffer's UV stream (upload_uvs(),
// gregfold/patch_uv.h's uv_at), or the patch's own (u, v) where its four
// corner UVs are all zero, as for a patch never given UVs.
//
// Recording: record_evaluate() records, outside any rendering (no render
// pass or vkCmdBeginRendering open), into a command buffer the host has
// begun on a queue with compute: a compute pipeline bind, one descriptor set,
// push constants and one dispatch per 65535 patches (the least
// maxComputeWorkGroupCount[1]; the device's own limit is used); then (unless the target
// says not to) a memory barrier from those compute-shader writes to the
// stages and accesses the target names (by default vertex input: vertex
// attribute and index reads), so the host may draw the mesh next in the same
// command buffer, or in a later submission to the same queue. A host that
// reads the output on the CPU names VK_PIPELINE_STAGE_HOST_BIT with
// VK_ACCESS_HOST_READ_BIT and waits for the submission's fence. What the host
// did with the target memory before (a previous frame's draw reading it) is
// the host's to order: a target per frame slot, guarded by that slot's fence,
// needs nothing more. It leaves bound its compute pipeline, descriptor set 0
// and push constants at the compute bind point; the graphics bind point is
// untouched.
//
// Descriptors: the patch buffer's frame region (a storage buffer: the patch
// buffer is created with STORAGE_BUFFER usage) and the target's streams are
// written, at each call, into one of the evaluator's own descriptor sets,
// from a pool it owns with frames_in_flight x evaluates_per_frame sets: a
// set is rewritten only by a later call for the same frame slot, when the
// host's fence for that slot says the GPU is done with it. Push descriptors
// (VK_KHR_push_descriptor) would need no pool and no per-call state, but
// the host would have to enable an extension for it; buffer device addresses
// would need a device feature. Sets work on every Vulkan device.
//
// Threading: record_evaluate() claims the next set of its frame slot, so one
// evaluator is used by one thread at a time (hence `Evaluator&`); evaluators
// are independent, so each recording thread may own one. Several may read
// one PatchBuffer at once.
#pragma once

#include "gregfold/vulkan_export.h"

#include <cstdint>

#include <vulkan/vulkan.h>

#include "gregfold/result.h"
#include "gregfold/vulkan/context.h"
#include "gregfold/vulkan/patch_buffer.h"

namespace gregfold::vulkan {

inline constexpr std::uint32_t kMaxEvaluateLevel = 1024;

struct EvaluatorCreateInfo {
    Context context;
    std::uint32_t max_level = 64;           // highest level record_evaluate accepts, in [1, 1024]
    std::uint32_t frames_in_flight = 2;     // 1..8: the host's frame slots (frame % frames_in_flight)
    std::uint32_t evaluates_per_frame = 4;  // record_evaluate calls per frame, at most; 1..256
    VkPipelineCache pipeline_cache = VK_NULL_HANDLE;
};

struct Evaluator; // opaque

[[nodiscard]] GREGFOLD_VULKAN_API Result<Evaluator*> create_evaluator(const EvaluatorCreateInfo& info);
// Null is ignored; the GPU must be done with every command buffer it recorded into.
GREGFOLD_VULKAN_API void destroy_evaluator(Evaluator* evaluator);

// Sizes of what record_evaluate writes for `patches` patches at `level`,
// tightly packed (the default strides).
struct EvaluateOutputBytes {
    std::uint64_t vertices = 0;       // patches (level + 1)^2
    std::uint64_t indices = 0;        // patches 6 level^2
    std::uint64_t position_bytes = 0; // 12 a vertex (vec3)
    std::uint64_t normal_bytes = 0;   // 12 a vertex (vec3)
    std::uint64_t uv_bytes = 0;       // 8 a vertex (vec2)
    std::uint64_t index_bytes = 0;    // 4 an index (uint32)
};
GREGFOLD_VULKAN_API EvaluateOutputBytes evaluate_output_bytes(std::uint64_t patches, std::uint32_t level);

// One output stream: a range of the host's buffer, created with
// VK_BUFFER_USAGE_STORAGE_BUFFER_BIT (and whatever it is used for next, e.g.
// VERTEX_BUFFER or INDEX_BUFFER). buffer VK_NULL_HANDLE: not written.
struct EvaluateStream {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceSize offset = 0; // a multiple of 4; any alignment otherwise
    VkDeviceSize size = 0;   // bytes available from offset
    // Bytes from one vertex's element to the next (a multiple of 4, at least
    // the element's size); 0: tightly packed. So a host's interleaved vertex
    // (e.g. position at 0 and normal at 12 of a 24-byte vertex) is written
    // in place: both streams name one buffer, offsets 0 and 12, stride 24.
    // Ignored for indices (always 4).
    std::uint32_t stride = 0;
};

struct EvaluateTarget {
    EvaluateStream positions; // vec3 (3 floats)
    EvaluateStream normals;   // unit vec3 (3 floats)
    EvaluateStream uvs;       // vec2 (2 floats)
    EvaluateStream indices;   // uint32 triangle list
    // Added to every index: where vertex 0 of this call sits in the host's
    // vertex buffer (several garments in one buffer; or use vertexOffset).
    std::uint32_t first_vertex = 0;
    // The barrier recorded after the dispatch, from its compute-shader
    // writes to these (dst_stages 0: none, the host records its own).
    VkPipelineStageFlags dst_stages = VK_PIPELINE_STAGE_VERTEX_INPUT_BIT;
    VkAccessFlags dst_access = VK_ACCESS_VERTEX_ATTRIBUTE_READ_BIT | VK_ACCESS_INDEX_READ_BIT;
};

struct EvaluateStats {
    std::uint32_t patches = 0;
    std::uint32_t dispatches = 0;
    std::uint64_t vertices = 0;
    std::uint64_t indices = 0;
};

// Records the tessellation of the patches `range` of those uploaded for
// `frame` (upload(); range.count kAllPatches: to the last) at `level` into
// `target`. Errors (invalid_argument, naming the problem; nothing is
// recorded): level outside [1, max_level]; the range errors record_draw()
// gives (nothing uploaded for the frame, a range past the uploaded patches,
// a device-local buffer's patches not yet copied by record_upload()); a
// host buffer for the patches without STORAGE_BUFFER usage; a stream whose
// offset or stride is not a multiple of 4, whose stride is below its
// element, or whose size is below what the range needs (the message gives
// both); a target with no stream; indices past 2^32 - 1; more than
// evaluates_per_frame calls for one frame. A stream past the device's
// maxStorageBufferRange is unsupported (evaluate fewer patches per call).
[[nodiscard]] GREGFOLD_VULKAN_API Result<EvaluateStats> record_evaluate(Evaluator& evaluator, VkCommandBuffer cmd,
                                                    const PatchBuffer& patches, std::uint64_t frame, PatchRange range,
                                                    std::uint32_t level, const EvaluateTarget& target);

} // namespace gregfold::vulkan
