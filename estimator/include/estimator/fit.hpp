// SPDX-License-Identifier: MIT
#pragma once
/// Least-squares fit of any BoundModel with Ceres (Levenberg-Marquardt trust region, dense QR), and
/// evaluation of a parameter vector on a data set.
///
/// Positivity: every Scale::Log parameter is optimised as theta = ln(p), so p = exp(theta) > 0 at
/// every iterate without bounds (Ceres' LM handles bounds by projection, which stalls on a bound and
/// breaks the covariance). Scale::Linear parameters (exponents of extra factors) are optimised as is.
/// Each parameter is its own size-1 Ceres parameter block, so any subset can be held fixed.
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "estimator/dataset.hpp"
#include "estimator/model.hpp"

namespace estimator {

/// Residual of one row. Absolute: (predicted - measured) in MPa, so the cost is the paper's sum of
/// squared errors in MPa^2. Relative: ln(predicted / measured), dimensionless.
enum class ResidualKind { Absolute, Relative };

[[nodiscard]] std::optional<ResidualKind> parse_residual_kind(std::string_view s);  ///< absolute|relative
[[nodiscard]] std::string_view to_string(ResidualKind kind);

struct FitOptions {
  ResidualKind residual = ResidualKind::Absolute;
  std::vector<double> start;      ///< natural units, one per parameter; empty: ParameterSpec::initial
  std::vector<bool> fixed;        ///< true: held at its start value; empty: all free
  std::vector<std::size_t> rows;  ///< data-set rows in the objective; empty: all rows
  int max_iterations = 200;
};

/// What Ceres reported (its Solver::Summary, without the Ceres types).
struct SolverReport {
  bool usable = false;        ///< Ceres' IsSolutionUsable()
  std::string termination;    ///< CONVERGENCE, NO_CONVERGENCE, FAILURE, ...
  std::string message;
  int iterations = 0;         ///< successful + unsuccessful steps
  double initial_sse = 0.0;   ///< 2 x Ceres' initial cost
  double final_sse = 0.0;
};

struct FitResult {
  std::vector<double> params;  ///< natural units, all parameters (fixed ones at their start)
  std::vector<bool> fixed;     ///< one per parameter
  std::vector<std::size_t> rows;  ///< rows that were fitted
  ResidualKind residual = ResidualKind::Absolute;
  double sse = 0.0;            ///< sum of squared residuals of `residual` kind over `rows`
  SolverReport solver;
};

/// Fits `model` to the targets of `data`. DEM_ASSERT on sizes that do not match the model; an
/// unusable solution is reported in `solver`, not thrown.
[[nodiscard]] FitResult fit(const BoundModel& model, const Dataset& data, const FitOptions& options);

struct RowPrediction {
  std::string name;
  double measured_pa = 0.0;
  double predicted_pa = 0.0;
  double rel_error = 0.0;  ///< (predicted - measured) / measured
};

struct Evaluation {
  std::vector<RowPrediction> rows;
  double sse_absolute_mpa2 = 0.0;  ///< sum of (predicted - measured)^2 in MPa^2 (the paper's SSE)
  double sse_relative = 0.0;       ///< sum of ln(predicted / measured)^2
  double mean_abs_rel_error = 0.0;
  double max_abs_rel_error = 0.0;
  std::size_t max_row = 0;         ///< row with the largest |rel_error|

  [[nodiscard]] double sse(ResidualKind kind) const {
    return kind == ResidualKind::Absolute ? sse_absolute_mpa2 : sse_relative;
  }
};

/// Predictions and errors of parameters (natural units) on every row of `data`.
[[nodiscard]] Evaluation evaluate(const BoundModel& model, const Dataset& data, std::span<const double> params);

}  // namespace estimator
