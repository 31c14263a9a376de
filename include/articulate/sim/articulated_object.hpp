#pragma once
// An articulated object as the simulator animates it: a tree of links connected by joints
// (URDF semantics: the child link's frame is T_parent_joint * motion(q) in its parent's frame),
// with meshes attached to links. Built from a URDF or from the built-in procedural objects.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "articulate/core/kinematic_model.hpp"
#include "articulate/core/se3.hpp"
#include "articulate/sim/mesh.hpp"

namespace articulate::sim {

struct ObjectJoint {
    std::string name;
    JointType type = JointType::Rigid;                ///< Rigid, Revolute or Prismatic
    int parent = 0;                                   ///< link index
    int child = 0;                                    ///< link index
    Pose T_parent_joint = Pose::Identity();           ///< joint frame in the parent link
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit, in the joint frame
    std::optional<std::array<double, 2>> limits;      ///< [rad] or [m]; none = unlimited

    bool movable() const { return type == JointType::Revolute || type == JointType::Prismatic; }
    /// T_parent_child at joint position q: origin, then rotation about / translation along axis.
    Pose transform(double q) const;
};

struct ObjectMesh {
    int link = 0;
    Mesh mesh;  ///< vertices in the link frame
};

struct ArticulatedObject {
    std::string name;
    std::vector<std::string> links;   ///< link 0 is the root
    std::vector<ObjectJoint> joints;  ///< ordered so that each joint's parent link is reached first
    std::vector<ObjectMesh> meshes;

    int find_joint(const std::string& name) const;  ///< -1 when absent
    std::vector<int> movable_joints() const;
    /// T_root_link for every link with joint positions q (one per joint; rigid ones ignored).
    std::vector<Pose, Eigen::aligned_allocator<Pose>> link_poses(
        const std::vector<double>& q) const;
    /// Joint positions with every movable joint at its rest value (0 clamped into its limits).
    std::vector<double> rest_positions() const;
    /// Structure checks: link indices in range, a tree in order, unit axes.
    bool is_valid(std::string* why = nullptr) const;
};

/// Adds a cuboid of edge lengths `size` [m] centred at `centre` in link `link`'s frame,
/// merging it into the link's mesh of the same colour.
void add_cuboid(ArticulatedObject& object, int link, const Eigen::Vector3d& centre,
                const Eigen::Vector3d& size, const Eigen::Vector3f& colour);

}  // namespace articulate::sim
