// Internal to gregfold::gltf: what the loader's steps share (the error
// helper, checked arithmetic, the import's memory budget).
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>

#include "gregfold/result.h"

namespace gregfold::gltf_detail {

namespace fs = std::filesystem;

inline Error fail(const fs::path& file, const std::string& what) { return Error{ErrorCode::parse, file.string() + ": " + what}; }

// A number from the file for a message, short whatever its size (%g).
inline std::string number(double v) {
    char text[32];
    std::snprintf(text, sizeof(text), "%g", v);
    return text;
}

// Offsets, lengths and counts come from the file and may be anything up to
// 2^64 - 1, so every sum and product of them goes through these: an
// overflow is an empty result, never a wrapped value.
inline std::optional<std::uint64_t> checked_add(std::uint64_t a, std::uint64_t b) {
    if (a > std::numeric_limits<std::uint64_t>::max() - b) return std::nullopt;
    return a + b;
}

inline std::optional<std::uint64_t> checked_mul(std::uint64_t a, std::uint64_t b) {
    if (a != 0 && b > std::numeric_limits<std::uint64_t>::max() / a) return std::nullopt;
    return a * b;
}

inline std::optional<std::uint64_t> checked_add(std::optional<std::uint64_t> a, std::optional<std::uint64_t> b) {
    return a && b ? checked_add(*a, *b) : std::nullopt;
}

inline std::optional<std::uint64_t> checked_mul(std::optional<std::uint64_t> a, std::optional<std::uint64_t> b) {
    return a && b ? checked_mul(*a, *b) : std::nullopt;
}

// The memory one import may allocate (GltfOptions::max_memory_bytes,
// docs/gltf.md#memory-budget): each large allocation is charged here before
// it is made, so a small file that declares huge data fails before the
// allocation, not after.
class Budget {
public:
    Budget(const fs::path& file, std::uint64_t limit) : file_(file), limit_(limit) {}

    // `bytes` (empty: it overflowed 64 bits) for `what`, or an error naming it.
    Status charge(std::optional<std::uint64_t> bytes, const std::string& what) {
        const std::optional<std::uint64_t> total = checked_add(std::optional<std::uint64_t>(used_), bytes);
        if (!total || *total > limit_) {
            return fail(file_, what + " needs " + (bytes ? std::to_string(*bytes) + " bytes" : std::string("more than 2^64 bytes")) +
                                   ", over the import's memory budget of " + std::to_string(limit_) + " bytes (" +
                                   std::to_string(used_) + " already used; GltfOptions::max_memory_bytes)");
        }
        used_ = *total;
        return {};
    }

    std::uint64_t used() const { return used_; }

private:
    const fs::path& file_;
    std::uint64_t limit_;
    std::uint64_t used_ = 0;
};

} // namespace gregfold::gltf_detail
