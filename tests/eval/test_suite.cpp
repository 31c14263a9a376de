#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "articulate/core/error.hpp"
#include "articulate/eval/suite.hpp"
#include "common/test_support.hpp"

namespace articulate::eval {
namespace {

TEST(Suite, FullSuiteListsEveryBuiltInSceneAtEverySeedAndNoiseAndTheRealData) {
    test::TempDir data;
    std::filesystem::create_directories(data / "partnet-mobility" / "A" / "1");
    std::filesystem::create_directories(data / "partnet-mobility" / "B" / "2");
    test::write_text(data / "partnet-mobility" / "A" / "1" / "mobility.urdf", "<robot/>");
    test::write_text(data / "partnet-mobility" / "B" / "2" / "mobility.urdf", "<robot/>");
    const std::vector<SuiteCase> cases = make_suite("full", data.path(), 12);
    const size_t scenes = sim::builtin_scene_names().size();
    ASSERT_EQ(cases.size(), scenes * 9 + 2 + 1);
    EXPECT_EQ(cases.front().simulate.frames, 12);
    EXPECT_EQ(cases[1].simulate.depth_noise_scale, 1.0);
    EXPECT_EQ(cases[3].simulate.seed, 2u);
    EXPECT_EQ(cases[scenes * 9].kind, SuiteCase::Kind::Urdf);
    EXPECT_EQ(cases[scenes * 9].scene, "A/1");
    EXPECT_EQ(cases[scenes * 9].simulate.frames, 12);
    EXPECT_EQ(cases[scenes * 9].simulate.min_frames_per_joint, kPartNetFramesPerJoint);
    EXPECT_EQ(cases.front().simulate.min_frames_per_joint, 0);  // built-in scenes as given
    EXPECT_EQ(cases.back().kind, SuiteCase::Kind::Logs);
    EXPECT_THROW(make_suite("nonsense", data.path()), InputError);
    // Without the data folder the PartNet case is still listed, so that it fails visibly.
    EXPECT_EQ(make_suite("partnet", data / "none").size(), 1u);
}

KinematicModel one_door(double angle_scale) {
    KinematicModel m;
    Body fixed, door;
    door.id = 1;
    Joint j;
    j.child = 1;
    j.type = JointType::Revolute;
    j.axis = Eigen::Vector3d::UnitY();
    j.origin = Eigen::Vector3d(0, 0, 1);
    for (int t = 0; t < 10; ++t) {
        fixed.trajectory.push_back(Pose::Identity());
        Pose T = Pose::Identity();
        T.linear() =
            Eigen::AngleAxisd(0.05 * t * angle_scale, Eigen::Vector3d::UnitY()).toRotationMatrix();
        T.translation() = j.origin - T.linear() * j.origin;
        door.trajectory.push_back(T * Pose(Eigen::Translation3d(0.3, 0, 1)));
        j.values.push_back(0.05 * t * angle_scale);
    }
    m.bodies = {fixed, door};
    m.joints = {j};
    return m;
}

TEST(Suite, RunnerFailuresAreCountedAndTablesAggregateTheCases) {
    std::vector<SuiteCase> cases(3);
    cases[0].name = "good";
    cases[1].name = "slightly off";
    cases[2].name = "broken";
    const CaseRunner fake = [](const SuiteCase& c) {
        if (c.name == "broken") throw std::runtime_error("renderer exploded");
        CaseResult r;
        r.name = c.name;
        r.kind = "sim";
        r.ok = true;
        r.frames = 10;
        r.pipeline_seconds = 0.5;
        r.timings = {{"tracking", 0.2}, {"kinematics", 0.1}};
        r.evaluation =
            evaluate_model(one_door(c.name == "good" ? 1.0 : 1.2), one_door(1.0), EvalConfig{});
        return r;
    };
    const SuiteResult r = run_suite("fake", cases, fake);
    EXPECT_EQ(r.failures, 1);
    ASSERT_EQ(r.cases.size(), 3u);
    EXPECT_FALSE(r.cases[2].ok);
    EXPECT_NE(r.cases[2].message.find("renderer exploded"), std::string::npos);
    const std::string md = to_markdown(r);
    EXPECT_NE(md.find("| broken | could not run: renderer exploded"), std::string::npos) << md;
    EXPECT_NE(md.find("| good | 10 |"), std::string::npos) << md;
    // Two scored runs, both revolute joints typed right: 2 / 2 in the summary row.
    EXPECT_NE(md.find("| 3 (1) | 2 / 2 = 1.00 |"), std::string::npos) << md;
    // The runtime table: tracking 0.2 s over 10 frames = 20 ms per frame in both runs.
    EXPECT_NE(md.find("| tracking | 20.00 |"), std::string::npos) << md;
    // The value error of the 20 % faster estimate: RMS of 0.2 * 0.05 t over t = 0..9, in deg.
    double sum = 0;
    for (int t = 0; t < 10; ++t) sum += std::pow(0.2 * 0.05 * t, 2);
    EXPECT_NEAR(r.cases[1].evaluation->mean_value_rmse_deg(), std::sqrt(sum / 10) * 180 / M_PI,
                1e-9);
    const nlohmann::json j = to_json(r);
    EXPECT_EQ(j["failures"], 1);
    EXPECT_EQ(j["cases"][0]["evaluation"]["summary"]["joint_type_accuracy"], 1.0);
    EXPECT_FALSE(j["cases"][2]["ok"].get<bool>());
}

TEST(Suite, CaseThatCannotRunReportsWhy) {
    SuiteCase c;
    c.name = "missing scene";
    c.simulate.scene = "no-such-scene";
    test::TempDir work;
    SuiteOptions options;
    options.work_dir = work.path();
    const CaseResult r = run_case(c, options);
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.message.find("no-such-scene"), std::string::npos) << r.message;
}

/// The PartNet suite's case of `scene` (45 frames per segment), run as the suite runs it; not ok
/// with a message when the suite has no such case.
CaseResult run_partnet_case(const std::string& scene) {
    const std::vector<SuiteCase> cases = make_suite("partnet", test::data_root(), 45);
    const auto it = std::find_if(cases.begin(), cases.end(),
                                 [&](const SuiteCase& c) { return c.scene == scene; });
    if (it == cases.end()) {
        CaseResult none;
        none.message = "the partnet suite has no case " + scene;
        return none;
    }
    test::TempDir work;
    SuiteOptions options;
    options.work_dir = work.path();
    return run_case(*it, options);
}

// Runs the PartNet case `scene` as the suite does and expects each true joint to a child of
// index first_child or more to be estimated revolute within 2 deg / 1 cm (the axis target of
// Katz 2013's pipeline); returns how many were scored (0 when the case did not run).
int expect_hinges_within_target(const std::string& scene, int first_child, const char* part) {
    const CaseResult r = run_partnet_case(scene);
    if (!r.ok || !r.evaluation) {
        ADD_FAILURE() << scene << ": " << r.message;
        return 0;
    }
    int scored = 0;
    for (const JointScore& j : r.evaluation->joints) {
        if (j.true_child < first_child) continue;
        ++scored;
        if (!j.estimated_type) {
            ADD_FAILURE() << part << " " << j.true_child << " missing";
            continue;
        }
        EXPECT_EQ(*j.estimated_type, JointType::Revolute) << part << " " << j.true_child;
        EXPECT_LT(j.axis_angle_deg, 2.0) << part << " " << j.true_child;
        EXPECT_LT(j.axis_position_m, 0.01) << part << " " << j.true_child;
    }
    return scored;
}

// The PartNet microwave as the suite renders it (45 frames per segment): its turntable turns
// behind the closed door in the second segment and is seen only in the third, while the door
// is open, so none of the three frames whose masks are scored (0, 67, 134) sees it. Its
// features, labelled where they were found, match it to the estimated body that carries them,
// and its hinge is scored against the truth: within 2 deg / 1 cm (measured 0.50 deg, 1.0 mm).
// Labelled at the scored frames alone it was unmatched and its joint counted missing.
TEST(Suite, BodySeenOnlyBetweenTheScoredFramesIsMatchedAndItsHingeScored) {
    ARTICULATE_REQUIRE_DATA(urdf, "partnet-mobility/Microwave/7119/mobility.urdf");
    const CaseResult r = run_partnet_case("Microwave/7119");
    ASSERT_TRUE(r.ok) << r.message;
    ASSERT_TRUE(r.evaluation.has_value());
    const ModelEvaluation& e = *r.evaluation;
    bool scored = false;
    for (const JointScore& j : e.joints) {
        if (j.true_child != 2) continue;
        scored = true;
        ASSERT_TRUE(j.estimated_type.has_value()) << "turntable joint missing";
        EXPECT_EQ(*j.estimated_type, JointType::Revolute);
        EXPECT_LT(j.axis_angle_deg, 2.0);
        EXPECT_LT(j.axis_position_m, 0.01);
    }
    EXPECT_TRUE(scored);
}

// The PartNet box as the suite renders it, 3 m from the camera, where the Kinect's depth noise
// is 2.4 times that at 2 m: its lids' circles held 66-79 % of their observations at the joint
// fit's fixed 1.5 cm, under Katz's 80 %, and lids 2 and 4 were typed disconnected. With the
// fit's noise and the body poses' threshold scaled by the depth (KinematicsConfig and
// BodyPosesConfig::noise_reference_depth) lids 2, 3 and 4 are hinges within 2 deg / 1 cm of
// the truth (measured 0.52 deg / 3.3 mm, 0.33 deg / 4.6 mm, 0.70 deg / 6.8 mm). Lid 1 is left
// out: its features went to bodies mixed with the other lids' and its joint is missing
// (BENCHMARK.md).
TEST(Suite, FarLidsAreHingesWithTheNoiseOfTheirDepth) {
    ARTICULATE_REQUIRE_DATA(urdf, "partnet-mobility/Box/100154/mobility.urdf");
    EXPECT_EQ(expect_hinges_within_target("Box/100154", 2, "lid"), 3);
}

// The PartNet fridge as the suite renders it: its two doors hang on one hinge line and turn
// one after the other (the lower in frames 0-44, the upper in 45-89), then together (90-134).
// Features seen only in the last segment move with both doors, and the merge of clusters made
// them one body (the lower door's joint missing, the one body's pixels 39 % precise) until a
// cluster is no longer merged into one holding a cluster of the greedy pass it moves apart
// from. Measured: the lower door's hinge within 0.14 deg / 9.1 mm of the truth, the upper's
// within 0.69 deg / 2.3 mm.
TEST(Suite, CoaxialDoorsTurnedOneAfterTheOtherAreTwoHinges) {
    ARTICULATE_REQUIRE_DATA(urdf, "partnet-mobility/Fridge/12036/mobility.urdf");
    EXPECT_EQ(expect_hinges_within_target("Fridge/12036", 1, "door"), 2);
}

}  // namespace
}  // namespace articulate::eval
