// connect_all's per-frame kernels, compiled once per instruction set and
// picked at run time: the library is built for baseline x86-64 so that it runs
// on any x86-64 machine, and these loops also come as x86-64-v3 (AVX2, FMA)
// and x86-64-v4 (AVX-512) code, used where the CPU has them. Each copy is
// the same source (connect_kernels.inl) under `#pragma GCC target`, so that
// its helpers are compiled for that target too (GCC's target_clones would
// compile only the entry points for it, and the helpers' vector masks would
// be split lane by lane for the baseline before being inlined). Every header
// is included before the first target region, so no inline function of a
// header is ever compiled for a wider target than the baseline.
//
// The file is compiled with -ffp-contract=off (engine/core/CMakeLists.txt):
// no copy contracts a multiply and an add into one rounding, so all three
// give the same bits.
#include "connect_kernels.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>

#include <glm/vec3.hpp>

#if (defined(__clang__) || (defined(__GNUC__) && __GNUC__ >= 12)) && !defined(GREGFOLD_LANES_AS_ARRAYS)
#define GREGFOLD_VECTOR_LANES 1 // lanes.inl's vector types; GREGFOLD_LANES_AS_ARRAYS tests the other path
#pragma GCC diagnostic ignored "-Wpsabi" // vectors pass between inlined helpers only: no ABI involved (Clang warns too)
#endif
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ >= 12 && defined(__x86_64__) && \
    defined(GREGFOLD_VECTOR_LANES)
#define GREGFOLD_X86_LEVELS 1
#include <immintrin.h> // its intrinsics carry their own targets; the v3 and v4 copies use AVX2's gathers
#endif
#if defined(__GNUC__)
#define GREGFOLD_KERNEL_INLINE inline __attribute__((always_inline))
#else
#define GREGFOLD_KERNEL_INLINE inline
#endif

namespace gregfold::detail {

// GREGFOLD_KERNEL_ISA tells each copy what it may use (the preprocessor does
// not see the target pragmas): 1 baseline, 3 x86-64-v3, 4 x86-64-v4.
namespace isa_baseline {
namespace {
#define GREGFOLD_KERNEL_ISA 1
#include "connect_kernels.inl"
#undef GREGFOLD_KERNEL_ISA
} // namespace
} // namespace isa_baseline

#if defined(GREGFOLD_X86_LEVELS)
#pragma GCC push_options
#pragma GCC target("arch=x86-64-v3")
namespace isa_v3 {
namespace {
#define GREGFOLD_KERNEL_ISA 3
#include "connect_kernels.inl"
#undef GREGFOLD_KERNEL_ISA
} // namespace
} // namespace isa_v3
#pragma GCC pop_options

#pragma GCC push_options
#pragma GCC target("arch=x86-64-v4")
namespace isa_v4 {
namespace {
#define GREGFOLD_KERNEL_ISA 4
#include "connect_kernels.inl"
#undef GREGFOLD_KERNEL_ISA
} // namespace
} // namespace isa_v4
#pragma GCC pop_options
#endif

namespace {

enum class Isa { baseline = 1, v3 = 3, v4 = 4 };

Isa cpu_isa() {
#if defined(GREGFOLD_X86_LEVELS)
    static const Isa isa = [] {
        __builtin_cpu_init();
        if (__builtin_cpu_supports("x86-64-v4")) return Isa::v4;
        if (__builtin_cpu_supports("x86-64-v3")) return Isa::v3;
        return Isa::baseline;
    }();
    return isa;
#else
    return Isa::baseline;
#endif
}

std::atomic<int> g_limit{4}; // set_kernel_isa's cap

// The copy to run: the CPU's best, within the cap. The v3 and v4 copies
// address points by 32-bit byte offsets from the first patch.
Isa best_isa(std::size_t patches) {
    constexpr std::size_t kMaxGatherPatches = std::size_t(std::numeric_limits<std::int32_t>::max()) / sizeof(Patch);
    const int isa = std::min(int(cpu_isa()), g_limit.load(std::memory_order_relaxed));
    return patches <= kMaxGatherPatches ? Isa(isa >= 4 ? 4 : (isa >= 3 ? 3 : 1)) : Isa::baseline;
}

} // namespace

int set_kernel_isa(int highest) {
    g_limit.store(std::max(highest, 1), std::memory_order_relaxed);
    return int(best_isa(0));
}

std::size_t first_non_finite(const Patch* patches, std::size_t first, std::size_t last) {
#if defined(GREGFOLD_X86_LEVELS)
    switch (best_isa(last)) {
    case Isa::v4: return isa_v4::first_non_finite(patches, first, last);
    case Isa::v3: return isa_v3::first_non_finite(patches, first, last);
    case Isa::baseline: break;
    }
#endif
    return isa_baseline::first_non_finite(patches, first, last);
}

VertexChunkResult plane_vertices(Patch* patches, const ConnectPlan& plan, std::size_t first, std::size_t last) {
#if defined(GREGFOLD_X86_LEVELS)
    switch (best_isa(plan.patch_count)) {
    case Isa::v4: return isa_v4::plane_vertices(patches, plan, first, last);
    case Isa::v3: return isa_v3::plane_vertices(patches, plan, first, last);
    case Isa::baseline: break;
    }
#endif
    return isa_baseline::plane_vertices(patches, plan, first, last);
}

EdgeRunResult connect_edges(Patch* patches, std::size_t patch_count, const SharedEdge* edges, const std::uint32_t* order,
                            std::size_t count, bool fall_back) {
#if defined(GREGFOLD_X86_LEVELS)
    switch (best_isa(patch_count)) {
    case Isa::v4: return isa_v4::connect_edges(patches, edges, order, count, fall_back);
    case Isa::v3: return isa_v3::connect_edges(patches, edges, order, count, fall_back);
    case Isa::baseline: break;
    }
#endif
    (void)patch_count;
    return isa_baseline::connect_edges(patches, edges, order, count, fall_back);
}

} // namespace gregfold::detail
