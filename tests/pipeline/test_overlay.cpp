#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <string>
#include <vector>

#include "articulate/core/error.hpp"
#include "articulate/io/frame_source.hpp"
#include "articulate/report/overlay.hpp"
#include "common/test_camera.hpp"
#include "common/test_support.hpp"
#include "common/vector_source.hpp"

using namespace articulate;

namespace {

/// A model of `n` bodies, each with the identity pose in its one frame.
KinematicModel still_bodies(int n) {
    KinematicModel model;
    for (int b = 0; b < n; ++b) {
        Body body;
        body.id = b;
        body.trajectory.push_back(Pose::Identity());
        model.bodies.push_back(body);
    }
    return model;
}

}  // namespace

TEST(Overlay, FeaturesTakeTheirBodyColourAndAxesAreDrawn) {
    PinholeCamera cam;
    FeatureTracks tracks(2, 1);
    tracks.at(0, 0).pixel = Eigen::Vector2f(100, 100);
    tracks.at(0, 0).seen = tracks.at(0, 0).has_point = true;
    tracks.at(1, 0).pixel = Eigen::Vector2f(500, 400);
    tracks.at(1, 0).seen = tracks.at(1, 0).has_point = true;
    const std::vector<int> labels{1, 2};

    KinematicModel model = still_bodies(2);
    Joint j;
    j.parent = 0;
    j.child = 1;
    j.type = JointType::Revolute;
    j.axis = Eigen::Vector3d::UnitY();
    j.origin = Eigen::Vector3d(0.0, 0.0, 2.0);  // projects to the image centre
    model.joints.push_back(j);

    const cv::Mat black(cam.height, cam.width, CV_8UC3, cv::Scalar(0, 0, 0));
    const cv::Mat img = report::draw_overlay(black, cam, tracks, labels, model, 0, report::OverlayConfig{});
    const auto colour_at = [&](int u, int v) {
        const cv::Vec3b p = img.at<cv::Vec3b>(v, u);
        return cv::Scalar(p[0], p[1], p[2]);
    };
    EXPECT_EQ(colour_at(100, 100), report::body_colour(1));
    EXPECT_EQ(colour_at(500, 400), report::body_colour(2));
    EXPECT_NE(report::body_colour(1), report::body_colour(2));
    // The axis through the image centre, vertical: drawn above and below the origin in the
    // child's colour.
    EXPECT_EQ(colour_at(320, 205), report::body_colour(1));  // 0.4 m at 2 m: +-52 px
    EXPECT_EQ(colour_at(320, 275), report::body_colour(1));
    EXPECT_EQ(colour_at(20, 20), cv::Scalar(0, 0, 0));  // elsewhere untouched
    // The input is not modified.
    EXPECT_EQ(cv::countNonZero(black.reshape(1)), 0);
}

namespace {

Joint valued_joint(int parent, int child, JointType type, std::vector<double> values) {
    Joint j;
    j.parent = parent;
    j.child = child;
    j.type = type;
    j.axis = Eigen::Vector3d::UnitY();
    j.origin = Eigen::Vector3d(0.0, 0.0, 2.0);
    j.values = std::move(values);
    return j;
}

/// Pixels of `colour` in `roi`, or of it darkened by at most 40 % (antialiased text blends into
/// its black outline).
int count_colour(const cv::Mat& img, const cv::Rect& roi, const cv::Scalar& colour) {
    cv::Mat mask;
    cv::inRange(img(roi), colour * 0.6, colour + cv::Scalar::all(20), mask);
    return cv::countNonZero(mask);
}

}  // namespace

TEST(Overlay, LegendGivesEachJointsValueInDegreesOrCentimetres) {
    KinematicModel model;
    const double nan = std::nan("");
    model.joints.push_back(valued_joint(0, 1, JointType::Revolute, {0.0, M_PI / 6.0, nan}));
    model.joints.push_back(valued_joint(0, 2, JointType::Prismatic, {0.0, 0.1234, 0.2}));
    model.joints.push_back(valued_joint(1, 3, JointType::Rigid, {}));  // no value: not listed
    using Lines = std::vector<std::string>;
    EXPECT_EQ(report::legend_lines(model, 1),
              (Lines{"frame 1", "0-1 revolute 30.0 deg", "0-2 prismatic 12.3 cm"}));
    EXPECT_EQ(report::legend_lines(model, 2),
              (Lines{"frame 2", "0-1 revolute: no value", "0-2 prismatic 20.0 cm"}));
    // A frame past the values (a model shorter than the video) has no values.
    EXPECT_EQ(report::legend_lines(model, 7),
              (Lines{"frame 7", "0-1 revolute: no value", "0-2 prismatic: no value"}));

    KinematicModel many;
    for (int c = 1; c <= 11; ++c)
        many.joints.push_back(valued_joint(0, c, JointType::Revolute, {-M_PI / 2.0}));
    const Lines lines = report::legend_lines(many, 0);
    ASSERT_EQ(lines.size(), 10u);  // the frame, 8 joints, the remainder
    EXPECT_EQ(lines[1], "0-1 revolute -90.0 deg");
    EXPECT_EQ(lines[8], "0-8 revolute -90.0 deg");
    EXPECT_EQ(lines[9], "+3 more joints");
}

TEST(Overlay, LegendIsDrawnBottomLeftInTheChildsColour) {
    PinholeCamera cam;
    KinematicModel model = still_bodies(3);
    model.joints.push_back(valued_joint(0, 2, JointType::Prismatic, {0.05}));
    model.joints.back().origin = Eigen::Vector3d(0.0, 0.0, -1.0);  // behind the camera: not drawn
    const cv::Mat black(cam.height, cam.width, CV_8UC3, cv::Scalar(0, 0, 0));
    const FeatureTracks none(0, 1);
    const cv::Rect corner(0, cam.height - 45, 300, 45), rest(0, 0, cam.width, cam.height - 45);

    const cv::Mat with =
        report::draw_overlay(black, cam, none, {}, model, 0, report::OverlayConfig{});
    EXPECT_GT(count_colour(with, corner, report::body_colour(2)), 20);     // "0-2 prismatic 5.0 cm"
    EXPECT_GT(count_colour(with, corner, cv::Scalar(255, 255, 255)), 20);  // "frame 0"
    EXPECT_EQ(cv::countNonZero(with(rest).reshape(1)), 0);

    report::OverlayConfig off;
    off.legend = false;
    const cv::Mat without = report::draw_overlay(black, cam, none, {}, model, 0, off);
    EXPECT_EQ(cv::countNonZero(without.reshape(1)), 0);
}

namespace {

/// Grey frames of `w` x `h` with increasing timestamps at 15 Hz.
std::vector<RgbdFrame> grey_frames(int n, int w, int h) {
    std::vector<RgbdFrame> frames;
    for (int t = 0; t < n; ++t) {
        RgbdFrame f;
        f.index = t;
        f.timestamp = t / 15.0;
        f.rgb = cv::Mat(h, w, CV_8UC3, cv::Scalar(128, 128, 128));
        frames.push_back(f);
    }
    return frames;
}

}  // namespace

// The video read back through the project's own reader (io::open_video, OpenCV's decoder): as
// many frames as written, the size of the input, each frame's feature in its body's colour
// where the track puts it (lossy coding: within a tolerance, on a blob larger than a block).
TEST(Overlay, VideoHoldsEveryFramesOverlay) {
    constexpr int kFrames = 12, kW = 320, kH = 240;
    PinholeCamera cam = test::centred_camera(kW, kH, 300.0);
    test::VectorSource source(cam, grey_frames(kFrames, kW, kH), false);
    FeatureTracks tracks(1, kFrames);
    for (int t = 0; t < kFrames; ++t) {
        tracks.at(0, t).pixel = Eigen::Vector2f(60.0f + 15.0f * t, 80.0f);
        tracks.at(0, t).seen = tracks.at(0, t).has_point = true;  // a filled disc
    }
    KinematicModel model;
    report::OverlayConfig config;
    config.feature_radius = 10;
    config.legend = false;
    test::TempDir dir;
    const auto file = dir / "overlay.mp4";
    std::vector<int> heard;  // progress: frames written, after each
    const auto progress = [&](const std::string& stage, int done, int total) {
        EXPECT_EQ(stage, "overlay video");
        EXPECT_EQ(total, kFrames);
        heard.push_back(done);
    };
    ASSERT_EQ(report::write_overlay_video(source, tracks, {1}, model, file, 15.0, config, progress),
              kFrames);
    ASSERT_EQ(heard.size(), static_cast<size_t>(kFrames));
    for (int t = 0; t < kFrames; ++t) EXPECT_EQ(heard[static_cast<size_t>(t)], t + 1);

    auto video = io::open_video(file);
    EXPECT_EQ(video->camera().width, kW);
    EXPECT_EQ(video->camera().height, kH);
    const cv::Scalar want = report::body_colour(1);
    int read = 0;
    while (auto f = video->next()) {
        ASSERT_EQ(f->rgb.size(), cv::Size(kW, kH));
        const cv::Vec3b at = f->rgb.at<cv::Vec3b>(80, 60 + 15 * read);
        const cv::Vec3b far = f->rgb.at<cv::Vec3b>(200, 60 + 15 * read);
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(at[c], want[c], 40.0) << "frame " << read << " channel " << c;
            EXPECT_NEAR(far[c], 128.0, 12.0) << "frame " << read << " channel " << c;
        }
        ++read;
    }
    EXPECT_EQ(read, kFrames);
}

TEST(Overlay, VideoFailuresNameTheFile) {
    PinholeCamera cam = test::centred_camera(160, 120, 150.0);
    const FeatureTracks tracks(0, 4);
    test::TempDir dir;
    const auto expect_input_error = [](const auto& call, const std::string& file,
                                       const char* what) {
        try {
            call();
            ADD_FAILURE() << "no error for " << what;
        } catch (const InputError& e) {
            EXPECT_EQ(e.source(), file) << what;
        }
    };
    {  // a folder that does not exist
        test::VectorSource source(cam, grey_frames(4, 160, 120), false);
        const auto file = dir / "missing" / "overlay.mp4";
        expect_input_error(
            [&] { report::write_overlay_video(source, tracks, {}, {}, file, 30.0, {}); },
            file.string(), "an unwritable folder");
    }
    {  // frames that change size
        std::vector<RgbdFrame> frames = grey_frames(4, 160, 120);
        frames[2].rgb = cv::Mat(100, 160, CV_8UC3, cv::Scalar(128, 128, 128));
        test::VectorSource source(cam, frames, false);
        const auto file = dir / "sizes.mp4";
        expect_input_error(
            [&] { report::write_overlay_video(source, tracks, {}, {}, file, 30.0, {}); },
            file.string(), "a size change");
    }
    {  // nothing to write
        test::VectorSource source(cam, {}, false);
        const auto file = dir / "empty.mp4";
        expect_input_error(
            [&] { report::write_overlay_video(source, tracks, {}, {}, file, 30.0, {}); },
            file.string(), "no frames");
    }
    test::VectorSource source(cam, grey_frames(4, 160, 120), false);
    EXPECT_THROW(report::write_overlay_video(source, tracks, {}, {}, dir / "a.mp4", 0.0, {}),
                 std::invalid_argument);
}

// The images and the video of one run come from one pass over the recording: each frame read
// once, the images those of write_overlays pixel for pixel, the video those of
// write_overlay_video frame for frame, and both stages' progress heard.
TEST(Overlay, ImagesAndVideoInOnePass) {
    constexpr int kFrames = 10, kW = 160, kH = 120;
    struct CountingSource : test::VectorSource {
        using VectorSource::VectorSource;
        std::optional<RgbdFrame> next() override {
            ++reads;
            return VectorSource::next();
        }
        int reads = 0;
    };
    PinholeCamera cam = test::centred_camera(kW, kH, 150.0);
    FeatureTracks tracks(1, kFrames);
    for (int t = 0; t < kFrames; ++t) {
        tracks.at(0, t).pixel = Eigen::Vector2f(30.0f + 8.0f * t, 60.0f);
        tracks.at(0, t).seen = tracks.at(0, t).has_point = true;
    }
    const KinematicModel model = still_bodies(2);
    report::OverlayConfig config;
    config.every = 3;
    test::TempDir dir;
    CountingSource both(cam, grey_frames(kFrames, kW, kH), false);
    report::OverlayOutputs outputs;
    outputs.images_dir = dir / "both";
    outputs.every = 3;
    outputs.video = dir / "both.mp4";
    outputs.fps = 10.0;
    std::map<std::string, int> heard;
    const auto progress = [&](const std::string& stage, int, int total) {
        EXPECT_EQ(total, kFrames);
        ++heard[stage];
    };
    const report::OverlaysWritten w =
        report::write_overlay_outputs(both, tracks, {1}, model, outputs, config, progress);
    EXPECT_EQ(w.images, 4);  // frames 0, 3, 6, 9
    EXPECT_EQ(w.video_frames, kFrames);
    EXPECT_EQ(both.reads, kFrames);  // one pass
    EXPECT_EQ(heard["overlays"], kFrames);
    EXPECT_EQ(heard["overlay video"], kFrames);

    test::VectorSource alone(cam, grey_frames(kFrames, kW, kH), false);
    ASSERT_EQ(report::write_overlays(alone, tracks, {1}, model, dir / "alone", config), 4);
    ASSERT_EQ(
        report::write_overlay_video(alone, tracks, {1}, model, dir / "alone.mp4", 10.0, config),
        kFrames);
    for (const char* name : {"000000.png", "000003.png", "000006.png", "000009.png"}) {
        const cv::Mat a = cv::imread((dir / "both" / name).string());
        const cv::Mat b = cv::imread((dir / "alone" / name).string());
        ASSERT_FALSE(a.empty()) << name;
        EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0) << name;
    }
    auto va = io::open_video(dir / "both.mp4");
    auto vb = io::open_video(dir / "alone.mp4");
    int frames = 0;
    while (auto fa = va->next()) {
        auto fb = vb->next();
        ASSERT_TRUE(fb.has_value());
        EXPECT_EQ(cv::norm(fa->rgb, fb->rgb, cv::NORM_INF), 0.0) << "frame " << frames;
        ++frames;
    }
    EXPECT_EQ(frames, kFrames);
}

TEST(Overlay, FrameRateIsTheInverseMedianStep) {
    std::vector<double> kinect;
    for (int t = 0; t < 20; ++t) kinect.push_back(100.0 + t / 30.0);
    kinect.erase(kinect.begin() + 5);  // a dropped frame: a double step, not the median
    EXPECT_NEAR(report::frame_rate(kinect), 30.0, 1e-9);
    EXPECT_NEAR(report::frame_rate({0.0, 0.1, 0.2, 0.3}), 10.0, 1e-9);
    EXPECT_EQ(report::frame_rate({}), 30.0);
    EXPECT_EQ(report::frame_rate({5.0, 5.0, 5.0}), 30.0);          // no positive step
    EXPECT_EQ(report::frame_rate({0.0, 33333.0, 66666.0}), 30.0);  // microseconds, not seconds
}
