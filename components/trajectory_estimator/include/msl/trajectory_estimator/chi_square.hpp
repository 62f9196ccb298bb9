// Chi-square and normal quantiles for gates and consistency checks (no dependency on a stats library).
#pragma once

namespace msl::trajectory_estimator {

/// Standard normal quantile (inverse CDF), Acklam's rational approximation refined by one Halley step
/// (|error| < 1e-12 for p in (0, 1)).
double normal_quantile(double p);

/// Chi-square quantile for dof degrees of freedom: exact closed forms for dof 1 and 2, otherwise
/// Wilson-Hilferty refined by Newton steps on the regularised incomplete gamma function (relative error <
/// 1e-8).
double chi_square_quantile(double p, double dof);

/// Chi-square CDF P(X <= x) for dof degrees of freedom.
double chi_square_cdf(double x, double dof);

}  // namespace msl::trajectory_estimator
