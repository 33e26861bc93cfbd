// SPDX-License-Identifier: MIT
// The calibration loop against the deterministic stand-in (a known monotone strength law): tasks as
// plain data, the executor's order and determinism, the packing cache, convergence, warm against
// cold starts, the history file (resumption repeats nothing; other inputs are refused) and bad input.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "calib/calibrate.hpp"
#include "calib/executor.hpp"
#include "calib/history.hpp"
#include "calib/task.hpp"
#include "dem/error.hpp"
#include "dem/io/h5.hpp"
#include "dem/io/packing_io.hpp"
#include "dem/mix.hpp"
#include "dem/units.hpp"

namespace {

namespace fs = std::filesystem;
using dem::units::kMPa;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("demcal_calib_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

const dem::MixTable& table() {
  static const dem::MixTable t = dem::load_mix_table(dem::bundled_mix_table());
  return t;
}

calib::CalibrationOptions standin_options(const std::string& mix_name, const fs::path& dir) {
  calib::CalibrationOptions o;
  o.spec.mix = table().find(mix_name);
  o.spec.backend = calib::Backend::StandIn;
  o.spec.standin = calib::standin_for_mix(o.spec.mix, 30e6);
  o.spec.cache_dir = dir / "cache";
  o.target_pa = o.spec.mix.fc_pa;
  return o;
}

TEST(Task, SerialisesToJsonAndBackExactly) {
  const auto o = standin_options("Crushed A", fresh_dir("json"));
  const auto tasks = o.spec.tasks(31.234567890123e6);
  ASSERT_EQ(tasks.size(), 5u);
  const std::string text = calib::to_json(tasks[3]);
  const calib::UcsTask back = calib::task_from_json(text);
  EXPECT_EQ(calib::to_json(back), text);
  EXPECT_EQ(back.genesis.seed, 4u);
  EXPECT_EQ(back.uniaxial.bond_seed, 4u);
  EXPECT_EQ(back.material.bond.tensile_strength_pa, 31.234567890123e6);
  const calib::UcsOutcome out = calib::run_ucs_task(back);
  EXPECT_EQ(calib::to_json(calib::outcome_from_json(calib::to_json(out))), calib::to_json(out));
  EXPECT_THROW((void)calib::task_from_json("{\"mix\": 1}"), dem::InputError);
  EXPECT_THROW((void)calib::outcome_from_json("not json"), dem::InputError);
}

// Every key of the task JSON before the field tables (issue 17) keeps its name; a task written before
// the uniaxial options carried measure_spheres still reads.
TEST(Task, JsonKeysKeepTheirNamesAndOlderTasksRead) {
  const auto o = standin_options("Gravel A", fresh_dir("json_keys"));
  calib::UcsTask t = o.spec.tasks(24.5e6)[0];
  t.uniaxial.measure_spheres = 5;
  auto j = nlohmann::json::parse(calib::to_json(t));
  auto keys = [](const nlohmann::json& obj) {
    std::set<std::string> k;
    for (const auto& [name, v] : obj.items()) k.insert(name);
    return k;
  };
  EXPECT_EQ(keys(j["material"]), (std::set<std::string>{"contact", "bond", "bond_model", "flat_joint", "wall", "local_damping"}));
  EXPECT_EQ(keys(j["material"]["bond"]),
            (std::set<std::string>{"radius_multiplier", "effective_modulus_pa", "stiffness_ratio", "moment_factor",
                                   "tensile_strength_pa", "tensile_sdev_fraction", "cohesion_pa",
                                   "cohesion_sdev_fraction", "friction_angle_rad"}));
  EXPECT_EQ(keys(j["material"]["wall"]), (std::set<std::string>{"modulus_pa", "friction"}));
  EXPECT_EQ(keys(j["genesis"]["contact"]), (std::set<std::string>{"effective_modulus_pa", "stiffness_ratio", "friction"}));
  EXPECT_EQ(j["material"]["flat_joint"].size(), 16u);
  EXPECT_EQ(keys(j["tension"]), (std::set<std::string>{"strain_rate_per_s", "grip_layer_diameters", "stop_fraction",
                                                       "max_strain", "time_step_safety", "sample_every_steps",
                                                       "bond_seed", "threads", "keep_final_state", "measure_spheres"}));
  EXPECT_EQ(j["uniaxial"]["measure_spheres"], 5);  // kept now, as by the Brazilian and tension options
  EXPECT_EQ(calib::task_from_json(j.dump()).uniaxial.measure_spheres, 5);
  j["uniaxial"].erase("measure_spheres");
  j["material"].erase("flat_joint");
  j["material"].erase("bond_model");
  j.erase("bending");
  const calib::UcsTask old = calib::task_from_json(j.dump());
  EXPECT_EQ(old.uniaxial.measure_spheres, 0);
  EXPECT_EQ(old.material.bond_model, dem::bond::BondModelKind::Parallel);
  j["genesis"].erase("min_coordination");
  try {
    (void)calib::task_from_json(j.dump());
    ADD_FAILURE() << "a task without genesis.min_coordination was read";
  } catch (const dem::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("min_coordination"), std::string::npos) << e.what();
  }
}

TEST(History, CarriesTheCommonRootAttributesAndReadsTheOldNames) {
  const fs::path dir = fresh_dir("history_attrs");
  calib::History h;
  h.inputs = "{}";
  h.mix = "Gravel A";
  h.seeds = 1;
  h.command_line = "demcal calibrate --mix 'Gravel A'";
  const fs::path file = dir / "h.h5";
  calib::save_history(file, h);
  {
    auto f = dem::h5::open_file(file);
    for (const char* a : {"schema", "demcal_version", "git_revision", "created_utc", "command_line", "format", "git_rev"})
      EXPECT_TRUE(dem::h5::has_attr(f.id(), a)) << a;
    EXPECT_EQ(dem::h5::read_attr_string(f.id(), "schema"), calib::kHistorySchema);
    EXPECT_EQ(dem::h5::read_attr_string(f.id(), "git_rev"), dem::h5::read_attr_string(f.id(), "git_revision"));
  }
  EXPECT_EQ(calib::load_history(file).command_line, h.command_line);
  for (const char* dropped : {"schema", "format"}) {  // files before issue 17 have only `format`
    calib::save_history(file, h);
    {
      auto f = dem::h5::open_file(file, true);
      ASSERT_GE(H5Adelete(f.id(), dropped), 0);
    }
    EXPECT_EQ(calib::load_history(file).mix, "Gravel A") << "without " << dropped;
  }
}

TEST(History, InputsOfAHistoryWrittenBeforeTheGenesisStepBudgetStillMatch) {
  auto o = standin_options("Gravel A", fresh_dir("inputs_budget"));
  const auto j = nlohmann::json::parse(calib::inputs_json(o));
  EXPECT_FALSE(j.at("genesis").contains("max_relax_steps")) << "at its default the budget is not an input";
  EXPECT_TRUE(j.at("genesis").contains("isotropic_stress_pa"));
  o.spec.genesis.max_relax_steps = 80000;
  EXPECT_EQ(nlohmann::json::parse(calib::inputs_json(o)).at("genesis").at("max_relax_steps"), 80000);
}

TEST(History, RoundTripsEveryEvaluationAndNamesTheFileOfAMissingAttribute) {
  const fs::path dir = fresh_dir("history_roundtrip");
  calib::History h;
  h.inputs = "{\"a\":1}";
  h.mix = "Crushed N";
  h.target_pa = 14.7e6;
  h.tolerance = 0.02;
  h.seeds = 2;
  h.status = "max_evaluations";
  h.message = "20 evaluations";
  for (int i = 0; i < 3; ++i) {
    calib::EvaluationRecord r;
    r.sigma_pb_pa = (10.0 + i) * 1e6;
    r.mean_peak_pa = i == 1 ? std::nan("") : (12.0 + i) * 1e6;  // evaluation 2: no usable run
    r.rel_error = r.mean_peak_pa / h.target_pa - 1.0;
    r.peak_pa = {r.mean_peak_pa, r.mean_peak_pa};
    r.run_ok = {i != 1, i != 1};
    r.messages = {"", i == 1 ? "diverged" : ""};
    r.run_seconds = {1.0 + i, 2.0};
    r.packing_from_cache = {i > 0, i > 0};
    r.genesis_seconds = {i == 0 ? 3.0 : 0.0, i == 0 ? 4.0 : 0.0};
    r.packing_genesis_seconds = {3.0, 4.0};
    r.wall_seconds = 5.0 + i;
    h.records.push_back(r);
  }
  const fs::path file = dir / "h.h5";
  calib::save_history(file, h);
  const calib::History back = calib::load_history(file);
  EXPECT_EQ(back.inputs, h.inputs);
  EXPECT_EQ(back.mix, h.mix);
  EXPECT_EQ(back.target_pa, h.target_pa);
  EXPECT_EQ(back.tolerance, h.tolerance);
  EXPECT_EQ(back.seeds, h.seeds);
  EXPECT_EQ(back.status, h.status);
  EXPECT_EQ(back.message, h.message);
  ASSERT_EQ(back.records.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const auto &a = h.records[i], &b = back.records[i];
    EXPECT_EQ(b.sigma_pb_pa, a.sigma_pb_pa) << i;
    EXPECT_EQ(std::isnan(b.mean_peak_pa), std::isnan(a.mean_peak_pa)) << i;
    if (!std::isnan(a.mean_peak_pa)) {
      EXPECT_EQ(b.mean_peak_pa, a.mean_peak_pa) << i;
    }
    EXPECT_EQ(b.wall_seconds, a.wall_seconds) << i;
    EXPECT_EQ(b.run_ok, a.run_ok) << i;
    EXPECT_EQ(b.messages, a.messages) << i;
    EXPECT_EQ(b.run_seconds, a.run_seconds) << i;
    EXPECT_EQ(b.packing_from_cache, a.packing_from_cache) << i;
    EXPECT_EQ(b.genesis_seconds, a.genesis_seconds) << i;
  }
  {  // the dataset names and units of the files before the field table
    auto f = dem::h5::open_file(file);
    auto e = dem::h5::open_group(f.id(), "evaluations");
    for (const char* d : {"sigma_pb_pa", "mean_peak_pa", "rel_error", "wall_seconds", "peak_pa", "run_ok", "messages"})
      EXPECT_TRUE(H5Lexists(e.id(), d, H5P_DEFAULT) > 0) << d;
    EXPECT_EQ(dem::h5::read_vector(e.id(), "rel_error").size(), 3u);
  }
  {
    auto f = dem::h5::open_file(file, true);
    ASSERT_GE(H5Adelete(f.id(), "tolerance"), 0);
  }
  try {
    (void)calib::load_history(file);
    ADD_FAILURE() << "a history without its tolerance was read";
  } catch (const dem::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;
    EXPECT_NE(what.find("tolerance"), std::string::npos) << what;
  }
}

TEST(Executor, ReturnsOutcomesInTaskOrderWhateverTheThreadCount) {
  auto o = standin_options("Gravel A", fresh_dir("order"));
  o.spec.seeds = 7;
  o.spec.cache_dir.clear();
  const auto tasks = o.spec.tasks(25e6);
  std::vector<std::string> reference;
  for (const auto& t : tasks) {
    auto out = calib::run_ucs_task(t);
    ASSERT_TRUE(out.ok) << out.message;
    reference.push_back(std::to_string(out.peak_stress_pa) + out.packing_key);
  }
  for (const int workers : {1, 2, 4}) {
    calib::LocalExecutor ex(workers);
    EXPECT_EQ(ex.concurrency(), workers);
    std::size_t done = 0;
    const auto outs = ex.run(tasks, [&](std::size_t, const calib::UcsOutcome&) { ++done; });
    ASSERT_EQ(outs.size(), tasks.size());
    EXPECT_EQ(done, tasks.size());
    for (std::size_t k = 0; k < outs.size(); ++k)
      EXPECT_EQ(std::to_string(outs[k].peak_stress_pa) + outs[k].packing_key, reference[k]) << workers << " workers";
  }
}

TEST(Executor, SharesItsWorkersBetweenConcurrentBatches) {
  auto o = standin_options("Gravel A", fresh_dir("concurrent"));
  o.spec.cache_dir.clear();
  o.spec.standin.delay_s = 0.01;
  calib::LocalExecutor ex(2);
  std::vector<calib::UcsOutcome> a, b;
  std::thread t1([&] { a = ex.run(o.spec.tasks(20e6)); });
  std::thread t2([&] { b = ex.run(o.spec.tasks(40e6)); });
  t1.join();
  t2.join();
  ASSERT_EQ(a.size(), 5u);
  ASSERT_EQ(b.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) EXPECT_GT(b[k].peak_stress_pa, a[k].peak_stress_pa);
}

TEST(PackingCache, GeneratesOnceThenReadsTheStoredPacking) {
  const fs::path dir = fresh_dir("cache");
  auto o = standin_options("Crushed C", dir);
  const auto t = o.spec.tasks(40e6)[0];
  const auto first = calib::run_ucs_task(t);
  ASSERT_TRUE(first.ok) << first.message;
  EXPECT_FALSE(first.packing_from_cache);
  const fs::path file = dem::io::packing_cache_path(o.spec.cache_dir, "Crushed C", first.packing_key);
  EXPECT_TRUE(fs::exists(file)) << file;
  EXPECT_EQ(file.filename().string().rfind("crushed_c_", 0), 0u);
  const auto second = calib::run_ucs_task(o.spec.tasks(50e6)[0]);
  EXPECT_TRUE(second.packing_from_cache);
  EXPECT_EQ(second.genesis_seconds, 0.0);
  EXPECT_EQ(second.packing_key, first.packing_key);
  // Same packing, same per-packing factor: the strength ratio is exactly the law's.
  EXPECT_NEAR(second.peak_stress_pa / first.peak_stress_pa, std::pow(50.0 / 40.0, o.spec.standin.exponent), 1e-12);
  // The stored key is checked on load.
  const dem::Packing p = dem::io::load_packing(file, first.packing_key);
  EXPECT_EQ(p.radius_m.size(), static_cast<std::size_t>(o.spec.standin.particles));
  EXPECT_THROW((void)dem::io::load_packing(file, "0123456789abcdef"), dem::InputError);
  // A corrupt cache file is regenerated, with a warning, not a failed run.
  { std::ofstream(file) << "garbage"; }
  const auto third = calib::run_ucs_task(t);
  EXPECT_TRUE(third.ok);
  EXPECT_FALSE(third.packing_from_cache);
  EXPECT_NE(third.message.find("regenerated"), std::string::npos);
  EXPECT_EQ(third.peak_stress_pa, first.peak_stress_pa);
}

TEST(PackingCache, AFailedGenesisIsRecordedAndNotRetried) {
  // Genesis is deterministic: a packing that failed once fails again, so later evaluations skip it.
  const fs::path dir = fresh_dir("failed_genesis");
  calib::LocalExecutor ex(2);
  auto o = standin_options("Crushed A", dir);
  o.spec.standin.fail_genesis_seed = 3;
  o.start = calib::parse_start("20");  // several evaluations
  const auto r = calib::calibrate(o, ex);
  EXPECT_TRUE(r.converged) << r.message;
  ASSERT_GE(r.history.size(), 2u);
  EXPECT_EQ(r.failed_runs, r.history.size()) << "seed 3 fails at every evaluation, the others carry on";
  for (const auto& h : r.history) EXPECT_EQ(h.ok_runs(), 4u);
  EXPECT_NE(r.history[0].messages[2].find("genesis failed (fail_genesis_seed)"), std::string::npos);
  EXPECT_NE(r.history[1].messages[2].find("genesis failed before"), std::string::npos) << r.history[1].messages[2];
  bool marker = false;
  for (const auto& e : fs::directory_iterator(o.spec.cache_dir))
    marker = marker || e.path().extension() == ".failed";
  EXPECT_TRUE(marker);
}

TEST(Record, AveragesTheSuccessfulRunsAndKeepsTheFailures) {
  std::vector<calib::UcsOutcome> runs(3);
  runs[0].ok = true;
  runs[0].peak_stress_pa = 40e6;
  runs[1].ok = false;
  runs[1].message = "diverged";
  runs[2].ok = true;
  runs[2].peak_stress_pa = 44e6;
  runs[2].packing_from_cache = true;
  runs[2].packing_genesis_seconds = 12.5;
  const auto r = calib::make_record(30e6, 40e6, runs, 1.0);
  EXPECT_EQ(r.ok_runs(), 2u);
  EXPECT_DOUBLE_EQ(r.mean_peak_pa, 42e6);
  EXPECT_NEAR(r.rel_error, 0.05, 1e-12);
  EXPECT_TRUE(std::isnan(r.peak_pa[1]));
  EXPECT_EQ(r.messages[1], "diverged");
  EXPECT_DOUBLE_EQ(r.repack_seconds_saved(), 12.5);
  runs[0].ok = runs[2].ok = false;
  EXPECT_FALSE(calib::make_record(30e6, 40e6, runs, 1.0).usable());
}

TEST(Calibrate, ConvergesToTheTargetWithinTolerance) {
  for (const auto& mix : table().mixes) {
    auto o = standin_options(mix.name, fresh_dir("converge"));
    calib::LocalExecutor ex(2);
    const auto r = calib::calibrate(o, ex);
    EXPECT_TRUE(r.converged) << mix.name << ": " << r.message;
    EXPECT_LE(std::fabs(r.rel_error), o.tolerance) << mix.name;
    EXPECT_NEAR(r.simulated_pa / o.target_pa, 1.0, o.tolerance);
    EXPECT_EQ(r.ucs_runs, 5 * r.evaluations);
    EXPECT_LE(r.evaluations, 3u) << mix.name;
    EXPECT_EQ(r.packings_generated, 5u) << "one genesis per seed, then the cache";
    // The stand-in's truth is Table 2: the calibrated strength lands near the published sigma_pb.
    EXPECT_NEAR(r.pb_strength_pa / *mix.pb_strength_pa, 1.0, 0.08) << mix.name;
  }
}

TEST(Calibrate, WarmStartNeedsFewerEvaluationsThanCold) {
  const fs::path dir = fresh_dir("warm_cold");
  calib::LocalExecutor ex(2);
  std::size_t warm = 0, cold = 0, cold_runs = 0;
  for (const auto& mix : table().mixes) {
    auto o = standin_options(mix.name, dir);
    warm += calib::calibrate(o, ex).evaluations;
    for (std::uint64_t s = 1; s <= 5; ++s) {
      o.start.kind = calib::StartKind::Cold;
      o.start.cold_seed = s;
      const auto r = calib::calibrate(o, ex);
      EXPECT_TRUE(r.converged) << mix.name << " cold#" << s;
      EXPECT_EQ(r.packings_generated, 0u) << "cold starts reuse the warm run's packings";
      EXPECT_GT(r.repack_seconds_saved, 0.0);
      cold += r.evaluations;
      ++cold_runs;
    }
  }
  const double warm_mean = static_cast<double>(warm) / 7.0, cold_mean = static_cast<double>(cold) / cold_runs;
  EXPECT_LE(warm_mean, 2.0);
  EXPECT_LT(warm_mean, cold_mean);
}

TEST(Calibrate, ColdStartsAreRandomPicksInTheRangeAndReproducible) {
  auto o = standin_options("Crushed A", fresh_dir("cold_pick"));
  o.start.kind = calib::StartKind::Cold;
  std::vector<double> picks;
  for (std::uint64_t s = 1; s <= 20; ++s) {
    o.start.cold_seed = s;
    const double v = calib::start_sigma_pa(o);
    EXPECT_GE(v, o.target_pa / 3.0);
    EXPECT_LE(v, o.target_pa * 3.0);
    EXPECT_EQ(v, calib::start_sigma_pa(o));
    picks.push_back(v);
  }
  std::sort(picks.begin(), picks.end());
  EXPECT_LT(picks.front(), o.target_pa * 0.7);
  EXPECT_GT(picks.back(), o.target_pa * 1.4);
}

TEST(Calibrate, ResumingAfterAnInterruptionRepeatsNothing) {
  const fs::path dir = fresh_dir("resume");
  calib::LocalExecutor ex(2);
  // Reference: an uninterrupted cold calibration (several evaluations).
  auto o = standin_options("Gravel C", dir);
  o.start.kind = calib::StartKind::Cold;
  o.start.cold_seed = 3;
  o.method = calib::Method::Bobyqa;
  const auto reference = calib::calibrate(o, ex);
  ASSERT_GE(reference.evaluations, 3u);

  // Interrupted after the second evaluation was written (an exception stands in for Ctrl-C / kill).
  o.history = dir / "gravel_c.h5";
  struct Interrupted : std::runtime_error {
    using std::runtime_error::runtime_error;
  };
  auto interrupted = o;
  interrupted.on_evaluation = [](const calib::CalibrationProgress& p) {
    if (p.evaluation == 2) throw Interrupted("interrupted");
  };
  EXPECT_THROW((void)calib::calibrate(interrupted, ex), Interrupted);
  ASSERT_TRUE(fs::exists(o.history));
  EXPECT_EQ(calib::load_history(o.history).records.size(), 2u);

  std::size_t runs = 0;
  o.on_run = [&](std::size_t, const calib::UcsOutcome&) { ++runs; };
  const auto resumed = calib::calibrate(o, ex);
  EXPECT_EQ(resumed.replayed_evaluations, 2u);
  EXPECT_EQ(resumed.new_evaluations, reference.evaluations - 2);
  EXPECT_EQ(runs, 5 * (reference.evaluations - 2)) << "no UCS run of a finished evaluation is repeated";
  EXPECT_EQ(resumed.evaluations, reference.evaluations);
  EXPECT_EQ(resumed.pb_strength_pa, reference.pb_strength_pa);
  for (std::size_t i = 0; i < reference.history.size(); ++i)
    EXPECT_EQ(resumed.history[i].sigma_pb_pa, reference.history[i].sigma_pb_pa) << i;

  // A finished calibration run again is answered entirely from its history.
  runs = 0;
  const auto again = calib::calibrate(o, ex);
  EXPECT_EQ(runs, 0u);
  EXPECT_EQ(again.new_evaluations, 0u);
  EXPECT_EQ(again.replayed_evaluations, reference.evaluations);
  EXPECT_EQ(again.pb_strength_pa, reference.pb_strength_pa);
  EXPECT_EQ(calib::load_history(o.history).status, "converged");
}

TEST(Calibrate, RefusesAHistoryWrittenForOtherInputs) {
  const fs::path dir = fresh_dir("mismatch");
  calib::LocalExecutor ex(2);
  auto o = standin_options("Crushed N", dir);
  o.history = dir / "h.h5";
  (void)calib::calibrate(o, ex);
  auto other = o;
  other.target_pa *= 1.1;
  other.tolerance = 0.01;
  try {
    (void)calib::calibrate(other, ex);
    FAIL() << "expected InputError";
  } catch (const dem::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("target_pa"), std::string::npos) << m;
    EXPECT_NE(m.find("tolerance"), std::string::npos) << m;
    EXPECT_NE(m.find("--restart"), std::string::npos) << m;
  }
  other.restart = true;
  const auto r = calib::calibrate(other, ex);
  EXPECT_EQ(r.replayed_evaluations, 0u);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(calib::load_history(o.history).target_pa, other.target_pa);
  // A larger budget is not an input change: the same history resumes.
  other.restart = false;
  other.max_evaluations = 50;
  EXPECT_EQ(calib::calibrate(other, ex).new_evaluations, 0u);
}

TEST(Calibrate, BadInputIsAnInputErrorAndLeavesNoFiles) {
  const fs::path dir = fresh_dir("bad");
  calib::LocalExecutor ex(1);
  auto base = standin_options("Light N", dir);
  base.history = dir / "h.h5";
  base.spec.cache_dir = dir / "cache";
  auto expect_input_error = [&](calib::CalibrationOptions o, const std::string& needle) {
    try {
      (void)calib::calibrate(o, ex);
      ADD_FAILURE() << "expected InputError mentioning " << needle;
    } catch (const dem::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  auto o = base;
  o.target_pa = -40e6;
  expect_input_error(o, "target");
  o = base;
  o.target_pa = std::nan("");
  expect_input_error(o, "target");
  o = base;
  o.tolerance = std::nan("");
  expect_input_error(o, "tolerance");
  o = base;
  o.tolerance = -0.02;
  expect_input_error(o, "tolerance");
  o = base;
  o.spec.seeds = 0;
  expect_input_error(o, "seeds");
  o = base;
  o.history = dir / "missing_folder" / "h.h5";
  expect_input_error(o, "does not exist");
  EXPECT_FALSE(fs::exists(base.history));
  EXPECT_FALSE(fs::exists(base.spec.cache_dir));
  EXPECT_THROW((void)calib::parse_start("-3"), dem::InputError);
  EXPECT_THROW((void)calib::parse_start("warm"), dem::InputError);
  EXPECT_EQ(calib::parse_start("25.5").value_pa, 25.5e6);
  EXPECT_EQ(calib::parse_start("cold").kind, calib::StartKind::Cold);
}

TEST(Calibrate, AFailedEvaluationIsLoggedAndDoesNotEndTheRun) {
  // Bonds below 25 MPa "diverge" in the stand-in; a cold start below that fails its first
  // evaluation and the calibration reports it instead of throwing.
  const fs::path dir = fresh_dir("failure");
  calib::LocalExecutor ex(2);
  auto o = standin_options("Crushed A", dir);
  o.spec.standin.fail_below_pa = 25e6;
  o.start = calib::parse_start("10");
  const auto r = calib::calibrate(o, ex);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.status, calib::SearchStatus::Failed);
  EXPECT_EQ(r.failed_runs, 5u);
  EXPECT_NE(r.message.find("divergence"), std::string::npos) << r.message;
  // From a usable start, a trial that lands in the failing region is logged and stepped around:
  // with a response steeper than proportional (exponent 1.6) the ratio update from 40 MPa goes to
  // 28.6 MPa, past the root (32.4 MPa) into the region below 30 MPa where runs fail.
  o.start = calib::parse_start("40");
  o.spec.standin.fail_below_pa = 30e6;
  o.spec.standin.exponent = 1.6;
  o.spec.standin.packing_spread = 0.0;
  o.spec.standin.reference_bond_pa = 32.4e6;
  o.spec.standin.reference_peak_pa = o.target_pa;
  for (const auto m : {calib::Method::Cobyla, calib::Method::Bobyqa, calib::Method::Secant}) {
    o.method = m;
    const auto r2 = calib::calibrate(o, ex);
    EXPECT_TRUE(r2.converged) << calib::to_string(m) << ": " << r2.message;
    EXPECT_EQ(r2.failed_runs, 5u) << calib::to_string(m);
    // Measured: COBYLA 6, secant 4; BOBYQA's quadratic model is thrown by the penalty (13).
    EXPECT_LE(r2.evaluations, m == calib::Method::Bobyqa ? 16u : 8u) << calib::to_string(m);
  }
}

}  // namespace
