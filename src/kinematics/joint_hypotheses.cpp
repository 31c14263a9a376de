#include "joint_hypotheses.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <optional>
#include <random>
#include <utility>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "articulate/core/se3.hpp"
#include "articulate/kinematics/circle_fit.hpp"
#include "coaxial_circles.hpp"
#include "hinge_consensus.hpp"

namespace articulate::kinematics::detail {

namespace {
/// Sums of the selected points, coordinate by coordinate in point order as Vector3d's +=
/// adds them; the others add +0, which changes no sum (one that starts at +0 is never -0).
struct PointSum {
    double x = 0.0, y = 0.0, z = 0.0;
    int n = 0;
    void add(const Eigen::Vector3d& p, bool selected) {
        x += selected ? p.x() : 0.0;
        y += selected ? p.y() : 0.0;
        z += selected ? p.z() : 0.0;
        n += selected ? 1 : 0;
    }
    Eigen::Vector3d mean() const {  // as Vector3d / int: each coordinate over double(n)
        const double c = static_cast<double>(n);
        return Eigen::Vector3d(x / c, y / c, z / c);
    }
};

/// Mean of the (finite) keyframe observations t, or of those the mask selects.
Eigen::Vector3d mean_of(const Traj& t, const std::vector<unsigned char>* mask = nullptr) {
    PointSum s;
    for (size_t k = 0; k < t.size(); ++k) s.add(t[k], !mask || (*mask)[k]);
    return s.n > 0 ? s.mean() : Eigen::Vector3d(Eigen::Vector3d::Constant(std::nan("")));
}

/// Rigid: every trajectory stays at one point (Katz 2013 Sec. IV-D: "relative motion within
/// noise").
}  // namespace

Hypothesis rigid_hypothesis(const Data& d, const JointFitConfig& config, const Density& dens) {
    Hypothesis h;
    double log_lik = 0.0;  // a local: h's member would go through memory on every addition
    int inliers = 0;
    const double thr = config.inlier_threshold;
    const double near_limit = squared_limit(thr);  // |x| <= thr exactly when |x|^2 <= near_limit
    std::vector<Eigen::Vector3d> centre(d.key.size());
    for (size_t i = 0; i < d.key.size(); ++i) {
        const Traj& t = d.key[i].points;
        // Median-like robust centre: the mean of the points near the plain mean, twice.
        Eigen::Vector3d c = mean_of(t);
        for (int round = 0; round < 2; ++round) {
            PointSum near;
            for (const Eigen::Vector3d& p : t) near.add(p, (p - c).squaredNorm() <= near_limit);
            if (near.n > 0) c = near.mean();
        }
        for (const auto& p : t) inliers += (p - c).squaredNorm() <= thr * thr ? 1 : 0;
        centre[i] = c;
        h.num_params += 3.0;
    }
    h.fitness = d.num_obs > 0 ? static_cast<double>(inliers) / d.num_obs : 0.0;
    // Under min_fitness the hypothesis is out of the model selection: its likelihood (a
    // logarithm and an exponential per observation) is left at -inf, as the prismatic one's.
    if (!(h.fitness >= config.min_fitness)) return h;
    for (size_t i = 0; i < d.key.size(); ++i)
        for (const auto& p : d.key[i].points)
            log_lik += dens.mix(dens.gauss(3, (p - centre[i]).squaredNorm()));
    h.log_lik = log_lik;
    return h;
}

namespace {

/// Perpendicular residuals of every trajectory against direction a; fills the squared
/// perpendicular offsets (one per keyframe observation: trajectory by trajectory, in one flat
/// list of d.num_obs) and the per-trajectory axial ranges. Returns the number of
/// inliers. means[i]: mean_of(d.key[i].points); proj: scratch space. With to_beat >= 0 it
/// returns early, with at most to_beat, once the remaining trajectories cannot lift the count
/// above to_beat (RANSAC only asks whether a direction beats the best so far).
int prismatic_residuals(const Data& d, const Eigen::Vector3d& a, double thr,
                        std::vector<double>* e2_out, std::vector<double>* travel_out,
                        const std::vector<Eigen::Vector3d>& means,
                        std::vector<Eigen::Vector3d>& proj,
                        size_t max_trajs = std::numeric_limits<size_t>::max(), int to_beat = -1) {
    int inliers = 0;
    const size_t scored = std::min(d.key.size(), max_trajs);
    if (e2_out) e2_out->resize(static_cast<size_t>(d.num_obs));
    size_t e2_filled = 0;
    int remaining = 0;  // observations of the trajectories not scored yet
    for (size_t i = 0; i < scored; ++i) remaining += static_cast<int>(d.key[i].points.size());
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - a * a.transpose();
    // This scores every RANSAC direction: the projections P x of a trajectory's observations are
    // taken once and reused by the three passes below (same values, a third of the products).
    for (size_t i = 0; i < scored; ++i) {
        if (to_beat >= 0 && inliers + remaining <= to_beat) return inliers;
        const Traj& t = d.key[i].points;
        remaining -= static_cast<int>(t.size());
        Eigen::Vector3d offset = P * means[i];
        proj.clear();
        for (const Eigen::Vector3d& x : t) proj.push_back(P * x);
        for (int round = 0; round < 2; ++round) {
            PointSum s;
            for (const Eigen::Vector3d& q : proj) s.add(q, (q - offset).squaredNorm() <= thr * thr);
            if (s.n > 0) offset = s.mean();
        }
        double* e2 = e2_out ? e2_out->data() + e2_filled : nullptr;
        e2_filled += t.size();
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (size_t j = 0; j < proj.size(); ++j) {
            const double e = (proj[j] - offset).squaredNorm();
            if (e2) e2[j] = e;
            if (e <= thr * thr) {
                ++inliers;
                if (travel_out) {
                    lo = std::min(lo, a.dot(t[j]));
                    hi = std::max(hi, a.dot(t[j]));
                }
            }
        }
        if (travel_out) (*travel_out)[i] = hi >= lo ? hi - lo : 0.0;
    }
    return inliers;
}

/// One pass over v[0..n) for the median search at x: how many values lie below x and how many at or below it, and the values
/// next to x, the largest below and the smallest above it (-inf, +inf when there is none).
struct Around {
    size_t below = 0, at_or_below = 0;
    double lower = 0.0, upper = 0.0;
};
Around around(const double* v, size_t n, double x) {
    const double inf = std::numeric_limits<double>::infinity();
    Around r;
    r.lower = -inf;
    r.upper = inf;
    size_t j = 0;
#if defined(__SSE2__)
    // Two values per instruction; the values on the wrong side of x become -+inf before the
    // max / min (no NaN in v: above x is exactly not at or below it).
    __m128i lt = _mm_setzero_si128(), le = _mm_setzero_si128();
    const __m128d xx = _mm_set1_pd(x), neg = _mm_set1_pd(-inf), pos = _mm_set1_pd(inf);
    __m128d lower = neg, upper = pos;
    for (; j + 2 <= n; j += 2) {
        const __m128d y = _mm_loadu_pd(v + j);
        const __m128d is_lt = _mm_cmplt_pd(y, xx), is_le = _mm_cmple_pd(y, xx);
        lt = _mm_sub_epi64(lt, _mm_castpd_si128(is_lt));
        le = _mm_sub_epi64(le, _mm_castpd_si128(is_le));
        lower = _mm_max_pd(lower, _mm_or_pd(_mm_and_pd(is_lt, y), _mm_andnot_pd(is_lt, neg)));
        upper = _mm_min_pd(upper, _mm_or_pd(_mm_andnot_pd(is_le, y), _mm_and_pd(is_le, pos)));
    }
    r.below =
        static_cast<size_t>(_mm_cvtsi128_si64(lt) + _mm_cvtsi128_si64(_mm_unpackhi_epi64(lt, lt)));
    r.at_or_below =
        static_cast<size_t>(_mm_cvtsi128_si64(le) + _mm_cvtsi128_si64(_mm_unpackhi_epi64(le, le)));
    r.lower = std::max(_mm_cvtsd_f64(lower), _mm_cvtsd_f64(_mm_unpackhi_pd(lower, lower)));
    r.upper = std::min(_mm_cvtsd_f64(upper), _mm_cvtsd_f64(_mm_unpackhi_pd(upper, upper)));
#endif
    for (; j < n; ++j) {
        r.below += v[j] < x ? 1 : 0;
        r.at_or_below += v[j] <= x ? 1 : 0;
        if (v[j] < x) r.lower = std::max(r.lower, v[j]);
        if (v[j] > x) r.upper = std::min(r.upper, v[j]);
    }
    return r;
}

/// A rough centre of v[0..n) to start the median search from; its rounding does not matter.
double rough_mean(const double* v, size_t n) {
    double s0 = 0.0, s1 = 0.0;
    size_t j = 0;
    for (; j + 2 <= n; j += 2) {
        s0 += v[j];
        s1 += v[j + 1];
    }
    if (j < n) s0 += v[j];
    return (s0 + s1) / static_cast<double>(n);
}

/// median() without a starting guess: short lists try every element in order, longer ones
/// std::nth_element.
double median_by_scan(std::vector<double>& v) {
    const size_t m = v.size() / 2;
    if (v.size() <= 48) {
        for (const double x : v) {
            const Around r = around(v.data(), v.size(), x);
            if (r.below <= m && m < r.at_or_below) return x;
        }
    }
    auto mid = v.begin() + static_cast<long>(m);
    std::nth_element(v.begin(), mid, v.end());
    return *mid;
}

/// Element size / 2 of the sorted values (v non-empty, no NaN; v may be reordered), by ranks:
/// x is that element exactly when at most size / 2 values lie below it and more than size / 2
/// at or below it; and when exactly size / 2 lie at or below x it is the next value above x,
/// when size / 2 + 1 lie below x the next value below. The counts are branch-free, where the
/// comparisons of a selection algorithm mispredict about every other time. The search starts at
/// `guess` (any value: the median of a similar list; NaN: the mean) and steps from value to
/// value towards the median, a rank or two for the near-symmetric residual lists here. The
/// result does not depend on the guess: equal values other than zeros are the same bits, and
/// of zeros it returns the first in v, the answer of trying every element in order (the method
/// for short lists); a zero median of a long list is left to std::nth_element as before.
double median(std::vector<double>& v, double guess = std::nan("")) {
    const size_t n = v.size(), m = n / 2;
    const double* p = v.data();
    if (n <= 8) return median_by_scan(v);
    double x = std::isfinite(guess) ? guess : rough_mean(p, n);
    if (!std::isfinite(x)) x = p[0];
    // Skewed lists start far from their median: after a few steps, the methods of before.
    const int max_steps = n <= 48 ? 8 : 16;
    for (int step = 0; step <= max_steps; ++step) {
        const Around r = around(p, n, x);
        double found;
        if (r.below <= m && m < r.at_or_below)
            found = x;
        else if (r.at_or_below == m)
            found = r.upper;
        else if (r.below == m + 1)
            found = r.lower;
        else {
            x = r.at_or_below < m ? r.upper : r.lower;
            continue;
        }
        if (found != 0.0) return found;
        if (n > 48) break;
        for (size_t j = 0; j < n; ++j)
            if (p[j] == found) return p[j];
    }
    return median_by_scan(v);
}

/// Residuals of the axial coordinates s_i(k) = a . p_i(k) against the model s_i(k) = c_i + d(k)
/// (one offset per trajectory, one displacement per frame) over the observations within thr of
/// their line, +inf for observations off their line; per keyframe observation, laid out like e2
/// (prismatic_residuals). d starts from the median frame-to-frame steps, chained, and is refined
/// with c by rounds of Tukey's median polish (which alone stalls when trajectories cover
/// different parts of the stroke). Frames are counted by keyframe (Data::slot): no other frame
/// holds an observation, so leaving them out changes nothing. Each median starts its search at
/// the previous estimate of the same quantity, which changes the search only, not the result.
std::vector<double> axial_residuals(const Data& d, const Eigen::Vector3d& a,
                                    const std::vector<double>& e2, double thr) {
    const double nan = std::nan("");
    const size_t n = d.key.size(), frames = static_cast<size_t>(d.num_keyframes);
    // The axial coordinates on their lines, per trajectory (increasing frame) and per frame
    // (increasing trajectory): the loops below visit exactly these, in that order. Flat lists:
    // rows of trajectory i at [row_start[i], row_start[i + 1]), columns likewise.
    struct Entry {
        size_t index;  // frame in `rows`, trajectory in `cols`
        double s;
    };
    std::vector<double> s_obs(e2.size(), nan);  // per observation; NaN off its line
    std::vector<size_t> key_slot(e2.size());    // per observation: its keyframe
    std::vector<Entry> rows;
    rows.reserve(e2.size());
    std::vector<size_t> row_start(n + 1, 0), col_start(frames + 1, 0);
    for (size_t i = 0, o = 0; i < n; ++i) {
        const KeyTrajectory& t = d.key[i];
        for (size_t j = 0; j < t.points.size(); ++j, ++o) {
            const size_t k = static_cast<size_t>(d.slot[static_cast<size_t>(t.frames[j])]);
            key_slot[o] = k;
            if (e2[o] <= thr * thr) {
                s_obs[o] = a.dot(t.points[j]);
                rows.push_back({k, s_obs[o]});
                ++col_start[k + 1];
            }
        }
        row_start[i + 1] = rows.size();
    }
    for (size_t k = 0; k < frames; ++k) col_start[k + 1] += col_start[k];
    std::vector<Entry> cols(col_start[frames]);
    {
        std::vector<size_t> fill(col_start.begin(), col_start.end() - 1);
        for (size_t i = 0; i < n; ++i)
            for (size_t e = row_start[i]; e < row_start[i + 1]; ++e)
                cols[fill[rows[e].index]++] = {i, rows[e].s};
    }

    std::vector<double> disp(frames, nan), buffer;
    buffer.reserve(std::max(n, frames));
    std::vector<size_t> last(n, frames);  // each trajectory's previous observed frame
    std::vector<double> last_s(n, nan);   // its axial coordinate there
    double current = 0.0, step = nan;
    size_t previous = frames;  // previous frame with a displacement
    for (size_t k = 0; k < frames; ++k) {
        const size_t begin = col_start[k], end = col_start[k + 1];
        if (begin == end) continue;
        buffer.clear();
        for (size_t e = begin; e != end; ++e)
            if (last[cols[e].index] < frames && last[cols[e].index] == previous)
                buffer.push_back(cols[e].s - last_s[cols[e].index]);
        if (!buffer.empty()) {
            step = median(buffer, step);
            current += step;
        }
        disp[k] = current;
        previous = k;
        for (size_t e = begin; e != end; ++e) {
            last[cols[e].index] = k;
            last_s[cols[e].index] = cols[e].s;
        }
    }
    std::vector<double> offset(n, 0.0);
    for (int round = 0; round < 3; ++round) {
        for (size_t i = 0; i < n; ++i) {  // the offsets c_i
            buffer.clear();
            for (size_t e = row_start[i]; e < row_start[i + 1]; ++e)
                buffer.push_back(rows[e].s - disp[rows[e].index]);
            if (!buffer.empty()) offset[i] = median(buffer, round > 0 ? offset[i] : nan);
        }
        for (size_t k = 0; k < frames; ++k) {  // the displacements d(k)
            buffer.clear();
            for (size_t e = col_start[k]; e < col_start[k + 1]; ++e)
                buffer.push_back(cols[e].s - offset[cols[e].index]);
            if (!buffer.empty()) disp[k] = median(buffer, disp[k]);
        }
    }
    std::vector<double> r(e2.size());
    for (size_t i = 0, o = 0; i < n; ++i)
        for (size_t j = 0; j < d.key[i].points.size(); ++j, ++o)
            r[o] = std::isfinite(s_obs[o]) ? s_obs[o] - offset[i] - disp[key_slot[o]]
                                           : std::numeric_limits<double>::infinity();
    return r;
}

/// Prismatic: RANSAC over directions drawn from pairs of observations of one trajectory, every
/// trajectory a line with that direction; refined by the principal component of the inliers.
}  // namespace

Hypothesis prismatic_hypothesis(const Data& d, const JointFitConfig& config, const Density& dens) {
    Hypothesis h;
    const double thr = config.inlier_threshold;
    std::mt19937 rng(static_cast<std::mt19937::result_type>(config.seed + 17));
    std::uniform_int_distribution<size_t> pick_traj(0, d.trajs.size() - 1);
    std::uniform_int_distribution<int> pick_frame(0, d.frames - 1);
    Eigen::Vector3d best_a = Eigen::Vector3d::Zero();
    int best_count = -1;
    int needed = config.ransac_iterations;  // adaptive, as in the circle fit
    constexpr size_t kScoringTrajectories = 6;
    int scoring_obs = 0;
    for (size_t i = 0; i < std::min(d.key.size(), kScoringTrajectories); ++i)
        scoring_obs += static_cast<int>(d.key[i].points.size());
    std::vector<Eigen::Vector3d> proj, means;
    proj.reserve(static_cast<size_t>(d.num_keyframes));
    for (const KeyTrajectory& t : d.key) means.push_back(mean_of(t.points));
    for (int it = 0; it < needed; ++it) {
        const KeyTrajectory& t = d.key[pick_traj(rng)];
        const Eigen::Vector3d* p = observation_at(t, pick_frame(rng));
        const Eigen::Vector3d* q = observation_at(t, pick_frame(rng));
        if (!p || !q || (*q - *p).norm() < 2.0 * thr) continue;
        const Eigen::Vector3d a = (*q - *p).normalized();
        // Hypotheses are scored on a few trajectories (they are spread over the child); the
        // winner is refined and scored on all of them below.
        const int count = prismatic_residuals(d, a, thr, nullptr, nullptr, means, proj,
                                              kScoringTrajectories, best_count);
        if (count > best_count) {
            best_count = count;
            best_a = a;
            const double w = static_cast<double>(count) / scoring_obs;
            const double k =
                w >= 1.0 ? 1.0 : std::ceil(std::log(0.01) / std::log1p(-std::max(w * w, 1e-12)));
            needed = static_cast<int>(std::min(k, static_cast<double>(config.ransac_iterations)));
        }
    }
    if (best_count < 0) return h;  // nothing moved by more than the noise: no direction
    std::vector<double> e2;        // per observation, trajectory by trajectory
    std::vector<double> travel(d.trajs.size());
    Eigen::Vector3d a = best_a;
    std::vector<unsigned char> inlier;
    for (int round = 0; round < 2; ++round) {
        prismatic_residuals(d, a, thr, &e2, &travel, means, proj);
        Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
        for (size_t i = 0, o = 0; i < d.trajs.size(); ++i) {
            const Traj& t = d.key[i].points;
            inlier.resize(t.size());
            for (size_t k = 0; k < t.size(); ++k) inlier[k] = e2[o++] <= thr * thr;
            const Eigen::Vector3d m = mean_of(t, &inlier);
            if (!m.allFinite()) continue;
            for (size_t k = 0; k < t.size(); ++k)
                if (inlier[k]) add_outer(S, t[k] - m);
        }
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(S);
        Eigen::Vector3d next = eig.eigenvectors().col(2).normalized();
        a = next.dot(a) < 0 ? Eigen::Vector3d(-next) : next;
    }
    const int on_lines = prismatic_residuals(d, a, thr, &e2, &travel, means, proj);
    h.axis = a;
    h.point = d.centroid;
    // An inlier lies on its line and on the common displacement: when the observations on their
    // lines alone fall short of min_fitness, the hypothesis is out of the model selection
    // whatever the displacement test says, and that test (the median polish below, two fifths
    // of this function's instructions on a hinge) is skipped: the fitness is then the share on
    // the lines, an upper bound, and the likelihood is left at -inf. The comparison is fit's
    // own gate on that share (the rounded quotient does not decrease with its numerator).
    const double on_lines_share = static_cast<double>(on_lines) / d.num_obs;
    if (!(on_lines_share >= config.min_fitness)) {
        h.fitness = on_lines_share;
        return h;
    }
    // Katz 2013: the trajectories of a translating body have about equal length. Tracks start
    // and end at different frames (re-detection, occlusion, features leaving the view), so
    // the rule is applied frame by frame: every point moves by the same displacement along
    // the axis, a . p_i(k) = c_i + d(k). An observation off that common displacement by more
    // than the inlier threshold counts against the model.
    const std::vector<double> axial = axial_residuals(d, a, e2, thr);
    double log_lik = 0.0;  // a local: h's member would go through memory on every addition
    int inliers = 0;
    for (size_t i = 0, o = 0; i < d.trajs.size(); ++i) {
        const double latent = dens.latent(travel[i]);  // per trajectory, not per observation
        for (size_t k = 0; k < d.key[i].points.size(); ++k, ++o) {
            const double e = e2[o];
            if (!std::isfinite(e)) continue;
            const bool along = std::abs(axial[o]) <= thr;
            const bool in = along && e <= thr * thr;
            inliers += in ? 1 : 0;
            log_lik += dens.mix(along ? latent + dens.gauss(2, e) : kNegInf);
        }
        h.num_params += 2.0;  // the line's perpendicular offset
    }
    h.num_params += 2.0;  // the direction
    h.log_lik = log_lik;
    h.fitness = static_cast<double>(inliers) / d.num_obs;
    h.axis = a;
    h.point = d.centroid;
    return h;
}

namespace {

/// Relative motions M_t = T_parent_child(t) * T_parent_child(ref)^-1 of the valid frames after
/// the first valid one: in the parent frame they carry the child from frame ref to frame t.
struct RelativeMotions {
    std::vector<Eigen::Matrix3d> R;
    std::vector<Eigen::Vector3d> t;
    std::vector<Eigen::Vector3d> w;  ///< so3_log(R[k]), filled only when the poses are used
    /// [rad] the largest rotation angle, or the first one of at least `enough` (only the
    /// comparison with it is asked for: the later angles cannot change its outcome)
    double max_angle = 0.0;
};

RelativeMotions relative_motions(const RigidTrajectory* poses, double enough) {
    RelativeMotions m;
    if (!poses) return m;
    int ref = -1;
    for (int t = 0; t < poses->num_frames() && ref < 0; ++t)
        if (poses->valid[static_cast<size_t>(t)]) ref = t;
    if (ref < 0) return m;
    const Pose T_ref_inv = poses->T_camera_body[static_cast<size_t>(ref)].inverse();
    for (int t = ref + 1; t < poses->num_frames(); ++t) {
        if (!poses->valid[static_cast<size_t>(t)]) continue;
        const Pose M = poses->T_camera_body[static_cast<size_t>(t)] * T_ref_inv;
        m.R.push_back(M.linear());
        m.t.push_back(M.translation());
        if (m.max_angle < enough) m.max_angle = std::max(m.max_angle, rotation_angle(M.linear()));
    }
    return m;
}

/// [rad] Frames turned by less propose no hinge to the consensus: a single frame's screw axis
/// point is off by its pose error over 2 sin(angle / 2), 2 cm for 3 mm at 0.15 rad.
constexpr double kHingeHypothesisAngle = 0.15;

/// Axis direction from the relative rotations: the principal direction of their rotation vectors.
Eigen::Vector3d axis_from_rotations(const std::vector<Eigen::Vector3d>& rotation_vectors) {
    Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
    for (const Eigen::Vector3d& w : rotation_vectors) add_outer(S, w);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(S);
    Eigen::Vector3d a = eig.eigenvectors().col(2).normalized();
    // Again without the turns of more than 0.05 rad whose rotation axis is more than 10 deg
    // off: failed pose estimates, which the squared rotation vectors weigh heavily.
    S.setZero();
    for (const Eigen::Vector3d& w : rotation_vectors) {
        const double angle = w.norm();
        if (angle > 0.05 && std::abs(w.dot(a)) < std::cos(10.0 * std::numbers::pi / 180.0) * angle)
            continue;
        add_outer(S, w);
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> again(S);
    const Eigen::Vector3d b = again.eigenvectors().col(2).normalized();
    return b.dot(a) < 0 ? Eigen::Vector3d(-b) : b;
}

/// Katz 2013 Sec. IV-D: a circle per trajectory; the axis direction is the consensus of the
/// circle normals and the axis the line through the consistent circle centres, refined jointly
/// over all trajectories. Nullopt when no trajectory moved along a circle.
std::optional<detail::AxisLine> axis_from_circles(const Data& d, const JointFitConfig& config) {
    const double thr = config.inlier_threshold;
    std::vector<Circle3> circles;
    CircleFitConfig cc;
    cc.ransac_iterations = config.ransac_iterations;
    cc.inlier_threshold = thr;
    cc.refine = config.refine;
    for (size_t i = 0; i < d.trajs.size(); ++i) {
        cc.seed = config.seed + 31 * i;
        const CircleFitResult r = fit_circle(d.key[i].points, cc);  // NaN-free: the same fit
        // A circle needs an arc beyond the noise, and a radius a hinge can have (max_radius).
        if (r.ok && r.circle.radius <= config.max_radius &&
            r.circle.radius * r.arc_angle > 2.0 * thr)
            circles.push_back(r.circle);
    }
    if (circles.empty()) return std::nullopt;
    // Direction: the normal that most circle normals agree with (10 deg), then their mean.
    const double cos_tol = std::cos(10.0 * std::numbers::pi / 180.0);
    size_t best = 0, best_count = 0;
    for (size_t i = 0; i < circles.size(); ++i) {
        size_t count = 0;
        for (const Circle3& c : circles)
            count += std::abs(c.normal.dot(circles[i].normal)) >= cos_tol;
        if (count > best_count) {
            best_count = count;
            best = i;
        }
    }
    Eigen::Vector3d a = Eigen::Vector3d::Zero();
    for (const Circle3& c : circles)
        if (std::abs(c.normal.dot(circles[best].normal)) >= cos_tol)
            a += c.normal.dot(circles[best].normal) >= 0 ? c.normal : Eigen::Vector3d(-c.normal);
    a.normalize();
    // The axis line through the centres: their mean, after dropping centres off the line.
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - a * a.transpose();
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (const Circle3& c : circles) p += c.centre;
    p /= static_cast<double>(circles.size());
    for (int round = 0; round < 3; ++round) {
        std::vector<double> dist;
        for (const Circle3& c : circles) dist.push_back((P * (c.centre - p)).norm());
        std::vector<double> sorted = dist;
        std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2),
                         sorted.end());
        const double gate = std::max(thr, 3.0 * sorted[sorted.size() / 2]);
        Eigen::Vector3d s = Eigen::Vector3d::Zero();
        int n = 0;
        for (size_t i = 0; i < circles.size(); ++i)
            if (dist[i] <= gate) {
                s += circles[i].centre;
                ++n;
            }
        if (n > 0) p = s / n;
    }
    if (!config.refine) return detail::AxisLine{a, p};
    std::vector<Traj> points;
    for (const KeyTrajectory& t : d.key) points.push_back(t.points);
    return detail::refine_coaxial_circles(points, {a, p}, config.noise_sigma,
                                          config.max_refine_observations, false);
}

/// Revolute. With the child's relative poses (given, or from three or more features) the axis is
/// their screw axis: the shared rotation per frame pins short arcs down far better than circles
/// fitted one by one (30 deg door arcs under Kinect noise: ~2 mm against 3-9 cm axis position
/// error, docs/kinematics.md). With one or two trajectories, the circles of Katz 2013 Sec. IV-D.
}  // namespace

Hypothesis revolute_hypothesis(const Data& d, const JointFitConfig& config, const Density& dens,
                               const RigidTrajectory* poses) {
    Hypothesis h;
    const double thr = config.inlier_threshold;
    RelativeMotions motions = relative_motions(poses, config.min_rotation_for_poses);
    const bool use_poses =
        motions.max_angle >= config.min_rotation_for_poses && motions.R.size() >= 2;
    std::optional<detail::AxisLine> axis;
    if (!use_poses && motions.R.size() >= 2) return h;  // a rigid child that did not turn
    if (use_poses) {
        // The frames that agree with one hinge, then the screw axis of those alone.
        motions.w.reserve(motions.R.size());
        for (const Eigen::Matrix3d& R : motions.R) motions.w.push_back(so3_log(R));
        const std::vector<bool> agree =
            detail::hinge_consensus(motions.R, motions.t, motions.w, d.centroid,
                                    config.inlier_threshold, kHingeHypothesisAngle);
        RelativeMotions kept;
        for (size_t k = 0; k < motions.R.size(); ++k)
            if (agree[k]) {
                kept.R.push_back(motions.R[k]);
                kept.t.push_back(motions.t[k]);
                kept.w.push_back(motions.w[k]);
            }
        if (kept.R.size() < 2) kept = motions;  // no hinge that two frames agree on
        const Eigen::Vector3d dir = axis_from_rotations(kept.w);
        axis = detail::AxisLine{dir, detail::screw_axis_point(kept.R, kept.t, dir, d.centroid,
                                                              config.inlier_threshold)};
    } else {
        axis = axis_from_circles(d, config);
    }
    if (!axis) return h;
    const Eigen::Vector3d a = axis->direction, p = axis->point;
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - a * a.transpose();
    // The hinge prior of the circle fits holds for the screw axis too: an axis farther than
    // max_radius from the child is a translation bent by pose noise, not a hinge.
    if (use_poses && (P * (d.centroid - p)).norm() > config.max_radius) return h;

    // Every trajectory against the common axis: a circle of its own radius and height.
    double log_lik = 0.0;  // a local: h's member would go through memory on every addition
    int inliers = 0;
    const Eigen::Vector3d u = a.unitOrthogonal(), v = a.cross(u);
    std::vector<double> rho, hgt, e2, scratch;
    std::vector<Eigen::Vector2d> in_plane;  // the inliers about the axis, for their arc
    const auto median_of = [&scratch](const std::vector<double>& x) {
        scratch.assign(x.begin(), x.end());
        return median(scratch);
    };
    for (const KeyTrajectory& key : d.key) {
        const Traj& t = key.points;
        rho.clear();
        hgt.clear();
        for (const auto& x : t) {
            const Eigen::Vector3d q = x - p;
            rho.push_back((P * q).norm());
            hgt.push_back(a.dot(q));
        }
        const double r = median_of(rho), z = median_of(hgt);
        in_plane.clear();
        e2.resize(rho.size());
        for (size_t k = 0; k < rho.size(); ++k) {
            e2[k] = (rho[k] - r) * (rho[k] - r) + (hgt[k] - z) * (hgt[k] - z);
            if (e2[k] <= thr * thr) {
                const Eigen::Vector3d q = t[k] - p;
                in_plane.emplace_back(u.dot(q), v.dot(q));
            }
        }
        // Angle swept by the inliers: 2 pi minus the largest gap between their angles.
        const double arc = swept_angle(in_plane);
        const double latent = dens.latent(r * arc);  // per trajectory, not per observation
        for (double e : e2) {
            inliers += e <= thr * thr ? 1 : 0;
            log_lik += dens.mix(latent + dens.gauss(2, e));
        }
        h.num_params += 2.0;  // radius and height of the trajectory's circle
    }
    h.num_params += 4.0;  // the axis line
    h.log_lik = log_lik;
    h.fitness = static_cast<double>(inliers) / d.num_obs;
    h.axis = a;
    h.point = p;
    return h;
}

}  // namespace articulate::kinematics::detail
