// Shared set-up of the Vulkan tests: one headless device per test binary,
// validation (with synchronization validation) on, and a check after every
// test that the layer reported nothing.
#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include <gregfold/vulkan/renderer.h>

#include "camera.h"
#include "device.h"

namespace gregfold::test {

class VulkanTest : public ::testing::Test {
public:
    static void SetUpTestSuite() {
        if (device_) return;
        Result<headless::Device*> d = headless::create_device({true});
        if (!d) {
            setup_error_ = d.error().message;
            return;
        }
        device_ = d.value();
        std::printf("  Vulkan device: %s\n", device_->name.c_str());
    }
    static void TearDownTestSuite() {
        headless::destroy_device(device_);
        device_ = nullptr;
    }

protected:
    void SetUp() override {
        // No device is a failure with its reason, not a skip: the README's
        // set-up installs lavapipe, so a missing device is a broken machine.
        ASSERT_NE(device_, nullptr) << "no Vulkan device: " << setup_error_;
        device_->messages.clear();
    }
    void TearDown() override {
        if (!device_) return;
        vkDeviceWaitIdle(device_->device);
        for (const std::string& m : device_->messages) ADD_FAILURE() << "validation: " << m;
        device_->messages.clear();
    }

    headless::Device& device() { return *device_; }

    vulkan::Renderer* make_renderer(std::uint32_t max_vertices_per_draw = 65535) {
        vulkan::RendererCreateInfo info;
        info.context = device_->context();
        info.features = device_->features;
        info.color_format = VK_FORMAT_R8G8B8A8_UNORM;
        info.depth_format = VK_FORMAT_D32_SFLOAT;
        info.max_vertices_per_draw = max_vertices_per_draw;
        Result<vulkan::Renderer*> r = vulkan::create_renderer(info);
        EXPECT_TRUE(r) << r.error().message;
        return r ? r.value() : nullptr;
    }

    vulkan::PatchBuffer* make_patch_buffer(std::span<const Patch> patches, std::uint32_t frames = 2) {
        Result<vulkan::PatchBuffer*> pb =
            vulkan::create_patch_buffer(device_->context(), {std::uint32_t(std::max<std::size_t>(patches.size(), 1)), frames});
        EXPECT_TRUE(pb) << pb.error().message;
        if (!pb) return nullptr;
        EXPECT_TRUE(vulkan::upload(*pb.value(), 0, patches));
        return pb.value();
    }

    static inline headless::Device* device_ = nullptr;
    static inline std::string setup_error_;
};

// A camera looking at `target` from `eye`, into Vulkan clip space (y down).
inline glm::mat4 view_projection(const glm::vec3& eye, const glm::vec3& target, float fov_deg, float aspect) {
    return headless::view_projection(eye, target, fov_deg, aspect);
}

} // namespace gregfold::test
