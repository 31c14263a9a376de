// The joint estimator on the 50 real trajectory logs (TUM articulation demo data): every file's
// type as labels.csv says, and within each mechanism the repeated trials agree on the axis
// direction and the radius.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include "articulate/io/trajectory_log.hpp"
#include "articulate/kinematics/joint_fit.hpp"
#include "common/test_support.hpp"
#include "synthetic.hpp"

namespace articulate::kinematics {
namespace {

struct Trial {
    std::string file;
    JointType label;
    JointFitResult fit;
};

JointFitResult fit_log(const std::filesystem::path& path) {
    const io::TrajectoryLog log = io::read_trajectory_log(path);
    if (log.columns == 7) {
        RigidTrajectory poses;
        for (const Pose& T : log.poses) poses.push_back(T);
        return fit_joint({log.positions}, poses, JointFitConfig{});
    }
    return fit_joint({log.positions}, JointFitConfig{});
}

std::map<std::string, std::vector<Trial>> fit_all(const std::filesystem::path& root) {
    std::ifstream in(root / "labels.csv");
    std::string line;
    std::getline(in, line);  // header: file,joint_type,mechanism
    std::map<std::string, std::vector<Trial>> by_mechanism;
    while (std::getline(in, line)) {
        std::stringstream s(line);
        std::string file, type, mechanism;
        std::getline(s, file, ',');
        std::getline(s, type, ',');
        std::getline(s, mechanism, ',');
        if (file.empty()) continue;
        const auto label = joint_type_from_string(type);
        EXPECT_TRUE(label) << line;
        by_mechanism[mechanism].push_back(
            {file, label.value_or(JointType::Disconnected), fit_log(root / file)});
    }
    return by_mechanism;
}

TEST(RealLogs, TypesAndRepeatedTrialsAgree) {
    ARTICULATE_REQUIRE_DATA(root, "articulation-logs/labels.csv");
    const auto by_mechanism = fit_all(root.parent_path());
    int files = 0;
    for (const auto& [mechanism, trials] : by_mechanism) {
        Eigen::Vector3d mean = Eigen::Vector3d::Zero();
        double r_lo = 1e9, r_hi = 0.0;
        for (const Trial& t : trials) {
            ++files;
            EXPECT_TRUE(t.fit.ok) << t.file << ": " << t.fit.message;
            EXPECT_EQ(t.fit.type, t.label) << t.file << " confidence " << t.fit.confidence;
            mean += t.fit.axis.dot(trials.front().fit.axis) >= 0 ? t.fit.axis
                                                                 : Eigen::Vector3d(-t.fit.axis);
            r_lo = std::min(r_lo, t.fit.radius);
            r_hi = std::max(r_hi, t.fit.radius);
        }
        mean.normalize();
        double spread = 0.0;
        for (const Trial& t : trials)
            spread = std::max(spread, test::axis_angle_deg(t.fit.axis, mean));
        // Repeated trials (robot or marker on the same handle): axis directions within 10 deg
        // of their mean (the handles were grasped differently: the paths tilt by a few degrees),
        // radii within 5 cm of each other.
        EXPECT_LT(spread, 10.0) << mechanism;
        if (trials.front().label == JointType::Revolute) {
            EXPECT_LT(r_hi - r_lo, 0.05) << mechanism;
        }
        std::cout << mechanism << ": " << trials.size() << " trials, axis spread " << spread
                  << " deg, radius " << r_lo << " .. " << r_hi << " m\n";
    }
    EXPECT_EQ(files, 50);
}

}  // namespace
}  // namespace articulate::kinematics
