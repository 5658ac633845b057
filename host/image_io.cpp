#include "image_io.h"

#include <string>
#include <system_error>

#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-function"
#endif
#include <stb/stb_image.h>
#include <stb/stb_image_write.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace gregfold::headless {

Status write_png(const std::filesystem::path& path, const Image& img) {
    if (path.has_parent_path()) {
        std::error_code ec;
        std::filesystem::create_directories(path.parent_path(), ec);
    }
    // The host's pictures are for review: the fastest zlib level keeps them
    // lossless at about a third less time a frame than stb's default (8).
    // Set once (a thread-safe static): pictures may be written from several
    // threads, and stb reads the level from a global.
    [[maybe_unused]] static const bool level_set = (stbi_write_png_compression_level = 1, true);
    if (!stbi_write_png(path.string().c_str(), int(img.width), int(img.height), 4, img.rgba.data(), int(img.width * 4))) {
        return Error{ErrorCode::io, path.string() + ": cannot write PNG"};
    }
    return {};
}

Result<Image> read_png(const std::filesystem::path& path) {
    int w = 0, h = 0, n = 0;
    stbi_uc* data = stbi_load(path.string().c_str(), &w, &h, &n, 4);
    if (!data) return Error{ErrorCode::io, path.string() + ": cannot read PNG (" + stbi_failure_reason() + ")"};
    Image img;
    img.width = std::uint32_t(w);
    img.height = std::uint32_t(h);
    img.rgba.assign(data, data + std::size_t(w) * h * 4);
    stbi_image_free(data);
    return img;
}

} // namespace gregfold::headless
