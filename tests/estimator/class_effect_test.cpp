// SPDX-License-Identifier: MIT
// Class-restricted effects in discover: a power law planted inside one class is found in that class
// with k inside its interval; the same data without the plant get nothing; the class's own level
// is a parameter exactly when the base model does not already carry it; the factor is 1 outside.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "dem/error.hpp"
#include "estimator/dataset.hpp"
#include "estimator/discover.hpp"
#include "estimator/synthetic.hpp"

namespace {

namespace est = estimator;

est::SyntheticTable table(std::uint64_t seed, std::size_t rows, double noise, std::optional<est::HiddenEffect> h) {
  est::SyntheticOptions o;
  o.seed = seed;
  o.rows = rows;
  o.noise = noise;
  o.hidden = std::move(h);
  return est::make_synthetic(o);
}

TEST(ClassEffect, ParsesTheClassSyntaxAndRefusesUnknownClasses) {
  const auto h = est::parse_hidden_effect("age_days:power:-0.3@aggregate=crushed");
  EXPECT_EQ(h.column, "age_days");
  ASSERT_TRUE(h.within);
  EXPECT_EQ(h.within->column, "aggregate");
  EXPECT_EQ(h.within->level, "crushed");
  EXPECT_NE(est::describe(h).find("in aggregate=crushed"), std::string::npos);
  EXPECT_THROW((void)est::parse_hidden_effect("age_days:power:-0.3@aggregate=basalt"), dem::InputError);
  EXPECT_THROW((void)est::parse_hidden_effect("age_days:power:-0.3@colour=red"), dem::InputError);
  EXPECT_THROW((void)est::parse_hidden_effect("age_days:power:-0.3@aggregate"), dem::InputError);
}

TEST(ClassEffect, PlantedFactorActsInsideTheClassOnly) {
  // Same seed, same draws: outside the class sigma_pb is identical, inside it differs by the factor.
  const est::HiddenEffect h = est::parse_hidden_effect("age_days:power:-0.3@aggregate=crushed");
  const auto with = table(3, 21, 0.02, h), without = table(3, 21, 0.02, std::nullopt);
  const auto age = with.data.numeric_column("age_days");
  const double ref = std::sqrt(7.0 * 90.0);
  for (std::size_t r = 0; r < with.data.size(); ++r) {
    const double ratio = with.data.rows[r].pb_strength_pa / without.data.rows[r].pb_strength_pa;
    if (with.data.rows[r].input.aggregate == dem::Aggregate::Crushed) {
      EXPECT_NEAR(ratio, std::pow(age[r] / ref, -0.3), 1e-9);
    } else {
      EXPECT_NEAR(ratio, 1.0, 1e-12);
    }
  }
}

TEST(ClassEffect, FindsAPowerLawInsideOneAggregate) {
  const est::HiddenEffect h = est::parse_hidden_effect("age_days:power:-0.15@aggregate=crushed");
  const auto t = table(7, 28, 0.015, h);
  const auto r = est::discover(t.data);
  ASSERT_FALSE(r.effects.empty()) << r.steps.front().decision;
  const auto& e = r.effects.front();
  EXPECT_EQ(e.candidate.column, "age_days");
  ASSERT_NE(e.candidate.within(), nullptr) << e.candidate.label();
  EXPECT_EQ(e.candidate.within()->column, "aggregate");
  EXPECT_EQ(e.candidate.within()->level, "crushed");
  EXPECT_EQ(e.coefficient.size(), 1u);
  EXPECT_LE(e.p_value, 0.05);
  EXPECT_LE(e.ci95[0][0], h.coefficient);
  EXPECT_GE(e.ci95[0][1], h.coefficient);
  EXPECT_LT(*r.after.loo_mean_abs_rel_error, 0.8 * *r.before.loo_mean_abs_rel_error);
  // Without class effects the same data get no effect on age_days over all rows that passes both tests
  // with the same size of interval: the unrestricted power law dilutes k over the two other aggregates.
  est::DiscoverOptions off;
  off.class_effects = false;
  const auto r0 = est::discover(t.data, off);
  for (const auto& e0 : r0.effects)
    if (e0.candidate.column == "age_days") {
      EXPECT_GT(std::abs(e0.coefficient[0] - h.coefficient), 0.3 * std::abs(h.coefficient));
    }
}

TEST(ClassEffect, FindsASlopeInsideOneCementType) {
  const est::HiddenEffect h = est::parse_hidden_effect("w_c_ratio:power:-0.6@cement_type=CEM II");
  const auto t = table(12, 30, 0.01, h);
  const auto r = est::discover(t.data);
  ASSERT_FALSE(r.effects.empty()) << r.steps.front().decision;
  const auto& e = r.effects.front();
  EXPECT_EQ(e.candidate.column, "w_c_ratio");
  ASSERT_NE(e.candidate.within(), nullptr) << e.candidate.label();
  EXPECT_EQ(e.candidate.within()->level, "CEM II");
  EXPECT_EQ(e.candidate.parameters, 1u);
  EXPECT_LE(e.ci95[0][0], h.coefficient);
  EXPECT_GE(e.ci95[0][1], h.coefficient);
}

TEST(ClassEffect, AShiftOfAWholeClassIsNotTakenForASlopeInsideIt) {
  // CEM III rows 15 % lower, no slope anywhere: the category factor, not a class-restricted slope.
  est::SyntheticOptions o;
  o.seed = 5;
  o.rows = 24;
  o.noise = 0.015;
  est::Dataset d = est::make_synthetic(o).data;
  const auto cement = d.text_column("cement_type");
  for (std::size_t r = 0; r < d.size(); ++r)
    if (cement[r] == "CEM III") d.rows[r].pb_strength_pa *= 0.85;
  const auto r = est::discover(d);
  ASSERT_FALSE(r.effects.empty()) << r.steps.front().decision;
  EXPECT_EQ(r.effects.front().candidate.column, "cement_type");
  EXPECT_EQ(r.effects.front().candidate.within(), nullptr);
}

TEST(ClassEffect, NullDataGetNothingWithTheLargerCatalogue) {
  std::size_t added = 0, class_candidates = 0;
  for (std::uint64_t seed = 40; seed < 50; ++seed) {
    const auto r = est::discover(table(seed, 24, 0.02, std::nullopt).data);
    added += r.effects.empty() ? 0 : 1;
    for (const auto& c : r.candidates.candidates) class_candidates += c.within() ? 1 : 0;
  }
  EXPECT_GT(class_candidates, 10u * 50u);  // the class catalogue is searched (hundreds per table)
  EXPECT_LE(added, 2u);                    // at alpha 0.05, 10 null tables: P(> 2) < 1.2 %
}

TEST(ClassEffect, ClassesTooSmallAreNotListed) {
  // Table 2: one lightweight row, so no candidate inside aggregate=lightweight.
  const auto d = est::load_dataset(std::string(DEMCAL_SOURCE_DIR) + "/datasets/no_fines_concrete.csv");
  const auto list = est::list_candidates(d, {}, {}, {}, true);
  for (const auto& c : list.candidates)
    if (c.within()) {
      EXPECT_NE(c.within()->level, "lightweight") << c.label();
    }
}

}  // namespace
