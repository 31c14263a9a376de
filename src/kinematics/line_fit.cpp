#include "articulate/kinematics/line_fit.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

namespace articulate::kinematics {

namespace {

bool finite(const Eigen::Vector3d& p) { return p.allFinite(); }

/// Principal component of the selected points: the least-squares line.
Line3 pca_line(const std::vector<Eigen::Vector3d>& points, const std::vector<bool>& mask) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    int n = 0;
    for (size_t i = 0; i < points.size(); ++i)
        if (mask[i]) {
            mean += points[i];
            ++n;
        }
    mean /= n;
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (size_t i = 0; i < points.size(); ++i)
        if (mask[i]) cov += (points[i] - mean) * (points[i] - mean).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    return Line3{mean, eig.eigenvectors().col(2).normalized()};
}

int inliers_of(const std::vector<Eigen::Vector3d>& points, const Line3& line, double threshold,
               std::vector<bool>& mask) {
    int n = 0;
    for (size_t i = 0; i < points.size(); ++i) {
        mask[i] = finite(points[i]) && line.distance(points[i]) <= threshold;
        n += mask[i] ? 1 : 0;
    }
    return n;
}

}  // namespace

double Line3::distance(const Eigen::Vector3d& x) const {
    const Eigen::Vector3d d = x - point;
    return (d - direction.dot(d) * direction).norm();
}

LineFitResult fit_line(const std::vector<Eigen::Vector3d>& points, const LineFitConfig& config) {
    LineFitResult result;
    std::vector<int> valid;
    for (size_t i = 0; i < points.size(); ++i)
        if (finite(points[i])) valid.push_back(static_cast<int>(i));
    if (valid.size() < 2) {
        result.message = "fewer than two points";
        return result;
    }
    std::mt19937 rng(static_cast<std::mt19937::result_type>(config.seed));
    std::uniform_int_distribution<size_t> pick(0, valid.size() - 1);
    std::vector<bool> mask(points.size()), best(points.size());
    int best_count = -1;
    for (int it = 0; it < config.ransac_iterations; ++it) {
        const Eigen::Vector3d& a = points[static_cast<size_t>(valid[pick(rng)])];
        const Eigen::Vector3d& b = points[static_cast<size_t>(valid[pick(rng)])];
        if ((b - a).norm() < config.inlier_threshold) continue;
        const int count =
            inliers_of(points, Line3{a, (b - a).normalized()}, config.inlier_threshold, mask);
        if (count > best_count) {
            best_count = count;
            best = mask;
        }
    }
    if (best_count < 2) {  // all points within the threshold of each other: any line through them
        for (int i : valid) best[static_cast<size_t>(i)] = true;
        best_count = static_cast<int>(valid.size());
    }
    Line3 line = pca_line(points, best);
    // Two rounds of refit-on-inliers: the consensus set of the least-squares line.
    for (int round = 0; round < 2; ++round) {
        const int count = inliers_of(points, line, config.inlier_threshold, mask);
        if (count < 2) break;
        best = mask;
        line = pca_line(points, best);
    }
    double sq = 0.0;
    result.num_inliers = inliers_of(points, line, config.inlier_threshold, best);
    for (size_t i = 0; i < points.size(); ++i)
        if (best[i]) sq += std::pow(line.distance(points[i]), 2);
    result.ok = result.num_inliers >= 2;
    result.line = line;
    result.rms = result.num_inliers > 0 ? std::sqrt(sq / result.num_inliers) : 0.0;
    result.inliers = std::move(best);
    result.message = result.ok ? "ok" : "no consensus";
    return result;
}

}  // namespace articulate::kinematics
