// `articulate simulate`: a built-in scene to a sequence folder, the URDF shortcut, and exit
// code 2 with a message naming the problem for bad input.
#include <gtest/gtest.h>

#include <filesystem>

#include "articulate/io/model_io.hpp"
#include "common/test_support.hpp"

namespace {

namespace fs = std::filesystem;
using articulate::test::run_cli;

TEST(CliSimulate, WritesABuiltinScene) {
    articulate::test::TempDir dir;
    const auto r = run_cli({"simulate", "door", "--out", (dir / "door").string(), "--frames", "3",
                            "--width", "160", "--seed", "2"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const char* sub : {"rgb", "depth", "labels"})
        EXPECT_TRUE(fs::exists(dir / "door" / sub / "000002.png")) << sub;
    EXPECT_TRUE(fs::exists(dir / "door" / "camera.json"));
    const auto truth = articulate::io::read_model_json(dir / "door" / "ground_truth.json");
    ASSERT_EQ(truth.joints.size(), 1u);
    EXPECT_EQ(truth.joints[0].type, articulate::JointType::Revolute);
    EXPECT_EQ(truth.bodies[0].trajectory.num_frames(), 3);
    EXPECT_NE(r.out.find("wrote 3 frames"), std::string::npos) << r.out;
}

TEST(CliSimulate, ListsTheBuiltinScenes) {
    const auto r = run_cli({"simulate", "--list"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const char* name :
         {"drawers", "door", "laptop", "truck", "book", "cabinet", "microwave", "clutter"})
        EXPECT_NE(r.out.find(name), std::string::npos) << name;
}

TEST(CliSimulate, BadInputExitsWithTwo) {
    articulate::test::TempDir dir;
    auto r = run_cli({"simulate", "nonsense", "--out", (dir / "x").string()});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("nonsense"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "x"));

    articulate::test::write_text(dir / "bad.urdf",
                                 R"(<robot name="r"><link name="a"/><link name="b"/>
<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/>
<limit lower="0" upper="1" effort="1" velocity="1"/></joint></robot>)");
    r = run_cli({"simulate", "--urdf", (dir / "bad.urdf").string(), "--out", (dir / "y").string()});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("zero axis"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "y"));

    r = run_cli({"simulate", "door"});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
}

TEST(CliSimulate, UrdfShortcutAnimatesThePartNetMicrowave) {
    ARTICULATE_REQUIRE_DATA(urdf, "partnet-mobility/Microwave/7119/mobility.urdf");
    articulate::test::TempDir dir;
    const auto r = run_cli({"simulate", "--urdf", urdf.string(), "--out", (dir / "m").string(),
                            "--frames", "6", "--width", "128"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto truth = articulate::io::read_model_json(dir / "m" / "ground_truth.json");
    EXPECT_EQ(truth.joints.size(), 2u);
}

}  // namespace
