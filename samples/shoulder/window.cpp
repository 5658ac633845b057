// shoulder --window: the scene in a GLFW window, drawn through a swapchain,
// the keys (window_keys.h) listed in a help overlay drawn with the host's
// mesh renderer and a built-in bitmap font (bitmap_font.h), over a status line.
//
// Here the sample is the host: it owns the instance, device, swapchain and
// frame loop, and hands gregfold::vulkan the borrowed handles, exactly as an
// engine would. The instance and device are the host's (host/device.h),
// asked for the window's surface and the swapchain extension.
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include <gregfold/network.h>
#include <gregfold/vulkan/renderer.h>

#include "bitmap_font.h"
#include "device.h"
#include "image_io.h"
#include "mesh_renderer.h"
#include "options.h"
#include "overlay.h"
#include "render_target.h"
#include "resources.h"
#include "scene.h"
#include "vk_check.h"
#include "window_garment.h"
#include "window_keys.h"

namespace shoulder {
namespace {

using Clock = std::chrono::steady_clock;

constexpr std::uint32_t kFrames = 2; // frames in flight

// Where the orbit camera is: R returns it here. Near the headless run's
// three-quarter view (main.cpp, kThreeQuarterAzimuth: 35 degrees from the
// front towards the body's other side, 12 up, a 28 degree lens), but 28
// degrees round (yaw -0.489), from 32 away so the raised hand stays in the
// 16:9 window, panned so the figure stands clear of the help panel on the
// left.
struct Camera {
    double yaw = -0.489, pitch = 0.209, distance = 32.0;
    double pan_x = -4.0, pan_y = 0.0; // the target moved along the view's right and up, world units
};
constexpr float kFieldOfViewDeg = 28.0f;

struct Input {
    Camera camera;
    double raise = 60.0;
    bool animate = true, fold = true, wireframe = false, cage = false, outline = true;
    bool help = true; // the overlay of keys, shown at start
    vulkan::Shading shading = vulkan::Shading::cel;
    float level = 16.0f;
    bool orbiting = false, panning = false;
    double last_x = 0.0, last_y = 0.0;
};

// A pan step of the keys: this share of the camera's distance.
constexpr double kPanStep = 0.04;

// The keys that change the view, the camera and the arm (window_keys.h lists them).
void on_key(GLFWwindow* w, int key, int, int action, int) {
    if (action != GLFW_PRESS && action != GLFW_REPEAT) return;
    auto* in = static_cast<Input*>(glfwGetWindowUserPointer(w));
    Camera& cam = in->camera;
    const double pan = kPanStep * cam.distance;
    switch (key) {
    case GLFW_KEY_ESCAPE: case GLFW_KEY_Q: glfwSetWindowShouldClose(w, GLFW_TRUE); break;
    case GLFW_KEY_H: in->help = !in->help; break;
    case GLFW_KEY_R: cam = Camera{}; break;
    case GLFW_KEY_LEFT: cam.yaw += 0.1; break;
    case GLFW_KEY_RIGHT: cam.yaw -= 0.1; break;
    case GLFW_KEY_I: cam.pan_y += pan; break;
    case GLFW_KEY_K: cam.pan_y -= pan; break;
    case GLFW_KEY_J: cam.pan_x -= pan; break;
    case GLFW_KEY_L: cam.pan_x += pan; break;
    case GLFW_KEY_UP: in->raise = std::min(180.0, in->raise + 5.0); in->animate = false; break;
    case GLFW_KEY_DOWN: in->raise = std::max(0.0, in->raise - 5.0); in->animate = false; break;
    case GLFW_KEY_SPACE: in->animate = !in->animate; break;
    case GLFW_KEY_F: in->fold = !in->fold; break;
    case GLFW_KEY_1: in->shading = vulkan::Shading::cel; break;
    case GLFW_KEY_2: in->shading = vulkan::Shading::normals; break;
    case GLFW_KEY_3: in->shading = vulkan::Shading::uv; break;
    case GLFW_KEY_4: in->shading = vulkan::Shading::patch_id; break;
    case GLFW_KEY_W: in->wireframe = !in->wireframe; break;
    case GLFW_KEY_C: in->cage = !in->cage; break;
    case GLFW_KEY_O: in->outline = !in->outline; break;
    case GLFW_KEY_EQUAL: case GLFW_KEY_KP_ADD: in->level = std::min(64.0f, in->level == 0.0f ? 4.0f : in->level * 2.0f); break;
    case GLFW_KEY_MINUS: case GLFW_KEY_KP_SUBTRACT: in->level = in->level <= 4.0f ? 0.0f : in->level * 0.5f; break;
    default: break;
    }
}

void on_button(GLFWwindow* w, int button, int action, int) {
    auto* in = static_cast<Input*>(glfwGetWindowUserPointer(w));
    if (button == GLFW_MOUSE_BUTTON_LEFT) in->orbiting = action == GLFW_PRESS;
    if (button == GLFW_MOUSE_BUTTON_RIGHT || button == GLFW_MOUSE_BUTTON_MIDDLE) in->panning = action == GLFW_PRESS;
    glfwGetCursorPos(w, &in->last_x, &in->last_y);
}

void on_cursor(GLFWwindow* w, double x, double y) {
    auto* in = static_cast<Input*>(glfwGetWindowUserPointer(w));
    Camera& cam = in->camera;
    if (in->orbiting) {
        cam.yaw -= 0.008 * (x - in->last_x);
        cam.pitch = std::clamp(cam.pitch + 0.008 * (y - in->last_y), -1.4, 1.4);
    } else if (in->panning) {
        // About as far as the cursor moved on the plane through the target (40 degrees over 720 pixels).
        const double per_pixel = cam.distance * 0.001;
        cam.pan_x -= per_pixel * (x - in->last_x);
        cam.pan_y += per_pixel * (y - in->last_y);
    }
    in->last_x = x;
    in->last_y = y;
}

void on_scroll(GLFWwindow* w, double, double dy) {
    auto* in = static_cast<Input*>(glfwGetWindowUserPointer(w));
    in->camera.distance = std::clamp(in->camera.distance * std::pow(0.9, dy), 4.0, 60.0);
}

// --keys: one character a frame, as if typed (options.cpp's usage lists them).
int scripted_key(char c) {
    switch (c) {
    case '+': return GLFW_KEY_EQUAL;
    case '-': return GLFW_KEY_MINUS;
    case ' ': return GLFW_KEY_SPACE;
    case '^': return GLFW_KEY_UP;
    case 'v': return GLFW_KEY_DOWN;
    case '<': return GLFW_KEY_LEFT;
    case '>': return GLFW_KEY_RIGHT;
    default: return std::toupper(static_cast<unsigned char>(c)); // GLFW's letter and digit keys are their ASCII codes
    }
}

void press_scripted_key(GLFWwindow* w, const std::string& keys, std::uint64_t frame) {
    if (frame >= keys.size()) return;
    on_key(w, scripted_key(keys[frame]), 0, GLFW_PRESS, 0);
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
    bool readable = false; // its images can be copied out (--screenshot)
};

void destroy_swapchain(VkDevice device, Swapchain& sc) {
    for (VkImageView v : sc.views) vkDestroyImageView(device, v, nullptr);
    for (VkSemaphore s : sc.rendered) vkDestroySemaphore(device, s, nullptr);
    if (sc.depth_view) vkDestroyImageView(device, sc.depth_view, nullptr);
    if (sc.depth) vkDestroyImage(device, sc.depth, nullptr);
    if (sc.depth_memory) vkFreeMemory(device, sc.depth_memory, nullptr);
    const VkSwapchainKHR old = sc.handle;
    const bool readable = sc.readable;
    sc = Swapchain{};
    sc.handle = old; // kept for oldSwapchain; destroyed by the caller
    sc.readable = readable;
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
    if (sc.readable) {
        if (!(caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT)) {
            return Error{ErrorCode::unsupported, "--screenshot: this surface's images cannot be copied from"};
        }
        ci.imageUsage |= VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    }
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
// own mesh drawing for the body and the overlay (the meshes rewritten each
// frame, one per frame in flight, while the other may still be drawn).
struct SceneGpu {
    vulkan::Renderer* renderer = nullptr;
    vulkan::PatchBuffer* cages = nullptr;
    headless::MeshRenderer host;
    headless::Mesh body[kFrames];
    headless::Mesh bodice; // on the torso: never rewritten
    headless::Mesh hair;   // hair and eyes, on the torso: never rewritten
    headless::Mesh status_backdrop, help_backdrop, help_text;
    headless::Mesh status[kFrames];
    headless::MeshData status_cpu; // the status line being written (its storage reused)
};

Status create_host_mesh(headless::Device& d, const headless::MeshData& data, headless::Mesh& into) {
    Result<headless::Mesh> mesh = headless::create_mesh(d, data.vertices, data.indices);
    if (!mesh) return mesh.error();
    into = mesh.value();
    return {};
}

Status create_overlay_gpu(headless::Device& d, SceneGpu& g) {
    const OverlayMeshes overlay = overlay_meshes();
    HOST_TRY(create_host_mesh(d, overlay.status_backdrop, g.status_backdrop));
    HOST_TRY(create_host_mesh(d, overlay.help_backdrop, g.help_backdrop));
    HOST_TRY(create_host_mesh(d, overlay.help_text, g.help_text));
    status_text("", g.status_cpu);
    for (headless::Mesh& m : g.status) HOST_TRY(create_host_mesh(d, g.status_cpu, m));
    return {};
}

// `patches`: the most the garment uploads a frame.
Status create_scene_gpu(headless::Device& d, VkFormat color_format, std::uint32_t patches, SceneGpu& g) {
    vulkan::RendererCreateInfo ri;
    ri.context = d.context();
    ri.features = d.features;
    ri.color_format = color_format;
    ri.depth_format = VK_FORMAT_D32_SFLOAT;
    Result<vulkan::Renderer*> renderer = vulkan::create_renderer(ri);
    if (!renderer) return renderer.error();
    g.renderer = renderer.value();
    Result<vulkan::PatchBuffer*> cages = vulkan::create_patch_buffer(d.context(), {patches, kFrames});
    if (!cages) return cages.error();
    g.cages = cages.value();
    Result<headless::MeshRenderer> host = headless::create_mesh_renderer(d, color_format, VK_FORMAT_D32_SFLOAT, true);
    if (!host) return host.error();
    g.host = host.value();
    for (headless::Mesh& m : g.body) HOST_TRY(create_host_mesh(d, body_mesh(0.0), m));
    HOST_TRY(create_host_mesh(d, bodice_mesh(), g.bodice));
    HOST_TRY(create_host_mesh(d, hair_mesh(), g.hair));
    return create_overlay_gpu(d, g);
}

void destroy_scene_gpu(headless::Device& d, SceneGpu& g) {
    for (headless::Mesh& m : g.body) headless::destroy_mesh(d, m);
    for (headless::Mesh& m : g.status) headless::destroy_mesh(d, m);
    for (headless::Mesh* m : {&g.bodice, &g.hair, &g.status_backdrop, &g.help_backdrop, &g.help_text}) headless::destroy_mesh(d, *m);
    headless::destroy_mesh_renderer(d, g.host);
    vulkan::destroy_patch_buffer(g.cages);
    vulkan::destroy_renderer(g.renderer);
    g = SceneGpu{};
}

// --screenshot: the last frame's swapchain image, copied into a host buffer.
struct Screenshot {
    std::filesystem::path path;
    std::uint64_t frame = 0; // the frame whose image is copied
    headless::Buffer pixels;
    VkExtent2D extent{};
    bool taken = false;
};

// Everything the window mode holds, created by set_up and released by tear_down.
struct App {
    bool glfw = false;
    GLFWwindow* window = nullptr;
    Input input;
    headless::Device* device = nullptr;
    Swapchain swapchain;
    FrameSlots slots;
    SceneGpu gpu;
    SampleGarment garment;
    Screenshot screenshot;
};

Status open_window(App& app) {
    if (!glfwInit()) {
        return Error{ErrorCode::unsupported,
                     "GLFW could not start (no display?); run without --window for the headless scene"};
    }
    app.glfw = true;
    if (!glfwVulkanSupported()) return Error{ErrorCode::unsupported, "GLFW finds no Vulkan loader"};
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    app.window = glfwCreateWindow(1280, 720, "Gregfold: shoulder (H: keys)", nullptr, nullptr);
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

Status set_up(App& app, const Options& opt) {
    Result<SampleGarment> garment =
        opt.garment.empty() ? make_sleeve_garment() : import_garment_on_body(opt.garment, placement_options(opt));
    if (!garment) return garment.error();
    app.garment = std::move(garment.value());
    for (const std::string& line : app.garment.placement) std::printf("shoulder --window: %s\n", line.c_str());
    if (!opt.garment.empty()) {
        Result<GarmentFrame> rest = update_sample_garment(app.garment, 0.0, true);
        if (!rest) return Error{rest.error().code, "the garment at rest: " + rest.error().message};
        std::printf("shoulder --window: %s\n", describe(measure_on_arm(app.garment.garment.network, 0.0)).c_str());
    }
    HOST_TRY(open_window(app));
    Result<headless::Device*> device = create_window_device(app.window, opt.validate);
    if (!device) return device.error();
    app.device = device.value();
    app.swapchain.readable = !opt.screenshot.empty();
    HOST_TRY(create_swapchain(*app.device, app.window, app.swapchain));
    HOST_TRY(create_frame_slots(*app.device, app.slots));
    const auto patches = std::uint32_t(app.garment.garment.rest.patches.size());
    HOST_TRY(create_scene_gpu(*app.device, app.swapchain.format, patches, app.gpu));
    if (!opt.screenshot.empty()) {
        app.screenshot.path = opt.screenshot;
        app.screenshot.frame = std::uint64_t(opt.exit_after - 1);
    }
    std::printf("shoulder --window on %s: %s; H lists the keys\n", app.device->name.c_str(),
                app.garment.description.c_str());
    return {};
}

void tear_down(App& app) {
    if (app.device) {
        vkDeviceWaitIdle(app.device->device);
        headless::destroy_buffer(*app.device, app.screenshot.pixels);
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

const char* shading_name(vulkan::Shading s) {
    switch (s) {
    case vulkan::Shading::normals: return "normals";
    case vulkan::Shading::uv: return "uv";
    case vulkan::Shading::patch_id: return "patch id";
    default: return "cel";
    }
}

// The status line: the arm, the views, and this frame's figures.
void write_status(App& app, std::uint32_t slot, const GarmentFrame& f, double update_us) {
    const Input& in = app.input;
    char line[kStatusChars + 1];
    std::snprintf(line, sizeof(line), "raise %3.0f deg  fold %s  level %s  %s  G1 %.1e deg  area %+.2f%%  update %.0f us",
                  in.raise, in.fold ? "on" : "off", in.level == 0.0f ? "adapt" : std::to_string(int(in.level)).c_str(),
                  shading_name(in.shading), f.max_g1_error_degrees, f.area_drift_percent, update_us);
    status_text(line, app.gpu.status_cpu);
    headless::update_mesh(app.gpu.status[slot], app.gpu.status_cpu.vertices);
}

// The per-frame CPU module: the arm, the garment, the upload, the body, the status line.
Result<GarmentFrame> update_scene(App& app, double seconds, std::uint64_t frame, std::uint32_t slot, double& update_us) {
    Input& in = app.input;
    if (in.animate) in.raise = 90.0 * (1.0 - std::cos(0.6 * seconds));
    const auto u0 = Clock::now();
    Result<GarmentFrame> u = update_sample_garment(app.garment, in.raise, in.fold);
    update_us = std::chrono::duration<double, std::micro>(Clock::now() - u0).count();
    if (!u) return u.error();
    HOST_TRY(upload_cages(*app.gpu.cages, frame, app.garment.garment.network.patches));
    headless::update_mesh(app.gpu.body[slot], body_mesh(in.raise).vertices);
    write_status(app, slot, u.value(), update_us);
    return u;
}

// The orbit camera about the shoulder (moved by the pan along the view's
// right and up), and the views the keys toggle.
vulkan::DrawSettings draw_settings(const Input& in, VkExtent2D extent, bool wireframe_supported) {
    const Camera& c = in.camera;
    const glm::vec3 toward_eye(std::sin(c.yaw) * std::cos(c.pitch), std::sin(c.pitch), std::cos(c.yaw) * std::cos(c.pitch));
    const glm::vec3 right = glm::normalize(glm::cross(glm::vec3(0.0f, 1.0f, 0.0f), toward_eye));
    const glm::vec3 up = glm::cross(toward_eye, right);
    const glm::vec3 target = kShoulderJoint + glm::vec3(0.6f, -0.5f, 0.0f) + float(c.pan_x) * right + float(c.pan_y) * up;
    vulkan::DrawSettings s =
        view_settings(target + float(c.distance) * toward_eye, target, extent.width, extent.height, kFieldOfViewDeg);
    s.tess_level = in.level;
    s.shading = in.shading;
    s.outline = in.outline && in.shading == vulkan::Shading::cel;
    s.wireframe = in.wireframe && wireframe_supported;
    s.cage = in.cage;
    return s;
}

// Over the scene, in pixels: the status line, and the help when shown.
void draw_overlay(VkCommandBuffer cmd, const App& app, std::uint32_t slot) {
    const SceneGpu& g = app.gpu;
    const VkExtent2D e = app.swapchain.extent;
    const glm::mat4 pixels = pixel_projection(e.width, e.height);
    const glm::vec3 facing{0.0f, 0.0f, 1.0f}, ink{0.10f, 0.10f, 0.13f}, paper{0.96f, 0.95f, 0.90f};
    headless::draw_mesh(cmd, g.host, g.status_backdrop, pixels, ink, facing, e.width, e.height);
    headless::draw_mesh(cmd, g.host, g.status[slot], pixels, paper, facing, e.width, e.height);
    if (!app.input.help) return;
    headless::draw_mesh(cmd, g.host, g.help_backdrop, pixels, ink, facing, e.width, e.height);
    headless::draw_mesh(cmd, g.host, g.help_text, pixels, paper, facing, e.width, e.height);
}

// After the frame is drawn (the image in the colour attachment layout): the
// image into `shot`'s buffer, left in the transfer source layout.
Status copy_for_screenshot(App& app, VkCommandBuffer cmd, VkImage image) {
    Screenshot& shot = app.screenshot;
    const VkExtent2D e = app.swapchain.extent;
    if (!shot.pixels.buffer) {
        Result<headless::Buffer> b = headless::create_buffer(*app.device, VkDeviceSize(e.width) * e.height * 4,
                                                             VK_BUFFER_USAGE_TRANSFER_DST_BIT);
        if (!b) return b.error();
        shot.pixels = b.value();
    }
    headless::image_barrier(cmd, image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                            VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
                            VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {e.width, e.height, 1};
    vkCmdCopyImageToBuffer(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, shot.pixels.buffer, 1, &region);
    VkMemoryBarrier to_host{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    to_host.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    to_host.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &to_host, 0, nullptr, 0,
                         nullptr);
    shot.extent = e;
    shot.taken = true;
    return {};
}

// The copied image as RGBA PNG (the swapchain's B8G8R8A8 swizzled), once the GPU is idle.
Status write_screenshot(const App& app) {
    const Screenshot& shot = app.screenshot;
    if (shot.path.empty()) return {};
    if (!shot.taken) {
        return Error{ErrorCode::invalid_argument,
                     "--screenshot: the window closed before frame " + std::to_string(shot.frame + 1)};
    }
    headless::Image img;
    img.width = shot.extent.width;
    img.height = shot.extent.height;
    img.rgba.resize(std::size_t(img.width) * img.height * 4);
    std::memcpy(img.rgba.data(), shot.pixels.mapped, img.rgba.size());
    const bool bgra = app.swapchain.format == VK_FORMAT_B8G8R8A8_UNORM || app.swapchain.format == VK_FORMAT_B8G8R8A8_SRGB;
    for (std::size_t i = 0; i < img.rgba.size(); i += 4) {
        if (bgra) std::swap(img.rgba[i], img.rgba[i + 2]);
        img.rgba[i + 3] = 255;
    }
    HOST_TRY(headless::write_png(shot.path, img));
    std::printf("shoulder --window: wrote %s\n", shot.path.string().c_str());
    return {};
}

// Into the slot's command buffer: the swapchain image and depth into their
// attachment layouts, the scene, the overlay, the image to presentation
// (through a copy for --screenshot on its frame).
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
        draw_scene(cmd, app.gpu.host, app.gpu.body[slot], app.gpu.bodice, *app.gpu.renderer, *app.gpu.cages, frame, s, &app.gpu.hair);
    if (drawn) draw_overlay(cmd, app, slot);
    vkCmdEndRendering(cmd);
    if (!drawn) return drawn;
    VkImageLayout layout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    VkPipelineStageFlags stage = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    VkAccessFlags access = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    if (!app.screenshot.path.empty() && frame == app.screenshot.frame) {
        HOST_TRY(copy_for_screenshot(app, cmd, sc.images[image]));
        layout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
        stage = VK_PIPELINE_STAGE_TRANSFER_BIT;
        access = 0; // a read: nothing to make available
    }
    headless::image_barrier(cmd, sc.images[image], VK_IMAGE_ASPECT_COLOR_BIT, layout, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, stage,
                            access, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, 0);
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

void report_frame(const App& app, std::uint64_t frame, double update_us, const GarmentFrame& u) {
    const Input& in = app.input;
    // The runtime samples only patches whose hull comes within the clearance of the body.
    char nearest[48] = "no patch near the body";
    if (std::isfinite(u.min_surface_clearance)) std::snprintf(nearest, sizeof(nearest), "%.4f", u.min_surface_clearance);
    std::printf("frame %llu: raise %.0f deg, level %s, %s, CPU update %.0f us, G1 %.2e deg, area drift %.3f%%, nearest "
                "surface sample %s%s\n",
                static_cast<unsigned long long>(frame), in.raise,
                in.level == 0.0f ? "adaptive" : std::to_string(int(in.level)).c_str(), shading_name(in.shading), update_us,
                u.max_g1_error_degrees, u.area_drift_percent, nearest, in.fold ? "" : " (fold off)");
    std::fflush(stdout);
}

// One frame: wait for its slot, acquire, update, record, submit, present.
// Returns false when it started again on a recreated swapchain (no frame).
Result<bool> play_frame(App& app, Clock::time_point start, std::uint64_t frame, double& update_us, GarmentFrame& u) {
    const std::uint32_t slot = std::uint32_t(frame % kFrames);
    HOST_VK_TRY(vkWaitForFences(app.device->device, 1, &app.slots.fences[slot], VK_TRUE, UINT64_MAX));
    std::uint32_t image = 0;
    Result<bool> acquired = acquire_image(app, slot, image);
    if (!acquired || !acquired.value()) return acquired;
    HOST_VK_TRY(vkResetFences(app.device->device, 1, &app.slots.fences[slot]));
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    Result<GarmentFrame> updated = update_scene(app, seconds, frame, slot, update_us);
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
        GarmentFrame u;
        Result<bool> played = play_frame(app, start, frame, update_us, u);
        if (!played) return played.error();
        if (!played.value()) continue;
        ++frame;
        const Clock::time_point now = Clock::now();
        if (std::chrono::duration<double>(now - last_report).count() > 1.0 || (exit_after && int(frame) == exit_after)) {
            report_frame(app, frame, update_us, u);
            last_report = now;
        }
        if (exit_after && int(frame) >= exit_after) break;
    }
    return {};
}

} // namespace

int run_window(const Options& opt) {
    App app;
    std::uint64_t frame = 0;
    Status ran = set_up(app, opt);
    if (ran) ran = run_frames(app, opt.exit_after, opt.keys, frame);
    if (app.device) vkDeviceWaitIdle(app.device->device);
    if (ran) ran = write_screenshot(app);
    int status = ran ? 0 : 1;
    if (!ran) std::fprintf(stderr, "shoulder --window: %s\n", ran.error().message.c_str());
    if (ran && opt.validate && !app.device->messages.empty()) {
        std::fprintf(stderr, "shoulder --window: %zu validation messages\n", app.device->messages.size());
        status = 1;
    }
    tear_down(app);
    if (status == 0) std::printf("shoulder --window: %llu frames, closed cleanly\n", static_cast<unsigned long long>(frame));
    return status;
}

} // namespace shoulder
