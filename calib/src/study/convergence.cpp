// SPDX-License-Identifier: MIT
#include "calib/study/convergence.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <span>

#include "calib/study/stats_fields.hpp"
#include "dem/csv.hpp"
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

double nominal_count(const ResolutionLevel& l, const dem::SpecimenGeometry& g) {
  if (l.target_particles) return *l.target_particles;
  return dem::target_particles_150mm_cube(l.resolution) * g.volume_m3() / (0.150 * 0.150 * 0.150);
}

double rel_change(double value, double previous) {
  return std::isfinite(value) && std::isfinite(previous) && previous != 0.0 ? value / previous - 1.0 : std::nan("");
}

double spread(const std::vector<double>& v) {
  if (v.empty()) return std::nan("");
  double lo = v.front(), hi = v.front(), sum = 0.0;
  for (double x : v) {
    if (!std::isfinite(x)) return std::nan("");
    lo = std::min(lo, x);
    hi = std::max(hi, x);
    sum += x;
  }
  return (hi - lo) / (sum / static_cast<double>(v.size()));
}

}  // namespace

ResolutionLevel parse_resolution_level(std::string_view s) {
  ResolutionLevel l;
  l.label = std::string(s);
  if (const auto r = dem::parse_resolution(s)) {
    l.resolution = *r;
    return l;
  }
  const auto n = dem::parse_number(s);
  if (!n || !(*n >= 2.0) || *n != std::floor(*n) || *n > 1e8)
    throw dem::InputError("resolution '" + std::string(s) + "': not coarse|normal|fine or a whole particle count >= 2");
  l.target_particles = *n;
  return l;
}

std::vector<std::string> ConvergenceOptions::validate() const {
  std::vector<std::string> e = base.validate();
  if (levels.size() < 2) e.push_back("resolutions: at least 2 levels are needed, got " + std::to_string(levels.size()));
  if (!(std::isfinite(tolerance) && tolerance > 0.0 && tolerance < 1.0))
    e.push_back("tolerance = " + csv_number(tolerance) + " must be in (0, 1)");
  for (std::size_t i = 1; i < levels.size(); ++i)
    if (!(nominal_count(levels[i], base.genesis.geometry) > nominal_count(levels[i - 1], base.genesis.geometry)))
      e.push_back("resolutions[" + std::to_string(i) + "] = " + levels[i].label +
                  ": levels must increase in particle count (previous: " + levels[i - 1].label + ")");
  return e;
}

std::size_t ConvergenceResult::failed_runs() const { return failed_count(runs); }

bool ConvergenceResult::all_points_usable() const { return all_rows_usable(rows); }

ConvergenceResult run_convergence(const ConvergenceOptions& o, Executor& executor, const RunProgress& progress) {
  throw_if_invalid("convergence", o.validate());
  const auto t0 = std::chrono::steady_clock::now();
  ConvergenceResult r;
  r.base = o.base;
  r.tolerance = o.tolerance;
  std::vector<std::string> labels;
  for (const auto& level : o.levels) {
    dem::GenesisOptions g = o.base.genesis;
    g.resolution = level.resolution;
    g.target_particles = level.target_particles;
    auto t = o.base.tasks(o.base.material, g);
    r.tasks.insert(r.tasks.end(), t.begin(), t.end());
    labels.insert(labels.end(), t.size(), "resolution " + level.label);
  }
  r.runs = run_points(r.tasks, labels, executor, progress);
  const std::size_t k = o.base.seeds;
  std::vector<double> peaks, moduli;
  for (std::size_t i = 0; i < o.levels.size(); ++i) {
    ConvergenceRow row;
    row.level = o.levels[i];
    row.nominal_particles = nominal_count(o.levels[i], o.base.genesis.geometry);
    row.stats = summarize(point_runs(r.runs, i, k), o.base.first_seed);
    row.peak_change = i ? rel_change(row.stats.mean_peak_pa, r.rows.back().stats.mean_peak_pa) : std::nan("");
    row.modulus_change =
        i ? rel_change(row.stats.mean_young_modulus_pa, r.rows.back().stats.mean_young_modulus_pa) : std::nan("");
    peaks.push_back(row.stats.mean_peak_pa);
    moduli.push_back(row.stats.mean_young_modulus_pa);
    r.rows.push_back(std::move(row));
  }
  // Coarsest level c such that every step c -> c+1 -> ... -> finest changes both means by < tol.
  auto within = [&](std::size_t i) {
    return std::fabs(r.rows[i].peak_change) < o.tolerance && std::fabs(r.rows[i].modulus_change) < o.tolerance;
  };
  std::size_t c = r.rows.size() - 1;
  while (c > 0 && within(c)) --c;
  if (c < r.rows.size() - 1) r.converged_level = c;
  r.peak_spread = spread(peaks);
  r.modulus_spread = spread(moduli);
  r.packings_generated = packings_generated(r.runs);
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

CsvText convergence_table(const ConvergenceResult& r) {
  CsvText t;
  t.header = {"level", "nominal_particles"};
  append_header(t.header, convergence_columns());
  t.header.insert(t.header.end(), {"peak_change_percent", "modulus_change_percent"});
  append_header(t.header, convergence_counts());
  for (const auto& row : r.rows) {
    std::vector<std::string> cells{row.level.label, csv_number(row.nominal_particles)};
    append_cells(cells, convergence_columns(), row.stats);
    cells.push_back(csv_number(100.0 * row.peak_change));
    cells.push_back(csv_number(100.0 * row.modulus_change));
    append_cells(cells, convergence_counts(), row.stats);
    t.rows.push_back(std::move(cells));
  }
  return t;
}

void write_convergence(const ConvergenceResult& r, const StudyFiles& files, const std::string& command_line) {
  StudyOutput out;
  out.table = convergence_table(r);
  out.write_h5 = [&](hid_t root) {
    write_study_root(root, kConvergenceSchema, command_line, r.base);
    h5::write_attr(root, "tolerance", r.tolerance);
    h5::write_attr(root, "converged_level", r.converged_level ? static_cast<std::int64_t>(*r.converged_level) : -1);
    h5::write_attr(root, "peak_spread", r.peak_spread);
    h5::write_attr(root, "modulus_spread", r.modulus_spread);
    h5::write_attr(root, "wall_seconds", r.wall_seconds);
    h5::write_attr(root, "packings_generated", static_cast<std::int64_t>(r.packings_generated));
    {
      h5::Handle par = h5::create_group(root, "parameters");
      dem::io::write_material_attrs(par.id(), r.base.material);
    }
    h5::Handle tg = h5::create_group(root, "table");
    const hid_t t = tg.id();
    std::vector<std::string> label;
    std::vector<double> nominal, dpeak, dmod;
    std::vector<PointStats> stats;
    for (const auto& row : r.rows) {
      label.push_back(row.level.label);
      nominal.push_back(row.nominal_particles);
      dpeak.push_back(row.peak_change);
      dmod.push_back(row.modulus_change);
      stats.push_back(row.stats);
    }
    using D = std::span<const double>;
    h5::write_strings(t, "level", label);
    h5::write_vector(t, "nominal_particles", D(nominal), "");
    write_stats_columns(t, convergence_columns(), stats);
    h5::write_vector(t, "peak_change", D(dpeak), "");
    h5::write_vector(t, "modulus_change", D(dmod), "");
    write_stats_columns(t, convergence_counts(), stats);  // ok_runs (`runs` is kNoH5)
    std::vector<std::size_t> point;
    for (std::size_t i = 0; i < r.runs.size(); ++i) point.push_back(i / r.base.seeds);
    write_runs_group(root, r.tasks, r.runs, point);
  };
  out.write_png = [&](const std::filesystem::path& png) {
    dem::plot::Chart c;
    c.title = r.base.mix.name + ": strength and modulus vs resolution (relative to the finest level, +- 1 sdev)";
    c.x.label = "particles";
    c.x.log_scale = true;
    c.y.label = "mean / mean at the finest level";
    const PointStats& fine = r.rows.back().stats;
    dem::plot::Series peak{"peak stress", {}, {}, {}, dem::plot::Series::Style::LineMarkers, {}, false};
    dem::plot::Series modulus{"Young's modulus", {}, {}, {}, dem::plot::Series::Style::LineMarkers, {}, false};
    for (const auto& row : r.rows) {
      const double n = std::isfinite(row.stats.mean_particles) ? row.stats.mean_particles : row.nominal_particles;
      peak.x.push_back(n);
      peak.y.push_back(row.stats.mean_peak_pa / fine.mean_peak_pa);
      peak.y_err.push_back(std::isfinite(row.stats.sdev_peak_pa) ? row.stats.sdev_peak_pa / fine.mean_peak_pa : 0.0);
      modulus.x.push_back(n);
      modulus.y.push_back(row.stats.mean_young_modulus_pa / fine.mean_young_modulus_pa);
      modulus.y_err.push_back(std::isfinite(row.stats.sdev_young_modulus_pa)
                                  ? row.stats.sdev_young_modulus_pa / fine.mean_young_modulus_pa
                                  : 0.0);
    }
    c.series = {std::move(peak), std::move(modulus)};
    c.reference_lines.push_back({1.0 + r.tolerance, "+tol"});
    c.reference_lines.push_back({1.0 - r.tolerance, "-tol"});
    dem::plot::write_png(c, png);
  };
  write_study_files(files, out);
}

}  // namespace calib::study
