#include "device.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "vk_check.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace gregfold::headless {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

VKAPI_ATTR VkBool32 VKAPI_CALL on_validation(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                             VkDebugUtilsMessageTypeFlagsEXT, const VkDebugUtilsMessengerCallbackDataEXT* data,
                                             void* user) {
    if (severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
        auto* device = static_cast<Device*>(user);
        const char* text = data && data->pMessage ? data->pMessage : "(no message)";
        device->messages.push_back(text);
        if (device->print_messages) std::fprintf(stderr, "validation: %s\n", text);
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

VkDebugUtilsMessengerCreateInfoEXT messenger_info(Device& d) {
    VkDebugUtilsMessengerCreateInfoEXT mi{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    mi.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    mi.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                     VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    mi.pfnUserCallback = on_validation;
    mi.pUserData = &d;
    return mi;
}

Status create_messenger(Device& d, const VkDebugUtilsMessengerCreateInfoEXT& mi) {
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(d.instance, "vkCreateDebugUtilsMessengerEXT"));
    if (!create || create(d.instance, &mi, nullptr, &d.messenger) != VK_SUCCESS) {
        return Error{ErrorCode::unsupported, "vkCreateDebugUtilsMessengerEXT is unavailable"};
    }
    return {};
}

// The instance, with the validation layer (synchronization validation on) and
// its messenger when asked for; messages during vkCreateInstance are counted too.
Status create_instance(Device& d, const DeviceOptions& options) {
    if (options.validation && !has_layer(kValidationLayer)) {
        return Error{ErrorCode::unsupported, "VK_LAYER_KHRONOS_validation is not installed "
                                             "(Debian: vulkan-validationlayers)"};
    }
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = options.application_name;
    app.apiVersion = VK_API_VERSION_1_3;
    std::vector<const char*> extensions = options.instance_extensions, layers;
    const VkDebugUtilsMessengerCreateInfoEXT mi = messenger_info(d);
    const VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
    VkValidationFeaturesEXT vf{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
    vf.enabledValidationFeatureCount = 1;
    vf.pEnabledValidationFeatures = enables;
    vf.pNext = &mi;
    VkInstanceCreateInfo ci{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    ci.pApplicationInfo = &app;
    if (options.validation) {
        layers.push_back(kValidationLayer);
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
        extensions.push_back(VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);
        ci.pNext = &vf;
    }
    ci.enabledLayerCount = std::uint32_t(layers.size());
    ci.ppEnabledLayerNames = layers.data();
    ci.enabledExtensionCount = std::uint32_t(extensions.size());
    ci.ppEnabledExtensionNames = extensions.data();
    if (VkResult r = vkCreateInstance(&ci, nullptr, &d.instance); r != VK_SUCCESS) {
        d.instance = VK_NULL_HANDLE;
        return Error{ErrorCode::unsupported,
                     "no Vulkan driver could create an instance (VkResult " + std::to_string(int(r)) +
                         "); install a Vulkan driver, e.g. Debian's mesa-vulkan-drivers (lavapipe)",
                     int(r)};
    }
    return options.validation ? create_messenger(d, mi) : Status{};
}

bool has_device_extensions(VkPhysicalDevice pd, const std::vector<const char*>& wanted) {
    std::uint32_t n = 0;
    vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, nullptr);
    std::vector<VkExtensionProperties> present(n);
    vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, present.data());
    for (const char* name : wanted) {
        bool found = false;
        for (const VkExtensionProperties& e : present) found = found || std::strcmp(e.extensionName, name) == 0;
        if (!found) return false;
    }
    return true;
}

// The first queue family that draws (and presents to `surface`, when there is one), or -1.
int drawing_queue_family(VkPhysicalDevice pd, VkSurfaceKHR surface) {
    std::uint32_t n = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, nullptr);
    std::vector<VkQueueFamilyProperties> families(n);
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, families.data());
    for (std::uint32_t q = 0; q < n; ++q) {
        if (!(families[q].queueFlags & VK_QUEUE_GRAPHICS_BIT)) continue;
        if (surface) {
            VkBool32 present = VK_FALSE;
            vkGetPhysicalDeviceSurfaceSupportKHR(pd, q, surface, &present);
            if (!present) continue;
        }
        return int(q);
    }
    return -1;
}

int device_score(const VkPhysicalDeviceProperties& props) {
    return props.deviceType == VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU     ? 3
           : props.deviceType == VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU ? 2
                                                                         : 1;
}

// A Vulkan 1.3 device with tessellation shaders, the extensions asked for and
// a queue family that draws (and presents); discrete before integrated before
// the rest, the first of equals.
Status pick_physical_device(Device& d, const std::vector<const char*>& extensions) {
    std::uint32_t n = 0;
    vkEnumeratePhysicalDevices(d.instance, &n, nullptr);
    std::vector<VkPhysicalDevice> devices(n);
    vkEnumeratePhysicalDevices(d.instance, &n, devices.data());
    int best_score = -1;
    for (VkPhysicalDevice pd : devices) {
        VkPhysicalDeviceProperties props;
        vkGetPhysicalDeviceProperties(pd, &props);
        VkPhysicalDeviceFeatures f;
        vkGetPhysicalDeviceFeatures(pd, &f);
        if (props.apiVersion < VK_API_VERSION_1_3 || !f.tessellationShader || !has_device_extensions(pd, extensions)) continue;
        const int family = drawing_queue_family(pd, d.surface);
        if (family < 0 || device_score(props) <= best_score) continue;
        best_score = device_score(props);
        d.physical_device = pd;
        d.queue_family = std::uint32_t(family);
        d.name = props.deviceName;
        d.is_cpu = props.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU;
    }
    if (d.physical_device) return {};
    std::string wanted = "no Vulkan 1.3 device with tessellation shaders";
    for (const char* e : extensions) wanted += std::string(", ") + e;
    wanted += d.surface ? " and a graphics queue that can present to the window" : " and a graphics queue";
    return Error{ErrorCode::unsupported, wanted + " (" + std::to_string(n) + " devices found); on Debian install "
                                                  "mesa-vulkan-drivers for lavapipe"};
}

// One queue; tessellation, dynamic rendering, and the optional features the
// renderer can use when the device has them (wireframe, capture).
Status create_logical_device(Device& d, const std::vector<const char*>& extensions) {
    VkPhysicalDeviceFeatures supported;
    vkGetPhysicalDeviceFeatures(d.physical_device, &supported);
    VkPhysicalDeviceFeatures enabled{};
    enabled.tessellationShader = VK_TRUE;
    enabled.fillModeNonSolid = supported.fillModeNonSolid;
    enabled.vertexPipelineStoresAndAtomics = supported.vertexPipelineStoresAndAtomics;
    d.features.fill_mode_non_solid = supported.fillModeNonSolid == VK_TRUE;
    d.features.vertex_pipeline_stores_and_atomics = supported.vertexPipelineStoresAndAtomics == VK_TRUE;
    VkPhysicalDeviceVulkan13Features v13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    v13.dynamicRendering = VK_TRUE;
    const float priority = 1.0f;
    VkDeviceQueueCreateInfo qi{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    qi.queueFamilyIndex = d.queue_family;
    qi.queueCount = 1;
    qi.pQueuePriorities = &priority;
    VkDeviceCreateInfo di{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    di.pNext = &v13;
    di.queueCreateInfoCount = 1;
    di.pQueueCreateInfos = &qi;
    di.enabledExtensionCount = std::uint32_t(extensions.size());
    di.ppEnabledExtensionNames = extensions.data();
    di.pEnabledFeatures = &enabled;
    if (VkResult r = vkCreateDevice(d.physical_device, &di, nullptr, &d.device); r != VK_SUCCESS) {
        d.device = VK_NULL_HANDLE;
        return detail::vk_error("vkCreateDevice", r);
    }
    vkGetDeviceQueue(d.device, d.queue_family, 0, &d.queue);
    return {};
}

Status create_command_objects(Device& d) {
    VkCommandPoolCreateInfo pi{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pi.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pi.queueFamilyIndex = d.queue_family;
    HOST_VK_TRY(vkCreateCommandPool(d.device, &pi, nullptr, &d.command_pool));
    VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ai.commandPool = d.command_pool;
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = 1;
    HOST_VK_TRY(vkAllocateCommandBuffers(d.device, &ai, &d.cmd));
    VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    HOST_VK_TRY(vkCreateFence(d.device, &fi, nullptr, &d.fence));
    return {};
}

} // namespace

Result<Device*> create_device(const DeviceOptions& options) {
    if (!std::getenv("XDG_RUNTIME_DIR")) setenv("XDG_RUNTIME_DIR", "/tmp", 0);
    auto* d = new Device;
    d->validation = options.validation;
    d->print_messages = options.print_messages;
    Status made = create_instance(*d, options);
    if (made && options.create_surface) made = options.create_surface(d->instance, d->surface);
    if (made) made = pick_physical_device(*d, options.device_extensions);
    if (made) made = create_logical_device(*d, options.device_extensions);
    if (made) made = create_command_objects(*d);
    if (made && d->is_cpu && options.keep_heap_on_cpu_device) keep_heap_for_cpu_rendering();
    if (!made) {
        destroy_device(d);
        return made.error();
    }
    return d;
}

void keep_heap_for_cpu_rendering() {
#if defined(__GLIBC__)
    mallopt(M_TRIM_THRESHOLD, 512 << 20); // keep up to 512 MiB free at the heap's top
    mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest: blocks under 32 MiB come from the heap
#endif
}

void destroy_device(Device* d) {
    if (!d) return;
    if (d->device) {
        vkDeviceWaitIdle(d->device);
        if (d->fence) vkDestroyFence(d->device, d->fence, nullptr);
        if (d->command_pool) vkDestroyCommandPool(d->device, d->command_pool, nullptr);
        vkDestroyDevice(d->device, nullptr);
    }
    if (d->surface) vkDestroySurfaceKHR(d->instance, d->surface, nullptr);
    if (d->messenger) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(d->instance, "vkDestroyDebugUtilsMessengerEXT"));
        if (destroy) destroy(d->instance, d->messenger, nullptr);
    }
    if (d->instance) vkDestroyInstance(d->instance, nullptr);
    delete d;
}

Status submit_and_wait(Device& d, const std::function<void(VkCommandBuffer)>& record) {
    HOST_VK_TRY(vkResetCommandBuffer(d.cmd, 0));
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    HOST_VK_TRY(vkBeginCommandBuffer(d.cmd, &bi));
    record(d.cmd);
    HOST_VK_TRY(vkEndCommandBuffer(d.cmd));
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.commandBufferCount = 1;
    si.pCommandBuffers = &d.cmd;
    HOST_VK_TRY(vkQueueSubmit(d.queue, 1, &si, d.fence));
    HOST_VK_TRY(vkWaitForFences(d.device, 1, &d.fence, VK_TRUE, UINT64_MAX));
    HOST_VK_TRY(vkResetFences(d.device, 1, &d.fence));
    return {};
}

} // namespace gregfold::headless
