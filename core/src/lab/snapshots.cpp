// SPDX-License-Identifier: MIT
#include "dem/lab/snapshots.hpp"

#include <cmath>

#include "dem/system.hpp"

namespace dem::lab {

Snapshot SnapshotRecorder::capture(const System& s, std::uint64_t step) {
  return Snapshot{step, s.time_s, s.particles.position_m, s.particles.velocity_mps, s.bonds.status};
}

void SnapshotRecorder::start(const System& s, StateHistory& history) const {
  history.start_position_m = s.particles.position_m;
}

void SnapshotRecorder::offer(const System& s, std::uint64_t step) {
  if (count_ == 0) return;
  const std::uint64_t i = offered_++;
  if (i % stride_ != 0) return;
  index_.push_back(i);
  kept_.push_back(capture(s, step));
  if (kept_.size() <= 2 * count_) return;
  stride_ *= 2;  // full: keep every other state
  std::size_t w = 0;
  for (std::size_t r = 0; r < kept_.size(); ++r) {
    if (index_[r] % stride_ != 0) continue;
    if (w != r) {  // no self-move: it would empty the vectors
      index_[w] = index_[r];
      kept_[w] = std::move(kept_[r]);
    }
    ++w;
  }
  index_.resize(w);
  kept_.resize(w);
}

void SnapshotRecorder::finish(const System& s, std::uint64_t step, StateHistory& history) {
  if (count_ == 0) return;
  if (kept_.empty() || kept_.back().step != step) kept_.push_back(capture(s, step));
  const std::size_t k = kept_.size();
  history.snapshots.clear();
  if (count_ == 1 || k == 1) {
    history.snapshots.push_back(std::move(kept_.back()));
  } else {
    const std::size_t n = std::min(count_, k);
    for (std::size_t j = 0; j < n; ++j) {
      const auto at = static_cast<std::size_t>(
          std::llround(static_cast<double>(j) * static_cast<double>(k - 1) / static_cast<double>(n - 1)));
      history.snapshots.push_back(std::move(kept_[at]));
    }
  }
  kept_.clear();
  index_.clear();
}

}  // namespace dem::lab
