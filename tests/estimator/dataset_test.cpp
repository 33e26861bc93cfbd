// SPDX-License-Identifier: MIT
// Loading lab data and parameter files: every bad input is an InputError naming file, line, column.
#include <gtest/gtest.h>

#include <string>

#include "dem/error.hpp"
#include "dem/units.hpp"
#include "estimator/dataset.hpp"
#include "estimator/fit.hpp"
#include "estimator/params_io.hpp"

namespace {

namespace est = estimator;
using dem::units::kMPa;

const std::string kHeader = "name,aggregate,grading,density_kg_m3,fc_mpa,pb_strength_mpa\n";

// The InputError message of parsing `text`, or "" when it parses.
std::string error_of(const std::string& text) {
  try {
    (void)est::parse_dataset(text, "lab.csv");
  } catch (const dem::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(EstimatorDataset, LoadsBundledTable2WithExtraColumnsKept) {
  const auto d = est::load_dataset(std::string(DEMCAL_SOURCE_DIR) + "/datasets/no_fines_concrete.csv");
  ASSERT_EQ(d.size(), 7u);
  EXPECT_EQ(d.rows[3].name, "Light N");
  EXPECT_EQ(d.rows[3].input.aggregate, dem::Aggregate::Lightweight);
  EXPECT_EQ(d.rows[3].input.grading, dem::Grading::N);
  EXPECT_DOUBLE_EQ(d.rows[3].input.density_kg_m3, 1200.0);
  EXPECT_DOUBLE_EQ(d.rows[3].input.fc_pa, 16.0 * kMPa);
  EXPECT_DOUBLE_EQ(d.rows[3].pb_strength_pa, 17.5 * kMPa);
  EXPECT_EQ(d.rows[3].line, 5u);
  EXPECT_EQ(d.extra_columns(), (std::vector<std::string>{"frac_8_16", "frac_4_8", "frac_0.5_4", "frac_0_0.5"}));
  EXPECT_DOUBLE_EQ(d.numeric_column("frac_4_8")[3], 100.0);
}

TEST(EstimatorDataset, ColumnsInAnyOrderAndCommentsAllowed) {
  const auto d = est::parse_dataset(
      "# my lab\nfc_mpa,pb_strength_mpa,name,grading,aggregate,density_kg_m3,note\n"
      "30,24,m1,A,gravel,2300,first\n",
      "lab.csv");
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d.rows[0].line, 3u);
  EXPECT_EQ(d.text_column("note")[0], "first");
}

TEST(EstimatorDataset, MissingColumnNamesFileLineAndColumn) {
  const auto msg = error_of("name,aggregate,grading,density_kg_m3,pb_strength_mpa\nm,gravel,A,2300,24\n");
  EXPECT_NE(msg.find("lab.csv:1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("missing required column 'fc_mpa'"), std::string::npos) << msg;
}

TEST(EstimatorDataset, NonNumericValue) {
  const auto msg = error_of(kHeader + "m1,gravel,A,2300,30,24\nm2,gravel,A,heavy,30,24\n");
  EXPECT_NE(msg.find("lab.csv:3: field 'density_kg_m3'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'heavy' is not a number"), std::string::npos) << msg;
}

TEST(EstimatorDataset, NonPositiveValues) {
  for (const std::string row : {"m,gravel,A,0,30,24\n", "m,gravel,A,2300,-3,24\n", "m,gravel,A,2300,30,0\n"}) {
    const auto msg = error_of(kHeader + row);
    EXPECT_NE(msg.find("lab.csv:2: field '"), std::string::npos) << msg;
    EXPECT_NE(msg.find("outside ["), std::string::npos) << msg;  // the physical range (dem/validate.hpp)
  }
  EXPECT_NE(error_of(kHeader + "m,gravel,A,2300,,24\n").find("empty value"), std::string::npos);
}

TEST(EstimatorDataset, UnknownAggregateOrGrading) {
  auto msg = error_of(kHeader + "m,basalt,A,2300,30,24\n");
  EXPECT_NE(msg.find("lab.csv:2: field 'aggregate': unknown aggregate 'basalt'"), std::string::npos) << msg;
  msg = error_of(kHeader + "m,gravel,B,2300,30,24\n");
  EXPECT_NE(msg.find("lab.csv:2: field 'grading': unknown grading 'B' (expected A|C|N"), std::string::npos) << msg;
}

TEST(EstimatorDataset, EmptyFileAndHeaderOnly) {
  EXPECT_NE(error_of("").find("lab.csv: empty file"), std::string::npos);
  EXPECT_NE(error_of("\n# only a comment\n").find("empty file"), std::string::npos);
  EXPECT_NE(error_of(kHeader).find("no data rows"), std::string::npos);
}

TEST(EstimatorDataset, DuplicatedOrEmptyName) {
  auto msg = error_of(kHeader + "m,gravel,A,2300,30,24\nm,gravel,C,2300,30,24\n");
  EXPECT_NE(msg.find("lab.csv:3: field 'name': duplicated mix name \"m\" (first on line 2)"), std::string::npos) << msg;
  msg = error_of(kHeader + ",gravel,A,2300,30,24\n");
  EXPECT_NE(msg.find("empty mix name"), std::string::npos) << msg;
}

TEST(EstimatorDataset, UnreadableFile) {
  EXPECT_THROW((void)est::load_dataset("/nonexistent/lab.csv"), dem::InputError);
}

TEST(EstimatorDataset, ExtraColumnValidationNamesTheCell) {
  const auto d = est::parse_dataset(kHeader.substr(0, kHeader.size() - 1) + ",wc\nm,gravel,A,2300,30,24,x\n", "lab.csv");
  try {
    (void)d.numeric_column("wc");
    FAIL();
  } catch (const dem::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("lab.csv:2: field 'wc'"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)d.numeric_column("absent"), dem::InputError);
}

TEST(EstimatorParamsIo, RoundTrip) {
  est::SavedParams s;
  s.params = {2456.4, 1.0612, 2002.9, 1.0, 1786.2};
  s.residual = est::ResidualKind::Relative;
  s.fixed = {"f_ratio"};
  s.source = "lab.csv";
  s.rows = 7;
  s.density_range_kg_m3 = {{1200.0, 2430.0}};
  s.fc_range_pa = {{10.7 * kMPa, 53.3 * kMPa}};
  s.categories = {"gravel/A"};
  const auto back = est::parse_params(est::to_json_text(s), "p.json");
  EXPECT_EQ(back.params.to_array(), s.params.to_array());
  EXPECT_EQ(back.residual, s.residual);
  EXPECT_EQ(back.fixed, s.fixed);
  EXPECT_EQ(back.rows, 7u);
  ASSERT_TRUE(back.fc_range_pa.has_value());
  EXPECT_NEAR(back.fc_range_pa->second, 53.3 * kMPa, 1e-6);
  EXPECT_EQ(back.categories, s.categories);

  const est::MixInput inside{dem::Aggregate::Gravel, dem::Grading::A, 2300.0, 30.0 * kMPa};
  EXPECT_TRUE(est::extrapolation_warnings(back, inside).empty());
  const est::MixInput outside{dem::Aggregate::Crushed, dem::Grading::N, 2600.0, 80.0 * kMPa};
  EXPECT_EQ(est::extrapolation_warnings(back, outside).size(), 3u);
}

TEST(EstimatorParamsIo, BadFilesAreInputErrors) {
  auto msg_of = [](const std::string& text) {
    try {
      (void)est::parse_params(text, "p.json");
    } catch (const dem::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string good = est::to_json_text(est::paper_saved_params());
  EXPECT_EQ(msg_of(good), "");
  EXPECT_NE(msg_of("{").find("p.json: not valid JSON"), std::string::npos);
  EXPECT_NE(msg_of("[]").find("expected a JSON object"), std::string::npos);
  std::string negative = good;
  negative.replace(negative.find("0.845"), 5, "-0.845");
  EXPECT_NE(msg_of(negative).find("params.f_ratio = -0.845 must be > 0"), std::string::npos) << msg_of(negative);
  std::string missing = good;
  missing.replace(missing.find("\"c_nofines\""), 11, "\"c_nofinez\"");
  EXPECT_NE(msg_of(missing).find("params.c_nofines missing"), std::string::npos) << msg_of(missing);
  std::string version = good;
  version.replace(version.find("\"version\": 1"), 12, "\"version\": 9");
  EXPECT_NE(msg_of(version).find("unsupported 'version'"), std::string::npos);
}

}  // namespace
