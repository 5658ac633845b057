// The Vulkan layer calls Vulkan only through the entry points it loads from
// the host's Context::get_instance_proc_addr / get_device_proc_addr
// (engine/vulkan/src/vk_functions.h).
#include <cstring>
#include <string>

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
