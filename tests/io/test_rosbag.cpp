// The ROS bag reader (io::open_rosbag) against bags written by ROS's own message classes and
// rosbag_storage (bag_writer.cpp), the real truncated bags of ../shared/data/rosbag, and
// `articulate info` / `articulate run` on a bag made from a simulated sequence (the same model
// as from the sequence folder).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "articulate/core/error.hpp"
#include "articulate/io/frame_source.hpp"
#include "bag_writer.hpp"
#include "common/test_support.hpp"

using namespace articulate;
using test::BagMessage;
using test::TempDir;
namespace fs = std::filesystem;

namespace {

constexpr int kW = 64, kH = 48;

std::vector<std::uint8_t> bytes_of(const cv::Mat& m) {
    std::vector<std::uint8_t> out;
    for (int r = 0; r < m.rows; ++r)
        out.insert(out.end(), m.ptr<std::uint8_t>(r),
                   m.ptr<std::uint8_t>(r) + m.cols * m.elemSize());
    return out;
}

BagMessage image(const std::string& topic, double time, const cv::Mat& m, const std::string& enc) {
    BagMessage b;
    b.topic = topic;
    b.time = time;
    b.width = m.cols;
    b.height = m.rows;
    b.encoding = enc;
    b.step = static_cast<std::uint32_t>(m.cols * m.elemSize());
    b.data = bytes_of(m);
    return b;
}

BagMessage camera_info(const std::string& topic, double time, double fx, double fy, double cx,
                       double cy) {
    BagMessage b;
    b.kind = BagMessage::Kind::CameraInfo;
    b.topic = topic;
    b.time = time;
    b.width = kW;
    b.height = kH;
    b.fx = fx;
    b.fy = fy;
    b.cx = cx;
    b.cy = cy;
    return b;
}

cv::Mat random_colour(unsigned seed) {
    cv::Mat m(kH, kW, CV_8UC3);
    cv::RNG(seed).fill(m, cv::RNG::UNIFORM, 0, 256);
    return m;
}

/// Millimetres 400-4000 with every seventh pixel 0 (no measurement).
cv::Mat random_depth_mm(unsigned seed) {
    cv::Mat m(kH, kW, CV_16UC1);
    cv::RNG(seed).fill(m, cv::RNG::UNIFORM, 400, 4000);
    for (int i = 0; i < m.rows * m.cols; i += 7) m.at<std::uint16_t>(i / m.cols, i % m.cols) = 0;
    return m;
}

bool same(const cv::Mat& a, const cv::Mat& b) {
    if (a.size() != b.size() || a.type() != b.type()) return false;
    cv::Mat diff;
    cv::compare(a, b, diff, cv::CMP_NE);
    return cv::countNonZero(diff.reshape(1)) == 0;
}

template <class F>
std::string input_error(F&& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

/// Copies the first `bytes` of `from` to `to`: a recording cut short.
void cut_copy(const fs::path& from, const fs::path& to, std::uintmax_t bytes) {
    std::ifstream in(from, std::ios::binary);
    std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(to, std::ios::binary) << all.substr(0, bytes);
}

}  // namespace

// Colour and registered depth with their camera_info: every pixel as written, depth in metres,
// the intrinsics of the camera_info, the header stamps as timestamps.
TEST(Rosbag, ColourDepthAndIntrinsicsAsWritten) {
    TempDir dir;
    std::vector<BagMessage> msgs;
    std::vector<cv::Mat> colour, depth;
    msgs.push_back(camera_info("/camera/rgb/camera_info", 100.0, 531.5, 529.0, 31.7, 23.2));
    for (int t = 0; t < 5; ++t) {
        colour.push_back(random_colour(10 + t));
        depth.push_back(random_depth_mm(20 + t));
        msgs.push_back(image("/camera/rgb/image_raw", 100.0 + t / 30.0, colour.back(), "bgr8"));
        // Depth 5 ms after the colour: paired with it.
        msgs.push_back(
            image("/camera/depth_registered/image_raw", 100.005 + t / 30.0, depth.back(), "16UC1"));
    }
    test::write_bag(dir / "a.bag", msgs);

    const auto src = io::open_frame_source(dir / "a.bag");
    EXPECT_EQ(src->kind(), "ROS bag");
    EXPECT_EQ(src->num_frames(), 5);
    EXPECT_TRUE(src->has_depth());
    EXPECT_EQ(src->camera().width, kW);
    EXPECT_EQ(src->camera().height, kH);
    EXPECT_DOUBLE_EQ(src->camera().fx, 531.5);
    EXPECT_DOUBLE_EQ(src->camera().fy, 529.0);
    EXPECT_DOUBLE_EQ(src->camera().cx, 31.7);
    EXPECT_DOUBLE_EQ(src->camera().cy, 23.2);
    using Details = std::vector<std::pair<std::string, std::string>>;
    EXPECT_EQ(src->details(),
              (Details{{"colour_topic", "/camera/rgb/image_raw (sensor_msgs/Image)"},
                       {"depth_topic", "/camera/depth_registered/image_raw (sensor_msgs/Image)"},
                       {"camera_info_topic", "/camera/rgb/camera_info"},
                       {"index", "yes"}}));
    for (int pass = 0; pass < 2; ++pass) {  // and again after rewind
        for (int t = 0; t < 5; ++t) {
            const auto f = src->next();
            ASSERT_TRUE(f) << t;
            EXPECT_EQ(f->index, t);
            EXPECT_NEAR(f->timestamp, 100.0 + t / 30.0, 1e-6);
            EXPECT_TRUE(same(f->rgb, colour[static_cast<size_t>(t)])) << t;
            ASSERT_EQ(f->depth.type(), CV_32FC1);
            for (int i = 0; i < kW * kH; i += 13) {
                const int r = i / kW, c = i % kW;
                const std::uint16_t mm = depth[static_cast<size_t>(t)].at<std::uint16_t>(r, c);
                EXPECT_FLOAT_EQ(f->depth.at<float>(r, c), static_cast<float>(mm * 0.001))
                    << t << " " << r << " " << c;
            }
        }
        EXPECT_FALSE(src->next());
        src->rewind();
    }
}

// rgb8, rgba8 and mono8 colour become BGR, a padded row step is honoured, float depth keeps its
// NaN (no measurement); without a camera_info the intrinsics are the Kinect-class default.
TEST(Rosbag, EncodingsAndRowStep) {
    TempDir dir;
    const cv::Mat bgr = random_colour(3);
    cv::Mat rgb, rgba, grey;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    cv::cvtColor(bgr, rgba, cv::COLOR_BGR2RGBA);
    cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
    cv::Mat metres(kH, kW, CV_32FC1, cv::Scalar(1.25f));
    metres.at<float>(5, 7) = std::numeric_limits<float>::quiet_NaN();
    for (const auto& [enc, m] : std::vector<std::pair<std::string, cv::Mat>>{
             {"rgb8", rgb}, {"rgba8", rgba}, {"mono8", grey}}) {
        BagMessage c = image("/cam/image", 1.0, m, enc);
        // Rows padded by 8 bytes, as some drivers align them.
        const size_t row = static_cast<size_t>(kW) * m.elemSize();
        std::vector<std::uint8_t> padded;
        for (int r = 0; r < kH; ++r) {
            padded.insert(padded.end(), c.data.begin() + static_cast<std::ptrdiff_t>(r * row),
                          c.data.begin() + static_cast<std::ptrdiff_t>((r + 1) * row));
            padded.insert(padded.end(), 8, 0xAB);
        }
        c.data = padded;
        c.step = static_cast<std::uint32_t>(row + 8);
        const fs::path file = dir / (enc + ".bag");
        test::write_bag(file, {c, image("/cam/depth", 1.001, metres, "32FC1")});
        const auto src = io::open_rosbag(file);
        EXPECT_DOUBLE_EQ(src->camera().fx, 525.0 * kW / 640.0) << enc;
        EXPECT_DOUBLE_EQ(src->camera().cx, (kW - 1) / 2.0) << enc;
        const auto f = src->next();
        ASSERT_TRUE(f) << enc;
        cv::Mat want = bgr;
        if (enc == "mono8") cv::cvtColor(grey, want, cv::COLOR_GRAY2BGR);
        EXPECT_TRUE(same(f->rgb, want)) << enc;
        EXPECT_FLOAT_EQ(f->depth.at<float>(0, 0), 1.25f);
        EXPECT_TRUE(std::isnan(f->depth.at<float>(5, 7)));
    }
}

// image_transport's compressed topics: PNG colour and 16-bit compressedDepth (a 12-byte
// configuration header before the PNG).
TEST(Rosbag, CompressedColourAndDepth) {
    TempDir dir;
    const cv::Mat bgr = random_colour(5);
    const cv::Mat mm = random_depth_mm(6);
    std::vector<std::uint8_t> png, depth_png;
    cv::imencode(".png", bgr, png);
    cv::imencode(".png", mm, depth_png);
    BagMessage c;
    c.kind = BagMessage::Kind::CompressedImage;
    c.topic = "/camera/rgb/image_raw/compressed";
    c.time = 2.0;
    c.encoding = "bgr8; png compressed bgr8";
    c.data = png;
    BagMessage d = c;
    d.topic = "/camera/depth_registered/image_raw/compressedDepth";
    d.encoding = "16UC1; compressedDepth";
    d.data.assign(12, 0);
    d.data.insert(d.data.end(), depth_png.begin(), depth_png.end());
    test::write_bag(dir / "c.bag", {c, d});
    const auto src = io::open_rosbag(dir / "c.bag");
    ASSERT_TRUE(src->has_depth());
    const auto f = src->next();
    ASSERT_TRUE(f);
    EXPECT_TRUE(same(f->rgb, bgr));
    EXPECT_FLOAT_EQ(f->depth.at<float>(1, 2),
                    static_cast<float>(mm.at<std::uint16_t>(1, 2) * 0.001));
}

// Depth pairs with the colour frame nearest in time within 16 ms, else the frame has none (NaN);
// a registered depth topic wins over an unregistered one with more messages; a bag without
// depth is RGB-only.
TEST(Rosbag, DepthPairingAndTopicChoice) {
    TempDir dir;
    std::vector<BagMessage> msgs;
    for (int t = 0; t < 3; ++t) {
        msgs.push_back(image("/camera/rgb/image_raw", 10.0 + t / 30.0, random_colour(t), "bgr8"));
        if (t != 1)  // frame 1: the nearest depth is 25 ms away
            msgs.push_back(image("/camera/depth_registered/image_raw", 10.0 + t / 30.0 + 0.008,
                                 random_depth_mm(40 + t), "16UC1"));
        for (int k = 0; k < 3; ++k)  // the unregistered depth: more messages, never chosen
            msgs.push_back(image("/camera/depth/image_raw", 10.0 + t / 30.0 + 0.001 * k,
                                 cv::Mat(kH, kW, CV_16UC1, cv::Scalar(9999)), "16UC1"));
    }
    test::write_bag(dir / "p.bag", msgs);
    const auto src = io::open_rosbag(dir / "p.bag");
    EXPECT_EQ(src->num_frames(), 3);
    for (int t = 0; t < 3; ++t) {
        const auto f = src->next();
        ASSERT_TRUE(f);
        if (t == 1) {
            EXPECT_EQ(cv::countNonZero(f->depth == f->depth), 0) << "frame 1 has no depth";
        } else {
            const float want =
                static_cast<float>(random_depth_mm(40 + t).at<std::uint16_t>(3, 4) * 0.001);
            EXPECT_FLOAT_EQ(f->depth.at<float>(3, 4), want) << t;
        }
    }
    // Named topics instead of the choice: the unregistered depth, when asked for.
    const auto asked = io::open_frame_source(dir / "p.bag", {"", "/camera/depth/image_raw"});
    EXPECT_FLOAT_EQ(asked->next()->depth.at<float>(3, 4), 9.999f);
    EXPECT_EQ(asked->details().at(1).second, "/camera/depth/image_raw (sensor_msgs/Image)");
    const std::string missing = input_error([&] { io::open_rosbag(dir / "p.bag", {"/nope", ""}); });
    EXPECT_NE(missing.find("has no topic /nope; topics: /camera/depth/image_raw"),
              std::string::npos)
        << missing;
    const std::string wrong = input_error([&] {
        io::open_rosbag(dir / "p.bag", {"", "/camera/rgb/image_raw"});
    });
    EXPECT_NE(wrong.find("holds no depth images"), std::string::npos) << wrong;
    const auto r = test::run_cli({"info", dir.path().string(), "--colour-topic", "/a"});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("topics apply to bags only"), std::string::npos) << r.err;

    test::write_bag(dir / "rgb.bag", {image("/cam/image", 1.0, random_colour(1), "bgr8")});
    const auto rgb_only = io::open_rosbag(dir / "rgb.bag");
    EXPECT_FALSE(rgb_only->has_depth());
    EXPECT_EQ(rgb_only->details().at(1).second, "none");
    EXPECT_EQ(rgb_only->details().at(2).second, "none (default intrinsics)");

    // A colour topic wins over a grey one (a depth or IR visualisation in mono8) with more
    // messages; among grey ones alone, the one with the most.
    std::vector<BagMessage> views;
    for (int t = 0; t < 3; ++t) {
        cv::Mat grey(kH, kW, CV_8UC1, cv::Scalar(40 * t));
        views.push_back(image("/viz/depth", 1.0 + t / 30.0, grey, "mono8"));
        if (t < 2) views.push_back(image("/viz/colour", 1.0 + t / 30.0, random_colour(t), "bgr8"));
    }
    test::write_bag(dir / "views.bag", views);
    EXPECT_EQ(io::open_rosbag(dir / "views.bag")->details().at(0).second,
              "/viz/colour (sensor_msgs/Image)");
    views.erase(std::remove_if(views.begin(), views.end(),
                               [](const BagMessage& m) { return m.encoding == "bgr8"; }),
                views.end());
    test::write_bag(dir / "grey.bag", views);
    EXPECT_EQ(io::open_rosbag(dir / "grey.bag")->num_frames(), 3);
}

// Bad input: a clear message naming the file (and the topic and message where one is at
// fault), never a crash.
TEST(Rosbag, BadInputNamesTheProblem) {
    TempDir dir;
    const auto expect_error = [](const fs::path& file, const std::string& part, bool at_open) {
        const std::string what = input_error([&] {
            auto src = io::open_frame_source(file);
            if (!at_open)
                while (src->next()) {
                }
        });
        EXPECT_NE(what.find(file.string()), std::string::npos) << what;
        EXPECT_NE(what.find(part), std::string::npos) << what;
    };
    test::write_text(dir / "text.bag", "not a bag\n");
    expect_error(dir / "text.bag", "not a ROS bag", true);
    test::write_text(dir / "empty.bag", "");
    expect_error(dir / "empty.bag", "empty", true);
    expect_error(dir / "missing.bag", "not found", true);

    // Bags cut short (the index is written last, at close) with nothing to read before the cut,
    // or compressed chunks, which are read only through the index.
    std::vector<BagMessage> msgs;
    for (int t = 0; t < 4; ++t)
        msgs.push_back(image("/cam/image", 1.0 + t / 30.0, random_colour(t), "bgr8"));
    test::write_bag(dir / "full.bag", msgs);
    cut_copy(dir / "full.bag", dir / "header.bag", 5000);  // the bag header record and a bit
    expect_error(dir / "header.bag", "no complete message", true);
    test::write_bag(dir / "bz2.bag", msgs, true);
    cut_copy(dir / "bz2.bag", dir / "bz2_cut.bag", fs::file_size(dir / "bz2.bag") / 2);
    expect_error(dir / "bz2_cut.bag", "has no index, and its chunks are compressed (bz2)", true);

    test::write_bag(dir / "info.bag", {camera_info("/cam/camera_info", 1.0, 500, 500, 32, 24)});
    expect_error(dir / "info.bag", "no colour image topic", true);
    expect_error(dir / "info.bag", "/cam/camera_info (sensor_msgs/CameraInfo)", true);

    BagMessage shortened = image("/cam/image", 1.1, random_colour(2), "bgr8");
    shortened.data.resize(shortened.data.size() / 2);
    test::write_bag(dir / "short.bag",
                    {image("/cam/image", 1.0, random_colour(1), "bgr8"), shortened});
    expect_error(dir / "short.bag", "topic /cam/image, message 1", false);
    expect_error(dir / "short.bag", "needs 9216 bytes, has 4608", false);

    test::write_bag(dir / "enc.bag", {image("/cam/image", 1.0, random_colour(1), "bgr8"),
                                      image("/cam/image", 1.1, random_depth_mm(2), "16UC1")});
    expect_error(dir / "enc.bag", "message 1: encoding '16UC1', where the topic began with colour",
                 false);

    cv::Mat small(kH / 2, kW / 2, CV_8UC3, cv::Scalar(1, 2, 3));
    test::write_bag(dir / "size.bag", {image("/cam/image", 1.0, random_colour(1), "bgr8"),
                                       image("/cam/image", 1.1, small, "bgr8")});
    expect_error(dir / "size.bag", "the first frame 64x48", false);

    test::write_bag(
        dir / "unreg.bag",
        {image("/cam/image", 1.0, random_colour(1), "bgr8"),
         image("/cam/depth", 1.0, cv::Mat(kH / 2, kW / 2, CV_16UC1, cv::Scalar(1000)), "16UC1")});
    expect_error(dir / "unreg.bag", "registered to the colour camera", false);
}

// A bag cut short has no index; it is read record by record up to the cut, whether the cut falls
// inside a chunk (one chunk: the default threshold) or after whole chunks (small chunks), and
// gives the frames of the whole bag before the cut, pixel for pixel, with their depth.
TEST(Rosbag, BagCutShortIsReadRecordByRecord) {
    TempDir dir;
    std::vector<BagMessage> msgs;
    for (int t = 0; t < 8; ++t) {
        msgs.push_back(image("/cam/image", 1.0 + t / 30.0, random_colour(t), "bgr8"));
        msgs.push_back(image("/cam/depth_registered", 1.0 + t / 30.0, random_depth_mm(t), "16UC1"));
    }
    for (const std::uint32_t chunk : {0u, 20000u}) {
        const fs::path full = dir / ("full" + std::to_string(chunk) + ".bag");
        const fs::path cut = dir / ("cut" + std::to_string(chunk) + ".bag");
        test::write_bag(full, msgs, false, chunk);
        cut_copy(full, cut, fs::file_size(full) * 6 / 10);
        auto whole = io::open_frame_source(full);
        auto part = io::open_frame_source(cut);
        EXPECT_GE(part->num_frames(), 3) << chunk;
        EXPECT_LT(part->num_frames(), 8) << chunk;
        EXPECT_TRUE(part->has_depth());
        std::string index;
        for (const auto& [k, v] : part->details())
            if (k == "index") index = v;
        EXPECT_NE(index.find("none: read record by record"), std::string::npos) << index;
        EXPECT_NE(index.find("the last record is cut off"), std::string::npos) << index;
        int n = 0;
        while (auto f = part->next()) {
            auto g = whole->next();
            ASSERT_TRUE(g.has_value());
            EXPECT_TRUE(same(f->rgb, g->rgb)) << chunk << " frame " << n;
            EXPECT_TRUE(same(f->depth, g->depth)) << chunk << " frame " << n;
            EXPECT_DOUBLE_EQ(f->timestamp, g->timestamp);
            ++n;
        }
        EXPECT_EQ(n, part->num_frames());
    }
}

// The real bags of the shared data are truncated (1-2 frames each, no index): read record by
// record. Their records, parsed independently (a script walking the format 2.0 records):
// videos_rb5.bag holds one whole message (original_dm, a 640x480 mono8 Image) before the cut;
// videos_rb3.bag three chunks and an open one with 9 whole messages of 8 Image topics,
// filled_dm and original_dm with 2 each, original_color (bgr8) with 1.
TEST(Rosbag, RealTruncatedBagsAreReadRecordByRecord) {
    ARTICULATE_REQUIRE_DATA(bags, "rosbag");
    const auto info = [&](const std::string& name, const std::string& topic) {
        std::vector<std::string> args = {"info", (bags / name).string()};
        if (!topic.empty()) args.insert(args.end(), {"--colour-topic", topic});
        return test::run_cli(args);
    };
    const auto r5 = info("videos_rb5.bag", "");
    EXPECT_EQ(r5.exit_code, 0) << r5.err;
    EXPECT_NE(r5.out.find("index:               none: read record by record (1 messages; the "
                          "last record is cut off)"),
              std::string::npos)
        << r5.out;
    EXPECT_NE(r5.out.find("frames_read:         1"), std::string::npos) << r5.out;
    const auto r3 = info("videos_rb3.bag", "");  // original_color: colour before the grey ones
    EXPECT_EQ(r3.exit_code, 0) << r3.err;
    EXPECT_NE(r3.out.find("(9 messages; the last record is cut off)"), std::string::npos) << r3.out;
    EXPECT_NE(r3.out.find("frames_read:         1"), std::string::npos) << r3.out;
    EXPECT_NE(r3.out.find("width:               640"), std::string::npos) << r3.out;
    EXPECT_NE(r3.out.find("colour_topic:        original_color"), std::string::npos) << r3.out;
    auto src = io::open_rosbag(bags / "videos_rb3.bag", {"original_color", ""});
    const auto f = src->next();
    ASSERT_TRUE(f.has_value());
    cv::Scalar mean, sd;
    cv::meanStdDev(f->rgb, mean, sd);
    EXPECT_GT(sd[0], 10.0);  // a picture, not a blank
    // `run` needs depth, which these bags do not hold as metric images.
    test::TempDir out;
    const auto run =
        test::run_cli({"run", (bags / "videos_rb3.bag").string(), "--out", (out / "r").string()});
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_NE(run.err.find("has no depth images"), std::string::npos) << run.err;
    EXPECT_FALSE(fs::exists(out / "r" / "model.json"));
}

// A simulated sequence recorded as a bag (colour bgr8, depth 16UC1 mm, camera_info): `info`
// reads every frame, and `run` finds the same model as from the sequence folder, value for value.
TEST(Rosbag, RunOnABagGivesTheModelOfTheSequence) {
    TempDir dir;
    const fs::path seq = dir / "door";
    ASSERT_EQ(
        test::run_cli({"simulate", "door", "--out", seq.string(), "--seed", "1", "--frames", "30"})
            .exit_code,
        0);
    const auto src = io::open_sequence_folder(seq);
    std::vector<BagMessage> msgs;
    const PinholeCamera& cam = src->camera();
    while (auto f = src->next()) {
        msgs.push_back(image("/camera/rgb/image_raw", 1000.0 + f->timestamp, f->rgb, "bgr8"));
        cv::Mat mm;
        f->depth.convertTo(mm, CV_16UC1, 1000.0);  // the simulator writes millimetres
        msgs.push_back(
            image("/camera/depth_registered/image_raw", 1000.0 + f->timestamp, mm, "16UC1"));
        if (f->index == 0) {
            BagMessage info =
                camera_info("/camera/rgb/camera_info", 1000.0, cam.fx, cam.fy, cam.cx, cam.cy);
            info.width = cam.width;
            info.height = cam.height;
            msgs.push_back(info);
        }
    }
    test::write_bag(dir / "door.bag", msgs);

    const auto info = test::run_cli({"info", (dir / "door.bag").string()});
    ASSERT_EQ(info.exit_code, 0) << info.err;
    EXPECT_NE(info.out.find("ROS bag"), std::string::npos) << info.out;
    EXPECT_NE(info.out.find("frames_read:         30"), std::string::npos) << info.out;
    EXPECT_NE(info.out.find("depth_topic:         /camera/depth_registered/image_raw"),
              std::string::npos)
        << info.out;

    const auto a =
        test::run_cli({"run", seq.string(), "--out", (dir / "a").string(), "--overlay-every", "0"});
    const auto b = test::run_cli({"run", (dir / "door.bag").string(), "--out", (dir / "b").string(),
                                  "--overlay-every", "0"});
    ASSERT_EQ(a.exit_code, 0) << a.err;
    ASSERT_EQ(b.exit_code, 0) << b.err;
    EXPECT_EQ(test::read_text(dir / "a" / "model.json"), test::read_text(dir / "b" / "model.json"));
    EXPECT_NE(a.out.find("revolute"), std::string::npos) << a.out;
}
