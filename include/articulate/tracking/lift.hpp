#pragma once
// Lifting a tracked pixel to a 3-D point from the depth image (Katz 2013, Sec. IV-A: each
// feature is given the 3-D position measured by the RGB-D sensor at its pixel).
#include <optional>
#include <string>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "articulate/core/camera.hpp"

namespace articulate::tracking {

struct LiftConfig {
    /// Bilinear interpolation of the four neighbouring depths. It needs all four to be
    /// measurements; nearest-neighbour lookup is used when false.
    bool bilinear = true;
    /// Largest spread of the four neighbouring depths [m]. A larger spread means the pixel
    /// straddles a depth edge, where neither side's depth belongs to the feature.
    double max_depth_step = 0.05;
    double max_depth = 10.0;  ///< [m] farther measurements are treated as missing

    bool is_valid(std::string* why = nullptr) const;
};

/// The 3-D point [m, camera frame] at the sub-pixel `uv`, or nullopt where the depth is missing
/// (0 or NaN), out of range, across a depth edge, or `uv` is outside the image.
/// depth: CV_32FC1 in metres.
std::optional<Eigen::Vector3f> lift_pixel(const cv::Mat& depth, const PinholeCamera& camera,
                                          const Eigen::Vector2f& uv, const LiftConfig& config);

}  // namespace articulate::tracking
