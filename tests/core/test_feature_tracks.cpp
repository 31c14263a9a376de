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

}  // namespace
}  // namespace articulate
