// kinematics::joint_support on a synthetic scene whose features are known: a door and a drawer
// under Kinect-style noise, with a few features labelled as theirs whose windows slip (they
// stop following the part a third of the way, as a window near a hinge that slides onto the
// frame).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "articulate/kinematics/joint_support.hpp"
#include "articulate/motion/body_poses.hpp"
#include "synthetic.hpp"

namespace articulate::kinematics {
namespace {

using test::kDeg;

struct Scene {
    FeatureTracks tracks;
    std::vector<int> labels;
    std::vector<int> slipping;  ///< features that stop following their part, increasing
    Eigen::Vector3d hinge_axis = -Eigen::Vector3d::UnitY(), hinge_point{-0.3, 0.0, 1.3};
};

Scene make_scene(int frames, unsigned seed) {
    Scene s;
    std::mt19937 rng(seed);
    const Eigen::Vector3d drawer_axis(0.0, 0.0, -1.0);
    struct Part {
        int body;
        std::vector<Eigen::Vector3d> points;
        int stop;  ///< frame after which the features stay where they are (frames: never)
    };
    std::vector<Part> parts{
        {0, test::patch({-0.7, -0.5, 1.6}, {1.4, 0, 0}, {0, 1.0, 0.05}, 40, rng), frames},
        {1, test::patch({-0.29, -0.25, 1.3}, {0.4, 0, 0}, {0, 0.5, 0}, 30, rng), frames},
        {2, test::patch({0.2, 0.1, 1.25}, {0.3, 0, 0}, {0, 0.1, 0.02}, 20, rng), frames},
        // Near the hinge (6-10 cm from it): they stop a third of the way through the turn,
        // and are 1 cm off the door's motion about 8 degrees later.
        {1, test::patch({-0.24, -0.2, 1.3}, {0.04, 0, 0}, {0, 0.4, 0}, 4, rng), frames / 3},
        {2, test::patch({0.25, 0.12, 1.25}, {0.2, 0, 0}, {0, 0.05, 0}, 2, rng), frames / 3}};
    for (const Part& p : parts)
        for (size_t i = 0; i < p.points.size(); ++i) {
            if (p.stop < frames) s.slipping.push_back(s.tracks.num_features());
            s.tracks.add_feature();
            s.labels.push_back(p.body);
        }
    const std::vector<double> angle = test::linspace(0.0, 60.0 * kDeg, frames);
    const std::vector<double> travel = test::linspace(0.0, 0.2, frames);
    for (int t = 0; t < frames; ++t) {
        s.tracks.add_frame();
        int f = 0;
        for (const Part& p : parts) {
            const size_t u = static_cast<size_t>(std::min(t, p.stop));
            const Pose M = p.body == 1 ? test::rotation_about(s.hinge_axis, s.hinge_point, angle[u])
                           : p.body == 2 ? test::translation_along(drawer_axis, travel[u])
                                         : Pose::Identity();
            for (const Eigen::Vector3d& x : p.points) {
                TrackObservation& o = s.tracks.at(f++, t);
                o.seen = o.has_point = true;
                o.point = test::kinect_measure(M * x, rng).cast<float>();
            }
        }
    }
    return s;
}

struct Fitted {
    motion::BodyPosesResult poses;
    KinematicsResult kin;
};

Fitted fit(const Scene& s) {
    Fitted r;
    r.poses = motion::estimate_body_poses(s.tracks, s.labels, 3, motion::BodyPosesConfig{});
    r.kin = estimate_kinematics(s.tracks, s.labels, r.poses.T_camera_body, KinematicsConfig{});
    return r;
}

// Oracle: the features made to slip. At three seeds each of them, and no other, is off its
// joint; every other feature of the door and the drawer is explained in at least 90 % of its
// frames; the static body's features are not judged.
TEST(JointSupport, FindsTheFeaturesThatSlipAndOnlyThem) {
    for (unsigned seed : {1u, 2u, 3u}) {
        const Scene s = make_scene(40, seed);
        const Fitted r = fit(s);
        ASSERT_TRUE(r.kin.ok) << r.kin.message;
        const JointSupportResult j =
            joint_support(s.tracks, s.labels, r.poses.T_camera_body, r.kin, JointSupportConfig{});
        EXPECT_EQ(j.off_joint, s.slipping) << "seed " << seed;
        EXPECT_EQ(j.num_children_skipped, 0);
        EXPECT_EQ(j.num_judged, 30 + 20 + 4 + 2);
        for (int f = 0; f < s.tracks.num_features(); ++f) {
            const double share = j.share[static_cast<size_t>(f)];
            if (s.labels[static_cast<size_t>(f)] == 0) {
                EXPECT_EQ(share, -1.0) << "static feature " << f;
            } else if (!std::binary_search(s.slipping.begin(), s.slipping.end(), f)) {
                EXPECT_GE(share, 0.9) << "feature " << f << ", seed " << seed;
                EXPECT_LT(j.median_error[static_cast<size_t>(f)], 0.007)
                    << "feature " << f;  // well inside 1 cm
            }
        }
    }
}

// A joint that is not the data's (the door's hinge tilted by 20 degrees) leaves most of its
// child's features off: the check then blames the joint and flags none of them.
TEST(JointSupport, AJointMostFeaturesDisagreeWithFlagsNone) {
    const Scene s = make_scene(40, 1);
    Fitted r = fit(s);
    ASSERT_TRUE(r.kin.ok);
    const auto door = std::find(r.kin.pair_ids.begin(), r.kin.pair_ids.end(), std::pair{0, 1});
    ASSERT_NE(door, r.kin.pair_ids.end());
    JointFitResult& hinge = r.kin.pairs[static_cast<size_t>(door - r.kin.pair_ids.begin())];
    ASSERT_EQ(hinge.type, JointType::Revolute);
    hinge.axis = Eigen::AngleAxisd(20.0 * kDeg, Eigen::Vector3d::UnitX()) * hinge.axis;
    const JointSupportResult j =
        joint_support(s.tracks, s.labels, r.poses.T_camera_body, r.kin, JointSupportConfig{});
    EXPECT_EQ(j.num_children_skipped, 1);
    for (int f : j.off_joint) EXPECT_EQ(s.labels[static_cast<size_t>(f)], 2) << "feature " << f;
    int door_off = 0;
    for (int f = 0; f < s.tracks.num_features(); ++f)
        door_off += s.labels[static_cast<size_t>(f)] == 1 && j.share[static_cast<size_t>(f)] < 0.9;
    EXPECT_GT(door_off, 17);  // more than half of the door's 34 judged features
}

TEST(JointSupport, InvalidConfigOrInputJudgesNothing) {
    const Scene s = make_scene(20, 1);
    const Fitted r = fit(s);
    JointSupportConfig bad;
    bad.threshold = -0.01;
    std::string why;
    EXPECT_FALSE(bad.is_valid(&why));
    EXPECT_NE(why.find("threshold"), std::string::npos) << why;
    for (const JointSupportConfig& c : {bad, JointSupportConfig{0.01, 0.0}}) {
        const JointSupportResult j =
            joint_support(s.tracks, s.labels, r.poses.T_camera_body, r.kin, c);
        EXPECT_EQ(j.num_judged, 0);
        EXPECT_TRUE(j.off_joint.empty());
    }
    const JointSupportResult wrong_size = joint_support(
        s.tracks, std::vector<int>(3, 1), r.poses.T_camera_body, r.kin, JointSupportConfig{});
    EXPECT_EQ(wrong_size.num_judged, 0);
    EXPECT_EQ(wrong_size.share.size(), static_cast<size_t>(s.tracks.num_features()));
}

}  // namespace
}  // namespace articulate::kinematics
