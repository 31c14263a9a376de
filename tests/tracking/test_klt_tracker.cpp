#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "articulate/tracking/klt_tracker.hpp"
#include "synthetic_images.hpp"

using namespace articulate;
using articulate::test::make_frame;
using articulate::test::random_texture;
using articulate::test::shifted;

namespace {

// Exact per-frame shift of the whole image [px].
Eigen::Vector2d shift_at(int t) { return Eigen::Vector2d(1.3 * t, -0.7 * t); }

}  // namespace

TEST(KltTracker, FollowsAKnownTranslationWithSubpixelError) {
    PinholeCamera cam;
    const cv::Mat tex = random_texture(cam.width, cam.height, 3);
    const cv::Mat depth(cam.height, cam.width, CV_32FC1, cv::Scalar(1.5f));
    tracking::KltConfig cfg;
    cfg.max_features = 200;
    tracking::KltTracker tracker(cam, cfg);
    const int frames = 15;
    for (int t = 0; t < frames; ++t) {
        const Eigen::Vector2d s = shift_at(t);
        tracker.add_frame(make_frame(t, shifted(tex, s.x(), s.y()), depth));
    }
    const FeatureTracks tracks = tracker.tracks();
    ASSERT_EQ(tracks.num_frames(), frames);
    ASSERT_GE(tracks.num_features(), 150);

    std::vector<double> errors;
    for (int f = 0; f < tracks.num_features(); ++f) {
        int first = -1;
        for (int t = 0; t < frames; ++t) {
            const TrackObservation& o = tracks.at(f, t);
            if (!o.seen) continue;
            if (first < 0) { first = t; continue; }
            // The oracle: the feature moved exactly by the image shift since it was created.
            const Eigen::Vector2d expected =
                tracks.at(f, first).pixel.cast<double>() + shift_at(t) - shift_at(first);
            errors.push_back((o.pixel.cast<double>() - expected).norm());
            // On constant depth the lifted point is the back-projection at 1.5 m.
            ASSERT_TRUE(o.has_point);
            EXPECT_NEAR((o.point.cast<double>() -
                         cam.back_project(o.pixel.cast<double>(), 1.5)).norm(), 0.0, 1e-4);
        }
    }
    ASSERT_GT(errors.size(), 1000u);
    std::sort(errors.begin(), errors.end());
    EXPECT_LT(errors[errors.size() / 2], 0.1);
    EXPECT_LT(errors[errors.size() * 99 / 100], 0.5);
}

TEST(KltTracker, FeaturesOnMissingDepthAreSeenButHaveNoPoint) {
    PinholeCamera cam;
    const cv::Mat tex = random_texture(cam.width, cam.height, 5);
    cv::Mat depth(cam.height, cam.width, CV_32FC1, cv::Scalar(2.0f));
    depth.colRange(0, 300).setTo(0.0f);
    tracking::KltConfig cfg;
    cfg.require_depth = false;  // corners on the left half too, to follow them without depth
    tracking::KltTracker tracker(cam, cfg);
    for (int t = 0; t < 3; ++t) tracker.add_frame(make_frame(t, tex, depth));
    const FeatureTracks tracks = tracker.tracks();
    int left = 0, right = 0;
    for (int f = 0; f < tracks.num_features(); ++f) {
        const TrackObservation& o = tracks.at(f, 2);
        if (!o.seen) continue;
        if (o.pixel.x() < 298.0f) {
            ++left;
            EXPECT_FALSE(o.has_point);
        } else if (o.pixel.x() > 302.0f) {
            ++right;
            EXPECT_TRUE(o.has_point);
            EXPECT_NEAR(o.point.z(), 2.0f, 1e-5);
        }
    }
    EXPECT_GT(left, 50);
    EXPECT_GT(right, 50);
    EXPECT_GT(tracker.stats().observations_without_depth, 150);
    // By default no corner starts where the depth image has no measurement.
    tracking::KltTracker default_tracker(cam, tracking::KltConfig{});
    default_tracker.add_frame(make_frame(0, tex, depth));
    for (int f : default_tracker.active_features())
        EXPECT_GE(default_tracker.last_pixel(f).x(), 299.0f);
    EXPECT_GT(default_tracker.active_features().size(), 100u);
}

TEST(KltTracker, ReDetectsWhenFeaturesLeaveTheImage) {
    PinholeCamera cam;
    const cv::Mat tex = random_texture(cam.width * 2, cam.height, 9);
    tracking::KltConfig cfg;
    cfg.max_features = 150;
    tracking::KltTracker tracker(cam, cfg);
    // A window sliding 12 px per frame over a wide texture: features leave on the left.
    for (int t = 0; t < 30; ++t)
        tracker.add_frame(make_frame(t, tex(cv::Rect(12 * t, 0, cam.width, cam.height)).clone()));
    const FeatureTracks tracks = tracker.tracks();
    EXPECT_GT(tracker.stats().lost_out_of_image, 20);
    EXPECT_GT(tracker.stats().lost_out_of_image + tracker.stats().lost_forward_backward, 100);
    EXPECT_GT(tracker.stats().redetections, 1);
    EXPECT_GT(tracks.num_features(), 200);
    int seen_last = 0;
    for (int f = 0; f < tracks.num_features(); ++f) seen_last += tracks.at(f, 29).seen ? 1 : 0;
    EXPECT_GE(seen_last, 120);
    // No depth given: nothing is lifted.
    for (int f = 0; f < tracks.num_features(); ++f) EXPECT_EQ(tracks.num_points(f), 0);
}

TEST(KltTracker, ForwardBackwardCheckDropsFeaturesOnAChangedImage) {
    PinholeCamera cam;
    tracking::KltTracker tracker(cam, tracking::KltConfig{});
    tracker.add_frame(make_frame(0, random_texture(cam.width, cam.height, 1)));
    const int started = static_cast<int>(tracker.active_features().size());
    tracker.add_frame(make_frame(1, random_texture(cam.width, cam.height, 2)));  // unrelated image
    EXPECT_GT(tracker.stats().lost_forward_backward, started * 8 / 10);
}

namespace {

int features_inside(const tracking::KltTracker& tracker, const cv::Rect& r) {
    int n = 0;
    for (int f : tracker.active_features()) {
        const Eigen::Vector2f p = tracker.last_pixel(f);
        n += r.contains(cv::Point(static_cast<int>(p.x()), static_cast<int>(p.y()))) ? 1 : 0;
    }
    return n;
}

}  // namespace

// A strong texture beside a weak one (a tenth of the contrast, like a shaded lid next to a lit
// table): with one global threshold the weak half gets (almost) no corners; per grid cell it
// gets about its share of the budget.
TEST(KltTracker, GridGivesWeaklyTexturedRegionsTheirShare) {
    PinholeCamera cam;
    cv::Mat img = random_texture(cam.width, cam.height, 3);
    const cv::Rect weak(0, 0, cam.width / 2, cam.height);
    cv::Mat half = img(weak);
    half.convertTo(half, -1, 0.1, 115.0);
    tracking::KltConfig global;
    global.detection_grid = 1;
    tracking::KltTracker one(cam, global);
    one.add_frame(make_frame(0, img));
    tracking::KltConfig grid;  // the default grid
    tracking::KltTracker per_cell(cam, grid);
    per_cell.add_frame(make_frame(0, img));
    EXPECT_LT(features_inside(one, weak), grid.max_features / 10);
    EXPECT_GT(features_inside(per_cell, weak), grid.max_features * 4 / 10);
}

// A textured square appears on a flat grey region while the rest of the image stays tracked:
// the periodic top-up of the cells it covers puts features on it within redetect_interval
// frames, although the global budget was never short. A flat region with sensor noise, fresh
// in every frame as a camera's is, keeps (almost) no corners: the quality floor keeps them off
// it; one of the noise's corners may survive the forward-backward check of a 9 px window (none
// did with 21 px, whose gradient matrix the noise left too weak), against the square's 20+.
TEST(KltTracker, SurfaceComingIntoViewGetsFeatures) {
    PinholeCamera cam;
    cv::Mat base = random_texture(cam.width, cam.height, 4);
    const cv::Rect flat(cam.width / 2, cam.height / 4, cam.width / 3, cam.height / 2);
    base(flat).setTo(cv::Scalar::all(90));
    cv::RNG rng(7);
    const auto with_noise = [&](const cv::Mat& image) {
        cv::Mat out = image.clone(), region, noise(flat.size(), CV_16SC3);
        rng.fill(noise, cv::RNG::NORMAL, 0.0, 1.5);
        out(flat).convertTo(region, CV_16SC3);
        region += noise;
        cv::Mat target = out(flat);
        region.convertTo(target, CV_8UC3);
        return out;
    };
    tracking::KltConfig cfg;
    tracking::KltTracker tracker(cam, cfg);
    for (int t = 0; t < 3; ++t) tracker.add_frame(make_frame(t, with_noise(base)));
    const cv::Rect inner(flat.x + 15, flat.y + 15, flat.width - 30, flat.height - 30);
    EXPECT_LE(features_inside(tracker, inner), 1);
    cv::Mat with_square = base.clone();
    const cv::Rect square(flat.x + 20, flat.y + 20, flat.width - 40, flat.height - 40);
    random_texture(square.width, square.height, 5).copyTo(with_square(square));
    for (int t = 3; t < 3 + cfg.redetect_interval + 1; ++t)
        tracker.add_frame(make_frame(t, with_square.clone()));
    EXPECT_GT(features_inside(tracker, square), 20);
}

// With motion_boost, the cells where the image changed since the last frame get a larger share:
// after the right third of the image is replaced, more new features start there than without.
TEST(KltTracker, MotionBoostPutsMoreFeaturesWhereTheImageChanged) {
    PinholeCamera cam;
    const cv::Mat first = random_texture(cam.width, cam.height, 8);
    cv::Mat second = first.clone();
    const cv::Rect right(cam.width * 2 / 3, 0, cam.width - cam.width * 2 / 3, cam.height);
    random_texture(right.width, right.height, 9).copyTo(second(right));
    const auto right_features = [&](double boost) {
        tracking::KltConfig cfg;
        cfg.motion_boost = boost;
        cfg.redetect_interval = 1;
        tracking::KltTracker t(cam, cfg);
        t.add_frame(make_frame(0, first));
        t.add_frame(make_frame(1, second));
        return features_inside(t, right);
    };
    EXPECT_GT(right_features(3.0), right_features(1.0) * 3 / 2);
}

// When most of the image changed (here all of it: the camera turned), no cell is boosted: the
// tracks are those without the boost, feature for feature.
TEST(KltTracker, MotionBoostLeavesAMovingCameraAlone) {
    PinholeCamera cam;
    const cv::Mat tex = random_texture(cam.width + 40, cam.height, 8);
    const auto run = [&](double boost) {
        tracking::KltConfig cfg;
        cfg.motion_boost = boost;
        cfg.redetect_interval = 1;
        tracking::KltTracker t(cam, cfg);
        for (int k = 0; k < 4; ++k)
            t.add_frame(make_frame(k, tex(cv::Rect(6 * k, 0, cam.width, cam.height)).clone()));
        return t.tracks();
    };
    const FeatureTracks plain = run(1.0), boosted = run(4.0);
    ASSERT_GT(plain.num_features(), 100);
    ASSERT_EQ(boosted.num_features(), plain.num_features());
    for (int f = 0; f < plain.num_features(); ++f)
        for (int t = 0; t < plain.num_frames(); ++t) {
            ASSERT_EQ(boosted.at(f, t).seen, plain.at(f, t).seen) << f << " " << t;
            if (plain.at(f, t).seen) {
                ASSERT_EQ(boosted.at(f, t).pixel, plain.at(f, t).pixel) << f << " " << t;
            }
        }
}

TEST(KltTracker, RejectsInvalidConfig) {
    tracking::KltConfig cfg;
    cfg.max_forward_backward_error = 0.0;
    std::string why;
    EXPECT_FALSE(cfg.is_valid(&why));
    EXPECT_NE(why.find("forward_backward"), std::string::npos);
    EXPECT_THROW(tracking::KltTracker(PinholeCamera{}, cfg), std::invalid_argument);
    for (const double boost : {0.5, std::numeric_limits<double>::infinity(), std::nan("")}) {
        tracking::KltConfig b;
        b.motion_boost = boost;
        EXPECT_FALSE(b.is_valid(&why)) << boost;
        EXPECT_NE(why.find("motion_boost must be in [1, 100]"), std::string::npos) << why;
    }
}

// Oracle: the same sequence tracked without trimming. A texture shifts by 1.5 px per frame for
// six frames, then the image changes completely: features failing the forward-backward check
// there lose their last trim_before_loss observations (one always stays), every other track is
// unchanged.
TEST(KltTracker, FeaturesFailingTheCheckLoseTheirLastObservations) {
    PinholeCamera cam;
    const cv::Mat tex = random_texture(cam.width + 40, cam.height, 4);
    const auto run = [&](int trim) {
        tracking::KltConfig c;
        c.trim_before_loss = trim;
        tracking::KltTracker tracker(cam, c);
        for (int t = 0; t < 6; ++t) {
            const cv::Rect roi(static_cast<int>(std::lround(1.5 * t)), 0, cam.width, cam.height);
            tracker.add_frame(make_frame(t, tex(roi).clone()));
        }
        tracker.add_frame(make_frame(6, random_texture(cam.width, cam.height, 9)));
        return std::make_pair(tracker.tracks(), tracker.stats());
    };
    const auto [plain, plain_stats] = run(0);
    const auto [trimmed, stats] = run(3);
    ASSERT_EQ(plain.num_features(), trimmed.num_features());
    ASSERT_GT(stats.lost_forward_backward, 0);
    EXPECT_EQ(plain_stats.observations_trimmed, 0);
    int trimmed_obs = 0;
    for (int f = 0; f < plain.num_features(); ++f) {
        int first = -1, last = -1;
        for (int t = 0; t < plain.num_frames(); ++t)
            if (plain.at(f, t).seen) {
                if (first < 0) first = t;
                last = t;
            }
        const bool lost = last == 5;  // not tracked into the changed frame 6
        const int keep_until = lost ? std::max(first, last - 3) : last;
        for (int t = 0; t < plain.num_frames(); ++t) {
            const bool expected = plain.at(f, t).seen && t <= keep_until;
            ASSERT_EQ(trimmed.at(f, t).seen, expected) << "feature " << f << ", frame " << t;
            if (expected) {
                EXPECT_EQ(trimmed.at(f, t).pixel, plain.at(f, t).pixel);
            }
            trimmed_obs += plain.at(f, t).seen && !expected ? 1 : 0;
        }
    }
    EXPECT_EQ(stats.observations_trimmed, trimmed_obs);
    EXPECT_GT(trimmed_obs, 0);
    tracking::KltConfig bad;
    bad.trim_before_loss = -1;
    std::string why;
    EXPECT_FALSE(bad.is_valid(&why));
    EXPECT_NE(why.find("trim_before_loss"), std::string::npos);
}

// Oracle: exact depth. A still texture over a surface that moves away from the camera: at
// 1.5 m/s (5 cm a frame at 30 frames a second) every feature keeps tracking; where the depth
// jumps by 0.5 m in one frame (the window now sees a surface behind) every feature tracked into
// that frame ends there, losing trim_before_loss observations, unless the check is off.
TEST(KltTracker, FeaturesWhosePointJumpsInDepthEndThere) {
    PinholeCamera cam;
    const cv::Mat tex = random_texture(cam.width, cam.height, 6);
    const auto run = [&](double jump, double max_speed, bool stamped = true) {
        tracking::KltConfig c;
        c.max_point_speed = max_speed;
        c.trim_before_loss = 2;
        c.redetect_interval = 0;  // only the features of frame 0
        c.redetect_fraction = 0.0;
        tracking::KltTracker tracker(cam, c);
        for (int t = 0; t < 10; ++t) {
            const float z = static_cast<float>(1.0 + 0.05 * t + (t >= 6 ? jump : 0.0));
            RgbdFrame f = make_frame(t, tex, cv::Mat(cam.height, cam.width, CV_32FC1, z));
            if (!stamped) f.timestamp = 0.0;  // no timestamps: 30 frames a second assumed
            tracker.add_frame(f);
        }
        return std::make_pair(tracker.tracks(), tracker.stats());
    };
    const auto [smooth, smooth_stats] = run(0.0, 3.0);
    ASSERT_GT(smooth.num_features(), 100);
    EXPECT_EQ(smooth_stats.lost_depth_jump, 0);
    for (int f = 0; f < smooth.num_features(); ++f) EXPECT_TRUE(smooth.at(f, 9).has_point);

    const auto [jumped, stats] = run(0.5, 3.0);
    ASSERT_EQ(jumped.num_features(), smooth.num_features());
    EXPECT_EQ(stats.lost_depth_jump, smooth.num_features());
    EXPECT_EQ(stats.observations_trimmed, 2 * smooth.num_features());
    for (int f = 0; f < jumped.num_features(); ++f)
        for (int t = 0; t < 10; ++t) {
            // Frames 0-5 tracked, the last two of them trimmed, none after the jump.
            ASSERT_EQ(jumped.at(f, t).seen, t <= 3) << "feature " << f << ", frame " << t;
            if (t <= 3) {
                EXPECT_EQ(jumped.at(f, t).point, smooth.at(f, t).point);
            }
        }

    // Frames without timestamps (all 0) are taken at 30 a second: the same outcome.
    EXPECT_EQ(run(0.0, 3.0, false).second.lost_depth_jump, 0);
    EXPECT_EQ(run(0.5, 3.0, false).second.lost_depth_jump, smooth.num_features());

    const auto [unchecked, unchecked_stats] = run(0.5, 0.0);
    EXPECT_EQ(unchecked_stats.lost_depth_jump, 0);
    for (int f = 0; f < unchecked.num_features(); ++f) EXPECT_TRUE(unchecked.at(f, 9).has_point);

    tracking::KltConfig bad;
    bad.max_point_speed = -1.0;
    std::string why;
    EXPECT_FALSE(bad.is_valid(&why));
    EXPECT_NE(why.find("max_point_speed"), std::string::npos);
}
