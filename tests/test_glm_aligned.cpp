// A host built with GLM's aligned types: this file is compiled with
// GLM_FORCE_DEFAULT_ALIGNED_GENTYPES and GLM_FORCE_INTRINSICS
// (tests/CMakeLists.txt), under which glm::vec3 is 16 bytes, while the
// libraries it links are built without them. Every public header of the
// built libraries must compile here (public_headers.h is generated from the
// include directories), and a Patch the host fills must have the layout the
// libraries read and upload.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <type_traits>

#include "glm_layout.h"
#include "public_headers.h" // every header of every library built, gregfold/version.h included

#ifndef GLM_FORCE_DEFAULT_ALIGNED_GENTYPES
#error "test_glm_aligned.cpp must be compiled with GLM_FORCE_DEFAULT_ALIGNED_GENTYPES"
#endif

namespace {

using gregfold::Patch;

// The option took effect: otherwise this file tests nothing.
static_assert(GLM_CONFIG_ALIGNED_GENTYPES == GLM_ENABLE, "GLM's aligned gentypes are not enabled in this TU");
static_assert(sizeof(glm::vec3) == 16 && alignof(glm::vec3) == 16, "the host's glm::vec3 is the aligned one");

// What the upload reads (240 bytes a patch, 20 points of 3 floats, no padding).
static_assert(sizeof(Patch) == gregfold::kPatchPoints * 3 * sizeof(float));
static_assert(alignof(Patch) == alignof(float));
static_assert(sizeof(gregfold::PackedVec3) == 3 * sizeof(float));
static_assert(std::is_same_v<decltype(Patch::points)::value_type, gregfold::PackedVec3>);
static_assert(offsetof(Patch, points) == 0);
// A host's aligned vectors convert to and from the packed points.
static_assert(std::is_convertible_v<glm::vec3, gregfold::PackedVec3>);
static_assert(std::is_convertible_v<gregfold::PackedVec3, glm::vec3>);

// A Bezier-like patch written through at() with the host's aligned vectors.
Patch patch_written_by_host() {
    Patch p;
    for (int j = 0; j < 4; ++j) {
        for (int i = 0; i < 4; ++i) {
            const glm::vec3 point(float(i), float(j), 0.25f * float(i * j));
            p.at(i, j) = point;
            if ((i == 1 || i == 2) && (j == 1 || j == 2)) p.at(i, j, 1) = point;
        }
    }
    return p;
}

} // namespace

// Every public struct holding GLM types (tests/glm_layout.h lists them) has
// the libraries' sizes and member offsets here: DrawSettings, Bounds, a
// TriangleMesh's elements ... are read where the host wrote them.
TEST(GlmAligned, EveryPublicStructHoldingGlmTypesHasTheLibrarysLayout) {
    const std::vector<gregfold_test::LayoutEntry> host = GF_LAYOUT_HERE();
    const std::vector<gregfold_test::LayoutEntry> library = gregfold_test::library_layout();
    ASSERT_EQ(host.size(), library.size());
    for (std::size_t i = 0; i < host.size(); ++i) {
        ASSERT_EQ(host[i].name, library[i].name);
        EXPECT_EQ(host[i].value, library[i].value) << host[i].name;
    }
}

TEST(GlmAligned, APatchFilledByTheHostIsReadAlikeByTheLibrary) {
    // is_bezier() is compiled without the option: it sees the host's twins
    // equal only if both sides agree on where each point is.
    Patch p = patch_written_by_host();
    EXPECT_TRUE(gregfold::is_bezier(p));
    // GLM's operators take one qualifier: mixing the two converts first.
    p.at(2, 1, 1) = glm::vec3(p.at(2, 1, 1)) + glm::vec3(0.0f, 0.0f, 0.5f);
    EXPECT_FALSE(gregfold::is_bezier(p));
}

TEST(GlmAligned, TheLibraryNamesThePointTheHostMadeNonFinite) {
    Patch p = patch_written_by_host();
    const int index = gregfold::point_index(2, 1, 1);
    p.points[index].y = std::numeric_limits<float>::quiet_NaN();
    const gregfold::Status s = gregfold::check_finite(p);
    ASSERT_FALSE(s);
    EXPECT_EQ(s.error().code, gregfold::ErrorCode::non_finite);
    EXPECT_NE(s.error().message.find("control point " + std::to_string(index) + " "), std::string::npos) << s.error().message;
}
