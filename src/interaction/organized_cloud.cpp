#include "articulate/interaction/organized_cloud.hpp"

#include <limits>

namespace articulate::interaction {

int OrganizedCloud::num_valid_points() const {
    int n = 0;
    for (int i = 0; i < static_cast<int>(points.size()); ++i) n += is_valid_point(i);
    return n;
}

OrganizedCloud cloud_from_depth(const cv::Mat& depth, const PinholeCamera& camera,
                                const cv::Mat& rgb) {
    CV_Assert(depth.type() == CV_32FC1);
    OrganizedCloud cloud;
    cloud.width = depth.cols;
    cloud.height = depth.rows;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    cloud.points.assign(static_cast<size_t>(depth.total()), Eigen::Vector3f(nan, nan, nan));
    for (int v = 0; v < depth.rows; ++v)
        for (int u = 0; u < depth.cols; ++u) {
            const float z = depth.at<float>(v, u);
            if (!valid_depth(z)) continue;
            cloud.points[static_cast<size_t>(v) * depth.cols + u] =
                camera.back_project(Eigen::Vector2d(u, v), z).cast<float>();
        }
    if (!rgb.empty() && rgb.size() == depth.size()) cloud.rgb = rgb.clone();
    return cloud;
}

}  // namespace articulate::interaction
