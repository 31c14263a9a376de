#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "articulate/eval/separation_study.hpp"

namespace articulate::eval {
namespace {

TEST(SeparationStudy, BodiesSeparatedUsesMajorityLabels) {
    EXPECT_TRUE(bodies_separated({0, 0, 1, 1, 1}, {0, 0, 1, 1, 1}));
    EXPECT_TRUE(bodies_separated({0, 2, 0, 3, 3, 0}, {0, 0, 0, 1, 1, 1}));
    EXPECT_FALSE(bodies_separated({0, 0, 0, 0}, {0, 0, 1, 1}));
    EXPECT_FALSE(bodies_separated({0, 0, -1, -1}, {0, 0, 1, 1}));  // dropped is not separated
}

TEST(SeparationStudy, NoiselessTracksFollowTheExactMotionUpToQuantisation) {
    SeparationConfig c;
    const TwoBodyTracks t = make_two_body_tracks(RelativeMotion::Translation, 0.05, 0.0, c, 3);
    ASSERT_EQ(t.tracks.num_features(), 2 * c.features_per_body);
    // Depth is quantised by the disparity step: at 1.5 m one step is z^2 / (f b) / 8 ~ 6.5 mm,
    // so a still point may be off by half of it but does not change over frames.
    const double half_step = 1.6 * 1.6 / (575.0 * 0.075) * 0.125 / 2 + 1e-6;
    for (int f = 0; f < t.tracks.num_features(); ++f) {
        const Eigen::Vector3f p0 = t.tracks.at(f, 0).point;
        const Eigen::Vector3f p1 = t.tracks.at(f, c.frames - 1).point;
        EXPECT_LT(std::abs(p0.z() - c.distance), 0.03 + half_step);
        const double moved = (p1 - p0).norm();
        if (t.truth[f] == 0) {
            EXPECT_NEAR(moved, 0.0, 1e-6);
        } else {
            EXPECT_NEAR(moved, 0.05, 1e-3);  // the sideways move scales x and z alike
        }
    }
}

TEST(SeparationStudy, NoiselessThresholdsRespectTheRigidityBound) {
    // No pair distance changes by more than the relative motion (triangle inequality), so the
    // greedy segmentation cannot separate before the motion reaches the threshold at the
    // bodies' depth; a motion of twice that plus a quantisation step moves every feature off
    // its median position. Both for Katz's fixed threshold and the default depth-scaled one.
    for (const double reference_depth : {0.0, 2.4}) {
        SeparationConfig c;
        c.disparity_sigmas = {0.0};
        c.trials = 1;
        c.features_per_body = 25;
        c.frames = 12;
        c.translation_step = 0.005;
        c.max_translation = 0.06;
        c.rotation_step_deg = 2.0;
        c.max_rotation_deg = 90.0;
        c.greedy.epsilon_reference_depth = reference_depth;
        const auto epsilon_at = [&](double z) {
            const segmentation::GreedyConfig& g = c.greedy;
            if (g.epsilon_reference_depth <= 0.0) return g.epsilon_motion;
            const double s = z / g.epsilon_reference_depth;
            return std::max(g.epsilon_min, g.epsilon_motion * s * s);
        };
        // The faces lie at the working distance plus up to 3 cm of relief.
        const double eps_lo = epsilon_at(c.distance), eps_hi = epsilon_at(c.distance + 0.03);
        const SeparationResult r = run_separation_study(c);
        ASSERT_TRUE(r.ok) << r.message;
        ASSERT_EQ(r.rows.size(), 1u);
        EXPECT_GE(r.rows[0].translation_cm, eps_lo * 100.0) << reference_depth;
        EXPECT_LE(r.rows[0].translation_cm, 2 * eps_hi * 100.0 + 1.0) << reference_depth;
        // Rotation about the body's centre: no feature is farther than sqrt(0.1^2 + 0.1^2) m
        // from the axis, so none moves by epsilon before the turn reaches epsilon / r_max.
        const double r_max = std::sqrt(0.1 * 0.1 + 0.1 * 0.1);
        EXPECT_GE(r.rows[0].rotation_deg, eps_lo / r_max * 180.0 / M_PI) << reference_depth;
        EXPECT_LE(r.rows[0].rotation_deg, 90.0);
        EXPECT_NE(to_markdown(r).find("| 0.0000 |"), std::string::npos) << to_markdown(r);
    }
}

TEST(SeparationStudy, InvalidConfigIsReported) {
    SeparationConfig c;
    c.disparity_sigmas = {-1.0};
    const SeparationResult r = run_separation_study(c);
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.message.find("disparity_sigmas"), std::string::npos);
}

}  // namespace
}  // namespace articulate::eval
