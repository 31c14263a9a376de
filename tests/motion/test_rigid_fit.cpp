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
    std::vector<std::uint8_t> truth;
    std::uniform_real_distribution<double> jump(0.05, 0.3);
    for (size_t i = 0; i < src.size(); ++i) {
        const bool outlier = i % 3 == 0;  // a third of the features mis-tracked
        dst.push_back(T * src[i] + (outlier ? Eigen::Vector3d(jump(rng), -jump(rng), jump(rng))
                                            : Eigen::Vector3d::Zero()));
        truth.push_back(outlier ? 0 : 1);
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

// A thin panel 0.9 m from the camera, measured to 1 mm in depth: the features along one edge
// take their depth from the table through the gap beside it, 8 mm off, well within the 2 cm
// inlier threshold. The plain refit on the inliers tilts the pose towards them; the refit on the
// residuals within 3 times their median leaves them out (RigidFitConfig::refit_residual_factor).
// Oracles: the plain fit on the points not made off, and the exact synthetic motion.
TEST(RigidFit, RefitOnTheMeasuredNoiseLeavesOutInliersAFewMillimetresOff) {
    std::mt19937 rng(21);
    std::normal_distribution<double> depth_noise(0.0, 0.001), lateral_noise(0.0, 0.0003);
    std::uniform_real_distribution<double> ux(-0.10, 0.10), uy(-0.14, 0.14);
    const Pose T = se3_exp((Vector6d() << 0.02, -0.01, 0.005, 0.05, -0.002, 0.003).finished());
    std::vector<Eigen::Vector3d> src, dst;
    int off = 0;
    for (int i = 0; i < 100; ++i) {
        const Eigen::Vector3d p(ux(rng), uy(rng), 0.9);
        Eigen::Vector3d q = T * p;
        q += Eigen::Vector3d(lateral_noise(rng), lateral_noise(rng), depth_noise(rng));
        if (p.x() > 0.08) {  // the edge by the gap
            q.z() += 0.008;
            ++off;
        }
        src.push_back(p);
        dst.push_back(q);
    }
    ASSERT_GE(off, 6);
    RigidFitConfig plain, cut;
    plain.refit_residual_factor = 0.0;
    cut.refit_residual_factor = 3.0;
    const RigidFitResult before = fit_rigid(src, dst, plain);
    const RigidFitResult after = fit_rigid(src, dst, cut);
    ASSERT_TRUE(before.ok && after.ok);
    EXPECT_EQ(before.num_inliers, 100);
    EXPECT_EQ(before.num_fitted, 100);
    EXPECT_EQ(after.num_inliers, 100);  // still within 2 cm of the pose
    // Oracle: the plain fit on the points that are not off, which the cut should have found.
    std::vector<Eigen::Vector3d> good_src, good_dst;
    for (size_t i = 0; i < src.size(); ++i)
        if (src[i].x() <= 0.08) {
            good_src.push_back(src[i]);
            good_dst.push_back(dst[i]);
        }
    const RigidFitResult oracle = fit_rigid(good_src, good_dst, plain);
    ASSERT_TRUE(oracle.ok);
    EXPECT_EQ(after.num_fitted, 100 - off);
    EXPECT_LT(rotation_distance(after.T_dst_src, oracle.T_dst_src), 1e-9);
    EXPECT_LT(translation_distance(after.T_dst_src, oracle.T_dst_src), 1e-9);
    const double deg = 180.0 / 3.14159265358979;
    EXPECT_GT(rotation_distance(before.T_dst_src, T) * deg, 1.0);  // tilted towards the edge
    EXPECT_LT(rotation_distance(after.T_dst_src, T) * deg, 0.5);   // the noise of 89 points
    // Without such points the cut leaves the plain fit as it was, or changes it by less than
    // the noise does.
    std::vector<Eigen::Vector3d> clean;
    for (const auto& p : src)
        clean.push_back(T * p +
                        Eigen::Vector3d(lateral_noise(rng), lateral_noise(rng), depth_noise(rng)));
    const RigidFitResult c = fit_rigid(src, clean, cut);
    const RigidFitResult c_plain = fit_rigid(src, clean, plain);
    ASSERT_TRUE(c.ok && c_plain.ok);
    EXPECT_GE(c.num_fitted, 95);
    EXPECT_LT(rotation_distance(c.T_dst_src, c_plain.T_dst_src) * deg, 0.05);
    const Eigen::Vector3d centre(0, 0, 0.9);
    EXPECT_LT((c.T_dst_src * centre - c_plain.T_dst_src * centre).norm(), 0.0003);
}

// Where 8 mm is within two of the sensor's depth steps (the panel at 2 m: 2.3 cm), or the fit
// has fewer than 30 inliers to measure the noise on, nothing is cut: the pose is the plain
// fit's, exactly.
TEST(RigidFit, NoCutBeyondTwoDepthStepsOrOnFewPoints) {
    std::mt19937 rng(22);
    std::normal_distribution<double> depth_noise(0.0, 0.001);
    std::uniform_real_distribution<double> ux(-0.10, 0.10), uy(-0.14, 0.14);
    const Pose T = se3_exp((Vector6d() << 0.02, -0.01, 0.005, 0.05, -0.002, 0.003).finished());
    RigidFitConfig plain, cut;
    plain.refit_residual_factor = 0.0;
    cut.refit_residual_factor = 3.0;
    for (const auto& [depth, points] : {std::pair{2.0, 100}, std::pair{0.9, 25}}) {
        std::vector<Eigen::Vector3d> src, dst;
        for (int i = 0; i < points; ++i) {
            const Eigen::Vector3d p(ux(rng), uy(rng), depth);
            src.push_back(p);
            dst.push_back(T * p +
                          Eigen::Vector3d(0, 0, depth_noise(rng) + (p.x() > 0.06 ? 0.008 : 0)));
        }
        const RigidFitResult with_cut = fit_rigid(src, dst, cut);
        const RigidFitResult uncut = fit_rigid(src, dst, plain);
        ASSERT_TRUE(with_cut.ok && uncut.ok);
        EXPECT_TRUE(with_cut.T_dst_src.isApprox(uncut.T_dst_src, 0.0)) << depth << " m, " << points;
        EXPECT_EQ(with_cut.num_fitted, points) << depth << " m, " << points;
    }
}

// The cut written out as RigidFitConfig documents it, the straightforward way (every residual,
// the sampled median by selection, the kept points marked, Eigen::umeyama), against fit_rigid,
// which decides from the residuals of its last count whether anything is cut without a
// selection: the same poses and counts on panels at 0.7-1.5 m with 0-20 points 3-14 mm off.
TEST(RigidFit, MeasuredNoiseCutEqualsItsDefinition) {
    std::mt19937 rng(23);
    std::normal_distribution<double> depth_noise(0.0, 0.0012), lateral_noise(0.0, 0.0004);
    std::uniform_real_distribution<double> ux(-0.12, 0.12), uy(-0.15, 0.15), off(0.003, 0.014);
    std::uniform_real_distribution<double> depth(0.7, 1.5);
    std::uniform_int_distribution<int> count(0, 20);
    RigidFitConfig plain, cut;
    plain.refit_residual_factor = 0.0;
    cut.refit_residual_factor = 3.0;
    int with_cut = 0, twice = 0;
    for (int trial = 0; trial < 60; ++trial) {
        const Pose T = se3_exp((Vector6d() << 0.03, -0.02, 0.01, 0.04, 0.01, -0.02).finished());
        const double z = depth(rng);
        const int num_off = count(rng);
        std::vector<Eigen::Vector3d> src, dst;
        for (int i = 0; i < 90; ++i) {
            const Eigen::Vector3d p(ux(rng), uy(rng), z);
            Eigen::Vector3d q =
                T * p + Eigen::Vector3d(lateral_noise(rng), lateral_noise(rng), depth_noise(rng));
            if (i < num_off) q.z() += off(rng);
            src.push_back(p);
            dst.push_back(q);
        }
        // The definition, from the plain fit.
        const RigidFitResult start = fit_rigid(src, dst, plain);
        ASSERT_TRUE(start.ok);
        Pose pose = start.T_dst_src;
        const double cap2 = cut.inlier_threshold * cut.inlier_threshold;
        std::vector<bool> previous;
        int fitted = start.num_fitted, rounds = 0;
        for (int round = 0; round < 2; ++round) {
            std::vector<double> e2, in_e2;
            std::vector<double> floor2;
            for (size_t k = 0; k < src.size(); ++k) {
                e2.push_back((pose * src[k] - dst[k]).squaredNorm());
                const double step = 2.0 * cut.depth_step_at_1m * dst[k].z() * dst[k].z();
                floor2.push_back(
                    std::max(cut.min_refit_threshold * cut.min_refit_threshold, step * step));
                if (e2.back() <= cap2) in_e2.push_back(e2.back());
            }
            const int num_in = static_cast<int>(in_e2.size());
            bool above_floor = false;
            for (size_t k = 0; k < src.size(); ++k)
                above_floor |= e2[k] <= cap2 && e2[k] > floor2[k];
            if (num_in < 30 || !above_floor) break;
            std::vector<double> sample;
            const int stride = (num_in + 30) / 31;
            for (int i = 0; i < num_in; i += stride)
                sample.push_back(in_e2[static_cast<size_t>(i)]);
            std::nth_element(sample.begin(), sample.begin() + static_cast<long>(sample.size() / 2),
                             sample.end());
            const double measured2 = 9.0 * sample[sample.size() / 2];
            std::vector<bool> keep;
            Eigen::Matrix3Xd a(3, 0), b(3, 0);
            for (size_t k = 0; k < src.size(); ++k) {
                keep.push_back(e2[k] <= std::min(cap2, std::max(measured2, floor2[k])));
                if (!keep.back()) continue;
                a.conservativeResize(3, a.cols() + 1);
                b.conservativeResize(3, b.cols() + 1);
                a.col(a.cols() - 1) = src[k];
                b.col(b.cols() - 1) = dst[k];
            }
            const int kept = static_cast<int>(a.cols());
            if (kept < 30 || kept == num_in || (round > 0 && keep == previous)) break;
            pose = Pose(Eigen::Matrix4d(Eigen::umeyama(a, b, false)));
            previous = keep;
            fitted = kept;
            ++rounds;
        }
        int inliers = 0;
        for (size_t k = 0; k < src.size(); ++k)
            inliers += (pose * src[k] - dst[k]).squaredNorm() <= cap2;
        const RigidFitResult r = fit_rigid(src, dst, cut);
        ASSERT_TRUE(r.ok) << trial;
        EXPECT_LT(rotation_distance(r.T_dst_src, pose), 1e-9) << trial;
        EXPECT_LT(translation_distance(r.T_dst_src, pose), 1e-9) << trial;
        EXPECT_EQ(r.num_fitted, fitted) << trial;
        EXPECT_EQ(r.num_inliers, inliers) << trial;
        with_cut += rounds > 0;
        twice += rounds > 1;
    }
    // Both branches exercised: fits cut (once and twice) and fits left as they were.
    EXPECT_GE(with_cut, 10);
    EXPECT_LE(with_cut, 50);
    EXPECT_GE(twice, 1);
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
    RigidFitConfig negative_factor;
    negative_factor.refit_residual_factor = -1.0;
    EXPECT_FALSE(negative_factor.is_valid(&why));
    EXPECT_NE(why.find("refit_residual_factor"), std::string::npos);
    RigidFitConfig zero_threshold;
    zero_threshold.min_refit_threshold = 0.0;
    EXPECT_FALSE(zero_threshold.is_valid(&why));
    EXPECT_NE(why.find("min_refit_threshold"), std::string::npos);
}

}  // namespace
}  // namespace articulate::motion
