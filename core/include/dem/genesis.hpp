// SPDX-License-Identifier: MIT
#pragma once
/// Specimen genesis after Potyondy & Cundall (2004) and [MasonryBlockDEM]: particles from the grading placed
/// at half size in a rigid vessel, radius expansion to a target porosity, frictionless relaxation,
/// servo-controlled walls to a low isotropic stress, floater enlargement (or removal), particle density set so the
/// specimen matches the measured bulk density. Bonds are installed later (lab tests), so one packing
/// serves any set of bond strengths.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "dem/material.hpp"
#include "dem/mix.hpp"
#include "dem/vec3.hpp"

namespace dem {

/// Cube: width x width x height. Cylinder: diameter width, height. Prism: width (x) x depth (y) x
/// height (z), three different sides (a beam lies along x). HollowBlock: a prism with `void_count`
/// vertical cylindrical voids along x (see SpecimenGeometry::voids).
enum class Shape { Cube, Cylinder, Prism, HollowBlock };
/// Particle-count levels for a 150 mm cube (other sizes keep the same particles per volume).
enum class Resolution { Coarse, Normal, Fine };
/// What genesis does with a floater (fewer than `min_coordination` neighbours within the bond gap):
/// Enlarge: move it within its cage (at most rmax) to a place where it has them without overlapping
/// anything, enlarged in 5 % steps up to 1.5x (at most rmax) where its own radius cannot reach
/// (after Potyondy & Cundall 2004, floater elimination; removed where neither works). Remove it.
enum class FloaterPolicy { Enlarge, Remove };

[[nodiscard]] std::optional<Resolution> parse_resolution(std::string_view s);  ///< coarse|normal|fine
[[nodiscard]] std::string_view to_string(Resolution r);
[[nodiscard]] std::string_view to_string(Shape s);  ///< cube|cylinder|prism|hollow-block
[[nodiscard]] std::optional<Shape> parse_shape(std::string_view s);  ///< inverse of to_string
[[nodiscard]] std::string_view to_string(FloaterPolicy p);  ///< enlarge|remove
[[nodiscard]] std::optional<FloaterPolicy> parse_floater_policy(std::string_view s);  ///< inverse of to_string
/// Target particle count of a level for the 150 mm cube: 2,000 / 20,150 / 100,000 asked of genesis
/// (normal: the ~0.4 % of floaters stuck at the vessel walls are removed, so >= 20,000 remain).
[[nodiscard]] double target_particles_150mm_cube(Resolution r);

/// A vertical cylindrical void of a hollow block (axis along z through (x, y)).
struct VoidCylinder {
  double x_m = 0.0, y_m = 0.0, radius_m = 0.0;
};

struct SpecimenGeometry {
  Shape shape = Shape::Cube;
  double width_m = 0.150;   ///< cube edge, cylinder diameter, prism/block side along x
  double height_m = 0.150;  ///< along z (the loading axis of a compression test)
  double depth_m = 0.150;   ///< prism/block side along y (ignored by cube and cylinder)
  int void_count = 2;       ///< hollow block: number of voids, 1-3 (ignored by the other shapes)
  double void_diameter_m = 0.056;  ///< hollow block: void diameter
  /// Net volume (voids excluded).
  [[nodiscard]] double volume_m3() const;
  /// Net horizontal cross-section (voids excluded; = gross except for the hollow block).
  [[nodiscard]] double cross_section_m2() const;
  /// Gross horizontal cross-section (outer outline).
  [[nodiscard]] double gross_cross_section_m2() const;
  /// Hollow block voids, in the vessel frame [0, width] x [0, depth]: centres on y = depth/2, spaced
  /// along x so that the end walls and the webs between voids are all (width - n d) / (n + 1) thick.
  /// Empty for the other shapes.
  [[nodiscard]] std::vector<VoidCylinder> voids() const;
  /// Thinnest solid wall of the hollow block (web along x or face shell along y); for the other
  /// shapes the smallest outer dimension.
  [[nodiscard]] double thinnest_wall_m() const;
  /// Every problem with the dimensions, naming the field (empty = valid).
  [[nodiscard]] std::vector<std::string> validate() const;
};

struct GenesisOptions {
  SpecimenGeometry geometry;
  Resolution resolution = Resolution::Coarse;
  std::optional<double> target_particles;   ///< overrides the resolution level
  std::optional<double> cutoff_m;           ///< lower size cut-off; default: chosen for the count
  double max_size_ratio = 8.0;              ///< d_max / cut-off limit when the cut-off is chosen
  double target_porosity = 0.36;            ///< of the initial radius expansion
  double isotropic_stress_pa = 0.1e6;       ///< installed with servo walls (Potyondy & Cundall: low)
  double isotropic_tolerance = 0.5;         ///< relative, on the mean wall stress (0.05-0.15 MPa by default)
  double equilibrium_ratio = 2e-2;          ///< mean unbalanced / mean contact force (1.5x accepted at the step limit); 2e-2 vs 2e-3 moved the coarse UCS by 0.1-0.8 % (README)
  std::uint64_t max_relax_steps = 40000;    ///< isotropic stage at the affine servo; then up to 40,000 more with a secant servo
  int min_coordination = 3;                 ///< floaters: particles with fewer bond-able neighbours
  FloaterPolicy floaters = FloaterPolicy::Enlarge;  ///< enlarge floaters (default) or remove them
  double bond_gap_ratio = 0.1;              ///< bonds across gaps < ratio * smallest diameter ([MasonryBlockDEM])
  ContactParams contact;                    ///< stiffness; friction is 0 while compacting, on at rest
  std::uint64_t seed = 1;
  int threads = 0;
  std::function<void(const std::string& stage, double fraction)> progress;
};

/// An unbonded, relaxed packing inside its vessel (the object cached between calibration runs).
struct Packing {
  SpecimenGeometry geometry;       ///< nominal
  Vec3 box_min_m, box_max_m;       ///< vessel (cube, prism, hollow block); cylinder: axis point in
                                   ///< box_min_m, radius in box_max_m.x
  std::vector<Vec3> position_m;
  std::vector<double> radius_m;
  double vessel_volume_m3 = 0.0;   ///< at the end of genesis
  double solid_volume_m3 = 0.0;    ///< sum of particle volumes
  double porosity = 0.0;           ///< 1 - solid / vessel
  double cutoff_m = 0.0;
  double size_scale = 1.0;         ///< diameters scaled by this factor to meet the count (1 = true size)
  double lumped_mass_percent = 0.0;
  double bond_gap_m = 0.0;         ///< gap tolerance to use when bonding
  std::uint64_t seed = 0;
  std::size_t floaters_removed = 0;   ///< removed: floaters the enlargement cap could not fix (all with Remove)
  std::size_t floaters_enlarged = 0;  ///< floaters moved and enlarged until they had min_coordination neighbours
  std::size_t floaters_moved = 0;     ///< floaters moved (own radius) until they had them
  std::uint64_t steps = 0;
  double wall_seconds = 0.0;
  double isotropic_stress_pa = 0.0;  ///< reached at the end of genesis
  double unbalanced_force_ratio = 0.0;  ///< mean unbalanced / mean contact force at the end
  std::string key;                 ///< hash of everything the packing depends on (cache key)
};

/// Cache key of a packing: hash of grading, geometry, resolution/count, cut-off, porosity, stress,
/// stiffness, tolerances and seed (not of the bond strengths or density, which do not change it).
[[nodiscard]] std::string packing_key(const std::vector<SieveFraction>& fractions, const GenesisOptions& opt);

/// Runs the genesis; throws RunError if the packing diverges, InputError for bad options.
[[nodiscard]] Packing generate_packing(const std::vector<SieveFraction>& fractions, const GenesisOptions& opt);

/// Particle density that gives the specimen the measured bulk density (mass = rho_bulk * V_vessel).
[[nodiscard]] double particle_density_for(const Packing& p, double bulk_density_kg_m3);

}  // namespace dem
