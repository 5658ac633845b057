// shoulder --window: the scene in a GLFW window, drawn through a swapchain.
//
//   drag with the left button   orbit          scroll   zoom
//   Up / Down                   raise / lower the arm   Space    animate
//   W  wireframe   C  control cage   O  ink lines   S  seam correction
//   + / -  tessellation level (0 = adaptive)           Esc      quit
//
// Here the sample is the host: it owns the instance, device, swapchain and
// frame loop, and hands gregfold::vulkan the borrowed handles, exactly as an
// engine would. The instance and device are the host's (host/device.h),
// asked for the window's surface and the swapchain extension.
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

#include "device.h"
#include "mesh_renderer.h"
#include "render_target.h"
#include "resources.h"
#include "scene.h"
#include "vk_check.h"

namespace shoulder {
namespace {

using Clock = std::chrono::steady_clock;

constexpr std::uint32_t kFrames = 2; // frames in flight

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

void press_scripted_key(GLFWwindow* w, const std::string& keys, std::uint64_t frame) {
    if (frame >= keys.size()) return;
    const char c = keys[frame];
    const int key = c == '+' ? GLFW_KEY_EQUAL : c == '-' ? GLFW_KEY_MINUS : c == ' ' ? GLFW_KEY_SPACE : int(c);
    on_key(w, key, 0, GLFW_PRESS, 0); // scripted, as if typed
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

Result<VkSurfaceFormatKHR> choose_surface_format(const headless::Device& host) {
    std::uint32_t n = 0;
    HOST_VK_TRY(vkGetPhysicalDeviceSurfaceFormatsKHR(host.physical_device, host.surface, &n, nullptr));
    std::vector<VkSurfaceFormatKHR> formats(n);
    HOST_VK_TRY(vkGetPhysicalDeviceSurfaceFormatsKHR(host.physical_device, host.surface, &n, formats.data()));
    VkSurfaceFormatKHR chosen = formats[0];
    for (const VkSurfaceFormatKHR& f : formats) {
        if (f.format == VK_FORMAT_B8G8R8A8_UNORM || f.format == VK_FORMAT_R8G8B8A8_UNORM) chosen = f;
    }
    return chosen;
}

VkExtent2D swapchain_extent(const VkSurfaceCapabilitiesKHR& caps, GLFWwindow* window) {
    int w = 0, h = 0;
    glfwGetFramebufferSize(window, &w, &h);
    VkExtent2D extent = caps.currentExtent.width != UINT32_MAX ? caps.currentExtent : VkExtent2D{std::uint32_t(w), std::uint32_t(h)};
    extent.width = std::clamp(extent.width, caps.minImageExtent.width, caps.maxImageExtent.width);
    extent.height = std::clamp(extent.height, caps.minImageExtent.height, caps.maxImageExtent.height);
    return extent;
}

// Per swapchain image: its view and the semaphore its presentation waits on;
// and the depth image the frames share.
Status create_swapchain_images(const headless::Device& host, Swapchain& sc) {
    std::uint32_t n = 0;
    HOST_VK_TRY(vkGetSwapchainImagesKHR(host.device, sc.handle, &n, nullptr));
    sc.images.resize(n);
    HOST_VK_TRY(vkGetSwapchainImagesKHR(host.device, sc.handle, &n, sc.images.data()));
    for (VkImage img : sc.images) {
        VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
        vi.image = img;
        vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
        vi.format = sc.format;
        vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        VkImageView view = VK_NULL_HANDLE;
        HOST_VK_TRY(vkCreateImageView(host.device, &vi, nullptr, &view));
        sc.views.push_back(view);
        VkSemaphoreCreateInfo si{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
        VkSemaphore sem = VK_NULL_HANDLE;
        HOST_VK_TRY(vkCreateSemaphore(host.device, &si, nullptr, &sem));
        sc.rendered.push_back(sem);
    }
    if (Status st = headless::create_image(host, sc.extent.width, sc.extent.height, VK_FORMAT_D32_SFLOAT,
                                           VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, VK_IMAGE_ASPECT_DEPTH_BIT, sc.depth,
                                           sc.depth_memory, sc.depth_view);
        !st) {
        return Error{st.error().code, "depth image: " + st.error().message, st.error().api_result};
    }
    return {};
}

// A swapchain on the device's surface, replacing sc's old one (if any).
Status create_swapchain(const headless::Device& host, GLFWwindow* window, Swapchain& sc) {
    VkSurfaceCapabilitiesKHR caps;
    HOST_VK_TRY(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(host.physical_device, host.surface, &caps));
    Result<VkSurfaceFormatKHR> chosen = choose_surface_format(host);
    if (!chosen) return chosen.error();
    VkSwapchainCreateInfoKHR ci{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
    ci.surface = host.surface;
    ci.minImageCount = std::max(caps.minImageCount, 2u);
    if (caps.maxImageCount) ci.minImageCount = std::min(ci.minImageCount + 1, caps.maxImageCount);
    ci.imageFormat = chosen.value().format;
    ci.imageColorSpace = chosen.value().colorSpace;
    ci.imageExtent = swapchain_extent(caps, window);
    ci.imageArrayLayers = 1;
    ci.imageUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
    ci.preTransform = caps.currentTransform;
    ci.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
    ci.presentMode = VK_PRESENT_MODE_FIFO_KHR; // always supported
    ci.clipped = VK_TRUE;
    ci.oldSwapchain = sc.handle;
    VkSwapchainKHR created = VK_NULL_HANDLE;
    HOST_VK_TRY(vkCreateSwapchainKHR(host.device, &ci, nullptr, &created));
    if (sc.handle) vkDestroySwapchainKHR(host.device, sc.handle, nullptr);
    sc.handle = created;
    sc.format = ci.imageFormat;
    sc.extent = ci.imageExtent;
    return create_swapchain_images(host, sc);
}

Status recreate_swapchain(const headless::Device& host, GLFWwindow* window, Swapchain& sc) {
    vkDeviceWaitIdle(host.device);
    destroy_swapchain(host.device, sc);
    return create_swapchain(host, window, sc);
}

// Per frame in flight: a command buffer (from the device's pool), the fence
// its submission signals, and the semaphore its image's acquisition signals.
struct FrameSlots {
    VkCommandBuffer cmds[kFrames] = {};
    VkFence fences[kFrames] = {};
    VkSemaphore acquired[kFrames] = {};
};

Status create_frame_slots(const headless::Device& host, FrameSlots& slots) {
    VkCommandBufferAllocateInfo cai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    cai.commandPool = host.command_pool;
    cai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    cai.commandBufferCount = kFrames;
    HOST_VK_TRY(vkAllocateCommandBuffers(host.device, &cai, slots.cmds));
    for (std::uint32_t i = 0; i < kFrames; ++i) {
        VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        fi.flags = VK_FENCE_CREATE_SIGNALED_BIT;
        HOST_VK_TRY(vkCreateFence(host.device, &fi, nullptr, &slots.fences[i]));
        VkSemaphoreCreateInfo si{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
        HOST_VK_TRY(vkCreateSemaphore(host.device, &si, nullptr, &slots.acquired[i]));
    }
    return {};
}

// The command buffers go with the device's pool.
void destroy_frame_slots(VkDevice device, FrameSlots& slots) {
    for (std::uint32_t i = 0; i < kFrames; ++i) {
        if (slots.fences[i]) vkDestroyFence(device, slots.fences[i], nullptr);
        if (slots.acquired[i]) vkDestroySemaphore(device, slots.acquired[i], nullptr);
    }
    slots = FrameSlots{};
}

// What the frames draw with: gregfold on the borrowed handles, and the host's
// own mesh drawing for the body (one mesh per frame in flight, rewritten
// while the other may still be drawn).
struct SceneGpu {
    vulkan::Renderer* renderer = nullptr;
    vulkan::PatchBuffer* cages = nullptr;
    headless::MeshRenderer host;
    headless::Mesh body[kFrames];
    headless::Mesh bodice; // on the torso: never rewritten
};

Status create_scene_gpu(headless::Device& d, VkFormat color_format, SceneGpu& g) {
    vulkan::RendererCreateInfo ri;
    ri.context = d.context();
    ri.features = d.features;
    ri.color_format = color_format;
    ri.depth_format = VK_FORMAT_D32_SFLOAT;
    Result<vulkan::Renderer*> renderer = vulkan::create_renderer(ri);
    if (!renderer) return renderer.error();
    g.renderer = renderer.value();
    Result<vulkan::PatchBuffer*> cages = vulkan::create_patch_buffer(d.context(), {64, kFrames});
    if (!cages) return cages.error();
    g.cages = cages.value();
    Result<headless::MeshRenderer> host = headless::create_mesh_renderer(d, color_format, VK_FORMAT_D32_SFLOAT, true);
    if (!host) return host.error();
    g.host = host.value();
    const headless::MeshData body = body_mesh(0.0);
    for (headless::Mesh& m : g.body) {
        Result<headless::Mesh> mesh = headless::create_mesh(d, body.vertices, body.indices);
        if (!mesh) return mesh.error();
        m = mesh.value();
    }
    const headless::MeshData bodice = bodice_mesh();
    Result<headless::Mesh> bodice_gpu = headless::create_mesh(d, bodice.vertices, bodice.indices);
    if (!bodice_gpu) return bodice_gpu.error();
    g.bodice = bodice_gpu.value();
    return {};
}

void destroy_scene_gpu(headless::Device& d, SceneGpu& g) {
    for (headless::Mesh& m : g.body) headless::destroy_mesh(d, m);
    headless::destroy_mesh(d, g.bodice);
    headless::destroy_mesh_renderer(d, g.host);
    vulkan::destroy_patch_buffer(d.context(), g.cages);
    vulkan::destroy_renderer(g.renderer);
    g = SceneGpu{};
}

// Everything the window mode holds, created by set_up and released by tear_down.
struct App {
    bool glfw = false;
    GLFWwindow* window = nullptr;
    Input input;
    headless::Device* device = nullptr;
    Swapchain swapchain;
    FrameSlots slots;
    SceneGpu gpu;
    Sleeve sleeve;
};

Status open_window(App& app) {
    if (!glfwInit()) {
        return Error{ErrorCode::unsupported,
                     "GLFW could not start (no display?); run without --window for the headless scene"};
    }
    app.glfw = true;
    if (!glfwVulkanSupported()) return Error{ErrorCode::unsupported, "GLFW finds no Vulkan loader"};
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    app.window = glfwCreateWindow(1280, 720, "Gregfold: shoulder", nullptr, nullptr);
    if (!app.window) return Error{ErrorCode::unsupported, "cannot open a window"};
    glfwSetWindowUserPointer(app.window, &app.input);
    glfwSetKeyCallback(app.window, on_key);
    glfwSetMouseButtonCallback(app.window, on_button);
    glfwSetCursorPosCallback(app.window, on_cursor);
    glfwSetScrollCallback(app.window, on_scroll);
    return {};
}

// The host's device, with what presenting to this window needs: GLFW's
// instance extensions, the window's surface, a queue that presents to it, and
// VK_KHR_swapchain. Validation messages are also printed as they come.
Result<headless::Device*> create_window_device(GLFWwindow* window, bool validate) {
    headless::DeviceOptions options;
    options.validation = validate;
    options.print_messages = true;
    options.application_name = "gregfold-shoulder";
    std::uint32_t count = 0;
    const char** extensions = glfwGetRequiredInstanceExtensions(&count);
    options.instance_extensions.assign(extensions, extensions + count);
    options.device_extensions = {VK_KHR_SWAPCHAIN_EXTENSION_NAME};
    options.create_surface = [window](VkInstance instance, VkSurfaceKHR& surface) -> Status {
        HOST_VK_TRY(glfwCreateWindowSurface(instance, window, nullptr, &surface));
        return {};
    };
    return headless::create_device(options);
}

Status set_up(App& app, bool validate) {
    HOST_TRY(open_window(app));
    Result<headless::Device*> device = create_window_device(app.window, validate);
    if (!device) return device.error();
    app.device = device.value();
    HOST_TRY(create_swapchain(*app.device, app.window, app.swapchain));
    HOST_TRY(create_frame_slots(*app.device, app.slots));
    HOST_TRY(create_scene_gpu(*app.device, app.swapchain.format, app.gpu));
    Result<Sleeve> sleeve = make_sleeve(sleeve_desc());
    if (!sleeve) return sleeve.error();
    app.sleeve = std::move(sleeve.value());
    std::printf("shoulder --window on %s: drag to orbit, Up/Down the arm, Space animate, W C O S, +/- level, Esc\n",
                app.device->name.c_str());
    return {};
}

void tear_down(App& app) {
    if (app.device) {
        vkDeviceWaitIdle(app.device->device);
        destroy_scene_gpu(*app.device, app.gpu);
        destroy_frame_slots(app.device->device, app.slots);
        destroy_swapchain(app.device->device, app.swapchain);
        if (app.swapchain.handle) vkDestroySwapchainKHR(app.device->device, app.swapchain.handle, nullptr);
        headless::destroy_device(app.device); // and the surface
        app.device = nullptr;
    }
    if (app.window) glfwDestroyWindow(app.window);
    if (app.glfw) glfwTerminate();
}

// The next swapchain image for this slot; false when the swapchain was out of
// date and has been recreated (the frame starts again).
Result<bool> acquire_image(App& app, std::uint32_t slot, std::uint32_t& image) {
    const VkResult acquire = vkAcquireNextImageKHR(app.device->device, app.swapchain.handle, UINT64_MAX,
                                                   app.slots.acquired[slot], VK_NULL_HANDLE, &image);
    if (acquire == VK_ERROR_OUT_OF_DATE_KHR) {
        HOST_TRY(recreate_swapchain(*app.device, app.window, app.swapchain));
        return false;
    }
    if (acquire != VK_SUCCESS && acquire != VK_SUBOPTIMAL_KHR) {
        return headless::detail::vk_error("vkAcquireNextImageKHR", acquire);
    }
    return true;
}

// The per-frame CPU module: the arm, the fold, the upload, the body.
Result<SleeveUpdate> update_scene(App& app, double seconds, std::uint64_t frame, std::uint32_t slot, double& update_us) {
    Input& in = app.input;
    if (in.animate) in.raise = 90.0 * (1.0 - std::cos(0.6 * seconds));
    if (in.rebuild_sleeve) {
        SleeveDesc d = sleeve_desc();
        d.seam_correction = in.seam_correction;
        Result<Sleeve> rebuilt = make_sleeve(d);
        if (!rebuilt) return rebuilt.error();
        app.sleeve = std::move(rebuilt.value());
        in.rebuild_sleeve = false;
    }
    const auto u0 = Clock::now();
    Result<SleeveUpdate> u = update_sleeve(app.sleeve, pose_of(in.raise), in.raise / 180.0);
    update_us = std::chrono::duration<double, std::micro>(Clock::now() - u0).count();
    if (!u) return u.error();
    HOST_TRY(vulkan::upload(*app.gpu.cages, frame, app.sleeve.network.patches));
    headless::update_mesh(app.gpu.body[slot], body_mesh(in.raise).vertices);
    return u;
}

// The orbit camera about the shoulder, and the views the keys toggle.
vulkan::DrawSettings draw_settings(const Input& in, VkExtent2D extent, bool wireframe_supported) {
    const glm::vec3 target = kShoulderJoint + glm::vec3(-1.0f, -0.5f, 0.0f);
    const glm::vec3 eye = target + float(in.distance) * glm::vec3(std::sin(in.yaw) * std::cos(in.pitch), std::sin(in.pitch),
                                                                 std::cos(in.yaw) * std::cos(in.pitch));
    vulkan::DrawSettings s = view_settings(eye, target, extent.width, extent.height);
    s.tess_level = in.level;
    s.outline = in.outline;
    s.wireframe = in.wireframe && wireframe_supported;
    s.cage = in.cage;
    return s;
}

// Into the slot's command buffer: the swapchain image and depth into their
// attachment layouts, the scene, the image to presentation.
Status record_frame(App& app, std::uint32_t slot, std::uint32_t image, std::uint64_t frame, const vulkan::DrawSettings& s) {
    const Swapchain& sc = app.swapchain;
    VkCommandBuffer cmd = app.slots.cmds[slot];
    HOST_VK_TRY(vkResetCommandBuffer(cmd, 0));
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    HOST_VK_TRY(vkBeginCommandBuffer(cmd, &bi));
    headless::image_barrier(cmd, sc.images[image], VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                            VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, 0,
                            VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT);
    headless::image_barrier(cmd, sc.depth, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                            VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT,
                            VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                            VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT,
                            VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
    headless::begin_rendering(cmd, sc.views[image], sc.depth_view, sc.extent, kBackground);
    const Status drawn =
        draw_scene(cmd, app.gpu.host, app.gpu.body[slot], app.gpu.bodice, *app.gpu.renderer, *app.gpu.cages, frame, s);
    vkCmdEndRendering(cmd);
    if (!drawn) return drawn;
    headless::image_barrier(cmd, sc.images[image], VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                            VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
                            VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, 0);
    HOST_VK_TRY(vkEndCommandBuffer(cmd));
    return {};
}

// Submits the slot's commands (after its image is acquired) and presents the
// image once they are done; a swapchain out of date is recreated.
Status submit_and_present(App& app, std::uint32_t slot, std::uint32_t image) {
    const headless::Device& d = *app.device;
    const VkPipelineStageFlags wait_stage = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.waitSemaphoreCount = 1;
    si.pWaitSemaphores = &app.slots.acquired[slot];
    si.pWaitDstStageMask = &wait_stage;
    si.commandBufferCount = 1;
    si.pCommandBuffers = &app.slots.cmds[slot];
    si.signalSemaphoreCount = 1;
    si.pSignalSemaphores = &app.swapchain.rendered[image];
    HOST_VK_TRY(vkQueueSubmit(d.queue, 1, &si, app.slots.fences[slot]));
    VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
    pi.waitSemaphoreCount = 1;
    pi.pWaitSemaphores = &app.swapchain.rendered[image];
    pi.swapchainCount = 1;
    pi.pSwapchains = &app.swapchain.handle;
    pi.pImageIndices = &image;
    const VkResult presented = vkQueuePresentKHR(d.queue, &pi);
    if (presented == VK_ERROR_OUT_OF_DATE_KHR || presented == VK_SUBOPTIMAL_KHR) {
        return recreate_swapchain(d, app.window, app.swapchain);
    }
    if (presented != VK_SUCCESS) return headless::detail::vk_error("vkQueuePresentKHR", presented);
    return {};
}

Status report_frame(const App& app, std::uint64_t frame, double update_us, const SleeveUpdate& u) {
    Result<double> g1 = max_g1_error_degrees(app.sleeve.network);
    if (!g1) return g1.error();
    const Input& in = app.input;
    std::printf("frame %llu: raise %.0f deg, level %s, CPU update %.0f us, G1 %.2e deg, area drift %.3f%%%s\n",
                static_cast<unsigned long long>(frame), in.raise,
                in.level == 0.0f ? "adaptive" : std::to_string(int(in.level)).c_str(), update_us, g1.value(),
                100.0 * u.area_drift, in.seam_correction ? "" : " (seam correction off)");
    std::fflush(stdout);
    return {};
}

// One frame: wait for its slot, acquire, update, record, submit, present.
// Returns false when it started again on a recreated swapchain (no frame).
Result<bool> play_frame(App& app, Clock::time_point start, std::uint64_t frame, double& update_us, SleeveUpdate& u) {
    const std::uint32_t slot = std::uint32_t(frame % kFrames);
    HOST_VK_TRY(vkWaitForFences(app.device->device, 1, &app.slots.fences[slot], VK_TRUE, UINT64_MAX));
    std::uint32_t image = 0;
    Result<bool> acquired = acquire_image(app, slot, image);
    if (!acquired || !acquired.value()) return acquired;
    HOST_VK_TRY(vkResetFences(app.device->device, 1, &app.slots.fences[slot]));
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    Result<SleeveUpdate> updated = update_scene(app, seconds, frame, slot, update_us);
    if (!updated) return updated.error();
    u = updated.value();
    const vulkan::DrawSettings s = draw_settings(app.input, app.swapchain.extent, app.device->features.fill_mode_non_solid);
    HOST_TRY(record_frame(app, slot, image, frame, s));
    HOST_TRY(submit_and_present(app, slot, image));
    return true;
}

// The frame loop, until the window closes or `exit_after` frames; a line of
// figures about once a second and at the last frame.
Status run_frames(App& app, int exit_after, const std::string& keys, std::uint64_t& frame) {
    const Clock::time_point start = Clock::now();
    Clock::time_point last_report = start;
    while (!glfwWindowShouldClose(app.window)) {
        glfwPollEvents();
        press_scripted_key(app.window, keys, frame);
        double update_us = 0.0;
        SleeveUpdate u;
        Result<bool> played = play_frame(app, start, frame, update_us, u);
        if (!played) return played.error();
        if (!played.value()) continue;
        ++frame;
        const Clock::time_point now = Clock::now();
        if (std::chrono::duration<double>(now - last_report).count() > 1.0 || (exit_after && int(frame) == exit_after)) {
            HOST_TRY(report_frame(app, frame, update_us, u));
            last_report = now;
        }
        if (exit_after && int(frame) >= exit_after) break;
    }
    return {};
}

} // namespace

int run_window(int exit_after, bool validate, const std::string& keys) {
    App app;
    std::uint64_t frame = 0;
    Status ran = set_up(app, validate);
    if (ran) ran = run_frames(app, exit_after, keys, frame);
    if (app.device) vkDeviceWaitIdle(app.device->device);
    int status = ran ? 0 : 1;
    if (!ran) std::fprintf(stderr, "shoulder --window: %s\n", ran.error().message.c_str());
    if (ran && validate && !app.device->messages.empty()) {
        std::fprintf(stderr, "shoulder --window: %zu validation messages\n", app.device->messages.size());
        status = 1;
    }
    tear_down(app);
    if (status == 0) std::printf("shoulder --window: %llu frames, closed cleanly\n", static_cast<unsigned long long>(frame));
    return status;
}

} // namespace shoulder
