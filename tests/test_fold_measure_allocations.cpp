// measure_fold allocates nothing per frame (gregfold/fold_measure.h): every
// operator new in this binary is counted, as tests/test_allocations.cpp does
// for the garment's update.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <new>

#include <gregfold/fold_measure.h>
#include <gregfold/garment.h>

#include "count_allocations.h"

using namespace gregfold;

TEST(Allocations, FoldMeasureAllocatesNothingPerFrame) {
    BodyConstraintDesc body;
    body.capsules.push_back({1, {0.0f, 0.0f, 0.0f}, {0.0f, -4.4f, 0.0f}, 0.72f});
    Garment g = garment_from_sleeve(make_sleeve(SleeveDesc{}).value(), body).value();
    FoldMeasure m = make_fold_measure(g, 17).value();
    ArmPose pose;
    double layered = 0.0;
    std::size_t allocations = 0;
    for (int f = 0; f < 12; ++f) {
        pose.angle = 3.14159265f * float(f) / 11.0f;
        ASSERT_TRUE(update_garment(g, sleeve_joint_matrices(pose)));
        const std::size_t before = g_allocations.load();
        Result<FoldFigures> figures = measure_fold(m, g);
        allocations += g_allocations.load() - before;
        ASSERT_TRUE(figures.ok());
        layered = std::max(layered, figures.value().layers.share);
    }
    EXPECT_EQ(allocations, 0u) << "heap allocations in 12 measurements";
    EXPECT_GT(layered, 0.0) << "the rays found the fold's layers";
}
