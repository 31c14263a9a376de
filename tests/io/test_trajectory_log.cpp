#include <gtest/gtest.h>

#include "articulate/core/error.hpp"
#include "articulate/io/trajectory_log.hpp"
#include "common/test_support.hpp"

namespace articulate {
namespace {

using test::TempDir;

std::string log_error(const TempDir& tmp, const std::string& text) {
    test::write_text(tmp / "x.log", text);
    try {
        io::read_trajectory_log(tmp / "x.log");
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

TEST(TrajectoryLog, ThreeAndSevenColumns) {
    TempDir tmp;
    test::write_text(tmp / "a.log", "# comment\n0.1 0.2 0.3\n\n0.4 0.5 0.6\n");
    const auto a = io::read_trajectory_log(tmp / "a.log");
    EXPECT_EQ(a.columns, 3);
    ASSERT_EQ(a.positions.size(), 2u);
    EXPECT_DOUBLE_EQ(a.positions[1].y(), 0.5);
    EXPECT_TRUE(a.poses.empty());
    // qx qy qz qw = a rotation of 90 degrees about z.
    test::write_text(tmp / "b.log", "1 2 3 0 0 0.70710678 0.70710678\n");
    const auto b = io::read_trajectory_log(tmp / "b.log");
    EXPECT_EQ(b.columns, 7);
    ASSERT_EQ(b.poses.size(), 1u);
    EXPECT_TRUE((b.poses[0].linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-6));
    EXPECT_DOUBLE_EQ(b.poses[0].translation().z(), 3.0);
}

TEST(TrajectoryLog, ErrorsNameFileLineAndProblem) {
    TempDir tmp;
    const std::string file = (tmp / "x.log").string();
    EXPECT_NE(log_error(tmp, "1 2 3\n1 2 3 4\n").find(file + ":2: expected 3 columns"), std::string::npos);
    EXPECT_NE(log_error(tmp, "1 2 3\n1 2 3 0 0 0 1\n").find("earlier lines 3"), std::string::npos);
    EXPECT_NE(log_error(tmp, "1 2 abc\n").find("\"abc\" is not a finite number"), std::string::npos);
    EXPECT_NE(log_error(tmp, "1 2 nan\n").find("not a finite number"), std::string::npos);
    EXPECT_NE(log_error(tmp, "1 2 3 0 0 0 0\n").find("quaternion is zero"), std::string::npos);
    EXPECT_NE(log_error(tmp, "\n# only comments\n").find("holds no poses"), std::string::npos);
    EXPECT_THROW(io::read_trajectory_log(tmp / "missing.log"), InputError);
}

TEST(TrajectoryLog, EveryRealLogParses) {
    ARTICULATE_REQUIRE_DATA(root, "articulation-logs");
    int files = 0;
    for (const auto& e : std::filesystem::recursive_directory_iterator(root)) {
        if (e.path().extension() != ".log") continue;
        const auto log = io::read_trajectory_log(e.path());
        EXPECT_GE(log.positions.size(), 10u) << e.path();
        ++files;
    }
    EXPECT_EQ(files, 50);
}

}  // namespace
}  // namespace articulate
