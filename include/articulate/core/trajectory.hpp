#pragma once
// A rigid body's pose over a sequence: T_camera_body per frame, with the frames where the
// pose could not be estimated marked invalid (their pose is left at identity and must not be used).
#include <vector>

#include "articulate/core/se3.hpp"

namespace articulate {

struct RigidTrajectory {
    std::vector<Pose, Eigen::aligned_allocator<Pose>> T_camera_body;
    std::vector<bool> valid;

    int num_frames() const { return static_cast<int>(T_camera_body.size()); }
    void push_back(const Pose& T, bool is_valid = true) {
        T_camera_body.push_back(T);
        valid.push_back(is_valid);
    }
    /// Pose of the body at frame t relative to its pose at frame 0: T_body0_body_t.
    Pose motion_from_first(int t) const { return inverse(T_camera_body[0]) * T_camera_body[t]; }
};

}  // namespace articulate
