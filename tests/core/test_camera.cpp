#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "articulate/core/camera.hpp"

namespace articulate {
namespace {

TEST(PinholeCamera, ProjectBackProjectRoundTrip) {
    const PinholeCamera cam;  // 640x480, f = 525
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0.0, 639.0), v(0.0, 479.0), z(0.3, 5.0);
    for (int i = 0; i < 200; ++i) {
        const Eigen::Vector2d px(u(rng), v(rng));
        const double depth = z(rng);
        const Eigen::Vector3d p = cam.back_project(px, depth);
        EXPECT_DOUBLE_EQ(p.z(), depth);
        const auto back = cam.project(p);
        ASSERT_TRUE(back.has_value());
        EXPECT_LT((*back - px).norm(), 1e-9);
    }
}

TEST(PinholeCamera, PrincipalPointAndBehindCamera) {
    const PinholeCamera cam;
    const auto c = cam.project({0.0, 0.0, 2.0});
    ASSERT_TRUE(c);
    EXPECT_DOUBLE_EQ(c->x(), 319.5);
    EXPECT_DOUBLE_EQ(c->y(), 239.5);
    // One metre right at one metre depth lands f pixels right of the centre.
    EXPECT_DOUBLE_EQ(cam.project({1.0, 0.0, 1.0})->x(), 319.5 + 525.0);
    EXPECT_FALSE(cam.project({0.0, 0.0, 0.0}));
    EXPECT_FALSE(cam.project({0.0, 0.0, -1.0}));
    EXPECT_FALSE(cam.project({std::nan(""), 0.0, 1.0}));
}

TEST(PinholeCamera, InImageBoundsAndValidity) {
    PinholeCamera cam;
    EXPECT_TRUE(cam.in_image({0.0, 0.0}));
    EXPECT_TRUE(cam.in_image({639.4, 479.4}));
    EXPECT_FALSE(cam.in_image({639.6, 10.0}));
    EXPECT_FALSE(cam.in_image({-0.6, 10.0}));
    std::string why;
    EXPECT_TRUE(cam.is_valid(&why));
    cam.fx = 0.0;
    EXPECT_FALSE(cam.is_valid(&why));
    EXPECT_NE(why.find("focal"), std::string::npos);
    cam = PinholeCamera{};
    cam.width = -1;
    EXPECT_FALSE(cam.is_valid(&why));
    EXPECT_TRUE((cam.K() * Eigen::Vector3d(0, 0, 1)).isApprox(Eigen::Vector3d(319.5, 239.5, 1)));
}

TEST(PinholeCamera, ValidDepth) {
    EXPECT_TRUE(valid_depth(1.0f));
    EXPECT_FALSE(valid_depth(0.0f));
    EXPECT_FALSE(valid_depth(-1.0f));
    EXPECT_FALSE(valid_depth(std::nanf("")));
    EXPECT_FALSE(valid_depth(INFINITY));
}

}  // namespace
}  // namespace articulate
