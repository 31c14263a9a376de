#pragma once
// The quantity Katz 2013's greedy clustering tests (Sec. IV-B): for each pair of features,
// how much the 3-D distance between them varies over the frames in which both have a point.
// Two features on one rigid body keep their distance, so its range stays at the noise level.
// Computed once for all pairs, O(k n^2), instead of the paper's O(k n^3) re-evaluation.
#include <cstdint>
#include <vector>

#include "articulate/core/feature_tracks.hpp"

namespace articulate::segmentation {

struct PairwiseRanges {
    int n = 0;
    std::vector<float> range;            ///< [m] d_max - d_min, row-major n x n, symmetric
    std::vector<std::uint16_t> covisible;  ///< frames in which both features have a 3-D point

    float range_at(int i, int j) const { return range[idx(i, j)]; }
    int covisible_at(int i, int j) const { return covisible[idx(i, j)]; }

private:
    size_t idx(int i, int j) const {
        return static_cast<size_t>(i) * static_cast<size_t>(n) + static_cast<size_t>(j);
    }
};

/// Ranges between the listed features (indices into tracks); entry (a, b) refers to
/// features[a] and features[b]. Pairs never seen together get range 0 and covisible 0.
PairwiseRanges compute_pairwise_ranges(const FeatureTracks& tracks, const std::vector<int>& features);

}  // namespace articulate::segmentation
