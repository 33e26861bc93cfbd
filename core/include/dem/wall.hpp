// SPDX-License-Identifier: MIT
#pragma once
/// Rigid walls: infinite planes (normal pointing into the specimen), the inside of a cylinder (a
/// vessel) and the outside of a cylinder (a void of a hollow block, a roller of a bending test). A
/// wall is velocity-controlled, or servo-controlled to a target normal stress.
#include <cstdint>
#include <vector>

#include "dem/vec3.hpp"

namespace dem {

/// CylinderInside: particles inside the radius; CylinderOutside: particles outside it (infinite
/// along the axis in both cases).
enum class WallShape : std::uint8_t { Plane, CylinderInside, CylinderOutside };
enum class WallControl : std::uint8_t { Velocity, Servo };

struct Wall {
  WallShape shape = WallShape::Plane;
  Vec3 point_m;            ///< plane: a point on it; cylinder: a point on the axis
  Vec3 normal;             ///< plane: unit normal into the specimen; cylinder: unit axis
  double radius_m = 0.0;   ///< cylinder radius
  Vec3 velocity_mps;       ///< translation velocity (plane; cylinder: of its axis)
  double radial_velocity_mps = 0.0;  ///< cylinder radius rate
  WallControl control = WallControl::Velocity;
  double servo_target_stress_pa = 0.0;  ///< compressive positive
  double servo_gain_m_per_pa_s = 0.0;   ///< velocity = gain * (measured - target), outward;
                                        ///< 0 = automatic: closes 10 % of the stress gap per step
  double servo_max_speed_mps = 0.0;
  double loaded_area_m2 = 0.0;          ///< area the servo divides the normal force by
  // Per-step outputs.
  Vec3 force_n;               ///< total force exerted by the particles on the wall
  double normal_force_n = 0;  ///< compressive force along the wall normal (outward push), >= 0 usually
  std::uint32_t contacts = 0;
  double contact_stiffness_n_per_m = 0.0;  ///< sum of kn of the wall's contacts
};

/// Signed distance from the wall surface to a point, positive on the specimen side, and the unit
/// normal at the closest point pointing into the specimen.
inline double wall_distance(const Wall& w, const Vec3& x, Vec3& n_into) {
  if (w.shape == WallShape::Plane) {
    n_into = w.normal;
    return dot(x - w.point_m, w.normal);
  }
  const Vec3 rel = x - w.point_m;
  const Vec3 radial = rel - w.normal * dot(rel, w.normal);
  const double r = norm(radial);
  if (w.shape == WallShape::CylinderOutside) {  // the specimen lies outside: distance r - R
    n_into = r > 0.0 ? radial * (1.0 / r) : Vec3{1, 0, 0};
    return r - w.radius_m;
  }
  n_into = r > 0.0 ? radial * (-1.0 / r) : Vec3{1, 0, 0};
  return w.radius_m - r;
}

}  // namespace dem
