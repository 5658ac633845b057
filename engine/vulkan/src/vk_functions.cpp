#include "vk_functions.h"

#include <string>

namespace gregfold::vulkan::detail {

Status load_functions(const Context& ctx, const char* caller, Functions& out) {
    const std::string prefix = std::string(caller) + ": ";
    if (!ctx.get_instance_proc_addr) {
        return Error{ErrorCode::invalid_argument,
                     prefix + "context.get_instance_proc_addr is null (give the host's vkGetInstanceProcAddr)"};
    }
    if (!ctx.instance || !ctx.physical_device || !ctx.device) {
        return Error{ErrorCode::invalid_argument, prefix + "context needs instance, physical_device and device"};
    }
    PFN_vkGetDeviceProcAddr get_device_proc_addr = ctx.get_device_proc_addr;
    if (!get_device_proc_addr) {
        get_device_proc_addr =
            reinterpret_cast<PFN_vkGetDeviceProcAddr>(ctx.get_instance_proc_addr(ctx.instance, "vkGetDeviceProcAddr"));
        if (!get_device_proc_addr) {
            return Error{ErrorCode::unsupported, prefix + "get_instance_proc_addr gave no vkGetDeviceProcAddr"};
        }
    }
    Functions fn;
#define GF_VK_LOAD_INSTANCE(name)                                                                          \
    fn.name = reinterpret_cast<PFN_##name>(ctx.get_instance_proc_addr(ctx.instance, #name));               \
    if (!fn.name) return Error{ErrorCode::unsupported, prefix + "get_instance_proc_addr gave no " #name};
#define GF_VK_LOAD_DEVICE(name)                                                                            \
    fn.name = reinterpret_cast<PFN_##name>(get_device_proc_addr(ctx.device, #name));                       \
    if (!fn.name) return Error{ErrorCode::unsupported, prefix + "get_device_proc_addr gave no " #name};
#define GF_VK_LOAD_OPTIONAL(name) fn.name = reinterpret_cast<PFN_##name>(ctx.get_instance_proc_addr(ctx.instance, #name));
    GF_VK_INSTANCE_FUNCTIONS(GF_VK_LOAD_INSTANCE)
    GF_VK_DEVICE_FUNCTIONS(GF_VK_LOAD_DEVICE)
    GF_VK_OPTIONAL_INSTANCE_FUNCTIONS(GF_VK_LOAD_OPTIONAL)
#undef GF_VK_LOAD_INSTANCE
#undef GF_VK_LOAD_DEVICE
#undef GF_VK_LOAD_OPTIONAL
    fn.device = ctx.device;
    out = fn;
    return {};
}

void set_object_name(const Functions& fn, VkObjectType type, std::uint64_t handle, const char* name) {
    if (!fn.vkSetDebugUtilsObjectNameEXT || handle == 0) return;
    const std::string full = std::string("gregfold ") + name;
    VkDebugUtilsObjectNameInfoEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_OBJECT_NAME_INFO_EXT};
    info.objectType = type;
    info.objectHandle = handle;
    info.pObjectName = full.c_str();
    (void)fn.vkSetDebugUtilsObjectNameEXT(fn.device, &info);
}

} // namespace gregfold::vulkan::detail
