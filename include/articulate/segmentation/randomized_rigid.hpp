#pragma once
// Randomized clustering of 2-D feature trajectories into rigidly moving groups (Bersch et al.
// 2012, "Segmentation of Cluttered Scenes through Interactive Perception", Sec. IV-B and
// Algorithm 1). A motion hypothesis is the sequence of 2-D similarity transforms (rotation,
// translation, scale) between consecutive frames that one sampled feature pair undergoes;
// every trajectory is scored by its summed residual under each hypothesis and assigned to its
// best one. The whole sampling is restarted M times and the best hypothesis set is kept.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "articulate/core/feature_tracks.hpp"

namespace articulate::segmentation {

struct RandomizedRigidConfig {
    int restarts = 10;               ///< M: independent hypothesis sets, the best one is kept
    int max_hypotheses = 12;         ///< most motion hypotheses (clusters) per set
    int samples_per_hypothesis = 6;  ///< feature pairs drawn for each new hypothesis; best kept
    /// Std. dev. of the Gaussian on image distance [px] from which the second feature of a pair
    /// is drawn: features close together most likely lie on the same object (Sec. IV-B).
    double pair_sigma = 40.0;
    double min_pair_distance = 4.0;  ///< [px] closer pairs give an ill-conditioned scale/rotation
    /// A trajectory is explained by a hypothesis when its mean residual per frame step is below
    /// this [px]: a few times the tracker's sub-pixel noise.
    double inlier_residual = 1.0;
    int min_cluster_size = 5;  ///< hypotheses explaining fewer new trajectories are dropped
    uint64_t seed = 1;

    bool is_valid(std::string* why = nullptr) const;
};

struct RandomizedRigidResult {
    bool ok = false;
    std::string message;
    /// Per trajectory: the cluster index 0..num_clusters-1 (by decreasing size), or -1 when
    /// excluded (FeatureTracks overload: not seen in every frame).
    std::vector<int> labels;
    int num_clusters = 0;
    /// Normalised score of the chosen set: share of trajectories explained (mean residual per
    /// step below inlier_residual) by their assigned hypothesis, in [0, 1].
    double score = 0.0;
    double mean_residual = 0.0;  ///< [px] per step, over all assigned trajectories
    int num_unexplained = 0;     ///< assigned, but with a residual above inlier_residual
};

/// trajectories[i][t]: pixel of trajectory i at frame t; all of the same length >= 2.
RandomizedRigidResult segment_randomized_rigid(
    const std::vector<std::vector<Eigen::Vector2f>>& trajectories,
    const RandomizedRigidConfig& config);

/// Uses the features seen in every frame; the others get label -1.
RandomizedRigidResult segment_randomized_rigid(const FeatureTracks& tracks,
                                               const RandomizedRigidConfig& config);

}  // namespace articulate::segmentation
