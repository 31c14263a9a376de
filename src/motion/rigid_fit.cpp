#include "articulate/motion/rigid_fit.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>

namespace articulate::motion {

namespace {

using Points = std::vector<Eigen::Vector3d>;
/// A flag per point: bytes, not std::vector<bool>, whose comparison went bit by bit (a fifth of
/// the fit's own time, in the test whether a refit would change anything).
using Mask = std::vector<std::uint8_t>;

/// The rotation R maximising tr(R^T sigma) (Umeyama 1991, Eqs. 39-40: U S V^T from the SVD
/// sigma = U D V^T, S flipping the last column when det(U) det(V) < 0). Computed from the
/// closed-form eigen decomposition of sigma^T sigma = V D^2 V^T
/// (Eigen::SelfAdjointEigenSolver::computeDirect, a fraction of the time of Eigen::JacobiSVD,
/// which took a third of the body poses' time): with v1, v2 the eigenvectors of the two largest
/// eigenvalues and u_i = sigma v_i / |sigma v_i|, R = [u2 u1 u2 x u1] [v2 v1 v2 x v1]^T, which
/// is U S V^T whatever the signs of the singular vectors. Falls back to JacobiSVD when the two
/// largest singular values are not well apart from zero (points close to a line: ill-posed
/// either way, but then the same as Eigen's).
Eigen::Matrix3d rotation_of_covariance(const Eigen::Matrix3d& sigma) {
    const double scale = sigma.cwiseAbs().maxCoeff();
    if (scale > 0.0 && std::isfinite(scale)) {
        const Eigen::Matrix3d m = sigma / scale;
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
        eig.computeDirect(m.transpose() * m);  // eigenvalues in increasing order
        const Eigen::Vector3d d = eig.eigenvalues();
        if (eig.info() == Eigen::Success && d(1) > 1e-12 * d(2)) {
            const Eigen::Vector3d v2 = eig.eigenvectors().col(2);
            const Eigen::Vector3d v1 = eig.eigenvectors().col(1);
            const Eigen::Vector3d u2 = (m * v2).normalized();
            Eigen::Vector3d u1 = m * v1;
            u1 = (u1 - u1.dot(u2) * u2).normalized();  // orthogonal up to rounding: make it so
            Eigen::Matrix3d U, V;
            U << u2, u1, u2.cross(u1);
            V << v2, v1, v2.cross(v1);
            return U * V.transpose();
        }
    }
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Vector3d S = Eigen::Vector3d::Ones();  // Eq. (39): a rotation, never a reflection
    if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) S(2) = -1;
    return svd.matrixU() * S.asDiagonal() * svd.matrixV().transpose();  // Eq. (40)
}

/// Kabsch/Umeyama least squares over the selected correspondences (Umeyama 1991, Eqs. 34-40,
/// no scaling): the steps of Eigen::umeyama, on fixed-size sums over the points instead of
/// dynamic 3 x N copies and a general matrix product (this runs ~450 times per sequence).
Pose umeyama_fit(const Points& src, const Points& dst, const std::vector<int>& idx) {
    Eigen::Vector3d src_mean = Eigen::Vector3d::Zero(), dst_mean = Eigen::Vector3d::Zero();
    for (int i : idx) {
        src_mean += src[static_cast<size_t>(i)];
        dst_mean += dst[static_cast<size_t>(i)];
    }
    const double one_over_n = 1.0 / static_cast<double>(idx.size());
    src_mean *= one_over_n;
    dst_mean *= one_over_n;
    Eigen::Matrix3d sigma = Eigen::Matrix3d::Zero();  // Eq. (38)
    for (int i : idx)
        sigma.noalias() += (dst[static_cast<size_t>(i)] - dst_mean) *
                           (src[static_cast<size_t>(i)] - src_mean).transpose();
    sigma *= one_over_n;
    Pose T = Pose::Identity();
    T.linear() = rotation_of_covariance(sigma);
    T.translation() = dst_mean - T.linear() * src_mean;
    return T;
}

/// Inliers of T, and their number; the squared residuals of the inliers are summed into sq, and
/// with e2 every point's squared residual is stored there. With to_beat >= 0 (a RANSAC
/// hypothesis against the best so far), stops and returns -1 as soon as the count can no longer
/// exceed to_beat; inliers, sq and e2 are then incomplete.
int count_inliers(const Points& src, const Points& dst, const Pose& T, double threshold,
                  Mask& inliers, double& sq, int to_beat = -1, double* e2 = nullptr) {
    const double t2 = threshold * threshold;
    const Eigen::Matrix3d R = T.linear();
    const Eigen::Vector3d t = T.translation();
    const int total = static_cast<int>(src.size());
    int n = 0;
    double s = 0.0;
    // Without a branch on the outcome (mispredicted at every outlier): an outlier adds 0.0 to
    // the sum, which leaves it as it is. The bound is tested at every point; an inlier leaves it
    // as it was, so the count stops where a test at the outliers alone would, or at the first
    // point when even all of them could not beat to_beat: the same outcome either way.
    for (int i = 0; i < total; ++i) {
        const size_t k = static_cast<size_t>(i);
        const double r2 = (R * src[k] + t - dst[k]).squaredNorm();
        if (e2) e2[k] = r2;
        const bool in = r2 <= t2;
        inliers[k] = in;
        n += in;
        s += in ? r2 : 0.0;
        if (to_beat >= 0 && n + (total - 1 - i) <= to_beat) return -1;
    }
    sq = s;
    return n;
}

/// A minimal sample spans a plane only if its three points are far from collinear.
bool degenerate(const Points& p, const std::vector<int>& idx, double scale) {
    const Eigen::Vector3d u = p[static_cast<size_t>(idx[1])] - p[static_cast<size_t>(idx[0])];
    const Eigen::Vector3d v = p[static_cast<size_t>(idx[2])] - p[static_cast<size_t>(idx[0])];
    return u.cross(v).norm() < scale * scale;
}

/// Fewer inliers than this give too loose a median to cut at (RigidFitConfig::
/// refit_residual_factor).
constexpr int kMinPointsToTrim = 30;
/// The cut keeps the residuals within this many of the sensor's depth steps at the point's
/// depth (RigidFitConfig::depth_step_at_1m).
constexpr double kDepthStepsKept = 2.0;
/// Inliers the median residual is taken over, at most.
constexpr int kMedianSample = 31;
/// Refits on the points kept, at most (the second on the residuals of the first's pose).
constexpr int kRefitRounds = 2;

template <typename Mask>
std::vector<int> indices_of(const Mask& mask) {
    std::vector<int> idx;
    for (size_t i = 0; i < mask.size(); ++i)
        if (mask[i]) idx.push_back(static_cast<int>(i));
    return idx;
}

}  // namespace

// Public for the kinematics stage's weighted fits; umeyama_fit calls the local version, which
// the compiler inlines into its per-frame loop.
Eigen::Matrix3d best_rotation(const Eigen::Matrix3d& sigma) {
    return rotation_of_covariance(sigma);
}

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
    if (!(refit_residual_factor >= 0.0) || !std::isfinite(refit_residual_factor))
        return fail("refit_residual_factor must be >= 0 (0: off)");
    if (!(min_refit_threshold > 0.0) || !std::isfinite(min_refit_threshold))
        return fail("min_refit_threshold must be positive [m]");
    if (!(depth_step_at_1m >= 0.0) || !std::isfinite(depth_step_at_1m))
        return fail("depth_step_at_1m must be >= 0 [m] (0: no quantisation)");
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
    Mask inliers(static_cast<size_t>(n)), best(static_cast<size_t>(n));
    // With the measured-noise cut on (below), every point's squared residual under T_best, and
    // under the hypothesis being counted: the cut starts from T_best's without a pass of its own
    // over the points, which cost half of its time. Per thread: this runs once per body and
    // frame. Off, nothing is stored.
    const bool cut = config.refit_residual_factor > 0.0;
    thread_local std::vector<double> e2_best, e2_other;
    if (cut) {
        e2_best.resize(static_cast<size_t>(n));
        e2_other.resize(static_cast<size_t>(n));
    }
    const auto other_e2 = [&] { return cut ? e2_other.data() : nullptr; };
    Pose T_best = umeyama_fit(src, dst, all);
    double sq = 0.0, best_sq = 0.0;
    int best_count = count_inliers(src, dst, T_best, config.inlier_threshold, best, best_sq, -1,
                                   cut ? e2_best.data() : nullptr);
    // The points T_best was fitted to; a refit on the same points gives the same pose, so it can
    // be skipped. A RANSAC sample's pose is fitted to three points only: none are marked.
    Mask fitted_to(static_cast<size_t>(n), 1);
    int fitted = n;  // their number (cheaper kept than counted)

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
            const int count = count_inliers(src, dst, T, config.inlier_threshold, inliers, sq,
                                            best_count, other_e2());
            if (count > best_count) {
                best_count = count;
                best_sq = sq;
                std::swap(best, inliers);
                std::swap(e2_best, e2_other);
                T_best = T;
                fitted_to.assign(static_cast<size_t>(n), 0);
                fitted = 0;
                needed = samples_needed(count);
            }
        }
    }
    if (best_count < config.min_points) {
        result.message = "no rigid motion agrees with enough points";
        return result;
    }
    // Refit on the inliers, then take the inliers of the refined pose (one local optimisation
    // step). When the inliers are the points the pose was fitted to, the refit would return the
    // same pose and inliers: stop (the common case of a body without outliers).
    Mask refined(static_cast<size_t>(n));
    for (int round = 0; round < 2; ++round) {
        if (fitted == best_count && best == fitted_to) break;  // the counts first: cheap
        const std::vector<int> idx = indices_of(best);
        if (static_cast<int>(idx.size()) < config.min_points) break;
        const Pose T = umeyama_fit(src, dst, idx);
        const int count =
            count_inliers(src, dst, T, config.inlier_threshold, refined, sq, -1, other_e2());
        if (count < best_count && round > 0) break;
        T_best = T;
        fitted_to = best;
        fitted = best_count;
        std::swap(best, refined);
        std::swap(e2_best, e2_other);
        best_count = count;
        best_sq = sq;
    }
    // The inliers of a 2 cm threshold against the noise of the body's own residuals
    // (RigidFitConfig::refit_residual_factor): twice refitted on the inliers within the factor
    // times their median residual under the current pose. A Cauchy loss instead (iteratively
    // reweighted Kabsch, the estimator of Ceres' CauchyLoss, at 2 or 3 times the median) was
    // measured too: at 2 the door's angle RMSE rose from 0.2-1.1 to 2.3-3.1 deg in 4 of 9
    // cases, at 3 two hinges were lost (BENCHMARK.md).
    if (cut && best_count >= kMinPointsToTrim) {
        // Per point, the smallest threshold: two depth steps at its depth. Two readings of a
        // point a step apart are noise, not an outlier, and so is the far tail of the depth
        // noise, which a disparity error stretches (z = f b / d): cut, it pulls a body at 2 m
        // towards the camera. From 1.9 m on, two steps pass the inlier threshold, nothing is
        // cut, and the fit is Katz's, unchanged. All in squared distances.
        const double cap2 = config.inlier_threshold * config.inlier_threshold;
        const double min2 = config.min_refit_threshold * config.min_refit_threshold;
        const double step2 =
            kDepthStepsKept * kDepthStepsKept * config.depth_step_at_1m * config.depth_step_at_1m;
        const auto floor2 = [&](size_t k) {
            const double z2 = dst[k].z() * dst[k].z();
            return std::max(min2, step2 * z2 * z2);
        };
        // Scratch space per thread, as e2_best.
        thread_local std::vector<uint8_t> keep, previous;
        keep.resize(static_cast<size_t>(n));
        double* const e2p = e2_best.data();
        uint8_t* const kp = keep.data();
        bool refitted = false;  // T_best was refitted on the points kept
        bool counted = true;    // best, best_count and best_sq are T_best's inliers
        for (int round = 0; round < kRefitRounds; ++round) {
            // After a refit, its pose's inliers, and their residuals for the cut.
            if (!counted) {
                best_count = count_inliers(src, dst, T_best, config.inlier_threshold, best, best_sq,
                                           -1, e2p);
                counted = true;
            }
            const int num_in = best_count;
            // The largest inlier residual above its floor: only such a point can be cut, and
            // none is when it is within the measured noise (0: none above the floor, no median
            // needed). The residuals are T_best's, stored by its count.
            double max_cuttable2 = 0.0;
            for (size_t k = 0; k < static_cast<size_t>(n); ++k) {
                // Times 0 or 1 (r2 is finite): the compiler made the select two branches.
                const double r2 = e2p[k];
                const bool cuttable = (r2 <= cap2) & (r2 > floor2(k));
                max_cuttable2 = std::max(max_cuttable2, r2 * static_cast<double>(cuttable));
            }
            if (num_in < kMinPointsToTrim || max_cuttable2 == 0.0) break;
            // The median of at most kMedianSample inliers evenly spread over them: the scale of
            // a threshold needs no more, and over all of them the selection took 0.6 ms of
            // clustering + joints at n = 300, k = 150 (3.7 ms). Whether anything is cut needs
            // no selection either: nothing is when F^2 times the median is at least the largest
            // cuttable residual, that is when at most half of the sample (the median's index)
            // lies under it once scaled. Exactly the test on the median (scaling keeps the
            // order), and most fits stop at it.
            const double f2 = config.refit_residual_factor * config.refit_residual_factor;
            std::array<double, kMedianSample> sample;
            size_t m = 0;
            int under = 0;
            const int stride = (num_in + kMedianSample - 1) / kMedianSample;
            for (size_t k = 0, skip = 0; k < static_cast<size_t>(n); ++k) {
                if (!(e2p[k] <= cap2)) continue;
                if (skip == 0) {
                    sample[m++] = e2p[k];
                    under += f2 * e2p[k] < max_cuttable2;
                    skip = static_cast<size_t>(stride);
                }
                --skip;
            }
            if (under <= static_cast<int>(m / 2)) break;  // nothing beyond the measured noise
            const auto middle = sample.begin() + static_cast<long>(m / 2);
            std::nth_element(sample.begin(), middle, sample.begin() + static_cast<long>(m));
            const double measured2 = f2 * *middle;
            int count = 0;
            for (size_t k = 0; k < static_cast<size_t>(n); ++k) {
                const bool kept = e2p[k] <= std::min(cap2, std::max(measured2, floor2(k)));
                kp[k] = kept;
                count += kept;
            }
            // Too few left to fit, none cut after all (the test above says so already), or the
            // points the pose was just fitted to: the pose stands.
            if (count < kMinPointsToTrim || count == num_in || (refitted && keep == previous))
                break;
            T_best = umeyama_fit(src, dst, indices_of(keep));
            previous = keep;
            fitted = count;
            refitted = true;
            counted = false;
        }
        if (!counted)
            best_count = count_inliers(src, dst, T_best, config.inlier_threshold, best, best_sq);
    }
    result.num_inliers = best_count;
    result.num_fitted = fitted;
    if (result.num_inliers < config.min_points) {
        result.message = "no rigid motion agrees with enough points";
        return result;
    }
    sq = best_sq;
    result.ok = true;
    result.T_dst_src = T_best;
    result.rms = std::sqrt(sq / result.num_inliers);
    result.inliers = std::move(best);
    result.message = "ok";
    return result;
}

}  // namespace articulate::motion
