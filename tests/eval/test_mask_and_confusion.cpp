#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "articulate/eval/evidence.hpp"
#include "articulate/eval/mask_metrics.hpp"
#include "articulate/eval/type_confusion.hpp"

namespace articulate::eval {
namespace {

TEST(MaskScore, OverlappingRectangles) {
    // Truth: 10x10 square at (0,0); estimate: 10x5 rectangle shifted right by 5 px.
    cv::Mat truth = cv::Mat::zeros(20, 20, CV_8UC1), est = cv::Mat::zeros(20, 20, CV_8UC1);
    truth(cv::Rect(0, 0, 10, 10)).setTo(1);
    est(cv::Rect(5, 0, 10, 5)).setTo(255);
    const MaskScore s = score_mask(est, truth);
    EXPECT_EQ(s.true_positive, 25);
    EXPECT_EQ(s.false_positive, 25);
    EXPECT_EQ(s.false_negative, 75);
    EXPECT_DOUBLE_EQ(s.precision(), 0.5);
    EXPECT_DOUBLE_EQ(s.recall(), 0.25);
    // F0.5 = 1.25 * 0.5 * 0.25 / (0.25 * 0.5 + 0.25) = 0.15625 / 0.375.
    EXPECT_NEAR(s.f05(), 0.15625 / 0.375, 1e-12);
}

TEST(MaskScore, FBetaLimits) {
    EXPECT_DOUBLE_EQ(f_beta(0.0, 0.0, 0.5), 0.0);
    EXPECT_DOUBLE_EQ(f_beta(1.0, 1.0, 0.5), 1.0);
    EXPECT_NEAR(f_beta(0.6, 0.3, 1.0), 2 * 0.18 / 0.9, 1e-12);  // F1 = harmonic mean
    EXPECT_THROW(score_mask(cv::Mat::zeros(2, 2, CV_8UC1), cv::Mat::zeros(3, 2, CV_8UC1)),
                 std::invalid_argument);
}

TEST(HullMask, FillsTheConvexHullOfThePixels) {
    const cv::Mat m = hull_mask({{2, 2}, {12, 2}, {12, 12}, {2, 12}, {7, 7}}, cv::Size(20, 20));
    EXPECT_EQ(cv::countNonZero(m), 11 * 11);
    EXPECT_EQ(cv::countNonZero(hull_mask({{1, 1}, {3, 3}}, cv::Size(5, 5))), 0);
}

TEST(TypeConfusion, CountsAndAccuracy) {
    TypeConfusion c;
    EXPECT_TRUE(std::isnan(c.accuracy()));
    c.add(JointType::Revolute, JointType::Revolute);
    c.add(JointType::Revolute, JointType::Prismatic);
    c.add(JointType::Prismatic, JointType::Prismatic);
    c.add_missing(JointType::Prismatic);
    EXPECT_EQ(c.total(), 4);
    EXPECT_EQ(c.correct(), 2);
    EXPECT_DOUBLE_EQ(c.accuracy(), 0.5);
    EXPECT_EQ(c.count(JointType::Prismatic, TypeConfusion::kMissing), 1);
    TypeConfusion d;
    d.add(JointType::Rigid, JointType::Rigid);
    d += c;
    EXPECT_EQ(d.total(), 5);
    EXPECT_NE(d.to_markdown().find("| revolute | 0 | 1 | 1 | 0 | 0 |"), std::string::npos)
        << d.to_markdown();
}

}  // namespace
}  // namespace articulate::eval
