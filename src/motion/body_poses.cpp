#include "articulate/motion/body_poses.hpp"

#include <algorithm>
#include <array>
#include <optional>

#include "articulate/core/se3.hpp"

namespace articulate::motion {

namespace {

Eigen::Vector3d point_of(const FeatureTracks& tracks, int f, int t) {
    return tracks.at(f, t).point.cast<double>();
}

/// First frame where at least min_points of the body's features have a 3-D point.
/// The first frame with at least `wanted` features with a 3-D point; failing that, the first
/// frame with the most of them if that is at least min_points; -1 if none.
int reference_frame(const FeatureTracks& tracks, const std::vector<int>& features, int wanted,
                    int min_points) {
    int best = -1, best_n = 0;
    for (int t = 0; t < tracks.num_frames(); ++t) {
        int n = 0;
        for (int f : features) n += tracks.at(f, t).has_point ? 1 : 0;
        if (n >= wanted) return t;
        if (n > best_n) {
            best = t;
            best_n = n;
        }
    }
    return best_n >= min_points ? best : -1;
}

/// Poses of the frames after `first` (step 1; all frames when first < 0) or before it (step
/// -1) by RANSAC rigid fits of the model points onto the observed points; with `grow`, features
/// without a model point get one from the first frame (in that order) whose pose is known.
void fit_frames(const FeatureTracks& tracks, const std::vector<int>& features,
                const BodyPosesConfig& config, int first, int step, bool grow,
                std::vector<std::optional<Eigen::Vector3d>>& model, RigidTrajectory& traj) {
    RigidFitConfig fit = config.fit;
    std::vector<Eigen::Vector3d> src, dst, near_src, near_dst;
    // The valid frames so far, for the constant-velocity prediction of the continuity gate.
    std::vector<int> valid_frames;
    if (first >= 0 && traj.valid[static_cast<size_t>(first)]) valid_frames.push_back(first);
    // The features still without a model point: only they are looked at to grow the model
    // (most have one after the first frames, and each look is a cache miss in the tracks).
    std::vector<size_t> pending;
    if (grow)
        for (size_t k = 0; k < features.size(); ++k)
            if (!model[k]) pending.push_back(k);
    const size_t m = features.size();
    for (int t = first + step; t >= 0 && t < tracks.num_frames(); t += step) {
        // Every pair written, and the count advanced where both exist: without the branch,
        // which missing points made unpredictable (this gather was a fifth of the body poses'
        // time at n = 300, k = 150).
        src.resize(m);
        dst.resize(m);
        size_t count = 0;
        for (size_t k = 0; k < m; ++k) {
            const TrackObservation& o = tracks.at(features[k], t);
            src[count] = model[k].value_or(Eigen::Vector3d::Zero());
            dst[count] = o.point.cast<double>();
            count += model[k].has_value() & o.has_point;
        }
        src.resize(count);
        dst.resize(count);
        if (static_cast<int>(src.size()) < config.min_points) continue;
        fit.seed = config.fit.seed + static_cast<uint64_t>(t);
        RigidFitResult r = fit_rigid(src, dst, fit);
        if (!r.ok) continue;
        // Hand-driven motion changes a pose smoothly at camera rate: a fit far from the
        // constant-velocity prediction is the consensus of features that slid off the body or
        // stopped with the background (a door seen edge-on). Then the fit is redone on the
        // features the prediction explains, and the frame is dropped if that fails too. The
        // velocity over at least kVelocityBaseline frames: from consecutive noisy poses it
        // would carry twice their noise into the prediction, and the error grows with every
        // frame extrapolated (a body seen a few features at a time lost its chain that way).
        // Before that much history the prediction is the last pose, and the gate twice as
        // wide: the last pose as the prediction with the gate's own width stopped every body
        // turning faster than its angle per frame (a wheel rolling at 7 deg per frame lost its
        // chain at its second frame), and no gate at all let a lid seen on a few features jump
        // by 27 deg at its fourth frame and stay there.
        if (config.continuity_angle > 0.0 && !valid_frames.empty()) {
            constexpr int kVelocityBaseline = 5;
            constexpr double kWidthWithoutVelocity = 2.0;
            const int t1 = valid_frames.back();
            int t0 = -1;
            for (auto it = valid_frames.rbegin(); it != valid_frames.rend(); ++it)
                if (std::abs(t1 - *it) >= kVelocityBaseline) {
                    t0 = *it;
                    break;
                }
            const Pose& T1 = traj.T_camera_body[static_cast<size_t>(t1)];
            const Pose predicted =
                t0 >= 0 ? interpolate(traj.T_camera_body[static_cast<size_t>(t0)], T1,
                                      1.0 + static_cast<double>(t - t1) / (t1 - t0))
                        : T1;
            const double gap = std::abs(t - t1), width = t0 >= 0 ? 1.0 : kWidthWithoutVelocity;
            const auto plausible = [&](const Pose& T) {
                return rotation_distance(T, predicted) <=
                           width * (config.continuity_angle +
                                    config.continuity_angle_per_frame * gap) &&
                       translation_distance(T, predicted) <=
                           width * (config.continuity_translation +
                                    config.continuity_translation_per_frame * gap);
            };
            if (!plausible(r.T_dst_src)) {
                near_src.clear();
                near_dst.clear();
                const double reach = config.continuity_translation;
                for (size_t i = 0; i < src.size(); ++i)
                    if ((predicted * src[i] - dst[i]).norm() <= reach) {
                        near_src.push_back(src[i]);
                        near_dst.push_back(dst[i]);
                    }
                if (static_cast<int>(near_src.size()) < std::max(config.min_points, 5)) continue;
                r = fit_rigid(near_src, near_dst, fit);
                if (!r.ok || !plausible(r.T_dst_src)) continue;
            }
        }
        valid_frames.push_back(t);
        traj.T_camera_body[static_cast<size_t>(t)] = r.T_dst_src;
        traj.valid[static_cast<size_t>(t)] = true;
        if (pending.empty()) continue;
        const Pose T_body_camera = r.T_dst_src.inverse();
        std::erase_if(pending, [&](size_t k) {
            if (!tracks.at(features[k], t).has_point) return false;
            model[k] = T_body_camera * point_of(tracks, features[k], t);
            return true;
        });
    }
}

using Poses = std::vector<Pose, Eigen::aligned_allocator<Pose>>;

/// T_body_camera per frame (identity where the body has no pose).
Poses inverse_poses(const RigidTrajectory& traj) {
    Poses T_body_camera(traj.T_camera_body.size());
    for (size_t t = 0; t < T_body_camera.size(); ++t)
        if (traj.valid[t]) T_body_camera[t] = traj.T_camera_body[t].inverse();
    return T_body_camera;
}

/// Each model point as the mean of its observations in the body frame that lie within
/// `threshold` of the current point (a point with none keeps its value).
void refine_model(const FeatureTracks& tracks, const std::vector<int>& features,
                  const RigidTrajectory& traj, double threshold,
                  std::vector<std::optional<Eigen::Vector3d>>& model) {
    const Poses T_body_camera = inverse_poses(traj);
    for (size_t k = 0; k < features.size(); ++k) {
        if (!model[k]) continue;
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        int n = 0;
        for (int t = 0; t < tracks.num_frames(); ++t) {
            if (!traj.valid[static_cast<size_t>(t)] || !tracks.at(features[k], t).has_point)
                continue;
            const Eigen::Vector3d x =
                T_body_camera[static_cast<size_t>(t)] * point_of(tracks, features[k], t);
            if ((x - *model[k]).norm() > threshold) continue;
            sum += x;
            ++n;
        }
        if (n > 0) model[k] = sum / n;
    }
}

/// Share of feature f's observations that one point fixed in the body explains (within the
/// fit's inlier threshold), -1 with fewer than min_feature_frames observations in frames where
/// the body has a pose. `seen`: the frames in which f has a 3-D point. The point is the
/// per-coordinate median of the observations mapped into the body frame: not the model point,
/// because where a body's pose rests on few features (a door's first frames, before features of its
/// own are detected) the poses follow the very feature in question (fit_fixed_point).
double explained_share(const FeatureTracks& tracks, int f, const std::vector<int>& seen,
                       const RigidTrajectory& traj, const Poses& T_body_camera,
                       const BodyPosesConfig& config, std::vector<int>& frames) {
    frames.clear();
    for (int t : seen)
        if (traj.valid[static_cast<size_t>(t)]) frames.push_back(t);
    if (frames.empty() || static_cast<int>(frames.size()) < config.min_feature_frames) return -1.0;
    return fit_fixed_point(tracks, f, frames, T_body_camera, config.fit.inlier_threshold).share;
}

/// The body's poses with its frame set at frame `ref`: model points there, then a RANSAC rigid
/// fit per frame forwards and, from a later reference, backwards.
RigidTrajectory track_from(const FeatureTracks& tracks, const std::vector<int>& features,
                           const BodyPosesConfig& config, int ref) {
    const int frames = tracks.num_frames();
    RigidTrajectory traj;
    for (int t = 0; t < frames; ++t) traj.push_back(Pose::Identity(), false);
    // Body frame: at the centroid of the features at the reference frame, camera-aligned.
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    int n = 0;
    for (int f : features)
        if (tracks.at(f, ref).has_point) {
            centroid += point_of(tracks, f, ref);
            ++n;
        }
    centroid /= n;
    std::vector<std::optional<Eigen::Vector3d>> model(features.size());
    for (size_t k = 0; k < features.size(); ++k)
        if (tracks.at(features[k], ref).has_point)
            model[k] = point_of(tracks, features[k], ref) - centroid;
    Pose T_ref = Pose::Identity();
    T_ref.translation() = centroid;
    traj.T_camera_body[static_cast<size_t>(ref)] = T_ref;
    traj.valid[static_cast<size_t>(ref)] = true;

    // Forward pass (Katz 2013 Sec. IV-C): each frame's pose from the model points known so far;
    // tracks that start late join the model where the body's pose is known.
    fit_frames(tracks, features, config, ref, 1, true, model, traj);
    // A body that comes into view a few features at a time (a lid rising out of a box) has its
    // reference where enough of them are seen, and the frames before it are fitted backwards
    // from it: their poses rest on the well-spread model points of the later frames, where a
    // chain started on the first three points would be noise (a rotation off by more than the
    // continuity gate allows) and never grow.
    if (ref > 0) fit_frames(tracks, features, config, ref, -1, true, model, traj);
    // The model points of late tracks come from one noisy observation and one pose, and every
    // later pose leans on them; once a door is seen edge-on, only such points remain. Each
    // round re-estimates every model point as the mean of its observations mapped into the body
    // frame (those within the fit's inlier threshold of the current point), then every pose
    // from those points, and puts the body frame back where the reference frame defines it.
    for (int round = 0; round < config.refine_rounds; ++round) {
        refine_model(tracks, features, traj, config.fit.inlier_threshold, model);
        RigidTrajectory refit;
        for (int t = 0; t < frames; ++t) refit.push_back(Pose::Identity(), false);
        fit_frames(tracks, features, config, -1, 1, false, model, refit);
        if (!refit.valid[static_cast<size_t>(ref)]) break;
        const Pose D = refit.T_camera_body[static_cast<size_t>(ref)].inverse() * T_ref;
        for (int t = 0; t < frames; ++t)
            if (refit.valid[static_cast<size_t>(t)])
                refit.T_camera_body[static_cast<size_t>(t)] =
                    refit.T_camera_body[static_cast<size_t>(t)] * D;
        const Pose D_inv = D.inverse();
        for (auto& m : model)
            if (m) m = D_inv * *m;
        refit.T_camera_body[static_cast<size_t>(ref)] = T_ref;
        traj = std::move(refit);
    }
    return traj;
}

int count_valid(const RigidTrajectory& traj) {
    return static_cast<int>(std::count(traj.valid.begin(), traj.valid.end(), true));
}

/// config with fit.inlier_threshold scaled to the depth noise of these features
/// (BodyPosesConfig::noise_reference_depth).
BodyPosesConfig at_depth_of(const FeatureTracks& tracks, const std::vector<int>& features,
                            const BodyPosesConfig& config) {
    BodyPosesConfig c = config;
    c.fit.inlier_threshold *= depth_noise_scale(tracks, features, config.noise_reference_depth);
    return c;
}

/// One body: the poses from its reference frame (track_from), and from its best-seen frame
/// when that first reference loses the body.
RigidTrajectory track_body(const FeatureTracks& tracks, const std::vector<int>& features,
                           const BodyPosesConfig& config, int body,
                           std::vector<std::string>& warnings) {
    const int frames = tracks.num_frames();
    const int ref =
        reference_frame(tracks, features, std::max(config.min_reference_points, config.min_points),
                        config.min_points);
    if (ref < 0) {
        RigidTrajectory none;
        for (int t = 0; t < frames; ++t) none.push_back(Pose::Identity(), false);
        warnings.push_back("body " + std::to_string(body) + ": never " +
                           std::to_string(config.min_points) + " features with depth in one frame");
        return none;
    }
    const std::string name = "body " + std::to_string(body);
    if (ref > 0)
        warnings.push_back(name + ": too few features at frame 0; frame " + std::to_string(ref) +
                           " is its reference, the frames before it are fitted backwards");
    RigidTrajectory traj = track_from(tracks, features, config, ref);
    // A reference of a few features close together (a cabinet door whose first six points lie
    // within a few centimetres by its edge) fixes the rotation so loosely that the next frames'
    // fits, on the same few points, fall outside the continuity gate, and as the model grows only
    // where a pose is known, the body is lost for good, though twenty features of its own come
    // into view a few frames later. When fewer than half the frames where the body has
    // min_points features got a pose, its frame with the most features is tried as the reference
    // as well, and the trajectory with more poses kept.
    const int posed = count_valid(traj);
    if (!config.retry_best_reference || 2 * posed >= frames) return traj;
    std::vector<int> seen(static_cast<size_t>(frames), 0);
    for (int f : features)
        for (int t = 0; t < frames; ++t) seen[static_cast<size_t>(t)] += tracks.at(f, t).has_point;
    const int trackable = static_cast<int>(
        std::count_if(seen.begin(), seen.end(), [&](int n) { return n >= config.min_points; }));
    const int best = static_cast<int>(std::max_element(seen.begin(), seen.end()) - seen.begin());
    if (2 * posed >= trackable || best == ref) return traj;
    RigidTrajectory other = track_from(tracks, features, config, best);
    const int posed_other = count_valid(other);
    if (posed_other <= posed) return traj;
    warnings.push_back(name + ": " + std::to_string(posed) + " of " + std::to_string(trackable) +
                       " frames posed from reference frame " + std::to_string(ref) + ", " +
                       std::to_string(posed_other) + " from frame " + std::to_string(best) + " (" +
                       std::to_string(seen[static_cast<size_t>(best)]) +
                       " features), now its reference");
    return other;
}

}  // namespace

bool BodyPosesConfig::is_valid(std::string* why) const {
    auto fail = [why](const char* m) {
        if (why) *why = m;
        return false;
    };
    if (!fit.is_valid(why)) return false;
    if (!(continuity_angle >= 0.0 && continuity_angle_per_frame >= 0.0 &&
          continuity_translation >= 0.0 && continuity_translation_per_frame >= 0.0))
        return fail("the continuity gate's angles and translations must be >= 0");
    if (refine_rounds < 0) return fail("refine_rounds must be >= 0");
    if (!(min_feature_inlier_share >= 0.0 && min_feature_inlier_share <= 1.0))
        return fail("min_feature_inlier_share must lie in [0, 1]");
    if (min_feature_frames < 1) return fail("min_feature_frames must be at least 1");
    if (min_reference_points < 1) return fail("min_reference_points must be at least 1");
    if (min_points < 3) return fail("min_points must be at least 3");
    if (!(noise_reference_depth >= 0.0) || !std::isfinite(noise_reference_depth))
        return fail("noise_reference_depth must be >= 0 [m] (0: fixed)");
    return true;
}

BodyPosesResult estimate_body_poses(const FeatureTracks& tracks, const std::vector<int>& labels,
                                    int num_bodies, const BodyPosesConfig& config) {
    BodyPosesResult result;
    if (std::string why; !config.is_valid(&why)) {
        result.warnings.push_back("invalid config: " + why);
        return result;
    }
    if (static_cast<int>(labels.size()) != tracks.num_features()) {
        result.warnings.push_back("labels and tracks differ in the number of features");
        return result;
    }
    std::vector<std::vector<int>> members(static_cast<size_t>(std::max(num_bodies, 0)));
    for (int f = 0; f < tracks.num_features(); ++f) {
        const int b = labels[static_cast<size_t>(f)];
        if (b >= 0 && b < num_bodies) members[static_cast<size_t>(b)].push_back(f);
    }
    for (int b = 0; b < num_bodies; ++b) {
        const auto& features = members[static_cast<size_t>(b)];
        result.T_camera_body.push_back(track_body(
            tracks, features, at_depth_of(tracks, features, config), b, result.warnings));
        result.num_features.push_back(static_cast<int>(features.size()));
        int valid = 0;
        for (bool v : result.T_camera_body.back().valid) valid += v ? 1 : 0;
        result.num_valid_frames.push_back(valid);
    }
    return result;
}

FixedPointFit fit_fixed_point(const FeatureTracks& tracks, int f, const std::vector<int>& frames,
                              const Poses& G, double threshold, bool with_median_error) {
    FixedPointFit out;
    constexpr size_t kSampled = 31;
    const size_t n = frames.size();
    if (n == 0) return out;
    const size_t m = std::min(n, kSampled);
    // On the stack: at most kSampled of each, and this runs once or twice per feature.
    std::array<Eigen::Vector3d, kSampled> x;
    std::array<std::array<double, kSampled>, 3> coord;
    for (size_t i = 0; i < m; ++i) {
        const int t = frames[i * (n - 1) / std::max<size_t>(m - 1, 1)];
        x[i] = G[static_cast<size_t>(t)] * tracks.at(f, t).point.cast<double>();
        for (size_t d = 0; d < 3; ++d) coord[d][i] = x[i][static_cast<Eigen::Index>(d)];
    }
    Eigen::Vector3d anchor;
    for (size_t d = 0; d < 3; ++d) {
        double* c = coord[d].data();
        std::nth_element(c, c + m / 2, c + m);
        anchor[static_cast<Eigen::Index>(d)] = c[m / 2];
    }
    const double thr2 = threshold * threshold;
    size_t inliers = 0;
    for (size_t i = 0; i < m; ++i) inliers += (x[i] - anchor).squaredNorm() <= thr2 ? 1 : 0;
    out.share = static_cast<double>(inliers) / static_cast<double>(m);
    if (with_median_error) {
        double* e2 = coord[0].data();
        for (size_t i = 0; i < m; ++i) e2[i] = (x[i] - anchor).squaredNorm();
        std::nth_element(e2, e2 + m / 2, e2 + m);
        out.median_error = std::sqrt(e2[m / 2]);
    }
    return out;
}

double share_explained_by(const FeatureTracks& tracks, const std::vector<int>& labels, int b,
                          const RigidTrajectory& T_camera_other, const BodyPosesConfig& config,
                          double min_share) {
    if (static_cast<int>(labels.size()) != tracks.num_features() ||
        T_camera_other.num_frames() != tracks.num_frames())
        return -1.0;
    const Poses T_body_camera = inverse_poses(T_camera_other);
    std::vector<int> members;
    for (int f = 0; f < tracks.num_features(); ++f)
        if (labels[static_cast<size_t>(f)] == b) members.push_back(f);
    const BodyPosesConfig c = at_depth_of(tracks, members, config);  // the noise of b's features
    std::vector<int> seen, frames;
    int judged = 0, explained = 0;
    for (int f : members) {
        seen.clear();
        for (int t = 0; t < tracks.num_frames(); ++t)
            if (tracks.at(f, t).has_point) seen.push_back(t);
        const double share =
            explained_share(tracks, f, seen, T_camera_other, T_body_camera, c, frames);
        if (share < 0.0) continue;
        ++judged;
        explained += share >= min_share ? 1 : 0;
    }
    return judged > 0 ? static_cast<double>(explained) / judged : -1.0;
}

FeatureAssignment assign_features(const FeatureTracks& tracks, const std::vector<int>& labels,
                                  const std::vector<RigidTrajectory>& T_camera_body,
                                  const BodyPosesConfig& config) {
    FeatureAssignment out;
    out.labels = labels;
    if (!(config.min_feature_inlier_share > 0.0) || T_camera_body.empty() ||
        static_cast<int>(labels.size()) != tracks.num_features())
        return out;
    std::vector<Poses> T_body_camera;
    for (const RigidTrajectory& traj : T_camera_body) {
        if (traj.num_frames() != tracks.num_frames()) return out;
        T_body_camera.push_back(inverse_poses(traj));
    }
    // Each body's features judged against its poses at the noise of their depth.
    std::vector<std::vector<int>> members(T_camera_body.size());
    for (int f = 0; f < tracks.num_features(); ++f) {
        const int b = labels[static_cast<size_t>(f)];
        if (b >= 0 && b < static_cast<int>(members.size()))
            members[static_cast<size_t>(b)].push_back(f);
    }
    std::vector<BodyPosesConfig> at_depth;
    for (const std::vector<int>& m : members) at_depth.push_back(at_depth_of(tracks, m, config));
    std::vector<int> seen, frames;
    const double need = config.min_feature_inlier_share;
    for (int f = 0; f < tracks.num_features(); ++f) {
        const int b = labels[static_cast<size_t>(f)];
        if (b < 0 || b >= static_cast<int>(T_camera_body.size())) continue;
        const BodyPosesConfig& c = at_depth[static_cast<size_t>(b)];
        seen.clear();
        for (int t = 0; t < tracks.num_frames(); ++t)
            if (tracks.at(f, t).has_point) seen.push_back(t);
        const double own = explained_share(tracks, f, seen, T_camera_body[static_cast<size_t>(b)],
                                           T_body_camera[static_cast<size_t>(b)], c, frames);
        if (own < 0.0) continue;  // too few frames to judge
        if (b != 0) {
            // Near a hinge a still feature keeps its distances to the door's features for a
            // while and joins their cluster; the door's pose fit then tilts the hinge through
            // it. Explained by the still background at least as well, it is background: the
            // simpler motion (Katz 2013 puts the still features in the background first).
            // At the fixed threshold: the band along a hinge where the door's features move
            // less than it grows with it, and at the PartNet box's 3 m the scaled one gave
            // its lids' features near their hinges to the static body (a lid lost, one claimed
            // 90 deg off; BENCHMARK.md).
            const double still = explained_share(tracks, f, seen, T_camera_body[0],
                                                 T_body_camera[0], config, frames);
            if (still >= need && still >= own) {
                out.labels[static_cast<size_t>(f)] = 0;
                ++out.num_to_static;
                continue;
            }
        }
        if (own < need) {
            out.labels[static_cast<size_t>(f)] = -1;
            ++out.num_dropped;
        }
    }
    return out;
}

}  // namespace articulate::motion
