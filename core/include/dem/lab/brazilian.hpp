// SPDX-License-Identifier: MIT
#pragma once
/// Virtual Brazilian test (indirect tension; [Ammeri2009] §3, ISRM 1978): a bonded disc (a genesis
/// cylinder with its axis along z: diameter = width, thickness = height) squeezed along x between two
/// rigid planar platens tangent to it (with friction, see BrazilianOptions), moving at a constant rate. The vessel's cylinder
/// and end walls are removed (the faces are free). Tensile strength sigma_t = 2 F_peak / (pi D t).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "dem/bonds.hpp"
#include "dem/genesis.hpp"
#include "dem/lab/load_curve.hpp"
#include "dem/lab/loading.hpp"
#include "dem/material.hpp"

namespace dem::lab {

struct BrazilianOptions : LoadingOptions {  ///< measure_spheres: along the loaded diameter
  double loading_rate_per_s = 0.05;  ///< platen closing speed / diameter (each platen moves half of it)
  /// Coulomb friction of the platens (steel on concrete ~0.5). A disc that touches frictionless
  /// platens through one particle on each side rolls out of the load line and unloads without a
  /// single bond breaking, so the platens hold it by friction.
  double platen_friction = 0.5;
  /// 0: flat platens tangent to the disc. > 1: curved jaws (ISRM 1978 suggested method: jaw radius
  /// 1.5 x the disc radius), i.e. the inside of a cylinder of radius ratio x R whose axis moves along
  /// the load line; the load spreads over an arc as the disc flattens, so a coarse disc is not crushed
  /// through the one or two particles a flat platen touches.
  double jaw_radius_ratio = 0.0;
  double stop_fraction = 0.7;        ///< stop after the peak once the force < stop_fraction * peak
  double max_strain = 0.01;          ///< hard stop at this closure / diameter (reported as "no peak")
  std::function<void(const LoadProgress&)> progress;  ///< called about every 500 steps
  [[nodiscard]] std::vector<std::string> validate() const;
};

/// Common fields (ok, message, counts, profile along the loaded diameter at mid-thickness at the
/// sample with the largest force, final state): LoadingSummary (lab/loading.hpp).
struct BrazilianResult : LoadingSummary {
  double tensile_strength_pa = 0.0;  ///< 2 F_peak / (pi D t)
  double peak_force_n = 0.0;
  double displacement_at_peak_m = 0.0;  ///< platen closure at the peak
  double platen_imbalance_at_peak = 0.0;  ///< |F_a - F_b| / mean at the peak (< 0.02: quasi-static)
  /// Median distance of the broken bonds from the disc axis along the load, / R: near 0 for a split
  /// from the centre, near 1 for crushing at the platens.
  double break_distance_along_load = 0.0;
  /// The same median over the bonds broken up to the peak (where the disc starts to fail: a crack that
  /// opens at the centre and then runs to both jaws gives a small value here and about 0.5 above, the
  /// median of a uniform spread along the diameter); NaN when none broke by then.
  double break_distance_at_peak = 0.0;
  double diameter_m = 0.0, thickness_m = 0.0;
  double particle_density_kg_m3 = 0.0;
  std::vector<LoadPoint> curve;    ///< stress_pa = 2F / (pi D t)
};

/// Elastic plane-stress field of a disc under two opposite point loads F along x (Hertz 1883;
/// Frocht 1948, Photoelasticity II: sigma = -(2F/pi t)[...]), at (x, y) from the centre (x along the
/// load). On the loaded diameter sigma_yy = 2F/(pi D t) (uniform tension) and at the centre
/// sigma_xx = -6F/(pi D t). Tension positive.
struct PlaneStress {
  double xx = 0.0, yy = 0.0, xy = 0.0;
};
[[nodiscard]] PlaneStress brazilian_elastic_stress(double force_n, double diameter_m, double thickness_m, double x_m,
                                                   double y_m);
/// The same field averaged over the part of a disc cross-section covered by a sphere of radius a
/// centred on (x, y) at mid-thickness (weight = chord length through the sphere, i.e. the sphere's
/// volume per unit area), by quadrature on an n x n grid: the closed form a measurement sphere sees.
[[nodiscard]] PlaneStress brazilian_elastic_stress_in_sphere(double force_n, double diameter_m, double thickness_m,
                                                             double x_m, double y_m, double sphere_radius_m, int n = 200);

/// Runs the test on a cylinder packing; InputError for another shape or bad options.
[[nodiscard]] BrazilianResult run_brazilian(const Packing& packing, double bulk_density_kg_m3,
                                            const MaterialParams& material, const BrazilianOptions& options);

}  // namespace dem::lab
