// Minimum-cost assignment (Hungarian / Kuhn-Munkres with potentials, O(n^2 m)).
#pragma once

#include <vector>

#include <Eigen/Core>

namespace msl::trajectory_estimator {

/// Minimum-cost assignment of rows to columns of a rectangular cost matrix. Entries >= infeasible_cost are
/// forbidden (never returned). Returns, for each row, the assigned column or -1. Maximises the number of
/// feasible pairs first, then minimises their total cost (for costs well below infeasible_cost).
std::vector<int> solve_assignment(const Eigen::MatrixXd& cost, double infeasible_cost = 1e9);

}  // namespace msl::trajectory_estimator
