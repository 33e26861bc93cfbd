// SPDX-License-Identifier: MIT
#include "calib/calibrate.hpp"

#include <algorithm>
#include <chrono>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <sstream>



#include <nlohmann/json.hpp>

#include "calib/history.hpp"
#include "dem/file_lock.hpp"
#include "dem/error.hpp"
#include "dem/io/h5.hpp"
#include "dem/random.hpp"
#include "dem/units.hpp"

namespace calib {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

std::string_view to_string(StartKind k) {
  switch (k) {
    case StartKind::Estimator: return "estimator";
    case StartKind::Cold: return "cold";
    case StartKind::Value: return "value";
  }
  return "?";
}

// ln(simulated / target) of a record (NaN when no run succeeded).
double residual_of(const EvaluationRecord& r, double target_pa) {
  return r.usable() ? std::log(r.mean_peak_pa / target_pa) : std::nan("");
}

}  // namespace

// ---------------------------------------------------------------------------------------------

std::vector<UcsTask> EvaluationSpec::tasks(double sigma_pb_pa) const {
  UcsTask t = task_for_mix(mix);
  t.genesis = genesis;
  t.material = dem::with_bond_strength(material, sigma_pb_pa);
  t.uniaxial = uniaxial;
  t.cache_dir = cache_dir;
  t.backend = backend;
  t.standin = standin;
  return seeded_tasks(t, first_seed, seeds);
}

std::vector<std::string> EvaluationSpec::validate() const {
  std::vector<std::string> e = batch_problems(mix, seeds, material, genesis);
  if (backend == Backend::StandIn)
    for (auto& m : standin.validate()) e.push_back(m);
  return e;
}

std::size_t EvaluationRecord::ok_runs() const {
  return static_cast<std::size_t>(std::count(run_ok.begin(), run_ok.end(), true));
}

double EvaluationRecord::repack_seconds_saved() const {
  double s = 0.0;
  for (std::size_t k = 0; k < packing_from_cache.size(); ++k)
    if (packing_from_cache[k]) s += packing_genesis_seconds[k];
  return s;
}

EvaluationRecord make_record(double sigma_pb_pa, double target_pa, const std::vector<UcsOutcome>& runs,
                             double wall_seconds) {
  EvaluationRecord r;
  r.sigma_pb_pa = sigma_pb_pa;
  r.wall_seconds = wall_seconds;
  double sum = 0.0;
  std::size_t ok = 0;
  for (const auto& o : runs) {
    r.peak_pa.push_back(o.ok ? o.peak_stress_pa : std::nan(""));
    r.run_ok.push_back(o.ok);
    r.messages.push_back(o.message);
    r.run_seconds.push_back(o.wall_seconds);
    r.packing_from_cache.push_back(o.packing_from_cache);
    r.genesis_seconds.push_back(o.genesis_seconds);
    r.packing_genesis_seconds.push_back(o.packing_genesis_seconds);
    if (o.ok) {
      sum += o.peak_stress_pa;
      ++ok;
    }
  }
  r.mean_peak_pa = ok > 0 ? sum / static_cast<double>(ok) : std::nan("");
  r.rel_error = ok > 0 ? r.mean_peak_pa / target_pa - 1.0 : std::nan("");
  return r;
}

StartSpec parse_start(std::string_view s) {
  StartSpec out;
  if (s == "estimator") return out;
  if (s == "cold") {
    out.kind = StartKind::Cold;
    return out;
  }
  double mpa = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), mpa);
  if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(mpa) || !(mpa > 0.0))
    throw dem::InputError("--start '" + std::string(s) + "': expected estimator, cold or a bond strength > 0 in MPa");
  out.kind = StartKind::Value;
  out.value_pa = mpa * dem::units::kMPa;
  return out;
}

std::string to_string(const StartSpec& s) {
  switch (s.kind) {
    case StartKind::Estimator: return "estimator";
    case StartKind::Cold: return "cold#" + std::to_string(s.cold_seed);
    case StartKind::Value: return num(s.value_pa / dem::units::kMPa) + " MPa";
  }
  return "?";
}

std::vector<std::string> CalibrationOptions::validate() const {
  std::vector<std::string> e = spec.validate();
  if (!(std::isfinite(target_pa) && target_pa > 0.0)) e.push_back("target = " + num(target_pa / dem::units::kMPa) + " MPa must be > 0");
  if (!(std::isfinite(tolerance) && tolerance > 0.0 && tolerance < 0.5))
    e.push_back("tolerance = " + num(tolerance) + " must be in (0, 0.5)");
  if (start.kind == StartKind::Value && !(std::isfinite(start.value_pa) && start.value_pa > 0.0))
    e.push_back("start = " + num(start.value_pa / dem::units::kMPa) + " MPa must be > 0");
  if (start.kind == StartKind::Cold && !(std::isfinite(start.cold_range_factor) && start.cold_range_factor > 1.0))
    e.push_back("cold range factor = " + num(start.cold_range_factor) + " must be > 1");
  if (start.kind == StartKind::Estimator)
    for (auto& m : estimator_params.validate()) e.push_back("estimator: " + m);
  if (max_evaluations < 1 || max_evaluations > 1000)
    e.push_back("max evaluations = " + std::to_string(max_evaluations) + " outside [1, 1000]");
  if (!(std::isfinite(bounds_factor) && bounds_factor > 1.0)) e.push_back("bounds factor = " + num(bounds_factor) + " must be > 1");
  return e;
}

double start_sigma_pa(const CalibrationOptions& o) {
  switch (o.start.kind) {
    case StartKind::Estimator: {
      estimator::MixInput x{o.spec.mix.aggregate, o.spec.mix.grading, o.spec.mix.density_kg_m3, o.target_pa};
      return estimator::predict_pb_pa(o.estimator_params, x);
    }
    case StartKind::Cold: {
      dem::Rng rng(o.start.cold_seed, "cold-start|" + o.spec.mix.name);
      const double f = std::log(o.start.cold_range_factor);
      return o.target_pa * std::exp(rng.uniform(-f, f));
    }
    case StartKind::Value: return o.start.value_pa;
  }
  return 0.0;
}

std::string inputs_json(const CalibrationOptions& o) {
  const EvaluationSpec& s = o.spec;
  dem::GenesisOptions g = s.genesis;
  g.seed = 0;
  g.threads = 0;
  dem::lab::UniaxialOptions u = s.uniaxial;
  u.bond_seed = 0;
  u.threads = 0;
  u.keep_final_state = false;
  json fr = json::array();
  for (const auto& f : s.mix.fractions) fr.push_back({f.lower_m, f.upper_m, f.mass_percent});
  json j = {{"calibration_version", kCalibrationVersion},
            {"mix", {{"name", s.mix.name}, {"aggregate", std::string(dem::to_string(s.mix.aggregate))},
                     {"grading", std::string(dem::to_string(s.mix.grading))}, {"fractions", fr},
                     {"density_kg_m3", s.mix.density_kg_m3}}},
            {"target_pa", o.target_pa},
            {"tolerance", o.tolerance},
            {"seeds", s.seeds},
            {"first_seed", s.first_seed},
            {"genesis", json::parse(canonical_json(g))},
            {"material", json::parse(canonical_json(s.material))},
            {"uniaxial", json::parse(canonical_json(u))},
            {"backend", std::string(to_string(s.backend))},
            {"start", {{"kind", std::string(to_string(o.start.kind))},
                       {"value_pa", o.start.kind == StartKind::Value ? o.start.value_pa : 0.0},
                       {"cold_seed", o.start.kind == StartKind::Cold ? o.start.cold_seed : 0},
                       {"cold_range_factor", o.start.kind == StartKind::Cold ? o.start.cold_range_factor : 0.0}}},
            {"start_pb_pa", start_sigma_pa(o)},
            {"method", std::string(to_string(o.method))},
            {"bounds_factor", o.bounds_factor}};
  // Measurement spheres read a stress profile and change no peak: a history written before the
  // uniaxial JSON carried them resumes.
  j["uniaxial"].erase("measure_spheres");
  // So does one written before the genesis step budget existed, while the budget is at its default.
  if (g.max_relax_steps == dem::GenesisOptions{}.max_relax_steps) j["genesis"].erase("max_relax_steps");
  if (s.backend == Backend::StandIn) {
    StandInLaw law = s.standin;
    law.delay_s = 0.0;  // timing only: a resumed test may run without the delay
    j["standin"] = {{"reference_bond_pa", law.reference_bond_pa}, {"reference_peak_pa", law.reference_peak_pa},
                    {"exponent", law.exponent}, {"packing_spread", law.packing_spread},
                    {"fail_below_pa", law.fail_below_pa}, {"fail_genesis_seed", law.fail_genesis_seed},
                    {"particles", law.particles}};
  }
  return j.dump();
}

// ---------------------------------------------------------------------------------------------

CalibrationResult calibrate(const CalibrationOptions& o, Executor& executor) {
  const auto t0 = Clock::now();
  if (const auto problems = o.validate(); !problems.empty())
    throw dem::InputError("calibration of '" + o.spec.mix.name + "': " + join(problems, "; "));
  const std::string inputs = inputs_json(o);

  History history;
  history.inputs = inputs;
  history.mix = o.spec.mix.name;
  history.target_pa = o.target_pa;
  history.tolerance = o.tolerance;
  history.seeds = o.spec.seeds;
  history.command_line = o.command_line;
  std::optional<dem::FileLock> history_lock;  // one calibration per history file at a time
  if (!o.history.empty()) {
    // The folder exists and is writable, before any run (AtomicPath also removes the temporaries
    // that killed writers left there).
    { const dem::h5::AtomicPath probe(o.history); }
    if (!o.spec.cache_dir.empty()) dem::h5::remove_stale_temporaries(o.spec.cache_dir);
    history_lock.emplace(o.history, "calibration history");
    std::error_code ec;
    if (std::filesystem::exists(o.history, ec)) {
      History old = load_history(o.history);
      if (old.inputs == inputs) {
        history.records = std::move(old.records);
      } else if (!o.restart) {
        throw dem::InputError(o.history.string() + " holds a calibration with other inputs (" +
                              join(differing_inputs(old.inputs, inputs), ", ") +
                              " differ); use --restart to discard it, or another --h5 file");
      }
    }
  }
  std::map<double, std::size_t> recorded;  // sigma_pb -> index in history.records
  for (std::size_t i = 0; i < history.records.size(); ++i) recorded.emplace(history.records[i].sigma_pb_pa, i);

  CalibrationResult res;
  res.mix = o.spec.mix.name;
  res.target_pa = o.target_pa;
  res.tolerance = o.tolerance;
  res.start = o.start;
  res.start_pb_strength_pa = start_sigma_pa(o);
  res.method = o.method;
  res.seeds = o.spec.seeds;
  res.history_path = o.history;

  auto notify = [&](const EvaluationRecord& r) {
    if (o.on_evaluation) o.on_evaluation({res.history.size(), &r, o.target_pa, o.tolerance});
  };
  std::map<double, std::vector<UcsOutcome>> runs_of;  // by bond strength, runs of this session
  const Residual residual = [&](double x) {
    const double sigma = std::exp(x);
    if (const auto it = recorded.find(sigma); it != recorded.end()) {
      EvaluationRecord r = history.records[it->second];
      r.replayed = true;
      res.history.push_back(r);
      ++res.replayed_evaluations;
      notify(res.history.back());
      return residual_of(r, o.target_pa);
    }
    const auto tb = Clock::now();
    const TaskDone on_done = o.on_run ? TaskDone([&](std::size_t k, const UcsOutcome& out) { o.on_run(k, out); })
                                      : TaskDone{};
    const std::vector<UcsOutcome> runs = executor.run(o.spec.tasks(sigma), on_done);
    EvaluationRecord r = make_record(sigma, o.target_pa, runs, std::chrono::duration<double>(Clock::now() - tb).count());
    runs_of[sigma] = runs;
    history.records.push_back(r);
    recorded.emplace(sigma, history.records.size() - 1);
    if (!o.history.empty()) save_history(o.history, history);
    res.history.push_back(r);
    ++res.new_evaluations;
    notify(res.history.back());
    return residual_of(r, o.target_pa);
  };

  const double x0 = std::log(res.start_pb_strength_pa);
  res.start_pb_strength_pa = std::exp(x0);  // the bond strength the first evaluation actually uses
  SearchProblem problem;
  problem.x0 = x0;
  problem.lower = std::min(std::log(o.target_pa / o.bounds_factor), x0 - std::log(2.0));
  problem.upper = std::max(std::log(o.target_pa * o.bounds_factor), x0 + std::log(2.0));
  problem.tolerance = o.tolerance;
  problem.max_evaluations = o.max_evaluations;
  const SearchOutcome found = search(o.method, problem, residual);

  res.status = found.status;
  res.message = found.message;
  res.evaluations = res.history.size();
  const EvaluationRecord* best = nullptr;
  for (const auto& r : res.history) {
    res.ucs_runs += r.run_ok.size();
    res.failed_runs += r.run_ok.size() - r.ok_runs();
    res.dem_wall_seconds += r.wall_seconds;
    for (const double t : r.run_seconds) res.ucs_worker_seconds += t;
    res.repack_seconds_saved += r.repack_seconds_saved();
    for (std::size_t k = 0; k < r.genesis_seconds.size(); ++k)
      if (!r.packing_from_cache[k]) {
        ++res.packings_generated;
        res.genesis_seconds += r.genesis_seconds[k];
      }
    if (r.usable() && (!best || std::fabs(r.rel_error) < std::fabs(best->rel_error))) best = &r;
  }
  if (best) {
    res.pb_strength_pa = best->sigma_pb_pa;
    res.simulated_pa = best->mean_peak_pa;
    res.rel_error = best->rel_error;
    if (const auto it = runs_of.find(best->sigma_pb_pa); it != runs_of.end()) res.best_runs = it->second;
  } else {
    res.pb_strength_pa = res.start_pb_strength_pa;
    res.simulated_pa = res.rel_error = std::nan("");
  }
  res.converged = found.status == SearchStatus::Converged;
  if (!res.converged && best && res.failed_runs > 0)
    res.message += " (" + std::to_string(res.failed_runs) + " failed UCS runs; see the history messages)";
  if (!best) {  // say why: the first failure message
    const auto first = [&]() -> std::string {
      for (const auto& r : res.history)
        for (const auto& m : r.messages)
          if (!m.empty()) return m;
      return {};
    }();
    if (!first.empty()) res.message += ": " + first;
  }
  if (!o.history.empty()) {
    history.status = std::string(to_string(found.status));
    history.message = res.message;
    save_history(o.history, history);
  }
  res.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return res;
}

}  // namespace calib
