// fit_joint on exact synthetic joint motion (parameters to 1e-9), with Kinect-style noise
// (stated bounds), without motion, with free motion, and on unusable input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <optional>
#include <random>

#include "articulate/kinematics/joint_fit.hpp"
#include "synthetic.hpp"

namespace articulate::kinematics {
namespace {

using test::kDeg;
using test::Traj;
using Motion = std::vector<Pose, Eigen::aligned_allocator<Pose>>;

/// Exact data: the model selection is told the noise is 1 mm, so that a 20 deg arc at 0.4 m
/// (sagitta 6 mm) is evidence of a circle. (With the Kinect default of 5 mm, 50 points on that
/// arc are rightly not enough to rule out a straight line.)
JointFitConfig exact_config() {
    JointFitConfig c;
    c.noise_sigma = 0.001;
    c.inlier_threshold = 0.003;
    c.keyframe_motion = 0.001;
    return c;
}

double sum(const JointTypeProbabilities& p) { return std::accumulate(p.p.begin(), p.p.end(), 0.0); }

Motion revolute_motion(const Eigen::Vector3d& a, const Eigen::Vector3d& p,
                       const std::vector<double>& angles) {
    Motion m;
    for (double q : angles) m.push_back(test::rotation_about(a, p, q));
    return m;
}

void expect_values(const std::vector<double>& got, const std::vector<double>& truth, double tol) {
    ASSERT_EQ(got.size(), truth.size());
    for (size_t t = 0; t < truth.size(); ++t) EXPECT_NEAR(got[t], truth[t], tol) << "frame " << t;
}

TEST(JointFit, RevoluteSingleTrajectoryExact) {
    const Eigen::Vector3d a = Eigen::Vector3d(0.1, 1.0, 0.05).normalized(), p(0.2, 0.0, 1.8);
    const Eigen::Vector3d x0 = p + 0.4 * a.unitOrthogonal();
    for (double span : {20.0, 45.0, 90.0}) {
        const auto angles = test::linspace(0.0, span * kDeg, 50);
        const auto trajs = test::apply_motion({x0}, revolute_motion(a, p, angles));
        const JointFitResult r = fit_joint(trajs, exact_config());
        ASSERT_TRUE(r.ok) << r.message;
        EXPECT_EQ(r.type, JointType::Revolute) << span;
        EXPECT_LT(test::axis_angle_deg(r.axis, a) * kDeg, 1e-9);
        EXPECT_LT(test::line_distance(r.origin, r.axis, p, a), 1e-9);
        EXPECT_LT((r.origin - (p + a.dot(x0 - p) * a)).norm(), 1e-9);  // axis point nearest x0
        EXPECT_NEAR(r.radius, 0.4, 1e-9);
        EXPECT_NEAR(r.travel, 0.4 * span * kDeg, 1e-9);
        expect_values(r.values, angles, 1e-9);
        EXPECT_NEAR(sum(r.probabilities), 1.0, 1e-12);
        EXPECT_DOUBLE_EQ(r.confidence, r.probabilities[JointType::Revolute]);
        // From 45 deg on, the arc bends off any line by more than the 3 mm inlier threshold
        // (at 20 deg, 84 % of it lies within): the prismatic hypothesis falls short on its
        // line, skips the displacement test and is out of the selection.
        if (span < 45.0) continue;
        const size_t prismatic = static_cast<size_t>(JointType::Prismatic);
        EXPECT_LT(r.fitness[prismatic], exact_config().min_fitness) << span;
        EXPECT_EQ(r.bic[prismatic], std::numeric_limits<double>::infinity()) << span;
        EXPECT_EQ(r.probabilities[JointType::Prismatic], 0.0) << span;
        // The point leaves its rest position: the rigid hypothesis is out too, its likelihood
        // not computed.
        const size_t rigid = static_cast<size_t>(JointType::Rigid);
        EXPECT_LT(r.fitness[rigid], exact_config().min_fitness) << span;
        EXPECT_EQ(r.bic[rigid], std::numeric_limits<double>::infinity()) << span;
    }
}

TEST(JointFit, RevoluteDoorFeaturesExact) {
    // A door 0.5 m wide, 0.7 m high, hinged on a vertical (camera -y) axis 2 m away.
    std::mt19937 rng(4);
    const Eigen::Vector3d a = -Eigen::Vector3d::UnitY(), p(-0.3, 0.0, 2.0);
    const auto features =
        test::patch(p + Eigen::Vector3d(0.05, -0.35, 0.0), {0.5, 0, 0}, {0, 0.7, 0}, 30, rng);
    const auto angles = test::linspace(0.0, 40.0 * kDeg, 60);
    const JointFitResult r =
        fit_joint(test::apply_motion(features, revolute_motion(a, p, angles)), JointFitConfig{});
    ASSERT_TRUE(r.ok);
    EXPECT_EQ(r.type, JointType::Revolute);
    EXPECT_GT(r.confidence, 0.99);
    EXPECT_LT(test::axis_angle_deg(r.axis, a) * kDeg, 1e-9);
    EXPECT_LT(test::line_distance(r.origin, r.axis, p, a), 1e-9);
    EXPECT_EQ(r.num_trajectories, JointFitConfig{}.max_trajectories);
    // The hinge refinement takes the fit's 24 (max_hinge_trajectories), none off the hinge;
    // with up to 100 it takes all 30.
    EXPECT_TRUE(r.axis_refined);
    EXPECT_EQ(r.num_hinge_trajectories, JointFitConfig{}.max_hinge_trajectories);
    EXPECT_EQ(r.num_trajectories_off_hinge, 0);
    expect_values(r.values, angles, 1e-9);
    JointFitConfig wide;
    wide.max_hinge_trajectories = 100;
    const JointFitResult all =
        fit_joint(test::apply_motion(features, revolute_motion(a, p, angles)), wide);
    EXPECT_EQ(all.num_hinge_trajectories, 30);
    EXPECT_LT(test::line_distance(all.origin, all.axis, p, a), 1e-9);
}

// The book's cover: a feature near the hinge is tracked through all 60 frames while the
// cover's 20 others are lost after 24 (the cover turned away). The fit takes all 21 (the
// reference length is the third longest track, not the longest: that took the one alone).
TEST(JointFit, OneLongTrackDoesNotExcludeTheBodysOthers) {
    std::mt19937 rng(5);
    const Eigen::Vector3d a = -Eigen::Vector3d::UnitY(), p(-0.3, 0.0, 2.0);
    auto features =
        test::patch(p + Eigen::Vector3d(0.05, -0.2, 0.0), {0.3, 0, 0}, {0, 0.4, 0}, 20, rng);
    features.push_back(p + Eigen::Vector3d(0.01, -0.1, 0.0));  // 1 cm from the hinge
    const auto angles = test::linspace(0.0, 50.0 * kDeg, 60);
    auto trajs = test::apply_motion(features, revolute_motion(a, p, angles));
    const Eigen::Vector3d nan = Eigen::Vector3d::Constant(std::nan(""));
    for (size_t i = 0; i + 1 < trajs.size(); ++i)
        for (size_t t = 24; t < trajs[i].size(); ++t) trajs[i][t] = nan;
    const JointFitResult r = fit_joint(trajs, JointFitConfig{});
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_EQ(r.num_trajectories, 21);
    EXPECT_EQ(r.type, JointType::Revolute);
    EXPECT_LT(test::axis_angle_deg(r.axis, a), 0.01);
    EXPECT_LT(test::line_distance(r.origin, r.axis, p, a), 1e-4);
}

TEST(JointFit, PrismaticExact) {
    std::mt19937 rng(6);
    const Eigen::Vector3d a = Eigen::Vector3d(0.2, 0.1, -1.0).normalized();
    const auto features = test::patch({-0.2, 0.1, 1.6}, {0.4, 0, 0}, {0, 0.1, 0.05}, 15, rng);
    const auto q = test::linspace(0.0, 0.3, 40);
    Motion m;
    for (double s : q) m.push_back(test::translation_along(a, s));
    const JointFitResult r = fit_joint(test::apply_motion(features, m), JointFitConfig{});
    ASSERT_TRUE(r.ok);
    EXPECT_EQ(r.type, JointType::Prismatic);
    EXPECT_LT(test::axis_angle_deg(r.axis, a) * kDeg, 1e-9);
    EXPECT_GT(r.axis.dot(a), 0.0);  // the largest excursion is positive
    EXPECT_NEAR(r.travel, 0.3, 1e-9);
    expect_values(r.values, q, 1e-9);
    // On their lines and on the common displacement: every observation is an inlier.
    EXPECT_EQ(r.fitness[static_cast<size_t>(JointType::Prismatic)], 1.0);
    EXPECT_TRUE(std::isfinite(r.bic[static_cast<size_t>(JointType::Prismatic)]));
}

TEST(JointFit, NoMotionIsRigid) {
    std::mt19937 rng(8);
    const auto features = test::patch({-0.2, -0.2, 1.8}, {0.4, 0, 0}, {0, 0.4, 0}, 20, rng);
    const auto exact = test::apply_motion(features, Motion(50, Pose::Identity()));
    const JointFitResult r = fit_joint(exact, JointFitConfig{});
    ASSERT_TRUE(r.ok);
    EXPECT_EQ(r.type, JointType::Rigid);
    EXPECT_GT(r.confidence, 0.99);
    for (double v : r.values) EXPECT_EQ(v, 0.0);
    EXPECT_EQ(r.fitness[static_cast<size_t>(JointType::Rigid)], 1.0);
    EXPECT_TRUE(std::isfinite(r.bic[static_cast<size_t>(JointType::Rigid)]));
    // With Kinect depth quantisation and jitter the body still does not move: rigid.
    for (int seed = 0; seed < 3; ++seed) {
        std::mt19937 noise(static_cast<unsigned>(seed));
        const JointFitResult n = fit_joint(test::kinect_measure(exact, noise), JointFitConfig{});
        EXPECT_EQ(n.type, JointType::Rigid) << seed;
        EXPECT_NEAR(sum(n.probabilities), 1.0, 1e-12);
    }
    // A single point at rest (a 3-column log without motion).
    std::mt19937 noise(9);
    const JointFitResult one = fit_joint(test::kinect_measure({exact[0]}, noise), JointFitConfig{});
    EXPECT_EQ(one.type, JointType::Rigid);
}

/// A door of 30 features on a 0.5 x 0.7 m patch turned by `span` deg over 60 frames about a
/// near-vertical axis 2 m away, measured with Kinect-style depth quantisation.
struct NoisyDoor {
    const Eigen::Vector3d axis = Eigen::Vector3d(0.05, -1.0, 0.02).normalized(),
                          point{-0.3, 0.0, 2.0};
    std::vector<Eigen::Vector3d> features;
    std::vector<Traj> trajectories;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    /// frames: over which the door turns by span [deg]. With jitter_deg > 0, each frame's
    /// points are first moved by one random rigid motion (jitter_deg about each axis through
    /// the door's centre, jitter_m along each): an error common to the frame, as the parent's
    /// pose error of a frame is to the child's features.
    NoisyDoor(double span, unsigned seed, int frames = 60, double jitter_deg = 0.0,
              double jitter_m = 0.0) {
        std::mt19937 rng(seed);
        features = test::patch(point + Eigen::Vector3d(0.05, -0.35, 0.0), {0.5, 0, 0}, {0, 0.7, 0},
                               30, rng);
        for (const auto& f : features) centroid += f;
        centroid /= static_cast<double>(features.size());
        std::vector<Traj> exact = test::apply_motion(
            features, revolute_motion(axis, point, test::linspace(0.0, span * kDeg, frames)));
        if (jitter_deg > 0.0) {
            std::normal_distribution<double> turn(0.0, jitter_deg * kDeg), shift(0.0, jitter_m);
            for (size_t t = 0; t < exact.front().size(); ++t) {
                const Eigen::Matrix3d R = (Eigen::AngleAxisd(turn(rng), Eigen::Vector3d::UnitX()) *
                                           Eigen::AngleAxisd(turn(rng), Eigen::Vector3d::UnitY()) *
                                           Eigen::AngleAxisd(turn(rng), Eigen::Vector3d::UnitZ()))
                                              .toRotationMatrix();
                const Eigen::Vector3d d(shift(rng), shift(rng), shift(rng));
                for (Traj& tr : exact) tr[t] = centroid + R * (tr[t] - centroid) + d;
            }
        }
        trajectories = test::kinect_measure(exact, rng);
    }
};

TEST(JointFit, RevoluteUnderKinectNoiseWithinTargets) {
    // Targets of the project: axis angle error < 2 deg, axis position error < 1 cm for doors
    // opened 30-60 deg at 1.8-2.2 m, 30 features, 60 frames, Kinect-style depth quantisation.
    for (double span : {30.0, 60.0}) {
        for (unsigned seed = 1; seed <= 3; ++seed) {
            const NoisyDoor door(span, seed);
            const Eigen::Vector3d &a = door.axis, &p = door.point;
            const JointFitResult r = fit_joint(door.trajectories, JointFitConfig{});
            ASSERT_EQ(r.type, JointType::Revolute) << span << " " << seed;
            EXPECT_LT(test::axis_angle_deg(r.axis, a), 2.0) << span << " " << seed;
            EXPECT_LT(test::axis_position_error(p, a, r.origin, r.axis, door.centroid), 0.01)
                << span << " " << seed;
            EXPECT_NEAR(r.values.back(), span * kDeg, 2.0 * kDeg);
        }
    }
}

/// Errors of fitted hinges against their spreads, over draws of the noise: the errors are as
/// large as the spread says when their root mean square lies within a factor 2 of the
/// spread's, and a calibrated spread of a two-dimensional error holds 98 % within twice its RMS.
struct SpreadCalibration {
    double angle2 = 0, angle_std2 = 0, pos2 = 0, pos_std2 = 0;
    int angle_within = 0, pos_within = 0, draws = 0;
    void add(const JointFitResult& r, const Eigen::Vector3d& axis, const Eigen::Vector3d& point,
             const Eigen::Vector3d& centroid) {
        const double angle = test::axis_angle_deg(r.axis, axis) * kDeg;
        const double pos = test::axis_position_error(point, axis, r.origin, r.axis, centroid);
        angle2 += angle * angle;
        angle_std2 += r.axis_std * r.axis_std;
        pos2 += pos * pos;
        pos_std2 += r.origin_std * r.origin_std;
        angle_within += angle <= 2.0 * r.axis_std;
        pos_within += pos <= 2.0 * r.origin_std;
        ++draws;
    }
    /// Prints the figures under `name` and checks them: ratios in (0.5, 2), and each error
    /// within twice its own spread in at least 20 of 24 draws (in proportion).
    void expect_calibrated(const char* name) const {
        const double angle_ratio = std::sqrt(angle2 / angle_std2);
        const double pos_ratio = std::sqrt(pos2 / pos_std2);
        std::printf(
            "%s: error / spread RMS: angle %.2f, position %.2f; within twice the spread: angle "
            "%d, position %d of %d\n",
            name, angle_ratio, pos_ratio, angle_within, pos_within, draws);
        EXPECT_GT(angle_ratio, 0.5) << name;
        EXPECT_LT(angle_ratio, 2.0) << name;
        EXPECT_GT(pos_ratio, 0.5) << name;
        EXPECT_LT(pos_ratio, 2.0) << name;
        EXPECT_GE(24 * angle_within, 20 * draws) << name;
        EXPECT_GE(24 * pos_within, 20 * draws) << name;
    }
};

// The hinge's spread (JointFitConfig::hinge_resamples) against the actual errors of the same
// doors under 24 draws of the Kinect noise (SpreadCalibration). Without resamples, no spread.
TEST(JointFit, HingeSpreadMatchesTheErrorUnderNoise) {
    JointFitConfig config;
    config.hinge_resamples = 32;
    for (double span : {30.0, 60.0}) {
        SpreadCalibration calibration;
        for (unsigned seed = 1; seed <= 24; ++seed) {
            const NoisyDoor door(span, 100 + seed);
            const JointFitResult r = fit_joint(door.trajectories, config);
            ASSERT_EQ(r.type, JointType::Revolute) << span << " " << seed;
            ASSERT_TRUE(std::isfinite(r.axis_std) && r.axis_std > 0.0) << span << " " << seed;
            ASSERT_TRUE(std::isfinite(r.origin_std) && r.origin_std > 0.0) << span << " " << seed;
            calibration.add(r, door.axis, door.point, door.centroid);
        }
        calibration.expect_calibrated(span < 45.0 ? "span 30 deg" : "span 60 deg");
    }
    // A turn of 0.5 rad without resamples: no spread.
    const JointFitResult none = fit_joint(NoisyDoor(0.5 / kDeg, 1).trajectories, JointFitConfig{});
    EXPECT_TRUE(std::isnan(none.axis_std));
    EXPECT_TRUE(std::isnan(none.origin_std));
}

// Errors common to every feature of a frame: the parent's pose error of the frame moves all of
// the child's features with it (in the parent's frame). A door turned by 30 deg over 15 frames,
// each frame's points moved by one small random rigid motion (0.7 deg about each axis through
// the door's centre, 1.5 mm along each) before the Kinect noise: 24 draws, the errors against
// the spread as above. A bootstrap over the features alone sees none of it: its spreads were
// half the errors (RMS ratios 1.97 and 1.50; 16 and 18 of 24 within twice the spread).
TEST(JointFit, HingeSpreadCoversErrorsCommonToAFrame) {
    JointFitConfig config;
    config.hinge_resamples = 32;
    config.test_free_motion = false;  // the jitter, not the hinge, is what this test is about
    SpreadCalibration calibration;
    for (unsigned seed = 1; seed <= 24; ++seed) {
        const NoisyDoor door(30.0, 200 + seed, 15, 0.7, 0.0015);
        const JointFitResult r = fit_joint(door.trajectories, config);
        ASSERT_EQ(r.type, JointType::Revolute) << seed;
        ASSERT_TRUE(std::isfinite(r.axis_std) && std::isfinite(r.origin_std)) << seed;
        calibration.add(r, door.axis, door.point, door.centroid);
    }
    calibration.expect_calibrated("common frame errors");
}

/// A drawer pulled 25 cm towards the camera (along the depth, where quantisation is worst):
/// 30 feature trajectories of 60 frames under Kinect noise.
const Eigen::Vector3d kDrawerAxis = Eigen::Vector3d(0.1, 0.05, -1.0).normalized();

std::vector<Traj> noisy_drawer(unsigned seed) {
    std::mt19937 rng(seed);
    const auto features = test::patch({-0.2, 0.1, 1.9}, {0.4, 0, 0}, {0, 0.12, 0}, 30, rng);
    Motion m;
    for (double s : test::linspace(0.0, 0.25, 60))
        m.push_back(test::translation_along(kDrawerAxis, s));
    return test::kinect_measure(test::apply_motion(features, m), rng);
}

TEST(JointFit, PrismaticUnderKinectNoiseWithinTargets) {
    const Eigen::Vector3d a = kDrawerAxis;
    for (unsigned seed = 1; seed <= 3; ++seed) {
        const JointFitResult r = fit_joint(noisy_drawer(seed), JointFitConfig{});
        ASSERT_EQ(r.type, JointType::Prismatic) << seed;
        EXPECT_LT(test::axis_angle_deg(r.axis, a), 2.0) << seed;
        EXPECT_NEAR(r.travel, 0.25, 0.02) << seed;
    }
}

// Tracks of a drawer start and end at different frames (re-detection, occlusion): a third of
// them is seen in the first half only, a third from the middle on. Their travels differ by
// half the stroke, yet every point moves by the same displacement in the frames it is seen.
TEST(JointFit, PrismaticWithPartialTrajectories) {
    const Eigen::Vector3d a = kDrawerAxis;
    for (unsigned seed = 1; seed <= 3; ++seed) {
        std::vector<Traj> trajs = noisy_drawer(seed);
        const Eigen::Vector3d nan = Eigen::Vector3d::Constant(std::nan(""));
        for (size_t i = 0; i < trajs.size(); ++i)
            for (size_t t = 0; t < trajs[i].size(); ++t)
                if ((i % 3 == 1 && t >= 30) || (i % 3 == 2 && t < 30)) trajs[i][t] = nan;
        const JointFitResult r = fit_joint(trajs, JointFitConfig{});
        ASSERT_EQ(r.type, JointType::Prismatic)
            << seed << " fitness " << r.fitness[1] << " " << r.fitness[2] << " bic " << r.bic[1]
            << " " << r.bic[2] << " radius " << r.radius;
        EXPECT_GT(r.fitness[static_cast<size_t>(JointType::Prismatic)], 0.9) << seed;
        EXPECT_LT(test::axis_angle_deg(r.axis, a), 2.0) << seed;
        EXPECT_NEAR(r.travel, 0.25, 0.02) << seed;
    }
}

// A small body slid 20 cm while turning 25 deg about its own centre: its features, within 2 cm
// of the centre, stay within the inlier threshold of straight parallel lines and of a common
// displacement, so the trajectories alone fit a prismatic joint. Its poses turn, which no
// prismatic joint does (JointFitConfig::max_prismatic_rotation): with the gate off it is typed
// prismatic, which shows the test can fail; with it, prismatic is not tested.
TEST(JointFit, TurningChildIsNotPrismatic) {
    std::mt19937 rng(12);
    const Eigen::Vector3d a = Eigen::Vector3d(1.0, 0.0, -0.3).normalized();
    const Eigen::Vector3d c(0.1, 0.05, 1.5), turn = Eigen::Vector3d(0.2, 1.0, 0.1).normalized();
    const auto features =
        test::patch(c - Eigen::Vector3d(0.012, 0.012, 0.0), {0.024, 0, 0}, {0, 0.024, 0}, 12, rng);
    Motion m;
    RigidTrajectory poses;
    const auto q = test::linspace(0.0, 1.0, 40);
    for (double s : q) {
        m.push_back(test::translation_along(a, 0.2 * s) *
                    test::rotation_about(turn, c, 25 * kDeg * s));
        poses.push_back(m.back());
    }
    const auto trajs = test::apply_motion(features, m);
    JointFitConfig ungated;
    ungated.max_prismatic_rotation = std::numeric_limits<double>::infinity();
    ungated.test_free_motion = false;
    const JointFitResult before = fit_joint(trajs, poses, ungated);
    ASSERT_TRUE(before.ok);
    EXPECT_EQ(before.type, JointType::Prismatic);
    JointFitConfig gated = ungated;
    gated.max_prismatic_rotation = JointFitConfig{}.max_prismatic_rotation;
    const JointFitResult r = fit_joint(trajs, poses, gated);
    ASSERT_TRUE(r.ok);
    EXPECT_NE(r.type, JointType::Prismatic);
    EXPECT_EQ(r.fitness[static_cast<size_t>(JointType::Prismatic)], 0.0);
    EXPECT_FALSE(std::isfinite(r.bic[static_cast<size_t>(JointType::Prismatic)]));
}

// The gate counts frames: a drawer whose poses are off by up to 20 deg in a tenth of its
// frames (bad fits), by under 3 deg elsewhere, is still prismatic.
TEST(JointFit, FewTurnedPosesLeaveADrawerPrismatic) {
    std::mt19937 rng(13);
    const std::vector<Traj> trajs = noisy_drawer(4);
    RigidTrajectory poses;
    std::uniform_real_distribution<double> small(-3 * kDeg, 3 * kDeg), large(15 * kDeg, 20 * kDeg);
    const auto q = test::linspace(0.0, 0.25, 60);
    for (size_t t = 0; t < q.size(); ++t) {
        const double wrong = t > 0 && t % 10 == 5 ? large(rng) : small(rng);
        Pose T = test::translation_along(kDrawerAxis, q[t]);
        T.linear() = Eigen::AngleAxisd(wrong, Eigen::Vector3d::UnitY()).toRotationMatrix();
        poses.push_back(T);
    }
    const JointFitResult r = fit_joint(trajs, poses, JointFitConfig{});
    ASSERT_TRUE(r.ok);
    EXPECT_EQ(r.type, JointType::Prismatic);
    EXPECT_LT(test::axis_angle_deg(r.axis, kDrawerAxis), 2.0);
}

TEST(JointFit, PosesGiveAxisAndValues) {
    // 7-column logs: the handle's full pose. The axis comes from the relative rotations.
    const Eigen::Vector3d a = Eigen::Vector3d(0.3, 0.1, 1.0).normalized(), p(0.5, -0.4, -0.2);
    const auto angles = test::linspace(0.0, 70.0 * kDeg, 30);
    RigidTrajectory poses;
    Pose T0 = Pose::Identity();
    T0.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()).toRotationMatrix();
    T0.translation() = p + 0.35 * a.unitOrthogonal();
    std::vector<Eigen::Vector3d> positions;
    for (double q : angles) {
        poses.push_back(test::rotation_about(a, p, q) * T0);
        positions.push_back(poses.T_camera_body.back().translation());
    }
    const JointFitResult r = fit_joint({positions}, poses, JointFitConfig{});
    ASSERT_EQ(r.type, JointType::Revolute);
    EXPECT_LT(test::axis_angle_deg(r.axis, a) * kDeg, 1e-9);
    EXPECT_LT(test::line_distance(r.origin, r.axis, p, a), 1e-9);
    expect_values(r.values, angles, 1e-9);
}

/// A wheel of 8 features at 1.5-3.6 cm from its axis, rolling at 0.125 rad per frame: 7.4 rad
/// in 60 frames; the fit of its trajectories with its poses where posed(t), the pose of frame
/// `wrong_at` turned `wrong_by` [rad] further about the axis (a bad fit).
template <class Posed>
JointFitResult fit_wheel(const Eigen::Vector3d& a, const Eigen::Vector3d& p,
                         const std::vector<double>& angles, Posed posed,
                         size_t wrong_at = ~size_t{0}, double wrong_by = 0.0) {
    const Eigen::Vector3d e1 = a.unitOrthogonal(), e2 = a.cross(e1);
    std::vector<Eigen::Vector3d> features;
    for (int i = 0; i < 8; ++i)
        features.push_back(p +
                           (0.015 + 0.003 * i) * (std::cos(0.8 * i) * e1 + std::sin(0.8 * i) * e2));
    const auto motion = revolute_motion(a, p, angles);
    RigidTrajectory poses;
    for (size_t t = 0; t < motion.size(); ++t)
        poses.push_back(
            t == wrong_at ? test::rotation_about(a, p, wrong_by) * motion[t] : motion[t], posed(t));
    return fit_joint(test::apply_motion(features, motion), poses, JointFitConfig{});
}

// Each pose's rotation angle lies in [-pi, pi]; the values continue from the last one instead
// of jumping back by 2 pi each half turn. Oracle: the exact angles.
TEST(JointFit, WheelValuesTurnPastHalfATurn) {
    const Eigen::Vector3d a = Eigen::Vector3d(0.0, -0.44, 0.9).normalized(), p(0.1, 0.05, 0.9);
    const auto angles = test::linspace(0.0, 59 * 0.125, 60);
    const JointFitResult r = fit_wheel(a, p, angles, [](size_t) { return true; });
    ASSERT_EQ(r.type, JointType::Revolute);
    EXPECT_LT(test::axis_angle_deg(r.axis, a), 1e-6);
    EXPECT_LT(test::line_distance(r.origin, r.axis, p, a), 1e-6);
    expect_values(r.values, angles, 1e-6);
}

// The same wheel with no poses in frames 17-44 (its few features lost, or every fit off the
// continuity gate): it turns 3.6 rad from the last pose to the next. The rotation at frame 45
// continued by the turn closest to the last value is one turn short of the truth (2 pi off from
// then on); from the rate of the last two poses it is the true turn, and the gap runs linearly
// between its ends, which on this constant rate is the truth. Oracle: the exact angles.
TEST(JointFit, WheelValuesContinueOverAGapInThePoses) {
    const Eigen::Vector3d a = Eigen::Vector3d(0.0, -0.44, 0.9).normalized(), p(0.1, 0.05, 0.9);
    const auto angles = test::linspace(0.0, 59 * 0.125, 60);
    const JointFitResult r = fit_wheel(a, p, angles, [](size_t t) { return t < 17 || t > 44; });
    ASSERT_EQ(r.type, JointType::Revolute);
    expect_values(r.values, angles, 1e-6);
}

// The pose just before a gap of 24 frames (17-40) 30 deg off: the rate over the last two poses
// (0.65 rad per frame instead of 0.125) would predict frame 41 12 rad ahead and choose a turn
// 2 pi off; over 5 frames (0.23 rad per frame) the prediction stays within pi. Oracle: the
// exact angles outside the bad pose and the gap it borders.
TEST(JointFit, OneBadPoseBeforeAGapDoesNotChooseTheTurn) {
    const Eigen::Vector3d a = Eigen::Vector3d(0.0, -0.44, 0.9).normalized(), p(0.1, 0.05, 0.9);
    const auto angles = test::linspace(0.0, 59 * 0.125, 60);
    const JointFitResult r = fit_wheel(
        a, p, angles, [](size_t t) { return t < 17 || t > 40; }, 16, 30 * kDeg);
    ASSERT_EQ(r.type, JointType::Revolute);
    ASSERT_EQ(r.values.size(), angles.size());
    for (size_t t = 0; t < angles.size(); ++t) {
        if (t >= 16 && t <= 40) continue;  // the bad pose and the gap it borders
        EXPECT_NEAR(r.values[t], angles[t], 1e-6) << t;
    }
}

namespace {

/// fit_joint on a door's Kinect-noisy features turning about a = y through p = (-0.3, 0, 2) by
/// up to max_angle over `frames` frames, with the relative poses of some frames replaced by
/// wrong ones: wrong(k, angle_k) gives the pose estimate of frame k, or nothing when it is right.
template <class Wrong>
void expect_hinge_despite_wrong_poses(int frames, double max_angle, unsigned seed, Wrong wrong) {
    const Eigen::Vector3d a(0.0, 1.0, 0.0), p(-0.3, 0.0, 2.0);
    std::mt19937 rng(seed);
    const auto features = test::patch({-0.28, -0.4, 2.0}, {0.6, 0, 0}, {0, 0.8, 0}, 30, rng);
    const auto angles = test::linspace(0.0, max_angle, frames);
    Motion m;
    RigidTrajectory poses;
    for (size_t k = 0; k < angles.size(); ++k) {
        m.push_back(test::rotation_about(a, p, angles[k]));
        const std::optional<Pose> w = wrong(k, angles[k]);
        poses.push_back(w ? *w : m.back());
    }
    const JointFitResult r = fit_joint(test::kinect_measure(test::apply_motion(features, m), rng),
                                       poses, JointFitConfig{});
    ASSERT_EQ(r.type, JointType::Revolute);
    EXPECT_LT(test::axis_angle_deg(r.axis, a), 1.0);
    EXPECT_LT(test::line_distance(r.origin, r.axis, p, a), 0.005);
}

}  // namespace

// The pose estimates of three frames failed (a door seen edge-on: 15 deg short and 8 cm off).
// The screw axis drops those frames; the plain least-squares axis point would move by
// centimetres.
TEST(JointFit, FailedPoseFramesDoNotMoveTheAxis) {
    expect_hinge_despite_wrong_poses(40, 60.0 * kDeg, 3, [](size_t k, double angle) {
        std::optional<Pose> T;
        if (k == 25 || k == 28 || k == 31) {
            T = test::rotation_about({0, 1, 0}, {-0.3, 0, 2}, angle - 15.0 * kDeg);
            T->translation() += Eigen::Vector3d(0.08, 0.0, -0.03);
        }
        return T;
    });
}

// The door of the simulator seen edge-on: from frame 36 of 60 its features have slid and the
// pose estimates are stuck, one wrong pose after another (20 deg instead of 55-63 deg, the hinge
// point moved by 40 cm: the failure measured on the simulated door). These frames agree with
// each other, so trimming residuals from the all-frames fit keeps them; the consensus over the
// frames must leave them out and find the hinge of the other 36.
TEST(JointFit, ARunOfStuckPoseFramesDoesNotMoveTheAxis) {
    expect_hinge_despite_wrong_poses(60, 63.0 * kDeg, 5, [](size_t k, double) {
        std::optional<Pose> T;
        if (k >= 36) {
            T = test::rotation_about({0, 1, 0}, {-0.3, 0, 2},
                                     (20.0 + 0.2 * static_cast<double>(k - 36)) * kDeg);
            T->translation() += Eigen::Vector3d(0.35, 0.0, -0.2);
        }
        return T;
    });
}

// The microwave of the simulator: the door's pose estimates lean on features of the cabinet
// whose windows followed the door's edge, and their relative rotations are tilted, more the
// wider the door opens (here 4 deg at the full 60 deg; 4.5-12.5 deg were measured on the
// simulated microwave). 4 of the door's 30 trajectories are such features: still for the
// first third, then sliding 9 cm along the cabinet's front. Refined over all trajectories under
// the hinge constraint, with the sliding ones discounted, the axis is the true hinge; the
// poses' screw axis alone (refine = false, the oracle that the test can fail) is 4 deg off.
TEST(JointFit, TiltedPosesAndSlidingFeaturesDoNotTiltTheAxis) {
    const Eigen::Vector3d a(0.0, 1.0, 0.0), p(-0.3, 0.0, 2.0);
    for (unsigned seed = 1; seed <= 3; ++seed) {
        std::mt19937 rng(seed);
        const auto features = test::patch({-0.28, -0.4, 2.0}, {0.6, 0, 0}, {0, 0.8, 0}, 26, rng);
        const auto angles = test::linspace(0.0, 60.0 * kDeg, 45);
        Motion m;
        RigidTrajectory poses;
        for (double q : angles) {
            m.push_back(test::rotation_about(a, p, q));
            poses.push_back(test::rotation_about(Eigen::Vector3d::UnitX(), p, 4.0 * q / 60.0) *
                            m.back());
        }
        std::vector<Traj> trajs = test::apply_motion(features, m);
        for (int k = 0; k < 4; ++k) {
            Traj slide;
            const Eigen::Vector3d start(-0.25 + 0.1 * k, -0.3 + 0.15 * k, 2.0);
            for (size_t t = 0; t < angles.size(); ++t) {
                const double s = t < 15 ? 0.0 : 0.09 * static_cast<double>(t - 15) / 29.0;
                slide.push_back(start + Eigen::Vector3d(s, 0.0, 0.0));
            }
            trajs.push_back(slide);
        }
        const std::vector<Traj> measured = test::kinect_measure(trajs, rng);
        // All 30 in the hinge refinement (the fit takes 24 of them, 3 of the slipping ones).
        JointFitConfig all_30;
        all_30.max_hinge_trajectories = 100;
        const JointFitResult r = fit_joint(measured, poses, all_30);
        ASSERT_EQ(r.type, JointType::Revolute) << seed;
        EXPECT_LT(test::axis_angle_deg(r.axis, a), 1.0) << seed;
        EXPECT_LT(test::line_distance(r.origin, r.axis, p, a), 0.005) << seed;
        EXPECT_NEAR(r.values.back(), 60.0 * kDeg, 2.0 * kDeg) << seed;
        // Off the hinge: the sliding features, left out as a whole, and then few observations.
        EXPECT_TRUE(r.axis_refined);
        EXPECT_EQ(r.num_trajectories_off_hinge, 4) << seed;
        EXPECT_EQ(r.num_hinge_trajectories, 26) << seed;
        EXPECT_LT(r.num_off_hinge, r.num_observations / 10) << seed;
        // Kept (max_hinge_trajectory_residual = 0), their later frames are what the Cauchy loss
        // discounts, and the hinge still comes out within the bounds.
        JointFitConfig keep_all = all_30;
        keep_all.max_hinge_trajectory_residual = 0.0;
        const JointFitResult k = fit_joint(measured, poses, keep_all);
        ASSERT_EQ(k.type, JointType::Revolute) << seed;
        EXPECT_EQ(k.num_trajectories_off_hinge, 0) << seed;
        EXPECT_EQ(k.num_hinge_trajectories, 30) << seed;
        EXPECT_GT(k.num_off_hinge, 10) << seed;
        EXPECT_LT(test::axis_angle_deg(k.axis, a), 1.0) << seed;
        EXPECT_LT(test::line_distance(k.origin, k.axis, p, a), 0.005) << seed;
        JointFitConfig unrefined;
        unrefined.refine = false;
        const JointFitResult u = fit_joint(measured, poses, unrefined);
        ASSERT_EQ(u.type, JointType::Revolute) << seed;
        EXPECT_FALSE(u.axis_refined);
        EXPECT_GT(test::axis_angle_deg(u.axis, a), 3.0) << seed;
    }
}

// Poses of the child only from frame 15 (a lid that comes into view late): its values before
// are unknown (NaN), not the value at frame 15; from there on they are the true angle since
// frame 15, and the hinge is still refined.
// Poses in frames 15-31 but for a gap at 24-26: no values before 15 or after 31 (unknown: eight
// frames follow, more than max_trailing_hold), over the gap the line from the value at 23 to the
// one at 27, the true angle (relative to frame 15) elsewhere. Poses up to frame 36: the last
// three frames hold.
TEST(JointFit, NoValuesBeforeTheChildsFirstPoseOrAfterItsLast) {
    const Eigen::Vector3d a(0.0, 1.0, 0.0), p(-0.3, 0.0, 2.0);
    std::mt19937 rng(4);
    const auto features = test::patch({-0.28, -0.4, 2.0}, {0.6, 0, 0}, {0, 0.8, 0}, 20, rng);
    const auto angles = test::linspace(0.0, 60.0 * kDeg, 40);
    Motion m;
    RigidTrajectory poses;
    for (size_t t = 0; t < angles.size(); ++t) {
        m.push_back(test::rotation_about(a, p, angles[t]));
        poses.push_back(m.back(), t >= 15 && t <= 31 && (t < 24 || t > 26));
    }
    const JointFitResult r =
        fit_joint(test::kinect_measure(test::apply_motion(features, m), rng), poses,
                  JointFitConfig{});
    ASSERT_EQ(r.type, JointType::Revolute);
    EXPECT_TRUE(r.axis_refined);
    ASSERT_EQ(r.values.size(), angles.size());
    for (size_t t = 0; t < angles.size(); ++t) {
        if (t < 15 || t > 31) {
            EXPECT_TRUE(std::isnan(r.values[t])) << t;
        } else if (t >= 24 && t <= 26) {
            EXPECT_NEAR(r.values[t],
                        r.values[23] + (r.values[27] - r.values[23]) * (t - 23.0) / 4.0, 1e-12)
                << t;
            EXPECT_NEAR(r.values[t], angles[t] - angles[15], 1.0 * kDeg) << t;
        } else {
            EXPECT_NEAR(r.values[t], angles[t] - angles[15], 1.0 * kDeg) << t;
        }
    }
    EXPECT_EQ(r.values[15], 0.0);
    EXPECT_LT(test::axis_angle_deg(r.axis, a), 1.0);
    EXPECT_NEAR(r.travel / r.radius, angles[31] - angles[15], 1.0 * kDeg);

    RigidTrajectory longer;
    for (size_t t = 0; t < angles.size(); ++t) longer.push_back(m[t], t >= 15 && t <= 36);
    const JointFitResult held = fit_joint(test::apply_motion(features, m), longer, JointFitConfig{});
    ASSERT_EQ(held.values.size(), angles.size());
    for (size_t t = 37; t < angles.size(); ++t) EXPECT_EQ(held.values[t], held.values[36]) << t;
    EXPECT_NEAR(held.values[36], angles[36] - angles[15], 1e-6);

    JointFitConfig bad;
    bad.max_trailing_hold = -1;
    std::string why;
    EXPECT_FALSE(bad.is_valid(&why));
    EXPECT_NE(why.find("max_trailing_hold"), std::string::npos);
}

TEST(JointFit, FreeMotionIsDisconnected) {
    std::mt19937 rng(12);
    std::normal_distribution<double> n(0.0, 1.0);
    const auto features = test::patch({-0.1, -0.1, 1.5}, {0.2, 0, 0}, {0, 0.2, 0.05}, 12, rng);
    Motion m{Pose::Identity()};
    for (int t = 1; t < 40; ++t)  // a tumbling random walk, as when a box is pushed and topples
        m.push_back(m.back() * se3_exp((Vector6d() << 0.02 * n(rng), 0.02 * n(rng), 0.02 * n(rng),
                                        0.15 * n(rng), 0.15 * n(rng), 0.15 * n(rng))
                                           .finished()));
    const JointFitResult r = fit_joint(test::apply_motion(features, m), JointFitConfig{});
    ASSERT_TRUE(r.ok);
    EXPECT_EQ(r.type, JointType::Disconnected);
    EXPECT_NEAR(sum(r.probabilities), 1.0, 1e-12);
}

// A box pushed 15 cm and turned by 0.4 rad on the table (position and yaw linear in time, as
// the simulator moves the laptop's base) is close to a turn about one vertical line: the circle
// models call it a hinge with the free-motion test off (the oracle that the test decides
// here). With it, free motion wins; the same box turned by 0.4 rad about a fixed line stays a
// hinge. Kinect noise at 1 m; the child's poses come from its features, as for a log.
TEST(JointFit, BodyPushedAndTurnedIsFreeNotAHinge) {
    const Eigen::Vector3d up(0.0, -1.0, 0.0);  // camera y points down
    for (unsigned seed = 1; seed <= 3; ++seed) {
        std::mt19937 rng(seed);
        const Eigen::Vector3d o(-0.05, 0.1, 1.0);  // the box's own origin, on the table
        auto features = test::patch({-0.15, 0.05, 0.95}, {0.2, 0, 0}, {0, 0, 0.12}, 16, rng);
        const auto front = test::patch({-0.15, 0.05, 0.93}, {0.2, 0, 0}, {0, 0.05, 0}, 8, rng);
        features.insert(features.end(), front.begin(), front.end());
        const int frames = 45;
        Motion pushed, hinged;
        for (int t = 0; t < frames; ++t) {
            const double s = static_cast<double>(t) / (frames - 1);
            Pose T = test::rotation_about(up, o, 0.4 * s);
            T.translation() += Eigen::Vector3d(0.15 * s, 0.0, -0.03 * s);
            pushed.push_back(T);
            hinged.push_back(
                test::rotation_about(up, o + Eigen::Vector3d(0.0, 0.0, 0.38), 0.4 * s));
        }
        const auto push = test::kinect_measure(test::apply_motion(features, pushed), rng);
        const auto hinge = test::kinect_measure(test::apply_motion(features, hinged), rng);

        JointFitConfig off;
        off.test_free_motion = false;
        const JointFitResult circles = fit_joint(push, off);
        ASSERT_EQ(circles.type, JointType::Revolute) << seed;
        EXPECT_GT(circles.free_motion_probability, 0.5) << seed;  // computed, not applied

        const JointFitResult r = fit_joint(push, JointFitConfig{});
        ASSERT_TRUE(r.ok) << seed;
        EXPECT_EQ(r.type, JointType::Disconnected) << seed;
        EXPECT_GT(r.free_motion_probability, 0.99) << seed;
        EXPECT_DOUBLE_EQ(r.confidence, r.probabilities[JointType::Disconnected]);
        EXPECT_NEAR(sum(r.probabilities), 1.0, 1e-12);
        for (double v : r.values) EXPECT_EQ(v, 0.0);
        EXPECT_EQ(r.radius, 0.0);

        const JointFitResult h = fit_joint(hinge, JointFitConfig{});
        ASSERT_EQ(h.type, JointType::Revolute) << seed;
        EXPECT_LT(h.free_motion_probability, 0.01) << seed;
        EXPECT_LT(test::axis_angle_deg(h.axis, up), 2.0) << seed;
    }
    JointFitConfig bad;
    bad.free_motion_min_sigma = 0.0;
    std::string why;
    EXPECT_FALSE(bad.is_valid(&why));
    EXPECT_NE(why.find("free_motion_min_sigma"), std::string::npos);
}

TEST(JointFit, UnusableInputReportsWhy) {
    const JointFitResult empty = fit_joint({}, JointFitConfig{});
    EXPECT_FALSE(empty.ok);
    EXPECT_FALSE(empty.message.empty());
    const Traj nan(10, Eigen::Vector3d::Constant(std::nan("")));
    EXPECT_FALSE(fit_joint({nan, nan}, JointFitConfig{}).ok);
    const Traj two{{0, 0, 1}, {0.1, 0, 1}};
    EXPECT_FALSE(fit_joint({two}, JointFitConfig{}).ok);
    JointFitConfig bad;
    bad.min_fitness = 1.5;
    const JointFitResult r = fit_joint({Traj(5, Eigen::Vector3d(0, 0, 1))}, bad);
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.message.find("min_fitness"), std::string::npos);
    JointFitConfig turned;
    turned.max_prismatic_rotation = -0.1;
    const JointFitResult g = fit_joint({Traj(5, Eigen::Vector3d(0, 0, 1))}, turned);
    EXPECT_FALSE(g.ok);
    EXPECT_NE(g.message.find("max_prismatic_rotation"), std::string::npos) << g.message;
    JointFitConfig few;
    few.max_hinge_observations = 5;
    const JointFitResult f = fit_joint({Traj(5, Eigen::Vector3d(0, 0, 1))}, few);
    EXPECT_FALSE(f.ok);
    EXPECT_NE(f.message.find("max_hinge_observations"), std::string::npos) << f.message;
    JointFitConfig pair;
    pair.max_hinge_trajectories = 2;
    const JointFitResult t = fit_joint({Traj(5, Eigen::Vector3d(0, 0, 1))}, pair);
    EXPECT_FALSE(t.ok);
    EXPECT_NE(t.message.find("max_hinge_trajectories"), std::string::npos) << t.message;
    JointFitConfig negative;
    negative.max_hinge_trajectory_residual = -0.01;
    const JointFitResult n = fit_joint({Traj(5, Eigen::Vector3d(0, 0, 1))}, negative);
    EXPECT_FALSE(n.ok);
    EXPECT_NE(n.message.find("max_hinge_trajectory_residual"), std::string::npos) << n.message;
}

TEST(JointFit, Deterministic) {
    std::mt19937 rng(3);
    const Eigen::Vector3d a = Eigen::Vector3d::UnitY(), p(0.0, 0.0, 2.0);
    const auto features = test::patch({0.05, -0.3, 2.0}, {0.4, 0, 0}, {0, 0.6, 0}, 20, rng);
    const auto trajs = test::kinect_measure(
        test::apply_motion(features, revolute_motion(a, p, test::linspace(0.0, 0.6, 40))), rng);
    const JointFitResult x = fit_joint(trajs, JointFitConfig{}),
                         y = fit_joint(trajs, JointFitConfig{});
    EXPECT_EQ(x.axis, y.axis);
    EXPECT_EQ(x.origin, y.origin);
    EXPECT_EQ(x.values, y.values);
    EXPECT_EQ(x.probabilities.p, y.probabilities.p);
}

}  // namespace
}  // namespace articulate::kinematics
