#include "articulate/kinematics/joint_fit.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <random>

#include "articulate/core/se3.hpp"
#include "articulate/motion/rigid_fit.hpp"
#include "joint_hypotheses.hpp"
#include "revolute_refinement.hpp"
#include "trajectory_choice.hpp"

namespace articulate::kinematics {

namespace {

using detail::count_valid;
using detail::Data;
using detail::Density;
using detail::Hypothesis;
using detail::Traj;
constexpr size_t idx(JointType t) { return static_cast<size_t>(t); }

/// Keyframes of the chosen trajectories (and the data every hypothesis reads).
Data keyframe_data(std::vector<const Traj*> trajs, const Eigen::Vector3d& centroid, int frames,
                   const JointFitConfig& config);

/// Up to max_trajectories of the best-observed trajectories, evenly spread over the input order
/// (features are usually ordered spatially by the tracker), so the choice is deterministic.
Data select_trajectories(const std::vector<Traj>& in, const JointFitConfig& config) {
    const int frames = in.empty() ? 0 : static_cast<int>(in.front().size());
    std::vector<int> counts;
    std::vector<Eigen::Vector3d> first(in.size(), Eigen::Vector3d::Constant(std::nan("")));
    for (size_t i = 0; i < in.size(); ++i) {
        counts.push_back(static_cast<int>(in[i].size()) == frames ? count_valid(in[i]) : 0);
        for (const auto& p : in[i])
            if (p.allFinite()) {
                first[i] = p;
                break;
            }
    }
    const detail::TrajectoryChoice choice = detail::choose_trajectories(counts, first, config);
    std::vector<const Traj*> trajs;
    for (size_t i : choice.indices) trajs.push_back(&in[i]);
    return keyframe_data(std::move(trajs), choice.centroid, frames, config);
}

/// The trajectories of the revolute refinement (JointFitConfig::max_hinge_trajectories),
/// chosen as the fit's; the fit's own when it took every usable one already.
Data hinge_data(const std::vector<Traj>& in, const Data& fitted, const JointFitConfig& config) {
    if (!detail::hinge_takes_others(fitted.trajs.size(), config)) return fitted;
    JointFitConfig c = config;
    c.max_trajectories = config.max_hinge_trajectories;
    return select_trajectories(in, c);
}

Data keyframe_data(std::vector<const Traj*> trajs, const Eigen::Vector3d& centroid, int frames,
                   const JointFitConfig& config) {
    Data d;
    d.frames = frames;
    d.centroid = centroid;
    d.trajs = std::move(trajs);
    // Keyframes: a frame joins when the trajectories moved by more than keyframe_motion since
    // the last keyframe (median over trajectories). A handle at rest repeats one measurement;
    // counting it once per frame would let a dwell outvote the motion.
    const size_t n = d.trajs.size(), frames_n = static_cast<size_t>(d.frames);
    // Which observations are finite, trajectory by trajectory (every pass below asks): x - x is
    // 0 for finite x and NaN otherwise, so the sum is 0 exactly when allFinite() holds.
    std::vector<unsigned char> finite(n * frames_n);
    for (size_t i = 0; i < n; ++i)
        for (size_t f = 0; f < frames_n; ++f) {
            const Eigen::Vector3d& p = (*d.trajs[i])[f];
            finite[i * frames_n + f] = (p.x() - p.x()) + (p.y() - p.y()) + (p.z() - p.z()) == 0.0;
        }
    std::vector<unsigned char> keep(frames_n, 0), seen(n, 0);  // seen: last[i] is set
    std::vector<Eigen::Vector3d> last(n);
    const double moved_limit = detail::squared_limit(config.keyframe_motion);
    for (size_t f = 0; f < frames_n; ++f) {
        size_t moved = 0, above = 0;  // distances to the last keyframe, and those beyond the limit
        bool fresh = false;           // some trajectory seen for the first time
        for (size_t i = 0; i < n; ++i) {
            if (!finite[i * frames_n + f]) continue;
            if (!seen[i]) {
                fresh = true;
            } else {
                ++moved;
                above += ((*d.trajs[i])[f] - last[i]).squaredNorm() > moved_limit ? 1 : 0;
            }
        }
        if (!fresh && moved == 0) continue;
        // The median (element size / 2 of the sorted distances) exceeds keyframe_motion exactly
        // when at least size - size / 2 of the distances do: a count instead of a selection.
        if (!fresh && above < moved - moved / 2) continue;
        keep[f] = 1;
        for (size_t i = 0; i < n; ++i)
            if (finite[i * frames_n + f]) {
                last[i] = (*d.trajs[i])[f];
                seen[i] = 1;
            }
    }
    int kept = 0;
    for (unsigned char k : keep) kept += k;
    if (kept < config.min_observations) keep.assign(keep.size(), 1);  // no motion: keep all
    d.slot.assign(frames_n, -1);
    for (size_t f = 0; f < frames_n; ++f)
        if (keep[f]) d.slot[f] = d.num_keyframes++;
    d.key.resize(n);
    for (size_t i = 0; i < n; ++i) {
        const Traj& t = *d.trajs[i];
        detail::KeyTrajectory& k = d.key[i];
        k.points.reserve(static_cast<size_t>(d.num_keyframes));
        k.frames.reserve(static_cast<size_t>(d.num_keyframes));
        for (size_t f = 0; f < frames_n; ++f)
            if (keep[f] && finite[i * frames_n + f]) {
                k.points.push_back(t[f]);
                k.frames.push_back(static_cast<int>(f));
            }
        d.num_obs += static_cast<int>(k.points.size());
    }
    return d;
}

/// Joint values per frame relative to the first frame: from the poses when given (NaN before
/// the child's first pose and after its last when more than max_trailing_hold frames follow:
/// unknown, not the value there; linear over the gaps between, held after the last pose),
/// else the median over trajectories of each one's angle (displacement) change, chained over
/// gaps.
std::vector<double> joint_values(JointType type, const Eigen::Vector3d& a, const Eigen::Vector3d& p,
                                 const Data& d, const RigidTrajectory* poses,
                                 int max_trailing_hold) {
    std::vector<double> values(static_cast<size_t>(d.frames), 0.0);
    if (type != JointType::Revolute && type != JointType::Prismatic) return values;
    const bool revolute = type == JointType::Revolute;
    if (poses && poses->num_frames() == d.frames) {
        int ref = -1, end = -1;
        for (int t = 0; t < d.frames; ++t)
            if (poses->valid[static_cast<size_t>(t)]) {
                if (ref < 0) ref = t;
                end = t;
            }
        if (d.frames - 1 - end <= max_trailing_hold) end = d.frames - 1;
        if (ref >= 0) {
            const Pose T_ref_inv = poses->T_camera_body[static_cast<size_t>(ref)].inverse();
            for (int t = 0; t < d.frames; ++t) values[static_cast<size_t>(t)] = std::nan("");
            // The values at the frames with a pose; t1: the latest such frame, t0: the latest
            // at least kRateBaseline frames before it (else the first), for the rate: from two
            // consecutive poses one bad pose would set it (as the body poses' continuity gate
            // takes its velocity over 5 frames).
            constexpr int kRateBaseline = 5;
            std::vector<int> posed;  // increasing
            size_t k0 = 0;           // posed[k0]: t0 once there are two poses
            int t0 = -1, t1 = -1;
            for (int t = ref; t <= end; ++t) {
                if (!poses->valid[static_cast<size_t>(t)]) continue;
                const Pose M = poses->T_camera_body[static_cast<size_t>(t)] * T_ref_inv;
                double value = 0.0;
                if (revolute) {
                    // The rotation's angle lies in [-pi, pi]: a wheel turns further. The turn
                    // closest to the value the poses' recent rate predicts continues it: after
                    // a gap of 20 frames a wheel at 0.17 rad per frame has turned past pi, and
                    // the turn closest to the last value was one turn short.
                    const double angle = so3_log(M.linear()).dot(a);
                    double predicted = 0.0;
                    if (t1 >= 0) predicted = values[static_cast<size_t>(t1)];
                    if (t0 >= 0)
                        predicted +=
                            (values[static_cast<size_t>(t1)] - values[static_cast<size_t>(t0)]) /
                            (t1 - t0) * (t - t1);
                    value = angle + 2.0 * std::numbers::pi *
                                        std::round((predicted - angle) / (2.0 * std::numbers::pi));
                } else {
                    // Displacement of the child's centroid: the frame origin may be metres
                    // away, where rotation noise would masquerade as translation.
                    value = (M * d.centroid - d.centroid).dot(a);
                }
                // Across a gap between poses (failed fits, the child hidden for a while) the
                // value runs linearly from one pose's to the next: it was somewhere between, and
                // a hand or a rolling wheel moves on; the last value held was 3.6 rad behind a
                // wheel after 20 frames.
                for (int g = t1 + 1; t1 >= 0 && g < t; ++g)
                    values[static_cast<size_t>(g)] =
                        values[static_cast<size_t>(t1)] +
                        (value - values[static_cast<size_t>(t1)]) * (g - t1) / (t - t1);
                values[static_cast<size_t>(t)] = value;
                posed.push_back(t);
                t1 = t;
                // t1 only grows, so the latest pose kRateBaseline frames back only moves on.
                while (k0 + 2 < posed.size() && t1 - posed[k0 + 1] >= kRateBaseline) ++k0;
                t0 = posed.size() > 1 ? posed[k0] : -1;
            }
            // After the last pose, up to max_trailing_hold frames hold its value (a fit that
            // failed in the last frames); beyond that (end < t1 never), unknown.
            for (int t = t1 + 1; t <= end; ++t)
                values[static_cast<size_t>(t)] = values[static_cast<size_t>(t1)];
            return values;
        }
    }
    const Eigen::Vector3d u = a.unitOrthogonal(), v = a.cross(u);
    auto raw = [&](const Eigen::Vector3d& x) {
        const Eigen::Vector3d q = x - p;
        return revolute ? std::atan2(v.dot(q), u.dot(q)) : a.dot(q);
    };
    // Per frame candidates from every trajectory, each offset to agree with the running estimate.
    std::vector<std::vector<double>> cand(static_cast<size_t>(d.frames));
    std::vector<double> known(static_cast<size_t>(d.frames), std::nan(""));
    for (const Traj* tp : d.trajs) {
        const Traj& t = *tp;
        double prev = std::nan(""), unwrapped = 0.0, offset = std::nan("");
        for (int f = 0; f < d.frames; ++f) {
            if (!t[static_cast<size_t>(f)].allFinite()) continue;
            const double r = raw(t[static_cast<size_t>(f)]);
            if (std::isnan(prev)) {
                unwrapped = r;
            } else {
                double step = r - prev;
                if (revolute) step = std::remainder(step, 2.0 * std::numbers::pi);
                unwrapped += step;
            }
            prev = r;
            if (std::isnan(offset)) {
                double base = 0.0;
                for (int g = f; g >= 0; --g)
                    if (!std::isnan(known[static_cast<size_t>(g)])) {
                        base = known[static_cast<size_t>(g)];
                        break;
                    }
                offset = base - unwrapped;
            }
            cand[static_cast<size_t>(f)].push_back(unwrapped + offset);
            if (std::isnan(known[static_cast<size_t>(f)]))
                known[static_cast<size_t>(f)] = unwrapped + offset;
        }
    }
    double last = 0.0;
    for (int f = 0; f < d.frames; ++f) {
        auto& c = cand[static_cast<size_t>(f)];
        if (!c.empty()) {
            std::nth_element(c.begin(), c.begin() + static_cast<long>(c.size() / 2), c.end());
            last = c[c.size() / 2];
        }
        values[static_cast<size_t>(f)] = last;
    }
    const double v0 = values.front();
    for (double& x : values) x -= v0;
    return values;
}

/// The child's motion when only its features are given: they belong to one rigid body, so a
/// RANSAC rigid fit (motion stage, Katz 2013 Sec. IV-C) from the first frame with enough of them
/// to every other frame gives T_parent_child up to a constant, which is all the axis and the
/// joint values need. The shared rotation per frame constrains short arcs far better than
/// independent circles.
std::optional<RigidTrajectory> motion_of_features(const Data& d, const JointFitConfig& config) {
    if (d.trajs.size() < 3) return std::nullopt;
    int ref = -1;
    for (int f = 0; f < d.frames && ref < 0; ++f) {
        int n = 0;
        for (const Traj* t : d.trajs) n += (*t)[static_cast<size_t>(f)].allFinite() ? 1 : 0;
        if (n >= 3) ref = f;
    }
    if (ref < 0) return std::nullopt;
    motion::RigidFitConfig rc;  // the motion stage's defaults: thresholds set by Kinect noise
    rc.seed = config.seed;
    // The trajectories are in the parent's frame, where a point's z is not its depth, and so not
    // a measure of its depth step (RigidFitConfig::depth_step_at_1m): the plain refit.
    rc.refit_residual_factor = 0.0;
    // Model points: first the features at the reference frame, then (second round) their mean
    // over all frames mapped back by the first round's poses, so that the reference frame's
    // noise is not shared by every pose.
    std::vector<Eigen::Vector3d> model;
    for (const Traj* t : d.trajs) model.push_back((*t)[static_cast<size_t>(ref)]);
    RigidTrajectory out;
    std::vector<Eigen::Vector3d> src, dst;
    for (int round = 0; round < 2; ++round) {
        out = RigidTrajectory{};
        for (int f = 0; f < d.frames; ++f) {
            src.clear();
            dst.clear();
            for (size_t i = 0; i < d.trajs.size(); ++i) {
                const auto& b = (*d.trajs[i])[static_cast<size_t>(f)];
                if (model[i].allFinite() && b.allFinite()) {
                    src.push_back(model[i]);
                    dst.push_back(b);
                }
            }
            const motion::RigidFitResult r =
                src.size() >= 3 ? motion::fit_rigid(src, dst, rc) : motion::RigidFitResult{};
            out.push_back(r.ok ? r.T_dst_src : Pose::Identity(), r.ok);
        }
        if (round == 1) break;
        for (size_t i = 0; i < d.trajs.size(); ++i) {
            Eigen::Vector3d sum = Eigen::Vector3d::Zero();
            int n = 0;
            for (int f = 0; f < d.frames; ++f) {
                const auto& b = (*d.trajs[i])[static_cast<size_t>(f)];
                if (!b.allFinite() || !out.valid[static_cast<size_t>(f)]) continue;
                sum += out.T_camera_body[static_cast<size_t>(f)].inverse() * b;
                ++n;
            }
            if (n > 0) model[i] = sum / n;
        }
    }
    return out;
}

/// The model selection on the chosen trajectories; d is empty for invalid configs.
/// The chosen type's axis line into the result: origin (revolute: the axis point nearest the
/// child's centroid), radius, joint values (the axis sign makes the largest excursion positive)
/// and travel.
void set_geometry(JointFitResult& result, const Eigen::Vector3d& axis, const Eigen::Vector3d& point,
                  const Data& d, const RigidTrajectory* poses, const JointFitConfig& config) {
    result.axis = axis;
    result.origin = d.centroid;
    if (result.type == JointType::Revolute) {
        result.origin = point + result.axis.dot(d.centroid - point) * result.axis;
        result.radius = (d.centroid - result.origin).norm();
    }
    result.values =
        joint_values(result.type, result.axis, point, d, poses, config.max_trailing_hold);
    const auto range = finite_range(result.values);
    if (range && std::abs(range->first) > std::abs(range->second)) {  // largest excursion positive
        result.axis = -result.axis;
        for (double& x : result.values) x = -x;
    }
    if (range) {
        const double extent = range->second - range->first;
        result.travel = result.type == JointType::Revolute    ? extent * result.radius
                        : result.type == JointType::Prismatic ? extent
                                                              : 0.0;
    }
}

/// Whether the child's rotation from its first valid pose exceeds `angle` in more than
/// 1 - min_fitness of its later valid frames (JointFitConfig::max_prismatic_rotation); false
/// without poses. Counted against the share rather than taken at the largest angle, so that
/// a few bad poses of a drawer do not take its prismatic hypothesis away.
bool turns_beyond(const RigidTrajectory* poses, double angle, double min_fitness) {
    if (!poses || !std::isfinite(angle)) return false;
    int ref = -1, frames = 0, beyond = 0;
    Eigen::Matrix3d R_ref_inv;
    for (int t = 0; t < poses->num_frames(); ++t) {
        if (!poses->valid[static_cast<size_t>(t)]) continue;
        const Eigen::Matrix3d R = poses->T_camera_body[static_cast<size_t>(t)].linear();
        if (ref < 0) {
            ref = t;
            R_ref_inv = R.transpose();
            continue;
        }
        ++frames;
        beyond += rotation_angle(R * R_ref_inv) > angle ? 1 : 0;
    }
    return frames > 0 && static_cast<double>(beyond) > (1.0 - min_fitness) * frames;
}

JointFitResult fit(const Data& d, const RigidTrajectory* poses, const JointFitConfig& config) {
    JointFitResult result;
    if (std::string why; !config.is_valid(&why)) {
        result.message = "invalid config: " + why;
        return result;
    }
    if (d.trajs.empty()) {
        result.message = "no trajectory with at least " + std::to_string(config.min_observations) +
                         " valid frames";
        return result;
    }
    std::optional<RigidTrajectory> derived;
    if (!poses) {
        derived = motion_of_features(d, config);
        if (derived) poses = &*derived;
    }
    const Density dens(config);
    std::array<Hypothesis, 4> hyp;
    hyp[idx(JointType::Rigid)] = detail::rigid_hypothesis(d, config, dens);
    if (!turns_beyond(poses, config.max_prismatic_rotation, config.min_fitness))
        hyp[idx(JointType::Prismatic)] = detail::prismatic_hypothesis(d, config, dens);
    hyp[idx(JointType::Revolute)] = detail::revolute_hypothesis(d, config, dens, poses);
    Hypothesis& free = hyp[idx(JointType::Disconnected)];
    free.log_lik = d.num_obs * dens.log_workspace;  // every observation anywhere in the workspace
    free.fitness = 1.0;

    // BIC (Sturm 2011, Sec. 4.3) and the posterior over the types, with Katz's fitness gate.
    const double log_n = std::log(static_cast<double>(d.num_obs));
    double best_bic = std::numeric_limits<double>::infinity();
    for (JointType t : kJointTypes) {
        const Hypothesis& hh = hyp[idx(t)];
        const bool eligible = t == JointType::Disconnected || hh.fitness >= config.min_fitness;
        result.fitness[idx(t)] = hh.fitness;
        result.bic[idx(t)] = std::isfinite(hh.log_lik) ? -2.0 * hh.log_lik + hh.num_params * log_n
                                                       : std::numeric_limits<double>::infinity();
        if (eligible) best_bic = std::min(best_bic, result.bic[idx(t)]);
    }
    double total = 0.0;
    for (JointType t : kJointTypes) {
        const bool eligible =
            t == JointType::Disconnected || hyp[idx(t)].fitness >= config.min_fitness;
        const double w = eligible && std::isfinite(result.bic[idx(t)])
                             ? std::exp(-0.5 * (result.bic[idx(t)] - best_bic))
                             : 0.0;
        result.probabilities[t] = w;
        total += w;
    }
    result.type = JointType::Disconnected;
    for (JointType t : kJointTypes) {
        result.probabilities[t] /= total;
        if (result.probabilities[t] > result.probabilities[result.type]) result.type = t;
    }
    result.confidence = result.probabilities[result.type];

    // Geometry and configuration tracking for the chosen type.
    const Hypothesis& chosen = hyp[idx(result.type)];
    set_geometry(result, chosen.axis, chosen.point, d, poses, config);
    result.num_trajectories = static_cast<int>(d.trajs.size());
    result.num_observations = d.num_obs;
    result.ok = true;
    result.message = "ok";
    return result;
}

/// The free-motion test's loss scale in measured noise sigmas: the refinement's 3 sigma.
constexpr double kFreeMotionLossScale = 3.0;

/// JointFitResult::axis_std and origin_std, clustered two ways, by trajectory and by frame
/// (Cameron, Gelbach, Miller 2011, "Robust inference with multiway clustering", Sec. 2), from
/// three bootstraps of JointFitConfig::hinge_resamples each, every resample refining the hinge
/// from the refined one (`hinge`, refined on `key` from `angles`):
/// - by trajectory (Efron 1979): as many trajectories as there are, drawn with replacement; it
///   sees errors a feature carries through its frames (one that slid along an edge, or stuck
///   to a shadow), and a hinge that rests on a few features;
/// - by frame, the wild bootstrap (Wu 1986): every observation kept, its residual about the
///   refined model turned around, y* = fitted + s (y - fitted), with one random sign s per
///   frame; it sees the errors all features share in a frame (the parent's pose error of the
///   frame moves every child feature with it, in the parent's frame);
/// - by observation, the same with a sign per observation: the independent noise, which the
///   other two both count.
/// The spread's square is V_trajectory + V_frame - V_observation (CGM's two-way estimator), but
/// at least the larger of the first two. The frames' residuals are resampled rather than the
/// frames: left out, a turn's first or last frames shorten the arc, and such a bootstrap spread
/// the axis 2.1-2.7 times as far as the errors went under independent noise. By hand: the
/// resampling is a few lines, and no library listed for the project offers a bootstrap over a
/// Ceres problem.
void hinge_spread(const std::vector<detail::KeyTrajectory>& key, const std::vector<double>& angles,
                  const detail::RevoluteRefinement& hinge, const JointFitConfig& config,
                  JointFitResult& result) {
    size_t points = 0;
    for (const detail::KeyTrajectory& t : key) points += t.points.size();
    if (hinge.fitted.size() != points) return;
    std::mt19937_64 rng(config.seed * 0x9e3779b97f4a7c15ull + 7);
    std::uniform_int_distribution<size_t> pick(0, key.size() - 1);
    std::bernoulli_distribution flip(0.5);
    std::vector<detail::KeyTrajectory> sample = key;
    std::vector<double> sign_of_frame(angles.size(), 1.0);
    enum Cluster { kTrajectory, kFrame, kObservation };
    double variance[3][2] = {};  // [cluster][angle, offset]
    for (const Cluster cluster : {kTrajectory, kFrame, kObservation}) {
        double angle2 = 0.0, offset2 = 0.0;
        int n = 0;
        for (int b = 0; b < config.hinge_resamples; ++b) {
            if (cluster == kTrajectory) {
                for (auto& s : sample) s = key[pick(rng)];
            } else {
                if (cluster == kFrame)
                    for (double& s : sign_of_frame) s = flip(rng) ? -1.0 : 1.0;
                const Eigen::Vector3d* fitted = hinge.fitted.data();
                for (size_t i = 0; i < key.size(); ++i)
                    for (size_t j = 0; j < key[i].points.size(); ++j) {
                        const Eigen::Vector3d& model = *fitted++;
                        if (!model.allFinite()) continue;  // took no part, and takes none now
                        const double s = cluster == kFrame
                                             ? sign_of_frame[static_cast<size_t>(key[i].frames[j])]
                                             : (flip(rng) ? -1.0 : 1.0);
                        sample[i].points[j] = model + s * (key[i].points[j] - model);
                    }
            }
            const detail::RevoluteRefinement r = detail::refine_revolute(
                sample, angles, hinge.axis, config.noise_sigma,
                config.inlier_threshold / config.noise_sigma, config.max_hinge_observations, false);
            if (!r.ok) continue;
            const double c = std::min(1.0, std::abs(r.axis.direction.dot(result.axis)));
            angle2 += std::pow(std::acos(c), 2);
            // The distance from the joint's origin to the resample's line.
            const Eigen::Vector3d u = r.axis.direction.normalized();
            const Eigen::Vector3d v = result.origin - r.axis.point;
            offset2 += (v - v.dot(u) * u).squaredNorm();
            ++n;
        }
        // Fewer than half the resamples refined: no spread to report.
        if (2 * n < config.hinge_resamples) return;
        variance[cluster][0] = angle2 / n;
        variance[cluster][1] = offset2 / n;
        if (cluster == kTrajectory) sample = key;  // the wild resamples change it in place
    }
    double two_way[2];
    for (int k = 0; k < 2; ++k)
        two_way[k] =
            std::max({variance[kTrajectory][k] + variance[kFrame][k] - variance[kObservation][k],
                      variance[kTrajectory][k], variance[kFrame][k]});
    result.axis_std = std::sqrt(two_way[0]);
    result.origin_std = std::sqrt(two_way[1]);
}

/// refine: a trajectory is off the hinge only beyond this many times the median trajectory's
/// median residual (and JointFitConfig::max_hinge_trajectory_residual).
constexpr double kTypicalResidualFactor = 3.0;

/// A revolute joint's axis from every trajectory under the hinge constraint
/// (detail::refine_revolute), started from the fitted axis and joint values: the poses' screw
/// axis carries their errors (features that slid along a door's edge tilt every frame's fit
/// the same way), which the refinement discounts. The type and its evidence stay as fitted,
/// but for the free-motion test at the end (a child of the static body only).
void refine(const Data& d, const RigidTrajectory* poses, const JointFitConfig& config,
            JointFitResult& result, bool static_parent = true) {
    if (!result.ok || result.type != JointType::Revolute || !config.refine || d.key.size() < 3 ||
        result.values.empty())
        return;
    // It refines angles, it does not find them: without a turn in the values (no poses in the
    // frames the child moved) the circles' axis stays.
    const auto range = finite_range(result.values);
    if (!range || range->second - range->first < config.min_rotation_for_poses) return;
    // The angles to start from in every frame: before the child's first pose the angle there,
    // after its last the angle there (its features seen then still hold on the hinge).
    std::vector<double> angles = result.values;
    const auto finite = [](double x) { return std::isfinite(x); };
    const auto first = std::find_if(angles.begin(), angles.end(), finite);
    std::fill(angles.begin(), first, *first);
    const auto last = std::find_if(angles.rbegin(), angles.rend(), finite);
    std::fill(angles.rbegin(), last, *last);
    const double loss_scale = config.inlier_threshold / config.noise_sigma;
    const detail::RevoluteRefinement all =
        detail::refine_revolute(d.key, angles, {result.axis, result.origin}, config.noise_sigma,
                                loss_scale, config.max_hinge_observations, static_parent);
    if (!all.ok) return;
    // Trajectories off the refined hinge are left out and the hinge refined again from it; when
    // they are more than half, the hinge is more likely wrong than they. Where the hinge lies
    // comes from the trajectories on it; whether the child moves on a hinge at all (the
    // free-motion test below) from all of them: left out, the evidence against the hinge would
    // go with them (a laptop lid pushed over the table, its features on the hinge kept, came
    // out hinged to the table).
    const detail::RevoluteRefinement* hinge = &all;
    const std::vector<detail::KeyTrajectory>* key = &d.key;
    detail::RevoluteRefinement again;
    std::vector<detail::KeyTrajectory> on_hinge;
    if (config.max_hinge_trajectory_residual > 0.0) {
        // Farther away the depth noise alone takes good trajectories past 1 cm (a PartNet box
        // at 3.7 m: medians of 4-10 mm): the limit is at least kTypicalResidualFactor times the
        // typical trajectory's.
        std::vector<double> medians;
        for (double m : all.median_residual)
            if (std::isfinite(m)) medians.push_back(m);
        double limit = config.max_hinge_trajectory_residual;
        if (!medians.empty()) {
            std::nth_element(medians.begin(),
                             medians.begin() + static_cast<long>(medians.size() / 2),
                             medians.end());
            limit = std::max(limit, kTypicalResidualFactor * medians[medians.size() / 2]);
        }
        size_t kept = 0;
        for (size_t i = 0; i < d.key.size(); ++i) kept += all.median_residual[i] > limit ? 0 : 1;
        // The kept trajectories are copied only when some are left out.
        if (kept < d.key.size() && kept >= 3 && 2 * kept >= d.key.size()) {
            on_hinge.reserve(kept);
            for (size_t i = 0; i < d.key.size(); ++i)
                if (!(all.median_residual[i] > limit)) on_hinge.push_back(d.key[i]);
            again = detail::refine_revolute(on_hinge, angles, all.axis, config.noise_sigma,
                                            loss_scale, config.max_hinge_observations, false);
            if (again.ok) {
                result.num_trajectories_off_hinge =
                    static_cast<int>(d.key.size() - on_hinge.size());
                hinge = &again;
                key = &on_hinge;
            }
        }
    }
    result.num_hinge_trajectories = static_cast<int>(key->size());
    set_geometry(result, hinge->axis.direction, hinge->axis.point, d, poses, config);
    result.axis_refined = true;
    result.num_off_hinge = hinge->num_discounted;
    if (config.hinge_resamples > 0) hinge_spread(*key, angles, *hinge, config, result);

    // The hinge against free motion (Katz 2013's "else disconnected" as a model of its own),
    // for a child of the static body: a body pushed and turned on the table draws smooth arcs
    // that the circle models fit within the configured noise, and the uniform-workspace model
    // of "disconnected" never wins against them (docs/kinematics.md). Against a moving parent
    // the parent's pose errors move the child in the parent's frame, and the drift takes them
    // up: with the test on every parent, one of five simulated laptop lids went free on its
    // base.
    if (!static_parent) return;
    const double delta_bic =
        detail::free_motion_bic_difference(all, config.free_motion_min_sigma, kFreeMotionLossScale);
    if (!std::isfinite(delta_bic)) return;
    result.free_motion_probability = 1.0 / (1.0 + std::exp(std::min(0.5 * delta_bic, 700.0)));
    if (config.test_free_motion) apply_free_motion(result);
}

}  // namespace

bool apply_free_motion(JointFitResult& result) {
    const double p = result.free_motion_probability;
    if (!result.ok || !std::isfinite(p)) return false;
    for (JointType t : kJointTypes) result.probabilities[t] *= 1.0 - p;
    result.probabilities[JointType::Disconnected] += p;
    if (result.type == JointType::Disconnected ||
        result.probabilities[JointType::Disconnected] <= result.probabilities[result.type]) {
        result.confidence = result.probabilities[result.type];
        return false;
    }
    retype_disconnected(result);
    return true;
}

void retype_disconnected(JointFitResult& result) {
    result.type = JointType::Disconnected;
    result.confidence = result.probabilities[JointType::Disconnected];
    result.axis_refined = false;
    result.num_off_hinge = 0;
    result.num_hinge_trajectories = result.num_trajectories_off_hinge = 0;
    result.axis_std = result.origin_std = std::numeric_limits<double>::quiet_NaN();
    result.radius = 0.0;
    result.travel = 0.0;
    result.values.assign(result.values.size(), 0.0);
}

bool JointFitConfig::is_valid(std::string* why) const {
    auto fail = [why](const char* m) {
        if (why) *why = m;
        return false;
    };
    if (!(noise_sigma > 0.0)) return fail("noise_sigma must be positive [m]");
    if (!(inlier_threshold > 0.0)) return fail("inlier_threshold must be positive [m]");
    if (!(min_fitness >= 0.0 && min_fitness <= 1.0)) return fail("min_fitness must lie in [0, 1]");
    if (!(outlier_probability > 0.0 && outlier_probability < 1.0))
        return fail("outlier_probability must lie in (0, 1)");
    if (!(workspace_extent > 0.0)) return fail("workspace_extent must be positive [m]");
    if (!(max_radius > 0.0)) return fail("max_radius must be positive [m]");
    if (!(keyframe_motion >= 0.0)) return fail("keyframe_motion must be >= 0 [m]");
    if (max_trailing_hold < 0) return fail("max_trailing_hold must be >= 0 [frames]");
    if (hinge_resamples < 0) return fail("hinge_resamples must be >= 0");
    if (!(free_motion_min_sigma > 0.0)) return fail("free_motion_min_sigma must be positive [m]");
    if (ransac_iterations < 1) return fail("ransac_iterations must be at least 1");
    if (max_trajectories < 1) return fail("max_trajectories must be at least 1");
    if (min_observations < 3) return fail("min_observations must be at least 3");
    if (!(min_rotation_for_poses >= 0.0)) return fail("min_rotation_for_poses must be >= 0 [rad]");
    if (!(max_prismatic_rotation >= 0.0))
        return fail("max_prismatic_rotation must be >= 0 [rad] (infinity: always tested)");
    if (max_hinge_observations < 12) return fail("max_hinge_observations must be at least 12");
    if (max_hinge_trajectories < 3) return fail("max_hinge_trajectories must be at least 3");
    if (!(max_hinge_trajectory_residual >= 0.0))
        return fail("max_hinge_trajectory_residual must be >= 0 [m] (0: off)");
    return true;
}

namespace detail {

TrajectoryChoice choose_trajectories(const std::vector<int>& valid_frames,
                                     const std::vector<Eigen::Vector3d>& first_valid,
                                     const JointFitConfig& config) {
    TrajectoryChoice choice;
    // The trajectories seen in at least half as many frames as the third best-observed one take
    // part: the longest would let one or two odd features decide (one on the hinge line,
    // tracked while the book's cover turns away and loses all its others, left the cover's hinge
    // two trajectories of 20). Three is what the child's motion needs (motion_of_features).
    constexpr size_t kReferenceRank = 3;
    std::vector<int> usable;
    for (int c : valid_frames)
        if (c >= config.min_observations) usable.push_back(c);
    const size_t rank = std::min(kReferenceRank, usable.size());
    int best = 0;
    if (rank > 0) {
        std::nth_element(usable.begin(), usable.begin() + static_cast<long>(rank - 1), usable.end(),
                         std::greater<int>());
        best = usable[rank - 1];
    }
    std::vector<size_t> candidates;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n_sum = 0;
    for (size_t i = 0; i < valid_frames.size(); ++i) {
        if (valid_frames[i] < config.min_observations) continue;
        sum += first_valid[i];
        ++n_sum;
        if (2 * valid_frames[i] >= best) candidates.push_back(i);
    }
    if (n_sum > 0) choice.centroid = sum / n_sum;
    const size_t m = std::min(candidates.size(), static_cast<size_t>(config.max_trajectories));
    for (size_t k = 0; k < m; ++k) choice.indices.push_back(candidates[k * candidates.size() / m]);
    return choice;
}

JointFitResult fit_joint_chosen(const std::vector<Traj>& chosen, const TrajectoryChoice& choice,
                                int frames, const RigidTrajectory& T_parent_child,
                                const JointFitConfig& config, Data* keep) {
    std::vector<const Traj*> trajs;
    for (const Traj& t : chosen) trajs.push_back(&t);
    Data d = config.is_valid() ? keyframe_data(std::move(trajs), choice.centroid, frames, config)
                               : Data{};
    JointFitResult result = fit(d, &T_parent_child, config);
    if (keep) *keep = std::move(d);
    return result;
}

bool hinge_takes_others(size_t fitted, const JointFitConfig& config) {
    // A fit that chose fewer than it could took every usable trajectory: more would add none.
    return config.max_hinge_trajectories != config.max_trajectories &&
           !(config.max_hinge_trajectories > config.max_trajectories &&
             fitted < static_cast<size_t>(config.max_trajectories));
}

Data chosen_data(const std::vector<Traj>& chosen, const TrajectoryChoice& choice, int frames,
                 const JointFitConfig& config) {
    std::vector<const Traj*> trajs;
    for (const Traj& t : chosen) trajs.push_back(&t);
    return config.is_valid() ? keyframe_data(std::move(trajs), choice.centroid, frames, config)
                             : Data{};
}

void refine_joint_chosen(const Data& data, const RigidTrajectory& T_parent_child,
                         const JointFitConfig& config, JointFitResult& result, bool static_parent) {
    if (!config.is_valid()) return;
    refine(data, &T_parent_child, config, result, static_parent);
}

}  // namespace detail

JointFitResult fit_joint(const std::vector<Traj>& child_trajectories_in_parent,
                         const JointFitConfig& config) {
    const Data d =
        config.is_valid() ? select_trajectories(child_trajectories_in_parent, config) : Data{};
    // The child's motion from its features (what fit derives when given no poses), kept for
    // the refinement.
    const std::optional<RigidTrajectory> poses = motion_of_features(d, config);
    JointFitResult result = fit(d, poses ? &*poses : nullptr, config);
    if (result.type == JointType::Revolute)
        refine(hinge_data(child_trajectories_in_parent, d, config), poses ? &*poses : nullptr,
               config, result);
    return result;
}

JointFitResult fit_joint(const std::vector<Traj>& child_trajectories_in_parent,
                         const RigidTrajectory& T_parent_child, const JointFitConfig& config) {
    const Data d =
        config.is_valid() ? select_trajectories(child_trajectories_in_parent, config) : Data{};
    JointFitResult result = fit(d, &T_parent_child, config);
    if (result.type == JointType::Revolute)
        refine(hinge_data(child_trajectories_in_parent, d, config), &T_parent_child, config,
               result);
    return result;
}

}  // namespace articulate::kinematics
