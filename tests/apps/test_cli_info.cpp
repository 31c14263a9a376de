// `articulate --help/--version` and `articulate info` on real and broken inputs: exit codes and
// messages as a user sees them.
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "articulate/io/sequence_writer.hpp"
#include "common/test_support.hpp"
#include "common/test_camera.hpp"

namespace articulate {
namespace {

namespace fs = std::filesystem;
using test::run_cli;
using test::TempDir;

fs::path tiny_sequence(const fs::path& dir, int frames) {
    io::SequenceWriter w(dir, test::centred_camera(16, 12, 20.0));
    for (int i = 0; i < frames; ++i) {
        RgbdFrame f;
        f.rgb = cv::Mat(12, 16, CV_8UC3, cv::Scalar(1, 2, 3));
        f.depth = cv::Mat(12, 16, CV_32F, cv::Scalar(0.0f));
        f.depth(cv::Rect(0, 0, 8, 12)) = 1.5f;  // half the pixels measured
        f.timestamp = i / 30.0;
        w.write_frame(f);
    }
    w.finish();
    return dir;
}

TEST(Cli, HelpVersionAndBadUsage) {
    auto r = run_cli({"--help"});
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_NE(r.out.find("info"), std::string::npos);
    r = run_cli({"--version"});
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_NE(r.out.find("articulate "), std::string::npos);
    EXPECT_EQ(run_cli({}).exit_code, 2);
    EXPECT_EQ(run_cli({"no-such-command"}).exit_code, 2);
    EXPECT_EQ(run_cli({"info"}).exit_code, 2);  // missing INPUT
}

TEST(CliInfo, SequenceFolderSummary) {
    TempDir tmp;
    const fs::path seq = tiny_sequence(tmp / "seq", 3);
    const auto r = run_cli({"info", seq.string(), "--json", (tmp / "info.json").string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("sequence folder"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("frames_read:         3"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("valid_depth_share:   0.5"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("depth_range_m:       [1.5, 1.5]"), std::string::npos) << r.out;
    EXPECT_NE(test::read_text(tmp / "info.json").find("\"width\": 16"), std::string::npos);
}

TEST(CliInfo, BrokenInputsExitTwoNamingTheFile) {
    TempDir tmp;
    const fs::path seq = tiny_sequence(tmp / "seq", 3);
    test::write_text(seq / "rgb" / "000001.png", "");
    auto r = run_cli({"info", seq.string()});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("rgb/000001.png: empty file (0 bytes)"), std::string::npos) << r.err;
    EXPECT_NE(r.out.find("frames_read:         2"), std::string::npos) << r.out;  // the rest is still read

    fs::create_directories(tmp / "empty");
    r = run_cli({"info", (tmp / "empty").string()});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("empty folder"), std::string::npos) << r.err;

    test::write_text(tmp / "bad.log", "1 2\n");
    r = run_cli({"info", (tmp / "bad.log").string()});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("bad.log:1: expected 3 columns"), std::string::npos) << r.err;

    test::write_text(tmp / "broken.avi", "not a video at all");
    r = run_cli({"info", (tmp / "broken.avi").string()});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("cannot be opened as a video"), std::string::npos) << r.err;

    r = run_cli({"info", (tmp / "missing").string(), "--json", (tmp / "out.json").string()});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_FALSE(fs::exists(tmp / "out.json"));  // no half-written output
}

TEST(CliInfo, RealRecordings) {
    ARTICULATE_REQUIRE_DATA(tum, "rgbd-frames/tum");
    auto r = run_cli({"info", tum.string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("width:               640"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("frames_read:         1"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("fx:                  525"), std::string::npos) << r.out;

    ARTICULATE_REQUIRE_DATA(icl, "rgbd-frames/icl-nuim");
    r = run_cli({"info", icl.string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("frames_read:         5"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("fx:                  481.2"), std::string::npos) << r.out;

    ARTICULATE_REQUIRE_DATA(video, "rbo-videos/laptop01.avi");
    r = run_cli({"info", video.string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("video"), std::string::npos);
    EXPECT_NE(r.out.find("height:              480"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("has_depth:           false"), std::string::npos) << r.out;

    ARTICULATE_REQUIRE_DATA(log, "articulation-logs/drawer_one/001.log");
    r = run_cli({"info", log.string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("trajectory log"), std::string::npos);
    EXPECT_NE(r.out.find("columns:             3"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace articulate
