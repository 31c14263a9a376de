#pragma once
// The quantity Katz 2013's greedy clustering tests (Sec. IV-B): for each pair of features,
// how much the 3-D distance between them varies over the frames in which both have a point.
// Two features on one rigid body keep their distance, so its range stays at the noise level.
// Computed once for all pairs, O(k n^2), instead of the paper's O(k n^3) re-evaluation.
#include <cstdint>
#include <limits>
#include <vector>

#include "articulate/core/feature_tracks.hpp"

namespace articulate::segmentation {

struct PairwiseRanges {
    int n = 0;
    std::vector<float> range;              ///< [m] d_max - d_min, row-major n x n, symmetric
    std::vector<std::uint16_t> covisible;  ///< frames in which both features have a 3-D point

    float range_at(int i, int j) const { return range[idx(i, j)]; }
    int covisible_at(int i, int j) const { return covisible[idx(i, j)]; }

private:
    size_t idx(int i, int j) const {
        return static_cast<size_t>(i) * static_cast<size_t>(n) + static_cast<size_t>(j);
    }
};

/// The 3-D points of n features over k frames, frame-major (entry t * n + a) as separate x, y, z
/// arrays, NaN where feature a has no point in frame t; plus a bit mask of the frames with a
/// point per feature. The layout the O(k n^2) loop of compute_pairwise_ranges streams through.
struct FramePoints {
    int n = 0;
    int k = 0;
    std::vector<float> x, y, z;
    int mask_words = 0;               ///< 64-bit words per feature in `seen`
    std::vector<std::uint64_t> seen;  ///< bit t of feature a: word a * mask_words + t / 64
};

/// The vector instruction sets the O(k n^2) loop and the smoothing are compiled for (x86; one
/// is chosen at run time from what the CPU has). Every version gives bit-identical results.
enum class Simd { Baseline = 0, Avx2 = 1, Avx512 = 2 };

/// The version in use: the best the CPU has, at most the limit (Baseline off x86).
Simd simd_in_use();

/// Caps the version for the whole process (default: no cap), to measure or test one
/// version on a CPU that has a better one.
void set_simd_limit(Simd limit);

/// The listed features' points (indices into tracks); feature a of the result is features[a].
FramePoints frame_points(const FeatureTracks& tracks, const std::vector<int>& features);

/// Replaces each point by the value at its frame of the least-squares line through the
/// feature's points within +-half_window frames (frames with a point only; a frame without a
/// point stays without one): Katz's ranges on raw Kinect depth are dominated by its per-frame
/// noise (GreedyConfig::smoothing_half_window). A line rather than the window's mean, because
/// the mean sits at the mean frame of the points it averages: with frames missing, or at the
/// sequence's ends, two features of one moving body would be moved to different times and their
/// distance would vary with the speed (a moving camera split its background that way). On a
/// point moving at constant velocity the line is exact; on a still one it is the mean.
void smooth_frame_points(FramePoints& points, int half_window);

/// Ranges between the listed features (indices into tracks); entry (a, b) refers to
/// features[a] and features[b]. Pairs never seen together get range 0 and covisible 0.
PairwiseRanges compute_pairwise_ranges(const FeatureTracks& tracks,
                                       const std::vector<int>& features);

/// The same on points already laid out frame-major. With a finite `cap` [m], a range of at
/// least cap may be reported as any value between cap and itself (the computation of such a
/// pair can stop early); ranges below cap are exact. For callers that only compare the ranges
/// with thresholds up to cap. With rows >= 0, only the pairs with one of the first `rows`
/// features are computed (a few more: whole blocks of rows); a pair of two later features may
/// be left at range 0 and covisible 0 (segment_greedy: two still features, both of the
/// background already).
PairwiseRanges compute_pairwise_ranges(const FramePoints& points,
                                       float cap = std::numeric_limits<float>::infinity(),
                                       int rows = -1);

}  // namespace articulate::segmentation
