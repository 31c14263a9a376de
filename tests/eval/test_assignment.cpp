#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "articulate/eval/assignment.hpp"

namespace articulate::eval {
namespace {

// Oracle: try every injective assignment of the smaller side (<= 6 elements).
double brute_force_min(const Eigen::MatrixXd& c) {
    const bool rows_small = c.rows() <= c.cols();
    const Eigen::MatrixXd a = rows_small ? c : Eigen::MatrixXd(c.transpose());
    std::vector<int> cols(static_cast<size_t>(a.cols()));
    std::iota(cols.begin(), cols.end(), 0);
    double best = 1e300;
    do {
        double s = 0;
        for (int i = 0; i < a.rows(); ++i) s += a(i, cols[static_cast<size_t>(i)]);
        best = std::min(best, s);
    } while (std::next_permutation(cols.begin(), cols.end()));
    return best;
}

TEST(Assignment, HandExample) {
    Eigen::MatrixXd c(3, 3);
    c << 4, 1, 3, 2, 0, 5, 3, 2, 2;
    const std::vector<int> a = min_cost_assignment(c);
    EXPECT_EQ(a, (std::vector<int>{1, 0, 2}));  // 1 + 2 + 2 = 5
}

TEST(Assignment, MatchesBruteForceOnRandomRectangularMatrices) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 5.0);
    for (int trial = 0; trial < 300; ++trial) {
        const int rows = 1 + static_cast<int>(rng() % 6), cols = 1 + static_cast<int>(rng() % 6);
        Eigen::MatrixXd c(rows, cols);
        for (int i = 0; i < rows; ++i)
            for (int j = 0; j < cols; ++j) c(i, j) = u(rng);
        const std::vector<int> a = min_cost_assignment(c);
        ASSERT_EQ(static_cast<int>(a.size()), rows);
        double total = 0;
        std::vector<bool> used(static_cast<size_t>(cols), false);
        int assigned = 0;
        for (int i = 0; i < rows; ++i) {
            if (a[static_cast<size_t>(i)] < 0) continue;
            ASSERT_FALSE(used[static_cast<size_t>(a[static_cast<size_t>(i)])]);
            used[static_cast<size_t>(a[static_cast<size_t>(i)])] = true;
            total += c(i, a[static_cast<size_t>(i)]);
            ++assigned;
        }
        EXPECT_EQ(assigned, std::min(rows, cols));
        EXPECT_NEAR(total, brute_force_min(c), 1e-9) << "trial " << trial;
    }
}

TEST(Assignment, EmptyMatrix) {
    EXPECT_EQ(min_cost_assignment(Eigen::MatrixXd(2, 0)), (std::vector<int>{-1, -1}));
    EXPECT_TRUE(min_cost_assignment(Eigen::MatrixXd(0, 3)).empty());
}

}  // namespace
}  // namespace articulate::eval
