// RGBA8 pictures on the CPU and their PNG files (stb): what the samples and
// benchmarks write, and what the golden-image tests compare. No Vulkan here;
// a render target's pixels become an Image through copy_pixels
// (render_target.h).
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include <gregfold/result.h>

namespace gregfold::headless {

struct Image {
    std::uint32_t width = 0, height = 0;
    std::vector<std::uint8_t> rgba;
};

// Creates the parent folders first.
Status write_png(const std::filesystem::path& path, const Image& image);
Result<Image> read_png(const std::filesystem::path& path);

} // namespace gregfold::headless
