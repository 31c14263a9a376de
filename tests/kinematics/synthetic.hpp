#pragma once
// Exact synthetic joint motion and a Kinect-style noise model for the kinematics tests.
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "articulate/core/trajectory.hpp"

namespace articulate::test {

using Traj = std::vector<Eigen::Vector3d>;
constexpr double kDeg = 3.14159265358979323846 / 180.0;

/// Rotation by theta about the line through p with direction a, as a pose.
inline Pose rotation_about(const Eigen::Vector3d& a, const Eigen::Vector3d& p, double theta) {
    Pose M = Pose::Identity();
    M.linear() = Eigen::AngleAxisd(theta, a.normalized()).toRotationMatrix();
    M.translation() = p - M.linear() * p;
    return M;
}

inline Pose translation_along(const Eigen::Vector3d& a, double q) {
    Pose M = Pose::Identity();
    M.translation() = q * a.normalized();
    return M;
}

/// Per frame motion M_t applied to each feature: x_i(t) = M_t x_i(0).
inline std::vector<Traj> apply_motion(
    const std::vector<Eigen::Vector3d>& features,
    const std::vector<Pose, Eigen::aligned_allocator<Pose>>& motion) {
    std::vector<Traj> out;
    for (const auto& x : features) {
        Traj t;
        for (const Pose& M : motion) t.push_back(M * x);
        out.push_back(std::move(t));
    }
    return out;
}

inline std::vector<double> linspace(double a, double b, int n) {
    std::vector<double> v;
    for (int i = 0; i < n; ++i) v.push_back(a + (b - a) * i / std::max(n - 1, 1));
    return v;
}

/// Features spread over a door-like plane patch: width along u, height along v, from corner c.
inline std::vector<Eigen::Vector3d> patch(const Eigen::Vector3d& c, const Eigen::Vector3d& u,
                                          const Eigen::Vector3d& v, int n, std::mt19937& rng) {
    std::uniform_real_distribution<double> s(0.0, 1.0);
    std::vector<Eigen::Vector3d> p;
    for (int i = 0; i < n; ++i) p.push_back(c + s(rng) * u + s(rng) * v);
    return p;
}

/// Kinect-style measurement of a camera-frame point (Katz 2013; docs/sim.md): disparity
/// d = f b / z with f = 575 px, b = 0.075 m, jittered by sigma_px and quantised to 1/8 px (about
/// 1.5 cm depth steps at 2 m); the pixel jittered by 0.3 px; the point back-projected on its ray.
inline Eigen::Vector3d kinect_measure(const Eigen::Vector3d& x, std::mt19937& rng,
                                      double sigma_px = 0.0625) {
    constexpr double f = 575.0, b = 0.075;
    std::normal_distribution<double> jitter(0.0, sigma_px), pix(0.0, 0.3);
    const double d = std::round((f * b / x.z() + jitter(rng)) * 8.0) / 8.0;
    const double z = f * b / d;
    const double u = f * x.x() / x.z() + pix(rng), v = f * x.y() / x.z() + pix(rng);
    return Eigen::Vector3d(u * z / f, v * z / f, z);
}

inline std::vector<Traj> kinect_measure(const std::vector<Traj>& in, std::mt19937& rng) {
    std::vector<Traj> out = in;
    for (auto& t : out)
        for (auto& p : t) p = kinect_measure(p, rng);
    return out;
}

/// Distance between two lines (point, unit direction); for parallel lines the offset.
inline double line_distance(const Eigen::Vector3d& p1, const Eigen::Vector3d& a1,
                            const Eigen::Vector3d& p2, const Eigen::Vector3d& a2) {
    const Eigen::Vector3d n = a1.cross(a2);
    if (n.norm() < 1e-12) return (p2 - p1 - a1.dot(p2 - p1) * a1).norm();
    return std::abs((p2 - p1).dot(n.normalized()));
}

/// Axis position error as docs/eval.md defines it: distance from the true axis point nearest the
/// body's centroid to the estimated axis line.
inline double axis_position_error(const Eigen::Vector3d& p_true, const Eigen::Vector3d& a_true,
                                  const Eigen::Vector3d& p_est, const Eigen::Vector3d& a_est,
                                  const Eigen::Vector3d& centroid) {
    const Eigen::Vector3d at = a_true.normalized(), ae = a_est.normalized();
    const Eigen::Vector3d q = p_true + at.dot(centroid - p_true) * at;
    const Eigen::Vector3d d = q - p_est;
    return (d - ae.dot(d) * ae).norm();
}

inline double axis_angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) / kDeg;
}

}  // namespace articulate::test
