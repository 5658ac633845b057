#include "gregfold/vulkan/evaluator.h"

#include <algorithm>
#include <array>
#include <limits>
#include <string>
#include <vector>

#include "patch_buffer_impl.h"
#include "vk_functions.h"
#include "vk_util.h"

// SPIR-V embedded at build time (engine/vulkan/CMakeLists.txt, glslangValidator --vn).
#include "gregory_evaluate.comp.spv.h"

namespace gregfold::vulkan {
namespace {

// shaders/gregory_evaluate.comp's push constants, member n at byte 4n.
struct EvaluatePush {
    std::uint32_t patch_base = 0;
    std::uint32_t patch_count = 0;
    std::uint32_t level = 0;
    std::uint32_t flags = 0;
    std::uint32_t position_base = 0, position_stride = 0;
    std::uint32_t normal_base = 0, normal_stride = 0;
    std::uint32_t uv_base = 0, uv_stride = 0;
    std::uint32_t index_base = 0;
    std::uint32_t first_vertex = 0;
    std::uint32_t patch_y_base = 0;
    std::uint32_t patch_uv_base = 0;
};
static_assert(sizeof(EvaluatePush) == 14 * 4, "every member a uint, packed, as the shader declares them");

// The shader's GF_EVAL_* flags.
constexpr std::uint32_t kWritePositions = 1u, kWriteNormals = 2u, kWriteUvs = 4u, kWriteIndices = 8u;
constexpr std::uint32_t kLocalSize = 64; // local_size_x
constexpr std::uint32_t kBindings = 6;   // patches, positions, normals, uvs, indices, patch UVs
constexpr std::uint32_t kMaxEvaluatesPerFrame = 256;

} // namespace

struct Evaluator {
    Context ctx;
    detail::Functions fn;
    std::uint32_t max_level = 64;
    std::uint32_t frames_in_flight = 2;
    std::uint32_t evaluates_per_frame = 4;
    VkDeviceSize offset_alignment = 1;     // minStorageBufferOffsetAlignment
    VkDeviceSize max_range = 0;            // maxStorageBufferRange
    std::uint32_t max_groups_y = 65535;    // maxComputeWorkGroupCount[1]
    VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkPipeline pipeline = VK_NULL_HANDLE;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    std::vector<VkDescriptorSet> sets; // frames_in_flight x evaluates_per_frame, slot-major
    // Per frame slot: the frame whose calls it holds and how many sets they used.
    std::array<std::uint64_t, kMaxFramesInFlight> slot_frame{};
    std::array<std::uint32_t, kMaxFramesInFlight> slot_used{};
    // Bound for a stream the call does not write (a descriptor must be valid
    // even where the shader's flags skip it).
    VkBuffer dummy = VK_NULL_HANDLE;
    VkDeviceMemory dummy_memory = VK_NULL_HANDLE;
};

namespace {

// The patch buffer's layout (patch_buffer_impl.h): frame `frame`'s region
// of pb.draw, and the UV stream, 40 floats a patch with corners 0..3 first.
VkDeviceSize patch_offset(const PatchBuffer& pb, std::uint64_t frame, std::uint32_t patch) {
    return region_offset(pb, frame) + VkDeviceSize(patch) * kPatchBytes;
}

Status create_dummy(Evaluator& e) {
    const detail::Functions& fn = e.fn;
    VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    bi.size = 16;
    bi.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    GF_VK_TRY(fn.vkCreateBuffer(e.ctx.device, &bi, e.ctx.allocator, &e.dummy));
    VkMemoryRequirements req;
    fn.vkGetBufferMemoryRequirements(e.ctx.device, e.dummy, &req);
    const int type = detail::find_memory_type(fn, e.ctx.physical_device, req.memoryTypeBits, 0);
    if (type < 0) return Error{ErrorCode::unsupported, "create_evaluator: no memory type for a storage buffer"};
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    ai.allocationSize = req.size;
    ai.memoryTypeIndex = std::uint32_t(type);
    GF_VK_TRY(fn.vkAllocateMemory(e.ctx.device, &ai, e.ctx.allocator, &e.dummy_memory));
    GF_VK_TRY(fn.vkBindBufferMemory(e.ctx.device, e.dummy, e.dummy_memory, 0));
    return {};
}

Status create_pipeline(Evaluator& e, VkPipelineCache cache) {
    const detail::Functions& fn = e.fn;
    const VkDevice device = e.ctx.device;
    std::array<VkDescriptorSetLayoutBinding, kBindings> bindings{};
    for (std::uint32_t b = 0; b < kBindings; ++b) {
        bindings[b].binding = b;
        bindings[b].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        bindings[b].descriptorCount = 1;
        bindings[b].stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
    }
    VkDescriptorSetLayoutCreateInfo sl{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    sl.bindingCount = kBindings;
    sl.pBindings = bindings.data();
    GF_VK_TRY(fn.vkCreateDescriptorSetLayout(device, &sl, e.ctx.allocator, &e.set_layout));

    const VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(EvaluatePush)};
    VkPipelineLayoutCreateInfo pl{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    pl.setLayoutCount = 1;
    pl.pSetLayouts = &e.set_layout;
    pl.pushConstantRangeCount = 1;
    pl.pPushConstantRanges = &range;
    GF_VK_TRY(fn.vkCreatePipelineLayout(device, &pl, e.ctx.allocator, &e.layout));

    VkShaderModuleCreateInfo mi{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    mi.codeSize = sizeof(gf_spv_gregory_evaluate_comp);
    mi.pCode = gf_spv_gregory_evaluate_comp;
    VkShaderModule module = VK_NULL_HANDLE;
    GF_VK_TRY(fn.vkCreateShaderModule(device, &mi, e.ctx.allocator, &module));
    VkComputePipelineCreateInfo ci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    ci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    ci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    ci.stage.module = module;
    ci.stage.pName = "main";
    ci.layout = e.layout;
    const VkResult made = fn.vkCreateComputePipelines(device, cache, 1, &ci, e.ctx.allocator, &e.pipeline);
    fn.vkDestroyShaderModule(device, module, e.ctx.allocator);
    if (made != VK_SUCCESS) return detail::vk_error("vkCreateComputePipelines", made);
    return {};
}

Status create_sets(Evaluator& e) {
    const detail::Functions& fn = e.fn;
    const std::uint32_t count = e.frames_in_flight * e.evaluates_per_frame;
    const VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, count * kBindings};
    VkDescriptorPoolCreateInfo dp{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    dp.maxSets = count;
    dp.poolSizeCount = 1;
    dp.pPoolSizes = &size;
    GF_VK_TRY(fn.vkCreateDescriptorPool(e.ctx.device, &dp, e.ctx.allocator, &e.pool));
    const std::vector<VkDescriptorSetLayout> layouts(count, e.set_layout);
    e.sets.resize(count);
    VkDescriptorSetAllocateInfo da{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    da.descriptorPool = e.pool;
    da.descriptorSetCount = count;
    da.pSetLayouts = layouts.data();
    GF_VK_TRY(fn.vkAllocateDescriptorSets(e.ctx.device, &da, e.sets.data()));
    return {};
}

} // namespace

Result<Evaluator*> create_evaluator(const EvaluatorCreateInfo& info) {
    if (info.max_level < 1 || info.max_level > kMaxEvaluateLevel) {
        return Error{ErrorCode::invalid_argument, "create_evaluator: max_level " + std::to_string(info.max_level) +
                                                      " outside [1, " + std::to_string(kMaxEvaluateLevel) + "]"};
    }
    if (info.frames_in_flight < 1 || info.frames_in_flight > kMaxFramesInFlight) {
        return Error{ErrorCode::invalid_argument, "create_evaluator: frames_in_flight " +
                                                      std::to_string(info.frames_in_flight) + " outside [1, 8]"};
    }
    if (info.evaluates_per_frame < 1 || info.evaluates_per_frame > kMaxEvaluatesPerFrame) {
        return Error{ErrorCode::invalid_argument, "create_evaluator: evaluates_per_frame " +
                                                      std::to_string(info.evaluates_per_frame) + " outside [1, 256]"};
    }
    detail::Functions fn;
    GF_TRY(detail::load_functions(info.context, "create_evaluator", fn));
    auto* e = new Evaluator;
    e->ctx = info.context;
    e->fn = fn;
    e->max_level = info.max_level;
    e->frames_in_flight = info.frames_in_flight;
    e->evaluates_per_frame = info.evaluates_per_frame;
    e->slot_frame.fill(std::numeric_limits<std::uint64_t>::max());
    VkPhysicalDeviceProperties props;
    fn.vkGetPhysicalDeviceProperties(info.context.physical_device, &props);
    e->offset_alignment = std::max<VkDeviceSize>(4, props.limits.minStorageBufferOffsetAlignment);
    e->max_range = props.limits.maxStorageBufferRange;
    e->max_groups_y = props.limits.maxComputeWorkGroupCount[1];
    Status s = create_pipeline(*e, info.pipeline_cache);
    if (s) s = create_sets(*e);
    if (s) s = create_dummy(*e);
    if (!s) {
        destroy_evaluator(e);
        return s.error();
    }
    detail::set_object_name(fn, VK_OBJECT_TYPE_PIPELINE, e->pipeline, "evaluator pipeline");
    return e;
}

void destroy_evaluator(Evaluator* e) {
    if (!e) return;
    const VkDevice d = e->ctx.device;
    const VkAllocationCallbacks* a = e->ctx.allocator;
    const detail::Functions& fn = e->fn;
    if (e->pipeline) fn.vkDestroyPipeline(d, e->pipeline, a);
    if (e->pool) fn.vkDestroyDescriptorPool(d, e->pool, a);
    if (e->layout) fn.vkDestroyPipelineLayout(d, e->layout, a);
    if (e->set_layout) fn.vkDestroyDescriptorSetLayout(d, e->set_layout, a);
    if (e->dummy) fn.vkDestroyBuffer(d, e->dummy, a);
    if (e->dummy_memory) fn.vkFreeMemory(d, e->dummy_memory, a);
    delete e;
}

EvaluateOutputBytes evaluate_output_bytes(std::uint64_t patches, std::uint32_t level) {
    const std::uint64_t g = std::uint64_t(level) + 1;
    EvaluateOutputBytes out;
    out.vertices = patches * g * g;
    out.indices = patches * 6 * std::uint64_t(level) * level;
    out.position_bytes = out.vertices * 12;
    out.normal_bytes = out.vertices * 12;
    out.uv_bytes = out.vertices * 8;
    out.index_bytes = out.indices * 4;
    return out;
}

namespace {

// A stream checked and placed: the descriptor's range starts at the offset
// aligned down to minStorageBufferOffsetAlignment, and the shader starts
// `base` words in.
struct Placed {
    VkDescriptorBufferInfo info{VK_NULL_HANDLE, 0, 16};
    std::uint32_t base = 0;   // in 4-byte words
    std::uint32_t stride = 0; // in 4-byte words
    bool written = false;
};

Result<Placed> place(const Evaluator& e, const char* name, const EvaluateStream& s, std::uint64_t elements,
                     std::uint32_t element_bytes) {
    Placed p;
    p.info.buffer = e.dummy;
    if (s.buffer == VK_NULL_HANDLE) return p;
    const std::string what = std::string("record_evaluate: target.") + name;
    const std::uint32_t stride = s.stride == 0 ? element_bytes : s.stride;
    if (s.offset % 4 != 0 || stride % 4 != 0) {
        return Error{ErrorCode::invalid_argument, what + ": offset and stride must be multiples of 4 (got " +
                                                      std::to_string(s.offset) + ", " + std::to_string(stride) + ")"};
    }
    if (stride < element_bytes) {
        return Error{ErrorCode::invalid_argument, what + ": stride " + std::to_string(stride) + " below its element's " +
                                                      std::to_string(element_bytes) + " bytes"};
    }
    const std::uint64_t needed = elements == 0 ? 0 : (elements - 1) * stride + element_bytes;
    if (s.size < needed) {
        return Error{ErrorCode::invalid_argument, what + " holds " + std::to_string(s.size) + " bytes, needs " +
                                                      std::to_string(needed) + " (" + std::to_string(elements) +
                                                      " elements at stride " + std::to_string(stride) + ")"};
    }
    const VkDeviceSize aligned = s.offset - s.offset % e.offset_alignment;
    const VkDeviceSize range = std::max<VkDeviceSize>(4, s.offset - aligned + needed);
    if (range > e.max_range || (s.offset - aligned + needed) / 4 > std::numeric_limits<std::uint32_t>::max()) {
        return Error{ErrorCode::unsupported, what + ": " + std::to_string(range) +
                                                 " bytes exceed the device's maxStorageBufferRange of " +
                                                 std::to_string(e.max_range) + " (evaluate fewer patches per call)"};
    }
    p.info = {s.buffer, aligned, range};
    p.base = std::uint32_t((s.offset - aligned) / 4);
    p.stride = stride / 4;
    p.written = true;
    return p;
}

// Which of the evaluator's sets this call for `frame` may write.
Result<VkDescriptorSet> claim_set(Evaluator& e, std::uint64_t frame) {
    const std::uint32_t slot = std::uint32_t(frame % e.frames_in_flight);
    if (e.slot_frame[slot] != frame) {
        e.slot_frame[slot] = frame;
        e.slot_used[slot] = 0;
    }
    if (e.slot_used[slot] == e.evaluates_per_frame) {
        return Error{ErrorCode::invalid_argument, "record_evaluate: more than evaluates_per_frame (" +
                                                      std::to_string(e.evaluates_per_frame) + ") calls for frame " +
                                                      std::to_string(frame)};
    }
    return e.sets[std::size_t(slot) * e.evaluates_per_frame + e.slot_used[slot]++];
}

struct Call {
    std::uint32_t first = 0, count = 0;
    EvaluateOutputBytes sizes;
    std::array<Placed, kBindings> placed{};
};

Result<Call> check_call(const Evaluator& e, const PatchBuffer& pb, std::uint64_t frame, PatchRange range,
                        std::uint32_t level, const EvaluateTarget& t) {
    if (level < 1 || level > e.max_level) {
        return Error{ErrorCode::invalid_argument, "record_evaluate: level " + std::to_string(level) + " outside [1, " +
                                                      std::to_string(e.max_level) + "] (the evaluator's max_level)"};
    }
    Result<PatchRange> resolved = resolve_draw_range(pb, frame, range, "record_evaluate");
    if (!resolved) return resolved.error();
    if (!(pb.usage & VK_BUFFER_USAGE_STORAGE_BUFFER_BIT)) {
        return Error{ErrorCode::invalid_argument, "record_evaluate: the patch buffer's host buffer lacks "
                                                  "VK_BUFFER_USAGE_STORAGE_BUFFER_BIT (patch_buffer_usage())"};
    }
    Call c;
    c.first = resolved.value().first;
    c.count = resolved.value().count;
    if (!t.positions.buffer && !t.normals.buffer && !t.uvs.buffer && !t.indices.buffer) {
        return Error{ErrorCode::invalid_argument, "record_evaluate: the target names no stream to write"};
    }
    c.sizes = evaluate_output_bytes(c.count, level);
    if (std::uint64_t(t.first_vertex) + c.sizes.vertices > (std::uint64_t(1) << 32)) {
        return Error{ErrorCode::invalid_argument, "record_evaluate: first_vertex " + std::to_string(t.first_vertex) +
                                                      " + " + std::to_string(c.sizes.vertices) +
                                                      " vertices pass the largest uint32 index"};
    }
    const EvaluateStream region{pb.draw.buffer, patch_offset(pb, frame, c.first), VkDeviceSize(c.count) * kPatchBytes, 0};
    EvaluateStream corners; // read only where UVs are written
    if (t.uvs.buffer) {
        corners = {uv_buffer(pb), uv_offset(pb) + VkDeviceSize(c.first) * kUvBytesPerPatch,
                   VkDeviceSize(c.count) * kUvBytesPerPatch, 0};
    }
    Result<Placed> placed[] = {place(e, "patches", region, c.count, std::uint32_t(kPatchBytes)),
                               place(e, "positions", t.positions, c.sizes.vertices, 12),
                               place(e, "normals", t.normals, c.sizes.vertices, 12),
                               place(e, "uvs", t.uvs, c.sizes.vertices, 8),
                               place(e, "indices", {t.indices.buffer, t.indices.offset, t.indices.size, 4}, c.sizes.indices, 4),
                               place(e, "patch UVs", corners, c.count, std::uint32_t(kUvBytesPerPatch))};
    for (std::uint32_t b = 0; b < kBindings; ++b) {
        if (!placed[b]) return placed[b].error();
        c.placed[b] = placed[b].value();
    }
    return c;
}

} // namespace

Result<EvaluateStats> record_evaluate(Evaluator& e, VkCommandBuffer cmd, const PatchBuffer& pb, std::uint64_t frame,
                                      PatchRange range, std::uint32_t level, const EvaluateTarget& t) {
    Result<Call> checked = check_call(e, pb, frame, range, level, t);
    if (!checked) return checked.error();
    const Call& c = checked.value();
    EvaluateStats stats;
    stats.patches = c.count;
    stats.vertices = c.sizes.vertices;
    stats.indices = c.sizes.indices;
    if (c.count == 0) return stats;
    Result<VkDescriptorSet> set = claim_set(e, frame);
    if (!set) return set.error();

    const detail::Functions& fn = e.fn;
    std::array<VkWriteDescriptorSet, kBindings> writes{};
    for (std::uint32_t b = 0; b < kBindings; ++b) {
        writes[b] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        writes[b].dstSet = set.value();
        writes[b].dstBinding = b;
        writes[b].descriptorCount = 1;
        writes[b].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        writes[b].pBufferInfo = &c.placed[b].info;
    }
    fn.vkUpdateDescriptorSets(e.ctx.device, kBindings, writes.data(), 0, nullptr);

    EvaluatePush pc;
    pc.patch_base = c.placed[0].base;
    pc.patch_count = 0;
    pc.level = level;
    pc.flags = (c.placed[1].written ? kWritePositions : 0u) | (c.placed[2].written ? kWriteNormals : 0u) |
               (c.placed[3].written ? kWriteUvs : 0u) | (c.placed[4].written ? kWriteIndices : 0u);
    pc.position_base = c.placed[1].base;
    pc.position_stride = c.placed[1].stride;
    pc.normal_base = c.placed[2].base;
    pc.normal_stride = c.placed[2].stride;
    pc.uv_base = c.placed[3].base;
    pc.uv_stride = c.placed[3].stride;
    pc.index_base = c.placed[4].base;
    pc.first_vertex = t.first_vertex;
    pc.patch_uv_base = c.placed[5].base;

    fn.vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, e.pipeline);
    fn.vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, e.layout, 0, 1, &set.value(), 0, nullptr);
    const std::uint32_t g2 = (level + 1) * (level + 1);
    const std::uint32_t groups_x = (g2 + kLocalSize - 1) / kLocalSize;
    for (std::uint32_t first = 0; first < c.count; first += e.max_groups_y) {
        pc.patch_y_base = first;
        pc.patch_count = std::min(e.max_groups_y, c.count - first);
        fn.vkCmdPushConstants(cmd, e.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(pc), &pc);
        fn.vkCmdDispatch(cmd, groups_x, pc.patch_count, 1);
        ++stats.dispatches;
    }
    if (t.dst_stages != 0) {
        VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
        barrier.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
        barrier.dstAccessMask = t.dst_access;
        fn.vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, t.dst_stages, 0, 1, &barrier, 0, nullptr, 0,
                                nullptr);
    }
    return stats;
}

} // namespace gregfold::vulkan
