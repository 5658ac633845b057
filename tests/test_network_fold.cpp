#include <gtest/gtest.h>

#include <cmath>

#include <glm/glm.hpp>

#include <gregfold/network_fold.h>
#include <gregfold/sleeve.h>

#include "geometry_util.h"

using namespace gregfold;

namespace {

// The shoulder sample's sleeve (SleeveDesc's defaults).
SleeveDesc desc() { return SleeveDesc{}; }

// The sleeve's ring seam as network edges: row 0's v1 edges.
NetworkFoldDesc ring_seam(const Sleeve& s) {
    NetworkFoldDesc f;
    for (std::uint32_t i = 0; i < s.network.edges.size(); ++i) {
        const SharedEdge& e = s.network.edges[i];
        if (e.ea == Edge::v1 && e.a < std::uint32_t(s.desc.around)) f.seam.push_back(i);
    }
    f.lift_side = -s.desc.axis; // the row towards the shoulder lifts
    const int seam = 3 * s.desc.fold_row;
    for (int v = 0; v < s.desc.around; ++v) {
        f.weights.push_back({s.rest[std::size_t(seam * s.columns + 3 * v)], s.fold_weight[std::size_t(v)]});
    }
    f.max_fold = s.desc.max_fold;
    f.lift_ratio = s.desc.lift_ratio;
    return f;
}

} // namespace

TEST(NetworkFold, OnTheSleevesNetworkItMovesWhatTheSleeveMoves) {
    Sleeve rest = make_sleeve(desc()).value();
    Result<NetworkFold> fold = make_network_fold(rest.network, ring_seam(rest));
    ASSERT_TRUE(fold) << fold.error().message;
    EXPECT_EQ(fold.value().vertices.size(), 8u);
    for (const NetworkFold::Vertex& v : fold.value().vertices) {
        EXPECT_EQ(v.a.size(), 2u) << "the two lifting patches either side of the crossing edge";
        EXPECT_EQ(v.b.size(), 2u);
    }
    PatchNetwork net = rest.network;
    ASSERT_TRUE(apply_fold(net, fold.value(), 1.0));
    Sleeve folded = make_sleeve(desc()).value();
    ASSERT_TRUE(update_sleeve(folded, ArmPose{}, 1.0)); // rest pose, full fold
    const int seam = 3 * folded.desc.fold_row;
    for (int v = 0; v < folded.desc.around; ++v) {
        const glm::vec3 expect = folded.lattice[std::size_t((seam - 1) * folded.columns + 3 * v)];
        // Column v's patch in row 0 holds A at its (0, 2) point.
        const glm::vec3 got = net.patches[std::size_t(v)].at(0, 2);
        EXPECT_LT(glm::length(got - expect), 1e-5f) << "seam vertex " << v;
    }
}

TEST(NetworkFold, KeepsTheNetworkWatertightAndG1AfterConnecting) {
    Sleeve rest = make_sleeve(desc()).value();
    const NetworkFold fold = make_network_fold(rest.network, ring_seam(rest)).value();
    PatchNetwork net = rest.network;
    const ConnectPlan plan = make_connect_plan(net).value();
    ASSERT_TRUE(apply_fold(net, fold, 1.0));
    EXPECT_TRUE(validate(net)) << "every copy moved alike";
    ASSERT_TRUE(connect_all(net, plan));
    EXPECT_LT(max_g1_error_degrees(net).value(), 0.01);
    EXPECT_EQ(test::count_crossings(test::tessellate(net, 16), 1e-4f), 0u);
}

TEST(NetworkFold, BadSeamsAreErrors) {
    Sleeve rest = make_sleeve(desc()).value();
    NetworkFoldDesc d = ring_seam(rest);
    d.seam.push_back(9999);
    EXPECT_NE(make_network_fold(rest.network, d).error().message.find("9999"), std::string::npos);
    EXPECT_FALSE(make_network_fold(rest.network, NetworkFoldDesc{}));
    const NetworkFold fold = make_network_fold(rest.network, ring_seam(rest)).value();
    PatchNetwork net = rest.network;
    EXPECT_EQ(apply_fold(net, fold, std::nan("")).error().code, ErrorCode::non_finite);
}
