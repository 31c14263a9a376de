#include "articulate/eval/adjusted_rand.hpp"

#include <cstddef>
#include <map>

namespace articulate::eval {

namespace {

double choose2(int64_t n) { return 0.5 * static_cast<double>(n) * static_cast<double>(n - 1); }

}  // namespace

Contingency contingency_table(const std::vector<int>& truth, const std::vector<int>& estimate) {
    std::map<int, std::size_t> rows, cols;
    std::vector<std::pair<std::size_t, std::size_t>> cells;
    int next_singleton = -1;
    for (std::size_t k = 0; k < truth.size() && k < estimate.size(); ++k) {
        if (truth[k] < 0) continue;
        // A dropped feature gets a fresh (negative) cluster id of its own.
        const int est = estimate[k] >= 0 ? estimate[k] : next_singleton--;
        const std::size_t r = rows.try_emplace(truth[k], rows.size()).first->second;
        const std::size_t c = cols.try_emplace(est, cols.size()).first->second;
        cells.emplace_back(r, c);
    }
    Contingency table(rows.size(), std::vector<int64_t>(cols.size(), 0));
    for (const auto& [r, c] : cells) ++table[r][c];
    return table;
}

double adjusted_rand_index(const Contingency& contingency) {
    // Hubert & Arabie (1985), eq. (5).
    std::vector<int64_t> col_sums;
    double sum_cells = 0.0, sum_rows = 0.0;
    int64_t n = 0;
    for (const auto& row : contingency) {
        if (col_sums.size() < row.size()) col_sums.resize(row.size(), 0);
        int64_t a = 0;
        for (std::size_t j = 0; j < row.size(); ++j) {
            sum_cells += choose2(row[j]);
            a += row[j];
            col_sums[j] += row[j];
        }
        sum_rows += choose2(a);
        n += a;
    }
    double sum_cols = 0.0;
    for (const int64_t b : col_sums) sum_cols += choose2(b);
    if (n < 2) return 1.0;
    const double expected = sum_rows * sum_cols / choose2(n);
    const double max_index = 0.5 * (sum_rows + sum_cols);
    const double denominator = max_index - expected;
    if (denominator == 0.0) return 1.0;
    return (sum_cells - expected) / denominator;
}

double adjusted_rand_index(const std::vector<int>& truth, const std::vector<int>& estimate) {
    return adjusted_rand_index(contingency_table(truth, estimate));
}

}  // namespace articulate::eval
