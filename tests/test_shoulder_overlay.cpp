// The shoulder window's overlay (samples/shoulder/overlay.h, bitmap_font.h):
// the help text can be drawn, and the status line's mesh keeps its size.
#include <string>

#include <gtest/gtest.h>

#include "bitmap_font.h"
#include "overlay.h"
#include "window_keys.h"

namespace shoulder {
namespace {

TEST(ShoulderOverlay, EveryCharacterOfTheHelpHasAGlyph) {
    std::string text = "Keys (H hides this)";
    for (const KeyHelp& k : kWindowKeys) text += std::string(k.keys) + k.action;
    for (char c : text) EXPECT_NE(glyph_rows(c), nullptr) << "no glyph for '" << c << "'";
}

TEST(ShoulderOverlay, StatusLineAlwaysHasItsCapacityOfQuads) {
    gregfold::headless::MeshData m;
    for (const std::string& line : {std::string(), std::string("raise 90 deg"), std::string(500, '#')}) {
        status_text(line, m);
        EXPECT_EQ(m.vertices.size(), 4 * kStatusCapacity) << line.size() << " characters";
        EXPECT_EQ(m.indices.size(), 6 * kStatusCapacity) << line.size() << " characters";
    }
}

TEST(ShoulderOverlay, TextQuadsFaceTheViewerUnderBackFaceCulling) {
    gregfold::headless::MeshData m;
    append_text(m, "H", 0.0f, 0.0f, 1.0f, 0.0f);
    ASSERT_FALSE(m.indices.empty());
    // Vulkan's front face with VK_FRONT_FACE_COUNTER_CLOCKWISE: a positive
    // signed area in framebuffer coordinates (y down), here pixels.
    for (std::size_t t = 0; t < m.indices.size(); t += 3) {
        const glm::vec3 a = m.vertices[m.indices[t]].position, b = m.vertices[m.indices[t + 1]].position,
                        c = m.vertices[m.indices[t + 2]].position;
        const float area = -0.5f * ((a.x * b.y - b.x * a.y) + (b.x * c.y - c.x * b.y) + (c.x * a.y - a.x * c.y));
        EXPECT_GT(area, 0.0f) << "triangle " << t / 3;
    }
}

} // namespace
} // namespace shoulder
