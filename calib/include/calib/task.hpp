// SPDX-License-Identifier: MIT
#pragma once
/// One virtual uniaxial compression (UCS) run as plain data: the unit of work every calibration
/// loop hands to an Executor (executor.hpp). A task names the mix, the packing seed, the genesis
/// options, the material (with the trial bond strength already set) and the loading options; it
/// carries no closures, so it can be serialised (to_json/from_json below) and run in another
/// process (an MPI executor later) with the same result.
///
/// Packing reuse: the genesis of a packing depends only on the grading and GenesisOptions (not on
/// bond strengths or density), so run_ucs_task() looks the packing up in `cache_dir` by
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
#include "dem/lab/uniaxial.hpp"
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

/// Cheap deterministic stand-in for the DEM with a known monotone strength law:
///   peak = reference_peak_pa * (sigma_pb / reference_bond_pa)^exponent * (1 + packing_spread * u)
/// where u in [-1, 1] is a fixed function of the (synthetic) packing, so each seed has its own
/// strength, as random packings do. exponent 1 would be the exact proportionality of a bonded
/// model; the default 0.92 keeps the ratio update from being exact so the loop has work to do.
/// Its "genesis" makes a small random packing (deterministic in the seed) that goes through the
/// same cache as a real one, under a key of its own.
struct StandInLaw {
  double reference_bond_pa = 30e6;   ///< sigma_pb at which the mean peak (u = 0) is reference_peak_pa
  double reference_peak_pa = 40e6;
  double exponent = 0.92;            ///< d ln(peak) / d ln(sigma_pb), > 0
  double packing_spread = 0.04;      ///< half-width of the per-packing factor, in [0, 0.5]
  double fail_below_pa = 0.0;        ///< runs with sigma_pb below this report ok = false (failure tests)
  std::uint64_t fail_genesis_seed = 0;  ///< this packing seed's genesis fails (RunError); 0: none
  double delay_s = 0.0;              ///< sleep per run (interruption tests), >= 0
  int particles = 16;                ///< size of the synthetic packing, >= 1
  [[nodiscard]] std::vector<std::string> validate() const;
};

/// The stand-in for a mix: its truth is the mix's published calibrated sigma_pb (seed 000 Table 2)
/// at the measured strength, i.e. reference_bond_pa = mix.pb_strength_pa (else `fallback_pb_pa`),
/// reference_peak_pa = mix.fc_pa.
[[nodiscard]] StandInLaw standin_for_mix(const dem::Mix& mix, double fallback_pb_pa);

struct UcsTask {
  std::string mix;                            ///< name (labels and cache file names)
  std::vector<dem::SieveFraction> fractions;  ///< grading
  double density_kg_m3 = 0.0;                 ///< measured bulk density
  dem::GenesisOptions genesis;                ///< seed = packing seed; `progress` must be empty
  dem::MaterialParams material;               ///< bond strength of this trial already set
  dem::lab::UniaxialOptions uniaxial;         ///< `progress` must be empty; `threads` is set by the executor
  std::filesystem::path cache_dir;            ///< packing cache; empty: no cache (genesis every run)
  Backend backend = Backend::Dem;
  StandInLaw standin;                         ///< used when backend == StandIn
};

/// What one run produced. A failure (diverged run, failed genesis, unreadable cache) is data:
/// ok = false and a message, never an exception (STYLE §7).
struct UcsOutcome {
  bool ok = false;
  std::string message;                 ///< why it failed; or a warning (e.g. cache not writable)
  double peak_stress_pa = 0.0;         ///< simulated compressive strength
  bool peak_found = false;             ///< stopped after a clear peak (not at max strain)
  double strain_at_peak = 0.0;
  double young_modulus_pa = 0.0;
  double poisson_ratio = 0.0;          ///< lateral / axial strain slope (dem::lab::UniaxialResult)
  std::size_t particles = 0, bonds = 0, broken_tension = 0, broken_shear = 0;
  std::uint64_t steps = 0;
  std::string packing_key;
  bool packing_from_cache = false;     ///< the packing was read from cache_dir (no genesis)
  double genesis_seconds = 0.0;        ///< genesis run by this task (0 on a cache hit)
  double packing_genesis_seconds = 0.0;  ///< what generating this packing took (the saving on a hit)
  double ucs_seconds = 0.0;            ///< the compression test alone
  double wall_seconds = 0.0;           ///< the whole task
};

/// The cache key of the task's packing: dem::packing_key (DEM) or a stand-in key that cannot
/// collide with it.
[[nodiscard]] std::string task_packing_key(const UcsTask& task);

/// Runs one task with `threads` DEM threads (results do not depend on it). Never throws.
[[nodiscard]] UcsOutcome run_ucs_task(const UcsTask& task, int threads = 1) noexcept;

/// JSON text of a task / outcome (all fields), and back; from_json throws dem::InputError on
/// malformed text. The round trip is exact (doubles are written in shortest round-trip form).
[[nodiscard]] std::string to_json(const UcsTask& task);
[[nodiscard]] UcsTask task_from_json(std::string_view text);
[[nodiscard]] std::string to_json(const UcsOutcome& outcome);
[[nodiscard]] UcsOutcome outcome_from_json(std::string_view text);

/// Every field of a material, genesis options and uniaxial options as canonical JSON text (used to
/// compare the inputs of a resumed calibration).
[[nodiscard]] std::string canonical_json(const dem::MaterialParams& m);
[[nodiscard]] std::string canonical_json(const dem::GenesisOptions& g);
[[nodiscard]] std::string canonical_json(const dem::lab::UniaxialOptions& u);

}  // namespace calib
