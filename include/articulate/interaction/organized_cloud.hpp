#pragma once
// An organized point cloud as the interaction stage sees it: one 3-D point per image pixel
// (row-major, camera frame, metres; NaN where the sensor had no depth), with optional per-point
// labels and colour. It comes from a PCD file (pcd_reader.hpp) or an RGB-D frame. An
// unorganized cloud is stored as a single row (height 1).
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "articulate/core/camera.hpp"

namespace articulate::interaction {

struct OrganizedCloud {
    int width = 0;
    int height = 0;
    std::vector<Eigen::Vector3f> points;  ///< [m] camera frame, index v * width + u; NaN = none
    std::vector<uint32_t> labels;         ///< per point, or empty when the source has none
    cv::Mat rgb;                          ///< CV_8UC3 BGR (height x width), or empty

    bool is_valid_point(int index) const {
        const Eigen::Vector3f& p = points[static_cast<size_t>(index)];
        return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()) && p.z() > 0.0f;
    }
    int num_valid_points() const;
};

/// Back-projects a depth image (CV_32FC1 [m], 0/NaN = none) with the camera's intrinsics.
OrganizedCloud cloud_from_depth(const cv::Mat& depth, const PinholeCamera& camera,
                                const cv::Mat& rgb = cv::Mat());

}  // namespace articulate::interaction
