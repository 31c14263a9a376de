#pragma once
// RANSAC 3-D line fit with a principal-component refinement on the inliers: the prismatic
// model of Katz et al., ICRA 2013, Sec. IV-D ("RANSAC line fit").
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace articulate::kinematics {

struct Line3 {
    Eigen::Vector3d point = Eigen::Vector3d::Zero();
    Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  ///< unit

    double distance(const Eigen::Vector3d& x) const;
};

struct LineFitConfig {
    int ransac_iterations = 100;
    double inlier_threshold = 0.015;  ///< [m] about 3 sigma of Kinect depth noise at 1.5-2 m
    uint64_t seed = 1;
};

struct LineFitResult {
    bool ok = false;
    Line3 line;
    int num_inliers = 0;
    double rms = 0.0;  ///< [m] point-to-line distance over the inliers
    std::vector<bool> inliers;
    std::string message;
};

/// Fits a line to the finite points (NaN entries are ignored and never inliers).
LineFitResult fit_line(const std::vector<Eigen::Vector3d>& points, const LineFitConfig& config);

}  // namespace articulate::kinematics
