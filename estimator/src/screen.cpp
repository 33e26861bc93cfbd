// SPDX-License-Identifier: MIT
#include "screen.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <tuple>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "dem/error.hpp"
#include "dem/random.hpp"
#include "estimator/diagnostics.hpp"
#include "estimator/distributions.hpp"

namespace estimator::internal {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// Two candidates span the same columns when the basis of one is reproduced by the other's to this.
constexpr double kSameSpanTolerance = 1e-7;

// Orthonormal basis of the column space of a full-column-rank matrix.
Eigen::MatrixXd orthonormal_basis(const Eigen::MatrixXd& a) {
  if (a.cols() == 0) return Eigen::MatrixXd(a.rows(), 0);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  return qr.householderQ() * Eigen::MatrixXd::Identity(a.rows(), a.cols());
}

std::string join(const std::vector<std::string>& parts) {
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : ", ") + p;
  return out;
}

// Mean |exp(loo) - 1| over the rows in `rows`.
double mean_abs_rel(const std::vector<std::optional<double>>& loo, const std::vector<std::size_t>& rows) {
  double sum = 0.0;
  for (const std::size_t r : rows) sum += std::abs(std::expm1(*loo[r]));
  return rows.empty() ? kNaN : sum / static_cast<double>(rows.size());
}

std::uint64_t factorial_capped(std::size_t n, std::uint64_t cap) {
  std::uint64_t f = 1;
  for (std::size_t k = 2; k <= n; ++k) {
    if (f > cap / k) return cap + 1;
    f *= k;
  }
  return f;
}

struct Testable {
  std::size_t candidate;
  Eigen::MatrixXd basis;  // orthonormal, orthogonal to the model's columns
  double q, dof;
  double p_f;
};

// The min-p permutation p-values of one family of candidates (Freedman-Lane, see score_step).
std::tuple<std::vector<double>, std::size_t, bool> family_p(const StepInput& in, const LinearModel& m,
                                                            const std::vector<Testable>& testable, bool within,
                                                            std::size_t n_rows, std::size_t p) {
  const auto n = static_cast<Eigen::Index>(n_rows);
  BlockPermuter permuter(in.groups, n_rows, in.exact_permutation_limit, in.permutations, in.seed, within);
  const std::size_t permutations = permuter.count();
  std::vector<std::size_t> count(testable.size(), 0);
  Eigen::VectorXd v(n);
  for (std::size_t b = 0; b < permutations; ++b) {
    const auto& order = permuter.next();
    for (Eigen::Index i = 0; i < n; ++i) v(i) = m.residual(static_cast<Eigen::Index>(order[static_cast<std::size_t>(i)]));
    const Eigen::VectorXd u = v - m.q * (m.q.transpose() * v);
    const double uu = u.squaredNorm();
    double min_p = 1.0;
    if (uu > 0.0) {
      // Per (q, dof) p_f falls as the explained share rises, so only the best of each group matters.
      double best_share_q1 = -1.0;
      for (const auto& t : testable) {
        const double share = (t.basis.transpose() * u).squaredNorm() / uu;
        if (t.q == 1.0) {
          best_share_q1 = std::max(best_share_q1, share);
          continue;
        }
        const double f = share < 1.0 ? (share / t.q) / ((1.0 - share) / t.dof) : std::numeric_limits<double>::infinity();
        min_p = std::min(min_p, f_survival(f, t.q, t.dof));
      }
      if (best_share_q1 >= 0.0) {
        const double dof = static_cast<double>(static_cast<std::size_t>(n) - p - 1);
        const double f = best_share_q1 < 1.0 ? best_share_q1 / ((1.0 - best_share_q1) / dof)
                                             : std::numeric_limits<double>::infinity();
        min_p = std::min(min_p, f_survival(f, 1.0, dof));
      }
    }
    for (std::size_t k = 0; k < testable.size(); ++k)
      if (min_p <= testable[k].p_f * (1.0 + 1e-9)) ++count[k];
  }
  std::vector<double> out(testable.size());
  for (std::size_t k = 0; k < testable.size(); ++k) {
    const double bb = static_cast<double>(permutations);
    out[k] = std::min(permuter.exact() ? static_cast<double>(count[k]) / bb : (1.0 + static_cast<double>(count[k])) / (1.0 + bb), 1.0);
  }
  return {out, permutations, permuter.exact()};
}

}  // namespace

LinearModel make_linear_model(const Eigen::MatrixXd& free_jacobian, const Eigen::VectorXd& residuals,
                              std::vector<std::string> parameter_names) {
  LinearModel m;
  m.x = free_jacobian;
  m.q = orthonormal_basis(free_jacobian);
  m.residual = residuals - m.q * (m.q.transpose() * residuals);
  m.leverage = m.q.rowwise().squaredNorm();
  m.parameter_names = std::move(parameter_names);
  return m;
}

std::vector<std::optional<double>> loo_group_residuals(const Eigen::VectorXd& residual, const Eigen::MatrixXd& q,
                                                      const std::vector<std::size_t>& groups) {
  const auto n = residual.size();
  if (groups.empty()) return loo_log_residuals(residual, q.rowwise().squaredNorm());
  std::vector<std::optional<double>> out(static_cast<std::size_t>(n));
  const std::size_t g_count = *std::max_element(groups.begin(), groups.end()) + 1;
  for (std::size_t g = 0; g < g_count; ++g) {
    std::vector<Eigen::Index> rows;
    for (Eigen::Index i = 0; i < n; ++i)
      if (groups[static_cast<std::size_t>(i)] == g) rows.push_back(i);
    if (rows.empty()) continue;
    const auto m = static_cast<Eigen::Index>(rows.size());
    Eigen::MatrixXd qg(m, q.cols());
    Eigen::VectorXd rg(m);
    for (Eigen::Index k = 0; k < m; ++k) {
      qg.row(k) = q.row(rows[static_cast<std::size_t>(k)]);
      rg(k) = residual(rows[static_cast<std::size_t>(k)]);
    }
    const Eigen::MatrixXd a = Eigen::MatrixXd::Identity(m, m) - qg * qg.transpose();
    // I - H_GG is symmetric positive semi-definite; singular when the other groups cannot predict G.
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(a);
    if (es.eigenvalues().minCoeff() < kLeverageOneTolerance) continue;
    const Eigen::VectorXd e = a.ldlt().solve(rg);
    for (Eigen::Index k = 0; k < m; ++k) out[static_cast<std::size_t>(rows[static_cast<std::size_t>(k)])] = e(k);
  }
  return out;
}

BlockPermuter::BlockPermuter(const std::vector<std::size_t>& groups, std::size_t n, std::uint64_t exact_limit,
                             std::size_t draws, std::uint64_t seed, bool within)
    : order_(n), within_(within), rng_(seed, within ? "discover/freedman-lane/within" : "discover/freedman-lane") {
  if (groups.empty()) {
    for (std::size_t i = 0; i < n; ++i) blocks_.push_back({i});
  } else {
    const std::size_t g_count = *std::max_element(groups.begin(), groups.end()) + 1;
    blocks_.resize(g_count);
    for (std::size_t i = 0; i < n; ++i) blocks_[groups[i]].push_back(i);
    std::erase_if(blocks_, [](const auto& b) { return b.empty(); });
  }
  if (within_) {  // each block is its own "size class" of rows: permute the rows inside it
    std::uint64_t total = 1;
    for (const auto& b : blocks_) {
      classes_.push_back(b);
      const std::uint64_t f = factorial_capped(b.size(), exact_limit);
      total = (f > exact_limit || total > exact_limit / f) ? exact_limit + 1 : total * f;
    }
    exact_ = total <= exact_limit;
    count_ = exact_ ? static_cast<std::size_t>(total) : draws;
    for (const auto& c : classes_) arrangement_.push_back(c);
    return;
  }
  std::vector<std::size_t> sizes;
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    const std::size_t sz = blocks_[b].size();
    auto it = std::find(sizes.begin(), sizes.end(), sz);
    if (it == sizes.end()) {
      sizes.push_back(sz);
      classes_.emplace_back();
      it = sizes.end() - 1;
    }
    classes_[static_cast<std::size_t>(it - sizes.begin())].push_back(b);
  }
  std::uint64_t total = 1;
  for (const auto& c : classes_) {
    const std::uint64_t f = factorial_capped(c.size(), exact_limit);
    total = (f > exact_limit || total > exact_limit / f) ? exact_limit + 1 : total * f;
  }
  exact_ = total <= exact_limit;
  count_ = exact_ ? static_cast<std::size_t>(total) : draws;
  for (const auto& c : classes_) arrangement_.push_back(c);
}

void BlockPermuter::build_order() {
  if (within_) {
    for (std::size_t k = 0; k < classes_.size(); ++k)
      for (std::size_t j = 0; j < classes_[k].size(); ++j) order_[classes_[k][j]] = arrangement_[k][j];
    return;
  }
  for (std::size_t k = 0; k < classes_.size(); ++k)
    for (std::size_t j = 0; j < classes_[k].size(); ++j) {
      const auto& to = blocks_[classes_[k][j]];
      const auto& from = blocks_[arrangement_[k][j]];
      for (std::size_t t = 0; t < to.size(); ++t) order_[to[t]] = from[t];
    }
}

const std::vector<std::size_t>& BlockPermuter::next() {
  if (exact_) {
    if (visited_ > 0)  // odometer over the size classes, each in lexicographic order
      for (auto& a : arrangement_)
        if (std::next_permutation(a.begin(), a.end())) break;
  } else {
    for (auto& a : arrangement_)
      for (std::size_t i = a.size() - 1; i > 0; --i) {
        const auto j = static_cast<std::size_t>(rng_.next() % (i + 1));  // bias < 2^-58, irrelevant here
        std::swap(a[i], a[j]);
      }
  }
  ++visited_;
  build_order();
  return order_;
}

std::vector<std::optional<double>> loo_log_residuals(const Eigen::VectorXd& residual, const Eigen::VectorXd& leverage) {
  std::vector<std::optional<double>> out(static_cast<std::size_t>(residual.size()));
  for (Eigen::Index i = 0; i < residual.size(); ++i)
    if (leverage(i) < 1.0 - kLeverageOneTolerance) out[static_cast<std::size_t>(i)] = residual(i) / (1.0 - leverage(i));
  return out;
}

StepScores score_step(const StepInput& in) {
  const LinearModel& m = *in.model;
  const auto& cols = *in.columns;
  const auto& cands = *in.candidates;
  const auto n = m.x.rows();
  const auto p = static_cast<std::size_t>(m.x.cols());
  const double sse0 = m.residual.squaredNorm();

  StepScores out;
  const auto loo0 = loo_group_residuals(m.residual, m.q, in.groups);
  std::vector<std::size_t> loo_rows;
  for (std::size_t r = 0; r < loo0.size(); ++r)
    if (loo0[r]) loo_rows.push_back(r);
  out.loo_rows = loo_rows.size();
  if (!loo_rows.empty()) out.loo_before = mean_abs_rel(loo0, loo_rows);
  out.loo_row_index = loo_rows;
  for (const std::size_t r : loo_rows) out.loo_before_rows.push_back(*loo0[r]);
  out.loo_after_rows.resize(cands.size());
  out.residualised.resize(cands.size());
  out.bases.resize(cands.size());

  std::vector<Testable> testable;
  std::vector<Eigen::MatrixXd> bases(cands.size());
  for (std::size_t c = 0; c < cands.size(); ++c) {
    CandidateScore s;
    s.candidate = c;
    s.sse_before = sse0;
    s.sse_after = s.f_statistic = s.p_f = s.p_adjusted = s.loo_gain = kNaN;
    s.loo_before = out.loo_before;
    const Eigen::MatrixXd& z = cols[c].z;
    const auto q = static_cast<std::size_t>(z.cols());
    const Eigen::MatrixXd z_perp = z - m.q * (m.q.transpose() * z);
    const Eigen::MatrixXd z_centred = z.rowwise() - z.colwise().mean();
    const double total = z_centred.squaredNorm();
    s.model_r_squared = total > 0.0 ? std::clamp(1.0 - z_perp.squaredNorm() / total, 0.0, 1.0) : 1.0;

    if (in.column_used[c]) {
      s.status = CandidateStatus::ColumnInModel;
      s.note = "an effect on " + cands[c].column + " is already in the model";
      out.scores.push_back(std::move(s));
      continue;
    }
    // Rank of the joint Jacobian: collinear columns add nothing the model cannot already do.
    Eigen::MatrixXd joint(n, m.x.cols() + z.cols());
    joint << m.x, z;
    const Identifiability id = analyse_identifiability(joint);
    if (id.rank < p + q) {
      std::vector<std::string> partners;
      for (const auto& group : id.unidentifiable)
        for (const std::size_t j : group)
          if (j < p) partners.push_back(m.parameter_names[j]);
      s.status = CandidateStatus::Collinear;
      s.note = "collinear with the model (joint Jacobian rank " + std::to_string(id.rank) + " of " +
               std::to_string(p + q) + ")" + (partners.empty() ? "" : ": the data cannot tell it from " + join(partners));
      out.scores.push_back(std::move(s));
      continue;
    }
    if (static_cast<std::size_t>(n) < p + q + kMinResidualDof) {
      s.status = CandidateStatus::TooFewRows;
      s.note = "needs " + std::to_string(q) + " parameter(s): " + std::to_string(n) + " rows - " + std::to_string(p) +
               " model parameters - " + std::to_string(q) + " leaves fewer than " + std::to_string(kMinResidualDof) +
               " residual degrees of freedom";
      out.scores.push_back(std::move(s));
      continue;
    }
    const Eigen::MatrixXd basis = orthonormal_basis(z_perp);
    const Eigen::VectorXd h1 = m.leverage + basis.rowwise().squaredNorm();
    std::vector<std::string> alone;
    for (Eigen::Index i = 0; i < n; ++i)
      if (h1(i) >= 1.0 - kLeverageOneTolerance && m.leverage(i) < 1.0 - kLeverageOneTolerance)
        alone.push_back(in.row_names[static_cast<std::size_t>(i)]);
    if (!alone.empty()) {
      s.status = CandidateStatus::DeterminedByOneRow;
      s.note = "leverage 1 at " + join(alone) + ": that row alone would fix the effect (fitted exactly, no LOO)";
      out.scores.push_back(std::move(s));
      continue;
    }

    const Eigen::VectorXd projection = basis.transpose() * m.residual;
    const double gain = projection.squaredNorm();
    const double sse1 = std::max(sse0 - gain, 0.0);
    const double dof = static_cast<double>(static_cast<std::size_t>(n) - p - q);
    s.sse_after = sse1;
    s.f_statistic = sse1 > 0.0 ? (gain / static_cast<double>(q)) / (sse1 / dof) : std::numeric_limits<double>::infinity();
    s.p_f = f_survival(s.f_statistic, static_cast<double>(q), dof);
    // Closed-form coefficients: beta = -(Z_perp^T Z_perp)^-1 Z_perp^T r (r is orthogonal to the model).
    const Eigen::VectorXd beta = -(z_perp.transpose() * z_perp).ldlt().solve(z_perp.transpose() * m.residual);
    for (Eigen::Index k = 0; k < beta.size(); ++k)
      s.coefficient.push_back(cands[c].form == EffectForm::Category ? std::exp(beta(k)) : beta(k));
    const Eigen::VectorXd r1 = m.residual - basis * projection;
    std::vector<std::optional<double>> loo1;
    if (in.groups.empty()) {
      loo1 = loo_log_residuals(r1, h1);
    } else {
      Eigen::MatrixXd q1(n, m.q.cols() + basis.cols());
      q1 << m.q, basis;
      loo1 = loo_group_residuals(r1, q1, in.groups);
      std::vector<std::string> lost;
      for (const std::size_t r : loo_rows)
        if (!loo1[r]) lost.push_back(in.row_names[r]);
      if (!lost.empty()) {
        s.status = CandidateStatus::DeterminedByOneRow;
        s.sse_after = s.f_statistic = s.p_f = kNaN;
        s.coefficient.clear();
        s.note = "its group alone would fix the effect at " + join(lost) + " (no leave-one-group-out prediction)";
        out.scores.push_back(std::move(s));
        continue;
      }
    }
    for (const std::size_t r : loo_rows) out.loo_after_rows[c].push_back(*loo1[r]);
    out.residualised[c] = z_perp;
    if (!loo_rows.empty()) {
      s.loo_after = mean_abs_rel(loo1, loo_rows);
      s.loo_gain = *s.loo_before > 0.0 ? 1.0 - *s.loo_after / *s.loo_before : kNaN;
    }
    for (const auto& t : testable) {
      if (static_cast<std::size_t>(t.basis.cols()) != q) continue;
      if ((basis - t.basis * (t.basis.transpose() * basis)).norm() < kSameSpanTolerance * std::sqrt(static_cast<double>(q))) {
        s.same_fit_as = t.candidate;
        s.note = "same fit as " + cands[t.candidate].label();
        break;
      }
    }
    bases[c] = basis;
    out.bases[c] = basis;
    if (!s.same_fit_as) testable.push_back({c, basis, static_cast<double>(q), dof, s.p_f});
    out.scores.push_back(std::move(s));
  }
  if (testable.empty()) return out;

  // Freedman-Lane: permute the current model's residuals, refit model and candidate, take the
  // smallest p_f over all candidates; the adjusted p of candidate c is the share of orderings whose
  // smallest p_f is at most c's.
  // Families: with groups, candidates constant inside every group (whole-block) and the others
  // (within-block), each with its own permutations; without groups, one family of row permutations.
  std::vector<int> family(testable.size(), 0);
  if (!in.groups.empty())
    for (std::size_t k = 0; k < testable.size(); ++k) {
      const Eigen::MatrixXd& z = cols[testable[k].candidate].z;
      bool varies = false;
      for (Eigen::Index i = 0; i < n && !varies; ++i)
        for (Eigen::Index j = 0; j < i && !varies; ++j)
          if (in.groups[static_cast<std::size_t>(i)] == in.groups[static_cast<std::size_t>(j)])
            varies = (z.row(i) - z.row(j)).cwiseAbs().maxCoeff() > 1e-12 * (1.0 + z.row(i).cwiseAbs().maxCoeff());
      family[k] = varies ? 1 : 0;
    }
  const bool both = std::count(family.begin(), family.end(), 1) > 0 && std::count(family.begin(), family.end(), 0) > 0;
  for (int fam = 0; fam < 2; ++fam) {
    std::vector<Testable> members;
    for (std::size_t k = 0; k < testable.size(); ++k)
      if (family[k] == fam) members.push_back(testable[k]);
    if (members.empty()) continue;
    const auto [p_values, perms, exact] = family_p(in, m, members, fam == 1, static_cast<std::size_t>(n), p);
    if (fam == 0 || !out.exact) {
      out.permutations = perms;
      out.exact = exact;
    }
    for (std::size_t k = 0; k < members.size(); ++k)
      out.scores[members[k].candidate].p_adjusted = std::min(1.0, (both ? 2.0 : 1.0) * p_values[k]);
  }
  for (auto& s : out.scores)
    if (s.same_fit_as) s.p_adjusted = out.scores[*s.same_fit_as].p_adjusted;
  return out;
}

}  // namespace estimator::internal
