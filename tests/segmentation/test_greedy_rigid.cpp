#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "articulate/segmentation/greedy_rigid.hpp"
#include "rigid_scene.hpp"

using namespace articulate;
using namespace articulate::test;

namespace {

const BodyMotion kStill = [](int) { return Eigen::Isometry3d::Identity(); };

// A cabinet scene: static background, a drawer pulled 15 cm, a door opened 40 degrees.
std::vector<SceneBody> cabinet(int frames) {
    const double last = frames - 1;
    return {{120, {0, 0, 1.8}, 1.0, kStill},
            {40, {-0.3, 0.2, 1.2}, 0.25,
             [=](int t) { return translation(Eigen::Vector3d(0, 0, -0.15) * (t / last)); }},
            // Door features at least 10 cm from the hinge: nearer ones barely move and are, by
            // the method's definition, indistinguishable from the static body.
            {60, {0.45, -0.1, 1.3}, 0.3, [=](int t) {
                 return rotation_about({0.2, 0, 1.3}, {0, 1, 0}, 0.7 * t / last);
             }}};
}

}  // namespace

TEST(GreedyRigid, PaperConditionRecoversThreeBodiesExactlyWithKinectLikeNoise) {
    // 2 mm noise per coordinate (about the Kinect's quantization at 1.2 m), 20 % of observations missing (occlusion, depth holes).
    const RigidScene s = make_rigid_scene(cabinet(60), 60, 0.002, 0.2, 11);
    segmentation::GreedyConfig cfg;
    // Katz 2013 as published: agree with every member, raw points, no merging, fixed minimum.
    cfg.max_violation_fraction = 0.0;
    cfg.smoothing_half_window = 0;
    cfg.merge_clusters = false;
    cfg.min_cluster_fraction = 0.0;
    cfg.epsilon_reference_depth = 0.0;
    const auto r = segmentation::segment_greedy(s.tracks, cfg);
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_EQ(r.num_bodies, 3);
    EXPECT_EQ(r.num_dropped, 0);
    EXPECT_TRUE(r.background_from_still_features);
    EXPECT_TRUE(same_partition(r.labels, s.truth)) << r.message;
    for (size_t f = 0; f < s.truth.size(); ++f)
        if (s.truth[f] == 0) {
            EXPECT_EQ(r.labels[f], 0);
        }  // the static body is label 0
    ASSERT_EQ(r.body_sizes.size(), 3u);
    EXPECT_EQ(r.body_sizes[0], 120);
    EXPECT_EQ(r.body_sizes[1], 60);  // moving bodies by size
    EXPECT_EQ(r.body_sizes[2], 40);
}

TEST(GreedyRigid, DefaultToleranceKeepsNearlyAllFeaturesRight) {
    // The default lets a feature disagree with 10 % of a cluster: the door features whose
    // path runs alongside the drawer's may then join it. The bodies must still be found and
    // at least 95 % of the features assigned to their true body.
    const RigidScene s = make_rigid_scene(cabinet(60), 60, 0.002, 0.2, 11);
    const auto r = segmentation::segment_greedy(s.tracks, segmentation::GreedyConfig{});
    ASSERT_EQ(r.num_bodies, 3) << r.message;
    std::map<std::pair<int, int>, int> counts;  // (truth, label) -> features
    for (size_t f = 0; f < s.truth.size(); ++f) ++counts[{s.truth[f], r.labels[f]}];
    int right = 0;
    for (int body = 0; body < 3; ++body) {
        int best = 0;
        for (const auto& [key, n] : counts)
            if (key.first == body && key.second >= 0) best = std::max(best, n);
        right += best;
    }
    EXPECT_GE(right, static_cast<int>(0.95 * static_cast<double>(s.truth.size())));
    for (size_t f = 0; f < s.truth.size(); ++f)
        if (s.truth[f] == 0) {
            EXPECT_EQ(r.labels[f], 0);
        }
}

TEST(GreedyRigid, StaticSceneIsOneBody) {
    const RigidScene s = make_rigid_scene({{150, {0, 0, 1.5}, 1.0, kStill}}, 40, 0.003, 0.1, 2);
    const auto r = segmentation::segment_greedy(s.tracks, segmentation::GreedyConfig{});
    ASSERT_TRUE(r.ok);
    EXPECT_EQ(r.num_bodies, 1);
    for (int l : r.labels) EXPECT_EQ(l, 0);
}

TEST(GreedyRigid, SmallClustersAreDroppedAndCounted) {
    std::vector<SceneBody> bodies = cabinet(40);
    bodies.push_back({3, {0, 0.4, 1.0}, 0.05, [](int t) { return translation({0.01 * t, 0, 0}); }});
    const RigidScene s = make_rigid_scene(bodies, 40, 0.0, 0.0, 5);
    const auto r = segmentation::segment_greedy(s.tracks, segmentation::GreedyConfig{});
    EXPECT_EQ(r.num_bodies, 3);
    EXPECT_EQ(r.num_dropped_small_clusters, 3);
    EXPECT_EQ(r.num_clusters_dropped, 1);
    EXPECT_EQ(r.num_dropped, 3);
    for (size_t f = 0; f < s.truth.size(); ++f)
        if (s.truth[f] == 3) {
            EXPECT_EQ(r.labels[f], -1);
        }
    EXPECT_NE(r.message.find("dropped 3"), std::string::npos) << r.message;
}

TEST(GreedyRigid, FeaturesSeenInTooFewFramesAreDropped) {
    RigidScene s = make_rigid_scene(cabinet(30), 30, 0.0, 0.0, 8);
    for (int t = 3; t < 30; ++t) s.tracks.at(0, t) = TrackObservation{};  // seen in 3 frames
    const auto r = segmentation::segment_greedy(s.tracks, segmentation::GreedyConfig{});
    EXPECT_EQ(r.labels[0], -1);
    EXPECT_EQ(r.num_dropped_few_frames, 1);
}

TEST(GreedyRigid, MovingCameraTakesTheLargestClusterAsBackground) {
    // The whole scene moves in the camera (the camera moves); the drawer moves on top.
    const int frames = 40;
    const auto cam = [](int t) { return rotation_about({0, 0, 0}, {0, 1, 0}, 0.004 * t) *
                                        translation({0.003 * t, 0, 0}); };
    std::vector<SceneBody> bodies{
        {100, {0, 0, 1.8}, 1.0, cam},
        {40, {-0.3, 0.2, 1.2}, 0.25, [=](int t) { return cam(t) * translation({0, 0, -0.004 * t}); }}};
    const RigidScene s = make_rigid_scene(bodies, frames, 0.002, 0.1, 4);
    const auto r = segmentation::segment_greedy(s.tracks, segmentation::GreedyConfig{});
    ASSERT_TRUE(r.ok);
    EXPECT_FALSE(r.background_from_still_features);
    EXPECT_EQ(r.num_bodies, 2);
    // With noise the paper's every-member condition drops the odd feature (one noisy pair
    // blocks it); the rest must be exact.
    EXPECT_LE(r.num_dropped, 4);
    EXPECT_TRUE(same_partition_of_kept(r.labels, s.truth));
    EXPECT_EQ(r.labels[0], 0);
}

TEST(GreedyRigid, MovingCameraWithGapsKeepsEveryBodyWhole) {
    // The same scene without noise and with 10 % of the observations missing: each feature's
    // smoothing window then holds other frames than its neighbour's. Smoothed by the window's
    // mean, features of one body would sit at different times and the moving camera would split
    // its background (it did); the local line is exact on this motion.
    const int frames = 40;
    const auto cam = [](int t) {
        return rotation_about({0, 0, 0}, {0, 1, 0}, 0.004 * t) * translation({0.003 * t, 0, 0});
    };
    std::vector<SceneBody> bodies{{100, {0, 0, 1.8}, 1.0, cam},
                                  {40, {-0.3, 0.2, 1.2}, 0.25, [=](int t) {
                                       return cam(t) * translation({0, 0, -0.004 * t});
                                   }}};
    const RigidScene s = make_rigid_scene(bodies, frames, 0.0, 0.1, 4);
    const auto r = segmentation::segment_greedy(s.tracks, segmentation::GreedyConfig{});
    ASSERT_TRUE(r.ok);
    EXPECT_EQ(r.num_bodies, 2) << r.message;
    EXPECT_EQ(r.num_dropped, 0) << r.message;
    EXPECT_TRUE(same_partition(r.labels, s.truth));
}

TEST(GreedyRigid, SeparationNeedsRelativeMotionAboveEpsilon) {
    // Two boxes side by side along x; the second slides along x by `travel`. Pair distances
    // along the motion change by up to `travel`, so the bodies separate once travel > epsilon.
    for (double travel : {0.01, 0.03}) {
        const std::vector<SceneBody> bodies{
            {60, {-0.2, 0, 1.2}, 0.2, kStill},
            {60, {0.2, 0, 1.2}, 0.2,
             [=](int t) { return translation({travel * t / 29.0, 0, 0}); }}};
        const RigidScene s = make_rigid_scene(bodies, 30, 0.0, 0.0, 6);
        segmentation::GreedyConfig fixed;  // Katz's one threshold, the same at every depth
        fixed.epsilon_reference_depth = 0.0;
        const auto r = segmentation::segment_greedy(s.tracks, fixed);
        EXPECT_EQ(r.num_bodies, travel > fixed.epsilon_motion ? 2 : 1) << "travel " << travel;
    }
}

// The same boxes at 1.2 m with the depth-dependent threshold (2 cm at 2.4 m, so 0.8 cm here,
// the floor): they separate after 1 cm of travel, which the fixed 2 cm cannot; a box that
// does not move still stays one body with its neighbour.
TEST(GreedyRigid, DepthScaledThresholdSeparatesNearBodiesSooner) {
    segmentation::GreedyConfig scaled;
    scaled.epsilon_reference_depth = 2.4;
    for (double travel : {0.0, 0.005, 0.012}) {
        const std::vector<SceneBody> bodies{
            {60, {-0.2, 0, 1.2}, 0.2, kStill},
            {60, {0.2, 0, 1.2}, 0.2,
             [=](int t) { return translation({travel * t / 29.0, 0, 0}); }}};
        const RigidScene s = make_rigid_scene(bodies, 30, 0.0, 0.0, 6);
        segmentation::GreedyConfig fixed_config;
        fixed_config.epsilon_reference_depth = 0.0;
        const auto fixed = segmentation::segment_greedy(s.tracks, fixed_config);
        const auto r = segmentation::segment_greedy(s.tracks, scaled);
        EXPECT_EQ(fixed.num_bodies, 1) << "travel " << travel;
        EXPECT_EQ(r.num_bodies, travel > scaled.epsilon_min ? 2 : 1) << "travel " << travel;
    }
    segmentation::GreedyConfig bad = scaled;
    bad.epsilon_min = 0.0;
    std::string why;
    EXPECT_FALSE(bad.is_valid(&why));
    EXPECT_NE(why.find("epsilon_min"), std::string::npos);
}

TEST(GreedyRigid, TooFewFeaturesIsAClearResultNotACrash) {
    const RigidScene s = make_rigid_scene({{3, {0, 0, 1}, 0.2, kStill}}, 10, 0.0, 0.0, 1);
    const auto r = segmentation::segment_greedy(s.tracks, segmentation::GreedyConfig{});
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(r.num_bodies, 0);
    EXPECT_NE(r.message.find("too few features"), std::string::npos);
    const auto e = segmentation::segment_greedy(FeatureTracks(), segmentation::GreedyConfig{});
    EXPECT_FALSE(e.ok);
}

TEST(GreedyRigid, ValidatesConfig) {
    segmentation::GreedyConfig c;
    c.epsilon_motion = -1;
    std::string why;
    EXPECT_FALSE(c.is_valid(&why));
    EXPECT_NE(why.find("epsilon"), std::string::npos);
    EXPECT_THROW(segmentation::segment_greedy(FeatureTracks(), c), std::invalid_argument);
}
