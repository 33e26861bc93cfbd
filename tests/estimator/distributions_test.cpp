// SPDX-License-Identifier: MIT
// F and t distribution functions against tabulated values (Abramowitz & Stegun tables 26.9, 26.10).
#include <gtest/gtest.h>

#include <cmath>

#include "estimator/distributions.hpp"

namespace {

namespace est = estimator;

TEST(Distributions, IncompleteBetaClosedForms) {
  EXPECT_NEAR(est::regularized_incomplete_beta(2.0, 2.0, 0.5), 0.5, 1e-14);
  EXPECT_NEAR(est::regularized_incomplete_beta(1.0, 1.0, 0.3), 0.3, 1e-14);  // uniform
  // I_x(a, 1) = x^a; I_x(1, b) = 1 - (1 - x)^b.
  EXPECT_NEAR(est::regularized_incomplete_beta(3.5, 1.0, 0.7), std::pow(0.7, 3.5), 1e-13);
  EXPECT_NEAR(est::regularized_incomplete_beta(1.0, 4.0, 0.2), 1.0 - std::pow(0.8, 4.0), 1e-13);
  EXPECT_NEAR(est::regularized_incomplete_beta(2.5, 7.0, 0.9) + est::regularized_incomplete_beta(7.0, 2.5, 0.1), 1.0,
              1e-13);
  EXPECT_EQ(est::regularized_incomplete_beta(2.0, 3.0, 0.0), 0.0);
  EXPECT_EQ(est::regularized_incomplete_beta(2.0, 3.0, 1.0), 1.0);
}

TEST(Distributions, FSurvivalAtTabulatedCriticalValues) {
  EXPECT_NEAR(est::f_survival(4.9646, 1, 10), 0.05, 1e-5);
  EXPECT_NEAR(est::f_survival(18.513, 1, 2), 0.05, 1e-5);
  EXPECT_NEAR(est::f_survival(3.4928, 2, 20), 0.05, 1e-5);
  EXPECT_NEAR(est::f_survival(7.5625, 1, 30), 0.01, 1e-5);
  EXPECT_EQ(est::f_survival(0.0, 1, 5), 1.0);
  EXPECT_EQ(est::f_survival(INFINITY, 1, 5), 0.0);
}

TEST(Distributions, StudentTQuantiles) {
  EXPECT_NEAR(est::student_t_quantile(0.975, 1), 12.7062, 1e-4);
  EXPECT_NEAR(est::student_t_quantile(0.975, 2), 4.30265, 1e-5);
  EXPECT_NEAR(est::student_t_quantile(0.975, 10), 2.22814, 1e-5);
  EXPECT_NEAR(est::student_t_quantile(0.975, 1000), 1.96234, 1e-5);
  EXPECT_NEAR(est::student_t_quantile(0.025, 10), -2.22814, 1e-5);
  EXPECT_EQ(est::student_t_quantile(0.5, 3), 0.0);
  EXPECT_NEAR(est::t_two_sided_p(2.22814, 10), 0.05, 1e-6);
}

}  // namespace
