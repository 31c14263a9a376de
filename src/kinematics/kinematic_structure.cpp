#include "articulate/kinematics/kinematic_structure.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>

#include "trajectory_choice.hpp"

namespace articulate::kinematics {

namespace {

using Traj = std::vector<Eigen::Vector3d>;

int first_valid(const RigidTrajectory& T) {
    for (int t = 0; t < T.num_frames(); ++t)
        if (T.valid[static_cast<size_t>(t)]) return t;
    return -1;
}

/// Frames as bits: frame t is bit t % 64 of word t / 64.
struct FrameBits {
    size_t words = 0;
    std::vector<uint64_t> bits;  ///< row i: words [i * words, (i + 1) * words)
    const uint64_t* row(size_t i) const { return bits.data() + i * words; }
};

/// Per feature, the frames in which it has a finite 3-D point: read from the tracks once per
/// child body, whichever parents it is paired with.
FrameBits observed_frames(const FeatureTracks& tracks, const std::vector<int>& features) {
    FrameBits m;
    m.words = (static_cast<size_t>(tracks.num_frames()) + 63) / 64;
    m.bits.assign(features.size() * m.words, 0);
    for (size_t i = 0; i < features.size(); ++i) {
        uint64_t* row = m.bits.data() + i * m.words;
        for (int t = 0; t < tracks.num_frames(); ++t) {
            // has_point and point.allFinite() without branches (they mispredict on the gaps):
            // x - x is 0 for finite x and NaN otherwise.
            const TrackObservation& o = tracks.at(features[i], t);
            const Eigen::Vector3f& p = o.point;
            const bool ok =
                o.has_point & ((p.x() - p.x()) + (p.y() - p.y()) + (p.z() - p.z()) == 0.0f);
            row[static_cast<size_t>(t) / 64] |= uint64_t{ok} << (static_cast<size_t>(t) % 64);
        }
    }
    return m;
}

/// The child's feature trajectories in the parent's frame that fit_joint would use (Katz 2013
/// Sec. IV-D: relative motion). fit_joint uses at most max_trajectories of them, chosen by their
/// numbers of valid frames, and the others only through their first position; so only the
/// chosen ones are mapped into the parent's frame in every frame (the same fit as on all of
/// them). observed: observed_frames of child_features.
struct ChildInParent {
    std::vector<Traj> chosen;
    detail::TrajectoryChoice choice;
    detail::Data data;         ///< the fit's keyframes (pointing into `chosen`)
    RigidTrajectory relative;  ///< T_parent_child
};

ChildInParent child_in_parent(const FeatureTracks& tracks, const std::vector<int>& child_features,
                              const FrameBits& observed, const RigidTrajectory& T_camera_parent,
                              const JointFitConfig& config) {
    const Eigen::Vector3d nan = Eigen::Vector3d::Constant(std::nan(""));
    const int frames = tracks.num_frames();
    // T_parent_camera in the parent's valid frames, the only ones used.
    std::vector<Pose, Eigen::aligned_allocator<Pose>> T_parent_camera(static_cast<size_t>(frames));
    std::vector<uint64_t> parent_valid(observed.words, 0);
    for (size_t t = 0; t < static_cast<size_t>(frames); ++t)
        if (T_camera_parent.valid[t]) {
            T_parent_camera[t] = T_camera_parent.T_camera_body[t].inverse();
            parent_valid[t / 64] |= uint64_t{1} << (t % 64);
        }
    // A child feature is usable in a frame where it has a point and the parent has a pose.
    const auto usable = [&](size_t i, size_t w) { return observed.row(i)[w] & parent_valid[w]; };
    const auto in_parent = [&](int f, size_t t) -> Eigen::Vector3d {
        return T_parent_camera[t] * tracks.at(f, static_cast<int>(t)).point.cast<double>();
    };
    std::vector<int> counts(child_features.size(), 0);
    std::vector<Eigen::Vector3d> first(child_features.size(), nan);
    for (size_t i = 0; i < child_features.size(); ++i)
        for (size_t w = 0; w < observed.words; ++w) {
            const uint64_t u = usable(i, w);
            if (u && counts[i] == 0)
                first[i] =
                    in_parent(child_features[i], 64 * w + static_cast<size_t>(std::countr_zero(u)));
            counts[i] += std::popcount(u);
        }
    const detail::TrajectoryChoice choice = detail::choose_trajectories(counts, first, config);
    std::vector<Traj> chosen;
    chosen.reserve(choice.indices.size());
    for (size_t i : choice.indices) {
        Traj traj(static_cast<size_t>(frames), nan);
        for (size_t w = 0; w < observed.words; ++w)
            for (uint64_t u = usable(i, w); u != 0; u &= u - 1) {
                const size_t t = 64 * w + static_cast<size_t>(std::countr_zero(u));
                traj[t] = in_parent(child_features[i], t);
            }
        chosen.push_back(std::move(traj));
    }
    ChildInParent out;
    out.chosen = std::move(chosen);
    out.choice = choice;
    return out;
}

RigidTrajectory relative_poses(const RigidTrajectory& T_camera_parent,
                               const RigidTrajectory& T_camera_child) {
    RigidTrajectory rel;
    for (int t = 0; t < T_camera_parent.num_frames(); ++t) {
        const bool ok = T_camera_parent.valid[static_cast<size_t>(t)] &&
                        T_camera_child.valid[static_cast<size_t>(t)];
        rel.push_back(ok ? Pose(T_camera_parent.T_camera_body[static_cast<size_t>(t)].inverse() *
                                T_camera_child.T_camera_body[static_cast<size_t>(t)])
                         : Pose::Identity(),
                      ok);
    }
    return rel;
}

/// A joint in the model's convention: axis and origin moved from the parent's frame into the
/// camera frame of frame 0 (the parent's first valid pose when frame 0 is missing).
Joint to_model_joint(int parent, int child, const JointFitResult& fit,
                     const RigidTrajectory& T_camera_parent) {
    Joint j;
    j.parent = parent;
    j.child = child;
    j.type = fit.type;
    j.confidence = fit.confidence;
    j.probabilities = fit.probabilities;
    j.values = fit.values;
    j.axis_std = fit.axis_std;
    j.origin_std = fit.origin_std;
    const int ref = first_valid(T_camera_parent);
    const Pose T =
        ref >= 0 ? T_camera_parent.T_camera_body[static_cast<size_t>(ref)] : Pose::Identity();
    j.axis = (T.linear() * fit.axis).normalized();
    j.origin = T * fit.origin;
    if (j.type == JointType::Revolute || j.type == JointType::Prismatic)
        if (const auto range = finite_range(j.values))
            j.limits = std::array<double, 2>{range->first, range->second};
    return j;
}

}  // namespace

bool KinematicsConfig::is_valid(std::string* why) const {
    if (!joint.is_valid(why)) return false;
    if (min_features < 1) {
        if (why) *why = "min_features must be at least 1";
        return false;
    }
    if (!(min_connected_probability >= 0.0 && min_connected_probability <= 1.0)) {
        if (why) *why = "min_connected_probability must lie in [0, 1]";
        return false;
    }
    if (!(root_preference >= 0.0 && root_preference <= 1.0)) {
        if (why) *why = "root_preference must lie in [0, 1] (1: no preference)";
        return false;
    }
    if (!(min_parent_share >= 0.0 && min_parent_share < 1.0)) {
        if (why) *why = "min_parent_share must lie in [0, 1)";
        return false;
    }
    if (!(noise_reference_depth >= 0.0) || !std::isfinite(noise_reference_depth)) {
        if (why) *why = "noise_reference_depth must be >= 0 [m] (0: fixed noise)";
        return false;
    }
    if (!(max_hinge_axis_std > 0.0) || !(max_hinge_origin_std > 0.0)) {
        if (why) *why = "max_hinge_axis_std and max_hinge_origin_std must be > 0 (inf: no limit)";
        return false;
    }
    return true;
}

KinematicsResult estimate_kinematics(const FeatureTracks& tracks, const std::vector<int>& labels,
                                     const std::vector<RigidTrajectory>& T_camera_body,
                                     const KinematicsConfig& config) {
    KinematicsResult result;
    if (std::string why; !config.is_valid(&why)) {
        result.message = "invalid config: " + why;
        return result;
    }
    if (static_cast<int>(labels.size()) != tracks.num_features()) {
        result.message = "labels and tracks differ in the number of features";
        return result;
    }
    const int B = static_cast<int>(T_camera_body.size());
    for (const RigidTrajectory& T : T_camera_body)
        if (T.num_frames() != tracks.num_frames()) {
            result.message = "a body trajectory and the tracks differ in the number of frames";
            return result;
        }
    std::vector<std::vector<int>> members(static_cast<size_t>(B));
    for (int f = 0; f < tracks.num_features(); ++f) {
        const int b = labels[static_cast<size_t>(f)];
        if (b >= 0 && b < B) members[static_cast<size_t>(b)].push_back(f);
    }
    for (int b = 0; b < B; ++b) {
        Body body;
        body.id = b;
        body.name = b == 0 ? "static" : "body_" + std::to_string(b);
        body.num_features = static_cast<int>(members[static_cast<size_t>(b)].size());
        body.trajectory = T_camera_body[static_cast<size_t>(b)];
        result.model.bodies.push_back(std::move(body));
    }
    // The joint fit's noise per child body (KinematicsConfig::noise_reference_depth).
    std::vector<JointFitConfig> joint_config(static_cast<size_t>(B), config.joint);
    for (int b = 0; b < B; ++b) {
        const double scale = depth_noise_scale(tracks, members[static_cast<size_t>(b)],
                                               config.noise_reference_depth);
        JointFitConfig& jc = joint_config[static_cast<size_t>(b)];
        jc.noise_sigma *= scale;
        jc.inlier_threshold *= scale;
        jc.free_motion_min_sigma *= scale;
    }
    auto usable = [&](int b) {
        return static_cast<int>(members[static_cast<size_t>(b)].size()) >= config.min_features &&
               first_valid(T_camera_body[static_cast<size_t>(b)]) >= 0;
    };
    // Joint hypotheses, fitted on demand per ordered (parent, child) pair.
    std::map<std::pair<int, int>, size_t> fitted;
    std::map<int, FrameBits> observed;  // per child body, computed on demand
    std::map<std::pair<int, int>, std::unique_ptr<ChildInParent>> revolute_inputs;
    auto fit_pair = [&](int parent, int child) -> const JointFitResult& {
        const auto key = std::make_pair(parent, child);
        if (auto it = fitted.find(key); it != fitted.end()) return result.pairs[it->second];
        const auto& Tp = T_camera_body[static_cast<size_t>(parent)];
        const auto& Tc = T_camera_body[static_cast<size_t>(child)];
        const std::vector<int>& features = members[static_cast<size_t>(child)];
        const JointFitConfig& jc = joint_config[static_cast<size_t>(child)];
        auto seen = observed.find(child);
        if (seen == observed.end())
            seen = observed.emplace(child, observed_frames(tracks, features)).first;
        // On the heap: the kept keyframe data points into its trajectories.
        auto in_parent = std::make_unique<ChildInParent>(
            child_in_parent(tracks, features, seen->second, Tp, jc));
        in_parent->relative = relative_poses(Tp, Tc);
        result.pairs.push_back(detail::fit_joint_chosen(in_parent->chosen, in_parent->choice,
                                                        tracks.num_frames(), in_parent->relative,
                                                        jc, &in_parent->data));
        // Kept for the refinement, should the joint enter the tree.
        if (result.pairs.back().type == JointType::Revolute)
            revolute_inputs.emplace(key, std::move(in_parent));
        result.pair_ids.push_back(key);
        fitted[key] = result.pairs.size() - 1;
        return result.pairs.back();
    };
    // Edge weight: the log Bayes factor of the best connected type over "disconnected",
    // (BIC_disconnected - BIC_best) / 2, so that between equally likely explanations the simpler
    // joint wins (a handle is rigid on its door rather than revolute on the frame).
    auto connected_weight = [&](const JointFitResult& r) {
        const double none = -std::numeric_limits<double>::infinity();
        if (!r.ok ||
            1.0 - r.probabilities[JointType::Disconnected] < config.min_connected_probability)
            return none;
        double best = std::numeric_limits<double>::infinity();
        for (JointType t : {JointType::Rigid, JointType::Prismatic, JointType::Revolute})
            if (r.fitness[static_cast<size_t>(t)] >= config.joint.min_fitness)
                best = std::min(best, r.bic[static_cast<size_t>(t)]);
        // Per observation, so that candidate parents seen with the child in different numbers
        // of frames compare on the same footing.
        return std::isfinite(best) && r.num_observations > 0
                   ? 0.5 * (r.bic[static_cast<size_t>(JointType::Disconnected)] - best) /
                         static_cast<double>(r.num_observations)
                   : none;
    };
    std::vector<double> weight(static_cast<size_t>(B * B),
                               -std::numeric_limits<double>::infinity());
    const auto free_pair = [&](int a, int b) {
        return std::find_if(config.free_pairs.begin(), config.free_pairs.end(), [&](const auto& p) {
                   return (p.first == a && p.second == b) || (p.first == b && p.second == a);
               }) != config.free_pairs.end();
    };
    for (int a = 0; a < B; ++a)
        for (int b = a + 1; b < B; ++b)
            if (usable(a) && usable(b) && !free_pair(a, b))
                weight[static_cast<size_t>(a * B + b)] = weight[static_cast<size_t>(b * B + a)] =
                    connected_weight(fit_pair(a, b));

    // Small bodies are leaves (KinematicsConfig::min_parent_share).
    size_t labelled = 0;
    for (const auto& m : members) labelled += m.size();
    const auto can_parent = [&](int b) {
        return b == 0 || static_cast<double>(members[static_cast<size_t>(b)].size()) >=
                             config.min_parent_share * static_cast<double>(labelled);
    };
    // Prim's maximum spanning tree from body 0 (Katz 2013 Sec. IV-E); a body nothing connects to
    // hangs from body 0 by a disconnected joint, and its own component grows from it.
    std::vector<bool> in_tree(static_cast<size_t>(B), false);
    in_tree[0] = true;
    for (int added = 1; added < B; ++added) {
        int best_u = -1, best_v = -1;
        double best_w = -std::numeric_limits<double>::infinity();
        for (int u = 0; u < B; ++u) {
            if (!in_tree[static_cast<size_t>(u)] || !can_parent(u)) continue;
            for (int v = 0; v < B; ++v)
                if (!in_tree[static_cast<size_t>(v)] &&
                    weight[static_cast<size_t>(u * B + v)] > best_w) {
                    best_w = weight[static_cast<size_t>(u * B + v)];
                    best_u = u;
                    best_v = v;
                }
        }
        // Between parents the data cannot tell apart, the static body: two drawers sliding on
        // parallel rails also move prismatically relative to each other, yet hang from the
        // cabinet.
        if (best_v >= 0 && best_u != 0 && best_w > 0.0 &&
            weight[static_cast<size_t>(best_v)] >= config.root_preference * best_w)
            best_u = 0;
        if (best_v >= 0) {
            fit_pair(best_u, best_v);
            JointFitResult& r = result.pairs[fitted.at({best_u, best_v})];
            // Only the joints of the tree get the revolute axis refinement (it costs more than
            // the rest of a pair's fit); the tree was chosen on the fits without it.
            if (const auto in = revolute_inputs.find({best_u, best_v});
                in != revolute_inputs.end() && r.type == JointType::Revolute) {
                // When the refinement takes other trajectories than the fit
                // (JointFitConfig::max_hinge_trajectories), they are mapped into the parent's
                // frame now that the joint is in the tree.
                const ChildInParent& fit_input = *in->second;
                const JointFitConfig& jc = joint_config[static_cast<size_t>(best_v)];
                if (detail::hinge_takes_others(fit_input.chosen.size(), jc)) {
                    JointFitConfig hinge = jc;
                    hinge.max_trajectories = jc.max_hinge_trajectories;
                    const ChildInParent wide = child_in_parent(
                        tracks, members[static_cast<size_t>(best_v)], observed.at(best_v),
                        T_camera_body[static_cast<size_t>(best_u)], hinge);
                    detail::refine_joint_chosen(
                        detail::chosen_data(wide.chosen, wide.choice, tracks.num_frames(), jc),
                        fit_input.relative, jc, r, best_u == 0);
                } else {
                    detail::refine_joint_chosen(fit_input.data, fit_input.relative, jc, r,
                                                best_u == 0);
                }
            }
            result.model.joints.push_back(
                to_model_joint(best_u, best_v, r, T_camera_body[static_cast<size_t>(best_u)]));
        } else {
            int v = 1;
            while (in_tree[static_cast<size_t>(v)]) ++v;
            JointFitResult r;
            if (usable(0) && usable(v)) r = fit_pair(0, v);
            r.type = JointType::Disconnected;
            if (!r.ok) r.probabilities[JointType::Disconnected] = 1.0;
            r.confidence = r.probabilities[JointType::Disconnected];
            r.values.assign(static_cast<size_t>(tracks.num_frames()), 0.0);
            result.model.joints.push_back(to_model_joint(0, v, r, T_camera_body[0]));
            best_v = v;
        }
        in_tree[static_cast<size_t>(best_v)] = true;
    }
    std::string why;
    result.ok = result.model.is_tree(&why);
    result.message = result.ok ? "ok" : "internal error: not a tree: " + why;
    return result;
}

namespace {

/// The pair fit behind model joint j, or nullptr (no such pair, or a parent without poses).
JointFitResult* fit_of(KinematicsResult& kin, const Joint& j,
                       const std::vector<RigidTrajectory>& T_camera_body) {
    const auto it =
        std::find(kin.pair_ids.begin(), kin.pair_ids.end(), std::make_pair(j.parent, j.child));
    if (it == kin.pair_ids.end() || j.parent < 0 ||
        j.parent >= static_cast<int>(T_camera_body.size()))
        return nullptr;
    return &kin.pairs[static_cast<size_t>(it - kin.pair_ids.begin())];
}

}  // namespace

int apply_free_motion(KinematicsResult& kin, const std::vector<RigidTrajectory>& T_camera_body) {
    int retyped = 0;
    for (Joint& j : kin.model.joints) {
        JointFitResult* fit = fit_of(kin, j, T_camera_body);
        if (!fit) continue;
        JointFitResult& r = *fit;
        if (r.type != j.type || !std::isfinite(r.free_motion_probability)) continue;
        retyped += kinematics::apply_free_motion(r) ? 1 : 0;
        j = to_model_joint(j.parent, j.child, r, T_camera_body[static_cast<size_t>(j.parent)]);
    }
    return retyped;
}

int apply_hinge_spread_limit(KinematicsResult& kin,
                             const std::vector<RigidTrajectory>& T_camera_body,
                             const KinematicsConfig& config) {
    int retyped = 0;
    for (Joint& j : kin.model.joints) {
        JointFitResult* fit = fit_of(kin, j, T_camera_body);
        if (!fit) continue;
        JointFitResult& r = *fit;
        // NaN spreads (none computed) compare false and leave the joint alone.
        if (r.type != JointType::Revolute || j.type != JointType::Revolute ||
            !(r.axis_std > config.max_hinge_axis_std || r.origin_std > config.max_hinge_origin_std))
            continue;
        r.probabilities[JointType::Disconnected] += r.probabilities[JointType::Revolute];
        r.probabilities[JointType::Revolute] = 0.0;
        retype_disconnected(r);
        j = to_model_joint(j.parent, j.child, r, T_camera_body[static_cast<size_t>(j.parent)]);
        ++retyped;
    }
    return retyped;
}

}  // namespace articulate::kinematics
