// model.json round trips, its error messages, joint_states.csv, and the URDF checked by an
// independent parser (urdfdom): the tree, the joint types, and the axis and origin recovered
// from the URDF's own frames.
#include <cmath>

#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include "articulate/core/error.hpp"
#include "articulate/io/model_io.hpp"
#include "common/test_support.hpp"

namespace articulate {
namespace {

using test::TempDir;

Pose pose(double angle, const Eigen::Vector3d& axis, const Eigen::Vector3d& t) {
    Pose T = Pose::Identity();
    T.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
    T.translation() = t;
    return T;
}

// Static body 0, a door (revolute about a vertical axis) and a drawer in the door (prismatic).
KinematicModel door_with_drawer(int frames) {
    KinematicModel m;
    for (int id = 0; id < 3; ++id) {
        Body b;
        b.id = id;
        b.name = id == 0 ? "static" : "part" + std::to_string(id);
        b.num_features = 10 * id;
        for (int t = 0; t < frames; ++t) b.trajectory.push_back(pose(0.1 * t * id, {0.2, 1.0, 0.1}, {0.1 * id, -0.2, 1.5}));
        m.bodies.push_back(b);
    }
    m.bodies[2].trajectory.valid[1] = false;
    Joint door;
    door.parent = 0;
    door.child = 1;
    door.type = JointType::Revolute;
    door.axis = Eigen::Vector3d(0.1, -1.0, 0.05).normalized();
    door.origin = {0.3, 0.0, 1.8};
    door.confidence = 0.9;
    door.probabilities[JointType::Revolute] = 0.9;
    door.probabilities[JointType::Prismatic] = 0.1;
    for (int t = 0; t < frames; ++t) door.values.push_back(0.2 + 0.05 * t);
    door.limits = std::array<double, 2>{0.2, 1.0};
    door.axis_std = 0.004;
    door.origin_std = 0.006;
    Joint drawer = door;
    drawer.parent = 1;
    drawer.child = 2;
    drawer.type = JointType::Prismatic;
    drawer.axis = Eigen::Vector3d(0.0, 0.0, -1.0);
    drawer.origin = {0.5, 0.2, 1.7};
    drawer.values.assign(static_cast<size_t>(frames), 0.01);
    drawer.values[2] = std::nan("");
    drawer.limits.reset();
    drawer.axis_std = drawer.origin_std = std::nan("");
    m.joints = {door, drawer};
    return m;
}

TEST(ModelJson, RoundTripKeepsEverything) {
    const KinematicModel m = door_with_drawer(4);
    const KinematicModel r = io::model_from_json(io::model_to_json(m));
    ASSERT_EQ(r.bodies.size(), 3u);
    ASSERT_EQ(r.joints.size(), 2u);
    EXPECT_EQ(r.bodies[1].name, "part1");
    EXPECT_EQ(r.bodies[2].num_features, 20);
    EXPECT_FALSE(r.bodies[2].trajectory.valid[1]);
    EXPECT_TRUE(r.bodies[2].trajectory.T_camera_body[3].isApprox(m.bodies[2].trajectory.T_camera_body[3], 1e-12));
    EXPECT_EQ(r.joints[0].type, JointType::Revolute);
    EXPECT_TRUE(r.joints[0].axis.isApprox(m.joints[0].axis, 1e-12));
    EXPECT_DOUBLE_EQ(r.joints[0].probabilities[JointType::Prismatic], 0.1);
    ASSERT_TRUE(r.joints[0].limits);
    EXPECT_DOUBLE_EQ((*r.joints[0].limits)[1], 1.0);
    EXPECT_TRUE(std::isnan(r.joints[1].values[2]));  // unknown values survive as null
    EXPECT_DOUBLE_EQ(r.joints[1].values[3], 0.01);
    const auto j = io::model_to_json(m);
    EXPECT_EQ(j["bodies"][0]["T_camera_body"][0].size(), 16u);
    EXPECT_TRUE(j["joints"][1]["values"][2].is_null());
    // The hinge's spread where it has one; no key where it is unknown.
    EXPECT_DOUBLE_EQ(r.joints[0].axis_std, 0.004);
    EXPECT_DOUBLE_EQ(r.joints[0].origin_std, 0.006);
    EXPECT_TRUE(std::isnan(r.joints[1].axis_std));
    EXPECT_FALSE(j["joints"][1].contains("axis_std"));
    EXPECT_DOUBLE_EQ(j["joints"][0]["origin_std"].get<double>(), 0.006);
}

TEST(ModelJson, FileErrorsNameTheFileAndProblem) {
    TempDir tmp;
    auto expect_error = [&](const std::string& text, const std::string& needle) {
        const auto path = tmp / "model.json";
        test::write_text(path, text);
        try {
            io::read_model_json(path);
            ADD_FAILURE() << "no error for " << text;
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
        }
    };
    expect_error("{\"bodies\": [", "malformed JSON");
    expect_error("", "empty");
    expect_error("{\"joints\": []}", "missing key \"bodies\"");
    expect_error("{\"bodies\":[{\"id\":0},{\"id\":1}],\"joints\":[{\"parent\":0,\"child\":1,\"type\":\"screw\",\"axis\":[0,0,1],\"origin\":[0,0,0]}]}",
                 "unknown joint type");
    expect_error("{\"bodies\":[{\"id\":0},{\"id\":1}],\"joints\":[{\"parent\":0,\"child\":1,\"type\":\"revolute\",\"axis\":[0,0,0],\"origin\":[0,0,0]}]}",
                 "axis is zero");
    expect_error("{\"bodies\":[{\"id\":0},{\"id\":1}],\"joints\":[{\"parent\":0,\"child\":1,\"type\":\"revolute\",\"axis\":[0,0,1],\"origin\":[0,0]}]}",
                 "array of 3 numbers");
    expect_error("{\"bodies\":[{\"id\":0,\"T_camera_body\":[[1,0,0,0, 0,2,0,0, 0,0,1,0, 0,0,0,1]]}]}",
                 "not a rigid transform");
    expect_error("{\"bodies\":[{\"id\":0},{\"id\":1},{\"id\":2}],\"joints\":[{\"parent\":0,\"child\":2,\"type\":\"rigid\",\"axis\":[0,0,1],\"origin\":[0,0,0]},{\"parent\":1,\"child\":2,\"type\":\"rigid\",\"axis\":[0,0,1],\"origin\":[0,0,0]}]}",
                 "more than one parent");
    expect_error(
        "{\"bodies\":[{\"id\":0},{\"id\":1}],\"joints\":[{\"parent\":0,\"child\":1,\"type\":"
        "\"revolute\",\"axis\":[0,0,1],\"origin\":[0,0,0],\"origin_std\":-1}]}",
        "\"origin_std\" must be a number >= 0");
    EXPECT_THROW(io::read_model_json(tmp / "absent.json"), InputError);
}

TEST(Urdf, ParsesWithUrdfdomAndKeepsTreeAxesAndOrigins) {
    const KinematicModel m = door_with_drawer(5);
    TempDir tmp;
    io::write_model_urdf(tmp / "model.urdf", m, "door");
    const urdf::ModelInterfaceSharedPtr u = urdf::parseURDFFile((tmp / "model.urdf").string());
    ASSERT_TRUE(u) << test::read_text(tmp / "model.urdf");
    EXPECT_EQ(u->getName(), "door");
    EXPECT_EQ(u->getRoot()->name, "body_0");
    EXPECT_EQ(u->links_.size(), 3u);
    ASSERT_EQ(u->joints_.size(), 2u);

    // Chain the URDF's own joint origins from the root (camera frame 0) to each joint frame and
    // compare the axis line there with the model's axis line.
    auto to_pose = [](const urdf::Pose& p) {
        Pose T = Pose::Identity();
        double x, y, z, w;
        p.rotation.getQuaternion(x, y, z, w);
        T.linear() = Eigen::Quaterniond(w, x, y, z).toRotationMatrix();
        T.translation() << p.position.x, p.position.y, p.position.z;
        return T;
    };
    const auto door = u->getJoint("joint_0_1");
    const auto drawer = u->getJoint("joint_1_2");
    ASSERT_TRUE(door && drawer);
    EXPECT_EQ(door->type, urdf::Joint::REVOLUTE);
    EXPECT_EQ(drawer->type, urdf::Joint::PRISMATIC);
    EXPECT_EQ(door->parent_link_name, "body_0");
    EXPECT_EQ(drawer->parent_link_name, "body_1");
    const Pose T_cam_door = to_pose(door->parent_to_joint_origin_transform);
    const Pose T_cam_drawer = T_cam_door * to_pose(drawer->parent_to_joint_origin_transform);
    const Eigen::Vector3d door_axis = T_cam_door.linear() * Eigen::Vector3d(door->axis.x, door->axis.y, door->axis.z);
    const Eigen::Vector3d drawer_axis = T_cam_drawer.linear() * Eigen::Vector3d(drawer->axis.x, drawer->axis.y, drawer->axis.z);
    EXPECT_LT((door_axis - m.joints[0].axis).norm(), 1e-6);
    EXPECT_LT((drawer_axis - m.joints[1].axis).norm(), 1e-6);
    // The door's joint frame lies on the model's axis line.
    EXPECT_LT((T_cam_door.translation() - m.joints[0].origin).norm(), 1e-6);
    // Limits are relative to frame 0 (the URDF's zero configuration).
    ASSERT_TRUE(door->limits);
    EXPECT_NEAR(door->limits->lower, 0.0, 1e-9);
    EXPECT_NEAR(door->limits->upper, 0.8, 1e-9);
}

TEST(Urdf, DisconnectedAndRigidJointsAndNonTreeRejected) {
    KinematicModel m = door_with_drawer(2);
    m.joints[0].type = JointType::Disconnected;
    m.joints[1].type = JointType::Rigid;
    const auto u = urdf::parseURDF(io::model_to_urdf(m));
    ASSERT_TRUE(u);
    EXPECT_EQ(u->getJoint("joint_0_1")->type, urdf::Joint::FLOATING);
    EXPECT_EQ(u->getJoint("joint_1_2")->type, urdf::Joint::FIXED);
    m.joints[1].parent = 0;
    m.joints[1].child = 1;  // body 1 with two parents
    EXPECT_THROW(io::model_to_urdf(m), std::invalid_argument);
}

TEST(JointStatesCsv, OneRowPerFrameWithNamesAndBlanksForUnknown) {
    const KinematicModel m = door_with_drawer(3);
    TempDir tmp;
    io::write_joint_states_csv(tmp / "js.csv", m, {0.0, 0.5, 1.0});
    const std::string text = test::read_text(tmp / "js.csv");
    EXPECT_EQ(text.substr(0, text.find('\n')), "frame,timestamp_s,joint_0_1,joint_1_2");
    EXPECT_NE(text.find("\n1,0.5,0.25,0.01\n"), std::string::npos) << text;
    EXPECT_NE(text.find("\n2,1,0.3,\n"), std::string::npos) << text;
}

}  // namespace
}  // namespace articulate
