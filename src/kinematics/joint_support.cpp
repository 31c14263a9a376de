#include "articulate/kinematics/joint_support.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "articulate/motion/body_poses.hpp"

namespace articulate::kinematics {

namespace {

using Poses = std::vector<Pose, Eigen::aligned_allocator<Pose>>;

/// Per frame, the map from a camera point to the point fixed in the child that the joint's
/// value of that frame would have moved there: G_t = J(-value_t) * T_parent_camera(t), with J
/// the rotation about the axis (revolute) or the slide along it (prismatic); `usable[t]` where
/// both bodies have a pose and the value is finite.
void undo_joint(const JointFitResult& fit, const RigidTrajectory& parent,
                const RigidTrajectory& child, Poses& G, std::vector<char>& usable) {
    const size_t frames = parent.T_camera_body.size();
    G.assign(frames, Pose::Identity());
    usable.assign(frames, 0);
    const Eigen::Vector3d a = fit.axis.normalized(), o = fit.origin;
    for (size_t t = 0; t < frames; ++t) {
        if (!parent.valid[t] || !child.valid[t] || t >= fit.values.size() ||
            !std::isfinite(fit.values[t]))
            continue;
        Pose J = Pose::Identity();
        if (fit.type == JointType::Revolute) {
            J.linear() = Eigen::AngleAxisd(-fit.values[t], a).toRotationMatrix();
            J.translation() = o - J.linear() * o;
        } else {
            J.translation() = -fit.values[t] * a;
        }
        G[t] = J * parent.T_camera_body[t].inverse();
        usable[t] = 1;
    }
}

}  // namespace

bool JointSupportConfig::is_valid(std::string* why) const {
    auto fail = [why](const char* m) {
        if (why) *why = m;
        return false;
    };
    if (!(threshold > 0.0) || !std::isfinite(threshold)) return fail("threshold must be > 0 [m]");
    if (!(min_share >= 0.0 && min_share <= 1.0)) return fail("min_share must lie in [0, 1]");
    if (min_frames < 2) return fail("min_frames must be at least 2");
    if (!(max_off_share >= 0.0 && max_off_share <= 1.0))
        return fail("max_off_share must lie in [0, 1]");
    return true;
}

JointSupportResult joint_support(const FeatureTracks& tracks, const std::vector<int>& labels,
                                 const std::vector<RigidTrajectory>& T_camera_body,
                                 const KinematicsResult& kin, const JointSupportConfig& config) {
    JointSupportResult out;
    out.share.assign(static_cast<size_t>(tracks.num_features()), -1.0);
    out.median_error.assign(static_cast<size_t>(tracks.num_features()),
                            std::numeric_limits<double>::quiet_NaN());
    if (!config.is_valid() || !(config.min_share > 0.0) ||
        static_cast<int>(labels.size()) != tracks.num_features())
        return out;
    const int num_bodies = static_cast<int>(T_camera_body.size());
    Poses G;
    std::vector<char> usable;
    std::vector<int> frames;
    for (const Joint& joint : kin.model.joints) {
        if (joint.type != JointType::Revolute && joint.type != JointType::Prismatic) continue;
        if (joint.parent < 0 || joint.parent >= num_bodies || joint.child < 0 ||
            joint.child >= num_bodies)
            continue;
        const auto pair = std::find(kin.pair_ids.begin(), kin.pair_ids.end(),
                                    std::make_pair(joint.parent, joint.child));
        if (pair == kin.pair_ids.end()) continue;
        const JointFitResult& fit = kin.pairs[static_cast<size_t>(pair - kin.pair_ids.begin())];
        if (fit.type != joint.type) continue;
        const RigidTrajectory& parent = T_camera_body[static_cast<size_t>(joint.parent)];
        const RigidTrajectory& child = T_camera_body[static_cast<size_t>(joint.child)];
        if (parent.num_frames() != tracks.num_frames() || child.num_frames() != tracks.num_frames())
            continue;
        undo_joint(fit, parent, child, G, usable);
        std::vector<int> judged, off;
        for (int f = 0; f < tracks.num_features(); ++f) {
            if (labels[static_cast<size_t>(f)] != joint.child) continue;
            frames.clear();
            for (int t = 0; t < tracks.num_frames(); ++t)
                if (usable[static_cast<size_t>(t)] && tracks.at(f, t).has_point)
                    frames.push_back(t);
            if (static_cast<int>(frames.size()) < config.min_frames) continue;
            // The point fixed in the child: the per-coordinate median of the observations
            // moved back by the joint, which those off the joint (a window that slipped for
            // part of the track) do not move; over at most 31 spread frames, as the feature
            // check against the poses.
            const motion::FixedPointFit fit_point =
                motion::fit_fixed_point(tracks, f, frames, G, config.threshold, true);
            out.median_error[static_cast<size_t>(f)] = fit_point.median_error;
            const double share = fit_point.share;
            out.share[static_cast<size_t>(f)] = share;
            judged.push_back(f);
            if (share < config.min_share) off.push_back(f);
        }
        out.num_judged += static_cast<int>(judged.size());
        if (static_cast<double>(off.size()) >
            config.max_off_share * static_cast<double>(judged.size())) {
            ++out.num_children_skipped;
            continue;
        }
        out.off_joint.insert(out.off_joint.end(), off.begin(), off.end());
    }
    std::sort(out.off_joint.begin(), out.off_joint.end());
    return out;
}

}  // namespace articulate::kinematics
