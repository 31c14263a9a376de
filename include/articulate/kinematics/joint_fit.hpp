#pragma once
// The joint between two bodies from the child's feature trajectories in the parent's frame
// (Katz et al., ICRA 2013, Sec. IV-D): rigid (relative motion within noise), prismatic (RANSAC
// line fit, trajectories of about equal length), revolute (RANSAC circle per trajectory, the
// axis a line through the circle centres), else disconnected. The type is chosen by model
// selection over residual likelihoods with a BIC penalty (Sturm, Stachniss, Burgard, JAIR 2011,
// Sec. 4); docs/kinematics.md derives the likelihoods.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "articulate/core/kinematic_model.hpp"
#include "articulate/core/trajectory.hpp"

namespace articulate::kinematics {

struct JointFitConfig {
    /// Measurement noise per coordinate: Kinect depth quantisation is about 1.5 cm at 2 m, a
    /// uniform step has sigma = step / sqrt(12) ~ 4.3 mm, rounded up for the lateral error.
    double noise_sigma = 0.005;       ///< [m]
    double inlier_threshold = 0.015;  ///< [m] RANSAC inlier distance, 3 sigma
    double min_fitness =
        0.8;  ///< inlier share a joint model needs (Katz 2013: "fitness above 80 %")
    double outlier_probability = 0.05;  ///< share of observations from no model (mixture weight)
    double workspace_extent = 2.0;      ///< [m] side of the cube an unconstrained point roams in
    /// Revolute prior: the doors, lids and handles of household mechanisms turn on radii under
    /// ~1 m (a room door's handle sits ~0.8 m from its hinge); a wider circle through a short
    /// path is a straight path bent by drift or noise (a drawer pulled off-line), not a hinge.
    double max_radius = 1.2;  ///< [m]
    /// Frames enter the fit only once the child moved this far since the last one used, so a
    /// dwell at rest does not outvote the motion; about the noise level.
    double keyframe_motion = 0.005;  ///< [m]
    int ransac_iterations = 100;
    int max_trajectories = 24;  ///< features used per pair (evenly chosen); bounds the run time
    int min_observations = 3;   ///< valid frames a trajectory needs to take part
    /// Geometric refinement: of the circle fits and the coaxial axis (Ceres), and of a revolute
    /// joint's axis over all trajectories under the hinge constraint (docs/kinematics.md).
    bool refine = true;
    /// Observations in the coaxial-circle refinement (subsampled).
    int max_refine_observations = 600;
    /// Observations in the revolute refinement over all trajectories (those of evenly spaced
    /// frames). The simulated scenes' hinges have 300 to 450 at their keyframes: a cap of 300
    /// used every other keyframe, 450 uses all of them, and the 45-frame microwave door's axis
    /// came 2.5 -> 1.4 deg, the laptop lid's 10.1 -> 9.3 mm off; 600 gave the same axes as 450
    /// (BENCHMARK.md). The benchmark's 150-frame hinge costs 0.05 ms more than with 300.
    int max_hinge_observations = 450;
    /// Trajectories in that refinement: up to this many of the child's, chosen as the fit's
    /// (its cost stays bounded by max_hinge_observations). The default is the fit's own 24. 100
    /// took the 45-frame suite's median axis error 0.42 -> 0.38 deg and 2.0 -> 1.6 mm and the
    /// book's cover at full length (seed 4) 11.7 -> 3.1 mm, but cost 0.2-0.3 ms more in the
    /// 300-feature benchmark, where the 3 ms target has 0.2-0.3 ms to spare (BENCHMARK.md,
    /// "Trajectories off the hinge").
    int max_hinge_trajectories = 24;
    /// [m] After the refinement, the trajectories whose median distance from the refined hinge
    /// exceeds this are left out and the hinge is refined again without them (unless they are
    /// more than half): such a feature is no point fixed on the child for most of its frames (a
    /// window that slid along the door's edge, or stopped on the frame while the door turned),
    /// and the Cauchy loss does not discount a whole trajectory's worth of them. 1 cm, the
    /// distance within which an observation counts as explained by its joint
    /// (JointSupportConfig::threshold). 0: off.
    double max_hinge_trajectory_residual = 0.01;
    double min_rotation_for_poses = 0.05;  ///< [rad] poses give the revolute axis beyond this
    /// [rad] With the child's relative poses, a child whose rotation from its first pose
    /// exceeds this in more than 1 - min_fitness of its frames is not tested as prismatic: a
    /// prismatic joint keeps the relative orientation (Sturm 2011's prismatic model predicts
    /// it), and a turning child cannot have min_fitness of its frames on it. Above the pose
    /// noise of a small body by a wide margin. infinity = always tested (Katz 2013).
    double max_prismatic_rotation = 0.26;  // about 15 deg
    /// [frames] After the child's last pose its joint values are unknown (NaN) when more than
    /// this many frames follow: a door whose features were all lost as it turned edge-on went on
    /// turning. Fewer, a pose fit that failed in the last frames, hold the last value (over the
    /// gaps between poses the values run linearly from one pose's to the next).
    int max_trailing_hold = 5;
    /// A refined revolute joint to a static parent is tested against free motion (the hinge's
    /// poses times a slow drift, JointFitResult::free_motion_probability) and typed
    /// disconnected when free motion is the likelier: a body pushed and turned on the table
    /// moves close to a turn about one line, within the configured noise (docs/kinematics.md).
    bool test_free_motion = true;
    /// [m] The free-motion test measures the noise from the residuals of free motion; this is
    /// its floor. The simulated and Kinect residuals within 1.5 m are 1-1.5 mm; with a floor of
    /// 1 mm a microwave door at twice the default sensor noise came out free (BENCHMARK.md).
    double free_motion_min_sigma = 0.0015;
    /// The spread of a refined revolute axis (JointFitResult::axis_std, origin_std): the hinge
    /// refinement repeated on this many resamples of each of three bootstraps: the child's
    /// trajectories drawn with replacement, and the residuals' signs turned frame by frame and
    /// observation by observation (two-way clustering: a feature that slid along an edge errs
    /// in all its frames, the parent's pose error of a frame moves all the child's features,
    /// where the fit's own covariance would take every observation as independent). 0: none
    /// (the stage benchmarks); the pipeline uses 32.
    int hinge_resamples = 0;
    uint64_t seed = 1;

    bool is_valid(std::string* why = nullptr) const;
};

struct JointFitResult {
    bool ok = false;  ///< false only for unusable input (no trajectory with enough frames)
    JointType type = JointType::Disconnected;
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit, in the parent frame
    Eigen::Vector3d origin =
        Eigen::Vector3d::Zero();  ///< [m] revolute: axis point nearest the child's
                                  ///< centroid at its first frame; else that centroid
                                  ///< (typed disconnected by apply_free_motion: axis and
                                  ///< origin stay those of the hinge it rejected)
    double radius = 0.0;          ///< [m] revolute: distance from the axis to that centroid
    double travel = 0.0;  ///< [m] prismatic: max - min displacement; revolute: arc of the centroid
    double confidence = 0.0;  ///< probabilities[type]
    JointTypeProbabilities probabilities;
    /// per type as kJointTypes; lower is better; infinite for a rigid or prismatic hypothesis
    /// under min_fitness (its likelihood is not computed: docs/kinematics.md)
    std::array<double, 4> bic{};
    /// inlier share per type (disconnected: 1); of a prismatic hypothesis under min_fitness
    /// already on its lines, that share (an upper bound: docs/kinematics.md)
    std::array<double, 4> fitness{};
    /// Per frame: revolute angle [rad] / prismatic displacement [m] relative to the first frame;
    /// the axis sign makes the largest excursion positive. Zeros for rigid and disconnected.
    std::vector<double> values;
    int num_trajectories = 0;  ///< trajectories used
    int num_observations = 0;
    /// Revolute: the axis was refined over the trajectories under the hinge constraint
    /// (JointFitConfig::refine), and how many of the observations it used lay more than the
    /// inlier threshold off the refined hinge (discounted by its robust loss).
    bool axis_refined = false;
    int num_off_hinge = 0;
    /// Refined revolute: the trajectories the refinement used, and how many of them it left out
    /// for lying off the hinge (JointFitConfig::max_hinge_trajectory_residual).
    int num_hinge_trajectories = 0;
    int num_trajectories_off_hinge = 0;
    /// Refined revolute with JointFitConfig::hinge_resamples > 0: the root mean square, over the
    /// resamples, of the angle between their axis and this one [rad], and of the distance from
    /// `origin` to their axis line [m] (the axis position where the child is). NaN otherwise.
    double axis_std = std::numeric_limits<double>::quiet_NaN();
    double origin_std = std::numeric_limits<double>::quiet_NaN();
    /// Revolute to a static parent, once refined: the posterior probability that the child moved
    /// freely rather than on the hinge (BIC of the two over the refinement's observations,
    /// docs/kinematics.md). NaN when not tested. apply_free_motion folds it into the type.
    double free_motion_probability = std::numeric_limits<double>::quiet_NaN();
    std::string message;
};

/// child_trajectories_in_parent[i][t]: position of child feature i at frame t in the parent's
/// frame; invalid frames are NaN vectors. All trajectories have the same number of frames.
JointFitResult fit_joint(
    const std::vector<std::vector<Eigen::Vector3d>>& child_trajectories_in_parent,
    const JointFitConfig& config);

/// Folds result.free_motion_probability p into the type: every probability times 1 - p,
/// disconnected plus p; a revolute joint becomes disconnected when that is now the likelier
/// (exactly when p > 1/2), its values zeros, its radius and travel 0. Call it once per fit
/// (fit_joint does when JointFitConfig::test_free_motion is set). Returns whether the type
/// changed; nothing happens when p is NaN.
bool apply_free_motion(JointFitResult& result);

/// Types the fit disconnected with confidence probabilities[Disconnected], as apply_free_motion
/// and kinematics::apply_hinge_spread_limit do: values zeros, radius, travel 0, no refinement
/// or spread (the axis and origin are the rejected joint's).
void retype_disconnected(JointFitResult& result);

/// The same, with the child's poses in the parent frame per frame (T_parent_child; invalid frames
/// flagged). The poses give the revolute axis direction (from the relative rotations) and the
/// joint values; the positions still decide the type. Used for 7-column logs and the pipeline.
JointFitResult fit_joint(
    const std::vector<std::vector<Eigen::Vector3d>>& child_trajectories_in_parent,
    const RigidTrajectory& T_parent_child, const JointFitConfig& config);

/// The smallest and largest finite value of joint values (NaN in the frames before the child's
/// first pose and after its last); nullopt when there is none.
inline std::optional<std::pair<double, double>> finite_range(const std::vector<double>& v) {
    std::optional<std::pair<double, double>> r;
    for (double x : v) {
        if (!std::isfinite(x)) continue;
        if (!r) r = std::pair{x, x};
        r->first = std::min(r->first, x);
        r->second = std::max(r->second, x);
    }
    return r;
}

}  // namespace articulate::kinematics
