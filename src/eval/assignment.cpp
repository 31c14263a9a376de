#include "articulate/eval/assignment.hpp"

#include <limits>

namespace articulate::eval {

namespace {

// Kuhn-Munkres with row and column potentials (Jonker-Volgenant style shortest augmenting
// paths), for n rows <= m columns. Returns row -> column.
std::vector<int> assign_rows(const Eigen::MatrixXd& a) {
    const int n = static_cast<int>(a.rows()), m = static_cast<int>(a.cols());
    const double inf = std::numeric_limits<double>::infinity();
    // 1-based arrays; column 0 is a virtual start column.
    std::vector<double> u(n + 1, 0.0), v(m + 1, 0.0);
    std::vector<int> row_of_col(m + 1, 0), way(m + 1, 0);
    for (int i = 1; i <= n; ++i) {
        row_of_col[0] = i;
        int j0 = 0;
        std::vector<double> min_to(m + 1, inf);
        std::vector<bool> used(m + 1, false);
        do {
            used[j0] = true;
            const int i0 = row_of_col[j0];
            double delta = inf;
            int j1 = 0;
            for (int j = 1; j <= m; ++j) {
                if (used[j]) continue;
                const double reduced = a(i0 - 1, j - 1) - u[i0] - v[j];
                if (reduced < min_to[j]) {
                    min_to[j] = reduced;
                    way[j] = j0;
                }
                if (min_to[j] < delta) {
                    delta = min_to[j];
                    j1 = j;
                }
            }
            for (int j = 0; j <= m; ++j) {
                if (used[j]) {
                    u[row_of_col[j]] += delta;
                    v[j] -= delta;
                } else {
                    min_to[j] -= delta;
                }
            }
            j0 = j1;
        } while (row_of_col[j0] != 0);
        // Augment along the alternating path back to the virtual column.
        do {
            const int j1 = way[j0];
            row_of_col[j0] = row_of_col[j1];
            j0 = j1;
        } while (j0 != 0);
    }
    std::vector<int> col_of_row(static_cast<size_t>(n), -1);
    for (int j = 1; j <= m; ++j)
        if (row_of_col[j] > 0) col_of_row[static_cast<size_t>(row_of_col[j] - 1)] = j - 1;
    return col_of_row;
}

}  // namespace

std::vector<int> min_cost_assignment(const Eigen::MatrixXd& cost) {
    if (cost.rows() == 0 || cost.cols() == 0) return std::vector<int>(cost.rows(), -1);
    if (cost.rows() <= cost.cols()) return assign_rows(cost);
    const std::vector<int> row_of_col = assign_rows(cost.transpose());
    std::vector<int> col_of_row(static_cast<size_t>(cost.rows()), -1);
    for (size_t c = 0; c < row_of_col.size(); ++c)
        if (row_of_col[c] >= 0)
            col_of_row[static_cast<size_t>(row_of_col[c])] = static_cast<int>(c);
    return col_of_row;
}

}  // namespace articulate::eval
