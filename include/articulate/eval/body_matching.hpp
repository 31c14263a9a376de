#pragma once
// Matching of estimated to true bodies, robust to extra, missing and merged bodies: an optimal
// one-to-one assignment (assignment.hpp) on a similarity, with a gate below which a pair is not
// matched. The static body 0 is always matched to the static body 0. What stays unmatched is
// listed and counts against the score (its joints count as wrong type).
#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "articulate/core/kinematic_model.hpp"

namespace articulate::eval {

struct BodyMatchConfig {
    /// Trajectory matching: pairs whose motion differs by more than this are not matched. A
    /// body and the static background differ by its whole motion, so this must stay below the
    /// smallest motion evaluated (a few centimetres).
    double max_trajectory_error = 0.03;  ///< [m]
    /// Turns a rotation difference into a distance: the size of a typical moving part.
    double rotation_length = 0.1;  ///< [m]
    /// Overlap matching: pairs with a smaller Jaccard index (features or pixels) are not matched.
    double min_overlap = 0.1;

    bool is_valid(std::string* why = nullptr) const;
};

struct BodyMatch {
    std::string method;                    ///< "trajectory" or "overlap"
    std::map<int, int> true_to_estimated;  ///< true body id -> estimated body id
    std::map<int, double> score;           ///< per matched true id: error [m] or Jaccard index
    std::vector<int> unmatched_true;       ///< true body ids without an estimate
    std::vector<int> unmatched_estimated;  ///< estimated body ids matched to nothing
};

/// Matches by the motion of each body relative to the static body 0, expressed in the camera
/// frame of frame 0: D(t) = T_c0_static(0) T_static(t)^-1 T_c_body(t) T_c_body(0)^-1, which does
/// not depend on where a body's frame is put. The cost of a pair is the RMS over frames of the
/// displacement difference at the true body's centroid plus rotation_length times the rotation
/// difference. `centroids` (true id -> point in the camera at frame 0) defaults to each true
/// body's frame-0 origin.
BodyMatch match_bodies_by_trajectory(const KinematicModel& estimate, const KinematicModel& truth,
                                     const BodyMatchConfig& config,
                                     const std::map<int, Eigen::Vector3d>& centroids = {});

/// Matches by overlap: overlap[(true id, estimated id)] items (features or pixels) shared,
/// true_sizes / estimated_sizes the items per body; similarity = Jaccard index.
BodyMatch match_bodies_by_overlap(const std::map<std::pair<int, int>, int64_t>& overlap,
                                  const std::map<int, int64_t>& true_sizes,
                                  const std::map<int, int64_t>& estimated_sizes,
                                  const std::vector<int>& true_ids,
                                  const std::vector<int>& estimated_ids,
                                  const BodyMatchConfig& config);

/// RMS displacement error [m] of `estimate`'s body motion against `truth`'s (see above); NaN
/// when no frame is valid in both. Exposed for tests and diagnostics.
double trajectory_error(const KinematicModel& estimate, int estimated_id,
                        const KinematicModel& truth, int true_id, const Eigen::Vector3d& centroid,
                        double rotation_length);

}  // namespace articulate::eval
