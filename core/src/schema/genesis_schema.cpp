// SPDX-License-Identifier: MIT
// The field tables of genesis (dem/schema/records.hpp): the options (task JSON, TOML [specimen] and
// [genesis]) and the HDF5 `/genesis` group (options and what genesis made).
#include <array>

#include "dem/schema/records.hpp"
#include "dem/units.hpp"
#include "dem/validate.hpp"

namespace dem::schema {
namespace {

constexpr double kMm = units::kMillimetre;
constexpr Range kLength = closed(validate::kLengthMm.lo * kMm, validate::kLengthMm.hi * kMm);

bool has_depth(const GenesisRecord& r) {
  return r.packing->geometry.shape == Shape::Prism || r.packing->geometry.shape == Shape::HollowBlock;
}
bool has_voids(const GenesisRecord& r) { return r.packing->geometry.shape == Shape::HollowBlock; }

using G = GenesisOptions;
const auto kGenesis = std::to_array<Field<G>>({
    {.group = "", .key = "shape", .unit = "", .range = any(), .doc = "specimen shape", .toml_section = "specimen",
     .choices = "cube|cylinder|prism|hollow-block", DEM_SCHEMA_ENUM(G, geometry.shape, dem::to_string, parse_shape)},
    {.group = "", .key = "width_m", .unit = "m", .range = kLength,
     .doc = "cube edge, cylinder diameter, prism or block side along x", .display_key = "width_mm",
     .display_unit = "mm", .scale = kMm, .toml_section = "specimen", DEM_SCHEMA_MEMBER(G, geometry.width_m)},
    {.group = "", .key = "height_m", .unit = "m", .range = kLength, .doc = "along z, the loading axis of compression",
     .display_key = "height_mm", .display_unit = "mm", .scale = kMm, .toml_section = "specimen",
     DEM_SCHEMA_MEMBER(G, geometry.height_m)},
    {.group = "", .key = "depth_m", .unit = "m", .range = kLength, .doc = "prism or block side along y",
     .display_key = "depth_mm", .display_unit = "mm", .scale = kMm, .toml_section = "specimen",
     DEM_SCHEMA_MEMBER(G, geometry.depth_m)},
    {.group = "", .key = "void_count", .unit = "1", .range = closed(1, 3), .doc = "hollow block: number of voids",
     .toml_section = "specimen", DEM_SCHEMA_MEMBER(G, geometry.void_count)},
    {.group = "", .key = "void_diameter_m", .unit = "m", .range = kLength, .doc = "hollow block: void diameter",
     .display_key = "void_diameter_mm", .display_unit = "mm", .scale = kMm, .toml_section = "specimen",
     DEM_SCHEMA_MEMBER(G, geometry.void_diameter_m)},
    {.group = "", .key = "resolution", .unit = "", .range = any(),
     .doc = "particle count level (overridden by target_particles)", .toml_section = "specimen",
     .choices = "coarse|normal|fine", DEM_SCHEMA_ENUM(G, resolution, dem::to_string, parse_resolution)},
    {.group = "", .key = "target_particles", .unit = "1", .range = closed(validate::kParticles.lo, validate::kParticles.hi),
     .doc = "particle count (null: from the resolution)", .toml_section = "specimen", .flags = kOptional | kWhole,
     DEM_SCHEMA_MEMBER(G, target_particles)},
    {.group = "", .key = "cutoff_m", .unit = "m", .range = open_closed(0.0, 1.0),
     .doc = "lower size cut-off (null: chosen for the count)", .display_key = "cutoff_mm", .display_unit = "mm",
     .scale = kMm, .toml_section = "specimen", .flags = kOptional, DEM_SCHEMA_MEMBER(G, cutoff_m)},
    {.group = "", .key = "max_size_ratio", .unit = "1", .range = open_closed(1.0, 100.0),
     .doc = "d_max / cut-off limit when the cut-off is chosen", .toml_section = "genesis",
     DEM_SCHEMA_MEMBER(G, max_size_ratio)},
    {.group = "", .key = "target_porosity", .unit = "1", .range = closed(0.2, 0.7),
     .doc = "porosity of the initial radius expansion", .toml_section = "genesis", DEM_SCHEMA_MEMBER(G, target_porosity)},
    {.group = "", .key = "isotropic_stress_pa", .unit = "Pa", .range = open_closed(0.0, 100e6),
     .doc = "isotropic stress installed with servo walls", .display_key = "isotropic_stress_mpa",
     .display_unit = "MPa", .scale = units::kMPa, .toml_section = "genesis", DEM_SCHEMA_MEMBER(G, isotropic_stress_pa)},
    {.group = "", .key = "isotropic_tolerance", .unit = "1", .range = open_closed(0.0, 1.0),
     .doc = "relative tolerance on the mean wall stress", .flags = kNoToml, DEM_SCHEMA_MEMBER(G, isotropic_tolerance)},
    {.group = "", .key = "equilibrium_ratio", .unit = "1", .range = open_closed(0.0, 1.0),
     .doc = "mean unbalanced / mean contact force that ends genesis", .toml_section = "genesis",
     DEM_SCHEMA_MEMBER(G, equilibrium_ratio)},
    {.group = "", .key = "max_relax_steps", .unit = "1", .range = closed(250, 1e7),
     .doc = "isotropic stage: steps at the affine servo before an extension of 40,000 with a secant servo",
     .toml_section = "genesis", .flags = kMayBeAbsent, DEM_SCHEMA_MEMBER(G, max_relax_steps)},
    {.group = "", .key = "min_coordination", .unit = "1", .range = closed(0, 12),
     .doc = "floaters: particles with fewer bond-able neighbours", .toml_section = "genesis",
     DEM_SCHEMA_MEMBER(G, min_coordination)},
    {.group = "", .key = "floaters", .unit = "", .range = any(), .doc = "what genesis does with floaters",
     .toml_section = "genesis", .choices = "enlarge|remove",
     DEM_SCHEMA_ENUM(G, floaters, dem::to_string, parse_floater_policy)},
    {.group = "", .key = "bond_gap_ratio", .unit = "1", .range = closed(0.0, 1.0),
     .doc = "bonds across gaps < ratio x smallest diameter", .toml_section = "genesis",
     DEM_SCHEMA_MEMBER(G, bond_gap_ratio)},
    {.group = "", .key = "seed", .unit = "1", .range = any(), .doc = "random seed of the packing (TOML: top-level seed)",
     .flags = kNoToml, DEM_SCHEMA_MEMBER(G, seed)},
    {.group = "", .key = "threads", .unit = "1", .range = closed(0, 4096), .doc = "OpenMP threads (0 = all)",
     .flags = kNoToml, DEM_SCHEMA_MEMBER(G, threads)},
});

using R = GenesisRecord;
const auto kRecord = std::to_array<Field<R>>({
    {.group = "", .key = "shape", .unit = "", .range = any(), .doc = "specimen shape",
     .choices = "cube|cylinder|prism|hollow-block", DEM_SCHEMA_READ(R, packing->geometry.shape)},
    {.group = "", .key = "width_m", .unit = "m", .range = any(), .doc = "specimen width", DEM_SCHEMA_READ(R, packing->geometry.width_m)},
    {.group = "", .key = "height_m", .unit = "m", .range = any(), .doc = "specimen height",
     DEM_SCHEMA_READ(R, packing->geometry.height_m)},
    {.group = "", .key = "depth_m", .unit = "m", .range = any(), .doc = "prism or hollow block only: depth",
     .present = has_depth, DEM_SCHEMA_READ(R, packing->geometry.depth_m)},
    {.group = "", .key = "void_count", .unit = "1", .range = any(), .doc = "hollow block only: voids",
     .present = has_voids, DEM_SCHEMA_READ(R, packing->geometry.void_count)},
    {.group = "", .key = "void_diameter_m", .unit = "m", .range = any(), .doc = "hollow block only: void diameter",
     .present = has_voids, DEM_SCHEMA_READ(R, packing->geometry.void_diameter_m)},
    {.group = "", .key = "resolution", .unit = "", .range = any(), .doc = "resolution level of the options",
     .choices = "coarse|normal|fine", DEM_SCHEMA_READ(R, options->resolution)},
    {.group = "", .key = "particles", .unit = "1", .range = any(), .doc = "particles of the packing",
     .type = Type::Integer, .get = [](const R& r) { return Value(static_cast<std::int64_t>(r.packing->radius_m.size())); }},
    {.group = "", .key = "cutoff_m", .unit = "m", .range = any(), .doc = "lower size cut-off used",
     DEM_SCHEMA_READ(R, packing->cutoff_m)},
    {.group = "", .key = "size_scale", .unit = "1", .range = any(), .doc = "diameters scaled by this factor (1 = true size)",
     DEM_SCHEMA_READ(R, packing->size_scale)},
    {.group = "", .key = "lumped_mass_percent", .unit = "%", .range = any(),
     .doc = "mass below the cut-off lumped into the smallest fraction", DEM_SCHEMA_READ(R, packing->lumped_mass_percent)},
    {.group = "", .key = "porosity", .unit = "1", .range = any(), .doc = "1 - solid / vessel volume at the end",
     DEM_SCHEMA_READ(R, packing->porosity)},
    {.group = "", .key = "target_porosity", .unit = "1", .range = any(), .doc = "porosity of the radius expansion",
     DEM_SCHEMA_READ(R, options->target_porosity)},
    {.group = "", .key = "isotropic_stress_pa", .unit = "Pa", .range = any(), .doc = "isotropic stress reached",
     DEM_SCHEMA_READ(R, packing->isotropic_stress_pa)},
    {.group = "", .key = "bond_gap_m", .unit = "m", .range = any(), .doc = "gap tolerance used when bonding",
     DEM_SCHEMA_READ(R, packing->bond_gap_m)},
    {.group = "", .key = "floaters_removed", .unit = "1", .range = any(), .doc = "floaters removed",
     .type = Type::Integer, .get = [](const R& r) { return Value(static_cast<std::int64_t>(r.packing->floaters_removed)); }},
    {.group = "", .key = "floaters_enlarged", .unit = "1", .range = any(), .doc = "floaters moved and enlarged",
     .type = Type::Integer, .get = [](const R& r) { return Value(static_cast<std::int64_t>(r.packing->floaters_enlarged)); }},
    {.group = "", .key = "floaters_moved", .unit = "1", .range = any(), .doc = "floaters moved",
     .type = Type::Integer, .get = [](const R& r) { return Value(static_cast<std::int64_t>(r.packing->floaters_moved)); }},
    {.group = "", .key = "floaters", .unit = "", .range = any(), .doc = "floater policy of the options",
     .choices = "enlarge|remove", DEM_SCHEMA_READ(R, options->floaters)},
    {.group = "", .key = "steps", .unit = "1", .range = any(), .doc = "genesis steps", .type = Type::Integer,
     .get = [](const R& r) { return Value(static_cast<std::int64_t>(r.packing->steps)); }},
    {.group = "", .key = "wall_seconds", .unit = "s", .range = any(), .doc = "genesis wall time",
     DEM_SCHEMA_READ(R, packing->wall_seconds)},
    {.group = "", .key = "packing_key", .unit = "", .range = any(),
     .doc = "hash of everything the packing depends on (cache key)", DEM_SCHEMA_READ(R, packing->key)},
});

}  // namespace

Table<GenesisOptions> genesis_fields() { return kGenesis; }
Table<GenesisRecord> genesis_record_fields() { return kRecord; }

}  // namespace dem::schema
