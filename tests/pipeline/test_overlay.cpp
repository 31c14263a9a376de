#include <gtest/gtest.h>

#include "articulate/report/overlay.hpp"

using namespace articulate;

TEST(Overlay, FeaturesTakeTheirBodyColourAndAxesAreDrawn) {
    PinholeCamera cam;
    FeatureTracks tracks(2, 1);
    tracks.at(0, 0).pixel = Eigen::Vector2f(100, 100);
    tracks.at(0, 0).seen = tracks.at(0, 0).has_point = true;
    tracks.at(1, 0).pixel = Eigen::Vector2f(500, 400);
    tracks.at(1, 0).seen = tracks.at(1, 0).has_point = true;
    const std::vector<int> labels{1, 2};

    KinematicModel model;
    for (int b = 0; b < 2; ++b) {
        Body body;
        body.id = b;
        body.trajectory.push_back(Pose::Identity());
        model.bodies.push_back(body);
    }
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
