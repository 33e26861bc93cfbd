// SPDX-License-Identifier: MIT
// `demcal validate` library: the lab table's checks; a batch with one task per mix, measured
// property's test and seed; and, on the stand-in backend (whose tensile strength does not follow fc,
// unlike Eurocode 2's fctm = 0.30 fck^(2/3)), the residual analysis finds the strength trend the
// model lacks and lowers the error.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "calib/executor.hpp"
#include "calib/validate.hpp"
#include "dem/error.hpp"
#include "dem/mix.hpp"
#include "dem/schema/records.hpp"
#include "estimator/model.hpp"

namespace {

const std::string kLab = std::string(DEMCAL_SOURCE_DIR) + "/datasets/lab_table2_ec2.csv";

std::filesystem::path write(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("demcal_validate_" + name);
  std::ofstream(p) << text;
  return p;
}

calib::ValidateSpec spec_for(const calib::LabTable& lab) {
  calib::ValidateSpec s;
  s.lab = lab;
  const dem::MixTable t = dem::load_mix_table(dem::bundled_mix_table());
  for (const auto& r : lab.rows) {
    s.mixes.push_back(t.find(r.mix));
    s.pb_strength_pa.push_back(*s.mixes.back().pb_strength_pa);
  }
  s.pb_source = "Table 2";
  s.backend = calib::Backend::StandIn;
  s.seeds = 2;
  return s;
}

TEST(ValidateLab, BundledTableReadsInSi) {
  const auto lab = calib::load_lab_table(kLab);
  ASSERT_EQ(lab.rows.size(), 7u);
  EXPECT_EQ(lab.rows[1].mix, "Gravel A");
  EXPECT_DOUBLE_EQ(*lab.rows[1].value[0], 32.0e6);
  // Eurocode 2 Table 3.1: fctm = 0.30 (fc - 8)^(2/3) MPa.
  EXPECT_NEAR(*lab.rows[1].value[1], 0.30 * std::pow(24.0, 2.0 / 3.0) * 1e6, 1e3);
  EXPECT_NEAR(*lab.rows[1].value[4], 22.0 * std::pow(3.2, 0.3) * 1e9, 1e7);
}

TEST(ValidateLab, BadTablesNameLineAndColumn) {
  auto message = [](const std::string& text) {
    try {
      (void)calib::load_lab_table(write("bad.csv", text));
    } catch (const dem::InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(message("mix,colour\nGravel A,red\n").find("no property column"), std::string::npos);
  EXPECT_NE(message("mix,fc_mpa\nGravel A,-3\n").find(":2"), std::string::npos);
  EXPECT_NE(message("mix,fc_mpa\nGravel A,30\nGravel A,31\n").find("already given on line 2"), std::string::npos);
  EXPECT_NE(message("mix,poisson\nGravel A,0.7\n").find("< 0.5"), std::string::npos);
  EXPECT_NE(message("fc_mpa\n30\n").find("'mix'"), std::string::npos);
}

TEST(Validate, BatchHasOneTaskPerMixTestAndSeed) {
  auto lab = calib::load_lab_table(kLab);
  for (auto& r : lab.rows) r.value[2].reset();  // no splitting: no Brazilian
  const auto s = spec_for(lab);
  const auto tasks = s.tasks();
  // uniaxial (fc, E, nu), tension, bending per mix, 2 seeds each.
  ASSERT_EQ(tasks.size(), 7u * 3u * 2u);
  std::size_t bending = 0;
  for (const auto& t : tasks)
    if (t.test == calib::LabTest::Bending) {
      ++bending;
      EXPECT_EQ(t.genesis.geometry.shape, dem::Shape::Prism);
      EXPECT_DOUBLE_EQ(t.genesis.geometry.width_m, 0.400);
    }
  EXPECT_EQ(bending, 14u);
  // The material passes through: only the bond strength (and the cohesion with it) is set per mix.
  EXPECT_DOUBLE_EQ(tasks.front().material.bond.tensile_strength_pa, s.pb_strength_pa.front());
  EXPECT_DOUBLE_EQ(tasks.front().material.bond.stiffness_ratio, s.material.bond.stiffness_ratio);
}

TEST(Validate, PerMixMicroParametersReachTheTasksAndTheAnalysisColumns) {
  auto lab = calib::load_lab_table(kLab);
  for (auto& r : lab.rows)
    for (std::size_t k = 0; k < r.value.size(); ++k)
      if (k != 1) r.value[k].reset();  // direct tension only
  auto s = spec_for(lab);
  s.material.bond_model = dem::bond::BondModelKind::FlatJoint;
  s.bond_model = "flat-joint";
  s.mix_material_keys = {"flat_joint.effective_modulus_gpa", "flat_joint.cohesion_mpa"};
  for (std::size_t i = 0; i < s.mixes.size(); ++i) {  // a flat-joint calibration per mix: E*, sigma_c, c
    dem::MaterialParams m = dem::with_bond_strength(s.material, s.pb_strength_pa[i]);
    ASSERT_EQ(dem::schema::set_material_value(m, "flat_joint.effective_modulus_gpa", 50.0 + i), std::string());
    ASSERT_EQ(dem::schema::set_material_value(m, "flat_joint.cohesion_mpa", 4.5 * s.pb_strength_pa[i] / 1e6),
              std::string());
    s.mix_materials.push_back(m);
  }
  ASSERT_TRUE(s.validate().empty());
  const auto tasks = s.tasks();
  ASSERT_EQ(tasks.size(), 7u * 2u);
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    const std::size_t i = k / 2;
    const auto& fj = tasks[k].material.flat_joint;
    EXPECT_EQ(tasks[k].material.bond_model, dem::bond::BondModelKind::FlatJoint);
    EXPECT_DOUBLE_EQ(fj.effective_modulus_pa, (50.0 + static_cast<double>(i)) * 1e9) << k;
    EXPECT_DOUBLE_EQ(fj.tensile_strength_pa, s.pb_strength_pa[i]) << k;
    EXPECT_NEAR(fj.cohesion_pa / fj.tensile_strength_pa, 4.5, 1e-12) << k;  // the mix's own c / sigma_c
  }
  s.mix_materials.pop_back();
  EXPECT_FALSE(s.validate().empty()) << "one material per lab row, or none";
  s.mix_materials.push_back(s.mix_materials.back());
  calib::LocalExecutor ex(2);
  const auto rep = calib::run_validation(s, ex);
  const std::string csv = calib::analysis_csv(s, rep, calib::LabProperty::Tensile);
  EXPECT_NE(csv.find(",flat_joint_effective_modulus_gpa,flat_joint_cohesion_mpa"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",50,"), std::string::npos) << csv;  // the first mix's E* in GPa
}

TEST(Validate, StandInTensileMissesTheFcTrendAndTheAnalysisFindsIt) {
  auto lab = calib::load_lab_table(kLab);
  for (auto& r : lab.rows)
    for (std::size_t k = 2; k < r.value.size(); ++k) r.value[k].reset();  // fc and tensile only
  calib::LocalExecutor ex(2);
  const auto rep = calib::run_validation(spec_for(lab), ex);
  ASSERT_EQ(rep.comparisons.size(), 14u);
  for (const auto& c : rep.comparisons) {
    EXPECT_EQ(c.runs, 2u);
    // The stand-in's UCS is the mix's fc within its packing spread (4 %).
    if (c.property == calib::LabProperty::Compressive) {
      EXPECT_NEAR(c.ratio(), 1.0, 0.05) << c.mix;
    }
  }
  const calib::PropertyAnalysis* tensile = nullptr;
  for (const auto& a : rep.analyses)
    if (a.property == calib::LabProperty::Tensile) tensile = &a;
  ASSERT_NE(tensile, nullptr);
  ASSERT_TRUE(tensile->search) << tensile->note;
  const auto& s = *tensile->search;
  ASSERT_TRUE(s.added) << s.step.decision;
  const auto& c = s.candidates.candidates[*s.added];
  // DEM/lab falls as the lab strength rises, so the factor the DEM lacks rises with a strength column
  // (lab fc or sigma_pb, which track each other): a positive exponent.
  EXPECT_TRUE(c.column == "lab_fc_mpa" || c.column == "sigma_pb_mpa") << c.label();
  for (const auto& sc : s.step.scores)
    if (sc.candidate == *s.added) {
      EXPECT_GT(sc.coefficient.front(), 0.0);
    }
  EXPECT_LT(*s.with_effect.loo_mean_abs_rel_error, 0.5 * *s.scaled.loo_mean_abs_rel_error);
  EXPECT_LE(s.with_effect.mean_abs_rel_error, s.scaled.mean_abs_rel_error);
  EXPECT_FALSE(calib::validation_text(rep).empty());
  EXPECT_NE(calib::validation_json(rep).find("\"analyses\""), std::string::npos);
}

}  // namespace
