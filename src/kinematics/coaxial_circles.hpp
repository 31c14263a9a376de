#pragma once
// Private to the kinematics stage: the maximum-likelihood revolute axis for several feature
// trajectories at once. Every trajectory is a circle about one common axis, with its own radius
// and height along it; the axis line is refined with Ceres over all observations (Huber loss at
// the noise level). Refines the mean of per-trajectory circle centres, whose errors on short
// arcs do not average out (Katz 2013 Sec. IV-D fits the line through those centres).
#include <Eigen/Core>
#include <vector>

namespace articulate::kinematics::detail {

struct AxisLine {
    Eigen::Vector3d direction;  ///< unit
    Eigen::Vector3d point;
};

/// trajectories: NaN entries are skipped; at most max_observations are used (even subsampling).
AxisLine refine_coaxial_circles(const std::vector<std::vector<Eigen::Vector3d>>& trajectories,
                                const AxisLine& initial, double noise_sigma, int max_observations,
                                bool fix_direction);

/// The axis of a rotation-dominated motion from relative poses M_t = (R_t, t_t) about one line:
/// t_t = (I - R_t) p for every point p on the axis; least squares over the frames, p taken as
/// the axis point nearest `near`. With gate > 0 [m], frames whose residual exceeds both gate and
/// three times the median residual are dropped in rounds (failed pose estimates).
Eigen::Vector3d screw_axis_point(const std::vector<Eigen::Matrix3d>& R,
                                 const std::vector<Eigen::Vector3d>& t,
                                 const Eigen::Vector3d& direction, const Eigen::Vector3d& near,
                                 double gate = 0.0);

}  // namespace articulate::kinematics::detail
