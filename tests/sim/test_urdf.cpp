// URDF loading: clear errors for broken files, normalised axes, continuous joints, forward
// kinematics against the Rodrigues formula, and the real PartNet-Mobility models.
#include <gtest/gtest.h>

#include "articulate/core/error.hpp"
#include "articulate/sim/urdf_object.hpp"
#include "common/test_support.hpp"

namespace articulate::sim {
namespace {

std::string urdf(const std::string& joint_type, const std::string& axis, const std::string& mesh) {
    return R"(<?xml version="1.0"?>
<robot name="test">
  <link name="base"><visual><geometry><box size="0.2 0.2 0.2"/></geometry></visual></link>
  <link name="arm"><visual><origin xyz="0.1 0 0"/><geometry>)" +
           mesh + R"(</geometry></visual></link>
  <joint name="hinge" type=")" +
           joint_type + R"(">
    <origin xyz="0.1 0.2 0.3" rpy="0 0 0.5"/>
    <axis xyz=")" +
           axis + R"("/>
    <parent link="base"/><child link="arm"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>
)";
}

const std::string kBox = R"(<box size="0.2 0.05 0.05"/>)";

std::string load_error(const std::string& text) {
    test::TempDir dir;
    test::write_text(dir / "model.urdf", text);
    try {
        load_urdf(dir / "model.urdf");
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("model.urdf"), std::string::npos) << e.what();
        return e.what();
    }
    return "";
}

TEST(Urdf, MissingMeshIsAClearError) {
    const std::string e =
        load_error(urdf("revolute", "0 0 1", R"(<mesh filename="parts/nope.obj"/>)"));
    EXPECT_NE(e.find("nope.obj"), std::string::npos) << e;
    EXPECT_NE(e.find("not found"), std::string::npos) << e;
    EXPECT_NE(e.find("arm"), std::string::npos) << e;
}

TEST(Urdf, UnknownJointTypeIsAClearError) {
    const std::string e = load_error(urdf("hinge", "0 0 1", kBox));
    EXPECT_NE(e.find("unknown type 'hinge'"), std::string::npos) << e;
    EXPECT_NE(load_error(urdf("planar", "0 0 1", kBox)).find("not support"), std::string::npos);
}

TEST(Urdf, ZeroAxisIsAClearError) {
    const std::string e = load_error(urdf("revolute", "0 0 0", kBox));
    EXPECT_NE(e.find("zero axis"), std::string::npos) << e;
    EXPECT_NE(e.find("hinge"), std::string::npos) << e;
}

TEST(Urdf, MalformedXmlIsAnError) {
    EXPECT_NE(load_error("<robot name='x'><link name='a'>").find("URDF"), std::string::npos);
}

TEST(Urdf, ContinuousJointWithNonUnitAxisBecomesAnUnlimitedRevolute) {
    test::TempDir dir;
    test::write_text(dir / "m.urdf", urdf("continuous", "0 0 0.1", kBox));
    const ArticulatedObject o = load_urdf(dir / "m.urdf");
    ASSERT_EQ(o.joints.size(), 1u);
    const auto& j = o.joints[0];
    EXPECT_EQ(j.type, JointType::Revolute);
    EXPECT_FALSE(j.limits.has_value());
    EXPECT_NEAR((j.axis - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-12);
    // Forward kinematics: T_base_arm(q) = T_origin * Rot(axis, q), checked with Rodrigues.
    const double q = 0.7;
    const Pose T = o.link_poses({q})[1];
    const Eigen::Matrix3d R_expected =
        so3_exp(Eigen::Vector3d(0, 0, 0.5)) * so3_exp(q * Eigen::Vector3d::UnitZ());
    EXPECT_NEAR((T.linear() - R_expected).norm(), 0.0, 1e-12);
    EXPECT_NEAR((T.translation() - Eigen::Vector3d(0.1, 0.2, 0.3)).norm(), 0.0, 1e-12);
    EXPECT_EQ(o.meshes.size(), 2u);
}

TEST(Urdf, ScaleMultipliesLengths) {
    test::TempDir dir;
    test::write_text(dir / "m.urdf", urdf("prismatic", "2 0 0", kBox));
    const ArticulatedObject o = load_urdf(dir / "m.urdf", 0.5);
    EXPECT_NEAR(
        (o.joints[0].T_parent_joint.translation() - Eigen::Vector3d(0.05, 0.1, 0.15)).norm(), 0.0,
        1e-12);
    ASSERT_TRUE(o.joints[0].limits.has_value());
    EXPECT_NEAR((*o.joints[0].limits)[1], 0.5, 1e-12);
    EXPECT_NEAR(o.joints[0].axis.norm(), 1.0, 1e-12);
}

TEST(Urdf, LoadsPartNetMobilityMicrowave) {
    ARTICULATE_REQUIRE_DATA(file, "partnet-mobility/Microwave/7119/mobility.urdf");
    const ArticulatedObject o = load_urdf(file);
    const auto movable = o.movable_joints();
    ASSERT_EQ(movable.size(), 2u);
    const auto& door = o.joints[static_cast<size_t>(o.find_joint("joint_0"))];
    const auto& tray = o.joints[static_cast<size_t>(o.find_joint("joint_1"))];
    EXPECT_EQ(door.type, JointType::Revolute);
    ASSERT_TRUE(door.limits.has_value());
    EXPECT_NEAR((*door.limits)[1], 1.5707963267948966, 1e-12);
    EXPECT_EQ(tray.type, JointType::Revolute);  // continuous
    EXPECT_FALSE(tray.limits.has_value());
    EXPECT_GT(o.meshes.size(), 10u);
    std::string why;
    EXPECT_TRUE(o.is_valid(&why)) << why;
}

TEST(Urdf, LoadsEveryPartNetMobilityModel) {
    ARTICULATE_REQUIRE_DATA(root, "partnet-mobility");
    int models = 0;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
        if (entry.path().filename() != "mobility.urdf") continue;
        const ArticulatedObject o = load_urdf(entry.path());
        EXPECT_FALSE(o.movable_joints().empty()) << entry.path();
        for (const auto& j : o.joints) {
            if (j.movable()) {
                EXPECT_NEAR(j.axis.norm(), 1.0, 1e-12) << entry.path();
            }
        }
        ++models;
    }
    EXPECT_GE(models, 10);
}

}  // namespace
}  // namespace articulate::sim
