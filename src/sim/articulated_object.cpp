#include "articulate/sim/articulated_object.hpp"

#include <algorithm>
#include <cmath>

namespace articulate::sim {

Pose ObjectJoint::transform(double q) const {
    Pose motion = Pose::Identity();
    if (type == JointType::Revolute)
        motion.linear() = Eigen::AngleAxisd(q, axis).toRotationMatrix();
    else if (type == JointType::Prismatic)
        motion.translation() = q * axis;
    return T_parent_joint * motion;
}

int ArticulatedObject::find_joint(const std::string& joint_name) const {
    for (size_t j = 0; j < joints.size(); ++j)
        if (joints[j].name == joint_name) return static_cast<int>(j);
    return -1;
}

std::vector<int> ArticulatedObject::movable_joints() const {
    std::vector<int> out;
    for (size_t j = 0; j < joints.size(); ++j)
        if (joints[j].movable()) out.push_back(static_cast<int>(j));
    return out;
}

std::vector<Pose, Eigen::aligned_allocator<Pose>> ArticulatedObject::link_poses(
    const std::vector<double>& q) const {
    std::vector<Pose, Eigen::aligned_allocator<Pose>> T_root_link(links.size(), Pose::Identity());
    for (size_t j = 0; j < joints.size(); ++j) {
        const auto& joint = joints[j];
        const double value = j < q.size() ? q[j] : 0.0;
        T_root_link[static_cast<size_t>(joint.child)] =
            T_root_link[static_cast<size_t>(joint.parent)] * joint.transform(value);
    }
    return T_root_link;
}

std::vector<double> ArticulatedObject::rest_positions() const {
    std::vector<double> q(joints.size(), 0.0);
    for (size_t j = 0; j < joints.size(); ++j)
        if (joints[j].limits)
            q[j] = std::clamp(0.0, (*joints[j].limits)[0], (*joints[j].limits)[1]);
    return q;
}

bool ArticulatedObject::is_valid(std::string* why) const {
    auto fail = [&](const std::string& m) {
        if (why) *why = m;
        return false;
    };
    if (links.empty()) return fail("no links");
    std::vector<bool> reached(links.size(), false);
    reached[0] = true;
    for (const auto& j : joints) {
        const int n = static_cast<int>(links.size());
        if (j.parent < 0 || j.parent >= n || j.child < 0 || j.child >= n)
            return fail("joint '" + j.name + "' refers to a missing link");
        if (!reached[static_cast<size_t>(j.parent)])
            return fail("joint '" + j.name + "': parent link not reached from the root");
        if (reached[static_cast<size_t>(j.child)])
            return fail("joint '" + j.name + "': link '" + links[static_cast<size_t>(j.child)] +
                        "' has two parents or closes a loop");
        reached[static_cast<size_t>(j.child)] = true;
        if (j.movable() && std::abs(j.axis.norm() - 1.0) > 1e-9)
            return fail("joint '" + j.name + "': axis is not a unit vector");
    }
    for (const auto& m : meshes)
        if (m.link < 0 || m.link >= static_cast<int>(links.size()))
            return fail("mesh refers to a missing link");
    return true;
}

void add_cuboid(ArticulatedObject& object, int link, const Eigen::Vector3d& centre,
                const Eigen::Vector3d& size, const Eigen::Vector3f& colour) {
    Pose T = Pose::Identity();
    T.translation() = centre;
    const Mesh box = transformed(make_cuboid(size, colour), T);
    for (auto& m : object.meshes) {
        if (m.link == link && m.mesh.colour.isApprox(colour) && !m.mesh.has_texture_image()) {
            append(m.mesh, box);
            return;
        }
    }
    object.meshes.push_back({link, box});
}

}  // namespace articulate::sim
