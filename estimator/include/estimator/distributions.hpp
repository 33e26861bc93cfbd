// SPDX-License-Identifier: MIT
#pragma once
/// The few distribution functions `discover` needs: the F-test p-value and the Student-t quantile
/// for confidence intervals, both through the regularised incomplete beta function (Numerical
/// Recipes, 3rd ed., section 6.4: Lentz's continued fraction). Accurate to about 1e-12 relative.
namespace estimator {

/// I_x(a, b), a, b > 0, x in [0, 1] (DEM_ASSERT otherwise).
[[nodiscard]] double regularized_incomplete_beta(double a, double b, double x);

/// P(F > f) for F ~ F(d1, d2), d1, d2 > 0; 1 for f <= 0.
[[nodiscard]] double f_survival(double f, double d1, double d2);

/// Two-sided P(|T| > t) for T ~ Student t with `dof` > 0 degrees of freedom.
[[nodiscard]] double t_two_sided_p(double t, double dof);

/// The t with P(T <= t) = p, p in (0, 1), for `dof` > 0 degrees of freedom (bisection on
/// t_two_sided_p, to 1e-12 relative).
[[nodiscard]] double student_t_quantile(double p, double dof);

}  // namespace estimator
