// Grasp pose: Euclidean clustering picks the segment's object; centroid and PCA axes match a
// box of known pose.
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "articulate/interaction/grasp_pose.hpp"

namespace {

using namespace articulate::interaction;

/// Points on the surface of a box with half sizes h (a > b > c), rotated by R about centre.
std::vector<Eigen::Vector3f> box_points(const Eigen::Vector3d& centre, const Eigen::Matrix3d& R,
                                        const Eigen::Vector3d& h, double step) {
    std::vector<Eigen::Vector3f> out;
    for (double x = -h.x(); x <= h.x() + 1e-9; x += step)
        for (double y = -h.y(); y <= h.y() + 1e-9; y += step)
            for (double z = -h.z(); z <= h.z() + 1e-9; z += step)
                out.push_back((centre + R * Eigen::Vector3d(x, y, z)).cast<float>());
    return out;
}

TEST(GraspPose, CentroidAndAxesOfABox) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.2, 1.0, 0.3).normalized()).toRotationMatrix();
    const Eigen::Vector3d centre(0.1, -0.05, 0.9);
    const auto pts = box_points(centre, R, Eigen::Vector3d(0.10, 0.05, 0.02), 0.005);
    const GraspPose g = grasp_pose(pts);
    ASSERT_TRUE(g.ok) << g.message;
    EXPECT_LT((g.centroid - centre).norm(), 1e-6);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(std::abs(g.axes.col(k).dot(R.col(k))), 1.0, 1e-6) << k;
    EXPECT_NEAR(g.axes.determinant(), 1.0, 1e-9);
    EXPECT_GT(g.spread(0), g.spread(1));
    EXPECT_GT(g.spread(1), g.spread(2));
}

TEST(GraspPose, SegmentPicksTheClusterOfItsSeeds) {
    const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
    auto a = box_points({0.0, 0.0, 1.0}, I, {0.04, 0.03, 0.02}, 0.004);
    const auto b = box_points({0.2, 0.0, 1.0}, I, {0.03, 0.03, 0.03}, 0.004);
    const size_t na = a.size();
    a.insert(a.end(), b.begin(), b.end());
    int num = 0;
    const auto labels = euclidean_clusters(a, {}, &num);
    EXPECT_EQ(num, 2);
    EXPECT_NE(labels.front(), labels.back());
    const std::vector<Eigen::Vector3f> seeds{b[10], b[20], b[30]};
    const GraspPose g = grasp_pose_for_segment(a, seeds, {});
    ASSERT_TRUE(g.ok) << g.message;
    EXPECT_EQ(g.num_points, static_cast<int>(a.size() - na));
    EXPECT_LT((g.centroid - Eigen::Vector3d(0.2, 0.0, 1.0)).norm(), 1e-5);
}

TEST(GraspPose, TooFewPoints) {
    EXPECT_FALSE(grasp_pose({Eigen::Vector3f::Zero()}).ok);
    EXPECT_FALSE(grasp_pose_for_segment({}, {}, {}).ok);
}

}  // namespace
