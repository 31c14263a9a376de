#include "articulate/segmentation/greedy_rigid.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <utility>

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

/// The smallest float s with sqrt(s) >= epsilon (sqrt rounded to float, as Eigen's norm()), so
/// that `norm >= epsilon` is decided exactly by `squared norm >= s`, without a sqrt per point:
/// the rounded sqrt does not decrease with its argument. NaN when no float qualifies.
float squared_bound(double epsilon) {
    const auto reaches = [epsilon](float s) {
        return static_cast<double>(std::sqrt(s)) >= epsilon;
    };
    const float inf = std::numeric_limits<float>::infinity();
    if (std::isnan(epsilon) || !reaches(inf)) return std::numeric_limits<float>::quiet_NaN();
    float s = epsilon > 0.0 ? static_cast<float>(std::min(epsilon * epsilon, 1e300)) : 0.0f;
    while (!reaches(s)) s = std::nextafter(s, inf);
    while (s > 0.0f && reaches(std::nextafter(s, 0.0f))) s = std::nextafter(s, 0.0f);
    return s;
}

/// Which features stay within their epsilon of where they were first seen: they do not move in
/// the camera (Katz 2013, Sec. IV-B: the background cluster of a static camera). Frame by
/// frame over all features at once, in FramePoints' own layout (contiguous per frame).
std::vector<char> still_features(const FramePoints& p, const std::vector<double>& epsilon) {
    const size_t n = static_cast<size_t>(p.n), k = static_cast<size_t>(p.k);
    std::vector<float> bound(n);  // (x - first).norm() >= epsilon
    for (size_t a = 0; a < n; ++a) bound[a] = squared_bound(epsilon[a]);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    std::vector<float> fx(n, nan), fy(n, nan), fz(n, nan);  // first point; NaN: none yet
    std::vector<int> moved(n, 0);
    for (size_t t = 0; t < k; ++t) {
        const float* __restrict x = p.x.data() + t * n;
        const float* __restrict y = p.y.data() + t * n;
        const float* __restrict z = p.z.data() + t * n;
        // Selects, not branches, so that it vectorises. A missing point, or a feature without a
        // first point yet, is NaN, and so is d2: the comparison fails and nothing moves.
        for (size_t a = 0; a < n; ++a) {
            const float dx = x[a] - fx[a], dy = y[a] - fy[a], dz = z[a] - fz[a];
            moved[a] |= dx * dx + dy * dy + dz * dz >= bound[a] ? 1 : 0;
            const bool before = fx[a] == fx[a];  // keeps the first point
            fx[a] = before ? fx[a] : x[a];
            fy[a] = before ? fy[a] : y[a];
            fz[a] = before ? fz[a] : z[a];
        }
    }
    std::vector<char> still(n, 0);
    for (size_t a = 0; a < n; ++a) still[a] = fx[a] == fx[a] && !moved[a] ? 1 : 0;
    return still;
}

/// Each feature's threshold: epsilon_motion, or with a reference depth the depth-scaled one
/// at the feature's mean depth over its (smoothed) points. The mean rather than the median:
/// it is summed frame by frame over all features at once, where a median needs every
/// feature's depths gathered and selected (that cost as much as all the clustering after the
/// ranges); the threshold grows as depth^2, so a few centimetres of depth change it by a few
/// per cent.
std::vector<double> feature_thresholds(const FramePoints& p, const GreedyConfig& cfg) {
    const size_t n = static_cast<size_t>(p.n), k = static_cast<size_t>(p.k);
    std::vector<double> eps(n, cfg.epsilon_motion);
    if (!(cfg.epsilon_reference_depth > 0.0)) return eps;
    std::vector<double> sum(n, 0.0), count(n, 0.0);
    for (size_t t = 0; t < k; ++t) {
        const float* z = p.z.data() + t * n;
        for (size_t a = 0; a < n; ++a) {
            // A missing depth (NaN) adds +0.0, which leaves the sum as it is. By a mask on the
            // bits, not a select: the compiler made the select a branch on the comparison,
            // mispredicted at every missing point (inlined into segment_greedy, this loop was
            // 60 % of its own time).
            const std::uint32_t ok = z[a] == z[a] ? ~std::uint32_t{0} : 0;
            sum[a] +=
                static_cast<double>(std::bit_cast<float>(std::bit_cast<std::uint32_t>(z[a]) & ok));
            count[a] += static_cast<double>(ok & 1u);
        }
    }
    for (size_t a = 0; a < n; ++a) {
        if (count[a] == 0.0) continue;
        const double r = sum[a] / count[a] / cfg.epsilon_reference_depth;
        eps[a] = std::max(cfg.epsilon_min, cfg.epsilon_motion * r * r);
    }
    return eps;
}

/// Reorders p's features in place: feature a becomes the former features[a] (a permutation).
/// Frame by frame through one row's buffer: a copy of the whole set, freed after, left the
/// allocator to return and fault in again the pages of the n x n tables that follow (the
/// clustering at n = 1000 took 2.5 times as long in a loop).
void permute_features(FramePoints& p, const std::vector<int>& features) {
    const size_t n = static_cast<size_t>(p.n), k = static_cast<size_t>(p.k);
    const size_t words = static_cast<size_t>(p.mask_words);
    std::vector<float> row(n);
    for (std::vector<float>* c : {&p.x, &p.y, &p.z})
        for (size_t t = 0; t < k; ++t) {
            float* r = c->data() + t * n;
            for (size_t a = 0; a < n; ++a) row[a] = r[static_cast<size_t>(features[a])];
            std::copy(row.begin(), row.end(), r);
        }
    std::vector<std::uint64_t> seen(p.seen.size());
    for (size_t a = 0; a < n; ++a)
        std::copy_n(p.seen.begin() + static_cast<long>(static_cast<size_t>(features[a]) * words),
                    words, seen.begin() + static_cast<long>(a * words));
    p.seen = std::move(seen);
}

/// The points of the listed features (indices into p's features), in that order.
FramePoints select_features(const FramePoints& p, const std::vector<int>& features) {
    FramePoints out;
    out.n = static_cast<int>(features.size());
    out.k = p.k;
    out.mask_words = p.mask_words;
    const size_t n = static_cast<size_t>(p.n), m = features.size(), k = static_cast<size_t>(p.k);
    const size_t words = static_cast<size_t>(p.mask_words);
    out.x.resize(k * m);
    out.y.resize(k * m);
    out.z.resize(k * m);
    out.seen.resize(m * words);
    for (size_t t = 0; t < k; ++t)
        for (size_t a = 0; a < m; ++a) {
            const size_t f = static_cast<size_t>(features[a]);
            out.x[t * m + a] = p.x[t * n + f];
            out.y[t * m + a] = p.y[t * n + f];
            out.z[t * m + a] = p.z[t * n + f];
        }
    for (size_t a = 0; a < m; ++a)
        std::copy_n(p.seen.begin() + static_cast<long>(static_cast<size_t>(features[a]) * words),
                    words, out.seen.begin() + static_cast<long>(a * words));
    return out;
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
        // Branch-free, so that it vectorises: a pair seen together in enough frames counts as
        // support or as a violation.
        const size_t row = static_cast<size_t>(m) * static_cast<size_t>(n);
        const std::uint16_t* __restrict cov = R.covisible.data() + row;
        const float* __restrict range = R.range.data() + row;
        int* __restrict sup = support.data();
        int* __restrict vio = violations.data();
        for (size_t c = 0; c < static_cast<size_t>(n); ++c) {
            const int seen = static_cast<int>(cov[c]) >= cfg.min_covisible_frames ? 1 : 0;
            const int below = range[c] < eps ? 1 : 0;
            sup[c] += seen & below;
            vio[c] += seen & (below ^ 1);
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

/// Of the cross pairs of a and b seen together in min_covisible frames or more: how many, and
/// how many of those have a range below `bound`.
std::pair<size_t, size_t> cross_pairs_below(const PairwiseRanges& R, const std::vector<int>& a,
                                            const std::vector<int>& b, int min_covisible,
                                            float bound) {
    size_t seen = 0, below = 0;
    for (int i : a)
        for (int j : b)
            if (R.covisible_at(i, j) >= min_covisible) {
                ++seen;
                below += R.range_at(i, j) < bound ? 1 : 0;
            }
    return {seen, below};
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
    const auto [seen, below] = cross_pairs_below(R, a, b, min_covisible, bound);
    if (seen == 0 || below <= seen / 2) return inf;
    buffer.clear();
    for (int i : a)
        for (int j : b)
            if (R.covisible_at(i, j) >= min_covisible) buffer.push_back(R.range_at(i, j));
    auto mid = buffer.begin() + static_cast<long>(buffer.size() / 2);
    std::nth_element(buffer.begin(), mid, buffer.end());
    return *mid;
}

/// Whether clusters a and b move apart: their median cross range, over the pairs seen
/// together, is epsilon or more; false when no pair was seen together.
bool move_apart(const PairwiseRanges& R, const std::vector<int>& a, const std::vector<int>& b,
                int min_covisible, float epsilon) {
    const auto [seen, below] = cross_pairs_below(R, a, b, min_covisible, epsilon);
    return seen > 0 && below <= seen / 2;
}

/// Merges each cluster, smallest first, into the larger cluster it moves with as a whole
/// (median cross range below epsilon). The background (index 0 when fixed) never moves.
/// Nor into one holding a cluster of the greedy pass that it moves apart from: a group seen
/// only while two bodies moved as one (a fridge's two doors on one hinge line, turned one
/// after the other and then together) moves with both, and through it the two became one.
int merge_clusters(const PairwiseRanges& R, std::vector<std::vector<int>>& clusters,
                   bool fixed_background, const GreedyConfig& cfg) {
    int merged = 0;
    std::vector<float> buffer;
    const float eps = static_cast<float>(cfg.epsilon_motion);
    // The clusters of the greedy pass each cluster is made of.
    std::vector<std::vector<size_t>> parts(clusters.size());
    const std::vector<std::vector<int>> greedy = clusters;
    for (size_t c = 0; c < clusters.size(); ++c) parts[c] = {c};
    // Whether two of them move apart, decided once per pair (-1: not yet): the loop below starts
    // over after every merge and asks again. Only clusters of min_cluster_size or more count: a
    // cluster of one or two features moves apart from another of a few by the noise alone.
    const size_t num_greedy = greedy.size();
    std::vector<signed char> apart(num_greedy * num_greedy, -1);
    const auto parts_apart = [&](size_t pa, size_t pb) {
        signed char& known = apart[pa * num_greedy + pb];
        if (known < 0)
            known = static_cast<int>(greedy[pa].size()) >= cfg.min_cluster_size &&
                    static_cast<int>(greedy[pb].size()) >= cfg.min_cluster_size &&
                    move_apart(R, greedy[pa], greedy[pb], cfg.min_covisible_frames, eps);
        return known == 1;
    };
    const auto compatible = [&](size_t a, size_t b) {
        for (size_t pa : parts[a])
            for (size_t pb : parts[b])
                if (parts_apart(pa, pb)) return false;
        return true;
    };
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
            float best_range = eps;
            for (size_t b = 0; b < clusters.size(); ++b) {
                if (b == a || clusters[b].size() < clusters[a].size()) continue;
                const float r = median_cross_range_below(R, clusters[a], clusters[b],
                                                         cfg.min_covisible_frames, best_range,
                                                         buffer);
                if (r < best_range && compatible(a, b)) {
                    best_range = r;
                    best = b;
                }
            }
            if (best == a) continue;
            clusters[best].insert(clusters[best].end(), clusters[a].begin(), clusters[a].end());
            parts[best].insert(parts[best].end(), parts[a].begin(), parts[a].end());
            clusters.erase(clusters.begin() + static_cast<long>(a));
            parts.erase(parts.begin() + static_cast<long>(a));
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

    // Step 0: only features with enough 3-D observations take part. The tracks are read once,
    // into the points of all features; their frame masks give the counts.
    std::vector<int> every(static_cast<size_t>(tracks.num_features()));
    std::iota(every.begin(), every.end(), 0);
    FramePoints points = frame_points(tracks, every);
    std::vector<int> num_points(static_cast<size_t>(tracks.num_features()));
    const size_t words = static_cast<size_t>(points.mask_words);
    for (size_t f = 0; f < num_points.size(); ++f)
        for (size_t q = 0; q < words; ++q)
            num_points[f] += std::popcount(points.seen[f * words + q]);
    const std::vector<int> usable = usable_features(num_points, config.min_feature_frames);
    const int n = static_cast<int>(usable.size());
    result.num_dropped_few_frames = tracks.num_features() - n;
    if (n < config.min_cluster_size) {
        result.num_dropped = tracks.num_features();
        result.message = "too few features with 3-D points: " + std::to_string(n) + " of " +
                         std::to_string(tracks.num_features()) + " seen in at least " +
                         std::to_string(config.min_feature_frames) + " frames";
        return result;
    }
    if (n < tracks.num_features()) points = select_features(points, usable);

    // Step 1: pairwise distance ranges, once (O(k n^2)), on temporally smoothed points; and the
    // features' thresholds and which of them stay still, on the same points.
    smooth_frame_points(points, config.smoothing_half_window);
    std::vector<double> feature_epsilon = feature_thresholds(points, config);
    std::vector<char> still_feature = config.static_camera
                                          ? still_features(points, feature_epsilon)
                                          : std::vector<char>(static_cast<size_t>(n), 0);
    // With a static camera, enough still features are the background cluster (step 2) before
    // any range between two of them is looked at: grow_cluster takes them as members without
    // testing them against each other, no later cluster takes one of them, and a merge never
    // compares the background with itself. So their ranges among themselves are not computed:
    // the features are reordered, moving ones first (each part in its own order), and the
    // table is filled for the rows of the moving ones only. In the background of a table-top
    // scene, half the features or more, those pairs are most of the work that cannot stop
    // early (their ranges stay below epsilon). The order within the moving part, which decides
    // the ties of the greedy choices below, is the original one, so the clusters are the same.
    const int num_still =
        static_cast<int>(std::count(still_feature.begin(), still_feature.end(), char{1}));
    const bool still_background = config.static_camera && num_still >= config.min_cluster_size;
    std::vector<int> features = usable;
    if (still_background && num_still < n) {
        std::vector<int> order_moving_first;
        for (char want : {char{0}, char{1}})
            for (int a = 0; a < n; ++a)
                if (still_feature[static_cast<size_t>(a)] == want) order_moving_first.push_back(a);
        permute_features(points, order_moving_first);
        std::vector<double> eps(feature_epsilon.size());
        std::vector<char> still(still_feature.size());
        for (size_t a = 0; a < order_moving_first.size(); ++a) {
            const size_t from = static_cast<size_t>(order_moving_first[a]);
            features[a] = usable[from];
            eps[a] = feature_epsilon[from];
            still[a] = still_feature[from];
        }
        feature_epsilon = std::move(eps);
        still_feature = std::move(still);
    }
    // Every range is only compared with the pairs' thresholds (below, rescaled to
    // epsilon_motion): one that exceeds the largest of them by 1 % (float rounding of the
    // rescaling) is not needed exactly, and the pairwise loop stops early on such pairs.
    const double largest_epsilon =
        *std::max_element(feature_epsilon.begin(), feature_epsilon.end());
    PairwiseRanges R = compute_pairwise_ranges(points, static_cast<float>(1.01 * largest_epsilon),
                                               still_background ? n - num_still : n);
    // With a depth-dependent threshold, each range is rescaled so that the pair's own threshold
    // maps onto epsilon_motion; every comparison below then stays as in the paper.
    if (config.epsilon_reference_depth > 0.0) {
        // The pair's factor epsilon_motion / max(eps_a, eps_b), rounded to float, is the
        // smaller of the two features' own factors: the rounded quotient does not grow with
        // the divisor.
        std::vector<float> factor(static_cast<size_t>(n));
        for (size_t a = 0; a < factor.size(); ++a)
            factor[a] = static_cast<float>(config.epsilon_motion / feature_epsilon[a]);
        for (size_t a = 0; a < factor.size(); ++a) {
            float* __restrict row = R.range.data() + a * factor.size();
            const float fa = factor[a];
            for (size_t b = 0; b < factor.size(); ++b) row[b] *= std::min(fa, factor[b]);
        }
    }

    // Step 2: the background cluster from the features that stay still (static camera).
    std::vector<int> cluster_of(static_cast<size_t>(n), -1);
    std::vector<std::vector<int>> clusters;
    if (config.static_camera) {
        std::vector<int> still;
        for (int a = 0; a < n; ++a)
            if (still_feature[static_cast<size_t>(a)]) still.push_back(a);
        if (still_background) {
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
