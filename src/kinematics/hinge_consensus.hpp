#pragma once
// Private to the kinematics stage: which of a child's relative poses agree with one hinge.
// The screw axis least squares (screw_axis_point) averages every frame; once a door is seen
// edge-on its features are lost or slide onto the frame, and a run of frames can then carry one
// wrong pose after another (a third of a sequence in the simulated door). Such a run agrees with
// itself, so trimming residuals in rounds from the all-frames fit can keep it; a consensus over
// the frames (RANSAC, Fischler and Bolles 1981) with each frame's own screw axis as a hypothesis
// finds the majority motion first.
#include <Eigen/Core>
#include <vector>

namespace articulate::kinematics::detail {

/// Relative motions M_t = (R_t, t_t) of a child in its parent's frame, w_t = so3_log(R_t) their
/// rotation vectors. Each frame turned by at least min_angle [rad] proposes the axis of its own
/// screw motion (direction: its rotation vector; point: nearest `near`); a frame agrees with it
/// when the axis point moves by at most gate [m] under it, |(I - R_t) p - t_t| <= gate, and, if it
/// turned by more than 0.05 rad, its rotation axis lies within 10 deg of the direction. Returns the
/// frames that agree with the best hypothesis (most frames; ties: smallest truncated squared
/// residuals), every frame when no frame turned by min_angle. Deterministic: the hypotheses are the
/// frames themselves, at most max_hypotheses of them evenly spaced.
std::vector<bool> hinge_consensus(const std::vector<Eigen::Matrix3d>& R,
                                  const std::vector<Eigen::Vector3d>& t,
                                  const std::vector<Eigen::Vector3d>& w,
                                  const Eigen::Vector3d& near, double gate, double min_angle,
                                  int max_hypotheses = 40);

}  // namespace articulate::kinematics::detail
