#include "coaxial_circles.hpp"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace articulate::kinematics::detail {

namespace {

/// Observation x against the axis through p0 + alpha u0 + beta v0 with direction a: the offset
/// from the trajectory's circle (radius r, height h along the axis).
struct CoaxialResidual {
    CoaxialResidual(const Eigen::Vector3d& x, const Eigen::Vector3d& p0, const Eigen::Vector3d& u0,
                    const Eigen::Vector3d& v0)
        : x_(x), p0_(p0), u0_(u0), v0_(v0) {}
    template <typename T>
    bool operator()(const T* ab, const T* a, const T* rh, T* res) const {
        T q[3];
        for (int k = 0; k < 3; ++k)
            q[k] = T(x_(k)) - (T(p0_(k)) + ab[0] * T(u0_(k)) + ab[1] * T(v0_(k)));
        const T h = q[0] * a[0] + q[1] * a[1] + q[2] * a[2];
        T d[3];
        for (int k = 0; k < 3; ++k) d[k] = q[k] - h * a[k];
        const T rho = ceres::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2] + T(1e-18));
        res[0] = rho - rh[0];
        res[1] = h - rh[1];
        return true;
    }
    Eigen::Vector3d x_, p0_, u0_, v0_;
};

}  // namespace

AxisLine refine_coaxial_circles(const std::vector<std::vector<Eigen::Vector3d>>& trajectories,
                                const AxisLine& initial, double noise_sigma, int max_observations,
                                bool fix_direction) {
    const Eigen::Vector3d a0 = initial.direction.normalized();
    const Eigen::Vector3d u0 = a0.unitOrthogonal(), v0 = a0.cross(u0);
    const Eigen::Vector3d p0 = initial.point;
    double ab[2] = {0.0, 0.0};
    double a[3] = {a0.x(), a0.y(), a0.z()};
    size_t total = 0;
    for (const auto& t : trajectories)
        for (const auto& x : t) total += x.allFinite() ? 1 : 0;
    if (total == 0) return initial;
    const size_t stride =
        std::max<size_t>(1, total / static_cast<size_t>(std::max(max_observations, 1)));

    std::vector<std::array<double, 2>> rh(trajectories.size());
    ceres::Problem problem;
    size_t seen = 0;
    int blocks = 0;
    for (size_t i = 0; i < trajectories.size(); ++i) {
        // Start each circle at its mean radius and height about the initial axis.
        double r = 0.0, h = 0.0;
        int n = 0;
        for (const auto& x : trajectories[i]) {
            if (!x.allFinite()) continue;
            const Eigen::Vector3d q = x - p0;
            h += a0.dot(q);
            r += (q - a0.dot(q) * a0).norm();
            ++n;
        }
        if (n == 0) continue;
        rh[i] = {r / n, h / n};
        for (const auto& x : trajectories[i]) {
            if (!x.allFinite()) continue;
            if (seen++ % stride != 0) continue;
            problem.AddResidualBlock(new ceres::AutoDiffCostFunction<CoaxialResidual, 2, 2, 3, 2>(
                                         new CoaxialResidual(x, p0, u0, v0)),
                                     new ceres::HuberLoss(noise_sigma), ab, a, rh[i].data());
            ++blocks;
        }
    }
    if (blocks < 6) return initial;
    problem.SetManifold(a, new ceres::SphereManifold<3>());
    if (fix_direction) problem.SetParameterBlockConstant(a);
    ceres::Solver::Options options;
    options.linear_solver_type = ceres::DENSE_SCHUR;  // the per-circle (r, h) are eliminated
    options.max_num_iterations = 30;
    options.logging_type = ceres::SILENT;
    options.num_threads = 1;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    AxisLine out{Eigen::Vector3d(a[0], a[1], a[2]).normalized(), p0 + ab[0] * u0 + ab[1] * v0};
    if (!summary.IsSolutionUsable() || !out.direction.allFinite() || !out.point.allFinite())
        return initial;
    if (out.direction.dot(a0) < 0.0) out.direction = -out.direction;
    return out;
}

Eigen::Vector3d screw_axis_point(const std::vector<Eigen::Matrix3d>& R,
                                 const std::vector<Eigen::Vector3d>& t,
                                 const Eigen::Vector3d& direction, const Eigen::Vector3d& near,
                                 double gate) {
    // Rows (I - R_t) p = t_t, plus a . p = a . near to fix the point along the axis. A frame
    // whose pose estimate failed (a door seen edge-on, a RANSAC fit on the wrong features)
    // moves the axis point by its whole error; such frames are dropped in rounds: residual
    // |(I - R_t) p - t_t| (how far the axis point moves under M_t) beyond `gate` and beyond
    // three times the median residual.
    const size_t n = R.size();
    if (n == 0) return near;
    std::vector<bool> use(n, true);
    Eigen::Vector3d p = near;
    for (int round = 0; round < 4; ++round) {
        Eigen::Index rows = 0;
        for (bool u : use) rows += u ? 3 : 0;
        Eigen::MatrixXd A(rows + 1, 3);
        Eigen::VectorXd b(rows + 1);
        Eigen::Index r = 0;
        for (size_t k = 0; k < n; ++k) {
            if (!use[k]) continue;
            A.block<3, 3>(r, 0) = Eigen::Matrix3d::Identity() - R[k];
            b.segment<3>(r) = t[k];
            r += 3;
        }
        A.row(rows) = direction.transpose();
        b(rows) = direction.dot(near);
        p = A.colPivHouseholderQr().solve(b);
        if (!(gate > 0.0)) break;
        std::vector<double> residual(n);
        for (size_t k = 0; k < n; ++k)
            residual[k] = ((Eigen::Matrix3d::Identity() - R[k]) * p - t[k]).norm();
        std::vector<double> sorted = residual;
        std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(n / 2), sorted.end());
        const double limit = std::max(gate, 3.0 * sorted[n / 2]);
        bool changed = false;
        size_t kept = 0;
        for (size_t k = 0; k < n; ++k) {
            const bool u = residual[k] <= limit;
            changed = changed || u != use[k];
            use[k] = u;
            kept += u ? 1 : 0;
        }
        if (!changed || kept < 2) break;
    }
    return p;
}

}  // namespace articulate::kinematics::detail
