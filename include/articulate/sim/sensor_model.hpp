#pragma once
// Kinect-style depth sensor applied to an ideal (rendered) depth image, and optional image noise.
// Katz et al. ICRA 2013 Sec. IV-B set epsilon_motion from this quantization; the model is a pure
// function of the ideal image (and a seeded generator for the noise).
#include <cstdint>
#include <opencv2/core.hpp>
#include <random>
#include <string>

namespace articulate::sim {

struct SensorConfig {
    double focal_length = 575.0;    ///< [px] of the depth camera in z = f b / d (Kinect v1)
    double baseline = 0.075;        ///< [m] projector to depth camera
    double disparity_step = 0.125;  ///< [px] disparity quantization (1/8 px); 0 = none
    double min_range = 0.4;         ///< [m] nearer surfaces give no depth
    double max_range = 4.5;         ///< [m] farther surfaces give no depth
    /// No depth where the projector's pattern is hidden by a nearer surface: a band beside each
    /// depth edge, as wide as the disparity jump. The projector sits at +x of the depth camera,
    /// so the shadow falls to the left of near objects (as on a Kinect v1).
    bool edge_shadow = true;
    double disparity_noise = 0.05;  ///< [px] std. dev. of Gaussian noise added to disparity
    double image_noise = 1.5;       ///< [grey levels] std. dev. of Gaussian noise on colour

    bool is_valid(std::string* why = nullptr) const;
    /// The same sensor with both noise levels multiplied by `scale` (0 = noiseless).
    SensorConfig with_noise_scale(double scale) const;
};

/// Depth [m] the sensor reports for a surface at ideal depth z [m]: quantized disparity,
/// no noise, 0 outside [min_range, max_range].
double quantize_depth(double z, const SensorConfig& config);

/// The sensor's depth image (CV_32FC1 [m], 0 = no measurement) from the ideal one (CV_32FC1,
/// 0 = nothing there): shadow, noise, quantization and range cut-off, in that order.
cv::Mat apply_depth_sensor(const cv::Mat& ideal_depth, const SensorConfig& config,
                           std::mt19937& rng);

/// Adds Gaussian noise of std. dev. config.image_noise to every channel of a CV_8UC3 image.
void apply_image_noise(cv::Mat& rgb, const SensorConfig& config, std::mt19937& rng);

}  // namespace articulate::sim
