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

#include <vulkan/vulkan.h>

#include "gregfold/result.h"
#include "gregfold/vulkan/context.h"

// Instance-level: looked up with get_instance_proc_addr(instance, name).
#define GF_VK_INSTANCE_FUNCTIONS(X)                                                                        \
    X(vkGetPhysicalDeviceFeatures)                                                                         \
    X(vkGetPhysicalDeviceMemoryProperties)                                                                 \
    X(vkGetPhysicalDeviceProperties)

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
    X(vkCmdDraw)                                                                                           \
    X(vkCmdDrawIndexed)                                                                                    \
    X(vkCmdPushConstants)                                                                                  \
    X(vkCmdSetScissor)                                                                                     \
    X(vkCmdSetViewport)                                                                                    \
    X(vkCreateBuffer)                                                                                      \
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
#undef GF_VK_DECLARE_MEMBER
};

// Fills `out` from the context's instance and device. An error, prefixed
// with `caller`, when get_instance_proc_addr, the instance, the physical
// device or the device is missing (invalid_argument), or when an entry
// point cannot be loaded (unsupported, naming the first missing one).
Status load_functions(const Context& context, const char* caller, Functions& out);

} // namespace gregfold::vulkan::detail
