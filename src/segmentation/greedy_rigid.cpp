#include "articulate/segmentation/greedy_rigid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include <Eigen/Core>

#include "articulate/segmentation/greedy_pairwise_ranges.hpp"

namespace articulate::segmentation {

namespace {

/// Features with enough 3-D observations to be compared at all.
std::vector<int> usable_features(const std::vector<int>& num_points, int min_frames) {
    std::vector<int> out;
    for (int f = 0; f < static_cast<int>(num_points.size()); ++f)
        if (num_points[static_cast<size_t>(f)] >= min_frames) out.push_back(f);
    return out;
}

/// Whether feature a stays within epsilon of where it was first seen: it does not move in the
/// camera (Katz 2013, Sec. IV-B: the background cluster of a static camera).
bool is_still(const FramePoints& p, int a, double epsilon) {
    const size_t n = static_cast<size_t>(p.n);
    bool seen = false;
    Eigen::Vector3f first;
    for (size_t t = 0; t < static_cast<size_t>(p.k); ++t) {
        const size_t at = t * n + static_cast<size_t>(a);
        if (!p.has_point(a, static_cast<int>(t))) continue;
        const Eigen::Vector3f x(p.x[at], p.y[at], p.z[at]);
        if (!seen) {
            first = x;
            seen = true;
        } else if ((x - first).norm() >= epsilon) {
            return false;
        }
    }
    return seen;
}

/// Each feature's threshold: epsilon_motion, or with a reference depth the depth-scaled one
/// at the feature's median depth over its (smoothed) points.
std::vector<double> feature_thresholds(const FramePoints& p, const GreedyConfig& cfg) {
    std::vector<double> eps(static_cast<size_t>(p.n), cfg.epsilon_motion);
    if (!(cfg.epsilon_reference_depth > 0.0)) return eps;
    std::vector<float> z;
    for (int a = 0; a < p.n; ++a) {
        z.clear();
        for (int t = 0; t < p.k; ++t)
            if (p.has_point(a, t))
                z.push_back(p.z[static_cast<size_t>(t) * static_cast<size_t>(p.n) +
                                static_cast<size_t>(a)]);
        if (z.empty()) continue;
        std::nth_element(z.begin(), z.begin() + static_cast<long>(z.size() / 2), z.end());
        const double r = z[z.size() / 2] / cfg.epsilon_reference_depth;
        eps[static_cast<size_t>(a)] = std::max(cfg.epsilon_min, cfg.epsilon_motion * r * r);
    }
    return eps;
}

/// Grows one cluster from `seed` members: repeatedly adds the unassigned feature that agrees
/// with the members (Katz 2013: with every member; here all but max_violation_fraction of
/// those seen with it) and is supported by the most members seen with it. Violations and support are updated per added member, O(n) each, so a cluster costs
/// O(n * |cluster|) on top of the precomputed ranges.
std::vector<int> grow_cluster(const PairwiseRanges& R, const std::vector<int>& seed,
                              const std::vector<int>& cluster_of, const GreedyConfig& cfg) {
    const int n = R.n;
    const float eps = static_cast<float>(cfg.epsilon_motion);
    std::vector<char> member(static_cast<size_t>(n), 0);
    std::vector<int> support(static_cast<size_t>(n), 0), violations(static_cast<size_t>(n), 0);
    const auto agrees = [&](size_t c) {
        return static_cast<double>(violations[c]) <=
               cfg.max_violation_fraction * static_cast<double>(violations[c] + support[c]);
    };
    std::vector<int> members;
    auto add = [&](int m) {
        members.push_back(m);
        member[static_cast<size_t>(m)] = 1;
        for (int c = 0; c < n; ++c) {
            if (R.covisible_at(m, c) < cfg.min_covisible_frames) continue;
            if (R.range_at(m, c) < eps) ++support[static_cast<size_t>(c)];
            else ++violations[static_cast<size_t>(c)];
        }
    };
    for (int s : seed) add(s);
    for (;;) {
        int best = -1;
        for (int c = 0; c < n; ++c) {
            const size_t cs = static_cast<size_t>(c);
            if (member[cs] || cluster_of[cs] >= 0 || support[cs] == 0 || !agrees(cs)) continue;
            if (best < 0 || support[cs] > support[static_cast<size_t>(best)]) best = c;
        }
        if (best < 0) break;
        add(best);
    }
    return members;
}

/// Median of the distance ranges between the members of a and b over pairs seen together, if it
/// is below `bound`; infinity when it is not or when no pair was seen. The median (element
/// size / 2 of the sorted ranges) is below the bound exactly when more than size / 2 ranges
/// are: a counting pass decides that without storing or sorting, and most candidate clusters
/// (other bodies) fail it.
float median_cross_range_below(const PairwiseRanges& R, const std::vector<int>& a,
                               const std::vector<int>& b, int min_covisible, float bound,
                               std::vector<float>& buffer) {
    const float inf = std::numeric_limits<float>::infinity();
    size_t seen = 0, below = 0;
    for (int i : a)
        for (int j : b)
            if (R.covisible_at(i, j) >= min_covisible) {
                ++seen;
                below += R.range_at(i, j) < bound ? 1 : 0;
            }
    if (seen == 0 || below <= seen / 2) return inf;
    buffer.clear();
    for (int i : a)
        for (int j : b)
            if (R.covisible_at(i, j) >= min_covisible) buffer.push_back(R.range_at(i, j));
    auto mid = buffer.begin() + static_cast<long>(buffer.size() / 2);
    std::nth_element(buffer.begin(), mid, buffer.end());
    return *mid;
}

/// Merges each cluster, smallest first, into the larger cluster it moves with as a whole
/// (median cross range below epsilon). The background (index 0 when fixed) never moves.
int merge_clusters(const PairwiseRanges& R, std::vector<std::vector<int>>& clusters,
                   bool fixed_background, const GreedyConfig& cfg) {
    int merged = 0;
    std::vector<float> buffer;
    for (;;) {
        std::vector<size_t> order(clusters.size());
        std::iota(order.begin(), order.end(), size_t{0});
        std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
            return clusters[a].size() < clusters[b].size();
        });
        bool changed = false;
        for (size_t oi = 0; oi < order.size() && !changed; ++oi) {
            const size_t a = order[oi];
            if (fixed_background && a == 0) continue;
            size_t best = a;
            float best_range = static_cast<float>(cfg.epsilon_motion);
            for (size_t b = 0; b < clusters.size(); ++b) {
                if (b == a || clusters[b].size() < clusters[a].size()) continue;
                const float r = median_cross_range_below(R, clusters[a], clusters[b],
                                                         cfg.min_covisible_frames, best_range,
                                                         buffer);
                if (r < best_range) {
                    best_range = r;
                    best = b;
                }
            }
            if (best == a) continue;
            clusters[best].insert(clusters[best].end(), clusters[a].begin(), clusters[a].end());
            clusters.erase(clusters.begin() + static_cast<long>(a));
            ++merged;
            changed = true;
        }
        if (!changed) return merged;
    }
}

}  // namespace

bool GreedyConfig::is_valid(std::string* why) const {
    auto fail = [why](const char* m) {
        if (why) *why = m;
        return false;
    };
    if (!(epsilon_motion > 0.0) || !std::isfinite(epsilon_motion))
        return fail("epsilon_motion must be > 0 [m]");
    if (!(epsilon_reference_depth >= 0.0) || !std::isfinite(epsilon_reference_depth))
        return fail("epsilon_reference_depth must be >= 0 [m] (0: fixed epsilon)");
    if (!(epsilon_min > 0.0) || !std::isfinite(epsilon_min))
        return fail("epsilon_min must be > 0 [m]");
    if (min_cluster_size < 1) return fail("min_cluster_size must be >= 1");
    if (!(min_cluster_fraction >= 0.0 && min_cluster_fraction < 1.0))
        return fail("min_cluster_fraction must be in [0, 1)");
    if (min_covisible_frames < 2) return fail("min_covisible_frames must be >= 2");
    if (min_feature_frames < 2) return fail("min_feature_frames must be >= 2");
    if (smoothing_half_window < 0) return fail("smoothing_half_window must be >= 0");
    if (!(max_violation_fraction >= 0.0 && max_violation_fraction < 0.5))
        return fail("max_violation_fraction must be in [0, 0.5)");
    return true;
}

SegmentationResult segment_greedy(const FeatureTracks& tracks, const GreedyConfig& config) {
    std::string why;
    if (!config.is_valid(&why)) throw std::invalid_argument("GreedyConfig: " + why);
    SegmentationResult result;
    result.labels.assign(static_cast<size_t>(tracks.num_features()), -1);

    // Step 0: only features with enough 3-D observations take part.
    std::vector<int> num_points(static_cast<size_t>(tracks.num_features()));
    for (int f = 0; f < tracks.num_features(); ++f)
        num_points[static_cast<size_t>(f)] = tracks.num_points(f);
    const std::vector<int> features = usable_features(num_points, config.min_feature_frames);
    const int n = static_cast<int>(features.size());
    result.num_dropped_few_frames = tracks.num_features() - n;
    if (n < config.min_cluster_size) {
        result.num_dropped = tracks.num_features();
        result.message = "too few features with 3-D points: " + std::to_string(n) + " of " +
                         std::to_string(tracks.num_features()) + " seen in at least " +
                         std::to_string(config.min_feature_frames) + " frames";
        return result;
    }

    // Step 1: pairwise distance ranges, once (O(k n^2)), on temporally smoothed points.
    FramePoints points = frame_points(tracks, features);
    smooth_frame_points(points, config.smoothing_half_window);
    PairwiseRanges R = compute_pairwise_ranges(points);
    // With a depth-dependent threshold, each range is rescaled so that the pair's own threshold
    // maps onto epsilon_motion; every comparison below then stays as in the paper.
    const std::vector<double> feature_epsilon = feature_thresholds(points, config);
    if (config.epsilon_reference_depth > 0.0)
        for (int a = 0; a < n; ++a)
            for (int b = 0; b < n; ++b) {
                const double eps = std::max(feature_epsilon[static_cast<size_t>(a)],
                                            feature_epsilon[static_cast<size_t>(b)]);
                R.range[static_cast<size_t>(a) * static_cast<size_t>(n) + static_cast<size_t>(b)] *=
                    static_cast<float>(config.epsilon_motion / eps);
            }

    // Step 2: the background cluster from the features that stay still (static camera).
    std::vector<int> cluster_of(static_cast<size_t>(n), -1);
    std::vector<std::vector<int>> clusters;
    if (config.static_camera) {
        std::vector<int> still;
        for (int a = 0; a < n; ++a)
            if (is_still(points, a, feature_epsilon[static_cast<size_t>(a)]))
                still.push_back(a);
        if (static_cast<int>(still.size()) >= config.min_cluster_size) {
            clusters.push_back(grow_cluster(R, still, cluster_of, config));
            for (int m : clusters.back()) cluster_of[static_cast<size_t>(m)] = 0;
            result.background_from_still_features = true;
        }
    }

    // Step 3: greedy clusters, each seeded by the unassigned feature seen in most frames.
    std::vector<int> order(static_cast<size_t>(n));
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
        return num_points[static_cast<size_t>(features[static_cast<size_t>(a)])] >
               num_points[static_cast<size_t>(features[static_cast<size_t>(b)])];
    });
    for (int s : order) {
        if (cluster_of[static_cast<size_t>(s)] >= 0) continue;
        clusters.push_back(grow_cluster(R, {s}, cluster_of, config));
        for (int m : clusters.back())
            cluster_of[static_cast<size_t>(m)] = static_cast<int>(clusters.size()) - 1;
    }

    // Step 4: merge split-off groups back into the body they move with.
    if (config.merge_clusters)
        result.num_clusters_merged =
            merge_clusters(R, clusters, result.background_from_still_features, config);

    // Step 5: drop small clusters; background is label 0, then moving bodies by size.
    const int min_size = std::max(config.min_cluster_size,
                                  static_cast<int>(std::ceil(config.min_cluster_fraction * n)));
    std::vector<int> kept;
    for (int c = 0; c < static_cast<int>(clusters.size()); ++c) {
        if (static_cast<int>(clusters[static_cast<size_t>(c)].size()) >= min_size) {
            kept.push_back(c);
        } else {
            ++result.num_clusters_dropped;
            result.num_dropped_small_clusters +=
                static_cast<int>(clusters[static_cast<size_t>(c)].size());
        }
    }
    const auto size_of = [&](int c) { return clusters[static_cast<size_t>(c)].size(); };
    const bool fixed_background = result.background_from_still_features && !kept.empty() &&
                                  kept.front() == 0;
    std::stable_sort(kept.begin() + (fixed_background ? 1 : 0), kept.end(),
                     [&](int a, int b) { return size_of(a) > size_of(b); });
    for (size_t label = 0; label < kept.size(); ++label) {
        result.body_sizes.push_back(static_cast<int>(size_of(kept[label])));
        for (int m : clusters[static_cast<size_t>(kept[label])])
            result.labels[static_cast<size_t>(features[static_cast<size_t>(m)])] =
                static_cast<int>(label);
    }
    result.num_bodies = static_cast<int>(kept.size());
    result.num_dropped = result.num_dropped_few_frames + result.num_dropped_small_clusters;
    result.ok = result.num_bodies > 0;

    std::ostringstream msg;
    msg << result.num_bodies << " bodies (" << (fixed_background ? "background from still features"
                                                                 : "background = largest cluster")
        << "); dropped " << result.num_dropped << " features (" << result.num_dropped_few_frames
        << " seen in too few frames, " << result.num_dropped_small_clusters << " in "
        << result.num_clusters_dropped << " clusters smaller than " << min_size
        << "); " << result.num_clusters_merged << " clusters merged";
    result.message = msg.str();
    return result;
}

}  // namespace articulate::segmentation
