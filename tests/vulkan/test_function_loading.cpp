// The Vulkan layer calls Vulkan only through the entry points it loads from
// the host's Context::get_instance_proc_addr / get_device_proc_addr
// (engine/vulkan/src/vk_functions.h).
#include <array>
#include <cstring>
#include <string>
#include <vector>

#include "render_target.h"
#include "vulkan_fixture.h"

using namespace gregfold;
using test::VulkanTest;

namespace {

// A host's device-level loader that forwards to the loader's, except for one
// entry point it withholds, and counts what it was asked for.
const char* g_withheld = "";
int g_lookups = 0;

PFN_vkVoidFunction VKAPI_PTR withholding_get_device_proc_addr(VkDevice device, const char* name) {
    ++g_lookups;
    if (std::strcmp(name, g_withheld) == 0) return nullptr;
    return vkGetDeviceProcAddr(device, name);
}

} // namespace

class VulkanLoading : public VulkanTest {
protected:
    vulkan::RendererCreateInfo renderer_info() {
        vulkan::RendererCreateInfo info;
        info.context = device().context();
        info.features = device().features;
        info.color_format = VK_FORMAT_R8G8B8A8_UNORM;
        return info;
    }
};

TEST_F(VulkanLoading, RendererWithoutGetInstanceProcAddrIsAnErrorNamingTheField) {
    vulkan::RendererCreateInfo info = renderer_info();
    info.context.get_instance_proc_addr = nullptr;
    const Result<vulkan::Renderer*> r = vulkan::create_renderer(info);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::invalid_argument);
    EXPECT_NE(r.error().message.find("get_instance_proc_addr"), std::string::npos) << r.error().message;
}

TEST_F(VulkanLoading, PatchBufferWithoutGetInstanceProcAddrIsAnErrorNamingTheField) {
    vulkan::Context ctx = device().context();
    ctx.get_instance_proc_addr = nullptr;
    const Result<vulkan::PatchBuffer*> pb = vulkan::create_patch_buffer(ctx, {4, 2});
    ASSERT_FALSE(pb);
    EXPECT_EQ(pb.error().code, ErrorCode::invalid_argument);
    EXPECT_NE(pb.error().message.find("get_instance_proc_addr"), std::string::npos) << pb.error().message;
}

TEST_F(VulkanLoading, DeviceEntryPointsComeFromTheHostsGetDeviceProcAddr) {
    vulkan::RendererCreateInfo info = renderer_info();
    info.context.get_device_proc_addr = withholding_get_device_proc_addr;
    g_withheld = "";
    g_lookups = 0;
    const Result<vulkan::Renderer*> r = vulkan::create_renderer(info);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_GT(g_lookups, 0);
    vulkan::destroy_renderer(r.value());
}

TEST_F(VulkanLoading, AMissingEntryPointIsAnErrorNamingIt) {
    vulkan::Context ctx = device().context();
    ctx.get_device_proc_addr = withholding_get_device_proc_addr;
    g_withheld = "vkCmdDrawIndexed";
    const Result<vulkan::PatchBuffer*> pb = vulkan::create_patch_buffer(ctx, {4, 2});
    g_withheld = "";
    ASSERT_FALSE(pb);
    EXPECT_EQ(pb.error().code, ErrorCode::unsupported);
    EXPECT_NE(pb.error().message.find("vkCmdDrawIndexed"), std::string::npos) << pb.error().message;
}

// VK_EXT_debug_utils (Features::debug_utils): a host's instance-level
// loader that forwards to the loader's and counts the label and name calls
// the library makes through it. The fixture's instance has the extension
// (its validation messenger needs it).
namespace {

VkInstance g_instance = VK_NULL_HANDLE;
bool g_withhold_debug_utils = false;
int g_begin_labels = 0, g_end_labels = 0, g_names = 0;
std::string g_label;

template <class Pfn>
Pfn loader_entry(const char* name) {
    return reinterpret_cast<Pfn>(vkGetInstanceProcAddr(g_instance, name));
}

VKAPI_ATTR void VKAPI_CALL counting_begin_label(VkCommandBuffer cmd, const VkDebugUtilsLabelEXT* label) {
    ++g_begin_labels;
    g_label = label->pLabelName;
    loader_entry<PFN_vkCmdBeginDebugUtilsLabelEXT>("vkCmdBeginDebugUtilsLabelEXT")(cmd, label);
}

VKAPI_ATTR void VKAPI_CALL counting_end_label(VkCommandBuffer cmd) {
    ++g_end_labels;
    loader_entry<PFN_vkCmdEndDebugUtilsLabelEXT>("vkCmdEndDebugUtilsLabelEXT")(cmd);
}

VKAPI_ATTR VkResult VKAPI_CALL counting_set_name(VkDevice device, const VkDebugUtilsObjectNameInfoEXT* info) {
    ++g_names;
    return loader_entry<PFN_vkSetDebugUtilsObjectNameEXT>("vkSetDebugUtilsObjectNameEXT")(device, info);
}

PFN_vkVoidFunction VKAPI_PTR counting_get_instance_proc_addr(VkInstance instance, const char* name) {
    const bool debug_utils = std::strstr(name, "DebugUtils") != nullptr;
    if (debug_utils && g_withhold_debug_utils) return nullptr; // an instance without the extension
    if (std::strcmp(name, "vkCmdBeginDebugUtilsLabelEXT") == 0) return reinterpret_cast<PFN_vkVoidFunction>(counting_begin_label);
    if (std::strcmp(name, "vkCmdEndDebugUtilsLabelEXT") == 0) return reinterpret_cast<PFN_vkVoidFunction>(counting_end_label);
    if (std::strcmp(name, "vkSetDebugUtilsObjectNameEXT") == 0) return reinterpret_cast<PFN_vkVoidFunction>(counting_set_name);
    return vkGetInstanceProcAddr(instance, name);
}

} // namespace

class VulkanDebugUtils : public VulkanLoading {
protected:
    void SetUp() override {
        VulkanLoading::SetUp();
        g_instance = device().instance;
        g_withhold_debug_utils = false;
        g_begin_labels = g_end_labels = g_names = 0;
        g_label.clear();
    }
    // For create_target()'s formats, loading through the counting loader.
    vulkan::RendererCreateInfo counting_renderer_info() {
        vulkan::RendererCreateInfo info = renderer_info();
        info.context = counting_context();
        info.depth_format = VK_FORMAT_D32_SFLOAT;
        return info;
    }
    vulkan::Context counting_context() {
        vulkan::Context ctx = device().context();
        ctx.get_instance_proc_addr = counting_get_instance_proc_addr;
        return ctx;
    }
    // One frame of one patch drawn with `r` from `pb`.
    void draw_one_frame(const vulkan::Renderer& r, const vulkan::PatchBuffer& pb) {
        headless::Target* t = headless::create_target(device(), 32, 32).value();
        vulkan::DrawSettings s;
        s.width = s.height = 32;
        s.view_proj = test::view_projection({0, 0, 4}, {0, 0, 0}, 45.0f, 1.0f);
        ASSERT_TRUE(headless::render(device(), *t, glm::vec4(0), [&](VkCommandBuffer cmd) -> Status {
            Result<vulkan::DrawStats> st = vulkan::record_draw(r, cmd, pb, 0, s);
            return st ? Status{} : Status{st.error()};
        }));
        headless::destroy_target(device(), t);
    }
    std::vector<Patch> one_patch() {
        std::array<glm::vec3, 16> grid;
        for (int k = 0; k < 16; ++k) grid[k] = glm::vec3(float(k % 4) / 3.0f - 0.5f, float(k / 4) / 3.0f - 0.5f, 0.0f);
        return {make_bezier_patch(grid)};
    }
};

TEST_F(VulkanDebugUtils, RecordDrawWrapsItsCommandsInOneGregfoldLabel) {
    vulkan::RendererCreateInfo info = counting_renderer_info();
    info.features.debug_utils = true;
    Result<vulkan::Renderer*> r = vulkan::create_renderer(info);
    ASSERT_TRUE(r) << r.error().message;
    vulkan::PatchBuffer* pb = make_patch_buffer(one_patch());
    ASSERT_NE(pb, nullptr);
    draw_one_frame(*r.value(), *pb);
    EXPECT_EQ(g_begin_labels, 1);
    EXPECT_EQ(g_end_labels, 1);
    EXPECT_EQ(g_label, "gregfold");
    vulkan::destroy_patch_buffer(pb);
    vulkan::destroy_renderer(r.value());
}

TEST_F(VulkanDebugUtils, WithoutTheFeatureRecordDrawAddsNoLabel) {
    vulkan::RendererCreateInfo info = counting_renderer_info();
    Result<vulkan::Renderer*> r = vulkan::create_renderer(info);
    ASSERT_TRUE(r) << r.error().message;
    vulkan::PatchBuffer* pb = make_patch_buffer(one_patch());
    ASSERT_NE(pb, nullptr);
    draw_one_frame(*r.value(), *pb);
    EXPECT_EQ(g_begin_labels, 0);
    EXPECT_EQ(g_end_labels, 0);
    vulkan::destroy_patch_buffer(pb);
    vulkan::destroy_renderer(r.value());
}

TEST_F(VulkanDebugUtils, RendererAndPatchBufferNameTheirObjects) {
    vulkan::RendererCreateInfo info = counting_renderer_info();
    Result<vulkan::Renderer*> r = vulkan::create_renderer(info);
    ASSERT_TRUE(r) << r.error().message;
    // Its set layout, pipeline layout and at least the surface, outline and cage pipelines.
    EXPECT_GE(g_names, 5);
    const int renderer_names = g_names;
    Result<vulkan::PatchBuffer*> pb = vulkan::create_patch_buffer(counting_context(), {4, 2});
    ASSERT_TRUE(pb) << pb.error().message;
    EXPECT_GT(g_names, renderer_names);
    vulkan::destroy_patch_buffer(pb.value());
    vulkan::destroy_renderer(r.value());
}

TEST_F(VulkanDebugUtils, TheFeatureWithoutTheExtensionIsAnErrorNamingIt) {
    vulkan::RendererCreateInfo info = counting_renderer_info();
    info.features.debug_utils = true;
    g_withhold_debug_utils = true;
    const Result<vulkan::Renderer*> r = vulkan::create_renderer(info);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::unsupported);
    EXPECT_NE(r.error().message.find("VK_EXT_debug_utils"), std::string::npos) << r.error().message;
}
