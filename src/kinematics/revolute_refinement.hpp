#pragma once
// Private to the kinematics stage: the maximum-likelihood revolute joint from all of the child's
// trajectories at once. Every trajectory is one point fixed in the child, turned about the
// common axis by one angle per frame that all trajectories share (the joint's configuration):
// 4 axis parameters, one angle per frame, three coordinates per trajectory, against three
// numbers per observation. This is the rigid constraint that per-frame pose fits and one circle
// per trajectory each give up in part (Katz 2013 Sec. IV-D fits circles one by one; Sturm 2011
// Sec. 4 fits the articulation model to the whole trajectory). A Cauchy loss lets the
// observations that no hinge explains (a feature whose window slid along the door's edge)
// fade out instead of tilting the axis.
#include <Eigen/Core>
#include <vector>

#include "coaxial_circles.hpp"
#include "joint_hypotheses.hpp"

namespace articulate::kinematics::detail {

struct RevoluteRefinement {
    bool ok = false;  ///< false: too few observations or the solver failed; `axis` = initial
    AxisLine axis;
    int num_observations = 0;
    /// Observations more than `loss_scale` noise sigmas off the refined model: the ones the
    /// Cauchy loss discounted.
    int num_discounted = 0;
    /// Per trajectory (index as `trajectories`): the median distance [m] of its observations
    /// from the refined model; NaN for a trajectory none of whose observations took part.
    std::vector<double> median_residual;
    /// Per point of `trajectories`, trajectory after trajectory in point order: the refined
    /// model's point there, NaN for an observation that took no part (the wild bootstrap of the
    /// hinge's spread resamples the residuals about these).
    std::vector<Eigen::Vector3d> fitted;
    /// The free-motion alternative on the same observations: the hinge's poses times a slow
    /// drift (a polynomial in time per coordinate of a small motion, drift_residuals in the
    /// source). Per observation its squared residual [m^2] under the hinge and under free motion,
    /// both after the same kind of alternation from the refined hinge; the frames and trajectories
    /// the observations come from.
    std::vector<double> hinge_e2, free_e2;
    int num_frames = 0;
    int num_trajectories = 0;
    int drift_degree = 0;  ///< of the drift polynomial: 6 parameters per degree
};

/// trajectories: the child's points at keyframes; angles[f] the initial joint angle at frame f
/// [rad] (about initial.direction, any common offset). noise_sigma [m] scales the
/// residuals, loss_scale (in sigmas) is the Cauchy loss's scale. At most max_observations
/// are used: the observations of evenly spaced frames. with_free_motion: also fit the
/// free-motion alternative (hinge_e2, free_e2, num_frames, num_trajectories, drift_degree; left
/// empty and 0 otherwise).
RevoluteRefinement refine_revolute(const std::vector<KeyTrajectory>& trajectories,
                                   const std::vector<double>& angles, const AxisLine& initial,
                                   double noise_sigma, double loss_scale, int max_observations,
                                   bool with_free_motion);

/// BIC(free motion) - BIC(hinge) over the refinement's observations (docs/kinematics.md),
/// both scored by the Cauchy loss of scale loss_scale noise sigmas, the noise sigma measured
/// from the free-motion residuals (their median), but at least min_sigma [m]; NaN without
/// observations. Negative: free motion explains the child better than the hinge.
double free_motion_bic_difference(const RevoluteRefinement& r, double min_sigma, double loss_scale);

}  // namespace articulate::kinematics::detail
