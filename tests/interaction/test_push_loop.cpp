// The push-to-segment loop on a tiny deterministic world (fake_push_world.hpp) whose object
// motion is scripted: ground truth (the rendered labels) judges every declared object.
#include <gtest/gtest.h>

#include "articulate/interaction/push_loop.hpp"
#include "fake_push_world.hpp"

namespace {

using namespace articulate;
using namespace articulate::interaction;
using articulate::test::FakeBox;
using articulate::test::FakePushWorld;

/// Two boxes side by side, touching (1 mm apart), of different sizes: their joint outline has
/// concave corners where they meet.
std::vector<FakeBox> touching_boxes() {
    FakeBox a, b;
    a.centre = {-0.04, 0.0};
    a.half_size = {0.04, 0.04, 0.04};
    a.label = 1;
    a.colour = {1.0, 0.6, 0.5};
    b.centre = {0.031, 0.0};
    b.half_size = {0.03, 0.03, 0.03};
    b.label = 2;
    b.colour = {0.5, 0.7, 1.0};
    return {a, b};
}

PushLoopConfig small_config(PushStrategy strategy, int pushes) {
    PushLoopConfig c;
    c.strategy = strategy;
    c.max_pushes = pushes;
    c.clustering.restarts = 4;
    return c;
}

// The pushed box drags its neighbour along by 70 % of its own displacement (about 8 px less
// over the push). Over the push's 15 frame steps the two motions differ by about 0.5 px per
// step, within Algorithm 1's inlier residual of 1 px; over the loop's keyframes by several
// pixels: the two are separated and both taken away, each declaration pure.
TEST(PushLoop, SeparatesTwoTouchingBoxesThatMoveDifferently) {
    for (PushStrategy strategy : {PushStrategy::Corners, PushStrategy::Random}) {
        FakePushWorld world(touching_boxes(), 0.7);
        const PushLoopResult r = run_push_loop(world, small_config(strategy, 4));
        ASSERT_TRUE(r.ok) << r.message;
        EXPECT_EQ(world.segmented, 2) << r.message;
        EXPECT_EQ(world.wrong, 0) << r.message;
        EXPECT_TRUE(r.table_cleared) << r.message;
        ASSERT_FALSE(r.pushes.empty());
        EXPECT_GT(r.pushes[0].num_features, 30);
        for (const PushRecord& p : r.pushes)
            for (const SegmentedObject& o : p.declared) {
                EXPECT_GE(static_cast<int>(o.pixels.size()), PushLoopConfig{}.min_segment_features);
                EXPECT_GT(o.motion, PushLoopConfig{}.min_motion);
                EXPECT_EQ(o.pixels.size(), o.points.size());
            }
    }
}

// Objects that always move as one rigid body cannot be told apart by their motion (the
// method's premise): the loop declares the pair, which the judge rejects as impure, and never
// claims a separation it did not see.
TEST(PushLoop, CannotSeparateBoxesThatAlwaysMoveTogether) {
    FakePushWorld world(touching_boxes(), 1.0);
    const PushLoopResult r = run_push_loop(world, small_config(PushStrategy::Corners, 2));
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_EQ(world.segmented, 0);
    EXPECT_GE(world.wrong, 1);
    EXPECT_FALSE(r.table_cleared);
}

// Pushes that move nothing declare nothing: a cluster needs motion to become an object.
TEST(PushLoop, DeclaresNothingWhenNothingMoves) {
    FakePushWorld world(touching_boxes(), 0.4);
    world.freeze();
    const PushLoopResult r = run_push_loop(world, small_config(PushStrategy::Corners, 2));
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_EQ(r.num_declared, 0);
    EXPECT_EQ(world.pushes, 2);
    ASSERT_EQ(r.pushes.size(), 2u);
    EXPECT_GT(r.pushes[0].num_features, 30);
    for (const PushRecord& p : r.pushes)
        for (const ClusterReport& c : p.clusters) EXPECT_FALSE(c.declared);
}

// A box textured only at its two ends gives two clusters of features, 8 cm apart: the loop
// declares both parts, takes the box away with the first, sees in a new view that the second
// part went with it (only the small box, 3.5 cm away, is left), and does not grasp it again.
TEST(PushLoop, DoesNotGraspAPartOfAnObjectAlreadyTaken) {
    FakeBox banded, small;
    banded.centre = {0.0, 0.0};
    banded.half_size = {0.07, 0.03, 0.04};
    banded.blank_band = 0.04;
    banded.label = 1;
    small.centre = {0.13, 0.0};
    small.half_size = {0.025, 0.025, 0.05};
    small.label = 2;
    small.colour = {0.5, 0.7, 1.0};
    FakePushWorld world({banded, small}, 0.0);
    const PushLoopResult r = run_push_loop(world, small_config(PushStrategy::Corners, 3));
    ASSERT_TRUE(r.ok) << r.message;
    ASSERT_FALSE(r.pushes.empty());
    const PushRecord& first = r.pushes[0];
    EXPECT_EQ(first.declared.size(), 2u);
    EXPECT_EQ(first.num_taken, 1);
    EXPECT_EQ(first.num_vanished, 1);
    EXPECT_EQ(world.segmented, 2);  // the small box with a later push
    EXPECT_EQ(world.wrong, 0);
}

TEST(PushLoop, RejectsAnInvalidConfig) {
    FakePushWorld world(touching_boxes(), 0.4);
    PushLoopConfig c;
    c.cluster_keyframes = 1;
    const PushLoopResult r = run_push_loop(world, c);
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.message.find("cluster_keyframes"), std::string::npos) << r.message;
    EXPECT_EQ(world.pushes, 0);
}

}  // namespace
