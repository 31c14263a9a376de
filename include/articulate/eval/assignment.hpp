#pragma once
// Optimal one-to-one assignment (Kuhn-Munkres / Hungarian algorithm, O(n^3)) on a rectangular
// cost matrix: the matching of estimated to true bodies.
#include <Eigen/Core>
#include <vector>

namespace articulate::eval {

/// Minimises the total cost of assigning rows to distinct columns; every row gets a column
/// when rows <= cols, else every column gets a row. result[row] = column or -1.
std::vector<int> min_cost_assignment(const Eigen::MatrixXd& cost);

}  // namespace articulate::eval
