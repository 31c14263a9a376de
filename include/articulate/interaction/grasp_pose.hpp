#pragma once
// A grasp pose for a segmented object from its 3-D points (Bersch et al. 2012, Sec. V): the
// object's points are one Euclidean cluster of the points above the table; the grasp frame
// sits at their centroid with its axes along the principal components.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "articulate/core/se3.hpp"

namespace articulate::interaction {

struct GraspConfig {
    /// Points closer than this [m] are in the same cluster: above the Kinect's point spacing at
    /// 1.5 m (about 3 mm) and below the gap between separated objects.
    double cluster_tolerance = 0.01;
    int min_cluster_size = 30;

    bool is_valid(std::string* why = nullptr) const;
};

struct GraspPose {
    bool ok = false;
    std::string message;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  ///< [m] camera frame
    /// Columns: principal axes by decreasing spread (right-handed).
    Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
    Eigen::Vector3d spread = Eigen::Vector3d::Zero();  ///< [m] std. dev. along each axis
    Pose T_camera_grasp = Pose::Identity();            ///< rotation = axes, translation = centroid
    int num_points = 0;
};

/// Euclidean clusters (PCL): per point its cluster index (by decreasing size), -1 for points in
/// clusters smaller than min_cluster_size.
std::vector<int> euclidean_clusters(const std::vector<Eigen::Vector3f>& points,
                                    const GraspConfig& config, int* num_clusters = nullptr);

/// Centroid and PCA axes of the points (all of them: cluster first when needed).
GraspPose grasp_pose(const std::vector<Eigen::Vector3f>& points);

/// The Euclidean cluster of `points` holding most of `seeds` (e.g. the tracked features of a
/// segmented object), and its grasp pose.
GraspPose grasp_pose_for_segment(const std::vector<Eigen::Vector3f>& points,
                                 const std::vector<Eigen::Vector3f>& seeds,
                                 const GraspConfig& config);

}  // namespace articulate::interaction
