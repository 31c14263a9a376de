#include "articulate/core/se3.hpp"

#include <cmath>
#include <stdexcept>

namespace articulate {

namespace {
// Below this angle [rad] the closed forms lose precision; second-order Taylor terms are used.
constexpr double kSmallAngle = 1e-8;

// Left Jacobian of SO(3) and its inverse (Barfoot, eq. 7.77 and 7.78).
Eigen::Matrix3d left_jacobian(const Eigen::Vector3d& w) {
    const double theta = w.norm();
    const Eigen::Matrix3d W = hat(w);
    if (theta < kSmallAngle) return Eigen::Matrix3d::Identity() + 0.5 * W;
    const double t2 = theta * theta;
    return Eigen::Matrix3d::Identity() + (1.0 - std::cos(theta)) / t2 * W +
           (theta - std::sin(theta)) / (t2 * theta) * W * W;
}

Eigen::Matrix3d left_jacobian_inverse(const Eigen::Vector3d& w) {
    const double theta = w.norm();
    const Eigen::Matrix3d W = hat(w);
    if (theta < kSmallAngle) return Eigen::Matrix3d::Identity() - 0.5 * W;
    const double half = 0.5 * theta;
    const double cot_term = (1.0 - half * std::cos(half) / std::sin(half)) / (theta * theta);
    return Eigen::Matrix3d::Identity() - 0.5 * W + cot_term * W * W;
}
}  // namespace

Eigen::Matrix3d hat(const Eigen::Vector3d& w) {
    Eigen::Matrix3d W;
    W << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
    return W;
}

Eigen::Matrix3d so3_exp(const Eigen::Vector3d& w) {
    const double theta = w.norm();
    if (theta < kSmallAngle) return Eigen::Matrix3d::Identity() + hat(w);
    return Eigen::AngleAxisd(theta, w / theta).toRotationMatrix();
}

Eigen::Vector3d so3_log(const Eigen::Matrix3d& R) {
    // Eigen's AngleAxis handles the angle-near-pi case through the symmetric part of R.
    const Eigen::AngleAxisd aa(R);
    double angle = aa.angle();
    Eigen::Vector3d axis = aa.axis();
    if (angle > M_PI) {
        angle = 2.0 * M_PI - angle;
        axis = -axis;
    }
    if (angle < kSmallAngle) {
        // vee of the antisymmetric part: exact to first order.
        return 0.5 * Eigen::Vector3d(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
    }
    return angle * axis;
}

Pose se3_exp(const Vector6d& xi) {
    const Eigen::Vector3d v = xi.head<3>();
    const Eigen::Vector3d w = xi.tail<3>();
    Pose T = Pose::Identity();
    T.linear() = so3_exp(w);
    T.translation() = left_jacobian(w) * v;
    return T;
}

Vector6d se3_log(const Pose& T) {
    const Eigen::Vector3d w = so3_log(T.linear());
    Vector6d xi;
    xi.head<3>() = left_jacobian_inverse(w) * T.translation();
    xi.tail<3>() = w;
    return xi;
}

Pose compose(const Pose& T_a_b, const Pose& T_b_c) { return T_a_b * T_b_c; }

Pose inverse(const Pose& T_a_b) {
    Pose T_b_a = Pose::Identity();
    T_b_a.linear() = T_a_b.linear().transpose();
    T_b_a.translation() = -(T_b_a.linear() * T_a_b.translation());
    return T_b_a;
}

Pose interpolate(const Pose& T0, const Pose& T1, double s) {
    return T0 * se3_exp(s * se3_log(inverse(T0) * T1));
}

double rotation_angle(const Eigen::Matrix3d& R) {
    // acos of the trace is ill-conditioned near 0 and pi; atan2 of sin and cos is not.
    const double c = 0.5 * (R.trace() - 1.0);
    const Eigen::Vector3d axis_sin(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
    return std::atan2(0.5 * axis_sin.norm(), c);
}

double translation_distance(const Pose& a, const Pose& b) {
    return (a.translation() - b.translation()).norm();
}

double rotation_distance(const Pose& a, const Pose& b) {
    return rotation_angle(a.linear().transpose() * b.linear());
}

std::array<double, 16> to_row_major(const Pose& T) {
    std::array<double, 16> m{};
    const Eigen::Matrix4d M = T.matrix();
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) m[static_cast<size_t>(4 * r + c)] = M(r, c);
    return m;
}

Pose from_row_major(const std::array<double, 16>& m) {
    Eigen::Matrix4d M;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) M(r, c) = m[static_cast<size_t>(4 * r + c)];
    const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
    if (!M.allFinite() || (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-4 ||
        R.determinant() < 0.0 || (M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9) {
        throw std::invalid_argument("matrix is not a rigid transform");
    }
    Pose T = Pose::Identity();
    // Re-orthonormalise so that stored rounding does not accumulate in compositions.
    T.linear() = Eigen::Quaterniond(R).normalized().toRotationMatrix();
    T.translation() = M.topRightCorner<3, 1>();
    return T;
}

}  // namespace articulate
