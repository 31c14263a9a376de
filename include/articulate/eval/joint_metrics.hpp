#pragma once
// Joint metrics of docs/eval.md ("Evaluation definitions" of the design): axis angle error,
// revolute axis position error and joint value RMSE relative to the first frame.
#include <Eigen/Core>
#include <vector>

#include "articulate/core/kinematic_model.hpp"

namespace articulate::eval {

/// acos(|a . b|) [deg]: the sign of an axis is a convention, so opposite axes agree.
/// Inputs need not be unit length; NaN when either is zero.
double axis_angle_error_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

/// Distance [m] between the estimated and the true axis line, measured at the point of the
/// true line nearest `centroid` (the moving body's centroid): the distance from that point to
/// the estimated line.
double axis_position_error(const Eigen::Vector3d& estimated_origin,
                           const Eigen::Vector3d& estimated_axis,
                           const Eigen::Vector3d& true_origin, const Eigen::Vector3d& true_axis,
                           const Eigen::Vector3d& centroid);

struct ValueError {
    double rmse = 0.0;  ///< [deg] revolute, [mm] prismatic; NaN when no frame could be compared
    int frames = 0;     ///< frames compared (finite in both, within both lengths)
    /// The frame both are taken relative to: the first with both values (0 unless the estimate
    /// starts later, as for a body first seen late); -1 when none.
    int first_frame = -1;
    bool sign_flipped = false;  ///< the estimated values were negated (opposite axis)
};

/// RMSE of the joint value relative to the first frame (the first in which both the estimate
/// and the truth have a value; frames where either has none are not compared), after negating
/// the estimate when its axis points against the true one (a rotation by q about a is one by
/// -q about -a). `type` sets the unit: revolute values [rad] are reported in degrees,
/// prismatic [m] in millimetres.
ValueError joint_value_error(const std::vector<double>& estimated,
                             const Eigen::Vector3d& estimated_axis,
                             const std::vector<double>& truth, const Eigen::Vector3d& true_axis,
                             JointType type);

}  // namespace articulate::eval
