// SE(3) helpers checked at identity, near zero and at random states, against independent
// formulas (Eigen's AngleAxis, matrix inverse) and by round trips.
#include <random>

#include <gtest/gtest.h>

#include "articulate/core/se3.hpp"

namespace articulate {
namespace {

Vector6d random_twist(std::mt19937& rng, double scale) {
    std::uniform_real_distribution<double> u(-scale, scale);
    Vector6d xi;
    for (int i = 0; i < 6; ++i) xi[i] = u(rng);
    return xi;
}

Pose random_pose(std::mt19937& rng) {
    Vector6d xi = random_twist(rng, 1.0);
    xi.tail<3>() *= 1.5;  // rotations up to ~150 degrees
    return se3_exp(xi);
}

TEST(Se3, IdentityMapsToZeroAndBack) {
    EXPECT_TRUE(se3_exp(Vector6d::Zero()).isApprox(Pose::Identity(), 1e-15));
    EXPECT_LT(se3_log(Pose::Identity()).norm(), 1e-15);
    EXPECT_DOUBLE_EQ(rotation_angle(Eigen::Matrix3d::Identity()), 0.0);
}

TEST(Se3, ExpLogRoundTripNearZero) {
    std::mt19937 rng(1);
    for (double scale : {1e-12, 1e-9, 1e-6, 1e-3}) {
        for (int i = 0; i < 50; ++i) {
            const Vector6d xi = random_twist(rng, scale);
            EXPECT_LT((se3_log(se3_exp(xi)) - xi).norm(), 1e-12 * std::max(1.0, scale * 1e3))
                << "scale " << scale;
        }
    }
}

TEST(Se3, ExpLogRoundTripRandom) {
    std::mt19937 rng(2);
    for (int i = 0; i < 500; ++i) {
        Vector6d xi = random_twist(rng, 1.0);
        xi.tail<3>() *= 2.5;
        if (xi.tail<3>().norm() > M_PI - 1e-3) continue;  // log is unique only below pi
        EXPECT_LT((se3_log(se3_exp(xi)) - xi).norm(), 1e-9);
    }
}

TEST(Se3, So3ExpMatchesAngleAxisAndLogHandlesPi) {
    std::mt19937 rng(3);
    std::normal_distribution<double> n(0.0, 1.0);
    for (int i = 0; i < 100; ++i) {
        Eigen::Vector3d axis(n(rng), n(rng), n(rng));
        axis.normalize();
        const double angle = std::uniform_real_distribution<double>(0.0, M_PI)(rng);
        const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
        EXPECT_TRUE(so3_exp(angle * axis).isApprox(R, 1e-12));
        EXPECT_NEAR(rotation_angle(R), angle, 1e-9);
    }
    const Eigen::Matrix3d R_pi = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix();
    const Eigen::Vector3d w = so3_log(R_pi);
    EXPECT_NEAR(w.norm(), M_PI, 1e-9);
    EXPECT_NEAR(std::abs(w.normalized().y()), 1.0, 1e-9);
    EXPECT_TRUE(so3_exp(w).isApprox(R_pi, 1e-9));
}

TEST(Se3, ExpOfPureTranslationAndPureRotation) {
    Vector6d xi = Vector6d::Zero();
    xi.head<3>() << 0.1, -0.2, 0.3;
    EXPECT_TRUE(se3_exp(xi).translation().isApprox(xi.head<3>(), 1e-15));
    // A rotation by pi/2 about z with v = (1, 0, 0): the screw moves the origin along the arc,
    // t = J(w) v = (sin(th)/th, (1 - cos(th))/th, 0).
    xi << 1.0, 0.0, 0.0, 0.0, 0.0, M_PI / 2;
    const Eigen::Vector3d t = se3_exp(xi).translation();
    EXPECT_NEAR(t.x(), 2.0 / M_PI, 1e-12);
    EXPECT_NEAR(t.y(), 2.0 / M_PI, 1e-12);
    EXPECT_NEAR(t.z(), 0.0, 1e-12);
}

TEST(Se3, InverseAndComposeAgreeWithMatrixAlgebra) {
    std::mt19937 rng(4);
    for (int i = 0; i < 100; ++i) {
        const Pose a = random_pose(rng), b = random_pose(rng);
        EXPECT_TRUE(inverse(a).matrix().isApprox(a.matrix().inverse(), 1e-12));
        EXPECT_TRUE(compose(a, inverse(a)).isApprox(Pose::Identity(), 1e-12));
        EXPECT_TRUE(compose(a, b).matrix().isApprox(a.matrix() * b.matrix(), 1e-12));
    }
}

TEST(Se3, InterpolationEndpointsMidpointAndConstantVelocity) {
    std::mt19937 rng(5);
    for (int i = 0; i < 50; ++i) {
        const Pose a = random_pose(rng), b = random_pose(rng);
        EXPECT_TRUE(interpolate(a, b, 0.0).isApprox(a, 1e-9));
        EXPECT_TRUE(interpolate(a, b, 1.0).isApprox(b, 1e-9));
        const Pose mid = interpolate(a, b, 0.5);
        // Geodesic: the midpoint is equally far (in rotation) from both ends.
        EXPECT_NEAR(rotation_distance(a, mid), rotation_distance(mid, b), 1e-9);
        EXPECT_NEAR(rotation_distance(a, mid), 0.5 * rotation_distance(a, b), 1e-9);
    }
}

TEST(Se3, DistancesOfKnownMotions) {
    Pose a = Pose::Identity(), b = Pose::Identity();
    b.translation() << 3.0, 4.0, 0.0;
    b.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
    EXPECT_NEAR(translation_distance(a, b), 5.0, 1e-12);
    EXPECT_NEAR(rotation_distance(a, b), 0.3, 1e-12);
    // Tiny angles keep full precision (acos of the trace would not).
    b.linear() = Eigen::AngleAxisd(1e-9, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    EXPECT_NEAR(rotation_distance(a, b), 1e-9, 1e-15);
}

TEST(Se3, RowMajorRoundTripAndRejectsNonRigid) {
    std::mt19937 rng(6);
    const Pose T = random_pose(rng);
    const auto m = to_row_major(T);
    EXPECT_DOUBLE_EQ(m[3], T.translation().x());
    EXPECT_DOUBLE_EQ(m[15], 1.0);
    EXPECT_TRUE(from_row_major(m).isApprox(T, 1e-12));
    auto scaled = m;
    scaled[0] *= 2.0;
    EXPECT_THROW(from_row_major(scaled), std::invalid_argument);
    auto nan = m;
    nan[7] = std::nan("");
    EXPECT_THROW(from_row_major(nan), std::invalid_argument);
}

}  // namespace
}  // namespace articulate
