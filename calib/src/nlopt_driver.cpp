// SPDX-License-Identifier: MIT
/// The only file that talks to NLopt (search.hpp explains the formulation).
#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <string>
#include <vector>

#include "calib/search.hpp"

namespace calib::detail {
namespace {

struct Data {
  nlopt::opt* opt;
  const Residual* residual;
  const std::function<bool()>* done;
  double x0, s;                // x = x0 + s * y
  std::exception_ptr error;    // re-thrown after optimize(): NLopt's wrapper would mask its type
};

// Never throws into NLopt: stops it instead (on success or on an exception).
double residual_at(Data& d, double y) {
  try {
    const double r = (*d.residual)(d.x0 + d.s * y);
    if ((*d.done)()) d.opt->force_stop();
    return r;
  } catch (...) {
    d.error = std::current_exception();
    d.opt->force_stop();
    return std::nan("");
  }
}

double weakest_bond(unsigned, const double* y, double*, void* v) { return static_cast<Data*>(v)->s * y[0]; }

double target_reached(unsigned, const double* y, double*, void* v) {  // NLopt form c(y) <= 0
  const double r = residual_at(*static_cast<Data*>(v), y[0]);
  return std::isnan(r) ? kFailureViolation : -r;
}

double squared_error(unsigned, const double* y, double*, void* v) {
  return squared_log_error(residual_at(*static_cast<Data*>(v), y[0]));
}

}  // namespace

std::string run_nlopt(Method method, const SearchProblem& p, double base, double step, const Residual& r,
                      const std::function<bool()>& done) {
  const double s = step;  // x = base + s y: y = 1 is the step the caller's model predicts
  const double ya = (p.lower - base) / s, yb = (p.upper - base) / s;
  nlopt::opt opt(method == Method::Cobyla ? nlopt::LN_COBYLA : nlopt::LN_BOBYQA, 1);
  opt.set_lower_bounds(std::min(ya, yb));
  opt.set_upper_bounds(std::max(ya, yb));
  opt.set_initial_step(1.0);
  opt.set_xtol_abs(1e-3 * p.tolerance / std::fabs(s));  // far finer than the tolerance needs
  opt.set_maxeval(static_cast<int>(4 * p.max_evaluations + 8));  // calls, memoised ones included
  Data d{&opt, &r, &done, base, s, nullptr};
  if (method == Method::Cobyla) {
    opt.set_min_objective(weakest_bond, &d);
    opt.add_inequality_constraint(target_reached, &d, 0.0);
  } else {
    opt.set_min_objective(squared_error, &d);
  }
  std::vector<double> y{0.0};
  double f = 0.0;
  std::string note;
  try {
    const nlopt::result res = opt.optimize(y, f);
    note = std::string("NLopt ") + nlopt_result_to_string(static_cast<nlopt_result>(res));
  } catch (const nlopt::forced_stop&) {
    // our stopping rule or budget, or an exception kept in d.error
  } catch (const std::exception& e) {
    note = std::string("NLopt stopped: ") + e.what();  // roundoff-limited or an internal failure
  }
  if (d.error) std::rethrow_exception(d.error);
  return note;
}

}  // namespace calib::detail
