#include <gtest/gtest.h>

#include "articulate/core/error.hpp"
#include "articulate/eval/evidence.hpp"
#include "articulate/eval/tracks_csv.hpp"
#include "common/test_support.hpp"

namespace articulate::eval {
namespace {

// A 40x30 label image: body 1 fills x in [10, 19], y in [5, 14]; the rest is 0.
cv::Mat labels_image() {
    cv::Mat l = cv::Mat::zeros(30, 40, CV_16UC1);
    l(cv::Rect(10, 5, 10, 10)).setTo(1);
    return l;
}

// Features at the four corners of body 1 (estimated 1), two background features (estimated 0)
// and one background feature the estimate wrongly put on body 1.
FeatureTracks make_tracks(std::vector<int>& est) {
    const std::vector<Eigen::Vector2f> px{{10, 5}, {19, 5},  {19, 14}, {10, 14},
                                          {2, 2},  {30, 20}, {25, 5}};
    est = {1, 1, 1, 1, 0, 0, 1};
    FeatureTracks t(static_cast<int>(px.size()), 2);
    for (int f = 0; f < t.num_features(); ++f) {
        for (int k = 0; k < 2; ++k) {
            TrackObservation& o = t.at(f, k);
            o.seen = o.has_point = true;
            o.pixel = px[static_cast<size_t>(f)];
            o.point = Eigen::Vector3f(0.01f * px[f].x(), 0.01f * px[f].y(), 1.0f);
        }
    }
    return t;
}

TEST(Evidence, FeatureLabelsOverlapPixelsAndCentroids) {
    std::vector<int> est;
    const FeatureTracks tracks = make_tracks(est);
    const SegmentationEvidence ev = collect_evidence(tracks, est, {labels_image()}, {0});
    EXPECT_EQ(ev.true_labels, (std::vector<int>{1, 1, 1, 1, 0, 0, 0}));
    EXPECT_EQ(ev.feature_overlap.at({1, 1}), 4);
    EXPECT_EQ(ev.feature_overlap.at({0, 1}), 1);
    EXPECT_EQ(ev.true_features.at(0), 3);
    EXPECT_EQ(ev.estimated_features.at(1), 5);
    // Body 1's estimated mask: the hull of its five features, which spans the true square
    // (100 px) and the triangle out to (25, 5) (outside it: false positives).
    EXPECT_EQ(ev.mask_frames, 1);
    EXPECT_EQ(ev.true_pixels.at(1), 100);
    EXPECT_EQ(ev.pixel_overlap.at({1, 1}), 100);
    EXPECT_GT(ev.estimated_pixels.at(1), 100);
    const Eigen::Vector3d c = ev.true_centroids.at(1);
    EXPECT_NEAR(c.x(), 0.145, 1e-6);
    EXPECT_NEAR(c.y(), 0.095, 1e-6);
    EXPECT_THROW(collect_evidence(tracks, est, {}, {0}), std::invalid_argument);
}

// Masks scored at frames 0 and 2 of three. Feature 0 is kept on body 1 and seen only at frame
// 1: it is labelled there, so that its body is matched. Feature 1, seen only at frame 1 too but
// dropped by the segmentation, stays unlabelled, as the adjusted Rand index always sampled
// dropped features at the scored frames. Feature 2 is seen at frames 1 and 2 and labelled at
// 2, a scored frame, where it has moved onto the background.
TEST(Evidence, KeptFeatureSeenOnlyBetweenTheScoredFramesIsLabelledWhereItWasFound) {
    FeatureTracks t(3, 3);
    const auto see = [&](int f, int frame, Eigen::Vector2f px) {
        TrackObservation& o = t.at(f, frame);
        o.seen = o.has_point = true;
        o.pixel = px;
        o.point = Eigen::Vector3f(0.01f * px.x(), 0.01f * px.y(), 1.0f);
    };
    see(0, 1, {12, 7});
    see(1, 1, {14, 8});
    see(2, 1, {15, 9});
    see(2, 2, {30, 20});
    const std::vector<int> est{1, -1, 1};
    const std::vector<cv::Mat> images{labels_image(), labels_image(), labels_image()};
    const SegmentationEvidence ev = collect_evidence(t, est, images, {0, 1, 2}, {0, 2});
    EXPECT_EQ(ev.true_labels, (std::vector<int>{1, -1, 0}));
    EXPECT_EQ(ev.feature_overlap.at({1, 1}), 1);
    EXPECT_EQ(ev.feature_overlap.at({0, 1}), 1);
    EXPECT_EQ(ev.mask_frames, 2);  // masks at the scored frames only
    EXPECT_NEAR(ev.true_centroids.at(1).x(), 0.12, 1e-6);
    // Given only the scored frames, the kept feature is not seen there and stays unlabelled.
    const SegmentationEvidence sampled =
        collect_evidence(t, est, {labels_image(), labels_image()}, {0, 2});
    EXPECT_EQ(sampled.true_labels, (std::vector<int>{-1, -1, 0}));
    EXPECT_EQ(sampled.feature_overlap.count({1, 1}), 0u);
}

TEST(TracksCsv, RoundTripAndErrors) {
    std::vector<int> est;
    FeatureTracks tracks = make_tracks(est);
    tracks.at(2, 1).has_point = false;
    tracks.at(3, 0).seen = tracks.at(3, 0).has_point = false;
    test::TempDir dir;
    write_tracks_csv(dir / "tracks.csv", tracks, est);
    const LabelledTracks back = read_tracks_csv(dir / "tracks.csv");
    EXPECT_EQ(back.labels, est);
    ASSERT_EQ(back.tracks.num_features(), tracks.num_features());
    ASSERT_EQ(back.tracks.num_frames(), 2);
    for (int f = 0; f < tracks.num_features(); ++f) {
        for (int t = 0; t < 2; ++t) {
            const TrackObservation &a = tracks.at(f, t), &b = back.tracks.at(f, t);
            EXPECT_EQ(a.seen, b.seen);
            if (!a.seen) continue;
            EXPECT_EQ(a.has_point, b.has_point);
            EXPECT_NEAR((a.pixel - b.pixel).norm(), 0.0, 1e-4);
            if (a.has_point) {
                EXPECT_NEAR((a.point - b.point).norm(), 0.0, 1e-5);
            }
        }
    }
    test::write_text(dir / "bad.csv",
                     "feature,frame,u,v,x,y,z,label\n0,0,1,2,,,,1\n0,1,1,2,,,,2\n");
    try {
        read_tracks_csv(dir / "bad.csv");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("more than one label"), std::string::npos);
    }
    test::write_text(dir / "bad2.csv", "feature,frame,u,v,x,y,z,label\n0,0,one,2,,,,1\n");
    try {
        read_tracks_csv(dir / "bad2.csv");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("bad2.csv:2"), std::string::npos) << e.what();
    }
    EXPECT_THROW(read_tracks_csv(dir / "none.csv"), InputError);
}

}  // namespace
}  // namespace articulate::eval
