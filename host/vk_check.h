// Checked Vulkan calls for the host's own sources and the samples built on it
// (not the library's: gregfold::vulkan has its own in engine/vulkan/src).
// A failed call becomes a gregfold Error naming the call, so every step of
// the host returns Status and its caller decides how to report it.
#pragma once

#include <string>

#include <vulkan/vulkan.h>

#include <gregfold/result.h>

namespace gregfold::headless::detail {

inline Error vk_error(const char* call, VkResult result) {
    return Error{ErrorCode::graphics_api, std::string(call) + " failed (VkResult " + std::to_string(int(result)) + ")",
                 int(result)};
}

} // namespace gregfold::headless::detail

// Returns the Error from the enclosing function when `call` does not return VK_SUCCESS.
#define HOST_VK_TRY(call)                                                                                  \
    do {                                                                                                   \
        const VkResult host_vk_result_ = (call);                                                           \
        if (host_vk_result_ != VK_SUCCESS) return ::gregfold::headless::detail::vk_error(#call, host_vk_result_); \
    } while (0)

// Returns the Error from the enclosing function when a Status-returning step fails.
#define HOST_TRY(status_expr)                                                                              \
    do {                                                                                                   \
        if (::gregfold::Status host_status_ = (status_expr); !host_status_) return host_status_.error();   \
    } while (0)
