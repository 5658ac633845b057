// gregfold/vulkan/context.h: the host's Vulkan handles that Gregfold borrows.
//
// Gregfold's Vulkan layer owns no instance, device, queue, window or
// swapchain and keeps no global state: every object is created from a
// Context the host fills in, records into the host's command buffers, and is
// destroyed explicitly. Several renderers and patch buffers can live side by
// side on one device.
#pragma once

#include <cstdint>

#include <vulkan/vulkan.h>

namespace gregfold::vulkan {

struct Context {
    VkInstance instance = VK_NULL_HANDLE;
    VkPhysicalDevice physical_device = VK_NULL_HANDLE;
    // Created by the host with Vulkan 1.3 (or dynamicRendering), the
    // tessellationShader feature, and optionally fillModeNonSolid (wireframe)
    // and vertexPipelineStoresAndAtomics (capture); say which in Features.
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE; // the queue the host submits Gregfold's recordings on
    std::uint32_t queue_family = 0;
    const VkAllocationCallbacks* allocator = nullptr;
};

// Optional device features the host enabled; Gregfold cannot query a
// VkDevice's enabled features, so the host says.
struct Features {
    bool fill_mode_non_solid = false;              // wireframe views
    bool vertex_pipeline_stores_and_atomics = false; // capturing the tessellated vertices
};

} // namespace gregfold::vulkan
