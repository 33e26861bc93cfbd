// SPDX-License-Identifier: MIT
#pragma once
/// Charts of lab-test curves (dem::plot): stress-strain of a uniaxial test, stress-displacement of
/// the Brazilian and direct tension tests, load-deflection of bending; one series per run, so the
/// curves of all seeds of a calibration share one chart. Units at the edge: MPa, %, mm, kN.
#include <filesystem>
#include <string>
#include <vector>

#include "calib/calibrate.hpp"
#include "dem/lab/bending.hpp"
#include "dem/lab/brazilian.hpp"
#include "dem/lab/direct_tension.hpp"
#include "dem/lab/uniaxial.hpp"

namespace calib {

/// One run's curve with its legend label ("seed 3"); x and y in the chart's units.
struct LabCurve {
  std::string label;
  std::vector<double> x, y;
};

/// Axial strain [%] vs stress [MPa].
[[nodiscard]] LabCurve uniaxial_curve(const dem::lab::UniaxialResult& r, std::string label);
/// Displacement (platen closure or grip opening) [mm] vs the test's stress measure [MPa].
[[nodiscard]] LabCurve load_curve(const std::vector<dem::lab::LoadPoint>& curve, std::string label);
/// Midspan deflection [mm] vs load [kN].
[[nodiscard]] LabCurve bending_curve(const dem::lab::BendingResult& r, std::string label);

enum class CurveKind { StressStrain, Brazilian, Tension, LoadDeflection };

/// Writes a chart of `curves` (axis labels from `kind`) to `png`, atomically (dem::plot). A
/// reference line at `target` (in the y unit) when it is finite, labelled `target_label`.
void write_curve_plot(const std::filesystem::path& png, const std::string& title, CurveKind kind,
                      const std::vector<LabCurve>& curves, double target = NAN, const std::string& target_label = {});

/// `calibrate --plot-dir DIR`: DIR/convergence.png (mean simulated strength and the spread of the
/// seeds at each evaluation, with the target and its tolerance band; whole-number evaluation
/// ticks) and, when the best evaluation ran in this session, DIR/curves.png (every seed's curve at
/// the best bond strength). Returns the files written.
std::vector<std::filesystem::path> write_calibration_plots(const std::filesystem::path& dir, const CalibrationResult& r);

}  // namespace calib
