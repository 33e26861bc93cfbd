// SPDX-License-Identifier: MIT
#pragma once
/// Particle state as a structure of arrays (one contiguous array per quantity), SI units.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem/vec3.hpp"

namespace dem {

struct Particles {
  std::vector<Vec3> position_m, velocity_mps, angular_velocity_radps;
  std::vector<double> radius_m, mass_kg, inv_mass_per_kg, inv_inertia_per_kgm2;
  /// Kinematic particles keep their prescribed velocities (tests, boundary particles).
  std::vector<std::uint8_t> kinematic;

  [[nodiscard]] std::size_t size() const { return radius_m.size(); }
  /// Appends a solid sphere of density rho (I = 2/5 m R^2).
  std::size_t add(const Vec3& x, double radius_m, double density_kg_m3);
  /// Resets mass and inertia of every particle for a new density.
  void set_density(double density_kg_m3);
  void reserve(std::size_t n);
  /// Keeps the particles with keep[i] != 0, in order.
  void compact(const std::vector<std::uint8_t>& keep);
};

}  // namespace dem
