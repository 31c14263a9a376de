#pragma once
// The kinematic model every pipeline returns and model.json stores (see docs/formats.md):
// bodies with their trajectories and joints between them, in the camera frame of frame 0.
#include <array>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "articulate/core/trajectory.hpp"

namespace articulate {

enum class JointType { Rigid, Prismatic, Revolute, Disconnected };
inline constexpr std::array<JointType, 4> kJointTypes{JointType::Rigid, JointType::Prismatic,
                                                      JointType::Revolute,
                                                      JointType::Disconnected};

std::string_view to_string(JointType type);
/// Accepts "rigid", "prismatic", "revolute", "disconnected"; also the URDF names "fixed",
/// "continuous" (a revolute joint without limits) and "floating".
std::optional<JointType> joint_type_from_string(std::string_view name);

/// Probability per joint type, indexed as kJointTypes.
struct JointTypeProbabilities {
    std::array<double, 4> p{0.0, 0.0, 0.0, 0.0};
    double& operator[](JointType t) { return p[static_cast<size_t>(t)]; }
    double operator[](JointType t) const { return p[static_cast<size_t>(t)]; }
};

struct Body {
    int id = 0;                ///< 0 is the static background (the root of the tree)
    std::string name;
    int num_features = 0;
    RigidTrajectory trajectory;  ///< T_camera_body per frame
};

struct Joint {
    int parent = 0;
    int child = 0;
    JointType type = JointType::Disconnected;
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit; revolute: rotation axis; prismatic: direction
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< [m] a point on the axis (revolute) or on the child
    double confidence = 0.0;                           ///< probability of `type`, in [0, 1]
    JointTypeProbabilities probabilities;
    std::vector<double> values;           ///< per frame: [rad] revolute, [m] prismatic
    std::optional<std::array<double, 2>> limits;  ///< [lo, hi] in the units of values
    /// Revolute: the spread of the axis under a bootstrap clustered by the child's features and
    /// by frame, angle [rad] and position at `origin` [m] (kinematics::JointFitResult::axis_std,
    /// origin_std); NaN where not estimated.
    double axis_std = std::numeric_limits<double>::quiet_NaN();
    double origin_std = std::numeric_limits<double>::quiet_NaN();
};

struct KinematicModel {
    std::vector<Body> bodies;
    std::vector<Joint> joints;

    int num_frames() const;
    const Body* body(int id) const;
    /// The joint whose child is body `child` (in a tree, at most one), or nullptr.
    const Joint* joint_to(int child) const;
    /// A tree: body ids unique, every joint's ends exist, each child has one parent, no cycle,
    /// and every non-root body reaches a root. *why names the first violation.
    bool is_tree(std::string* why = nullptr) const;
};

}  // namespace articulate
