// Uses each library through its public API only: connects two patches
// (core), imports a garment (gltf: a file that is not there, an error that
// names it) and asks the Vulkan layer for a renderer without a device
// (vulkan: an invalid_argument error, no GPU needed); checks version.h
// against the package's version.
#include <cstdio>
#include <cstring>

#include <gregfold/connect.h>
#include <gregfold/evaluate.h>
#include <gregfold/gltf.h>
#include <gregfold/network_json.h>
#include <gregfold/version.h>
#include <gregfold/vulkan/renderer.h>

static_assert(GREGFOLD_VERSION == gregfold::kVersionMajor * 10000 + gregfold::kVersionMinor * 100 + gregfold::kVersionPatch);

int main() {
    using namespace gregfold;
    std::array<glm::vec3, 16> ga, gb;
    for (int j = 0; j < 4; ++j) {
        for (int i = 0; i < 4; ++i) {
            ga[i + 4 * j] = glm::vec3(float(i), float(j), 0.1f * float(i * j));
            gb[i + 4 * j] = glm::vec3(float(3 + i), float(j), 0.3f * float(j) - 0.2f * float(i));
        }
    }
    for (int j = 0; j < 4; ++j) gb[4 * j] = ga[3 + 4 * j];
    PatchNetwork net{{make_bezier_patch(ga), make_bezier_patch(gb)}, {{0, Edge::u1, 1, Edge::u0, false}}};
    if (!connect_all(net)) return 1;
    const double err = max_g1_error_degrees(net).value();
    const bool round_trip = from_json(to_json(net)).ok();
    const Result<GltfMesh> missing = load_gltf("no_such_garment.gltf");
    const bool gltf_names_file = !missing && missing.error().message.find("no_such_garment.gltf") != std::string::npos;
    const Result<vulkan::Renderer*> no_device = vulkan::create_renderer(vulkan::RendererCreateInfo{});
    const bool vulkan_refuses = !no_device && no_device.error().code == ErrorCode::invalid_argument;
#ifdef GREGFOLD_PACKAGE_VERSION
    const bool version_matches = std::strcmp(kVersionString, GREGFOLD_PACKAGE_VERSION) == 0;
    const char* version_note = version_matches ? "matches the package" : "DIFFERS FROM THE PACKAGE";
#else
    const bool version_matches = true; // add_subdirectory: version.h is the tree's own
    const char* version_note = "from the source tree";
#endif
    std::printf("consumer: Gregfold %s, seam G1 error %.6f deg, JSON round trip %s, glTF error %s, renderer without a "
                "device %s, version %s, S(0.5,0.5).z = %.4f\n",
                kVersionString, err, round_trip ? "ok" : "failed", gltf_names_file ? "names the file" : "WRONG",
                vulkan_refuses ? "refused" : "NOT REFUSED",
                version_note,
                evaluate(net.patches[0], 0.5f, 0.5f).position.z);
    return err < 0.01 && round_trip && gltf_names_file && vulkan_refuses && version_matches ? 0 : 1;
}
