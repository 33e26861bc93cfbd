// SPDX-License-Identifier: MIT
#pragma once
/// One virtual lab run as plain data: the unit of work every calibration loop hands to an Executor
/// (executor.hpp): any lab test of the registry (`test`, dem/lab/registry.hpp), usually a uniaxial
/// compression (UCS) run; the multi-property calibration (properties.hpp) also runs Brazilian,
/// tension and bending tasks (the old names UcsTask, UcsOutcome, run_ucs_task are aliases). A task
/// names the mix, the packing seed, the genesis options, the material (with the trial
/// micro-parameters already set) and the loading options; it carries no closures, so it can be serialised (to_json/from_json below) and run in another process (an MPI executor
/// later) with the same result.
///
/// Packing reuse: the genesis of a packing depends only on the grading and GenesisOptions (not on
/// bond strengths or density), so run_lab_task() looks the packing up in `cache_dir` by
/// dem::packing_key() and generates and stores it only when it is missing (dem::io::packing_io).
/// A genesis that fails (dem::RunError) is recorded next to it (`<file>.failed`, the message) and
/// not retried by later runs: genesis is deterministic, so it would fail again.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dem/genesis.hpp"
#include "dem/lab/lab_options.hpp"
#include "dem/lab/registry.hpp"
#include "dem/material.hpp"
#include "dem/mix.hpp"

namespace calib {

/// Which model turns a task into a peak stress.
enum class Backend {
  Dem,     ///< dem::generate_packing + dem::lab::run_uniaxial
  StandIn  ///< StandInLaw: a cheap deterministic strength law, for tests and demonstrations
};
[[nodiscard]] std::optional<Backend> parse_backend(std::string_view s);  ///< dem|standin
[[nodiscard]] std::string_view to_string(Backend b);

/// Which virtual lab test a task runs; its outcome's peak_stress_pa is that test's strength. The
/// list of tests, their names and shapes: dem/lab/registry.hpp (parse_lab_test and to_string too).
using LabTest = dem::lab::LabTest;
using dem::lab::parse_lab_test;  ///< uniaxial|brazilian|tension|bending
using dem::lab::to_string;

/// Cheap deterministic stand-in for the DEM with a known monotone law (rho = c / sigma_c, kappa =
/// bond kn/ks, E_bar = bond effective modulus):
///   UCS     = reference_peak_pa    * (sigma_c / reference_bond_pa)^exponent * (rho / reference_cohesion_ratio)^cohesion_exponent
///   sigma_t = reference_tensile_pa * (sigma_c / reference_bond_pa)^exponent * (rho / reference_cohesion_ratio)^tensile_cohesion_exponent
///   E       = reference_young_pa   * (E_bar / reference_modulus_pa) * (kappa / reference_stiffness_ratio)^young_ratio_exponent
///   nu      = reference_poisson    * (kappa / reference_stiffness_ratio)^poisson_ratio_exponent
/// each times (1 + packing_spread * u), where u in [-1, 1] is a fixed function of the (synthetic)
/// packing, so each seed has its own strength, as random packings do. exponent 1 would be the exact
/// proportionality of a bonded model; the default 0.92 keeps the ratio update from being exact so
/// the loop has work to do. The signs and rough sizes of the other exponents are our DEM's at
/// coarse resolution (docs/validation.md, "Multi-property calibration"); with c / sigma_c at its
/// reference (the default material) the UCS law is the one-parameter law of the bond calibration.
/// Its "genesis" makes a small random packing (deterministic in the seed) that goes through the
/// same cache as a real one, under a key of its own.
struct StandInLaw {
  double reference_bond_pa = 30e6;   ///< sigma_pb at which the mean peak (u = 0) is reference_peak_pa
  double reference_peak_pa = 40e6;
  double exponent = 0.92;            ///< d ln(peak) / d ln(sigma_pb), > 0
  double packing_spread = 0.04;      ///< half-width of the per-packing factor, in [0, 0.5]
  double reference_cohesion_ratio = 0.85;    ///< c / sigma_c of the reference (dem::ParallelBondParams default)
  double cohesion_exponent = 0.45;           ///< d ln(UCS) / d ln(c / sigma_c) at fixed sigma_c
  double reference_tensile_pa = 12e6;        ///< tensile strength at the reference bond strength
  double tensile_cohesion_exponent = 0.05;   ///< d ln(sigma_t) / d ln(c / sigma_c)
  double reference_modulus_pa = 30e9;        ///< E_bar (= E_c) of the reference
  double reference_stiffness_ratio = 2.0;    ///< kn/ks of the reference
  double reference_young_pa = 28e9;          ///< Young's modulus at the reference stiffness
  double young_ratio_exponent = -0.25;       ///< d ln(E) / d ln(kn/ks)
  double reference_poisson = 0.16;           ///< Poisson's ratio at the reference kn/ks
  double poisson_ratio_exponent = 0.6;       ///< d ln(nu) / d ln(kn/ks)
  /// d ln(nu) / d ln(sigma_c / reference_bond_pa): 0 for the parallel bond; negative models a material
  /// whose bonds crack before the peak, so nu rises as the bonds weaken (the flat joint's +21.8 % nu in
  /// its strength stage, docs/validation/flat_joint.md): a strength stage that moves nu.
  double poisson_strength_exponent = 0.0;
  /// d ln(nu) / d ln((c / sigma_c) / reference_cohesion_ratio) and d ln(UCS) / d ln((kn/ks) /
  /// reference_stiffness_ratio): 0 for the parallel bond. The coarse Light N flat joint measured about
  /// +0.56 and -0.61 (docs/validation/flat_joint.md): the couplings that make stiffness and strength
  /// stages taken in turn move each other's targets further each round (calibrate_properties' joint stage).
  double poisson_cohesion_exponent = 0.0;
  double ucs_stiffness_exponent = 0.0;
  double fail_below_pa = 0.0;        ///< runs with sigma_pb below this report ok = false (failure tests)
  std::uint64_t fail_genesis_seed = 0;  ///< this packing seed's genesis fails (RunError); 0: none
  double delay_s = 0.0;              ///< sleep per run (interruption tests), >= 0
  int particles = 16;                ///< size of the synthetic packing, >= 1
  [[nodiscard]] std::vector<std::string> validate() const;
};

/// The stand-in for a mix: its truth is the mix's published calibrated sigma_pb ([GyurkoNemes2018] Table 2)
/// at the measured strength, i.e. reference_bond_pa = mix.pb_strength_pa (else `fallback_pb_pa`),
/// reference_peak_pa = mix.fc_pa.
[[nodiscard]] StandInLaw standin_for_mix(const dem::Mix& mix, double fallback_pb_pa);

/// The options of every test are the base (LabOptionsSet: `uniaxial`, `brazilian`, `tension`,
/// `bending`, ...; dem/lab/lab_options.hpp); `test` says which one runs.
struct LabTask : dem::lab::LabOptionsSet {
  std::string mix;                            ///< name (labels and cache file names)
  std::vector<dem::SieveFraction> fractions;  ///< grading
  double density_kg_m3 = 0.0;                 ///< measured bulk density
  dem::GenesisOptions genesis;                ///< seed = packing seed; `progress` must be empty
  dem::MaterialParams material;               ///< bond strength of this trial already set
  LabTest test = LabTest::Uniaxial;           ///< which test runs (and which options of the base apply)
  std::filesystem::path cache_dir;            ///< packing cache; empty: no cache (genesis every run)
  Backend backend = Backend::Dem;
  StandInLaw standin;                         ///< used when backend == StandIn
};

/// A task of `mix` (name, grading, bulk density), everything else at its default: the prototype of a batch.
[[nodiscard]] LabTask task_for_mix(const dem::Mix& mix);

/// The `count` tasks of one batch from a prototype: task k runs packing seed = bond seed =
/// first_seed + k (for every lab test's options), with one DEM thread and no progress callbacks
/// (the executor sets the threads).
[[nodiscard]] std::vector<LabTask> seeded_tasks(const LabTask& prototype, std::uint64_t first_seed, std::size_t count);

/// What every batch of a mix needs, each problem naming its field: a grading, a bulk density > 0,
/// 1-1000 seeds, a valid material, a specimen of positive size and >= 2 target particles.
[[nodiscard]] std::vector<std::string> batch_problems(const dem::Mix& mix, std::size_t seeds,
                                                      const dem::MaterialParams& material,
                                                      const dem::GenesisOptions& genesis);

/// What one run produced. A failure (diverged run, failed genesis, unreadable cache) is data:
/// ok = false and a message, never an exception (STYLE §7).
/// Most curve points an outcome carries (LabOutcome::curve_x).
inline constexpr std::size_t kOutcomeCurvePoints = 200;

struct LabOutcome {
  bool ok = false;
  std::string message;                 ///< why it failed; or a warning (e.g. cache not writable)
  LabTest test = LabTest::Uniaxial;    ///< the test that ran
  double peak_stress_pa = 0.0;         ///< the test's strength: compressive (uniaxial), tensile sigma_t or flexural
  bool peak_found = false;             ///< stopped after a clear peak (not at max strain)
  double strain_at_peak = 0.0;         ///< axial strain; tension: grip opening / gauge; Brazilian: closure / D
  double young_modulus_pa = 0.0;       ///< uniaxial and direct tension (0 for the Brazilian)
  double poisson_ratio = 0.0;          ///< lateral / axial strain slope (uniaxial only)
  std::size_t particles = 0, bonds = 0, broken_tension = 0, broken_shear = 0;
  std::uint64_t steps = 0;
  std::string packing_key;
  bool packing_from_cache = false;     ///< the packing was read from cache_dir (no genesis)
  double genesis_seconds = 0.0;        ///< genesis run by this task (0 on a cache hit)
  double packing_genesis_seconds = 0.0;  ///< what generating this packing took (the saving on a hit)
  double ucs_seconds = 0.0;            ///< the compression test alone
  /// The test's curve, thinned to at most kOutcomeCurvePoints: x = axial strain (uniaxial) or
  /// displacement [m] (Brazilian closure, tension opening), y = the test's stress [Pa]. Empty from
  /// the stand-in backend.
  std::vector<double> curve_x, curve_y;
  double wall_seconds = 0.0;           ///< the whole task
};

/// The cache key of the task's packing: dem::packing_key (DEM) or a stand-in key that cannot
/// collide with it.
[[nodiscard]] std::string task_packing_key(const LabTask& task);

/// Runs one task with `threads` DEM threads (results do not depend on it). A numerical failure of
/// genesis or of the test (dem::RunError, or a run that reports ok = false) is an outcome with
/// ok = false: the calibration penalises that trial. Anything else (an InputError, a
/// ResourceError, std::bad_alloc, a bug) is not a property of the trial and propagates.
[[nodiscard]] LabOutcome run_lab_task(const LabTask& task, int threads = 1);

/// Deprecated names from when a task was a UCS run only (kept so that code outside keeps building).
using UcsTask = LabTask;
using UcsOutcome = LabOutcome;
[[nodiscard]] inline LabOutcome run_ucs_task(const LabTask& task, int threads = 1) { return run_lab_task(task, threads); }

/// JSON text of a task / outcome (all fields), and back; from_json throws dem::InputError on
/// malformed text. The round trip is exact (doubles are written in shortest round-trip form).
[[nodiscard]] std::string to_json(const LabTask& task);
[[nodiscard]] LabTask task_from_json(std::string_view text);
[[nodiscard]] std::string to_json(const LabOutcome& outcome);
[[nodiscard]] LabOutcome outcome_from_json(std::string_view text);

/// Every field of a material, genesis options and uniaxial options as canonical JSON text (used to
/// compare the inputs of a resumed calibration).
[[nodiscard]] std::string canonical_json(const dem::MaterialParams& m);
[[nodiscard]] std::string canonical_json(const dem::GenesisOptions& g);
[[nodiscard]] std::string canonical_json(const dem::lab::UniaxialOptions& u);

}  // namespace calib
