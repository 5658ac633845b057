// The patch buffer (gregfold/vulkan/patch_buffer.h): many garments in one
// buffer as ranges, persistent uploads, host-provided and device-local
// memory, the UV stream, and the errors of each. Validation with
// synchronization validation is on; any message fails the test.
#include <cstring>
#include <limits>
#include <functional>
#include <random>

#include "../test_util.h"
#include "render_target.h"
#include "resources.h"
#include "vulkan_fixture.h"

using namespace gregfold;

namespace {

constexpr std::uint32_t kW = 200, kH = 160;
constexpr int kChannelThreshold = 16; // the goldens' tolerance (test_golden.cpp)

// `n` wavy patches facing +z in a row from x0, one garment.
std::vector<Patch> garment(unsigned seed, float x0, float y0, int n) {
    std::mt19937 rng(seed);
    std::vector<Patch> out;
    for (int i = 0; i < n; ++i) {
        Patch p = test::random_patch(rng, 0.0f, 0.25f);
        for (glm::vec3& q : p.points) q += glm::vec3(x0 + 3.2f * float(i) - 1.5f, y0 - 1.5f, 0.0f);
        out.push_back(p);
    }
    return out;
}

// Pixels whose largest channel difference exceeds the goldens' threshold.
std::size_t differing_pixels(const headless::Image& a, const headless::Image& b) {
    std::size_t n = 0;
    for (std::size_t i = 0; i + 3 < a.rgba.size(); i += 4) {
        int worst = 0;
        for (int c = 0; c < 4; ++c) worst = std::max(worst, std::abs(int(a.rgba[i + c]) - int(b.rgba[i + c])));
        n += worst > kChannelThreshold ? 1 : 0;
    }
    return n;
}

// Pixels not of the clear colour (alpha 0).
std::size_t covered_pixels(const headless::Image& a) {
    std::size_t n = 0;
    for (std::size_t i = 3; i < a.rgba.size(); i += 4) n += a.rgba[i] != 0 ? 1 : 0;
    return n;
}

} // namespace

class PatchBuffer : public test::VulkanTest {
protected:
    void SetUp() override {
        VulkanTest::SetUp();
        renderer_ = make_renderer();
        target_ = headless::create_target(device(), kW, kH).value();
    }
    void TearDown() override {
        if (device_) vkDeviceWaitIdle(device().device);
        headless::destroy_target(device(), target_);
        vulkan::destroy_renderer(renderer_);
        VulkanTest::TearDown();
    }

    static vulkan::DrawSettings settings(vulkan::PatchRange range = {}) {
        vulkan::DrawSettings s;
        s.view_proj = test::view_projection({0, 0, 16}, {0, 0, 0}, 45.0f, float(kW) / float(kH));
        s.camera_position = {0, 0, 16};
        s.width = kW;
        s.height = kH;
        s.patches = range;
        return s;
    }

    // One frame of draws, read back.
    headless::Image render(const std::function<Status(VkCommandBuffer)>& draws) {
        EXPECT_TRUE(headless::render(device(), *target_, glm::vec4(0), draws));
        return headless::copy_pixels(*target_);
    }
    Status draw(VkCommandBuffer cmd, const vulkan::PatchBuffer& pb, std::uint64_t frame, const vulkan::DrawSettings& s) {
        Result<vulkan::DrawStats> r = vulkan::record_draw(*renderer_, cmd, pb, frame, s);
        return r ? Status{} : Status{r.error()};
    }
    std::string draw_error(const vulkan::PatchBuffer& pb, std::uint64_t frame, const vulkan::DrawSettings& s) {
        std::string message;
        render([&](VkCommandBuffer cmd) -> Status {
            if (Status st = draw(cmd, pb, frame, s); !st) message = st.error().message;
            return {};
        });
        return message;
    }
    vulkan::PatchBuffer* create(const vulkan::PatchBufferCreateInfo& info) {
        Result<vulkan::PatchBuffer*> pb = vulkan::create_patch_buffer(device().context(), info);
        EXPECT_TRUE(pb) << pb.error().message;
        return pb ? pb.value() : nullptr;
    }
    // The default buffer with `patches` uploaded for frame 0, drawn whole.
    headless::Image default_image(std::span<const Patch> patches) {
        vulkan::PatchBuffer* pb = create({std::uint32_t(patches.size()), 2});
        EXPECT_TRUE(vulkan::upload(*pb, 0, patches));
        headless::Image img = render([&](VkCommandBuffer cmd) { return draw(cmd, *pb, 0, settings()); });
        vulkan::destroy_patch_buffer(pb);
        return img;
    }

    vulkan::Renderer* renderer_ = nullptr;
    headless::Target* target_ = nullptr;
};

TEST_F(PatchBuffer, TwoGarmentsInOneBufferDrawnAsTwoRangesLookLikeTwoBuffers) {
    const std::vector<Patch> a = garment(1, -6.0f, 1.5f, 2), b = garment(2, -4.0f, -2.0f, 3);
    vulkan::PatchBuffer* shared = create({5, 2});
    vulkan::PatchBuffer* own_a = create({2, 2});
    vulkan::PatchBuffer* own_b = create({3, 2});
    ASSERT_TRUE(shared && own_a && own_b);
    ASSERT_TRUE(vulkan::upload(*shared, 0, 0, a));
    ASSERT_TRUE(vulkan::upload(*shared, 0, 2, b));
    ASSERT_TRUE(vulkan::upload(*own_a, 0, a));
    ASSERT_TRUE(vulkan::upload(*own_b, 0, b));
    const headless::Image one = render([&](VkCommandBuffer cmd) -> Status {
        if (Status st = draw(cmd, *shared, 0, settings({0, 2})); !st) return st;
        return draw(cmd, *shared, 0, settings({2, 3}));
    });
    const headless::Image two = render([&](VkCommandBuffer cmd) -> Status {
        if (Status st = draw(cmd, *own_a, 0, settings()); !st) return st;
        return draw(cmd, *own_b, 0, settings());
    });
    EXPECT_GT(covered_pixels(two), 2000u) << "both garments in view";
    EXPECT_EQ(differing_pixels(one, two), 0u);
    EXPECT_EQ(one.rgba, two.rgba) << "the same draws of the same points: identical bytes";
    vulkan::destroy_patch_buffer(shared);
    vulkan::destroy_patch_buffer(own_a);
    vulkan::destroy_patch_buffer(own_b);
}

TEST_F(PatchBuffer, PatchIdsCountFromTheRangesFirstPatch) {
    const std::vector<Patch> a = garment(3, -6.0f, 1.5f, 2), b = garment(4, -4.0f, -2.0f, 3);
    vulkan::PatchBuffer* shared = create({5, 2});
    vulkan::PatchBuffer* own_b = create({3, 2});
    ASSERT_TRUE(vulkan::upload(*shared, 0, 0, a));
    ASSERT_TRUE(vulkan::upload(*shared, 0, 2, b));
    ASSERT_TRUE(vulkan::upload(*own_b, 0, b));
    vulkan::DrawSettings in_shared = settings({2, 3}), alone = settings();
    in_shared.shading = alone.shading = vulkan::Shading::patch_id;
    const headless::Image from_range = render([&](VkCommandBuffer cmd) { return draw(cmd, *shared, 0, in_shared); });
    const headless::Image from_own = render([&](VkCommandBuffer cmd) { return draw(cmd, *own_b, 0, alone); });
    EXPECT_GT(covered_pixels(from_own), 1000u);
    EXPECT_EQ(from_range.rgba, from_own.rgba) << "garment B's patch ids are 0..2 in both";
    vulkan::destroy_patch_buffer(shared);
    vulkan::destroy_patch_buffer(own_b);
}

TEST_F(PatchBuffer, PersistentBufferUploadedOnceDrawsTheSameImageOnFrames0To3) {
    const std::vector<Patch> g = garment(5, -4.5f, 0.0f, 3);
    vulkan::PatchBufferCreateInfo info{3};
    info.persistent = true;
    vulkan::PatchBuffer* pb = create(info);
    ASSERT_TRUE(pb);
    ASSERT_TRUE(vulkan::upload(*pb, 0, g));
    std::vector<headless::Image> frames;
    for (std::uint64_t frame = 0; frame < 4; ++frame) {
        frames.push_back(render([&](VkCommandBuffer cmd) { return draw(cmd, *pb, frame, settings()); }));
    }
    EXPECT_GT(covered_pixels(frames[0]), 1000u);
    for (std::size_t f = 1; f < frames.size(); ++f) EXPECT_EQ(frames[f].rgba, frames[0].rgba) << "frame " << f;
    const vulkan::UploadStats st = vulkan::upload_stats(*pb);
    EXPECT_EQ(st.bytes_total, g.size() * sizeof(Patch)) << "uploaded once, counted once";
    EXPECT_EQ(st.frames_in_flight, 1u) << "one region";
    vulkan::destroy_patch_buffer(pb);
}

TEST_F(PatchBuffer, RangeUploadAtAnOffsetLeavesTheOtherRangesAsTheyWere) {
    const std::vector<Patch> a = garment(6, -6.0f, 1.5f, 2), b = garment(7, -4.0f, -2.0f, 3);
    const std::vector<Patch> a_moved = garment(8, -5.0f, 2.0f, 2);
    vulkan::PatchBuffer* pb = create({5, 2});
    ASSERT_TRUE(vulkan::upload(*pb, 0, 0, a));
    ASSERT_TRUE(vulkan::upload(*pb, 0, 2, b));
    const headless::Image b_before = render([&](VkCommandBuffer cmd) { return draw(cmd, *pb, 0, settings({2, 3})); });
    const headless::Image a_before = render([&](VkCommandBuffer cmd) { return draw(cmd, *pb, 0, settings({0, 2})); });
    ASSERT_TRUE(vulkan::upload(*pb, 0, 0, a_moved));
    const headless::Image b_after = render([&](VkCommandBuffer cmd) { return draw(cmd, *pb, 0, settings({2, 3})); });
    const headless::Image a_after = render([&](VkCommandBuffer cmd) { return draw(cmd, *pb, 0, settings({0, 2})); });
    EXPECT_EQ(b_after.rgba, b_before.rgba) << "range [2, 5) untouched by the upload at 0";
    EXPECT_GT(differing_pixels(a_after, a_before), 500u) << "range [0, 2) was rewritten";
    vulkan::destroy_patch_buffer(pb);
}

TEST_F(PatchBuffer, HostProvidedBufferDrawsLikeTheDefault) {
    const std::vector<Patch> g = garment(9, -4.5f, 0.0f, 3);
    vulkan::PatchBufferCreateInfo info{3, 2};
    const VkDeviceSize bytes = vulkan::patch_buffer_bytes(info);
    ASSERT_GT(bytes, 0u);
    constexpr VkDeviceSize kOffset = 512; // the host's buffer holds something else first
    headless::Buffer host =
        headless::create_buffer(device(), kOffset + bytes, vulkan::patch_buffer_usage(vulkan::PatchMemory::host_visible)).value();
    info.host_buffer = {host.buffer, kOffset, bytes, static_cast<char*>(host.mapped) + kOffset,
                        vulkan::patch_buffer_usage(vulkan::PatchMemory::host_visible)};
    std::memset(host.mapped, 0x5A, kOffset);
    vulkan::PatchBuffer* pb = create(info);
    ASSERT_TRUE(pb);
    ASSERT_TRUE(vulkan::upload(*pb, 0, g));
    const headless::Image img = render([&](VkCommandBuffer cmd) { return draw(cmd, *pb, 0, settings()); });
    const headless::Image reference = default_image(g);
    EXPECT_GT(covered_pixels(reference), 1000u);
    EXPECT_EQ(img.rgba, reference.rgba);
    for (VkDeviceSize i = 0; i < kOffset; ++i) {
        ASSERT_EQ(static_cast<const std::uint8_t*>(host.mapped)[i], 0x5A) << "byte " << i << " before the offset";
    }
    vulkan::destroy_patch_buffer(pb);
    headless::destroy_buffer(device(), host);
}

TEST_F(PatchBuffer, DeviceLocalStagedBufferDrawsLikeTheDefault) {
    const std::vector<Patch> g = garment(10, -4.5f, 0.0f, 3);
    vulkan::PatchBufferCreateInfo info{3, 2};
    info.memory = vulkan::PatchMemory::device_local;
    vulkan::PatchBuffer* pb = create(info);
    ASSERT_TRUE(pb);
    ASSERT_TRUE(vulkan::upload(*pb, 0, g));
    Status recorded;
    ASSERT_TRUE(headless::submit_and_wait(device(), [&](VkCommandBuffer cmd) { recorded = vulkan::record_upload(*pb, cmd, 0); }));
    ASSERT_TRUE(recorded) << recorded.error().message;
    const headless::Image img = render([&](VkCommandBuffer cmd) { return draw(cmd, *pb, 0, settings()); });
    const headless::Image reference = default_image(g);
    EXPECT_GT(covered_pixels(reference), 1000u);
    EXPECT_EQ(img.rgba, reference.rgba);
    EXPECT_GE(vulkan::upload_stats(*pb).bytes_copied_total, g.size() * sizeof(Patch));
    vulkan::destroy_patch_buffer(pb);
}

TEST_F(PatchBuffer, DeviceLocalPersistentBufferIsCopiedOnceOverFrames0To3) {
    const std::vector<Patch> g = garment(11, -4.5f, 0.0f, 3);
    vulkan::PatchBufferCreateInfo info{3};
    info.persistent = true;
    info.memory = vulkan::PatchMemory::device_local;
    vulkan::PatchBuffer* pb = create(info);
    ASSERT_TRUE(pb);
    ASSERT_TRUE(vulkan::upload(*pb, 0, g));
    std::vector<headless::Image> frames;
    std::vector<std::uint64_t> copied;
    for (std::uint64_t frame = 0; frame < 4; ++frame) {
        ASSERT_TRUE(headless::submit_and_wait(device(), [&](VkCommandBuffer cmd) { EXPECT_TRUE(vulkan::record_upload(*pb, cmd, frame)); }));
        copied.push_back(vulkan::upload_stats(*pb).bytes_copied_total);
        frames.push_back(render([&](VkCommandBuffer cmd) { return draw(cmd, *pb, frame, settings()); }));
    }
    EXPECT_EQ(frames[0].rgba, default_image(g).rgba);
    for (std::size_t f = 1; f < frames.size(); ++f) {
        EXPECT_EQ(frames[f].rgba, frames[0].rgba) << "frame " << f;
        EXPECT_EQ(copied[f], copied[0]) << "nothing new to copy on frame " << f;
    }
    vulkan::destroy_patch_buffer(pb);
}

// The copy and the draw that reads it in one command buffer, as an engine
// records its frame: synchronization validation sees a missing barrier
// between them (a separate submission waited on by a fence would hide it).
TEST_F(PatchBuffer, RecordUploadThenDrawInOneCommandBufferIsSynchronized) {
    vulkan::PatchBufferCreateInfo info{3, 2};
    info.memory = vulkan::PatchMemory::device_local;
    vulkan::PatchBuffer* pb = create(info);
    ASSERT_TRUE(pb);
    ASSERT_TRUE(vulkan::upload(*pb, 0, garment(17, -4.5f, 0.0f, 3)));
    Status recorded, drawn;
    const headless::Target& t = *target_;
    ASSERT_TRUE(headless::submit_and_wait(device(), [&](VkCommandBuffer cmd) {
        recorded = vulkan::record_upload(*pb, cmd, 0);
        headless::image_barrier(cmd, t.color, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                                VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_TRANSFER_BIT,
                                VK_ACCESS_TRANSFER_READ_BIT, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
                                VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_COLOR_ATTACHMENT_READ_BIT);
        const VkPipelineStageFlags tests = VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
        headless::image_barrier(cmd, t.depth, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                                VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, tests, VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                                tests, VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
        headless::begin_rendering(cmd, t.color_view, t.depth_view, {t.width, t.height}, glm::vec4(0));
        vulkan::DrawSettings s = settings();
        s.cage = true; // the index buffer is read too
        drawn = draw(cmd, *pb, 0, s);
        vkCmdEndRendering(cmd);
    }));
    EXPECT_TRUE(recorded);
    EXPECT_TRUE(drawn) << (drawn ? "" : drawn.error().message);
    vulkan::destroy_patch_buffer(pb);
}

TEST_F(PatchBuffer, HostProvidedDeviceLocalAndStagingBuffersDrawLikeTheDefault) {
    const std::vector<Patch> g = garment(12, -4.5f, 0.0f, 3);
    vulkan::PatchBufferCreateInfo info{3, 2};
    info.memory = vulkan::PatchMemory::device_local;
    const VkDeviceSize bytes = vulkan::patch_buffer_bytes(info);
    const VkBufferUsageFlags draw_usage = vulkan::patch_buffer_usage(info.memory);
    const VkBufferUsageFlags staging_usage = vulkan::patch_buffer_usage(info.memory, true);
    headless::Buffer draw_buffer = headless::create_buffer(device(), bytes, draw_usage).value();
    headless::Buffer staging = headless::create_buffer(device(), bytes, staging_usage).value();
    info.host_buffer = {draw_buffer.buffer, 0, bytes, nullptr, draw_usage};
    info.host_staging = {staging.buffer, 0, bytes, staging.mapped, staging_usage};
    vulkan::PatchBuffer* pb = create(info);
    ASSERT_TRUE(pb);
    ASSERT_TRUE(vulkan::upload(*pb, 0, g));
    ASSERT_TRUE(headless::submit_and_wait(device(), [&](VkCommandBuffer cmd) { EXPECT_TRUE(vulkan::record_upload(*pb, cmd, 0)); }));
    const headless::Image img = render([&](VkCommandBuffer cmd) { return draw(cmd, *pb, 0, settings()); });
    EXPECT_EQ(img.rgba, default_image(g).rgba);
    vulkan::destroy_patch_buffer(pb);
    headless::destroy_buffer(device(), draw_buffer);
    headless::destroy_buffer(device(), staging);
}

TEST_F(PatchBuffer, UvStreamHoldsEachPatchsCornersAtItsFirstFourPoints) {
    vulkan::PatchBufferCreateInfo info{4, 2};
    const VkDeviceSize bytes = vulkan::patch_buffer_bytes(info);
    const VkBufferUsageFlags usage = vulkan::patch_buffer_usage(info.memory);
    headless::Buffer host = headless::create_buffer(device(), bytes, usage).value();
    std::memset(host.mapped, 0x7F, bytes);
    info.host_buffer = {host.buffer, 0, bytes, host.mapped, usage};
    vulkan::PatchBuffer* pb = create(info);
    ASSERT_TRUE(pb);
    const PatchUv uv{{glm::vec2(0.1f, 0.2f), glm::vec2(0.3f, 0.4f), glm::vec2(0.5f, 0.6f), glm::vec2(0.7f, 0.8f)}};
    ASSERT_TRUE(vulkan::upload_uvs(*pb, 2, std::span<const PatchUv>(&uv, 1)));
    // The layout patch_buffer_bytes() documents: two regions of 4 x 240
    // bytes rounded up to 256, then 20 vec2 a patch.
    const VkDeviceSize region = (4 * 240 + 255) / 256 * 256;
    const auto* uvs = reinterpret_cast<const glm::vec2*>(static_cast<const char*>(host.mapped) + 2 * region);
    for (std::uint32_t p = 0; p < 4; ++p) {
        for (std::uint32_t k = 0; k < kPatchPoints; ++k) {
            const glm::vec2 expected = p == 2 && k < 4 ? uv.corners[k] : glm::vec2(0.0f);
            EXPECT_EQ(uvs[p * kPatchPoints + k], expected) << "patch " << p << " point " << k;
        }
    }
    vulkan::destroy_patch_buffer(pb);
    headless::destroy_buffer(device(), host);
}

TEST_F(PatchBuffer, UploadPastCapacityIsAnErrorAndWritesNothing) {
    vulkan::PatchBuffer* pb = create({4, 2});
    ASSERT_TRUE(pb);
    const std::vector<Patch> two = garment(13, 0.0f, 0.0f, 2);
    const Status past = vulkan::upload(*pb, 0, 3, two);
    ASSERT_FALSE(past);
    EXPECT_NE(past.error().message.find("[3, 5)"), std::string::npos) << past.error().message;
    EXPECT_NE(past.error().message.find("max_patches of 4"), std::string::npos) << past.error().message;
    EXPECT_EQ(vulkan::upload_stats(*pb).bytes_total, 0u);
    EXPECT_NE(draw_error(*pb, 0, settings()).find("nothing uploaded for frame 0"), std::string::npos);
    vulkan::destroy_patch_buffer(pb);
}

TEST_F(PatchBuffer, DrawingARangeNotUploadedForTheFrameNamesTheFrameAndTheRange) {
    vulkan::PatchBuffer* pb = create({6, 2});
    ASSERT_TRUE(pb);
    ASSERT_TRUE(vulkan::upload(*pb, 4, 0, garment(14, -3.0f, 0.0f, 2)));
    const std::string gap = draw_error(*pb, 4, settings({1, 3}));
    EXPECT_NE(gap.find("patches [1, 4) not uploaded for frame 4"), std::string::npos) << gap;
    EXPECT_NE(gap.find("[0, 2)"), std::string::npos) << "says what the region holds: " << gap;
    const std::string older = draw_error(*pb, 2, settings({0, 2}));
    EXPECT_NE(older.find("nothing uploaded for frame 2"), std::string::npos) << "frame 4's region, not frame 2's upload: " << older;
    const std::string past = draw_error(*pb, 4, settings({5, 2}));
    EXPECT_NE(past.find("[5, 7) past the buffer's max_patches of 6"), std::string::npos) << past;
    vulkan::destroy_patch_buffer(pb);
}

TEST_F(PatchBuffer, UvsPastCapacityAreAnError) {
    vulkan::PatchBuffer* pb = create({3, 2});
    ASSERT_TRUE(pb);
    const std::vector<PatchUv> uvs(2);
    const Status past = vulkan::upload_uvs(*pb, 2, uvs);
    ASSERT_FALSE(past);
    EXPECT_NE(past.error().message.find("[2, 4)"), std::string::npos) << past.error().message;
    EXPECT_TRUE(vulkan::upload_uvs(*pb, 1, uvs)) << "[1, 3) fits";
    vulkan::destroy_patch_buffer(pb);
}

TEST_F(PatchBuffer, DrawingAStagedUploadBeforeRecordUploadIsAnError) {
    vulkan::PatchBufferCreateInfo info{3, 2};
    info.memory = vulkan::PatchMemory::device_local;
    vulkan::PatchBuffer* pb = create(info);
    ASSERT_TRUE(pb);
    ASSERT_TRUE(vulkan::upload(*pb, 0, garment(15, -3.0f, 0.0f, 3)));
    const std::string message = draw_error(*pb, 0, settings());
    EXPECT_NE(message.find("record_upload(buffer, cmd, 0)"), std::string::npos) << message;
    vulkan::destroy_patch_buffer(pb);
}

TEST_F(PatchBuffer, HostBufferTooSmallMisalignedOrLackingAUsageIsAnError) {
    vulkan::PatchBufferCreateInfo info{3, 2};
    const VkDeviceSize bytes = vulkan::patch_buffer_bytes(info);
    const VkBufferUsageFlags usage = vulkan::patch_buffer_usage(info.memory);
    headless::Buffer host = headless::create_buffer(device(), bytes + 256, usage).value();
    auto error_for = [&](vulkan::HostBuffer hb) {
        info.host_buffer = hb;
        Result<vulkan::PatchBuffer*> pb = vulkan::create_patch_buffer(device().context(), info);
        if (pb) vulkan::destroy_patch_buffer(pb.value());
        return pb ? std::string() : pb.error().message;
    };
    EXPECT_NE(error_for({host.buffer, 0, bytes - 1, host.mapped, usage}).find("size"), std::string::npos);
    EXPECT_NE(error_for({host.buffer, 16, bytes, host.mapped, usage}).find("multiple of 256"), std::string::npos);
    EXPECT_NE(error_for({host.buffer, 0, bytes, host.mapped, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT}).find("usage"), std::string::npos);
    EXPECT_NE(error_for({host.buffer, 0, bytes, nullptr, usage}).find("mapped"), std::string::npos);
    EXPECT_EQ(error_for({host.buffer, 256, bytes, static_cast<char*>(host.mapped) + 256, usage}), "");
    headless::destroy_buffer(device(), host);
}

TEST_F(PatchBuffer, NonFinitePatchInARangeIsCountedFromTheUploadsFirstPatch) {
    vulkan::PatchBuffer* pb = create({8, 2});
    ASSERT_TRUE(pb);
    std::vector<Patch> g = garment(16, -3.0f, 0.0f, 3);
    g[1].points[7].y = std::numeric_limits<float>::quiet_NaN();
    ASSERT_TRUE(vulkan::upload(*pb, 0, 5, g));
    const vulkan::UploadStats st = vulkan::upload_stats(*pb);
    EXPECT_EQ(st.first_patch, 5u);
    EXPECT_EQ(st.patches, 3u);
    EXPECT_EQ(st.non_finite_patches, 1u);
    EXPECT_EQ(st.first_non_finite_patch, 1u) << "its index in the upload (and its id when drawn as the range)";
    vulkan::destroy_patch_buffer(pb);
}
