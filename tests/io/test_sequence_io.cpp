// Frame sources: a written sequence reads back; every kind of broken recording fails with the
// file and the problem named; the shared real recordings open with their true sizes.
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "articulate/core/error.hpp"
#include "articulate/io/camera_io.hpp"
#include "articulate/io/frame_source.hpp"
#include "articulate/io/label_image.hpp"
#include "articulate/io/model_io.hpp"
#include "articulate/io/sequence_writer.hpp"
#include "common/test_support.hpp"
#include "common/test_camera.hpp"

namespace articulate {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

PinholeCamera small_camera() { return test::centred_camera(32, 24, 30.0); }

RgbdFrame make_frame(const PinholeCamera& c, int i) {
    RgbdFrame f;
    f.index = i;
    f.timestamp = 0.1 * i;
    f.rgb = cv::Mat(c.height, c.width, CV_8UC3, cv::Scalar(10 * i, 20, 30));
    f.depth = cv::Mat(c.height, c.width, CV_32F, cv::Scalar(1.0f + 0.1234567f * i));
    f.depth.at<float>(0, 0) = 0.0f;
    f.depth.at<float>(1, 0) = std::nanf("");
    return f;
}

fs::path write_sequence(const fs::path& dir, int frames) {
    const PinholeCamera c = small_camera();
    io::SequenceWriter w(dir, c);
    for (int i = 0; i < frames; ++i) {
        cv::Mat labels(c.height, c.width, CV_16U, cv::Scalar(i));
        w.write_frame(make_frame(c, i), labels);
    }
    w.finish();
    return dir;
}

std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

// Opens and reads every frame; returns the InputError message ("" if none).
std::string read_all_error(const fs::path& dir) {
    return error_of([&] {
        auto s = io::open_frame_source(dir);
        while (s->next()) {
        }
    });
}

TEST(SequenceFolder, WriteReadRoundTripQuantisesDepthToItsScale) {
    TempDir tmp;
    const fs::path dir = write_sequence(tmp / "seq", 3);
    EXPECT_FALSE(fs::exists(tmp / ".seq.partial"));
    auto s = io::open_frame_source(dir);
    EXPECT_EQ(s->kind(), "sequence folder");
    EXPECT_EQ(s->num_frames(), 3);
    EXPECT_TRUE(s->has_depth());
    EXPECT_EQ(s->camera().width, 32);
    EXPECT_DOUBLE_EQ(s->camera().fx, 30.0);
    for (int i = 0; i < 3; ++i) {
        const auto f = s->next();
        ASSERT_TRUE(f);
        EXPECT_EQ(f->index, i);
        EXPECT_NEAR(f->timestamp, 0.1 * i, 1e-9);
        EXPECT_EQ(f->rgb.at<cv::Vec3b>(5, 5)[0], 10 * i);
        const float truth = 1.0f + 0.1234567f * i;
        EXPECT_LE(std::abs(f->depth.at<float>(5, 5) - truth), 0.0005 + 1e-6);  // half of 1 mm
        EXPECT_EQ(f->depth.at<float>(0, 0), 0.0f);  // no measurement stays 0
        EXPECT_EQ(f->depth.at<float>(1, 0), 0.0f);  // NaN is stored as "no measurement"
        EXPECT_EQ(io::read_sequence_labels(dir, i)->at<uint16_t>(3, 3), i);
    }
    EXPECT_FALSE(s->next());
    s->rewind();
    EXPECT_EQ(s->next()->index, 0);
}

TEST(SequenceFolder, WriterLeavesNothingWhenNotFinished) {
    TempDir tmp;
    {
        io::SequenceWriter w(tmp / "seq", small_camera());
        w.write_frame(make_frame(small_camera(), 0));
    }
    EXPECT_FALSE(fs::exists(tmp / "seq"));
    EXPECT_TRUE(fs::is_empty(tmp.path()));
}

TEST(SequenceFolder, BadInputsNameFileAndProblem) {
    TempDir tmp;
    // Empty folder.
    fs::create_directories(tmp / "empty");
    EXPECT_NE(read_all_error(tmp / "empty").find("empty folder"), std::string::npos);

    // Missing camera.json.
    fs::path d = write_sequence(tmp / "nocam", 2);
    fs::remove(d / "camera.json");
    std::string e = read_all_error(d);
    EXPECT_NE(e.find("camera.json"), std::string::npos) << e;
    EXPECT_NE(e.find("missing"), std::string::npos) << e;

    // Malformed camera.json.
    d = write_sequence(tmp / "badcam", 2);
    test::write_text(d / "camera.json", "{\"width\": 32, \"height\": ");
    e = read_all_error(d);
    EXPECT_NE(e.find("camera.json"), std::string::npos) << e;
    EXPECT_NE(e.find("malformed JSON"), std::string::npos) << e;
    test::write_text(d / "camera.json", "{\"width\": 32, \"height\": 24, \"fx\": -1, \"fy\": 30, \"cx\": 1, \"cy\": 1}");
    EXPECT_NE(read_all_error(d).find("focal"), std::string::npos);

    // Depth of the wrong size.
    d = write_sequence(tmp / "depthsize", 2);
    cv::imwrite((d / "depth" / "000001.png").string(), cv::Mat(10, 10, CV_16U, cv::Scalar(1000)));
    e = read_all_error(d);
    EXPECT_NE(e.find("000001.png"), std::string::npos) << e;
    EXPECT_NE(e.find("10x10, expected 32x24"), std::string::npos) << e;

    // Depth of the wrong type (8-bit colour).
    d = write_sequence(tmp / "depthtype", 2);
    cv::imwrite((d / "depth" / "000000.png").string(), cv::Mat(24, 32, CV_8UC3, cv::Scalar(1, 2, 3)));
    e = read_all_error(d);
    EXPECT_NE(e.find("16-bit single-channel"), std::string::npos) << e;

    // A 0-byte PNG and a PNG that is not an image.
    d = write_sequence(tmp / "zero", 2);
    test::write_text(d / "rgb" / "000001.png", "");
    e = read_all_error(d);
    EXPECT_NE(e.find("rgb/000001.png"), std::string::npos) << e;
    EXPECT_NE(e.find("0 bytes"), std::string::npos) << e;
    test::write_text(d / "rgb" / "000001.png", "this is not a png");
    EXPECT_NE(read_all_error(d).find("unreadable"), std::string::npos);

    // A gap in the numbering.
    d = write_sequence(tmp / "gap", 4);
    fs::remove(d / "rgb" / "000002.png");
    fs::remove(d / "depth" / "000002.png");
    e = read_all_error(d);
    EXPECT_NE(e.find("gap in frame numbering"), std::string::npos) << e;
    EXPECT_NE(e.find("000001.png is followed by 000003.png"), std::string::npos) << e;

    // A depth image missing for one frame.
    d = write_sequence(tmp / "nodepth", 2);
    fs::remove(d / "depth" / "000001.png");
    EXPECT_NE(read_all_error(d).find("depth/000001.png: missing"), std::string::npos);

    // No rgb/ images at all.
    d = write_sequence(tmp / "norgb", 1);
    fs::remove_all(d / "rgb");
    fs::create_directories(d / "rgb");
    EXPECT_NE(read_all_error(d).find("holds no PNG/JPEG"), std::string::npos);

    // A missing path.
    EXPECT_NE(read_all_error(tmp / "nothing-here").find("not found"), std::string::npos);
}

TEST(Video, UnopenableFilesAreInputErrors) {
    TempDir tmp;
    test::write_text(tmp / "empty.avi", "");
    EXPECT_NE(error_of([&] { io::open_video(tmp / "empty.avi"); }).find("0 bytes"), std::string::npos);
    test::write_text(tmp / "garbage.avi", std::string(4096, 'x'));
    EXPECT_NE(error_of([&] { io::open_frame_source(tmp / "garbage.avi"); }).find("cannot be opened as a video"),
              std::string::npos);
    EXPECT_NE(error_of([&] { io::open_video(tmp / "absent.mp4"); }).find("not found"), std::string::npos);
}

TEST(RealData, TumFramePair) {
    ARTICULATE_REQUIRE_DATA(dir, "rgbd-frames/tum");
    auto s = io::open_frame_source(dir);
    EXPECT_EQ(s->num_frames(), 1);
    EXPECT_EQ(s->camera().width, 640);
    EXPECT_EQ(s->camera().height, 480);
    EXPECT_DOUBLE_EQ(s->camera().fx, 525.0);
    EXPECT_DOUBLE_EQ(s->camera().depth_scale, 1.0 / 5000.0);
    const auto f = s->next();
    ASSERT_TRUE(f);
    // An indoor scene: the valid depth lies between 0.3 m and 10 m.
    double lo = 1e9, hi = 0;
    int valid = 0;
    for (int r = 0; r < f->depth.rows; ++r)
        for (int c = 0; c < f->depth.cols; ++c)
            if (const float z = f->depth.at<float>(r, c); valid_depth(z)) {
                lo = std::min<double>(lo, z);
                hi = std::max<double>(hi, z);
                ++valid;
            }
    EXPECT_GT(valid, 640 * 480 / 2);
    EXPECT_GT(lo, 0.3);
    EXPECT_LT(hi, 10.0);
}

TEST(RealData, IclNuimFolder) {
    ARTICULATE_REQUIRE_DATA(dir, "rgbd-frames/icl-nuim");
    auto s = io::open_frame_source(dir);
    EXPECT_EQ(s->num_frames(), 5);
    EXPECT_EQ(s->camera().width, 640);
    EXPECT_DOUBLE_EQ(s->camera().fx, 481.2);
    int n = 0;
    while (auto f = s->next()) {
        EXPECT_EQ(f->rgb.cols, 640);
        EXPECT_EQ(f->depth.rows, 480);
        ++n;
    }
    EXPECT_EQ(n, 5);
}

TEST(RealData, RboVideoDecodesAsManyFramesAsItsHeaderSays) {
    ARTICULATE_REQUIRE_DATA(file, "rbo-videos/laptop01.avi");
    auto s = io::open_frame_source(file);
    EXPECT_EQ(s->kind(), "video");
    EXPECT_FALSE(s->has_depth());
    EXPECT_EQ(s->camera().width, 640);
    EXPECT_EQ(s->camera().height, 480);
    int n = 0;
    while (auto f = s->next()) {
        EXPECT_EQ(f->rgb.type(), CV_8UC3);
        ++n;
    }
    EXPECT_GT(n, 10);
    EXPECT_NEAR(n, s->num_frames(), 1);
}

}  // namespace
}  // namespace articulate
