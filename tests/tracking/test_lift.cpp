#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "articulate/tracking/lift.hpp"

using namespace articulate;
using articulate::tracking::LiftConfig;
using articulate::tracking::lift_pixel;

namespace {

// A tilted plane z = 1 + 0.001 u + 0.002 v: bilinear interpolation of it is exact.
cv::Mat ramp_depth(int w, int h) {
    cv::Mat d(h, w, CV_32FC1);
    for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u) d.at<float>(v, u) = 1.0f + 0.001f * u + 0.002f * v;
    return d;
}

}  // namespace

TEST(Lift, BilinearOnPlaneIsExact) {
    PinholeCamera cam;
    const cv::Mat d = ramp_depth(cam.width, cam.height);
    const Eigen::Vector2f uv(100.25f, 200.75f);
    const auto p = lift_pixel(d, cam, uv, LiftConfig{});
    ASSERT_TRUE(p.has_value());
    const double z = 1.0 + 0.001 * 100.25 + 0.002 * 200.75;
    const Eigen::Vector3d expected = cam.back_project(uv.cast<double>(), z);
    EXPECT_NEAR((p->cast<double>() - expected).norm(), 0.0, 1e-5);
    EXPECT_NEAR(p->z(), z, 1e-5);
}

TEST(Lift, NearestUsesTheClosestPixel) {
    PinholeCamera cam;
    const cv::Mat d = ramp_depth(cam.width, cam.height);
    LiftConfig c;
    c.bilinear = false;
    const auto p = lift_pixel(d, cam, Eigen::Vector2f(10.4f, 20.6f), c);
    ASSERT_TRUE(p.has_value());
    EXPECT_NEAR(p->z(), 1.0 + 0.001 * 10 + 0.002 * 21, 1e-6);
}

TEST(Lift, MissingDepthIsInvalidNotZero) {
    PinholeCamera cam;
    cv::Mat d = ramp_depth(cam.width, cam.height);
    d.at<float>(51, 41) = 0.0f;
    d.at<float>(80, 80) = std::numeric_limits<float>::quiet_NaN();
    EXPECT_FALSE(lift_pixel(d, cam, Eigen::Vector2f(40.5f, 50.5f), LiftConfig{}).has_value());
    EXPECT_FALSE(lift_pixel(d, cam, Eigen::Vector2f(79.5f, 79.5f), LiftConfig{}).has_value());
    // Away from the holes the neighbours are measurements.
    EXPECT_TRUE(lift_pixel(d, cam, Eigen::Vector2f(45.5f, 55.5f), LiftConfig{}).has_value());
}

TEST(Lift, DepthEdgeAndImageBorderAreInvalid) {
    PinholeCamera cam;
    cv::Mat d(cam.height, cam.width, CV_32FC1, cv::Scalar(1.0f));
    d.colRange(320, cam.width).setTo(2.0f);
    EXPECT_FALSE(lift_pixel(d, cam, Eigen::Vector2f(319.5f, 100.0f), LiftConfig{}).has_value());
    EXPECT_TRUE(lift_pixel(d, cam, Eigen::Vector2f(318.5f, 100.0f), LiftConfig{}).has_value());
    EXPECT_FALSE(lift_pixel(d, cam, Eigen::Vector2f(-0.5f, 10.0f), LiftConfig{}).has_value());
    EXPECT_FALSE(lift_pixel(d, cam, Eigen::Vector2f(639.5f, 10.0f), LiftConfig{}).has_value());
    EXPECT_FALSE(lift_pixel(cv::Mat(), cam, Eigen::Vector2f(10.0f, 10.0f), LiftConfig{}).has_value());
}
