#pragma once
// 3-D circle fit for the revolute model of Katz et al., ICRA 2013, Sec. IV-D ("RANSAC circle
// fit per trajectory"): RANSAC over circles through three points, then the plane of the inliers
// by SVD, an algebraic (Kasa) circle fit in that plane, and a geometric least-squares refinement
// of centre, normal and radius with Ceres (robust Huber loss at the noise level).
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace articulate::kinematics {

struct Circle3 {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit; the rotation axis direction
    double radius = 0.0;                                ///< [m]

    /// Euclidean distance from x to the nearest point of the circle.
    double distance(const Eigen::Vector3d& x) const;
};

/// The circle through three points; nullopt when they are (nearly) collinear.
std::optional<Circle3> circle_through(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                      const Eigen::Vector3d& c);

struct CircleFitConfig {
    int ransac_iterations = 100;
    double inlier_threshold = 0.015;  ///< [m] about 3 sigma of Kinect depth noise at 1.5-2 m
    uint64_t seed = 1;
    bool refine = true;           ///< geometric refinement with Ceres after the algebraic fit
    int max_refine_points = 150;  ///< inliers used by the refinement (evenly subsampled beyond)
};

struct CircleFitResult {
    bool ok = false;
    Circle3 circle;
    int num_inliers = 0;
    double rms = 0.0;        ///< [m] point-to-circle distance over the inliers
    double arc_angle = 0.0;  ///< [rad] angle swept by the inliers around the centre
    std::vector<bool> inliers;
    std::string message;
};

/// [rad] The angle the directions of the plane vectors v sweep about the origin: 2 pi minus the
/// largest angular gap between neighbours (0 for fewer than two vectors or one direction). The
/// same as sorting atan2(y, x) and taking the largest difference of neighbours, wrapping
/// around, up to rounding; a zero vector counts as direction 0, as atan2(0, 0).
double swept_angle(const std::vector<Eigen::Vector2d>& v);

/// Fits a circle to the finite points (NaN entries are ignored and never inliers).
CircleFitResult fit_circle(const std::vector<Eigen::Vector3d>& points,
                           const CircleFitConfig& config);

}  // namespace articulate::kinematics
