// The pipeline on small in-memory scenes rendered here with exact geometry: a textured
// background plane and a textured board in front of it that slides (prismatic) or stays put.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "articulate/core/error.hpp"
#include "articulate/pipeline/katz2013.hpp"
#include "common/test_camera.hpp"
#include "common/vector_source.hpp"

using namespace articulate;
using test::VectorSource;

namespace {

cv::Mat texture(int w, int h, unsigned seed) {
    cv::RNG rng(seed);
    cv::Mat acc(h, w, CV_32FC3, cv::Scalar::all(0));
    for (int cell : {24, 8}) {
        cv::Mat small(h / cell + 2, w / cell + 2, CV_32FC3);
        rng.fill(small, cv::RNG::UNIFORM, 0.0, 1.0);
        cv::Mat big;
        cv::resize(small, big, cv::Size(w + 2 * cell, h + 2 * cell), 0, 0, cv::INTER_CUBIC);
        acc += big(cv::Rect(cell, cell, w, h));
    }
    cv::Mat out;
    acc.convertTo(out, CV_8UC3, 255.0 / 2.0);
    return out;
}

/// Background plane at z = 2 m; a board (x in [-0.3, 0.3], y in [-0.25, 0.25]) at z = 1.2 m
/// shifted by offset(t) [m] in x. Textures are fixed to the surfaces (ray-cast per pixel).
std::vector<RgbdFrame> render(const PinholeCamera& cam, int frames, double travel) {
    const cv::Mat bg = texture(1200, 900, 1), board = texture(600, 500, 2);
    std::vector<RgbdFrame> out;
    for (int t = 0; t < frames; ++t) {
        const double dx = travel * t / std::max(1, frames - 1);
        RgbdFrame f;
        f.index = t;
        f.timestamp = t / 30.0;
        f.rgb.create(cam.height, cam.width, CV_8UC3);
        f.depth.create(cam.height, cam.width, CV_32FC1);
        for (int v = 0; v < cam.height; ++v)
            for (int u = 0; u < cam.width; ++u) {
                const double rx = (u - cam.cx) / cam.fx, ry = (v - cam.cy) / cam.fy;
                const double bx = rx * 1.2 - dx, by = ry * 1.2;
                if (std::abs(bx) < 0.3 && std::abs(by) < 0.25) {
                    f.depth.at<float>(v, u) = 1.2f;
                    f.rgb.at<cv::Vec3b>(v, u) = board.at<cv::Vec3b>(
                        static_cast<int>((by + 0.25) * 999), static_cast<int>((bx + 0.3) * 999));
                } else {
                    f.depth.at<float>(v, u) = 2.0f;
                    const int x = std::clamp(static_cast<int>((rx * 2.0 + 1.0) * 599), 0, 1199);
                    const int y = std::clamp(static_cast<int>((ry * 2.0 + 0.75) * 599), 0, 899);
                    f.rgb.at<cv::Vec3b>(v, u) = bg.at<cv::Vec3b>(y, x);
                }
            }
        out.push_back(std::move(f));
    }
    return out;
}

PinholeCamera small_camera() { return test::centred_camera(320, 240, 262.5); }

}  // namespace

TEST(Katz2013, SlidingBoardIsAPrismaticJointAlongX) {
    const PinholeCamera cam = small_camera();
    VectorSource source(cam, render(cam, 30, 0.15));
    const pipeline::PipelineResult r = pipeline::run_katz2013(source, pipeline::Katz2013Config{});
    ASSERT_TRUE(r.articulation_observed) << r.message;
    // Features at the board's occluding edge (background texture sliding under the edge) may
    // form one small extra body; the board itself must be the largest moving body.
    ASSERT_GE(r.model.bodies.size(), 2u) << r.segmentation.message;
    EXPECT_LE(r.model.bodies.size(), 3u) << r.segmentation.message;
    EXPECT_GE(r.model.bodies[1].num_features, 50);
    const Joint* board = nullptr;
    for (const Joint& j : r.model.joints)
        if (j.child == 1) board = &j;
    ASSERT_NE(board, nullptr);
    const Joint& j = *board;
    EXPECT_EQ(j.parent, 0);
    EXPECT_EQ(j.type, JointType::Prismatic);
    // The oracle: the board moved along the camera's x axis by 15 cm.
    const double angle = std::acos(std::min(1.0, std::abs(j.axis.normalized().x()))) * 180 / M_PI;
    EXPECT_LT(angle, 2.0);
    ASSERT_EQ(j.values.size(), 30u);
    EXPECT_NEAR(std::abs(j.values.back() - j.values.front()), 0.15, 0.01);
    EXPECT_EQ(r.tracks.num_frames(), 30);
    EXPECT_EQ(r.timestamps.size(), 30u);
    ASSERT_GE(r.timings.size(), 4u);
    EXPECT_EQ(r.timings[0].stage, "tracking");
}

TEST(Katz2013, StaticSceneGivesOneBodyAndNoArticulation) {
    const PinholeCamera cam = small_camera();
    VectorSource source(cam, render(cam, 15, 0.0));
    const auto r = pipeline::run_katz2013(source, pipeline::Katz2013Config{});
    EXPECT_FALSE(r.articulation_observed);
    ASSERT_EQ(r.model.bodies.size(), 1u);
    EXPECT_TRUE(r.model.joints.empty());
    EXPECT_EQ(r.model.bodies[0].trajectory.num_frames(), 15);
    EXPECT_GT(r.model.bodies[0].num_features, 100);
    EXPECT_FALSE(r.message.empty());
}

TEST(Katz2013, TexturelessSceneIsAClearResult) {
    const PinholeCamera cam = small_camera();
    std::vector<RgbdFrame> frames;
    for (int t = 0; t < 10; ++t) {
        RgbdFrame f;
        f.index = t;
        f.rgb = cv::Mat(cam.height, cam.width, CV_8UC3, cv::Scalar(90, 90, 90));
        f.depth = cv::Mat(cam.height, cam.width, CV_32FC1, cv::Scalar(1.5f));
        frames.push_back(f);
    }
    VectorSource source(cam, frames);
    const auto r = pipeline::run_katz2013(source, pipeline::Katz2013Config{});
    EXPECT_FALSE(r.articulation_observed);
    EXPECT_NE(r.message.find("too few features"), std::string::npos) << r.message;
    ASSERT_EQ(r.model.bodies.size(), 1u);
    EXPECT_EQ(r.model.bodies[0].trajectory.num_frames(), 10);
}

TEST(Katz2013, EmptySourceAndMissingDepth) {
    const PinholeCamera cam = small_camera();
    VectorSource empty(cam, {});
    const auto r = pipeline::run_katz2013(empty, pipeline::Katz2013Config{});
    EXPECT_FALSE(r.articulation_observed);
    EXPECT_NE(r.message.find("no frames"), std::string::npos) << r.message;

    VectorSource rgb_only(cam, render(cam, 3, 0.0), /*depth=*/false);
    EXPECT_THROW(pipeline::run_katz2013(rgb_only, pipeline::Katz2013Config{}), InputError);

    pipeline::Katz2013Config bad;
    bad.segmentation.epsilon_motion = 0.0;
    EXPECT_THROW(pipeline::run_katz2013(empty, bad), std::invalid_argument);
}

TEST(Katz2013, SiftTrackerFindsTheSameJoint) {
    const PinholeCamera cam = small_camera();
    VectorSource source(cam, render(cam, 30, 0.15));
    pipeline::Katz2013Config cfg;
    cfg.tracker = pipeline::Katz2013Config::Tracker::Sift;
    cfg.sift.keyframe_interval = 5;
    const auto r = pipeline::run_katz2013(source, cfg);
    ASSERT_TRUE(r.articulation_observed) << r.message;
    // The board's joint to the static body: prismatic along x (SIFT keypoints on the board's
    // edge may add a small extra body; the board itself must be found).
    const Joint* board = nullptr;
    for (const Joint& j : r.model.joints)
        if (j.parent == 0 && (!board || r.model.bodies[static_cast<size_t>(j.child)].num_features >
                                            r.model.bodies[static_cast<size_t>(board->child)].num_features))
            board = &j;
    ASSERT_NE(board, nullptr) << r.segmentation.message;
    EXPECT_EQ(board->type, JointType::Prismatic);
    EXPECT_GT(std::abs(board->axis.normalized().x()), std::cos(2.0 * M_PI / 180.0));
    EXPECT_GT(r.tracking.keyframes, 5);
}

// The oracle is a count by hand: bodies 1 (2 features) and 4 (4) are below 5 and go, 2 and 3
// (exactly 5) stay and become 1 and 2; the static body stays 0 however few features it has;
// unlabelled features stay unlabelled.
TEST(Katz2013, BodiesLeftBelowTheClusterSizeAreDropped) {
    std::vector<int> labels{0, 0, 1, 1, 2, 2, 2, 2, 2, -1, 3, 3, 3, 3, 3, 4, 4, 4, 4};
    int num_bodies = 5;
    EXPECT_EQ(pipeline::drop_small_bodies(5, num_bodies, labels), 2);
    EXPECT_EQ(num_bodies, 3);
    EXPECT_EQ(labels,
              (std::vector<int>{0, 0, -1, -1, 1, 1, 1, 1, 1, -1, 2, 2, 2, 2, 2, -1, -1, -1, -1}));
    // Nothing to drop: labels and count as they were.
    const std::vector<int> before = labels;
    EXPECT_EQ(pipeline::drop_small_bodies(5, num_bodies, labels), 0);
    EXPECT_EQ(num_bodies, 3);
    EXPECT_EQ(labels, before);
    // Every moving body too small: the static body alone is left.
    EXPECT_EQ(pipeline::drop_small_bodies(6, num_bodies, labels), 2);
    EXPECT_EQ(num_bodies, 1);
    for (int l : labels) EXPECT_LE(l, 0);
}
