// Shared by the libFuzzer harnesses (tests/fuzz/README.md): where an input
// goes when the code under test reads files, and how a broken invariant
// stops the run.
#pragma once

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <span>
#include <string>

#include <gregfold/patch.h>

namespace gregfold::fuzz {

// A broken invariant is a crash: libFuzzer keeps the input that caused it.
[[noreturn]] inline void invariant_failed(const char* what, const std::string& detail) {
    std::fprintf(stderr, "\ngregfold fuzz invariant broken: %s\n  %s\n", what, detail.c_str());
    std::fflush(stderr);
    std::abort();
}

#define GREGFOLD_FUZZ_CHECK(cond, detail)                                                                      \
    do {                                                                                                        \
        if (!(cond)) ::gregfold::fuzz::invariant_failed(#cond, (detail));                                     \
    } while (0)

// A folder of this process's own (so parallel jobs never share files) that
// holds nothing but the current input: a glTF's external URIs find nothing.
inline const std::filesystem::path& input_folder() {
    static const std::filesystem::path dir = [] {
        const std::filesystem::path d =
            std::filesystem::temp_directory_path() / ("gregfold-fuzz-" + std::to_string(::getpid()));
        std::filesystem::create_directories(d);
        return d;
    }();
    return dir;
}

// Writes the input to `name` in input_folder() and returns its path.
inline std::filesystem::path write_input(const std::uint8_t* data, std::size_t size, const std::string& name) {
    const std::filesystem::path path = input_folder() / name;
    std::ofstream file(path, std::ios::binary | std::ios::trunc);
    file.write(reinterpret_cast<const char*>(data), std::streamsize(size));
    file.close();
    if (!file) invariant_failed("the input could be written", path.string());
    return path;
}

// The index of the first patch holding a non-finite point, or -1.
inline long first_non_finite_patch(std::span<const Patch> patches) {
    for (std::size_t p = 0; p < patches.size(); ++p) {
        for (const glm::vec3& q : patches[p].points) {
            if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) return long(p);
        }
    }
    return -1;
}

} // namespace gregfold::fuzz
