// SPDX-License-Identifier: MIT
// The calibration search on plain callables (no DEM, no files): the objective's shape, the stopping
// rule, the ratio update as the second point of every method, evaluation counts from near and far
// starts on known monotone laws, failed evaluations as data, and exceptions passed through.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <stdexcept>
#include <vector>

#include "calib/search.hpp"

namespace {

using calib::Method;
using calib::SearchProblem;
using calib::SearchStatus;

// A known monotone law in log space: r(x) = b (x - x*) + c (x - x*)^2 (b = 1, c = 0 is exact
// proportionality of strength and bond strength).
struct Law {
  double b = 1.0, c = 0.0, xs = std::log(30e6);
  [[nodiscard]] double operator()(double x) const {
    const double d = x - xs;
    return b * d + c * d * d;
  }
};

SearchProblem problem_from(double x0, double tol = 0.02) {
  SearchProblem p;
  p.x0 = x0;
  p.lower = std::log(1e6);
  p.upper = std::log(1e9);
  p.tolerance = tol;
  p.max_evaluations = 20;
  return p;
}

constexpr Method kMethods[] = {Method::Cobyla, Method::Bobyqa, Method::Secant};

TEST(Objective, IsTheSquaredLogErrorWithAPenaltyForFailures) {
  EXPECT_DOUBLE_EQ(calib::squared_log_error(std::log(1.1)), std::log(1.1) * std::log(1.1));
  EXPECT_DOUBLE_EQ(calib::squared_log_error(std::nan("")), calib::kFailurePenalty);
  const auto f = calib::make_objective([](double x) { return x - 2.0; });
  EXPECT_DOUBLE_EQ(f(2.0), 0.0);
  EXPECT_DOUBLE_EQ(f(3.0), 1.0);
  EXPECT_TRUE(calib::within_tolerance(std::log(1.019), 0.02));
  EXPECT_TRUE(calib::within_tolerance(std::log(0.981), 0.02));
  EXPECT_FALSE(calib::within_tolerance(std::log(1.021), 0.02));
  EXPECT_FALSE(calib::within_tolerance(std::nan(""), 0.02));
}

TEST(Search, ParsesMethodNames) {
  for (const Method m : kMethods) EXPECT_EQ(calib::parse_method(calib::to_string(m)), m);
  EXPECT_FALSE(calib::parse_method("newton"));
}

TEST(Search, AStartWithinToleranceCostsOneEvaluation) {
  const Law law;
  for (const Method m : kMethods) {
    const auto out = calib::search(m, problem_from(law.xs + 0.01), law);
    EXPECT_EQ(out.status, SearchStatus::Converged) << calib::to_string(m);
    EXPECT_EQ(out.evaluations, 1u);
  }
}

TEST(Search, TheSecondPointIsTheRatioUpdate) {
  // Exact proportionality: sigma1 = sigma0 * target / simulated hits the root, for every method.
  const Law law;
  for (const Method m : kMethods) {
    std::vector<double> xs;
    const auto out = calib::search(m, problem_from(law.xs + 0.7), [&](double x) {
      xs.push_back(x);
      return law(x);
    });
    ASSERT_EQ(out.status, SearchStatus::Converged) << calib::to_string(m);
    ASSERT_EQ(xs.size(), 2u) << calib::to_string(m);
    EXPECT_NEAR(xs[1], law.xs, 1e-9) << calib::to_string(m);
    EXPECT_NEAR(out.best_x, law.xs, 1e-9);
  }
}

// Evaluations over a family of laws (slope 0.8-1.2, curvature -0.1..0.1) from starts at a given
// distance |r0| on both sides.
struct Counts {
  double mean = 0.0;
  std::size_t max = 0;
  bool all_converged = true;
};

Counts count(Method m, double r0) {
  Counts c;
  std::size_t n = 0, total = 0;
  for (const double b : {0.8, 0.9, 1.0, 1.1, 1.2})
    for (const double cc : {-0.1, 0.0, 0.1})
      for (const double sign : {-1.0, 1.0}) {
        const Law law{b, cc};
        const auto out = calib::search(m, problem_from(law.xs + sign * r0 / b), law);
        c.all_converged = c.all_converged && out.status == SearchStatus::Converged;
        EXPECT_LE(std::fabs(std::expm1(law(out.best_x))), 0.02);
        total += out.evaluations;
        c.max = std::max(c.max, out.evaluations);
        ++n;
      }
  c.mean = static_cast<double>(total) / static_cast<double>(n);
  return c;
}

TEST(Search, WarmStartsConvergeInAtMostThreeEvaluations) {
  // A start within 10 % (what a good estimator gives): the "never more than 3".
  for (const Method m : kMethods)
    for (const double r0 : {0.03, 0.1}) {
      const Counts c = count(m, r0);
      EXPECT_TRUE(c.all_converged) << calib::to_string(m);
      EXPECT_LE(c.max, 3u) << calib::to_string(m) << " r0 " << r0;
      EXPECT_LE(c.mean, 2.3) << calib::to_string(m) << " r0 " << r0;
    }
}

TEST(Search, ColdStartsConvergeAndCostMoreThanWarmOnes) {
  for (const Method m : kMethods) {
    const Counts warm = count(m, 0.05), cold = count(m, std::log(3.0));
    EXPECT_TRUE(cold.all_converged) << calib::to_string(m);
    EXPECT_GT(cold.mean, warm.mean) << calib::to_string(m);
    EXPECT_LE(cold.max, 8u) << calib::to_string(m);
  }
}

TEST(Search, BobyqaNeedsAtLeastAsManyEvaluationsAsCobylaAndTheSecantFromFar) {
  const double r0 = std::log(3.0);
  const Counts cobyla = count(Method::Cobyla, r0), bobyqa = count(Method::Bobyqa, r0),
               secant = count(Method::Secant, r0);
  for (const double d : {0.03, 0.1, std::log(1.5), std::log(3.0)}) {
    std::printf("start off by %4.0f %%: evaluations mean/max", 100.0 * std::expm1(d));
    for (const Method m : kMethods) {
      const Counts c = count(m, d);
      std::printf("  %s %.2f/%zu", std::string(calib::to_string(m)).c_str(), c.mean, c.max);
    }
    std::printf("\n");
  }
  EXPECT_LE(cobyla.mean, bobyqa.mean);
  EXPECT_LE(cobyla.mean, secant.mean + 0.2);
  EXPECT_LE(cobyla.max, 5u);
}

TEST(Search, FailedEvaluationsAreDataNotExceptions) {
  // Bonds below 20 MPa "diverge": the start fails, so there is nothing to scale from.
  const Law law;
  auto failing_below = [&](double limit) {
    return [&law, limit](double x) { return x < std::log(limit) ? std::nan("") : law(x); };
  };
  for (const Method m : kMethods) {
    const auto out = calib::search(m, problem_from(std::log(10e6)), failing_below(20e6));
    EXPECT_EQ(out.status, SearchStatus::Failed) << calib::to_string(m);
    EXPECT_EQ(out.evaluations, 1u);
    EXPECT_FALSE(out.message.empty());
  }
  // A failure on the way (the ratio update lands in the failing region) is stepped around.
  const Law steep{0.6, 0.0};
  for (const Method m : kMethods) {
    const auto out = calib::search(m, problem_from(steep.xs + 0.9), [&](double x) {
      return x < steep.xs - 0.3 ? std::nan("") : steep(x);
    });
    EXPECT_EQ(out.status, SearchStatus::Converged) << calib::to_string(m);
  }
}

TEST(Search, StopsAtTheEvaluationBudgetWhenTheTargetIsOutOfReach) {
  // The strength barely depends on the bonds and stays 60 % too high: no bond strength reaches it.
  const auto unreachable = [](double x) { return 0.5 + 0.001 * x; };
  for (const Method m : kMethods) {
    auto p = problem_from(std::log(30e6));
    p.max_evaluations = 4;
    std::size_t calls = 0;
    const auto out = calib::search(m, p, [&](double x) {
      ++calls;
      return unreachable(x);
    });
    EXPECT_NE(out.status, SearchStatus::Converged) << calib::to_string(m);
    EXPECT_LE(out.evaluations, 4u);
    EXPECT_EQ(calls, out.evaluations) << "each distinct point is evaluated once";
  }
}

TEST(Search, ExceptionsFromTheResidualPropagateUnchanged) {
  struct DiskFull : std::runtime_error {
    using std::runtime_error::runtime_error;
  };
  const Law law;
  for (const Method m : kMethods) {
    int calls = 0;
    EXPECT_THROW((void)calib::search(m, problem_from(law.xs + 0.5), [&](double x) {
      if (++calls == 2) throw DiskFull("history not writable");
      return law(x);
    }), DiskFull) << calib::to_string(m);
  }
}

TEST(Search, IsDeterministic) {
  const Law law{0.9, 0.05};
  for (const Method m : kMethods) {
    std::vector<double> a, b;
    (void)calib::search(m, problem_from(law.xs + 1.0), [&](double x) { a.push_back(x); return law(x); });
    (void)calib::search(m, problem_from(law.xs + 1.0), [&](double x) { b.push_back(x); return law(x); });
    EXPECT_EQ(a, b) << calib::to_string(m);
  }
}

}  // namespace
