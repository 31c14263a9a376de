#include <gtest/gtest.h>

#include <random>

#include "articulate/eval/adjusted_rand.hpp"

namespace articulate::eval {
namespace {

// Independent oracle: count pairs of items directly (same/different in each partition) and
// use the pair-confusion form of the ARI, 2 (n00 n11 - n01 n10) /
// ((n00 + n01)(n01 + n11) + (n00 + n10)(n10 + n11)).
double ari_by_pairs(const std::vector<int>& a, const std::vector<int>& b) {
    double n11 = 0, n10 = 0, n01 = 0, n00 = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        for (size_t j = i + 1; j < a.size(); ++j) {
            const bool sa = a[i] == a[j], sb = b[i] == b[j];
            n11 += sa && sb;
            n10 += sa && !sb;
            n01 += !sa && sb;
            n00 += !sa && !sb;
        }
    }
    const double d = (n00 + n01) * (n01 + n11) + (n00 + n10) * (n10 + n11);
    return d == 0 ? 1.0 : 2.0 * (n00 * n11 - n01 * n10) / d;
}

TEST(AdjustedRand, HandComputedContingencyTable) {
    // rows a = (3, 3), columns b = (2, 2, 2), cells C(2,2) + C(2,2) = 2, C(6,2) = 15:
    // E = 6 * 3 / 15 = 1.2, max = 4.5, ARI = 0.8 / 3.3 = 8 / 33.
    const Contingency t{{2, 1, 0}, {0, 1, 2}};
    EXPECT_NEAR(adjusted_rand_index(t), 8.0 / 33.0, 1e-12);
    EXPECT_NEAR(adjusted_rand_index({0, 0, 0, 1, 1, 1}, {0, 0, 1, 1, 2, 2}), 8.0 / 33.0, 1e-12);
}

TEST(AdjustedRand, SecondHandComputedTable) {
    // {{3,0},{1,2}}: cells 3 + 1 = 4, rows (3,3) -> 6, cols (4,2) -> 7, C(6,2) = 15:
    // E = 42 / 15 = 2.8, max = 6.5, ARI = 1.2 / 3.7 = 12 / 37.
    EXPECT_NEAR(adjusted_rand_index(Contingency{{3, 0}, {1, 2}}), 12.0 / 37.0, 1e-12);
}

TEST(AdjustedRand, IdentityAndRelabellingGiveOne) {
    EXPECT_DOUBLE_EQ(adjusted_rand_index({0, 0, 1, 1, 2}, {5, 5, 7, 7, 1}), 1.0);
    EXPECT_DOUBLE_EQ(adjusted_rand_index({0, 0, 0}, {3, 3, 3}), 1.0);  // both trivial
}

TEST(AdjustedRand, UnknownTruthIsLeftOutAndDroppedFeaturesAreSingletons) {
    // The third item has no true label: it does not count.
    EXPECT_DOUBLE_EQ(adjusted_rand_index({0, 0, -1, 1, 1}, {0, 0, 0, 1, 1}), 1.0);
    // Dropped (-1) items are each their own cluster, not one cluster of "dropped".
    const std::vector<int> truth{0, 0, 0, 1, 1, 1};
    const std::vector<int> est{0, -1, -1, 1, 1, 1};
    EXPECT_NEAR(adjusted_rand_index(truth, est), ari_by_pairs(truth, {0, 10, 11, 1, 1, 1}), 1e-12);
    const Contingency t = contingency_table(truth, est);
    ASSERT_EQ(t.size(), 2u);
    EXPECT_EQ(t[0].size(), 4u);
}

TEST(AdjustedRand, MatchesBruteForcePairCounting) {
    std::mt19937 rng(7);
    for (int trial = 0; trial < 200; ++trial) {
        const int n = 2 + static_cast<int>(rng() % 40);
        const int ka = 1 + static_cast<int>(rng() % 5), kb = 1 + static_cast<int>(rng() % 5);
        std::vector<int> a(n), b(n);
        for (int i = 0; i < n; ++i) {
            a[i] = static_cast<int>(rng() % ka);
            // Correlated with a half of the time so that high values are exercised too.
            b[i] = (rng() % 2) ? a[i] : static_cast<int>(rng() % kb);
        }
        EXPECT_NEAR(adjusted_rand_index(a, b), ari_by_pairs(a, b), 1e-9) << "trial " << trial;
    }
}

}  // namespace
}  // namespace articulate::eval
