// SPDX-License-Identifier: MIT
/// `demcal sensitivity`: the one-at-a-time design of the masonry-block study (PFC2D/3D) (calib/study/sensitivity.hpp).
#include <iostream>
#include <memory>

#include "../commands.hpp"
#include "calib/executor.hpp"
#include "calib/study/sensitivity.hpp"
#include "study_args.hpp"

namespace demcal::cli {
namespace {


struct SensitivityArgs {
  StudyArgs common;
  std::string params;
  double step_percent = 25.0;
};

std::vector<std::string> split_names(const std::string& text) {
  std::vector<std::string> v;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    std::string name = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    name.erase(0, name.find_first_not_of(" \t"));
    name.erase(name.find_last_not_of(" \t") + 1);
    if (name.empty()) throw dem::InputError("--params: empty name in '" + text + "'");
    try {
      (void)calib::study::find_parameter(name);
    } catch (const dem::InputError& e) {
      throw dem::InputError(std::string("--params: ") + e.what());
    }
    v.push_back(name);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return v;
}

constexpr PercentStyle kPct{1, "-"};  // one decimal, "-" when undefined

int run_sensitivity_command(const SensitivityArgs& a, bool params_given, const std::string& command_line, calib::Executor& executor) {
  calib::study::SensitivityOptions o;
  o.base = a.common.base();
  if (params_given) o.parameters = split_names(a.params);
  if (!(std::isfinite(a.step_percent) && a.step_percent > 0.0 && a.step_percent < 100.0))
    throw dem::InputError("--step-percent: must be in (0, 100)");
  o.step_fraction = a.step_percent / 100.0;
  if (const auto problems = o.validate(); !problems.empty()) {
    std::string m;
    for (const auto& p : problems) m += (m.empty() ? "" : "; ") + p;
    throw dem::InputError("sensitivity: " + m);
  }
  const auto dir = a.common.out_dir();
  calib::study::StudyFiles files;
  files.csv = dir / "sensitivity.csv";
  files.extra_csv = dir / "sensitivity_ranked.csv";
  files.h5 = dir / "sensitivity.h5";
  files.png = dir / "sensitivity.png";
  StudyArgs::check_outputs(files);
  if (!a.common.quiet)
    std::cerr << "sensitivity " << o.base.mix.name << ": "
              << (o.parameters.empty() ? calib::study::default_sensitivity_parameters() : o.parameters).size()
              << " parameters at -2C, -C, +C, +2C (C = " << a.step_percent << " % of the initial value) and the initial "
              << "point, " << o.base.seeds << " seeds each, " << a.common.worker_count() << " workers" << std::endl;

  const auto r = calib::study::run_sensitivity(o, executor, a.common.progress("sensitivity"));
  calib::study::write_sensitivity(r, files, command_line);

  if (a.common.json) {
    nlohmann::json ranked = nlohmann::json::array();
    const auto peak_cols = calib::study::stats_columns({"mean_peak_pa", "sdev_peak_pa"});
    for (std::size_t rank = 0; rank < r.ranked.size(); ++rank) {
      const auto& e = r.ranked[rank];
      const auto& p = *r.parameters[e.parameter];
      nlohmann::json levels = nlohmann::json::array();
      for (std::size_t l = 0; l < calib::study::kLevels.size(); ++l) {
        const auto& pt = r.points[e.points[l]];
        nlohmann::json level = stats_json(peak_cols, pt.stats);
        level.update({{"level", pt.level},
                      {"value", pt.value},
                      {"skipped", pt.skipped},
                      {"peak_change", json_number(pt.peak_change)},
                      {"strain_at_peak_change", json_number(pt.strain_change)},
                      {"modulus_change", json_number(pt.modulus_change)},
                      {"note", pt.note}});
        levels.push_back(std::move(level));
      }
      ranked.push_back({{"rank", rank + 1},
                        {"parameter", std::string(p.name)},
                        {"unit", std::string(p.unit)},
                        {"initial", e.initial},
                        {"peak_swing", e.peak_swing},
                        {"peak_change_min", e.peak_low},
                        {"peak_change_max", e.peak_high},
                        {"levels", levels}});
    }
    auto j = study_json("sensitivity", o.base, files, r.runs.size(), r.failed_runs(), r.packings_generated,
                        r.wall_seconds);
    j["step_fraction"] = r.step_fraction;
    std::vector<calib::UcsOutcome> initial_runs(r.runs.begin(), r.runs.begin() + static_cast<std::ptrdiff_t>(o.base.seeds));
    j["initial"] = point_json(r.initial, initial_runs);
    j["ranked"] = ranked;
    print_json(j);
  } else {
    TextTable t;
    t.header = {"rank", "parameter", "initial", "peak -2C %", "-C %", "+C %", "+2C %", "strain +2C %", "E +2C %",
                "swing %"};
    for (std::size_t rank = 0; rank < r.ranked.size(); ++rank) {
      const auto& e = r.ranked[rank];
      auto at = [&](std::size_t l) -> const calib::study::SensitivityPoint& { return r.points[e.points[l]]; };
      t.rows.push_back({std::to_string(rank + 1), std::string(r.parameters[e.parameter]->name),
                        calib::study::csv_number(e.initial), pct(at(0).peak_change, kPct), pct(at(1).peak_change, kPct),
                        pct(at(3).peak_change, kPct), pct(at(4).peak_change, kPct), pct(at(4).strain_change, kPct),
                        pct(at(4).modulus_change, kPct), pct(e.peak_swing, kPct)});
    }
    const auto peak = calib::study::stats_columns({"mean_peak_pa", "sdev_peak_pa"});
    std::cout << "initial: " << peak[0].label << " " << dem::schema::table_cell(peak[0], r.initial) << " +- "
              << dem::schema::table_cell(peak[1], r.initial) << " " << peak[0].shown_unit() << " (" << calib::study::ok_of_runs(r.initial) << " runs)\n"
              << t.render() << r.runs.size() << " UCS runs (" << r.failed_runs() << " failed), " << r.packings_generated
              << " packings generated, " << fixed(r.wall_seconds, 1) << " s\n"
              << "wrote " << files.csv.string() << ", " << files.extra_csv.string() << ", " << files.h5.string()
              << ", " << files.png.string() << '\n';
  }
  return r.all_points_usable() ? 0 : 3;
}

}  // namespace

void add_sensitivity_command(CLI::App& app, CommandContext& ctx) {
  auto a = std::make_shared<SensitivityArgs>();
  auto* cmd = app.add_subcommand("sensitivity", "One-at-a-time parametric study, -2C .. +2C per parameter (the masonry-block study, PFC2D/3D)");
  auto* params = cmd->add_option("--params", a->params,
                                 "comma-separated micro-parameters (default: the masonry-block study's set); known: " +
                                     calib::study::parameter_names());
  cmd->add_option("--step-percent", a->step_percent, "C as a percentage of each initial value (default 25)");
  a->common.add_to(cmd);
  cmd->callback([a, cmd, params, &ctx] {
    const auto executor = a->common.make_executor();
    ctx.exit_code = run_sensitivity_command(*a, params->count() > 0, command_line_of(cmd), *executor);
  });
}

}  // namespace demcal::cli
