// SPDX-License-Identifier: MIT
#pragma once
/// Flat-joint model, 3D (Potyondy 2012; PFC manual "Flat-Joint Model"). The interface between two
/// particles is a disc of radius R_fj = lambda min(Ri, Rj) normal to the centre line, split into
/// N_r x N_alpha elements (rings of equal width x equal sectors). Each element carries a normal force
/// and a shear force at its centroid, from the relative displacement of the two particles there, so
/// relative rotation loads the elements unevenly and the interface moment is the sum of their lever
/// arms. A bonded element is linear elastic until sigma = F_n/A >= sigma_c (tension) or
/// tau = |F_s|/A >= c - sigma tan(phi) (shear); an unbonded (broken, gapped or slit) element carries
/// compression only, with Coulomb friction mu. A fully broken interface therefore still resists
/// relative rotation while it is pressed together: its compressed elements sit off-centre.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dem/bond/bond_common.hpp"
#include "dem/contact/pair_geometry.hpp"
#include "dem/random.hpp"
#include "dem/units.hpp"

namespace dem {

/// Flat-joint micro-parameters (SI). Element stiffness per area kn = E* / (Ri + Rj), ks = kn / kappa*
/// (PFC flat-joint deformability). The fractions choose, per installed contact, bonded (all elements
/// bonded, minus the partial damage), gapped (unbonded, opened by the installation gap g0) or slit
/// (unbonded, closed); contacts beyond the three fractions get the plain linear contact.
struct FlatJointParams {
  double radius_multiplier = 1.0;         ///< lambda                                      [-]
  int radial_elements = 1;                ///< N_r (PFC 3D default 1)                      [-]
  int circumferential_elements = 3;       ///< N_alpha (PFC 3D default 3)                  [-]
  double effective_modulus_pa = 30e9;     ///< E*                                          [Pa]
  double stiffness_ratio = 2.0;           ///< kappa* = kn / ks                            [-]
  double tensile_strength_pa = 20e6;      ///< mean sigma_c of the bonded elements         [Pa]
  double tensile_sdev_fraction = 0.0;     ///< sdev / mean of sigma_c (drawn per contact)
  double cohesion_pa = 17e6;              ///< mean c                                      [Pa]
  double cohesion_sdev_fraction = 0.0;    ///< sdev / mean of c (drawn per contact)
  double friction_angle_rad = 0.0;        ///< phi of the bonded shear strength            [rad]
  double friction = 0.5;                  ///< mu of unbonded elements                     [-]
  double bonded_fraction = 1.0;           ///< phi_B                                       [-]
  double gapped_fraction = 0.0;           ///< phi_G                                       [-]
  double slit_fraction = 0.0;             ///< phi_S                                       [-]
  double gap_ratio = 0.0;                 ///< installation gap of gapped contacts, g0 / min(Ri, Rj) [-]
  double damaged_element_fraction = 0.0;  ///< partial damage: share of a bonded contact's elements left unbonded
  [[nodiscard]] int elements() const { return radial_elements * circumferential_elements; }
  [[nodiscard]] std::vector<std::string> validate() const;
};

}  // namespace dem

namespace dem::bond {

/// Element layout of a unit disc: area, centroid radius and centroid direction of each element.
/// Ring a spans [a, a+1] / N_r, sector s spans [s, s+1] 2 pi / N_alpha; the centroid of an annular
/// sector lies at rho = 2/3 (r2^3 - r1^3) / (r2^2 - r1^2) sin(d/2) / (d/2), d the sector angle.
struct FlatJointLayout {
  std::vector<double> area, rho, cos_theta, sin_theta;

  static FlatJointLayout make(int nr, int na) {
    FlatJointLayout l;
    const double d = 2.0 * units::kPi / na;
    const double chord = na == 1 ? 0.0 : std::sin(0.5 * d) / (0.5 * d);
    for (int a = 0; a < nr; ++a) {
      const double r1 = static_cast<double>(a) / nr, r2 = static_cast<double>(a + 1) / nr;
      for (int s = 0; s < na; ++s) {
        const double theta = (s + 0.5) * d;
        l.area.push_back(0.5 * d * (r2 * r2 - r1 * r1));
        l.rho.push_back(2.0 / 3.0 * (r2 * r2 * r2 - r1 * r1 * r1) / (r2 * r2 - r1 * r1) * chord);
        l.cos_theta.push_back(std::cos(theta));
        l.sin_theta.push_back(std::sin(theta));
      }
    }
    return l;
  }
  /// Sum of A_e rho_e^2 over the unit disc (interface polar "inertia" of the centroid forces).
  [[nodiscard]] double polar_sum() const {
    double s = 0.0;
    for (std::size_t e = 0; e < area.size(); ++e) s += area[e] * rho[e] * rho[e];
    return s;
  }
};

/// A unit vector normal to n (deterministic), the first in-plane axis of a new interface.
inline Vec3 any_normal_to(const Vec3& n) {
  const Vec3 a = std::fabs(n.x) < 0.6 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  const Vec3 e = a - n * dot(a, n);
  return e * (1.0 / norm(e));
}

struct FlatJointModel {
  using Params = FlatJointParams;
  static constexpr std::string_view kName = "flat-joint";
  /// The interface replaces the linear contact of its pair (it carries the compression too).
  static constexpr bool kWithLinearContact = false;
  static constexpr std::string_view kRandomStream = "flat-joint";

  Params params;
  FlatJointLayout layout;
  double tan_friction_angle = 0.0;
  std::size_t ne = 0;  ///< elements per interface

  // Per interface.
  std::vector<double> disc_radius_m, kn_pa_per_m, ks_pa_per_m, tensile_pa, cohesion_pa;
  std::vector<double> release_opening_m;  ///< opening beyond which a fully broken interface lets go
  std::vector<Vec3> axis;                 ///< first in-plane axis e1 (rotates with the pair)
  std::vector<std::uint32_t> bonded_count;
  // Per element, index b * ne + e.
  std::vector<double> opening_m;      ///< normal relative displacement at the centroid (> 0 opens)
  std::vector<double> normal_force_n; ///< tension positive
  std::vector<Vec3> shear_force_n;    ///< in the contact plane, on end i
  std::vector<std::uint8_t> bonded;

  void reset(const Params& p) {
    params = p;
    layout = FlatJointLayout::make(p.radial_elements, p.circumferential_elements);
    tan_friction_angle = std::tan(p.friction_angle_rad);
    ne = static_cast<std::size_t>(p.elements());
    for (auto* v : {&disc_radius_m, &kn_pa_per_m, &ks_pa_per_m, &tensile_pa, &cohesion_pa, &release_opening_m,
                    &opening_m, &normal_force_n})
      v->clear();
    axis.clear();
    bonded_count.clear();
    shear_force_n.clear();
    bonded.clear();
  }

  /// Installs an interface at `site` or returns nullopt (the share beyond phi_B + phi_G + phi_S gets the
  /// linear contact). Draws, in order: the contact type, sigma_c, c, then one damage draw per element.
  /// Bonded and slit elements start at the pair's overlap (so a pre-stressed contact keeps its force),
  /// gapped ones at the installation gap.
  std::optional<BondStatus> install(const BondSite& site, Rng& rng) {
    const double u = rng.uniform();
    const double pb = params.bonded_fraction, pg = params.gapped_fraction, ps = params.slit_fraction;
    if (u >= pb + pg + ps) return std::nullopt;
    const bool is_bonded = u < pb, gapped = !is_bonded && u < pb + pg;
    const double rmin = site.ri_m < site.rj_m ? site.ri_m : site.rj_m;
    const double gap = site.distance_m - site.ri_m - site.rj_m;
    const double rfj = params.radius_multiplier * rmin;
    disc_radius_m.push_back(rfj);
    const double kn = params.effective_modulus_pa / (site.ri_m + site.rj_m);
    kn_pa_per_m.push_back(kn);
    ks_pa_per_m.push_back(kn / params.stiffness_ratio);
    tensile_pa.push_back(truncated_normal(rng, params.tensile_strength_pa, params.tensile_sdev_fraction, "tensile strength"));
    cohesion_pa.push_back(truncated_normal(rng, params.cohesion_pa, params.cohesion_sdev_fraction, "cohesion"));
    const double u0 = gapped ? (gap > 0.0 ? gap : 0.0) + params.gap_ratio * rmin : (gap < 0.0 ? gap : 0.0);
    release_opening_m.push_back(u0 + 0.02 * rfj);
    axis.push_back(any_normal_to(site.normal));
    std::uint32_t count = 0;
    for (std::size_t e = 0; e < ne; ++e) {
      const bool damaged = params.damaged_element_fraction > 0.0 && rng.uniform() < params.damaged_element_fraction;
      const bool b = is_bonded && !damaged;
      count += b ? 1u : 0u;
      opening_m.push_back(u0);
      normal_force_n.push_back(0.0);
      shear_force_n.emplace_back();
      bonded.push_back(b ? 1 : 0);
    }
    bonded_count.push_back(count);
    return count > 0 ? BondStatus::Intact : BondStatus::Unbonded;
  }

  [[nodiscard]] double contact_kn(std::size_t) const { return 0.0; }

  /// Position of element e of interface b relative to the contact point, in the current frame.
  [[nodiscard]] Vec3 element_offset(std::size_t b, std::size_t e, const Vec3& normal) const {
    const Vec3& e1 = axis[b];
    const Vec3 e2 = cross(normal, e1);
    return (e1 * layout.cos_theta[e] + e2 * layout.sin_theta[e]) * (layout.rho[e] * disc_radius_m[b]);
  }

  void update(std::size_t b, const contact::PairGeometry& g, const StepSite& at, BondTable& table, Vec3& f,
              Vec3& mom, std::vector<BreakEvent>& broken) {
    const double dt = g.dt_s;
    Vec3& e1 = axis[b];
    contact::rotate_into_plane(e1, g);
    e1 *= 1.0 / norm(e1);
    const Vec3 e2 = cross(g.normal, e1);
    const double rfj = disc_radius_m[b];
    const double area_scale = rfj * rfj;
    const Vec3 vc = g.tangential_velocity_mps + g.normal * g.normal_velocity_mps;
    const double mu = params.friction;
    BondStatus last = BondStatus::Intact;
    double min_opening = 1e300;
    for (std::size_t e = 0; e < ne; ++e) {
      const std::size_t k = b * ne + e;
      const Vec3 r = (e1 * layout.cos_theta[e] + e2 * layout.sin_theta[e]) * (layout.rho[e] * rfj);
      const Vec3 v = vc + cross(g.relative_spin_radps, r);  // j relative to i at the centroid
      const double vn = dot(v, g.normal);
      opening_m[k] += vn * dt;
      const double area = layout.area[e] * area_scale;
      const double kna = kn_pa_per_m[b] * area;
      Vec3& fs = shear_force_n[k];
      contact::rotate_into_plane(fs, g);
      fs += (v - g.normal * vn) * (ks_pa_per_m[b] * area * dt);
      double fn = 0.0;
      if (bonded[k]) {
        fn = kna * opening_m[k];
        const double sigma = fn / area;
        BondStatus mode = BondStatus::Intact;
        if (sigma >= tensile_pa[b]) {
          mode = BondStatus::BrokenTension;
        } else {
          const double room = (cohesion_pa[b] - sigma * tan_friction_angle) * area;
          if (room <= 0.0 || norm2(fs) >= room * room) mode = BondStatus::BrokenShear;
        }
        if (mode != BondStatus::Intact) {
          bonded[k] = 0;
          --bonded_count[b];
          last = mode;
          broken.push_back({at.time_s, at.contact_point_m + r, static_cast<std::uint32_t>(b), mode,
                            static_cast<std::uint32_t>(e)});
        }
      }
      if (!bonded[k]) {  // compression only, Coulomb friction
        fn = opening_m[k] < 0.0 ? kna * opening_m[k] : 0.0;
        const double lim = -mu * fn;
        if (norm2(fs) > lim * lim) fs = lim > 0.0 ? fs * (lim / norm(fs)) : Vec3{};
      }
      normal_force_n[k] = fn;
      const Vec3 fe = g.normal * fn + fs;
      f += fe;
      mom += cross(r, fe);
      min_opening = opening_m[k] < min_opening ? opening_m[k] : min_opening;
    }
    if (last != BondStatus::Intact && bonded_count[b] == 0) table.status[b] = last;
    // A fully unbonded interface that has opened everywhere, with the spheres apart, lets go: the pair
    // continues as a plain linear contact (both carry nothing at that moment).
    if (bonded_count[b] == 0 && min_opening > release_opening_m[b] && g.gap_m > 0.0) table.engaged[b] = 0;
  }

  [[nodiscard]] LinkStiffness stiffness(std::size_t b, double r_end) const {
    const double a = units::kPi * disc_radius_m[b] * disc_radius_m[b];
    const double polar = layout.polar_sum() * disc_radius_m[b] * disc_radius_m[b] * disc_radius_m[b] * disc_radius_m[b];
    const double kn = kn_pa_per_m[b], ks = ks_pa_per_m[b];
    return {(kn + ks) * a, (kn + ks) * polar + ks * a * r_end * r_end};
  }

  [[nodiscard]] double strain_energy(std::size_t b) const {
    double w = 0.0;
    const double s = disc_radius_m[b] * disc_radius_m[b];
    for (std::size_t e = 0; e < ne; ++e) {
      const std::size_t k = b * ne + e;
      const double area = layout.area[e] * s;
      w += 0.5 * normal_force_n[k] * normal_force_n[k] / (kn_pa_per_m[b] * area) +
           0.5 * norm2(shear_force_n[k]) / (ks_pa_per_m[b] * area);
    }
    return w;
  }
};

}  // namespace dem::bond
