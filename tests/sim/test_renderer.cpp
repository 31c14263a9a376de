// The EGL renderer against the pinhole model: depth of planes equals the ray-plane
// intersection, pixel coverage follows the projection, labels follow visibility.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "articulate/sim/renderer.hpp"
#include "articulate/sim/sensor_model.hpp"
#include "common/test_camera.hpp"

namespace articulate::sim {
namespace {

PinholeCamera small_camera() { return test::centred_camera(160, 120, 131.25); }

Pose at(const Eigen::Vector3d& t, const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
    Pose T = Pose::Identity();
    T.linear() = R;
    T.translation() = t;
    return T;
}

TEST(Renderer, FrontoParallelPlaneHasExactDepthAndLabel) {
    Renderer r(small_camera());
    const int plane = r.add_mesh(make_cuboid({4.0, 4.0, 0.02}));
    // Front face at z = 1.5 m.
    const RenderImages img = r.render({{plane, at({0, 0, 1.51}), 7}});
    ASSERT_EQ(img.depth.type(), CV_32FC1);
    ASSERT_EQ(img.labels.type(), CV_16UC1);
    double lo, hi;
    cv::minMaxLoc(img.depth, &lo, &hi);
    EXPECT_NEAR(lo, 1.5, 1e-5);
    EXPECT_NEAR(hi, 1.5, 1e-5);
    EXPECT_EQ(cv::countNonZero(img.labels == 7), 160 * 120);
    // Through the sensor: every pixel at the quantized value of 1.5 m.
    SensorConfig c;
    c.disparity_noise = 0.0;
    std::mt19937 rng(1);
    const cv::Mat z = apply_depth_sensor(img.depth, c, rng);
    cv::minMaxLoc(z, &lo, &hi);
    EXPECT_NEAR(lo, quantize_depth(1.5, c), 1e-5);
    EXPECT_NEAR(hi, quantize_depth(1.5, c), 1e-5);
}

TEST(Renderer, TiltedPlaneDepthIsTheRayIntersection) {
    const PinholeCamera cam = small_camera();
    Renderer r(cam);
    const int plane = r.add_mesh(make_cuboid({6.0, 6.0, 0.02}));
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                              Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
    const Pose T = at({0.1, -0.05, 2.0}, R);
    const RenderImages img = r.render({{plane, T, 1}});
    // Visible face: normal -z of the cuboid, at distance 0.01 from its centre.
    const Eigen::Vector3d n = T.linear() * -Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d p0 = T * Eigen::Vector3d(0, 0, -0.01);
    double worst = 0.0;
    int covered = 0;
    for (int v = 0; v < cam.height; ++v)
        for (int u = 0; u < cam.width; ++u) {
            if (img.labels.at<uint16_t>(v, u) != 1) continue;
            ++covered;
            const Eigen::Vector3d ray((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
            const double z = n.dot(p0) / n.dot(ray);  // ray point at depth z: z * ray
            worst = std::max(worst, std::abs(img.depth.at<float>(v, u) - z));
        }
    EXPECT_GT(covered, cam.width * cam.height * 9 / 10);
    EXPECT_LT(worst, 2e-4);
}

TEST(Renderer, CoverageFollowsThePinholeProjection) {
    const PinholeCamera cam = small_camera();
    Renderer r(cam);
    // A square at z = 1 m whose edges project between pixel centres.
    const double x0 = (20.25 - cam.cx) / cam.fx, x1 = (60.25 - cam.cx) / cam.fx;
    const double y0 = (10.25 - cam.cy) / cam.fy, y1 = (30.75 - cam.cy) / cam.fy;
    const int square = r.add_mesh(make_cuboid({x1 - x0, y1 - y0, 0.001}));
    const RenderImages img = r.render({{square, at({(x0 + x1) / 2, (y0 + y1) / 2, 1.0005}), 3}});
    for (int v = 0; v < cam.height; ++v)
        for (int u = 0; u < cam.width; ++u) {
            const bool inside = u >= 21 && u <= 60 && v >= 11 && v <= 30;
            ASSERT_EQ(img.labels.at<uint16_t>(v, u) == 3, inside) << u << "," << v;
        }
}

TEST(Renderer, NearerSurfaceWinsDepthAndLabel) {
    Renderer r(small_camera());
    const int big = r.add_mesh(make_cuboid({4.0, 4.0, 0.02}));
    const int small = r.add_mesh(make_cuboid({0.2, 0.2, 0.02}));
    const RenderImages img = r.render({{big, at({0, 0, 2.01}), 1}, {small, at({0, 0, 1.01}), 2}});
    EXPECT_EQ(img.labels.at<uint16_t>(60, 80), 2);
    EXPECT_NEAR(img.depth.at<float>(60, 80), 1.0, 1e-5);
    EXPECT_EQ(img.labels.at<uint16_t>(5, 5), 1);
    EXPECT_NEAR(img.depth.at<float>(5, 5), 2.0, 1e-5);
    // Nothing drawn: depth 0, label 0.
    const RenderImages empty = r.render({});
    EXPECT_EQ(cv::countNonZero(empty.depth), 0);
    EXPECT_EQ(cv::countNonZero(empty.labels), 0);
}

TEST(Renderer, ProceduralTextureGivesTrackableCorners) {
    auto corners = [](bool textured) {
        RenderSettings s;
        s.procedural_texture = textured;
        Renderer r(small_camera(), s);
        const int plane = r.add_mesh(make_cuboid({1.0, 1.0, 0.02}));
        const RenderImages img = r.render({{plane, at({0, 0, 1.01}), 1}});
        cv::Mat grey;
        cv::cvtColor(img.rgb, grey, cv::COLOR_BGR2GRAY);
        std::vector<cv::Point2f> pts;
        cv::goodFeaturesToTrack(grey, pts, 500, 0.01, 3);
        return pts.size();
    };
    EXPECT_GE(corners(true), 60u);
    EXPECT_LE(corners(false), 4u);
}

TEST(Renderer, TextureIsDeterministicInTheSeed) {
    EXPECT_EQ(cv::norm(procedural_texture(3), procedural_texture(3), cv::NORM_INF), 0.0);
    EXPECT_GT(cv::norm(procedural_texture(3), procedural_texture(4), cv::NORM_L1), 0.0);
}

}  // namespace
}  // namespace articulate::sim
