// SPDX-License-Identifier: MIT
#include "dem/bonds.hpp"

#include <algorithm>

namespace dem {

std::size_t Bonds::count(BondStatus s) const {
  if (s == BondStatus::Intact || s == BondStatus::Unbonded)
    return static_cast<std::size_t>(std::count(status.begin(), status.end(), s));
  return static_cast<std::size_t>(
      std::count_if(events.begin(), events.end(), [s](const BreakEvent& e) { return e.mode == s; }));
}

void Bonds::clear() {
  ends.clear();
  rest_distance_m.clear();
  status.clear();
  engaged.clear();
  events.clear();
}

}  // namespace dem
