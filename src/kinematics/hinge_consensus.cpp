#include "hinge_consensus.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace articulate::kinematics::detail {

std::vector<bool> hinge_consensus(const std::vector<Eigen::Matrix3d>& R,
                                  const std::vector<Eigen::Vector3d>& t,
                                  const std::vector<Eigen::Vector3d>& w,
                                  const Eigen::Vector3d& near, double gate, double min_angle,
                                  int max_hypotheses) {
    const size_t n = R.size();
    // Per frame, once: I - R and the rotation angle (every hypothesis reads them).
    std::vector<Eigen::Matrix3d> I_minus_R(n);
    std::vector<double> angle(n);
    std::vector<size_t> candidates;
    for (size_t k = 0; k < n; ++k) {
        I_minus_R[k] = Eigen::Matrix3d::Identity() - R[k];
        angle[k] = w[k].norm();
        if (angle[k] >= min_angle) candidates.push_back(k);
    }
    if (candidates.empty() || max_hypotheses < 1) return std::vector<bool>(n, true);
    const size_t m = std::min(candidates.size(), static_cast<size_t>(max_hypotheses));
    const double cos_tol = std::cos(10.0 * std::numbers::pi / 180.0);
    const double gate2 = gate * gate;
    size_t best_count = 0;
    double best_cost = std::numeric_limits<double>::infinity();
    // Bytes rather than vector<bool>: the loop below writes one per frame and hypothesis.
    std::vector<unsigned char> agree(n), best(n, 1);
    for (size_t c = 0; c < m; ++c) {
        const size_t k = candidates[c * candidates.size() / m];
        const Eigen::Vector3d a = w[k] / angle[k];
        // The axis point of frame k alone: (I - R_k) p = t_k has rank 2 (any point on the axis
        // solves it); a . p = a . near picks the one nearest the child.
        Eigen::Matrix<double, 4, 3> A;
        Eigen::Vector4d b;
        A.topRows<3>() = I_minus_R[k];
        b.head<3>() = t[k];
        A.row(3) = a.transpose();
        b(3) = a.dot(near);
        const Eigen::Vector3d p = A.colPivHouseholderQr().solve(b);
        size_t count = 0;
        double cost = 0.0;
        for (size_t j = 0; j < n; ++j) {
            const double e2 = (I_minus_R[j] * p - t[j]).squaredNorm();
            agree[j] = e2 <= gate2 &&
                       (angle[j] <= 0.05 || std::abs(w[j].dot(a)) >= cos_tol * angle[j]);
            count += agree[j] ? 1 : 0;
            cost += agree[j] ? e2 : gate2;
        }
        if (count > 0 && (count > best_count || (count == best_count && cost < best_cost))) {
            best_count = count;
            best_cost = cost;
            best = agree;
        }
    }
    return std::vector<bool>(best.begin(), best.end());
}

}  // namespace articulate::kinematics::detail
