#pragma once
// Private to the kinematics stage: the joint hypotheses that fit_joint compares (Katz et al.,
// ICRA 2013, Sec. IV-D) and the observation model their likelihoods share (docs/kinematics.md).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <utility>
#include <vector>

#include "articulate/core/trajectory.hpp"
#include "articulate/kinematics/joint_fit.hpp"

namespace articulate::kinematics::detail {

using Traj = std::vector<Eigen::Vector3d>;
constexpr double kNegInf = -std::numeric_limits<double>::infinity();

/// One trajectory at the keyframes: its valid observations there, in frame order. The models
/// are fitted on these alone, so they are kept compact rather than as full NaN-padded frames.
struct KeyTrajectory {
    Traj points;              ///< valid observations at keyframes
    std::vector<int> frames;  ///< frames[j]: the frame of points[j], increasing
};

/// The trajectories taking part, and the child's centroid at its first observations.
struct Data {
    std::vector<const Traj*> trajs;  ///< full trajectories: joint values are tracked in every frame
    std::vector<KeyTrajectory> key;  ///< the same at the keyframes only: model fitting
    std::vector<int> slot;           ///< per frame: its index among the keyframes, else -1
    int num_keyframes = 0;
    int frames = 0;
    int num_obs = 0;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
};

/// One model's fit: its log-likelihood summed over all observations, parameter count, fitness.
struct Hypothesis {
    double log_lik = kNegInf;
    double num_params = 0.0;
    double fitness = 0.0;
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
    Eigen::Vector3d point = Eigen::Vector3d::Zero();
};

inline int count_valid(const Traj& t) {
    int n = 0;
    for (const auto& p : t) n += p.allFinite() ? 1 : 0;
    return n;
}

/// The largest squared distance whose distance, as norm() rounds it (the square root of the
/// squared norm), is at most r [m]: comparing squared norms against it decides |x| > r exactly
/// as the norms would (the square root is correctly rounded, hence monotone), without the root.
inline double squared_limit(double r) {
    if (!std::isfinite(r)) return r;
    double x = r * r;
    while (x > 0.0 && std::sqrt(x) > r) x = std::nextafter(x, 0.0);
    while (std::sqrt(std::nextafter(x, std::numeric_limits<double>::infinity())) <= r)
        x = std::nextafter(x, std::numeric_limits<double>::infinity());
    return x;
}

/// S += d d^T element by element: the products and sums of Eigen's outer product, without the
/// temporary that the compiler passes through the stack on every call.
inline void add_outer(Eigen::Matrix3d& S, const Eigen::Vector3d& d) {
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) S(r, c) += d(r) * d(c);
}

/// Trajectory t's observation at frame f, or null when f is no keyframe or t was not seen there.
inline const Eigen::Vector3d* observation_at(const KeyTrajectory& t, int f) {
    const auto it = std::lower_bound(t.frames.begin(), t.frames.end(), f);
    return it != t.frames.end() && *it == f ? &t.points[static_cast<size_t>(it - t.frames.begin())]
                                            : nullptr;
}

/// Log-densities of the observation model (docs/kinematics.md): Gaussian noise sigma per
/// coordinate, mixed with a uniform outlier density over the workspace cube.
struct Density {
    explicit Density(const JointFitConfig& c)
        : sigma(c.noise_sigma),
          log_workspace(-3.0 * std::log(c.workspace_extent)),
          log_inlier_weight(std::log1p(-c.outlier_probability)),
          log_outlier(std::log(c.outlier_probability) - 3.0 * std::log(c.workspace_extent)),
          log_two_pi_variance(std::log(2.0 * std::numbers::pi * sigma * sigma)) {}
    /// Gaussian in `dims` dimensions at squared distance e2 (evaluated per observation).
    double gauss(int dims, double e2) const {
        return -0.5 * dims * log_two_pi_variance - e2 / (2.0 * sigma * sigma);
    }
    /// A latent coordinate spread uniformly over `range` [m], blurred by the noise.
    double latent(double range) const {
        return -std::log(range + sigma * std::sqrt(2.0 * std::numbers::pi));
    }
    /// log(w_in p + w_out p_out), shifted by the larger term; that term's exp(0) is exactly 1.
    double mix(double log_p) const {
        const double a = log_inlier_weight + log_p, b = log_outlier;
        const double hi = std::max(a, b);
        // exp(lo - hi) < 1e-17 leaves 1 unchanged and log(1) is exactly 0: the same value
        // without the two calls (outliers far off, hypotheses that do not fit at all).
        if ((hi == a ? b : a) - hi < -40.0) return hi;
        return hi + std::log(hi == a ? 1.0 + std::exp(b - hi) : std::exp(a - hi) + 1.0);
    }
    double sigma, log_workspace, log_inlier_weight, log_outlier;
    double log_two_pi_variance;  ///< log(2 pi sigma^2)
};

/// Rigid: every trajectory stays at one point (Katz 2013 Sec. IV-D: "relative motion within
/// noise").
Hypothesis rigid_hypothesis(const Data& d, const JointFitConfig& config, const Density& dens);
/// Prismatic: every trajectory a line of one direction, trajectories of about equal length.
Hypothesis prismatic_hypothesis(const Data& d, const JointFitConfig& config, const Density& dens);
/// Revolute: the screw axis of the child's poses when given, else circles per trajectory.
Hypothesis revolute_hypothesis(const Data& d, const JointFitConfig& config, const Density& dens,
                               const RigidTrajectory* poses);

}  // namespace articulate::kinematics::detail
