#include "articulate/pipeline/katz2013.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "articulate/core/error.hpp"

namespace articulate::pipeline {

namespace {

class Stopwatch {
public:
    double seconds() const {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    }

private:
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

std::unique_ptr<tracking::FeatureTracker> make_tracker(const PinholeCamera& camera,
                                                       const Katz2013Config& config) {
    if (config.tracker == Katz2013Config::Tracker::Sift)
        return std::make_unique<tracking::SiftKeyframeTracker>(camera, config.sift);
    return std::make_unique<tracking::KltTracker>(camera, config.klt);
}

/// The model of a scene without articulation: the static body alone, holding every feature
/// that was kept, with its trajectory when one is known (else identity, marked valid: a
/// static camera is the only assumption left).
KinematicModel static_model(int num_frames, int num_features, const RigidTrajectory* trajectory) {
    Body body;
    body.id = 0;
    body.name = "static";
    body.num_features = num_features;
    if (trajectory && trajectory->num_frames() == num_frames) {
        body.trajectory = *trajectory;
    } else {
        for (int t = 0; t < num_frames; ++t) body.trajectory.push_back(Pose::Identity(), true);
    }
    KinematicModel model;
    model.bodies.push_back(std::move(body));
    return model;
}

/// Whether two joints describe the same motion: same parent and type (revolute or prismatic),
/// axes within 5 degrees (revolute: lines within 3 cm) and values relative to frame 0 within
/// 3 degrees / 1 cm RMS: tolerances a few times the joint-fit noise on simulated Kinect data.
bool same_motion(const Joint& a, const Joint& b) {
    if (a.parent != b.parent || a.type != b.type) return false;
    if (a.type != JointType::Revolute && a.type != JointType::Prismatic) return false;
    if (a.values.size() != b.values.size() || a.values.empty()) return false;
    const double cos_angle = std::abs(a.axis.normalized().dot(b.axis.normalized()));
    if (cos_angle < std::cos(5.0 * M_PI / 180.0)) return false;
    const double sign = a.axis.dot(b.axis) < 0 ? -1.0 : 1.0;
    if (a.type == JointType::Revolute) {
        const Eigen::Vector3d d = b.origin - a.origin;
        const Eigen::Vector3d u = a.axis.normalized();
        if ((d - d.dot(u) * u).norm() > 0.03) return false;
    }
    // Over the frames where both have a value (none before a child's first pose), relative to
    // the first of them.
    const auto known = [&](size_t t) {
        return std::isfinite(a.values[t]) && std::isfinite(b.values[t]);
    };
    size_t t0 = 0;
    while (t0 < a.values.size() && !known(t0)) ++t0;
    double sum = 0.0;
    int n = 0;
    for (size_t t = t0; t < a.values.size(); ++t) {
        if (!known(t)) continue;
        const double da = a.values[t] - a.values[t0], db = sign * (b.values[t] - b.values[t0]);
        sum += (da - db) * (da - db);
        ++n;
    }
    if (n < 2) return false;
    const double rms = std::sqrt(sum / n);
    return rms < (a.type == JointType::Revolute ? 3.0 * M_PI / 180.0 : 0.01);
}

/// Relabels so that bodies joined by a rigid pair joint, moving alike (same_motion), or one a
/// piece of a larger one (most of its features explained by that one's poses) become one
/// (union-find) and labels stay 0..B'-1 with body 0 kept as 0; returns the merges made.
int merge_rigid_pairs(const kinematics::KinematicsResult& kin, const FeatureTracks& tracks,
                      const motion::BodyPosesResult& poses, const Katz2013Config& config,
                      int num_bodies, std::vector<int>& labels, int& new_num_bodies) {
    std::vector<int> root(static_cast<size_t>(num_bodies));
    for (int b = 0; b < num_bodies; ++b) root[static_cast<size_t>(b)] = b;
    const auto find = [&](int b) {
        while (root[static_cast<size_t>(b)] != b) b = root[static_cast<size_t>(b)];
        return b;
    };
    int merges = 0;
    const auto unite = [&](int a, int b) {
        a = find(a);
        b = find(b);
        if (a == b) return;
        root[static_cast<size_t>(std::max(a, b))] = std::min(a, b);  // keeps body 0 the root
        ++merges;
    };
    // Two children on the same kind of joint to one parent, with the same axis and the same
    // joint values over the sequence, move as one rigid body.
    const auto& joints = kin.model.joints;
    for (size_t i = 0; i < joints.size(); ++i)
        for (size_t j = i + 1; j < joints.size(); ++j)
            if (same_motion(joints[i], joints[j])) unite(joints[i].child, joints[j].child);
    // Rigid pairs, the strongest evidence first (log Bayes factor of rigid over disconnected per
    // observation). A merge is refused when it would put together two bodies whose own pair
    // moves: a small body of short tracks, seen while the others barely moved, is rigid to the
    // static body and to a sliding board alike, and must not weld the board to the background.
    std::vector<std::vector<char>> moves(static_cast<size_t>(num_bodies),
                                         std::vector<char>(static_cast<size_t>(num_bodies), 0));
    std::vector<std::pair<double, size_t>> rigid;
    for (size_t i = 0; i < kin.pairs.size(); ++i) {
        const kinematics::JointFitResult& p = kin.pairs[i];
        if (!p.ok) continue;
        const auto [a, b] = kin.pair_ids[i];
        if (p.type != JointType::Rigid) {
            moves[static_cast<size_t>(a)][static_cast<size_t>(b)] = 1;
            moves[static_cast<size_t>(b)][static_cast<size_t>(a)] = 1;
            continue;
        }
        const size_t r = static_cast<size_t>(JointType::Rigid),
                     d = static_cast<size_t>(JointType::Disconnected);
        rigid.emplace_back((p.bic[d] - p.bic[r]) / std::max(1, p.num_observations), i);
    }
    std::stable_sort(rigid.begin(), rigid.end(),
                     [](const auto& x, const auto& y) { return x.first > y.first; });
    // Whether a member of a's group moves relative to a member of b's, a-b itself aside (a
    // piece's own joint to its body is tilted by its features: that is why it is merged).
    const auto groups_move = [&](int a, int b) {
        const int ga = find(a), gb = find(b);
        for (int x = 0; x < num_bodies; ++x)
            for (int y = 0; y < num_bodies; ++y)
                if (find(x) == ga && find(y) == gb && !(x == a && y == b) &&
                    moves[static_cast<size_t>(x)][static_cast<size_t>(y)])
                    return true;
        return false;
    };
    for (const auto& [evidence, i] : rigid) {
        const auto [a, b] = kin.pair_ids[i];
        if (!groups_move(a, b)) unite(a, b);
    }
    // How far the pair fit of a and b turns, as a revolute joint (0 when it is not one): the
    // span of its angles over the frames with a value.
    const auto pair_rotation = [&](int a, int b) {
        for (size_t i = 0; i < kin.pairs.size(); ++i) {
            const auto [p, c] = kin.pair_ids[i];
            const kinematics::JointFitResult& r = kin.pairs[i];
            if (!((p == a && c == b) || (p == b && c == a)) || !r.ok ||
                r.type != JointType::Revolute)
                continue;
            if (const auto range = kinematics::finite_range(r.values);
                range && range->second > range->first)
                return range->second - range->first;
        }
        return 0.0;
    };
    // A piece of another body: the greedy clustering splits a body whose features slide for part
    // of their tracks (a door turning edge-on), and the piece gets a joint of its own, tilted by
    // the features it holds, so that same_motion misses it. Its features still move with the
    // larger body: that body's poses explain most of them (the test of motion::assign_features).
    // Not so a part that turns on it: a truck's wheel whose features lie near the hub follows the
    // truck's poses within their tolerance over the few frames each feature is seen, and its
    // joint to the truck, which turns by radians, tells it apart (max_piece_rotation).
    if (config.min_piece_explained_share > 0.0 &&
        static_cast<int>(poses.T_camera_body.size()) == num_bodies) {
        std::vector<int> size(static_cast<size_t>(num_bodies), 0);
        for (int l : labels)
            if (l >= 0 && l < num_bodies) ++size[static_cast<size_t>(l)];
        constexpr double kFeatureShare = 0.8;  // Katz's fitness, as assign_features
        // A body the larger one's poses explain wholly is a piece whatever its own joint says:
        // the poses of a few features along a line (a thin part's edge) turn about that line
        // without moving them (the PartNet eyeglasses: 11 features all explained by a larger
        // part's poses, their own joint to it turning 2.2 rad). The wheels measured 0.61-0.80.
        constexpr double kWhollyExplained = 0.9;
        for (int b = 1; b < num_bodies; ++b) {
            int best = -1;
            double best_share = config.min_piece_explained_share;
            for (int a = 1; a < num_bodies; ++a) {
                if (a == b || size[static_cast<size_t>(a)] <= size[static_cast<size_t>(b)] ||
                    groups_move(a, b))
                    continue;
                const double share =
                    motion::share_explained_by(tracks, labels, b, poses.T_camera_body[a],
                                               config.motion, kFeatureShare);
                if (share < kWhollyExplained && pair_rotation(a, b) > config.max_piece_rotation)
                    continue;
                if (share >= best_share) {
                    best_share = share;
                    best = a;
                }
            }
            if (best >= 0) unite(best, b);
        }
    }
    if (merges == 0) {
        new_num_bodies = num_bodies;
        return 0;
    }
    std::vector<int> compact(static_cast<size_t>(num_bodies), -1);
    new_num_bodies = 0;
    for (int b = 0; b < num_bodies; ++b)
        if (find(b) == b) compact[static_cast<size_t>(b)] = new_num_bodies++;
    for (int& l : labels)
        if (l >= 0) l = compact[static_cast<size_t>(find(l))];
    return merges;
}

/// Whether `other` hangs j's child from another parent, by another joint type, or not at all.
bool moved_in(const Joint& j, const KinematicModel& other) {
    const Joint* k = other.joint_to(j.child);
    return !k || k->parent != j.parent || k->type != j.type;
}

/// The children (by body id, of num_bodies) whose parent or joint type differs between a and b,
/// or that have a joint in one only.
std::vector<char> changed_children(const KinematicModel& a, const KinematicModel& b,
                                   int num_bodies) {
    std::vector<char> changed(static_cast<size_t>(num_bodies), 0);
    const auto mark = [&](const KinematicModel& x, const KinematicModel& y) {
        for (const Joint& j : x.joints)
            if (moved_in(j, y) && j.child >= 0 && j.child < num_bodies)
                changed[static_cast<size_t>(j.child)] = 1;
    };
    mark(a, b);
    mark(b, a);
    return changed;
}

/// The same parent and joint type for every child.
bool same_tree(const KinematicModel& a, const KinematicModel& b) {
    if (a.joints.size() != b.joints.size()) return false;
    return std::none_of(a.joints.begin(), a.joints.end(),
                        [&](const Joint& j) { return moved_in(j, b); });
}

/// Whether `after` explains the labelled features judged by both checks better than `before`:
/// a smaller mean of their median errors.
bool explains_better(const kinematics::JointSupportResult& after,
                     const kinematics::JointSupportResult& before, const std::vector<int>& labels) {
    double sum_after = 0.0, sum_before = 0.0;
    int n = 0;
    for (size_t f = 0; f < labels.size(); ++f)
        if (labels[f] >= 0 && std::isfinite(after.median_error[f]) &&
            std::isfinite(before.median_error[f])) {
            sum_after += after.median_error[f];
            sum_before += before.median_error[f];
            ++n;
        }
    return n > 0 && sum_after < sum_before;
}

/// The children whose joint to the static body the free-motion test made disconnected get the
/// parent their motion is a joint to, if there is one: the tree is chosen again without those
/// pairs (KinematicsConfig::free_pairs), and each such child that now hangs by a connected joint
/// from another body keeps it; the others keep their free joint to the static body. The root
/// preference hangs a child from the static body whenever that joint's evidence comes close to
/// its best parent's; once the test has shown it is no joint, the next parent is the one.
/// `types_before`: the type of each of kin.model's joints before the test. Returns the
/// children hung anew.
int rehang_free_children(const FeatureTracks& tracks, const std::vector<int>& labels,
                         const motion::BodyPosesResult& poses,
                         const kinematics::KinematicsConfig& config,
                         const std::vector<JointType>& types_before,
                         kinematics::KinematicsResult& kin) {
    kinematics::KinematicsConfig again = config;
    again.joint.test_free_motion = false;
    for (size_t i = 0; i < kin.model.joints.size(); ++i) {
        const Joint& j = kin.model.joints[i];
        if (j.parent == 0 && j.type == JointType::Disconnected &&
            types_before[i] != JointType::Disconnected)
            again.free_pairs.emplace_back(0, j.child);
    }
    if (again.free_pairs.empty()) return 0;
    kinematics::KinematicsResult next =
        kinematics::estimate_kinematics(tracks, labels, poses.T_camera_body, again);
    if (!next.ok) return 0;
    std::vector<int> rehung_children;
    for (const auto& [parent, child] : again.free_pairs) {
        const Joint* now = next.model.joint_to(child);
        if (now && now->parent != parent && now->type != JointType::Disconnected)
            rehung_children.push_back(child);
    }
    if (rehung_children.empty()) return 0;
    // Every other body keeps its parent and joint type: a child hung anew must not turn the
    // tree around (a laptop's free base hung from its lid, and the lid from the table).
    const auto is_free = [&](const Joint& j) {
        return std::find(again.free_pairs.begin(), again.free_pairs.end(),
                         std::make_pair(j.parent, j.child)) != again.free_pairs.end();
    };
    for (const Joint& j : next.model.joints) {
        if (std::find(rehung_children.begin(), rehung_children.end(), j.child) !=
            rehung_children.end())
            continue;
        const Joint* old = kin.model.joint_to(j.child);
        if (!old || old->parent != j.parent || (!is_free(j) && old->type != j.type)) return 0;
    }
    // The free joints kept where no other parent took the child (the new pass's joint there
    // lacks the free-motion evidence).
    for (Joint& j : next.model.joints)
        if (is_free(j)) j = *kin.model.joint_to(j.child);
    kin = std::move(next);
    return static_cast<int>(rehung_children.size());
}

}  // namespace

int drop_small_bodies(int min_features, int& num_bodies, std::vector<int>& labels) {
    std::vector<int> count(static_cast<size_t>(num_bodies), 0);
    for (int l : labels)
        if (l >= 0) ++count[static_cast<size_t>(l)];
    std::vector<int> new_label(static_cast<size_t>(num_bodies), -1);
    int next = 0, dropped = 0;
    for (int b = 0; b < num_bodies; ++b) {
        if (b > 0 && count[static_cast<size_t>(b)] < min_features) {
            ++dropped;
            continue;
        }
        new_label[static_cast<size_t>(b)] = next++;
    }
    if (dropped == 0) return 0;
    for (int& l : labels)
        if (l >= 0) l = new_label[static_cast<size_t>(l)];
    num_bodies = next;
    return dropped;
}

std::string to_string(Katz2013Config::Tracker tracker) {
    return tracker == Katz2013Config::Tracker::Sift ? "sift" : "klt";
}

bool Katz2013Config::is_valid(std::string* why) const {
    if (max_frames < 0) {
        if (why) *why = "max_frames must be >= 0";
        return false;
    }
    if (max_outlier_passes < 0) {
        if (why) *why = "max_outlier_passes must be >= 0";
        return false;
    }
    if (max_rigid_merge_rounds < 0) {
        if (why) *why = "max_rigid_merge_rounds must be >= 0";
        return false;
    }
    if (!(min_piece_explained_share >= 0.0 && min_piece_explained_share <= 1.0)) {
        if (why) *why = "min_piece_explained_share must lie in [0, 1]";
        return false;
    }
    if (!(max_piece_rotation > 0.0)) {
        if (why) *why = "max_piece_rotation must be > 0 [rad]";
        return false;
    }
    if (max_joint_check_passes < 0) {
        if (why) *why = "max_joint_check_passes must be >= 0";
        return false;
    }
    if (!joint_check.is_valid(why)) {
        if (why) *why = "joint_check: " + *why;
        return false;
    }
    return klt.is_valid(why) && sift.is_valid(why) && segmentation.is_valid(why) &&
           motion.is_valid(why) && kinematics.is_valid(why);
}

PipelineResult run_katz2013(io::FrameSource& source, const Katz2013Config& config,
                            ProgressCallback progress) {
    std::string why;
    if (!config.is_valid(&why)) throw std::invalid_argument("Katz2013Config: " + why);
    if (!source.has_depth())
        throw InputError("", "the " + source.kind() +
                                 " has no depth images; the Katz 2013 pipeline needs RGB-D");
    PipelineResult result;
    const auto report = [&](const std::string& stage, int done, int total) {
        if (progress) progress(stage, done, total);
    };

    // Sec. IV-A: features tracked through every frame and lifted to 3-D.
    Stopwatch tracking_time;
    auto tracker = make_tracker(source.camera(), config);
    const int total = config.max_frames > 0 && (source.num_frames() <= 0 ||
                                                 config.max_frames < source.num_frames())
                          ? config.max_frames
                          : source.num_frames();
    while (config.max_frames == 0 || static_cast<int>(result.timestamps.size()) < config.max_frames) {
        std::optional<RgbdFrame> frame = source.next();
        if (!frame) break;
        tracker->add_frame(*frame);
        result.timestamps.push_back(frame->timestamp);
        report("tracking", static_cast<int>(result.timestamps.size()), total);
    }
    result.tracks = tracker->tracks();
    result.tracking = tracker->stats();
    result.timings.push_back({"tracking", tracking_time.seconds()});
    const int num_frames = static_cast<int>(result.timestamps.size());

    // Sec. IV-B: greedy rigid-body clustering.
    Stopwatch segmentation_time;
    report("segmentation", 0, 1);
    result.segmentation = segmentation::segment_greedy(result.tracks, config.segmentation);
    result.labels = result.segmentation.labels;
    result.timings.push_back({"segmentation", segmentation_time.seconds()});
    report("segmentation", 1, 1);
    if (!result.segmentation.ok) {
        result.model = static_model(num_frames, 0, nullptr);
        result.message = num_frames == 0 ? "the sequence has no frames"
                                         : result.segmentation.message;
        return result;
    }

    // Sec. IV-C and IV-D/E: body poses, joints and the tree; then merge rigidly joined bodies
    // and estimate again.
    // The free-motion test waits for the last of the joint check's passes, and is skipped when
    // the check is off: a door's cluster can hold features that slid along its edge, which a
    // drifting pose follows better than the hinge does (the simulated microwave's door), and as
    // a disconnected joint it would not be checked. It is applied once the loop below is done.
    kinematics::KinematicsConfig loop_kinematics = config.kinematics;
    loop_kinematics.joint.test_free_motion = false;
    int num_bodies = result.segmentation.num_bodies;
    motion::BodyPosesResult poses;
    kinematics::KinematicsResult kin;
    double motion_seconds = 0.0, kinematics_seconds = 0.0;
    for (int round = 0;; ++round) {
        Stopwatch motion_time;
        report("motion", 0, 1);
        poses = motion::estimate_body_poses(result.tracks, result.labels, num_bodies, config.motion);
        // Features the body's own motion does not explain take no part in its poses or joints,
        // and still features clustered with a moving body go back to the background. Without
        // them the poses of the frames they dominated (a door's first frames, before features
        // of its own are detected) come out right, and show the next ones.
        for (int pass = 0; pass < config.max_outlier_passes && num_bodies >= 2; ++pass) {
            motion::FeatureAssignment a = motion::assign_features(
                result.tracks, result.labels, poses.T_camera_body, config.motion);
            if (a.num_to_static + a.num_dropped == 0) break;
            result.labels = std::move(a.labels);
            result.num_pose_outliers += a.num_dropped;
            result.num_moved_to_static += a.num_to_static;
            poses = motion::estimate_body_poses(result.tracks, result.labels, num_bodies,
                                                config.motion);
        }
        // A body those passes left below the clustering's size limit is dropped: one of two
        // features (a small cluster of slipping edge features) would still get a pose and a
        // joint of full confidence.
        if (const int dropped = drop_small_bodies(config.segmentation.min_cluster_size, num_bodies,
                                                  result.labels)) {
            result.num_small_bodies_dropped += dropped;
            poses = motion::estimate_body_poses(result.tracks, result.labels, num_bodies,
                                                config.motion);
        }
        motion_seconds += motion_time.seconds();
        report("motion", 1, 1);
        if (num_bodies < 2) break;
        Stopwatch kinematics_time;
        report("kinematics", 0, 1);
        kin = kinematics::estimate_kinematics(result.tracks, result.labels, poses.T_camera_body,
                                              loop_kinematics);
        // Features the joints do not explain, though the poses did: the poses had leaned
        // toward them. Left out, the poses and joints are estimated again, and the pass is kept
        // only if the new joints explain the features that remain better than the old ones did
        // (a smaller mean of their median distances from the joint's prediction): a
        // well-tracked feature that the old joint merely fitted less well is no reason to lose
        // a small lid's longest track. The check sharpens joints, it does not choose the tree:
        // a pass after which some body hangs from another parent or has another joint type is
        // tried once more keeping that body's features, and undone if the tree still changes
        // (the joint it checked against was not the one the data settle on, such as a
        // revolute fit to a base pushed freely).
        double check_pose_seconds = 0.0;  // poses estimated again by the check: motion time
        kinematics::JointSupportResult support;
        if (config.max_joint_check_passes > 0 && kin.ok)
            support = kinematics::joint_support(result.tracks, result.labels, poses.T_camera_body,
                                                kin, config.joint_check);
        // The features left out, the poses and joints again; false if the tree changed.
        std::vector<int> labels;
        motion::BodyPosesResult next_poses;
        kinematics::KinematicsResult next;
        const auto estimate_without = [&](const std::vector<int>& off) {
            labels = result.labels;
            for (int f : off) labels[static_cast<size_t>(f)] = -1;
            const Stopwatch pose_time;
            next_poses =
                motion::estimate_body_poses(result.tracks, labels, num_bodies, config.motion);
            check_pose_seconds += pose_time.seconds();
            next = kinematics::estimate_kinematics(result.tracks, labels, next_poses.T_camera_body,
                                                   loop_kinematics);
            return next.ok && same_tree(kin.model, next.model);
        };
        for (int pass = 0; pass < config.max_joint_check_passes && kin.ok; ++pass) {
            if (support.off_joint.empty()) break;
            bool same = estimate_without(support.off_joint);
            if (!same && next.ok) {
                // Left out, a small body's few off-joint features can change its own joint
                // (the simulated microwave's turntable became prismatic), which is no reason
                // to keep a door's: the features of the children whose joint changed stay,
                // the others' are left out, once more.
                const std::vector<char> changed =
                    changed_children(kin.model, next.model, num_bodies);
                std::vector<int> off;
                for (int f : support.off_joint) {
                    const int l = result.labels[static_cast<size_t>(f)];
                    if (l >= 0 && l < num_bodies && !changed[static_cast<size_t>(l)])
                        off.push_back(f);
                }
                if (!off.empty() && off.size() < support.off_joint.size()) {
                    support.off_joint = std::move(off);
                    same = estimate_without(support.off_joint);
                }
            }
            if (!same) {
                ++result.num_joint_checks_undone;
                break;
            }
            kinematics::JointSupportResult next_support = kinematics::joint_support(
                result.tracks, labels, next_poses.T_camera_body, next, config.joint_check);
            if (!explains_better(next_support, support, labels)) {
                ++result.num_joint_checks_undone;
                break;
            }
            result.labels = std::move(labels);
            result.num_joint_outliers += static_cast<int>(support.off_joint.size());
            poses = std::move(next_poses);
            kin = std::move(next);
            support = std::move(next_support);
        }
        kinematics_seconds += kinematics_time.seconds() - check_pose_seconds;
        motion_seconds += check_pose_seconds;
        report("kinematics", 1, 1);
        if (!kin.ok || round >= config.max_rigid_merge_rounds) break;
        int merged_bodies = num_bodies;
        const int merges = merge_rigid_pairs(kin, result.tracks, poses, config, num_bodies,
                                             result.labels, merged_bodies);
        if (merges == 0) break;
        result.num_rigid_merges += merges;
        num_bodies = merged_bodies;
    }
    result.warnings = poses.warnings;
    result.timings.push_back({"motion", motion_seconds});
    if (num_bodies < 2) {
        int static_features = 0;
        for (int l : result.labels) static_features += l == 0 ? 1 : 0;
        result.model = static_model(num_frames, static_features,
                                    poses.T_camera_body.empty() ? nullptr
                                                                : &poses.T_camera_body.front());
        result.message = result.num_rigid_merges > 0
                             ? "every moving cluster is rigidly attached to the static body (" +
                                   std::to_string(static_features) + " features)"
                             : "every tracked feature moves with the static body (" +
                                   std::to_string(static_features) + " features)";
        return result;
    }
    result.timings.push_back({"kinematics", kinematics_seconds});
    if (!kin.ok) {
        result.model = static_model(num_frames, result.segmentation.body_sizes.front(),
                                    &poses.T_camera_body.front());
        result.message = "joint estimation failed: " + kin.message;
        return result;
    }
    if (config.kinematics.joint.test_free_motion && config.max_joint_check_passes > 0 &&
        config.joint_check.min_share > 0.0) {
        std::vector<JointType> types_before;
        for (const Joint& j : kin.model.joints) types_before.push_back(j.type);
        result.num_free_motion = kinematics::apply_free_motion(kin, poses.T_camera_body);
        if (result.num_free_motion > 0)
            result.num_rehung = rehang_free_children(result.tracks, result.labels, poses,
                                                     loop_kinematics, types_before, kin);
    }
    // Last, so that neither the joint check nor the free-motion test sees a hinge it retyped.
    result.num_undetermined_hinges =
        kinematics::apply_hinge_spread_limit(kin, poses.T_camera_body, config.kinematics);
    result.model = std::move(kin.model);
    for (const Joint& j : result.model.joints)
        result.articulation_observed = result.articulation_observed || j.type != JointType::Rigid;
    result.message = result.articulation_observed
                         ? result.segmentation.message
                         : "the moving bodies stayed rigidly attached to their parents";
    return result;
}

}  // namespace articulate::pipeline
