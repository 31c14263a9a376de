#include <gtest/gtest.h>

#include "articulate/core/feature_tracks.hpp"

namespace articulate {
namespace {

TEST(FeatureTracks, GrowingKeepsObservations) {
    FeatureTracks tracks(2, 3);
    tracks.at(1, 2).seen = true;
    tracks.at(1, 2).has_point = true;
    tracks.at(1, 2).point = {1.0f, 2.0f, 3.0f};
    EXPECT_EQ(tracks.add_frame(), 3);
    EXPECT_EQ(tracks.add_feature({0.5f, 0.5f, 0.5f}), 2);
    EXPECT_EQ(tracks.num_frames(), 4);
    EXPECT_EQ(tracks.num_features(), 3);
    EXPECT_TRUE(tracks.at(1, 2).has_point);
    EXPECT_FLOAT_EQ(tracks.at(1, 2).point.z(), 3.0f);
    EXPECT_FALSE(tracks.at(1, 3).seen);
    EXPECT_FALSE(tracks.at(2, 0).seen);
    EXPECT_EQ(tracks.num_points(1), 1);
    EXPECT_FLOAT_EQ(tracks.colour(2).x(), 0.5f);
}

// depth_noise_scale against the formula by hand: the median of the depths where each feature is
// first seen with a point (a later, nearer observation does not count), squared over the
// reference beyond it, 1 within it, without depth, or with the reference off.
TEST(FeatureTracks, DepthNoiseScaleIsTheSquaredMedianFirstDepthOverTheReference) {
    FeatureTracks tracks(4, 3);
    const auto put = [&](int f, int t, double z) {
        TrackObservation& o = tracks.at(f, t);
        o.seen = o.has_point = true;
        o.point = Eigen::Vector3f(0.1f, -0.2f, static_cast<float>(z));
    };
    put(0, 0, 1.0);
    put(1, 1, 3.0);
    put(1, 2, 1.0);  // nearer later: the first point counts
    put(2, 0, 4.0);
    tracks.at(3, 1).seen = true;  // seen without depth: no first depth
    EXPECT_DOUBLE_EQ(depth_noise_scale(tracks, {0, 1, 2, 3}, 2.0), 1.5 * 1.5);
    EXPECT_DOUBLE_EQ(depth_noise_scale(tracks, {0, 1, 2}, 0.0), 1.0);
    EXPECT_DOUBLE_EQ(depth_noise_scale(tracks, {0, 1, 2}, 4.0), 1.0);
    EXPECT_DOUBLE_EQ(depth_noise_scale(tracks, {2}, 2.0), 4.0);
    EXPECT_DOUBLE_EQ(depth_noise_scale(tracks, {3}, 2.0), 1.0);
    EXPECT_DOUBLE_EQ(depth_noise_scale(tracks, {}, 2.0), 1.0);
}

}  // namespace
}  // namespace articulate
