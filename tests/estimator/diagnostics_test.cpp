// SPDX-License-Identifier: MIT
// What the data can and cannot determine: rank deficiency on Table 2 and its structural nature,
// covariance on the identifiable set, leverage and leave-one-out, start-point sensitivity.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Dense>

#include "dem/units.hpp"
#include "estimator/dataset.hpp"
#include "estimator/diagnostics.hpp"
#include "estimator/fit.hpp"
#include "estimator/model.hpp"
#include "estimator/report.hpp"

namespace {

using dem::units::kMPa;
namespace est = estimator;

est::Dataset table2() { return est::load_dataset(std::string(DEMCAL_SOURCE_DIR) + "/datasets/no_fines_concrete.csv"); }

std::vector<double> vec(const est::BaseParams& p) {
  const auto a = p.to_array();
  return {a.begin(), a.end()};
}

const std::vector<std::size_t> kPreference = {est::kFRatio, est::kCLightweight, est::kCNofines, est::kFCrushed,
                                              est::kCDensity};

// A rich synthetic data set: every aggregate with every grading at several densities and strengths,
// with 3 % multiplicative noise, generated from known parameters. It is built to identify as much as
// the model allows.
est::Dataset rich_data(const est::BaseParams& truth) {
  std::vector<est::Observation> rows;
  std::uint64_t state = 7;
  auto noise = [&state] {  // deterministic, in [-1, 1]
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return 2.0 * (static_cast<double>(state >> 11) * 0x1.0p-53) - 1.0;
  };
  int k = 0;
  for (const auto agg : {dem::Aggregate::Gravel, dem::Aggregate::Crushed, dem::Aggregate::Lightweight})
    for (const auto grad : {dem::Grading::A, dem::Grading::C, dem::Grading::N})
      for (const double rho : {1300.0, 1800.0, 2300.0}) {
        est::Observation o;
        o.name = "mix" + std::to_string(k++);
        o.input = {agg, grad, rho, (10.0 + 0.015 * rho) * kMPa};
        o.pb_strength_pa = est::predict_pb_pa(truth, o.input) * (1.0 + 0.03 * noise());
        rows.push_back(o);
      }
  return est::make_dataset(rows, "rich");
}

TEST(EstimatorDiagnostics, Table2JacobianHasRankFourWithRatioAndDensityInseparable) {
  const auto data = table2();
  const auto model = est::bind_base_model(data);
  for (const auto& p : {vec(est::kPaperInitial), vec(est::kPaperTable3)}) {
    const auto lin = est::linearise(model, data, p, est::ResidualKind::Absolute);
    const auto id = est::analyse_identifiability(lin.jacobian);
    EXPECT_EQ(id.parameters, 5u);
    EXPECT_EQ(id.rank, 4u);
    ASSERT_EQ(id.unidentifiable.size(), 1u);
    EXPECT_EQ(id.unidentifiable[0], (std::vector<std::size_t>{est::kFRatio, est::kCDensity}));
    EXPECT_LT(id.singular_values.back(), 1e-12);
    // The d/d ln f_ratio and d/d ln c_density columns are identical: a product.
    EXPECT_LT((lin.jacobian.col(est::kFRatio) - lin.jacobian.col(est::kCDensity)).norm(), 1e-12 * lin.jacobian.norm());
    const auto fixed = est::choose_fixed(lin.jacobian, kPreference);
    EXPECT_EQ(fixed, (std::vector<bool>{false, false, false, true, false}));
  }
}

// No data set separates f_ratio from c_density (eq. 2 holds them only as a product), so "full rank
// five" is impossible for this model; what a data set can do is identify everything else. The rich
// data set does (and with f_ratio fixed the free Jacobian has full rank 4); Table 2 does too, but
// only through the single Light N mix, which the leverage test below exposes.
TEST(EstimatorDiagnostics, RichDataIdentifiesEverythingButTheStructuralProduct) {
  const est::BaseParams truth{2300.0, 1.2, 1900.0, 1.0, 2100.0};
  const auto data = rich_data(truth);
  const auto model = est::bind_base_model(data);
  const auto lin = est::linearise(model, data, vec(est::kPaperInitial), est::ResidualKind::Absolute);
  const auto id = est::analyse_identifiability(lin.jacobian);
  EXPECT_EQ(id.rank, 4u);
  ASSERT_EQ(id.unidentifiable.size(), 1u);
  EXPECT_EQ(id.unidentifiable[0], (std::vector<std::size_t>{est::kFRatio, est::kCDensity}));
  const auto fixed = est::choose_fixed(lin.jacobian, kPreference);
  const auto free_id = est::analyse_identifiability(est::select_columns(lin.jacobian, {true, true, true, false, true}));
  EXPECT_EQ(free_id.rank, 4u);
  EXPECT_TRUE(free_id.unidentifiable.empty());
  EXPECT_LT(free_id.condition_number, 100.0);

  est::FitOptions o;
  o.fixed = fixed;
  const auto f = est::fit(model, data, o);
  const auto loo = est::leave_one_out(model, data, f);
  EXPECT_EQ(loo.undefined, 0u);  // no mix stands alone
  for (const auto& r : loo.rows) EXPECT_LT(r.leverage, 0.9);
  const auto u = est::uncertainty(model, data, f);
  ASSERT_TRUE(u.ok) << u.message;
  const auto t = truth.to_array();
  for (std::size_t j : {est::kCLightweight, est::kFCrushed, est::kCNofines, est::kCDensity}) {
    EXPECT_LT(u.std_error[j] / f.params[j], 0.05) << j;
    EXPECT_LT(std::abs(f.params[j] - t[j]), 4.0 * u.std_error[j]) << j;  // truth within 4 standard errors
  }
}

// A model variant that gives f_ratio a different role would be identifiable; the detector must then
// report full rank. With an extra power-law factor on a column, all six columns are independent once
// f_ratio is fixed, and with nothing fixed exactly one null direction remains.
TEST(EstimatorDiagnostics, ExtraFactorAddsAnIdentifiableColumn) {
  const auto rich = rich_data({2300.0, 1.2, 1900.0, 1.0, 2100.0});
  std::string csv = "name,aggregate,grading,density_kg_m3,fc_mpa,pb_strength_mpa,wc\n";
  for (std::size_t i = 0; i < rich.size(); ++i)
    csv += rich.table.rows[i][0] + "," + rich.table.rows[i][1] + "," + rich.table.rows[i][2] + "," +
           rich.table.rows[i][3] + "," + rich.table.rows[i][4] + "," + rich.table.rows[i][5] + "," +
           std::to_string(0.45 + 0.02 * static_cast<double>(i % 7)) + "\n";
  const auto data = est::parse_dataset(csv, "rich_wc.csv");
  est::ModelSpec spec;
  spec.extra = {est::PowerLawFactor{"wc", 0.5}};
  const auto model = est::bind_model(spec, data);
  auto p = model.initial();
  const auto lin = est::linearise(model, data, p, est::ResidualKind::Absolute);
  EXPECT_EQ(est::analyse_identifiability(lin.jacobian).rank, 5u);
  const auto fixed = est::choose_fixed(lin.jacobian, kPreference);
  EXPECT_EQ(std::count(fixed.begin(), fixed.end(), true), 1);
  EXPECT_TRUE(fixed[est::kFRatio]);
  EXPECT_EQ(est::analyse_identifiability(est::select_columns(lin.jacobian, {true, true, true, false, true, true})).rank,
            5u);
}

TEST(EstimatorDiagnostics, DataWithoutLightweightMixLeaveCLightweightUndetermined) {
  const auto full = table2();
  std::vector<est::Observation> rows;
  for (const auto& o : full.rows)
    if (o.input.aggregate != dem::Aggregate::Lightweight) rows.push_back(o);
  const auto data = est::make_dataset(rows, "no_light");
  const auto model = est::bind_base_model(data);
  const auto lin = est::linearise(model, data, vec(est::kPaperInitial), est::ResidualKind::Absolute);
  const auto id = est::analyse_identifiability(lin.jacobian);
  EXPECT_EQ(id.rank, 3u);
  ASSERT_EQ(id.unidentifiable.size(), 2u);
  EXPECT_EQ(id.unidentifiable[0], (std::vector<std::size_t>{est::kCLightweight}));
  EXPECT_EQ(id.unidentifiable[1], (std::vector<std::size_t>{est::kFRatio, est::kCDensity}));
  EXPECT_EQ(est::choose_fixed(lin.jacobian, kPreference), (std::vector<bool>{true, false, false, true, false}));
}

TEST(EstimatorDiagnostics, LightNHasLeverageOneAndNoLooPrediction) {
  const auto data = table2();
  const auto model = est::bind_base_model(data);
  est::FitOptions o;
  o.fixed = {false, false, false, true, false};
  const auto f = est::fit(model, data, o);
  const auto h = est::leverage(model, data, f);
  ASSERT_EQ(h.size(), 7u);
  double trace = 0.0;
  for (const double v : h) trace += v;
  EXPECT_NEAR(trace, 4.0, 1e-9);  // trace of the hat matrix = free parameters
  EXPECT_NEAR(h[3], 1.0, 1e-9);   // Light N
  for (std::size_t i = 0; i < 7; ++i) {
    if (i != 3) {
      EXPECT_LT(h[i], 0.9);
    }
  }
  const auto e = est::evaluate(model, data, f.params);
  EXPECT_LT(std::abs(e.rows[3].rel_error), 1e-9);  // fitted exactly

  const auto loo = est::leave_one_out(model, data, f);
  EXPECT_EQ(loo.undefined, 1u);
  EXPECT_FALSE(loo.rows[3].predicted_pa.has_value());
  EXPECT_EQ(loo.rows[3].undetermined, (std::vector<std::string>{"c_lightweight"}));
  ASSERT_TRUE(loo.mean_abs_rel_error.has_value());
  EXPECT_GT(*loo.mean_abs_rel_error, e.mean_abs_rel_error);  // out-of-sample is worse than in-sample
  // Each LOO prediction equals a refit without that row, done by hand here for Crushed N.
  est::FitOptions without = o;
  without.rows = {0, 1, 2, 3, 4, 5};
  const auto g = est::fit(model, data, without);
  EXPECT_NEAR(*loo.rows[6].predicted_pa, est::predict_pa(model, g.params, model.rows[6]), 1e-6 * kMPa);
}

TEST(EstimatorDiagnostics, CovarianceMatchesGaussNewtonOnTheIdentifiableSet) {
  const auto data = table2();
  const auto model = est::bind_base_model(data);
  est::FitOptions o;
  o.fixed = {false, false, false, true, false};
  const auto f = est::fit(model, data, o);
  const auto u = est::uncertainty(model, data, f);
  ASSERT_TRUE(u.ok) << u.message;
  EXPECT_EQ(u.dof, 3u);
  EXPECT_EQ(u.free, (std::vector<std::size_t>{0, 1, 2, 4}));
  const auto lin = est::linearise(model, data, f.params, est::ResidualKind::Absolute);
  const Eigen::MatrixXd j = est::select_columns(lin.jacobian, {true, true, true, false, true});
  const Eigen::MatrixXd expected = (j.transpose() * j).inverse() * (f.sse / 3.0);
  EXPECT_LT((u.covariance - expected).norm(), 1e-8 * expected.norm());
  EXPECT_TRUE(std::isnan(u.std_error[est::kFRatio]));
  EXPECT_NEAR(u.std_error[est::kCDensity], f.params[est::kCDensity] * std::sqrt(expected(3, 3)), 1e-9);

  // With everything free Ceres' covariance is not attempted: the Jacobian is rank deficient.
  const auto free_fit = est::fit(model, data, est::FitOptions{});
  const auto bad = est::uncertainty(model, data, free_fit);
  EXPECT_FALSE(bad.ok);
  EXPECT_NE(bad.message.find("not identifiable"), std::string::npos);
}

TEST(EstimatorDiagnostics, StartsAgreeOnTheIdentifiableFitButNotOnTheSplit) {
  const auto data = table2();
  const auto model = est::bind_base_model(data);
  est::MultiStartOptions ms;
  ms.starts = 6;
  const auto free = est::multi_start(model, data, est::FitOptions{}, ms);
  EXPECT_EQ(free.fits.size(), 6u);
  EXPECT_EQ(free.reached_best, 6u);
  EXPECT_GT(free.max_param[est::kFRatio] / free.min_param[est::kFRatio], 1.5);  // the split wanders
  for (const auto& fit : free.fits) {
    const double product = fit.params[est::kFRatio] * fit.params[est::kCDensity];
    EXPECT_NEAR(product / (free.fits[0].params[est::kFRatio] * free.fits[0].params[est::kCDensity]), 1.0, 1e-6);
  }
  est::FitOptions o;
  o.fixed = {false, false, false, true, false};
  const auto fixed = est::multi_start(model, data, o, ms);
  EXPECT_EQ(fixed.reached_best, 6u);
  for (std::size_t j = 0; j < 5; ++j) EXPECT_NEAR(fixed.max_param[j] / fixed.min_param[j], 1.0, 1e-6);
  EXPECT_NEAR(fixed.best_sse, free.best_sse, 1e-9);
  // Deterministic.
  const auto again = est::multi_start(model, data, o, ms);
  EXPECT_EQ(again.starts, fixed.starts);
}

TEST(EstimatorDiagnostics, ReportNamesTheProductAndRunsFast) {
  const auto data = table2();
  const auto r = est::run_estimator(data);
  EXPECT_EQ(r.fixed_names, (std::vector<std::string>{"f_ratio"}));
  EXPECT_EQ(r.at_optimum.rank, 4u);
  EXPECT_EQ(r.free_at_optimum.rank, 4u);
  ASSERT_EQ(r.identifiable.size(), 4u);
  EXPECT_EQ(r.identifiable[3].name, "f_ratio*c_density");
  EXPECT_NEAR(r.identifiable[3].value, r.fit.params[est::kCDensity], 1e-9);
  EXPECT_GT(r.identifiable[3].std_error, 0.0);
  EXPECT_LE(r.own.sse_absolute_mpa2, r.paper.sse_absolute_mpa2);
  EXPECT_NEAR(r.paper_style.sse_absolute_mpa2, r.own.sse_absolute_mpa2, 1e-9);
  EXPECT_NEAR(r.free_product_spread, 1.0, 1e-6);
  EXPECT_LT(r.elapsed_s, 0.5);
}

}  // namespace

namespace {

// Degenerate data sets are reported, not crashed on: one mix determines only f_ratio*c_density.
TEST(EstimatorDiagnostics, SingleMixDataSet) {
  const auto data = est::parse_dataset("name,aggregate,grading,density_kg_m3,fc_mpa,pb_strength_mpa\n"
                                       "m,gravel,A,2300,30,24\n",
                                       "one.csv");
  const auto r = est::run_estimator(data);
  EXPECT_EQ(r.at_optimum.rank, 1u);
  EXPECT_EQ(r.fixed_names, (std::vector<std::string>{"c_lightweight", "f_crushed", "c_nofines", "f_ratio"}));
  EXPECT_LT(r.own.max_abs_rel_error, 1e-9);
  EXPECT_FALSE(r.uncertainty.ok);  // no degrees of freedom
  EXPECT_EQ(r.loo.undefined, 1u);
  EXPECT_FALSE(r.loo.mean_abs_rel_error.has_value());
  const auto none = est::analyse_identifiability(Eigen::MatrixXd(0, 3));
  EXPECT_EQ(none.rank, 0u);
  EXPECT_EQ(none.unidentifiable.size(), 3u);
}

}  // namespace
