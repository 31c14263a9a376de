#pragma once
// Which features a fitted joint explains. Under a revolute or prismatic joint, each feature of
// the child is one point fixed in the child, turned or slid by the joint's value of each frame:
// one degree of freedom for the whole body, where the pose fits of motion/ have six per frame.
// A feature that the poses absorb (a few features near a small door's hinge, whose windows
// slip along its edge, tilt every pose toward them and so agree with the poses) stands out
// against that model. The pipeline leaves such features out and estimates poses and joints
// again (pipeline::Katz2013Config::max_joint_check_passes), and the joint model improves with
// each pass: the joint level feeding back to the rigid-body level, as the joint tracker of
// Martin-Martin, Hoefer, Brock, ICRA 2016 feeds the rigid-body tracker.
#include <string>
#include <vector>

#include "articulate/core/feature_tracks.hpp"
#include "articulate/core/trajectory.hpp"
#include "articulate/kinematics/kinematic_structure.hpp"

namespace articulate::kinematics {

struct JointSupportConfig {
    /// [m] an observation is explained when it lies within this distance of the feature's
    /// point fixed in the child, moved by the joint. 1 cm: at the sensor's default noise and
    /// depth quantization within 2 m the observations of a feature on the child stay within it.
    double threshold = 0.01;
    /// A feature is off its joint when the joint explains fewer than this share of its frames
    /// (0 turns the check off).
    double min_share = 0.9;
    /// Features with fewer frames (child and parent posed) are not judged.
    int min_frames = 5;
    /// When more than this share of a child's judged features are off the joint, the joint is
    /// at fault rather than they: none of them is flagged.
    double max_off_share = 0.5;

    bool is_valid(std::string* why = nullptr) const;
};

struct JointSupportResult {
    /// Per feature: the share of its frames that its body's joint explains; -1 where it was not
    /// judged (not on the child of a revolute or prismatic joint of the tree, or too few frames).
    std::vector<double> share;
    /// Per feature: the median distance [m] of its observations from its point fixed in the
    /// child, moved by the joint; NaN where not judged.
    std::vector<double> median_error;
    std::vector<int> off_joint;  ///< features below min_share, increasing
    int num_judged = 0;
    /// Children whose off-joint features were more than max_off_share of those judged.
    int num_children_skipped = 0;
};

/// For every revolute or prismatic joint of kin.model, the child's features against the pair
/// fit kin.pairs (in the parent's frame): a feature's point fixed in the child is the
/// per-coordinate median of its observations mapped back by the joint's value, over the frames
/// where both bodies have a pose (at most 31 of them, evenly spread). labels[f]: body of feature f;
/// T_camera_body: the poses kin was estimated from.
JointSupportResult joint_support(const FeatureTracks& tracks, const std::vector<int>& labels,
                                 const std::vector<RigidTrajectory>& T_camera_body,
                                 const KinematicsResult& kin, const JointSupportConfig& config);

}  // namespace articulate::kinematics
