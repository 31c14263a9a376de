#pragma once
// The Katz, Kazemi, Bagnell, Stentz (ICRA 2013) pipeline: RGB-D frames -> KLT or SIFT-keyframe
// feature tracks lifted to 3-D (Sec. IV-A) -> greedy rigid-body clustering (Sec. IV-B) ->
// per-body poses (Sec. IV-C) -> joints between body pairs and the kinematic tree (Sec. IV-D/E).
#include <string>
#include <vector>

#include "articulate/core/feature_tracks.hpp"
#include "articulate/core/kinematic_model.hpp"
#include "articulate/core/progress.hpp"
#include "articulate/io/frame_source.hpp"
#include "articulate/kinematics/joint_support.hpp"
#include "articulate/kinematics/kinematic_structure.hpp"
#include "articulate/motion/body_poses.hpp"
#include "articulate/segmentation/greedy_rigid.hpp"
#include "articulate/tracking/feature_tracker.hpp"
#include "articulate/tracking/klt_tracker.hpp"
#include "articulate/tracking/sift_keyframes.hpp"

namespace articulate::pipeline {

struct Katz2013Config {
    enum class Tracker { Klt, Sift };
    Tracker tracker = Tracker::Klt;
    tracking::KltConfig klt;
    tracking::SiftKeyframeConfig sift;
    segmentation::GreedyConfig segmentation;
    motion::BodyPosesConfig motion;
    /// As kinematics::KinematicsConfig, with the bootstrap of each hinge's axis on
    /// (JointFitConfig::hinge_resamples = 32, about 12 ms per hinge and joint pass: BENCHMARK.md).
    kinematics::KinematicsConfig kinematics = [] {
        kinematics::KinematicsConfig k;
        k.joint.hinge_resamples = 32;
        return k;
    }();
    int max_frames = 0;  ///< 0: the whole sequence
    /// Bodies whose pairwise joint is rigid are one body split by noise: merge them and
    /// re-estimate (Katz, Brock 2010 merge bodies connected by rigid joints). At most this many
    /// rounds; 0 keeps the clusters as they are.
    int max_rigid_merge_rounds = 3;
    /// A moving body of which at least this share of features a larger moving body's poses
    /// explain (motion::share_explained_by, each feature in 80 % of its frames) is a piece of
    /// it, split off by the clustering, and is merged into it in the same rounds (0: off). On
    /// the simulated doors the door's pieces measured 0.69-1.00, separate parts (a laptop's lid
    /// and base, drawers, a cabinet's drawer and door) at most 0.31.
    double min_piece_explained_share = 0.6;
    /// [rad] ... unless its own joint to that body is revolute and turns by more than this
    /// over the sequence, and the body's poses explain less than 90 % of its features: a
    /// piece moves with its body, a wheel turns on it. A truck's wheel
    /// with features near its hub (their paths within 2 cm of the truck's motion over their
    /// few frames) was merged into the truck at 0.63-6.8 rad of turning; the revolute pieces
    /// of the simulated suite (of drawers, a clutter box, a wheel; of doors tracked with a
    /// 21 px window) turned 0.06-0.33 rad against the body they were merged into
    /// (BENCHMARK.md, "Wheels are not pieces of the truck").
    double max_piece_rotation = 0.5;
    /// Rounds of motion::assign_features (features their body's poses do not explain left
    /// out, still ones given back to the background) and estimating the poses again.
    int max_outlier_passes = 3;
    /// Features the fitted revolute and prismatic joints do not explain
    /// (kinematics::joint_support), left out before poses and joints are estimated again; at
    /// most this many passes (0: none). Each pass sharpens the joint the next one checks
    /// against, so a few near-hinge features that tilted a small door's poses go one pass at
    /// a time.
    kinematics::JointSupportConfig joint_check;
    int max_joint_check_passes = 3;
    // kinematics.joint.test_free_motion: the free-motion test runs once, after the joint
    // check's last pass, and only when the check is on (features that slid along a door's edge,
    // which the check leaves out, make a hinge look like free motion).

    bool is_valid(std::string* why = nullptr) const;
};

struct StageTiming {
    std::string stage;
    double seconds = 0.0;
};

struct PipelineResult {
    /// False when no moving body was found or every joint is rigid; `message` says why. The
    /// model then holds the static body alone (with its trajectory when it could be estimated).
    bool articulation_observed = false;
    std::string message;
    KinematicModel model;
    FeatureTracks tracks;
    std::vector<int> labels;  ///< per track: 0 static, 1.. bodies, -1 dropped
    std::vector<StageTiming> timings;
    std::vector<double> timestamps;  ///< [s] per frame
    tracking::TrackingStats tracking;
    segmentation::SegmentationResult segmentation;
    std::vector<std::string> warnings;  ///< from the pose and joint stages
    int num_rigid_merges = 0;           ///< bodies merged into another through a rigid joint
    /// Features unlabelled (-1) because their body's poses did not explain them
    /// (motion::BodyPosesConfig::min_feature_inlier_share).
    int num_pose_outliers = 0;
    /// Features of moving bodies moved to the static body, which explains them as well.
    int num_moved_to_static = 0;
    /// Moving bodies dropped (their features unlabelled) because those passes left them with
    /// fewer than segmentation::GreedyConfig::min_cluster_size features.
    int num_small_bodies_dropped = 0;
    /// Features unlabelled (-1) because their body's joint did not explain them
    /// (Katz2013Config::joint_check).
    int num_joint_outliers = 0;
    /// Passes of that check undone: the tree changed, or the new joints explained the
    /// remaining features no better.
    int num_joint_checks_undone = 0;
    /// Revolute joints to the static body typed disconnected by the free-motion test
    /// (kinematics::JointFitConfig::test_free_motion).
    int num_free_motion = 0;
    /// Of those, the bodies hung from another parent afterwards: the tree chosen again without
    /// their free joints gave them a connected joint to a moving body.
    int num_rehung = 0;
    /// Hinges of the final tree typed disconnected for their spread
    /// (kinematics::apply_hinge_spread_limit).
    int num_undetermined_hinges = 0;
};

/// Runs the pipeline over the frames of `source` (from its current position). Throws
/// std::invalid_argument for an invalid config and InputError for a source without depth
/// (the method needs 3-D points); an empty or motionless sequence is a valid result.
PipelineResult run_katz2013(io::FrameSource& source, const Katz2013Config& config,
                            ProgressCallback progress = {});

/// Unlabels (-1) the features of every moving body (label >= 1) left with fewer than
/// `min_features` of them and renumbers the rest 1..B'-1 in their order; body 0 stays. Returns
/// how many bodies went and updates `num_bodies`. The pipeline applies it after the outlier
/// passes of motion::assign_features with the clustering's min_cluster_size: a remnant below
/// the size the clustering trusts is no body, and two features leave its pose undetermined.
int drop_small_bodies(int min_features, int& num_bodies, std::vector<int>& labels);

/// "klt" / "sift"
std::string to_string(Katz2013Config::Tracker tracker);

}  // namespace articulate::pipeline
