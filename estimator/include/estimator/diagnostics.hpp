// SPDX-License-Identifier: MIT
#pragma once
/// What a data set can and cannot determine about a model, for any BoundModel: Jacobian rank and
/// singular values, unidentifiable parameter groups, a choice of parameters to hold fixed, Ceres
/// covariance on the identifiable set, leverage, leave-one-out prediction error and sensitivity to
/// the starting point. All Jacobians are with respect to the solver coordinates (ln p for Log
/// parameters, p for Linear ones), so their columns are relative sensitivities.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "estimator/dataset.hpp"
#include "estimator/fit.hpp"
#include "estimator/model.hpp"

namespace estimator {

/// Relative singular-value threshold of the rank decision (columns scaled to unit length first).
inline constexpr double kRankTolerance = 1e-8;
/// A row whose leverage is within this of 1 is determined by its own parameter(s) alone.
inline constexpr double kLeverageOneTolerance = 1e-8;

struct Linearisation {
  Eigen::VectorXd residuals;  ///< one per row, of the given kind (MPa or ln ratio)
  Eigen::MatrixXd jacobian;   ///< rows x parameters, d residual / d theta (autodiff)
};

/// Residuals and Jacobian at `params` (natural units) over `rows` (empty: all rows).
[[nodiscard]] Linearisation linearise(const BoundModel& model, const Dataset& data, std::span<const double> params,
                                      ResidualKind kind, std::span<const std::size_t> rows = {});

/// The columns of `jacobian` where `keep` is true.
[[nodiscard]] Eigen::MatrixXd select_columns(const Eigen::MatrixXd& jacobian, const std::vector<bool>& keep);

struct Identifiability {
  std::vector<double> singular_values;  ///< of the column-normalised Jacobian, descending
  std::size_t rank = 0;
  std::size_t parameters = 0;           ///< number of columns
  double condition_number = 0.0;        ///< s_max / s_min over the nonzero singular values kept in the rank
  /// Column indices that move together without changing any residual (the null space, grouped:
  /// indices sharing a null vector are in one group; a column with no data forms its own group).
  std::vector<std::vector<std::size_t>> unidentifiable;
  /// Null-space basis (columns x nullity), in normalised-column coordinates.
  Eigen::MatrixXd null_space;
};

/// Rank analysis of a Jacobian (columns are scaled to unit length; zero columns stay zero).
[[nodiscard]] Identifiability analyse_identifiability(const Eigen::MatrixXd& jacobian);

/// Parameters to hold fixed so that the rest is identifiable: walks `preference` and fixes each
/// parameter whose column can be dropped without lowering the rank, until full column rank.
/// `already_fixed` (may be empty) is kept fixed.
[[nodiscard]] std::vector<bool> choose_fixed(const Eigen::MatrixXd& jacobian, std::span<const std::size_t> preference,
                                             std::vector<bool> already_fixed = {});

struct Uncertainty {
  bool ok = false;
  std::string message;            ///< why not, when !ok
  std::size_t dof = 0;            ///< fitted rows - free parameters
  double residual_variance = 0.0; ///< sse / dof (absolute kind: MPa^2)
  /// Per parameter (all of them; NaN for fixed ones or when !ok): standard error of theta (for a Log
  /// parameter, the relative standard error of p) and of p by the delta method.
  std::vector<double> theta_std_error;
  std::vector<double> std_error;
  /// Covariance of theta over the free parameters (free x free, in parameter order), scaled by
  /// residual_variance.
  Eigen::MatrixXd covariance;
  std::vector<std::size_t> free;  ///< parameter index of each covariance row
};

/// Ceres covariance (dense SVD) at a fit's optimum on its free parameters, scaled by the residual
/// variance. Not ok when the free set is rank deficient or no degrees of freedom are left.
[[nodiscard]] Uncertainty uncertainty(const BoundModel& model, const Dataset& data, const FitResult& result);

/// Diagonal of the hat matrix J (J^T J)^+ J^T of the free columns at a fit's optimum, one per fitted
/// row (in result.rows order). 1 means the row alone determines some parameter combination.
[[nodiscard]] std::vector<double> leverage(const BoundModel& model, const Dataset& data, const FitResult& result);

struct LooRow {
  std::size_t row = 0;
  std::optional<double> predicted_pa;  ///< empty when undefined
  std::optional<double> rel_error;
  double leverage = 0.0;
  std::vector<std::string> undetermined;  ///< parameters the other rows leave undetermined (when undefined)
  std::string note;                       ///< why undefined, or a solver problem
};

struct LooResult {
  std::vector<LooRow> rows;                      ///< one per fitted row of the full fit
  std::optional<double> mean_abs_rel_error;      ///< over the rows where it is defined
  std::optional<double> max_abs_rel_error;
  std::size_t undefined = 0;
  bool closed_form = false;  ///< true: the one-step (leverage) form below, not n Ceres refits
};

/// Up to this many fitted rows leave_one_out() refits with Ceres; above it, n refits of n rows each
/// (O(n^2): 71 s at 2,000 rows) give way to the one-step form e_i / (1 - h_ii) (Cook & Weisberg 1982),
/// whose error against the refit shrinks as 1/n.
inline constexpr std::size_t kLooRefitMaxRows = 200;

/// Leave-one-out: refits without each row (same fixed set, started at the full optimum) and predicts
/// it; above kLooRefitMaxRows rows the linearised one-step form instead. Undefined for a row of
/// leverage 1: without it, some free parameter has no data.
[[nodiscard]] LooResult leave_one_out(const BoundModel& model, const Dataset& data, const FitResult& full);

struct MultiStartOptions {
  std::size_t starts = 8;     ///< including the base start itself
  std::uint64_t seed = 1;
  double log_spread = 4.0;    ///< Log parameters start in [p0 / spread, p0 * spread] (log-uniform)
  double linear_spread = 1.0; ///< Linear parameters start in [p0 - spread, p0 + spread]
};

struct MultiStartResult {
  std::vector<std::vector<double>> starts;  ///< natural units
  std::vector<FitResult> fits;
  double best_sse = 0.0;
  double worst_sse = 0.0;
  std::size_t reached_best = 0;  ///< fits within 1e-6 (relative) of best_sse
  /// Per parameter, min and max over the fits that reached the best SSE.
  std::vector<double> min_param, max_param;
};

/// Fits from several starting points (the first is base.start or the model's initial values; fixed
/// parameters keep their value). Deterministic for a given seed.
[[nodiscard]] MultiStartResult multi_start(const BoundModel& model, const Dataset& data, const FitOptions& base,
                                           const MultiStartOptions& options);

}  // namespace estimator
