#pragma once
// Katz 2013, Sec. IV-B: greedy clustering of 3-D feature tracks into rigid bodies. Features
// that stay still form the background cluster; then each new cluster takes every feature
// whose distance to *every* member varies by less than epsilon_motion over the frames in
// which both are seen. Clusters too small to trust are dropped.
#include <string>
#include <vector>

#include "articulate/core/feature_tracks.hpp"

namespace articulate::segmentation {

struct GreedyConfig {
    /// [m] the one parameter of Katz 2013: a pair is rigid while its distance varies less than
    /// this. 2 cm is above the Kinect's depth quantization at 1-2 m (about 0.3-1.2 cm at 1/8 px
    /// disparity, f = 575 px, b = 7.5 cm) for both points of a pair.
    double epsilon_motion = 0.02;
    /// Depth-dependent threshold (0 = Katz's fixed epsilon_motion). The Kinect's depth step
    /// grows as z^2, so a pair's threshold is epsilon_motion * (z / epsilon_reference_depth)^2,
    /// z the mean depth of the farther of its two features, and never below epsilon_min:
    /// near bodies separate after less relative motion, far ones are not split by noise.
    /// With 2.4 m (2 cm there, 0.8 cm at 1.5 m) two bodies at 1.5 m separate after 1 cm
    /// instead of 2.2 cm (docs/eval.md, separation study: the paper's Fig. 3 figure).
    double epsilon_reference_depth = 2.4;  ///< [m]
    double epsilon_min = 0.008;            ///< [m]
    /// Smaller clusters are dropped (label -1). 8 against the 5 before: with the 1 % share
    /// below, the simulated suite's spurious bodies of 5-7 features (the pusher's side of a
    /// cluttered table, table features dragged along a pushed laptop) go, and no matched body.
    int min_cluster_size = 8;
    /// ... and so are clusters with fewer than this share of the usable features: with
    /// Kinect noise, groups of badly tracked features (slipping at depth edges) form small
    /// clusters that are not bodies. The share is of the whole scene, so it also drops a small
    /// part in a richly textured one. 1 % (and at least 8 features) against the 2 % before,
    /// since the motion boost (tracking::KltConfig::motion_boost) gives moving parts their
    /// features: over the simulated suite a truck wheel of 11-15 features in 6 more joints,
    /// the cabinet's second drawer (16) typed in 6 more cases, joint types 112 -> 124 of 237, and
    /// one spurious body fewer; under 2 % a body carries no other one
    /// (kinematics::KinematicsConfig::min_parent_share). Without the boost 1 % gave 25 more
    /// spurious bodies than 2 % (BENCHMARK.md).
    double min_cluster_fraction = 0.01;
    /// A pair seen together in fewer frames says nothing about rigidity: it neither joins nor
    /// separates two features.
    int min_covisible_frames = 5;
    int min_feature_frames = 5;      ///< features with 3-D points in fewer frames are dropped
    /// Background = features that stay within epsilon_motion of their first position (a
    /// static camera). When fewer than min_cluster_size do, or when false, the camera is taken
    /// to move and the largest cluster becomes the background.
    bool static_camera = true;
    /// [frames] each 3-D point is replaced by the local line fit through its points within
    /// +-this many frames before the ranges are taken (smooth_frame_points). Kinect depth noise
    /// is independent per frame and grows as z^2 (about 7 mm per point at 2.2 m with 1/8 px
    /// quantization and 0.05 px disparity noise), so the range of a raw pair distance over a
    /// sequence exceeds 2 cm at 2 m; fitting 9 frames cuts the noise about threefold while a
    /// hand-driven motion (smooth against 30 Hz) is unchanged.
    int smoothing_half_window = 4;
    /// Katz 2013 has a feature join a cluster only if it agrees with every member; with real
    /// depth noise one unlucky pair then splits a body. A feature may disagree with at most this
    /// share of the members it was seen with (0 = the paper's condition).
    double max_violation_fraction = 0.1;
    /// After the greedy pass, a cluster joins a larger one when the median distance range
    /// over their cross pairs is below epsilon_motion: features whose tracks slipped for part
    /// of the sequence split off as small groups that still move with their body as a whole.
    /// Not when a cluster of the greedy pass in the one (of min_cluster_size features or more)
    /// moves apart from such a cluster in the other (median cross range at epsilon or more):
    /// two bodies seen moving apart stay two, though a group seen only while they moved as one
    /// is rigid with both.
    bool merge_clusters = true;

    bool is_valid(std::string* why = nullptr) const;
};

struct SegmentationResult {
    bool ok = false;              ///< false: too few usable features for any cluster
    std::vector<int> labels;      ///< per feature: 0 static, 1.. moving bodies, -1 dropped
    int num_bodies = 0;           ///< bodies including the static one (labels 0..num_bodies-1)
    int num_dropped = 0;          ///< features labelled -1 (too few frames or small clusters)
    int num_dropped_few_frames = 0;
    int num_dropped_small_clusters = 0;  ///< features in dropped clusters
    int num_clusters_dropped = 0;
    int num_clusters_merged = 0;
    bool background_from_still_features = false;  ///< else the largest cluster
    std::vector<int> body_sizes;  ///< features per label
    std::string message;
};

SegmentationResult segment_greedy(const FeatureTracks& tracks, const GreedyConfig& config);

}  // namespace articulate::segmentation
