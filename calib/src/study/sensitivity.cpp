// SPDX-License-Identifier: MIT
#include "calib/study/sensitivity.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <span>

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

double change(double value, double reference) {
  return std::isfinite(value) && std::isfinite(reference) && reference != 0.0 ? value / reference - 1.0 : std::nan("");
}

std::string level_name(int level) {
  switch (level) {
    case -2: return "minus_2c";
    case -1: return "minus_c";
    case 1: return "plus_c";
    case 2: return "plus_2c";
    default: return "initial";
  }
}

std::string csv_percent(double fraction) { return csv_number(100.0 * fraction); }

std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3g", v);
  return buf;
}

}  // namespace

std::vector<std::string> default_sensitivity_parameters() {
  return {"bond_tensile_strength_mpa", "bond_cohesion_mpa",   "bond_friction_angle_deg", "contact_friction",
          "contact_modulus_gpa",       "bond_modulus_gpa",    "contact_stiffness_ratio", "bond_stiffness_ratio",
          "bond_radius_multiplier"};
}

std::vector<std::string> SensitivityOptions::validate() const {
  std::vector<std::string> e = base.validate();
  if (!(std::isfinite(step_fraction) && step_fraction > 0.0 && step_fraction < 1.0))
    e.push_back("step_fraction = " + csv_number(step_fraction) + " must be in (0, 1)");
  const auto names = parameters.empty() ? default_sensitivity_parameters() : parameters;
  for (std::size_t i = 0; i < names.size(); ++i) {
    try {
      (void)find_parameter(names[i]);
    } catch (const dem::InputError& x) {
      e.push_back("parameters[" + std::to_string(i) + "]: " + x.what());
    }
    for (std::size_t j = 0; j < i; ++j)
      if (names[j] == names[i]) {
        e.push_back("parameters[" + std::to_string(i) + "]: '" + names[i] + "' is given twice");
        break;
      }
  }
  return e;
}

double level_value(const MicroParameter& p, double initial, int level, double step_fraction) {
  if (initial == 0.0) return static_cast<double>(level) * p.zero_step;
  return initial * (1.0 + static_cast<double>(level) * step_fraction);
}

std::size_t SensitivityResult::failed_runs() const { return failed_count(runs); }

bool SensitivityResult::all_points_usable() const {
  if (!initial.usable()) return false;
  for (const auto& p : points)
    if (!p.skipped && !p.stats.usable()) return false;
  return true;
}

SensitivityResult run_sensitivity(const SensitivityOptions& o, Executor& executor, const RunProgress& progress) {
  throw_if_invalid("sensitivity", o.validate());
  const auto t0 = std::chrono::steady_clock::now();
  SensitivityResult r;
  r.base = o.base;
  r.step_fraction = o.step_fraction;
  for (const auto& name : o.parameters.empty() ? default_sensitivity_parameters() : o.parameters)
    r.parameters.push_back(&find_parameter(name));
  const std::size_t k = o.base.seeds;

  // The design; the initial point's runs come first (shared by every parameter's level 0).
  r.tasks = o.base.tasks(o.base.material);
  r.run_point.assign(k, 0);
  std::vector<std::string> labels(k, "initial");
  std::vector<std::size_t> first_run;  // per point: index of its first run (or the initial's)
  for (std::size_t pi = 0; pi < r.parameters.size(); ++pi) {
    const MicroParameter& p = *r.parameters[pi];
    const double initial = value_in_unit(p, o.base.material);
    for (int level : kLevels) {
      SensitivityPoint pt;
      pt.parameter = pi;
      pt.level = level;
      pt.value = level == 0 ? initial : level_value(p, initial, level, o.step_fraction);
      const std::size_t index = r.points.size();
      if (level == 0) {
        first_run.push_back(0);
        if (pi == 0) std::fill(r.run_point.begin(), r.run_point.end(), index);
      } else if (const std::string why = check_value(o.base.material, p, pt.value); !why.empty()) {
        pt.skipped = true;
        pt.note = "skipped: " + why;
        first_run.push_back(0);
      } else {
        first_run.push_back(r.tasks.size());
        auto t = o.base.tasks(with_parameter(o.base.material, p, pt.value));
        r.tasks.insert(r.tasks.end(), t.begin(), t.end());
        r.run_point.insert(r.run_point.end(), k, index);
        labels.insert(labels.end(), k,
                      std::string(p.name) + " " + (level < 0 ? "-" : "+") + (std::abs(level) == 2 ? "2C" : "C") +
                          " = " + short_number(pt.value));
      }
      r.points.push_back(std::move(pt));
    }
  }
  r.runs = run_points(r.tasks, labels, executor, progress);

  auto runs_from = [&](std::size_t first) {
    return std::vector<UcsOutcome>(r.runs.begin() + static_cast<std::ptrdiff_t>(first),
                                   r.runs.begin() + static_cast<std::ptrdiff_t>(first + k));
  };
  r.initial = summarize(runs_from(0), o.base.first_seed);
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    SensitivityPoint& pt = r.points[i];
    if (pt.skipped) {
      pt.peak_change = pt.strain_change = pt.modulus_change = std::nan("");
      pt.stats.mean_peak_pa = pt.stats.sdev_peak_pa = pt.stats.mean_strain_at_peak = pt.stats.sdev_strain_at_peak =
          pt.stats.mean_young_modulus_pa = pt.stats.sdev_young_modulus_pa = pt.stats.mean_poisson_ratio =
              pt.stats.tension_fraction = std::nan("");
      continue;
    }
    pt.stats = pt.level == 0 ? r.initial : summarize(runs_from(first_run[i]), o.base.first_seed);
    if (!pt.stats.messages.empty()) pt.note = pt.stats.messages;
    pt.peak_change = change(pt.stats.mean_peak_pa, r.initial.mean_peak_pa);
    pt.strain_change = change(pt.stats.mean_strain_at_peak, r.initial.mean_strain_at_peak);
    pt.modulus_change = change(pt.stats.mean_young_modulus_pa, r.initial.mean_young_modulus_pa);
  }

  for (std::size_t pi = 0; pi < r.parameters.size(); ++pi) {
    SensitivityEffect e;
    e.parameter = pi;
    e.initial = value_in_unit(*r.parameters[pi], o.base.material);
    double lo = 0.0, hi = 0.0;
    for (std::size_t l = 0; l < kLevels.size(); ++l) {
      e.points[l] = pi * kLevels.size() + l;
      const double c = r.points[e.points[l]].peak_change;
      if (std::isfinite(c)) {
        lo = std::min(lo, c);
        hi = std::max(hi, c);
      }
    }
    e.peak_low = lo;
    e.peak_high = hi;
    e.peak_swing = hi - lo;
    r.ranked.push_back(e);
  }
  std::stable_sort(r.ranked.begin(), r.ranked.end(),
                   [](const SensitivityEffect& a, const SensitivityEffect& b) { return a.peak_swing > b.peak_swing; });
  r.packings_generated = packings_generated(r.runs);
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

CsvText sensitivity_points_table(const SensitivityResult& r) {
  CsvText t;
  t.header = {"parameter", "unit", "level", "value"};
  append_header(t.header, sensitivity_columns());
  t.header.insert(t.header.end(), {"peak_change_percent", "strain_at_peak_change_percent", "modulus_change_percent"});
  append_header(t.header, sensitivity_tail());
  t.header.insert(t.header.end(), {"runs", "note"});
  for (const auto& pt : r.points) {
    const MicroParameter& p = *r.parameters[pt.parameter];
    std::vector<std::string> cells{std::string(p.name), std::string(p.unit), std::to_string(pt.level),
                                   csv_number(pt.value)};
    append_cells(cells, sensitivity_columns(), pt.stats);
    cells.insert(cells.end(), {csv_percent(pt.peak_change), csv_percent(pt.strain_change), csv_percent(pt.modulus_change)});
    append_cells(cells, sensitivity_tail(), pt.stats);
    cells.push_back(std::to_string(pt.skipped ? 0 : pt.stats.runs));
    cells.push_back(pt.note);
    t.rows.push_back(std::move(cells));
  }
  return t;
}

CsvText sensitivity_ranked_table(const SensitivityResult& r) {
  CsvText t;
  t.header = {"rank", "parameter", "unit", "initial"};
  for (const char* metric : {"value", "peak_change", "strain_at_peak_change", "modulus_change"})
    for (int level : kLevels)
      if (level != 0)
        t.header.push_back(std::string(metric) + "_" + level_name(level) + (std::string(metric) == "value" ? "" : "_percent"));
  t.header.push_back("peak_swing_percent");
  for (std::size_t rank = 0; rank < r.ranked.size(); ++rank) {
    const SensitivityEffect& e = r.ranked[rank];
    const MicroParameter& p = *r.parameters[e.parameter];
    std::vector<std::string> row{std::to_string(rank + 1), std::string(p.name), std::string(p.unit),
                                 csv_number(e.initial)};
    for (int metric = 0; metric < 4; ++metric)
      for (std::size_t l = 0; l < kLevels.size(); ++l) {
        if (kLevels[l] == 0) continue;
        const SensitivityPoint& pt = r.points[e.points[l]];
        const double v = metric == 0 ? pt.value
                         : metric == 1 ? 100.0 * pt.peak_change
                         : metric == 2 ? 100.0 * pt.strain_change
                                       : 100.0 * pt.modulus_change;
        row.push_back(csv_number(v));
      }
    row.push_back(csv_percent(e.peak_swing));
    t.rows.push_back(std::move(row));
  }
  return t;
}

void write_sensitivity(const SensitivityResult& r, const StudyFiles& files, const std::string& command_line) {
  StudyOutput out;
  out.table = sensitivity_points_table(r);
  out.extra = sensitivity_ranked_table(r);
  out.write_h5 = [&](hid_t root) {
    write_study_root(root, kSensitivitySchema, command_line, r.base);
    h5::write_attr(root, "step_fraction", r.step_fraction);
    h5::write_attr(root, "wall_seconds", r.wall_seconds);
    h5::write_attr(root, "packings_generated", static_cast<std::int64_t>(r.packings_generated));
    {
      h5::Handle par = h5::create_group(root, "parameters");
      dem::io::write_material_attrs(par.id(), r.base.material);
    }
    using D = std::span<const double>;
    using I = std::span<const std::int64_t>;
    {
      h5::Handle g = h5::create_group(root, "points");
      std::vector<std::string> name, unit, note;
      std::vector<std::int64_t> level, skipped;
      std::vector<double> value, dpeak, dstrain, dmod;
      std::vector<PointStats> stats;
      for (const auto& pt : r.points) {
        name.emplace_back(r.parameters[pt.parameter]->name);
        unit.emplace_back(r.parameters[pt.parameter]->unit);
        note.push_back(pt.note);
        level.push_back(pt.level);
        skipped.push_back(pt.skipped ? 1 : 0);
        value.push_back(pt.value);
        dpeak.push_back(pt.peak_change);
        dstrain.push_back(pt.strain_change);
        dmod.push_back(pt.modulus_change);
        stats.push_back(pt.stats);
      }
      const hid_t id = g.id();
      h5::write_strings(id, "parameter", name);
      h5::write_strings(id, "unit", unit);
      h5::write_strings(id, "note", note);
      h5::write_vector(id, "level", I(level), "");
      h5::write_vector(id, "skipped", I(skipped), "");
      h5::write_vector(id, "value", D(value), "see unit");
      write_stats_columns(id, sensitivity_columns(), stats);
      h5::write_vector(id, "peak_change", D(dpeak), "");
      h5::write_vector(id, "strain_at_peak_change", D(dstrain), "");
      h5::write_vector(id, "modulus_change", D(dmod), "");
      write_stats_columns(id, sensitivity_tail(), stats);
    }
    {
      h5::Handle g = h5::create_group(root, "ranked");
      std::vector<std::string> name;
      std::vector<double> initial, swing, lo, hi;
      for (const auto& e : r.ranked) {
        name.emplace_back(r.parameters[e.parameter]->name);
        initial.push_back(e.initial);
        swing.push_back(e.peak_swing);
        lo.push_back(e.peak_low);
        hi.push_back(e.peak_high);
      }
      h5::write_strings(g.id(), "parameter", name);
      h5::write_vector(g.id(), "initial", D(initial), "see /points/unit");
      h5::write_vector(g.id(), "peak_swing", D(swing), "");
      h5::write_vector(g.id(), "peak_change_min", D(lo), "");
      h5::write_vector(g.id(), "peak_change_max", D(hi), "");
    }
    write_runs_group(root, r.tasks, r.runs, r.run_point);
  };
  out.write_png = [&](const std::filesystem::path& png) {
    dem::plot::Chart c;
    c.title = r.base.mix.name + ": change of the peak stress, one at a time (from −2C to +2C, C = " +
              short_number(100.0 * r.step_fraction) + " %)";
    c.x.label = "change of the mean peak stress [%]";
    c.bar_baseline = 0.0;
    c.bar_low_label = "at the lowest value";  // short: the box fits beside the bars
    c.bar_high_label = "at the highest value";
    for (const auto& e : r.ranked) {
      const MicroParameter& p = *r.parameters[e.parameter];
      // The lowest and highest run levels (skipped levels left out) and their changes.
      const SensitivityPoint* lo = nullptr;
      const SensitivityPoint* hi = nullptr;
      for (std::size_t idx : e.points) {
        if (r.points[idx].skipped) continue;
        if (lo == nullptr) lo = &r.points[idx];
        hi = &r.points[idx];
      }
      if (lo == nullptr) continue;
      const auto change = [](const SensitivityPoint& q) {
        return std::isfinite(q.peak_change) ? 100.0 * q.peak_change : 0.0;
      };
      std::string label = axis_title(p) + ": " + short_number(lo->value) + " to " + short_number(hi->value);
      c.bars.push_back({std::move(label), change(*lo), change(*hi)});
    }
    c.width_px = 1100;
    c.height_px = std::max(450, 160 + 70 * static_cast<int>(c.bars.size()));  // >= 450: text size 2
    dem::plot::write_png(c, png);
  };
  write_study_files(files, out);
}

}  // namespace calib::study
