// SPDX-License-Identifier: MIT
#include "calib/properties.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include <Eigen/Dense>
#include <nlopt.hpp>

#include "dem/error.hpp"

namespace calib {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kFailedT = 50.0;  // minimax value of an evaluation with no usable run

std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

double nan() { return std::nan(""); }

double mean_of(const std::vector<double>& v) {
  if (v.empty()) return nan();
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

}  // namespace

// ---- names, parameters, prior ----------------------------------------------------------------

std::string_view to_string(MacroProperty p) {
  switch (p) {
    case MacroProperty::YoungModulus: return "young_modulus";
    case MacroProperty::PoissonRatio: return "poisson_ratio";
    case MacroProperty::CompressiveStrength: return "ucs";
    case MacroProperty::TensileStrength: return "tensile_strength";
  }
  return "?";
}

std::string_view to_string(CalibratedParameter p) {
  switch (p) {
    case CalibratedParameter::Modulus: return "modulus";
    case CalibratedParameter::StiffnessRatio: return "stiffness_ratio";
    case CalibratedParameter::TensileStrength: return "tensile_strength";
    case CalibratedParameter::Cohesion: return "cohesion";
    case CalibratedParameter::StrengthScale: return "strength_scale";
  }
  return "?";
}

std::string_view unit_of(MacroProperty p) { return p == MacroProperty::PoissonRatio ? "1" : "Pa"; }
std::string_view unit_of(CalibratedParameter p) { return p == CalibratedParameter::StiffnessRatio ? "1" : "Pa"; }

double get_parameter(const dem::MaterialParams& m, CalibratedParameter p) {
  if (m.bond_model == dem::bond::BondModelKind::FlatJoint) {  // the flat joint's own stiffness and strengths
    const dem::FlatJointParams& j = m.flat_joint;
    switch (p) {
      case CalibratedParameter::Modulus: return j.effective_modulus_pa;
      case CalibratedParameter::StiffnessRatio: return j.stiffness_ratio;
      case CalibratedParameter::TensileStrength:
      case CalibratedParameter::StrengthScale: return j.tensile_strength_pa;
      case CalibratedParameter::Cohesion: return j.cohesion_pa;
    }
  }
  switch (p) {
    case CalibratedParameter::Modulus: return m.bond.effective_modulus_pa;
    case CalibratedParameter::StiffnessRatio: return m.bond.stiffness_ratio;
    case CalibratedParameter::TensileStrength:
    case CalibratedParameter::StrengthScale: return m.bond.tensile_strength_pa;
    case CalibratedParameter::Cohesion: return m.bond.cohesion_pa;
  }
  return nan();
}

dem::MaterialParams set_parameter(dem::MaterialParams m, CalibratedParameter p, double v) {
  switch (p) {
    // PFC practice (Potyondy & Cundall 2004 §3.2): E_c = E_bar and kn/ks = kn_bar/ks_bar. The platen
    // contacts keep their ratio to E_c (PFC sets wall stiffness relative to ball stiffness), so the whole
    // specimen-platen system scales and the measured E (from the platen gap) follows E_bar in proportion.
    // The flat joint's E* and kappa* follow E_c and kn/ks the same way (PFC flat-jointed material).
    case CalibratedParameter::Modulus:
      m.wall.modulus_pa *= v / m.contact.effective_modulus_pa;
      m.contact.effective_modulus_pa = m.bond.effective_modulus_pa = m.flat_joint.effective_modulus_pa = v;
      break;
    case CalibratedParameter::StiffnessRatio:
      m.contact.stiffness_ratio = m.bond.stiffness_ratio = m.flat_joint.stiffness_ratio = v;
      break;
    case CalibratedParameter::TensileStrength:
      (m.bond_model == dem::bond::BondModelKind::FlatJoint ? m.flat_joint.tensile_strength_pa : m.bond.tensile_strength_pa) = v;
      break;
    case CalibratedParameter::Cohesion:
      (m.bond_model == dem::bond::BondModelKind::FlatJoint ? m.flat_joint.cohesion_pa : m.bond.cohesion_pa) = v;
      break;
    case CalibratedParameter::StrengthScale: m = dem::with_bond_strength(m, v); break;
  }
  return m;
}

double prior_elasticity(MacroProperty q, CalibratedParameter p) {
  // Scaling: every stiffness x a -> E x a, nu unchanged; every strength x a -> every strength x a
  // (quasi-static response; our DEM: d ln(UCS) / d ln(sigma_pb) = 1.0-1.03, README "Calibration").
  // Cross terms measured on our DEM (Gravel A, coarse, seed 1; docs/validation.md): kn/ks 2 -> 3 gave
  // E -12 % (-0.31), nu +28 % (+0.60); c x 1.5 gave UCS +29 % (0.63), sigma_t (direct tension) 0 %;
  // sigma_c x 1.5 (c kept) gave UCS +49 % (0.99) and sigma_t +50 % (1.00). Near c / sigma_c = 1.25 the
  // UCS follows sigma_c far less (0.28) and c about 0.45: the failure mode shifts between tension and
  // shear, so the prior splits the UCS elasticity evenly (0.5 + 0.5 = 1, the scaling law) and the
  // Broyden updates learn the local one.
  switch (q) {
    case MacroProperty::YoungModulus:
      return p == CalibratedParameter::Modulus ? 1.0 : p == CalibratedParameter::StiffnessRatio ? -0.3 : 0.0;
    // (The flat joint's nu follows kn/ks more steeply: fitted 0.95 over Gravel A's coarse stiffness stage,
    // secants 0.97 and 1.12 in Light N's, docs/validation/flat_joint.md; the prior keeps 0.6 so that the
    // measured Table 2 campaigns are what this code gives, and the Broyden update learns it.)
    case MacroProperty::PoissonRatio: return p == CalibratedParameter::StiffnessRatio ? 0.6 : 0.0;
    case MacroProperty::CompressiveStrength:
      return p == CalibratedParameter::StrengthScale ? 1.0 : p == CalibratedParameter::Cohesion ? 0.5
             : p == CalibratedParameter::TensileStrength ? 0.5 : 0.0;
    case MacroProperty::TensileStrength:
      return p == CalibratedParameter::StrengthScale || p == CalibratedParameter::TensileStrength ? 1.0 : 0.0;
  }
  return 0.0;
}

// ---- targets and stages ----------------------------------------------------------------------

std::optional<double> PropertyTargets::value(MacroProperty p) const {
  switch (p) {
    case MacroProperty::YoungModulus: return young_modulus_pa;
    case MacroProperty::PoissonRatio: return poisson_ratio;
    case MacroProperty::CompressiveStrength: return ucs_pa;
    case MacroProperty::TensileStrength: return tensile_pa;
  }
  return std::nullopt;
}

double PropertyTargets::tolerance(MacroProperty p) const {
  switch (p) {
    case MacroProperty::YoungModulus: return young_tolerance;
    case MacroProperty::PoissonRatio: return poisson_tolerance;
    default: return strength_tolerance;
  }
}

std::vector<StageSpec> plan_stages(const PropertyTargets& t) {
  std::vector<StageSpec> out;
  StageSpec stiff{"stiffness", {}, {}};
  if (t.young_modulus_pa) {
    stiff.parameters.push_back(CalibratedParameter::Modulus);
    stiff.properties.push_back(MacroProperty::YoungModulus);
  }
  if (t.poisson_ratio) {
    stiff.parameters.push_back(CalibratedParameter::StiffnessRatio);
    stiff.properties.push_back(MacroProperty::PoissonRatio);
  }
  if (!stiff.parameters.empty()) out.push_back(stiff);
  StageSpec strength{"strength", {}, {}};
  if (t.ucs_pa && t.tensile_pa) {
    strength.parameters = {CalibratedParameter::TensileStrength, CalibratedParameter::Cohesion};
    strength.properties = {MacroProperty::CompressiveStrength, MacroProperty::TensileStrength};
  } else if (t.ucs_pa || t.tensile_pa) {
    strength.parameters = {CalibratedParameter::StrengthScale};
    strength.properties = {t.ucs_pa ? MacroProperty::CompressiveStrength : MacroProperty::TensileStrength};
  }
  if (!strength.parameters.empty()) out.push_back(strength);
  return out;
}

// ---- one evaluation's tasks ------------------------------------------------------------------

dem::GenesisOptions PropertySpec::disc_genesis() const {
  dem::GenesisOptions g = genesis;
  const double v0 = genesis.geometry.volume_m3();
  g.geometry.shape = dem::Shape::Cylinder;
  g.geometry.height_m = 0.5 * g.geometry.width_m;
  if (g.target_particles) *g.target_particles = std::max(2.0, *g.target_particles * g.geometry.volume_m3() / v0);
  return g;
}

std::vector<UcsTask> PropertySpec::tasks(const dem::MaterialParams& trial, bool with_tensile) const {
  UcsTask t = task_for_mix(mix);
  t.genesis = genesis;
  t.material = trial;
  t.uniaxial = uniaxial;
  t.brazilian = brazilian;
  t.tension = tension;
  t.cache_dir = cache_dir;
  t.backend = backend;
  t.standin = standin;
  std::vector<UcsTask> out = seeded_tasks(t, first_seed, seeds);
  if (with_tensile) {
    t.test = tensile_test;
    if (tensile_test == LabTest::Brazilian) t.genesis = disc_genesis();
    for (UcsTask& x : seeded_tasks(t, first_seed, seeds)) out.push_back(std::move(x));
  }
  return out;
}

std::vector<std::string> PropertySpec::validate() const {
  std::vector<std::string> e = batch_problems(mix, seeds, material, genesis);
  for (auto& m : genesis.geometry.validate()) e.push_back("specimen: " + m);
  if (tensile_test == LabTest::Uniaxial) e.push_back("tensile test must be brazilian or tension");
  if (tensile_test == LabTest::DirectTension && genesis.geometry.shape == dem::Shape::HollowBlock)
    e.push_back("the direct-tension test needs a cube, prism or cylinder specimen, not a hollow block");
  for (auto& m : brazilian.validate()) e.push_back("brazilian: " + m);
  for (auto& m : tension.validate()) e.push_back("tension: " + m);
  if (backend == Backend::StandIn)
    for (auto& m : standin.validate()) e.push_back(m);
  return e;
}

std::vector<std::string> PropertyCalibrationOptions::validate() const {
  std::vector<std::string> e = spec.validate();
  const auto stages = plan_stages(targets);
  if (stages.empty()) e.push_back("no target: give at least one of E, nu, UCS, tensile strength");
  for (MacroProperty p : {MacroProperty::YoungModulus, MacroProperty::PoissonRatio, MacroProperty::CompressiveStrength,
                          MacroProperty::TensileStrength}) {
    const auto v = targets.value(p);
    if (v && !(std::isfinite(*v) && *v > 0.0))
      e.push_back("target " + std::string(to_string(p)) + " = " + num(*v) + " must be > 0");
    if (p == MacroProperty::PoissonRatio && v && !(*v < 0.5))
      e.push_back("target poisson_ratio = " + num(*v) + " must be < 0.5");
    const double tol = targets.tolerance(p);
    if (!(std::isfinite(tol) && tol > 0.0 && tol < 0.5))
      e.push_back("tolerance of " + std::string(to_string(p)) + " = " + num(tol) + " must be in (0, 0.5)");
  }
  if (max_evaluations < 1 || max_evaluations > 1000) e.push_back("max evaluations = " + std::to_string(max_evaluations) + " outside [1, 1000]");
  if (!(std::isfinite(bounds_factor) && bounds_factor > 1.0)) e.push_back("bounds factor = " + num(bounds_factor) + " must be > 1");
  return e;
}

double MacroValues::value(MacroProperty p) const {
  switch (p) {
    case MacroProperty::YoungModulus: return young_modulus_pa;
    case MacroProperty::PoissonRatio: return poisson_ratio;
    case MacroProperty::CompressiveStrength: return ucs_pa;
    case MacroProperty::TensileStrength: return tensile_pa;
  }
  return nan();
}

double PropertyCalibrationResult::rel_error(MacroProperty p) const {
  const auto t = targets.value(p);
  const double v = value(p);
  return t && std::isfinite(v) ? v / *t - 1.0 : nan();
}

// ---- the stage solver ------------------------------------------------------------------------

namespace {

struct StageRun {
  const PropertyCalibrationOptions& o;
  Executor& executor;
  const StageSpec& stage;
  std::size_t stage_index;
  dem::MaterialParams base;              // the material the stage starts from
  std::vector<PropertyEvaluation>& all;  // every evaluation of the calibration
  std::vector<std::size_t> mine;         // indices into `all` of this stage's evaluations
  std::map<std::vector<double>, std::size_t> memo;  // y -> index into all
  std::vector<double> lower, upper;      // bounds on y
  bool needs_tensile = false;
  Eigen::MatrixXd start_jacobian;        // the Newton steps' first Jacobian; empty: prior_jacobian()
  std::optional<std::size_t> reuse;      // index into `all` of an evaluation at the start material with every stage property

  // A stage about to run: nothing evaluated, bounds and memo empty.
  static StageRun start(const PropertyCalibrationOptions& o, Executor& executor, const StageSpec& stage,
                        std::size_t stage_index, const dem::MaterialParams& base, std::vector<PropertyEvaluation>& all) {
    return {o, executor, stage, stage_index, base, all, {}, {}, {}, {}, false, {}, std::nullopt};
  }

  std::size_t n() const { return stage.parameters.size(); }

  dem::MaterialParams material_at(const std::vector<double>& y) const {
    dem::MaterialParams m = base;
    for (std::size_t j = 0; j < n(); ++j) m = set_parameter(m, stage.parameters[j], std::exp(y[j]));
    return m;
  }

  // r_i / tau_i for evaluation e (kFailedT for unusable ones).
  std::vector<double> scaled_residuals(const PropertyEvaluation& e) const {
    std::vector<double> r(stage.properties.size());
    for (std::size_t i = 0; i < r.size(); ++i) {
      const double tau = std::log1p(o.targets.tolerance(stage.properties[i]));
      r[i] = std::isfinite(e.rel_errors[i]) ? std::log1p(e.rel_errors[i]) / tau : kFailedT;
    }
    return r;
  }

  double minimax(const PropertyEvaluation& e) const {
    double t = 0.0;
    for (double r : scaled_residuals(e)) t = std::max(t, std::fabs(r));
    return t;
  }

  bool done() const {
    if (mine.size() >= o.max_evaluations) return true;
    return std::any_of(mine.begin(), mine.end(), [&](std::size_t i) { return all[i].within_tolerance; });
  }

  std::size_t best() const {
    std::size_t b = mine.front();
    for (std::size_t i : mine)
      if (minimax(all[i]) < minimax(all[b])) b = i;
    return b;
  }

  const PropertyEvaluation& evaluate(std::vector<double> y, const char* step) {
    for (std::size_t j = 0; j < n(); ++j) y[j] = std::clamp(y[j], lower[j], upper[j]);
    if (auto it = memo.find(y); it != memo.end()) return all[it->second];
    const auto t0 = Clock::now();
    PropertyEvaluation e;
    e.stage = stage_index;
    e.index = mine.size() + 1;
    e.step = step;
    e.material = material_at(y);
    for (double v : y) e.parameters.push_back(std::exp(v));
    const std::vector<UcsTask> batch = o.spec.tasks(e.material, needs_tensile);
    const std::size_t k = o.spec.seeds;
    const auto outcomes = executor.run(batch, [&](std::size_t i, const UcsOutcome& out) {
      if (o.on_run) o.on_run(stage, i % k, out);
    });
    std::vector<double> young, poisson, ucs, tensile;
    for (std::size_t i = 0; i < outcomes.size(); ++i) {
      const UcsOutcome& out = outcomes[i];
      ++e.runs;
      if (!out.ok) {
        e.messages += (e.messages.empty() ? "" : "; ") + std::string(to_string(batch[i].test)) + " seed " +
                      std::to_string(batch[i].genesis.seed) + ": " + out.message;
        continue;
      }
      ++e.ok_runs;
      if (batch[i].test == LabTest::Uniaxial) {
        ucs.push_back(out.peak_stress_pa);
        young.push_back(out.young_modulus_pa);
        poisson.push_back(out.poisson_ratio);
      } else {
        tensile.push_back(out.peak_stress_pa);
      }
    }
    e.young_modulus_pa = mean_of(young);
    e.poisson_ratio = mean_of(poisson);
    e.ucs_pa = mean_of(ucs);
    e.tensile_pa = mean_of(tensile);
    score(e);
    e.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    all.push_back(std::move(e));
    mine.push_back(all.size() - 1);
    memo.emplace(y, all.size() - 1);
    if (o.on_evaluation) o.on_evaluation(all.back(), stage);
    return all.back();
  }

  // rel_errors and within_tolerance of e on this stage's properties.
  void score(PropertyEvaluation& e) const {
    e.rel_errors.clear();
    e.within_tolerance = true;
    for (MacroProperty p : stage.properties) {
      const double v = e.value(p);
      const double err = std::isfinite(v) && v > 0.0 ? v / *o.targets.value(p) - 1.0 : nan();
      e.rel_errors.push_back(err);
      e.within_tolerance = e.within_tolerance && std::isfinite(err) && std::fabs(err) <= o.targets.tolerance(p);
    }
  }

  // The start taken from an earlier stage's evaluation at the same material (no runs: its runs were counted there).
  void adopt(std::size_t source, const std::vector<double>& y) {
    PropertyEvaluation e = all[source];  // a copy: the push below may move `all`
    e.stage = stage_index;
    e.index = 1;
    e.step = "start (earlier evaluation)";
    e.parameters.clear();
    for (double v : y) e.parameters.push_back(std::exp(v));
    e.runs = e.ok_runs = 0;
    e.wall_seconds = 0.0;
    e.messages.clear();
    score(e);
    all.push_back(std::move(e));
    mine.push_back(all.size() - 1);
    memo.emplace(y, all.size() - 1);
    if (o.on_evaluation) o.on_evaluation(all.back(), stage);
  }

  std::vector<double> y_of(const PropertyEvaluation& e) const {
    std::vector<double> y;
    for (double v : e.parameters) y.push_back(std::log(v));
    return y;
  }

  // ln(simulated / target) of a usable evaluation.
  Eigen::VectorXd log_residuals(const PropertyEvaluation& e) const {
    Eigen::VectorXd r(static_cast<Eigen::Index>(n()));
    for (std::size_t i = 0; i < n(); ++i) r(static_cast<Eigen::Index>(i)) = std::log1p(e.rel_errors[i]);
    return r;
  }

  static bool usable(const PropertyEvaluation& e) {  // a finite value needs a usable run
    return std::all_of(e.rel_errors.begin(), e.rel_errors.end(), [](double v) { return std::isfinite(v); });
  }

  Eigen::MatrixXd prior_jacobian() const {
    const auto m = static_cast<Eigen::Index>(n());
    Eigen::MatrixXd J(m, m);
    for (Eigen::Index i = 0; i < m; ++i)
      for (Eigen::Index j = 0; j < m; ++j)
        J(i, j) = prior_elasticity(stage.properties[static_cast<std::size_t>(i)], stage.parameters[static_cast<std::size_t>(j)]);
    return J;
  }

  // Newton step J dy = -r from evaluation e, each |dy_j| <= ln 4.
  std::vector<double> newton_step(const Eigen::MatrixXd& J, const PropertyEvaluation& e) const {
    const Eigen::VectorXd dy = J.colPivHouseholderQr().solve(-log_residuals(e));
    std::vector<double> y = y_of(e);
    for (std::size_t j = 0; j < n(); ++j) y[j] += std::clamp(dy(static_cast<Eigen::Index>(j)), -std::log(4.0), std::log(4.0));
    return y;
  }

  // Steps 2 (prior Newton) and the Broyden steps after it: J += (dr - J dy) dy^T / (dy^T dy)
  // (Broyden 1965, "good" update) from each new evaluation, the next Newton step from the best
  // point. Hands over to COBYLA after two steps in a row that did not improve the best point, or
  // after kMaxBroyden steps. Returns the last Newton step taken from the best point (COBYLA's scale).
  std::vector<double> newton_broyden() {
    constexpr int kMaxBroyden = 6;
    Eigen::MatrixXd J = start_jacobian.size() > 0 ? start_jacobian : prior_jacobian();
    std::vector<double> last_step(n(), 0.1);
    const char* label = start_jacobian.size() > 0 ? "fitted Newton" : "prior Newton";
    int misses = 0;
    for (int k = 0; k < kMaxBroyden && !done(); ++k) {
      const std::size_t from = best();
      if (!usable(all[from])) break;
      const double before = minimax(all[from]);
      const std::vector<double> yf = y_of(all[from]);
      const std::vector<double> target = newton_step(J, all[from]);
      for (std::size_t j = 0; j < n(); ++j) last_step[j] = std::fabs(target[j] - yf[j]);
      const std::size_t count = mine.size();
      evaluate(target, label);
      label = "Broyden";
      if (mine.size() == count) break;  // the step landed on a point already evaluated (a bound)
      const PropertyEvaluation& e = all[mine.back()];
      if (!usable(e)) break;
      const std::vector<double> ye = y_of(e);
      const Eigen::VectorXd dy = Eigen::Map<const Eigen::VectorXd>(ye.data(), static_cast<Eigen::Index>(n())) -
                                 Eigen::Map<const Eigen::VectorXd>(yf.data(), static_cast<Eigen::Index>(n()));
      const Eigen::VectorXd dr = log_residuals(e) - log_residuals(all[from]);
      if (dy.squaredNorm() > 0.0) J += (dr - J * dy) * dy.transpose() / dy.squaredNorm();
      misses = minimax(e) < before ? 0 : misses + 1;
      if (misses >= 2) break;
    }
    return last_step;
  }

  // NLopt COBYLA, minimax form, from y_best with scale S (see properties.hpp). Returns how it ended.
  std::string cobyla(const std::vector<double>& yb, const std::vector<double>& scale) {
    const std::size_t m = n();
    struct Data {
      StageRun* run;
      const std::vector<double>* yb;
      const std::vector<double>* scale;
      nlopt::opt* opt;
      std::exception_ptr error;
    };
    nlopt::opt opt(nlopt::LN_COBYLA, static_cast<unsigned>(m + 1));
    std::vector<double> lo(m + 1), hi(m + 1), x(m + 1, 0.0), step(m + 1, 1.0);
    for (std::size_t j = 0; j < m; ++j) {
      lo[j] = (lower[j] - yb[j]) / scale[j];
      hi[j] = (upper[j] - yb[j]) / scale[j];
    }
    lo[m] = 0.0;
    hi[m] = 1e3;
    const double t0 = minimax(all[memo.at(yb)]);
    x[m] = std::min(t0, hi[m]);
    step[m] = std::max(1.0, 0.5 * t0);
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    opt.set_initial_step(step);
    opt.set_xtol_abs(1e-4);
    opt.set_maxeval(static_cast<int>(20 * o.max_evaluations + 20));  // calls, memoised ones included
    Data d{this, &yb, &scale, &opt, nullptr};
    opt.set_min_objective([](unsigned nn, const double* v, double*, void*) { return v[nn - 1]; }, nullptr);
    const std::vector<double> ctol(2 * m, 1e-6);
    opt.add_inequality_mconstraint(
        [](unsigned nc, double* result, unsigned nn, const double* v, double*, void* data) {
          auto& dd = *static_cast<Data*>(data);
          const std::size_t mm = nn - 1;
          std::vector<double> y(mm);
          for (std::size_t j = 0; j < mm; ++j) y[j] = (*dd.yb)[j] + (*dd.scale)[j] * v[j];
          std::vector<double> r(mm, kFailedT);
          try {
            if (!dd.run->done()) r = dd.run->scaled_residuals(dd.run->evaluate(y, "cobyla"));
            if (dd.run->done()) dd.opt->force_stop();
          } catch (...) {
            dd.error = std::current_exception();
            dd.opt->force_stop();
          }
          for (std::size_t i = 0; i < mm && 2 * i + 1 < nc; ++i) {
            result[2 * i] = r[i] - v[nn - 1];       // r_i <= t
            result[2 * i + 1] = -r[i] - v[nn - 1];  // -r_i <= t
          }
        },
        &d, ctol);
    std::string note;
    double f = 0.0;
    try {
      const nlopt::result res = opt.optimize(x, f);
      note = std::string("NLopt ") + nlopt_result_to_string(static_cast<nlopt_result>(res));
    } catch (const nlopt::forced_stop&) {
    } catch (const std::exception& e) {
      note = std::string("NLopt stopped: ") + e.what();
    }
    if (d.error) std::rethrow_exception(d.error);
    return note;
  }

  // d ln(property) / d ln(parameter) by least squares over the usable evaluations.
  void fit_jacobian(StageResult& out) const {
    const std::size_t m = n();
    std::vector<std::size_t> ok;
    for (std::size_t i : mine)
      if (std::all_of(all[i].rel_errors.begin(), all[i].rel_errors.end(), [](double v) { return std::isfinite(v); }))
        ok.push_back(i);
    out.jacobian_condition = nan();
    if (ok.size() < m + 1) return;
    Eigen::MatrixXd A(ok.size(), m + 1);
    Eigen::MatrixXd B(ok.size(), m);
    for (std::size_t row = 0; row < ok.size(); ++row) {
      const auto y = y_of(all[ok[row]]);
      A(row, 0) = 1.0;
      for (std::size_t j = 0; j < m; ++j) A(row, j + 1) = y[j];
      for (std::size_t i = 0; i < m; ++i) B(row, i) = std::log(all[ok[row]].value(stage.properties[i]));
    }
    Eigen::JacobiSVD<Eigen::MatrixXd> svd_a(A);
    if (svd_a.singularValues()(m) < 1e-9 * svd_a.singularValues()(0)) return;  // points on a line
    const Eigen::MatrixXd X = A.colPivHouseholderQr().solve(B);  // (m + 1) x m
    const Eigen::MatrixXd J = X.bottomRows(m).transpose();       // properties x parameters
    for (std::size_t i = 0; i < m; ++i)
      for (std::size_t j = 0; j < m; ++j) out.jacobian.push_back(J(i, j));
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
    const auto& s = svd.singularValues();
    out.jacobian_condition = s(m - 1) > 0.0 ? s(0) / s(m - 1) : std::numeric_limits<double>::infinity();
  }

  StageResult solve() {
    const auto t0 = Clock::now();
    StageResult out;
    out.spec = stage;
    std::vector<double> y0;
    for (CalibratedParameter p : stage.parameters) {
      const double v = get_parameter(base, p);
      out.start.push_back(v);
      y0.push_back(std::log(v));
      lower.push_back(std::log(v / o.bounds_factor));
      upper.push_back(std::log(v * o.bounds_factor));
    }
    needs_tensile = std::find(stage.properties.begin(), stage.properties.end(), MacroProperty::TensileStrength) !=
                    stage.properties.end();
    if (reuse) adopt(*reuse, y0);
    else evaluate(y0, "start");
    std::string note;
    const std::vector<double> last_step = newton_broyden();
    if (!done()) {
      // COBYLA from the best point, on the scale of the last Newton step (0.02 to 0.25 in ln).
      const std::vector<double> yb = y_of(all[best()]);
      std::vector<double> scale(n());
      for (std::size_t j = 0; j < n(); ++j) scale[j] = std::clamp(last_step[j], 0.02, 0.25);
      note = cobyla(yb, scale);
    }
    const std::size_t b = best();
    out.best_evaluation = b;
    out.best = all[b].parameters;
    out.converged = all[b].within_tolerance;
    out.evaluations = mine.size();
    for (std::size_t i : mine) out.runs += all[i].runs;
    out.status = out.converged                          ? "converged"
                 : mine.size() >= o.max_evaluations     ? "evaluation budget spent"
                 : !note.empty()                        ? note + " (target not reached)"
                                                        : "stopped";
    fit_jacobian(out);
    out.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    return out;
  }
};

// Every stage's parameters and properties in one stage, in stage order.
StageSpec joint_stage(const std::vector<StageSpec>& stages) {
  StageSpec j{"joint", {}, {}};
  for (const StageSpec& s : stages) {
    j.parameters.insert(j.parameters.end(), s.parameters.begin(), s.parameters.end());
    j.properties.insert(j.properties.end(), s.properties.begin(), s.properties.end());
  }
  return j;
}

// d ln(property_i) / d ln(parameter_j) fitted to the evaluations that measured property i (least
// squares on ln values, centred, so the intercept drops out), pulled towards the prior by a small
// ridge: a parameter the evaluations did not move (or moved only together with another) keeps its
// prior elasticity, one they moved gets the measured one (Hoerl & Kennard 1970, ridge regression).
Eigen::MatrixXd joint_jacobian(const std::vector<PropertyEvaluation>& evals, const StageSpec& joint) {
  constexpr double kRidge = 1e-3;  // in ln(parameter)^2: far below a stage's spread of ln values (0.01-1)
  const auto m = static_cast<Eigen::Index>(joint.parameters.size());
  Eigen::MatrixXd J(m, m);
  for (Eigen::Index i = 0; i < m; ++i) {
    const MacroProperty q = joint.properties[static_cast<std::size_t>(i)];
    Eigen::VectorXd prior(m);
    for (Eigen::Index j = 0; j < m; ++j) prior(j) = prior_elasticity(q, joint.parameters[static_cast<std::size_t>(j)]);
    std::vector<const PropertyEvaluation*> rows;
    for (const auto& e : evals)
      if (std::isfinite(e.value(q)) && e.value(q) > 0.0) rows.push_back(&e);
    if (rows.size() < 2) {
      J.row(i) = prior.transpose();
      continue;
    }
    Eigen::MatrixXd Y(static_cast<Eigen::Index>(rows.size()), m);
    Eigen::VectorXd b(static_cast<Eigen::Index>(rows.size()));
    for (Eigen::Index r = 0; r < Y.rows(); ++r) {
      for (Eigen::Index j = 0; j < m; ++j)
        Y(r, j) = std::log(get_parameter(rows[static_cast<std::size_t>(r)]->material, joint.parameters[static_cast<std::size_t>(j)]));
      b(r) = std::log(rows[static_cast<std::size_t>(r)]->value(q));
    }
    Y.rowwise() -= Y.colwise().mean();
    b.array() -= b.mean();
    const Eigen::MatrixXd A = Y.transpose() * Y + kRidge * Eigen::MatrixXd::Identity(m, m);
    J.row(i) = A.ldlt().solve(Y.transpose() * b + kRidge * prior).transpose();
  }
  return J;
}

}  // namespace

PropertyCalibrationResult calibrate_properties(const PropertyCalibrationOptions& o, Executor& executor) {
  if (auto e = o.validate(); !e.empty()) {
    std::string msg = "multi-property calibration:";
    for (const auto& m : e) msg += " " + m + ";";
    throw dem::InputError(msg);
  }
  const auto t0 = Clock::now();
  PropertyCalibrationResult res;
  res.mix = o.spec.mix.name;
  res.targets = o.targets;
  res.start_material = res.material = o.spec.material;
  const auto stages = plan_stages(o.targets);
  // A later stage can move an earlier stage's properties (a flat joint damages before the peak, so its
  // nu follows sigma_c and c). When every stage converged on its own targets but one is outside its
  // tolerance at the end, the stages run once more from the calibrated material.
  constexpr int kStageRounds = 2;
  const auto all_within = [&](const MacroValues& v) {
    for (MacroProperty p : {MacroProperty::YoungModulus, MacroProperty::PoissonRatio,
                            MacroProperty::CompressiveStrength, MacroProperty::TensileStrength}) {
      const auto t = o.targets.value(p);
      const double err = t ? v.value(p) / *t - 1.0 : 0.0;  // NaN (not measured) counts as the final check does
      if (std::isfinite(err) && std::fabs(err) > o.targets.tolerance(p)) return false;
    }
    return true;
  };
  bool stages_converged = false;
  for (int round = 0; round < kStageRounds; ++round) {
    const std::size_t first = res.stages.size();
    for (const StageSpec& spec : stages) {
      StageRun run = StageRun::start(o, executor, spec, res.stages.size(), res.material, res.evaluations);
      res.stages.push_back(run.solve());
      res.material = res.evaluations[res.stages.back().best_evaluation].material;
    }
    stages_converged = std::all_of(res.stages.begin() + static_cast<std::ptrdiff_t>(first), res.stages.end(),
                                   [](const StageResult& r) { return r.converged; });
    if (stages.size() < 2 || !stages_converged || all_within(res.evaluations[res.stages.back().best_evaluation])) break;
  }
  // Still one target out after the rounds, every stage converging on its own: the stages move each
  // other's targets (the coarse Light N flat joint: c raises nu, kn/ks lowers the UCS), and taken in turn
  // they can diverge. One joint stage over every parameter and target then solves them together, from a
  // Jacobian fitted to every evaluation so far (joint_jacobian) and started at the last stage's best.
  if (stages.size() >= 2 && stages_converged && !all_within(res.evaluations[res.stages.back().best_evaluation])) {
    const StageSpec joint = joint_stage(stages);
    StageRun run = StageRun::start(o, executor, joint, res.stages.size(), res.material, res.evaluations);
    run.start_jacobian = joint_jacobian(res.evaluations, joint);
    const std::size_t last = res.stages.back().best_evaluation;
    if (std::all_of(joint.properties.begin(), joint.properties.end(),
                    [&](MacroProperty p) { return std::isfinite(res.evaluations[last].value(p)); }))
      run.reuse = last;
    res.stages.push_back(run.solve());
    res.material = res.evaluations[res.stages.back().best_evaluation].material;
  }
  static_cast<MacroValues&>(res) = res.evaluations[res.stages.back().best_evaluation];
  res.converged = std::all_of(res.stages.begin(), res.stages.end(), [](const StageResult& r) { return r.converged; });
  for (MacroProperty p : {MacroProperty::YoungModulus, MacroProperty::PoissonRatio, MacroProperty::CompressiveStrength,
                          MacroProperty::TensileStrength}) {
    const double err = res.rel_error(p);
    if (o.targets.value(p) && std::isfinite(err) && std::fabs(err) > o.targets.tolerance(p)) res.converged = false;
  }
  res.total_evaluations = res.evaluations.size();
  for (const auto& e : res.evaluations) {
    res.total_runs += e.runs;
    res.failed_runs += e.runs - e.ok_runs;
  }
  res.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return res;
}

}  // namespace calib
