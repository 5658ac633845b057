#include "headless.h"

#include <cstdlib>
#include <cstring>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-function"
#endif
#include <stb/stb_image.h>
#include <stb/stb_image_write.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace gregfold::headless {
namespace {

Error vk_error(const char* call, VkResult r) {
    return Error{ErrorCode::graphics_api, std::string(call) + " failed (VkResult " + std::to_string(int(r)) + ")", int(r)};
}
#define HL_TRY(call)                                                                                       \
    do {                                                                                                   \
        const VkResult hl_r_ = (call);                                                                     \
        if (hl_r_ != VK_SUCCESS) return vk_error(#call, hl_r_);                                            \
    } while (0)

VKAPI_ATTR VkBool32 VKAPI_CALL on_validation(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                             VkDebugUtilsMessageTypeFlagsEXT, const VkDebugUtilsMessengerCallbackDataEXT* data,
                                             void* user) {
    if (severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
        auto* messages = static_cast<std::vector<std::string>*>(user);
        messages->push_back(data && data->pMessage ? data->pMessage : "(no message)");
    }
    return VK_FALSE;
}

bool has_layer(const char* name) {
    std::uint32_t n = 0;
    vkEnumerateInstanceLayerProperties(&n, nullptr);
    std::vector<VkLayerProperties> layers(n);
    vkEnumerateInstanceLayerProperties(&n, layers.data());
    for (const VkLayerProperties& l : layers) {
        if (std::strcmp(l.layerName, name) == 0) return true;
    }
    return false;
}

int memory_type(VkPhysicalDevice pd, std::uint32_t bits, VkMemoryPropertyFlags wanted) {
    VkPhysicalDeviceMemoryProperties props;
    vkGetPhysicalDeviceMemoryProperties(pd, &props);
    for (std::uint32_t i = 0; i < props.memoryTypeCount; ++i) {
        if ((bits & (1u << i)) && (props.memoryTypes[i].propertyFlags & wanted) == wanted) return int(i);
    }
    return -1;
}

} // namespace

Status create_image(const Device& d, std::uint32_t w, std::uint32_t h, VkFormat format, VkImageUsageFlags usage,
                    VkImageAspectFlags aspect, VkImage& image, VkDeviceMemory& memory, VkImageView& view) {
    VkImageCreateInfo ii{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    ii.imageType = VK_IMAGE_TYPE_2D;
    ii.format = format;
    ii.extent = {w, h, 1};
    ii.mipLevels = 1;
    ii.arrayLayers = 1;
    ii.samples = VK_SAMPLE_COUNT_1_BIT;
    ii.tiling = VK_IMAGE_TILING_OPTIMAL;
    ii.usage = usage;
    ii.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    HL_TRY(vkCreateImage(d.device, &ii, nullptr, &image));
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(d.device, image, &req);
    int type = memory_type(d.physical_device, req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    if (type < 0) type = memory_type(d.physical_device, req.memoryTypeBits, 0);
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    ai.allocationSize = req.size;
    ai.memoryTypeIndex = std::uint32_t(type);
    HL_TRY(vkAllocateMemory(d.device, &ai, nullptr, &memory));
    HL_TRY(vkBindImageMemory(d.device, image, memory, 0));
    VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vi.image = image;
    vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vi.format = format;
    vi.subresourceRange = {aspect, 0, 1, 0, 1};
    HL_TRY(vkCreateImageView(d.device, &vi, nullptr, &view));
    return {};
}

void image_barrier(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, VkImageLayout from, VkImageLayout to,
                   VkPipelineStageFlags src_stage, VkAccessFlags src_access, VkPipelineStageFlags dst_stage,
                   VkAccessFlags dst_access) {
    VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
    b.srcAccessMask = src_access;
    b.dstAccessMask = dst_access;
    b.oldLayout = from;
    b.newLayout = to;
    b.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = image;
    b.subresourceRange = {aspect, 0, 1, 0, 1};
    vkCmdPipelineBarrier(cmd, src_stage, dst_stage, 0, 0, nullptr, 0, nullptr, 1, &b);
}

Result<Device*> create_device(const DeviceOptions& options) {
    if (!std::getenv("XDG_RUNTIME_DIR")) setenv("XDG_RUNTIME_DIR", "/tmp", 0);
    auto* d = new Device;
    auto fail = [&](Error e) -> Result<Device*> {
        destroy_device(d);
        return e;
    };

    const char* kValidation = "VK_LAYER_KHRONOS_validation";
    d->validation = options.validation;
    if (options.validation && !has_layer(kValidation)) {
        return fail(Error{ErrorCode::unsupported, "VK_LAYER_KHRONOS_validation is not installed "
                                                  "(Debian: vulkan-validationlayers)"});
    }
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "gregfold-headless";
    app.apiVersion = VK_API_VERSION_1_3;
    std::vector<const char*> extensions, layers;
    VkDebugUtilsMessengerCreateInfoEXT mi{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    mi.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    mi.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                     VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    mi.pfnUserCallback = on_validation;
    mi.pUserData = &d->messages;
    const VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
    VkValidationFeaturesEXT vf{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
    vf.enabledValidationFeatureCount = 1;
    vf.pEnabledValidationFeatures = enables;
    vf.pNext = &mi;
    VkInstanceCreateInfo ci{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    ci.pApplicationInfo = &app;
    if (options.validation) {
        layers.push_back(kValidation);
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
        extensions.push_back(VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);
        ci.pNext = &vf;
    }
    ci.enabledLayerCount = std::uint32_t(layers.size());
    ci.ppEnabledLayerNames = layers.data();
    ci.enabledExtensionCount = std::uint32_t(extensions.size());
    ci.ppEnabledExtensionNames = extensions.data();
    if (VkResult r = vkCreateInstance(&ci, nullptr, &d->instance); r != VK_SUCCESS) {
        d->instance = VK_NULL_HANDLE;
        return fail(Error{ErrorCode::unsupported,
                          "no Vulkan driver could create an instance (VkResult " + std::to_string(int(r)) +
                              "); install a Vulkan driver, e.g. Debian's mesa-vulkan-drivers (lavapipe)",
                          int(r)});
    }
    if (options.validation) {
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(d->instance, "vkCreateDebugUtilsMessengerEXT"));
        if (!create || create(d->instance, &mi, nullptr, &d->messenger) != VK_SUCCESS) {
            return fail(Error{ErrorCode::unsupported, "vkCreateDebugUtilsMessengerEXT is unavailable"});
        }
    }

    std::uint32_t n = 0;
    vkEnumeratePhysicalDevices(d->instance, &n, nullptr);
    std::vector<VkPhysicalDevice> devices(n);
    vkEnumeratePhysicalDevices(d->instance, &n, devices.data());
    int best_score = -1;
    for (VkPhysicalDevice pd : devices) {
        VkPhysicalDeviceProperties props;
        vkGetPhysicalDeviceProperties(pd, &props);
        VkPhysicalDeviceFeatures f;
        vkGetPhysicalDeviceFeatures(pd, &f);
        if (props.apiVersion < VK_API_VERSION_1_3 || !f.tessellationShader) continue;
        std::uint32_t qn = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(pd, &qn, nullptr);
        std::vector<VkQueueFamilyProperties> qs(qn);
        vkGetPhysicalDeviceQueueFamilyProperties(pd, &qn, qs.data());
        for (std::uint32_t q = 0; q < qn; ++q) {
            if (!(qs[q].queueFlags & VK_QUEUE_GRAPHICS_BIT)) continue;
            const int score = props.deviceType == VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU     ? 3
                              : props.deviceType == VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU ? 2
                                                                                            : 1;
            if (score > best_score) {
                best_score = score;
                d->physical_device = pd;
                d->queue_family = q;
                d->name = props.deviceName;
                d->is_cpu = props.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU;
            }
            break;
        }
    }
    if (!d->physical_device) {
        return fail(Error{ErrorCode::unsupported, "no Vulkan 1.3 device with tessellation shaders and a graphics queue "
                                                  "(" + std::to_string(n) + " devices found); on Debian install "
                                                  "mesa-vulkan-drivers for lavapipe"});
    }

    VkPhysicalDeviceFeatures supported;
    vkGetPhysicalDeviceFeatures(d->physical_device, &supported);
    VkPhysicalDeviceFeatures enabled{};
    enabled.tessellationShader = VK_TRUE;
    enabled.fillModeNonSolid = supported.fillModeNonSolid;
    enabled.vertexPipelineStoresAndAtomics = supported.vertexPipelineStoresAndAtomics;
    d->features.fill_mode_non_solid = supported.fillModeNonSolid == VK_TRUE;
    d->features.vertex_pipeline_stores_and_atomics = supported.vertexPipelineStoresAndAtomics == VK_TRUE;
    VkPhysicalDeviceVulkan13Features v13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    v13.dynamicRendering = VK_TRUE;
    const float priority = 1.0f;
    VkDeviceQueueCreateInfo qi{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    qi.queueFamilyIndex = d->queue_family;
    qi.queueCount = 1;
    qi.pQueuePriorities = &priority;
    VkDeviceCreateInfo di{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    di.pNext = &v13;
    di.queueCreateInfoCount = 1;
    di.pQueueCreateInfos = &qi;
    di.pEnabledFeatures = &enabled;
    if (VkResult r = vkCreateDevice(d->physical_device, &di, nullptr, &d->device); r != VK_SUCCESS) {
        d->device = VK_NULL_HANDLE;
        return fail(vk_error("vkCreateDevice", r));
    }
    vkGetDeviceQueue(d->device, d->queue_family, 0, &d->queue);
    VkCommandPoolCreateInfo pi{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pi.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pi.queueFamilyIndex = d->queue_family;
    if (VkResult r = vkCreateCommandPool(d->device, &pi, nullptr, &d->command_pool); r != VK_SUCCESS) {
        return fail(vk_error("vkCreateCommandPool", r));
    }
    VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ai.commandPool = d->command_pool;
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = 1;
    if (VkResult r = vkAllocateCommandBuffers(d->device, &ai, &d->cmd); r != VK_SUCCESS) {
        return fail(vk_error("vkAllocateCommandBuffers", r));
    }
    VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    if (VkResult r = vkCreateFence(d->device, &fi, nullptr, &d->fence); r != VK_SUCCESS) {
        return fail(vk_error("vkCreateFence", r));
    }
    return d;
}

void destroy_device(Device* d) {
    if (!d) return;
    if (d->device) {
        vkDeviceWaitIdle(d->device);
        if (d->fence) vkDestroyFence(d->device, d->fence, nullptr);
        if (d->command_pool) vkDestroyCommandPool(d->device, d->command_pool, nullptr);
        vkDestroyDevice(d->device, nullptr);
    }
    if (d->messenger) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(d->instance, "vkDestroyDebugUtilsMessengerEXT"));
        if (destroy) destroy(d->instance, d->messenger, nullptr);
    }
    if (d->instance) vkDestroyInstance(d->instance, nullptr);
    delete d;
}

Result<Buffer> create_buffer(Device& d, VkDeviceSize size, VkBufferUsageFlags usage) {
    Buffer b;
    b.size = size;
    VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    bi.size = size;
    bi.usage = usage;
    HL_TRY(vkCreateBuffer(d.device, &bi, nullptr, &b.buffer));
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(d.device, b.buffer, &req);
    const int type = memory_type(d.physical_device, req.memoryTypeBits,
                                 VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
    if (type < 0) {
        destroy_buffer(d, b);
        return Error{ErrorCode::unsupported, "no host-visible coherent memory"};
    }
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    ai.allocationSize = req.size;
    ai.memoryTypeIndex = std::uint32_t(type);
    if (VkResult r = vkAllocateMemory(d.device, &ai, nullptr, &b.memory); r != VK_SUCCESS) {
        destroy_buffer(d, b);
        return vk_error("vkAllocateMemory", r);
    }
    HL_TRY(vkBindBufferMemory(d.device, b.buffer, b.memory, 0));
    HL_TRY(vkMapMemory(d.device, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped));
    return b;
}

void destroy_buffer(Device& d, Buffer& b) {
    if (b.mapped) vkUnmapMemory(d.device, b.memory);
    if (b.buffer) vkDestroyBuffer(d.device, b.buffer, nullptr);
    if (b.memory) vkFreeMemory(d.device, b.memory, nullptr);
    b = Buffer{};
}

Result<Target*> create_target(Device& d, std::uint32_t width, std::uint32_t height) {
    auto* t = new Target;
    t->width = width;
    t->height = height;
    auto fail = [&](Error e) -> Result<Target*> {
        destroy_target(d, t);
        return e;
    };
    if (Status s = create_image(d, width, height, t->color_format,
                              VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                              VK_IMAGE_ASPECT_COLOR_BIT, t->color, t->color_memory, t->color_view);
        !s) {
        return fail(s.error());
    }
    if (Status s = create_image(d, width, height, t->depth_format, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                              VK_IMAGE_ASPECT_DEPTH_BIT, t->depth, t->depth_memory, t->depth_view);
        !s) {
        return fail(s.error());
    }
    Result<Buffer> rb = create_buffer(d, VkDeviceSize(width) * height * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
    if (!rb) return fail(rb.error());
    t->readback = rb.value().buffer;
    t->readback_memory = rb.value().memory;
    t->pixels = static_cast<const std::uint8_t*>(rb.value().mapped);
    return t;
}

void destroy_target(Device& d, Target* t) {
    if (!t) return;
    vkDeviceWaitIdle(d.device);
    if (t->pixels) vkUnmapMemory(d.device, t->readback_memory);
    vkDestroyBuffer(d.device, t->readback, nullptr);
    vkFreeMemory(d.device, t->readback_memory, nullptr);
    vkDestroyImageView(d.device, t->color_view, nullptr);
    vkDestroyImageView(d.device, t->depth_view, nullptr);
    vkDestroyImage(d.device, t->color, nullptr);
    vkDestroyImage(d.device, t->depth, nullptr);
    vkFreeMemory(d.device, t->color_memory, nullptr);
    vkFreeMemory(d.device, t->depth_memory, nullptr);
    delete t;
}

Status submit_and_wait(Device& d, const std::function<void(VkCommandBuffer)>& record) {
    HL_TRY(vkResetCommandBuffer(d.cmd, 0));
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    HL_TRY(vkBeginCommandBuffer(d.cmd, &bi));
    record(d.cmd);
    HL_TRY(vkEndCommandBuffer(d.cmd));
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.commandBufferCount = 1;
    si.pCommandBuffers = &d.cmd;
    HL_TRY(vkQueueSubmit(d.queue, 1, &si, d.fence));
    HL_TRY(vkWaitForFences(d.device, 1, &d.fence, VK_TRUE, UINT64_MAX));
    HL_TRY(vkResetFences(d.device, 1, &d.fence));
    return {};
}

Status render(Device& d, Target& t, const glm::vec4& clear, const std::function<Status(VkCommandBuffer)>& draw) {
    Status drawn;
    Status submitted = submit_and_wait(d, [&](VkCommandBuffer cmd) {
        image_barrier(cmd, t.color, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                      VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT,
                      VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
                      VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_COLOR_ATTACHMENT_READ_BIT);
        image_barrier(cmd, t.depth, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                      VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                      VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT,
                      VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                      VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT,
                      VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
        VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        color.imageView = t.color_view;
        color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        color.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
        color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        color.clearValue.color = {{clear.r, clear.g, clear.b, clear.a}};
        VkRenderingAttachmentInfo depth{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        depth.imageView = t.depth_view;
        depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
        depth.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
        depth.storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
        depth.clearValue.depthStencil = {1.0f, 0};
        VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
        ri.renderArea = {{0, 0}, {t.width, t.height}};
        ri.layerCount = 1;
        ri.colorAttachmentCount = 1;
        ri.pColorAttachments = &color;
        ri.pDepthAttachment = &depth;
        vkCmdBeginRendering(cmd, &ri);
        drawn = draw(cmd);
        vkCmdEndRendering(cmd);
        // Storage writes of the frame (captured vertices) become visible to the host.
        VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
        mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
        mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
        vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_ALL_GRAPHICS_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0,
                             nullptr);
        image_barrier(cmd, t.color, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                      VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
                      VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
        VkBufferImageCopy region{};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {t.width, t.height, 1};
        vkCmdCopyImageToBuffer(cmd, t.color, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, t.readback, 1, &region);
        VkBufferMemoryBarrier bb{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER};
        bb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
        bb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
        bb.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
        bb.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
        bb.buffer = t.readback;
        bb.size = VK_WHOLE_SIZE;
        vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 0, nullptr, 1, &bb, 0,
                             nullptr);
    });
    if (!drawn) return drawn;
    return submitted;
}

Result<vulkan::Renderer*> create_renderer_for(const Device& device, const Target& target) {
    vulkan::RendererCreateInfo info;
    info.context = device.context();
    info.features = device.features;
    info.color_format = target.color_format;
    info.depth_format = target.depth_format;
    return vulkan::create_renderer(info);
}

glm::mat4 view_projection(const glm::vec3& eye, const glm::vec3& target, float fov_deg, float aspect, float near_plane,
                          float far_plane) {
    glm::mat4 proj = glm::perspective(glm::radians(fov_deg), aspect, near_plane, far_plane);
    proj[1][1] *= -1.0f; // Vulkan clip space: y down
    // glm's default perspective maps depth to [-1, 1]; Vulkan's is [0, 1].
    const glm::mat4 depth01(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0.5f, 0, 0, 0, 0.5f, 1);
    return depth01 * proj * glm::lookAt(eye, target, glm::vec3(0, 1, 0));
}

Image copy_pixels(const Target& t) {
    Image img;
    img.width = t.width;
    img.height = t.height;
    img.rgba.assign(t.pixels, t.pixels + std::size_t(t.width) * t.height * 4);
    return img;
}

Status write_png(const std::filesystem::path& path, const Image& img) {
    if (path.has_parent_path()) {
        std::error_code ec;
        std::filesystem::create_directories(path.parent_path(), ec);
    }
    if (!stbi_write_png(path.string().c_str(), int(img.width), int(img.height), 4, img.rgba.data(), int(img.width * 4))) {
        return Error{ErrorCode::io, path.string() + ": cannot write PNG"};
    }
    return {};
}

Result<Image> read_png(const std::filesystem::path& path) {
    int w = 0, h = 0, n = 0;
    stbi_uc* data = stbi_load(path.string().c_str(), &w, &h, &n, 4);
    if (!data) return Error{ErrorCode::io, path.string() + ": cannot read PNG (" + stbi_failure_reason() + ")"};
    Image img;
    img.width = std::uint32_t(w);
    img.height = std::uint32_t(h);
    img.rgba.assign(data, data + std::size_t(w) * h * 4);
    stbi_image_free(data);
    return img;
}

} // namespace gregfold::headless
