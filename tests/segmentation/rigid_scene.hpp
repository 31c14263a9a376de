#pragma once
// Exact synthetic 3-D feature trajectories of rigid bodies, with optional noise and missing
// observations: the oracle for the segmentation tests is the true body of each feature.
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "articulate/core/feature_tracks.hpp"

namespace articulate::test {

/// Pose of a body at frame t (maps body points into the camera).
using BodyMotion = std::function<Eigen::Isometry3d(int t)>;

struct RigidScene {
    FeatureTracks tracks;
    std::vector<int> truth;  ///< body per feature
};

struct SceneBody {
    int num_features;
    Eigen::Vector3d centre;  ///< [m] at frame 0, camera frame
    double extent;           ///< [m] features uniform in a cube of this side around centre
    BodyMotion motion;       ///< T(t) applied about the camera origin to frame-0 points
};

inline RigidScene make_rigid_scene(const std::vector<SceneBody>& bodies, int frames, double noise,
                                   double missing, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-0.5, 0.5), u01(0.0, 1.0);
    std::normal_distribution<double> g(0.0, 1.0);
    int n = 0;
    for (const auto& b : bodies) n += b.num_features;
    RigidScene s{FeatureTracks(n, frames), {}};
    int f = 0;
    for (size_t bi = 0; bi < bodies.size(); ++bi) {
        for (int i = 0; i < bodies[bi].num_features; ++i, ++f) {
            const Eigen::Vector3d p0 =
                bodies[bi].centre + bodies[bi].extent * Eigen::Vector3d(u(rng), u(rng), u(rng));
            s.truth.push_back(static_cast<int>(bi));
            for (int t = 0; t < frames; ++t) {
                if (t > 0 && u01(rng) < missing) continue;
                const Eigen::Vector3d p = bodies[bi].motion(t) * p0 +
                                          noise * Eigen::Vector3d(g(rng), g(rng), g(rng));
                TrackObservation& o = s.tracks.at(f, t);
                o.seen = o.has_point = true;
                o.point = p.cast<float>();
            }
        }
    }
    return s;
}

inline Eigen::Isometry3d translation(const Eigen::Vector3d& v) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = v;
    return T;
}

/// Rotation by `angle` about the line through `point` with direction `axis`.
inline Eigen::Isometry3d rotation_about(const Eigen::Vector3d& point, const Eigen::Vector3d& axis,
                                        double angle) {
    return translation(point) * Eigen::AngleAxisd(angle, axis.normalized()) * translation(-point);
}

/// True when `labels` equal `truth` up to a one-to-one relabelling (ignoring nothing).
inline bool same_partition(const std::vector<int>& labels, const std::vector<int>& truth) {
    if (labels.size() != truth.size()) return false;
    std::map<int, int> fwd, bwd;
    for (size_t i = 0; i < labels.size(); ++i) {
        auto [it, ins] = fwd.emplace(truth[i], labels[i]);
        if (!ins && it->second != labels[i]) return false;
        auto [jt, jns] = bwd.emplace(labels[i], truth[i]);
        if (!jns && jt->second != truth[i]) return false;
    }
    return true;
}

/// same_partition over the features not dropped (label -1).
inline bool same_partition_of_kept(const std::vector<int>& labels, const std::vector<int>& truth) {
    std::vector<int> l, t;
    for (size_t i = 0; i < labels.size() && i < truth.size(); ++i)
        if (labels[i] >= 0) {
            l.push_back(labels[i]);
            t.push_back(truth[i]);
        }
    return labels.size() == truth.size() && same_partition(l, t);
}

}  // namespace articulate::test
