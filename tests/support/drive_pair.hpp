// SPDX-License-Identifier: MIT
#pragma once
// Two-particle tests: moves particle 1 with velocity vj and spins the two with wi, wj for n steps,
// then stops them and takes one step, so the last forces are those of the displaced pair at rest.
#include <cstdint>

#include "dem/system.hpp"

namespace demcal::test {

inline void drive_pair(dem::System& s, dem::Vec3 vj, dem::Vec3 wi, dem::Vec3 wj, int n) {
  auto& q = s.particles;
  q.velocity_mps[1] = vj;
  q.angular_velocity_radps[0] = wi;
  q.angular_velocity_radps[1] = wj;
  s.run(static_cast<std::uint64_t>(n));
  q.velocity_mps = {{}, {}};
  q.angular_velocity_radps = {{}, {}};
  s.step();
}

}  // namespace demcal::test
