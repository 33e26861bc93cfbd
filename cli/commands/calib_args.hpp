// SPDX-License-Identifier: MIT
#pragma once
/// Flags shared by `demcal calibrate` and `demcal savings`: how one evaluation is run (seeds,
/// resolution, specimen, backend, cache, threads) and how the search is done (tolerance, method,
/// budget, estimator parameters). Parsing only; the library does the work.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdint>
#include <string>
#include <thread>

#include "calib/calibrate.hpp"
#include "../validators.hpp"
#include "concurrency.hpp"
#include "dem/error.hpp"
#include "dem/resources.hpp"
#include "dem/units.hpp"
#include "estimator/params_io.hpp"
#include "bond_model_args.hpp"
#include "executor_args.hpp"

namespace demcal::cli {

struct CalibArgs {
  std::size_t seeds = 5;
  double tol = 0.02;
  std::string resolution = "coarse";
  double particles = 0.0;   ///< 0: the resolution's count
  double size_mm = 150.0;   ///< cube edge
  std::string backend = "dem";
  std::string method = "cobyla";
  std::size_t max_evals = 20;
  std::string estimator_params;
  std::string cache_dir;
  Concurrency concurrency;
  double standin_delay_s = 0.0;
  double sdev_fraction = 0.0;     ///< bond strength sdev / mean, tensile and cohesion
  std::uint64_t first_seed = 1;   ///< packing (and bond-draw) seeds first_seed .. first_seed + seeds - 1
  bool force = false;             ///< run even when the memory estimate exceeds the machine
  BondModelArgs bond_model;
  ExecutorArgs executor;

  void add_to(CLI::App* cmd) {
    cmd->add_option("--seeds", seeds, "random packings per evaluation (Gyurko & Nemes 2020: 5)")->check(CLI::Range(1, 1000));
    cmd->add_option("--tol", tol, "relative tolerance on the mean peak stress (default 0.02)");
    cmd->add_option("--resolution", resolution, "coarse|normal|fine: 2,000 / 20,000 / 100,000 particles per 150 mm cube")
        ->check(CLI::IsMember({"coarse", "normal", "fine"}));
    cmd->add_option("--particles", particles, "particle count per packing (overrides --resolution; tiny runs)");
    cmd->add_option("--size-mm", size_mm, "cube edge in mm (default 150, as the lab cubes)");
    cmd->add_option("--backend", backend, "dem (default) or standin (a cheap known strength law, for demonstrations)")
        ->check(CLI::IsMember({"dem", "standin"}));
    cmd->add_option("--method", method, "cobyla (NLopt, default), bobyqa (NLopt) or secant")
        ->check(CLI::IsMember({"cobyla", "bobyqa", "secant"}));
    cmd->add_option("--max-evals", max_evals, "evaluation budget per calibration (default 20)")->check(CLI::Range(1, 1000));
    cmd->add_option("--estimator-params", estimator_params,
                    "estimator parameters (JSON from `demcal estimator fit --save` or `demcal savings`); default: "
                    "Gyurko & Nemes Table 3");
    cmd->add_option("--cache-dir", cache_dir, "packing cache folder (default: .demcal_cache next to the output)");
    concurrency.add_to(cmd);
    cmd->add_option("--sdev-fraction", sdev_fraction,
                    "bond strength standard deviation / mean, tensile and cohesion (Nemes & Gyurko, default 0)");
    cmd->add_option("--first-seed", first_seed, "first packing seed: seeds N .. N + K - 1 (default 1)")->check(seed_check());
    cmd->add_flag("--force", force, "run even when the memory estimate exceeds this machine's free memory");
    bond_model.add_to(cmd);
    cmd->add_option("--standin-delay-s", standin_delay_s, "seconds per stand-in run (to demonstrate interruption)")
        ->check(CLI::Range(0.0, 60.0));
    executor.add_to(cmd);
  }

  /// Options with everything but the mix, target, start and history set. InputError on bad values.
  [[nodiscard]] calib::CalibrationOptions options() const {
    calib::CalibrationOptions o;
    if (!(std::isfinite(tol) && tol > 0.0 && tol < 0.5)) throw dem::InputError("--tol " + std::to_string(tol) + ": must be in (0, 0.5)");
    if (!(std::isfinite(size_mm) && size_mm > 0.0)) throw dem::InputError("--size-mm must be > 0");
    if (particles != 0.0 && !(std::isfinite(particles) && particles >= 2.0)) throw dem::InputError("--particles must be >= 2");
    if (!(std::isfinite(sdev_fraction) && sdev_fraction >= 0.0 && sdev_fraction <= 2.0))
      throw dem::InputError("--sdev-fraction " + std::to_string(sdev_fraction) + ": must be in [0, 2]");
    dem::validate::seed_span(first_seed, seeds, "--first-seed");
    o.spec.seeds = seeds;
    o.spec.first_seed = first_seed;
    o.spec.material.bond.tensile_sdev_fraction = o.spec.material.bond.cohesion_sdev_fraction = sdev_fraction;
    o.spec.material.flat_joint.tensile_sdev_fraction = o.spec.material.flat_joint.cohesion_sdev_fraction = sdev_fraction;
    bond_model.apply(o.spec.material);
    o.spec.genesis.resolution = *dem::parse_resolution(resolution);
    o.spec.genesis.geometry.width_m = o.spec.genesis.geometry.height_m = size_mm * dem::units::kMillimetre;
    if (particles > 0.0) o.spec.genesis.target_particles = dem::validate::in_range(particles, dem::validate::kParticles, "--particles");
    if (backend == "dem")  // --threads runs at once, each with its packing in memory
      dem::resources::require_fits(dem::resources::estimate_run(o.spec.genesis, workers()), force, "calibration");
    o.spec.backend = *calib::parse_backend(backend);
    o.spec.standin.delay_s = standin_delay_s;
    o.tolerance = tol;
    o.method = *calib::parse_method(method);
    o.max_evaluations = max_evals;
    if (!estimator_params.empty()) {
      const auto saved = estimator::load_params(estimator_params);
      o.estimator_params = saved.params;
      o.estimator_source = estimator_params;
    }
    return o;
  }

  [[nodiscard]] int workers() const { return concurrency.worker_count(); }
  [[nodiscard]] int threads_per_run() const { return concurrency.threads_per_run(); }

  /// The command's executor (--executor; on an MPI worker rank this never returns).
  [[nodiscard]] std::unique_ptr<calib::Executor> make_executor() const { return executor.make(workers(), threads_per_run()); }
};

/// "[label] evaluation 2: sigma_pb 32.400 MPa -> 40.800 MPa (+0.49 %, target ...), 5/5 runs ok, ..."
/// (defined in calibrate.cpp).
[[nodiscard]] std::string evaluation_line(const std::string& label, const calib::CalibrationProgress& p);

}  // namespace demcal::cli
