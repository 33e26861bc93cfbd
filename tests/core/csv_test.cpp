// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include "dem/csv.hpp"
#include "dem/error.hpp"
#include "dem/mix.hpp"
#include "dem/units.hpp"

namespace {

std::string message_of(auto&& fn) {
  try {
    fn();
  } catch (const dem::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Csv, ParsesQuotedFieldsAndKeepsLineNumbers) {
  const auto t = dem::parse_csv("# comment\nname,x\n\"a, b\",1.5\n\nc,2\n", "mem.csv");
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.text(0, 0), "a, b");
  EXPECT_DOUBLE_EQ(t.number(1, 1), 2.0);
  EXPECT_EQ(t.line_numbers[1], 5u);
}

TEST(Csv, BadNumberNamesFileLineAndColumn) {
  const auto t = dem::parse_csv("name,x\na,abc\n", "mem.csv");
  const std::string m = message_of([&] { (void)t.number(0, 1); });
  EXPECT_NE(m.find("mem.csv:2"), std::string::npos) << m;
  EXPECT_NE(m.find("'x'"), std::string::npos) << m;
}

TEST(Csv, RejectsNanRaggedAndEmpty) {
  const auto t = dem::parse_csv("name,x\na,nan\n", "m.csv");
  EXPECT_THROW((void)t.number(0, 1), dem::InputError);
  EXPECT_THROW((void)dem::parse_csv("name,x\na,1,2\n", "m.csv"), dem::InputError);
  EXPECT_THROW((void)dem::parse_csv("", "m.csv"), dem::InputError);
  EXPECT_THROW((void)dem::parse_csv("name,x\n", "m.csv"), dem::InputError);
}

TEST(MixTable, BundledTableMatchesSeed000Tables1And2) {
  const auto t = dem::load_mix_table(dem::bundled_mix_table());
  ASSERT_EQ(t.mixes.size(), 7u);
  const auto& m = t.find("Crushed C");
  EXPECT_EQ(m.aggregate, dem::Aggregate::Crushed);
  EXPECT_EQ(m.grading, dem::Grading::C);
  EXPECT_DOUBLE_EQ(m.density_kg_m3, 2364.0);
  EXPECT_DOUBLE_EQ(m.fc_pa, 53.3e6);
  EXPECT_DOUBLE_EQ(*m.pb_strength_pa, 42.3e6);
  ASSERT_EQ(m.fractions.size(), 4u);
  EXPECT_DOUBLE_EQ(m.fractions.front().lower_m, 0.0);
  EXPECT_DOUBLE_EQ(m.fractions.back().upper_m, 16 * dem::units::kMillimetre);
  EXPECT_DOUBLE_EQ(m.fractions.back().mass_percent, 15.0);
}

TEST(MixTable, UnknownMixListsKnownNames) {
  const auto t = dem::load_mix_table(dem::bundled_mix_table());
  const std::string m = message_of([&] { (void)t.find("Gravel Z"); });
  EXPECT_NE(m.find("Gravel A"), std::string::npos) << m;
}

}  // namespace
