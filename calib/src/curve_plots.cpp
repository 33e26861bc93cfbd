// SPDX-License-Identifier: MIT
#include "calib/curve_plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "dem/plot/chart.hpp"
#include "dem/plot/ticks.hpp"

namespace calib {

void write_curve_plot(const std::filesystem::path& png, const std::string& title, dem::lab::LabTest test,
                      const std::vector<LabCurve>& curves, double target, const std::string& target_label) {
  dem::plot::Chart chart;
  chart.title = title;
  dem::lab::visit(test, [&]<class T>() {
    chart.x.label = std::string(T::axes.x_label) + " [" + std::string(T::axes.x_unit) + "]";
    chart.y.label = std::string(T::axes.y_label) + " [" + std::string(T::axes.y_unit) + "]";
  });
  chart.x.min = 0.0;
  chart.y.min = 0.0;
  // One seed: no legend needed (the title names it); several: one colour each.
  for (const LabCurve& c : curves) {
    dem::plot::Series s;
    s.label = curves.size() > 1 ? c.label : std::string();
    s.x = c.x;
    s.y = c.y;
    chart.series.push_back(std::move(s));
  }
  if (std::isfinite(target)) chart.reference_lines.push_back({target, target_label});
  dem::plot::write_png(chart, png);
}

std::vector<std::filesystem::path> write_calibration_plots(const std::filesystem::path& dir, const CalibrationResult& r) {
  std::vector<std::filesystem::path> written;
  dem::plot::Chart chart;
  chart.title = r.mix + ": calibration of the bond strength (" + std::to_string(r.seeds) +
                (r.seeds == 1 ? " seed" : " seeds") + " per evaluation)";
  chart.x.label = "evaluation";
  chart.x.integer = true;
  chart.y.label = "simulated strength, mean ± 1 sdev of the seeds [MPa]";
  dem::plot::Series mean;
  mean.label = "mean of the seeds";
  mean.style = dem::plot::Series::Style::LineMarkers;
  for (std::size_t i = 0; i < r.history.size(); ++i) {
    const EvaluationRecord& e = r.history[i];
    double sum = 0.0, sum2 = 0.0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < e.peak_pa.size(); ++k) {
      if (!e.run_ok[k] || !std::isfinite(e.peak_pa[k])) continue;
      sum += e.peak_pa[k] / 1e6;
      sum2 += (e.peak_pa[k] / 1e6) * (e.peak_pa[k] / 1e6);
      ++n;
    }
    mean.x.push_back(static_cast<double>(i + 1));
    mean.y.push_back(e.mean_peak_pa / 1e6);
    const double var = n > 1 ? (sum2 - sum * sum / static_cast<double>(n)) / static_cast<double>(n - 1) : 0.0;
    mean.y_err.push_back(std::sqrt(std::max(var, 0.0)));
  }
  chart.series.push_back(std::move(mean));
  const double target = r.target_pa / 1e6;
  chart.reference_lines.push_back({target, "target " + dem::plot::format_tick(target, 0.01) + " MPa"});
  chart.reference_lines.push_back({target * (1.0 + r.tolerance), "+" + dem::plot::format_tick(100.0 * r.tolerance, 0.1) + " %"});
  chart.reference_lines.push_back({target * (1.0 - r.tolerance), "−" + dem::plot::format_tick(100.0 * r.tolerance, 0.1) + " %"});
  written.push_back(dir / "convergence.png");
  dem::plot::write_png(chart, written.back());

  std::vector<LabCurve> curves;
  dem::lab::LabTest test = dem::lab::LabTest::Uniaxial;
  for (std::size_t k = 0; k < r.best_runs.size(); ++k) {
    const UcsOutcome& o = r.best_runs[k];
    if (o.curve_x.empty()) continue;
    test = o.test;
    LabCurve c{"seed " + std::to_string(k + 1), {}, {}};
    dem::lab::visit(o.test, [&]<class T>() {  // SI to the axes' units
      for (std::size_t i = 0; i < o.curve_x.size(); ++i) {
        c.x.push_back(dem::schema::to_display(o.curve_x[i], T::axes.x_scale));
        c.y.push_back(dem::schema::to_display(o.curve_y[i], T::axes.y_scale));
      }
    });
    curves.push_back(std::move(c));
  }
  if (!curves.empty()) {
    written.push_back(dir / "curves.png");
    char sigma[32];
    std::snprintf(sigma, sizeof sigma, "%.3f", r.pb_strength_pa / 1e6);
    write_curve_plot(written.back(), r.mix + ": every seed at the best bond strength σpb = " + sigma + " MPa", test,
                     curves, target, "target");
  }
  return written;
}

}  // namespace calib
