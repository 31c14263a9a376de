// `articulate run` end to end on simulated scenes with ground truth (`articulate simulate`),
// plus the no-articulation and bad-input cases. Errors use the docs/eval.md definitions: axis
// angle error acos(|a . b|); revolute axis position error = distance of the estimated axis
// line from the true axis point nearest the moving body.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <tuple>

#include "articulate/io/frame_source.hpp"
#include "articulate/io/model_io.hpp"
#include "articulate/io/sequence_writer.hpp"
#include "common/test_support.hpp"

using namespace articulate;
using articulate::test::run_cli;
using articulate::test::TempDir;
namespace fs = std::filesystem;

namespace {

double axis_angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * 180.0 / M_PI;
}

double line_distance_at(const Joint& truth, const Joint& est, const Eigen::Vector3d& near) {
    const Eigen::Vector3d a = truth.axis.normalized();
    const Eigen::Vector3d p = truth.origin + (near - truth.origin).dot(a) * a;
    const Eigen::Vector3d e = est.axis.normalized();
    const Eigen::Vector3d d = p - est.origin;
    return (d - d.dot(e) * e).norm();
}

/// The estimated joint of `type` from the static body whose child is the largest.
const Joint* largest_child_joint(const KinematicModel& m, JointType type) {
    const Joint* best = nullptr;
    for (const Joint& j : m.joints)
        if (j.type == type && j.parent == 0 &&
            (!best || m.body(j.child)->num_features > m.body(best->child)->num_features))
            best = &j;
    return best;
}

/// `articulate run SEQUENCE --out DIR --overlay-every 0`: the default pipeline.
struct DefaultRun {
    test::CommandResult cli;
    fs::path dir;
};

struct Scene {
    TempDir dir;
    fs::path seq;
    KinematicModel truth;
    std::unique_ptr<DefaultRun> run;  ///< made on first use by default_run
};

/// Each scene is simulated once per test binary run (and seed).
Scene& simulated(const std::string& name, int seed = 1) {
    static std::map<std::pair<std::string, int>, std::unique_ptr<Scene>> scenes;
    auto& s = scenes[{name, seed}];
    if (!s) {
        s = std::make_unique<Scene>();
        s->seq = s->dir / name;
        const auto r =
            run_cli({"simulate", name, "--out", s->seq.string(), "--seed", std::to_string(seed)});
        EXPECT_EQ(r.exit_code, 0) << r.err;
        s->truth = io::read_model_json(s->seq / "ground_truth.json");
    }
    return *s;
}

/// The scene's default run, once per test binary run (several tests read the same output).
const DefaultRun& default_run(Scene& s) {
    if (!s.run) {
        s.run = std::make_unique<DefaultRun>();
        s.run->dir = s.dir / "res";
        s.run->cli =
            run_cli({"run", s.seq.string(), "--out", s.run->dir.string(), "--overlay-every", "0"});
    }
    return *s.run;
}

}  // namespace

TEST(CliRun, DoorIsOneRevoluteJointWithinBounds) {
    Scene& door = simulated("door");
    TempDir out;
    const auto r = run_cli({"run", door.seq.string(), "--out", (out / "res").string(), "--timing",
                            "--overlay-every", "20"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const char* f : {"model.json", "model.urdf", "joint_states.csv"})
        EXPECT_TRUE(fs::exists(out / "res" / f)) << f;
    EXPECT_TRUE(fs::exists(out / "res" / "overlay" / "000000.png"));
    EXPECT_TRUE(fs::exists(out / "res" / "overlay" / "000040.png"));
    EXPECT_NE(r.err.find("timing: tracking"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("timing: segmentation"), std::string::npos);
    EXPECT_NE(r.out.find("revolute"), std::string::npos) << r.out;

    const KinematicModel m = io::read_model_json(out / "res" / "model.json");
    EXPECT_TRUE(m.is_tree());
    EXPECT_EQ(m.num_frames(), door.truth.num_frames());
    const Joint& gt = door.truth.joints.at(0);
    const Joint* est = largest_child_joint(m, JointType::Revolute);
    ASSERT_NE(est, nullptr) << r.out;
    EXPECT_EQ(est->parent, 0);
    const double angle = axis_angle_deg(gt.axis, est->axis);
    const Eigen::Vector3d centroid =
        door.truth.body(gt.child)->trajectory.T_camera_body[0].translation();
    const double position = line_distance_at(gt, *est, centroid);
    std::printf(
        "door: %zu bodies, joint 0-%d (%d features), axis angle error %.3f deg, axis "
        "position error %.4f m\n%s",
        m.bodies.size(), est->child, m.body(est->child)->num_features, angle, position,
        r.out.c_str());
    EXPECT_LT(angle, 2.0);
    // The axis lies along the hinge, not across the door (0.8 m wide); the 1 cm target, as eval
    // scores it: DoorHingeWithinOneCentimetreAndItsAngleTracked.
    EXPECT_LT(position, 0.2);
    EXPECT_GE(m.bodies.size(), 2u);
}

// --overlay-video: every frame's overlay in overlay.mp4 at the recording's frame rate (the
// simulator's 30 Hz), each frame the overlay image of that frame up to the coding loss.
TEST(CliRun, OverlayVideoHoldsTheOverlayOfEveryFrame) {
    Scene& door = simulated("door");
    TempDir out;
    const fs::path dir = out / "res";
    const auto r = run_cli({"run", door.seq.string(), "--out", dir.string(), "--overlay-every",
                            "40", "--overlay-video"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const int n = door.truth.num_frames();
    EXPECT_NE(r.err.find("overlay.mp4 (" + std::to_string(n) + " frames at 30 fps)"),
              std::string::npos)
        << r.err;
    // Progress by tenths: the last frame of both overlay stages.
    EXPECT_NE(r.err.find("overlays: frame " + std::to_string(n) + "/" + std::to_string(n)),
              std::string::npos);
    EXPECT_NE(r.err.find("overlay video: frame " + std::to_string(n) + "/" + std::to_string(n)),
              std::string::npos);
    const cv::Mat image = cv::imread((dir / "overlay" / "000040.png").string());
    ASSERT_FALSE(image.empty());
    auto video = io::open_video(dir / "overlay.mp4");
    int frames = 0;
    double loss = -1.0, other = -1.0;  // [grey levels] mean difference from the image
    while (auto f = video->next()) {
        ASSERT_EQ(f->rgb.size(), cv::Size(640, 480));
        if (frames == 0 || frames == 40) {
            cv::Mat diff;
            cv::absdiff(f->rgb, image, diff);
            (frames == 40 ? loss : other) = cv::mean(diff)[0];
        }
        ++frames;
    }
    EXPECT_EQ(frames, n);
    // H.264's coding loss on the textured scene (4.3 grey levels measured), well under the
    // difference between frames 0 and 40 (11.2): the oracle that this can fail.
    EXPECT_GE(loss, 0.0);
    EXPECT_LT(loss, 6.0);
    EXPECT_GT(other, 2.0 * loss);
}

// The target for revolute axes on simulated scenes: the hinge within 1 cm, as `articulate eval`
// scores it (docs/eval.md: at the true axis point nearest the centroid of the door's features,
// bodies matched by feature overlap with the rendered labels), and the door's angle tracked
// while it has poses. It has none after it turns edge-on (frame 35 of 60: every feature of its
// is lost there, and those found on it afterwards are not joined to it); its value is unknown
// from there, where the last one used to be held (RMSE 3.6 deg over 60 frames, up to 10 deg
// off; measured now 0.14 deg over 35).
TEST(CliRun, DoorHingeWithinOneCentimetreAndItsAngleTracked) {
    Scene& door = simulated("door");
    const DefaultRun& r = default_run(door);
    ASSERT_EQ(r.cli.exit_code, 0) << r.cli.err;
    TempDir out;
    const auto e = run_cli(
        {"eval", r.dir.string(), door.seq.string(), "--json", (out / "eval.json").string()});
    ASSERT_EQ(e.exit_code, 0) << e.err;
    const nlohmann::json j = nlohmann::json::parse(test::read_text(out / "eval.json"));
    ASSERT_EQ(j["joints"].size(), 1u) << e.out;
    const nlohmann::json& joint = j["joints"][0];
    ASSERT_EQ(joint["estimated_type"], "revolute") << e.out;
    std::printf(
        "door: axis angle error %.3f deg, axis position error %.4f m, angle RMSE %.2f "
        "deg (eval)\n",
        joint["axis_angle_error_deg"].get<double>(), joint["axis_position_error_m"].get<double>(),
        joint["value_rmse"].get<double>());
    EXPECT_LT(joint["axis_angle_error_deg"].get<double>(), 2.0);
    EXPECT_LT(joint["axis_position_error_m"].get<double>(), 0.01);
    EXPECT_GE(joint["value_frames"].get<int>(), door.truth.num_frames() / 2);
    EXPECT_LT(joint["value_rmse"].get<double>(), 2.0);  // [deg]; the door turns by 63 deg
    // The hinge's spread: printed, in model.json and beside the errors in eval.json, and the
    // errors within twice it (JointFit.HingeSpreadMatchesTheErrorUnderNoise checks it on 48).
    EXPECT_NE(r.cli.out.find("(axis +/- "), std::string::npos) << r.cli.out;
    const nlohmann::json model = nlohmann::json::parse(test::read_text(r.dir / "model.json"));
    EXPECT_GT(model["joints"][0]["origin_std"].get<double>(), 0.0);
    EXPECT_LT(joint["axis_position_error_m"].get<double>(),
              2.0 * joint["axis_position_std_m"].get<double>());
    EXPECT_LT(joint["axis_angle_error_deg"].get<double>(),
              2.0 * joint["axis_std_deg"].get<double>());
}

// The door is one body. Tracked with OpenCV's 21 px window the clustering splits it (features
// that slid as it turned edge-on form a cluster of their own, 3 bodies instead of 2); the
// door's poses explain most of the piece's features (Katz2013Config::min_piece_explained_share)
// and it is merged back; with the merge off (--min-piece-explained-share 0, the oracle that this
// test can fail) the piece stays a body (5 bodies: the clustering's merge keeps two more
// pieces apart, as each moves apart from a cluster the door holds). The default 9 px
// window does not split it. The 21 px runs keep the cluster limits of their time (2 % of the
// features, at least 5): under the defaults (1 %, at least 8) the 21 px tracks leave two more
// pieces of slid features as bodies.
TEST(CliRun, DoorIsOneBody) {
    Scene& door = simulated("door");
    const DefaultRun& r = default_run(door);
    ASSERT_EQ(r.cli.exit_code, 0) << r.cli.err;
    EXPECT_EQ(io::read_model_json(r.dir / "model.json").bodies.size(), 2u);
    for (const char* share : {"0.6", "0"}) {
        const fs::path out = door.dir / ("window21_pieces_" + std::string(share));
        const auto c = run_cli({"run", door.seq.string(), "--out", out.string(), "--overlay-every",
                                "0", "--klt-window", "21", "--min-piece-explained-share", share,
                                "--min-cluster-fraction", "0.02", "--min-cluster-size", "5"});
        ASSERT_EQ(c.exit_code, 0) << c.err;
        const size_t bodies = io::read_model_json(out / "model.json").bodies.size();
        if (std::string(share) == "0") {
            EXPECT_GT(bodies, 2u) << c.out;
        } else {
            EXPECT_EQ(bodies, 2u) << c.out;
        }
    }
}

TEST(CliRun, DrawersArePrismaticAlongTheTrueAxis) {
    Scene& drawers = simulated("drawers");
    const DefaultRun& run = default_run(drawers);
    const test::CommandResult& r = run.cli;
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_FALSE(fs::exists(run.dir / "overlay"));
    const KinematicModel m = io::read_model_json(run.dir / "model.json");
    int prismatic = 0;
    for (const Joint& j : m.joints) {
        if (j.type != JointType::Prismatic) continue;
        ++prismatic;
        const double angle = axis_angle_deg(drawers.truth.joints.at(0).axis, j.axis);
        std::printf("drawers: joint %d-%d prismatic, axis angle error %.3f deg\n", j.parent,
                    j.child, angle);
        EXPECT_LT(angle, 2.0);
        EXPECT_EQ(j.parent, 0) << "both drawers hang from the cabinet";
    }
    std::printf("drawers: %zu bodies (truth %zu)\n", m.bodies.size(), drawers.truth.bodies.size());
    EXPECT_EQ(m.bodies.size(), drawers.truth.bodies.size()) << r.out;
    EXPECT_EQ(prismatic, 2) << r.out;
}

/// `articulate eval RUN SEQUENCE --json`, parsed.
nlohmann::json eval_run(const fs::path& run, const fs::path& sequence) {
    TempDir out;
    const auto e = run_cli(
        {"eval", run.string(), sequence.string(), "--json", (out / "eval.json").string()});
    EXPECT_EQ(e.exit_code, 0) << e.err;
    return nlohmann::json::parse(test::read_text(out / "eval.json"));
}

/// The same for the scene's default run.
nlohmann::json eval_default_run(Scene& scene) {
    const DefaultRun& r = default_run(scene);
    EXPECT_EQ(r.cli.exit_code, 0) << r.cli.err;
    return eval_run(r.dir, scene.seq);
}

/// The scene's true revolute joint (the last one, or the one whose child is true_child) scored
/// by `articulate eval` on its default run: estimated revolute, axis angle under max_angle_deg
/// and axis position under max_position_m.
/// `run` on the scene with these options into DIR/name; the scored joint to the true body
/// true_child (null if none).
nlohmann::json run_joint(Scene& scene, const std::string& name,
                         const std::vector<std::string>& options, int true_child) {
    const fs::path out = scene.dir / name;
    std::vector<std::string> args{"run",        scene.seq.string(), "--out",
                                  out.string(), "--overlay-every",  "0"};
    args.insert(args.end(), options.begin(), options.end());
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = eval_run(out, scene.seq);
    for (const auto& joint : j["joints"])
        if (joint["child"] == true_child) return joint;
    return nlohmann::json();
}

void expect_hinge_within(Scene& scene, const char* label, double max_angle_deg,
                         double max_position_m, int true_child = -1) {
    const nlohmann::json j = eval_default_run(scene);
    const nlohmann::json* hinge = nullptr;
    for (const auto& joint : j["joints"])
        if (joint["true_type"] == "revolute" && (true_child < 0 || joint["child"] == true_child))
            hinge = &joint;
    ASSERT_NE(hinge, nullptr) << j.dump();
    ASSERT_EQ((*hinge)["estimated_type"], "revolute") << j.dump();
    const double angle = (*hinge)["axis_angle_error_deg"].get<double>();
    const double position = (*hinge)["axis_position_error_m"].get<double>();
    std::printf("%s: axis angle error %.3f deg, axis position error %.4f m\n", label, angle,
                position);
    std::fflush(stdout);  // before the next run_cli forks, or its child prints it again
    EXPECT_LT(angle, max_angle_deg) << label;
    EXPECT_LT(position, max_position_m) << label;
}

// The box's lid rises into view a few features at a time behind the arm (seed 3: three of
// them by frame 30, 25 by frame 45). The lid's poses start where six are seen and the frames
// before are fitted backwards; its hinge then meets the target (2 deg, 1 cm; measured 0.27
// deg, 1.3 mm; 0.71 deg, 3.3 mm with the body poses' plain refit, --refit-residual-factor 0;
// 0.45 deg, 1.3 mm with that and without the motion boost). Before, the chain started on the first
// three points had a pose in 1 of 60 frames and the circles gave 2.1 deg, 14 mm.
TEST(CliRun, OccludedBoxLidSeenLateHingeWithinTarget) {
    expect_hinge_within(simulated("box_occluded", 3), "box lid (seed 3)", 2.0, 0.01);
}

// The PartNet microwave at seed 5. Tracked without the motion boost (--motion-boost 1), its
// door has few long tracks, and seven features near its hinge or edge (windows that slipped
// along the edge: still for a while, then dragged along) joined it. The poses leaned toward
// them and tilted the hinge by 9.0 deg (6.9 mm); the check against the fitted joint leaves
// them out in two passes (five, then two), and the hinge meets the target (measured 1.14 deg,
// 1.1 mm). The check off gives the tilt back, the oracle that this test can fail, and so does
// the check with no pass (--max-joint-check-passes 0). With the boost (the default) the door
// carries more tracks of its own and its hinge is within the target (measured 0.26 deg,
// 0.5 mm; 0.27 deg, 0.6 mm with the body poses' plain refit) with or without the check.
TEST(CliRun, MicrowaveDoorFeaturesOffTheHingeLeftOutHingeWithinTarget) {
    ARTICULATE_REQUIRE_DATA(urdf, "partnet-mobility/Microwave/7119/mobility.urdf");
    Scene& microwave = simulated("microwave", 5);
    expect_hinge_within(microwave, "microwave door (seed 5)", 2.0, 0.01, 1);
    const auto door_hinge = [&](const std::string& name, std::vector<std::string> options) {
        options.insert(options.begin(), {"--motion-boost", "1"});
        return run_joint(microwave, name, options, 1);
    };
    const nlohmann::json checked = door_hinge("no_boost", {});
    ASSERT_EQ(checked["estimated_type"], "revolute") << checked.dump();
    EXPECT_LT(checked["axis_angle_error_deg"].get<double>(), 2.0);
    EXPECT_LT(checked["axis_position_error_m"].get<double>(), 0.01);
    for (const auto& [option, value] :
         {std::pair{"--min-joint-inlier-share", "0"}, std::pair{"--max-joint-check-passes", "0"}}) {
        const nlohmann::json joint =
            door_hinge("check_off_" + std::string(option).substr(2), {option, value});
        ASSERT_EQ(joint["estimated_type"], "revolute") << joint.dump();
        EXPECT_GT(joint["axis_angle_error_deg"].get<double>(), 2.0) << option;
    }
}

// The PartNet microwave's turntable at seed 5: a small body (11 of the scene's 950-odd usable
// features), found since the smallest cluster is 1 % of the features instead of 2 %, and
// hinged on the static body within the target (measured 0.39 deg, 5.0 mm; 0.38 deg, 5.2 mm
// with the body poses' plain refit). With
// --min-cluster-fraction 0.02 (the limit before) its cluster is dropped and the joint missing:
// the oracle that this test can fail.
TEST(CliRun, MicrowaveTurntableIsABodyOfItsOwn) {
    ARTICULATE_REQUIRE_DATA(urdf, "partnet-mobility/Microwave/7119/mobility.urdf");
    Scene& microwave = simulated("microwave", 5);
    expect_hinge_within(microwave, "microwave turntable (seed 5)", 2.0, 0.01, 2);
    const fs::path out = microwave.dir / "cluster_share_0.02";
    const auto r = run_cli({"run", microwave.seq.string(), "--out", out.string(), "--overlay-every",
                            "0", "--min-cluster-fraction", "0.02"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const auto& joint : eval_run(out, microwave.seq)["joints"])
        if (joint["child"] == 2) {
            EXPECT_TRUE(joint["estimated_type"].is_null()) << joint.dump();
        }
}

// The laptop: a dark, weakly textured lid of 16-20 features, most of them detected only once
// it rises. Within the target since the 9 px Lucas-Kanade window (measured 1.37 deg, 0.5 mm;
// with the body poses' plain refit 1.49 deg, 0.7 mm, and 1.30 deg, 2.6 mm without the motion
// boost; with 21 px 4.0 deg and 11.8 mm at this seed).
TEST(CliRun, LaptopLidIsRevoluteNearItsHinge) {
    expect_hinge_within(simulated("laptop"), "laptop lid", 2.0, 0.01);
}

// The laptop's base is pushed 15 cm and turned by 0.4 rad on the table (free in the truth):
// close to a turn about one vertical line, which the circle models call a hinge. The
// free-motion test (kinematics::JointFitConfig::test_free_motion) types it disconnected;
// without it (--no-free-motion-test, the oracle that the test decides) it is revolute.
TEST(CliRun, LaptopBasePushedAndTurnedIsFree) {
    Scene& laptop = simulated("laptop");
    const DefaultRun& run = default_run(laptop);
    ASSERT_EQ(run.cli.exit_code, 0) << run.cli.err;
    EXPECT_NE(run.cli.out.find("moved freely rather than on a hinge"), std::string::npos)
        << run.cli.out;
    const auto base_type = [](const nlohmann::json& j) {
        for (const auto& joint : j["joints"])
            if (joint["child"] == 1) return joint["estimated_type"].get<std::string>();
        return std::string("none");
    };
    const nlohmann::json on = eval_default_run(laptop);
    EXPECT_EQ(base_type(on), "disconnected") << on.dump();
    const fs::path off = laptop.dir / "free_motion_off";
    const auto r = run_cli({"run", laptop.seq.string(), "--out", off.string(), "--overlay-every",
                            "0", "--no-free-motion-test"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out.find("moved freely"), std::string::npos) << r.out;
    EXPECT_EQ(base_type(eval_run(off, laptop.seq)), "revolute");
}

// The laptop tracked with an 11 px window and without the motion boost: the lid's joint to the
// table comes within the root preference of its joint to the base
// (KinematicsConfig::root_preference), so the tree hangs it from the table, and the free-motion
// test then types both the base's and the lid's joints to the table disconnected. Chosen again
// without those free pairs (KinematicsConfig::free_pairs) the lid hangs from the base by its hinge,
// the base stays free. The oracle is the truth: the lid's hinge, missing before the second choice.
// (With the boost the lid has more tracks, and the first choice already hangs it from the base.)
// The hinge rests on 15 trajectories in the frame of a base pushed over the table: measured 1.69
// deg, 12.5 mm off with a reported spread of 1.2 deg, 7.7 mm (7.4 mm while the one trajectory
// 11.7 mm off the hinge at the median was kept, JointFitConfig::max_hinge_trajectory_residual):
// the position is held to its reported spread, twice over, and to 2 cm.
TEST(CliRun, LidWhoseJointToTheTableIsFreeHangsFromItsBase) {
    Scene& laptop = simulated("laptop");
    const fs::path out = laptop.dir / "window11";
    const auto r = run_cli({"run", laptop.seq.string(), "--out", out.string(), "--overlay-every",
                            "0", "--klt-window", "11", "--motion-boost", "1"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("1 of them hung from another moving body instead"), std::string::npos)
        << r.out;
    const nlohmann::json j = eval_run(out, laptop.seq);
    int checked = 0;
    for (const auto& joint : j["joints"]) {
        if (joint["true_type"] == "disconnected") {
            EXPECT_EQ(joint["estimated_type"], "disconnected") << joint.dump();
        } else {
            ASSERT_EQ(joint["estimated_type"], "revolute") << j.dump();
            EXPECT_LT(joint["axis_angle_error_deg"].get<double>(), 2.0);
            const double position = joint["axis_position_error_m"].get<double>();
            EXPECT_LT(position, 0.02);
            EXPECT_LT(position, 2.0 * joint["axis_position_std_m"].get<double>()) << j.dump();
        }
        ++checked;
    }
    EXPECT_EQ(checked, 2);
}

/// The direction in which the true body `b` travels from the first to the last frame.
Eigen::Vector3d travel_direction(const KinematicModel& truth, int b) {
    const RigidTrajectory& T = truth.body(b)->trajectory;
    return (T.T_camera_body.back().translation() - T.T_camera_body.front().translation())
        .normalized();
}

// The truck pushed along the table (a free body in the truth) and the book slid before its
// cover opens: each is found as a moving body that slides along the true direction of travel
// (a straight push is a prismatic joint to the data). The truck's rear wheel is a body of its
// own (TrucksRearWheelIsAHingeOnItsBody), the book's cover too
// (ClusterShareDecidesWhetherTheBookCoverIsABody).
TEST(CliRun, PushedTruckAndSlidBookMoveAlongTheirTrueDirection) {
    for (const char* name : {"truck", "book"}) {
        Scene& scene = simulated(name);
        const DefaultRun& r = default_run(scene);
        ASSERT_EQ(r.cli.exit_code, 0) << r.cli.err;
        const KinematicModel m = io::read_model_json(r.dir / "model.json");
        const Joint* slide = largest_child_joint(m, JointType::Prismatic);
        ASSERT_NE(slide, nullptr) << name << "\n" << r.cli.out;
        const double angle = axis_angle_deg(slide->axis, travel_direction(scene.truth, 1));
        std::printf("%s: %zu bodies (truth %zu), slide axis %.2f deg off the travel\n", name,
                    m.bodies.size(), scene.truth.bodies.size(), angle);
        EXPECT_LT(angle, 3.0) << name;
        EXPECT_GE(m.body(slide->child)->num_features, 14) << name;
    }
}

// The truck's rear wheel: 4 cm in radius, dark, rolling at 7.2 deg per frame. With the motion
// boost (the default) its face gets tracks enough to be a body, hinged on the truck's body
// within the target (measured 0.94 deg, 0.5 mm), and its pose chain, no longer stopped by the
// continuity gate before it has a velocity, gives its angle over 7 rad (value RMSE measured
// 1.9 deg). With --motion-boost 1 it gets 4-8 tracks at a time and is missing: the oracle that
// the test can fail. (The front wheel is missing either way at this seed.)
TEST(CliRun, TrucksRearWheelIsAHingeOnItsBody) {
    Scene& truck = simulated("truck");
    const auto rear_wheel = [](const nlohmann::json& j) {
        for (const auto& joint : j["joints"])
            if (joint["child"] == 3) return joint;
        return nlohmann::json();
    };
    const nlohmann::json wheel = rear_wheel(eval_default_run(truck));
    ASSERT_EQ(wheel["estimated_type"], "revolute") << wheel.dump();
    EXPECT_EQ(wheel["parent"], 1);
    EXPECT_LT(wheel["axis_angle_error_deg"].get<double>(), 2.0);
    EXPECT_LT(wheel["axis_position_error_m"].get<double>(), 0.01);
    EXPECT_LT(wheel["value_rmse"].get<double>(), 5.0) << wheel.dump();  // [deg]

    const fs::path out = truck.dir / "no_boost";
    const auto r = run_cli({"run", truck.seq.string(), "--out", out.string(), "--overlay-every",
                            "0", "--motion-boost", "1"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json missing = rear_wheel(eval_run(out, truck.seq));
    ASSERT_FALSE(missing.is_null());
    EXPECT_TRUE(missing["estimated_type"].is_null()) << missing.dump();
}

// The truck at seed 2 in 45 frames: its front wheel's features lie near the hub, and over the
// few frames each is seen their paths stay within 2 cm of the truck's motion, so the truck's
// poses explain 65 % of them and the merge of pieces (--min-piece-explained-share) would take
// the wheel into the truck; its joint to the truck turns by 2.1 rad, which no piece does
// (Katz2013Config::max_piece_rotation, 0.5 rad), and it stays a body, hinged within the target
// (measured 0.40 deg, 1.8 mm). Without the limit (--max-piece-rotation 100, the oracle that the
// test can fail) the front wheel is missing.
TEST(CliRun, AWheelIsNoPieceOfTheTruck) {
    TempDir dir;
    const auto sim = run_cli(
        {"simulate", "truck", "--out", (dir / "seq").string(), "--seed", "2", "--frames", "45"});
    ASSERT_EQ(sim.exit_code, 0) << sim.err;
    const auto front_wheel = [](const nlohmann::json& j) {
        for (const auto& joint : j["joints"])
            if (joint["child"] == 2) return joint;
        return nlohmann::json();
    };
    const auto r = run_cli(
        {"run", (dir / "seq").string(), "--out", (dir / "res").string(), "--overlay-every", "0"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json wheel = front_wheel(eval_run(dir / "res", dir / "seq"));
    ASSERT_EQ(wheel["estimated_type"], "revolute") << wheel.dump();
    EXPECT_EQ(wheel["parent"], 1);
    EXPECT_LT(wheel["axis_angle_error_deg"].get<double>(), 2.0);
    EXPECT_LT(wheel["axis_position_error_m"].get<double>(), 0.01);

    const auto merged = run_cli({"run", (dir / "seq").string(), "--out", (dir / "merged").string(),
                                 "--overlay-every", "0", "--max-piece-rotation", "100"});
    ASSERT_EQ(merged.exit_code, 0) << merged.err;
    const nlohmann::json missing = front_wheel(eval_run(dir / "merged", dir / "seq"));
    ASSERT_FALSE(missing.is_null());
    EXPECT_TRUE(missing["estimated_type"].is_null()) << missing.dump();
}

// The PartNet eyeglasses (seed 1, 45 frames per joint): the clustering splits 11 features off
// one of the parts, all of them explained by that part's poses, while the piece's own poses,
// from features along a thin edge, turn about it by 2.2 rad. A body explained wholly (90 % or
// more) is merged as a piece whatever its own joint turns (Katz2013Config::max_piece_rotation's
// exception): 3 bodies, as without the rotation limit; without the merge of pieces
// (--min-piece-explained-share 0, the oracle that the test can fail) the piece is a fourth.
// Both with the joint fit's noise fixed (--noise-reference-depth 0): the piece's features take
// their depth from the surface behind the thin part (median 2.8 m; the glasses stand at 1.6 m),
// where the scaled noise makes the piece rigid on its part, and it is merged that way too (3
// bodies at the defaults, checked).
TEST(CliRun, APieceTheLargerBodyExplainsWhollyIsMergedWhateverItsJoint) {
    ARTICULATE_REQUIRE_DATA(urdf, "partnet-mobility/EyeGlasses/101284/mobility.urdf");
    TempDir dir;
    const auto sim = run_cli({"simulate", "--urdf", urdf.string(), "--out", (dir / "seq").string(),
                              "--frames", "135", "--seed", "1"});
    ASSERT_EQ(sim.exit_code, 0) << sim.err;
    for (const char* share : {"0.6", "0", "default"}) {
        const fs::path out = dir / (std::string("res_") + share);
        std::vector<std::string> args{"run",        (dir / "seq").string(), "--out",
                                      out.string(), "--overlay-every",      "0"};
        if (std::string(share) != "default")
            args.insert(args.end(),
                        {"--min-piece-explained-share", share, "--noise-reference-depth", "0"});
        const auto r = run_cli(args);
        ASSERT_EQ(r.exit_code, 0) << r.err;
        EXPECT_EQ(io::read_model_json(out / "model.json").bodies.size(),
                  std::string(share) == "0" ? 4u : 3u)
            << share << "\n"
            << r.out;
    }
}

// The PartNet microwave at seed 1, 45 frames, twice the default noise, the body poses refitted
// on all their 2 cm inliers (--refit-residual-factor 0, Katz's refit; with the default cut two
// features are left out and both hinges are within the target too): the check against the
// joints finds six features off them, four of the door's and two of the turntable's (18
// features). Left out, the turntable's joint becomes prismatic, so the pass changed the tree;
// tried again with the turntable's features kept, it leaves out the door's four and the tree
// stands: the door's hinge within the target (measured 0.16 deg, 0.3 mm; 3.3 deg, 3.8 mm when
// the whole pass was undone) and the turntable's too (0.50 deg, 5.9 mm).
TEST(CliRun, ACheckPassThatChangesOneJointStillCleansTheOthers) {
    ARTICULATE_REQUIRE_DATA(urdf, "partnet-mobility/Microwave/7119/mobility.urdf");
    TempDir dir;
    const auto sim = run_cli({"simulate", "microwave", "--out", (dir / "seq").string(), "--seed",
                              "1", "--noise", "2", "--frames", "45"});
    ASSERT_EQ(sim.exit_code, 0) << sim.err;
    const auto r = run_cli({"run", (dir / "seq").string(), "--out", (dir / "res").string(),
                            "--overlay-every", "0", "--refit-residual-factor", "0"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("4 features left out as their body's joint did not explain them"),
              std::string::npos)
        << r.out;
    const nlohmann::json j = eval_run(dir / "res", dir / "seq");
    int hinges = 0;
    for (const auto& joint : j["joints"]) {
        if (joint["true_type"] != "revolute") continue;
        ASSERT_EQ(joint["estimated_type"], "revolute") << joint.dump();
        EXPECT_LT(joint["axis_angle_error_deg"].get<double>(), 2.0) << joint.dump();
        EXPECT_LT(joint["axis_position_error_m"].get<double>(), 0.01) << joint.dump();
        ++hinges;
    }
    EXPECT_EQ(hinges, 2);
}

// The book at seed 5: the cover's features are lost as it turns edge-on, but a few near the
// hinge are tracked to the end, and the fit takes the trajectories against the third longest,
// so that the cover hinges on the slid book rather than on the table. Within the target
// (measured 1.25 deg, 3.0 mm; with the body poses' plain refit, --refit-residual-factor 0,
// 1.14 deg, 2.0 mm). At seeds 1, 3 and 4: 1.23 deg / 7.3 mm, 0.83 deg / 2.8 mm and
// 0.81 deg / 0.6 mm (with the plain refit 0.24 deg / 5.7 mm, 0.46 deg / 10.1 mm and
// 0.73 deg / 8.6 mm); seed 2 finds no cover.
TEST(CliRun, BookCoverHingesOnTheSlidBook) {
    expect_hinge_within(simulated("book", 5), "book cover (seed 5)", 2.0, 0.01, 2);
}

// The book at seed 3: a few of the book's features take their depth from the table through the
// spine's gap or past the panels' edges, 5-11 mm off yet within the pose fit's 2 cm. Refitted
// on all the 2 cm inliers (--refit-residual-factor 0, Katz's refit) its poses tilt and its
// cover's hinge is 10.1 mm off (0.46 deg; the oracle that this test can fail). Refitted on the
// features within 3 times the median residual (the default) the hinge meets the target
// (measured 0.83 deg, 2.8 mm).
TEST(CliRun, BookCoverWithinTargetWhenThePosesAreRefittedOnTheMeasuredNoise) {
    Scene& book = simulated("book", 3);
    const nlohmann::json plain = run_joint(book, "plain", {"--refit-residual-factor", "0"}, 2);
    ASSERT_EQ(plain["estimated_type"], "revolute") << plain.dump();
    EXPECT_GT(plain["axis_position_error_m"].get<double>(), 0.01);
    const nlohmann::json refit = run_joint(book, "refit", {}, 2);
    ASSERT_EQ(refit["estimated_type"], "revolute") << refit.dump();
    EXPECT_LT(refit["axis_angle_error_deg"].get<double>(), 2.0);
    EXPECT_LT(refit["axis_position_error_m"].get<double>(), 0.01);
}

// The book at seed 1, tracked without the motion boost (--motion-boost 1): the cover is a small
// cluster among the scene's 500-odd usable features. A cluster share of 3 % drops it and the
// run has no hinge; 2 % keeps it and the hinge is found (stated bounds, not the target:
// measured 0.90 deg, 10.8 mm); so does the default 1 % (measured 0.91 deg, 10.8 mm; 0.33 deg,
// 5.3 mm when the smallest cluster was 5 features instead of 8), and no moving body in its
// model has fewer than --min-cluster-size (8) features (with the 21 px window and a limit of 5,
// two of two features each were left there and dropped: pipeline::drop_small_bodies). With the
// boost (the default) the cover has tracks enough for any of the three shares, and its hinge
// meets the target (measured 1.23 deg, 7.3 mm; 0.24 deg, 5.7 mm with the plain refit).
TEST(CliRun, ClusterShareDecidesWhetherTheBookCoverIsABody) {
    Scene& book = simulated("book");
    const auto hinge_of = [](const nlohmann::json& j) {
        for (const auto& joint : j["joints"])
            if (joint["true_type"] == "revolute") return joint;
        return nlohmann::json();
    };
    const auto run_with = [&](const char* share) {
        const fs::path out = book.dir / ("cluster_share_" + std::string(share));
        const auto r = run_cli({"run", book.seq.string(), "--out", out.string(), "--overlay-every",
                                "0", "--min-cluster-fraction", share, "--motion-boost", "1"});
        EXPECT_EQ(r.exit_code, 0) << r.err;
        return std::pair{r, out};
    };
    const auto [before, before_dir] = run_with("0.03");
    const nlohmann::json none = hinge_of(eval_run(before_dir, book.seq));
    ASSERT_FALSE(none.is_null());
    EXPECT_TRUE(none["estimated_type"].is_null()) << none.dump();

    const auto [middle, middle_dir] = run_with("0.02");
    const nlohmann::json found = hinge_of(eval_run(middle_dir, book.seq));
    ASSERT_EQ(found["estimated_type"], "revolute") << found.dump();
    EXPECT_LT(found["axis_angle_error_deg"].get<double>(), 2.0);
    EXPECT_LT(found["axis_position_error_m"].get<double>(), 0.015);

    const nlohmann::json boosted = hinge_of(eval_default_run(book));
    ASSERT_EQ(boosted["estimated_type"], "revolute") << boosted.dump();
    EXPECT_LT(boosted["axis_angle_error_deg"].get<double>(), 2.0);
    EXPECT_LT(boosted["axis_position_error_m"].get<double>(), 0.01);

    const auto [low, low_dir] = run_with("0.01");
    const KinematicModel m = io::read_model_json(low_dir / "model.json");
    for (const Body& b : m.bodies)
        if (b.id > 0) {
            EXPECT_GE(b.num_features, 8) << "body " << b.id;
        }
    const nlohmann::json hinge = hinge_of(eval_run(low_dir, book.seq));
    ASSERT_EQ(hinge["estimated_type"], "revolute") << hinge.dump();
    EXPECT_LT(hinge["axis_angle_error_deg"].get<double>(), 2.0);
    EXPECT_LT(hinge["axis_position_error_m"].get<double>(), 0.015);

    const auto bad = run_cli({"run", book.seq.string(), "--out", (book.dir / "bad").string(),
                              "--min-cluster-fraction", "1.5"});
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_NE(bad.err.find("min_cluster_fraction must be in [0, 1)"), std::string::npos) << bad.err;
    EXPECT_FALSE(fs::exists(book.dir / "bad"));
    const auto bad_window = run_cli(
        {"run", book.seq.string(), "--out", (book.dir / "bad").string(), "--klt-window", "3"});
    EXPECT_EQ(bad_window.exit_code, 2);
    EXPECT_NE(bad_window.err.find("window_size must be >= 5"), std::string::npos) << bad_window.err;
    EXPECT_FALSE(fs::exists(book.dir / "bad"));
}

TEST(CliRun, SiftModeRunsThroughAnOccludingArm) {
    Scene& box = simulated("box_occluded");
    TempDir out;
    const auto r = run_cli({"run", box.seq.string(), "--out", (out / "res").string(), "--tracker",
                            "sift", "--overlay-every", "30"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const KinematicModel m = io::read_model_json(out / "res" / "model.json");
    EXPECT_TRUE(m.is_tree());
    EXPECT_EQ(m.num_frames(), box.truth.num_frames());
    EXPECT_GE(m.bodies.at(0).num_features, 100);
    EXPECT_NE(r.err.find("tracking (sift)"), std::string::npos);
    // The depth-jump check holds between keyframes too (windows on the arm that stop on the
    // table behind it), and --max-point-speed reaches it.
    const auto jumps = [](const std::string& summary) {
        std::smatch found;
        return std::regex_search(summary, found, std::regex("(\\d+) lost at a depth jump"))
                   ? std::stoi(found[1])
                   : -1;
    };
    EXPECT_GT(jumps(r.out), 0) << r.out;
    const auto off = run_cli({"run", box.seq.string(), "--out", (out / "off").string(),
                              "--tracker", "sift", "--overlay-every", "0", "--max-point-speed",
                              "0"});
    ASSERT_EQ(off.exit_code, 0) << off.err;
    EXPECT_EQ(jumps(off.out), 0) << off.out;
}

TEST(CliRun, SiftModeFindsTheDoorJoint) {
    Scene& door = simulated("door");
    TempDir out;
    const auto r = run_cli({"run", door.seq.string(), "--out", (out / "res").string(), "--tracker",
                            "sift", "--overlay-every", "0"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const KinematicModel m = io::read_model_json(out / "res" / "model.json");
    const Joint* est = largest_child_joint(m, JointType::Revolute);
    ASSERT_NE(est, nullptr) << r.out;
    const double angle = axis_angle_deg(door.truth.joints.at(0).axis, est->axis);
    std::printf("door (sift): %zu bodies, axis angle error %.3f deg\n", m.bodies.size(), angle);
    EXPECT_LT(angle, 2.0);
}

TEST(CliRun, StaticSceneIsOneBodyAndNoArticulation) {
    // The door's first frame, repeated: nothing moves.
    Scene& door = simulated("door");
    TempDir dir;
    {
        auto src = io::open_frame_source(door.seq);
        const auto first = src->next();
        ASSERT_TRUE(first.has_value());
        io::SequenceWriter w(dir / "static", src->camera());
        for (int t = 0; t < 15; ++t) {
            RgbdFrame f = *first;
            f.index = t;
            f.timestamp = t / 30.0;
            w.write_frame(f);
        }
        w.finish();
    }
    const auto r = run_cli({"run", (dir / "static").string(), "--out", (dir / "res").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("no articulation observed"), std::string::npos) << r.out;
    const KinematicModel m = io::read_model_json(dir / "res" / "model.json");
    ASSERT_EQ(m.bodies.size(), 1u);
    EXPECT_TRUE(m.joints.empty());
    EXPECT_EQ(m.num_frames(), 15);
    EXPECT_TRUE(fs::exists(dir / "res" / "model.urdf"));
    EXPECT_TRUE(fs::exists(dir / "res" / "joint_states.csv"));
}

TEST(CliRun, TexturelessSceneSaysTooFewFeatures) {
    TempDir dir;
    {
        PinholeCamera cam;
        io::SequenceWriter w(dir / "grey", cam);
        for (int t = 0; t < 8; ++t) {
            RgbdFrame f;
            f.index = t;
            f.timestamp = t / 30.0;
            f.rgb = cv::Mat(cam.height, cam.width, CV_8UC3, cv::Scalar(120, 120, 120));
            f.depth = cv::Mat(cam.height, cam.width, CV_32FC1, cv::Scalar(1.0f));
            w.write_frame(f);
        }
        w.finish();
    }
    const auto r = run_cli({"run", (dir / "grey").string(), "--out", (dir / "res").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("no articulation observed: too few features"), std::string::npos) << r.out;
    const KinematicModel m = io::read_model_json(dir / "res" / "model.json");
    EXPECT_EQ(m.bodies.size(), 1u);
}

TEST(CliRun, BadInputExitsTwoAndWritesNothing) {
    TempDir dir;
    auto r = run_cli({"run", (dir / "missing").string(), "--out", (dir / "res").string()});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("missing"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "res"));

    r = run_cli(
        {"run", (dir / "missing").string(), "--out", (dir / "res").string(), "--tracker", "orb"});
    EXPECT_EQ(r.exit_code, 2);

    // RGB only: the method needs depth.
    {
        PinholeCamera cam;
        io::SequenceWriter w(dir / "rgb_only", cam);
        for (int t = 0; t < 3; ++t) {
            RgbdFrame f;
            f.index = t;
            f.rgb = cv::Mat(cam.height, cam.width, CV_8UC3, cv::Scalar(10, 200, 30));
            w.write_frame(f);
        }
        w.finish();
    }
    r = run_cli({"run", (dir / "rgb_only").string(), "--out", (dir / "res").string()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("depth"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "res"));

    r = run_cli(
        {"run", (dir / "rgb_only").string(), "--out", (dir / "res").string(), "--epsilon", "-1"});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    for (const auto& [option, value, named] :
         {std::tuple{"--detection-grid", "0", "detection_grid"},
          std::tuple{"--redetect-interval", "-3", "redetect_interval"},
          std::tuple{"--trim-before-loss", "-1", "trim_before_loss"},
          std::tuple{"--max-point-speed", "-1", "max_point_speed"},
          std::tuple{"--epsilon-reference-depth", "-2", "epsilon_reference_depth"},
          std::tuple{"--min-feature-inlier-share", "1.5", "min_feature_inlier_share"},
          std::tuple{"--min-joint-inlier-share", "-0.2", "joint_check: min_share"},
          std::tuple{"--max-joint-check-passes", "-1", "max_joint_check_passes"},
          std::tuple{"--min-piece-explained-share", "1.2", "min_piece_explained_share"},
          std::tuple{"--max-piece-rotation", "0", "max_piece_rotation"},
          std::tuple{"--noise-reference-depth", "-1", "noise_reference_depth"},
          std::tuple{"--noise-reference-depth", "nan", "noise_reference_depth"},
          std::tuple{"--motion-boost", "0.5", "motion_boost must be in [1, 100]"},
          std::tuple{"--motion-boost", "inf", "motion_boost must be in [1, 100]"}}) {
        r = run_cli(
            {"run", (dir / "rgb_only").string(), "--out", (dir / "res").string(), option, value});
        EXPECT_EQ(r.exit_code, 2) << option << ": " << r.err;
        EXPECT_NE(r.err.find(named), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(dir / "res"));
    }
}
