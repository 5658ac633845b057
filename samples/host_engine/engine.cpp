// The engine's own Vulkan (see engine.h): nothing here calls Gregfold.
#include "engine.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>


namespace engine {

void check(VkResult result, const char* what) {
    if (result != VK_SUCCESS) throw VulkanError(std::string(what) + " failed (VkResult " + std::to_string(int(result)) + ")");
}

namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT, VkDebugUtilsMessageTypeFlagsEXT,
                                          const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    ++static_cast<Gpu*>(user)->validation_messages;
    std::fprintf(stderr, "validation: %s\n", data->pMessage);
    return VK_FALSE;
}

VkDebugUtilsMessengerCreateInfoEXT messenger_info(Gpu& gpu) {
    VkDebugUtilsMessengerCreateInfoEXT mi{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    mi.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    mi.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                     VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    mi.pfnUserCallback = on_message;
    mi.pUserData = &gpu;
    return mi;
}

void create_instance(Gpu& gpu, bool validate) {
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "host_engine";
    app.apiVersion = VK_API_VERSION_1_3;
    const VkDebugUtilsMessengerCreateInfoEXT mi = messenger_info(gpu);
    const VkValidationFeatureEnableEXT sync = VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT;
    VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT, &mi, 1, &sync};
    const char* extensions[] = {VK_EXT_DEBUG_UTILS_EXTENSION_NAME, VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME};
    VkInstanceCreateInfo ci{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    ci.pApplicationInfo = &app;
    if (validate) {
        ci.pNext = &features;
        ci.enabledLayerCount = 1;
        ci.ppEnabledLayerNames = &kValidationLayer;
        ci.enabledExtensionCount = 2;
        ci.ppEnabledExtensionNames = extensions;
    }
    check(vkCreateInstance(&ci, nullptr, &gpu.instance), "vkCreateInstance (is a Vulkan driver installed?)");
    if (!validate) return;
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(gpu.instance, "vkCreateDebugUtilsMessengerEXT"));
    check(create(gpu.instance, &mi, nullptr, &gpu.messenger), "vkCreateDebugUtilsMessengerEXT");
}

// The first Vulkan 1.3 device with tessellation shaders and a graphics queue.
void pick_device(Gpu& gpu) {
    std::uint32_t n = 0;
    vkEnumeratePhysicalDevices(gpu.instance, &n, nullptr);
    std::vector<VkPhysicalDevice> devices(n);
    vkEnumeratePhysicalDevices(gpu.instance, &n, devices.data());
    for (VkPhysicalDevice pd : devices) {
        VkPhysicalDeviceProperties props;
        VkPhysicalDeviceFeatures features;
        vkGetPhysicalDeviceProperties(pd, &props);
        vkGetPhysicalDeviceFeatures(pd, &features);
        if (props.apiVersion < VK_API_VERSION_1_3 || !features.tessellationShader) continue;
        std::uint32_t qn = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(pd, &qn, nullptr);
        std::vector<VkQueueFamilyProperties> families(qn);
        vkGetPhysicalDeviceQueueFamilyProperties(pd, &qn, families.data());
        for (std::uint32_t q = 0; q < qn; ++q) {
            if (!(families[q].queueFlags & VK_QUEUE_GRAPHICS_BIT)) continue;
            gpu.physical = pd;
            gpu.queue_family = q;
            vkGetPhysicalDeviceMemoryProperties(pd, &gpu.memory);
            return;
        }
    }
    throw VulkanError("no Vulkan 1.3 device with tessellation shaders");
}

void create_device(Gpu& gpu) {
    const float priority = 1.0f;
    VkDeviceQueueCreateInfo qi{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    qi.queueFamilyIndex = gpu.queue_family;
    qi.queueCount = 1;
    qi.pQueuePriorities = &priority;
    VkPhysicalDeviceVulkan13Features v13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    v13.dynamicRendering = VK_TRUE;
    v13.synchronization2 = VK_TRUE;
    VkPhysicalDeviceFeatures features{};
    features.tessellationShader = VK_TRUE;
    VkDeviceCreateInfo di{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &v13};
    di.queueCreateInfoCount = 1;
    di.pQueueCreateInfos = &qi;
    di.pEnabledFeatures = &features;
    check(vkCreateDevice(gpu.physical, &di, nullptr, &gpu.device), "vkCreateDevice");
    vkGetDeviceQueue(gpu.device, gpu.queue_family, 0, &gpu.queue);
    VkCommandPoolCreateInfo pi{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pi.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pi.queueFamilyIndex = gpu.queue_family;
    check(vkCreateCommandPool(gpu.device, &pi, nullptr, &gpu.pool), "vkCreateCommandPool");
}

std::uint32_t memory_type(const Gpu& gpu, std::uint32_t bits, VkMemoryPropertyFlags wanted) {
    for (std::uint32_t i = 0; i < gpu.memory.memoryTypeCount; ++i) {
        if ((bits & (1u << i)) && (gpu.memory.memoryTypes[i].propertyFlags & wanted) == wanted) return i;
    }
    throw VulkanError("no suitable memory type");
}

VkDeviceMemory allocate(const Gpu& gpu, const VkMemoryRequirements& req, VkMemoryPropertyFlags wanted) {
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    ai.allocationSize = req.size;
    ai.memoryTypeIndex = memory_type(gpu, req.memoryTypeBits, wanted);
    VkDeviceMemory memory = VK_NULL_HANDLE;
    check(vkAllocateMemory(gpu.device, &ai, nullptr, &memory), "vkAllocateMemory");
    return memory;
}

} // namespace

void create_gpu(Gpu& gpu, bool validate) {
    create_instance(gpu, validate);
    pick_device(gpu);
    create_device(gpu);
}

void destroy_gpu(Gpu& gpu) {
    if (gpu.pool) vkDestroyCommandPool(gpu.device, gpu.pool, nullptr);
    if (gpu.device) vkDestroyDevice(gpu.device, nullptr);
    if (gpu.messenger) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(gpu.instance, "vkDestroyDebugUtilsMessengerEXT"));
        destroy(gpu.instance, gpu.messenger, nullptr);
    }
    if (gpu.instance) vkDestroyInstance(gpu.instance, nullptr);
    const int messages = gpu.validation_messages;
    gpu = Gpu{};
    gpu.validation_messages = messages;
}

Image create_image(const Gpu& gpu, VkFormat format, VkExtent2D size, VkImageUsageFlags usage, VkImageAspectFlags aspect,
                   std::uint32_t mip_levels) {
    Image img;
    img.format = format;
    VkImageCreateInfo ii{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    ii.imageType = VK_IMAGE_TYPE_2D;
    ii.format = format;
    ii.extent = {size.width, size.height, 1};
    ii.mipLevels = mip_levels;
    ii.arrayLayers = 1;
    ii.samples = VK_SAMPLE_COUNT_1_BIT;
    ii.usage = usage;
    check(vkCreateImage(gpu.device, &ii, nullptr, &img.image), "vkCreateImage");
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(gpu.device, img.image, &req);
    img.memory = allocate(gpu, req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    check(vkBindImageMemory(gpu.device, img.image, img.memory, 0), "vkBindImageMemory");
    VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vi.image = img.image;
    vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vi.format = format;
    vi.subresourceRange = {aspect, 0, mip_levels, 0, 1};
    check(vkCreateImageView(gpu.device, &vi, nullptr, &img.view), "vkCreateImageView");
    return img;
}

void destroy_image(const Gpu& gpu, Image& img) {
    vkDestroyImageView(gpu.device, img.view, nullptr);
    vkDestroyImage(gpu.device, img.image, nullptr);
    vkFreeMemory(gpu.device, img.memory, nullptr);
    img = Image{};
}

Buffer create_buffer(const Gpu& gpu, VkDeviceSize size, VkBufferUsageFlags usage) {
    Buffer b;
    b.size = size;
    VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    bi.size = size;
    bi.usage = usage;
    check(vkCreateBuffer(gpu.device, &bi, nullptr, &b.buffer), "vkCreateBuffer");
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(gpu.device, b.buffer, &req);
    b.memory = allocate(gpu, req, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
    check(vkBindBufferMemory(gpu.device, b.buffer, b.memory, 0), "vkBindBufferMemory");
    check(vkMapMemory(gpu.device, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped), "vkMapMemory");
    return b;
}

void destroy_buffer(const Gpu& gpu, Buffer& b) {
    vkDestroyBuffer(gpu.device, b.buffer, nullptr);
    vkFreeMemory(gpu.device, b.memory, nullptr);
    b = Buffer{};
}

void transition(VkCommandBuffer cmd, const Transition& t) {
    VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
    b.srcStageMask = t.src_stage;
    b.srcAccessMask = t.src_access;
    b.dstStageMask = t.dst_stage;
    b.dstAccessMask = t.dst_access;
    b.oldLayout = t.from;
    b.newLayout = t.to;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = t.image;
    b.subresourceRange = {t.aspect, 0, VK_REMAINING_MIP_LEVELS, 0, 1};
    VkDependencyInfo di{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    di.imageMemoryBarrierCount = 1;
    di.pImageMemoryBarriers = &b;
    vkCmdPipelineBarrier2(cmd, &di);
}

namespace {

Mesh upload_mesh(const Gpu& gpu, const std::vector<Vertex>& vertices, const std::vector<std::uint32_t>& indices) {
    Mesh m;
    m.vertices = create_buffer(gpu, vertices.size() * sizeof(Vertex), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    std::memcpy(m.vertices.mapped, vertices.data(), vertices.size() * sizeof(Vertex));
    m.indices = create_buffer(gpu, indices.size() * sizeof(std::uint32_t), VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
    std::memcpy(m.indices.mapped, indices.data(), indices.size() * sizeof(std::uint32_t));
    m.index_count = std::uint32_t(indices.size());
    return m;
}

// One face of a box: centre c, normal n, in-plane half axes a and b (a x b = n, counter-clockwise from outside).
void add_face(std::vector<Vertex>& v, std::vector<std::uint32_t>& idx, glm::vec3 c, glm::vec3 n, glm::vec3 a, glm::vec3 b,
              glm::vec3 color) {
    const std::uint32_t base = std::uint32_t(v.size());
    for (glm::vec2 s : {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)}) {
        v.push_back({c + s.x * a + s.y * b, n, color});
    }
    for (std::uint32_t k : {0u, 1u, 2u, 0u, 2u, 3u}) idx.push_back(base + k);
}

} // namespace

Mesh create_floor(const Gpu& gpu, float half_size, glm::vec3 color) {
    std::vector<Vertex> v;
    std::vector<std::uint32_t> idx;
    add_face(v, idx, glm::vec3(0.0f), {0, 1, 0}, {0, 0, half_size}, {half_size, 0, 0}, color);
    return upload_mesh(gpu, v, idx);
}

Mesh create_box(const Gpu& gpu, glm::vec3 h, glm::vec3 color) {
    std::vector<Vertex> v;
    std::vector<std::uint32_t> idx;
    add_face(v, idx, {h.x, 0, 0}, {1, 0, 0}, {0, h.y, 0}, {0, 0, h.z}, color);
    add_face(v, idx, {-h.x, 0, 0}, {-1, 0, 0}, {0, 0, h.z}, {0, h.y, 0}, color);
    add_face(v, idx, {0, h.y, 0}, {0, 1, 0}, {0, 0, h.z}, {h.x, 0, 0}, color);
    add_face(v, idx, {0, -h.y, 0}, {0, -1, 0}, {h.x, 0, 0}, {0, 0, h.z}, color);
    add_face(v, idx, {0, 0, h.z}, {0, 0, 1}, {h.x, 0, 0}, {0, h.y, 0}, color);
    add_face(v, idx, {0, 0, -h.z}, {0, 0, -1}, {0, h.y, 0}, {h.x, 0, 0}, color);
    return upload_mesh(gpu, v, idx);
}

void destroy_mesh(const Gpu& gpu, Mesh& m) {
    destroy_buffer(gpu, m.vertices);
    destroy_buffer(gpu, m.indices);
}

glm::mat4 reverse_z_perspective(float fovy, float aspect, float near) {
    const float f = 1.0f / std::tan(fovy / 2.0f);
    glm::mat4 p(0.0f);
    p[0][0] = f / aspect;
    p[1][1] = -f; // Vulkan's y points down
    p[2][3] = -1.0f;
    p[3][2] = near; // depth = near / distance
    return p;
}

} // namespace engine
