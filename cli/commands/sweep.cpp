// SPDX-License-Identifier: MIT
/// `demcal sweep`: one micro-parameter over a list of values x K seeds (calib/study/sweep.hpp).
#include <iostream>
#include <memory>

#include "../commands.hpp"
#include "calib/executor.hpp"
#include "calib/study/sweep.hpp"
#include "study_args.hpp"

namespace demcal::cli {
namespace {

struct SweepArgs {
  StudyArgs common;
  std::string param, values;
};

/// "0,1,10" -> numbers; InputError naming --values and the item.
std::vector<double> parse_values(const std::string& text) {
  std::vector<double> v;
  std::size_t start = 0, item = 1;
  if (text.find_first_not_of(" \t") == std::string::npos) throw dem::InputError("--values: the list is empty");
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string field = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const auto x = dem::parse_number(field);
    if (!x) throw dem::InputError("--values: item " + std::to_string(item) + " '" + field + "' is not a finite number");
    v.push_back(*x);
    if (comma == std::string::npos) break;
    start = comma + 1;
    ++item;
  }
  return v;
}

int run_sweep_command(const SweepArgs& a, const std::string& command_line, calib::Executor& executor) {
  calib::study::SweepOptions o;
  o.base = a.common.base();
  try {
    (void)calib::study::find_parameter(a.param);
  } catch (const dem::InputError& e) {
    throw dem::InputError(std::string("--param: ") + e.what());
  }
  o.parameter = a.param;
  o.values = parse_values(a.values);
  if (const auto problems = o.validate(); !problems.empty()) {
    std::string m;
    for (const auto& p : problems) m += (m.empty() ? "" : "; ") + p;
    throw dem::InputError("--values: " + m);
  }
  const auto dir = a.common.out_dir();
  calib::study::StudyFiles files;
  const std::string stem = "sweep_" + a.param;
  files.csv = dir / (stem + ".csv");
  files.h5 = dir / (stem + ".h5");
  files.png = dir / (stem + ".png");
  StudyArgs::check_outputs(files);
  if (!a.common.quiet)
    std::cerr << "sweep " << o.base.mix.name << ": " << a.param << " over " << o.values.size() << " values x "
              << o.base.seeds << " seeds = " << o.values.size() * o.base.seeds << " UCS runs, "
              << a.common.worker_count() << " workers; packings in " << o.base.cache_dir.string() << std::endl;

  const auto r = calib::study::run_sweep(o, executor, a.common.progress("sweep"));
  calib::study::write_sweep(r, files, command_line);

  if (a.common.json) {
    nlohmann::json rows = nlohmann::json::array();
    for (std::size_t i = 0; i < r.rows.size(); ++i) {
      const std::vector<calib::UcsOutcome> runs(r.runs.begin() + static_cast<std::ptrdiff_t>(i * o.base.seeds),
                                                r.runs.begin() + static_cast<std::ptrdiff_t>((i + 1) * o.base.seeds));
      auto j = point_json(r.rows[i].stats, runs);
      j[std::string(r.parameter->name)] = r.rows[i].value;
      rows.push_back(j);
    }
    auto j = study_json("sweep", o.base, files, r.runs.size(), r.failed_runs(), r.packings_generated, r.wall_seconds);
    j["parameter"] = std::string(r.parameter->name);
    j["unit"] = std::string(r.parameter->unit);
    j["values"] = o.values;
    j["rows"] = rows;
    print_json(j);
  } else {
    namespace st = calib::study;
    TextTable t;
    t.header = {std::string(r.parameter->name)};
    st::append_text_header(t.header, st::sweep_text_columns());
    t.header.emplace_back("ok");
    for (const auto& row : r.rows) {
      std::vector<std::string> cells{st::csv_number(row.value)};
      st::append_text_cells(cells, st::sweep_text_columns(), row.stats);
      cells.push_back(st::ok_of_runs(row.stats));
      t.rows.push_back(std::move(cells));
    }
    std::cout << t.render() << r.runs.size() << " UCS runs (" << r.failed_runs() << " failed), "
              << r.packings_generated << " packings generated, " << fixed(r.wall_seconds, 1) << " s\n"
              << "wrote " << files.csv.string() << ", " << files.h5.string() << ", " << files.png.string() << '\n';
  }
  return r.all_points_usable() ? 0 : 3;
}

}  // namespace

void add_sweep_command(CLI::App& app, CommandContext& ctx) {
  auto a = std::make_shared<SweepArgs>();
  auto* cmd = app.add_subcommand("sweep", "Sweep one micro-parameter over a list of values x K seeds (as the sdev study of no-fines concrete: 5 packings per value)");
  cmd->add_option("--param", a->param, "micro-parameter: " + calib::study::parameter_names())->required();
  cmd->add_option("--values", a->values, "comma-separated values in the parameter's unit, e.g. 0,1,10,20")->required();
  a->common.add_to(cmd);
  cmd->callback([a, cmd, &ctx] {
    const auto executor = a->common.make_executor();
    ctx.exit_code = run_sweep_command(*a, command_line_of(cmd), *executor);
  });
}

}  // namespace demcal::cli
