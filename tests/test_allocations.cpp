// The per-frame CPU path allocates nothing: every operator new in this test
// binary is counted.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include <gregfold/sleeve.h>

namespace {
std::atomic<std::size_t> g_allocations{0};
}

void* operator new(std::size_t n) {
    ++g_allocations;
    if (void* p = std::malloc(n ? n : 1)) return p;
    throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace gregfold;

TEST(Allocations, SleeveUpdateAllocatesNothingPerFrame) {
    Sleeve s = make_sleeve(SleeveDesc{}).value(); // the shoulder sample's sleeve
    ArmPose pose;
    pose.angle = 0.3f;
    ASSERT_TRUE(update_sleeve(s, pose, 0.2)); // the first frame may warm up (it does not, but is not counted)
    const std::size_t before = g_allocations.load();
    for (int f = 0; f < 50; ++f) {
        pose.angle = 3.0f * float(f) / 50.0f;
        Result<SleeveUpdate> u = update_sleeve(s, pose, double(f) / 50.0);
        ASSERT_TRUE(u.ok());
    }
    EXPECT_EQ(g_allocations.load() - before, 0u) << "heap allocations in 50 frames";
    // The counter is live: an allocation here is seen.
    const std::size_t mark = g_allocations.load();
    auto* probe = new int(7);
    EXPECT_EQ(g_allocations.load(), mark + 1);
    delete probe;
}
