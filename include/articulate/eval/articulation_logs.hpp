#pragma once
// Real-data evaluation of the joint estimator on articulation logs (trajectories of a point on
// a drawer or door against its static base, TUM `articulation` stack): joint type accuracy, and
// per mechanism the spread of the axis direction and radius across repeated trials, which
// should agree because the trials open the same mechanism.
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "articulate/core/kinematic_model.hpp"
#include "articulate/core/progress.hpp"
#include "articulate/eval/type_confusion.hpp"
#include "articulate/kinematics/joint_fit.hpp"

namespace articulate::eval {

struct LogCase {
    std::filesystem::path file;  ///< absolute
    std::string name;            ///< as in labels.csv
    JointType truth = JointType::Rigid;
    std::string mechanism;
};

/// labels.csv: header "file,joint_type,mechanism", paths relative to the csv's folder.
/// Throws InputError naming the file and line.
std::vector<LogCase> read_log_labels(const std::filesystem::path& labels_csv);

struct LogResult {
    LogCase log;
    bool ok = false;
    std::string message;
    JointType estimate = JointType::Disconnected;
    Eigen::Vector3d axis = Eigen::Vector3d::Zero();
    double radius = 0.0;  ///< [m] revolute
    double confidence = 0.0;
    int frames = 0;
    double seconds = 0.0;  ///< fit_joint wall time
};

struct MechanismSummary {
    std::string mechanism;
    JointType truth = JointType::Rigid;
    int trials = 0;
    int correct = 0;
    /// Over the trials typed correctly: RMS angle [deg] between each axis and their mean axis
    /// (signs aligned first), and the mean and standard deviation of the radius [m] (revolute).
    double axis_spread_deg = 0.0;
    double radius_mean = 0.0, radius_std = 0.0;
};

struct LogsEvaluation {
    std::vector<LogResult> results;
    std::vector<MechanismSummary> mechanisms;
    TypeConfusion confusion;
    int failures = 0;  ///< logs that could not be read or fitted (ok = false)
};

/// Fits every log listed in folder/labels.csv. A 7-column log gives full poses (fit_joint with
/// T_parent_child); a 3-column one a single point trajectory.
LogsEvaluation evaluate_articulation_logs(const std::filesystem::path& folder,
                                          const kinematics::JointFitConfig& config,
                                          const ProgressCallback& progress = {});

/// RMS angle [deg] of unit axes to their mean, after aligning signs to the first one.
double axis_spread_deg(const std::vector<Eigen::Vector3d>& axes);

}  // namespace articulate::eval
