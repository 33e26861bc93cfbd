// SPDX-License-Identifier: MIT
// `discover`: finds hidden power-law, exponential and category effects on the right column with the
// coefficient inside its interval, adds nothing on null data and on Table 2, refuses collinear
// candidates, reports before/after on the same rows, agrees with Ceres refits, rejects bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include "dem/error.hpp"
#include "estimator/dataset.hpp"
#include "estimator/discover.hpp"
#include "estimator/synthetic.hpp"

namespace {

namespace est = estimator;

est::Dataset table2() { return est::load_dataset(std::string(DEMCAL_SOURCE_DIR) + "/datasets/no_fines_concrete.csv"); }

est::Dataset synthetic(std::uint64_t seed, std::size_t rows, double noise, std::optional<est::HiddenEffect> hidden) {
  est::SyntheticOptions o;
  o.seed = seed;
  o.rows = rows;
  o.noise = noise;
  o.hidden = std::move(hidden);
  return est::make_synthetic(o).data;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const dem::InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

void expect_recovered(const est::DiscoverReport& r, const est::HiddenEffect& h) {
  ASSERT_EQ(r.effects.size(), 1u) << (r.steps.empty() ? "" : r.steps.front().decision);
  const auto& e = r.effects.front();
  EXPECT_EQ(e.candidate.column, h.column);
  EXPECT_EQ(e.candidate.form, h.form);
  EXPECT_LE(e.p_value, 0.05);
  EXPECT_LE(e.ci95[0][0], h.coefficient);
  EXPECT_GE(e.ci95[0][1], h.coefficient);
  EXPECT_LT(e.ci95[0][0], e.coefficient[0]);
  EXPECT_GT(e.ci95[0][1], e.coefficient[0]);
  EXPECT_LT(r.after.mean_abs_rel_error, r.before.mean_abs_rel_error);
  EXPECT_LT(*r.after.loo_mean_abs_rel_error, 0.9 * *r.before.loo_mean_abs_rel_error);
  // The second step found nothing more.
  ASSERT_EQ(r.steps.size(), 2u);
  EXPECT_FALSE(r.steps[1].chosen);
}

TEST(Discover, FindsAHiddenPowerLaw) {
  const est::HiddenEffect h{"age_days", est::EffectForm::PowerLaw, 0.08};
  expect_recovered(est::discover(synthetic(11, 24, 0.015, h)), h);
}

TEST(Discover, FindsAHiddenExponential) {
  const est::HiddenEffect h{"cement_kg_m3", est::EffectForm::Exponential, 0.0012};
  expect_recovered(est::discover(synthetic(21, 24, 0.015, h)), h);
}

TEST(Discover, FindsAHiddenCategoryMultiplier) {
  est::Dataset d = synthetic(5, 24, 0.015, std::nullopt);
  const auto cement = d.text_column("cement_type");
  for (std::size_t r = 0; r < d.size(); ++r)
    if (cement[r] == "CEM III") d.rows[r].pb_strength_pa *= 0.85;
  const auto r = est::discover(d);
  ASSERT_EQ(r.effects.size(), 1u) << r.steps.front().decision;
  const auto& e = r.effects.front();
  EXPECT_EQ(e.candidate.column, "cement_type");
  EXPECT_EQ(e.candidate.form, est::EffectForm::Category);
  ASSERT_EQ(e.levels.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    // Multipliers relative to the first level seen (reference_level).
    const double truth = (e.levels[k] == "CEM III" ? 0.85 : 1.0) / (e.reference_level == "CEM III" ? 0.85 : 1.0);
    EXPECT_LE(e.ci95[k][0], truth) << e.levels[k];
    EXPECT_GE(e.ci95[k][1], truth) << e.levels[k];
  }
}

TEST(Discover, AddsNothingOnNullData) {
  for (const std::uint64_t seed : {1, 2, 3, 4, 5, 6}) {
    const auto r = est::discover(synthetic(seed, 20, 0.02, std::nullopt));
    EXPECT_TRUE(r.effects.empty()) << "seed " << seed << ": " << r.steps.front().decision;
    EXPECT_EQ(r.after.sse_log, r.before.sse_log);
    EXPECT_NE(r.steps.front().decision.find("stop:"), std::string::npos);
  }
  // Seed 2's best candidate has p_F 0.028 on its own; the family-wise permutation test does not add it.
  const auto r = est::discover(synthetic(2, 20, 0.02, std::nullopt));
  EXPECT_LT(r.steps.front().scores.front().p_f, 0.05);
  EXPECT_GT(r.steps.front().scores.front().p_adjusted, 0.05);
}

TEST(Discover, Table2AddsNothingAndRefusesCollinearDescriptors) {
  const auto r = est::discover(table2());
  EXPECT_TRUE(r.effects.empty());
  EXPECT_EQ(r.max_effects, 1u);  // 7 rows - 4 parameters - 1 effect = 2 residual dof
  EXPECT_EQ(r.base_fixed, std::vector<std::string>{"f_ratio"});
  EXPECT_EQ(r.derived_columns, (std::vector<std::string>{"fines_pct", "d50_mm", "dmax_mm"}));
  ASSERT_EQ(r.steps.size(), 1u);
  const auto& s = r.steps.front();
  EXPECT_TRUE(s.exact_permutations);
  EXPECT_EQ(s.permutations, 5040u);
  EXPECT_EQ(s.loo_rows, 6u);  // Light N has leverage 1
  std::size_t testable = 0, collinear = 0, distinct = 0;
  for (const auto& sc : s.scores) {
    const auto& c = r.candidates.candidates[sc.candidate];
    if (c.within()) {  // inside one aggregate or grading (3 rows at most): none passes the permutation test
      if (sc.status == est::CandidateStatus::Testable) EXPECT_GT(sc.p_adjusted, 0.05) << c.label();
      continue;
    }
    if (c.column == "dmax_mm") {
      EXPECT_EQ(sc.status, est::CandidateStatus::Collinear);  // Dmax 8 mm only for Light N = the lightweight factor
      ++collinear;
    }
    if (sc.status != est::CandidateStatus::Testable) continue;
    ++testable;
    if (!sc.same_fit_as) ++distinct;
    EXPECT_GT(sc.p_adjusted, 0.05);
    EXPECT_LT(sc.loo_gain, 0.0);
  }
  EXPECT_EQ(collinear, 2u);
  EXPECT_GE(testable, 7u);
  EXPECT_EQ(distinct, 1u);  // every grading column reduces to the one direction "grading A vs C"
  // Before = the relative-residual base fit of the README (mean 1.53 %, max 2.84 %, LOO 4.11 %).
  EXPECT_NEAR(r.before.mean_abs_rel_error, 0.0153, 5e-5);
  EXPECT_NEAR(r.before.max_abs_rel_error, 0.0284, 5e-5);
  EXPECT_NEAR(*r.before.loo_mean_abs_rel_error, 0.0411, 5e-5);
  EXPECT_EQ(r.after.mean_abs_rel_error, r.before.mean_abs_rel_error);
}

TEST(Discover, BeforeAndAfterUseTheSameRows) {
  const est::HiddenEffect h{"age_days", est::EffectForm::PowerLaw, 0.08};
  const auto r = est::discover(synthetic(11, 24, 0.015, h));
  ASSERT_EQ(r.residuals.size(), 24u);
  double before = 0.0, after = 0.0, loo_before = 0.0, loo_after = 0.0;
  std::size_t loo = 0;
  for (const auto& row : r.residuals) {
    before += std::abs(row.rel_before);
    after += std::abs(row.rel_after);
    ASSERT_EQ(row.loo_rel_before.has_value(), row.loo_rel_after.has_value());
    if (!row.loo_rel_before) continue;
    loo_before += std::abs(*row.loo_rel_before);
    loo_after += std::abs(*row.loo_rel_after);
    ++loo;
  }
  EXPECT_EQ(r.before.loo_rows, loo);
  EXPECT_EQ(r.after.loo_rows, loo);
  EXPECT_NEAR(r.before.mean_abs_rel_error, before / 24.0, 1e-14);
  EXPECT_NEAR(r.after.mean_abs_rel_error, after / 24.0, 1e-14);
  EXPECT_NEAR(*r.before.loo_mean_abs_rel_error, loo_before / static_cast<double>(loo), 1e-14);
  EXPECT_NEAR(*r.after.loo_mean_abs_rel_error, loo_after / static_cast<double>(loo), 1e-14);
  EXPECT_EQ(r.before.free_parameters + 1, r.after.free_parameters);
}

TEST(Discover, ClosedFormsAgreeWithCeresRefits) {
  const est::HiddenEffect h{"cement_kg_m3", est::EffectForm::Exponential, 0.0012};
  const auto data = synthetic(21, 24, 0.015, h);
  est::DiscoverOptions closed;
  closed.refit_loo = false;
  const auto a = est::discover(data);  // Ceres LOO refits
  const auto b = est::discover(data, closed);
  ASSERT_EQ(a.effects.size(), 1u);
  // The step's closed-form SSE and coefficient of the chosen candidate vs the Ceres fit with it.
  const auto& step = a.steps.front();
  const auto chosen = std::find_if(step.scores.begin(), step.scores.end(),
                                   [&](const est::CandidateScore& s) { return s.candidate == *step.chosen; });
  EXPECT_NEAR(chosen->sse_after, a.final_fit.sse, 1e-9 * a.final_fit.sse);
  EXPECT_NEAR(chosen->coefficient[0], a.effects.front().coefficient[0], 1e-7 * std::abs(chosen->coefficient[0]));
  EXPECT_NEAR(*chosen->loo_after, *a.after.loo_mean_abs_rel_error, 1e-7);
  EXPECT_NEAR(step.sse_before, a.base_fit.sse, 1e-9 * a.base_fit.sse);
  // LOO residuals: e_i / (1 - h_ii) vs refits without each row.
  for (std::size_t i = 0; i < a.residuals.size(); ++i) {
    EXPECT_NEAR(*a.residuals[i].loo_rel_before, *b.residuals[i].loo_rel_before, 1e-7) << i;
    EXPECT_NEAR(*a.residuals[i].loo_rel_after, *b.residuals[i].loo_rel_after, 1e-7) << i;
  }
}

TEST(Discover, DeterministicAndExactForSmallData) {
  const auto data = synthetic(7, 14, 0.02, est::HiddenEffect{"w_c_ratio", est::EffectForm::PowerLaw, -0.2});
  const auto a = est::discover(data);
  const auto b = est::discover(data);
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (std::size_t k = 0; k < a.steps.front().scores.size(); ++k) {
    const double pa = a.steps.front().scores[k].p_adjusted, pb = b.steps.front().scores[k].p_adjusted;
    EXPECT_TRUE(pa == pb || (std::isnan(pa) && std::isnan(pb)));
  }
  EXPECT_FALSE(a.steps.front().exact_permutations);
  EXPECT_EQ(a.steps.front().permutations, 999u);
  // Monte Carlo p-values have the (1 + count) / (1 + B) floor.
  for (const auto& s : a.steps.front().scores) {
    if (s.status == est::CandidateStatus::Testable) {
      EXPECT_GE(s.p_adjusted, 1.0 / 1000.0);
    }
  }
}

TEST(Discover, BadInputHasClearMessages) {
  const std::string base = "name,aggregate,grading,density_kg_m3,fc_mpa,pb_strength_mpa";
  const std::string rows =
      "a,gravel,A,2343,32.0,24.5\nb,gravel,C,2257,26.7,20.8\nc,gravel,N,2095,22.5,21.2\nd,crushed,C,2364,53.3,42.3\n"
      "e,crushed,A,2430,40.6,32.4\nf,crushed,N,1854,10.7,8.9\ng,lightweight,N,1200,16,17.5\nh,crushed,C,2350,50,40\n";
  auto parse = [](const std::string& text) { return est::parse_dataset(text, "lab.csv"); };

  EXPECT_NE(error_of([&] { (void)est::discover(parse(base + "\n" + rows)); }).find("lab.csv: no candidate columns"),
            std::string::npos);
  std::string with_constant = base + ",age_days\n";
  std::string with_mixed = base + ",w_c_ratio\n";
  std::string with_two = base + ",age_days,w_c_ratio\n";
  std::size_t line = 0;
  for (std::size_t start = 0; start < rows.size();) {
    const std::size_t end = rows.find('\n', start);
    const std::string row = rows.substr(start, end - start);
    with_constant += row + ",28\n";
    with_mixed += row + (line == 3 ? ",high\n" : ",0.5\n");
    with_two += row + ",28," + std::to_string(0.4 + 0.03 * static_cast<double>(line)) + "\n";
    start = end + 1;
    ++line;
  }
  std::string e = error_of([&] { (void)est::discover(parse(with_constant)); });
  EXPECT_NE(e.find("no candidate columns"), std::string::npos) << e;
  EXPECT_NE(e.find("age_days: constant (every row 28)"), std::string::npos) << e;

  est::DiscoverOptions only_age;
  only_age.columns = {"age_days"};
  e = error_of([&] { (void)est::discover(parse(with_two), only_age); });
  EXPECT_NE(e.find("lab.csv:1: field 'age_days': constant (every row 28): it cannot explain residuals"), std::string::npos)
      << e;
  only_age.columns = {"density_kg_m3"};
  e = error_of([&] { (void)est::discover(parse(with_two), only_age); });
  EXPECT_NE(e.find("used by the base model"), std::string::npos) << e;
  only_age.columns = {"slump_mm"};
  e = error_of([&] { (void)est::discover(parse(with_two), only_age); });
  EXPECT_NE(e.find("'slump_mm': no such column; candidate columns are: age_days, w_c_ratio"), std::string::npos) << e;

  e = error_of([&] { (void)est::discover(parse(with_mixed)); });
  EXPECT_NE(e.find("lab.csv:5: field 'w_c_ratio': 'high' is not a number, but line 2 has the number '0.5'"),
            std::string::npos)
      << e;

  // 8 rows, 4 base parameters: one effect leaves 3 dof, two leave 2, three leave 1.
  est::DiscoverOptions three;
  three.max_effects = 3;
  e = error_of([&] { (void)est::discover(parse(with_two), three); });
  EXPECT_NE(e.find("too few rows for --max-effects 3: 8 rows - 4 identifiable base parameters - 3 effect parameter(s) "
                   "leaves 1 residual degrees of freedom; at least 2 are needed for a test (at most 2 here)"),
            std::string::npos)
      << e;
  e = error_of([&] {
    est::DiscoverOptions two;
    two.max_effects = 2;
    (void)est::discover(table2(), two);
  });
  EXPECT_NE(e.find("too few rows for --max-effects 2"), std::string::npos) << e;
  // Six rows with four parameters: nothing can be tested at all.
  const std::string six = base + ",w_c_ratio\n" + "a,gravel,A,2343,32.0,24.5,0.4\nb,gravel,N,2095,22.5,21.2,0.5\n" +
                          "c,crushed,A,2430,40.6,32.4,0.6\nd,crushed,N,1854,10.7,8.9,0.45\n" +
                          "e,lightweight,N,1200,16,17.5,0.55\nf,gravel,C,2257,26.7,20.8,0.65\n";
  e = error_of([&] { (void)est::discover(parse(six)); });
  EXPECT_NE(e.find("too few rows to test an effect: 6 rows - 4 identifiable base parameters - 1 effect parameter(s) "
                   "leaves 1 residual degrees of freedom"),
            std::string::npos)
      << e;

  est::DiscoverOptions bad;
  bad.alpha = 1.5;
  EXPECT_NE(error_of([&] { (void)est::discover(table2(), bad); }).find("--alpha"), std::string::npos);
  bad = {};
  bad.permutations = 5;
  EXPECT_NE(error_of([&] { (void)est::discover(table2(), bad); }).find("--permutations"), std::string::npos);
}

TEST(Discover, OneLevelPerRowAndNonPositiveColumnsAreSkippedWithAReason) {
  const auto data = synthetic(3, 14, 0.02, std::nullopt);
  const auto list = est::list_candidates(data);
  bool distractor_n_power = false, distractor_n_exp = false;
  for (const auto& c : list.candidates) {
    if (c.column == "distractor_n") (c.form == est::EffectForm::PowerLaw ? distractor_n_power : distractor_n_exp) = true;
    EXPECT_NE(c.column, "name");
  }
  EXPECT_FALSE(distractor_n_power);  // takes negative values
  EXPECT_TRUE(distractor_n_exp);
  bool reason = false;
  for (const auto& s : list.skipped) reason = reason || (s.column == "distractor_n (power law)");
  EXPECT_TRUE(reason);

  const std::vector<std::string> exclude = {"water_kg_m3", "cement_type"};
  const auto fewer = est::list_candidates(data, {}, {}, exclude);
  for (const auto& c : fewer.candidates) {
    EXPECT_NE(c.column, "water_kg_m3");
    EXPECT_NE(c.column, "cement_type");
  }
  EXPECT_EQ(fewer.candidates.size() + 3, list.candidates.size());  // two water forms, one category
  const std::vector<std::string> unknown = {"slump_mm"};
  EXPECT_NE(error_of([&] { (void)est::list_candidates(data, {}, {}, unknown); }).find("--exclude names no column"),
            std::string::npos);
}

}  // namespace
