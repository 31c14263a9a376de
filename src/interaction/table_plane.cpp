#include "articulate/interaction/table_plane.hpp"

#include <pcl/ModelCoefficients.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

namespace articulate::interaction {

bool TablePlaneConfig::is_valid(std::string* why) const {
    auto fail = [&](const char* m) {
        if (why) *why = m;
        return false;
    };
    if (!(distance_threshold > 0.0)) return fail("distance_threshold must be positive");
    if (max_iterations < 1) return fail("max_iterations must be at least 1");
    if (stride < 1) return fail("stride must be at least 1");
    if (min_inliers < 3) return fail("min_inliers must be at least 3");
    return true;
}

TablePlane fit_table_plane(const OrganizedCloud& cloud, const TablePlaneConfig& config) {
    TablePlane plane;
    std::string why;
    if (!config.is_valid(&why)) {
        plane.message = "invalid config: " + why;
        return plane;
    }
    pcl::PointCloud<pcl::PointXYZ>::Ptr points(new pcl::PointCloud<pcl::PointXYZ>);
    for (int v = 0; v < cloud.height; v += config.stride)
        for (int u = 0; u < cloud.width; u += config.stride) {
            const int i = v * cloud.width + u;
            if (!cloud.is_valid_point(i)) continue;
            const Eigen::Vector3f& p = cloud.points[static_cast<size_t>(i)];
            points->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
        }
    if (static_cast<int>(points->size()) < config.min_inliers) {
        plane.message = "too few valid points for a table plane";
        return plane;
    }
    // PCL's RANSAC is seeded with a fixed value (SampleConsensusModel random = false): the
    // result is deterministic. Coefficients are refined on the inliers by least squares.
    pcl::SACSegmentation<pcl::PointXYZ> seg;
    seg.setOptimizeCoefficients(true);
    seg.setModelType(pcl::SACMODEL_PLANE);
    seg.setMethodType(pcl::SAC_RANSAC);
    seg.setDistanceThreshold(config.distance_threshold);
    seg.setMaxIterations(config.max_iterations);
    seg.setInputCloud(points);
    pcl::PointIndices inliers;
    pcl::ModelCoefficients coefficients;
    seg.segment(inliers, coefficients);
    plane.num_inliers = static_cast<int>(inliers.indices.size());
    if (coefficients.values.size() != 4 || plane.num_inliers < config.min_inliers) {
        plane.message = "no plane with enough inliers (" + std::to_string(plane.num_inliers) + ")";
        return plane;
    }
    Eigen::Vector3d n(coefficients.values[0], coefficients.values[1], coefficients.values[2]);
    double d = coefficients.values[3];
    const double norm = n.norm();
    n /= norm;
    d /= norm;
    if (d < 0.0) {  // the camera (origin) must be on the positive, "above", side
        n = -n;
        d = -d;
    }
    plane.normal = n;
    plane.d = d;
    plane.ok = true;
    plane.message = "table plane with " + std::to_string(plane.num_inliers) + " inliers";
    return plane;
}

}  // namespace articulate::interaction
