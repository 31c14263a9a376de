#include <gtest/gtest.h>

#include "articulate/tracking/sift_keyframes.hpp"
#include "synthetic_images.hpp"

using namespace articulate;
using articulate::test::make_frame;
using articulate::test::random_texture;

namespace {

// A static textured scene with an "arm" (a differently textured bar) that sweeps across its
// left part during frames 6..24 and is gone from frame 25 on.
cv::Mat scene_with_arm(const cv::Mat& scene, const cv::Mat& arm_texture, int t) {
    cv::Mat img = scene.clone();
    if (t >= 6 && t < 25) {
        const int x = 40 + 8 * (t - 6);
        const cv::Rect bar(x, 0, 160, scene.rows);
        arm_texture(cv::Rect(0, 0, bar.width, bar.height)).copyTo(img(bar));
    }
    return img;
}

struct ArmRun {
    FeatureTracks tracks;
    int features_hidden_then_seen_again = 0;  // created at frame 0, unseen at some frame, seen at the end
    double max_return_error = 0.0;            // [px] against the frame-0 position (static scene)
};

template <class Tracker, class Config>
ArmRun run_arm_sequence(const Config& cfg) {
    PinholeCamera cam;
    const cv::Mat scene = random_texture(cam.width, cam.height, 21);
    const cv::Mat arm = random_texture(cam.width, cam.height, 22);
    Tracker tracker(cam, cfg);
    const int frames = 40;
    for (int t = 0; t < frames; ++t) tracker.add_frame(make_frame(t, scene_with_arm(scene, arm, t)));
    ArmRun r;
    r.tracks = tracker.tracks();
    for (int f = 0; f < r.tracks.num_features(); ++f) {
        if (!r.tracks.at(f, 0).seen) continue;
        bool hidden = false;
        for (int t = 1; t < frames; ++t) hidden = hidden || !r.tracks.at(f, t).seen;
        if (!hidden || !r.tracks.at(f, frames - 1).seen) continue;
        ++r.features_hidden_then_seen_again;
        r.max_return_error = std::max(
            r.max_return_error,
            static_cast<double>((r.tracks.at(f, frames - 1).pixel - r.tracks.at(f, 0).pixel).norm()));
    }
    return r;
}

}  // namespace

TEST(SiftKeyframes, FindsFeaturesAgainAfterTheArmPasses) {
    tracking::SiftKeyframeConfig cfg;
    cfg.keyframe_interval = 5;
    const ArmRun sift = run_arm_sequence<tracking::SiftKeyframeTracker>(cfg);
    // The oracle: the scene is static, so a feature found again must be where it started.
    EXPECT_GT(sift.features_hidden_then_seen_again, 30);
    EXPECT_LT(sift.max_return_error, 1.5);

    // Lucas-Kanade alone cannot bring a lost feature back under its old id.
    const ArmRun klt = run_arm_sequence<tracking::KltTracker>(tracking::KltConfig{});
    EXPECT_EQ(klt.features_hidden_then_seen_again, 0);
}

TEST(SiftKeyframes, KeyframesAreEveryIntervalFrames) {
    PinholeCamera cam;
    tracking::SiftKeyframeConfig cfg;
    cfg.keyframe_interval = 4;
    tracking::SiftKeyframeTracker tracker(cam, cfg);
    const cv::Mat scene = random_texture(cam.width, cam.height, 4);
    for (int t = 0; t < 9; ++t) tracker.add_frame(make_frame(t, scene));
    EXPECT_EQ(tracker.stats().keyframes, 3);  // frames 0, 4, 8
    EXPECT_EQ(tracker.stats().frames, 9);
    const FeatureTracks tracks = tracker.tracks();
    ASSERT_GT(tracks.num_features(), 100);
    // A static image: every feature stays where it was detected.
    for (int f = 0; f < tracks.num_features(); ++f)
        for (int t = 1; t < 9; ++t)
            if (tracks.at(f, t).seen && tracks.at(f, 0).seen) {
                EXPECT_LT((tracks.at(f, t).pixel - tracks.at(f, 0).pixel).norm(), 0.05f);
            }
}

TEST(SiftKeyframes, RejectsInvalidConfig) {
    tracking::SiftKeyframeConfig cfg;
    cfg.keyframe_interval = 0;
    EXPECT_FALSE(cfg.is_valid());
    EXPECT_THROW(tracking::SiftKeyframeTracker(PinholeCamera{}, cfg), std::invalid_argument);
}
