#pragma once
// The supporting table as the dominant plane of the cloud, found by RANSAC (Bersch et al.
// 2012, Sec. IV-A: the objects are the points above the table plane).
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "articulate/interaction/organized_cloud.hpp"

namespace articulate::interaction {

struct TablePlaneConfig {
    /// Inlier distance [m]: the Kinect's depth noise at 1-1.5 m is about 3-5 mm, and table
    /// tops are flat to a few millimetres.
    double distance_threshold = 0.01;
    int max_iterations = 300;
    int stride = 2;         ///< use every stride-th pixel in u and v: the plane needs few points
    int min_inliers = 500;  ///< fewer inliers (on the strided grid) means no table was found

    bool is_valid(std::string* why = nullptr) const;
};

struct TablePlane {
    bool ok = false;
    std::string message;
    /// n . p + d = 0 on the table; unit normal pointing to the camera's side (d > 0), so
    /// n . p + d is the height above the table [m].
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
    double d = 0.0;  ///< [m]
    int num_inliers = 0;

    double height(const Eigen::Vector3d& p) const { return normal.dot(p) + d; }
};

TablePlane fit_table_plane(const OrganizedCloud& cloud, const TablePlaneConfig& config);

}  // namespace articulate::interaction
