// SPDX-License-Identifier: MIT
#pragma once
/// States of a lab test over its loading, for visualisation (`--snapshots N`): positions,
/// velocities and bond states at N moments from the start of loading to the last step, spread
/// evenly over the curve samples. The test's length is not known in advance (it stops after the
/// peak), so the recorder keeps at most 2N + 1 states while it runs, thinning every other one
/// when it is full, and picks N evenly spaced ones at the end. Deterministic: which states are
/// kept depends only on the number of samples offered.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem/bonds.hpp"
#include "dem/vec3.hpp"

namespace dem {
class System;
}

namespace dem::lab {

struct Snapshot {
  std::uint64_t step = 0;  ///< loading step
  double time_s = 0.0;     ///< simulated time
  std::vector<Vec3> position_m, velocity_mps;
  std::vector<BondStatus> bond_status;
};

/// What every lab result carries for the visualisation of its particles.
struct StateHistory {
  std::vector<Vec3> start_position_m;  ///< at the start of loading (displacements refer to it)
  std::vector<Snapshot> snapshots;     ///< empty without --snapshots; else oldest first
};

class SnapshotRecorder {
 public:
  /// `count` states wanted (0: none is kept, only the start positions).
  explicit SnapshotRecorder(std::size_t count) : count_(count) {}
  /// At the start of loading: keeps the start positions.
  void start(const System& s, StateHistory& history) const;
  /// At a curve sample: keeps the state when its sample index falls on the current stride.
  void offer(const System& s, std::uint64_t step);
  /// After the last step: the final state joins, and `count` evenly spaced states (the first
  /// and the last kept among them) go to `history.snapshots`.
  void finish(const System& s, std::uint64_t step, StateHistory& history);

 private:
  [[nodiscard]] static Snapshot capture(const System& s, std::uint64_t step);
  std::size_t count_ = 0;
  std::uint64_t offered_ = 0;  ///< samples offered so far
  std::uint64_t stride_ = 1;   ///< keep sample i when i % stride_ == 0
  std::vector<std::uint64_t> index_;  ///< sample index of each kept state
  std::vector<Snapshot> kept_;
};

}  // namespace dem::lab
