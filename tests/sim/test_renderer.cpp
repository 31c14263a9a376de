// The EGL renderer against the pinhole model: depth of planes equals the ray-plane
// intersection, pixel coverage follows the projection, labels follow visibility.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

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

/// A 1 m square plate facing the camera at 1 m whose front carries `image` through its uvs.
cv::Mat render_image_plate(const cv::Mat& image, const RenderSettings& s) {
    Renderer r(small_camera(), s);
    Mesh plate = make_cuboid({1.0, 1.0, 0.02});
    for (const auto& p : plate.positions) plate.uvs.emplace_back(p.x() + 0.5f, p.y() + 0.5f);
    plate.colour = Eigen::Vector3f::Ones();
    plate.texture = image;
    const int mesh = r.add_mesh(plate);
    return r.render({{mesh, at({0, 0, 1.01}), 1}}).rgb;
}

size_t corners_in(const cv::Mat& rgb) {
    cv::Mat grey;
    cv::cvtColor(rgb, grey, cv::COLOR_BGR2GRAY);
    std::vector<cv::Point2f> pts;
    cv::goodFeaturesToTrack(grey, pts, 500, 0.01, 3);
    return pts.size();
}

cv::Mat checkerboard(int size, int squares) {
    cv::Mat c(size, size, CV_8UC3);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const bool white = ((x * squares / size) + (y * squares / size)) % 2 == 0;
            c.at<cv::Vec3b>(y, x) = white ? cv::Vec3b(255, 255, 255) : cv::Vec3b(0, 0, 0);
        }
    return c;
}

TEST(Renderer, TextureDetailSeparatesPlainImagesFromPatterns) {
    const cv::Mat uniform(256, 256, CV_8UC3, cv::Scalar(40, 120, 200));
    Eigen::Vector3f mean;
    EXPECT_NEAR(texture_detail(uniform, &mean), 0.0, 1e-6);
    EXPECT_TRUE(mean.isApprox(Eigen::Vector3f(200, 120, 40) / 255.0f, 1e-5f));  // RGB order
    // A smooth ramp (brushed metal, varnished wood at a distance): large contrast, no detail.
    cv::Mat ramp(256, 256, CV_8UC3);
    for (int y = 0; y < 256; ++y) ramp.row(y).setTo(cv::Scalar::all(y * 100 / 255 + 100));
    EXPECT_LT(texture_detail(ramp), 1.0);
    // The renderer's own pattern and a checkerboard are far above the default limit, at any
    // resolution of the image.
    EXPECT_GT(texture_detail(procedural_texture(0)), 2.5 * RenderSettings{}.min_texture_detail);
    const double board = texture_detail(checkerboard(256, 16));
    EXPECT_GT(board, 4 * RenderSettings{}.min_texture_detail);
    EXPECT_NEAR(texture_detail(checkerboard(1024, 16)), board, 0.1 * board);
    EXPECT_THROW(texture_detail(cv::Mat()), std::invalid_argument);
}

TEST(Renderer, PlainTextureImageGetsThePatternInItsTint) {
    // A reddish image with a faint ramp: too plain for a corner detector.
    cv::Mat plain(128, 128, CV_8UC3);
    for (int y = 0; y < 128; ++y) plain.row(y).setTo(cv::Scalar(40, 50, 200 + y / 16));
    RenderSettings as_is;
    as_is.min_texture_detail = 0.0;
    const cv::Mat patterned = render_image_plate(plain, RenderSettings{});
    EXPECT_GE(corners_in(patterned), 60u);
    EXPECT_LE(corners_in(render_image_plate(plain, as_is)), 4u);
    RenderSettings untextured;
    untextured.procedural_texture = false;  // no pattern at all: the image as it is
    EXPECT_LE(corners_in(render_image_plate(plain, untextured)), 4u);
    // The pattern carries the image's tint: red well above blue on the plate.
    const cv::Scalar m = cv::mean(patterned(cv::Rect(40, 30, 80, 60)));
    EXPECT_GT(m[2], 1.3 * m[0]);
}

TEST(Renderer, DetailedTextureImageIsDrawnAsItIs) {
    const cv::Mat board = checkerboard(256, 8);
    RenderSettings as_is;
    as_is.min_texture_detail = 0.0;
    const cv::Mat a = render_image_plate(board, RenderSettings{});
    EXPECT_EQ(cv::norm(a, render_image_plate(board, as_is), cv::NORM_INF), 0.0);
    // And it is the board, not the pattern: only near-black and near-white on the plate.
    cv::Mat grey;
    cv::cvtColor(a(cv::Rect(40, 30, 80, 60)), grey, cv::COLOR_BGR2GRAY);
    cv::Mat mid = (grey > 90) & (grey < 160);
    EXPECT_LT(cv::countNonZero(mid), grey.total() / 5);
}

TEST(Renderer, TextureIsDeterministicInTheSeed) {
    EXPECT_EQ(cv::norm(procedural_texture(3), procedural_texture(3), cv::NORM_INF), 0.0);
    EXPECT_GT(cv::norm(procedural_texture(3), procedural_texture(4), cv::NORM_L1), 0.0);
}

}  // namespace
}  // namespace articulate::sim
