#include "overlay.h"

#include <algorithm>
#include <cstring>
#include <string>

#include "bitmap_font.h"
#include "window_keys.h"

namespace shoulder {

namespace {

constexpr float kMargin = 8.0f;                        // from the window's corner and around each text
constexpr float kLine = kLineAdvance * kOverlayScale;  // pixels a line
constexpr float kChar = kGlyphAdvance * kOverlayScale; // pixels a character
constexpr float kKeyColumn = 12;                       // characters: the keys, then what they do
constexpr float kBackdropDepth = 0.001f, kTextDepth = 0.0f; // text in front of its backdrop

float help_top() { return kMargin + kLine + 3.0f * kMargin; }

} // namespace

OverlayMeshes overlay_meshes() {
    OverlayMeshes m;
    append_quad(m.status_backdrop, kMargin, kMargin, 3.0f * kMargin + kStatusChars * kChar, 3.0f * kMargin + kLine,
                kBackdropDepth);
    const float top = help_top(), left = 2.0f * kMargin;
    float y = top + kMargin;
    float widest = 0.0f;
    const auto line = [&](std::string_view text, float x) {
        widest = std::max(widest, append_text(m.help_text, text, x, y, kOverlayScale, kTextDepth));
    };
    line("Keys (H hides this)", left);
    y += 1.5f * kLine;
    for (const KeyHelp& k : kWindowKeys) {
        line(k.keys, left);
        line(k.action, left + kKeyColumn * kChar);
        y += kLine;
    }
    append_quad(m.help_backdrop, kMargin, top, widest + kMargin, y + kMargin, kBackdropDepth);
    return m;
}

void status_text(std::string_view text, gregfold::headless::MeshData& into) {
    into.vertices.clear();
    into.indices.clear();
    const float x = 2.0f * kMargin, y = 2.0f * kMargin;
    append_text(into, text.substr(0, kStatusChars), x, y, kOverlayScale, kTextDepth, kStatusCapacity);
    while (into.vertices.size() < 4 * kStatusCapacity) append_quad(into, x, y, x, y, kTextDepth);
}

} // namespace shoulder
