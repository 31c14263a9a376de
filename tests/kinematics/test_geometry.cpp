// Circle and line fits against exact geometry and an independent circumcircle formula.
#include <gtest/gtest.h>

#include <random>

#include "articulate/kinematics/circle_fit.hpp"
#include "articulate/kinematics/line_fit.hpp"
#include "synthetic.hpp"

namespace articulate::kinematics {
namespace {

using test::kDeg;

std::vector<Eigen::Vector3d> arc(const Circle3& c, double from, double to, int n) {
    const Eigen::Vector3d u = c.normal.unitOrthogonal(), v = c.normal.cross(u);
    std::vector<Eigen::Vector3d> p;
    for (double t : test::linspace(from, to, n))
        p.push_back(c.centre + c.radius * (std::cos(t) * u + std::sin(t) * v));
    return p;
}

TEST(CircleThrough, MatchesEquidistanceOracle) {
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int k = 0; k < 20; ++k) {
        const Eigen::Vector3d a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)),
            c(u(rng), u(rng), u(rng));
        const auto circle = circle_through(a, b, c);
        ASSERT_TRUE(circle);
        // Oracle: the centre is equidistant from the three points and lies in their plane.
        EXPECT_NEAR((a - circle->centre).norm(), circle->radius, 1e-9);
        EXPECT_NEAR((b - circle->centre).norm(), circle->radius, 1e-9);
        EXPECT_NEAR((c - circle->centre).norm(), circle->radius, 1e-9);
        EXPECT_NEAR(circle->normal.dot(circle->centre - a), 0.0, 1e-9);
    }
    EXPECT_FALSE(circle_through({0, 0, 0}, {1, 1, 1}, {2, 2, 2}));
}

TEST(CircleFit, ExactPartialArcsRecovered) {
    const Circle3 truth{{0.3, -0.2, 1.7}, Eigen::Vector3d(0.2, 1.0, -0.1).normalized(), 0.45};
    for (double span_deg : {20.0, 45.0, 90.0, 300.0}) {
        const auto pts = arc(truth, 0.3, 0.3 + span_deg * kDeg, 60);
        const CircleFitResult r = fit_circle(pts, CircleFitConfig{});
        ASSERT_TRUE(r.ok) << r.message;
        EXPECT_LT((r.circle.centre - truth.centre).norm(), 1e-9) << span_deg;
        EXPECT_LT(test::axis_angle_deg(r.circle.normal, truth.normal) * kDeg, 1e-9) << span_deg;
        EXPECT_NEAR(r.circle.radius, truth.radius, 1e-9);
        EXPECT_NEAR(r.arc_angle, span_deg * kDeg, 1e-9);
        EXPECT_EQ(r.num_inliers, 60);
    }
}

TEST(CircleFit, OutliersAndNaNsIgnored) {
    const Circle3 truth{{0.0, 0.0, 2.0}, Eigen::Vector3d::UnitY(), 0.3};
    auto pts = arc(truth, 0.0, 60.0 * kDeg, 50);
    pts[5] += Eigen::Vector3d(0.2, 0.1, 0.0);
    pts[17] += Eigen::Vector3d(-0.1, 0.3, 0.05);
    pts[30] = Eigen::Vector3d::Constant(std::nan(""));
    const CircleFitResult r = fit_circle(pts, CircleFitConfig{});
    ASSERT_TRUE(r.ok);
    EXPECT_EQ(r.num_inliers, 47);
    EXPECT_FALSE(r.inliers[5]);
    EXPECT_FALSE(r.inliers[30]);
    EXPECT_LT((r.circle.centre - truth.centre).norm(), 1e-9);
}

TEST(CircleFit, DegenerateInputFailsCleanly) {
    EXPECT_FALSE(fit_circle({{0, 0, 0}, {1, 0, 0}}, CircleFitConfig{}).ok);
    std::vector<Eigen::Vector3d> line;
    for (int i = 0; i < 10; ++i) line.emplace_back(0.1 * i, 0.0, 1.0);
    EXPECT_FALSE(fit_circle(line, CircleFitConfig{}).ok);
}

TEST(LineFit, ExactLineWithOutliers) {
    const Eigen::Vector3d p(0.1, 0.2, 1.5), a = Eigen::Vector3d(1.0, -0.3, 0.2).normalized();
    std::vector<Eigen::Vector3d> pts;
    for (double s : test::linspace(0.0, 0.4, 40)) pts.push_back(p + s * a);
    pts[3] += Eigen::Vector3d(0.0, 0.2, 0.0);
    const LineFitResult r = fit_line(pts, LineFitConfig{});
    ASSERT_TRUE(r.ok);
    EXPECT_EQ(r.num_inliers, 39);
    EXPECT_LT(test::axis_angle_deg(r.line.direction, a) * kDeg, 1e-9);
    EXPECT_LT(r.line.distance(p), 1e-9);
}

}  // namespace
}  // namespace articulate::kinematics
