// Chi-square quantiles and the Hungarian assignment (brute force comparison, seed 9).
#include <algorithm>
#include <numeric>
#include <random>

#include <gtest/gtest.h>

#include "msl/trajectory_estimator/chi_square.hpp"
#include "msl/trajectory_estimator/hungarian.hpp"

namespace msl::trajectory_estimator {
namespace {

TEST(ChiSquare, QuantilesMatchTables) {
  EXPECT_NEAR(chi_square_quantile(0.025, 3), 0.2158, 1e-4);
  EXPECT_NEAR(chi_square_quantile(0.975, 3), 9.3484, 1e-4);
  EXPECT_NEAR(chi_square_quantile(0.025, 6), 1.2373, 1e-4);
  EXPECT_NEAR(chi_square_quantile(0.975, 6), 14.4494, 1e-4);
  EXPECT_NEAR(chi_square_quantile(0.999, 3), 16.2662, 1e-4);
  EXPECT_NEAR(chi_square_quantile(0.95, 1), 3.8415, 1e-4);
  EXPECT_NEAR(chi_square_quantile(0.99, 2), 9.2103, 1e-4);
  EXPECT_NEAR(chi_square_cdf(chi_square_quantile(0.3, 3000), 3000), 0.3, 1e-9);
  EXPECT_NEAR(normal_quantile(0.975), 1.959963985, 1e-8);
}

TEST(Hungarian, MatchesBruteForceOnRandomMatrices) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> c(0.0, 10.0), f(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 5, m = 1 + (trial / 5) % 6;
    Eigen::MatrixXd cost(n, m);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < m; ++j) cost(i, j) = f(rng) < 0.3 ? 1e9 : c(rng);
    const std::vector<int> a = solve_assignment(cost, 1e9);
    int pairs = 0;
    double total = 0.0;
    std::vector<int> used(m, 0);
    for (int i = 0; i < n; ++i) {
      if (a[i] < 0) continue;
      ASSERT_LT(cost(i, a[i]), 1e9);
      ASSERT_EQ(used[a[i]]++, 0);
      ++pairs;
      total += cost(i, a[i]);
    }
    // Brute force over column permutations (rows <= 5, cols <= 6): most pairs, then least cost.
    std::vector<int> cols(std::max(n, m));
    std::iota(cols.begin(), cols.end(), 0);
    int best_pairs = -1;
    double best_cost = 0.0;
    do {
      int p = 0;
      double t = 0.0;
      for (int i = 0; i < n; ++i) {
        if (cols[i] < m && cost(i, cols[i]) < 1e9) {
          ++p;
          t += cost(i, cols[i]);
        }
      }
      if (p > best_pairs || (p == best_pairs && t < best_cost)) {
        best_pairs = p;
        best_cost = t;
      }
    } while (std::next_permutation(cols.begin(), cols.end()));
    EXPECT_EQ(pairs, best_pairs) << "trial " << trial;
    EXPECT_NEAR(total, best_cost, 1e-9) << "trial " << trial;
  }
}

}  // namespace
}  // namespace msl::trajectory_estimator
