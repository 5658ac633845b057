// An engine that loads Vulkan through volk (https://github.com/zeux/volk):
// this binary compiles volk.c, is built with VK_NO_PROTOTYPES and does not
// link the Vulkan loader (volk dlopens it; Volk.TestBinaryDoesNotNeedTheVulkanLoader
// checks the binary's NEEDED entries). It makes its own instance and device
// through volk, with the validation layer and a messenger that fails the test
// on any message, hands Gregfold volk's vkGetInstanceProcAddr, draws a patch
// into an offscreen image and reads it back. It uses nothing of host/, which
// links the loader.
#include <volk.h>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include <gregfold/patch.h>
#include <gregfold/vulkan/patch_buffer.h>
#include <gregfold/vulkan/renderer.h>

using namespace gregfold;

namespace {

constexpr std::uint32_t kSize = 64;
constexpr VkFormat kFormat = VK_FORMAT_R8G8B8A8_UNORM;
const glm::vec3 kCloth{0.85f, 0.35f, 0.40f};

std::vector<std::string> g_messages;

VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT, VkDebugUtilsMessageTypeFlagsEXT,
                                          const VkDebugUtilsMessengerCallbackDataEXT* data, void*) {
    g_messages.emplace_back(data && data->pMessage ? data->pMessage : "(no text)");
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

#define VK_OK(call) ASSERT_EQ((call), VK_SUCCESS) << #call

// The engine's side: an instance, device, queue, image and readback buffer,
// every Vulkan call through volk's function pointers.
class Volk : public ::testing::Test {
protected:
    void SetUp() override {
        ASSERT_EQ(volkInitialize(), VK_SUCCESS) << "volk found no Vulkan loader";
        ASSERT_TRUE(has_layer("VK_LAYER_KHRONOS_validation")) << "install vulkan-validationlayers";
        ASSERT_NO_FATAL_FAILURE(make_instance());
        ASSERT_NO_FATAL_FAILURE(make_device());
        ASSERT_NO_FATAL_FAILURE(make_image());
    }
    void TearDown() override {
        if (device) vkDeviceWaitIdle(device);
        if (pool) vkDestroyCommandPool(device, pool, nullptr);
        if (fence) vkDestroyFence(device, fence, nullptr);
        if (view) vkDestroyImageView(device, view, nullptr);
        if (image) vkDestroyImage(device, image, nullptr);
        if (readback) vkDestroyBuffer(device, readback, nullptr);
        for (VkDeviceMemory m : {image_memory, readback_memory}) {
            if (m) vkFreeMemory(device, m, nullptr);
        }
        if (device) vkDestroyDevice(device, nullptr);
        if (messenger) vkDestroyDebugUtilsMessengerEXT(instance, messenger, nullptr);
        if (instance) vkDestroyInstance(instance, nullptr);
        for (const std::string& m : g_messages) ADD_FAILURE() << "validation: " << m;
        g_messages.clear();
    }

    void make_instance() {
        VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
        app.pApplicationName = "gregfold-volk-test";
        app.apiVersion = VK_API_VERSION_1_3;
        const char* layer = "VK_LAYER_KHRONOS_validation";
        const char* extensions[] = {VK_EXT_DEBUG_UTILS_EXTENSION_NAME, VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME};
        VkDebugUtilsMessengerCreateInfoEXT mi{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
        mi.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
        mi.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                         VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
        mi.pfnUserCallback = on_message;
        const VkValidationFeatureEnableEXT sync = VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT;
        VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
        features.pNext = &mi;
        features.enabledValidationFeatureCount = 1;
        features.pEnabledValidationFeatures = &sync;
        VkInstanceCreateInfo ci{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
        ci.pNext = &features;
        ci.pApplicationInfo = &app;
        ci.enabledLayerCount = 1;
        ci.ppEnabledLayerNames = &layer;
        ci.enabledExtensionCount = 2;
        ci.ppEnabledExtensionNames = extensions;
        VK_OK(vkCreateInstance(&ci, nullptr, &instance));
        volkLoadInstance(instance);
        VK_OK(vkCreateDebugUtilsMessengerEXT(instance, &mi, nullptr, &messenger));
    }

    void make_device() {
        std::uint32_t n = 0;
        vkEnumeratePhysicalDevices(instance, &n, nullptr);
        std::vector<VkPhysicalDevice> devices(n);
        vkEnumeratePhysicalDevices(instance, &n, devices.data());
        for (VkPhysicalDevice pd : devices) {
            VkPhysicalDeviceProperties props;
            vkGetPhysicalDeviceProperties(pd, &props);
            VkPhysicalDeviceFeatures f;
            vkGetPhysicalDeviceFeatures(pd, &f);
            if (props.apiVersion >= VK_API_VERSION_1_3 && f.tessellationShader) {
                physical_device = pd;
                break;
            }
        }
        ASSERT_NE(physical_device, VK_NULL_HANDLE) << "no Vulkan 1.3 device with tessellation shaders";
        std::uint32_t families = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(physical_device, &families, nullptr);
        std::vector<VkQueueFamilyProperties> props(families);
        vkGetPhysicalDeviceQueueFamilyProperties(physical_device, &families, props.data());
        while (queue_family < families && !(props[queue_family].queueFlags & VK_QUEUE_GRAPHICS_BIT)) ++queue_family;
        ASSERT_LT(queue_family, families) << "no graphics queue";
        const float priority = 1.0f;
        VkDeviceQueueCreateInfo qi{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
        qi.queueFamilyIndex = queue_family;
        qi.queueCount = 1;
        qi.pQueuePriorities = &priority;
        VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
        f13.dynamicRendering = VK_TRUE;
        VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
        f2.pNext = &f13;
        f2.features.tessellationShader = VK_TRUE;
        VkDeviceCreateInfo di{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
        di.pNext = &f2;
        di.queueCreateInfoCount = 1;
        di.pQueueCreateInfos = &qi;
        VK_OK(vkCreateDevice(physical_device, &di, nullptr, &device));
        volkLoadDevice(device);
        vkGetDeviceQueue(device, queue_family, 0, &queue);
        VkCommandPoolCreateInfo pi{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
        pi.queueFamilyIndex = queue_family;
        VK_OK(vkCreateCommandPool(device, &pi, nullptr, &pool));
        VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
        ai.commandPool = pool;
        ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        ai.commandBufferCount = 1;
        VK_OK(vkAllocateCommandBuffers(device, &ai, &cmd));
        VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        VK_OK(vkCreateFence(device, &fi, nullptr, &fence));
    }

    std::uint32_t memory_type(std::uint32_t bits, VkMemoryPropertyFlags wanted) {
        VkPhysicalDeviceMemoryProperties props;
        vkGetPhysicalDeviceMemoryProperties(physical_device, &props);
        for (std::uint32_t i = 0; i < props.memoryTypeCount; ++i) {
            if ((bits & (1u << i)) && (props.memoryTypes[i].propertyFlags & wanted) == wanted) return i;
        }
        ADD_FAILURE() << "no memory type with properties " << wanted;
        return 0;
    }

    void make_image() {
        VkImageCreateInfo ii{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
        ii.imageType = VK_IMAGE_TYPE_2D;
        ii.format = kFormat;
        ii.extent = {kSize, kSize, 1};
        ii.mipLevels = 1;
        ii.arrayLayers = 1;
        ii.samples = VK_SAMPLE_COUNT_1_BIT;
        ii.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
        VK_OK(vkCreateImage(device, &ii, nullptr, &image));
        VkMemoryRequirements req;
        vkGetImageMemoryRequirements(device, image, &req);
        VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
        ai.allocationSize = req.size;
        ai.memoryTypeIndex = memory_type(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
        VK_OK(vkAllocateMemory(device, &ai, nullptr, &image_memory));
        VK_OK(vkBindImageMemory(device, image, image_memory, 0));
        VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
        vi.image = image;
        vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
        vi.format = kFormat;
        vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        VK_OK(vkCreateImageView(device, &vi, nullptr, &view));

        VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
        bi.size = VkDeviceSize(kSize) * kSize * 4;
        bi.usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT;
        VK_OK(vkCreateBuffer(device, &bi, nullptr, &readback));
        vkGetBufferMemoryRequirements(device, readback, &req);
        ai.allocationSize = req.size;
        ai.memoryTypeIndex = memory_type(req.memoryTypeBits, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT |
                                                                 VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
        VK_OK(vkAllocateMemory(device, &ai, nullptr, &readback_memory));
        VK_OK(vkBindBufferMemory(device, readback, readback_memory, 0));
    }

    // Clears the image, records `draw` inside dynamic rendering, copies the
    // image to the readback buffer, submits and waits.
    template <class Draw>
    void render(Draw&& draw) {
        VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
        bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
        VK_OK(vkBeginCommandBuffer(cmd, &bi));
        VkImageMemoryBarrier to_attachment{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
        to_attachment.dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
        to_attachment.oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
        to_attachment.newLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        to_attachment.srcQueueFamilyIndex = to_attachment.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
        to_attachment.image = image;
        to_attachment.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, 0, 0,
                             nullptr, 0, nullptr, 1, &to_attachment);
        VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        color.imageView = view;
        color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        color.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
        color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
        ri.renderArea = {{0, 0}, {kSize, kSize}};
        ri.layerCount = 1;
        ri.colorAttachmentCount = 1;
        ri.pColorAttachments = &color;
        vkCmdBeginRendering(cmd, &ri);
        draw(cmd);
        vkCmdEndRendering(cmd);
        VkImageMemoryBarrier to_copy = to_attachment;
        to_copy.srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
        to_copy.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
        to_copy.oldLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        to_copy.newLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
        vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0,
                             nullptr, 0, nullptr, 1, &to_copy);
        VkBufferImageCopy region{};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {kSize, kSize, 1};
        vkCmdCopyImageToBuffer(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback, 1, &region);
        VkBufferMemoryBarrier to_host{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER};
        to_host.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
        to_host.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
        to_host.srcQueueFamilyIndex = to_host.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
        to_host.buffer = readback;
        to_host.size = VK_WHOLE_SIZE;
        vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 0, nullptr, 1, &to_host, 0,
                             nullptr);
        VK_OK(vkEndCommandBuffer(cmd));
        VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
        si.commandBufferCount = 1;
        si.pCommandBuffers = &cmd;
        VK_OK(vkQueueSubmit(queue, 1, &si, fence));
        VK_OK(vkWaitForFences(device, 1, &fence, VK_TRUE, UINT64_MAX));
    }

    std::vector<std::uint8_t> pixels() {
        std::vector<std::uint8_t> rgba(std::size_t(kSize) * kSize * 4);
        void* mapped = nullptr;
        EXPECT_EQ(vkMapMemory(device, readback_memory, 0, VK_WHOLE_SIZE, 0, &mapped), VK_SUCCESS);
        if (mapped) std::memcpy(rgba.data(), mapped, rgba.size());
        vkUnmapMemory(device, readback_memory);
        return rgba;
    }

    vulkan::Context context() const {
        vulkan::Context c;
        c.instance = instance;
        c.physical_device = physical_device;
        c.device = device;
        c.get_instance_proc_addr = vkGetInstanceProcAddr; // volk's, set by volkInitialize()
        return c;
    }

    VkInstance instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    VkPhysicalDevice physical_device = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    std::uint32_t queue_family = 0;
    VkQueue queue = VK_NULL_HANDLE;
    VkCommandPool pool = VK_NULL_HANDLE;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    VkImage image = VK_NULL_HANDLE;
    VkDeviceMemory image_memory = VK_NULL_HANDLE;
    VkImageView view = VK_NULL_HANDLE;
    VkBuffer readback = VK_NULL_HANDLE;
    VkDeviceMemory readback_memory = VK_NULL_HANDLE;
};

// A flat square patch in z = 0 spanning [-1, 1]^2, facing +z.
Patch facing_square() {
    std::array<glm::vec3, 16> grid;
    for (int k = 0; k < 16; ++k) grid[k] = glm::vec3(-1.0f + 2.0f / 3.0f * float(k % 4), -1.0f + 2.0f / 3.0f * float(k / 4), 0.0f);
    return make_bezier_patch(grid);
}

} // namespace

TEST_F(Volk, DrawsAPatchWithEntryPointsLoadedThroughVolk) {
    vulkan::RendererCreateInfo info;
    info.context = context();
    info.features.debug_utils = true; // the instance has VK_EXT_debug_utils: labels and names through volk too
    info.color_format = kFormat;
    Result<vulkan::Renderer*> renderer = vulkan::create_renderer(info);
    ASSERT_TRUE(renderer) << renderer.error().message;
    Result<vulkan::PatchBuffer*> buffer = vulkan::create_patch_buffer(context(), {1, 1});
    ASSERT_TRUE(buffer) << buffer.error().message;
    const Patch patch = facing_square();
    ASSERT_TRUE(vulkan::upload(*buffer.value(), 0, std::span<const Patch>(&patch, 1)));

    vulkan::DrawSettings s;
    // 3 units away at 45 degrees: the square covers the middle 80% of the image.
    glm::mat4 proj = glm::perspectiveRH_ZO(glm::radians(45.0f), 1.0f, 0.1f, 10.0f);
    proj[1][1] *= -1.0f; // Vulkan clip space: y down
    s.view_proj = proj * glm::lookAtRH(glm::vec3(0, 0, 3), glm::vec3(0), glm::vec3(0, 1, 0));
    s.camera_position = glm::vec3(0, 0, 3);
    s.base_color = kCloth; // lit side, facing the camera: exactly this colour (shaders/gregory.frag)
    s.width = s.height = kSize;
    s.tess_level = 8.0f;
    vulkan::DrawStats stats;
    ASSERT_NO_FATAL_FAILURE(render([&](VkCommandBuffer c) {
        Result<vulkan::DrawStats> st = vulkan::record_draw(*renderer.value(), c, *buffer.value(), 0, s);
        ASSERT_TRUE(st) << st.error().message;
        stats = st.value();
    }));
    EXPECT_EQ(stats.patches, 1u);
    const std::vector<std::uint8_t> rgba = pixels();
    auto pixel = [&](std::uint32_t x, std::uint32_t y) {
        const std::uint8_t* p = &rgba[(std::size_t(y) * kSize + x) * 4];
        return glm::ivec3(p[0], p[1], p[2]);
    };
    const glm::ivec3 cloth = glm::ivec3(glm::round(kCloth * 255.0f));
    std::uint32_t cloth_pixels = 0;
    for (std::uint32_t y = 0; y < kSize; ++y) {
        for (std::uint32_t x = 0; x < kSize; ++x) {
            const glm::ivec3 d = glm::abs(pixel(x, y) - cloth);
            if (d.x <= 2 && d.y <= 2 && d.z <= 2) ++cloth_pixels;
        }
    }
    // Inside the square's 80%: the middle 60% (38 x 38 pixels) is all cloth; the corners are the clear colour.
    std::uint32_t middle_cloth = 0;
    for (std::uint32_t y = 13; y < 51; ++y) {
        for (std::uint32_t x = 13; x < 51; ++x) {
            const glm::ivec3 d = glm::abs(pixel(x, y) - cloth);
            if (d.x <= 2 && d.y <= 2 && d.z <= 2) ++middle_cloth;
        }
    }
    EXPECT_EQ(middle_cloth, 38u * 38u);
    EXPECT_GE(cloth_pixels, 38u * 38u);
    EXPECT_LE(cloth_pixels, 54u * 54u) << "more than the square's 80% of the image";
    EXPECT_EQ(pixel(1, 1), glm::ivec3(0));
    EXPECT_EQ(pixel(kSize - 2, kSize - 2), glm::ivec3(0));
    vulkan::destroy_patch_buffer(buffer.value());
    vulkan::destroy_renderer(renderer.value());
}
