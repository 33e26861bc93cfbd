// SPDX-License-Identifier: MIT
#pragma once
/// The one-dimensional search of a bond-strength calibration, on x = ln(sigma_pb / Pa), as plain
/// callables (testable without NLopt or the DEM).
///
/// Why this shape. In a bonded-particle model the peak stress is close to proportional to the bond
/// strength (all forces scale with the strengths when the response is quasi-static; our DEM gives
/// d ln(peak) / d ln(sigma_pb) = 1.0-1.03), so r(x) = ln(simulated / target) is close to x - x*:
/// a line of slope ~1. The proportional model therefore predicts the root from one evaluation:
/// x1 = x0 - r0, i.e. sigma1 = sigma0 * target / simulated (the ratio update).
///   - Cobyla (default): the start, then the ratio update; if that misses, NLopt LN_COBYLA takes
///     over from x1 for "the weakest bonds that reach the target strength": minimise x subject to
///     r(x) >= 0. Its variable is preconditioned, x = x1 + s y, with s the secant step through the
///     two evaluations, and initial step 1 (so its first new point is the secant prediction and
///     its trust region starts at the scale of the remaining error). COBYLA works from linear
///     models of the constraint on n + 1 = 2 points: in one dimension a secant inside a trust
///     region, i.e. the proportional model with a safeguard; bounded and derivative-free.
///     (Started at x0 with the ratio update as its initial step instead, COBYLA spends about one
///     evaluation more from far starts: its trust region is then far larger than the remaining step
///     and it takes geometry-improving steps first.)
///   - Bobyqa: the same, with NLopt LN_BOBYQA minimising r(x)^2. Its quadratic model needs
///     2n + 1 = 3 points, so when the secant prediction misses it spends one evaluation on the far
///     side of x1.
///   - Secant: a safeguarded secant (regula falsi once the root is bracketed) without NLopt, as a
///     reference for what the linear model alone costs.
/// Measured on known laws (tests/calib/search_test.cpp; README "Calibration"): a start within 10 %
/// needs 1-3 evaluations with every method; a start a factor 3 off ~3 (Cobyla, secant) to ~3.3
/// (Bobyqa) on average.
///
/// Stopping rule, for every method: |simulated / target - 1| <= tolerance at an evaluated point.
/// A failed evaluation (residual NaN) is never an exception: COBYLA sees it as infeasible (target
/// not shown to be reached, pushes to stronger bonds), BOBYQA as the penalty kFailurePenalty, the
/// secant steps back halfway to the last usable point. A failed ratio update hands NLopt x0 with
/// the ratio step instead of the secant.
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

namespace calib {

enum class Method { Cobyla, Bobyqa, Secant };
[[nodiscard]] std::optional<Method> parse_method(std::string_view s);  ///< cobyla|bobyqa|secant
[[nodiscard]] std::string_view to_string(Method m);

/// r(x) = ln(simulated / target) at x = ln(sigma_pb / Pa); NaN when no run gave a usable value.
using Residual = std::function<double(double log_sigma)>;

/// Objective value of a failed evaluation for the least-squares form: (ln r)^2 at r = e^5.
inline constexpr double kFailurePenalty = 25.0;
/// Constraint violation of a failed evaluation for the COBYLA form (as if r = -5).
inline constexpr double kFailureViolation = 5.0;

/// (ln(simulated / target))^2, or kFailurePenalty for NaN: the plain objective double(double).
[[nodiscard]] double squared_log_error(double residual);
/// The objective as a callable of ln(sigma_pb): squared_log_error(r(x)).
[[nodiscard]] std::function<double(double)> make_objective(Residual r);
/// |exp(r) - 1| <= tolerance (false for NaN).
[[nodiscard]] bool within_tolerance(double residual, double tolerance);

struct SearchProblem {
  double x0 = 0.0;                  ///< ln(start sigma_pb / Pa)
  double lower = 0.0, upper = 0.0;  ///< bounds on x, lower < x0 < upper
  double tolerance = 0.02;          ///< on |simulated / target - 1|
  std::size_t max_evaluations = 20; ///< distinct x evaluated
};

enum class SearchStatus { Converged, MaxEvaluations, Failed, Stalled };
[[nodiscard]] std::string_view to_string(SearchStatus s);

struct SearchOutcome {
  SearchStatus status = SearchStatus::Failed;
  std::string message;
  std::size_t evaluations = 0;   ///< distinct x given to the residual
  double best_x = 0.0;           ///< smallest |r| among usable evaluations (x0 if none)
  double best_residual = 0.0;    ///< NaN if no usable evaluation
};

/// Runs `method` from x0 until the stopping rule holds, the budget is spent, or the method stops.
/// The residual is called at most once per distinct x. Exceptions thrown by `residual` (bugs,
/// unwritable history) propagate unchanged after the optimiser has been stopped.
[[nodiscard]] SearchOutcome search(Method method, const SearchProblem& problem, const Residual& residual);

namespace detail {
/// The NLopt adapter (nlopt_driver.cpp): Cobyla or Bobyqa on x = base + step * y from y = 0 with
/// initial step 1; `r` is memoised by the caller, `done` says when to stop. Returns how NLopt
/// ended when it ended on its own ("" when stopped by `done`).
[[nodiscard]] std::string run_nlopt(Method method, const SearchProblem& problem, double base, double step,
                                    const Residual& r, const std::function<bool()>& done);
}  // namespace detail

}  // namespace calib
