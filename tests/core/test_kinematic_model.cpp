#include <gtest/gtest.h>

#include "articulate/core/kinematic_model.hpp"

namespace articulate {
namespace {

Joint joint(int parent, int child) {
    Joint j;
    j.parent = parent;
    j.child = child;
    return j;
}

KinematicModel chain(int n) {
    KinematicModel m;
    for (int i = 0; i < n; ++i) m.bodies.push_back(Body{i, "b" + std::to_string(i), 0, {}});
    for (int i = 1; i < n; ++i) m.joints.push_back(joint(i - 1, i));
    return m;
}

TEST(KinematicModel, JointTypeNamesRoundTripAndUrdfAliases) {
    for (JointType t : kJointTypes) EXPECT_EQ(joint_type_from_string(to_string(t)), t);
    EXPECT_EQ(joint_type_from_string("continuous"), JointType::Revolute);
    EXPECT_EQ(joint_type_from_string("fixed"), JointType::Rigid);
    EXPECT_FALSE(joint_type_from_string("planar"));
}

TEST(KinematicModel, TreeChecks) {
    std::string why;
    EXPECT_TRUE(chain(4).is_tree(&why)) << why;
    KinematicModel two_parents = chain(3);
    two_parents.joints.push_back(joint(0, 2));
    EXPECT_FALSE(two_parents.is_tree(&why));
    EXPECT_NE(why.find("more than one parent"), std::string::npos);
    KinematicModel cycle = chain(3);
    cycle.joints[0] = joint(2, 1);
    cycle.joints[1] = joint(1, 2);
    EXPECT_FALSE(cycle.is_tree(&why));
    KinematicModel dangling = chain(2);
    dangling.joints[0].child = 7;
    EXPECT_FALSE(dangling.is_tree(&why));
    EXPECT_NE(why.find("does not exist"), std::string::npos);
}

TEST(KinematicModel, JointToAChild) {
    const KinematicModel m = chain(4);  // 0 -> 1 -> 2 -> 3
    for (int child = 1; child < 4; ++child) {
        ASSERT_NE(m.joint_to(child), nullptr) << child;
        EXPECT_EQ(m.joint_to(child)->child, child);
        EXPECT_EQ(m.joint_to(child)->parent, child - 1);
    }
    EXPECT_EQ(m.joint_to(0), nullptr);  // the root
    EXPECT_EQ(m.joint_to(9), nullptr);  // no such body
}

}  // namespace
}  // namespace articulate
