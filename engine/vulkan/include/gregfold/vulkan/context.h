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
//
// Threading and ownership (the whole layer: renderer.h, patch_buffer.h,
// evaluator.h and this file)
// - No global state: objects made from different Contexts, or different
//   objects from one Context, never share anything but the host's handles.
// - Ownership: the host owns the instance, device, queues, command buffers,
//   render passes, pipeline caches, the allocator and any buffer it hands in
//   (HostBuffer, the capture buffer); the library never destroys or frees
//   them. The library owns what a create_* function returns and everything
//   inside it, until the matching destroy_* (create_renderer /
//   destroy_renderer, create_patch_buffer / destroy_patch_buffer,
//   create_evaluator / destroy_evaluator): each
//   takes only the object, frees what the object made with the Context it
//   was created from (so the Context's device and allocator must outlive
//   it), and ignores null. A failed create_* leaves nothing behind.
// - Before destroy_*: the GPU must be done with every submission that uses
//   the object (its pipelines, buffers or memory), e.g. the host's fence for
//   each frame in flight, or vkDeviceWaitIdle at shutdown. destroy_* waits
//   for nothing and must not run while another thread uses the object.
// - Create and destroy may run on any thread, concurrently for different
//   objects (Vulkan's own rule: vkCreate* and vkDestroy* of different
//   objects need no external synchronisation), given that the host's
//   allocation callbacks are thread-safe and no pipeline cache it shares
//   between them was created externally synchronised.
// - record_draw() takes a const Renderer and a const PatchBuffer and only
//   reads them: any number of threads may record draws with one renderer
//   and one buffer at once, each into its own command buffer (a command
//   buffer is Vulkan's externally synchronised object: one thread at a time
//   records into it, as always).
// - What changes an object (upload(), upload_uvs(), record_upload() on a
//   patch buffer; set_capture_buffer() on a renderer; record_evaluate() on
//   an evaluator, which takes it non-const for that reason) is one thread at
//   a time per object, and not while another thread records from it.
//   Each function's comment says what the GPU must be done with first (for
//   upload(): the frame slot's fence, patch_buffer.h).
// - Nothing here submits, waits or touches a queue: the host records the
//   library's commands into its command buffers and submits them its way.
// - Results: every fallible function returns a [[nodiscard]] Result or
//   Status (gregfold/result.h); Result::value() on an error stops the
//   program with the error's message (it never throws), so check first.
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
    // The host enabled VK_EXT_debug_utils on the instance: record_draw()
    // wraps its commands in a "gregfold" label (vkCmdBeginDebugUtilsLabelEXT
    // / End) for RenderDoc and the like; create_renderer is an unsupported
    // error when the instance gives no debug-utils entry points. Objects are
    // named ("gregfold ...", vkSetDebugUtilsObjectNameEXT) at creation
    // whenever the instance gives those entry points, with or without this.
    bool debug_utils = false;
};

} // namespace gregfold::vulkan
