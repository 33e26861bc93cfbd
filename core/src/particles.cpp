// SPDX-License-Identifier: MIT
#include "dem/particles.hpp"

#include "dem/units.hpp"

namespace dem {

std::size_t Particles::add(const Vec3& x, double r, double density) {
  position_m.push_back(x);
  velocity_mps.push_back({});
  angular_velocity_radps.push_back({});
  radius_m.push_back(r);
  const double m = density * 4.0 / 3.0 * units::kPi * r * r * r;
  mass_kg.push_back(m);
  inv_mass_per_kg.push_back(1.0 / m);
  inv_inertia_per_kgm2.push_back(1.0 / (0.4 * m * r * r));
  kinematic.push_back(0);
  return size() - 1;
}

void Particles::set_density(double density) {
  for (std::size_t i = 0; i < size(); ++i) {
    const double r = radius_m[i];
    const double m = density * 4.0 / 3.0 * units::kPi * r * r * r;
    mass_kg[i] = m;
    inv_mass_per_kg[i] = 1.0 / m;
    inv_inertia_per_kgm2[i] = 1.0 / (0.4 * m * r * r);
  }
}

void Particles::reserve(std::size_t n) {
  position_m.reserve(n);
  velocity_mps.reserve(n);
  angular_velocity_radps.reserve(n);
  radius_m.reserve(n);
  mass_kg.reserve(n);
  inv_mass_per_kg.reserve(n);
  inv_inertia_per_kgm2.reserve(n);
  kinematic.reserve(n);
}

void Particles::compact(const std::vector<std::uint8_t>& keep) {
  std::size_t o = 0;
  for (std::size_t i = 0; i < size(); ++i) {
    if (!keep[i]) continue;
    position_m[o] = position_m[i];
    velocity_mps[o] = velocity_mps[i];
    angular_velocity_radps[o] = angular_velocity_radps[i];
    radius_m[o] = radius_m[i];
    mass_kg[o] = mass_kg[i];
    inv_mass_per_kg[o] = inv_mass_per_kg[i];
    inv_inertia_per_kgm2[o] = inv_inertia_per_kgm2[i];
    kinematic[o] = kinematic[i];
    ++o;
  }
  position_m.resize(o);
  velocity_mps.resize(o);
  angular_velocity_radps.resize(o);
  radius_m.resize(o);
  mass_kg.resize(o);
  inv_mass_per_kg.resize(o);
  inv_inertia_per_kgm2.resize(o);
  kinematic.resize(o);
}

}  // namespace dem
