#include <gtest/gtest.h>

#include <cmath>

#include "articulate/eval/adjusted_rand.hpp"
#include "articulate/eval/model_evaluation.hpp"

namespace articulate::eval {
namespace {

constexpr int kFrames = 20;
const Eigen::Vector3d kHingeOrigin(0.2, 0.1, 1.5), kHingeAxis(0, -1, 0);
const Eigen::Vector3d kSlide = Eigen::Vector3d(0.3, 0.1, -1).normalized();

Pose about_line(const Eigen::Vector3d& o, const Eigen::Vector3d& a, double q) {
    Pose T = Pose::Identity();
    T.linear() = Eigen::AngleAxisd(q, a.normalized()).toRotationMatrix();
    T.translation() = o - T.linear() * o;
    return T;
}

Pose along(const Eigen::Vector3d& d, double s) {
    Pose T = Pose::Identity();
    T.translation() = d * s;
    return T;
}

Pose camera_motion(int t) {  // the camera drifts and turns a little
    return se3_exp(
        (Vector6d() << 0.002 * t, -0.001 * t, 0.003 * t, 0.001 * t, 0.002 * t, 0).finished());
}

double door_angle(int t) { return 0.03 * t; }     // [rad]
double drawer_travel(int t) { return 0.01 * t; }  // [m]

// Truth: static body 0, a door (1) on a revolute joint and a drawer (2) on a prismatic joint.
// `door_id`/`drawer_id` rename the bodies; `offset` moves each body frame (estimates put body
// frames at feature centroids, not where the truth has them); `camera` adds camera motion.
KinematicModel make_model(int door_id, int drawer_id, const Pose& offset, bool camera,
                          bool with_drawer = true) {
    KinematicModel m;
    Body fixed, door, drawer;
    fixed.id = 0;
    door.id = door_id;
    drawer.id = drawer_id;
    const Pose door0 = along({0.4, 0.1, 1.5}, 1.0) * offset;
    const Pose drawer0 = along({-0.3, 0.2, 1.8}, 1.0) * offset;
    Joint hinge, slide;
    hinge.parent = slide.parent = 0;
    hinge.child = door_id;
    slide.child = drawer_id;
    hinge.type = JointType::Revolute;
    hinge.axis = kHingeAxis;
    hinge.origin = kHingeOrigin;
    slide.type = JointType::Prismatic;
    slide.axis = kSlide;
    slide.origin = drawer0.translation();
    for (int t = 0; t < kFrames; ++t) {
        const Pose C = camera ? inverse(camera_motion(t)) : Pose::Identity();
        fixed.trajectory.push_back(C);
        door.trajectory.push_back(C * about_line(kHingeOrigin, kHingeAxis, door_angle(t)) * door0);
        drawer.trajectory.push_back(C * along(kSlide, drawer_travel(t)) * drawer0);
        hinge.values.push_back(door_angle(t));
        slide.values.push_back(drawer_travel(t));
    }
    m.bodies = {fixed, door};
    m.joints = {hinge};
    if (with_drawer) {
        m.bodies.push_back(drawer);
        m.joints.push_back(slide);
    }
    return m;
}

const Pose kOffset = se3_exp((Vector6d() << 0.05, -0.02, 0.03, 0.2, -0.1, 0.3).finished());

TEST(BodyMatching, TrajectoryMatchingIgnoresIdsBodyFramesAndCameraMotion) {
    const KinematicModel truth = make_model(1, 2, Pose::Identity(), true);
    const KinematicModel est = make_model(2, 1, kOffset, true);
    const BodyMatch m = match_bodies_by_trajectory(est, truth, BodyMatchConfig{});
    EXPECT_EQ(m.method, "trajectory");
    EXPECT_EQ(m.true_to_estimated.at(0), 0);
    EXPECT_EQ(m.true_to_estimated.at(1), 2);
    EXPECT_EQ(m.true_to_estimated.at(2), 1);
    EXPECT_NEAR(m.score.at(1), 0.0, 1e-9);
    EXPECT_TRUE(m.unmatched_true.empty());
    EXPECT_TRUE(m.unmatched_estimated.empty());
}

TEST(BodyMatching, TrajectoryErrorOfAStillBodyIsItsMotion) {
    // An estimate that thinks the drawer never moved: the error is the RMS of its travel.
    const KinematicModel truth = make_model(1, 2, Pose::Identity(), false);
    KinematicModel est = truth;
    for (Pose& T : est.bodies[2].trajectory.T_camera_body)
        T = est.bodies[2].trajectory.T_camera_body[0];
    double sum = 0;
    for (int t = 0; t < kFrames; ++t) sum += drawer_travel(t) * drawer_travel(t);
    EXPECT_NEAR(trajectory_error(est, 2, truth, 2, {0, 0, 1}, 0.1), std::sqrt(sum / kFrames),
                1e-12);
}

TEST(ModelEvaluation, ExactEstimateScoresPerfectly) {
    const KinematicModel truth = make_model(1, 2, Pose::Identity(), true);
    const KinematicModel est = make_model(2, 1, kOffset, true);
    const ModelEvaluation e = evaluate_model(est, truth, EvalConfig{});
    ASSERT_EQ(e.joints.size(), 2u);
    EXPECT_DOUBLE_EQ(e.confusion.accuracy(), 1.0);
    EXPECT_NEAR(e.mean_axis_angle_deg(), 0.0, 1e-6);
    EXPECT_NEAR(e.mean_axis_position_m(), 0.0, 1e-9);
    EXPECT_NEAR(e.mean_value_rmse_deg(), 0.0, 1e-9);
    EXPECT_NEAR(e.mean_value_rmse_mm(), 0.0, 1e-9);
    EXPECT_TRUE(e.unmatched_estimated_joints.empty());
    const nlohmann::json j = to_json(e);
    EXPECT_EQ(j["summary"]["joint_type_accuracy"], 1.0);
    EXPECT_EQ(j["type_confusion"]["revolute"]["revolute"], 1);
}

TEST(ModelEvaluation, TiltedShiftedAxisAndScaledValues) {
    const KinematicModel truth = make_model(1, 2, Pose::Identity(), false);
    KinematicModel est = truth;
    Joint& hinge = est.joints[0];
    // Tilt the axis by 10 deg about x and move the line by 2 cm along z (perpendicular to it).
    hinge.axis = Eigen::AngleAxisd(10.0 * M_PI / 180.0, Eigen::Vector3d::UnitX()) * kHingeAxis;
    hinge.origin = kHingeOrigin + Eigen::Vector3d(0.0, 0.0, 0.02);
    hinge.axis = -hinge.axis;  // and flip it: values must be negated to agree
    for (double& v : hinge.values) v = -1.1 * v;
    const ModelEvaluation e = evaluate_model(est, truth, EvalConfig{});
    const JointScore& s = e.joints[0];
    EXPECT_NEAR(s.axis_angle_deg, 10.0, 1e-9);
    // Oracle for the position error: distance from the true axis point nearest the door's
    // frame-0 origin to the estimated line.
    const Eigen::Vector3d c = truth.bodies[1].trajectory.T_camera_body[0].translation();
    const Eigen::Vector3d u = kHingeAxis.normalized();
    const Eigen::Vector3d p = kHingeOrigin + u * u.dot(c - kHingeOrigin);
    const Eigen::Vector3d d = p - hinge.origin, a = hinge.axis.normalized();
    EXPECT_NEAR(s.axis_position_m, (d - a * a.dot(d)).norm(), 1e-12);
    EXPECT_GT(s.axis_position_m, 0.015);
    // Values 10 % too large: RMSE = 0.1 * RMS(angle) in degrees.
    double sum = 0;
    for (int t = 0; t < kFrames; ++t) sum += std::pow(0.1 * door_angle(t), 2);
    EXPECT_NEAR(s.value.rmse, std::sqrt(sum / kFrames) * 180.0 / M_PI, 1e-9);
    EXPECT_TRUE(s.value.sign_flipped);
}

TEST(ModelEvaluation, MissingBodyAndWrongTypeCountAgainstTheScore) {
    const KinematicModel truth = make_model(1, 2, Pose::Identity(), false);
    KinematicModel est = make_model(1, 2, Pose::Identity(), false, /*with_drawer=*/false);
    est.joints[0].type = JointType::Prismatic;  // door estimated as a slider
    const ModelEvaluation e = evaluate_model(est, truth, EvalConfig{});
    EXPECT_EQ(e.match.unmatched_true, (std::vector<int>{2}));
    EXPECT_EQ(e.confusion.correct(), 0);
    EXPECT_EQ(e.confusion.total(), 2);
    EXPECT_EQ(e.confusion.count(JointType::Revolute, static_cast<int>(JointType::Prismatic)), 1);
    EXPECT_EQ(e.confusion.count(JointType::Prismatic, TypeConfusion::kMissing), 1);
    EXPECT_TRUE(std::isnan(e.joints[0].axis_angle_deg));  // no axis comparison across types
}

TEST(ModelEvaluation, ExtraBodyAndReversedJoint) {
    const KinematicModel truth = make_model(1, 2, Pose::Identity(), false);
    KinematicModel est = truth;
    // The estimate hangs the static body under the door: parent and child swapped, values
    // negated (the parent moves the opposite way about the same axis).
    std::swap(est.joints[0].parent, est.joints[0].child);
    for (double& v : est.joints[0].values) v = -v;
    Body extra;
    extra.id = 7;
    for (int t = 0; t < kFrames; ++t) extra.trajectory.push_back(along({0, 0, 1}, 0.02 * t));
    est.bodies.push_back(extra);
    Joint j;
    j.parent = 0;
    j.child = 7;
    est.joints.push_back(j);
    const ModelEvaluation e = evaluate_model(est, truth, EvalConfig{});
    EXPECT_EQ(e.match.unmatched_estimated, (std::vector<int>{7}));
    EXPECT_EQ(e.unmatched_estimated_joints, (std::vector<int>{2}));
    EXPECT_TRUE(e.joints[0].reversed);
    EXPECT_TRUE(e.joints[0].type_correct);
    EXPECT_NEAR(e.joints[0].value.rmse, 0.0, 1e-9);
    EXPECT_DOUBLE_EQ(e.confusion.accuracy(), 1.0);
}

TEST(ModelEvaluation, OverlapEvidenceMatchesMergedBodiesOnce) {
    const KinematicModel truth = make_model(1, 2, Pose::Identity(), false);
    // The estimate merged door and drawer into one body 1 with the door's motion.
    KinematicModel est = make_model(1, 2, Pose::Identity(), false, false);
    SegmentationEvidence ev;
    // 10 static, 6 door, 4 drawer features; the estimate labels door+drawer as 1.
    for (int k = 0; k < 10; ++k) ev.true_labels.push_back(0), ev.estimated_labels.push_back(0);
    for (int k = 0; k < 6; ++k) ev.true_labels.push_back(1), ev.estimated_labels.push_back(1);
    for (int k = 0; k < 4; ++k) ev.true_labels.push_back(2), ev.estimated_labels.push_back(1);
    for (size_t k = 0; k < ev.true_labels.size(); ++k) {
        ++ev.true_features[ev.true_labels[k]];
        ++ev.estimated_features[ev.estimated_labels[k]];
        ++ev.feature_overlap[{ev.true_labels[k], ev.estimated_labels[k]}];
    }
    ev.mask_frames = 1;
    ev.true_pixels = {{1, 100}, {2, 50}};
    ev.estimated_pixels = {{1, 160}};
    ev.pixel_overlap = {{{1, 1}, 90}, {{2, 1}, 45}};
    const ModelEvaluation e = evaluate_model(est, truth, EvalConfig{}, &ev);
    EXPECT_EQ(e.match.method, "overlap");
    EXPECT_EQ(e.match.true_to_estimated.at(1), 1);  // Jaccard 6/10 beats 4/10
    EXPECT_NEAR(e.match.score.at(1), 0.6, 1e-12);
    EXPECT_EQ(e.match.unmatched_true, (std::vector<int>{2}));
    ASSERT_TRUE(e.adjusted_rand.has_value());
    EXPECT_NEAR(*e.adjusted_rand, adjusted_rand_index(ev.true_labels, ev.estimated_labels), 1e-12);
    EXPECT_LT(*e.adjusted_rand, 1.0);
    ASSERT_TRUE(e.bodies[1].mask.has_value());
    EXPECT_EQ(e.bodies[1].mask->true_positive, 90);
    EXPECT_EQ(e.bodies[1].mask->false_positive, 70);
    EXPECT_EQ(e.bodies[2].mask->true_positive, 0);
    EXPECT_EQ(e.bodies[2].mask->false_negative, 50);
    EXPECT_EQ(e.confusion.count(JointType::Prismatic, TypeConfusion::kMissing), 1);
}

}  // namespace
}  // namespace articulate::eval
