#pragma once
// Trajectory logs as in the TUM `articulation` stack's demo data: one pose per line,
// "x y z" (a point's path against a static base) or "x y z qx qy qz qw" (full poses).
#include <filesystem>
#include <vector>

#include "articulate/core/se3.hpp"

namespace articulate::io {

struct TrajectoryLog {
    int columns = 3;  ///< 3 or 7
    std::vector<Eigen::Vector3d> positions;  ///< [m]
    std::vector<Pose, Eigen::aligned_allocator<Pose>> poses;  ///< 7 columns only: full poses
};

/// Throws InputError naming the file and line on a wrong column count, a non-number, a zero
/// quaternion, mixed column counts or an empty file. Blank lines and '#' comments are skipped.
TrajectoryLog read_trajectory_log(const std::filesystem::path& path);

}  // namespace articulate::io
