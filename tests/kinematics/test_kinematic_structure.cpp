// estimate_kinematics on a synthetic scene with known joints, seen by a static and by a moving
// camera: body poses from motion::estimate_body_poses, then the joint tree.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "articulate/kinematics/kinematic_structure.hpp"
#include "articulate/motion/body_poses.hpp"
#include "synthetic.hpp"

namespace articulate::kinematics {
namespace {

using test::kDeg;

/// World: 0 static frame, 1 door (revolute), 2 drawer (prismatic), 3 handle fixed on the door,
/// 4 a box tumbling freely. Points in the world are seen through T_camera_world(t).
struct Scene {
    FeatureTracks tracks;
    std::vector<int> labels;
    Eigen::Vector3d door_axis = -Eigen::Vector3d::UnitY(), door_point{-0.4, 0.0, 2.0};
    Eigen::Vector3d drawer_axis = Eigen::Vector3d(0.0, 0.1, -1.0).normalized();
    std::vector<double> door_angle, drawer_travel;
    Pose T_camera_world0 = Pose::Identity();
};

Scene make_scene(int frames, bool moving_camera) {
    Scene s;
    std::mt19937 rng(21);
    std::normal_distribution<double> n(0.0, 1.0);
    std::vector<std::vector<Eigen::Vector3d>> parts{
        test::patch({-0.8, -0.6, 2.4}, {1.6, 0, 0}, {0, 1.2, 0.1}, 40, rng),      // static
        test::patch({-0.35, -0.35, 2.0}, {0.45, 0, 0}, {0, 0.5, 0}, 30, rng),     // door
        test::patch({0.2, 0.2, 1.95}, {0.35, 0, 0}, {0, 0.1, 0.02}, 20, rng),     // drawer
        test::patch({-0.05, 0.16, 1.97}, {0.08, 0, 0}, {0, 0.03, 0.02}, 8, rng),  // handle
        test::patch({0.4, -0.5, 1.6}, {0.1, 0, 0}, {0, 0.1, 0.1}, 10, rng)};      // box
    s.door_angle = test::linspace(0.0, 50.0 * kDeg, frames);
    s.drawer_travel = test::linspace(0.0, 0.2, frames);
    Pose box = Pose::Identity();
    for (size_t b = 0; b < parts.size(); ++b)
        for (size_t i = 0; i < parts[b].size(); ++i) {
            s.tracks.add_feature();
            s.labels.push_back(static_cast<int>(b));
        }
    for (int t = 0; t < frames; ++t) {
        s.tracks.add_frame();
        Pose C = Pose::Identity();
        if (moving_camera) {
            C.linear() =
                Eigen::AngleAxisd(0.1 + 0.004 * t, Eigen::Vector3d(0.2, 1.0, 0.1).normalized())
                    .toRotationMatrix();
            C.translation() =
                Eigen::Vector3d(0.05 + 0.002 * t, -0.01 * std::sin(0.1 * t), 0.001 * t);
        }
        if (t == 0) s.T_camera_world0 = C;
        const std::vector<Pose, Eigen::aligned_allocator<Pose>> M{
            Pose::Identity(),
            test::rotation_about(s.door_axis, s.door_point, s.door_angle[static_cast<size_t>(t)]),
            test::translation_along(s.drawer_axis, s.drawer_travel[static_cast<size_t>(t)]),
            test::rotation_about(s.door_axis, s.door_point, s.door_angle[static_cast<size_t>(t)]),
            box};
        int f = 0;
        for (size_t b = 0; b < parts.size(); ++b)
            for (const auto& x : parts[b]) {
                TrackObservation& o = s.tracks.at(f++, t);
                o.seen = o.has_point = true;
                o.point = (C * M[b] * x).cast<float>();
            }
        box = box * se3_exp((Vector6d() << 0.02 * n(rng), 0.02 * n(rng), 0.02 * n(rng),
                             0.2 * n(rng), 0.2 * n(rng), 0.2 * n(rng))
                                .finished());
    }
    return s;
}

/// Every feature point of the scene measured as a Kinect would (test::kinect_measure), after
/// moving it by `shift` in the camera frame.
void measure_with_kinect(Scene& s, std::mt19937& rng,
                         const Eigen::Vector3d& shift = Eigen::Vector3d::Zero()) {
    for (int f = 0; f < s.tracks.num_features(); ++f)
        for (int t = 0; t < s.tracks.num_frames(); ++t) {
            TrackObservation& o = s.tracks.at(f, t);
            o.point = test::kinect_measure(o.point.cast<double>() + shift, rng).cast<float>();
        }
}

/// The joint of `child`, expected to hang from `parent` with `type`; nullptr if it has none.
const Joint* expect_joint(const KinematicModel& m, int child, int parent, JointType type) {
    const Joint* j = m.joint_to(child);
    EXPECT_NE(j, nullptr) << "child " << child;
    if (j) {
        EXPECT_EQ(j->parent, parent) << "child " << child;
        EXPECT_EQ(j->type, type) << "child " << child;
    }
    return j;
}

void check_scene(bool moving_camera) {
    const Scene s = make_scene(40, moving_camera);
    const auto poses =
        motion::estimate_body_poses(s.tracks, s.labels, 5, motion::BodyPosesConfig{});
    const KinematicsResult r =
        estimate_kinematics(s.tracks, s.labels, poses.T_camera_body, KinematicsConfig{});
    ASSERT_TRUE(r.ok) << r.message;
    ASSERT_TRUE(r.model.is_tree());
    ASSERT_EQ(r.model.bodies.size(), 5u);
    ASSERT_EQ(r.model.joints.size(), 4u);
    EXPECT_EQ(r.pairs.size(), r.pair_ids.size());

    const Joint* door = r.model.joint_to(1);
    ASSERT_TRUE(door);
    EXPECT_EQ(door->parent, 0);
    EXPECT_EQ(door->type, JointType::Revolute);
    const Eigen::Vector3d a_cam = s.T_camera_world0.linear() * s.door_axis;
    const Eigen::Vector3d p_cam = s.T_camera_world0 * s.door_point;
    // Feature points are stored as float: about 1e-7 relative precision.
    EXPECT_LT(test::axis_angle_deg(door->axis, a_cam), 1e-3);
    EXPECT_LT(test::line_distance(door->origin, door->axis, p_cam, a_cam), 1e-5);
    ASSERT_EQ(door->values.size(), 40u);
    for (size_t t = 0; t < 40; ++t) EXPECT_NEAR(door->values[t], s.door_angle[t], 1e-5);
    ASSERT_TRUE(door->limits);
    EXPECT_NEAR((*door->limits)[1], 50.0 * kDeg, 1e-5);

    const Joint* drawer = r.model.joint_to(2);
    ASSERT_TRUE(drawer);
    EXPECT_EQ(drawer->parent, 0);
    EXPECT_EQ(drawer->type, JointType::Prismatic);
    EXPECT_LT(test::axis_angle_deg(drawer->axis, s.T_camera_world0.linear() * s.drawer_axis), 1e-3);
    for (size_t t = 0; t < 40; ++t) EXPECT_NEAR(drawer->values[t], s.drawer_travel[t], 1e-5);

    const Joint* handle = r.model.joint_to(3);
    ASSERT_TRUE(handle);
    EXPECT_EQ(handle->parent, 1);  // rigid on the door: simpler than revolute on the frame
    EXPECT_EQ(handle->type, JointType::Rigid);

    const Joint* box = r.model.joint_to(4);
    ASSERT_TRUE(box);
    EXPECT_EQ(box->parent, 0);
    EXPECT_EQ(box->type, JointType::Disconnected);
    for (const Joint& j : r.model.joints) {
        double p = 0.0;
        for (double x : j.probabilities.p) p += x;
        EXPECT_NEAR(p, 1.0, 1e-9);
    }
}

TEST(KinematicStructure, StaticCamera) { check_scene(false); }
TEST(KinematicStructure, MovingCamera) { check_scene(true); }

TEST(KinematicStructure, KinectNoiseWithinTargets) {
    // The project's targets on Kinect-style data: axis angle error < 2 deg, revolute axis
    // position error < 1 cm (depth quantised to 1/8 px disparity: ~1.2 cm steps at 2 m).
    for (unsigned seed = 1; seed <= 2; ++seed) {
        Scene s = make_scene(60, false);
        std::mt19937 rng(seed);
        measure_with_kinect(s, rng);
        const auto poses = motion::estimate_body_poses(s.tracks, s.labels, 5, motion::BodyPosesConfig{});
        const KinematicsResult r = estimate_kinematics(s.tracks, s.labels, poses.T_camera_body, KinematicsConfig{});
        ASSERT_TRUE(r.ok) << r.message;
        const Joint* door = r.model.joint_to(1);
        ASSERT_TRUE(door);
        ASSERT_EQ(door->type, JointType::Revolute) << seed;
        Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
        for (int f = 0; f < s.tracks.num_features(); ++f)
            if (s.labels[static_cast<size_t>(f)] == 1) centroid += s.tracks.at(f, 0).point.cast<double>() / 30.0;
        EXPECT_LT(test::axis_angle_deg(door->axis, s.door_axis), 2.0) << seed;
        EXPECT_LT(test::axis_position_error(s.door_point, s.door_axis, door->origin, door->axis, centroid), 0.01) << seed;
        EXPECT_NEAR(door->values.back(), 50.0 * kDeg, 2.0 * kDeg);
        const Joint* drawer = r.model.joint_to(2);
        ASSERT_TRUE(drawer);
        ASSERT_EQ(drawer->type, JointType::Prismatic) << seed;
        EXPECT_LT(test::axis_angle_deg(drawer->axis, s.drawer_axis), 2.0) << seed;
        EXPECT_NEAR(drawer->values.back(), 0.2, 0.01);
        std::cout << "seed " << seed << ": door axis " << test::axis_angle_deg(door->axis, s.door_axis)
                  << " deg, position "
                  << test::axis_position_error(s.door_point, s.door_axis, door->origin, door->axis, centroid)
                  << " m; drawer axis " << test::axis_angle_deg(drawer->axis, s.drawer_axis) << " deg\n";
    }
}

// KinematicsConfig::noise_reference_depth: the door moved 1 m farther from the camera (to 3 m)
// and measured as a Kinect would, whose depth noise grows as z^2 (2.6 cm quantisation steps
// there against 1.2 cm at 2 m). With the fit's noise fixed at its 2 m values the door's circles
// hold 61-77 % of its observations over eight noise seeds, under Katz's 80 %, and it is never
// typed revolute; with the noise scaled by its depth it is in every seed. The oracle is the
// exact synthetic motion: at 2.25 times the noise of 2 m the hinges measured 0.3-5.4 deg and
// 2-40 mm off (medians 0.85 deg, 11 mm), so the bounds are on the medians, and loose on each.
TEST(KinematicStructure, FarHingeIsFoundWithTheNoiseOfItsDepth) {
    const Eigen::Vector3d shift(0.0, 0.0, 1.0);
    std::vector<double> angles, offsets, last_values;
    for (unsigned seed = 1; seed <= 8; ++seed) {
        Scene s = make_scene(60, false);
        std::mt19937 rng(seed);
        measure_with_kinect(s, rng, shift);
        for (int& l : s.labels)
            if (l >= 2) l = -1;  // the static body and the door
        // The poses at their fixed threshold, so that the joint fit's noise alone differs
        // (scaled as well, they alone lift the circles' share over 80 %).
        motion::BodyPosesConfig fixed_poses;
        fixed_poses.noise_reference_depth = 0.0;
        const auto poses = motion::estimate_body_poses(s.tracks, s.labels, 2, fixed_poses);
        KinematicsConfig fixed;
        fixed.noise_reference_depth = 0.0;
        const KinematicsResult before =
            estimate_kinematics(s.tracks, s.labels, poses.T_camera_body, fixed);
        ASSERT_TRUE(before.ok) << before.message;
        ASSERT_EQ(before.pairs.size(), 1u);
        EXPECT_LT(before.pairs[0].fitness[static_cast<size_t>(JointType::Revolute)],
                  fixed.joint.min_fitness)
            << seed;
        ASSERT_NE(before.model.joint_to(1), nullptr);
        EXPECT_NE(before.model.joint_to(1)->type, JointType::Revolute) << seed;

        const KinematicsResult r =
            estimate_kinematics(s.tracks, s.labels, poses.T_camera_body, KinematicsConfig{});
        ASSERT_TRUE(r.ok) << r.message;
        const Joint* door = expect_joint(r.model, 1, 0, JointType::Revolute);
        ASSERT_NE(door, nullptr);
        Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
        for (int f = 0; f < s.tracks.num_features(); ++f)
            if (s.labels[static_cast<size_t>(f)] == 1)
                centroid += s.tracks.at(f, 0).point.cast<double>() / 30.0;
        angles.push_back(test::axis_angle_deg(door->axis, s.door_axis));
        offsets.push_back(test::axis_position_error(s.door_point + shift, s.door_axis, door->origin,
                                                    door->axis, centroid));
        last_values.push_back(std::abs(door->values.back() - 50.0 * kDeg) / kDeg);
        EXPECT_LT(angles.back(), 6.0) << seed;
        EXPECT_LT(offsets.back(), 0.05) << seed;
    }
    const auto median = [](std::vector<double> x) {
        std::nth_element(x.begin(), x.begin() + static_cast<long>(x.size() / 2), x.end());
        return x[x.size() / 2];
    };
    ASSERT_EQ(angles.size(), 8u);
    EXPECT_LT(median(angles), 1.5);
    EXPECT_LT(median(offsets), 0.015);
    EXPECT_LT(median(last_values), 2.0);
    std::cout << "door at 3 m, medians over 8 seeds: " << median(angles) << " deg, "
              << median(offsets) << " m, last value " << median(last_values) << " deg off\n";
}

TEST(KinematicStructure, NegativeNoiseReferenceDepthIsRejected) {
    KinematicsConfig c;
    c.noise_reference_depth = -1.0;
    std::string why;
    EXPECT_FALSE(c.is_valid(&why));
    EXPECT_NE(why.find("noise_reference_depth"), std::string::npos) << why;
}

// apply_hinge_spread_limit types a hinge disconnected only when its bootstrap spread passes a
// limit: the door under Kinect noise spreads far less than the defaults (15 deg, 10 cm) and stays
// a hinge; with the origin limit at half the spread it measured, it becomes disconnected with
// the revolute probability moved there, its values cleared, and the drawer is left as it was.
// Without a spread (hinge_resamples = 0) nothing is retyped.
TEST(KinematicStructure, HingeWhoseSpreadPassesTheLimitIsTypedDisconnected) {
    Scene s = make_scene(60, false);
    std::mt19937 rng(1);
    measure_with_kinect(s, rng);
    const auto poses = motion::estimate_body_poses(s.tracks, s.labels, 5, {});
    KinematicsConfig config;
    config.joint.hinge_resamples = 32;
    KinematicsResult r = estimate_kinematics(s.tracks, s.labels, poses.T_camera_body, config);
    ASSERT_TRUE(r.ok) << r.message;
    const Joint* door = expect_joint(r.model, 1, 0, JointType::Revolute);
    ASSERT_NE(door, nullptr);
    ASSERT_TRUE(std::isfinite(door->origin_std));
    EXPECT_GT(door->origin_std, 0.0);
    EXPECT_LT(door->axis_std, config.max_hinge_axis_std);
    EXPECT_LT(door->origin_std, config.max_hinge_origin_std);
    KinematicsResult kept = r;
    EXPECT_EQ(apply_hinge_spread_limit(kept, poses.T_camera_body, config), 0);
    EXPECT_EQ(kept.model.joint_to(1)->type, JointType::Revolute);

    KinematicsConfig strict = config;
    strict.max_hinge_origin_std = 0.5 * door->origin_std;
    const double p_connected = door->probabilities[JointType::Revolute];
    EXPECT_EQ(apply_hinge_spread_limit(r, poses.T_camera_body, strict), 1);
    const Joint* now = expect_joint(r.model, 1, 0, JointType::Disconnected);
    ASSERT_NE(now, nullptr);
    EXPECT_DOUBLE_EQ(now->probabilities[JointType::Revolute], 0.0);
    EXPECT_GE(now->probabilities[JointType::Disconnected], p_connected);
    EXPECT_DOUBLE_EQ(now->confidence, now->probabilities[JointType::Disconnected]);
    for (double v : now->values) EXPECT_EQ(v, 0.0);
    expect_joint(r.model, 2, 0, JointType::Prismatic);  // the drawer as before

    const KinematicsResult plain =
        estimate_kinematics(s.tracks, s.labels, poses.T_camera_body, KinematicsConfig{});
    KinematicsResult no_spread = plain;
    EXPECT_EQ(apply_hinge_spread_limit(no_spread, poses.T_camera_body, strict), 0);
}

TEST(KinematicStructure, BodyWithoutFeaturesHangsDisconnected) {
    Scene s = make_scene(10, false);
    std::vector<int> labels = s.labels;
    for (int& l : labels)
        if (l >= 2) l = -1;  // only the static body and the door remain
    const auto poses = motion::estimate_body_poses(s.tracks, labels, 3, motion::BodyPosesConfig{});
    const KinematicsResult r =
        estimate_kinematics(s.tracks, labels, poses.T_camera_body, KinematicsConfig{});
    ASSERT_TRUE(r.ok) << r.message;
    const Joint* empty = r.model.joint_to(2);
    ASSERT_TRUE(empty);
    EXPECT_EQ(empty->parent, 0);
    EXPECT_EQ(empty->type, JointType::Disconnected);
    EXPECT_EQ(empty->confidence, 1.0);
}

TEST(KinematicStructure, BadInputReportsWhy) {
    const Scene s = make_scene(5, false);
    const KinematicsResult r = estimate_kinematics(s.tracks, {0, 1}, {}, KinematicsConfig{});
    EXPECT_FALSE(r.ok);
    EXPECT_FALSE(r.message.empty());
    std::vector<RigidTrajectory> short_traj(2);
    const KinematicsResult r2 =
        estimate_kinematics(s.tracks, s.labels, short_traj, KinematicsConfig{});
    EXPECT_FALSE(r2.ok);
    for (double limit : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN()}) {
        KinematicsConfig bad;
        bad.max_hinge_origin_std = limit;
        EXPECT_FALSE(bad.is_valid()) << limit;
        bad = KinematicsConfig{};
        bad.max_hinge_axis_std = limit;
        EXPECT_FALSE(bad.is_valid()) << limit;
    }
    for (double share : {-0.1, 1.0, std::numeric_limits<double>::quiet_NaN()}) {
        KinematicsConfig bad;
        bad.min_parent_share = share;
        std::string why;
        EXPECT_FALSE(bad.is_valid(&why)) << share;
        EXPECT_EQ(why, "min_parent_share must lie in [0, 1)");
    }
}

}  // namespace
}  // namespace articulate::kinematics

namespace articulate::kinematics {
namespace {

const Eigen::Vector3d kRail = Eigen::Vector3d(0.1, -0.2, -1.0).normalized();

/// Features on rigid parts (points at frame 0), part b's points moved by poses(s)[b] at
/// sequence fraction s in [0, 1]; feature i of part b observed where seen(b, i, s), at
/// measure(point), frame by frame in feature order.
struct PartsScene {
    FeatureTracks tracks;
    std::vector<int> labels;
};

template <class Poses, class Seen, class Measure>
PartsScene parts_scene(const std::vector<std::vector<Eigen::Vector3d>>& parts, int frames,
                       Poses poses, Seen seen, Measure measure) {
    PartsScene scene;
    for (size_t b = 0; b < parts.size(); ++b)
        for (size_t i = 0; i < parts[b].size(); ++i) {
            scene.tracks.add_feature();
            scene.labels.push_back(static_cast<int>(b));
        }
    for (int t = 0; t < frames; ++t) {
        scene.tracks.add_frame();
        const double s = static_cast<double>(t) / (frames - 1);
        const std::vector<Pose, Eigen::aligned_allocator<Pose>> M = poses(s);
        int f = 0;
        for (size_t b = 0; b < parts.size(); ++b)
            for (size_t i = 0; i < parts[b].size(); ++i, ++f) {
                if (!seen(b, i, s)) continue;
                TrackObservation& o = scene.tracks.at(f, t);
                o.seen = o.has_point = true;
                o.point = measure(M[b] * parts[b][i]).template cast<float>();
            }
    }
    return scene;
}

/// A cabinet (static body 0) with two drawers on parallel rails along kRail, under Kinect
/// noise: the drawers' openings [m] at sequence fraction s in [0, 1], and whether drawer
/// feature i (0-24) is seen at s (the static features always are).
using DrawerScene = PartsScene;

template <class Opening, class Seen>
DrawerScene drawer_scene(unsigned seed, Opening opening, Seen seen) {
    std::mt19937 rng(seed);
    const std::vector<std::vector<Eigen::Vector3d>> parts{
        test::patch({-0.8, -0.6, 2.4}, {1.6, 0, 0}, {0, 1.2, 0.1}, 40, rng),    // static
        test::patch({-0.3, 0.0, 2.0}, {0.4, 0, 0}, {0, 0.12, 0.02}, 25, rng),   // upper drawer
        test::patch({-0.3, 0.3, 2.0}, {0.4, 0, 0}, {0, 0.12, 0.02}, 25, rng)};  // lower drawer
    return parts_scene(
        parts, 60,
        [&](double s) {
            const std::array<double, 2> q = opening(s);
            return std::vector<Pose, Eigen::aligned_allocator<Pose>>{
                Pose::Identity(), test::translation_along(kRail, q[0]),
                test::translation_along(kRail, q[1])};
        },
        [&](size_t b, size_t i, double s) { return b == 0 || seen(i, s); },
        [&](const Eigen::Vector3d& x) { return test::kinect_measure(x, rng); });
}

void expect_both_drawers_on_the_cabinet(const DrawerScene& scene) {
    const auto poses = motion::estimate_body_poses(scene.tracks, scene.labels, 3, {});
    const KinematicsResult r =
        estimate_kinematics(scene.tracks, scene.labels, poses.T_camera_body, {});
    ASSERT_TRUE(r.ok) << r.message;
    for (int child : {1, 2}) {
        const Joint* j = r.model.joint_to(child);
        ASSERT_NE(j, nullptr);
        EXPECT_EQ(j->parent, 0) << "drawer " << child;
        EXPECT_EQ(j->type, JointType::Prismatic) << "drawer " << child;
        EXPECT_LT(test::axis_angle_deg(j->axis, kRail), 2.0);
    }
}

// Two drawers on parallel rails, opened one after the other: each drawer's motion is prismatic
// against the static body and also against the other drawer, so only the comparison of each
// drawer's own evidence (and the tie rule) hangs both from body 0.
TEST(KinematicStructure, ParallelDrawersBothHangFromTheStaticBody) {
    expect_both_drawers_on_the_cabinet(drawer_scene(
        5,
        [](double s) {
            return std::array<double, 2>{0.25 * std::min(1.0, 2.0 * s),
                                         0.25 * std::max(0.0, 2.0 * s - 1.0)};
        },
        [](size_t, double) { return true; }));
}

// The same drawers moving at the same time for a third of the sequence, with tracks that
// start late or end early (a third of each drawer's tracks ends at 40 % of the sequence, a
// third starts at 60 %): the partial tracks must not fail the prismatic test (it is applied
// frame by frame), and the pair seen in more frames must not win by its larger total evidence
// (edges are compared per observation): both drawers still hang from body 0.
TEST(KinematicStructure, OverlappingParallelDrawersHangFromTheStaticBody) {
    const auto ramp = [](double s, double from, double to) {
        return std::clamp((s - from) / (to - from), 0.0, 1.0);
    };
    expect_both_drawers_on_the_cabinet(drawer_scene(
        7,
        [&](double s) {
            return std::array<double, 2>{0.25 * ramp(s, 0.0, 0.6), 0.22 * ramp(s, 0.3, 1.0)};
        },
        [](size_t i, double s) { return !((i % 3 == 1 && s > 0.4) || (i % 3 == 2 && s < 0.6)); }));
}

// The same parallel drawers with the pair (0, 2) given as free (KinematicsConfig::free_pairs,
// what the pipeline passes once the free-motion test has typed a joint to the static body
// disconnected): drawer 2 may no longer hang from the cabinet, and its motion relative to
// drawer 1 is the next joint: prismatic along the rail, hung from drawer 1. The oracle is the
// scene: relative to each other the drawers slide along kRail, by the difference of their
// openings. Drawer 1 is as before.
TEST(KinematicStructure, FreePairIsNoJointAndTheChildTakesItsNextParent) {
    const DrawerScene scene = drawer_scene(
        5,
        [](double s) {
            return std::array<double, 2>{0.25 * std::min(1.0, 2.0 * s),
                                         0.25 * std::max(0.0, 2.0 * s - 1.0)};
        },
        [](size_t, double) { return true; });
    const auto poses = motion::estimate_body_poses(scene.tracks, scene.labels, 3, {});
    KinematicsConfig config;
    config.free_pairs = {{2, 0}};  // either order
    const KinematicsResult r =
        estimate_kinematics(scene.tracks, scene.labels, poses.T_camera_body, config);
    ASSERT_TRUE(r.ok) << r.message;
    ASSERT_NE(expect_joint(r.model, 1, 0, JointType::Prismatic), nullptr);
    const Joint* second = expect_joint(r.model, 2, 1, JointType::Prismatic);
    ASSERT_NE(second, nullptr);
    // Under the noise of two bodies' poses (measured 2.2 deg), against 2 deg for one.
    EXPECT_LT(test::axis_angle_deg(second->axis, kRail), 3.0);
    // Its travel against drawer 1 over the sequence: 0.25 m (drawer 1 out, drawer 2 in) at the
    // middle, then back to 0 as drawer 2 catches up.
    ASSERT_EQ(second->values.size(), 60u);
    const auto [lo, hi] = std::minmax_element(second->values.begin(), second->values.end());
    EXPECT_NEAR(*hi - *lo, 0.25, 0.02);
}

}  // namespace
}  // namespace articulate::kinematics

namespace articulate::kinematics {
namespace {

/// A small body (body 1, `small_features` features) sliding 20 cm along y on the static body,
/// and a large one (body 2, 100 features) turning 60 deg about a y hinge fixed in the small
/// one: relative to the small body the large one is revolute, relative to the static body it
/// screws (turns and slides along the axis), which no joint explains. 1 mm noise.
PartsScene carrier_scene(int small_features) {
    std::mt19937 rng(3);
    const std::vector<std::vector<Eigen::Vector3d>> parts{
        test::patch({-0.8, -0.6, 2.4}, {1.6, 0, 0}, {0, 1.2, 0.1}, 300, rng),             // static
        test::patch({-0.5, 0.2, 2.0}, {0.3, 0, 0}, {0, 0.2, 0.05}, small_features, rng),  // small
        test::patch({-0.2, -0.3, 1.9}, {0.4, 0, 0}, {0, 0.4, 0.05}, 100, rng)};           // large
    const Eigen::Vector3d hinge_axis = Eigen::Vector3d::UnitY(), hinge_point(-0.25, 0.0, 2.0);
    std::normal_distribution<double> noise(0.0, 0.001);
    return parts_scene(
        parts, 40,
        [&](double s) {
            const Pose slide = test::translation_along(hinge_axis, 0.2 * s);
            return std::vector<Pose, Eigen::aligned_allocator<Pose>>{
                Pose::Identity(), slide,
                slide * test::rotation_about(hinge_axis, hinge_point, 60.0 * kDeg * s)};
        },
        [](size_t, size_t, double) { return true; },
        [&](const Eigen::Vector3d& x) {
            return Eigen::Vector3d(x + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
        });
}

KinematicModel carrier_model(int small_features) {
    const PartsScene scene = carrier_scene(small_features);
    const auto poses = motion::estimate_body_poses(scene.tracks, scene.labels, 3, {});
    const KinematicsResult r =
        estimate_kinematics(scene.tracks, scene.labels, poses.T_camera_body, {});
    EXPECT_TRUE(r.ok) << r.message;
    return r.model;
}

// A body with under KinematicsConfig::min_parent_share of the labelled features carries no
// other body: a few features sliding along a laptop's edge on the table would otherwise carry
// the laptop's base on a "hinge". With 6 features (2 % of the 406 is 8.1) the large body hangs
// from the static body, disconnected, and the small one is a prismatic joint there (with no
// share limit it hangs from the small one); with 30 the same motion makes the large body a
// hinge on the small one, as the scene has it.
TEST(KinematicStructure, SmallBodyCarriesNoOtherBody) {
    const KinematicModel small = carrier_model(6);
    expect_joint(small, 1, 0, JointType::Prismatic);
    expect_joint(small, 2, 0, JointType::Disconnected);

    const KinematicModel carrier = carrier_model(30);
    const Joint* hinge = expect_joint(carrier, 2, 1, JointType::Revolute);
    ASSERT_NE(hinge, nullptr);
    EXPECT_LT(test::axis_angle_deg(hinge->axis, Eigen::Vector3d::UnitY()),
              3.0);  // two bodies' noise
}

}  // namespace
}  // namespace articulate::kinematics
