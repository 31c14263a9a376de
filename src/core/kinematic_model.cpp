#include "articulate/core/kinematic_model.hpp"

#include <map>
#include <set>

namespace articulate {

std::string_view to_string(JointType type) {
    switch (type) {
        case JointType::Rigid: return "rigid";
        case JointType::Prismatic: return "prismatic";
        case JointType::Revolute: return "revolute";
        case JointType::Disconnected: return "disconnected";
    }
    return "disconnected";
}

std::optional<JointType> joint_type_from_string(std::string_view name) {
    if (name == "rigid" || name == "fixed") return JointType::Rigid;
    if (name == "prismatic") return JointType::Prismatic;
    if (name == "revolute" || name == "continuous") return JointType::Revolute;
    if (name == "disconnected" || name == "floating") return JointType::Disconnected;
    return std::nullopt;
}

int KinematicModel::num_frames() const {
    return bodies.empty() ? 0 : bodies.front().trajectory.num_frames();
}

const Body* KinematicModel::body(int id) const {
    for (const Body& b : bodies)
        if (b.id == id) return &b;
    return nullptr;
}

const Joint* KinematicModel::joint_to(int child) const {
    for (const Joint& j : joints)
        if (j.child == child) return &j;
    return nullptr;
}

bool KinematicModel::is_tree(std::string* why) const {
    auto fail = [why](std::string msg) {
        if (why) *why = std::move(msg);
        return false;
    };
    std::set<int> ids;
    for (const Body& b : bodies)
        if (!ids.insert(b.id).second) return fail("body id " + std::to_string(b.id) + " repeats");
    std::map<int, int> parent_of;
    for (const Joint& j : joints) {
        if (!ids.count(j.parent) || !ids.count(j.child))
            return fail("joint " + std::to_string(j.parent) + "-" + std::to_string(j.child) +
                        " names a body that does not exist");
        if (j.parent == j.child) return fail("joint connects body " + std::to_string(j.child) + " to itself");
        if (!parent_of.emplace(j.child, j.parent).second)
            return fail("body " + std::to_string(j.child) + " has more than one parent");
    }
    for (const auto& [child, parent] : parent_of) {
        std::set<int> seen{child};
        for (auto it = parent_of.find(parent); it != parent_of.end(); it = parent_of.find(it->second))
            if (!seen.insert(it->first).second) return fail("joints form a cycle through body " + std::to_string(child));
    }
    return true;
}

}  // namespace articulate
