#include "articulate/segmentation/randomized_rigid.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numeric>
#include <random>

namespace articulate::segmentation {

namespace {

using Complex = std::complex<float>;

/// Frame-major pixels as complex numbers, so that a 2-D similarity transform is z' = a z + b.
struct Trajectories {
    int n = 0;  ///< trajectories
    int t = 0;  ///< frames
    std::vector<float> x, y;  ///< x[f * n + i]: frame-major, so one step is contiguous
    Complex at(int i, int f) const {
        const size_t k = static_cast<size_t>(f) * n + i;
        return {x[k], y[k]};
    }
};

/// A motion hypothesis: per frame step f (1..T-1) the similarity z_f = a_f z_{f-1} + b_f.
struct Motion {
    std::vector<Complex> a, b;
};

/// The similarities that map the pair (i, j) from each frame to the next: exact for two points
/// (Alg. 1: a hypothesis is generated from a sampled feature pair).
bool pair_motion(const Trajectories& tr, int i, int j, Motion& m) {
    m.a.resize(static_cast<size_t>(tr.t));
    m.b.resize(static_cast<size_t>(tr.t));
    for (int f = 1; f < tr.t; ++f) {
        const Complex pi = tr.at(i, f - 1), pj = tr.at(j, f - 1);
        const Complex dp = pj - pi;
        if (std::norm(dp) < 1e-6f) return false;
        m.a[f] = (tr.at(j, f) - tr.at(i, f)) / dp;
        m.b[f] = tr.at(i, f) - m.a[f] * pi;
    }
    return true;
}

/// Least-squares similarity per step over the hypothesis' inliers (closed form in complex
/// numbers: a = sum conj(p - p_mean)(q - q_mean) / sum |p - p_mean|^2). It removes the pair's
/// noise, which a two-point hypothesis amplifies far from the pair.
void refit_motion(const Trajectories& tr, const std::vector<int>& inliers, Motion& m) {
    if (inliers.size() < 3) return;
    const float inv = 1.0f / static_cast<float>(inliers.size());
    for (int f = 1; f < tr.t; ++f) {
        Complex pm = 0.0f, qm = 0.0f;
        for (int k : inliers) {
            pm += tr.at(k, f - 1);
            qm += tr.at(k, f);
        }
        pm *= inv;
        qm *= inv;
        float nr = 0.0f, ni = 0.0f, den = 0.0f;
        for (int k : inliers) {
            const Complex dp = tr.at(k, f - 1) - pm, dq = tr.at(k, f) - qm;
            nr += dp.real() * dq.real() + dp.imag() * dq.imag();  // conj(dp) * dq
            ni += dp.real() * dq.imag() - dp.imag() * dq.real();
            den += dp.real() * dp.real() + dp.imag() * dp.imag();
        }
        if (den < 1e-6f) continue;
        m.a[f] = Complex(nr / den, ni / den);
        m.b[f] = qm - m.a[f] * pm;
    }
}

/// Mean residual per step [px] of every trajectory under a hypothesis:
/// r = sum_f |a_f z_{f-1} + b_f - z_f| / (T - 1) (Alg. 1: residual sums per trajectory).
void motion_residuals(const Trajectories& tr, const Motion& m, std::vector<float>& r) {
    r.assign(static_cast<size_t>(tr.n), 0.0f);
    for (int f = 1; f < tr.t; ++f) {
        // Written out in real arithmetic: std::complex multiplication calls a slow
        // NaN-checking routine and does not vectorize.
        const float ar = m.a[f].real(), ai = m.a[f].imag(), br = m.b[f].real(), bi = m.b[f].imag();
        const float* px = &tr.x[static_cast<size_t>(f - 1) * tr.n];
        const float* py = &tr.y[static_cast<size_t>(f - 1) * tr.n];
        const float* qx = &tr.x[static_cast<size_t>(f) * tr.n];
        const float* qy = &tr.y[static_cast<size_t>(f) * tr.n];
        float* rr = r.data();
        for (int k = 0; k < tr.n; ++k) {
            const float ex = ar * px[k] - ai * py[k] + br - qx[k];
            const float ey = ar * py[k] + ai * px[k] + bi - qy[k];
            rr[k] += std::sqrt(ex * ex + ey * ey);
        }
    }
    const float inv = 1.0f / static_cast<float>(tr.t - 1);
    for (float& v : r) v *= inv;
}

/// Second feature of a pair: drawn among `pool` with probability proportional to a Gaussian
/// of its frame-0 image distance to the first (Sec. IV-B), excluding too-close features.
int draw_partner(const Trajectories& tr, int first, const std::vector<int>& pool,
                 const RandomizedRigidConfig& c, std::mt19937_64& rng, std::vector<double>& cdf) {
    cdf.resize(pool.size());
    const double inv2s2 = 1.0 / (2.0 * c.pair_sigma * c.pair_sigma);
    const double dmin2 = c.min_pair_distance * c.min_pair_distance;
    double sum = 0.0;
    for (size_t k = 0; k < pool.size(); ++k) {
        const double d2 = std::norm(tr.at(pool[k], 0) - tr.at(first, 0));
        sum += (pool[k] == first || d2 < dmin2) ? 0.0 : std::exp(-d2 * inv2s2);
        cdf[k] = sum;
    }
    if (sum <= 0.0) return -1;
    const double u = std::uniform_real_distribution<double>(0.0, sum)(rng);
    const auto it = std::upper_bound(cdf.begin(), cdf.end(), u);
    return pool[static_cast<size_t>(std::min<std::ptrdiff_t>(it - cdf.begin(), pool.size() - 1))];
}

struct HypothesisSet {
    std::vector<std::vector<float>> residuals;  ///< per hypothesis, per trajectory
    std::vector<Motion> motions;
    std::vector<int> assignment;
    int explained = 0;
    double mean_residual = 0.0;
};

/// Assigns every trajectory to its best hypothesis, drops hypotheses that end up with fewer
/// than min_cluster_size members (their members go to their next best), and counts.
void assign(HypothesisSet& set, int n, const RandomizedRigidConfig& c) {
    std::vector<bool> alive(set.residuals.size(), true);
    for (bool changed = true; changed;) {
        changed = false;
        set.assignment.assign(static_cast<size_t>(n), -1);
        std::vector<int> count(set.residuals.size(), 0);
        for (int i = 0; i < n; ++i) {
            float best = std::numeric_limits<float>::infinity();
            for (size_t h = 0; h < set.residuals.size(); ++h)
                if (alive[h] && set.residuals[h][i] < best) {
                    best = set.residuals[h][i];
                    set.assignment[i] = static_cast<int>(h);
                }
            if (set.assignment[i] >= 0) ++count[static_cast<size_t>(set.assignment[i])];
        }
        // Drop the smallest undersized hypothesis first, then re-assign.
        int worst = -1;
        for (size_t h = 0; h < count.size(); ++h)
            if (alive[h] && count[h] < c.min_cluster_size &&
                (worst < 0 || count[h] < count[static_cast<size_t>(worst)]))
                worst = static_cast<int>(h);
        const int num_alive = static_cast<int>(std::count(alive.begin(), alive.end(), true));
        if (worst >= 0 && num_alive > 1) {
            alive[static_cast<size_t>(worst)] = false;
            changed = true;
        }
    }
    set.explained = 0;
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
        const int h = set.assignment[i];
        if (h < 0) continue;
        const float r = set.residuals[static_cast<size_t>(h)][i];
        sum += r;
        if (r <= c.inlier_residual) ++set.explained;
    }
    set.mean_residual = n > 0 ? sum / n : 0.0;
}

/// One restart of Algorithm 1: hypotheses are added while enough trajectories remain
/// unexplained; each new one is the best of a few sampled pairs seeded at an unexplained feature.
HypothesisSet sample_hypothesis_set(const Trajectories& tr, const RandomizedRigidConfig& c,
                                    std::mt19937_64& rng) {
    HypothesisSet set;
    std::vector<float> best(static_cast<size_t>(tr.n), std::numeric_limits<float>::infinity());
    std::vector<float> r;
    std::vector<double> cdf;
    std::vector<int> unexplained;
    for (int h = 0; h < c.max_hypotheses; ++h) {
        unexplained.clear();
        for (int i = 0; i < tr.n; ++i)
            if (best[i] > c.inlier_residual) unexplained.push_back(i);
        if (static_cast<int>(unexplained.size()) < c.min_cluster_size) break;
        std::vector<float> chosen;
        Motion motion, chosen_motion;
        int chosen_gain = 0;
        for (int sample = 0; sample < c.samples_per_hypothesis; ++sample) {
            const int i = unexplained[std::uniform_int_distribution<size_t>(
                0, unexplained.size() - 1)(rng)];
            const int j = draw_partner(tr, i, unexplained, c, rng, cdf);
            if (j < 0 || !pair_motion(tr, i, j, motion)) continue;
            motion_residuals(tr, motion, r);
            int gain = 0;
            for (int k : unexplained) gain += r[k] <= c.inlier_residual;
            if (gain > chosen_gain) {
                chosen_gain = gain;
                chosen.swap(r);
                std::swap(chosen_motion, motion);
            }
        }
        if (chosen_gain >= c.min_cluster_size) {
            // Refit on the unexplained inliers, then re-score (twice: the inlier set grows).
            for (int pass = 0; pass < 2; ++pass) {
                std::vector<int> inliers;
                for (int k : unexplained)
                    if (chosen[k] <= c.inlier_residual) inliers.push_back(k);
                refit_motion(tr, inliers, chosen_motion);
                motion_residuals(tr, chosen_motion, chosen);
            }
            chosen_gain = 0;
            for (int k : unexplained) chosen_gain += chosen[k] <= c.inlier_residual;
        }
        if (chosen_gain < c.min_cluster_size) break;
        for (int i = 0; i < tr.n; ++i) best[i] = std::min(best[i], chosen[i]);
        set.residuals.push_back(std::move(chosen));
        set.motions.push_back(std::move(chosen_motion));
    }
    assign(set, tr.n, c);
    // Each hypothesis re-estimated on the trajectories assigned to it, then a final assignment.
    for (size_t h = 0; h < set.motions.size(); ++h) {
        std::vector<int> members;
        for (int i = 0; i < tr.n; ++i)
            if (set.assignment[i] == static_cast<int>(h) && set.residuals[h][i] <= c.inlier_residual)
                members.push_back(i);
        if (members.size() < 3) continue;
        refit_motion(tr, members, set.motions[h]);
        motion_residuals(tr, set.motions[h], set.residuals[h]);
    }
    assign(set, tr.n, c);
    return set;
}

/// Normalised score ordering (Alg. 1, last step): more explained trajectories, then fewer
/// hypotheses, then a lower mean residual.
bool better(const HypothesisSet& a, const HypothesisSet& b) {
    if (a.explained != b.explained) return a.explained > b.explained;
    if (a.residuals.size() != b.residuals.size()) return a.residuals.size() < b.residuals.size();
    return a.mean_residual < b.mean_residual;
}

}  // namespace

bool RandomizedRigidConfig::is_valid(std::string* why) const {
    auto fail = [&](const char* m) {
        if (why) *why = m;
        return false;
    };
    if (restarts < 1) return fail("restarts must be at least 1");
    if (max_hypotheses < 1) return fail("max_hypotheses must be at least 1");
    if (samples_per_hypothesis < 1) return fail("samples_per_hypothesis must be at least 1");
    if (!(pair_sigma > 0.0)) return fail("pair_sigma must be positive");
    if (!(min_pair_distance >= 0.0)) return fail("min_pair_distance must be >= 0");
    if (!(inlier_residual > 0.0)) return fail("inlier_residual must be positive");
    if (min_cluster_size < 2) return fail("min_cluster_size must be at least 2");
    return true;
}

RandomizedRigidResult segment_randomized_rigid(
    const std::vector<std::vector<Eigen::Vector2f>>& trajectories,
    const RandomizedRigidConfig& config) {
    RandomizedRigidResult result;
    std::string why;
    if (!config.is_valid(&why)) {
        result.message = "invalid config: " + why;
        return result;
    }
    Trajectories tr;
    tr.n = static_cast<int>(trajectories.size());
    tr.t = tr.n > 0 ? static_cast<int>(trajectories[0].size()) : 0;
    result.labels.assign(static_cast<size_t>(tr.n), -1);
    if (tr.n < config.min_cluster_size || tr.t < 2) {
        result.message = "need at least min_cluster_size trajectories of at least 2 frames";
        return result;
    }
    tr.x.resize(static_cast<size_t>(tr.n) * tr.t);
    tr.y.resize(tr.x.size());
    for (int i = 0; i < tr.n; ++i) {
        if (static_cast<int>(trajectories[i].size()) != tr.t) {
            result.message = "trajectories differ in length";
            return result;
        }
        for (int f = 0; f < tr.t; ++f) {
            tr.x[static_cast<size_t>(f) * tr.n + i] = trajectories[i][f].x();
            tr.y[static_cast<size_t>(f) * tr.n + i] = trajectories[i][f].y();
        }
    }

    std::mt19937_64 rng(config.seed);
    HypothesisSet best;
    bool have = false;
    for (int m = 0; m < config.restarts; ++m) {
        HypothesisSet set = sample_hypothesis_set(tr, config, rng);
        if (set.residuals.empty()) continue;
        if (!have || better(set, best)) {
            best = std::move(set);
            have = true;
        }
    }
    if (!have) {
        result.message = "no motion hypothesis explained min_cluster_size trajectories";
        return result;
    }

    // Clusters numbered by decreasing size.
    std::vector<int> size(best.residuals.size(), 0);
    for (int h : best.assignment) ++size[static_cast<size_t>(h)];
    std::vector<int> order(size.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return size[a] > size[b]; });
    std::vector<int> rank(size.size(), -1);
    for (size_t k = 0; k < order.size(); ++k)
        if (size[static_cast<size_t>(order[k])] > 0) rank[static_cast<size_t>(order[k])] = static_cast<int>(k);
    for (int i = 0; i < tr.n; ++i) result.labels[i] = rank[static_cast<size_t>(best.assignment[i])];
    result.num_clusters = static_cast<int>(std::count_if(size.begin(), size.end(), [](int s) { return s > 0; }));
    result.score = static_cast<double>(best.explained) / tr.n;
    result.mean_residual = best.mean_residual;
    result.num_unexplained = tr.n - best.explained;
    result.ok = true;
    result.message = std::to_string(result.num_clusters) + " clusters, " +
                     std::to_string(best.explained) + "/" + std::to_string(tr.n) + " explained";
    return result;
}

RandomizedRigidResult segment_randomized_rigid(const FeatureTracks& tracks,
                                               const RandomizedRigidConfig& config) {
    std::vector<int> used;
    std::vector<std::vector<Eigen::Vector2f>> trajectories;
    for (int i = 0; i < tracks.num_features(); ++i) {
        bool all = tracks.num_frames() > 0;
        for (int f = 0; f < tracks.num_frames() && all; ++f) all = tracks.at(i, f).seen;
        if (!all) continue;
        used.push_back(i);
        auto& t = trajectories.emplace_back();
        for (int f = 0; f < tracks.num_frames(); ++f) t.push_back(tracks.at(i, f).pixel);
    }
    RandomizedRigidResult sub = segment_randomized_rigid(trajectories, config);
    RandomizedRigidResult result = sub;
    result.labels.assign(static_cast<size_t>(tracks.num_features()), -1);
    for (size_t k = 0; k < used.size() && k < sub.labels.size(); ++k)
        result.labels[static_cast<size_t>(used[k])] = sub.labels[k];
    return result;
}

}  // namespace articulate::segmentation
