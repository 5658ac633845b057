// A 5 x 7 bitmap font for the window's overlay, drawn by the host's mesh
// renderer as quads in pixel coordinates (there is no font library): each
// run of lit pixels in a glyph row is one quad. Upper case, digits and the
// punctuation the help text uses; lower case is drawn as upper case, and a
// character without a glyph as '?'.
#pragma once

#include <cstdint>
#include <string_view>

#include <glm/mat4x4.hpp>

#include "shapes.h"

namespace shoulder {

inline constexpr int kGlyphColumns = 5, kGlyphRows = 7;
inline constexpr int kGlyphAdvance = kGlyphColumns + 1; // one column between characters
inline constexpr int kLineAdvance = kGlyphRows + 3;     // in font pixels

// Rows top to bottom, kGlyphColumns characters each, '#' lit; null for a
// character the font does not have.
const char* glyph_rows(char c);

// Appends `text` at pixel (x, y) (its top left; y down), each font pixel
// `scale` screen pixels, as quads facing +z at depth z; stops before
// `max_quads` in all would be passed. Returns the x after the last character.
float append_text(gregfold::headless::MeshData& into, std::string_view text, float x, float y, float scale, float z,
                  std::size_t max_quads = SIZE_MAX);

// One quad from (x0, y0) to (x1, y1), pixels, facing +z at depth z.
void append_quad(gregfold::headless::MeshData& into, float x0, float y0, float x1, float y1, float z);

// Pixels (x right, y down, from the top left) to Vulkan clip space, depth z
// kept: the overlay's view_proj for a target `width` x `height`.
glm::mat4 pixel_projection(std::uint32_t width, std::uint32_t height);

} // namespace shoulder
