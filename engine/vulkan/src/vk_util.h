// Internal helpers of the Vulkan layer: checked calls and memory types.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>

#include <vulkan/vulkan.h>

#include "gregfold/result.h"

#include "vk_functions.h"

namespace gregfold::vulkan::detail {

const char* result_name(VkResult result);

// The call's function name (up to its '('), for messages.
inline std::string call_name(const char* call) {
    const char* paren = std::strchr(call, '(');
    return paren ? std::string(call, std::size_t(paren - call)) : std::string(call);
}

inline Error vk_error(const char* call, VkResult result) {
    return Error{ErrorCode::graphics_api, call_name(call) + " failed: " + result_name(result), int(result)};
}

// Memory type with all `wanted` properties among those `type_bits` allows, or -1.
int find_memory_type(const Functions& fn, VkPhysicalDevice physical_device, std::uint32_t type_bits,
                     VkMemoryPropertyFlags wanted);

} // namespace gregfold::vulkan::detail

// Returns an Error naming the call from the enclosing function when a Vulkan
// call does not return VK_SUCCESS.
#define GF_VK_TRY(call)                                                                                    \
    do {                                                                                                   \
        const VkResult gf_result_ = (call);                                                                \
        if (gf_result_ != VK_SUCCESS) return ::gregfold::vulkan::detail::vk_error(#call, gf_result_);         \
    } while (0)

// Returns the error from the enclosing function when a Gregfold call fails.
#define GF_TRY(status_expr)                                                                                \
    do {                                                                                                   \
        if (::gregfold::Status gf_status_ = (status_expr); !gf_status_) return gf_status_.error();         \
    } while (0)
