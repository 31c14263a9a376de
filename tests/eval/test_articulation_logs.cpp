#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "articulate/core/error.hpp"
#include "articulate/eval/articulation_logs.hpp"
#include "common/test_support.hpp"

namespace articulate::eval {
namespace {

TEST(AxisSpread, TwoAxesAtAnAngleSpreadByHalfOfIt) {
    const double a = 10.0 * M_PI / 180.0;
    // Opposite signs must not matter: the second axis is given flipped.
    const double s = axis_spread_deg({{0, 0, 1}, {0, -std::sin(a), -std::cos(a)}});
    EXPECT_NEAR(s, 5.0, 1e-9);
    EXPECT_NEAR(axis_spread_deg({{1, 0, 0}, {2, 0, 0}, {-1, 0, 0}}), 0.0, 1e-9);
}

void write_log(const std::filesystem::path& p, const std::vector<Eigen::Vector3d>& pts) {
    std::ofstream os(p);
    os.precision(12);
    for (const auto& x : pts) os << x.x() << " " << x.y() << " " << x.z() << "\n";
}

TEST(ArticulationLogs, ExactSyntheticCircleAndLine) {
    test::TempDir dir;
    std::filesystem::create_directories(dir / "m");
    std::vector<Eigen::Vector3d> arc, line;
    for (int t = 0; t < 40; ++t) {
        const double q = 1.2 * t / 39.0;  // a door opening by about 70 deg, radius 0.4 m
        arc.emplace_back(0.1 + 0.4 * std::cos(q), 0.2 + 0.4 * std::sin(q), 0.5);
        line.emplace_back(0.3 + 0.007 * t, -0.1 + 0.002 * t, 0.8);
    }
    write_log(dir / "m" / "door.log", arc);
    write_log(dir / "m" / "drawer.log", line);
    test::write_text(dir / "labels.csv",
                     "file,joint_type,mechanism\nm/door.log,revolute,door\n"
                     "m/drawer.log,prismatic,drawer\n");
    const LogsEvaluation e = evaluate_articulation_logs(dir.path(), kinematics::JointFitConfig{});
    ASSERT_EQ(e.results.size(), 2u);
    EXPECT_EQ(e.failures, 0);
    EXPECT_EQ(e.results[0].estimate, JointType::Revolute) << e.results[0].message;
    EXPECT_NEAR(e.results[0].radius, 0.4, 1e-3);
    EXPECT_NEAR(std::abs(e.results[0].axis.z()), 1.0, 1e-3);
    EXPECT_EQ(e.results[1].estimate, JointType::Prismatic) << e.results[1].message;
    EXPECT_DOUBLE_EQ(e.confusion.accuracy(), 1.0);
    ASSERT_EQ(e.mechanisms.size(), 2u);
    EXPECT_EQ(e.mechanisms[0].mechanism, "door");
    EXPECT_EQ(e.mechanisms[0].correct, 1);
}

TEST(ArticulationLogs, BadLabelsNameTheFileAndLine) {
    test::TempDir dir;
    test::write_text(dir / "labels.csv", "file,joint_type,mechanism\na.log,hinge,x\n");
    try {
        read_log_labels(dir / "labels.csv");
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("labels.csv:2"), std::string::npos) << e.what();
    }
    // A listed log that does not exist fails that case only.
    test::write_text(dir / "labels.csv", "file,joint_type,mechanism\nnone.log,revolute,x\n");
    const LogsEvaluation e = evaluate_articulation_logs(dir.path(), kinematics::JointFitConfig{});
    EXPECT_EQ(e.failures, 1);
    EXPECT_FALSE(e.results[0].ok);
    EXPECT_EQ(e.confusion.count(JointType::Revolute, TypeConfusion::kMissing), 1);
}

TEST(ArticulationLogs, RealLogsTypesAgreeWithTheLabels) {
    ARTICULATE_REQUIRE_DATA(logs, "articulation-logs");
    const LogsEvaluation e = evaluate_articulation_logs(logs, kinematics::JointFitConfig{});
    EXPECT_EQ(e.failures, 0);
    EXPECT_EQ(e.confusion.total(), 50);
    // Real recordings of clearly revolute or prismatic mechanisms: most must be typed right.
    EXPECT_GE(e.confusion.accuracy(), 0.8) << e.confusion.to_markdown();
}

}  // namespace
}  // namespace articulate::eval
