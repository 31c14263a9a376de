// Circle and line fits against exact geometry and an independent circumcircle formula.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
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

/// The oracle: every direction's atan2, sorted, the largest difference of neighbours wrapping
/// around (the revolute hypothesis's arc before swept_angle).
double swept_angle_by_atan2(const std::vector<Eigen::Vector2d>& v) {
    if (v.size() < 2) return 0.0;
    std::vector<double> a;
    for (const Eigen::Vector2d& x : v) a.push_back(std::atan2(x.y(), x.x()));
    std::sort(a.begin(), a.end());
    double gap = a.front() + 2.0 * std::numbers::pi - a.back();
    for (size_t k = 1; k < a.size(); ++k) gap = std::max(gap, a[k] - a[k - 1]);
    return 2.0 * std::numbers::pi - gap;
}

TEST(SweptAngle, MatchesSortedAtan2) {
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::normal_distribution<double> noise(0.0, 1.0);
    int cases = 0;
    for (int n : {2, 3, 5, 20, 200})
        for (double spread : {1e-9, 1e-3, 0.3, 1.5, 3.0, 3.2, 5.0, 6.2, 2.0 * std::numbers::pi})
            for (int rep = 0; rep < 20; ++rep) {
                // Directions over an arc of `spread` from a random start, radii 1e-3 to 10,
                // some repeated exactly, some nudged by rounding-sized noise.
                const double start = 2.0 * std::numbers::pi * unit(rng);
                std::vector<Eigen::Vector2d> v;
                for (int k = 0; k < n; ++k) {
                    const double t = start + spread * unit(rng);
                    const double r = std::pow(10.0, 4.0 * unit(rng) - 3.0);
                    const Eigen::Vector2d x(r * std::cos(t), r * std::sin(t));
                    v.push_back(x);
                    if (k % 7 == 3) v.push_back(x);
                    if (k % 11 == 5) v.push_back(Eigen::Vector2d(x * (1.0 + 1e-16 * noise(rng))));
                }
                EXPECT_NEAR(swept_angle(v), swept_angle_by_atan2(v), 1e-12)
                    << "n " << n << " spread " << spread;
                ++cases;
            }
    EXPECT_EQ(cases, 5 * 9 * 20);
    // One direction at two lengths: the diamond angles may differ in the last bit, with a cross
    // product of either sign or zero; the arc is nothing, not the whole circle.
    for (int k = 0; k < 2000; ++k) {
        const double t = 2.0 * std::numbers::pi * unit(rng);
        const Eigen::Vector2d d(std::cos(t), std::sin(t));
        const std::vector<Eigen::Vector2d> v{(0.1 + unit(rng)) * d, (0.1 + 5.0 * unit(rng)) * d};
        EXPECT_LT(swept_angle(v), 1e-12) << t;
        EXPECT_LT(swept_angle_by_atan2(v), 1e-12) << t;
    }
    // Exact cases: the axes, opposite pairs, a half circle, one direction, the zero vector.
    using V = std::vector<Eigen::Vector2d>;
    const double pi = std::numbers::pi;
    EXPECT_NEAR(swept_angle(V{{1, 0}, {0, 1}, {-1, 0}, {0, -1}}), 1.5 * pi, 1e-15);
    EXPECT_NEAR(swept_angle(V{{1, 0}, {-1, 0}}), pi, 1e-15);
    EXPECT_NEAR(swept_angle(V{{0, -2}, {0, 3}}), pi, 1e-15);
    EXPECT_NEAR(swept_angle(V{{1, 1}, {-1, 1}, {-1, -1}}), pi, 1e-15);
    EXPECT_EQ(swept_angle(V{{2, 1}, {4, 2}, {1, 0.5}}), 0.0);
    EXPECT_EQ(swept_angle(V{{1, 0}}), 0.0);
    EXPECT_EQ(swept_angle(V{}), 0.0);
    EXPECT_NEAR(swept_angle(V{{0, 0}, {0, 1}}), 0.5 * pi, 1e-15);  // zero: direction 0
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
