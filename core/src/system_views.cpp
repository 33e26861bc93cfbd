// SPDX-License-Identifier: MIT
// Read-only views of dem::System for measurement, kept out of system.cpp's time step.
#include "dem/system.hpp"

#include "dem/units.hpp"

namespace dem {

std::vector<System::WallContact> System::wall_contacts() const {
  std::vector<WallContact> out;
  const auto& p = particles;
  const bool have_candidates = neighbors_valid_ && wall_candidates_.size() == walls.size();
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const Wall& wall = walls[w];
    auto visit = [&](std::uint32_t i) {
      Vec3 n;
      const double r = p.radius_m[i];
      const double overlap = r - wall_distance(wall, p.position_m[i], n);
      if (overlap <= 0.0) return;
      // Same law as System::compute_walls: kn = E_w pi R (PFC wall contact), shear from the history.
      Vec3 f = n * (material.wall.modulus_pa * units::kPi * r * overlap);
      if (material.wall.friction > 0.0 && w < wall_shear_.size() && i < wall_shear_[w].size()) f += wall_shear_[w][i];
      out.push_back({static_cast<std::uint32_t>(w), i, p.position_m[i] - n * (r - 0.5 * overlap), f});
    };
    if (have_candidates) {
      for (std::uint32_t i : wall_candidates_[w]) visit(i);
    } else {
      for (std::uint32_t i = 0; i < p.size(); ++i) visit(i);
    }
  }
  return out;
}

}  // namespace dem
