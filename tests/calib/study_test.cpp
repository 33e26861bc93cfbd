// SPDX-License-Identifier: MIT
// The virtual-laboratory studies (calib/study/): the parameter table, the one-at-a-time design and
// its ranking, the convergence rule and the priming batch on a scripted executor (no DEM), then a
// tiny real-DEM sweep (120 particles, 50 mm cube, 2 seeds): its shape, a physics check (peak rises
// with the bond strength), each packing generated once, and the same numbers with 1 or 2 workers.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>

#include "calib/executor.hpp"
#include "calib/study/convergence.hpp"
#include "calib/study/parameter.hpp"
#include "calib/study/runs.hpp"
#include "calib/study/sensitivity.hpp"
#include "calib/study/stats_fields.hpp"
#include "calib/study/sweep.hpp"
#include "dem/error.hpp"
#include "dem/mix.hpp"

namespace {

namespace fs = std::filesystem;
namespace st = calib::study;

const dem::Mix& crushed_n() {
  static const dem::MixTable table = dem::load_mix_table(dem::bundled_mix_table());
  return table.find("Crushed N");
}

st::StudyBase tiny_base(const fs::path& cache) {
  st::StudyBase b;
  b.mix = crushed_n();
  b.seeds = 2;
  b.genesis.geometry.width_m = b.genesis.geometry.height_m = 0.05;
  b.genesis.target_particles = 120;
  b.material = dem::with_bond_strength(b.material, 8.9e6);
  b.cache_dir = cache;
  return b;
}

// A scripted executor: peak = 10 MPa x (sigma_c / 10 MPa) x (1 + mu) x (1 + 0.01 seed), modulus =
// E_bar / 2, strain = peak / modulus, particles = the task's target; records its batches.
class ScriptedExecutor final : public calib::Executor {
 public:
  std::vector<std::vector<calib::UcsTask>> batches;
  std::vector<calib::UcsOutcome> run(const std::vector<calib::UcsTask>& batch, const calib::TaskDone& done) override {
    batches.push_back(batch);
    std::vector<calib::UcsOutcome> out;
    for (std::size_t i = 0; i < batch.size(); ++i) {
      const auto& t = batch[i];
      calib::UcsOutcome o;
      o.ok = true;
      const double n = t.genesis.target_particles.value_or(2000.0);
      o.peak_stress_pa = 10e6 * (t.material.bond.tensile_strength_pa / 10e6) * (1.0 + t.material.contact.friction) *
                         (1.0 + 0.01 * static_cast<double>(t.genesis.seed)) * (1.0 + 50.0 / n);
      o.young_modulus_pa = t.material.bond.effective_modulus_pa / 2.0;
      o.strain_at_peak = o.peak_stress_pa / o.young_modulus_pa;
      o.particles = static_cast<std::size_t>(n);
      o.broken_tension = 3;
      o.broken_shear = 1;
      out.push_back(o);
      if (done) done(i, o);
    }
    return out;
  }
  int concurrency() const override { return 1; }
};

TEST(StudyParameters, MapNamesWithUnitsToTheMaterialFields) {
  dem::MaterialParams base;
  const auto sdev = st::with_parameter(base, st::find_parameter("bond_strength_sdev_percent"), 10.0);
  EXPECT_DOUBLE_EQ(sdev.bond.tensile_sdev_fraction, 0.1);
  EXPECT_DOUBLE_EQ(sdev.bond.cohesion_sdev_fraction, 0.1);
  const auto phi = st::with_parameter(base, st::find_parameter("bond_friction_angle_deg"), 30.0);
  EXPECT_NEAR(phi.bond.friction_angle_rad, 0.5235987755982988, 1e-15);
  const auto e = st::with_parameter(base, st::find_parameter("bond_modulus_gpa"), 12.0);
  EXPECT_DOUBLE_EQ(e.bond.effective_modulus_pa, 12e9);
  EXPECT_DOUBLE_EQ(e.contact.effective_modulus_pa, base.contact.effective_modulus_pa);
  const auto both = st::with_parameter(base, st::find_parameter("bond_strength_mpa"), 40.0);
  EXPECT_DOUBLE_EQ(both.bond.tensile_strength_pa, 40e6);
  EXPECT_NEAR(both.bond.cohesion_pa / both.bond.tensile_strength_pa,
              base.bond.cohesion_pa / base.bond.tensile_strength_pa, 1e-15);
  const auto tensile = st::with_parameter(base, st::find_parameter("bond_tensile_strength_mpa"), 40.0);
  EXPECT_DOUBLE_EQ(tensile.bond.cohesion_pa, base.bond.cohesion_pa);
  EXPECT_DOUBLE_EQ(st::value_in_unit(st::find_parameter("contact_modulus_gpa"), base), 30.0);
  for (const auto& p : st::micro_parameters()) {
    EXPECT_EQ(&st::find_parameter(p.name), &p);
    EXPECT_TRUE(st::check_value(base, p, st::value_in_unit(p, base)).empty()) << p.name << " default is valid";
  }
}

TEST(StudyParameters, RejectUnknownNamesAndInvalidValuesNamingThem) {
  try {
    (void)st::find_parameter("bond_strenght_mpa");
    FAIL() << "no exception";
  } catch (const dem::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bond_strenght_mpa"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("bond_strength_sdev_percent"), std::string::npos) << "lists the known names";
  }
  const dem::MaterialParams base;
  const auto& phi = st::find_parameter("bond_friction_angle_deg");
  EXPECT_NE(st::check_value(base, phi, 95.0).find("bond_friction_angle_deg = 95"), std::string::npos);
  EXPECT_FALSE(st::check_value(base, st::find_parameter("bond_strength_sdev_percent"), -5.0).empty());
  EXPECT_FALSE(st::check_value(base, st::find_parameter("contact_friction"), std::nan("")).empty());
  EXPECT_THROW((void)st::with_parameter(base, phi, 90.0), dem::InputError);
}

TEST(StudySweep, ValidatesTheValueList) {
  st::SweepOptions o;
  o.base = tiny_base({});
  o.parameter = "bond_strength_sdev_percent";
  EXPECT_FALSE(o.validate().empty()) << "empty list";
  o.values = {0.0, 10.0, -1.0, std::nan(""), 10.0};
  const auto problems = o.validate();
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_NE(problems[0].find("values[2]"), std::string::npos);
  EXPECT_NE(problems[1].find("values[3]"), std::string::npos);
  EXPECT_NE(problems[2].find("given twice"), std::string::npos);
  o.parameter = "nonsense";
  o.values = {1.0};
  EXPECT_NE(o.validate().front().find("parameter"), std::string::npos);
}

TEST(StudyRuns, EachPackingIsGeneratedInTheFirstBatchOnly) {
  const auto base = tiny_base("/tmp/unused_cache");
  std::vector<calib::UcsTask> tasks;
  for (double sigma : {5e6, 10e6, 20e6}) {
    auto t = base.tasks(dem::with_bond_strength(base.material, sigma));
    tasks.insert(tasks.end(), t.begin(), t.end());
  }
  ScriptedExecutor ex;
  std::vector<std::size_t> seen;
  const auto out = st::run_points(tasks, std::vector<std::string>(tasks.size(), "p"), ex,
                                  [&](const st::RunReport& r) { seen.push_back(r.index); });
  ASSERT_EQ(ex.batches.size(), 2u);
  ASSERT_EQ(ex.batches[0].size(), 2u) << "one task per packing (2 seeds)";
  EXPECT_EQ(ex.batches[1].size(), 4u);
  std::set<std::string> first_keys;
  for (const auto& t : ex.batches[0]) first_keys.insert(calib::task_packing_key(t));
  EXPECT_EQ(first_keys.size(), 2u);
  ASSERT_EQ(out.size(), tasks.size());
  for (std::size_t i = 0; i < tasks.size(); ++i)  // outcomes back in task order
    EXPECT_DOUBLE_EQ(out[i].peak_stress_pa / tasks[i].material.bond.tensile_strength_pa,
                     out[i % 2].peak_stress_pa / tasks[i % 2].material.bond.tensile_strength_pa);
  EXPECT_EQ(seen.size(), tasks.size());
}

TEST(StudySensitivity, OneAtATimeDesignSharesTheInitialPointSkipsInvalidLevelsAndRanks) {
  st::SensitivityOptions o;
  o.base = tiny_base({});
  o.base.material.contact.friction = 0.5;
  o.parameters = {"bond_modulus_gpa", "contact_friction", "bond_moment_factor", "bond_tensile_strength_mpa"};
  o.step_fraction = 0.25;
  ScriptedExecutor ex;
  const auto r = st::run_sensitivity(o, ex);
  ASSERT_EQ(r.points.size(), 4u * 5u);
  // Initial K, then 4 levels x K for each parameter except the moment factor (1 -> 1.25, 1.5 invalid).
  EXPECT_EQ(r.tasks.size(), 2u + 2u * (4u + 4u + 2u + 4u));
  EXPECT_TRUE(r.points[2 * 5 + 3].skipped);
  EXPECT_TRUE(r.points[2 * 5 + 4].skipped);
  EXPECT_NE(r.points[2 * 5 + 4].note.find("bond.moment_factor"), std::string::npos);
  EXPECT_DOUBLE_EQ(r.points[2 * 5 + 0].value, 0.5);
  // The scripted law: peak proportional to sigma_c and to (1 + mu); modulus to E_bar.
  EXPECT_NEAR(r.points[3 * 5 + 4].peak_change, 0.5, 1e-12);   // sigma_c x 1.5
  EXPECT_NEAR(r.points[3 * 5 + 0].peak_change, -0.5, 1e-12);  // sigma_c x 0.5
  EXPECT_NEAR(r.points[1 * 5 + 4].peak_change, 0.25 / 1.5, 1e-12);  // mu 0.5 -> 0.75
  EXPECT_NEAR(r.points[0 * 5 + 4].modulus_change, 0.5, 1e-12);
  EXPECT_NEAR(r.points[0 * 5 + 4].peak_change, 0.0, 1e-12);
  EXPECT_NEAR(r.points[0 * 5 + 4].strain_change, 1.0 / 1.5 - 1.0, 1e-12);
  ASSERT_EQ(r.ranked.size(), 4u);
  EXPECT_EQ(r.parameters[r.ranked[0].parameter]->name, "bond_tensile_strength_mpa");
  EXPECT_NEAR(r.ranked[0].peak_swing, 1.0, 1e-12);
  EXPECT_EQ(r.parameters[r.ranked[1].parameter]->name, "contact_friction");
  EXPECT_NEAR(r.ranked.back().peak_swing, 0.0, 1e-12);
  const auto table = st::sensitivity_points_table(r);
  EXPECT_EQ(table.rows.size(), 20u);
  EXPECT_EQ(table.header.size(), table.rows.front().size());
  const auto ranked = st::sensitivity_ranked_table(r);
  EXPECT_EQ(ranked.rows.size(), 4u);
  EXPECT_EQ(ranked.rows.front()[1], "bond_tensile_strength_mpa");
  EXPECT_EQ(ranked.header.size(), ranked.rows.front().size());

  o.step_fraction = 1.5;
  EXPECT_THROW((void)st::run_sensitivity(o, ex), dem::InputError);
  o.step_fraction = 0.25;
  o.parameters = {"contact_friction", "contact_friction"};
  EXPECT_THROW((void)st::run_sensitivity(o, ex), dem::InputError);
}

TEST(StudyConvergence, FindsTheCoarsestLevelFromWhichRefinementStaysWithinTolerance) {
  st::ConvergenceOptions o;
  o.base = tiny_base({});
  for (const char* l : {"50", "100", "800", "1600"}) o.levels.push_back(st::parse_resolution_level(l));
  // Scripted peak ~ (1 + 50 / n): changes 50 -> 100: -25 %, 100 -> 800: -29 %, 800 -> 1600: -2.9 %.
  o.tolerance = 0.05;
  ScriptedExecutor ex;
  const auto r = st::run_convergence(o, ex);
  ASSERT_EQ(r.rows.size(), 4u);
  EXPECT_TRUE(std::isnan(r.rows[0].peak_change));
  EXPECT_NEAR(r.rows[1].peak_change, 1.5 / 2.0 - 1.0, 1e-12);
  ASSERT_TRUE(r.converged_level.has_value());
  EXPECT_EQ(*r.converged_level, 2u);
  EXPECT_NEAR(r.peak_spread, (2.0 - 1.03125) / ((2.0 + 1.5 + 1.0625 + 1.03125) / 4.0), 1e-12);
  EXPECT_NEAR(r.rows[0].stats.tension_fraction, 0.75, 1e-15);
  o.tolerance = 0.01;
  EXPECT_FALSE(st::run_convergence(o, ex).converged_level.has_value());

  EXPECT_EQ(st::parse_resolution_level("normal").resolution, dem::Resolution::Normal);
  EXPECT_THROW((void)st::parse_resolution_level("12.5"), dem::InputError);
  EXPECT_THROW((void)st::parse_resolution_level("medium"), dem::InputError);
  o.levels = {st::parse_resolution_level("2000"), st::parse_resolution_level("1000")};
  EXPECT_THROW((void)st::run_convergence(o, ex), dem::InputError) << "levels must increase";
}

// Tiny real DEM: the sweep of sigma_pb (tensile strength and cohesion scaled together).
TEST(StudyTinyDem, SweepShapePhysicsPackingReuseAndWorkerIndependence) {
  const fs::path dir = fs::temp_directory_path() / ("demcal_study_dem_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  st::SweepOptions o;
  o.base = tiny_base(dir / "cache");
  o.parameter = "bond_strength_mpa";
  o.values = {3.0, 6.0, 12.0};
  calib::LocalExecutor one(1), two(2);
  const auto a = st::run_sweep(o, one);
  ASSERT_EQ(a.rows.size(), 3u);
  ASSERT_EQ(a.runs.size(), 6u);
  EXPECT_EQ(a.packings_generated, 2u) << "genesis once per seed, bonds re-installed per value";
  for (const auto& r : a.runs) ASSERT_TRUE(r.ok) << r.message;
  for (std::size_t i = 2; i < a.runs.size(); ++i) EXPECT_TRUE(a.runs[i].packing_from_cache);
  for (std::size_t i = 1; i < a.rows.size(); ++i)
    EXPECT_GT(a.rows[i].stats.mean_peak_pa, a.rows[i - 1].stats.mean_peak_pa) << "peak rises with the bond strength";
  EXPECT_GT(a.rows[0].stats.mean_young_modulus_pa, 0.0);
  EXPECT_GT(a.rows[0].stats.sdev_peak_pa, 0.0) << "two packings differ";
  const auto table = st::sweep_table(a);
  EXPECT_EQ(table.header.front(), "bond_strength_mpa");
  EXPECT_EQ(table.rows.size(), 3u);

  const auto b = st::run_sweep(o, two);
  EXPECT_EQ(b.packings_generated, 0u);
  for (std::size_t i = 0; i < a.runs.size(); ++i) {
    EXPECT_EQ(a.runs[i].peak_stress_pa, b.runs[i].peak_stress_pa) << i;
    EXPECT_EQ(a.runs[i].young_modulus_pa, b.runs[i].young_modulus_pa) << i;
    EXPECT_EQ(a.runs[i].steps, b.runs[i].steps) << i;
  }
  EXPECT_EQ(st::sweep_table(b).render(), table.render());
  fs::remove_all(dir);
}

// The field table of PointStats keeps the column names of issue 6 (CSV, JSON, HDF5) and converts to
// the display units exactly as the hand-written tables did (MPa = Pa / 1e6, GPa = Pa / 1e9).
TEST(StudyStatsFields, KeepTheIssue6NamesAndConvertToDisplayUnits) {
  std::vector<std::string> header;
  st::append_header(header, st::sweep_columns());
  EXPECT_EQ(header, (std::vector<std::string>{"mean_peak_stress_mpa", "sdev_peak_stress_mpa", "mean_strain_at_peak",
                                              "sdev_strain_at_peak", "mean_young_modulus_gpa", "sdev_young_modulus_gpa",
                                              "mean_poisson_ratio", "mean_broken_tension", "mean_broken_shear",
                                              "tension_fraction", "ok_runs", "runs"}));
  st::PointStats s;
  s.runs = 3;
  s.ok_runs = 1;
  s.mean_peak_pa = 24.5e6;
  s.sdev_peak_pa = std::nan("");  // one ok run: undefined
  s.mean_young_modulus_pa = 31.7e9;
  s.tension_fraction = 0.625;
  std::vector<std::string> cells;
  st::append_cells(cells, st::sweep_columns(), s);
  ASSERT_EQ(cells.size(), header.size());
  EXPECT_EQ(cells[0], st::csv_number(24.5e6 / 1e6));
  EXPECT_EQ(cells[1], "nan");
  EXPECT_EQ(cells[4], st::csv_number(31.7e9 / 1e9));
  EXPECT_EQ(cells[9], "0.625");
  EXPECT_EQ(cells[10], "1");
  EXPECT_EQ(cells[11], "3");
  // HDF5 datasets: SI names; `runs` is only a CSV column.
  std::vector<std::string> h5;
  for (const auto& f : st::convergence_columns()) h5.push_back(f.h5_attr());
  EXPECT_EQ(h5, (std::vector<std::string>{"mean_particles", "mean_bonds", "mean_peak_stress_pa", "sdev_peak_stress_pa",
                                          "mean_young_modulus_pa", "sdev_young_modulus_pa", "mean_poisson_ratio",
                                          "mean_strain_at_peak", "mean_broken_tension", "mean_broken_shear",
                                          "tension_fraction"}));
  EXPECT_TRUE(dem::schema::find(st::point_stats_fields(), "runs")->has(dem::schema::kNoH5));
  EXPECT_THROW((void)st::stats_columns({"mean_peak_stress_mpa"}), std::logic_error);  // display key, not SI key
}

TEST(StudyStatsFields, TextTablesShowTheDisplayUnitAndADashForAnUndefinedSpread) {
  std::vector<std::string> header;
  st::append_text_header(header, st::convergence_text_columns());
  EXPECT_EQ(header, (std::vector<std::string>{"particles", "peak MPa", "sdev MPa", "E GPa", "sdev GPa", "nu",
                                              "tension share"}));
  st::PointStats s;
  s.runs = 3;
  s.ok_runs = 1;
  s.mean_particles = 1234.4;
  s.mean_peak_pa = 34.6976e6;
  s.sdev_peak_pa = std::nan("");  // one ok run: a sample sdev is undefined
  s.mean_young_modulus_pa = 31.7e9;
  s.sdev_young_modulus_pa = 0.25e9;
  s.mean_poisson_ratio = 0.2;
  s.tension_fraction = 0.625;
  std::vector<std::string> cells;
  st::append_text_cells(cells, st::convergence_text_columns(), s);
  EXPECT_EQ(cells, (std::vector<std::string>{"1234", "34.698", "\u2013", "31.70", "0.25", "0.200", "0.625"}));
  EXPECT_EQ(st::ok_of_runs(s), "1/3");
  // The spreads are flagged, not recognised by their name.
  std::size_t spreads = 0;
  for (const auto& f : st::point_stats_fields()) spreads += st::is_spread(f) ? 1 : 0;
  EXPECT_EQ(spreads, 3u);
}

}  // namespace
