// SPDX-License-Identifier: MIT
/// `demcal convergence`: the same UCS test at increasing resolution (calib/study/convergence.hpp).
#include <iostream>
#include <memory>

#include "../commands.hpp"
#include "calib/executor.hpp"
#include "calib/study/convergence.hpp"
#include "study_args.hpp"

namespace demcal::cli {
namespace {


struct ConvergenceArgs {
  StudyArgs common;
  std::string resolutions = "500,1000,2000,4000,8000";
  double tol = 0.05;
};

constexpr PercentStyle kPct{1, "-"};  // one decimal, "-" when undefined

int run_convergence_command(const ConvergenceArgs& a, const std::string& command_line, calib::Executor& executor) {
  calib::study::ConvergenceOptions o;
  o.base = a.common.base();
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = a.resolutions.find(',', start);
    const std::string item = a.resolutions.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    try {
      o.levels.push_back(calib::study::parse_resolution_level(item));
    } catch (const dem::InputError& e) {
      throw dem::InputError(std::string("--resolutions: ") + e.what());
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (!(std::isfinite(a.tol) && a.tol > 0.0 && a.tol < 1.0)) throw dem::InputError("--tol: must be in (0, 1)");
  o.tolerance = a.tol;
  if (const auto problems = o.validate(); !problems.empty()) {
    std::string m;
    for (const auto& p : problems) m += (m.empty() ? "" : "; ") + p;
    throw dem::InputError("--resolutions: " + m);
  }
  const auto dir = a.common.out_dir();
  calib::study::StudyFiles files;
  files.csv = dir / "convergence.csv";
  files.h5 = dir / "convergence.h5";
  files.png = dir / "convergence.png";
  StudyArgs::check_outputs(files);
  if (!a.common.quiet)
    std::cerr << "convergence " << o.base.mix.name << ": " << o.levels.size() << " resolutions x " << o.base.seeds
              << " seeds, " << a.common.worker_count() << " workers" << std::endl;

  const auto r = calib::study::run_convergence(o, executor, a.common.progress("convergence"));
  calib::study::write_convergence(r, files, command_line);

  if (a.common.json) {
    nlohmann::json rows = nlohmann::json::array();
    for (std::size_t i = 0; i < r.rows.size(); ++i) {
      const std::vector<calib::UcsOutcome> runs(r.runs.begin() + static_cast<std::ptrdiff_t>(i * o.base.seeds),
                                                r.runs.begin() + static_cast<std::ptrdiff_t>((i + 1) * o.base.seeds));
      auto j = point_json(r.rows[i].stats, runs);
      j["level"] = r.rows[i].level.label;
      j["nominal_particles"] = r.rows[i].nominal_particles;
      j["mean_particles"] = json_number(r.rows[i].stats.mean_particles);
      j["mean_broken_tension"] = json_number(r.rows[i].stats.mean_broken_tension);
      j["mean_broken_shear"] = json_number(r.rows[i].stats.mean_broken_shear);
      j["peak_change"] = json_number(r.rows[i].peak_change);
      j["modulus_change"] = json_number(r.rows[i].modulus_change);
      rows.push_back(j);
    }
    auto j = study_json("convergence", o.base, files, r.runs.size(), r.failed_runs(), r.packings_generated,
                        r.wall_seconds);
    j.erase("resolution");
    j.erase("target_particles");
    j["tolerance"] = r.tolerance;
    j["converged_level"] = r.converged_level ? nlohmann::json(r.rows[*r.converged_level].level.label) : nlohmann::json(nullptr);
    j["converged_particles"] =
        r.converged_level ? json_number(r.rows[*r.converged_level].stats.mean_particles) : nlohmann::json(nullptr);
    j["peak_spread"] = json_number(r.peak_spread);
    j["modulus_spread"] = json_number(r.modulus_spread);
    j["rows"] = rows;
    print_json(j);
  } else {
    namespace st = calib::study;
    TextTable t;
    t.header = {"level"};
    st::append_text_header(t.header, st::convergence_text_columns());
    t.header.insert(t.header.end(), {"peak change %", "E change %", "ok"});
    for (const auto& row : r.rows) {
      std::vector<std::string> cells{row.level.label};
      st::append_text_cells(cells, st::convergence_text_columns(), row.stats);
      cells.insert(cells.end(), {pct(row.peak_change, kPct), pct(row.modulus_change, kPct), st::ok_of_runs(row.stats)});
      t.rows.push_back(std::move(cells));
    }
    std::cout << t.render() << "spread across the levels: strength " << pct(r.peak_spread, kPct) << " %, modulus "
              << pct(r.modulus_spread, kPct) << " %\n"
              << (r.converged_level ? "converged (every further refinement changes strength and modulus by < " +
                                          pct(r.tolerance, kPct) + " %) from level " + r.rows[*r.converged_level].level.label
                                    : "not converged at tolerance " + pct(r.tolerance, kPct) + " %")
              << '\n'
              << r.runs.size() << " UCS runs (" << r.failed_runs() << " failed), " << fixed(r.wall_seconds, 1) << " s\n"
              << "wrote " << files.csv.string() << ", " << files.h5.string() << ", " << files.png.string() << '\n';
  }
  return r.all_points_usable() ? 0 : 3;
}

}  // namespace

void add_convergence_command(CLI::App& app, CommandContext& ctx) {
  auto a = std::make_shared<ConvergenceArgs>();
  auto* cmd = app.add_subcommand("convergence", "The same UCS test at increasing resolution (Shahrin et al.)");
  cmd->add_option("--resolutions", a->resolutions,
                  "comma-separated particle counts or coarse|normal|fine, increasing (default 500,1000,2000,4000,8000)");
  cmd->add_option("--tol", a->tol, "relative change of strength and modulus counted as converged (default 0.05)");
  a->common.add_to(cmd, false);
  cmd->callback([a, cmd, &ctx] {
    const auto executor = a->common.make_executor();
    ctx.exit_code = run_convergence_command(*a, command_line_of(cmd), *executor);
  });
}

}  // namespace demcal::cli
