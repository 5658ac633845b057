// gregfold/vulkan/context.h: the host's Vulkan handles that Gregfold borrows.
//
// Gregfold's Vulkan layer owns no instance, device, queue, window or
// swapchain and keeps no global state: every object is created from a
// Context the host fills in, records into the host's command buffers, and is
// destroyed explicitly. Several renderers and patch buffers can live side by
// side on one device.
//
// Function loading: the library calls no global vk* symbol and does not link
// the Vulkan loader. Each Renderer and PatchBuffer loads the entry points it
// uses, when it is created, through the host's get_instance_proc_addr (and
// get_device_proc_addr for device-level ones), and keeps its own table. A
// host linking the loader passes vkGetInstanceProcAddr; one using volk passes
// volk's vkGetInstanceProcAddr (set by volkInitialize()).
#pragma once

#include <vulkan/vulkan.h>

namespace gregfold::vulkan {

struct Context {
    VkInstance instance = VK_NULL_HANDLE;
    VkPhysicalDevice physical_device = VK_NULL_HANDLE;
    // Created by the host with Vulkan 1.3 (or dynamicRendering), the
    // tessellationShader feature, and optionally fillModeNonSolid (wireframe)
    // and vertexPipelineStoresAndAtomics (capture); say which in Features.
    VkDevice device = VK_NULL_HANDLE;
    // Required: creating a renderer or patch buffer without it is an
    // invalid_argument error. Instance-level entry points are loaded with it
    // from `instance`.
    PFN_vkGetInstanceProcAddr get_instance_proc_addr = nullptr;
    // Optional: device-level entry points are loaded with it from `device`;
    // when null, it is itself loaded through get_instance_proc_addr. An entry
    // point either cannot give is an unsupported error naming it.
    PFN_vkGetDeviceProcAddr get_device_proc_addr = nullptr;
    const VkAllocationCallbacks* allocator = nullptr;
};

// Optional device features the host enabled; Gregfold cannot query a
// VkDevice's enabled features, so the host says.
struct Features {
    bool fill_mode_non_solid = false;              // wireframe views
    bool vertex_pipeline_stores_and_atomics = false; // capturing the tessellated vertices
};

} // namespace gregfold::vulkan
