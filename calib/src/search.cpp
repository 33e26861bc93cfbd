// SPDX-License-Identifier: MIT
#include "calib/search.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "dem/error.hpp"

namespace calib {
namespace {

// Memoises the residual, counts distinct evaluations, tracks the best point and the stopping rule.
struct Tracker {
  const Residual& residual;
  const SearchProblem& problem;
  std::map<double, double> seen;
  SearchOutcome out;
  bool converged = false;

  double operator()(double x) {
    if (const auto it = seen.find(x); it != seen.end()) return it->second;
    if (budget_spent()) return std::nan("");  // the drivers stop on done() before asking again
    const double r = residual(x);
    seen.emplace(x, r);
    ++out.evaluations;
    if (!std::isnan(r) && (std::isnan(out.best_residual) || std::fabs(r) < std::fabs(out.best_residual))) {
      out.best_residual = r;
      out.best_x = x;
    }
    if (within_tolerance(r, problem.tolerance)) converged = true;
    return r;
  }
  [[nodiscard]] bool budget_spent() const { return out.evaluations >= problem.max_evaluations; }
  [[nodiscard]] bool done() const { return converged || budget_spent(); }
};

// Safeguarded secant on r(x): ratio update first, secant slope after (slope <= 0 or undefined falls
// back to the proportional slope 1), regula falsi (Illinois) once a sign change brackets the root,
// halfway back to the last usable point after a failed evaluation.
void run_secant(Tracker& t, double r0) {
  const SearchProblem& p = t.problem;
  double xa = p.x0, ra = r0;           // last usable point
  double lo = std::nan(""), hi = std::nan(""), rlo = 0.0, rhi = 0.0;  // bracket (r(lo) < 0 < r(hi))
  auto note_bracket = [&](double x, double r) {
    if (r < 0.0 && (std::isnan(lo) || x > lo)) { lo = x; rlo = r; }
    if (r > 0.0 && (std::isnan(hi) || x < hi)) { hi = x; rhi = r; }
  };
  note_bracket(xa, ra);
  double x = std::clamp(xa - ra, p.lower, p.upper);
  while (!t.done()) {
    const double r = t(x);
    if (t.done()) return;
    double next;
    if (std::isnan(r)) {
      next = 0.5 * (x + xa);
    } else {
      note_bracket(x, r);
      double slope = (r - ra) / (x - xa);
      if (!(std::isfinite(slope) && slope > 0.0)) slope = 1.0;
      next = x - r / slope;
      if (!std::isnan(lo) && !std::isnan(hi) && !(next > std::min(lo, hi) && next < std::max(lo, hi)))
        next = lo - rlo * (hi - lo) / (rhi - rlo);  // regula falsi inside the bracket
      xa = x;
      ra = r;
    }
    next = std::clamp(next, p.lower, p.upper);
    if (t.seen.count(next) != 0) {
      t.out.status = SearchStatus::Stalled;
      t.out.message = "secant: no new point (at a bound, or the response is flat)";
      return;
    }
    x = next;
  }
}

}  // namespace

std::optional<Method> parse_method(std::string_view s) {
  if (s == "cobyla") return Method::Cobyla;
  if (s == "bobyqa") return Method::Bobyqa;
  if (s == "secant") return Method::Secant;
  return std::nullopt;
}

std::string_view to_string(Method m) {
  switch (m) {
    case Method::Cobyla: return "cobyla";
    case Method::Bobyqa: return "bobyqa";
    case Method::Secant: return "secant";
  }
  return "?";
}

std::string_view to_string(SearchStatus s) {
  switch (s) {
    case SearchStatus::Converged: return "converged";
    case SearchStatus::MaxEvaluations: return "max_evaluations";
    case SearchStatus::Failed: return "failed";
    case SearchStatus::Stalled: return "stalled";
  }
  return "?";
}

double squared_log_error(double residual) { return std::isnan(residual) ? kFailurePenalty : residual * residual; }

std::function<double(double)> make_objective(Residual r) {
  return [r = std::move(r)](double x) { return squared_log_error(r(x)); };
}

bool within_tolerance(double residual, double tolerance) {
  return !std::isnan(residual) && std::fabs(std::expm1(residual)) <= tolerance;
}

SearchOutcome search(Method method, const SearchProblem& p, const Residual& residual) {
  DEM_ASSERT(p.lower < p.x0 && p.x0 < p.upper, "search: start outside its bounds");
  DEM_ASSERT(p.tolerance > 0.0 && p.max_evaluations >= 1, "search: bad tolerance or budget");
  Tracker t{residual, p, {}, {}, false};
  t.out.best_x = p.x0;
  t.out.best_residual = std::nan("");
  const double r0 = t(p.x0);
  if (!t.done()) {
    if (std::isnan(r0)) {
      t.out.status = SearchStatus::Failed;
      t.out.message = "the start evaluation gave no usable strength, so there is nothing to scale from";
      return t.out;
    }
    if (method == Method::Secant) {
      run_secant(t, r0);
    } else {
      // Proportional model first: the ratio update x1 = x0 - r0. If it misses, NLopt takes over from
      // x1 with its initial step the secant step through (x0, r0) and (x1, r1), so its trust region
      // starts at the scale the remaining error calls for.
      const double x1 = std::clamp(p.x0 - r0, p.lower, p.upper);
      const double r1 = t(x1);
      if (!t.done()) {
        double base = x1, step = 0.0;
        if (std::isnan(r1)) {
          base = p.x0;
          step = x1 - p.x0;
        } else {
          double slope = (r1 - r0) / (x1 - p.x0);
          if (!(std::isfinite(slope) && slope > 0.0)) slope = 1.0;
          step = -r1 / slope;
        }
        t.out.message = detail::run_nlopt(method, p, base, step, [&t](double x) { return t(x); }, [&t] { return t.done(); });
      }
    }
  }
  if (t.converged) {
    t.out.status = SearchStatus::Converged;
    t.out.message.clear();
  } else if (t.budget_spent()) {
    t.out.status = SearchStatus::MaxEvaluations;
    t.out.message = "no evaluation within tolerance after " + std::to_string(t.out.evaluations) + " evaluations";
  } else if (std::isnan(t.out.best_residual)) {
    t.out.status = SearchStatus::Failed;
    if (t.out.message.empty()) t.out.message = "no usable evaluation";
  } else if (t.out.status != SearchStatus::Stalled) {
    t.out.status = SearchStatus::Stalled;
    if (t.out.message.empty()) t.out.message = "the method stopped before reaching the tolerance";
  }
  return t.out;
}

}  // namespace calib
