// shoulder --window: the scene in a GLFW window, drawn through a swapchain.
//
//   drag with the left button   orbit          scroll   zoom
//   Up / Down                   raise / lower the arm   Space    animate
//   W  wireframe   C  control cage   O  ink lines   S  seam correction
//   + / -  tessellation level (0 = adaptive)           Esc      quit
//
// Here the sample is the host: it owns the instance, device, swapchain and
// frame loop, and hands gregfold::vulkan the borrowed handles, exactly as an
// engine would.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include <gregfold/network.h>
#include <gregfold/vulkan/renderer.h>

#include "headless.h"
#include "mesh_renderer.h"
#include "scene.h"

namespace shoulder {
namespace {

constexpr std::uint32_t kFrames = 2; // frames in flight

#define WIN_CHECK(call)                                                                                     \
    do {                                                                                                    \
        const VkResult r_ = (call);                                                                         \
        if (r_ != VK_SUCCESS) {                                                                             \
            std::fprintf(stderr, "shoulder --window: %s failed (VkResult %d)\n", #call, int(r_));           \
            return 1;                                                                                       \
        }                                                                                                   \
    } while (0)

struct Input {
    double yaw = 0.35, pitch = 0.25, distance = 16.0;
    double raise = 60.0;
    bool animate = true, wireframe = false, cage = false, outline = true, seam_correction = true;
    float level = 16.0f;
    bool dragging = false;
    double last_x = 0.0, last_y = 0.0;
    bool rebuild_sleeve = false;
};

void on_key(GLFWwindow* w, int key, int, int action, int) {
    if (action != GLFW_PRESS && action != GLFW_REPEAT) return;
    auto* in = static_cast<Input*>(glfwGetWindowUserPointer(w));
    switch (key) {
    case GLFW_KEY_ESCAPE: glfwSetWindowShouldClose(w, GLFW_TRUE); break;
    case GLFW_KEY_UP: in->raise = std::min(180.0, in->raise + 5.0); in->animate = false; break;
    case GLFW_KEY_DOWN: in->raise = std::max(0.0, in->raise - 5.0); in->animate = false; break;
    case GLFW_KEY_SPACE: in->animate = !in->animate; break;
    case GLFW_KEY_W: in->wireframe = !in->wireframe; break;
    case GLFW_KEY_C: in->cage = !in->cage; break;
    case GLFW_KEY_O: in->outline = !in->outline; break;
    case GLFW_KEY_S: in->seam_correction = !in->seam_correction; in->rebuild_sleeve = true; break;
    case GLFW_KEY_EQUAL: case GLFW_KEY_KP_ADD: in->level = std::min(64.0f, in->level == 0.0f ? 4.0f : in->level * 2.0f); break;
    case GLFW_KEY_MINUS: case GLFW_KEY_KP_SUBTRACT: in->level = in->level <= 4.0f ? 0.0f : in->level * 0.5f; break;
    default: break;
    }
}

void on_button(GLFWwindow* w, int button, int action, int) {
    auto* in = static_cast<Input*>(glfwGetWindowUserPointer(w));
    if (button == GLFW_MOUSE_BUTTON_LEFT) {
        in->dragging = action == GLFW_PRESS;
        glfwGetCursorPos(w, &in->last_x, &in->last_y);
    }
}

void on_cursor(GLFWwindow* w, double x, double y) {
    auto* in = static_cast<Input*>(glfwGetWindowUserPointer(w));
    if (!in->dragging) return;
    in->yaw -= 0.008 * (x - in->last_x);
    in->pitch = std::clamp(in->pitch + 0.008 * (y - in->last_y), -1.4, 1.4);
    in->last_x = x;
    in->last_y = y;
}

void on_scroll(GLFWwindow* w, double, double dy) {
    auto* in = static_cast<Input*>(glfwGetWindowUserPointer(w));
    in->distance = std::clamp(in->distance * std::pow(0.9, dy), 4.0, 60.0);
}

struct Swapchain {
    VkSwapchainKHR handle = VK_NULL_HANDLE;
    VkFormat format = VK_FORMAT_UNDEFINED;
    VkExtent2D extent{};
    std::vector<VkImage> images;
    std::vector<VkImageView> views;
    std::vector<VkSemaphore> rendered; // one per image: presentation waits on it
    VkImage depth = VK_NULL_HANDLE;
    VkDeviceMemory depth_memory = VK_NULL_HANDLE;
    VkImageView depth_view = VK_NULL_HANDLE;
};

void destroy_swapchain(VkDevice device, Swapchain& sc) {
    for (VkImageView v : sc.views) vkDestroyImageView(device, v, nullptr);
    for (VkSemaphore s : sc.rendered) vkDestroySemaphore(device, s, nullptr);
    if (sc.depth_view) vkDestroyImageView(device, sc.depth_view, nullptr);
    if (sc.depth) vkDestroyImage(device, sc.depth, nullptr);
    if (sc.depth_memory) vkFreeMemory(device, sc.depth_memory, nullptr);
    VkSwapchainKHR old = sc.handle;
    sc = Swapchain{};
    sc.handle = old; // kept for oldSwapchain; destroyed by the caller
}

int create_swapchain(const headless::Device& host, VkSurfaceKHR surface, GLFWwindow* window, Swapchain& sc) {
    const VkPhysicalDevice pd = host.physical_device;
    const VkDevice device = host.device;
    VkSurfaceCapabilitiesKHR caps;
    WIN_CHECK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(pd, surface, &caps));
    std::uint32_t n = 0;
    WIN_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(pd, surface, &n, nullptr));
    std::vector<VkSurfaceFormatKHR> formats(n);
    WIN_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(pd, surface, &n, formats.data()));
    VkSurfaceFormatKHR chosen = formats[0];
    for (const VkSurfaceFormatKHR& f : formats) {
        if (f.format == VK_FORMAT_B8G8R8A8_UNORM || f.format == VK_FORMAT_R8G8B8A8_UNORM) chosen = f;
    }
    int w = 0, h = 0;
    glfwGetFramebufferSize(window, &w, &h);
    VkExtent2D extent = caps.currentExtent.width != UINT32_MAX ? caps.currentExtent : VkExtent2D{std::uint32_t(w), std::uint32_t(h)};
    extent.width = std::clamp(extent.width, caps.minImageExtent.width, caps.maxImageExtent.width);
    extent.height = std::clamp(extent.height, caps.minImageExtent.height, caps.maxImageExtent.height);
    VkSwapchainCreateInfoKHR ci{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
    ci.surface = surface;
    ci.minImageCount = std::max(caps.minImageCount, 2u);
    if (caps.maxImageCount) ci.minImageCount = std::min(ci.minImageCount + 1, caps.maxImageCount);
    ci.imageFormat = chosen.format;
    ci.imageColorSpace = chosen.colorSpace;
    ci.imageExtent = extent;
    ci.imageArrayLayers = 1;
    ci.imageUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
    ci.preTransform = caps.currentTransform;
    ci.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
    ci.presentMode = VK_PRESENT_MODE_FIFO_KHR; // always supported
    ci.clipped = VK_TRUE;
    ci.oldSwapchain = sc.handle;
    VkSwapchainKHR created = VK_NULL_HANDLE;
    WIN_CHECK(vkCreateSwapchainKHR(device, &ci, nullptr, &created));
    if (sc.handle) vkDestroySwapchainKHR(device, sc.handle, nullptr);
    sc.handle = created;
    sc.format = chosen.format;
    sc.extent = extent;
    WIN_CHECK(vkGetSwapchainImagesKHR(device, sc.handle, &n, nullptr));
    sc.images.resize(n);
    WIN_CHECK(vkGetSwapchainImagesKHR(device, sc.handle, &n, sc.images.data()));
    for (VkImage img : sc.images) {
        VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
        vi.image = img;
        vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
        vi.format = sc.format;
        vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        VkImageView view = VK_NULL_HANDLE;
        WIN_CHECK(vkCreateImageView(device, &vi, nullptr, &view));
        sc.views.push_back(view);
        VkSemaphoreCreateInfo si{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
        VkSemaphore sem = VK_NULL_HANDLE;
        WIN_CHECK(vkCreateSemaphore(device, &si, nullptr, &sem));
        sc.rendered.push_back(sem);
    }
    if (Status st = headless::create_image(host, extent.width, extent.height, VK_FORMAT_D32_SFLOAT,
                                           VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, VK_IMAGE_ASPECT_DEPTH_BIT, sc.depth,
                                           sc.depth_memory, sc.depth_view);
        !st) {
        std::fprintf(stderr, "shoulder --window: depth image: %s\n", st.error().message.c_str());
        return 1;
    }
    return 0;
}

VKAPI_ATTR VkBool32 VKAPI_CALL on_validation(VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT,
                                             const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    if (severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
        ++*static_cast<int*>(user);
        std::fprintf(stderr, "validation: %s\n", data->pMessage);
    }
    return VK_FALSE;
}

} // namespace

int run_window(int exit_after, bool validate, const std::string& keys) {
    if (!glfwInit()) {
        std::fprintf(stderr, "shoulder --window: GLFW could not start (no display?); run without --window for the headless scene\n");
        return 1;
    }
    if (!glfwVulkanSupported()) {
        std::fprintf(stderr, "shoulder --window: GLFW finds no Vulkan loader\n");
        glfwTerminate();
        return 1;
    }
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    GLFWwindow* window = glfwCreateWindow(1280, 720, "Gregfold: shoulder", nullptr, nullptr);
    if (!window) {
        std::fprintf(stderr, "shoulder --window: cannot open a window\n");
        glfwTerminate();
        return 1;
    }
    Input input;
    glfwSetWindowUserPointer(window, &input);
    glfwSetKeyCallback(window, on_key);
    glfwSetMouseButtonCallback(window, on_button);
    glfwSetCursorPosCallback(window, on_cursor);
    glfwSetScrollCallback(window, on_scroll);

    std::uint32_t glfw_count = 0;
    const char** glfw_ext = glfwGetRequiredInstanceExtensions(&glfw_count);
    std::vector<const char*> extensions(glfw_ext, glfw_ext + glfw_count);
    std::vector<const char*> layers;
    int validation_messages = 0;
    VkDebugUtilsMessengerCreateInfoEXT mi{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    mi.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    mi.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT;
    mi.pfnUserCallback = on_validation;
    mi.pUserData = &validation_messages;
    if (validate) {
        layers.push_back("VK_LAYER_KHRONOS_validation");
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    }
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "gregfold-shoulder";
    app.apiVersion = VK_API_VERSION_1_3;
    VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    ici.pNext = validate ? &mi : nullptr;
    ici.pApplicationInfo = &app;
    ici.enabledLayerCount = std::uint32_t(layers.size());
    ici.ppEnabledLayerNames = layers.data();
    ici.enabledExtensionCount = std::uint32_t(extensions.size());
    ici.ppEnabledExtensionNames = extensions.data();
    VkInstance instance = VK_NULL_HANDLE;
    WIN_CHECK(vkCreateInstance(&ici, nullptr, &instance));
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    if (validate) {
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(vkGetInstanceProcAddr(instance, "vkCreateDebugUtilsMessengerEXT"));
        if (create) create(instance, &mi, nullptr, &messenger);
    }
    VkSurfaceKHR surface = VK_NULL_HANDLE;
    WIN_CHECK(glfwCreateWindowSurface(instance, window, nullptr, &surface));

    // A device with tessellation, a queue that draws and presents, and a swapchain.
    std::uint32_t n = 0;
    vkEnumeratePhysicalDevices(instance, &n, nullptr);
    std::vector<VkPhysicalDevice> devices(n);
    vkEnumeratePhysicalDevices(instance, &n, devices.data());
    VkPhysicalDevice pd = VK_NULL_HANDLE;
    std::uint32_t family = 0;
    for (VkPhysicalDevice candidate : devices) {
        VkPhysicalDeviceFeatures f;
        vkGetPhysicalDeviceFeatures(candidate, &f);
        VkPhysicalDeviceProperties p;
        vkGetPhysicalDeviceProperties(candidate, &p);
        if (!f.tessellationShader || p.apiVersion < VK_API_VERSION_1_3) continue;
        std::uint32_t qn = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(candidate, &qn, nullptr);
        std::vector<VkQueueFamilyProperties> qs(qn);
        vkGetPhysicalDeviceQueueFamilyProperties(candidate, &qn, qs.data());
        for (std::uint32_t q = 0; q < qn && !pd; ++q) {
            VkBool32 present = VK_FALSE;
            vkGetPhysicalDeviceSurfaceSupportKHR(candidate, q, surface, &present);
            if ((qs[q].queueFlags & VK_QUEUE_GRAPHICS_BIT) && present) {
                pd = candidate;
                family = q;
            }
        }
        if (pd && p.deviceType == VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU) break;
    }
    if (!pd) {
        std::fprintf(stderr, "shoulder --window: no Vulkan 1.3 device with tessellation can present to this window\n");
        return 1;
    }
    VkPhysicalDeviceFeatures supported;
    vkGetPhysicalDeviceFeatures(pd, &supported);
    VkPhysicalDeviceFeatures enabled{};
    enabled.tessellationShader = VK_TRUE;
    enabled.fillModeNonSolid = supported.fillModeNonSolid;
    VkPhysicalDeviceVulkan13Features v13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    v13.dynamicRendering = VK_TRUE;
    const float priority = 1.0f;
    VkDeviceQueueCreateInfo qi{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    qi.queueFamilyIndex = family;
    qi.queueCount = 1;
    qi.pQueuePriorities = &priority;
    const char* device_ext[] = {VK_KHR_SWAPCHAIN_EXTENSION_NAME};
    VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    dci.pNext = &v13;
    dci.queueCreateInfoCount = 1;
    dci.pQueueCreateInfos = &qi;
    dci.enabledExtensionCount = 1;
    dci.ppEnabledExtensionNames = device_ext;
    dci.pEnabledFeatures = &enabled;
    VkDevice device = VK_NULL_HANDLE;
    WIN_CHECK(vkCreateDevice(pd, &dci, nullptr, &device));
    VkQueue queue = VK_NULL_HANDLE;
    vkGetDeviceQueue(device, family, 0, &queue);

    // The samples' helpers (images, meshes) need just these handles.
    headless::Device host_device;
    host_device.instance = instance;
    host_device.physical_device = pd;
    host_device.device = device;

    Swapchain sc;
    if (create_swapchain(host_device, surface, window, sc) != 0) return 1;

    VkCommandPoolCreateInfo cpi{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    cpi.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    cpi.queueFamilyIndex = family;
    VkCommandPool pool = VK_NULL_HANDLE;
    WIN_CHECK(vkCreateCommandPool(device, &cpi, nullptr, &pool));
    VkCommandBuffer cmds[kFrames];
    VkCommandBufferAllocateInfo cai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    cai.commandPool = pool;
    cai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    cai.commandBufferCount = kFrames;
    WIN_CHECK(vkAllocateCommandBuffers(device, &cai, cmds));
    VkFence fences[kFrames];
    VkSemaphore acquired[kFrames];
    for (std::uint32_t i = 0; i < kFrames; ++i) {
        VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        fi.flags = VK_FENCE_CREATE_SIGNALED_BIT;
        WIN_CHECK(vkCreateFence(device, &fi, nullptr, &fences[i]));
        VkSemaphoreCreateInfo si{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
        WIN_CHECK(vkCreateSemaphore(device, &si, nullptr, &acquired[i]));
    }

    // Gregfold, on the borrowed handles.
    const vulkan::Context ctx{instance, pd, device, queue, family, nullptr};
    vulkan::RendererCreateInfo ri;
    ri.context = ctx;
    ri.features.fill_mode_non_solid = supported.fillModeNonSolid == VK_TRUE;
    ri.color_format = sc.format;
    ri.depth_format = VK_FORMAT_D32_SFLOAT;
    Result<vulkan::Renderer*> renderer = vulkan::create_renderer(ri);
    if (!renderer) {
        std::fprintf(stderr, "shoulder --window: %s\n", renderer.error().message.c_str());
        return 1;
    }
    vulkan::PatchBuffer* cages = vulkan::create_patch_buffer(ctx, {64, kFrames}).value();
    // The host's own mesh drawing (the samples' helper needs just the handles set above).
    headless::MeshRenderer host = headless::create_mesh_renderer(host_device, sc.format, VK_FORMAT_D32_SFLOAT, true).value();
    headless::MeshData body = body_mesh(0.0);
    headless::Mesh body_gpu[kFrames] = {headless::create_mesh(host_device, body.vertices, body.indices).value(),
                                        headless::create_mesh(host_device, body.vertices, body.indices).value()};
    Sleeve sleeve = make_sleeve(sleeve_desc()).value();

    std::printf("shoulder --window on %s: drag to orbit, Up/Down the arm, Space animate, W C O S, +/- level, Esc\n",
                [&] { VkPhysicalDeviceProperties p; vkGetPhysicalDeviceProperties(pd, &p); return std::string(p.deviceName); }().c_str());
    const auto start = std::chrono::steady_clock::now();
    std::uint64_t frame = 0;
    auto last_report = start;
    int status = 0;
    while (!glfwWindowShouldClose(window)) {
        glfwPollEvents();
        if (frame < keys.size()) {
            const char c = keys[frame];
            const int key = c == '+' ? GLFW_KEY_EQUAL : c == '-' ? GLFW_KEY_MINUS : c == ' ' ? GLFW_KEY_SPACE : int(c);
            on_key(window, key, 0, GLFW_PRESS, 0); // scripted, as if typed
        }
        const std::uint32_t slot = std::uint32_t(frame % kFrames);
        WIN_CHECK(vkWaitForFences(device, 1, &fences[slot], VK_TRUE, UINT64_MAX));
        std::uint32_t image = 0;
        VkResult acquire = vkAcquireNextImageKHR(device, sc.handle, UINT64_MAX, acquired[slot], VK_NULL_HANDLE, &image);
        if (acquire == VK_ERROR_OUT_OF_DATE_KHR) {
            vkDeviceWaitIdle(device);
            destroy_swapchain(device, sc);
            if (create_swapchain(host_device, surface, window, sc) != 0) return 1;
            continue;
        }
        if (acquire != VK_SUCCESS && acquire != VK_SUBOPTIMAL_KHR) {
            std::fprintf(stderr, "shoulder --window: vkAcquireNextImageKHR failed (VkResult %d)\n", int(acquire));
            return 1;
        }
        WIN_CHECK(vkResetFences(device, 1, &fences[slot]));

        // The per-frame CPU module: the body, the fold, the upload.
        const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (input.animate) input.raise = 90.0 * (1.0 - std::cos(0.6 * t));
        if (input.rebuild_sleeve) {
            SleeveDesc d = sleeve_desc();
            d.seam_correction = input.seam_correction;
            sleeve = make_sleeve(d).value();
            input.rebuild_sleeve = false;
        }
        const auto u0 = std::chrono::steady_clock::now();
        Result<SleeveUpdate> u = update_sleeve(sleeve, pose_of(input.raise), input.raise / 180.0);
        const double update_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - u0).count();
        if (!u) {
            std::fprintf(stderr, "shoulder --window: %s\n", u.error().message.c_str());
            return 1;
        }
        (void)vulkan::upload(*cages, frame, sleeve.network.patches);
        headless::update_mesh(body_gpu[slot], body_mesh(input.raise).vertices);

        const glm::vec3 target = kShoulderJoint + glm::vec3(-1.0f, -0.5f, 0.0f);
        const glm::vec3 eye = target + float(input.distance) * glm::vec3(std::sin(input.yaw) * std::cos(input.pitch), std::sin(input.pitch),
                                                                    std::cos(input.yaw) * std::cos(input.pitch));
        vulkan::DrawSettings s;
        s.view_proj = headless::view_projection(eye, target, 40.0f, float(sc.extent.width) / float(sc.extent.height));
        s.camera_position = eye;
        s.light_direction = kLight;
        s.base_color = kCloth;
        s.width = sc.extent.width;
        s.height = sc.extent.height;
        s.tess_level = input.level;
        s.outline = input.outline;
        s.outline_pixels = 2.0f;
        s.wireframe = input.wireframe && ri.features.fill_mode_non_solid;
        s.cage = input.cage;

        VkCommandBuffer cmd = cmds[slot];
        WIN_CHECK(vkResetCommandBuffer(cmd, 0));
        VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
        bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
        WIN_CHECK(vkBeginCommandBuffer(cmd, &bi));
        headless::image_barrier(cmd, sc.images[image], VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, 0, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
                VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT);
        headless::image_barrier(cmd, sc.depth, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT, VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT,
                VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
        VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        color.imageView = sc.views[image];
        color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        color.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
        color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        color.clearValue.color = {{0.80f, 0.86f, 0.93f, 1.0f}};
        VkRenderingAttachmentInfo depth{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        depth.imageView = sc.depth_view;
        depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
        depth.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
        depth.storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
        depth.clearValue.depthStencil = {1.0f, 0};
        VkRenderingInfo rinfo{VK_STRUCTURE_TYPE_RENDERING_INFO};
        rinfo.renderArea = {{0, 0}, sc.extent};
        rinfo.layerCount = 1;
        rinfo.colorAttachmentCount = 1;
        rinfo.pColorAttachments = &color;
        rinfo.pDepthAttachment = &depth;
        vkCmdBeginRendering(cmd, &rinfo);
        headless::draw_mesh(cmd, host, body_gpu[slot], s.view_proj, kSkin, kLight, sc.extent.width, sc.extent.height);
        Result<vulkan::DrawStats> drawn = vulkan::record_draw(*renderer.value(), cmd, *cages, frame, s);
        vkCmdEndRendering(cmd);
        if (!drawn) {
            std::fprintf(stderr, "shoulder --window: %s\n", drawn.error().message.c_str());
            return 1;
        }
        headless::image_barrier(cmd, sc.images[image], VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
                VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
                VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, 0);
        WIN_CHECK(vkEndCommandBuffer(cmd));
        const VkPipelineStageFlags wait_stage = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
        VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
        si.waitSemaphoreCount = 1;
        si.pWaitSemaphores = &acquired[slot];
        si.pWaitDstStageMask = &wait_stage;
        si.commandBufferCount = 1;
        si.pCommandBuffers = &cmd;
        si.signalSemaphoreCount = 1;
        si.pSignalSemaphores = &sc.rendered[image];
        WIN_CHECK(vkQueueSubmit(queue, 1, &si, fences[slot]));
        VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
        pi.waitSemaphoreCount = 1;
        pi.pWaitSemaphores = &sc.rendered[image];
        pi.swapchainCount = 1;
        pi.pSwapchains = &sc.handle;
        pi.pImageIndices = &image;
        const VkResult presented = vkQueuePresentKHR(queue, &pi);
        if (presented == VK_ERROR_OUT_OF_DATE_KHR || presented == VK_SUBOPTIMAL_KHR) {
            vkDeviceWaitIdle(device);
            destroy_swapchain(device, sc);
            if (create_swapchain(host_device, surface, window, sc) != 0) return 1;
        } else if (presented != VK_SUCCESS) {
            std::fprintf(stderr, "shoulder --window: vkQueuePresentKHR failed (VkResult %d)\n", int(presented));
            return 1;
        }
        ++frame;
        const auto now = std::chrono::steady_clock::now();
        if (std::chrono::duration<double>(now - last_report).count() > 1.0 || (exit_after && int(frame) == exit_after)) {
            std::printf("frame %llu: raise %.0f deg, level %s, CPU update %.0f us, G1 %.2e deg, area drift %.3f%%%s\n",
                        static_cast<unsigned long long>(frame), input.raise,
                        input.level == 0.0f ? "adaptive" : std::to_string(int(input.level)).c_str(), update_us,
                        max_g1_error_degrees(sleeve.network).value(), 100.0 * u.value().area_drift,
                        input.seam_correction ? "" : " (seam correction off)");
            std::fflush(stdout);
            last_report = now;
        }
        if (exit_after && int(frame) >= exit_after) break;
    }
    vkDeviceWaitIdle(device);
    if (validate && validation_messages > 0) {
        std::fprintf(stderr, "shoulder --window: %d validation messages\n", validation_messages);
        status = 1;
    }
    for (headless::Mesh& m : body_gpu) headless::destroy_mesh(host_device, m);
    headless::destroy_mesh_renderer(host_device, host);
    vulkan::destroy_patch_buffer(ctx, cages);
    vulkan::destroy_renderer(renderer.value());
    for (std::uint32_t i = 0; i < kFrames; ++i) {
        vkDestroyFence(device, fences[i], nullptr);
        vkDestroySemaphore(device, acquired[i], nullptr);
    }
    vkDestroyCommandPool(device, pool, nullptr);
    destroy_swapchain(device, sc);
    vkDestroySwapchainKHR(device, sc.handle, nullptr);
    vkDestroyDevice(device, nullptr);
    vkDestroySurfaceKHR(instance, surface, nullptr);
    if (messenger) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT"));
        if (destroy) destroy(instance, messenger, nullptr);
    }
    vkDestroyInstance(instance, nullptr);
    glfwDestroyWindow(window);
    glfwTerminate();
    if (status == 0) std::printf("shoulder --window: %llu frames, closed cleanly\n", static_cast<unsigned long long>(frame));
    return status;
}

} // namespace shoulder
