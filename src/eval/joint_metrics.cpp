#include "articulate/eval/joint_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace articulate::eval {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kRadToDeg = 180.0 / M_PI;

}  // namespace

double axis_angle_error_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const double na = a.norm(), nb = b.norm();
    if (!(na > 0.0) || !(nb > 0.0)) return kNaN;
    // acos is ill-conditioned near 1; atan2 of |a x b| and |a . b| gives the same angle exactly.
    const double c = std::abs(a.dot(b)) / (na * nb);
    const double s = a.cross(b).norm() / (na * nb);
    return std::atan2(s, c) * kRadToDeg;
}

double axis_position_error(const Eigen::Vector3d& estimated_origin,
                           const Eigen::Vector3d& estimated_axis,
                           const Eigen::Vector3d& true_origin, const Eigen::Vector3d& true_axis,
                           const Eigen::Vector3d& centroid) {
    if (!(estimated_axis.norm() > 0.0) || !(true_axis.norm() > 0.0)) return kNaN;
    const Eigen::Vector3d u = true_axis.normalized();
    // The point of the true axis nearest the body: where the axis matters for the motion.
    const Eigen::Vector3d p = true_origin + u * u.dot(centroid - true_origin);
    const Eigen::Vector3d e = estimated_axis.normalized();
    const Eigen::Vector3d d = p - estimated_origin;
    return (d - e * e.dot(d)).norm();
}

ValueError joint_value_error(const std::vector<double>& estimated,
                             const Eigen::Vector3d& estimated_axis,
                             const std::vector<double>& truth, const Eigen::Vector3d& true_axis,
                             JointType type) {
    ValueError out;
    out.rmse = kNaN;
    const size_t n = std::min(estimated.size(), truth.size());
    // Relative to the first frame with both values: an estimate has none before its child's
    // first pose (a lid that comes into view late), and is scored from there on.
    const auto known = [&](size_t t) {
        return std::isfinite(estimated[t]) && std::isfinite(truth[t]);
    };
    size_t t0 = 0;
    while (t0 < n && !known(t0)) ++t0;
    if (t0 == n) return out;
    out.first_frame = static_cast<int>(t0);
    out.sign_flipped = estimated_axis.dot(true_axis) < 0.0;
    const double sign = out.sign_flipped ? -1.0 : 1.0;
    const double unit = type == JointType::Revolute ? kRadToDeg : 1000.0;
    double sum = 0.0;
    for (size_t t = t0; t < n; ++t) {
        if (!known(t)) continue;
        const double e = sign * (estimated[t] - estimated[t0]) - (truth[t] - truth[t0]);
        sum += e * e;
        ++out.frames;
    }
    if (out.frames > 0) out.rmse = std::sqrt(sum / out.frames) * unit;
    return out;
}

}  // namespace articulate::eval
