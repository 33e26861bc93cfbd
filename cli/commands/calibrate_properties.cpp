// SPDX-License-Identifier: MIT
/// `demcal calibrate-properties`: several micro-parameters to several macro-properties (stiffness
/// first, strength second; calib/properties.hpp). Progress per evaluation on stderr; the report
/// (calib/properties_report.hpp: a table, or one JSON object with --json) on stdout; an HDF5 record
/// with --h5.
#include <cmath>
#include <iostream>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "../commands.hpp"
#include "../validators.hpp"
#include "dem/resources.hpp"
#include "../output.hpp"
#include "concurrency.hpp"
#include "data_option.hpp"
#include "bond_model_args.hpp"
#include "calib/executor.hpp"
#include "calib/properties.hpp"
#include "calib/properties_report.hpp"
#include "executor_args.hpp"
#include "dem/error.hpp"
#include "dem/io/h5.hpp"
#include "dem/mix.hpp"
#include "dem/units.hpp"
#include "estimator/model.hpp"

namespace demcal::cli {
namespace {

using dem::units::kGPa;
using dem::units::kMPa;

struct PropertyArgs {
  std::string mix, csv, h5, backend = "dem", resolution = "coarse", tensile_test = "tension", start_strength = "estimator";
  double target_e_gpa = -1, target_poisson = -1, target_ucs_mpa = -1, target_tensile_mpa = -1;
  double e_tol = 0.02, poisson_tol = 0.05, strength_tol = 0.02;
  double start_modulus_gpa = -1, start_stiffness_ratio = -1, start_cohesion_ratio = -1;
  double particles = 0, size_mm = 150;
  std::size_t seeds = 3, max_evals = 12;
  std::uint64_t first_seed = 1;
  Concurrency concurrency;
  bool force = false;  ///< run even when the memory estimate exceeds the machine
  ExecutorArgs executor;
  std::string cache_dir;
  bool json = false;
  std::string command_line;
  BondModelArgs bond_model;
};

double positive(double v, const char* flag) {
  if (!(std::isfinite(v) && v > 0.0)) throw dem::InputError(std::string(flag) + " " + std::to_string(v) + ": must be > 0");
  return v;
}

int run(const PropertyArgs& a, CLI::App* cmd, calib::Executor& executor) {
  const dem::MixTable table = dem::load_mix_table(a.csv.empty() ? dem::bundled_mix_table() : std::filesystem::path(a.csv));
  const dem::Mix& mix = table.find(a.mix);
  auto given = [&](const char* flag) { return cmd->get_option(flag)->count() > 0; };
  calib::PropertyCalibrationOptions o;
  calib::PropertySpec& s = o.spec;
  s.mix = mix;
  s.seeds = a.seeds;
  s.first_seed = a.first_seed;
  dem::validate::seed_span(a.first_seed, a.seeds, "--first-seed");
  s.genesis.resolution = *dem::parse_resolution(a.resolution);
  s.genesis.geometry.width_m = s.genesis.geometry.height_m = positive(a.size_mm, "--size-mm") * dem::units::kMillimetre;
  if (given("--particles"))
    s.genesis.target_particles = dem::validate::in_range(a.particles, dem::validate::kParticles, "--particles");
  const int at_once = a.concurrency.worker_count();
  dem::resources::require_fits(dem::resources::estimate_run(s.genesis, at_once), a.force, "calibrate-properties");
  s.tensile_test = *calib::parse_lab_test(a.tensile_test);
  s.backend = *calib::parse_backend(a.backend);
  calib::PropertyTargets& t = o.targets;
  if (given("--target-e-gpa")) t.young_modulus_pa = positive(a.target_e_gpa, "--target-e-gpa") * kGPa;
  if (given("--target-poisson")) t.poisson_ratio = positive(a.target_poisson, "--target-poisson");
  if (given("--target-ucs-mpa")) t.ucs_pa = positive(a.target_ucs_mpa, "--target-ucs-mpa") * kMPa;
  if (given("--target-tensile-mpa")) t.tensile_pa = positive(a.target_tensile_mpa, "--target-tensile-mpa") * kMPa;
  if (!t.young_modulus_pa && !t.poisson_ratio && !t.ucs_pa && !t.tensile_pa)
    throw dem::InputError("give at least one target: --target-e-gpa, --target-poisson, --target-ucs-mpa, --target-tensile-mpa");
  t.young_tolerance = a.e_tol;
  t.poisson_tolerance = a.poisson_tol;
  t.strength_tolerance = a.strength_tol;
  o.max_evaluations = a.max_evals;
  // Start micro-parameters: the defaults (README "Default micro-parameters"), the flags, and the
  // bond strength from the estimator (Gyurko & Nemes Table 3) at the target UCS (or the mix's fc).
  dem::MaterialParams& m = s.material;
  a.bond_model.apply(m);  // the model first: the start strengths below go to it
  if (given("--start-modulus-gpa")) m = calib::set_parameter(m, calib::CalibratedParameter::Modulus, positive(a.start_modulus_gpa, "--start-modulus-gpa") * kGPa);
  if (given("--start-stiffness-ratio"))
    m = calib::set_parameter(m, calib::CalibratedParameter::StiffnessRatio, positive(a.start_stiffness_ratio, "--start-stiffness-ratio"));
  const bool fj = m.bond_model == dem::bond::BondModelKind::FlatJoint;
  const double ratio = given("--start-cohesion-ratio") ? positive(a.start_cohesion_ratio, "--start-cohesion-ratio")
                       : fj ? m.flat_joint.cohesion_pa / m.flat_joint.tensile_strength_pa
                            : m.bond.cohesion_pa / m.bond.tensile_strength_pa;
  double sigma = 0.0;
  if (a.start_strength == "estimator") {
    sigma = estimator::predict_pb_pa(estimator::kPaperTable3, {mix.aggregate, mix.grading, mix.density_kg_m3, t.ucs_pa.value_or(mix.fc_pa)});
  } else {
    try {
      sigma = positive(std::stod(a.start_strength), "--start-pb-strength-mpa") * kMPa;
    } catch (const std::logic_error&) {
      throw dem::InputError("--start-pb-strength-mpa: '" + a.start_strength + "' is not 'estimator' or a number in MPa");
    }
  }
  m = calib::set_parameter(m, calib::CalibratedParameter::TensileStrength, sigma);
  m = calib::set_parameter(m, calib::CalibratedParameter::Cohesion, ratio * sigma);
  a.bond_model.apply(m);  // explicit --fj-* strengths win over the start strength
  if (s.backend == calib::Backend::StandIn) s.standin = calib::standin_for_mix(mix, sigma);
  if (const auto problems = o.validate(); !problems.empty()) {
    std::string msg;
    for (const auto& p : problems) msg += (msg.empty() ? "" : "; ") + p;
    throw dem::InputError(msg);
  }
  if (!a.h5.empty()) dem::h5::AtomicPath probe(a.h5);  // fail early on an unwritable output
  const auto out_dir = a.h5.empty() ? std::filesystem::path(".") : std::filesystem::path(a.h5).parent_path();
  s.cache_dir = a.cache_dir.empty() ? (out_dir.empty() ? std::filesystem::path(".") : out_dir) / ".demcal_cache"
                                    : std::filesystem::path(a.cache_dir);

  std::mutex err;
  o.on_run = [&](const calib::StageSpec& st, std::size_t k, const calib::UcsOutcome& r) {
    std::lock_guard lock(err);
    std::cerr << "  [" << st.name << "] " << calib::to_string(r.test) << " run " << k + 1 << "/" << s.seeds << ": "
              << (r.ok ? "strength " + fixed(r.peak_stress_pa / kMPa, 3) + " MPa" : "failed: " + r.message) << " ("
              << fixed(r.wall_seconds, 1) << " s)" << std::endl;
  };
  o.on_evaluation = [&](const calib::PropertyEvaluation& e, const calib::StageSpec& st) {
    std::lock_guard lock(err);
    std::cerr << "[" << mix.name << "] " << st.name << " evaluation " << e.index << " (" << e.step << "):";
    for (std::size_t j = 0; j < st.parameters.size(); ++j)
      std::cerr << " " << calib::to_string(st.parameters[j]) << " " << calib::show(st.parameters[j], e.parameters[j]);
    std::cerr << " ->";
    for (std::size_t i = 0; i < st.properties.size(); ++i)
      std::cerr << " " << calib::to_string(st.properties[i]) << " " << calib::show(st.properties[i], e.value(st.properties[i])) << " ("
                << pct(e.rel_errors[i], calib::kSignedPercent) << ")";
    std::cerr << ", " << e.ok_runs << "/" << e.runs << " runs ok, " << fixed(e.wall_seconds, 1) << " s"
              << (e.within_tolerance ? "  within tolerance" : "") << std::endl;
  };
  const calib::PropertyCalibrationResult r = calib::calibrate_properties(o, executor);
  if (!a.h5.empty()) calib::write_properties_h5(a.h5, r, a.command_line);

  if (a.json)
    print_json(calib::properties_report_json(
        r, {a.tensile_test, s.seeds,
            given("--particles") ? std::to_string(static_cast<long long>(a.particles)) + " particles" : a.resolution,
            a.backend, a.h5}));
  else
    std::cout << calib::properties_report_text(r);
  return r.converged ? 0 : 3;
}

}  // namespace

void add_calibrate_properties_command(CLI::App& app, CommandContext& ctx) {
  auto a = std::make_shared<PropertyArgs>();
  auto* cmd = app.add_subcommand("calibrate-properties",
                                 "Calibrate E_bar, kn/ks to E, nu (stiffness first), then sigma_c, c to UCS and tensile strength");
  cmd->add_option("--mix", a->mix, "mix name, e.g. \"Gravel A\"")->required();
  add_data_option(cmd, a->csv, "mix table CSV (default: bundled datasets/no_fines_concrete.csv)", DataAlias::CsvFlag);
  cmd->add_option("--target-e-gpa", a->target_e_gpa, "target Young's modulus [GPa] (moves E_c = E_bar)");
  cmd->add_option("--target-poisson", a->target_poisson, "target Poisson's ratio (moves kn/ks of contacts and bonds)");
  cmd->add_option("--target-ucs-mpa", a->target_ucs_mpa, "target compressive strength [MPa]");
  cmd->add_option("--target-tensile-mpa", a->target_tensile_mpa,
                  "target tensile strength [MPa] (with --target-ucs-mpa: sigma_c and c move separately)");
  cmd->add_option("--tensile-test", a->tensile_test, "tension (direct, default: same packings as the UCS) or brazilian (disc D x D/2)")
      ->check(CLI::IsMember({"tension", "brazilian"}));
  cmd->add_option("--e-tol", a->e_tol, "relative tolerance on E (default 0.02)");
  cmd->add_option("--poisson-tol", a->poisson_tol, "relative tolerance on nu (default 0.05)");
  cmd->add_option("--strength-tol", a->strength_tol, "relative tolerance on the strengths (default 0.02)");
  cmd->add_option("--start-modulus-gpa", a->start_modulus_gpa, "start E_c = E_bar [GPa] (default 30)");
  cmd->add_option("--start-stiffness-ratio", a->start_stiffness_ratio, "start kn/ks (default 2)");
  cmd->add_option("--start-pb-strength-mpa", a->start_strength,
                  "start sigma_c [MPa], or 'estimator' (default: Gyurko & Nemes Table 3 at the target UCS or the mix's fc)");
  cmd->add_option("--start-cohesion-ratio", a->start_cohesion_ratio, "start c / sigma_c (default 0.85)");
  cmd->add_option("--seeds", a->seeds, "packings per test and evaluation (default 3)")->check(CLI::Range(1, 1000));
  cmd->add_option("--first-seed", a->first_seed, "first packing seed (default 1)")->check(seed_check());
  cmd->add_option("--resolution", a->resolution, "coarse|normal|fine")->check(CLI::IsMember({"coarse", "normal", "fine"}));
  cmd->add_option("--particles", a->particles, "particle count of the UCS specimen (overrides --resolution)");
  cmd->add_option("--size-mm", a->size_mm, "cube edge in mm (default 150)");
  cmd->add_option("--max-evals", a->max_evals, "evaluation budget per stage (default 12)")->check(CLI::Range(1, 1000));
  cmd->add_option("--backend", a->backend, "dem (default) or standin (a cheap known law, for demonstrations and tests)")
      ->check(CLI::IsMember({"dem", "standin"}));
  cmd->add_option("--cache-dir", a->cache_dir, "packing cache folder (default: .demcal_cache next to the output)");
  a->concurrency.add_to(cmd);
  cmd->add_flag("--force", a->force, "run even when the memory estimate exceeds this machine's free memory");
  cmd->add_option("--h5", a->h5, "write the record (demcal/properties/1) to this HDF5 file");
  a->bond_model.add_to(cmd);
  cmd->add_flag("--json", a->json, "print exactly one JSON object to stdout");
  a->executor.add_to(cmd);
  cmd->callback([a, cmd, &ctx] {
    a->command_line = "demcal calibrate-properties";
    for (const CLI::Option* opt : cmd->get_options()) {
      if (opt->count() == 0 || opt->get_name() == "--help") continue;
      a->command_line += " " + opt->get_name();
      for (const auto& v : opt->results()) a->command_line += " \"" + v + "\"";
    }
    const auto executor = a->executor.make(a->concurrency.worker_count(), a->concurrency.threads_per_run());
    ctx.exit_code = run(*a, cmd, *executor);
  });
}

}  // namespace demcal::cli
