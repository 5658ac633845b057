// UVs (TEXCOORD_0) through build_garment: GarmentBuild::uvs holds each
// patch's corner UVs, taken per face corner (gregfold/garment_builder.h).
#include <gtest/gtest.h>

#include <cmath>

#include <gregfold/garment_builder.h>

using namespace gregfold;

namespace {

// A 3 x 3 grid of unit quads in z = 0, each quad with its own four vertices
// (welded by position) and UVs u = x / 3, v = y / 3, except that the quads
// of the last column have u shifted by 0.25: a UV seam along x = 2, where
// welded vertices carry two UVs.
constexpr float kSeamShift = 0.25f;

glm::vec2 grid_uv(const glm::vec3& corner, int column) {
    return {corner.x / 3.0f + (column == 2 ? kSeamShift : 0.0f), corner.y / 3.0f};
}

TriangleMesh uv_grid() {
    TriangleMesh m;
    for (int j = 0; j < 3; ++j) {
        for (int i = 0; i < 3; ++i) {
            const auto base = std::uint32_t(m.positions.size());
            for (const glm::vec2 c : {glm::vec2(0, 0), glm::vec2(1, 0), glm::vec2(1, 1), glm::vec2(0, 1)}) {
                const glm::vec3 p(float(i) + c.x, float(j) + c.y, 0.0f);
                m.positions.push_back(p);
                m.uvs.push_back(grid_uv(p, i));
            }
            for (std::uint32_t k : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(base + k);
        }
    }
    return m;
}

} // namespace

TEST(GarmentUvs, QuadGridPatchCornerUvsAreTheMeshsPerFaceCorner) {
    Result<GarmentBuild> b = build_garment(uv_grid());
    ASSERT_TRUE(b) << b.error().message;
    const std::vector<Patch>& patches = b.value().network.patches;
    const std::vector<PatchUv>& uvs = b.value().uvs;
    ASSERT_EQ(patches.size(), 9u) << "one patch a quad";
    ASSERT_EQ(uvs.size(), patches.size());
    for (std::size_t p = 0; p < patches.size(); ++p) {
        // PatchUv's corners sit at control points 0, 3, 12, 15.
        const std::array<glm::vec3, 4> corners = {patches[p].points[0], patches[p].points[3], patches[p].points[12],
                                                  patches[p].points[15]};
        const glm::vec3 centre = 0.25f * (corners[0] + corners[1] + corners[2] + corners[3]);
        const int column = int(std::floor(centre.x));
        for (std::size_t k = 0; k < 4; ++k) {
            const glm::vec2 expected = grid_uv(corners[k], column);
            EXPECT_NEAR(uvs[p].corners[k].x, expected.x, 1e-6f) << "patch " << p << " corner " << k;
            EXPECT_NEAR(uvs[p].corners[k].y, expected.y, 1e-6f) << "patch " << p << " corner " << k;
        }
    }
}

TEST(GarmentUvs, AMeshWithoutUvsGivesNone) {
    TriangleMesh m = uv_grid();
    m.uvs.clear();
    Result<GarmentBuild> b = build_garment(m);
    ASSERT_TRUE(b) << b.error().message;
    EXPECT_TRUE(b.value().uvs.empty());
}

TEST(GarmentUvs, UvCountOtherThanThePositionsIsAnError) {
    TriangleMesh m = uv_grid();
    m.uvs.pop_back();
    Result<GarmentBuild> b = build_garment(m);
    ASSERT_FALSE(b);
    EXPECT_NE(b.error().message.find("uvs"), std::string::npos) << b.error().message;
}
