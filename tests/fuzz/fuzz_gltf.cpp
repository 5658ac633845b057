// libFuzzer harness: a glTF file (.gltf text, or .glb binary when built with
// GREGFOLD_FUZZ_GLB) goes through load_gltf and, when it loads, on into
// build_garment. Invariants (tests/fuzz/README.md):
// - nothing crashes, leaks or trips AddressSanitizer or UBSan;
// - a load error names the input file; a build error has a message;
// - a built garment has no non-finite control point, skin weight or G1 figure;
// - a loaded skin poses, at rest and with each of its clips at times before,
//   inside and after its keys, without an error (docs/gltf.md#joint-matrices).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <gregfold/garment_builder.h>
#include <gregfold/gltf.h>

#include "fuzz_harness.h"

namespace {

using namespace gregfold;

#ifdef GREGFOLD_FUZZ_GLB
constexpr const char* kInputName = "fuzz-input.glb";
#else
constexpr const char* kInputName = "fuzz-input.gltf";
#endif

void check_garment(const GarmentBuild& g) {
    const long bad = fuzz::first_non_finite_patch(g.network.patches);
    GREGFOLD_FUZZ_CHECK(bad < 0, "build_garment made patch " + std::to_string(bad) + " non-finite");
    GREGFOLD_FUZZ_CHECK(g.skin.empty() || g.skin.size() == g.network.patches.size() * kPatchPoints,
                        "skin entries: " + std::to_string(g.skin.size()));
    for (std::size_t i = 0; i < g.skin.size(); ++i) {
        const glm::vec4& w = g.skin[i].weights;
        GREGFOLD_FUZZ_CHECK(std::isfinite(w.x) && std::isfinite(w.y) && std::isfinite(w.z) && std::isfinite(w.w),
                            "skin weight of control point " + std::to_string(i) + " is non-finite");
    }
    GREGFOLD_FUZZ_CHECK(std::isfinite(g.report.max_g1_error_degrees), "max_g1_error_degrees is non-finite");
}

void check_poses(const GltfMesh& m) {
    GltfPoseScratch scratch;
    std::vector<glm::mat4> joints(m.skin.joint_nodes.size());
    const Status rest = rest_joint_matrices(m.skin, scratch, joints);
    GREGFOLD_FUZZ_CHECK(rest.ok(), "rest_joint_matrices failed on a loaded skin: " + (rest ? std::string() : rest.error().message));
    for (const GltfAnimation& clip : m.animations) {
        const double span = double(clip.end) - double(clip.start);
        for (double time : {double(clip.start) - 1.0, double(clip.start) + 0.37 * span, double(clip.end) + 1.0}) {
            const Status s = animated_joint_matrices(m.skin, clip, time, scratch, joints);
            GREGFOLD_FUZZ_CHECK(s.ok(), "animated_joint_matrices failed on a loaded clip: " + (s ? std::string() : s.error().message));
        }
    }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
#ifdef GREGFOLD_FUZZ_GLB
    // Byte 0 is the harness's own: bit 0 set rewrites the GLB header's total
    // length to the true file size, so mutations get past that check.
    if (size < 1) return 0;
    const bool fix_length = (data[0] & 1) != 0;
    std::string bytes(reinterpret_cast<const char*>(data + 1), size - 1);
    if (fix_length && bytes.size() >= 12) {
        const std::uint32_t length = std::uint32_t(bytes.size());
        std::memcpy(bytes.data() + 8, &length, 4); // little-endian, as the GLB header
    }
    const std::filesystem::path path =
        fuzz::write_input(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size(), kInputName);
#else
    const std::filesystem::path path = fuzz::write_input(data, size, kInputName);
#endif
    GltfOptions options;
    // Far below the default 20 million, so no input spends seconds on one
    // zero-filled accessor; the limit itself is tested in test_gltf.cpp.
    options.max_elements = 1u << 20;
    Result<GltfMesh> loaded = load_gltf(path, options);
    if (!loaded) {
        const std::string& m = loaded.error().message;
        GREGFOLD_FUZZ_CHECK(m.find(kInputName) != std::string::npos, "load error without the file name: " + m);
        GREGFOLD_FUZZ_CHECK(m.size() > path.string().size() + 2, "load error says nothing: " + m);
        return 0;
    }
    check_poses(loaded.value());
    GarmentBuildOptions build_options;
    build_options.measure_g1 = loaded.value().mesh.indices.size() <= 3 * 256; // measuring is slow on large meshes
    Result<GarmentBuild> built = build_garment(loaded.value().mesh, build_options);
    if (!built) {
        GREGFOLD_FUZZ_CHECK(!built.error().message.empty(), "build error without a message");
        return 0;
    }
    check_garment(built.value());
    return 0;
}
