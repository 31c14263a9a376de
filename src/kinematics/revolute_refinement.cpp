#include "revolute_refinement.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "articulate/motion/rigid_fit.hpp"

namespace articulate::kinematics::detail {

namespace {

/// One observation: trajectory, slot of its frame among the angles solved for (-1: the anchor
/// frame, whose angle is held), the point, and its index among the trajectory's points.
struct Obs {
    size_t traj;
    int slot;
    Eigen::Vector3d y;
    size_t index;
};

/// The alternations of the free-motion test (hinge_residuals, drift_residuals) stop after this
/// many rounds or once a round lowers the robust cost by less than this share: the test asks
/// which model wins by tens of BIC units, not the last digit of either.
constexpr int kAlternations = 6;
constexpr double kSettled = 1e-3;

using Poses = std::vector<Pose, Eigen::aligned_allocator<Pose>>;

/// The index of o's frame among `frames` poses: its slot, the anchor frame last.
size_t frame_index(const Obs& o, size_t frames) {
    return o.slot < 0 ? frames - 1 : static_cast<size_t>(o.slot);
}

/// y - T_f x_i of every observation, squared [m^2].
std::vector<double> squared_residuals(const std::vector<Obs>& obs, const Poses& T,
                                      const std::vector<Eigen::Vector3d>& x) {
    std::vector<double> e2(obs.size());
    for (size_t u = 0; u < obs.size(); ++u)
        e2[u] = (obs[u].y - T[frame_index(obs[u], T.size())] * x[obs[u].traj]).squaredNorm();
    return e2;
}

/// The Cauchy weights w of the residuals under the poses T (scaled by s2 = 1 / sigma^2, loss
/// scale c2), and the robust cost; with `exact` false the reweighted squares sum w s instead,
/// enough to see a reweighted least-squares alternation settle (each of its rounds lowers the
/// robust cost) without a logarithm per observation.
double cauchy_weights(const std::vector<Obs>& obs, const Poses& T,
                      const std::vector<Eigen::Vector3d>& x, double s2, double c2, bool exact,
                      std::vector<double>& w) {
    w.resize(obs.size());
    double cost = 0.0;
    for (size_t u = 0; u < obs.size(); ++u) {
        const double s =
            s2 * (obs[u].y - T[frame_index(obs[u], T.size())] * x[obs[u].traj]).squaredNorm();
        w[u] = 1.0 / (1.0 + s / c2);
        cost += exact ? c2 * std::log1p(s / c2) : w[u] * s;
    }
    return cost;
}

/// Every trajectory's point: the weighted mean of its observations mapped back by the poses
/// (obs[first[i] .. first[i + 1]) are trajectory i's).
void points_from_poses(const std::vector<Obs>& obs, const std::vector<size_t>& first,
                       const std::vector<double>& w, const Poses& T,
                       std::vector<Eigen::Vector3d>& x) {
    Poses T_inverse(T.size());
    for (size_t f = 0; f < T.size(); ++f) T_inverse[f] = T[f].inverse();
    for (size_t i = 0; i + 1 < first.size(); ++i) {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        double ws = 0.0;
        for (size_t u = first[i]; u < first[i + 1]; ++u) {
            sum += w[u] * (T_inverse[frame_index(obs[u], T.size())] * obs[u].y);
            ws += w[u];
        }
        if (ws > 0.0) x[i] = sum / ws;
    }
}

/// The turn by theta about the line through p along the unit a.
Pose turn_about(const Eigen::Vector3d& a, const Eigen::Vector3d& p, double theta) {
    Pose H = Pose::Identity();
    H.linear() = Eigen::AngleAxisd(theta, a).toRotationMatrix();
    H.translation() = p - H.linear() * p;
    return H;
}

/// The hinge's residuals after the same kind of alternation as drift_residuals, with
/// the axis (a, p) held: every frame's angle in closed form (the weighted least-squares turn
/// about the axis, atan2 of the summed sine and cosine terms), then the points' weighted means.
/// The Levenberg-Marquardt steps of the refinement move an angle little when the Cauchy loss has
/// all but discounted its frame (the angle it started from was far off); the free model's
/// per-frame Kabsch fits would not be held back so, and the comparison would favour it for the
/// optimizer's sake, not the data's. theta: the angle per frame (index as frame_index); x: the
/// points at angle 0; both left at the solution, and H at its poses. Returns the squared
/// residual of every observation [m^2].
std::vector<double> hinge_residuals(const std::vector<Obs>& obs, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& p, const std::vector<double>& theta0,
                                    std::vector<Eigen::Vector3d>& x,
                                    const std::vector<size_t>& first, double s2, double c2,
                                    Poses& H) {
    const size_t frames = theta0.size();
    std::vector<double> theta = theta0;
    H.resize(frames);
    const auto poses = [&] {
        for (size_t f = 0; f < frames; ++f) H[f] = turn_about(a, p, theta[f]);
    };
    poses();
    std::vector<double> w;
    double cost = cauchy_weights(obs, H, x, s2, c2, false, w);
    std::vector<double> sc(frames), ss(frames);
    for (int iteration = 0; iteration < kAlternations; ++iteration) {
        // R(theta) q = (a.q) a + cos(theta) q_perp + sin(theta) a x q_perp: the weighted sum of
        // v . R q is maximal at theta = atan2(sum w v . (a x q_perp), sum w v . q_perp).
        std::fill(sc.begin(), sc.end(), 0.0);
        std::fill(ss.begin(), ss.end(), 0.0);
        for (size_t u = 0; u < obs.size(); ++u) {
            const size_t f = frame_index(obs[u], frames);
            const Eigen::Vector3d q = x[obs[u].traj] - p, v = obs[u].y - p;
            const Eigen::Vector3d q_perp = q - a.dot(q) * a;
            sc[f] += w[u] * v.dot(q_perp);
            ss[f] += w[u] * v.dot(a.cross(q_perp));
        }
        for (size_t f = 0; f < frames; ++f)
            if (sc[f] != 0.0 || ss[f] != 0.0) theta[f] = std::atan2(ss[f], sc[f]);
        poses();
        points_from_poses(obs, first, w, H, x);
        const double next = cauchy_weights(obs, H, x, s2, c2, false, w);
        const bool settled = !(std::abs(cost - next) > kSettled * cost);
        cost = next;
        if (settled) break;
    }
    return squared_residuals(obs, H, x);
}

/// Degree of the drift polynomial of the free-motion alternative (drift_residuals): its 6 x 3
/// parameters against the hinge's, a cubic's turn and bend cover a push that also turns.
constexpr int kDriftDegree = 3;

/// Coordinates of a small rigid motion D for the drift: the axis times the sine of the angle
/// (the skew part of the rotation: no trigonometry; se3_log and se3_exp took about half of the
/// test's time) and the translation. drift_pose inverts them for angles under 90 deg.
Vector6d drift_coordinates(const Pose& D) {
    const Eigen::Matrix3d& R = D.linear();
    Vector6d c;
    c << 0.5 * (R(2, 1) - R(1, 2)), 0.5 * (R(0, 2) - R(2, 0)), 0.5 * (R(1, 0) - R(0, 1)),
        D.translation();
    return c;
}

Pose drift_pose(const Vector6d& c) {
    const Eigen::Vector3d w = c.head<3>();
    const double s = w.norm();
    Pose D = Pose::Identity();
    if (s > 0.0)
        D.linear() = Eigen::AngleAxisd(std::asin(std::min(s, 1.0)), w / s).toRotationMatrix();
    D.translation() = c.tail<3>();
    return D;
}

/// The free-motion alternative to the hinge (Katz 2013 Sec. IV-D's "else disconnected" made a
/// model of its own, compared by its fit as Sturm 2011 Sec. 4 compares every candidate): the
/// child's pose in every frame is the hinge's, H_f, times a slow drift D(delta(s_f)), delta a
/// polynomial of degree kDriftDegree in the frame's time s_f (scaled to [-1, 1]), one per
/// coordinate of drift_coordinates; its constant term is the points' gauge. A body pushed and
/// turned on the table departs from the best hinge smoothly over the push; a pose of its own in
/// every frame would also take up the per-frame errors that depth quantisation gives a hinged
/// door (about 1 cm steps at 2 m, the same for neighbouring features), and call the door free.
/// Fitted by alternation from the hinge's solution: every frame's pose by a weighted Kabsch fit
/// (Umeyama 1991 with weights, motion::best_rotation; Eigen::umeyama takes none), its departure
/// from the hinge smoothed by the polynomial's weighted least squares, the points' weighted
/// means under the smoothed poses, the weights those of the Cauchy loss at the current
/// residuals. Returns the squared residual of every observation [m^2] in the best state visited.
std::vector<double> drift_residuals(const std::vector<Obs>& obs, const Poses& H,
                                    const std::vector<double>& time, std::vector<Eigen::Vector3d> x,
                                    const std::vector<size_t>& first, double s2, double c2) {
    constexpr int nb = kDriftDegree + 1;
    using Basis = Eigen::Matrix<double, nb, 1>;
    const size_t frames = H.size();
    Poses T = H;  // the smoothed poses
    const auto powers = [](double t) {
        Basis b;
        b(0) = 1.0;
        for (int k = 1; k < nb; ++k) b(k) = b(k - 1) * t;
        return b;
    };
    std::vector<double> w;
    double cost = cauchy_weights(obs, T, x, s2, c2, true, w);
    // The alternation's smoothing step is no exact minimisation: the best state visited is
    // kept, which the hinge itself (no drift, the start) bounds.
    std::vector<double> best = squared_residuals(obs, T, x);
    double best_cost = cost;
    std::vector<double> sw(frames);
    std::vector<Eigen::Vector3d> sx(frames), sy(frames);
    std::vector<Eigen::Matrix3d> sigma(frames);
    std::vector<Vector6d> delta(frames);
    for (int iteration = 0; iteration < kAlternations; ++iteration) {
        // Every frame's own pose: the weighted cross-covariance of the points and observations.
        std::fill(sw.begin(), sw.end(), 0.0);
        std::fill(sx.begin(), sx.end(), Eigen::Vector3d::Zero());
        std::fill(sy.begin(), sy.end(), Eigen::Vector3d::Zero());
        std::fill(sigma.begin(), sigma.end(), Eigen::Matrix3d::Zero());
        for (size_t u = 0; u < obs.size(); ++u) {
            const size_t f = frame_index(obs[u], frames);
            sw[f] += w[u];
            sx[f] += w[u] * x[obs[u].traj];
            sy[f] += w[u] * obs[u].y;
        }
        for (size_t f = 0; f < frames; ++f)
            if (sw[f] > 0.0) {
                sx[f] /= sw[f];
                sy[f] /= sw[f];
            }
        for (size_t u = 0; u < obs.size(); ++u) {
            const size_t f = frame_index(obs[u], frames);
            sigma[f].noalias() += w[u] * (obs[u].y - sy[f]) * (x[obs[u].traj] - sx[f]).transpose();
        }
        // Its departure from the hinge, and the polynomial through the departures.
        Eigen::Matrix<double, nb, nb> A = Eigen::Matrix<double, nb, nb>::Zero();
        Eigen::Matrix<double, nb, 6> b = Eigen::Matrix<double, nb, 6>::Zero();
        for (size_t f = 0; f < frames; ++f) {
            if (!(sw[f] > 0.0)) continue;
            Pose own = Pose::Identity();
            own.linear() = motion::best_rotation(sigma[f]);
            own.translation() = sy[f] - own.linear() * sx[f];
            delta[f] = drift_coordinates(H[f].inverse() * own);
            const Basis basis = powers(time[f]);
            A.noalias() += sw[f] * basis * basis.transpose();
            b.noalias() += sw[f] * basis * delta[f].transpose();
        }
        const Eigen::LDLT<Eigen::Matrix<double, nb, nb>> ldlt(A);
        const Eigen::Matrix<double, nb, 6> coef = ldlt.solve(b);
        if (ldlt.info() != Eigen::Success || !coef.allFinite()) break;
        for (size_t f = 0; f < frames; ++f)
            T[f] = H[f] * drift_pose(coef.transpose() * powers(time[f]));
        points_from_poses(obs, first, w, T, x);
        const double next = cauchy_weights(obs, T, x, s2, c2, true, w);
        if (next < best_cost) {
            best_cost = next;
            best = squared_residuals(obs, T, x);
        }
        const bool settled = !(std::abs(cost - next) > kSettled * cost);
        cost = next;
        if (settled) break;
    }
    return best;
}

}  // namespace

// The model: y = p + R(a, theta_f) (x_i - p) + noise, p = p0 + alpha u0 + beta v0 on the axis
// (the offsets across the initial direction fix the point's free slide along the axis), R by
// Rodrigues' formula; the angle of one frame is held (the common offset of the angles would
// turn every x_i with it). Iteratively reweighted Levenberg-Marquardt on the Cauchy loss, the
// points x_i eliminated by their 3x3 blocks (Schur complement), so that each step solves only
// for the axis and the angles. Ceres solves the same problem (the coaxial-circle refinement
// uses it), and was measured here first: 1.3 ms for 120 observations and 5 iterations, 5 ms
// for 550 and 10, most of it Ceres' preprocessing and Schur solver per problem, against the
// 3 ms budget of clustering and joints together (BENCHMARK.md); the structure below takes
// about 35 us an iteration at 260 observations.
RevoluteRefinement refine_revolute(const std::vector<KeyTrajectory>& trajectories,
                                   const std::vector<double>& angles, const AxisLine& initial,
                                   double noise_sigma, double loss_scale, int max_observations,
                                   bool with_free_motion) {
    RevoluteRefinement out;
    out.axis = initial;
    const Eigen::Vector3d a0 = initial.direction.normalized();
    const Eigen::Vector3d p0 = initial.point;
    if (trajectories.size() < 3 || !a0.allFinite() || !p0.allFinite() || !(noise_sigma > 0.0) ||
        !(loss_scale > 0.0))
        return out;
    Eigen::Matrix<double, 3, 2> uv;
    uv.col(0) = a0.unitOrthogonal();
    uv.col(1) = a0.cross(uv.col(0));

    // Frames with observations and a starting angle; at most max_observations, from every
    // stride-th frame, so that the frames kept still span the whole motion. (Tables indexed by
    // frame rather than maps: this runs for every revolute joint of the tree.)
    const int F = static_cast<int>(angles.size());
    std::vector<int> per_frame(static_cast<size_t>(F), 0);
    for (const KeyTrajectory& t : trajectories) {
        if (t.points.size() != t.frames.size()) return out;
        for (size_t j = 0; j < t.points.size(); ++j) {
            const int f = t.frames[j];
            if (f >= 0 && f < F && t.points[j].allFinite() &&
                std::isfinite(angles[static_cast<size_t>(f)]))
                ++per_frame[static_cast<size_t>(f)];
        }
    }
    std::vector<int> used_frames;
    int total = 0;
    for (int f = 0; f < F; ++f)
        if (per_frame[static_cast<size_t>(f)] > 0) {
            used_frames.push_back(f);
            total += per_frame[static_cast<size_t>(f)];
        }
    if (used_frames.size() < 3 || total < 12) return out;
    const int cap = std::max(max_observations, 12);
    const size_t stride = static_cast<size_t>((total + cap - 1) / cap);
    if (stride > 1) {
        std::vector<int> kept;
        for (size_t k = 0; k < used_frames.size(); k += stride) kept.push_back(used_frames[k]);
        if (kept.size() >= 3) used_frames = std::move(kept);
    }
    // The common offset of the angles is free (it turns every x with it): the best-observed
    // frame keeps its angle.
    int anchor = used_frames.front();
    for (int f : used_frames)
        if (per_frame[static_cast<size_t>(f)] > per_frame[static_cast<size_t>(anchor)]) anchor = f;
    const double anchor_angle = angles[static_cast<size_t>(anchor)];
    std::vector<int> slot(static_cast<size_t>(F), -2);  // -2 unused, -1 the anchor, else slot
    std::vector<Eigen::Matrix3d> back(static_cast<size_t>(F));  // turns frame f back to angle 0
    int K = 0;
    for (int f : used_frames) {
        slot[static_cast<size_t>(f)] = f == anchor ? -1 : K++;
        back[static_cast<size_t>(f)] =
            Eigen::AngleAxisd(-angles[static_cast<size_t>(f)], a0).toRotationMatrix();
    }
    const int G = 4 + K;  // axis tangent (2), axis offset (2), the free angles

    // Observations, and each trajectory's point at angle 0: its observations turned back.
    std::vector<Obs> obs;
    obs.reserve(static_cast<size_t>(total));
    const size_t N = trajectories.size();
    std::vector<Eigen::Vector3d> x(N, Eigen::Vector3d::Zero());
    for (size_t i = 0; i < N; ++i) {
        const KeyTrajectory& t = trajectories[i];
        for (size_t j = 0; j < t.points.size(); ++j) {
            const int f = t.frames[j];
            if (f < 0 || f >= F || slot[static_cast<size_t>(f)] == -2 || !t.points[j].allFinite())
                continue;
            obs.push_back({i, slot[static_cast<size_t>(f)], t.points[j], j});
            x[i] += p0 + back[static_cast<size_t>(f)] * (t.points[j] - p0);
        }
    }
    // Observations are grouped by trajectory: obs[first[i] .. first[i + 1]) are trajectory i's.
    std::vector<size_t> first(N + 1, 0);
    for (const Obs& o : obs) ++first[o.traj + 1];
    for (size_t i = 0; i < N; ++i) first[i + 1] += first[i];
    for (size_t i = 0; i < N; ++i)
        if (first[i + 1] > first[i]) x[i] /= static_cast<double>(first[i + 1] - first[i]);

    Eigen::Vector3d a = a0;
    Eigen::Vector2d ab = Eigen::Vector2d::Zero();
    std::vector<double> th(static_cast<size_t>(K));
    for (int f : used_frames)
        if (slot[static_cast<size_t>(f)] >= 0)
            th[static_cast<size_t>(slot[static_cast<size_t>(f)])] = angles[static_cast<size_t>(f)];
    const double inv_sigma = 1.0 / noise_sigma, s2 = inv_sigma * inv_sigma,
                 c2 = loss_scale * loss_scale;
    // One rotation per frame, not per observation: slot k at index k, the anchor at index K.
    std::vector<Eigen::Matrix3d> R(static_cast<size_t>(K) + 1);
    std::vector<double> cos_of(static_cast<size_t>(K) + 1), sin_of(static_cast<size_t>(K) + 1);
    const auto rotations = [&](const Eigen::Vector3d& axis, const std::vector<double>& angles_now) {
        for (int k = 0; k <= K; ++k) {
            const double t = k < K ? angles_now[static_cast<size_t>(k)] : anchor_angle;
            R[static_cast<size_t>(k)] = Eigen::AngleAxisd(t, axis).toRotationMatrix();
            cos_of[static_cast<size_t>(k)] = std::cos(t);
            sin_of[static_cast<size_t>(k)] = std::sin(t);
        }
    };
    const auto rotation_of = [&](const Obs& o) -> const Eigen::Matrix3d& {
        return R[static_cast<size_t>(o.slot < 0 ? K : o.slot)];
    };
    // The robust cost sum rho(|r|^2), rho(s) = c^2 log(1 + s / c^2) (Cauchy).
    const auto robust_cost = [&](const Eigen::Vector3d& axis, const Eigen::Vector2d& off,
                                 const std::vector<double>& angles_now,
                                 const std::vector<Eigen::Vector3d>& xs) {
        rotations(axis, angles_now);
        const Eigen::Vector3d p = p0 + uv * off;
        double cost = 0.0;
        for (const Obs& o : obs)
            cost += c2 * std::log1p(
                             s2 * (o.y - p - rotation_of(o) * (xs[o.traj] - p)).squaredNorm() / c2);
        return cost;
    };
    double cost = robust_cost(a, ab, th, x);
    double lambda = 1e-4;

    // Normal equations of the reweighted problem. dr/dx_i = -R / sigma, so each point's block
    // is a multiple h_i of the identity, and its cross terms are R^T times the others: A_i
    // (with the axis) and one column per observation (with the observation's angle).
    std::vector<double> h(N);
    std::vector<Eigen::Matrix<double, 3, 4>> A(N);
    std::vector<Eigen::Vector3d> bx(N), col(obs.size());
    Eigen::MatrixXd Hgg(G, G), S(G, G);
    Eigen::VectorXd bg(G), rhs(G);
    for (int iteration = 0; iteration < 20; ++iteration) {
        Eigen::Matrix<double, 3, 2> Ta;
        Ta.col(0) = a.unitOrthogonal();
        Ta.col(1) = a.cross(Ta.col(0));
        rotations(a, th);
        const Eigen::Vector3d p = p0 + uv * ab;
        Hgg.setZero();
        bg.setZero();
        for (size_t i = 0; i < N; ++i) {
            h[i] = 0.0;
            A[i].setZero();
            bx[i].setZero();
        }
        for (size_t o_index = 0; o_index < obs.size(); ++o_index) {
            const Obs& o = obs[o_index];
            const size_t f = static_cast<size_t>(o.slot < 0 ? K : o.slot);
            const Eigen::Matrix3d& Rf = R[f];
            const Eigen::Vector3d q = x[o.traj] - p;
            const Eigen::Vector3d Rq = Rf * q;
            const Eigen::Vector3d e = o.y - p - Rq;                    // r = e / sigma
            const double ws = s2 / (1.0 + s2 * e.squaredNorm() / c2);  // Cauchy weight / sigma^2
            // Jacobians of r times sigma, -d(p + Rq), the direction's along the tangent plane
            // of the unit sphere.
            const double c = cos_of[f], sn = sin_of[f], aq = a.dot(q);
            // d(Rq)/da t = -sin q x t + (1 - cos)((a.q) t + (q.t) a), for the tangents t.
            Eigen::Matrix<double, 3, 4> Jaxis;  // sigma * dr/d(axis)
            for (int j = 0; j < 2; ++j) {
                const Eigen::Vector3d t = Ta.col(j);
                Jaxis.col(j) = sn * q.cross(t) - (1.0 - c) * (aq * t + q.dot(t) * a);
            }
            Jaxis.rightCols<2>().noalias() = Rf * uv - uv;
            const Eigen::Vector3d Jt = -a.cross(Rq);  // sigma * dr/dtheta
            const size_t i = o.traj;
            h[i] += ws;
            bx[i].noalias() -= ws * (Rf.transpose() * e);
            A[i].noalias() -= ws * (Rf.transpose() * Jaxis);
            Hgg.topLeftCorner<4, 4>().noalias() += ws * (Jaxis.transpose() * Jaxis);
            bg.head<4>().noalias() += ws * (Jaxis.transpose() * e);
            if (o.slot >= 0) {
                const int k = 4 + o.slot;
                col[o_index] = -ws * (Rf.transpose() * Jt);
                const Eigen::Vector4d cross_term = ws * (Jaxis.transpose() * Jt);
                Hgg.block<4, 1>(0, k) += cross_term;
                Hgg.block<1, 4>(k, 0) += cross_term.transpose();
                Hgg(k, k) += ws * Jt.squaredNorm();
                bg(k) += ws * Jt.dot(e);
            }
        }
        // Levenberg-Marquardt steps on the Schur complement; a step is kept if it lowers the
        // robust cost, else the damping grows.
        bool improved = false;
        for (int attempt = 0; attempt < 8 && !improved; ++attempt) {
            // Marquardt's scaling with a floor (as Ceres' min_lm_diagonal): an axis parameter
            // without curvature gets no step rather than an arbitrary one.
            S = Hgg;
            for (int k = 0; k < G; ++k) S(k, k) += lambda * std::max(Hgg(k, k), 1e-6);
            rhs = bg;
            for (size_t i = 0; i < N; ++i) {
                if (first[i + 1] == first[i] || !(h[i] > 0.0)) continue;
                const double inv_h = 1.0 / (h[i] * (1.0 + lambda));
                S.topLeftCorner<4, 4>().noalias() -= inv_h * (A[i].transpose() * A[i]);
                rhs.head<4>().noalias() -= inv_h * (A[i].transpose() * bx[i]);
                for (size_t u = first[i]; u < first[i + 1]; ++u) {
                    if (obs[u].slot < 0) continue;
                    const int k = 4 + obs[u].slot;
                    const Eigen::Vector4d Ac = inv_h * (A[i].transpose() * col[u]);
                    S.block<4, 1>(0, k) -= Ac;
                    S.block<1, 4>(k, 0) -= Ac.transpose();
                    rhs(k) -= inv_h * col[u].dot(bx[i]);
                    for (size_t v = first[i]; v < first[i + 1]; ++v)
                        if (obs[v].slot >= 0) S(k, 4 + obs[v].slot) -= inv_h * col[u].dot(col[v]);
                }
            }
            const Eigen::LDLT<Eigen::MatrixXd> ldlt(S);
            const Eigen::VectorXd dg = -ldlt.solve(rhs);
            if (ldlt.info() != Eigen::Success || !dg.allFinite()) {
                lambda *= 10.0;
                continue;
            }
            const Eigen::Vector3d a_new = (a + Ta * dg.head<2>()).normalized();
            const Eigen::Vector2d ab_new = ab + dg.segment<2>(2);
            std::vector<double> th_new = th;
            for (int k = 0; k < K; ++k) th_new[static_cast<size_t>(k)] += dg(4 + k);
            std::vector<Eigen::Vector3d> x_new = x;
            for (size_t i = 0; i < N; ++i) {
                if (first[i + 1] == first[i] || !(h[i] > 0.0)) continue;
                Eigen::Vector3d g = bx[i] + A[i] * dg.head<4>();
                for (size_t u = first[i]; u < first[i + 1]; ++u)
                    if (obs[u].slot >= 0) g += col[u] * dg(4 + obs[u].slot);
                x_new[i] -= g / (h[i] * (1.0 + lambda));
            }
            const double cost_new = robust_cost(a_new, ab_new, th_new, x_new);
            if (cost_new < cost) {
                improved = true;
                // Converged once a step moves the axis by less than a fortieth of the accuracy
                // asked of it (2 deg, 1 cm): 0.05 deg and 0.25 mm.
                const bool settled = std::acos(std::min(1.0, std::abs(a.dot(a_new)))) < 8.7e-4 &&
                                     (uv * (ab_new - ab)).norm() < 2.5e-4;
                a = a_new;
                ab = ab_new;
                th = std::move(th_new);
                x = std::move(x_new);
                cost = cost_new;
                lambda = std::max(lambda / 10.0, 1e-9);
                if (settled) iteration = 20;
            } else {
                lambda *= 10.0;
            }
        }
        if (!improved) break;
    }
    const AxisLine refined{a, p0 + uv * ab};
    if (!refined.direction.allFinite() || !refined.point.allFinite()) return out;
    out.ok = true;
    out.axis = refined;
    if (out.axis.direction.dot(a0) < 0.0) out.axis.direction = -out.axis.direction;
    out.num_observations = static_cast<int>(obs.size());
    rotations(a, th);
    const Eigen::Vector3d p = refined.point;
    std::vector<double> e(obs.size());
    std::vector<size_t> start(N + 1, 0);  // trajectory i's first point in `fitted`
    for (size_t i = 0; i < N; ++i) start[i + 1] = start[i] + trajectories[i].points.size();
    out.fitted.assign(start[N], Eigen::Vector3d::Constant(std::nan("")));
    for (size_t u = 0; u < obs.size(); ++u) {
        const Obs& o = obs[u];
        const Eigen::Vector3d model = p + rotation_of(o) * (x[o.traj] - p);
        out.fitted[start[o.traj] + o.index] = model;
        e[u] = (o.y - model).norm();
        out.num_discounted += inv_sigma * e[u] > loss_scale ? 1 : 0;
    }
    out.median_residual.assign(N, std::nan(""));
    for (size_t i = 0; i < N; ++i) {
        if (first[i + 1] == first[i]) continue;
        const auto begin = e.begin() + static_cast<long>(first[i]);
        const auto end = e.begin() + static_cast<long>(first[i + 1]);
        const auto middle = begin + (end - begin) / 2;
        std::nth_element(begin, middle, end);
        out.median_residual[i] = *middle;
    }
    if (!with_free_motion) return out;
    // The free-motion alternative, from the hinge's solution.
    out.num_frames = K + 1;
    for (size_t i = 0; i < N; ++i) out.num_trajectories += first[i + 1] > first[i] ? 1 : 0;
    std::vector<double> theta(th);
    theta.push_back(anchor_angle);  // index K: the anchor frame, as in R
    Poses H;
    out.hinge_e2 = hinge_residuals(obs, a, p, theta, x, first, s2, c2, H);
    std::vector<double> time(R.size());
    const double f0 = used_frames.front(), f1 = used_frames.back();
    for (int f : used_frames) {
        const size_t k = static_cast<size_t>(f == anchor ? K : slot[static_cast<size_t>(f)]);
        time[k] = f1 > f0 ? 2.0 * (f - f0) / (f1 - f0) - 1.0 : 0.0;
    }
    out.free_e2 = drift_residuals(obs, H, time, x, first, s2, c2);
    out.drift_degree = kDriftDegree;
    return out;
}

// Both models on the same observations with the same loss: -2 log-likelihood differences are
// the cost differences; the free model has 6 parameters per degree of its drift more (the
// constant term is the points' gauge). The noise is measured, not the configured 5 mm: the
// simulated and Kinect residuals within 1.5 m are 1-1.5 mm, so a misfit of 3 mm that the
// configured noise calls nothing is 2-3 sigma here. The median of chi^2 with 3 degrees of
// freedom is 2.366 sigma^2.
double free_motion_bic_difference(const RevoluteRefinement& r, double min_sigma,
                                  double loss_scale) {
    const size_t n = r.free_e2.size();
    if (n == 0 || r.hinge_e2.size() != n || r.num_frames < 2) return std::nan("");
    std::vector<double> e2 = r.free_e2;
    std::nth_element(e2.begin(), e2.begin() + static_cast<long>(n / 2), e2.end());
    const double s2 = std::max(e2[n / 2] / 2.366, min_sigma * min_sigma);
    const double c2 = loss_scale * loss_scale;
    double hinge = 0.0, free = 0.0;
    for (size_t u = 0; u < n; ++u) {
        hinge += c2 * std::log1p(r.hinge_e2[u] / (s2 * c2));
        free += c2 * std::log1p(r.free_e2[u] / (s2 * c2));
    }
    const double extra_params = 6.0 * r.drift_degree;
    return free - hinge + extra_params * std::log(static_cast<double>(n));
}

}  // namespace articulate::kinematics::detail
