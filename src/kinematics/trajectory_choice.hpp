#pragma once
// Private to the kinematics stage: which of the child's feature trajectories fit_joint uses.
// Only up to max_trajectories of them are fitted; the others enter only through their number of
// valid frames (the choice) and their first valid position (the child's centroid). A caller that
// computes trajectories on demand (estimate_kinematics maps every child feature into the parent's
// frame) can therefore choose first and compute only the chosen ones in full.
#include <Eigen/Core>
#include <vector>

#include "articulate/core/trajectory.hpp"
#include "articulate/kinematics/joint_fit.hpp"
#include "joint_hypotheses.hpp"

namespace articulate::kinematics::detail {

struct TrajectoryChoice {
    std::vector<size_t> indices;                         ///< into the input, increasing
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  ///< mean first position of the usable
};

/// valid_frames[i]: finite frames of trajectory i; first_valid[i]: its first finite position
/// (read only when valid_frames[i] >= min_observations).
TrajectoryChoice choose_trajectories(const std::vector<int>& valid_frames,
                                     const std::vector<Eigen::Vector3d>& first_valid,
                                     const JointFitConfig& config);

/// fit_joint with the poses, on the chosen trajectories only: chosen[k] is trajectory
/// choice.indices[k] in full (`frames` entries). Same result as fit_joint on all of them,
/// before fit_joint's revolute refinement. `keep`: the keyframe data of the fit, for
/// refine_joint_chosen (it points into `chosen`, which must outlive it).
JointFitResult fit_joint_chosen(const std::vector<std::vector<Eigen::Vector3d>>& chosen,
                                const TrajectoryChoice& choice, int frames,
                                const RigidTrajectory& T_parent_child, const JointFitConfig& config,
                                Data* keep = nullptr);

/// Whether the revolute refinement takes other trajectories than a fit that chose `fitted` of
/// them (JointFitConfig::max_hinge_trajectories against max_trajectories).
bool hinge_takes_others(size_t fitted, const JointFitConfig& config);

/// The keyframe data fit_joint_chosen fits, without the fit (it points into `chosen`): of the
/// revolute refinement's trajectories when they are others than the fit's.
Data chosen_data(const std::vector<std::vector<Eigen::Vector3d>>& chosen,
                 const TrajectoryChoice& choice, int frames, const JointFitConfig& config);

/// The revolute axis of a fit_joint_chosen result refined from the same trajectories under the
/// hinge constraint (what fit_joint does after its fit); other types are left as they are.
/// Separate, so that estimate_kinematics refines only the joints of its tree. static_parent:
/// the parent is the static body, and the refined hinge is tested against free motion
/// (JointFitConfig::test_free_motion).
void refine_joint_chosen(const Data& data, const RigidTrajectory& T_parent_child,
                         const JointFitConfig& config, JointFitResult& result,
                         bool static_parent = true);

}  // namespace articulate::kinematics::detail
