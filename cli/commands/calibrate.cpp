// SPDX-License-Identifier: MIT
/// `demcal calibrate`: one mix's bond strength, resumable; progress per evaluation on stderr.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <mutex>
#include <string>

#include "../commands.hpp"
#include "../validators.hpp"
#include "../output.hpp"
#include "calib/calibrate.hpp"
#include "calib/calibration_fields.hpp"
#include "calib/curve_plots.hpp"
#include "dem/error.hpp"
#include "calib/executor.hpp"
#include "calib_args.hpp"
#include "data_option.hpp"
#include "dem/io/packing_io.hpp"
#include "dem/mix.hpp"
#include "dem/random.hpp"
#include "dem/schema/json.hpp"

namespace demcal::cli {
namespace {

using dem::units::kMPa;
using nlohmann::json;

struct CalibrateArgs {
  std::string mix, csv, start = "estimator", h5;
  double target_mpa = 0.0;
  bool target_given = false;
  std::uint64_t cold_seed = 1;
  std::filesystem::path plot_dir;  ///< --plot-dir: convergence.png, curves.png
  bool restart = false, json = false;
  std::string command_line;  ///< recorded in the history file
  CalibArgs common;
};

std::string signed_pct(double fraction) {
  if (!std::isfinite(fraction)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%+.2f %%", 100.0 * fraction);
  return buf;
}

}  // namespace

/// One progress line per evaluation (shared with `savings`).
std::string evaluation_line(const std::string& label, const calib::CalibrationProgress& p) {
  const auto& r = *p.record;
  std::size_t cached = 0;
  for (bool c : r.packing_from_cache) cached += c ? 1 : 0;
  std::string line = "[" + label + "] evaluation " + std::to_string(p.evaluation) + ": sigma_pb " +
                     fixed(r.sigma_pb_pa / kMPa, 3) + " MPa -> " +
                     (r.usable() ? fixed(r.mean_peak_pa / kMPa, 3) + " MPa" : std::string("no usable run")) + " (" +
                     signed_pct(r.rel_error) + ", target " + fixed(p.target_pa / kMPa, 2) + " MPa +- " +
                     fixed(100.0 * p.tolerance, 1) + " %), " + std::to_string(r.ok_runs()) + "/" +
                     std::to_string(r.run_ok.size()) + " runs ok, ";
  line += r.replayed ? std::string("from the history file")
                     : fixed(r.wall_seconds, 1) + " s, packings " + std::to_string(cached) + " cached / " +
                           std::to_string(r.run_ok.size() - cached) + " generated";
  if (calib::within_tolerance(std::log1p(r.rel_error), p.tolerance)) line += "  within tolerance";
  return line;
}

namespace {

int run_calibrate(const CalibrateArgs& a, calib::Executor& executor) {
  const dem::MixTable table = dem::load_mix_table(a.csv.empty() ? dem::bundled_mix_table() : std::filesystem::path(a.csv));
  const dem::Mix& mix = table.find(a.mix);
  calib::CalibrationOptions o = a.common.options();
  o.command_line = a.command_line;
  o.spec.mix = mix;
  if (a.target_given && !(std::isfinite(a.target_mpa) && a.target_mpa > 0.0))
    throw dem::InputError("--target-mpa " + std::to_string(a.target_mpa) + ": must be > 0");
  o.target_pa = a.target_given ? a.target_mpa * kMPa : mix.fc_pa;
  o.start = calib::parse_start(a.start);
  o.start.cold_seed = a.cold_seed;
  o.restart = a.restart;
  if (o.spec.backend == calib::Backend::StandIn) {
    o.spec.standin = calib::standin_for_mix(mix, estimator::predict_pb_pa(o.estimator_params, {mix.aggregate, mix.grading,
                                                                                                mix.density_kg_m3, o.target_pa}));
    o.spec.standin.delay_s = a.common.standin_delay_s;
  }
  if (const auto problems = o.validate(); !problems.empty()) {
    std::string m;
    for (const auto& p : problems) m += (m.empty() ? "" : "; ") + p;
    throw dem::InputError(m);
  }
  // Default history: named by the mix and a hash of the inputs, so the same command resumes and a
  // different one starts its own file.
  if (a.h5.empty()) {
    char hash[9];
    std::snprintf(hash, sizeof(hash), "%08llx",
                  static_cast<unsigned long long>(dem::stream_id(calib::inputs_json(o)) & 0xffffffffULL));
    o.history = "calibration_" + dem::io::slug(mix.name) + "_" + hash + ".h5";
  } else {
    o.history = a.h5;
  }
  const auto out_dir = o.history.has_parent_path() ? o.history.parent_path() : std::filesystem::path(".");
  o.spec.cache_dir = a.common.cache_dir.empty() ? out_dir / ".demcal_cache" : std::filesystem::path(a.common.cache_dir);

  std::mutex err_mutex;
  o.on_evaluation = [&](const calib::CalibrationProgress& p) {
    std::lock_guard lock(err_mutex);
    std::cerr << evaluation_line(mix.name, p) << std::endl;
  };
  o.on_run = [&](std::size_t k, const calib::UcsOutcome& r) {
    std::lock_guard lock(err_mutex);
    std::cerr << "  run " << k + 1 << "/" << o.spec.seeds << ": "
              << (r.ok ? "peak " + fixed(r.peak_stress_pa / kMPa, 3) + " MPa" : "failed: " + r.message) << " ("
              << fixed(r.wall_seconds, 1) << " s, packing "
              << (r.packing_from_cache ? "from cache" : "generated in " + fixed(r.genesis_seconds, 1) + " s") << ")"
              << std::endl;
  };
  std::cerr << "calibrating " << mix.name << ": target " << fixed(o.target_pa / kMPa, 2) << " MPa, start "
            << calib::to_string(o.start) << " (" << fixed(calib::start_sigma_pa(o) / kMPa, 3) << " MPa), "
            << o.spec.seeds << " packings per evaluation, " << calib::to_string(o.method) << "; history "
            << o.history.string() << std::endl;

  if (!a.plot_dir.empty()) {  // before the runs: a bad folder fails now, not after an hour
    std::error_code ec;
    std::filesystem::create_directories(a.plot_dir, ec);
    if (ec || !std::filesystem::is_directory(a.plot_dir))
      throw dem::InputError("--plot-dir: cannot create folder " + a.plot_dir.string() + (ec ? ": " + ec.message() : ""));
  }
  const calib::CalibrationResult r = calib::calibrate(o, executor);
  if (!a.plot_dir.empty()) {
    for (const auto& png : calib::write_calibration_plots(a.plot_dir, r)) std::cerr << "plot: " << png.string() << '\n';
    if (r.best_runs.empty()) std::cerr << "plot: no curves.png (the best evaluation was replayed from the history)\n";
  }

  if (a.json) {
    namespace s = dem::schema;
    json j = json::object();
    s::to_display_json(calib::calibration_result_fields(), r, j);
    json evals = json::array();
    for (const auto& e : r.history) evals.push_back(s::display_json(calib::evaluation_fields(), e));
    j["history_evaluations"] = evals;
    // the options behind the result (not part of CalibrationResult)
    j["first_seed"] = o.spec.first_seed;
    j["bond_sdev_fraction"] = o.spec.material.bond.tensile_sdev_fraction;
    j["resolution"] = a.common.particles > 0 ? std::to_string(static_cast<long long>(a.common.particles)) + " particles"
                                             : a.common.resolution;
    j["backend"] = a.common.backend;
    j["cache_dir"] = o.spec.cache_dir.string();
    print_json(j);
  } else {
    std::cout << r.mix << ": sigma_pb = " << fixed(r.pb_strength_pa / kMPa, 3) << " MPa gives "
              << (std::isfinite(r.simulated_pa) ? fixed(r.simulated_pa / kMPa, 3) + " MPa" : std::string("no usable run"))
              << " against the target " << fixed(r.target_pa / kMPa, 2) << " MPa (" << signed_pct(r.rel_error) << ")\n"
              << (r.converged ? "converged" : "NOT converged: " + r.message) << " after " << count_of(r.evaluations, "evaluation")
              << " (" << count_of(r.ucs_runs, "UCS run") << "; " << r.new_evaluations << " run now, "
              << r.replayed_evaluations << " from the history), start " << calib::to_string(r.start) << " = "
              << fixed(r.start_pb_strength_pa / kMPa, 3) << " MPa\n"
              << "wall time " << fixed(r.wall_seconds, 1) << " s; packings generated " << r.packings_generated << " ("
              << fixed(r.genesis_seconds, 1) << " s), re-packing at every run would have added "
              << fixed(r.repack_seconds_saved, 1) << " s\n"
              << "history: " << r.history_path.string() << '\n';
  }
  return r.converged ? 0 : 3;
}

}  // namespace

void add_calibrate_command(CLI::App& app, CommandContext& ctx) {
  auto a = std::make_shared<CalibrateArgs>();
  auto* cmd = app.add_subcommand("calibrate", "Calibrate one mix's mean parallel-bond strength against its strength");
  cmd->add_option("--mix", a->mix, "mix name, e.g. \"Crushed A\"")->required();
  add_data_option(cmd, a->csv, "mix table CSV (default: bundled datasets/no_fines_concrete.csv)", DataAlias::CsvFlag);
  auto* target = cmd->add_option("--target-mpa", a->target_mpa, "target mean compressive strength (default: the mix's fc)");
  cmd->add_option("--start", a->start, "estimator (default), cold (a random pick) or a bond strength in MPa");
  cmd->add_option("--cold-seed", a->cold_seed, "which random pick for --start cold (default 1)")->check(seed_check());
  cmd->add_option("--h5", a->h5, "history file (default: calibration_<mix>_<hash of the inputs>.h5)");
  cmd->add_flag("--restart", a->restart, "discard a history file recorded with other inputs");
  cmd->add_option("--plot-dir", a->plot_dir,
                  "write convergence.png (strength per evaluation) and curves.png (every seed at the result) here");
  cmd->add_flag("--json", a->json, "print exactly one JSON object to stdout");
  a->common.add_to(cmd);
  cmd->callback([a, target, &ctx] {
    a->target_given = target->count() > 0;
    a->command_line = ctx.command_line;
    const auto executor = a->common.make_executor();
    ctx.exit_code = run_calibrate(*a, *executor);
  });
}

}  // namespace demcal::cli
