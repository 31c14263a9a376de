#pragma once
// SE(3) helpers on Eigen. Poses are Eigen::Isometry3d named by their frames, e.g.
// T_camera_body maps points from the body frame into the camera frame.
#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace articulate {

using Pose = Eigen::Isometry3d;
using Vector6d = Eigen::Matrix<double, 6, 1>;  ///< twist [v; w]: translation part first

/// Skew-symmetric matrix of w, so that hat(w) * x == w.cross(x).
Eigen::Matrix3d hat(const Eigen::Vector3d& w);

/// SO(3) exponential (Rodrigues) and logarithm; log returns the rotation vector, |w| in [0, pi].
Eigen::Matrix3d so3_exp(const Eigen::Vector3d& w);
Eigen::Vector3d so3_log(const Eigen::Matrix3d& R);

/// SE(3) exponential and logarithm of a twist xi = [v; w] (Barfoot, State Estimation, eq. 7.85).
Pose se3_exp(const Vector6d& xi);
Vector6d se3_log(const Pose& T);

/// T_a_c = T_a_b * T_b_c, and the inverse of a rigid transform (R^T, -R^T t).
Pose compose(const Pose& T_a_b, const Pose& T_b_c);
Pose inverse(const Pose& T_a_b);

/// Geodesic interpolation: s = 0 gives T0, s = 1 gives T1.
Pose interpolate(const Pose& T0, const Pose& T1, double s);

/// Rotation angle [rad] of R, in [0, pi].
double rotation_angle(const Eigen::Matrix3d& R);
/// Distances between two poses: translation [m] and rotation angle [rad].
double translation_distance(const Pose& a, const Pose& b);
double rotation_distance(const Pose& a, const Pose& b);

/// Row-major 4x4 as 16 numbers (the model.json and ground_truth.json convention).
std::array<double, 16> to_row_major(const Pose& T);
/// Throws std::invalid_argument when the rotation part is not a rotation (tolerance 1e-4).
Pose from_row_major(const std::array<double, 16>& m);

}  // namespace articulate
