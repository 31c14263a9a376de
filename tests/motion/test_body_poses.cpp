// estimate_body_poses on synthetic tracks whose body motions are known exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "../kinematics/synthetic.hpp"
#include "articulate/motion/body_poses.hpp"

namespace articulate::motion {
namespace {

/// Body 0 static, body 1 rotating about a vertical axis and translating; features of body 1
/// numbered from 20; feature 40 unassigned; feature 41 of body 1 appears only from frame 4.
struct Scene {
    FeatureTracks tracks;
    std::vector<int> labels;
    std::vector<Pose, Eigen::aligned_allocator<Pose>> motion;  ///< body 1: M_t, p_t = M_t p_0
};

Scene make_scene(int frames) {
    Scene s;
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(-0.15, 0.15);
    std::vector<Eigen::Vector3d> p0;
    for (int i = 0; i < 42; ++i) {
        s.tracks.add_feature();
        p0.emplace_back(u(rng) + (i >= 20 ? 0.4 : 0.0), u(rng), 1.8 + u(rng));
        s.labels.push_back(i < 20 ? 0 : (i < 40 ? 1 : (i == 40 ? -1 : 1)));
    }
    for (int t = 0; t < frames; ++t) {
        s.tracks.add_frame();
        Pose M = Pose::Identity();
        M.linear() = Eigen::AngleAxisd(0.02 * t, Eigen::Vector3d(0.1, 1.0, 0.2).normalized())
                         .toRotationMatrix();
        M.translation() = Eigen::Vector3d(0.003 * t, -0.001 * t, 0.002 * t);
        s.motion.push_back(M);
        for (int i = 0; i < 42; ++i) {
            if (i == 41 && t < 4) continue;
            const Eigen::Vector3d p = s.labels[static_cast<size_t>(i)] == 1
                                          ? Eigen::Vector3d(M * p0[static_cast<size_t>(i)])
                                          : p0[static_cast<size_t>(i)];
            TrackObservation& o = s.tracks.at(i, t);
            o.seen = o.has_point = true;
            o.point = p.cast<float>();
        }
    }
    return s;
}

TEST(BodyPoses, RecoversExactMotion) {
    const Scene s = make_scene(12);
    const BodyPosesResult r = estimate_body_poses(s.tracks, s.labels, 2, BodyPosesConfig{});
    ASSERT_EQ(r.T_camera_body.size(), 2u);
    EXPECT_EQ(r.num_features[0], 20);
    EXPECT_EQ(r.num_features[1], 21);
    // Frame 0 puts the body frame at its features' centroid, camera-aligned.
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int i = 20; i < 40; ++i) c += s.tracks.at(i, 0).point.cast<double>();
    c /= 20.0;
    const RigidTrajectory& T1 = r.T_camera_body[1];
    EXPECT_LT((T1.T_camera_body[0].translation() - c).norm(), 1e-6);  // float storage of points
    EXPECT_LT(rotation_angle(T1.T_camera_body[0].linear()), 1e-12);
    for (int t = 0; t < 12; ++t) {
        ASSERT_TRUE(T1.valid[static_cast<size_t>(t)]);
        // The camera-frame motion of body 1 relative to frame 0: T(t) T(0)^-1 = M_t.
        const Pose M = T1.T_camera_body[static_cast<size_t>(t)] * T1.T_camera_body[0].inverse();
        EXPECT_LT(translation_distance(M, s.motion[static_cast<size_t>(t)]), 1e-5) << t;
        EXPECT_LT(rotation_distance(M, s.motion[static_cast<size_t>(t)]), 1e-5) << t;
        EXPECT_LT(translation_distance(r.T_camera_body[0].motion_from_first(t), Pose::Identity()),
                  1e-6);
    }
    EXPECT_TRUE(r.warnings.empty());
}

// A door seen edge-on: from frame slide_from on, 24 of its 40 features are points of the wall
// behind it (their windows slid there; they keep the layout they had on the door, so they agree
// with each other on one rigid motion) while 16 still turn with the door. The slid ones are the
// majority, so a per-frame RANSAC fit follows them; the continuity gate sees the jump from the
// constant-velocity prediction and refits on the features the prediction explains. (Features
// that stall gradually look like a body that stops: no gate can tell.) Returns the largest
// rotation error of the door's poses under `config`.
double worst_door_pose(int slide_from, const BodyPosesConfig& config) {
    const int frames = 40;
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    FeatureTracks tracks;
    std::vector<int> labels;
    std::vector<Eigen::Vector3d> p0;
    for (int i = 0; i < 40; ++i) {
        tracks.add_feature();
        p0.emplace_back(0.1 + 0.6 * u(rng), -0.4 + 0.8 * u(rng), 2.0);  // door, hinge at x = 0
        labels.push_back(0);
    }
    std::vector<Pose, Eigen::aligned_allocator<Pose>> motion;
    for (int t = 0; t < frames; ++t) {
        tracks.add_frame();
        Pose M = Pose::Identity();  // 3 deg per frame about the hinge (x = 0, z = 2, along y)
        M.linear() = Eigen::AngleAxisd(0.0524 * t, Eigen::Vector3d::UnitY()).toRotationMatrix();
        M.translation() = Eigen::Vector3d(0, 0, 2.0) - M.linear() * Eigen::Vector3d(0, 0, 2.0);
        motion.push_back(M);
        for (int i = 0; i < 40; ++i) {
            const bool slid = i < 24 && t >= slide_from;
            const Eigen::Vector3d p =
                slid ? Eigen::Vector3d(p0[static_cast<size_t>(i)] + Eigen::Vector3d(0.0, 0.0, 0.4))
                     : Eigen::Vector3d(motion[static_cast<size_t>(t)] * p0[static_cast<size_t>(i)]);
            TrackObservation& o = tracks.at(i, t);
            o.seen = o.has_point = true;
            o.point = p.cast<float>();
        }
    }
    const BodyPosesResult r = estimate_body_poses(tracks, labels, 1, config);
    const RigidTrajectory& T = r.T_camera_body.at(0);
    double err = 0.0;
    for (int t = 0; t < frames; ++t) {
        EXPECT_TRUE(T.valid[static_cast<size_t>(t)]) << t;
        const Pose M = T.T_camera_body[static_cast<size_t>(t)] * T.T_camera_body[0].inverse();
        err = std::max(err, rotation_distance(M, motion[static_cast<size_t>(t)]));
    }
    return err;
}

TEST(BodyPoses, ContinuityGateKeepsABodyWhoseFeaturesStopped) {
    EXPECT_LT(worst_door_pose(20, BodyPosesConfig{}), 1e-4);
    BodyPosesConfig ungated;
    ungated.continuity_angle = 0.0;
    EXPECT_GT(worst_door_pose(20, ungated), 0.3);  // follows the slid features: tens of degrees off
    BodyPosesConfig bad;
    bad.continuity_translation = -0.01;
    std::string why;
    EXPECT_FALSE(bad.is_valid(&why));
    EXPECT_NE(why.find("continuity"), std::string::npos);
}

// The same slide at frame 2, before the poses give a velocity: the gate, twice as wide about the
// last pose then, still catches the jump of 40 cm.
TEST(BodyPoses, ContinuityGateCatchesAJumpBeforeItHasAVelocity) {
    EXPECT_LT(worst_door_pose(2, BodyPosesConfig{}), 1e-4);
    BodyPosesConfig ungated;
    ungated.continuity_angle = 0.0;
    EXPECT_GT(worst_door_pose(2, ungated), 0.3);
}

// A wheel rolling at 7.2 deg per frame (0.125 rad, the simulated truck's), faster than the
// gate's 5 deg + 1.5 deg per frame. Before a velocity over 5 frames exists there is no
// prediction to gate against; the last pose as the prediction stopped the chain at the second
// frame. Then the constant-velocity prediction follows it. Oracle: the exact motion.
TEST(BodyPoses, ContinuityGateLetsAFastWheelStartItsChain) {
    const int frames = 30;
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    FeatureTracks tracks;
    std::vector<Eigen::Vector3d> p0;
    const Eigen::Vector3d centre(0.1, 0.05, 0.9), axle(0.0, -0.44, 0.9);
    const Eigen::Vector3d e1 = axle.normalized().unitOrthogonal(), e2 = axle.normalized().cross(e1);
    for (int i = 0; i < 24; ++i) {
        tracks.add_feature();
        const double r = 0.04 * std::sqrt(u(rng)), phi = 2.0 * M_PI * u(rng);
        p0.push_back(centre + r * (std::cos(phi) * e1 + std::sin(phi) * e2));
    }
    std::vector<Pose, Eigen::aligned_allocator<Pose>> motion;
    for (int t = 0; t < frames; ++t) {
        tracks.add_frame();
        Pose M = Pose::Identity();  // turning about the axle while rolling 5 mm per frame
        M.linear() = Eigen::AngleAxisd(0.125 * t, axle.normalized()).toRotationMatrix();
        M.translation() = centre - M.linear() * centre + Eigen::Vector3d(0.005 * t, 0.0, 0.0);
        motion.push_back(M);
        for (int i = 0; i < 24; ++i) {
            TrackObservation& o = tracks.at(i, t);
            o.seen = o.has_point = true;
            o.point = (M * p0[static_cast<size_t>(i)]).cast<float>();
        }
    }
    const BodyPosesResult r =
        estimate_body_poses(tracks, std::vector<int>(24, 0), 1, BodyPosesConfig{});
    const RigidTrajectory& T = r.T_camera_body.at(0);
    for (int t = 0; t < frames; ++t) {
        ASSERT_TRUE(T.valid[static_cast<size_t>(t)]) << t;
        const Pose M = T.T_camera_body[static_cast<size_t>(t)] * T.T_camera_body[0].inverse();
        EXPECT_LT(rotation_distance(M, motion[static_cast<size_t>(t)]), 1e-4) << t;
        EXPECT_LT(translation_distance(M, motion[static_cast<size_t>(t)]), 1e-4) << t;
    }
}

// A relay of tracks, as on a door turning edge-on: group A is seen in frames 0-19, B in 10-39,
// C in 30-59, each point with 3 mm Gaussian noise per coordinate. In the single forward pass,
// B's model points come from one noisy frame and C's from poses that lean on them; refining
// the model points from all their observations and the poses from those keeps the late poses
// closer to the truth.
TEST(BodyPoses, RefinementReducesDriftOverTrackRelays) {
    const int frames = 60, per_group = 8;
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> u(-0.15, 0.15);
    std::normal_distribution<double> noise(0.0, 0.003);
    FeatureTracks tracks;
    std::vector<int> labels;
    std::vector<Eigen::Vector3d> p0;
    for (int i = 0; i < 3 * per_group; ++i) {
        tracks.add_feature();
        labels.push_back(0);
        p0.emplace_back(u(rng), u(rng), 1.8 + u(rng));
    }
    std::vector<Pose, Eigen::aligned_allocator<Pose>> motion;
    for (int t = 0; t < frames; ++t) {
        tracks.add_frame();
        Pose M = Pose::Identity();
        M.linear() = Eigen::AngleAxisd(0.015 * t, Eigen::Vector3d::UnitY()).toRotationMatrix();
        M.translation() = Eigen::Vector3d(0.002 * t, 0.0, 0.001 * t);
        motion.push_back(M);
        for (int i = 0; i < 3 * per_group; ++i) {
            const int group = i / per_group;
            if (t < 20 * group || t > 20 * group + 19 + (group < 2 ? 10 : 0)) continue;
            TrackObservation& o = tracks.at(i, t);
            o.seen = o.has_point = true;
            const Eigen::Vector3d e(noise(rng), noise(rng), noise(rng));
            o.point = (M * p0[static_cast<size_t>(i)] + e).cast<float>();
        }
    }
    const auto late_error = [&](int rounds) {
        BodyPosesConfig cfg;
        cfg.refine_rounds = rounds;
        const BodyPosesResult r = estimate_body_poses(tracks, labels, 1, cfg);
        const RigidTrajectory& T = r.T_camera_body.at(0);
        double sum = 0.0;
        for (int t = 40; t < frames; ++t) {
            EXPECT_TRUE(T.valid[static_cast<size_t>(t)]);
            const Pose M = T.T_camera_body[static_cast<size_t>(t)] * T.T_camera_body[0].inverse();
            sum += translation_distance(M, motion[static_cast<size_t>(t)]);
        }
        return sum / 20.0;
    };
    const double single = late_error(0), refined = late_error(2);
    std::printf("late pose error: single pass %.2f mm, refined %.2f mm\n", 1e3 * single,
                1e3 * refined);
    EXPECT_LT(refined, single);
}

TEST(BodyPoses, OutlierFeatureDoesNotBendThePose) {
    Scene s = make_scene(8);
    for (int t = 0; t < 8; ++t) s.tracks.at(25, t).point += Eigen::Vector3f(0.03f * t, 0.05f, 0.0f);
    const BodyPosesResult r = estimate_body_poses(s.tracks, s.labels, 2, BodyPosesConfig{});
    const RigidTrajectory& T1 = r.T_camera_body[1];
    for (int t = 1; t < 8; ++t) {
        const Pose M = T1.T_camera_body[static_cast<size_t>(t)] * T1.T_camera_body[0].inverse();
        // The reference centroid holds the outlier's frame-0 offset, the motion does not.
        EXPECT_LT(rotation_distance(M, s.motion[static_cast<size_t>(t)]), 1e-5) << t;
    }
}

TEST(BodyPoses, BodyUnseenAtFrameZeroUsesLaterReference) {
    Scene s = make_scene(6);
    for (int i = 20; i < 42; ++i) s.tracks.at(i, 0) = TrackObservation{};
    const BodyPosesResult r = estimate_body_poses(s.tracks, s.labels, 3, BodyPosesConfig{});
    ASSERT_EQ(r.T_camera_body.size(), 3u);
    EXPECT_FALSE(r.T_camera_body[1].valid[0]);
    EXPECT_TRUE(r.T_camera_body[1].valid[1]);
    EXPECT_EQ(r.num_valid_frames[1], 5);
    EXPECT_EQ(r.num_valid_frames[2], 0);  // no features at all
    EXPECT_EQ(r.warnings.size(), 2u);
}

// A body of which only 4 features are seen in frames 0-5 (a lid rising into view): its
// reference is frame 6, where it shows min_reference_points (6) or more, and frames 0-5 are
// fitted backwards from the model points found there; every pose is the exact motion.
TEST(BodyPoses, ReferenceWhereEnoughFeaturesAreSeenAndEarlierFramesFittedBackwards) {
    Scene s = make_scene(12);
    for (int i = 24; i < 42; ++i)
        for (int t = 0; t < 6; ++t) s.tracks.at(i, t) = TrackObservation{};
    const BodyPosesResult r = estimate_body_poses(s.tracks, s.labels, 2, BodyPosesConfig{});
    const RigidTrajectory& T1 = r.T_camera_body[1];
    // The body frame at the centroid of the features seen at frame 6.
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int i = 20; i < 40; ++i) c += s.tracks.at(i, 6).point.cast<double>();
    c += s.tracks.at(41, 6).point.cast<double>();
    c /= 21.0;
    EXPECT_LT((T1.T_camera_body[6].translation() - c).norm(), 1e-6);
    for (int t = 0; t < 12; ++t) {
        ASSERT_TRUE(T1.valid[static_cast<size_t>(t)]) << t;
        const Pose M = T1.T_camera_body[static_cast<size_t>(t)] * T1.T_camera_body[6].inverse();
        const Pose truth = s.motion[static_cast<size_t>(t)] * s.motion[6].inverse();
        EXPECT_LT(translation_distance(M, truth), 1e-5) << t;
        EXPECT_LT(rotation_distance(M, truth), 1e-5) << t;
    }
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_NE(r.warnings[0].find("frame 6 is its reference"), std::string::npos) << r.warnings[0];
}

// A body whose first six features lie within a centimetre of each other, seen with 3 mm of
// noise, while the other fifteen come into view at frame 8: the rotations fitted on the six
// alone are off by more than the continuity gate allows, and the poses from frame 0 cover
// fewer than half the frames.
// Its frame with the most features becomes the reference instead, and the poses from frame 8
// on follow the exact motion of the well-spread features.
TEST(BodyPoses, BodyLostFromAPoorReferenceIsTrackedFromItsBestSeenFrame) {
    const int frames = 20;
    Scene s = make_scene(frames);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> offset(-0.004, 0.004), noise(-0.003, 0.003);
    const Eigen::Vector3d centre = s.tracks.at(20, 0).point.cast<double>();
    std::vector<Eigen::Vector3d> cluster;
    for (int i = 0; i < 6; ++i)
        cluster.push_back(centre + Eigen::Vector3d(offset(rng), offset(rng), offset(rng)));
    for (int t = 0; t < frames; ++t) {
        for (int i = 20; i < 26; ++i) {
            const Eigen::Vector3d p =
                s.motion[static_cast<size_t>(t)] * cluster[static_cast<size_t>(i - 20)] +
                Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
            s.tracks.at(i, t).point = p.cast<float>();
        }
        if (t < 8)
            for (int i = 26; i < 42; ++i)
                if (i != 40) s.tracks.at(i, t) = TrackObservation{};
    }
    BodyPosesConfig without;
    without.retry_best_reference = false;
    const BodyPosesResult poor = estimate_body_poses(s.tracks, s.labels, 2, without);
    EXPECT_LT(poor.num_valid_frames[1], frames / 2);  // the failure this guards against
    const BodyPosesResult r = estimate_body_poses(s.tracks, s.labels, 2, BodyPosesConfig{});
    ASSERT_GE(r.num_valid_frames[1], frames - 8);
    const RigidTrajectory& T1 = r.T_camera_body[1];
    for (int t = 8; t < frames; ++t) {
        ASSERT_TRUE(T1.valid[static_cast<size_t>(t)]) << t;
        const Pose M = T1.T_camera_body[static_cast<size_t>(t)] * T1.T_camera_body[8].inverse();
        const Pose truth = s.motion[static_cast<size_t>(t)] * s.motion[8].inverse();
        EXPECT_LT(rotation_distance(M, truth), 0.01) << t;
        // Each exact feature carried from frame 8 lands within 5 mm of where it is seen (the
        // six noisy ones share the fits).
        for (int i = 26; i < 40; ++i) {
            const Eigen::Vector3d p8 = s.tracks.at(i, 8).point.cast<double>();
            const Eigen::Vector3d pt = s.tracks.at(i, t).point.cast<double>();
            EXPECT_LT((M * p8 - pt).norm(), 0.005) << t << " " << i;
        }
    }
    bool warned = false;
    for (const auto& w : r.warnings) warned |= w.find("now its reference") != std::string::npos;
    EXPECT_TRUE(warned);
}

TEST(BodyPoses, AssignmentGivesStillFeaturesBackAndDropsSlidingOnes) {
    // The exact labels are the oracle: feature 5 is still but labelled with the moving body
    // (clustered with a door near its hinge), feature 25 moves with body 1
    // for its first ten frames and then slides off by 1 cm a frame (a window dragged along an
    // edge): the body explains it in 11 or 12 of its 30 frames, under half.
    Scene s = make_scene(30);
    s.labels[5] = 1;
    for (int t = 10; t < 30; ++t)
        s.tracks.at(25, t).point += Eigen::Vector3f(0.01f * (t - 9), 0, 0);
    const BodyPosesConfig config;
    const BodyPosesResult poses = estimate_body_poses(s.tracks, s.labels, 2, config);
    const FeatureAssignment a = assign_features(s.tracks, s.labels, poses.T_camera_body, config);
    EXPECT_EQ(a.num_to_static, 1);
    EXPECT_EQ(a.num_dropped, 1);
    ASSERT_EQ(a.labels.size(), s.labels.size());
    for (size_t f = 0; f < a.labels.size(); ++f) {
        const int expected = f == 5 ? 0 : (f == 25 ? -1 : s.labels[f]);
        EXPECT_EQ(a.labels[f], expected) << "feature " << f;
    }
    // Off, every label stays.
    BodyPosesConfig off;
    off.min_feature_inlier_share = 0.0;
    const FeatureAssignment kept = assign_features(s.tracks, s.labels, poses.T_camera_body, off);
    EXPECT_EQ(kept.labels, s.labels);
    EXPECT_EQ(kept.num_to_static + kept.num_dropped, 0);
}

// BodyPosesConfig::noise_reference_depth: the scene moved 1.3 m away (to about 3.1 m) and
// measured as a Kinect would (test::kinect_measure: 2.8 cm depth steps there). Every feature
// truly moves with its body, the oracle: at the fixed 2 cm the check against the poses leaves
// out about half of them for the noise alone (77 of 164 kept over four noise seeds); with the
// threshold scaled by the depth it keeps them (164).
TEST(BodyPoses, FarFeaturesAreJudgedAtTheNoiseOfTheirDepth) {
    int kept_fixed = 0, kept_scaled = 0, judged = 0;
    for (unsigned seed = 1; seed <= 4; ++seed) {
        Scene s = make_scene(30);
        std::mt19937 rng(seed);
        for (int f = 0; f < s.tracks.num_features(); ++f)
            for (int t = 0; t < s.tracks.num_frames(); ++t) {
                TrackObservation& o = s.tracks.at(f, t);
                if (!o.has_point) continue;
                const Eigen::Vector3d p = o.point.cast<double>() + Eigen::Vector3d(0, 0, 1.3);
                o.point = test::kinect_measure(p, rng).cast<float>();
            }
        BodyPosesConfig fixed;
        fixed.noise_reference_depth = 0.0;
        const BodyPosesConfig scaled;
        for (const BodyPosesConfig* c : {static_cast<const BodyPosesConfig*>(&fixed), &scaled}) {
            const BodyPosesResult poses = estimate_body_poses(s.tracks, s.labels, 2, *c);
            const FeatureAssignment a =
                assign_features(s.tracks, s.labels, poses.T_camera_body, *c);
            int kept = 0;
            for (size_t f = 0; f < a.labels.size(); ++f)
                kept += s.labels[f] >= 0 && a.labels[f] == s.labels[f] ? 1 : 0;
            (c == &fixed ? kept_fixed : kept_scaled) += kept;
        }
        for (int l : s.labels) judged += l >= 0 ? 1 : 0;
    }
    std::cout << "features kept on their body at 3.1 m: fixed " << kept_fixed << ", scaled "
              << kept_scaled << " of " << judged << "\n";
    EXPECT_LT(kept_fixed, 0.7 * judged);
    EXPECT_GT(kept_scaled, 0.95 * judged);

    BodyPosesConfig bad;
    bad.noise_reference_depth = -1.0;
    std::string why;
    EXPECT_FALSE(bad.is_valid(&why));
    EXPECT_NE(why.find("noise_reference_depth"), std::string::npos) << why;
}

// The exact labels are the oracle: features 30-39 move with body 1 but are labelled body 2 (a
// piece split off by the clustering); body 1's poses explain all of them, and 7 of them once 3
// slide off; the static body's poses explain none of them, body 1's none of the static body's;
// poses valid in no frame (or of the wrong length) judge nothing: -1.
TEST(BodyPoses, ShareExplainedByAnotherBodysPoses) {
    Scene s = make_scene(30);
    for (int f = 30; f < 40; ++f) s.labels[static_cast<size_t>(f)] = 2;
    const BodyPosesConfig config;
    const BodyPosesResult poses = estimate_body_poses(s.tracks, s.labels, 3, config);
    ASSERT_EQ(poses.T_camera_body.size(), 3u);
    EXPECT_DOUBLE_EQ(share_explained_by(s.tracks, s.labels, 2, poses.T_camera_body[1], config, 0.8),
                     1.0);
    EXPECT_DOUBLE_EQ(share_explained_by(s.tracks, s.labels, 2, poses.T_camera_body[0], config, 0.8),
                     0.0);
    EXPECT_DOUBLE_EQ(share_explained_by(s.tracks, s.labels, 0, poses.T_camera_body[1], config, 0.8),
                     0.0);
    for (int f = 30; f < 33; ++f)
        for (int t = 10; t < 30; ++t)
            s.tracks.at(f, t).point += Eigen::Vector3f(0.01f * (t - 9), 0, 0);
    const BodyPosesResult slid = estimate_body_poses(s.tracks, s.labels, 3, config);
    EXPECT_NEAR(share_explained_by(s.tracks, s.labels, 2, slid.T_camera_body[1], config, 0.8), 0.7,
                1e-12);
    RigidTrajectory none;
    for (int t = 0; t < 30; ++t) none.push_back(Pose::Identity(), false);
    EXPECT_EQ(share_explained_by(s.tracks, s.labels, 2, none, config, 0.8), -1.0);
    EXPECT_EQ(share_explained_by(s.tracks, s.labels, 2, RigidTrajectory{}, config, 0.8), -1.0);
}

// Oracle: a still feature of a static scene under identity maps, displaced by 5 cm in 3 of its
// 12 frames: the point is where it stays, 9 / 12 within 2 cm, median distance 0; with 40 frames
// 31 spread ones are taken; no frames, no fit.
TEST(BodyPoses, FixedPointFitIsTheMedianPointAndItsShare) {
    FeatureTracks tracks(1, 40);
    for (int t = 0; t < 40; ++t) {
        TrackObservation& o = tracks.at(0, t);
        o.seen = o.has_point = true;
        o.point = Eigen::Vector3f(0.1f, -0.2f, 1.5f) +
                  (t % 4 == 1 ? Eigen::Vector3f(0.05f, 0, 0) : Eigen::Vector3f::Zero());
    }
    const std::vector<Pose, Eigen::aligned_allocator<Pose>> G(40, Pose::Identity());
    std::vector<int> twelve(12);
    for (int t = 0; t < 12; ++t) twelve[static_cast<size_t>(t)] = t;
    const FixedPointFit a = fit_fixed_point(tracks, 0, twelve, G, 0.02, true);
    EXPECT_DOUBLE_EQ(a.share, 9.0 / 12.0);
    EXPECT_DOUBLE_EQ(a.median_error, 0.0);
    EXPECT_TRUE(std::isnan(fit_fixed_point(tracks, 0, twelve, G, 0.02).median_error));
    std::vector<int> all(40);
    for (int t = 0; t < 40; ++t) all[static_cast<size_t>(t)] = t;
    const FixedPointFit b = fit_fixed_point(tracks, 0, all, G, 0.02);
    int displaced = 0;  // among the 31 frames i * 39 / 30
    for (int i = 0; i < 31; ++i) displaced += (i * 39 / 30) % 4 == 1 ? 1 : 0;
    EXPECT_DOUBLE_EQ(b.share, (31.0 - displaced) / 31.0);
    EXPECT_EQ(fit_fixed_point(tracks, 0, {}, G, 0.02).share, -1.0);
}

TEST(BodyPoses, BadInputReportsWhy) {
    const Scene s = make_scene(3);
    const BodyPosesResult r = estimate_body_poses(s.tracks, {0, 1}, 2, BodyPosesConfig{});
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_TRUE(r.T_camera_body.empty());
    BodyPosesConfig bad;
    bad.min_points = 2;
    EXPECT_FALSE(bad.is_valid());
    BodyPosesConfig bad_share;
    bad_share.min_feature_inlier_share = 1.5;
    EXPECT_FALSE(bad_share.is_valid());
    BodyPosesConfig bad_reference;
    bad_reference.min_reference_points = 0;
    std::string why;
    EXPECT_FALSE(bad_reference.is_valid(&why));
    EXPECT_NE(why.find("min_reference_points"), std::string::npos) << why;
}

}  // namespace
}  // namespace articulate::motion
