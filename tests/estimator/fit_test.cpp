// SPDX-License-Identifier: MIT
// The Ceres fit: optimality on Table 2, SSE no larger than the published parameters', the relative
// fit against its closed form, autodiff Jacobian against finite differences.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Dense>

#include "dem/units.hpp"
#include "estimator/dataset.hpp"
#include "estimator/diagnostics.hpp"
#include "estimator/fit.hpp"
#include "estimator/model.hpp"

namespace {

using dem::units::kMPa;
namespace est = estimator;

est::Dataset table2() { return est::load_dataset(std::string(DEMCAL_SOURCE_DIR) + "/datasets/no_fines_concrete.csv"); }

std::vector<double> vec(const est::BaseParams& p) {
  const auto a = p.to_array();
  return {a.begin(), a.end()};
}

est::FitOptions fixed_ratio(est::ResidualKind kind) {
  est::FitOptions o;
  o.residual = kind;
  o.fixed = {false, false, false, true, false};
  return o;
}

TEST(EstimatorFit, OwnFitSseIsNoLargerThanPublished) {
  const auto data = table2();
  const auto model = est::bind_base_model(data);
  const auto paper = est::evaluate(model, data, vec(est::kPaperTable3));
  for (const bool fix : {false, true}) {
    est::FitOptions o = fix ? fixed_ratio(est::ResidualKind::Absolute) : est::FitOptions{};
    const auto f = est::fit(model, data, o);
    ASSERT_TRUE(f.solver.usable) << f.solver.message;
    EXPECT_EQ(f.solver.termination, "CONVERGENCE");
    EXPECT_LE(f.sse, paper.sse_absolute_mpa2);
    EXPECT_NEAR(f.sse, 1.11342, 1e-5);  // value of the first run, kept to catch drift
    EXPECT_NEAR(f.sse, f.solver.final_sse, 1e-12);
    for (std::size_t j = 0; j < 5; ++j) EXPECT_GT(f.params[j], 0.0);
    if (fix) {
      EXPECT_EQ(f.params[est::kFRatio], 1.0);
    }
  }
}

TEST(EstimatorFit, AbsoluteOptimumHasZeroGradient) {
  const auto data = table2();
  const auto model = est::bind_base_model(data);
  const auto f = est::fit(model, data, fixed_ratio(est::ResidualKind::Absolute));
  const auto lin = est::linearise(model, data, f.params, est::ResidualKind::Absolute);
  const Eigen::VectorXd gradient = lin.jacobian.transpose() * lin.residuals;
  // Relative to the typical |J^T r| scale of a non-optimal point (~ sse * column norm).
  EXPECT_LT(gradient.cwiseAbs().maxCoeff(), 1e-8 * lin.jacobian.norm());
}

// ln(pb/fc) + ln rho + [L] ln rho - 2 [N] ln rho = [L] ln c_L + [C] ln f_C - 2 [N] ln c_NF + ln c_D
// (f_ratio = 1): with relative residuals the fit is linear least squares in the log-parameters.
TEST(EstimatorFit, RelativeFitMatchesClosedFormLogLinearSolution) {
  const auto data = table2();
  const auto model = est::bind_base_model(data);
  const auto f = est::fit(model, data, fixed_ratio(est::ResidualKind::Relative));
  ASSERT_TRUE(f.solver.usable);
  Eigen::MatrixXd x(7, 4);
  Eigen::VectorXd y(7);
  for (std::size_t i = 0; i < 7; ++i) {
    const auto& in = data.rows[i].input;
    const double light = in.aggregate == dem::Aggregate::Lightweight ? 1.0 : 0.0;
    const double crushed = in.aggregate == dem::Aggregate::Crushed ? 1.0 : 0.0;
    const double nofines = in.grading == dem::Grading::N ? 1.0 : 0.0;
    const double ln_rho = std::log(in.density_kg_m3);
    const auto r = static_cast<Eigen::Index>(i);
    y(r) = std::log(data.rows[i].pb_strength_pa / in.fc_pa) + ln_rho + light * ln_rho - 2.0 * nofines * ln_rho;
    x.row(r) << light, crushed, -2.0 * nofines, 1.0;
  }
  const Eigen::VectorXd theta = x.colPivHouseholderQr().solve(y);
  EXPECT_NEAR(f.params[est::kCLightweight] / std::exp(theta(0)), 1.0, 1e-8);
  EXPECT_NEAR(f.params[est::kFCrushed] / std::exp(theta(1)), 1.0, 1e-8);
  EXPECT_NEAR(f.params[est::kCNofines] / std::exp(theta(2)), 1.0, 1e-8);
  EXPECT_NEAR(f.params[est::kCDensity] / std::exp(theta(3)), 1.0, 1e-8);
  EXPECT_NEAR(f.sse, (x * theta - y).squaredNorm(), 1e-12);
}

TEST(EstimatorFit, RecoversParametersFromExactSyntheticData) {
  const est::BaseParams truth{2300.0, 1.2, 1900.0, 1.0, 2100.0};
  std::vector<est::Observation> rows;
  const std::array<std::tuple<dem::Aggregate, dem::Grading, double, double>, 8> mixes = {{
      {dem::Aggregate::Gravel, dem::Grading::A, 2300.0, 30.0},
      {dem::Aggregate::Gravel, dem::Grading::C, 2200.0, 25.0},
      {dem::Aggregate::Gravel, dem::Grading::N, 2000.0, 18.0},
      {dem::Aggregate::Crushed, dem::Grading::A, 2400.0, 45.0},
      {dem::Aggregate::Crushed, dem::Grading::N, 1900.0, 12.0},
      {dem::Aggregate::Lightweight, dem::Grading::N, 1250.0, 15.0},
      {dem::Aggregate::Lightweight, dem::Grading::A, 1600.0, 22.0},
      {dem::Aggregate::Crushed, dem::Grading::C, 2350.0, 50.0},
  }};
  for (std::size_t i = 0; i < mixes.size(); ++i) {
    const auto& [agg, grad, rho, fc] = mixes[i];
    est::Observation o;
    o.name = "m" + std::to_string(i);
    o.input = {agg, grad, rho, fc * kMPa};
    o.pb_strength_pa = est::predict_pb_pa(truth, o.input);
    rows.push_back(o);
  }
  const auto data = est::make_dataset(rows, "synthetic");
  const auto model = est::bind_base_model(data);
  const auto f = est::fit(model, data, fixed_ratio(est::ResidualKind::Absolute));
  ASSERT_TRUE(f.solver.usable);
  EXPECT_LT(f.sse, 1e-16);
  const auto t = truth.to_array();
  for (std::size_t j = 0; j < 5; ++j) EXPECT_NEAR(f.params[j] / t[j], 1.0, 1e-7) << j;
}

TEST(EstimatorFit, FitsASubsetOfRows) {
  const auto data = table2();
  const auto model = est::bind_base_model(data);
  auto o = fixed_ratio(est::ResidualKind::Absolute);
  o.rows = {0, 1, 2, 3, 4, 5};  // without Crushed N
  const auto f = est::fit(model, data, o);
  ASSERT_TRUE(f.solver.usable);
  EXPECT_EQ(f.rows.size(), 6u);
  const auto all = est::fit(model, data, fixed_ratio(est::ResidualKind::Absolute));
  EXPECT_NE(f.params[est::kFCrushed], all.params[est::kFCrushed]);
}

// Autodiff Jacobian (Ceres Jets through the templated model) against central differences of the
// double-precision model, with respect to ln p, for both residual kinds and with extra factors.
TEST(EstimatorFit, AutodiffJacobianMatchesFiniteDifferences) {
  auto data = est::parse_dataset(
      "name,aggregate,grading,density_kg_m3,fc_mpa,pb_strength_mpa,wc,cement\n"
      "a,gravel,A,2300,30,24,0.5,I\n"
      "b,crushed,N,1900,12,10,0.6,II\n"
      "c,lightweight,N,1200,16,17,0.7,I\n",
      "fd.csv");
  est::ModelSpec spec;
  spec.extra = {est::PowerLawFactor{"wc", 0.6}, est::ExponentialFactor{"wc", 0.6}, est::CategoryFactor{"cement", {}}};
  const auto model = est::bind_model(spec, data);
  std::vector<double> p = vec(est::kPaperTable3);
  p.insert(p.end(), {0.3, -0.7, 1.2});
  for (const auto kind : {est::ResidualKind::Absolute, est::ResidualKind::Relative}) {
    const auto lin = est::linearise(model, data, p, kind);
    for (std::size_t j = 0; j < p.size(); ++j) {
      const bool log = model.parameters[j].scale == est::Scale::Log;
      const double h = 1e-6;
      auto shifted = [&](double s) {
        auto q = p;
        q[j] = log ? p[j] * std::exp(s) : p[j] + s;
        return est::linearise(model, data, q, kind).residuals;
      };
      const Eigen::VectorXd fd = (shifted(h) - shifted(-h)) / (2.0 * h);
      for (Eigen::Index i = 0; i < fd.size(); ++i)
        EXPECT_NEAR(lin.jacobian(i, static_cast<Eigen::Index>(j)), fd(i), 1e-6 * (1.0 + std::abs(fd(i))))
            << "row " << i << " param " << model.parameters[j].name;
    }
  }
}

}  // namespace
