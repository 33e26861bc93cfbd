// SPDX-License-Identifier: MIT
#include "calib/study/sweep.hpp"

#include <chrono>
#include <cmath>
#include <span>
#include <sstream>

#include "calib/study/stats_fields.hpp"
#include "dem/error.hpp"
#include "dem/io/h5.hpp"
#include "dem/io/record_h5.hpp"
#include "dem/plot/chart.hpp"
#include "dem/units.hpp"

namespace calib::study {
namespace {

namespace h5 = dem::h5;
using dem::units::kGPa;
using dem::units::kMPa;

}  // namespace

std::vector<std::string> SweepOptions::validate() const {
  std::vector<std::string> e = base.validate();
  const MicroParameter* p = nullptr;
  try {
    p = &find_parameter(parameter);
  } catch (const dem::InputError& x) {
    e.push_back(std::string("parameter: ") + x.what());
  }
  if (values.empty()) e.push_back("values: the list is empty");
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (p) {
      if (const std::string why = check_value(base.material, *p, values[i]); !why.empty())
        e.push_back("values[" + std::to_string(i) + "]: " + why);
    } else if (!std::isfinite(values[i])) {
      e.push_back("values[" + std::to_string(i) + "]: not a finite number");
    }
    for (std::size_t j = 0; j < i; ++j)
      if (values[j] == values[i]) {
        e.push_back("values[" + std::to_string(i) + "]: " + csv_number(values[i]) + " is given twice");
        break;
      }
  }
  return e;
}

std::size_t SweepResult::failed_runs() const { return failed_count(runs); }

bool SweepResult::all_points_usable() const { return all_rows_usable(rows); }

SweepResult run_sweep(const SweepOptions& o, Executor& executor, const RunProgress& progress) {
  throw_if_invalid("sweep", o.validate());
  const auto t0 = std::chrono::steady_clock::now();
  SweepResult r;
  r.parameter = &find_parameter(o.parameter);
  r.base = o.base;
  std::vector<std::string> labels;
  for (double v : o.values) {
    auto t = o.base.tasks(with_parameter(o.base.material, *r.parameter, v));
    r.tasks.insert(r.tasks.end(), t.begin(), t.end());
    labels.insert(labels.end(), t.size(), std::string(r.parameter->name) + " = " + csv_number(v));
  }
  r.runs = run_points(r.tasks, labels, executor, progress);
  const std::size_t k = o.base.seeds;
  for (std::size_t i = 0; i < o.values.size(); ++i)
    r.rows.push_back({o.values[i], summarize(point_runs(r.runs, i, k), o.base.first_seed)});
  r.packings_generated = packings_generated(r.runs);
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

CsvText sweep_table(const SweepResult& r) {
  CsvText t;
  t.header = {std::string(r.parameter->name)};
  append_header(t.header, sweep_columns());
  for (const auto& row : r.rows) {
    t.rows.push_back({csv_number(row.value)});
    append_cells(t.rows.back(), sweep_columns(), row.stats);
  }
  return t;
}

void write_sweep(const SweepResult& r, const StudyFiles& files, const std::string& command_line) {
  StudyOutput out;
  out.table = sweep_table(r);
  out.write_h5 = [&](hid_t root) {
    write_study_root(root, kSweepSchema, command_line, r.base);
    h5::write_attr(root, "parameter", std::string(r.parameter->name));
    h5::write_attr(root, "parameter_unit", std::string(r.parameter->unit));
    h5::write_attr(root, "parameter_description", std::string(r.parameter->description));
    h5::write_attr(root, "parameter_unit_to_si", r.parameter->unit_to_si);
    h5::write_attr(root, "wall_seconds", r.wall_seconds);
    h5::write_attr(root, "packings_generated", static_cast<std::int64_t>(r.packings_generated));
    {
      h5::Handle par = h5::create_group(root, "parameters");
      dem::io::write_material_attrs(par.id(), r.base.material);
    }
    h5::Handle tg = h5::create_group(root, "table");
    const hid_t t = tg.id();
    std::vector<double> value;
    std::vector<PointStats> stats;
    for (const auto& row : r.rows) {
      value.push_back(row.value);
      stats.push_back(row.stats);
    }
    h5::write_vector(t, "value", std::span<const double>(value), r.parameter->unit);
    write_stats_columns(t, sweep_columns(), stats);  // `runs` is kNoH5
    std::vector<std::size_t> point;
    for (std::size_t i = 0; i < r.runs.size(); ++i) point.push_back(i / r.base.seeds);
    write_runs_group(root, r.tasks, r.runs, point);
  };
  out.write_png = [&](const std::filesystem::path& png) {
    dem::plot::Chart c;
    c.title = r.base.mix.name + ": peak stress vs " + display_name(*r.parameter) + " (" +
              std::to_string(r.base.seeds) + " seeds, mean ± 1 sdev)";
    c.x.label = axis_title(*r.parameter);
    c.y.label = "peak stress [MPa]";
    dem::plot::Series s;
    s.label = "mean peak stress";
    s.style = dem::plot::Series::Style::LineMarkers;
    for (const auto& row : r.rows) {
      s.x.push_back(row.value);
      s.y.push_back(row.stats.mean_peak_pa / kMPa);
      s.y_err.push_back(std::isfinite(row.stats.sdev_peak_pa) ? row.stats.sdev_peak_pa / kMPa : 0.0);
    }
    c.series.push_back(std::move(s));
    if (!r.rows.empty() && std::isfinite(r.rows.front().stats.mean_peak_pa))
      c.reference_lines.push_back({r.rows.front().stats.mean_peak_pa / kMPa, "at the first value"});
    dem::plot::write_png(c, png);
  };
  write_study_files(files, out);
}

}  // namespace calib::study
