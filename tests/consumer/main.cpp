// Connects two patches through the public API only and checks the seam.
#include <cstdio>

#include <gregfold/connect.h>
#include <gregfold/evaluate.h>
#include <gregfold/network_json.h>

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
    std::printf("consumer: seam G1 error %.6f deg, JSON round trip %s, S(0.5,0.5).z = %.4f\n", err,
                round_trip ? "ok" : "failed", evaluate(net.patches[0], 0.5f, 0.5f).position.z);
    return err < 0.01 && round_trip ? 0 : 1;
}
