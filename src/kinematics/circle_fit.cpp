#include "articulate/kinematics/circle_fit.hpp"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace articulate::kinematics {

namespace {

using Points = std::vector<Eigen::Vector3d>;

/// Squared distance to the circle (no square roots beyond the radial one: this is the RANSAC loop).
double squared_distance(const Circle3& c, const Eigen::Vector3d& x) {
    const Eigen::Vector3d d = x - c.centre;
    const double h = c.normal.dot(d);
    const double rho = std::sqrt(std::max(d.squaredNorm() - h * h, 0.0));
    return h * h + (rho - c.radius) * (rho - c.radius);
}

int inliers_of(const Points& points, const Circle3& c, double threshold, std::vector<bool>& mask) {
    int n = 0;
    const double t2 = threshold * threshold;
    for (size_t i = 0; i < points.size(); ++i) {
        mask[i] = points[i].allFinite() && squared_distance(c, points[i]) <= t2;
        n += mask[i] ? 1 : 0;
    }
    return n;
}

std::vector<size_t> selected(const std::vector<bool>& mask) {
    std::vector<size_t> idx;
    for (size_t i = 0; i < mask.size(); ++i)
        if (mask[i]) idx.push_back(i);
    return idx;
}

/// Plane by SVD of the centred points, then the Kasa algebraic circle in that plane:
/// x^2 + y^2 + D x + E y + F = 0 is linear in (D, E, F).
std::optional<Circle3> algebraic_fit(const Points& points, const std::vector<size_t>& idx) {
    if (idx.size() < 3) return std::nullopt;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (size_t i : idx) mean += points[i];
    mean /= static_cast<double>(idx.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (size_t i : idx) cov += (points[i] - mean) * (points[i] - mean).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    const Eigen::Vector3d n = eig.eigenvectors().col(0);
    const Eigen::Vector3d u = eig.eigenvectors().col(2);
    const Eigen::Vector3d v = n.cross(u);
    Eigen::MatrixXd A(static_cast<Eigen::Index>(idx.size()), 3);
    Eigen::VectorXd b(static_cast<Eigen::Index>(idx.size()));
    for (size_t k = 0; k < idx.size(); ++k) {
        const Eigen::Vector3d d = points[idx[k]] - mean;
        const double x = u.dot(d), y = v.dot(d);
        A.row(static_cast<Eigen::Index>(k)) << x, y, 1.0;
        b(static_cast<Eigen::Index>(k)) = -(x * x + y * y);
    }
    const Eigen::Vector3d s = A.colPivHouseholderQr().solve(b);
    const double cx = -s(0) / 2.0, cy = -s(1) / 2.0;
    const double r2 = cx * cx + cy * cy - s(2);
    if (!(r2 > 0.0) || !std::isfinite(r2)) return std::nullopt;
    return Circle3{mean + cx * u + cy * v, n, std::sqrt(r2)};
}

/// Geometric residual of one point: offset from the circle's plane and from its radius.
struct CircleResidual {
    explicit CircleResidual(const Eigen::Vector3d& x) : x_(x) {}
    template <typename T>
    bool operator()(const T* c, const T* n, const T* r, T* res) const {
        const T d[3] = {T(x_(0)) - c[0], T(x_(1)) - c[1], T(x_(2)) - c[2]};
        const T h = d[0] * n[0] + d[1] * n[1] + d[2] * n[2];
        const T p[3] = {d[0] - h * n[0], d[1] - h * n[1], d[2] - h * n[2]};
        const T rho = ceres::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2] + T(1e-18));
        res[0] = h;
        res[1] = rho - r[0];
        return true;
    }
    Eigen::Vector3d x_;
};

Circle3 geometric_refine(const Points& points, const std::vector<size_t>& idx, const Circle3& init,
                         const CircleFitConfig& config) {
    double c[3] = {init.centre.x(), init.centre.y(), init.centre.z()};
    double n[3] = {init.normal.x(), init.normal.y(), init.normal.z()};
    double r = init.radius;
    ceres::Problem::Options popts;
    ceres::Problem problem(popts);
    const size_t step = std::max<size_t>(
        1, idx.size() / static_cast<size_t>(std::max(config.max_refine_points, 3)));
    // Huber at the noise level (a third of the inlier threshold) keeps near-outliers harmless.
    const double scale = config.inlier_threshold / 3.0;
    for (size_t k = 0; k < idx.size(); k += step)
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<CircleResidual, 2, 3, 3, 1>(
                                     new CircleResidual(points[idx[k]])),
                                 new ceres::HuberLoss(scale), c, n, &r);
    problem.SetManifold(n, new ceres::SphereManifold<3>());
    ceres::Solver::Options options;
    options.linear_solver_type = ceres::DENSE_QR;
    options.max_num_iterations = 30;
    options.logging_type = ceres::SILENT;
    options.num_threads = 1;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    Circle3 out{Eigen::Vector3d(c[0], c[1], c[2]), Eigen::Vector3d(n[0], n[1], n[2]).normalized(),
                std::abs(r)};
    if (!summary.IsSolutionUsable() || !out.centre.allFinite() || !out.normal.allFinite())
        return init;
    return out;
}

/// Angle covered by the points around the circle: 2 pi minus the largest angular gap.
double arc_angle_of(const Points& points, const std::vector<size_t>& idx, const Circle3& c) {
    const Eigen::Vector3d u = c.normal.unitOrthogonal();
    const Eigen::Vector3d v = c.normal.cross(u);
    std::vector<Eigen::Vector2d> in_plane;
    in_plane.reserve(idx.size());
    for (size_t i : idx) {
        const Eigen::Vector3d d = points[i] - c.centre;
        in_plane.emplace_back(u.dot(d), v.dot(d));
    }
    return swept_angle(in_plane);
}

/// A stand-in for the direction angle of (x, y) != 0 in [0, 2 pi) that needs no atan2 (the
/// "diamond angle"): in [0, 4), 0 along +x, 1 along +y, 2 along -x, 3 along -y, and strictly
/// increasing with the angle in between (y / (|x| + |y|) per quadrant). Half a turn adds 2.
double diamond_angle(double x, double y) {
    if (y >= 0.0) return x >= 0.0 ? y / (x + y) : 1.0 - x / (y - x);
    return x < 0.0 ? 2.0 - y / (-x - y) : 3.0 + x / (x - y);
}

}  // namespace

// The directions are sorted by their diamond angles and the gaps between neighbours compared by
// the diamond angles of the turns from one to the next (their dot and cross products): one
// atan2, for the largest gap, instead of one per vector (the revolute hypothesis takes this
// for every trajectory; atan2 was 5 % of the joint stage's instructions).
double swept_angle(const std::vector<Eigen::Vector2d>& v) {
    constexpr double kTwoPi = 2.0 * std::numbers::pi;
    if (v.size() < 2) return 0.0;
    struct Direction {
        double key;
        Eigen::Vector2d d;
    };
    std::vector<Direction> dirs;
    dirs.reserve(v.size());
    for (const Eigen::Vector2d& x : v) {
        const Eigen::Vector2d d = x.x() == 0.0 && x.y() == 0.0 ? Eigen::Vector2d(1.0, 0.0) : x;
        dirs.push_back({diamond_angle(d.x(), d.y()), d});
    }
    std::sort(dirs.begin(), dirs.end(),
              [](const Direction& a, const Direction& b) { return a.key < b.key; });
    if (dirs.front().key == dirs.back().key) return 0.0;  // one direction: the gap is the circle
    // The turn from a to its successor b, as a diamond angle of (dot, cross). Keys less than 2
    // apart mean a turn under half a circle (half a turn adds 2 to the key), more than 2 apart
    // one over it; a cross product of the other sign is rounding, between directions a turn of
    // nearly nothing or nearly the full circle apart (keys under 1 or over 3 apart) or nearly
    // opposite ones (where the diamond angle of (dot, cross) is right either way).
    const auto cross_of = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
        return a.x() * b.y() - a.y() * b.x();
    };
    const auto turn = [&cross_of](const Direction& a, const Direction& b, double key_step) {
        const double cross = cross_of(a.d, b.d);
        if (key_step < 1.0 && cross < 0.0) return 0.0;
        if (key_step > 3.0 && cross >= 0.0) return 4.0;
        return diamond_angle(a.d.dot(b.d), cross);
    };
    size_t best = dirs.size() - 1;  // the gap from dirs[best] to its successor, wrapping around
    double best_turn = turn(dirs.back(), dirs.front(), dirs.front().key + 4.0 - dirs.back().key);
    for (size_t k = 0; k + 1 < dirs.size(); ++k) {
        const double t = turn(dirs[k], dirs[k + 1], dirs[k + 1].key - dirs[k].key);
        if (t > best_turn) {
            best_turn = t;
            best = k;
        }
    }
    if (best_turn >= 4.0) return 0.0;  // a gap of the whole circle but for rounding
    const Eigen::Vector2d& a = dirs[best].d;
    const Eigen::Vector2d& b = dirs[(best + 1) % dirs.size()].d;
    double gap = std::atan2(cross_of(a, b), a.dot(b));
    if (gap < 0.0) gap += kTwoPi;
    return kTwoPi - gap;
}

double Circle3::distance(const Eigen::Vector3d& x) const {
    return std::sqrt(squared_distance(*this, x));
}

std::optional<Circle3> circle_through(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                      const Eigen::Vector3d& c) {
    // Circumcentre from the barycentric formula in terms of the edge vectors.
    const Eigen::Vector3d ab = b - a, ac = c - a;
    const Eigen::Vector3d n = ab.cross(ac);
    const double n2 = n.squaredNorm();
    if (n2 < 1e-18 * ab.squaredNorm() * ac.squaredNorm() || n2 == 0.0) return std::nullopt;
    const Eigen::Vector3d to_centre =
        (ac.squaredNorm() * n.cross(ab) + ab.squaredNorm() * ac.cross(n)) / (2.0 * n2);
    return Circle3{a + to_centre, n.normalized(), to_centre.norm()};
}

CircleFitResult fit_circle(const Points& points, const CircleFitConfig& config) {
    CircleFitResult result;
    std::vector<size_t> valid;
    for (size_t i = 0; i < points.size(); ++i)
        if (points[i].allFinite()) valid.push_back(i);
    if (valid.size() < 3) {
        result.message = "fewer than three points";
        return result;
    }
    std::mt19937 rng(static_cast<std::mt19937::result_type>(config.seed));
    std::uniform_int_distribution<size_t> pick(0, valid.size() - 1);
    std::vector<bool> mask(points.size()), best(points.size());
    int best_count = -1;
    // Adaptive number of samples (Hartley & Zisserman, Sec. 4.7.1) for a 99 % chance of one
    // all-inlier triple.
    int needed = config.ransac_iterations;
    for (int it = 0; it < needed; ++it) {
        std::array<size_t, 3> s{valid[pick(rng)], valid[pick(rng)], valid[pick(rng)]};
        const auto c = circle_through(points[s[0]], points[s[1]], points[s[2]]);
        if (!c) continue;
        const int count = inliers_of(points, *c, config.inlier_threshold, mask);
        if (count > best_count) {
            best_count = count;
            best = mask;
            const double w = static_cast<double>(count) / static_cast<double>(valid.size());
            const double p_good = w * w * w;
            const double k = p_good >= 1.0
                                 ? 1.0
                                 : std::ceil(std::log(0.01) / std::log1p(-std::max(p_good, 1e-12)));
            needed = static_cast<int>(std::min(k, static_cast<double>(config.ransac_iterations)));
        }
    }
    if (best_count < 3) {
        result.message = "no circle through three of the points (collinear or coincident)";
        return result;
    }
    std::optional<Circle3> circle = algebraic_fit(points, selected(best));
    if (!circle) {
        result.message = "algebraic circle fit failed (points on a line)";
        return result;
    }
    // Re-select inliers of the least-squares circle, then refine geometrically.
    inliers_of(points, *circle, config.inlier_threshold, mask);
    if (selected(mask).size() >= 3) best = mask;
    if (config.refine) {
        circle = geometric_refine(points, selected(best), *circle, config);
        inliers_of(points, *circle, config.inlier_threshold, mask);
        if (selected(mask).size() >= 3) best = mask;
    }
    const std::vector<size_t> idx = selected(best);
    double sq = 0.0;
    for (size_t i : idx) sq += std::pow(circle->distance(points[i]), 2);
    result.ok = true;
    result.circle = *circle;
    result.num_inliers = static_cast<int>(idx.size());
    result.rms = std::sqrt(sq / std::max<size_t>(idx.size(), 1));
    result.arc_angle = arc_angle_of(points, idx, *circle);
    result.inliers = std::move(best);
    result.message = "ok";
    return result;
}

}  // namespace articulate::kinematics
