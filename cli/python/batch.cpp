// SPDX-License-Identifier: MIT
#include "batch.hpp"

#include <pybind11/numpy.h>

#include <chrono>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "calib/executor.hpp"
#include "commands/calib_args.hpp"
#include "commands/data_option.hpp"
#include "convert.hpp"
#include "dem/error.hpp"
#include "dem/mix.hpp"
#include "estimator/model.hpp"

namespace demcal::python {

namespace {

// The flags of CalibArgs that describe how a run is made (the search flags do not apply here).
const std::set<std::string> kAccepted = {"mix",           "data",       "pb_strength_mpa", "seeds",    "first_seed",
                                         "resolution",    "particles",  "size_mm",         "backend",  "sdev_fraction",
                                         "cache_dir",     "workers",    "threads",         "standin_delay_s"};

struct BatchArgs {
  std::string mix, data;
  std::vector<double> pb_strength_mpa;
  cli::CalibArgs common;
};

}  // namespace

py::dict ucs_batch(const py::kwargs& kwargs) {
  for (const auto& [k, v] : kwargs)
    if (!kAccepted.count(k.cast<std::string>()))
      throw py::value_error("demcal.ucs_batch: unknown keyword '" + k.cast<std::string>() + "' (see help(demcal.ucs_batch))");
  const auto args = flags_from_kwargs(kwargs);

  BatchArgs a;
  CLI::App app{"demcal.ucs_batch"};
  app.add_option("--mix", a.mix, "mix name")->required();
  cli::add_data_option(&app, a.data, "mix table CSV");
  app.add_option("--pb-strength-mpa", a.pb_strength_mpa, "bond strengths [MPa]")->required();
  a.common.add_to(&app);
  std::vector<calib::UcsOutcome> outcomes;
  std::size_t n = 0, seeds = 0;
  double wall = 0.0;
  std::string input_error;
  {
    py::gil_scoped_release release;
    try {
      std::vector<std::string> reversed(args.rbegin(), args.rend());
      app.parse(reversed);
      const dem::MixTable table = dem::load_mix_table(a.data.empty() ? dem::bundled_mix_table() : std::filesystem::path(a.data));
      const dem::Mix& mix = table.find(a.mix);
      calib::CalibrationOptions o = a.common.options();
      o.spec.mix = mix;
      if (o.spec.backend == calib::Backend::StandIn) {
        o.spec.standin = calib::standin_for_mix(
            mix, estimator::predict_pb_pa(o.estimator_params, {mix.aggregate, mix.grading, mix.density_kg_m3, mix.fc_pa}));
        o.spec.standin.delay_s = a.common.standin_delay_s;
      }
      o.spec.cache_dir = a.common.cache_dir.empty() ? std::filesystem::path(".demcal_cache") : std::filesystem::path(a.common.cache_dir);
      if (const auto problems = o.spec.validate(); !problems.empty()) {
        std::string m;
        for (const auto& p : problems) m += (m.empty() ? "" : "; ") + p;
        throw dem::InputError(m);
      }
      std::vector<calib::UcsTask> tasks;
      for (const double s : a.pb_strength_mpa) {
        if (!(std::isfinite(s) && s > 0.0)) throw dem::InputError("pb_strength_mpa: " + std::to_string(s) + " must be > 0");
        for (auto& t : o.spec.tasks(s * dem::units::kMPa)) tasks.push_back(std::move(t));
      }
      n = a.pb_strength_mpa.size();
      seeds = o.spec.seeds;
      calib::LocalExecutor executor(a.common.workers(), a.common.threads_per_run());
      const auto t0 = std::chrono::steady_clock::now();
      outcomes = executor.run(tasks);
      wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    } catch (const CLI::ParseError& e) {
      input_error = e.what();
    } catch (const dem::InputError& e) {
      input_error = e.what();
    }
  }
  if (!input_error.empty()) throw py::value_error("demcal.ucs_batch: " + input_error);

  const std::vector<py::ssize_t> shape = {static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(seeds)};
  py::array_t<double> peak(shape), young(shape), poisson(shape), strain(shape), mean(static_cast<py::ssize_t>(n));
  py::array_t<bool> ok(shape);
  py::list messages;
  std::size_t generated = 0, ok_total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    py::list row;
    double sum = 0.0;
    std::size_t ok_runs = 0;
    for (std::size_t k = 0; k < seeds; ++k) {
      const auto& r = outcomes[i * seeds + k];
      const double nan = std::nan("");
      peak.mutable_at(i, k) = r.ok ? r.peak_stress_pa / dem::units::kMPa : nan;
      young.mutable_at(i, k) = r.ok ? r.young_modulus_pa / dem::units::kGPa : nan;
      poisson.mutable_at(i, k) = r.ok ? r.poisson_ratio : nan;
      strain.mutable_at(i, k) = r.ok ? r.strain_at_peak : nan;
      ok.mutable_at(i, k) = r.ok;
      row.append(r.message);
      generated += r.packing_from_cache ? 0 : 1;
      if (r.ok) {
        sum += r.peak_stress_pa / dem::units::kMPa;  // fixed order: bit-identical for the same inputs
        ++ok_runs;
      }
    }
    mean.mutable_at(i) = ok_runs > 0 ? sum / static_cast<double>(ok_runs) : std::nan("");
    ok_total += ok_runs;
    messages.append(row);
  }
  if (n > 0 && ok_total == 0)
    throw std::runtime_error("demcal.ucs_batch: no run succeeded; first message: " + outcomes.front().message);
  py::dict d;
  d["mix"] = a.mix;
  d["pb_strength_mpa"] = py::array_t<double>(static_cast<py::ssize_t>(n), a.pb_strength_mpa.data());
  d["peak_stress_mpa"] = peak;
  d["young_modulus_gpa"] = young;
  d["poisson_ratio"] = poisson;
  d["strain_at_peak"] = strain;
  d["ok"] = ok;
  d["mean_peak_stress_mpa"] = mean;
  d["messages"] = messages;
  d["packings_generated"] = generated;
  d["wall_seconds"] = wall;
  return d;
}

}  // namespace demcal::python
