// `articulate push-points` on a synthetic L of two boxes (as PCD and as an RGB-D sequence
// folder), on a real mOSD scene, and its errors.
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common/test_support.hpp"
#include "interaction/synthetic_table.hpp"

namespace {

using articulate::test::Box;
using articulate::test::run_cli;
using articulate::test::TempDir;
namespace fs = std::filesystem;

const std::vector<Box> kL{{{-0.10, -0.05, 0.0}, {0.0, 0.05, 0.08}}, {{0.0, -0.05, 0.0}, {0.08, 0.15, 0.06}}};

void write_ascii_pcd(const fs::path& path, const articulate::interaction::OrganizedCloud& c) {
    std::ofstream f(path);
    f << "VERSION 0.7\nFIELDS x y z label\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH " << c.width
      << "\nHEIGHT " << c.height << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << c.points.size()
      << "\nDATA ascii\n";
    for (size_t i = 0; i < c.points.size(); ++i) {
        const auto& p = c.points[i];
        if (c.is_valid_point(static_cast<int>(i))) f << p.x() << " " << p.y() << " " << p.z() << " " << c.labels[i] << "\n";
        else f << "nan nan nan 0\n";
    }
}

void expect_l_corner(const nlohmann::json& j, const articulate::test::SyntheticTable& s) {
    const Eigen::Vector3d n(j["table"]["normal"][0], j["table"]["normal"][1], j["table"]["normal"][2]);
    EXPECT_NEAR(n.dot(s.normal_camera()), 1.0, 1e-4);
    EXPECT_NEAR(j["table"]["d"].get<double>(), s.d_camera(), 5e-3);
    ASSERT_EQ(j["proposals"].size(), 1u) << j.dump();
    const auto& p = j["proposals"][0];
    const Eigen::Vector3d point(p["point"][0], p["point"][1], p["point"][2]);
    const Eigen::Vector3d contact = s.to_table(point);
    EXPECT_LT((contact.head<2>() - Eigen::Vector2d(0.0, 0.05)).norm(), 0.015) << contact.transpose();
    const Eigen::Vector2d pixel(p["pixel"][0], p["pixel"][1]);
    EXPECT_LT((pixel - *s.camera.project(point)).norm(), 1e-6);
    const Eigen::Vector3d dir(p["direction"][0], p["direction"][1], p["direction"][2]);
    EXPECT_NEAR(dir.norm(), 1.0, 1e-9);
}

TEST(CliPushPoints, SyntheticPcd) {
    const auto s = articulate::test::render_table(kL);
    TempDir tmp;
    write_ascii_pcd(tmp / "l.pcd", s.cloud);
    const auto r = run_cli({"push-points", (tmp / "l.pcd").string(), "--json", (tmp / "p.json").string(),
                            "--image", (tmp / "p.png").string(), "--top-view", (tmp / "t.png").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    expect_l_corner(nlohmann::json::parse(articulate::test::read_text(tmp / "p.json")), s);
    const cv::Mat img = cv::imread((tmp / "p.png").string());
    EXPECT_EQ(img.size(), cv::Size(640, 480));
    EXPECT_FALSE(cv::imread((tmp / "t.png").string()).empty());
}

TEST(CliPushPoints, RgbdSequenceFolderAndRandomBaselineOnStdout) {
    const auto s = articulate::test::render_table(kL);
    TempDir tmp;
    const fs::path seq = tmp / "seq";
    fs::create_directories(seq / "rgb");
    fs::create_directories(seq / "depth");
    articulate::test::write_text(seq / "camera.json",
                                 R"({"width":640,"height":480,"fx":525,"fy":525,"cx":319.5,"cy":239.5,"depth_scale":0.001})");
    cv::Mat depth(480, 640, CV_16UC1, cv::Scalar(0)), rgb(480, 640, CV_8UC3, cv::Scalar(90, 120, 150));
    for (int i = 0; i < static_cast<int>(s.cloud.points.size()); ++i)
        if (s.cloud.is_valid_point(i))
            depth.at<uint16_t>(i / 640, i % 640) = static_cast<uint16_t>(std::lround(s.cloud.points[i].z() * 1000.0));
    cv::imwrite((seq / "rgb" / "000000.png").string(), rgb);
    cv::imwrite((seq / "depth" / "000000.png").string(), depth);
    const auto r = run_cli({"push-points", seq.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    expect_l_corner(nlohmann::json::parse(r.out), s);

    const auto rr = run_cli({"push-points", seq.string(), "--method", "random", "--max", "7", "--seed", "3"});
    ASSERT_EQ(rr.exit_code, 0) << rr.err;
    EXPECT_EQ(nlohmann::json::parse(rr.out)["proposals"].size(), 7u);
}

TEST(CliPushPoints, RealMosdScene) {
    ARTICULATE_REQUIRE_DATA(file, "mosd/test60.pcd");
    TempDir tmp;
    const auto r = run_cli({"push-points", file.string(), "--json", (tmp / "p.json").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(articulate::test::read_text(tmp / "p.json"));
    EXPECT_GE(j["proposals"].size(), 3u);
    // Scores are sorted, pixels inside the image.
    double last = 1e9;
    for (const auto& p : j["proposals"]) {
        EXPECT_LE(p["score"].get<double>(), last);
        last = p["score"].get<double>();
        EXPECT_GE(p["pixel"][0].get<double>(), 0.0);
        EXPECT_LT(p["pixel"][0].get<double>(), 640.0);
    }
}

TEST(CliPushPoints, BadInputExitsTwoAndWritesNothing) {
    TempDir tmp;
    const std::string out = (tmp / "p.json").string();
    auto r = run_cli({"push-points", (tmp / "missing.pcd").string(), "--json", out});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("missing.pcd"), std::string::npos) << r.err;
    articulate::test::write_text(tmp / "f.pcd", "VERSION 0.7\nFIELDS a b c\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                                                "WIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n1 2 3\n");
    r = run_cli({"push-points", (tmp / "f.pcd").string(), "--json", out});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("x y z"), std::string::npos) << r.err;
    r = run_cli({"push-points", (tmp / "f.pcd").string(), "--method", "magic"});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("--method"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
}

}  // namespace
