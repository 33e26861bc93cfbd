// SPDX-License-Identifier: MIT
#pragma once
/// Flags shared by the virtual-laboratory commands `demcal sweep|sensitivity|convergence`: the mix
/// and its UCS set-up (seeds, resolution, specimen, base micro-parameters), the executor, the
/// output folder, progress. Parsing and validation only; the studies live in calib/study/.
#include <CLI/CLI.hpp>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "../output.hpp"
#include "concurrency.hpp"
#include "bond_model_args.hpp"
#include "calib/study/output.hpp"
#include "calib/study/parameter.hpp"
#include "calib/study/runs.hpp"
#include "calib/study/stats_fields.hpp"
#include "../validators.hpp"
#include "dem/error.hpp"
#include "dem/io/packing_io.hpp"
#include "dem/mix.hpp"
#include "dem/resources.hpp"
#include "dem/schema/json.hpp"
#include "dem/units.hpp"
#include "executor_args.hpp"

namespace demcal::cli {

struct StudyArgs {
  std::string mix, data, resolution = "coarse", out = ".", cache_dir;
  std::size_t seeds = 5;
  std::uint64_t first_seed = 1;
  double particles = 0.0;  ///< 0: the resolution's count
  double size_mm = 150.0;
  double pb_strength_mpa = NAN;
  double strain_rate = NAN;
  std::vector<std::string> set;  ///< NAME=VALUE base overrides
  Concurrency concurrency;  ///< --workers (runs at once), --threads (OpenMP threads per run)
  bool json = false, quiet = false, force = false;
  BondModelArgs bond_model;
  ExecutorArgs executor;

  /// `with_resolution`: false for `convergence` (its levels are the resolutions).
  void add_to(CLI::App* cmd, bool with_resolution = true) {
    cmd->add_option("--mix", mix, "mix name from the table, e.g. \"Gravel A\"")->required();
    cmd->add_option("--data", data, "mix table CSV (default: datasets/no_fines_concrete.csv)");
    cmd->add_option("--seeds", seeds, "random packings per design point (default 5, as Gyurko & Nemes)");
    cmd->add_option("--first-seed", first_seed, "seeds first-seed .. first-seed + seeds - 1 (default 1)")->check(seed_check());
    if (with_resolution) {
      cmd->add_option("--resolution", resolution, "coarse|normal|fine: 2,000 / 20,000 / 100,000 particles per 150 mm cube");
      cmd->add_option("--particles", particles, "particle count per packing (overrides --resolution; tiny runs)");
    }
    cmd->add_option("--size-mm", size_mm, "cube edge in mm (default 150, as the lab cubes)");
    cmd->add_option("--pb-strength-mpa", pb_strength_mpa,
                    "base mean bond tensile strength sigma_pb [MPa] (default: the mix's pb_strength_mpa; cohesion "
                    "0.85 x sigma_pb)");
    cmd->add_option("--strain-rate-per-s", strain_rate, "platen strain rate [1/s] (default 0.5)");
    cmd->add_option("--set", set, "base micro-parameter NAME=VALUE (repeatable), NAME one of: " +
                                      calib::study::parameter_names());
    bond_model.add_to(cmd);
    cmd->add_option("--out", out, "output folder (created if missing; default .)");
    cmd->add_option("--cache-dir", cache_dir, "packing cache folder (default: <out>/.demcal_cache)");
    concurrency.add_to(cmd);
    cmd->add_flag("--json", json, "print exactly one JSON object to stdout");
    cmd->add_flag("--quiet", quiet, "no progress lines on stderr");
    cmd->add_flag("--force", force, "run even when the memory estimate exceeds this machine's free memory");
    executor.add_to(cmd);
  }

  /// The study base (mix, K seeds, genesis, material, loading, cache). InputError naming the flag.
  [[nodiscard]] calib::study::StudyBase base() const {
    calib::study::StudyBase b;
    const dem::MixTable table = dem::load_mix_table(data.empty() ? dem::bundled_mix_table() : std::filesystem::path(data));
    b.mix = table.find(mix);
    if (seeds < 1 || seeds > 1000) throw dem::InputError("--seeds " + std::to_string(seeds) + ": must be in [1, 1000]");
    b.seeds = seeds;
    dem::validate::seed_span(first_seed, seeds, "--first-seed");
    b.first_seed = first_seed;
    const auto r = dem::parse_resolution(resolution);
    if (!r) throw dem::InputError("--resolution '" + resolution + "': not coarse|normal|fine");
    b.genesis.resolution = *r;
    if (!(std::isfinite(size_mm) && size_mm > 0.0)) throw dem::InputError("--size-mm: must be a finite number > 0");
    b.genesis.geometry.width_m = b.genesis.geometry.height_m = size_mm * dem::units::kMillimetre;
    if (particles != 0.0) {
      b.genesis.target_particles = dem::validate::in_range(particles, dem::validate::kParticles, "--particles");
    }
    const int at_once = concurrency.worker_count();
    dem::resources::require_fits(dem::resources::estimate_run(b.genesis, at_once), force, "study");
    double sigma_pa = 0.0;
    if (std::isnan(pb_strength_mpa)) {
      if (!b.mix.pb_strength_pa)
        throw dem::InputError("--pb-strength-mpa: mix \"" + b.mix.name + "\" has no pb_strength_mpa in " +
                              table.source.string() + "; give the base bond strength");
      sigma_pa = *b.mix.pb_strength_pa;
    } else {
      if (!(std::isfinite(pb_strength_mpa) && pb_strength_mpa > 0.0))
        throw dem::InputError("--pb-strength-mpa: must be a finite number > 0");
      sigma_pa = pb_strength_mpa * dem::units::kMPa;
    }
    if (!bond_model.model.empty()) bond_model.apply(b.material);  // the model first: sigma_pb goes to it
    b.material = dem::with_bond_strength(b.material, sigma_pa);
    bond_model.apply(b.material);  // explicit --fj-* strengths win
    for (const auto& kv : set) {
      const auto eq = kv.find('=');
      if (eq == std::string::npos) throw dem::InputError("--set '" + kv + "': expected NAME=VALUE");
      const std::string name = kv.substr(0, eq);
      const auto value = dem::parse_number(kv.substr(eq + 1));
      try {
        const auto& p = calib::study::find_parameter(name);
        if (!value) throw dem::InputError("'" + kv.substr(eq + 1) + "' is not a number");
        b.material = calib::study::with_parameter(b.material, p, *value);
      } catch (const dem::InputError& e) {
        throw dem::InputError("--set " + kv + ": " + e.what());
      }
    }
    if (!std::isnan(strain_rate)) {
      if (!(std::isfinite(strain_rate) && strain_rate > 0.0))
        throw dem::InputError("--strain-rate-per-s: must be a finite number > 0");
      b.uniaxial.strain_rate_per_s = strain_rate;
    }
    b.cache_dir = cache_dir.empty() ? std::filesystem::path(out) / ".demcal_cache" : std::filesystem::path(cache_dir);
    return b;
  }

  /// The output folder, created if missing (InputError naming --out otherwise).
  [[nodiscard]] std::filesystem::path out_dir() const {
    const std::filesystem::path d = out.empty() ? std::filesystem::path(".") : std::filesystem::path(out);
    std::error_code ec;
    std::filesystem::create_directories(d, ec);
    if (ec || !std::filesystem::is_directory(d))
      throw dem::InputError("--out " + d.string() + ": cannot create the folder" + (ec ? " (" + ec.message() + ")" : ""));
    return d;
  }

  /// Checks that every output file can be written, before any run (InputError naming --out).
  static void check_outputs(const calib::study::StudyFiles& files) {
    try {
      files.check_writable();
    } catch (const dem::InputError& e) {
      throw dem::InputError(std::string("--out: ") + e.what());
    }
  }

  [[nodiscard]] int worker_count() const { return concurrency.worker_count(); }
  [[nodiscard]] int threads_per_run() const { return concurrency.threads_per_run(); }

  /// The command's executor (--executor; on an MPI worker rank this never returns).
  [[nodiscard]] std::unique_ptr<calib::Executor> make_executor() const { return executor.make(worker_count(), threads_per_run()); }

  /// One stderr line per finished run unless --quiet.
  [[nodiscard]] calib::study::RunProgress progress(const std::string& command) const {
    if (quiet) return {};
    return [command](const calib::study::RunReport& r) {
      const auto& o = *r.outcome;
      std::cerr << "[" << command << "] run " << r.done << "/" << r.total << " (" << *r.point << ", seed "
                << r.task->genesis.seed << "): "
                << (o.ok ? "peak " + fixed(o.peak_stress_pa / dem::units::kMPa, 3) + " MPa, E " +
                               fixed(o.young_modulus_pa / dem::units::kGPa, 2) + " GPa"
                         : "failed: " + o.message)
                << " (" << fixed(o.wall_seconds, 1) << " s, packing "
                << (o.packing_from_cache ? std::string("from cache") : "generated in " + fixed(o.genesis_seconds, 1) + " s")
                << ")" << std::endl;
    };
  }
};

/// "demcal <command> --flag value ..." from the options the user gave (recorded in the HDF5 file).
inline std::string command_line_of(const CLI::App* cmd) {
  std::string s = "demcal " + cmd->get_name();
  for (const CLI::Option* o : cmd->get_options()) {
    if (o->count() == 0 || o->get_name() == "--help") continue;
    const std::string flag = o->get_name();
    if (o->get_expected_max() == 0) {
      s += " " + flag;
      continue;
    }
    for (const auto& v : o->results()) s += " " + flag + " '" + v + "'";
  }
  return s;
}

/// JSON number or null (NaN/inf).
inline nlohmann::json json_number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

/// The common part of a study's JSON: mix, seeds, resolution, files, timing, runs.
inline nlohmann::json study_json(const std::string& command, const calib::study::StudyBase& b,
                                 const calib::study::StudyFiles& files, std::size_t runs, std::size_t failed,
                                 std::size_t packings_generated, double wall_seconds) {
  nlohmann::json files_j = {{"csv", files.csv.string()}, {"h5", files.h5.string()}, {"png", files.png.string()}};
  if (!files.extra_csv.empty()) files_j["ranked_csv"] = files.extra_csv.string();
  return {{"command", command},
          {"mix", b.mix.name},
          {"seeds", b.seeds},
          {"first_seed", b.first_seed},
          {"resolution", std::string(dem::to_string(b.genesis.resolution))},
          {"target_particles", b.genesis.target_particles ? json_number(*b.genesis.target_particles) : nlohmann::json(nullptr)},
          {"pb_strength_mpa", b.material.bond.tensile_strength_pa / dem::units::kMPa},
          {"ucs_runs", runs},
          {"failed_runs", failed},
          {"packings_generated", packings_generated},
          {"wall_seconds", wall_seconds},
          {"files", files_j}};
}

/// Columns of a PointStats as JSON (point_stats_fields(): display keys and units, MPa, GPa): NaN is
/// null, and so is a standard deviation below two ok runs (NaN there).
inline nlohmann::json stats_json(const calib::study::StatsColumns& cols, const calib::study::PointStats& s) {
  nlohmann::json j = nlohmann::json::object();
  dem::schema::to_display_json(dem::schema::Table<calib::study::PointStats>(cols), s, j);
  return j;
}

/// The per-point numbers of a PointStats as JSON (MPa, GPa), with the per-seed peaks.
inline nlohmann::json point_json(const calib::study::PointStats& s, const std::vector<calib::UcsOutcome>& runs) {
  static const calib::study::StatsColumns cols = calib::study::stats_columns(  // the keys of issue 6
      {"mean_peak_pa", "sdev_peak_pa", "mean_strain_at_peak", "mean_young_modulus_pa", "sdev_young_modulus_pa",
       "mean_poisson_ratio", "tension_fraction", "ok_runs"});
  nlohmann::json peaks = nlohmann::json::array();
  for (const auto& r : runs) peaks.push_back(r.ok ? json_number(r.peak_stress_pa / dem::units::kMPa) : nlohmann::json(nullptr));
  nlohmann::json j = stats_json(cols, s);
  j["peak_stress_mpa_per_seed"] = peaks;
  return j;
}

}  // namespace demcal::cli
