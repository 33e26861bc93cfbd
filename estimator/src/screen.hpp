// SPDX-License-Identifier: MIT
#pragma once
/// Internal to discover: one selection step as linear algebra on the (constant) Jacobian of the
/// log-residual model, and the Freedman-Lane max-statistic permutation test. See discover.hpp for
/// the method and why.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dem/random.hpp"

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
  /// Exchangeability blocks: a group id per row (empty: every row its own block). With groups, a
  /// candidate constant inside every group is tested by permuting whole blocks among blocks of the
  /// same size (Winkler et al. 2014, whole-block exchangeability), one that varies inside groups by
  /// permuting rows within each block (within-block exchangeability; whole-block permutations leave
  /// its statistic unchanged); each family's min-p p-value is doubled (Bonferroni over the two
  /// families) when both are present. LOO leaves out a whole group.
  std::vector<std::size_t> groups;
};

struct StepScores {
  std::vector<CandidateScore> scores;  ///< in candidate order
  std::size_t permutations = 0;
  bool exact = false;
  std::size_t loo_rows = 0;
  std::optional<double> loo_before;
  /// Per candidate (candidate order): its LOO ln residuals on the step's LOO rows (empty when not
  /// testable), for the ambiguity comparison; and the step model's own.
  std::vector<std::vector<double>> loo_after_rows;
  std::vector<double> loo_before_rows;
  std::vector<std::size_t> loo_row_index;  ///< the step's LOO rows
  /// Per candidate: its Jacobian columns with the model's removed (n x q; empty when not testable).
  std::vector<Eigen::MatrixXd> residualised;
  std::vector<Eigen::MatrixXd> bases;
};

[[nodiscard]] StepScores score_step(const StepInput& input);

/// Each candidate's Jacobian columns of ln(prediction) (constant in the solver coordinates).
[[nodiscard]] std::vector<CandidateColumns> candidate_columns(const CandidateList& list, const Dataset& data,
                                                              const std::vector<double>& base_params);
/// The ambiguity report of a step (discover.hpp Rival): fills step.compared, rivals, ambiguity.
void find_rivals(SelectionStep& step, const StepScores& st, const std::vector<Candidate>& cands, const Dataset& data,
                 const LinearModel& lm, double alpha);

/// ln(pred/meas) residuals of leave-one-out fits, r_i / (1 - h_ii); empty where h_ii is 1.
[[nodiscard]] std::vector<std::optional<double>> loo_log_residuals(const Eigen::VectorXd& residual,
                                                                   const Eigen::VectorXd& leverage);
/// Leave-one-group-out ln residuals of a linear model with orthonormal basis q: for the rows G of a
/// group, (I - Q_G Q_G^T)^-1 r_G (exact for a linear model); empty for a group the others cannot
/// predict (I - H_GG singular). Without groups (empty), the row form above.
[[nodiscard]] std::vector<std::optional<double>> loo_group_residuals(const Eigen::VectorXd& residual,
                                                                     const Eigen::MatrixXd& q,
                                                                     const std::vector<std::size_t>& groups);

/// Orderings of the rows for the permutation test, in whole blocks: a block's residuals move
/// together, to a block of the same size, keeping their order inside it. Without groups every row is
/// a block, and the sequence is the row permutation test's (exact: lexicographic from the identity;
/// Monte Carlo: successive Fisher-Yates shuffles of one seeded stream).
class BlockPermuter {
 public:
  /// within: rows are shuffled inside each block instead (blocks stay in place).
  BlockPermuter(const std::vector<std::size_t>& groups, std::size_t n, std::uint64_t exact_limit, std::size_t draws,
                std::uint64_t seed, bool within = false);
  [[nodiscard]] bool exact() const { return exact_; }
  [[nodiscard]] std::size_t count() const { return count_; }
  /// The next ordering: order[i] = the row whose residual goes to row i (the identity first when exact).
  const std::vector<std::size_t>& next();

 private:
  std::vector<std::vector<std::size_t>> blocks_;        // rows of each block, in row order
  std::vector<std::vector<std::size_t>> classes_;       // block ids of each block size
  std::vector<std::vector<std::size_t>> arrangement_;   // per size class: which block goes where
  std::vector<std::size_t> order_;
  bool exact_ = false, within_ = false;
  std::size_t count_ = 0, visited_ = 0;
  dem::Rng rng_;
  void build_order();
};

}  // namespace estimator::internal
