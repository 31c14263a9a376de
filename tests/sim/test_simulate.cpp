// simulate_to_folder end to end: the sequence folder, identical files for the same seed, the
// ground truth as written, the URDF showcase and the tabletop scene.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>

#include "articulate/core/error.hpp"
#include "articulate/io/frame_source.hpp"
#include "articulate/io/label_image.hpp"
#include "articulate/io/model_io.hpp"
#include "articulate/sim/simulate.hpp"
#include "common/test_support.hpp"

namespace articulate::sim {
namespace {

namespace fs = std::filesystem;

std::string bytes(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

SimulateOptions small(const std::string& scene, uint64_t seed) {
    SimulateOptions o;
    o.scene = scene;
    o.frames = 3;
    o.width = 160;
    o.seed = seed;
    return o;
}

TEST(Simulate, SameSeedGivesIdenticalFiles) {
    test::TempDir dir;
    simulate_to_folder(small("laptop", 5), dir / "a");
    simulate_to_folder(small("laptop", 5), dir / "b");
    simulate_to_folder(small("laptop", 6), dir / "c");
    int files = 0;
    for (const auto& e : fs::recursive_directory_iterator(dir / "a")) {
        if (!e.is_regular_file()) continue;
        const fs::path rel = fs::relative(e.path(), dir / "a");
        EXPECT_EQ(bytes(e.path()), bytes(dir / "b" / rel)) << rel;
        ++files;
    }
    EXPECT_EQ(files, 3 * 3 + 3);  // rgb, depth, labels per frame; camera, frames, ground truth
    EXPECT_NE(bytes(dir / "a" / "rgb" / "000000.png"), bytes(dir / "c" / "rgb" / "000000.png"));
}

TEST(Simulate, WritesAReadableSequenceWithGroundTruth) {
    test::TempDir dir;
    const SimulateResult r = simulate_to_folder(small("drawers", 1), dir / "seq");
    EXPECT_EQ(r.frames_written, 3);
    auto source = io::open_frame_source(dir / "seq");
    EXPECT_EQ(source->num_frames(), 3);
    EXPECT_EQ(source->camera().width, 160);
    const auto frame = source->next();
    ASSERT_TRUE(frame.has_value());
    EXPECT_GT(cv::countNonZero(frame->depth > 0), 160 * 120 / 4);
    const KinematicModel truth = io::read_model_json(dir / "seq" / "ground_truth.json");
    ASSERT_EQ(truth.bodies.size(), 3u);
    ASSERT_EQ(truth.joints.size(), 2u);
    EXPECT_EQ(truth.joints[0].values.size(), 3u);
    EXPECT_NEAR(truth.joints[0].values[0], r.ground_truth.joints[0].values[0], 1e-9);
    const auto labels = io::read_sequence_labels(dir / "seq", 0);
    ASSERT_TRUE(labels.has_value());
    EXPECT_GT(cv::countNonZero(*labels == 1), 50);
    EXPECT_GT(cv::countNonZero(*labels == 2), 50);
}

TEST(Simulate, NoiselessDepthIsTheQuantizedIdealDepth) {
    test::TempDir dir;
    SimulateOptions o = small("door", 1);
    o.depth_noise_scale = 0.0;
    simulate_to_folder(o, dir / "seq");
    const cv::Mat d =
        cv::imread((dir / "seq" / "depth" / "000000.png").string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(d.type(), CV_16UC1);
    // Every stored value is a quantization level f b / (k / 8), to the 1 mm of the PNG.
    const SensorConfig c;
    int checked = 0;
    for (int v = 0; v < d.rows; v += 3)
        for (int u = 0; u < d.cols; u += 3) {
            const int mm = d.at<uint16_t>(v, u);
            if (mm == 0) continue;
            const double z = mm * 1e-3;
            const double k = std::round(8.0 * c.focal_length * c.baseline / z);
            ASSERT_NEAR(z, 8.0 * c.focal_length * c.baseline / k, 0.6e-3) << u << "," << v;
            ++checked;
        }
    EXPECT_GT(checked, 500);
}

TEST(Simulate, ClutterSceneHasOneFreeBodyPerObject) {
    test::TempDir dir;
    SimulateOptions o = small("clutter", 1);
    o.frames = 6;
    const SimulateResult r = simulate_to_folder(o, dir / "seq");
    EXPECT_EQ(r.frames_written, 6);
    ASSERT_EQ(r.ground_truth.bodies.size(), 6u);
    for (const auto& j : r.ground_truth.joints) EXPECT_EQ(j.type, JointType::Disconnected);
    for (const auto& b : r.ground_truth.bodies) EXPECT_EQ(b.trajectory.num_frames(), 6);
    // The pushed object (1) moves; the labels show it.
    const auto& T = r.ground_truth.bodies[1].trajectory.T_camera_body;
    EXPECT_GT(translation_distance(T.front(), T.back()), 0.03);
    const auto labels = io::read_sequence_labels(dir / "seq", 5);
    ASSERT_TRUE(labels.has_value());
    EXPECT_GT(cv::countNonZero(*labels == 1), 10);
}

TEST(Simulate, UrdfShowcaseAnimatesEveryMovableJoint) {
    ARTICULATE_REQUIRE_DATA(urdf, "partnet-mobility/Microwave/7119/mobility.urdf");
    test::TempDir dir;
    SimulateOptions o;
    o.urdf = urdf.string();
    o.frames = 9;
    o.width = 128;
    const SimulateResult r = simulate_to_folder(o, dir / "seq");
    EXPECT_EQ(r.frames_written, 9);
    int revolute = 0;
    for (const auto& j : r.ground_truth.joints) revolute += j.type == JointType::Revolute;
    EXPECT_EQ(revolute, 2);
    // The automatic camera sees the moving bodies.
    int seen = 0;
    for (int f = 0; f < 9; ++f) {
        const auto labels = io::read_sequence_labels(dir / "seq", f);
        seen += cv::countNonZero(*labels > 0) > 20;
    }
    EXPECT_GE(seen, 6);
}

TEST(Simulate, UrdfShowcaseKeepsAtLeastTheFramesPerJoint) {
    ARTICULATE_REQUIRE_DATA(urdf, "partnet-mobility/Microwave/7119/mobility.urdf");
    SimulateOptions o;
    o.urdf = urdf.string();
    o.frames = 9;  // the door, the turntable, then both: 3 segments of 3 frames
    o.min_frames_per_joint = 5;
    const Scene s = resolve_scene(o);
    EXPECT_EQ(s.frames, 15);
    ASSERT_EQ(s.objects.size(), 1u);
    ASSERT_EQ(s.objects[0].joints.size(), 2u);
    // Each joint peaks half a segment after its segment starts: frames 2.5 and 7.5, then 12.5.
    const auto& door = s.objects[0].joints[0].value;
    const auto& turntable = s.objects[0].joints[1].value;
    EXPECT_DOUBLE_EQ(door.keys[1].first, 2.5);
    EXPECT_DOUBLE_EQ(turntable.keys[1].first, 7.5);
    EXPECT_DOUBLE_EQ(door.keys[4].first, 12.5);
    // More frames than the minimum asks for are kept as given.
    o.frames = 30;
    EXPECT_EQ(resolve_scene(o).frames, 30);
    o.min_frames_per_joint = -1;
    EXPECT_THROW(resolve_scene(o), InputError);
}

TEST(Simulate, BadOptionsAreInputErrors) {
    test::TempDir dir;
    SimulateOptions o = small("door", 1);
    o.urdf = "x.urdf";
    EXPECT_THROW(simulate_to_folder(o, dir / "a"), InputError);
    o = small("door", 1);
    o.width = 4;
    EXPECT_THROW(simulate_to_folder(o, dir / "a"), InputError);
    o = small("", 1);
    EXPECT_THROW(simulate_to_folder(o, dir / "a"), InputError);
    EXPECT_FALSE(fs::exists(dir / "a"));
}

}  // namespace
}  // namespace articulate::sim
