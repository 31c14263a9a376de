// fit_rigid against exact synthetic transforms, with outliers and with noise.
#include <gtest/gtest.h>

#include <random>

#include <Eigen/Geometry>

#include "articulate/motion/rigid_fit.hpp"

namespace articulate::motion {
namespace {

Pose random_pose(std::mt19937& rng) {
    std::normal_distribution<double> n(0.0, 1.0);
    return se3_exp((Vector6d() << 0.3 * n(rng), 0.3 * n(rng), 0.3 * n(rng), n(rng), n(rng), n(rng))
                       .finished());
}

std::vector<Eigen::Vector3d> random_points(std::mt19937& rng, int n) {
    std::uniform_real_distribution<double> u(-0.2, 0.2);
    std::vector<Eigen::Vector3d> p;
    for (int i = 0; i < n; ++i) p.emplace_back(u(rng), u(rng), 1.5 + u(rng));
    return p;
}

TEST(RigidFit, RecoversExactTransform) {
    std::mt19937 rng(3);
    for (int trial = 0; trial < 10; ++trial) {
        const Pose T = random_pose(rng);
        const auto src = random_points(rng, 40);
        std::vector<Eigen::Vector3d> dst;
        for (const auto& p : src) dst.push_back(T * p);
        const RigidFitResult r = fit_rigid(src, dst, RigidFitConfig{});
        ASSERT_TRUE(r.ok) << r.message;
        EXPECT_LT(translation_distance(r.T_dst_src, T), 1e-9);
        EXPECT_LT(rotation_distance(r.T_dst_src, T), 1e-9);
        EXPECT_EQ(r.num_inliers, 40);
        EXPECT_EQ(r.iterations, 0);  // every point agreed with the plain fit: no sampling
        EXPECT_LT(r.rms, 1e-9);
    }
}

// Oracle: Eigen::umeyama (JacobiSVD) on the same points. The fit takes its rotation from a
// closed-form eigen decomposition instead; the two must agree on the least-squares optimum
// where it is unique: general clouds, flat ones (a door: the third singular value is the noise),
// exactly planar ones, nearly isotropic ones (equal singular values: eigenvectors not unique),
// and point sets mirrored by the noise-free map (the optimum is then the nearest rotation, not
// the reflection).
TEST(RigidFit, PlainFitAgreesWithEigenUmeyama) {
    std::mt19937 rng(11);
    std::normal_distribution<double> noise(0.0, 0.01);
    std::uniform_real_distribution<double> u(-0.3, 0.3);
    RigidFitConfig config;
    config.inlier_threshold = 10.0;  // every point an inlier: the plain least-squares fit
    for (int shape = 0; shape < 5; ++shape)
        for (int trial = 0; trial < 40; ++trial) {
            const Pose T = random_pose(rng);
            std::vector<Eigen::Vector3d> src, dst;
            const int n = 3 + trial % 30;
            for (int i = 0; i < n; ++i) {
                Eigen::Vector3d p(u(rng), u(rng), u(rng));
                if (shape == 1) p.z() = 1e-3 * p.z();  // flat
                if (shape == 2) p.z() = 0.0;           // planar
                if (shape == 3) p = p.normalized() * 0.3;
                src.push_back(p + Eigen::Vector3d(0, 0, 1.5));
                Eigen::Vector3d q = p;
                if (shape == 4) q.x() = -q.x();  // a reflection: no rotation maps it exactly
                dst.push_back(T * (q + Eigen::Vector3d(0, 0, 1.5)) +
                              Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
            }
            Eigen::Matrix3Xd S(3, n), D(3, n);
            for (int i = 0; i < n; ++i) {
                S.col(i) = src[static_cast<size_t>(i)];
                D.col(i) = dst[static_cast<size_t>(i)];
            }
            Pose expected;
            expected.matrix() = Eigen::umeyama(S, D, false);
            const RigidFitResult r = fit_rigid(src, dst, config);
            ASSERT_TRUE(r.ok) << r.message;
            EXPECT_LT(rotation_distance(r.T_dst_src, expected), 1e-9)
                << "shape " << shape << ", trial " << trial;
            EXPECT_LT(translation_distance(r.T_dst_src, expected), 1e-9)
                << "shape " << shape << ", trial " << trial;
            EXPECT_NEAR(r.T_dst_src.linear().determinant(), 1.0, 1e-12);
        }
}

TEST(RigidFit, RejectsOutliersExactly) {
    std::mt19937 rng(5);
    const Pose T = random_pose(rng);
    const auto src = random_points(rng, 60);
    std::vector<Eigen::Vector3d> dst;
    std::vector<bool> truth;
    std::uniform_real_distribution<double> jump(0.05, 0.3);
    for (size_t i = 0; i < src.size(); ++i) {
        const bool outlier = i % 3 == 0;  // a third of the features mis-tracked
        dst.push_back(T * src[i] + (outlier ? Eigen::Vector3d(jump(rng), -jump(rng), jump(rng))
                                            : Eigen::Vector3d::Zero()));
        truth.push_back(!outlier);
    }
    const RigidFitResult r = fit_rigid(src, dst, RigidFitConfig{});
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_LT(translation_distance(r.T_dst_src, T), 1e-9);
    EXPECT_LT(rotation_distance(r.T_dst_src, T), 1e-9);
    EXPECT_EQ(r.inliers, truth);
    EXPECT_GT(r.iterations, 0);
}

TEST(RigidFit, NoisyPointsWithinBound) {
    // 2 mm Gaussian noise on 100 points spread over 40 cm: the pose error of a least-squares fit
    // is about sigma / sqrt(n) in translation and sigma / (extent sqrt(n)) in rotation.
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, 0.002);
    const Pose T = random_pose(rng);
    const auto src = random_points(rng, 100);
    std::vector<Eigen::Vector3d> dst;
    for (const auto& p : src)
        dst.push_back(T * p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
    const RigidFitResult r = fit_rigid(src, dst, RigidFitConfig{});
    ASSERT_TRUE(r.ok);
    EXPECT_LT((r.T_dst_src * src[0] - T * src[0]).norm(), 0.002);
    EXPECT_LT(rotation_distance(r.T_dst_src, T), 0.2 * 3.14159 / 180.0 * 5);
    EXPECT_NEAR(r.rms, 0.002 * std::sqrt(3.0), 0.001);
}

TEST(RigidFit, Deterministic) {
    std::mt19937 rng(11);
    const Pose T = random_pose(rng);
    auto src = random_points(rng, 30);
    std::vector<Eigen::Vector3d> dst;
    for (size_t i = 0; i < src.size(); ++i)
        dst.push_back(T * src[i] + (i % 2 ? Eigen::Vector3d(0.1, 0, 0) : Eigen::Vector3d::Zero()));
    const RigidFitResult a = fit_rigid(src, dst, RigidFitConfig{});
    const RigidFitResult b = fit_rigid(src, dst, RigidFitConfig{});
    EXPECT_TRUE(a.T_dst_src.isApprox(b.T_dst_src, 0.0));
    EXPECT_EQ(a.inliers, b.inliers);
}

TEST(RigidFit, BadInputReportsWhy) {
    const std::vector<Eigen::Vector3d> two{{0, 0, 1}, {1, 0, 1}};
    EXPECT_FALSE(fit_rigid(two, two, RigidFitConfig{}).ok);
    const std::vector<Eigen::Vector3d> three{{0, 0, 1}, {1, 0, 1}, {0, 1, 1}};
    const RigidFitResult mismatch = fit_rigid(three, two, RigidFitConfig{});
    EXPECT_FALSE(mismatch.ok);
    EXPECT_NE(mismatch.message.find("size"), std::string::npos);
    RigidFitConfig bad;
    bad.inlier_threshold = -1.0;
    std::string why;
    EXPECT_FALSE(bad.is_valid(&why));
    EXPECT_FALSE(why.empty());
    EXPECT_FALSE(fit_rigid(three, three, bad).ok);
}

}  // namespace
}  // namespace articulate::motion
