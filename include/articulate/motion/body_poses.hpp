#pragma once
// Each rigid body's pose in every frame from its tracked 3-D features (Katz et al., ICRA 2013,
// Sec. IV-C): the body's model points are its features at the reference frame, and every later
// frame is a RANSAC least-squares rigid fit of the model points onto the observed points.
#include <limits>
#include <string>
#include <vector>

#include "articulate/core/feature_tracks.hpp"
#include "articulate/core/trajectory.hpp"
#include "articulate/motion/rigid_fit.hpp"

namespace articulate::motion {

struct BodyPosesConfig {
    RigidFitConfig fit;
    int min_points = 3;  ///< features with a 3-D point needed to estimate a pose in a frame
    /// The body frame is set at the first frame with this many features with a 3-D point (or,
    /// if none has, the first with the most); the frames before it are fitted backwards. Three
    /// points a few centimetres apart fix a rotation only to about 10 deg under Kinect noise.
    int min_reference_points = 6;
    /// When the poses from that reference cover fewer than half the frames where the body has
    /// min_points features (its first few points lay so close together that the fits after
    /// them fell outside the continuity gate), its frame with the most features is tried as the
    /// reference as well, and the trajectory with more poses kept (a warning says so).
    bool retry_best_reference = true;
    /// Rounds of re-estimating the model points from all their observations and every pose
    /// from those (0 = the single forward pass of Katz 2013). Each round costs one more pass
    /// of rigid fits; it helps where tracks hand over to later ones (a door turning edge-on).
    int refine_rounds = 0;
    /// Motion continuity gate: a pose more than continuity_angle + continuity_angle_per_frame *
    /// gap [rad], or continuity_translation + continuity_translation_per_frame * gap [m], from
    /// the constant-velocity prediction (velocity between the last valid frame and one at least
    /// 5 frames before it; gap: frames since the last valid one) is refit on the features within
    /// continuity_translation of the prediction, and dropped if that fit is off as well. Until
    /// that velocity exists the prediction is the last pose and the bounds are twice as wide:
    /// with its own width the gate stopped every body turning faster than its angle per frame
    /// (a wheel). 0 = no gate (Katz 2013).
    double continuity_angle = 0.09;                  ///< [rad] about 5 deg
    double continuity_angle_per_frame = 0.026;       ///< [rad] about 1.5 deg
    double continuity_translation = 0.03;            ///< [m]
    double continuity_translation_per_frame = 0.01;  ///< [m]

    /// assign_features: a feature of which no point fixed in its body stays within
    /// fit.inlier_threshold of where it was seen in this share of the frames is not on that
    /// body (a feature that slid along an edge or followed a shadow, a feature of the frame
    /// next to a hinge clustered with the door). Katz 2013 Sec. IV-C fits the poses with RANSAC
    /// against such features; the joints must not use them either. 0.8 is the fitness Katz
    /// 2013 asks of a joint model; on 18 simulated sequences the pipeline typed 17 of 33 joints
    /// right with it, 15 with 0.5 and 14 without the check (BENCHMARK.md). 0 = keep every
    /// feature.
    double min_feature_inlier_share = 0.8;
    /// assign_features leaves features with fewer frames than this as they are.
    int min_feature_frames = 5;
    /// [m] fit.inlier_threshold (2 cm, set by the Kinect's depth steps at 2 m) holds for a body
    /// up to this depth; for one farther away (the median depth of its features where first
    /// seen) it is scaled by depth_noise_scale, the depth noise growing as z^2, in the body's
    /// pose fits, in assign_features' check against the body's own poses and in
    /// share_explained_by (as the joint fit's noise, kinematics::KinematicsConfig::
    /// noise_reference_depth); assign_features' test of whether the static body explains a
    /// moving body's feature as well keeps the fixed threshold. With the scaled threshold the
    /// PartNet suite's adjusted Rand index went 0.47 -> 0.60 (BENCHMARK.md). 0: fixed.
    double noise_reference_depth = kNoiseReferenceDepth;
    bool is_valid(std::string* why = nullptr) const;
};

struct BodyPosesResult {
    /// Index = body label. T_camera_body[b][0] puts the body frame at the centroid of its
    /// features at frame 0 with axes aligned with the camera; frames without enough features
    /// are marked invalid.
    std::vector<RigidTrajectory> T_camera_body;
    std::vector<int> num_features;      ///< per body: features with this label
    std::vector<int> num_valid_frames;  ///< per body
    std::vector<std::string> warnings;
};

/// labels[f] = body of feature f (0 = static, -1 = unassigned and ignored); bodies 0..num_bodies-1.
/// A feature first seen after frame 0 joins its body's model points at the first frame where the
/// body's pose is known, so tracks that start late still contribute. When a body has fewer than
/// min_reference_points at frame 0, its first frame with that many is the reference and the
/// frames before it are fitted backwards from it (a warning says so).
struct FeatureAssignment {
    std::vector<int> labels;  ///< per feature, as the input with the changes below
    int num_to_static = 0;    ///< moved to the static body 0, which explains them as well
    int num_dropped = 0;      ///< set to -1: their body does not explain them
};

/// Checks every labelled feature against the poses of its body (BodyPosesConfig::
/// min_feature_inlier_share): a feature of a moving body that the static body 0 explains at
/// least as well goes to body 0, one that its own body does not explain to -1.
FeatureAssignment assign_features(const FeatureTracks& tracks, const std::vector<int>& labels,
                                  const std::vector<RigidTrajectory>& T_camera_body,
                                  const BodyPosesConfig& config);

/// One point fixed in a moving frame that explains a feature: G[t] maps camera points of frame t
/// into that frame (a body's T_body_camera, or a joint's motion undone). The point is the
/// per-coordinate median of G[t] * p_f(t) over at most 31 of `frames`, evenly spread (the share
/// and the medians need no more); `share` is the part of those within `threshold` [m] of it and,
/// with `with_median_error`, `median_error` [m] their median distance from it (one more
/// selection; NaN without). share -1 when `frames` is empty.
struct FixedPointFit {
    double share = -1.0;
    double median_error = std::numeric_limits<double>::quiet_NaN();
};
FixedPointFit fit_fixed_point(const FeatureTracks& tracks, int f, const std::vector<int>& frames,
                              const std::vector<Pose, Eigen::aligned_allocator<Pose>>& G,
                              double threshold, bool with_median_error = false);

/// The share of body b's features that the poses T_camera_other of another body explain: the
/// test of assign_features (a point fixed in the body explains a feature within the fit's
/// inlier threshold in at least `min_share` of its frames, at most 31 of them) against those
/// poses. Features with fewer than config.min_feature_frames frames where T_camera_other is
/// valid are not counted; -1 when none is left. A body that is a piece of another (a door split
/// where its features slid edge-on) has most of its features explained by the other's poses.
double share_explained_by(const FeatureTracks& tracks, const std::vector<int>& labels, int b,
                          const RigidTrajectory& T_camera_other, const BodyPosesConfig& config,
                          double min_share);

BodyPosesResult estimate_body_poses(const FeatureTracks& tracks, const std::vector<int>& labels,
                                    int num_bodies, const BodyPosesConfig& config);

}  // namespace articulate::motion
