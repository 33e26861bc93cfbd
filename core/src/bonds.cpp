// SPDX-License-Identifier: MIT
#include "dem/bonds.hpp"

#include <algorithm>

namespace dem {

std::size_t Bonds::count(BondStatus s) const {
  return static_cast<std::size_t>(std::count(status.begin(), status.end(), s));
}

void Bonds::clear() {
  ends.clear();
  rest_distance_m.clear();
  strength.clear();
  constants.clear();
  state.clear();
  status.clear();
  events.clear();
}

}  // namespace dem
