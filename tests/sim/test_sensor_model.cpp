// The Kinect-style sensor model against its analytic form: z = f b / d with d quantized to
// 1/8 px (Katz et al. 2013, Sec. IV-B), range cut-off and the projector shadow beside edges.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "articulate/sim/sensor_model.hpp"

namespace articulate::sim {
namespace {

SensorConfig noiseless() {
    SensorConfig c;
    c.disparity_noise = 0.0;
    c.image_noise = 0.0;
    return c;
}

cv::Mat plane(double z, int w = 32, int h = 8) { return cv::Mat(h, w, CV_32FC1, cv::Scalar(z)); }

TEST(SensorModel, PlaneDepthIsTheQuantizedAnalyticValue) {
    const SensorConfig c = noiseless();
    std::mt19937 rng(1);
    for (double z : {0.8, 1.234, 2.0, 3.1, 4.4}) {
        const cv::Mat out = apply_depth_sensor(plane(z), c, rng);
        // Disparity in 1/8 px: d = round(8 f b / z) / 8.
        const double d = std::round(8.0 * 575.0 * 0.075 / z) / 8.0;
        const double expected = 575.0 * 0.075 / d;
        for (int v = 0; v < out.rows; ++v)
            for (int u = 0; u < out.cols; ++u) ASSERT_NEAR(out.at<float>(v, u), expected, 1e-5);
        // Quantization error is at most half a step: dz = z^2 * (1/8) / (f b) / 2.
        EXPECT_LE(std::abs(expected - z), 0.5 * z * z * 0.125 / (575.0 * 0.075) + 1e-4);
        EXPECT_NEAR(quantize_depth(z, c), expected, 1e-9);
    }
}

TEST(SensorModel, QuantizationStepGrowsWithTheSquareOfDepth) {
    const SensorConfig c = noiseless();
    for (double z0 : {1.0, 2.0, 3.0}) {
        std::set<double> levels;
        for (double z = z0 - 0.05; z <= z0 + 0.05; z += 1e-4) levels.insert(quantize_depth(z, c));
        ASSERT_GE(levels.size(), 3u);
        // Neighbouring levels differ by one disparity step: 1/z_a - 1/z_b = step / (f b), so
        // the depth step is z_a z_b step / (f b), about z^2 / 345 m: 1.2 cm at 2 m.
        const double fb = 575.0 * 0.075;
        double prev = *levels.begin();
        for (auto it = std::next(levels.begin()); it != levels.end(); ++it) {
            EXPECT_NEAR(1.0 / prev - 1.0 / *it, 0.125 / fb, 1e-9) << "near " << z0 << " m";
            EXPECT_NEAR(*it - prev, z0 * z0 * 0.125 / fb, 0.12 * z0 * z0 * 0.125 / fb);
            prev = *it;
        }
    }
}

TEST(SensorModel, NoDepthOutsideTheRange) {
    const SensorConfig c = noiseless();
    std::mt19937 rng(1);
    EXPECT_EQ(cv::countNonZero(apply_depth_sensor(plane(5.0), c, rng)), 0);
    EXPECT_EQ(cv::countNonZero(apply_depth_sensor(plane(0.3), c, rng)), 0);
    EXPECT_EQ(cv::countNonZero(apply_depth_sensor(plane(4.3), c, rng)), 32 * 8);
    EXPECT_EQ(cv::countNonZero(apply_depth_sensor(plane(0.0), c, rng)), 0);
}

TEST(SensorModel, ShadowLeftOfANearStripIsAsWideAsTheDisparityJump) {
    const SensorConfig c = noiseless();
    std::mt19937 rng(1);
    cv::Mat ideal = plane(2.0, 100, 4);
    ideal.colRange(60, 80).setTo(1.0);
    const cv::Mat out = apply_depth_sensor(ideal, c, rng);
    // The strip's left edge (u = 60) hides background pixels u with u - d_bg >= 60 - d_fg.
    const double jump = 575.0 * 0.075 * (1.0 / 1.0 - 1.0 / 2.0);  // 21.56 px
    for (int u = 0; u < 100; ++u) {
        const bool shadow = u < 60 && u >= 60 - jump;
        for (int v = 0; v < 4; ++v) EXPECT_EQ(out.at<float>(v, u) == 0.0f, shadow) << "u = " << u;
    }
    SensorConfig no_shadow = c;
    no_shadow.edge_shadow = false;
    EXPECT_EQ(cv::countNonZero(apply_depth_sensor(ideal, no_shadow, rng)), 400);
}

TEST(SensorModel, NoiseIsSeededAndUnbiased) {
    SensorConfig c;
    c.disparity_noise = 0.1;
    std::mt19937 a(7), b(7), other(8);
    const cv::Mat za = apply_depth_sensor(plane(1.5, 200, 200), c, a);
    const cv::Mat zb = apply_depth_sensor(plane(1.5, 200, 200), c, b);
    const cv::Mat zo = apply_depth_sensor(plane(1.5, 200, 200), c, other);
    EXPECT_EQ(cv::norm(za, zb, cv::NORM_INF), 0.0);
    EXPECT_GT(cv::norm(za, zo, cv::NORM_INF), 0.0);
    // 0.1 px of disparity noise at 1.5 m: sigma_z = z^2 sigma_d / (f b) = 5.2 mm.
    cv::Scalar mean, sd;
    cv::meanStdDev(za, mean, sd);
    EXPECT_NEAR(mean[0], 1.5, 1e-3);
    EXPECT_NEAR(sd[0], 1.5 * 1.5 * 0.1 / (575.0 * 0.075), 1.5e-3);
}

TEST(SensorModel, ImageNoiseHasTheConfiguredSpread) {
    SensorConfig c;
    c.image_noise = 4.0;
    std::mt19937 rng(3);
    cv::Mat rgb(200, 200, CV_8UC3, cv::Scalar(100, 120, 140));
    apply_image_noise(rgb, c, rng);
    cv::Scalar mean, sd;
    cv::meanStdDev(rgb.reshape(1), mean, sd);
    EXPECT_NEAR(mean[0], 120.0, 0.2);
    EXPECT_NEAR(sd[0], std::sqrt(16.0 + 2.0 * 400.0 / 3.0), 0.5);  // noise plus the channel spread
}

TEST(SensorModel, ConfigValidation) {
    std::string why;
    SensorConfig c;
    EXPECT_TRUE(c.is_valid(&why));
    c.max_range = 0.1;
    EXPECT_FALSE(c.is_valid(&why));
    EXPECT_NE(why.find("range"), std::string::npos);
    EXPECT_EQ(c.with_noise_scale(0.0).disparity_noise, 0.0);
}

}  // namespace
}  // namespace articulate::sim
