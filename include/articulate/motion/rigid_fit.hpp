#pragma once
// Least-squares rigid transform between corresponding 3-D point sets (Kabsch/Umeyama: the
// steps of Eigen::umeyama on fixed-size sums, with Eigen's 3x3 JacobiSVD) inside RANSAC, so that
// badly tracked features do not bend a body's pose (Katz et al., ICRA 2013, Sec. IV-C: each
// body's pose from its features by SVD).
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "articulate/core/se3.hpp"

namespace articulate::motion {

struct RigidFitConfig {
    int ransac_iterations =
        200;  ///< upper bound; stops early once an all-inlier sample is 99 % likely
    /// [m] residual of an inlier. A residual holds the depth error of two measurements (model and
    /// frame); Kinect disparity steps are 1.2 cm at 2 m and 1.7 cm at 2.4 m, so 1 cm rejects
    /// half of a good background: 2 cm is Katz's epsilon_motion, set by the same quantisation.
    double inlier_threshold = 0.02;
    /// Skip sampling when the plain least-squares fit already explains this share of the points:
    /// with at most 1 - share gross outliers, refitting on the inliers removes them.
    double accept_plain_share = 0.8;
    /// The final fit keeps the inliers within this many times the median inlier residual (at
    /// least min_refit_threshold and two depth steps, at most inlier_threshold): the noise
    /// measured, not the worst case. inlier_threshold is set by the depth steps of a body at
    /// 2 m; at 1 m the residuals are 1-2 mm, and a feature whose depth comes from the table
    /// through the gap by a thin panel is 5-10 mm off, an inlier, and tilted a sliding book's
    /// poses by 0.8-1.2 deg (BENCHMARK.md, "Measured noise in the rigid fit"). 3: for residuals
    /// dominated by depth noise (half-normal) this is 2 sigma, for isotropic noise 4.6 sigma.
    /// Fits of fewer than 30 inliers are not cut (too loose a median: a 20-feature drawer's
    /// poses got noisier and it was typed revolute). At 3 (the default) the simulated hinges at
    /// full length are all within 2 deg / 1 cm (26 of 26 claimed, against 25 with the plain
    /// refit), the 45-frame suite is even, and clustering + joints at n = 300, k = 150 costs
    /// 0.1 ms more. 0 = the plain refit on every inlier (Katz 2013).
    double refit_residual_factor = 3.0;
    double min_refit_threshold = 0.003;  ///< [m]
    /// [m] the sensor's depth step at 1 m; at depth z it is z^2 times this. Kinect v1: 1/8 px
    /// of disparity at f = 575 px and a 7.5 cm baseline, 2.9 mm (1.2 cm at 2 m). The cut above
    /// reads a dst point's z as its depth: dst points in the camera frame; 0 for others.
    double depth_step_at_1m = 0.0029;
    uint64_t seed = 1;                  ///< seeds the std::mt19937 that draws the minimal samples
    int min_points = 3;                 ///< a rigid transform needs three non-collinear points
    double success_probability = 0.99;  ///< adaptive RANSAC stopping criterion, in (0, 1)

    bool is_valid(std::string* why = nullptr) const;
};

struct RigidFitResult {
    bool ok = false;
    Pose T_dst_src = Pose::Identity();  ///< maps src points onto dst points
    int num_inliers = 0;                ///< within inlier_threshold of the final pose
    /// The points the final pose was fitted to: the inliers, less those beyond the measured-noise
    /// threshold (RigidFitConfig::refit_residual_factor).
    int num_fitted = 0;
    double rms = 0.0;  ///< [m] over the inliers
    std::vector<std::uint8_t> inliers;  ///< per point: 1 within inlier_threshold, else 0
    int iterations = 0;  ///< RANSAC samples drawn (0 when all points agreed with the plain fit)
    std::string message;
};

/// The rotation R maximising tr(R^T sigma) for a (weighted) cross-covariance sigma =
/// sum w (d - d_mean)(s - s_mean)^T: the rotation of the least-squares rigid fit (Umeyama 1991,
/// Eqs. 39-40; a rotation, never a reflection). By the closed-form eigen decomposition of
/// sigma^T sigma, with Eigen's JacobiSVD where that is ill-posed.
Eigen::Matrix3d best_rotation(const Eigen::Matrix3d& sigma);

/// Fits dst ~= T_dst_src * src. Starts with the plain least-squares fit over all points and only
/// samples when it explains less than accept_plain_share; the final pose is refit on the inliers
/// (skipped when they are the points the pose was fitted to: the refit would return it unchanged),
/// then on those within the measured-noise threshold (RigidFitConfig::refit_residual_factor).
RigidFitResult fit_rigid(const std::vector<Eigen::Vector3d>& src,
                         const std::vector<Eigen::Vector3d>& dst, const RigidFitConfig& config);

}  // namespace articulate::motion
