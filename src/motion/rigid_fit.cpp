#include "articulate/motion/rigid_fit.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

namespace articulate::motion {

namespace {

using Points = std::vector<Eigen::Vector3d>;

/// Kabsch/Umeyama least squares over the selected correspondences (no scaling).
Pose umeyama_fit(const Points& src, const Points& dst, const std::vector<int>& idx) {
    Eigen::Matrix3Xd a(3, idx.size()), b(3, idx.size());
    for (size_t k = 0; k < idx.size(); ++k) {
        a.col(static_cast<Eigen::Index>(k)) = src[static_cast<size_t>(idx[k])];
        b.col(static_cast<Eigen::Index>(k)) = dst[static_cast<size_t>(idx[k])];
    }
    Pose T = Pose::Identity();
    T.matrix() = Eigen::umeyama(a, b, false);
    return T;
}

/// Inliers of T, and their number; the squared residuals are summed into *sq.
int count_inliers(const Points& src, const Points& dst, const Pose& T, double threshold,
                  std::vector<bool>& inliers, double* sq) {
    const double t2 = threshold * threshold;
    int n = 0;
    double s = 0.0;
    for (size_t i = 0; i < src.size(); ++i) {
        const double r2 = (T * src[i] - dst[i]).squaredNorm();
        inliers[i] = r2 <= t2;
        if (inliers[i]) {
            ++n;
            s += r2;
        }
    }
    if (sq) *sq = s;
    return n;
}

/// A minimal sample spans a plane only if its three points are far from collinear.
bool degenerate(const Points& p, const std::vector<int>& idx, double scale) {
    const Eigen::Vector3d u = p[static_cast<size_t>(idx[1])] - p[static_cast<size_t>(idx[0])];
    const Eigen::Vector3d v = p[static_cast<size_t>(idx[2])] - p[static_cast<size_t>(idx[0])];
    return u.cross(v).norm() < scale * scale;
}

std::vector<int> indices_of(const std::vector<bool>& mask) {
    std::vector<int> idx;
    for (size_t i = 0; i < mask.size(); ++i)
        if (mask[i]) idx.push_back(static_cast<int>(i));
    return idx;
}

}  // namespace

bool RigidFitConfig::is_valid(std::string* why) const {
    auto fail = [why](const char* m) {
        if (why) *why = m;
        return false;
    };
    if (ransac_iterations < 1) return fail("ransac_iterations must be at least 1");
    if (!(inlier_threshold > 0.0) || !std::isfinite(inlier_threshold))
        return fail("inlier_threshold must be positive [m]");
    if (min_points < 3) return fail("min_points must be at least 3");
    if (!(success_probability > 0.0 && success_probability < 1.0))
        return fail("success_probability must lie in (0, 1)");
    if (!(accept_plain_share >= 0.0 && accept_plain_share <= 1.0))
        return fail("accept_plain_share must lie in [0, 1]");
    return true;
}

RigidFitResult fit_rigid(const Points& src, const Points& dst, const RigidFitConfig& config) {
    RigidFitResult result;
    if (std::string why; !config.is_valid(&why)) {
        result.message = "invalid config: " + why;
        return result;
    }
    const int n = static_cast<int>(src.size());
    if (src.size() != dst.size()) {
        result.message = "src and dst differ in size";
        return result;
    }
    if (n < config.min_points) {
        result.message = "too few points: " + std::to_string(n);
        return result;
    }
    std::vector<int> all(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) all[static_cast<size_t>(i)] = i;

    // Well-tracked bodies are the common case: if the plain fit explains nearly every point,
    // the refit on its inliers below suffices.
    std::vector<bool> inliers(static_cast<size_t>(n)), best(static_cast<size_t>(n));
    Pose T_best = umeyama_fit(src, dst, all);
    int best_count = count_inliers(src, dst, T_best, config.inlier_threshold, best, nullptr);

    if (best_count < n && best_count < config.accept_plain_share * n) {
        std::mt19937 rng(static_cast<std::mt19937::result_type>(config.seed));
        std::uniform_int_distribution<int> pick(0, n - 1);
        const double log_fail = std::log(1.0 - config.success_probability);
        // Adaptive number of samples (Hartley & Zisserman, Sec. 4.7.1), from the plain fit's
        // inlier share on: a few noisy features must not cost the full budget.
        auto samples_needed = [&](int count) {
            const double w = static_cast<double>(count) / n;
            const double p_good = std::max(w * w * w, 1e-12);
            if (p_good >= 1.0) return 0;
            const double k = std::ceil(log_fail / std::log1p(-p_good));
            return static_cast<int>(std::min(k, static_cast<double>(config.ransac_iterations)));
        };
        int needed = samples_needed(best_count);
        std::vector<int> sample(3);
        for (int it = 0; it < needed; ++it) {
            ++result.iterations;
            sample = {pick(rng), pick(rng), pick(rng)};
            if (sample[0] == sample[1] || sample[1] == sample[2] || sample[0] == sample[2])
                continue;
            if (degenerate(src, sample, config.inlier_threshold)) continue;
            const Pose T = umeyama_fit(src, dst, sample);
            const int count = count_inliers(src, dst, T, config.inlier_threshold, inliers, nullptr);
            if (count > best_count) {
                best_count = count;
                best = inliers;
                T_best = T;
                needed = samples_needed(count);
            }
        }
    }
    if (best_count < config.min_points) {
        result.message = "no rigid motion agrees with enough points";
        return result;
    }
    // Refit on the inliers, then take the inliers of the refined pose (one local optimisation
    // step).
    for (int round = 0; round < 2; ++round) {
        const std::vector<int> idx = indices_of(best);
        if (static_cast<int>(idx.size()) < config.min_points) break;
        const Pose T = umeyama_fit(src, dst, idx);
        std::vector<bool> refined(static_cast<size_t>(n));
        const int count = count_inliers(src, dst, T, config.inlier_threshold, refined, nullptr);
        if (count < best_count && round > 0) break;
        T_best = T;
        best = refined;
        best_count = count;
    }
    double sq = 0.0;
    result.num_inliers = count_inliers(src, dst, T_best, config.inlier_threshold, best, &sq);
    if (result.num_inliers < config.min_points) {
        result.message = "no rigid motion agrees with enough points";
        return result;
    }
    result.ok = true;
    result.T_dst_src = T_best;
    result.rms = std::sqrt(sq / result.num_inliers);
    result.inliers = std::move(best);
    result.message = "ok";
    return result;
}

}  // namespace articulate::motion
