// SPDX-License-Identifier: MIT
// Multi-property calibration (calib/properties.hpp). On the stand-in (a known power law, task.hpp):
// the micro-parameters behind targets made by the law itself are recovered, stiffness before
// strength, in a few evaluations; a target out of reach is reported as not converged with the best
// compromise; results do not depend on the number of workers; failed runs are data. On tiny real
// DEM runs: Young's modulus is proportional to E_c = E_bar, so the prior Newton step lands on the
// target at once. Plus the task JSON round trip of the new lab tests and the CLI's output and errors.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "calib/executor.hpp"
#include "calib/properties.hpp"
#include "dem/error.hpp"
#include "dem/mix.hpp"
#include "support/cli_run.hpp"

namespace {

namespace fs = std::filesystem;
using calib::MacroProperty;
using calib::CalibratedParameter;

const dem::Mix& mix(const char* name) {
  static const dem::MixTable table = dem::load_mix_table(dem::bundled_mix_table());
  return table.find(name);
}

calib::PropertySpec standin_spec() {
  calib::PropertySpec s;
  s.mix = mix("Gravel A");
  s.seeds = 3;
  s.backend = calib::Backend::StandIn;
  s.standin = calib::standin_for_mix(s.mix, 24.5e6);
  return s;
}

// The truth the targets are made from.
dem::MaterialParams truth() {
  dem::MaterialParams m;
  m = calib::set_parameter(m, CalibratedParameter::Modulus, 42e9);
  m = calib::set_parameter(m, CalibratedParameter::StiffnessRatio, 2.8);
  m.bond.tensile_strength_pa = 18e6;
  m.bond.cohesion_pa = 30e6;
  return m;
}

// Targets: the mean properties the stand-in gives at the truth (the same K packings).
calib::PropertyTargets targets_of(const calib::PropertySpec& spec, const dem::MaterialParams& m, calib::Executor& ex) {
  const auto runs = ex.run(spec.tasks(m, true));
  calib::PropertyTargets t;
  double e = 0, nu = 0, ucs = 0, ten = 0;
  const std::size_t k = spec.seeds;
  for (std::size_t i = 0; i < k; ++i) {
    e += runs[i].young_modulus_pa / k;
    nu += runs[i].poisson_ratio / k;
    ucs += runs[i].peak_stress_pa / k;
    ten += runs[k + i].peak_stress_pa / k;
  }
  t.young_modulus_pa = e;
  t.poisson_ratio = nu;
  t.ucs_pa = ucs;
  t.tensile_pa = ten;
  return t;
}

calib::PropertyCalibrationOptions recovery_options(calib::Executor& ex) {
  calib::PropertyCalibrationOptions o;
  o.spec = standin_spec();
  o.targets = targets_of(o.spec, truth(), ex);
  return o;
}

TEST(Properties, StagesFollowTheTargetsStiffnessBeforeStrength) {
  calib::PropertyTargets all;
  all.young_modulus_pa = 30e9;
  all.poisson_ratio = 0.2;
  all.ucs_pa = 30e6;
  all.tensile_pa = 3e6;
  const auto s = calib::plan_stages(all);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].name, "stiffness");
  EXPECT_EQ(s[0].parameters, (std::vector{CalibratedParameter::Modulus, CalibratedParameter::StiffnessRatio}));
  EXPECT_EQ(s[1].parameters, (std::vector{CalibratedParameter::TensileStrength, CalibratedParameter::Cohesion}));
  EXPECT_EQ(s[1].properties, (std::vector{MacroProperty::CompressiveStrength, MacroProperty::TensileStrength}));
  calib::PropertyTargets ucs_only;
  ucs_only.ucs_pa = 30e6;
  const auto u = calib::plan_stages(ucs_only);
  ASSERT_EQ(u.size(), 1u);
  EXPECT_EQ(u[0].parameters, std::vector{CalibratedParameter::StrengthScale});
  calib::PropertyTargets nu_only;
  nu_only.poisson_ratio = 0.2;
  EXPECT_EQ(calib::plan_stages(nu_only).at(0).parameters, std::vector{CalibratedParameter::StiffnessRatio});
}

TEST(Properties, SettingAParameterMovesContactsAndBondsTogether) {
  const auto m = calib::set_parameter(dem::MaterialParams{}, CalibratedParameter::Modulus, 45e9);
  EXPECT_EQ(m.contact.effective_modulus_pa, 45e9);
  EXPECT_EQ(m.bond.effective_modulus_pa, 45e9);
  const auto r = calib::set_parameter(m, CalibratedParameter::StiffnessRatio, 3.0);
  EXPECT_EQ(r.contact.stiffness_ratio, 3.0);
  EXPECT_EQ(r.bond.stiffness_ratio, 3.0);
  const auto s = calib::set_parameter(r, CalibratedParameter::StrengthScale, 40e6);
  EXPECT_DOUBLE_EQ(s.bond.cohesion_pa / s.bond.tensile_strength_pa, r.bond.cohesion_pa / r.bond.tensile_strength_pa);
}

TEST(Properties, RecoversTheMicroParametersBehindStandInTargets) {
  calib::LocalExecutor ex(2);
  const auto o = recovery_options(ex);
  const auto r = calib::calibrate_properties(o, ex);
  ASSERT_TRUE(r.converged);
  ASSERT_EQ(r.stages.size(), 2u);
  for (auto p : {MacroProperty::YoungModulus, MacroProperty::PoissonRatio, MacroProperty::CompressiveStrength,
                 MacroProperty::TensileStrength})
    EXPECT_LE(std::fabs(r.rel_error(p)), o.targets.tolerance(p)) << calib::to_string(p);
  // Property tolerance / elasticity of the law bounds the parameter error (task.hpp: E ~ E_bar,
  // nu ~ kappa^0.6, sigma_t ~ sigma_c^0.92, UCS ~ (c/sigma_c)^0.45 at fixed sigma_c).
  const auto t = truth();
  EXPECT_NEAR(r.material.bond.stiffness_ratio / t.bond.stiffness_ratio, 1.0, 0.10);
  EXPECT_NEAR(r.material.bond.effective_modulus_pa / t.bond.effective_modulus_pa, 1.0, 0.06);
  EXPECT_NEAR(r.material.bond.tensile_strength_pa / t.bond.tensile_strength_pa, 1.0, 0.05);
  EXPECT_NEAR(r.material.bond.cohesion_pa / t.bond.cohesion_pa, 1.0, 0.12);
  EXPECT_EQ(r.material.contact.effective_modulus_pa, r.material.bond.effective_modulus_pa);
  // Few evaluations: a prior Newton step and Broyden updates, COBYLA only as a fallback.
  EXPECT_LE(r.stages[0].evaluations, 5u);
  EXPECT_LE(r.stages[1].evaluations, 6u);
  EXPECT_EQ(r.total_runs, 3 * r.stages[0].evaluations + 6 * r.stages[1].evaluations);
  EXPECT_EQ(r.evaluations.front().step, "start");
  EXPECT_EQ(r.evaluations[1].step, "prior Newton");
}

TEST(Properties, TheStagesRunAgainWhenTheStrengthStageMovesAnEarlierTarget) {
  // A law whose nu follows the bond strength (poisson_strength_exponent < 0: cracking before the peak,
  // as the flat joint): the stiffness stage sets nu at the start strength (sigma_c 30 MPa), the
  // strength stage then lowers sigma_c to about 18 MPa, which moves nu by (18/30)^-0.3 - 1 = +17 %,
  // beyond its 5 % tolerance. One round cannot converge; the second round of both stages does.
  calib::LocalExecutor ex(2);
  auto o = recovery_options(ex);
  o.spec.standin.poisson_strength_exponent = -0.3;
  o.targets = targets_of(o.spec, truth(), ex);
  o.spec.material.bond.tensile_strength_pa = 30e6;
  o.spec.material.bond.cohesion_pa = 30e6;
  const auto r = calib::calibrate_properties(o, ex);
  ASSERT_EQ(r.stages.size(), 4u);
  EXPECT_EQ(r.stages[2].spec.name, "stiffness");
  EXPECT_EQ(r.stages[3].spec.name, "strength");
  // After the first round every stage met its own targets, but nu was out of tolerance.
  EXPECT_TRUE(r.stages[0].converged);
  EXPECT_TRUE(r.stages[1].converged);
  const auto& after_first = r.evaluations[r.stages[1].best_evaluation];
  EXPECT_GT(after_first.poisson_ratio / *o.targets.poisson_ratio - 1.0, o.targets.poisson_tolerance);
  ASSERT_TRUE(r.converged);
  for (auto p : {MacroProperty::YoungModulus, MacroProperty::PoissonRatio, MacroProperty::CompressiveStrength,
                 MacroProperty::TensileStrength})
    EXPECT_LE(std::fabs(r.rel_error(p)), o.targets.tolerance(p)) << calib::to_string(p);
  // Without the coupling the same targets take one round (RecoversTheMicroParameters...: 2 stages).
  o.spec.standin.poisson_strength_exponent = 0.0;
  o.targets = targets_of(o.spec, truth(), ex);
  EXPECT_EQ(calib::calibrate_properties(o, ex).stages.size(), 2u);
}

TEST(Properties, AJointStageMeetsTargetsThatStagesTakenInTurnPushApart) {
  // The coarse Light N flat joint's couplings (docs/validation/flat_joint.md): nu ~ (c / sigma_c)^0.6,
  // UCS ~ (kn/ks)^-0.6. Stages in turn: the strength stage's c moves nu by 0.6 d ln(c), the stiffness
  // stage answers with d ln(kn/ks) = -d ln(c), which moves the UCS by +0.6 d ln(c), and the strength
  // stage answers with about 1.4x the first c step (sigma_t pins sigma_c, so c carries the UCS alone at
  // d ln UCS / d ln c = 0.45): each round pushes further. A joint Newton step over the four parameters
  // sees the couplings and meets all four targets.
  calib::LocalExecutor ex(2);
  auto o = recovery_options(ex);
  o.spec.standin.poisson_cohesion_exponent = 0.6;
  o.spec.standin.ucs_stiffness_exponent = -0.6;
  o.targets = targets_of(o.spec, truth(), ex);
  o.targets.strength_tolerance = 0.05;
  const auto r = calib::calibrate_properties(o, ex);
  ASSERT_EQ(r.stages.size(), 5u);
  EXPECT_EQ(r.stages[4].spec.name, "joint");
  EXPECT_EQ(r.stages[4].spec.parameters.size(), 4u);
  // Every stage of both rounds met its own targets, yet a target was out after the second round.
  for (std::size_t s = 0; s < 4; ++s) EXPECT_TRUE(r.stages[s].converged) << s;
  const auto& after_rounds = r.evaluations[r.stages[3].best_evaluation];
  const double nu_err = std::fabs(after_rounds.poisson_ratio / *o.targets.poisson_ratio - 1.0);
  EXPECT_GT(nu_err, o.targets.poisson_tolerance);
  // The joint stage starts at that evaluation without running it again and converges in a few steps
  // (2 here: the fitted Jacobian is the law's; from the prior Jacobian alone, tried: 5).
  const auto& joint_start = r.evaluations[r.evaluations.size() - r.stages[4].evaluations];
  EXPECT_EQ(joint_start.step, "start (earlier evaluation)");
  EXPECT_EQ(joint_start.runs, 0u);
  EXPECT_EQ(joint_start.poisson_ratio, after_rounds.poisson_ratio);
  ASSERT_TRUE(r.converged) << r.stages[4].status;
  EXPECT_LE(r.stages[4].evaluations, 4u);
  for (auto p : {MacroProperty::YoungModulus, MacroProperty::PoissonRatio, MacroProperty::CompressiveStrength,
                 MacroProperty::TensileStrength})
    EXPECT_LE(std::fabs(r.rel_error(p)), o.targets.tolerance(p)) << calib::to_string(p);
  std::size_t runs = 0;
  for (const auto& e : r.evaluations) runs += e.runs;
  EXPECT_EQ(r.total_runs, runs);
}

TEST(Properties, TheFittedJacobianIsTheLawsElasticities) {
  // From a far start the stiffness stage needs >= 3 evaluations, enough to fit the Jacobian.
  calib::LocalExecutor ex(2);
  auto o = recovery_options(ex);
  o.spec.standin.packing_spread = 0.0;
  o.targets = targets_of(o.spec, truth(), ex);
  o.targets.ucs_pa.reset();
  o.targets.tensile_pa.reset();
  o.spec.material = calib::set_parameter(o.spec.material, CalibratedParameter::StiffnessRatio, 1.2);
  const auto r = calib::calibrate_properties(o, ex);
  ASSERT_TRUE(r.converged);
  const auto& J = r.stages.at(0).jacobian;
  ASSERT_EQ(J.size(), 4u) << r.stages[0].evaluations << " evaluations";
  // d ln E / d ln E_bar = 1, d ln E / d ln kappa = -0.25, d ln nu / d ln E_bar = 0, d ln nu / d ln kappa = 0.6.
  EXPECT_NEAR(J[0], 1.0, 1e-6);
  EXPECT_NEAR(J[1], o.spec.standin.young_ratio_exponent, 1e-6);
  EXPECT_NEAR(J[2], 0.0, 1e-6);
  EXPECT_NEAR(J[3], o.spec.standin.poisson_ratio_exponent, 1e-6);
  EXPECT_GT(r.stages[0].jacobian_condition, 1.0);
}

TEST(Properties, ResultsDoNotDependOnTheNumberOfWorkers) {
  calib::LocalExecutor one(1), two(2);
  const auto o = recovery_options(two);
  const auto a = calib::calibrate_properties(o, one);
  const auto b = calib::calibrate_properties(o, two);
  ASSERT_EQ(a.evaluations.size(), b.evaluations.size());
  for (std::size_t i = 0; i < a.evaluations.size(); ++i) {
    EXPECT_EQ(a.evaluations[i].parameters, b.evaluations[i].parameters);
    EXPECT_EQ(a.evaluations[i].ucs_pa, b.evaluations[i].ucs_pa);
  }
  EXPECT_EQ(a.material.bond.cohesion_pa, b.material.bond.cohesion_pa);
}

TEST(Properties, ATargetOutOfReachIsReportedNotConvergedWithTheBestCompromise) {
  calib::LocalExecutor ex(2);
  calib::PropertyCalibrationOptions o;
  o.spec = standin_spec();
  // UCS / sigma_t = 20 needs c / sigma_c far beyond a factor 1.5 of the start.
  o.targets.ucs_pa = 30e6;
  o.targets.tensile_pa = 1.5e6;
  o.bounds_factor = 1.5;
  o.max_evaluations = 10;
  const auto r = calib::calibrate_properties(o, ex);
  EXPECT_FALSE(r.converged);
  EXPECT_FALSE(r.stages.at(0).converged);
  EXPECT_LE(r.stages[0].evaluations, 10u);
  EXPECT_FALSE(r.stages[0].status.empty());
  // The best point is better than the start and stays inside the bounds.
  const auto& start = r.evaluations.front();
  const auto& best = r.evaluations[r.stages[0].best_evaluation];
  auto worst = [](const calib::PropertyEvaluation& e) {
    return std::max(std::fabs(std::log1p(e.rel_errors[0])), std::fabs(std::log1p(e.rel_errors[1])));
  };
  EXPECT_LT(worst(best), worst(start));
  EXPECT_LE(best.parameters[1], 1.5 * start.parameters[1] * (1 + 1e-12));
}

TEST(Properties, FailedRunsAreDataNotExceptions) {
  calib::LocalExecutor ex(2);
  calib::PropertyCalibrationOptions o;
  o.spec = standin_spec();
  o.spec.material.bond.tensile_strength_pa = 40e6;
  o.spec.material.bond.cohesion_pa = 34e6;
  o.spec.standin.fail_below_pa = 30e6;  // every run below 30 MPa "diverges"
  o.targets.ucs_pa = 25e6;              // the truth (~24 MPa bonds) lies in the failing region
  o.max_evaluations = 6;
  const auto r = calib::calibrate_properties(o, ex);
  EXPECT_FALSE(r.converged);
  EXPECT_GT(r.failed_runs, 0u);
  bool reported = false;
  for (const auto& e : r.evaluations) reported = reported || e.messages.find("simulated divergence") != std::string::npos;
  EXPECT_TRUE(reported);
  EXPECT_GE(r.material.bond.tensile_strength_pa, 30e6) << "the result is a point whose runs worked";
}

TEST(Properties, InvalidOptionsAreRefusedNamingTheField) {
  calib::LocalExecutor ex(1);
  calib::PropertyCalibrationOptions o;
  o.spec = standin_spec();
  EXPECT_THROW((void)calib::calibrate_properties(o, ex), dem::InputError);  // no target
  o.targets.poisson_ratio = 0.6;
  try {
    (void)calib::calibrate_properties(o, ex);
    FAIL() << "nu = 0.6 accepted";
  } catch (const dem::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("poisson_ratio"), std::string::npos) << e.what();
  }
}

TEST(Properties, TaskJsonRoundTripKeepsTheTestAndTheSpecimen) {
  auto s = standin_spec();
  s.tensile_test = calib::LabTest::Brazilian;
  s.brazilian.platen_friction = 0.3;
  s.genesis.geometry.shape = dem::Shape::Prism;
  s.genesis.geometry.depth_m = 0.1;
  const auto tasks = s.tasks(dem::MaterialParams{}, true);
  ASSERT_EQ(tasks.size(), 6u);
  EXPECT_EQ(tasks[0].test, calib::LabTest::Uniaxial);
  const auto& disc = tasks[3];
  EXPECT_EQ(disc.test, calib::LabTest::Brazilian);
  EXPECT_EQ(disc.genesis.geometry.shape, dem::Shape::Cylinder);
  EXPECT_DOUBLE_EQ(disc.genesis.geometry.height_m, 0.5 * disc.genesis.geometry.width_m);
  const auto back = calib::task_from_json(calib::to_json(disc));
  EXPECT_EQ(calib::to_json(back), calib::to_json(disc));
  EXPECT_EQ(back.test, calib::LabTest::Brazilian);
  EXPECT_EQ(back.brazilian.platen_friction, 0.3);
  const auto prism = calib::task_from_json(calib::to_json(tasks[0]));
  EXPECT_EQ(prism.genesis.geometry.shape, dem::Shape::Prism) << "shapes other than cube/cylinder survive JSON";
  EXPECT_EQ(prism.genesis.geometry.depth_m, 0.1);
}

// Tiny real DEM (60 particles, 50 mm cube, Crushed N, 1 packing): every stiffness scales with
// E_c = E_bar and the packing is fixed, so E follows E_bar in proportion and the prior Newton step
// (E ~ E_bar) reaches a target 30 % above the start's modulus at once.
TEST(PropertiesDem, YoungsModulusFollowsTheBondModulusSoOneStepReachesTheTarget) {
  const fs::path dir = fs::temp_directory_path() / ("demcal_properties_dem_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  calib::PropertyCalibrationOptions o;
  o.spec.mix = mix("Crushed N");
  o.spec.seeds = 1;
  o.spec.genesis.geometry.width_m = o.spec.genesis.geometry.height_m = 0.05;
  o.spec.genesis.target_particles = 60;
  o.spec.cache_dir = dir / "cache";
  calib::LocalExecutor ex(1);
  const auto start = ex.run(o.spec.tasks(o.spec.material, false));
  ASSERT_TRUE(start.at(0).ok) << start[0].message;
  o.targets.young_modulus_pa = 1.3 * start[0].young_modulus_pa;
  const auto r = calib::calibrate_properties(o, ex);
  EXPECT_TRUE(r.converged) << r.stages.at(0).status;
  EXPECT_EQ(r.stages[0].evaluations, 2u) << "start + one prior Newton step";
  EXPECT_NEAR(r.material.bond.effective_modulus_pa / o.spec.material.bond.effective_modulus_pa, 1.3, 0.03);
  fs::remove_all(dir);
}

TEST(PropertiesCli, JsonAndHdf5OnTheStandInAndBadInputExitsTwoLeavingNoFile) {
  const fs::path dir = demcal::test::temp_dir("properties_cli");
  const std::string base = "calibrate-properties --mix 'Gravel A' --backend standin ";
  const auto ok = demcal::test::demcal_in(dir, base + "--target-e-gpa 35 --target-poisson 0.2 --target-ucs-mpa 30 "
                                               "--target-tensile-mpa 4 --h5 out.h5 --json");
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const auto j = nlohmann::json::parse(ok.out);
  EXPECT_TRUE(j.at("converged").get<bool>());
  EXPECT_EQ(j.at("stages").size(), 2u);
  EXPECT_NEAR(j.at("young_modulus_gpa").get<double>(), 35.0, 0.7);
  EXPECT_NEAR(j.at("tensile_mpa").get<double>(), 4.0, 0.08);
  EXPECT_NE(ok.err.find("stiffness evaluation 1 (start)"), std::string::npos) << "progress on stderr";
  EXPECT_TRUE(fs::exists(dir / "out.h5"));

  for (const std::string bad : {"--target-poisson 0.7 --h5 bad.h5", "--h5 bad.h5", "--target-ucs-mpa -3 --h5 bad.h5",
                                "--target-ucs-mpa nan --h5 bad.h5"}) {
    const auto r = demcal::test::demcal_in(dir, base + bad);
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.err;
    EXPECT_FALSE(r.err.empty());
    EXPECT_FALSE(fs::exists(dir / "bad.h5")) << bad;
  }
  const auto unknown = demcal::test::demcal_in(dir, "calibrate-properties --mix 'No Such Mix' --target-ucs-mpa 30");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("No Such Mix"), std::string::npos) << unknown.err;
  fs::remove_all(dir);
}

}  // namespace
