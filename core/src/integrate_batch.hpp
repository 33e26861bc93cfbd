// SPDX-License-Identifier: MIT
#pragma once
/// The leapfrog update of System::integrate() (central differences with local non-viscous damping,
/// Cundall 1987; PFC) four consecutive particles at a time (core/src/integrate_batch.cpp), each
/// component the scalar code's IEEE operations in its order, so the result is bit-identical to
/// advance_particle() below, which does the particles one by one (and the last n % 4 of a range).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "dem/system.hpp"
#include "dem/vec3.hpp"

namespace dem::detail {

/// What the forces on the particles in a step are summed from (dem/system.hpp: force accumulation).
struct ForceSources {
  const Vec3 *wall_force_n, *wall_torque_nm;
  const double* mass_kg;
  const ForceSlot *accum, *foreign;
  const std::uint32_t* foreign_offset;
  Vec3 gravity_mps2;
};

/// The particle arrays integrate() updates and reads, the forces and the step constants.
struct IntegrateContext {
  Vec3 *position_m, *velocity_mps, *angular_velocity_radps;
  const double *radius_m, *inv_mass_per_kg, *inv_inertia_per_kgm2;
  const std::uint8_t* kinematic;
  ForceSources forces;
  double dt_s, local_damping, keep;  ///< keep = 1 - background damping per step
};

/// The largest |v|^2 of the particles done (NaN and inf as inf), and whether one may have moved more
/// than 10 % of its radius in the step (a screen with a 1 % margin: System::integrate checks it).
struct IntegrateExtremes {
  double vmax2 = 0.0;
  int fast = 0;
};

/// The force and torque on particle i in the step, in one fixed order: walls and gravity, the sums
/// of i's block, then the pairs of other blocks in increasing pair order.
inline ForceSlot particle_sum(const ForceSources& c, std::size_t i) {
  ForceSlot s{c.wall_force_n[i] + c.gravity_mps2 * c.mass_kg[i], c.wall_torque_nm[i]};
  s.force_n += c.accum[i].force_n;
  s.torque_nm += c.accum[i].torque_nm;
  for (std::uint32_t e = c.foreign_offset[i]; e < c.foreign_offset[i + 1]; ++e) {
    s.force_n += c.foreign[e].force_n;
    s.torque_nm += c.foreign[e].torque_nm;
  }
  return s;
}

// Branch-free sign (0 at 0): the damping signs are unpredictable, a branch would mispredict often.
inline double damping_sign(double v) { return static_cast<double>((v > 0.0) - (v < 0.0)); }

// Local non-viscous damping, F_d = -alpha |F| sign(v) per component (Cundall 1987; PFC).
inline Vec3 damped(const Vec3& f, const Vec3& v, double alpha) {
  return {f.x - alpha * std::fabs(f.x) * damping_sign(v.x), f.y - alpha * std::fabs(f.y) * damping_sign(v.y),
          f.z - alpha * std::fabs(f.z) * damping_sign(v.z)};
}

/// One particle's step: velocities from the damped force and torque (kinematic particles keep
/// theirs), then the position.
inline void advance_particle(const IntegrateContext& c, std::size_t i, IntegrateExtremes& x) {
  const ForceSlot sum = particle_sum(c.forces, i);
  const double dt = c.dt_s;
  Vec3& v = c.velocity_mps[i];
  Vec3& w = c.angular_velocity_radps[i];
  if (!c.kinematic[i]) {
    v += damped(sum.force_n, v, c.local_damping) * (c.inv_mass_per_kg[i] * dt);
    w += damped(sum.torque_nm, w, c.local_damping) * (c.inv_inertia_per_kgm2[i] * dt);
    if (c.keep != 1.0) {
      v *= c.keep;
      w *= c.keep;
    }
  }
  c.position_m[i] += v * dt;
  const double v2 = norm2(v);
  // NaN propagates as "not <": treat it as infinite.
  const double v2f = v2 < std::numeric_limits<double>::infinity() ? v2 : std::numeric_limits<double>::infinity();
  x.vmax2 = std::max(x.vmax2, v2f);
  // A division-free screen with a 1 % margin; System::integrate takes the exact ratio when it trips.
  x.fast |= v2f * (dt * dt) > 0.0099 * (c.radius_m[i] * c.radius_m[i]);
}

/// Particles [begin, end): four at a time from begin, the rest one by one.
void advance_particles(const IntegrateContext& c, std::size_t begin, std::size_t end, IntegrateExtremes& x);

}  // namespace dem::detail
