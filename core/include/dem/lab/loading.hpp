// SPDX-License-Identifier: MIT
#pragma once
/// The loading driver every virtual lab test runs on (uniaxial, Brazilian, direct tension, bending):
/// time step, relaxation of the specimen, the step / sample / peak / stop loop, curve samples,
/// measurement-sphere profile at the peak, snapshots and the final state. A test supplies only what
/// is its own, as a LoadingProbe: how it loads the specimen, what it reads after each step, what a
/// curve point holds, and when it has failed (its stop rule).
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "dem/bonds.hpp"
#include "dem/lab/load_curve.hpp"
#include "dem/lab/measurement.hpp"
#include "dem/lab/snapshots.hpp"
#include "dem/vec3.hpp"

namespace dem {
class System;
}

namespace dem::lab {

/// Options every lab test has (each test's options add their loading rate, stop fraction and limits).
struct LoadingOptions {
  double time_step_safety = 0.5;        ///< dt = safety * critical time step
  std::uint64_t sample_every_steps = 20;  ///< a curve point every this many loading steps (and at step 1)
  std::uint64_t bond_seed = 1;          ///< per-bond strength draw
  int threads = 0;                      ///< 0 = all available
  bool keep_final_state = true;
  std::size_t snapshots = 0;  ///< states kept over the loading (lab/snapshots.hpp); needs keep_final_state
  int measure_spheres = 0;    ///< spheres for the stress profile at the peak (0 = none); where: each test's header
};

/// How a lab test ended.
enum class LoadingStatus {
  PeakFound,  ///< stopped by the test's stop rule after a clear peak
  NoPeak,     ///< reached the loading limit first (the message says which)
  Failed      ///< the run diverged (the message names the stage and the likely cause)
};
[[nodiscard]] std::string_view to_string(LoadingStatus s);  ///< "peak found" | "no peak" | "failed"

/// What every lab test's result carries (each test's result adds its own measurements and curve).
struct LoadingSummary {
  bool ok = true;           ///< false: the run diverged (message says why)
  bool peak_found = false;  ///< stopped after a clear peak (not at the loading limit)
  std::string message;      ///< why it failed, or the warnings of a run that did not find its peak
  std::size_t particles = 0, bonds = 0, broken_tension = 0, broken_shear = 0;
  std::uint64_t steps = 0;        ///< loading steps (after the relaxation)
  std::uint64_t relax_steps = 0;
  double dt_s = 0.0;
  double wall_seconds = 0.0;
  int threads = 1;
  std::vector<BreakEvent> breaks;
  StressProfile profile;  ///< measurement spheres at the sample with the largest load (empty without measure_spheres)
  std::vector<Vec3> final_position_m, final_velocity_mps;
  std::vector<double> radius_m;
  std::vector<std::array<std::uint32_t, 2>> bond_ends;
  std::vector<BondStatus> bond_status;
  StateHistory states;  ///< start positions and --snapshots states (with keep_final_state)

  [[nodiscard]] LoadingStatus status() const {
    return !ok ? LoadingStatus::Failed : (peak_found ? LoadingStatus::PeakFound : LoadingStatus::NoPeak);
  }
  /// Appends a warning to the message ("; " between two).
  void warn(const std::string& text) { message += (message.empty() ? "" : "; ") + text; }
};

/// The loop's state as a probe sees it.
struct LoadingState {
  std::uint64_t step = 0;       ///< loading step k (1 for the first)
  double peak = 0.0;            ///< largest reading.load so far among the readings that count
  std::size_t peak_sample = 0;  ///< index of the last curve point whose load was >= the peak (0 before any)
  bool peak_sampled = false;    ///< peak_sample names such a point
  bool sampled = false;         ///< this step was a curve sample
};

/// What a test's loading starts with.
struct LoadingStart {
  std::uint64_t max_steps = 0;                ///< the loading limit (the test's max strain / travel)
  std::vector<MeasurementSphere> spheres;     ///< of the stress profile at the peak (empty: none)
};

/// One reading after a loading step.
struct LoadingReading {
  double load = 0.0;        ///< the test's load measure: its peak is the strength (stress or force)
  double profile_load_n = 0.0;  ///< the force the stress profile is labelled with (PeakProfileTracker)
  bool counts = true;       ///< false: not a candidate for the peak (bending: the supports do not carry it yet)
};

/// What a lab test tells the driver. The driver calls, in order: start() once after the
/// relaxation; then for each loading step k = 1, 2, ...: before_step(k), System::step(), read(k),
/// on_new_peak() when the reading is a new peak, record(k) at a sample (k % sample_every_steps == 0
/// or k == 1), progress() at a sample with k % 500 == 0, and stop() (the test's stop rule). When the
/// run ends by the stop rule (or by the limit, with record_at_limit()) on a step that was no sample,
/// record() is called once more: the point that stopped the test is the curve's last.
class LoadingProbe {
 public:
  virtual ~LoadingProbe() = default;
  /// Sets the loading (platen, roller or grip velocities) after the relaxation (s.dt_s is set);
  /// returns the step limit and the measurement spheres.
  virtual LoadingStart start(System& s) = 0;
  /// Before each loading step (a speed ramp sets the velocities here).
  virtual void before_step(System& /*s*/, std::uint64_t /*k*/) {}
  /// After each loading step: the reading (cache what record() and stop() need).
  virtual LoadingReading read(const System& s, std::uint64_t k) = 0;
  /// The last reading is a new peak: keep what the test reports at the peak.
  virtual void on_new_peak(const System& /*s*/) {}
  /// Appends the curve point of the last reading; returns the number of curve points.
  virtual std::size_t record(const System& s, std::uint64_t k) = 0;
  /// At a sample every 500 steps.
  virtual void progress(const LoadingState& /*state*/) {}
  /// The stop rule: true when the test has failed (after its peak).
  [[nodiscard]] virtual bool stop(const System& s, const LoadingState& state) = 0;
  /// True: when the loading limit ends the run, the last reading joins the curve if it was no sample.
  [[nodiscard]] virtual bool record_at_limit() const { return true; }
};

/// The usual stop rule: a clear peak (> 10 x max(first reading, floor); a first reading of the
/// other sign must be exceeded in size, and 10 x floor) and the load now below
/// fraction x peak; with `needs_breaks` only once a bond has broken (a drop without a break is a
/// platen losing a contact or an oscillation, not the post-peak).
struct PeakDropRule {
  double fraction = 0.7;
  double floor = 1.0;
  bool needs_breaks = false;
  [[nodiscard]] bool operator()(double peak, double first, double load, bool broken) const;
};

/// Runs a lab test on a prepared specimen `s` (particles, bonds, walls of the test): sets the time
/// step from options.time_step_safety, fills particles, bonds, dt_s and threads, relaxes the specimen
/// (relax_specimen, lab/uniaxial.hpp), hands over to the probe, loops until the stop rule or the
/// probe's max_steps, and fills steps, relax_steps, the break counts and events, the profile, the snapshots and
/// (with keep_final_state) the final state. A diverged run sets ok = false and the message
/// "<name> test (<stage>): <cause>". `out.peak_found` says whether the stop rule ended it.
/// Returns the loop's final state (peak, peak_sample).
LoadingState run_loading(System& s, std::string_view name, const LoadingOptions& options, LoadingProbe& probe,
                         LoadingSummary& out);

/// For the tests with a LoadPoint curve (Brazilian, direct tension): appends `point` with the bond
/// counts of `s` to `curve` and returns the curve's size; the progress report of the last reading.
std::size_t record_load_point(const System& s, LoadPoint point, std::vector<LoadPoint>& curve);
[[nodiscard]] LoadProgress load_progress(const LoadPoint& last, const LoadPoint& sample, const LoadingState& state);

/// Seconds since t0 (each test's wall_seconds covers its own preparation too).
[[nodiscard]] inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace dem::lab
