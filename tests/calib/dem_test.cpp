// SPDX-License-Identifier: MIT
// The calibration loop on tiny real DEM runs (60 particles in a 50 mm cube, 2 packings per
// evaluation, Crushed N: a fraction of a second per UCS run): it converges within tolerance, the
// packing cache is hit by the next calibration, a warm start needs fewer evaluations than starts at
// the edges of the cold range, resuming repeats no run, and results do not depend on the number of
// workers.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "calib/calibrate.hpp"
#include "calib/executor.hpp"
#include "calib/history.hpp"
#include "dem/mix.hpp"

namespace {

namespace fs = std::filesystem;

// Shared by the tests of this file, so genesis runs once per seed for all of them.
const fs::path& work_dir() {
  static const fs::path d = [] {
    const fs::path p = fs::temp_directory_path() / ("demcal_calib_dem_" + std::to_string(::getpid()));
    fs::remove_all(p);
    fs::create_directories(p);
    return p;
  }();
  return d;
}

calib::CalibrationOptions tiny() {
  static const dem::MixTable table = dem::load_mix_table(dem::bundled_mix_table());
  calib::CalibrationOptions o;
  o.spec.mix = table.find("Crushed N");
  o.spec.seeds = 2;
  o.spec.genesis.geometry.width_m = o.spec.genesis.geometry.height_m = 0.05;
  o.spec.genesis.target_particles = 60;
  o.spec.cache_dir = work_dir() / "cache";
  o.target_pa = o.spec.mix.fc_pa;
  return o;
}

calib::LocalExecutor& executor() {
  static calib::LocalExecutor ex(2);
  return ex;
}

// The calibration from the estimator's start, run once for the whole file.
const calib::CalibrationResult& from_estimator() {
  static const calib::CalibrationResult r = calib::calibrate(tiny(), executor());
  return r;
}

void converges_and_the_next_calibration_hits_the_packing_cache() {
  const auto o = tiny();
  const auto& first = from_estimator();
  ASSERT_TRUE(first.converged) << first.message;
  EXPECT_LE(std::fabs(first.simulated_pa / o.target_pa - 1.0), o.tolerance);
  EXPECT_EQ(first.failed_runs, 0u);
  EXPECT_LE(first.evaluations, 4u);
  EXPECT_EQ(first.ucs_runs, 2 * first.evaluations);
  EXPECT_EQ(first.packings_generated, 2u);
  EXPECT_GT(first.genesis_seconds, 0.0);
  // Close to proportional: the ratio update removes most of the start's error.
  ASSERT_GE(first.history.size(), 2u);
  EXPECT_LT(std::fabs(first.history[1].rel_error), 0.25 * std::fabs(first.history[0].rel_error));

  auto next = o;
  next.target_pa *= 1.15;
  const auto second = calib::calibrate(next, executor());
  EXPECT_TRUE(second.converged) << second.message;
  EXPECT_EQ(second.packings_generated, 0u) << "the second calibration reads its packings from the cache";
  for (const auto& r : second.history)
    for (const bool cached : r.packing_from_cache) EXPECT_TRUE(cached);
  EXPECT_GT(second.repack_seconds_saved, 0.0);
  EXPECT_NEAR(second.pb_strength_pa / first.pb_strength_pa, 1.15, 0.1);
}

void a_warm_start_needs_fewer_evaluations_than_starts_at_the_edges_of_the_cold_range() {
  // Warm: the estimator scaled to this DEM by the one calibration above (what the refit pass of
  // `demcal savings` does with all mixes), for a 15 % higher target. Cold: the ends of the range
  // random picks come from, a factor 3 either way.
  const auto& base = from_estimator();
  auto o = tiny();
  o.target_pa *= 1.15;
  o.start.kind = calib::StartKind::Value;
  o.start.value_pa = base.pb_strength_pa / base.start_pb_strength_pa * calib::start_sigma_pa(tiny()) * 1.15;
  const auto warm = calib::calibrate(o, executor());
  ASSERT_TRUE(warm.converged) << warm.message;
  std::size_t cold = 0;
  for (const double factor : {3.0, 1.0 / 3.0}) {
    o.start.value_pa = warm.pb_strength_pa * factor;
    const auto r = calib::calibrate(o, executor());
    EXPECT_TRUE(r.converged) << "x" << factor << ": " << r.message;
    cold += r.evaluations;
  }
  EXPECT_LE(warm.evaluations, 2u);
  EXPECT_LT(2 * warm.evaluations, cold);
}

void resuming_after_an_interruption_repeats_no_run() {
  auto o = tiny();
  o.history = work_dir() / "crushed_n.h5";
  o.start.kind = calib::StartKind::Value;
  o.start.value_pa = 3.0 * from_estimator().pb_strength_pa;  // several evaluations
  auto interrupted = o;
  interrupted.on_evaluation = [](const calib::CalibrationProgress& p) {
    if (p.evaluation == 1) throw std::runtime_error("interrupted");
  };
  EXPECT_THROW((void)calib::calibrate(interrupted, executor()), std::runtime_error);
  ASSERT_EQ(calib::load_history(o.history).records.size(), 1u);
  std::size_t runs = 0;
  o.on_run = [&](std::size_t, const calib::UcsOutcome&) { ++runs; };
  const auto r = calib::calibrate(o, executor());
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_EQ(r.replayed_evaluations, 1u);
  ASSERT_GE(r.evaluations, 2u);
  EXPECT_EQ(runs, 2 * (r.evaluations - 1));
}

void results_do_not_depend_on_the_number_of_workers() {
  const auto tasks = tiny().spec.tasks(from_estimator().pb_strength_pa);  // packings in the cache
  calib::LocalExecutor serial(1);
  const auto a = serial.run(tasks);
  const auto b = executor().run(tasks);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_TRUE(a[k].ok) << a[k].message;
    EXPECT_TRUE(a[k].packing_from_cache);
    EXPECT_EQ(a[k].peak_stress_pa, b[k].peak_stress_pa) << k;
    EXPECT_EQ(a[k].steps, b[k].steps) << k;
  }
}

// One test case, so that ctest runs it in one process and genesis runs once for all four checks.
TEST(TinyDem, CalibratesReusesPackingsStartsWarmResumesAndIsDeterministic) {
  {
    SCOPED_TRACE("convergence and packing cache");
    converges_and_the_next_calibration_hits_the_packing_cache();
  }
  {
    SCOPED_TRACE("warm against cold");
    a_warm_start_needs_fewer_evaluations_than_starts_at_the_edges_of_the_cold_range();
  }
  {
    SCOPED_TRACE("resumption");
    resuming_after_an_interruption_repeats_no_run();
  }
  {
    SCOPED_TRACE("determinism");
    results_do_not_depend_on_the_number_of_workers();
  }
}

}  // namespace
