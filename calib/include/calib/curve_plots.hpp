// SPDX-License-Identifier: MIT
#pragma once
/// Charts of lab-test curves (dem::plot): each test's curve as its traits' axes say (stress-strain of
/// a uniaxial test, stress-displacement of the Brazilian and direct tension tests, load-deflection of
/// bending); one series per run, so the curves of all seeds of a calibration share one chart.
#include <filesystem>
#include <string>
#include <vector>

#include "calib/calibrate.hpp"
#include "dem/lab/lab_tests.hpp"

namespace calib {

/// One run's curve with its legend label ("seed 3"); x and y in the chart's units.
struct LabCurve {
  std::string label;
  std::vector<double> x, y;
};

/// The curve of a run of test T (its traits' axes, dem/lab/test_traits.hpp), in the axes' display units.
template <class T>
[[nodiscard]] LabCurve lab_curve(const typename T::Result& r, std::string label) {
  auto [x, y] = dem::lab::plot_curve<T>(r);
  return {std::move(label), std::move(x), std::move(y)};
}

/// Writes a chart of `curves` (axis labels from the test's traits) to `png`, atomically (dem::plot).
/// A reference line at `target` (in the y unit) when it is finite, labelled `target_label`.
void write_curve_plot(const std::filesystem::path& png, const std::string& title, dem::lab::LabTest test,
                      const std::vector<LabCurve>& curves, double target = NAN, const std::string& target_label = {});

/// `calibrate --plot-dir DIR`: DIR/convergence.png (mean simulated strength and the spread of the
/// seeds at each evaluation, with the target and its tolerance band; whole-number evaluation
/// ticks) and, when the best evaluation ran in this session, DIR/curves.png (every seed's curve at
/// the best bond strength). Returns the files written.
std::vector<std::filesystem::path> write_calibration_plots(const std::filesystem::path& dir, const CalibrationResult& r);

}  // namespace calib
