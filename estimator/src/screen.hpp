// SPDX-License-Identifier: MIT
#pragma once
/// Internal to discover: one selection step as linear algebra on the (constant) Jacobian of the
/// log-residual model, and the Freedman-Lane max-statistic permutation test. See discover.hpp for
/// the method and why.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "estimator/discover.hpp"

namespace estimator::internal {

/// The model a step starts from: its free Jacobian columns, an orthonormal basis of them, its
/// residuals (projected off the basis, which removes the solver's tolerance) and leverages.
struct LinearModel {
  Eigen::MatrixXd x;
  Eigen::MatrixXd q;
  Eigen::VectorXd residual;
  Eigen::VectorXd leverage;
  std::vector<std::string> parameter_names;  ///< of the columns of x
};

[[nodiscard]] LinearModel make_linear_model(const Eigen::MatrixXd& free_jacobian, const Eigen::VectorXd& residuals,
                                            std::vector<std::string> parameter_names);

/// A candidate's Jacobian columns (n x q) and the names of its parameters.
struct CandidateColumns {
  Eigen::MatrixXd z;
  std::vector<std::string> parameter_names;
};

struct StepInput {
  const LinearModel* model = nullptr;
  const std::vector<CandidateColumns>* columns = nullptr;
  const std::vector<Candidate>* candidates = nullptr;
  std::vector<bool> column_used;         ///< per candidate: its column is already in the model
  std::vector<std::string> row_names;
  std::size_t permutations = 999;
  std::size_t exact_permutation_limit = 40320;
  std::uint64_t seed = 1;
};

struct StepScores {
  std::vector<CandidateScore> scores;  ///< in candidate order
  std::size_t permutations = 0;
  bool exact = false;
  std::size_t loo_rows = 0;
  std::optional<double> loo_before;
};

[[nodiscard]] StepScores score_step(const StepInput& input);

/// ln(pred/meas) residuals of leave-one-out fits, r_i / (1 - h_ii); empty where h_ii is 1.
[[nodiscard]] std::vector<std::optional<double>> loo_log_residuals(const Eigen::VectorXd& residual,
                                                                   const Eigen::VectorXd& leverage);

}  // namespace estimator::internal
