#include "articulate/sim/look_at.hpp"

namespace articulate::sim {

Pose look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
    const Eigen::Vector3d forward = (target - eye).normalized();
    Eigen::Vector3d right = forward.cross(up);
    if (right.norm() < 1e-9) right = forward.cross(Eigen::Vector3d::UnitY());
    right.normalize();
    Pose T = Pose::Identity();
    T.linear().col(0) = right;
    T.linear().col(1) = forward.cross(right);  // image down
    T.linear().col(2) = forward;
    T.translation() = eye;
    return T;
}

}  // namespace articulate::sim
