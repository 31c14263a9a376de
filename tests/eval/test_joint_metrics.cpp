#include <gtest/gtest.h>

#include <cmath>

#include "articulate/eval/joint_metrics.hpp"

namespace articulate::eval {
namespace {

TEST(AxisAngleError, HandComputedAngles) {
    EXPECT_NEAR(axis_angle_error_deg({1, 0, 0}, {0, 1, 0}), 90.0, 1e-12);
    EXPECT_NEAR(axis_angle_error_deg({0, 0, 1}, {0, 0, -3}), 0.0, 1e-12);  // sign is a convention
    EXPECT_NEAR(axis_angle_error_deg({1, 0, 0}, {1, 1, 0}), 45.0, 1e-12);
    EXPECT_NEAR(axis_angle_error_deg({1, 0, 0}, {-1, std::sqrt(3.0), 0}), 60.0, 1e-12);
    EXPECT_TRUE(std::isnan(axis_angle_error_deg({0, 0, 0}, {1, 0, 0})));
}

TEST(AxisAngleError, AgreesWithAcosFormula) {
    const Eigen::Vector3d a = Eigen::Vector3d(0.3, -0.2, 0.9).normalized();
    const Eigen::Vector3d b = Eigen::Vector3d(-0.1, 0.5, 0.7).normalized();
    EXPECT_NEAR(axis_angle_error_deg(a, b), std::acos(std::abs(a.dot(b))) * 180.0 / M_PI, 1e-10);
}

TEST(AxisPositionError, ParallelLinesGiveTheirDistance) {
    // True axis: the y axis through (0,0,1); estimate: parallel through (0.03, 5, 1.04).
    const double e =
        axis_position_error({0.03, 5.0, 1.04}, {0, -2, 0}, {0, 0, 1}, {0, 1, 0}, {0.4, 0.2, 1.1});
    EXPECT_NEAR(e, 0.05, 1e-12);
}

TEST(AxisPositionError, MeasuredAtTheTrueAxisPointNearestTheCentroid) {
    // True axis: z axis through the origin. Estimate: through (0.1,0,0), tilted in the x-z plane
    // by 45 deg: it passes x = 0.1 + z. The centroid projects to z = 0.2 on the true axis; the
    // point (0,0,0.2) is at distance |0.1 + 0.2 - 0| * cos(45 deg) from the estimated line.
    const double e =
        axis_position_error({0.1, 0, 0}, {1, 0, 1}, {0, 0, 0}, {0, 0, 1}, {0.5, 0.3, 0.2});
    EXPECT_NEAR(e, 0.3 / std::sqrt(2.0), 1e-12);
    // Same lines, centroid at z = -0.1: the lines cross there, so the error is zero.
    EXPECT_NEAR(axis_position_error({0.1, 0, 0}, {1, 0, 1}, {0, 0, 0}, {0, 0, 1}, {1, 1, -0.1}),
                0.0, 1e-12);
}

TEST(JointValueError, RelativeToFirstFrameInDegrees) {
    // Absolute offsets differ (1.0 vs 0.2 rad) but the motion since frame 0 is the same except
    // for frame 2, which is 0.01 rad off: RMSE = sqrt(0.01^2 / 3).
    const std::vector<double> truth{0.2, 0.3, 0.4};
    const std::vector<double> est{1.0, 1.1, 1.21};
    const ValueError e = joint_value_error(est, {0, 0, 1}, truth, {0, 0, 1}, JointType::Revolute);
    EXPECT_EQ(e.frames, 3);
    EXPECT_FALSE(e.sign_flipped);
    EXPECT_NEAR(e.rmse, std::sqrt(0.01 * 0.01 / 3.0) * 180.0 / M_PI, 1e-9);
}

TEST(JointValueError, OppositeAxisFlipsTheSignAndPrismaticIsInMillimetres) {
    const std::vector<double> truth{0.0, 0.1, 0.2};
    const std::vector<double> est{0.5, 0.4, 0.3};  // same motion seen along -axis
    const ValueError e = joint_value_error(est, {-1, 0, 0}, truth, {1, 0, 0}, JointType::Prismatic);
    EXPECT_TRUE(e.sign_flipped);
    EXPECT_NEAR(e.rmse, 0.0, 1e-9);
    // Without the flip (same axis) the error is the full mismatch: frames differ by 0, 0.2, 0.4 m.
    const ValueError f = joint_value_error(est, {1, 0, 0}, truth, {1, 0, 0}, JointType::Prismatic);
    EXPECT_NEAR(f.rmse, std::sqrt((0.04 + 0.16) / 3.0) * 1000.0, 1e-9);
}

TEST(JointValueError, SkipsNonFiniteFramesAndShorterSeries) {
    const double nan = std::nan("");
    const ValueError e = joint_value_error({0.0, nan, 0.3, 9.0}, {0, 0, 1}, {0.0, 0.1, 0.2},
                                           {0, 0, 1}, JointType::Prismatic);
    EXPECT_EQ(e.frames, 2);
    EXPECT_NEAR(e.rmse, std::sqrt(0.01 / 2.0) * 1000.0, 1e-9);
    EXPECT_TRUE(
        std::isnan(joint_value_error({}, {0, 0, 1}, {0.0}, {0, 0, 1}, JointType::Revolute).rmse));
}

// A body first seen at frame 2: no estimated value before (NaN). The error is taken relative
// to frame 2 in both series, over frames 2-4: the estimate's motion since frame 2 is 0.1, 0.25
// rad against the truth's 0.1, 0.2; RMSE = sqrt(0.05^2 / 3). Relative to frame 0 of the truth
// (0.5 rad earlier) it would have been about 0.5 rad.
TEST(JointValueError, EstimateThatStartsLateIsTakenFromItsFirstFrame) {
    const double nan = std::nan("");
    const std::vector<double> truth{0.0, 0.25, 0.5, 0.6, 0.7};
    const std::vector<double> est{nan, nan, 0.0, 0.1, 0.25};
    const ValueError e = joint_value_error(est, {0, 0, 1}, truth, {0, 0, 1}, JointType::Revolute);
    EXPECT_EQ(e.first_frame, 2);
    EXPECT_EQ(e.frames, 3);
    EXPECT_NEAR(e.rmse, std::sqrt(0.05 * 0.05 / 3.0) * 180.0 / M_PI, 1e-9);
    const ValueError none = joint_value_error({nan, nan}, {0, 0, 1}, {0.0, 0.1}, {0, 0, 1},
                                              JointType::Revolute);
    EXPECT_TRUE(std::isnan(none.rmse));
    EXPECT_EQ(none.first_frame, -1);
    EXPECT_EQ(none.frames, 0);
}

}  // namespace
}  // namespace articulate::eval
