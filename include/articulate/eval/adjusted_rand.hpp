#pragma once
// Adjusted Rand index (Hubert & Arabie 1985, "Comparing partitions", J. Classification 2)
// between the true bodies of the tracked features and the estimated segmentation.
#include <cstdint>
#include <vector>

namespace articulate::eval {

/// contingency[i][j] = number of items in true class i and estimated cluster j.
using Contingency = std::vector<std::vector<int64_t>>;

/// Contingency table of two labelings of the same items. Items whose true label is negative
/// (unknown) are left out; items with a negative estimated label (dropped by the segmentation)
/// each form a cluster of their own, so dropping is never rewarded.
Contingency contingency_table(const std::vector<int>& truth, const std::vector<int>& estimate);

/// ARI = (sum_ij C(n_ij,2) - E) / (0.5 (sum_i C(a_i,2) + sum_j C(b_j,2)) - E),
/// E = sum_i C(a_i,2) sum_j C(b_j,2) / C(n,2). 1 for identical partitions, about 0 for
/// chance. When the denominator is zero (both partitions trivial, or n < 2) it returns 1.
double adjusted_rand_index(const Contingency& contingency);
double adjusted_rand_index(const std::vector<int>& truth, const std::vector<int>& estimate);

}  // namespace articulate::eval
