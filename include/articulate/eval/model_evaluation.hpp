#pragma once
// Scores an estimated kinematic model against the ground truth: body matching, then per true
// joint its type, axis angle, axis position and value errors; with segmentation evidence also
// the adjusted Rand index and per-body pixel precision, recall and F0.5.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "articulate/core/kinematic_model.hpp"
#include "articulate/eval/body_matching.hpp"
#include "articulate/eval/evidence.hpp"
#include "articulate/eval/joint_metrics.hpp"
#include "articulate/eval/mask_metrics.hpp"
#include "articulate/eval/type_confusion.hpp"

namespace articulate::eval {

struct EvalConfig {
    BodyMatchConfig matching;
    bool is_valid(std::string* why = nullptr) const { return matching.is_valid(why); }
};

struct JointScore {
    int true_parent = 0, true_child = 0;
    JointType true_type = JointType::Rigid;
    int estimated_index = -1;  ///< index into estimate.joints; -1 = missing (counts as wrong)
    std::optional<JointType> estimated_type;
    bool reversed = false;  ///< the estimate connects the bodies child -> parent
    bool type_correct = false;
    double axis_angle_deg;   ///< NaN unless both are revolute or both prismatic
    double axis_position_m;  ///< NaN unless both are revolute
    /// The estimate's own spread of its axis (Joint::axis_std, origin_std) where it has one, for
    /// the error to be compared with: angle [deg], position [m].
    double axis_std_deg, axis_position_std_m;
    ValueError value;        ///< rmse NaN unless both are revolute or both prismatic
    JointScore();
};

struct BodyScore {
    int true_id = 0;
    int estimated_id = -1;          ///< -1 = unmatched
    double match_score;             ///< trajectory error [m] or Jaccard index; NaN when unmatched
    std::optional<MaskScore> mask;  ///< moving bodies, when pixel evidence exists
    BodyScore();
};

struct ModelEvaluation {
    BodyMatch match;
    std::vector<BodyScore> bodies;
    std::vector<JointScore> joints;
    std::vector<int> unmatched_estimated_joints;  ///< indices into estimate.joints
    TypeConfusion confusion;
    std::optional<double> adjusted_rand;  ///< with evidence only

    // Means over the joints where they are defined (NaN when none is).
    double mean_axis_angle_deg() const;
    double mean_axis_position_m() const;
    double mean_value_rmse_deg() const;  ///< revolute joints
    double mean_value_rmse_mm() const;   ///< prismatic joints
    double mean_f05() const;             ///< over true moving bodies with a mask score
};

ModelEvaluation evaluate_model(const KinematicModel& estimate, const KinematicModel& truth,
                               const EvalConfig& config,
                               const SegmentationEvidence* evidence = nullptr);

nlohmann::json to_json(const ModelEvaluation& evaluation);
/// A short human-readable report: bodies, joints, unmatched items, confusion table.
std::string to_text(const ModelEvaluation& evaluation);

}  // namespace articulate::eval
