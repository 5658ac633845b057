// The window's overlay, laid out in pixels from the top left: a status line
// (always shown) and below it the help panel of kWindowKeys (H toggles it),
// each light text on a dark backdrop, as host meshes (bitmap_font.h).
#pragma once

#include <cstddef>
#include <string_view>

#include "shapes.h"

namespace shoulder {

inline constexpr float kOverlayScale = 2.0f;          // screen pixels a font pixel
inline constexpr std::size_t kStatusCapacity = 1600; // quads: the status line's mesh never changes size
inline constexpr std::size_t kStatusChars = 100;     // the backdrop's width, in characters

struct OverlayMeshes {
    gregfold::headless::MeshData status_backdrop, help_backdrop, help_text;
};

// The parts that never change: the backdrops and the help panel's text.
OverlayMeshes overlay_meshes();

// The status line's text as exactly kStatusCapacity quads (the unused ones
// of no area), so a frame rewrites its mesh in place; reuses `into`'s storage.
void status_text(std::string_view text, gregfold::headless::MeshData& into);

} // namespace shoulder
