// SPDX-License-Identifier: MIT
/// `demcal savings`: every mix warm and cold, the report (Markdown, CSV, PNG) and Table 2 as our
/// DEM sees it.
#include <iostream>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "../commands.hpp"
#include "../output.hpp"
#include "calib/calibration_fields.hpp"
#include "calib/savings.hpp"
#include "calib_args.hpp"
#include "data_option.hpp"
#include "dem/io/h5.hpp"
#include "dem/mix.hpp"
#include "dem/schema/json.hpp"

namespace demcal::cli {
namespace {

using dem::units::kMPa;
using nlohmann::json;

struct SavingsArgs {
  std::string csv, out = "demcal_savings";
  std::vector<std::string> mixes;
  std::size_t cold_starts = 5, parallel = 0;
  bool no_refit = false, json = false, restart = false;
  CalibArgs common;
};

json phase_json(const calib::PhaseStats& s) {
  return {{"calibrations", s.calibrations}, {"converged", s.converged}, {"evaluations_mean", s.mean_evaluations()},
          {"evaluations_max", s.max_evaluations}, {"ucs_runs", s.ucs_runs}, {"wall_seconds", s.wall_seconds}, {"cpu_seconds", s.cpu_seconds}, {"replayed", s.replayed}};
}

int run_savings(const SavingsArgs& a, calib::Executor& executor) {
  const dem::MixTable table = dem::load_mix_table(a.csv.empty() ? dem::bundled_mix_table() : std::filesystem::path(a.csv));
  calib::CampaignOptions o;
  if (a.mixes.empty()) {
    o.mixes = table.mixes;
  } else {
    for (const auto& name : a.mixes) o.mixes.push_back(table.find(name));
  }
  o.base = a.common.options();
  o.base.restart = a.restart;
  o.cold_starts = a.cold_starts;
  o.refit_pass = !a.no_refit;
  o.parallel = a.parallel;
  o.out_dir = a.out;
  o.data_source = a.csv;
  {
    std::error_code ec;
    std::filesystem::create_directories(o.out_dir, ec);
    if (ec || !std::filesystem::is_directory(o.out_dir))
      throw dem::InputError("--out " + a.out + ": cannot create the output folder (" + ec.message() + ")");
    const dem::h5::AtomicPath probe(o.out_dir / "report.md");  // writable, before any run
  }
  const auto abs_out = std::filesystem::absolute(o.out_dir);
  o.base.spec.cache_dir = a.common.cache_dir.empty() ? abs_out.parent_path() / ".demcal_cache"
                                                     : std::filesystem::path(a.common.cache_dir);
  std::mutex err_mutex;
  o.on_evaluation = [&](const std::string& label, const calib::CalibrationProgress& p) {
    std::lock_guard lock(err_mutex);
    std::cerr << evaluation_line(label, p) << std::endl;
  };
  o.log = [&](const std::string& line) {
    std::lock_guard lock(err_mutex);
    std::cerr << line << std::endl;
  };
  const calib::SavingsReport rep = calib::run_savings(o, executor);
  const auto files = calib::write_savings_report(rep, o.out_dir);

  if (a.json) {
    json mixes = json::array();
    for (const auto& m : rep.mixes) {
      json cold = json::array();
      for (const auto& c : m.cold) cold.push_back({{"evaluations", c.evaluations}, {"converged", c.converged},
                                                   {"start_pb_strength_mpa", c.start_pb_strength_pa / kMPa}});
      static const auto result_cols = calib::calibration_result_columns(
          {"target_pa", "pb_strength_pa", "simulated_pa", "rel_error", "converged"});
      json row = dem::schema::display_json(dem::schema::Table<calib::CalibrationResult>(result_cols), m.warm);
      row["mix"] = m.mix.name;
      row["warm_evaluations"] = m.warm.evaluations;
      row["warm_start_pb_strength_mpa"] = m.warm.start_pb_strength_pa / kMPa;
      row["warm_wall_seconds"] = m.warm.wall_seconds;
      row["warm_evaluation_seconds"] = m.warm.dem_wall_seconds;
      row["refit_evaluations"] = m.refit ? json(m.refit->evaluations) : json(nullptr);
      row["cold"] = cold;
      mixes.push_back(std::move(row));
    }
    json paths = json::array();
    for (const auto& f : files) paths.push_back(f.string());
    print_json({{"resolution", rep.resolution},
                {"seeds", rep.seeds},
                {"tolerance", rep.tolerance},
                {"method", rep.method},
                {"backend", rep.backend},
                {"workers", rep.workers},
                {"mean_particles", rep.mean_particles},
                {"warm", phase_json(rep.warm)},
                {"cold", phase_json(rep.cold)},
                {"refit", phase_json(rep.refit)},
                {"paper", {{"warm_iterations_at_most", 4}, {"cold_iterations_at_least", 12}}},
                {"packings_generated", rep.packings_generated},
                {"genesis_seconds", rep.genesis_seconds},
                {"repack_seconds_saved", rep.repack_seconds_saved},
                {"ucs_worker_seconds", rep.ucs_worker_seconds},
                {"ucs_runs", rep.ucs_runs},
                {"wall_seconds", rep.wall_seconds},
                {"cpu_seconds", rep.cpu_seconds},
                {"mixes", mixes},
                {"files", paths}});
  } else {
    std::cout << calib::savings_markdown(rep) << "\nwritten:";
    for (const auto& f : files) std::cout << ' ' << f.string();
    std::cout << '\n';
  }
  return rep.warm.converged == rep.warm.calibrations ? 0 : 3;
}

}  // namespace

void add_savings_command(CLI::App& app, CommandContext& ctx) {
  auto a = std::make_shared<SavingsArgs>();
  auto* cmd = app.add_subcommand("savings", "Calibrate every mix warm and cold and report the savings");
  add_data_option(cmd, a->csv, "mix table CSV (default: bundled datasets/no_fines_concrete.csv)", DataAlias::Positional);
  cmd->add_option("--mix", a->mixes, "only these mixes (repeatable; default: all)");
  cmd->add_option("--cold-starts", a->cold_starts, "random starts per mix (default 5)")->check(CLI::Range(0, 1000));
  cmd->add_option("--parallel", a->parallel, "calibrations in flight at once (default 0: all of a phase)");
  cmd->add_flag("--no-refit", a->no_refit, "skip the pass from the leave-one-out refitted estimator");
  cmd->add_option("--out", a->out, "output folder (default demcal_savings)");
  cmd->add_flag("--json", a->json, "print exactly one JSON object to stdout");
  cmd->add_flag("--restart", a->restart, "discard histories in --out recorded with other inputs");
  a->common.add_to(cmd);
  cmd->callback([a, &ctx] {
    const auto executor = a->common.make_executor();
    ctx.exit_code = run_savings(*a, *executor);
  });
}

}  // namespace demcal::cli
