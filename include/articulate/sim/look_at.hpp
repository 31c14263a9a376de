#pragma once
#include "articulate/core/se3.hpp"

namespace articulate::sim {

/// T_world_camera of a camera at `eye` looking at `target` (optical frame: x right, y down,
/// z forward), with `up` pointing up in the image.
Pose look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
             const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ());

}  // namespace articulate::sim
