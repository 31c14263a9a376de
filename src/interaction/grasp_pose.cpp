#include "articulate/interaction/grasp_pose.hpp"

#include <algorithm>
#include <map>
#include <numeric>

#include <Eigen/Eigenvalues>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

namespace articulate::interaction {

bool GraspConfig::is_valid(std::string* why) const {
    if (!(cluster_tolerance > 0.0)) {
        if (why) *why = "cluster_tolerance must be positive";
        return false;
    }
    if (min_cluster_size < 1) {
        if (why) *why = "min_cluster_size must be at least 1";
        return false;
    }
    return true;
}

std::vector<int> euclidean_clusters(const std::vector<Eigen::Vector3f>& points,
                                    const GraspConfig& config, int* num_clusters) {
    std::vector<int> labels(points.size(), -1);
    if (num_clusters) *num_clusters = 0;
    if (points.empty() || !config.is_valid()) return labels;
    pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
    cloud->reserve(points.size());
    for (const auto& p : points) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
    pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
    tree->setInputCloud(cloud);
    pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
    ec.setClusterTolerance(config.cluster_tolerance);
    ec.setMinClusterSize(config.min_cluster_size);
    ec.setMaxClusterSize(static_cast<int>(points.size()));
    ec.setSearchMethod(tree);
    ec.setInputCloud(cloud);
    std::vector<pcl::PointIndices> clusters;
    ec.extract(clusters);  // PCL sorts them by decreasing size
    for (size_t c = 0; c < clusters.size(); ++c)
        for (int i : clusters[c].indices) labels[static_cast<size_t>(i)] = static_cast<int>(c);
    if (num_clusters) *num_clusters = static_cast<int>(clusters.size());
    return labels;
}

GraspPose grasp_pose(const std::vector<Eigen::Vector3f>& points) {
    GraspPose g;
    g.num_points = static_cast<int>(points.size());
    if (points.size() < 3) {
        g.message = "need at least 3 points";
        return g;
    }
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : points) mean += p.cast<double>();
    mean /= static_cast<double>(points.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& p : points) {
        const Eigen::Vector3d d = p.cast<double>() - mean;
        cov += d * d.transpose();
    }
    cov /= static_cast<double>(points.size());
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
    // Eigen sorts eigenvalues increasingly: reverse for "largest spread first".
    for (int k = 0; k < 3; ++k) {
        g.axes.col(k) = es.eigenvectors().col(2 - k);
        g.spread(k) = std::sqrt(std::max(0.0, es.eigenvalues()(2 - k)));
    }
    if (g.axes.determinant() < 0.0) g.axes.col(2) = -g.axes.col(2);
    g.centroid = mean;
    g.T_camera_grasp.linear() = g.axes;
    g.T_camera_grasp.translation() = mean;
    g.ok = true;
    g.message = "grasp pose from " + std::to_string(points.size()) + " points";
    return g;
}

GraspPose grasp_pose_for_segment(const std::vector<Eigen::Vector3f>& points,
                                 const std::vector<Eigen::Vector3f>& seeds,
                                 const GraspConfig& config) {
    int num = 0;
    const std::vector<int> labels = euclidean_clusters(points, config, &num);
    if (num == 0) {
        GraspPose g;
        g.message = "no Euclidean cluster";
        return g;
    }
    // Each seed votes for the cluster of its nearest point (brute force: few seeds).
    std::vector<int> votes(static_cast<size_t>(num), 0);
    for (const auto& s : seeds) {
        float best = 1e30f;
        int label = -1;
        for (size_t i = 0; i < points.size(); ++i) {
            const float d = (points[i] - s).squaredNorm();
            if (d < best) {
                best = d;
                label = labels[i];
            }
        }
        if (label >= 0 && best < static_cast<float>(4.0 * config.cluster_tolerance * config.cluster_tolerance))
            ++votes[static_cast<size_t>(label)];
    }
    const int chosen = static_cast<int>(std::max_element(votes.begin(), votes.end()) - votes.begin());
    if (votes[static_cast<size_t>(chosen)] == 0) {
        GraspPose g;
        g.message = "no seed lies on a cluster";
        return g;
    }
    std::vector<Eigen::Vector3f> member;
    for (size_t i = 0; i < points.size(); ++i)
        if (labels[i] == chosen) member.push_back(points[i]);
    return grasp_pose(member);
}

}  // namespace articulate::interaction
