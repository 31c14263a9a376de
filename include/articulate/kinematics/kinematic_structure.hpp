#pragma once
// The kinematic model of a scene (Katz et al., ICRA 2013, Sec. IV-D/E): a joint hypothesis for
// every pair of bodies from the child's feature trajectories in the parent's frame, then the
// spanning tree rooted at the static body 0 that maximises the summed log Bayes factor of
// "connected by the best joint" over "disconnected" (after Sturm et al., JAIR 2011, Sec. 5),
// so the model is always a tree.
#include <string>
#include <utility>
#include <vector>

#include "articulate/core/feature_tracks.hpp"
#include "articulate/core/kinematic_model.hpp"
#include "articulate/kinematics/joint_fit.hpp"

namespace articulate::kinematics {

struct KinematicsConfig {
    JointFitConfig joint;
    int min_features = 3;  ///< a body with fewer labelled features is left out of the pairs
    /// A pair joins the tree only if it is connected (not disconnected) with at least this
    /// probability; bodies left over hang from body 0 by a disconnected joint.
    double min_connected_probability = 0.5;
    /// A child hangs from the static body when that joint's evidence per observation (log Bayes
    /// factor over "disconnected") is at least this share of the best parent's: the data of
    /// parallel drawers cannot tell a drawer-in-drawer chain from two drawers in the cabinet.
    double root_preference = 0.9;
    /// A body with fewer than this share of the labelled features carries no other body in
    /// the tree (it may hang from one): its poses rest on a few features, and a handful that
    /// slid along a pushed laptop's edge on the table moved so that the laptop's base was a
    /// "hinge" on them instead of free on the table. The share at which the clustering kept
    /// bodies before its limit went down to 1 % (segmentation::GreedyConfig).
    double min_parent_share = 0.02;
    /// A revolute joint of the final tree whose hinge spread (JointFitResult::axis_std,
    /// origin_std; JointFitConfig::hinge_resamples > 0) exceeds either limit is typed
    /// disconnected by apply_hinge_spread_limit: the trajectories do not determine a hinge.
    /// Over the simulated suite no hinge within 2 deg / 1 cm of the truth spread more than
    /// 4.3 deg / 13 mm (a truck wheel 2.0 deg off at full length: 12.8 deg); past the limits
    /// were a truck wheel 32 deg off (22 deg of spread), a turntable 261 mm off (275 mm), and
    /// small bodies of slid features or of a drawer whose circles had radii of metres.
    double max_hinge_axis_std = 15.0 * 3.14159265358979323846 / 180.0;  ///< [rad]
    double max_hinge_origin_std = 0.10;                                 ///< [m]
    /// Pairs of bodies (either order) known to move freely against each other: the free-motion
    /// test typed their joint disconnected (apply_free_motion). No connected joint joins them in
    /// the tree, so a child that the root preference hung from the static body, and whose
    /// joint there proved free, goes to the parent its motion is a joint to (a laptop's lid
    /// hangs from its base, pushed and turned on the table, not from the table).
    std::vector<std::pair<int, int>> free_pairs;
    /// [m] The joint fit's noise_sigma and inlier_threshold (JointFitConfig, 5 mm and 1.5 cm:
    /// 3 sigma of Kinect depth noise at 1.5-2 m) and its free_motion_min_sigma hold for a child
    /// body up to this depth. Beyond it all three are scaled by (z / noise_reference_depth)^2
    /// (depth_noise_scale), z the median depth of the child's features where first seen in the
    /// camera frame, as Kinect depth noise grows with the square of the depth (Khoshelham,
    /// Elberink 2012; the clustering's epsilon scales alike, segmentation::GreedyConfig::
    /// epsilon_reference_depth; the body poses' threshold too, motion::BodyPosesConfig::
    /// noise_reference_depth). With the fixed threshold a lid at 3 m had a third of its
    /// observations off their circles by noise alone, under Katz's 80 % fitness. Nearer
    /// children keep the fixed values: tracking errors do not shrink with depth. 0: fixed.
    double noise_reference_depth = kNoiseReferenceDepth;

    bool is_valid(std::string* why = nullptr) const;
};

struct KinematicsResult {
    bool ok = false;
    KinematicModel model;  ///< bodies 0..B-1 and one joint per non-root body; in camera frame 0
    std::vector<JointFitResult> pairs;          ///< every evaluated pair, in the parent's frame
    std::vector<std::pair<int, int>> pair_ids;  ///< (parent, child) of pairs[i]
    std::string message;
};

/// labels[f] = body of feature f (0 static, -1 unassigned); T_camera_body[b] from
/// motion::estimate_body_poses. Joint values come from the relative poses T_parent_child(t).
KinematicsResult estimate_kinematics(const FeatureTracks& tracks, const std::vector<int>& labels,
                                     const std::vector<RigidTrajectory>& T_camera_body,
                                     const KinematicsConfig& config);

/// The free-motion test (JointFitConfig::test_free_motion) applied afterwards to the joints of
/// kin.model, for a caller that estimated with the test off: each joint whose fit has a
/// free_motion_probability gets it folded in (kinematics::apply_free_motion), and its model
/// joint is rebuilt from the fit. T_camera_body as given to estimate_kinematics. Returns the
/// number of joints that became disconnected. Call it once per result.
int apply_free_motion(KinematicsResult& kin, const std::vector<RigidTrajectory>& T_camera_body);

/// The revolute joints of kin.model whose hinge spread exceeds config.max_hinge_axis_std or
/// max_hinge_origin_std typed disconnected: their revolute probability goes to
/// "disconnected", their axis, values and spread are cleared (as by the free-motion test), and
/// the model joint is rebuilt from the fit. Joints without a spread (hinge_resamples = 0) are
/// left as they are. Returns the number of joints retyped. T_camera_body as given to
/// estimate_kinematics.
int apply_hinge_spread_limit(KinematicsResult& kin,
                             const std::vector<RigidTrajectory>& T_camera_body,
                             const KinematicsConfig& config);

}  // namespace articulate::kinematics
