// The Vulkan entry points the layer calls, loaded through the host's
// vkGetInstanceProcAddr (Context::get_instance_proc_addr) into a table that
// each Renderer and PatchBuffer keeps its own copy of. The library is built
// with VK_NO_PROTOTYPES and links the Vulkan headers only, so it never
// calls the loader's global symbols: a host that loads Vulkan through volk,
// or through a loader of its own, gets its own entry points called.
//
// Members keep the vk prefix (fn.vkCreateBuffer(...)) so that a grep for a
// Vulkan call finds its uses. A call added to the layer is added to one of
// the lists below; without VK_NO_PROTOTYPES's global declarations, a call
// missing from them does not compile.
#pragma once

#include <cstdint>
#include <type_traits>

#include <vulkan/vulkan.h>

#include "gregfold/result.h"
#include "gregfold/vulkan/context.h"

// Instance-level: looked up with get_instance_proc_addr(instance, name).
#define GF_VK_INSTANCE_FUNCTIONS(X)                                                                        \
    X(vkGetPhysicalDeviceFeatures)                                                                         \
    X(vkGetPhysicalDeviceMemoryProperties)                                                                 \
    X(vkGetPhysicalDeviceProperties)                                                                       \
    X(vkGetPhysicalDeviceProperties2)

// Optional, instance-level (VK_EXT_debug_utils): null when the instance did
// not enable the extension, for which vkGetInstanceProcAddr returns NULL
// (Vulkan spec, vkGetInstanceProcAddr's table). Labels for RenderDoc and the
// like; see Features::debug_utils.
#define GF_VK_OPTIONAL_INSTANCE_FUNCTIONS(X)                                                               \
    X(vkCmdBeginDebugUtilsLabelEXT)                                                                        \
    X(vkCmdEndDebugUtilsLabelEXT)                                                                          \
    X(vkSetDebugUtilsObjectNameEXT)

// Device-level: looked up with get_device_proc_addr(device, name), which
// skips the loader's dispatch.
#define GF_VK_DEVICE_FUNCTIONS(X)                                                                          \
    X(vkAllocateDescriptorSets)                                                                            \
    X(vkAllocateMemory)                                                                                    \
    X(vkBindBufferMemory)                                                                                  \
    X(vkCmdBindDescriptorSets)                                                                             \
    X(vkCmdBindIndexBuffer)                                                                                \
    X(vkCmdBindPipeline)                                                                                   \
    X(vkCmdBindVertexBuffers)                                                                              \
    X(vkCmdCopyBuffer)                                                                                     \
    X(vkCmdDispatch)                                                                                       \
    X(vkCmdDraw)                                                                                           \
    X(vkCmdDrawIndexed)                                                                                    \
    X(vkCmdPipelineBarrier)                                                                                \
    X(vkCmdPushConstants)                                                                                  \
    X(vkCmdSetDepthBias)                                                                                   \
    X(vkCmdSetDepthBiasEnable)                                                                             \
    X(vkCmdSetScissor)                                                                                     \
    X(vkCmdSetViewport)                                                                                    \
    X(vkCreateBuffer)                                                                                      \
    X(vkCreateComputePipelines)                                                                            \
    X(vkCreateDescriptorPool)                                                                              \
    X(vkCreateDescriptorSetLayout)                                                                         \
    X(vkCreateGraphicsPipelines)                                                                           \
    X(vkCreatePipelineLayout)                                                                              \
    X(vkCreateShaderModule)                                                                                \
    X(vkDestroyBuffer)                                                                                     \
    X(vkDestroyDescriptorPool)                                                                             \
    X(vkDestroyDescriptorSetLayout)                                                                        \
    X(vkDestroyPipeline)                                                                                   \
    X(vkDestroyPipelineLayout)                                                                             \
    X(vkDestroyShaderModule)                                                                               \
    X(vkFreeMemory)                                                                                        \
    X(vkGetBufferMemoryRequirements)                                                                       \
    X(vkMapMemory)                                                                                         \
    X(vkUnmapMemory)                                                                                       \
    X(vkUpdateDescriptorSets)

namespace gregfold::vulkan::detail {

struct Functions {
#define GF_VK_DECLARE_MEMBER(name) PFN_##name name = nullptr;
    GF_VK_INSTANCE_FUNCTIONS(GF_VK_DECLARE_MEMBER)
    GF_VK_DEVICE_FUNCTIONS(GF_VK_DECLARE_MEMBER)
    GF_VK_OPTIONAL_INSTANCE_FUNCTIONS(GF_VK_DECLARE_MEMBER)
#undef GF_VK_DECLARE_MEMBER
    VkDevice device = VK_NULL_HANDLE; // the one the device-level entries were loaded from (for names)
};

// Fills `out` from the context's instance and device. An error, prefixed
// with `caller`, when get_instance_proc_addr, the instance, the physical
// device or the device is missing (invalid_argument), or when an entry
// point cannot be loaded (unsupported, naming the first missing one).
// The optional entries are left null where the instance does not give them.
Status load_functions(const Context& context, const char* caller, Functions& out);

// Whether the debug-utils entries were loaded (the instance enabled VK_EXT_debug_utils).
inline bool has_debug_utils(const Functions& fn) {
    return fn.vkCmdBeginDebugUtilsLabelEXT && fn.vkCmdEndDebugUtilsLabelEXT && fn.vkSetDebugUtilsObjectNameEXT;
}

// Names `handle` (of `type`) "gregfold <name>" for debuggers such as
// RenderDoc, when the debug-utils entries were loaded; otherwise nothing.
// A failed naming is ignored: names are a debugging aid, never a reason for
// creation to fail.
void set_object_name(const Functions& fn, VkObjectType type, std::uint64_t handle, const char* name);

template <class Handle>
void set_object_name(const Functions& fn, VkObjectType type, Handle handle, const char* name) {
    // Handles are pointers on 64-bit platforms, uint64_t on 32-bit ones.
    if constexpr (std::is_pointer_v<Handle>) {
        set_object_name(fn, type, std::uint64_t(reinterpret_cast<std::uintptr_t>(handle)), name);
    } else {
        set_object_name(fn, type, std::uint64_t(handle), name);
    }
}

} // namespace gregfold::vulkan::detail
