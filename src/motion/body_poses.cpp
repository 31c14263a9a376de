#include "articulate/motion/body_poses.hpp"

#include <optional>

namespace articulate::motion {

namespace {

Eigen::Vector3d point_of(const FeatureTracks& tracks, int f, int t) {
    return tracks.at(f, t).point.cast<double>();
}

/// First frame where at least min_points of the body's features have a 3-D point.
int reference_frame(const FeatureTracks& tracks, const std::vector<int>& features, int min_points) {
    for (int t = 0; t < tracks.num_frames(); ++t) {
        int n = 0;
        for (int f : features) n += tracks.at(f, t).has_point ? 1 : 0;
        if (n >= min_points) return t;
    }
    return -1;
}

/// Poses of the frames after `first` (all frames when first < 0) by RANSAC rigid fits of the
/// model points onto the observed points; with `grow`, features without a model point get one
/// from the first frame whose pose is known.
void fit_frames(const FeatureTracks& tracks, const std::vector<int>& features,
                const BodyPosesConfig& config, int first, bool grow,
                std::vector<std::optional<Eigen::Vector3d>>& model, RigidTrajectory& traj) {
    RigidFitConfig fit = config.fit;
    std::vector<Eigen::Vector3d> src, dst;
    for (int t = first + 1; t < tracks.num_frames(); ++t) {
        src.clear();
        dst.clear();
        for (size_t k = 0; k < features.size(); ++k)
            if (model[k] && tracks.at(features[k], t).has_point) {
                src.push_back(*model[k]);
                dst.push_back(point_of(tracks, features[k], t));
            }
        if (static_cast<int>(src.size()) < config.min_points) continue;
        fit.seed = config.fit.seed + static_cast<uint64_t>(t);
        const RigidFitResult r = fit_rigid(src, dst, fit);
        if (!r.ok) continue;
        traj.T_camera_body[static_cast<size_t>(t)] = r.T_dst_src;
        traj.valid[static_cast<size_t>(t)] = true;
        if (!grow) continue;
        const Pose T_body_camera = r.T_dst_src.inverse();
        for (size_t k = 0; k < features.size(); ++k)
            if (!model[k] && tracks.at(features[k], t).has_point)
                model[k] = T_body_camera * point_of(tracks, features[k], t);
    }
}

/// Each model point as the mean of its observations in the body frame that lie within
/// `threshold` of the current point (a point with none keeps its value).
void refine_model(const FeatureTracks& tracks, const std::vector<int>& features,
                  const RigidTrajectory& traj, double threshold,
                  std::vector<std::optional<Eigen::Vector3d>>& model) {
    std::vector<Pose, Eigen::aligned_allocator<Pose>> T_body_camera(traj.T_camera_body.size());
    for (size_t t = 0; t < T_body_camera.size(); ++t)
        if (traj.valid[t]) T_body_camera[t] = traj.T_camera_body[t].inverse();
    for (size_t k = 0; k < features.size(); ++k) {
        if (!model[k]) continue;
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        int n = 0;
        for (int t = 0; t < tracks.num_frames(); ++t) {
            if (!traj.valid[static_cast<size_t>(t)] || !tracks.at(features[k], t).has_point)
                continue;
            const Eigen::Vector3d x = T_body_camera[static_cast<size_t>(t)] * point_of(tracks, features[k], t);
            if ((x - *model[k]).norm() > threshold) continue;
            sum += x;
            ++n;
        }
        if (n > 0) model[k] = sum / n;
    }
}

/// One body: model points at the reference frame, then a RANSAC rigid fit per frame.
RigidTrajectory track_body(const FeatureTracks& tracks, const std::vector<int>& features,
                           const BodyPosesConfig& config, int body,
                           std::vector<std::string>& warnings) {
    const int frames = tracks.num_frames();
    RigidTrajectory traj;
    for (int t = 0; t < frames; ++t) traj.push_back(Pose::Identity(), false);
    const int ref = reference_frame(tracks, features, config.min_points);
    if (ref < 0) {
        warnings.push_back("body " + std::to_string(body) + ": never " +
                           std::to_string(config.min_points) + " features with depth in one frame");
        return traj;
    }
    if (ref > 0)
        warnings.push_back("body " + std::to_string(body) +
                           ": too few features at frame 0; frame " + std::to_string(ref) +
                           " is its reference");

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
    fit_frames(tracks, features, config, ref, true, model, traj);
    // The model points of late tracks come from one noisy observation and one pose, and every
    // later pose leans on them; once a door is seen edge-on, only such points remain. Each
    // round re-estimates every model point as the mean of its observations mapped into the body
    // frame (those within the fit's inlier threshold of the current point), then every pose
    // from those points, and puts the body frame back where the reference frame defines it.
    for (int round = 0; round < config.refine_rounds; ++round) {
        refine_model(tracks, features, traj, config.fit.inlier_threshold, model);
        RigidTrajectory refit;
        for (int t = 0; t < frames; ++t) refit.push_back(Pose::Identity(), false);
        fit_frames(tracks, features, config, -1, false, model, refit);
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

}  // namespace

bool BodyPosesConfig::is_valid(std::string* why) const {
    if (!fit.is_valid(why)) return false;
    if (refine_rounds < 0) {
        if (why) *why = "refine_rounds must be >= 0";
        return false;
    }
    if (min_points < 3) {
        if (why) *why = "min_points must be at least 3";
        return false;
    }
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
        result.T_camera_body.push_back(track_body(tracks, features, config, b, result.warnings));
        result.num_features.push_back(static_cast<int>(features.size()));
        int valid = 0;
        for (bool v : result.T_camera_body.back().valid) valid += v ? 1 : 0;
        result.num_valid_frames.push_back(valid);
    }
    return result;
}

}  // namespace articulate::motion
