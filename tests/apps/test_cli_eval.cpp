// `articulate eval`: a model against ground truth files, a run folder against a sequence folder
// (with tracks.csv and label images), bad input, and the suite machinery on real logs.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "articulate/eval/tracks_csv.hpp"
#include "articulate/io/model_io.hpp"
#include "common/test_support.hpp"

namespace articulate {
namespace {

namespace fs = std::filesystem;

// A static body and a drawer that slides 1 cm per frame along x.
KinematicModel drawer_model(double speed, JointType type = JointType::Prismatic) {
    KinematicModel m;
    Body fixed, drawer;
    fixed.name = "static";
    drawer.id = 1;
    drawer.name = "drawer";
    Joint j;
    j.child = 1;
    j.type = type;
    j.axis = Eigen::Vector3d::UnitX();
    j.origin = Eigen::Vector3d(0, 0, 1);
    for (int t = 0; t < 4; ++t) {
        fixed.trajectory.push_back(Pose::Identity());
        drawer.trajectory.push_back(Pose(Eigen::Translation3d(speed * t, 0, 1)));
        j.values.push_back(speed * t);
    }
    j.confidence = 1.0;
    j.probabilities[type] = 1.0;
    m.bodies = {fixed, drawer};
    m.joints = {j};
    return m;
}

TEST(CliEval, ModelAgainstGroundTruthFilesPrintsAndWritesJson) {
    test::TempDir dir;
    io::write_model_json(dir / "model.json", drawer_model(0.011));
    io::write_model_json(dir / "truth.json", drawer_model(0.010));
    const auto r =
        test::run_cli({"eval", (dir / "model.json").string(), (dir / "truth.json").string(),
                       "--json", (dir / "out.json").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("joint type accuracy: 1/1"), std::string::npos) << r.out;
    const nlohmann::json j = nlohmann::json::parse(test::read_text(dir / "out.json"));
    // 10 % too fast over frames 0..3: RMSE of 0.001 t [m] = sqrt((1 + 4 + 9) / 4) mm.
    EXPECT_NEAR(j["joints"][0]["value_rmse"].get<double>(), std::sqrt(14.0 / 4.0), 1e-6);
    EXPECT_EQ(j["summary"]["joint_type_accuracy"], 1.0);
    EXPECT_EQ(j["matching"], "trajectory");
}

/// A run folder and a sequence folder (in `dir`) holding the drawer model as the estimate and
/// as the truth, and the sequence's labels/ folder, empty.
struct RunAndSequence {
    fs::path run, seq;
    fs::path label_file(int t) const {
        char name[32];
        std::snprintf(name, sizeof name, "%06d.png", t);
        return seq / "labels" / name;
    }
};

RunAndSequence make_run_and_sequence(const fs::path& dir) {
    RunAndSequence rs{dir / "run", dir / "seq"};
    fs::create_directories(rs.run);
    fs::create_directories(rs.seq / "labels");
    io::write_model_json(rs.run / "model.json", drawer_model(0.01));
    io::write_model_json(rs.seq / "ground_truth.json", drawer_model(0.01));
    return rs;
}

/// A 60 x 40 label image: the drawer (1) covers x in [20, 39], y in [10, 29].
cv::Mat drawer_labels() {
    cv::Mat labels = cv::Mat::zeros(40, 60, CV_16UC1);
    labels(cv::Rect(20, 10, 20, 20)).setTo(1);
    return labels;
}

TEST(CliEval, RunFolderAgainstSequenceFolderScoresTheSegmentation) {
    test::TempDir dir;
    const RunAndSequence rs = make_run_and_sequence(dir.path());
    const fs::path &run = rs.run, &seq = rs.seq;
    // Label images: the drawer covers x in [20, 39]; features: 4 on it, 4 on the background,
    // one background feature wrongly given to the drawer.
    for (int t = 0; t < 4; ++t)
        ASSERT_TRUE(cv::imwrite(rs.label_file(t).string(), drawer_labels()));
    const std::vector<Eigen::Vector2f> px{{20, 10}, {39, 10}, {39, 29}, {20, 29}, {2, 2},
                                          {50, 35}, {5, 30},  {55, 5},  {45, 20}};
    std::vector<int> est{1, 1, 1, 1, 0, 0, 0, 0, 1};
    FeatureTracks tracks(static_cast<int>(px.size()), 4);
    for (int f = 0; f < tracks.num_features(); ++f)
        for (int t = 0; t < 4; ++t) {
            tracks.at(f, t).seen = true;
            tracks.at(f, t).pixel = px[static_cast<size_t>(f)];
        }
    eval::write_tracks_csv(run / "tracks.csv", tracks, est);
    const auto r = test::run_cli({"eval", run.string(), seq.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(test::read_text(run / "eval.json"));
    EXPECT_EQ(j["matching"], "overlap");
    const double ari = j["summary"]["adjusted_rand_index"].get<double>();
    EXPECT_GT(ari, 0.0);
    EXPECT_LT(ari, 1.0);
    // The drawer's hull reaches out to (45, 20): every true drawer pixel is covered.
    EXPECT_DOUBLE_EQ(j["bodies"][1]["pixels"]["recall"].get<double>(), 1.0);
    EXPECT_LT(j["bodies"][1]["pixels"]["precision"].get<double>(), 1.0);
}

TEST(CliEval, BadInputExitsTwoAndNamesTheFile) {
    test::TempDir dir;
    io::write_model_json(dir / "truth.json", drawer_model(0.01));
    test::write_text(dir / "broken.json", "{\"bodies\": [");
    auto r = test::run_cli({"eval", (dir / "broken.json").string(), (dir / "truth.json").string(),
                            "--json", (dir / "out.json").string()});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("broken.json"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out.json"));
    r = test::run_cli({"eval", (dir / "missing.json").string(), (dir / "truth.json").string()});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("missing.json"), std::string::npos) << r.err;
    r = test::run_cli({"eval", (dir / "truth.json").string()});
    EXPECT_EQ(r.exit_code, 2);
    r = test::run_cli({"eval", "--suite", "nonsense"});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("unknown suite"), std::string::npos) << r.err;
    // A cluster share out of [0, 1) is refused before any case runs or any file is written.
    for (const char* suite : {"quick", "separation"}) {
        r = test::run_cli({"eval", "--suite", suite, "--min-cluster-fraction", "1.5", "--json",
                           (dir / "suite.json").string()});
        EXPECT_EQ(r.exit_code, 2) << suite;
        EXPECT_NE(r.err.find("min_cluster_fraction must be in [0, 1)"), std::string::npos)
            << suite << ": " << r.err;
        EXPECT_FALSE(fs::exists(dir / "suite.json")) << suite;
    }
    r = test::run_cli(
        {"eval", "--suite", "quick", "--klt-window", "3", "--json", (dir / "suite.json").string()});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("window_size must be >= 5"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "suite.json"));
    // A malformed tracks.csv in a run folder is bad input too.
    fs::create_directories(dir / "run");
    fs::create_directories(dir / "seq");
    io::write_model_json(dir / "run" / "model.json", drawer_model(0.01));
    io::write_model_json(dir / "seq" / "ground_truth.json", drawer_model(0.01));
    test::write_text(dir / "run" / "tracks.csv", "feature,frame,u,v,x,y,z,label\n0,0,a,1,,,,0\n");
    r = test::run_cli({"eval", (dir / "run").string(), (dir / "seq").string()});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("tracks.csv:2"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "run" / "eval.json"));
}

// Label images are read at the mask frames and where each kept feature was first seen: a
// labels/ folder that stops short of such a frame, or holds an empty image there, is bad input
// named by folder and frame (or file), and nothing is written.
TEST(CliEval, TruncatedOrEmptyLabelImagesExitTwoAndWriteNothing) {
    test::TempDir dir;
    const RunAndSequence rs = make_run_and_sequence(dir.path());
    const fs::path &run = rs.run, &seq = rs.seq;
    const auto label_file = [&](int t) { return rs.label_file(t); };
    const cv::Mat labels = drawer_labels();
    ASSERT_TRUE(cv::imwrite(label_file(0).string(), labels));
    ASSERT_TRUE(cv::imwrite(label_file(1).string(), labels));
    // Feature 0 on the drawer from frame 0; feature 1, kept on it, seen only from frame 3.
    FeatureTracks tracks(2, 4);
    for (int t = 0; t < 4; ++t) {
        tracks.at(0, t).seen = true;
        tracks.at(0, t).pixel = Eigen::Vector2f(25, 15);
    }
    tracks.at(1, 3).seen = true;
    tracks.at(1, 3).pixel = Eigen::Vector2f(30, 20);
    eval::write_tracks_csv(run / "tracks.csv", tracks, {1, 1});
    auto r = test::run_cli({"eval", run.string(), seq.string(), "--mask-frames", "1"});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("labels"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("no label image for frame 3"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(run / "eval.json"));
    ASSERT_TRUE(cv::imwrite(label_file(2).string(), labels));
    test::write_text(label_file(3), "");
    r = test::run_cli({"eval", run.string(), seq.string(), "--mask-frames", "1"});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("000003.png"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("empty file"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(run / "eval.json"));
    // Complete, the kept feature seen only at frame 3 is labelled there (on the drawer).
    ASSERT_TRUE(cv::imwrite(label_file(3).string(), labels));
    r = test::run_cli({"eval", run.string(), seq.string(), "--mask-frames", "1"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(test::read_text(run / "eval.json"));
    EXPECT_EQ(j["matching"], "overlap");
    EXPECT_EQ(j["bodies"][1]["estimated_id"], 1);
}

TEST(CliEval, LogsSuitePrintsTheMechanismTable) {
    ARTICULATE_REQUIRE_DATA(logs, "articulation-logs");
    test::TempDir dir;
    const auto r = test::run_cli({"eval", "--suite", "logs", "--data", logs.parent_path().string(),
                                  "--json", (dir / "logs.json").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("| cabinet_one | revolute | 10 |"), std::string::npos) << r.out;
    const nlohmann::json j = nlohmann::json::parse(test::read_text(dir / "logs.json"));
    EXPECT_EQ(j["cases"][0]["logs"]["logs"].size(), 50u);
}

TEST(CliEval, SuiteExitsNonZeroWhenACaseCannotRun) {
    test::TempDir dir;  // no data folder: the logs case cannot run
    const auto r = test::run_cli({"eval", "--suite", "logs", "--data", (dir / "none").string()});
    EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
    EXPECT_NE(r.out.find("could not run"), std::string::npos) << r.out;
}

// The target (Katz 2013 Fig. 3): at the default, depth-scaled threshold the bodies at
// 1.5 m separate after 1 cm of relative translation; Katz's fixed 2 cm needs more than 2 cm (no
// pair distance changes by more than the translation). Nonsense thresholds are refused.
TEST(CliEval, SeparationStudyDefaultSeparatesAfterOneCentimetre) {
    const auto r = test::run_cli({"eval", "--suite", "separation", "--trials", "2"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("| 0.0500 | 2.6 | 1.0 |"), std::string::npos) << r.out;
    const auto fixed = test::run_cli(
        {"eval", "--suite", "separation", "--trials", "2", "--epsilon-reference-depth", "0"});
    ASSERT_EQ(fixed.exit_code, 0) << fixed.err;
    EXPECT_NE(fixed.out.find("| 0.0500 | 2.6 | 2.2 |"), std::string::npos) << fixed.out;
    const auto bad = test::run_cli({"eval", "--suite", "separation", "--epsilon", "-0.01"});
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_NE(bad.err.find("epsilon_motion"), std::string::npos) << bad.err;
}

// A suite run with other pipeline settings says so in its markdown and its JSON; the default
// run says nothing of them.
TEST(CliEval, SuiteWithAnotherClusterShareSaysSo) {
    test::TempDir dir;  // no data folder: the logs case cannot run, the outputs are written
    const auto r =
        test::run_cli({"eval", "--suite", "logs", "--data", (dir / "none").string(),
                       "--min-cluster-fraction", "0.01", "--json", (dir / "s.json").string()});
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_EQ(r.out.rfind("Pipeline with --min-cluster-fraction 0.01\n", 0), 0u) << r.out;
    EXPECT_EQ(nlohmann::json::parse(test::read_text(dir / "s.json"))["min_cluster_fraction"], 0.01);
    const auto three =
        test::run_cli({"eval", "--suite", "logs", "--data", (dir / "none").string(),
                       "--min-cluster-fraction", "0.01", "--klt-window", "11", "--motion-boost",
                       "1", "--max-piece-rotation", "100", "--refit-residual-factor", "2",
                       "--noise-reference-depth", "0", "--json", (dir / "t.json").string()});
    EXPECT_EQ(three.exit_code, 1) << three.err;
    EXPECT_EQ(three.out.rfind("Pipeline with --min-cluster-fraction 0.01 --klt-window 11 "
                              "--motion-boost 1 --max-piece-rotation 100 "
                              "--refit-residual-factor 2 --noise-reference-depth 0\n",
                              0),
              0u)
        << three.out;
    const nlohmann::json t = nlohmann::json::parse(test::read_text(dir / "t.json"));
    EXPECT_EQ(t["klt_window"], 11);
    EXPECT_EQ(t["motion_boost"], 1.0);
    EXPECT_EQ(t["max_piece_rotation"], 100.0);
    EXPECT_EQ(t["refit_residual_factor"], 2.0);
    EXPECT_EQ(t["noise_reference_depth"], 0.0);
    const auto bad = test::run_cli({"eval", "--suite", "logs", "--data", (dir / "none").string(),
                                    "--motion-boost", "0.5", "--json", (dir / "b.json").string()});
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_NE(bad.err.find("motion_boost must be in [1, 100]"), std::string::npos) << bad.err;
    EXPECT_FALSE(fs::exists(dir / "b.json"));
    const auto bad_rotation =
        test::run_cli({"eval", "--suite", "logs", "--data", (dir / "none").string(),
                       "--max-piece-rotation", "0", "--json", (dir / "b.json").string()});
    EXPECT_EQ(bad_rotation.exit_code, 2);
    EXPECT_NE(bad_rotation.err.find("max_piece_rotation must be > 0"), std::string::npos)
        << bad_rotation.err;
    EXPECT_FALSE(fs::exists(dir / "b.json"));
    const auto d = test::run_cli({"eval", "--suite", "logs", "--data", (dir / "none").string(),
                                  "--json", (dir / "d.json").string()});
    EXPECT_EQ(d.out.find("min-cluster-fraction"), std::string::npos) << d.out;
    EXPECT_FALSE(
        nlohmann::json::parse(test::read_text(dir / "d.json")).contains("min_cluster_fraction"));
}

}  // namespace
}  // namespace articulate
